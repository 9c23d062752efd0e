//! Solving the truncated moment equations.
//!
//! - [`Scheme::Linear`]: `J(0) a = -R(0)` solved exactly in rationals (alpha is always an exact
//!   rational here: decimals are parsed exactly, and every `f64` is a binary rational), then
//!   rounded once. At `N = 2` this is the paper's `eq:a2` / `eq:a2h`, digit for digit.
//! - [`Scheme::Nonlinear`]: Newton–Raphson (`NewtonRaphson`, an `argmin` [`Solver`](argmin::core::Solver) on
//!   faer's LU with argmin's backtracking line search on `|R|^2 / 2`), on the physical branch:
//!   continuation in alpha from `alpha = 1`, where `a = 0` exactly. A step that does not
//!   converge, or whose Jacobian determinant changes sign (a fold or a crossing root), is halved;
//!   when the step falls below [`Continuation::min_step`] the branch is reported lost at that
//!   alpha and every smaller alpha gets `converged = false` with no coefficients — the solver
//!   never jumps to another root.
//!
//! argmin has no Newton method for square systems (its Gauss–Newton forms `J^T J`, squaring
//! the condition number), hence `NewtonRaphson` here.

use crate::collision::{CollisionMoments, CollisionTensor};
use crate::dense::solve_dense;
use crate::derived::Derived;
use crate::equations::{MomentEquations, Scheme, State};
use crate::error::{Result, SonineError};
use crate::method::Method;
use crate::params::{Dimension, Restitution, Truncation, to_f64};
use crate::{montecarlo, quadrature};
use dashu::rational::RBig;
use faer::linalg::solvers::Solve;
use faer::{Mat, fx128};

mod assess;
mod continuation;
mod newton;

pub use assess::relative_difference;
use assess::{adaptive, assess, fewest_digits, rounding_errors, unresolved};
pub use continuation::Continuation;
pub use newton::SquareSystem;
pub(crate) use newton::{NewtonOutcome, newton, newton_to_floor};

/// Why a row has or lacks coefficients.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Solved; coefficients present.
    Converged,
    /// The linear system is singular at this alpha.
    Singular,
    /// Newton's method did not reach the tolerance.
    NotConverged,
    /// Continuation lost the physical branch at this alpha (above the requested one).
    BranchLost {
        /// The last alpha at which the branch was still followed.
        at: f64,
    },
    /// Converged, but with fewer than one correct digit in this precision.
    Unresolved {
        /// The estimated digits.
        digits: f64,
    },
}

impl Status {
    /// Short CSV label.
    pub fn label(&self) -> String {
        match self {
            Status::Converged => "ok".into(),
            Status::Singular => "singular".into(),
            Status::NotConverged => "newton-failed".into(),
            Status::BranchLost { at } => format!("branch-lost-below-alpha={at:.10}"),
            Status::Unresolved { digits } => format!("unresolved-digits={digits:.1}"),
        }
    }
}

/// One solved (or honestly unsolved) row: the Sonine coefficients at one alpha.
#[derive(Clone, Debug)]
pub struct Solution {
    /// Coefficient of restitution.
    pub alpha: Restitution,
    /// What happened.
    pub status: Status,
    /// `a_2 .. a_N` (present only when converged).
    pub coefficients: Option<Vec<f64>>,
    /// The exact rational `a_2 .. a_N` (linear scheme only).
    pub exact: Option<Vec<RBig>>,
    /// `gamma / gamma_0`, `omega / omega_0`, temperature ratio and tail coefficient, in the
    /// scheme's convention (present only when converged).
    pub derived: Option<Derived>,
    /// Newton iterations at this alpha (0 for the linear scheme).
    pub iterations: u64,
    /// Max-norm of the scaled residual at the reported coefficients (`f64` evaluation).
    pub residual: Option<f64>,
    /// Error bars of `a_2 .. a_N`, one per coefficient: exact rationals, their rounding to
    /// `f64`; Newton rows (exact tensor, and quadrature rows measured on it), twice the
    /// Newton correction on the exact equations in the checking arithmetic (double-double, or
    /// the row's own width), plus the residual's rounding carried through `|J^{-1}|`, plus the
    /// rounding to `f64`; Monte Carlo, the delete-one-group jackknife standard errors.
    pub errors: Option<Vec<f64>>,
    /// The fewest correct significant digits over the printed coefficients,
    /// `min_k -log10(errors_k / |a_k|)` in `[0, F64_DIGITS]`.
    pub digits: Option<f64>,
    /// Bits of the arithmetic that produced the coefficients (53 for `f64`, 106 for
    /// double-double, or the width of [`Precision::Bits`]; `None` for exact rationals).
    pub bits: Option<usize>,
}

