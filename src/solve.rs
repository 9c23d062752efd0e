//! Solving the truncated moment equations.
//!
//! - [`Scheme::Linear`]: `J(0) a = -R(0)` solved exactly in rationals (alpha is always an exact
//!   rational here: decimals are parsed exactly, and every `f64` is a binary rational), then
//!   rounded once. At `N = 2` this is the paper's `eq:a2` / `eq:a2h`, digit for digit.
//! - [`Scheme::Nonlinear`]: Newton–Raphson ([`NewtonRaphson`], an `argmin` [`Solver`] on
//!   faer's LU with argmin's backtracking line search on `|R|^2 / 2`), on the physical branch:
//!   continuation in alpha from `alpha = 1`, where `a = 0` exactly. A step that does not
//!   converge, or whose Jacobian determinant changes sign (a fold or a crossing root), is halved;
//!   when the step falls below [`Continuation::min_step`] the branch is reported lost at that
//!   alpha and every smaller alpha gets `converged = false` with no coefficients — the solver
//!   never jumps to another root.
//!
//! argmin has no Newton method for square systems (its Gauss–Newton forms `J^T J`, squaring
//! the condition number), hence [`NewtonRaphson`] here.

use crate::collision::{CollisionMoments, CollisionTensor};
use crate::dense::{Lu, solve_dense};
use crate::derived::Derived;
use crate::equations::{MomentEquations, RightHandSides, Scheme, State};
use crate::error::{Result, SonineError};
use crate::method::Method;
use crate::params::{Dimension, Restitution, Truncation, to_f64};
use crate::poly::Scalar;
use crate::wide::{self, Wide};
use crate::{montecarlo, quadrature};
use argmin::core::{
    CostFunction, Error as ArgminError, Executor, Gradient, IterState, Jacobian, KV, Operator,
    Problem, Solver, State as ArgminState, TerminationReason, TerminationStatus,
};
use argmin::solver::linesearch::condition::ArmijoCondition;
use argmin::solver::linesearch::{BacktrackingLineSearch, LineSearch};
use dashu::rational::RBig;
use faer::linalg::solvers::Solve;
use faer::{Mat, fx128};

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
    /// double-double Newton correction on the exact equations plus the rounding; Monte Carlo,
    /// the delete-one-group jackknife standard errors.
    pub errors: Option<Vec<f64>>,
    /// The fewest correct significant digits over the printed coefficients,
    /// `min_k -log10(errors_k / |a_k|)` in `[0, F64_DIGITS]`.
    pub digits: Option<f64>,
    /// Bits of the arithmetic that produced the coefficients (53 or 106; `None` for exact
    /// rationals).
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
    /// Dimension.
    pub dim: Dimension,
    /// Cooling or heated.
    pub state: State,
    /// Linear or nonlinear.
    pub scheme: Scheme,
    /// Order `N`.
    pub truncation: Truncation,
    /// How the collision moments are built.
    pub method: Method,
    /// Arithmetic of the nonlinear solve (exact method).
    pub precision: Precision,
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
    /// exact tensor, adaptive precision. Change them with [`Expansion::scheme`],
    /// [`Expansion::method`] and [`Expansion::precision`].
    ///
    /// # Errors
    ///
    /// [`SonineError::InvalidParameter`] for a dimension or an order out of range.
    pub fn new<D>(dim: D, state: State, order: usize) -> Result<Self>
    where
        D: TryInto<Dimension, Error = SonineError>,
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
    pub fn scheme(self, scheme: Scheme) -> Self {
        Expansion { scheme, ..self }
    }

    /// The same expansion with the collision moments built by `method`.
    pub fn method(self, method: Method) -> Self {
        Expansion { method, ..self }
    }

    /// The same expansion with the nonlinear solve in `precision` (exact method only).
    ///
    /// # Errors
    ///
    /// [`SonineError::InvalidParameter`] for a fixed precision with an approximate method
    /// (they are solved in `f64` and assessed on the exact equations).
    pub fn precision(self, precision: Precision) -> Result<Self> {
        if precision != Precision::Adaptive && self.method != Method::Exact {
            return Err(SonineError::invalid(
                "precision",
                "applies to the exact method only",
            ));
        }
        Ok(Expansion { precision, ..self })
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
        A: TryInto<Restitution, Error = SonineError>,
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
/// partially pivoted LU; the nonlinear scheme by [`newton`] started from that linear solution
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

/// A square system `R(x) = 0` with its Jacobian, in `f64`: what [`newton`] solves (the Sonine
/// moment equations, and those of the tail-adapted basis, [`crate::tail`]).
pub trait SquareSystem {
    /// The residuals at `x`.
    fn residual(&self, x: &[f64]) -> Vec<f64>;
    /// The Jacobian `dR_i / dx_j` at `x` (rows `i`).
    fn jacobian(&self, x: &[f64]) -> Vec<Vec<f64>>;
}

impl SquareSystem for MomentEquations<f64> {
    fn residual(&self, x: &[f64]) -> Vec<f64> {
        MomentEquations::residual(self, x)
    }
    fn jacobian(&self, x: &[f64]) -> Vec<Vec<f64>> {
        MomentEquations::jacobian(self, x)
    }
}

/// A square system as an argmin problem: residual and Jacobian for Newton, merit
/// `|R|^2 / 2` and its gradient `J^T R` for the line search.
pub struct NewtonProblem<'a, S: ?Sized> {
    equations: &'a S,
}

