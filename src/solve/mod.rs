//! Solving the truncated moment equations.
//!
//! - [`Scheme::Linear`]: `J(0) a = -R(0)` solved exactly in rationals (alpha is always an exact
//!   rational here: decimals are parsed exactly, and every `f64` is a binary rational), then
//!   rounded once. At `N = 2` this is the paper's `theory.md#eq-a2` / `theory.md#eq-a2h`, digit for digit.
//! - [`Scheme::Nonlinear`]: Newton–Raphson (`NewtonRaphson`, an `argmin` [`Solver`](argmin::core::Solver) on
//!   faer's LU with argmin's backtracking line search on `|R|^2 / 2`), on the physical branch:
//!   continuation in alpha from `alpha = 1`, where `a = 0` exactly, on steps of its own (doubled
//!   after each accepted step up to [`Continuation::max_step`]), each requested alpha solved
//!   from the branch point above it. A step that does not converge, lands far from the secant
//!   prediction, or whose Jacobian determinant changes sign (a fold or a crossing root), is
//!   halved; when the step falls below [`Continuation::min_step`] the branch is reported lost at
//!   that alpha and every smaller alpha gets `converged = false` with no coefficients — the
//!   solver never jumps to another root. A printed row is taken on by Newton to the rounding
//!   floor of its `f64` residual.
//!
//! argmin has no Newton method for square systems (its Gauss–Newton forms `J^T J`, squaring
//! the condition number), hence `NewtonRaphson` here.

use crate::error::{Result, SolveError, SonineError};
use crate::expansion::collision::CollisionTensor;
use crate::expansion::derived::Derived;
use crate::expansion::equations::{MomentEquations, Scheme, State};
use crate::method::{BuiltMoments, Method};
use crate::params::{Dimension, Restitution, Truncation};
use faer::fx128;
use rayon::prelude::*;

// the steps of a solve, in order: the equations' solution (linear, or from f64 moments), Newton,
// the branch followed in alpha, the digits the result carries; then the row it gives
pub mod assessment;
pub mod continuation;
mod moments;
mod newton;
pub mod roots;
mod solution;

pub use assessment::precision::{ADAPTIVE_DIGITS, MAX_BITS, Precision};
pub use assessment::relative_difference;
use assessment::{assess, fewest_digits, unresolved};
pub use continuation::Continuation;
pub use moments::{exact_alpha_bits, solve_linear, solve_moments};
use moments::{jackknife, solve_moments_from};
pub use newton::SquareSystem;
pub(crate) use newton::{newton, newton_to_floor};
pub use solution::{F64_DIGITS, Solution, Status};

/// A truncated Sonine expansion to solve: dimension, state, scheme and order.
#[derive(Clone, Debug)]
pub struct Expansion {
    dim: Dimension,
    state: State,
    scheme: Scheme,
    truncation: Truncation,
    method: Method,
    precision: Precision,
}

/// Where an approximate row's Newton starts: the exact branch's root (`None`: from the linear
/// solution), or the row the exact branch gives instead, where it has no solution.
type Start = std::result::Result<Option<Vec<f64>>, Box<Solution>>;

impl Expansion {
    /// The expansion of `state` to order `order` in dimension `dim` (a `u32`, a `&str` such as
    /// `"5/2"`, or a [`Dimension`]), with the CLI's defaults: the paper's linear scheme, the
    /// exact tensor, adaptive precision. Change them with [`Expansion::with_scheme`],
    /// [`Expansion::with_method`] and [`Expansion::with_precision`].
    ///
    /// # Errors
    ///
    /// [`SonineError::InvalidParameter`] for a dimension or an order out of range.
    pub fn new<D>(dim: D, state: State, order: usize) -> Result<Self>
    where
        D: TryInto<Dimension>,
        SonineError: From<D::Error>,
    {
        Ok(Expansion {
            dim: dim.try_into()?,
            state,
            scheme: Scheme::Linear,
            truncation: Truncation::new(order)?,
            method: Method::Exact,
            precision: Precision::Adaptive,
        })
    }

    /// The same expansion in `scheme`.
    pub fn with_scheme(self, scheme: Scheme) -> Self {
        Expansion { scheme, ..self }
    }