/// Significant decimal digits of a correctly rounded `f64`: `53 log10(2)`.
pub const F64_DIGITS: f64 = 15.95;

impl Solution {
    /// `a_2 .. a_N`, when converged.
    pub fn coefficients(&self) -> Option<&[f64]> {
        self.coefficients.as_deref()
    }

    /// The fewest correct significant digits over the coefficients, when converged.
    pub fn digits(&self) -> Option<f64> {
        self.digits
    }

    /// What happened at this alpha.
    pub fn status(&self) -> &Status {
        &self.status
    }

    /// Whether coefficients are present.
    pub fn converged(&self) -> bool {
        self.status == Status::Converged
    }

    /// `gamma / gamma_0`, when converged.
    pub fn gamma_ratio(&self) -> Option<f64> {
        self.derived.as_ref().map(|d| d.gamma_ratio)
    }

    fn failed(alpha: &Restitution, status: Status, iterations: u64) -> Self {
        Solution {
            alpha: alpha.clone(),
            status,
            coefficients: None,
            exact: None,
            derived: None,
            iterations,
            residual: None,
            errors: None,
            digits: None,
            bits: None,
        }
    }
}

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

/// Arithmetic of Newton's method for the nonlinear scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// `f64` (53 bits): argmin Newton with continuation.
    Double,
    /// Double-double (106 bits, [`faer::fx128`]): the `f64` continuation, then Newton in
    /// double-double at every requested alpha, on the exact tensor evaluated in double-double.
    DoubleDouble,
    /// Binary floats of this many significant bits (dashu's `FBig`, 54 to [`MAX_BITS`]): the
    /// `f64` continuation, then Newton at that width at every requested alpha, on the exact
    /// tensor rounded to it.
    Bits(usize),
    /// The `f64` continuation, then, wherever a row has fewer than [`ADAPTIVE_DIGITS`] correct
    /// digits in any coefficient, Newton in double-double, and where that is not enough either,
    /// at the width the double-double row's lost digits call for (`log10` of the condition),
    /// doubled until the row has them or the width reaches [`MAX_BITS`].
    Adaptive,
}

/// Correct digits below which [`Precision::Adaptive`] refines a row.
pub const ADAPTIVE_DIGITS: f64 = 12.0;

/// The widest arithmetic offered (about 1233 decimal digits).
pub const MAX_BITS: usize = 4096;

impl Precision {
    /// The bits of a fixed precision (`None` for [`Precision::Adaptive`]).
    pub fn bits(self) -> Option<usize> {
        match self {
            Precision::Double => Some(53),
            Precision::DoubleDouble => Some(106),
            Precision::Bits(b) => Some(b),
            Precision::Adaptive => None,
        }
    }
}

