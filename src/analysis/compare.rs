//! The comparison report: DSMC ground truth beside the paper's formula, the linear and
//! nonlinear Sonine values at every order, and the convergence verdict with its best estimate.

use crate::analysis::convergence::OrderStudy;
use crate::analysis::cumulants::CumulantTable;
use crate::dsmc::{DsmcResult, DsmcSize};
use crate::error::Result;
use crate::expansion::equations::State;
use crate::params::{Dimension, Restitution};

/// Highest order of the verdict in the comparison.
pub const VERDICT_ORDER: usize = 12;

/// One comparison at a list of alphas.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// The Sonine values (paper, linear and nonlinear at orders 2..8).
    pub table: CumulantTable,
    /// The verdicts (nonlinear, orders 2..12).
    pub study: OrderStudy,
    /// DSMC per alpha.
    pub dsmc: Vec<DsmcResult>,
}

impl Comparison {
    /// Compute everything for `d`, `state` at `alphas`.
    pub fn run(
        dim: &Dimension,
        state: State,
        alphas: &[Restitution],
        size: &DsmcSize,
    ) -> Result<Self> {
        size.check_at(dim, state, alphas)?;
        Self::from_study(OrderStudy::run(dim, state, alphas, VERDICT_ORDER)?, size)
    }

    /// The comparison at the study's alphas: the cumulant table and the verdicts are views of
    /// `study` (solved at least to [`VERDICT_ORDER`]; nothing is solved again), the DSMC is
    /// run.
    ///
    /// # Errors
    /// A study solved to less than [`VERDICT_ORDER`]; a DSMC error.
    pub fn from_study(study: OrderStudy, size: &DsmcSize) -> Result<Self> {
        let dsmc = study
            .alphas
            .iter()
            .map(|alpha| size.setup(&study.dim, study.state, alpha).run())
            .collect::<Result<Vec<_>>>()?;
        Self::from_study_and_runs(study, dsmc)
    }

    /// [`Comparison::from_study`] with DSMC runs made before, one per alpha in order (stored
    /// reference data).
    ///
    /// # Errors
    /// A study solved to less than [`VERDICT_ORDER`].
    pub fn from_study_and_runs(study: OrderStudy, dsmc: Vec<DsmcResult>) -> Result<Self> {
        let study = study.restricted(&study.alphas, VERDICT_ORDER)?;
        let table = CumulantTable::from_study(&study)?;
        Ok(Comparison { table, study, dsmc })
    }
}

/// The alphas of `tables/compare_*.csv`.
pub fn table_alphas() -> Vec<Restitution> {
    Restitution::parse_list("0.1,0.3,0.5,0.7,0.9").expect("the list is valid")
}

/// The DSMC size of `tables/compare_*.csv` (the `compare` command's default): 16 replicas ×
/// 10 000 particles × 250 collisions per particle after 150 of relaxation (3.2e7 collisions per alpha; the relaxation as in
/// [`crate::analysis::beyond::table_size`]).
pub fn table_size() -> DsmcSize {
    DsmcSize {
        particles: 10_000,
        collisions_per_particle: 250,
        relaxation: 150,
        replicas: 16,
        seed: 1,
    }
}