impl<S: ?Sized> Clone for NewtonProblem<'_, S> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S: ?Sized> Copy for NewtonProblem<'_, S> {}

impl<'a, S: SquareSystem + ?Sized> NewtonProblem<'a, S> {
    /// Wrap a system evaluated in `f64`.
    pub fn new(equations: &'a S) -> Self {
        NewtonProblem { equations }
    }
}

impl<S: SquareSystem + ?Sized> Operator for NewtonProblem<'_, S> {
    type Param = Vec<f64>;
    type Output = Vec<f64>;
    fn apply(&self, x: &Vec<f64>) -> std::result::Result<Vec<f64>, ArgminError> {
        Ok(self.equations.residual(x))
    }
}

impl<S: SquareSystem + ?Sized> Jacobian for NewtonProblem<'_, S> {
    type Param = Vec<f64>;
    type Jacobian = Mat<f64>;
    fn jacobian(&self, x: &Vec<f64>) -> std::result::Result<Mat<f64>, ArgminError> {
        Ok(to_mat(&self.equations.jacobian(x)))
    }
}

impl<S: SquareSystem + ?Sized> CostFunction for NewtonProblem<'_, S> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> std::result::Result<f64, ArgminError> {
        Ok(0.5
            * self
                .equations
                .residual(x)
                .iter()
                .map(|r| r * r)
                .sum::<f64>())
    }
}

impl<S: SquareSystem + ?Sized> Gradient for NewtonProblem<'_, S> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, x: &Vec<f64>) -> std::result::Result<Vec<f64>, ArgminError> {
        let r = self.equations.residual(x);
        let j = self.equations.jacobian(x);
        Ok((0..x.len())
            .map(|k| j.iter().zip(&r).map(|(row, ri)| row[k] * ri).sum())
            .collect())
    }
}

type NewtonState = IterState<Vec<f64>, Vec<f64>, (), (), Vec<f64>, f64>;
type Backtracking = BacktrackingLineSearch<Vec<f64>, Vec<f64>, ArmijoCondition<f64>, f64>;

/// Newton–Raphson for a square system `R(x) = 0`: step `J^{-1} R` by faer's partially
/// pivoted LU, damped by a backtracking (Armijo) line search on `|R|^2 / 2`. The state's cost
/// is `max_q |R_q|`; it terminates when that is below `tolerance`, or (with a `floor`) when it
/// is below the floor and the last step no longer halved it: the rounding floor of the
/// residual's evaluation.
#[derive(Clone)]
pub struct NewtonRaphson {
    tolerance: f64,
    floor: f64,
    linesearch: Backtracking,
}

impl NewtonRaphson {
    /// Newton with residual tolerance `tolerance` (max-norm of the scaled equations).
    pub fn new(tolerance: f64) -> Self {
        let condition = ArmijoCondition::new(1e-4).expect("1e-4 is a valid Armijo constant");
        let linesearch = BacktrackingLineSearch::new(condition)
            .rho(0.5)
            .expect("0.5 is a valid contraction factor");
        NewtonRaphson {
            tolerance,
            floor: 0.0,
            linesearch,
        }
    }

    /// Also accept a residual below `floor` on which the iteration stalls.
    pub fn with_floor(mut self, floor: f64) -> Self {
        self.floor = floor;
        self
    }
}