impl std::str::FromStr for Precision {
    type Err = SonineError;
    fn from_str(s: &str) -> Result<Self> {
        let refuse = |what: &str| {
            SonineError::invalid(
                "precision",
                format!(
                    "'{what}' is not available: auto (f64, refined where a row has fewer than {ADAPTIVE_DIGITS} correct digits), 53 (f64), 106 (double-double) or any number of bits from 54 to {MAX_BITS}"
                ),
            )
        };
        match s.trim() {
            "auto" => Ok(Precision::Adaptive),
            "53" => Ok(Precision::Double),
            "106" => Ok(Precision::DoubleDouble),
            other => match other.parse::<usize>() {
                Ok(b) if (54..=MAX_BITS).contains(&b) => Ok(Precision::Bits(b)),
                _ => Err(refuse(other)),
            },
        }
    }
}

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
        let mut rows = self.solve(&[alpha.try_into()?])?;
        rows.pop()
            .ok_or_else(|| SonineError::Newton("no row was produced".into()))
    }

    /// The expansion of order `order` with the exact method in `f64` (the default setting).
    pub fn exact(dim: &Dimension, state: State, scheme: Scheme, order: usize) -> Result<Self> {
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
        let scope = self.scheme.scope();
        match self.method {
            Method::Exact => {
                let tensor = CollisionTensor::build(&self.dim, self.truncation, scope);
                self.solve_with(&tensor, alphas)
            }
            Method::Quadrature { nodes } if !(1..=crate::method::MAX_NODES).contains(&nodes) => {
                Err(SonineError::invalid(
                    "nodes",
                    format!(
                        "quadrature takes 1..={} nodes per rule, got {nodes}",
                        crate::method::MAX_NODES
                    ),
                ))
            }
            Method::Quadrature { nodes } => {
                // digits of a quadrature row: measured against the exact equations
                let exact = CollisionTensor::build(&self.dim, self.truncation, scope);
                let branch = self.exact_branch(Some(&exact), alphas)?;
                alphas
                    .iter()
                    .zip(&branch)
                    .map(|(a, branch)| {
                        let start = match branch {
                            Err(lost) => return Ok(lost.clone()),
                            Ok(start) => start.as_deref(),
                        };
                        let moments =
                            quadrature::moments(&self.dim, self.truncation, scope, a, nodes);
                        let mut solution = solve_moments_from(
                            &moments,
                            &self.dim,
                            self.state,
                            self.scheme,
                            a,
                            start,
                        )?;
                        if let Some(x) = &solution.coefficients {
                            let checked = MomentEquations::<fx128>::exact(
                                &exact,
                                self.state,
                                self.scheme,
                                a,
                            )?;
                            let assessed = assess(&checked, a, x, 106, false)?;
                            solution.digits = Some(assessed.digits);
                            solution.errors = Some(assessed.errors);
                            if let Some(unresolved) = unresolved(&solution, a) {
                                return Ok(unresolved);
                            }
                        }
                        Ok(solution)
                    })
                    .collect()
            }
            Method::MonteCarlo { samples, .. } if samples < montecarlo::MIN_SAMPLES => {
                Err(SonineError::invalid(
                    "samples",
                    format!(
                        "at least {} samples (one jackknife group of {} per {} groups), got {samples}",
                        montecarlo::MIN_SAMPLES,
                        montecarlo::MIN_SAMPLES / montecarlo::GROUPS as u64,
                        montecarlo::GROUPS
                    ),
                ))
            }
            Method::MonteCarlo { samples, seed } => {
                let branch = self.exact_branch(None, alphas)?;
                alphas
                    .iter()
                    .zip(&branch)
                    .map(|(a, branch)| {
                        let start = match branch {
                            Err(lost) => return Ok(lost.clone()),
                            Ok(start) => start.as_deref(),
                        };
                        let mc = montecarlo::moments(
                            &self.dim,
                            self.truncation,
                            scope,
                            a,
                            samples,
                            seed,
                        );
                        let mut solution = solve_moments_from(
                            &mc.mean,
                            &self.dim,
                            self.state,
                            self.scheme,
                            a,
                            start,
                        )?;
                        if solution.converged() {
                            solution.errors = jackknife_errors(
                                &mc.jackknife,
                                &self.dim,
                                self.state,
                                self.scheme,
                                a,
                                start,
                            )?;
                            // statistical digits: the fewest over the coefficients
                            solution.digits = match (&solution.errors, &solution.coefficients) {
                                (Some(e), Some(x)) => Some(fewest_digits(e, x)),
                                _ => None,
                            };
                            if let Some(unresolved) = unresolved(&solution, a) {
                                return Ok(unresolved);
                            }
                        }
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
    ) -> Result<Vec<std::result::Result<Option<Vec<f64>>, Solution>>> {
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
                None => Err(row),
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
        match self.scheme {
            Scheme::Linear => alphas
                .iter()
                .map(|a| solve_linear(tensor, self.state, a))
                .collect(),
            Scheme::Nonlinear => Continuation {
                precision: self.precision,
                ..Continuation::default()
            }
            .follow(tensor, self.state, alphas),
        }
    }
}

/// Solve from collision moments in `f64` (quadrature, Monte Carlo): the linear scheme by faer's
/// partially pivoted LU; the nonlinear scheme by Newton started from that linear solution
/// (the physical root, where it exists; an approximate tensor at one alpha carries no path to
/// continue along — use the exact method for continuation).
pub fn solve_moments(
    moments: &CollisionMoments<f64>,
    dim: &Dimension,
    state: State,
    scheme: Scheme,
    alpha: &Restitution,
) -> Result<Solution> {
    solve_moments_from(moments, dim, state, scheme, alpha, None)
}

/// [`solve_moments`] with the nonlinear Newton started from `branch` (the exact branch's root
/// at this alpha) instead of the linear solution, so that an approximate tensor's root is the
/// one on the physical branch.
fn solve_moments_from(
    moments: &CollisionMoments<f64>,
    dim: &Dimension,
    state: State,
    scheme: Scheme,
    alpha: &Restitution,
    branch: Option<&[f64]>,
) -> Result<Solution> {
    let linear = MomentEquations::new(moments, dim, state, Scheme::Linear)?;
    let (r0, j0) = linear.linearization();
    let n = r0.len();
    let rhs = Mat::from_fn(n, 1, |i, _| -r0[i]);
    let x = to_mat(&j0).partial_piv_lu().solve(&rhs);
    let start: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
    if start.iter().any(|v| !v.is_finite()) {
        return Ok(Solution::failed(alpha, Status::Singular, 0));
    }
    let (equations, x, iterations) = match scheme {
        Scheme::Linear => (linear, start, 0),
        Scheme::Nonlinear => {
            let equations = MomentEquations::new(moments, dim, state, Scheme::Nonlinear)?;
            let outcome = newton(
                &equations,
                branch.map_or(start, <[f64]>::to_vec),
                Continuation::default().tolerance,
                Continuation::default().max_iters,
            );
            if !outcome.converged {
                return Ok(Solution::failed(
                    alpha,
                    Status::NotConverged,
                    outcome.iterations,
                ));
            }
            (equations, outcome.x, outcome.iterations)
        }
    };
    Ok(Solution {
        alpha: alpha.clone(),
        status: Status::Converged,
        residual: Some(max_norm(&equations.residual(&x))),
        derived: Some(Derived::of(&equations, &x, dim, alpha)),
        coefficients: Some(x),
        exact: None,
        iterations,
        errors: None,
        digits: None,
        bits: Some(53),
    })
}

/// Delete-one-group jackknife standard errors of `a_2 .. a_N`:
/// `sqrt((G-1)/G sum_g (a_(g) - mean)^2)`; `None` if a replica has no solution.
fn jackknife_errors(
    replicas: &[CollisionMoments<f64>],
    dim: &Dimension,
    state: State,
    scheme: Scheme,
    alpha: &Restitution,
    start: Option<&[f64]>,
) -> Result<Option<Vec<f64>>> {
    let mut values = Vec::with_capacity(replicas.len());
    for m in replicas {
        match solve_moments_from(m, dim, state, scheme, alpha, start)?.coefficients {
            Some(a) => values.push(a),
            None => return Ok(None),
        }
    }
    if values.len() < 2 {
        return Ok(None);
    }
    let g = values.len() as f64;
    let unknowns = values[0].len();
    Ok(Some(
        (0..unknowns)
            .map(|p| {
                let mean = values.iter().map(|a| a[p]).sum::<f64>() / g;
                ((g - 1.0) / g * values.iter().map(|a| (a[p] - mean).powi(2)).sum::<f64>()).sqrt()
            })
            .collect(),
    ))
}

/// The linear scheme at one alpha, exactly: `J(0) a = -R(0)` by rational Gaussian elimination.
pub fn solve_linear(
    tensor: &CollisionTensor,
    state: State,
    alpha: &Restitution,
) -> Result<Solution> {
    let exact_eq = MomentEquations::<RBig>::exact(tensor, state, Scheme::Linear, alpha)?;
    let (r0, j0) = exact_eq.linearization();
    let rhs: Vec<RBig> = r0.into_iter().map(|r| -r).collect();
    let Some(exact) = solve_dense(j0, rhs) else {
        return Ok(Solution::failed(alpha, Status::Singular, 0));
    };
    let coefficients: Vec<f64> = exact.iter().map(to_f64).collect();
    let derived = Derived::from_ratios(
        state,
        tensor.dim(),
        alpha,
        to_f64(&exact_eq.gamma_ratio(&exact)),
        to_f64(&exact_eq.omega_ratio(&exact)),
    );
    let float_eq = MomentEquations::<f64>::exact(tensor, state, Scheme::Linear, alpha)?;
    let residual = max_norm(&float_eq.residual(&coefficients));
    Ok(Solution {
        alpha: alpha.clone(),
        status: Status::Converged,
        exact: Some(exact),
        derived: Some(derived),
        iterations: 0,
        residual: Some(residual),
        errors: Some(rounding_errors(&coefficients)),
        coefficients: Some(coefficients),
        digits: Some(F64_DIGITS),
        bits: None,
    })
}

fn max_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

fn to_mat(rows: &[Vec<f64>]) -> Mat<f64> {
    Mat::from_fn(rows.len(), rows.first().map_or(0, Vec::len), |i, j| {
        rows[i][j]
    })
}
