//! Beyond the Sonine series, measured: per alpha the DSMC `a_2, a_3`, the paper's `a_2`, the
//! best Sonine estimate with its verdict, and the tail-adapted basis ([`crate::tail`]) with
//! its verdict in the degree `K`; `tables/beyond_d{d}_{state}.csv` and its figure.

use crate::analysis::convergence::OrderStudy;
use crate::dsmc::DsmcSize;
use crate::dsmc::{DsmcResult, Estimate};
use crate::error::Result;
use crate::expansion::equations::{Scheme, State};
use crate::params::{Dimension, Restitution, to_f64};
use crate::solve::assessment::verdict::Verdict;
use crate::tail::{TailExpansion, TailSolution};

/// Highest Sonine order of the verdict.
pub const SONINE_ORDER: usize = 12;

/// The tail-basis degree of the tables.
pub const TAIL_ORDER: usize = 20;

/// The acceptance rule of the tail basis against DSMC: `|a_2 - a_2^DSMC| <=
/// max(0.005 |a_2^DSMC|, 3 sigma)` and `|a_3 - a_3^DSMC| <= max(0.01 |a_3^DSMC|, 3 sigma)`.
pub fn agrees(tail: &[f64], dsmc: &[Estimate]) -> bool {
    let within = |x: f64, e: &Estimate, rel: f64| {
        (x - e.value).abs() <= (rel * e.value.abs()).max(3.0 * e.error)
    };
    within(tail[0], &dsmc[0], 0.005) && within(tail[1], &dsmc[1], 0.01)
}

/// The theory side of one row (everything but the DSMC).
#[derive(Clone, Debug)]
pub struct TheoryRow {
    /// Coefficient of restitution.
    pub alpha: Restitution,
    /// The paper's `a_2` (`theory.md#eq-a2`, `theory.md#eq-a2h`).
    pub paper_a2: f64,
    /// The verdict on the nonlinear Sonine `a_2` over orders `2..=12`.
    pub sonine: Verdict,
    /// The Sonine `a_3` at the verdict's order.
    pub sonine_a3: Option<f64>,
    /// The tail basis.
    pub tail: TailSolution,
}

/// The comparison at a list of alphas.
#[derive(Clone, Debug)]
pub struct Beyond {
    /// Dimension.
    pub dim: Dimension,
    /// State.
    pub state: State,
    /// The tail problem.
    pub tail: TailExpansion,
    /// Theory, per alpha.
    pub rows: Vec<TheoryRow>,
    /// DSMC per alpha (empty when not run).
    pub dsmc: Vec<DsmcResult>,
}

impl Beyond {
    /// The theory columns at the alphas of `study` (the Sonine truncation-order study, orders
    /// up to [`SONINE_ORDER`]) with the tail basis `tail`.
    pub fn theory(study: &OrderStudy, tail: TailExpansion) -> Result<Self> {
        let (dim, state) = (&study.dim, study.state);
        let rows = study
            .alphas
            .iter()
            .enumerate()
            .map(|(i, alpha)| {
                let sonine = study.verdict(Scheme::Nonlinear, i);
                let sonine_a3 = sonine.best_order.and_then(|n| {
                    study
                        .rows
                        .iter()
                        .find(|(s, o, _)| *s == Scheme::Nonlinear && *o == n)
                        .and_then(|(_, _, sols)| sols[i].coefficients.as_ref())
                        .and_then(|a| a.get(1).copied())
                });
                Ok(TheoryRow {
                    alpha: alpha.clone(),
                    paper_a2: to_f64(&crate::expansion::closed_forms::a2(state, dim, alpha)),
                    sonine,
                    sonine_a3,
                    tail: tail.solve_at(alpha)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Beyond {
            dim: dim.clone(),
            state,
            tail,
            rows,
            dsmc: Vec::new(),
        })
    }

    /// Add DSMC runs of `size` at every alpha.
    pub fn with_dsmc(self, size: &DsmcSize) -> Result<Self> {
        let runs = self
            .rows
            .iter()
            .map(|row| size.setup(&self.dim, self.state, &row.alpha).run())
            .collect::<Result<Vec<_>>>()?;
        Ok(self.with_dsmc_runs(runs))
    }

    /// Add DSMC runs made before, one per alpha in order (stored reference data).
    pub fn with_dsmc_runs(mut self, runs: Vec<DsmcResult>) -> Self {
        self.dsmc = runs;
        self
    }

    /// Column names.
    pub fn header(&self) -> Vec<String> {
        [
            "alpha",
            "dsmc_a2",
            "dsmc_a2_err",
            "dsmc_a3",
            "dsmc_a3_err",
            "a2_paper",
            "sonine_verdict",
            "sonine_order",
            "sonine_a2",
            "sonine_a2_err",
            "sonine_a3",
            "tail_scale",
            "tail_A",
            "tail_order",
            "tail_verdict",
            "tail_a2",
            "tail_a2_err",
            "tail_a3",
            "tail_a3_err",
            "tail_agrees_with_dsmc",
        ]
        .map(String::from)
        .to_vec()
    }

    /// File stem in `tables/`: `beyond_d{d}_{state}`.
    pub fn stem(dim: &Dimension, state: State) -> String {
        format!("beyond_d{dim}_{}", state.name())
    }
}

/// The DSMC size of `tables/beyond_*.csv`: 16 replicas × 12 000 particles × 150 collisions per
/// particle after 150 of relaxation (2.9e7 collisions per alpha). The relaxation is long for
/// the strongly inelastic cooling state, whose tail forms slowly: at alpha = 0, d = 2, 50
/// collisions per particle of relaxation left `a_3` 2.9σ short of its converged value (seed
/// 1), 200 within 0.4σ.
pub fn table_size() -> DsmcSize {
    DsmcSize {
        particles: 12_000,
        collisions_per_particle: 150,
        relaxation: 150,
        replicas: 16,
        seed: 1,
    }
}