impl<O> Solver<O, NewtonState> for NewtonRaphson
where
    O: Operator<Param = Vec<f64>, Output = Vec<f64>>
        + Jacobian<Param = Vec<f64>, Jacobian = Mat<f64>>
        + CostFunction<Param = Vec<f64>, Output = f64>
        + Gradient<Param = Vec<f64>, Gradient = Vec<f64>>
        + Clone,
{
    fn name(&self) -> &str {
        "Newton-Raphson (faer LU, backtracking line search)"
    }

    fn init(
        &mut self,
        problem: &mut Problem<O>,
        state: NewtonState,
    ) -> std::result::Result<(NewtonState, Option<KV>), ArgminError> {
        let x = state
            .get_param()
            .ok_or_else(|| ArgminError::msg("Newton-Raphson needs an initial guess"))?;
        let r = problem.apply(x)?;
        Ok((state.cost(max_norm(&r)), None))
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<O>,
        mut state: NewtonState,
    ) -> std::result::Result<(NewtonState, Option<KV>), ArgminError> {
        let x = state
            .take_param()
            .ok_or_else(|| ArgminError::msg("Newton-Raphson lost its iterate"))?;
        let r = problem.apply(&x)?;
        let j = problem.jacobian(&x)?;
        let rhs = Mat::from_fn(r.len(), 1, |i, _| -r[i]);
        let step = j.partial_piv_lu().solve(&rhs);
        let direction: Vec<f64> = (0..r.len()).map(|i| step[(i, 0)]).collect();
        if direction.iter().any(|s| !s.is_finite()) {
            return Err(ArgminError::msg("singular Jacobian"));
        }
        let merit = problem
            .problem
            .as_ref()
            .ok_or_else(|| ArgminError::msg("Newton-Raphson lost its problem"))?
            .clone();
        let gradient = problem.gradient(&x)?;
        let cost = problem.cost(&x)?;
        let mut linesearch = self.linesearch.clone();
        linesearch.search_direction(direction);
        let result = Executor::new(merit, linesearch)
            .configure(|s| s.param(x).gradient(gradient).cost(cost).max_iters(40))
            .run()?;
        let next = result
            .state
            .get_param()
            .ok_or_else(|| ArgminError::msg("line search returned no point"))?
            .clone();
        let residual = max_norm(&problem.apply(&next)?);
        if !residual.is_finite() {
            return Err(ArgminError::msg("residual is not finite"));
        }
        Ok((state.param(next).cost(residual), None))
    }

    fn terminate(&mut self, state: &NewtonState) -> TerminationStatus {
        let cost = state.get_cost();
        let stalled = cost <= self.floor && cost > 0.5 * state.get_prev_cost();
        if cost <= self.tolerance || stalled {
            TerminationStatus::Terminated(TerminationReason::SolverConverged)
        } else {
            TerminationStatus::NotTerminated
        }
    }
}

/// Outcome of one Newton solve.
#[derive(Clone, Debug)]
pub struct NewtonOutcome {
    /// Final iterate.
    pub x: Vec<f64>,
    /// Whether the residual tolerance was reached.
    pub converged: bool,
    /// Iterations taken.
    pub iterations: u64,
    /// Final max-norm of the scaled residual.
    pub residual: f64,
}

/// Run [`NewtonRaphson`] on `equations` from `start`.
pub fn newton<S: SquareSystem + ?Sized>(
    equations: &S,
    start: Vec<f64>,
    tolerance: f64,
    max_iters: u64,
) -> NewtonOutcome {
    newton_to_floor(equations, start, tolerance, 0.0, max_iters)
}

/// [`newton`], also accepting a residual below `floor` on which the iteration stalls (the
/// rounding floor of a residual evaluated with cancellation).
pub fn newton_to_floor<S: SquareSystem + ?Sized>(
    equations: &S,
    start: Vec<f64>,
    tolerance: f64,
    floor: f64,
    max_iters: u64,
) -> NewtonOutcome {
    let problem = NewtonProblem::new(equations);
    let run = Executor::new(problem, NewtonRaphson::new(tolerance).with_floor(floor))
        .configure(|s| s.param(start.clone()).max_iters(max_iters))
        .run();
    match run {
        Ok(result) => {
            let state = result.state;
            let converged = matches!(
                state.get_termination_reason(),
                Some(TerminationReason::SolverConverged)
            );
            NewtonOutcome {
                x: state.get_param().cloned().unwrap_or(start),
                converged,
                iterations: state.get_iter(),
                residual: state.get_cost(),
            }
        }
        Err(_) => NewtonOutcome {
            x: start,
            converged: false,
            iterations: 0,
            residual: f64::INFINITY,
        },
    }
}