    /// The same expansion with the collision moments built by `method` (an approximate method
    /// resets a fixed precision to the default: its rows are solved in `f64` and assessed on
    /// the exact equations).
    pub fn with_method(self, method: Method) -> Self {
        let precision = if method == Method::Exact {
            self.precision
        } else {
            Precision::Adaptive
        };
        Expansion {
            method,
            precision,
            ..self
        }
    }

    /// The same expansion with the nonlinear solve in `precision` (exact method only).
    ///
    /// # Errors
    ///
    /// [`SonineError::InvalidParameter`] for a fixed precision with an approximate method
    /// (they are solved in `f64` and assessed on the exact equations).
    pub fn with_precision(self, precision: Precision) -> Result<Self> {
        if precision != Precision::Adaptive && self.method != Method::Exact {
            return Err(SonineError::invalid(
                "precision",
                "applies to the exact method only",
            ));
        }
        Ok(Expansion { precision, ..self })
    }

    /// The dimension.
    pub fn dim(&self) -> &Dimension {
        &self.dim
    }

    /// Cooling or heated.
    pub fn state(&self) -> State {
        self.state
    }

    /// Linear or nonlinear.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// The order `N`.
    pub fn truncation(&self) -> Truncation {
        self.truncation
    }

    /// How the collision moments are built.
    pub fn method(&self) -> &Method {
        &self.method
    }

    /// Arithmetic of the nonlinear solve.
    pub fn precision(&self) -> Precision {
        self.precision
    }

    /// The solution at one alpha (an `f64` — its exact binary value —, a decimal `&str`, or a
    /// [`Restitution`]).
    ///
    /// # Errors
    ///
    /// [`SonineError::InvalidParameter`] for an alpha outside `[0, 1]`; a row without solution
    /// is not an error: its [`Solution::status`] says why.
    pub fn solve_at<A>(&self, alpha: A) -> Result<Solution>
    where
        A: TryInto<Restitution>,
        SonineError: From<A::Error>,
    {
        let alpha = alpha.try_into()?;
        let mut rows = self.solve(std::slice::from_ref(&alpha))?;
        rows.pop().ok_or_else(|| {
            SolveError::MissingRow {
                alpha: alpha.to_f64(),
            }
            .into()
        })
    }

    /// The expansion of order `order` in `scheme` with the exact tensor, solved in `f64`
    /// ([`Precision::Double`]; [`Expansion::new`] defaults to the adaptive precision).
    pub fn double(dim: &Dimension, state: State, scheme: Scheme, order: usize) -> Result<Self> {
        Ok(Expansion {
            dim: dim.clone(),
            state,
            scheme,
            truncation: Truncation::new(order)?,
            method: Method::Exact,
            precision: Precision::Double,
        })
    }

    /// Build the collision moments this expansion needs (only the linear entries for the
    /// linear scheme) by its method, and solve at every alpha, in the order given.
    pub fn solve(&self, alphas: &[Restitution]) -> Result<Vec<Solution>> {
        self.solve_reporting(alphas, &|_, _| {})
    }

