//! Newton's method as an argmin `Solver`: the square system, its residual and Jacobian as
//! argmin operators, a backtracking line search on the residual's squared norm, and a stop on
//! the residual's rounding floor.

use crate::expansion::equations::MomentEquations;
use argmin::core::{
    CostFunction, Error as ArgminError, Executor, Gradient, IterState, Jacobian, KV, Operator,
    Problem, Solver, State as ArgminState, TerminationReason, TerminationStatus,
};
use argmin::solver::linesearch::condition::ArmijoCondition;
use argmin::solver::linesearch::{BacktrackingLineSearch, LineSearch};
use faer::Mat;
use faer::linalg::solvers::Solve;

/// Newton's residual tolerance (max-norm of the scaled equations), unless a [`Continuation`]
/// sets its own.
///
/// [`Continuation`]: crate::solve::Continuation
pub(crate) const TOLERANCE: f64 = 1e-13;
/// Newton's iteration limit, likewise.
pub(crate) const MAX_ITERATIONS: u64 = 40;

/// A square system `R(x) = 0` with its Jacobian, in `f64`: what Newton solves (the Sonine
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
pub(super) struct NewtonProblem<'a, S: ?Sized> {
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
    pub(super) fn new(equations: &'a S) -> Self {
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
pub(super) struct NewtonRaphson {
    tolerance: f64,
    floor: f64,
    linesearch: Backtracking,
}

impl NewtonRaphson {
    /// Newton with residual tolerance `tolerance` (max-norm of the scaled equations).
    pub(super) fn new(tolerance: f64) -> Self {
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
    pub(super) fn with_floor(mut self, floor: f64) -> Self {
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
        let residual = max_norm(&problem.apply(x)?);
        if !residual.is_finite() {
            return Err(ArgminError::msg("residual is not finite at the start"));
        }
        Ok((state.cost(residual), None))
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
pub(crate) struct NewtonOutcome {
    /// Final iterate.
    pub x: Vec<f64>,
    /// Iterations taken.
    pub iterations: u64,
    /// Final max-norm of the scaled residual.
    pub residual: f64,
    /// Why the iteration stopped short of the tolerance (`None`: converged): the iteration
    /// limit, or argmin's error (a singular Jacobian, a residual that is not finite, ...).
    pub failure: Option<String>,
}

impl NewtonOutcome {
    /// Whether the residual tolerance was reached.
    pub(crate) fn converged(&self) -> bool {
        self.failure.is_none()
    }
}

/// Run [`NewtonRaphson`] on `equations` from `start`.
pub(crate) fn newton<S: SquareSystem + ?Sized>(
    equations: &S,
    start: Vec<f64>,
    tolerance: f64,
    max_iters: u64,
) -> NewtonOutcome {
    newton_to_floor(equations, start, tolerance, 0.0, max_iters)
}

/// [`newton`], also accepting a residual below `floor` on which the iteration stalls (the
/// rounding floor of a residual evaluated with cancellation).
pub(crate) fn newton_to_floor<S: SquareSystem + ?Sized>(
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
            let (iterations, residual) = (state.get_iter(), state.get_cost());
            NewtonOutcome {
                x: state.get_param().cloned().unwrap_or(start),
                iterations,
                residual,
                failure: (!converged).then(|| {
                    format!("no convergence in {iterations} iterations (residual {residual:.1e})")
                }),
            }
        }
        Err(error) => NewtonOutcome {
            x: start,
            iterations: 0,
            residual: f64::INFINITY,
            failure: Some(error.to_string()),
        },
    }
}

/// The max-norm of `v`, NaN where any component is.
pub(super) fn max_norm(v: &[f64]) -> f64 {
    // `f64::max` drops a NaN: an all-NaN residual had norm 0 and passed for converged
    v.iter().fold(0.0f64, |m, x| {
        if m.is_nan() || x.is_nan() {
            f64::NAN
        } else {
            m.max(x.abs())
        }
    })
}

/// The faer matrix of `rows`.
pub(super) fn to_mat(rows: &[Vec<f64>]) -> Mat<f64> {
    Mat::from_fn(rows.len(), rows.first().map_or(0, Vec::len), |i, j| {
        rows[i][j]
    })
}

#[cfg(test)]
mod tests {
    use super::max_norm;

    #[test]
    fn max_norm_keeps_a_nan() {
        assert_eq!(max_norm(&[1.0, -3.0, 2.0]), 3.0);
        assert_eq!(max_norm(&[]), 0.0);
        // f64::max drops a NaN: the norm of an overflowed residual must not be 0 or finite
        for v in [[f64::NAN, 1.0], [1.0, f64::NAN]] {
            assert!(max_norm(&v).is_nan(), "{v:?}");
        }
        assert!(max_norm(&[f64::NAN; 3]).is_nan());
        assert_eq!(max_norm(&[f64::NEG_INFINITY, 1.0]), f64::INFINITY);
    }
}