/// Continuation in alpha along the physical branch, from `alpha = 1` downwards.
#[derive(Clone, Debug)]
pub struct Continuation {
    /// Largest alpha step.
    pub max_step: RBig,
    /// Smallest alpha step before the branch is declared lost.
    pub min_step: RBig,
    /// Newton residual tolerance (max-norm of the scaled equations).
    pub tolerance: f64,
    /// Newton iteration limit per point.
    pub max_iters: u64,
    /// Arithmetic at the requested alphas.
    pub precision: Precision,
}

impl Default for Continuation {
    fn default() -> Self {
        Continuation {
            max_step: RBig::from_parts(1.into(), 100u8.into()),
            min_step: RBig::from_parts(1.into(), 100_000u32.into()),
            tolerance: 1e-13,
            max_iters: 40,
            precision: Precision::Double,
        }
    }
}

impl Continuation {
    /// The row for a converged `x` at `alpha`: assessed (and, in double-double or where the
    /// adaptive precision asks for it, refined) on the exact tensor. A row whose largest error
    /// bar exceeds a tenth of the size of the solution, `max(max_k |a_k|, 1e-4 (1 - alpha))`, is
    /// [`Status::Unresolved`], without coefficients: judged on absolute errors against the size
    /// of the solution, so that a coefficient crossing zero (`a_2` near `1/sqrt 2`) is printed.
    fn finish(
        &self,
        branch: &Branch,
        alpha: &Restitution,
        x: &[f64],
        iterations: u64,
    ) -> Result<Solution> {
        // one exact evaluation: in double-double for the check, its leading parts the f64
        // equations (each the correctly rounded entry)
        let exact = branch.tensor.at::<fx128>(alpha);
        let checked = MomentEquations::assemble(&exact, &branch.sides, Scheme::Nonlinear)?;
        let at = |bits: usize| match bits {
            53 => assess(&checked, alpha, x, 106, false),
            106 => assess(&checked, alpha, x, 106, true),
            _ => wide::at_width(bits, || {
                let wide = MomentEquations::<Wide>::assemble(
                    &branch.tensor.at(alpha),
                    &branch.sides,
                    Scheme::Nonlinear,
                )?;
                assess(&wide, alpha, x, bits, true)
            }),
        };
        let (assessed, bits) = match self.precision.bits() {
            Some(bits) => (at(bits)?, bits),
            None => adaptive(at)?,
        };
        let equations =
            MomentEquations::assemble(&leading_parts(&exact), &branch.sides, Scheme::Nonlinear)?;
        let solution = Solution {
            alpha: alpha.clone(),
            status: Status::Converged,
            derived: Some(Derived::of(
                &equations,
                &assessed.x,
                branch.tensor.dim(),
                alpha,
            )),
            residual: Some(max_norm(&equations.residual(&assessed.x))),
            coefficients: Some(assessed.x),
            exact: None,
            iterations: iterations + assessed.iterations,
            errors: Some(assessed.errors),
            digits: Some(assessed.digits),
            bits: Some(bits),
        };
        Ok(unresolved(&solution, alpha).unwrap_or(solution))
    }
}

/// The tensor and the right-hand sides of one continuation, shared by all its steps.
struct Branch<'a> {
    tensor: &'a CollisionTensor,
    sides: RightHandSides,
}

impl Branch<'_> {
    /// The `f64` equations at an intermediate alpha ([`CollisionTensor::at_rounded`]).
    fn equations(&self, alpha: &Restitution) -> Result<MomentEquations<f64>> {
        MomentEquations::assemble(
            &self.tensor.at_rounded(alpha),
            &self.sides,
            Scheme::Nonlinear,
        )
    }

    /// The double-double equations at an intermediate alpha
    /// ([`CollisionTensor::at_double_double`]).
    fn double_double(&self, alpha: &Restitution) -> Result<MomentEquations<fx128>> {
        MomentEquations::assemble(
            &self.tensor.at_double_double(alpha),
            &self.sides,
            Scheme::Nonlinear,
        )
    }

    /// The sign of the Jacobian's determinant at `x` (0 if singular): from the `f64` LU, or,
    /// where its pivots span more than [`F64_SIGN_PIVOTS`] (the sign is then rounding), from
    /// the double-double one.
    fn determinant_sign(
        &self,
        equations: &MomentEquations<f64>,
        alpha: &Restitution,
        x: &[f64],
    ) -> Result<f64> {
        match Lu::factor(equations.jacobian(x)) {
            Some(lu) if lu.pivot_ratio() > F64_SIGN_PIVOTS => Ok(lu.determinant_sign()),
            _ => Ok(double_double_sign(&self.double_double(alpha)?, x).unwrap_or(0.0)),
        }
    }
}