    /// [`Expansion::solve`], calling `row_done(i, row)` as the row of `alphas[i]` is finished
    /// (from the thread that finished it, in any order): for a progress display, or for rows
    /// printed as they come (the command line prints each once every row before it is done).
    pub fn solve_reporting(
        &self,
        alphas: &[Restitution],
        row_done: &(dyn Fn(usize, &Solution) + Sync),
    ) -> Result<Vec<Solution>> {
        let scope = self.scheme.scope();
        match &self.method {
            Method::Exact => {
                let tensor = CollisionTensor::build(&self.dim, self.truncation, scope);
                self.solve_with_reporting(&tensor, alphas, row_done)
            }
            approximate => {
                approximate.check_solvable()?;
                // digits of a quadrature row: measured against the exact equations
                let exact = matches!(approximate, Method::Quadrature { .. })
                    .then(|| CollisionTensor::build(&self.dim, self.truncation, scope));
                let branch = self.exact_branch(exact.as_ref(), alphas)?;
                let row = |a: &Restitution, branch: &Start| -> Result<Solution> {
                    let start = match branch {
                        Err(lost) => return Ok(Solution::clone(lost)),
                        Ok(start) => start.as_deref(),
                    };
                    let built = approximate.moments(&self.dim, self.truncation, scope, a)?;
                    let mut solution = solve_moments_from(
                        built.mean(),
                        &self.dim,
                        self.state,
                        self.scheme,
                        a,
                        start,
                    )?;
                    let Some(x) = solution.coefficients.clone() else {
                        return Ok(solution);
                    };
                    if let BuiltMoments::MonteCarlo(mc) = &built {
                        let jackknifed = jackknife(
                            &mc.jackknife,
                            &x,
                            &self.dim,
                            self.state,
                            self.scheme,
                            a,
                            start,
                        )?;
                        solution.errors = None;
                        solution.digits = None;
                        if let Some(jk) = jackknifed {
                            // the bias-corrected coefficients, and what derives from them
                            let equations = MomentEquations::new(
                                built.mean(),
                                &self.dim,
                                self.state,
                                self.scheme,
                            )?;
                            solution.derived =
                                Some(Derived::of(&equations, &jk.corrected, &self.dim, a));
                            solution.residual =
                                Some(newton::max_norm(&equations.residual(&jk.corrected)));
                            // statistical digits: the fewest over the coefficients
                            solution.digits = Some(fewest_digits(&jk.errors, &jk.corrected));
                            solution.errors = Some(jk.errors);
                            solution.coefficients = Some(jk.corrected);
                        }
                    } else if let Some(exact) = &exact {
                        let checked = MomentEquations::<fx128>::from_tensor(
                            exact,
                            self.state,
                            self.scheme,
                            a,
                        )?;
                        let assessed = assess(&checked, a, &x, 106, false, None)?;
                        solution.digits = Some(assessed.digits);
                        solution.errors = Some(assessed.errors);
                    }
                    Ok(unresolved(&solution, a).unwrap_or(solution))
                };
                alphas
                    .iter()
                    .zip(&branch)
                    .enumerate()
                    .map(|(i, (a, branch))| {
                        let solution = row(a, branch)?;
                        row_done(i, &solution);
                        Ok(solution)
                    })
                    .collect()
            }
        }
    }

    /// For the nonlinear scheme with an approximate tensor: the exact branch at every alpha,
    /// `Ok(Some(root))` to start Newton from, or `Err(row)` where the exact branch has no
    /// solution (the approximate row reports the same status instead of a spurious root);
    /// `Ok(None)` everywhere for the linear scheme. The exact tensor is `exact`, or built here.
    fn exact_branch(
        &self,
        exact: Option<&CollisionTensor>,
        alphas: &[Restitution],
    ) -> Result<Vec<Start>> {
        if self.scheme == Scheme::Linear {
            return Ok(vec![Ok(None); alphas.len()]);
        }
        let built;
        let exact = match exact {
            Some(tensor) => tensor,
            None => {
                built = CollisionTensor::build(&self.dim, self.truncation, self.scheme.scope());
                &built
            }
        };
        let rows = Continuation::default().follow(exact, self.state, alphas)?;
        Ok(rows
            .into_iter()
            .map(|row| match row.coefficients {
                Some(x) => Ok(Some(x)),
                None => Err(Box::new(row)),
            })
            .collect())
    }

    /// As [`Expansion::solve`] for the exact method, with a tensor already built (of at least
    /// the needed scope).
    pub fn solve_with(
        &self,
        tensor: &CollisionTensor,
        alphas: &[Restitution],
    ) -> Result<Vec<Solution>> {
        self.solve_with_reporting(tensor, alphas, &|_, _| {})
    }

    /// [`Expansion::solve_with`], reporting each row as [`Expansion::solve_reporting`] does.
    pub fn solve_with_reporting(
        &self,
        tensor: &CollisionTensor,
        alphas: &[Restitution],
        row_done: &(dyn Fn(usize, &Solution) + Sync),
    ) -> Result<Vec<Solution>> {
        match self.scheme {
            Scheme::Linear => alphas
                .par_iter()
                .enumerate()
                .map(|(i, a)| {
                    let row = solve_linear(tensor, self.state, a)?;
                    row_done(i, &row);
                    Ok(row)
                })
                .collect(),
            Scheme::Nonlinear => Continuation {
                precision: self.precision,
                ..Continuation::default()
            }
            .follow_reporting(tensor, self.state, alphas, row_done),
        }
    }
}
