//! The real roots of the nonlinear truncated equations at one alpha.
//!
//! The nonlinear system (quadratic `mu_p`, cubic right-hand sides) has several real roots; only
//! one is physical — the branch that starts at `a = 0` for `alpha = 1`, followed by continuation
//! ([`crate::solve::Continuation`]). This module searches for all the real roots it can: Newton
//! (`solve::newton`) from the linear solution, from `a = 0`, and from seeded random
//! starts spread over several decades of size, keeping distinct converged roots. Each root is
//! classified as the physical one (it coincides with the continued branch) or spurious. The
//! search is not a proof of completeness; at `N = 2` the count is checked against the cubic's
//! discriminant in the tests. Each root is then refined by Newton in double-double on the exact
//! tensor and its `digits` assessed there, as a `solve` row's are (`solve::assessment`: the last
//! correction and the residual's rounding), so an ill-conditioned root says how little of it is
//! right.

use crate::error::{Result, SonineError};
use crate::expansion::collision::{CollisionTensor, Scope};
use crate::expansion::equations::{MomentEquations, Scheme, State};
use crate::params::{Dimension, Restitution, Truncation};
use crate::solve::newton::max_norm;
use crate::solve::{Continuation, Expansion, Solution, assess, newton};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How a root relates to the physical branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RootClass {
    /// The root on the branch continued from `alpha = 1`.
    Physical,
    /// Any other real root.
    Spurious,
}

impl RootClass {
    /// CSV label.
    pub fn label(self) -> &'static str {
        match self {
            RootClass::Physical => "physical",
            RootClass::Spurious => "spurious",
        }
    }
}

/// One real root.
#[derive(Clone, Debug)]
pub struct Root {
    /// `a_2 .. a_N`.
    pub x: Vec<f64>,
    /// Max-norm of the scaled residual.
    pub residual: f64,
    /// The fewest correct significant digits over `a_2 .. a_N` as a root of the exact
    /// equations, after refinement in double-double (0 where that refinement fails — its
    /// Jacobian singular, as at a double root, or its Newton diverging: `x` is then the `f64`
    /// root as found).
    pub digits: f64,
    /// Physical or spurious.
    pub class: RootClass,
    /// How many starts converged to it.
    pub hits: usize,
}

/// The roots found at one alpha.
#[derive(Clone, Debug)]
pub struct RootSearch {
    /// Dimension.
    pub dim: Dimension,
    /// State.
    pub state: State,
    /// Order.
    pub truncation: Truncation,
    /// Alpha.
    pub alpha: Restitution,
    /// The continued branch at alpha (its status says if it was lost).
    pub branch: Solution,
    /// Distinct roots, physical first, then by size.
    pub roots: Vec<Root>,
    /// Starts tried.
    pub starts: usize,
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    let scale = 1.0 + a.iter().chain(b).fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Most random starts of one search (each is a Newton solve; more would run for hours).
pub const MAX_STARTS: usize = 100_000;

impl RootSearch {
    /// Search with `starts` random starts from `seed`.
    ///
    /// # Errors
    ///
    /// [`crate::error::ParameterError`] naming `starts` above [`MAX_STARTS`]; as
    /// [`Expansion::solve`] otherwise.
    pub fn run(
        dim: &Dimension,
        state: State,
        truncation: Truncation,
        alpha: &Restitution,
        starts: usize,
        seed: u64,
    ) -> Result<Self> {
        Self::run_reporting(dim, state, truncation, alpha, starts, seed, &|| {})
    }

    /// [`RootSearch::run`], calling `start_done` after each Newton start (the random ones and
    /// the three others): for a progress display.
    ///
    /// # Errors
    /// As [`RootSearch::run`].
    pub fn run_reporting(
        dim: &Dimension,
        state: State,
        truncation: Truncation,
        alpha: &Restitution,
        starts: usize,
        seed: u64,
        start_done: &(dyn Fn() + Sync),
    ) -> Result<Self> {
        if starts > MAX_STARTS {
            return Err(SonineError::invalid(
                "starts",
                format!("at most {MAX_STARTS} random starts, got {starts}"),
            ));
        }
        let tensor = CollisionTensor::build(dim, truncation, Scope::Quadratic);
        let expansion = Expansion::double(dim, state, Scheme::Nonlinear, truncation.order())?;
        let branch = expansion
            .solve_with(&tensor, std::slice::from_ref(alpha))?
            .remove(0);
        let equations =
            MomentEquations::<f64>::from_tensor(&tensor, state, Scheme::Nonlinear, alpha)?;
        let linear = expansion_linear(&expansion)
            .solve_with(&tensor, std::slice::from_ref(alpha))?
            .remove(0);
        let n = truncation.unknowns();
        let mut guesses: Vec<Vec<f64>> = vec![vec![0.0; n]];
        guesses.extend(linear.coefficients.clone());
        guesses.extend(branch.coefficients.clone());
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for _ in 0..starts {
            // sizes from 1e-3 to 1e4, random signs, per coefficient
            guesses.push(
                (0..n)
                    .map(|_| {
                        let size = 10f64.powf(rng.random_range(-3.0..4.0));
                        if rng.random_bool(0.5) { size } else { -size }
                    })
                    .collect(),
            );
        }
        let settings = Continuation::default();
        let mut roots: Vec<Root> = Vec::new();
        for start in guesses {
            let outcome = newton(&equations, start, settings.tolerance, 100);
            start_done();
            if !outcome.converged() {
                continue;
            }
            match roots.iter_mut().find(|r| distance(&r.x, &outcome.x) < 1e-8) {
                Some(r) => r.hits += 1,
                None => roots.push(Root {
                    class: match &branch.coefficients {
                        Some(b) if distance(b, &outcome.x) < 1e-8 => RootClass::Physical,
                        _ => RootClass::Spurious,
                    },
                    residual: outcome.residual,
                    digits: 0.0,
                    x: outcome.x,
                    hits: 1,
                }),
            }
        }
        let exact =
            MomentEquations::<faer::fx128>::from_tensor(&tensor, state, Scheme::Nonlinear, alpha)?;
        // each root refined by Newton in double-double and assessed there, as a `solve` row is:
        // the f64 roots are right to 12 to 16 digits (d = 2 HCS N = 2 at alpha = 0: 12.0)
        for root in &mut roots {
            if let Ok(refined) = assess(&exact, alpha, &root.x, 106, true, None) {
                root.residual = max_norm(&equations.residual(&refined.x));
                root.digits = refined.digits;
                root.x = refined.x;
            }
        }
        roots.sort_by(|a, b| {
            let size = |r: &Root| r.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            (a.class != RootClass::Physical)
                .cmp(&(b.class != RootClass::Physical))
                .then(size(a).total_cmp(&size(b)))
        });
        Ok(RootSearch {
            dim: dim.clone(),
            state,
            truncation,
            alpha: alpha.clone(),
            branch,
            roots,
            starts,
        })
    }
}

fn expansion_linear(e: &Expansion) -> Expansion {
    e.clone().with_scheme(Scheme::Linear)
}