/// The smallest ratio of `f64` LU pivots at which the determinant's sign is taken from them.
const F64_SIGN_PIVOTS: f64 = 1e-8;

/// The `f64` moments whose entries are the leading parts of double-double moments converted
/// from exact rationals (the correctly rounded entries).
fn leading_parts(moments: &CollisionMoments<fx128>) -> CollisionMoments<f64> {
    let lead = |m: &Vec<Vec<fx128>>| -> Vec<Vec<f64>> {
        m.iter()
            .map(|row| row.iter().map(|v| v.0).collect())
            .collect()
    };
    CollisionMoments {
        truncation: moments.truncation,
        scope: moments.scope,
        mu: moments.mu.iter().map(lead).collect(),
        cooling: lead(&moments.cooling),
        frequency: lead(&moments.frequency),
    }
}

/// A point accepted on the branch.
struct BranchPoint {
    alpha: RBig,
    x: Vec<f64>,
    det_sign: f64,
}

impl Continuation {
    /// Follow the physical branch of the nonlinear equations and return the solutions at
    /// `alphas` (in the order given).
    pub fn follow(
        &self,
        tensor: &CollisionTensor,
        state: State,
        alphas: &[Restitution],
    ) -> Result<Vec<Solution>> {
        let mut order: Vec<usize> = (0..alphas.len()).collect();
        order.sort_by(|&i, &j| alphas[j].cmp(&alphas[i]));
        let mut out: Vec<Option<Solution>> = vec![None; alphas.len()];

        let branch = Branch {
            tensor,
            sides: RightHandSides::new(tensor.dim(), tensor.truncation(), state),
        };
        let unknowns = tensor.truncation().unknowns();
        let elastic = branch.equations(&Restitution::elastic())?;
        let origin = vec![0.0; unknowns];
        let det_sign = branch.determinant_sign(&elastic, &Restitution::elastic(), &origin)?;
        if det_sign == 0.0 || det_sign.is_nan() {
            // d = 1: elastic rods only exchange velocities, every distribution is stationary and
            // the Jacobian at (alpha = 1, a = 0) is singular — there is no branch to start from.
            // Solve each alpha by Newton from its own linear solution instead.
            return alphas
                .iter()
                .map(|a| {
                    let moments = tensor.at::<f64>(a);
                    let s = solve_moments(&moments, tensor.dim(), state, Scheme::Nonlinear, a)?;
                    match &s.coefficients {
                        Some(x) => self.finish(&branch, a, x, s.iterations),
                        None => Ok(s),
                    }
                })
                .collect();
        }
        let mut current = BranchPoint {
            alpha: RBig::ONE,
            det_sign,
            x: origin,
        };
        let mut previous: Option<BranchPoint> = None;
        // where the branch ends, and whether it ends in a located fold
        let mut lost: Option<Status> = None;
        let mut step = self.max_step.clone();

        for &index in &order {
            let target = &alphas[index];
            if let Some(status) = &lost {
                out[index] = Some(Solution::failed(target, beyond_reach(status, target), 0));
                continue;
            }
            let mut iterations = 0;
            while &current.alpha > target.value() {
                let gap = &current.alpha - target.value();
                let h = if gap < step { gap } else { step.clone() };
                let next_alpha = &current.alpha - &h;
                let next = Restitution::new(next_alpha.clone())?;
                let equations = branch.equations(&next)?;
                let guess = predict(&current, previous.as_ref(), &next_alpha);
                let mut outcome = newton_to_floor(
                    &equations,
                    guess.clone(),
                    self.tolerance,
                    1e-11,
                    self.max_iters,
                );
                let mut sign = None;
                if !outcome.converged {
                    // the f64 residual's rounding floor can lie above the tolerance at high
                    // order, or f64 Newton fail altogether (N >= 35): Newton in double-double
                    // from where f64 stalled (or from the prediction), accepted only near its
                    // start (never a jump to another root), its determinant's sign taken in
                    // double-double too
                    let start = if outcome.residual < STALL_RESIDUAL {
                        outcome.x
                    } else {
                        guess.clone()
                    };
                    let dd = branch.double_double(&next)?;
                    outcome = double_double_newton(&dd, &next, start);
                    if outcome.converged {
                        sign = double_double_sign(&dd, &outcome.x);
                    }
                }
                let sign = match sign {
                    Some(sign) => sign,
                    None => branch.determinant_sign(&equations, &next, &outcome.x)?,
                };
                if outcome.converged && sign == current.det_sign {
                    iterations = outcome.iterations;
                    previous = Some(std::mem::replace(
                        &mut current,
                        BranchPoint {
                            alpha: next_alpha,
                            x: outcome.x,
                            det_sign: sign,
                        },
                    ));
                    if h == step && step < self.max_step {
                        step = &step * RBig::from(2);
                    }
                } else {
                    step = &h / RBig::from(2);
                    if step < self.min_step {
                        // a fold is claimed only where it is located: by Newton on the
                        // extended system (in double-double), within 0.05 below the last
                        // point followed — the same fold for every alpha grid; otherwise the
                        // continuation failed (a sign change of an f64 determinant or a small
                        // f64 singular value is no evidence at high order, where the
                        // Jacobian's condition passes 1e16)
                        let last = to_f64(&current.alpha);
                        let located = crate::fold::moore_spence(tensor, state, last, &current.x)?
                            .map(|f| f.alpha)
                            .filter(|a| *a <= last + 1e-9 && *a >= last - 0.05);
                        lost = Some(match located {
                            Some(at) => Status::BranchLost { at },
                            None => Status::NotConverged,
                        });
                        break;
                    }
                }
            }
            out[index] = Some(match &lost {
                Some(status) => Solution::failed(target, beyond_reach(status, target), iterations),
                None => self.finish(&branch, target, &current.x, iterations)?,
            });
        }
        out.into_iter()
            .map(|s| s.ok_or_else(|| SonineError::Newton("continuation skipped a point".into())))
            .collect()
    }
}

