//! Solving from collision moments given in `f64` (quadrature, Monte Carlo), with jackknife
//! errors, and the linear scheme exactly from the exact tensor.

use crate::error::Result;
use crate::expansion::collision::{CollisionMoments, CollisionTensor};
use crate::expansion::derived::Derived;
use crate::expansion::equations::{MomentEquations, Scheme, State};
use crate::numeric::dense::solve_dense;
use crate::params::{Dimension, Restitution, to_f64};
use crate::solve::assessment::rounding_errors;
use crate::solve::newton::{MAX_ITERATIONS, TOLERANCE, max_norm, newton, to_mat};
use crate::solve::solution::{F64_DIGITS, Solution, Status};
use dashu::rational::RBig;
use faer::Mat;
use faer::linalg::solvers::Solve;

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
pub(super) fn solve_moments_from(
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
                TOLERANCE,
                MAX_ITERATIONS,
            );
            if let Some(reason) = outcome.failure {
                return Ok(Solution::failed(
                    alpha,
                    Status::NotConverged { reason },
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
        rational: None,
        iterations,
        errors: None,
        digits: None,
        bits: Some(53),
    })
}

/// Delete-one-group jackknife standard errors of `a_2 .. a_N`:
/// `sqrt((G-1)/G sum_g (a_(g) - mean)^2)`; `None` if a replica has no solution.
pub(super) fn jackknife_errors(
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
    let exact_eq = MomentEquations::<RBig>::from_tensor(tensor, state, Scheme::Linear, alpha)?;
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
    let float_eq = MomentEquations::<f64>::from_tensor(tensor, state, Scheme::Linear, alpha)?;
    let residual = max_norm(&float_eq.residual(&coefficients));
    Ok(Solution {
        alpha: alpha.clone(),
        status: Status::Converged,
        rational: Some(exact),
        derived: Some(derived),
        iterations: 0,
        residual: Some(residual),
        errors: Some(rounding_errors(&coefficients)),
        coefficients: Some(coefficients),
        digits: Some(F64_DIGITS),
        bits: None,
    })
}