/// A solution checked (and, in double-double, refined) on the exact tensor.
struct Assessed {
    x: Vec<f64>,
    errors: Vec<f64>,
    digits: f64,
    iterations: u64,
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Norm-wise relative difference `|x - y| / |y|` (`|x - y|` if `y = 0`).
pub fn relative_difference(x: &[f64], y: &[f64]) -> f64 {
    let diff: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).collect();
    let scale = norm(y);
    if scale == 0.0 {
        norm(&diff)
    } else {
        norm(&diff) / scale
    }
}

/// The size of a solution against which its errors are judged: `max(max_k |a_k|,
/// 1e-4 (1 - alpha))` (the floor is the scale of `a_2` near its zero crossing, far below any
/// solution elsewhere).
fn solution_size(x: &[f64], alpha: &Restitution) -> f64 {
    x.iter()
        .fold(1e-4 * (1.0 - alpha.to_f64()), |m, v| m.max(v.abs()))
}

/// `Some(row without coefficients, Status::Unresolved)` if the largest error bar of
/// `solution` exceeds a tenth of the size of the solution (or there is none).
fn unresolved(solution: &Solution, alpha: &Restitution) -> Option<Solution> {
    let (x, errors) = (solution.coefficients.as_ref()?, solution.errors.as_ref());
    let largest = errors.map_or(f64::INFINITY, |e| e.iter().fold(0.0f64, |m, v| m.max(*v)));
    let digits = solution.digits.unwrap_or(0.0);
    (!(largest <= 0.1 * solution_size(x, alpha))).then(|| Solution {
        digits: Some(digits),
        ..Solution::failed(alpha, Status::Unresolved { digits }, solution.iterations)
    })
}

/// Half an ulp of each `f64`: the error of a correctly rounded value.
fn rounding_errors(x: &[f64]) -> Vec<f64> {
    x.iter().map(|v| v.abs() * f64::EPSILON / 2.0).collect()
}

/// The fewest correct significant digits over coefficients `x` with error bars `errors`:
/// `min_k -log10(errors_k / |x_k| + 2^-53)` in `[0, F64_DIGITS]` (a coefficient that is exactly
/// zero with a zero error has all its digits).
fn fewest_digits(errors: &[f64], x: &[f64]) -> f64 {
    errors
        .iter()
        .zip(x)
        .map(|(e, v)| {
            if *e == 0.0 {
                F64_DIGITS
            } else if *v == 0.0 {
                0.0
            } else {
                (-(e / v.abs() + 10f64.powf(-F64_DIGITS)).log10()).clamp(0.0, F64_DIGITS)
            }
        })
        .fold(F64_DIGITS, f64::min)
}

/// [`Precision::Adaptive`]: the `f64` row if it has [`ADAPTIVE_DIGITS`] correct digits, else
/// the double-double row if it has, else rows at the width that the double-double row's
/// shortfall calls for, doubled up to [`MAX_BITS`]. Returns the row and the bits used.
fn adaptive(at: impl Fn(usize) -> Result<Assessed>) -> Result<(Assessed, usize)> {
    let plain = at(53)?;
    if plain.digits >= ADAPTIVE_DIGITS {
        return Ok((plain, 53));
    }
    // double-double carries ~32 digits; a row with `g` of them lost `32 - g` to the condition,
    // and the full f64 (16 digits) then needs `32 - g + 16` plus a margin of 4
    let lost = match at(106) {
        Ok(dd) if dd.digits >= ADAPTIVE_DIGITS => return Ok((dd, 106)),
        Ok(dd) => DOUBLE_DOUBLE_DIGITS - dd.digits,
        Err(_) => DOUBLE_DOUBLE_DIGITS,
    };
    let wanted = ((lost + F64_DIGITS + 4.0) * std::f64::consts::LOG2_10).ceil() as usize;
    let mut bits = wanted.next_multiple_of(64).clamp(128, MAX_BITS);
    loop {
        let row = at(bits);
        match row {
            Ok(row) if row.digits >= ADAPTIVE_DIGITS || bits == MAX_BITS => {
                return Ok((row, bits));
            }
            Err(e) if bits == MAX_BITS => return Err(e),
            _ => bits = (2 * bits).min(MAX_BITS),
        }
    }
}

/// Decimal digits of double-double.
const DOUBLE_DOUBLE_DIGITS: f64 = 32.0;

/// Check `x` against the equations `eq` at `alpha` (the exact tensor evaluated in `T`, a
/// `bits`-bit arithmetic): with `refine` first refine it by Newton in `T`; then bound the error
/// of each coefficient by the Newton correction `δ = -J^{-1} R` at the final point and the
/// rounding of the residual it is computed from: `errors_k = 2 |δ_k| + sum_j |J^{-1}|_{kj}
/// ρ_j` with `ρ_j = 2^{5-bits}` times the size of the terms summed into `R_j`
/// ([`MomentEquations::residual_terms`]), plus the rounding of the printed `f64`. At the
/// rounding floor (condition times `2^-bits` near one) the correction is itself mostly rounding,
/// and the second term is what keeps the bar honest.
fn assess<T: Scalar>(
    eq: &MomentEquations<T>,
    alpha: &Restitution,
    x: &[f64],
    bits: usize,
    refine: bool,
) -> Result<Assessed> {
    let from_f64 = |v: f64| T::from_rational(&RBig::try_from(v).unwrap_or(RBig::ZERO));
    let mut xd: Vec<T> = x.iter().map(|v| from_f64(*v)).collect();
    let singular = || {
        SonineError::Newton(format!(
            "singular Jacobian in extended precision at alpha = {alpha}"
        ))
    };
    let step = |xd: &[T]| -> Result<(Vec<T>, Lu<T>)> {
        let lu = Lu::factor(eq.jacobian(xd)).ok_or_else(singular)?;
        let rhs: Vec<T> = eq.residual(xd).into_iter().map(|v| -v).collect();
        Ok((lu.solve(&rhs), lu))
    };
    let epsilon = 2f64.powi(-(bits.min(1000) as i32));
    let mut iterations = 0;
    if refine {
        let mut previous = f64::INFINITY;
        for _ in 0..20 {
            let (delta, _) = step(&xd)?;
            let mut largest = 0.0f64;
            for (xk, sk) in xd.iter_mut().zip(&delta) {
                *xk = xk.clone() + sk.clone();
                largest = largest.max(sk.magnitude());
            }
            iterations += 1;
            if !largest.is_finite() {
                return Err(SonineError::Newton(format!(
                    "Newton in extended precision diverged at alpha = {alpha}"
                )));
            }
            let scale = xd.iter().map(Scalar::magnitude).fold(0.0, f64::max);
            // converged, or at the rounding floor (steps no longer shrink)
            if largest <= 64.0 * epsilon * scale.max(1e-300) || largest > 0.5 * previous {
                break;
            }
            previous = largest;
        }
    }
    let out: Vec<f64> = xd.iter().map(Scalar::to_f64).collect();
    let (delta, lu) = step(&xd)?;
    // the rounding of the residual, carried through |J^{-1}|
    let rounding: Vec<f64> = eq
        .residual_terms(&xd)
        .iter()
        .map(|t| 32.0 * epsilon * t)
        .collect();
    let n = xd.len();
    let mut floor = vec![0.0f64; n];
    for (j, rho) in rounding.iter().enumerate() {
        let mut unit = vec![T::zero(); n];
        unit[j] = T::from_rational(&RBig::ONE);
        for (f, column) in floor.iter_mut().zip(lu.solve(&unit)) {
            *f += column.magnitude() * rho;
        }
    }
    // the printed f64 differs from xd by its rounding; xd from the root by about δ
    let newton: Vec<f64> = delta
        .iter()
        .zip(&floor)
        .map(|(d, f)| 2.0 * d.magnitude() + f)
        .collect();
    let errors: Vec<f64> = newton
        .iter()
        .zip(xd.iter().zip(&out))
        .map(|(n, (full, printed))| n + (full.clone() - from_f64(*printed)).magnitude())
        .collect();
    Ok(Assessed {
        // the rounding to f64 is the floor `fewest_digits` adds itself
        digits: fewest_digits(&newton, &out),
        errors,
        x: out,
        iterations,
    })
}

/// Newton in double-double on the exact equations at `alpha` from `guess`: converged when the
/// last correction has left at least [`DOUBLE_DOUBLE_NEWTON_DIGITS`] digits in every
/// coefficient and the root is within [`DOUBLE_DOUBLE_NEWTON_REACH`] (relative) of `guess`.
fn double_double_newton(
    equations: &MomentEquations<fx128>,
    alpha: &Restitution,
    guess: Vec<f64>,
) -> NewtonOutcome {
    match assess(equations, alpha, &guess, 106, true) {
        Ok(row)
            if row.digits >= DOUBLE_DOUBLE_NEWTON_DIGITS
                && relative_difference(&row.x, &guess) < DOUBLE_DOUBLE_NEWTON_REACH =>
        {
            NewtonOutcome {
                converged: true,
                iterations: row.iterations,
                residual: 0.0,
                x: row.x,
            }
        }
        _ => NewtonOutcome {
            x: guess,
            converged: false,
            iterations: 0,
            residual: f64::INFINITY,
        },
    }
}

/// The largest scaled residual at which a stalled f64 Newton step is polished in
/// double-double.
const STALL_RESIDUAL: f64 = 1e-8;

/// How far (relative) [`double_double_newton`] may move from its start: about the secant
/// predictor's error at the largest step, far below the distance to any other root.
const DOUBLE_DOUBLE_NEWTON_REACH: f64 = 1e-3;

/// The sign of the Jacobian's determinant at `x` in double-double (`None` if singular).
fn double_double_sign(equations: &MomentEquations<fx128>, x: &[f64]) -> Option<f64> {
    let x: Vec<fx128> = x.iter().map(|v| fx128::from_f64(*v)).collect();
    Lu::factor(equations.jacobian(&x)).map(|lu| lu.determinant_sign())
}

/// Correct digits at which [`double_double_newton`] counts as converged.
const DOUBLE_DOUBLE_NEWTON_DIGITS: f64 = 8.0;

/// Secant predictor from the last two branch points (the last point alone at the start).
fn predict(current: &BranchPoint, previous: Option<&BranchPoint>, alpha: &RBig) -> Vec<f64> {
    match previous {
        None => current.x.clone(),
        Some(prev) => {
            let t = to_f64(&((alpha - &current.alpha) / (&current.alpha - &prev.alpha)));
            current
                .x
                .iter()
                .zip(&prev.x)
                .map(|(c, p)| c + t * (c - p))
                .collect()
        }
    }
}

/// The status of a row the continuation did not reach: below the fold the branch does not
/// exist (`status`); between the fold and the last point followed it exists but was not
/// followed (`newton-failed`).
fn beyond_reach(status: &Status, target: &Restitution) -> Status {
    match status {
        Status::BranchLost { at } if target.to_f64() >= *at => Status::NotConverged,
        other => other.clone(),
    }
}
