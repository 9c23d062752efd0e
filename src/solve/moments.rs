//! Solving from collision moments given in `f64` (quadrature, Monte Carlo), with jackknife
//! errors, and the linear scheme exactly from the exact tensor.

use crate::error::Result;
use crate::expansion::collision::{CollisionMoments, CollisionTensor};
use crate::expansion::derived::Derived;
use crate::expansion::equations::{MomentEquations, Scheme, State};
use crate::numeric::dense::solve_dense;
use crate::numeric::scalar::Scalar;
use crate::params::{Dimension, Restitution, Truncation, to_f64};
use crate::solve::assessment::{assess, rounding_errors, unresolved};
use crate::solve::newton::{MAX_ITERATIONS, TOLERANCE, max_norm, newton, to_mat};
use crate::solve::solution::{F64_DIGITS, Solution, Status};
use dashu::rational::RBig;
use faer::linalg::solvers::Solve;
use faer::{Mat, fx128};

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

/// The widening of a jackknife error over [`GROUPS`] groups: its `GROUPS - 1` degrees of
/// freedom make `value / error` a Student t rather than a normal variable (15 of them: 66.7 %
/// within one error, 93.6 % within two, against 68.3 % and 95.4 %); widened by 1.06, the
/// intervals hold 69.4 %, 94.9 % and 99.4 % within one, two and three errors, each within
/// 1.5 % of the normal's.
///
/// [`GROUPS`]: crate::method::montecarlo::GROUPS
pub(crate) const JACKKNIFE_WIDENING: f64 = 1.06;

/// A Monte Carlo solution with the delete-one-group jackknife: the bias-corrected
/// coefficients `g a - (g - 1) mean_i a_(-i)` (the solve is nonlinear in the noisy moments,
/// biased at `O(1 / samples)`: +0.2 to +0.34 standard errors in `a_2` without it) and their
/// errors, `sqrt((g - 1)/g sum_i (a_(-i) - mean)^2)` widened by [`JACKKNIFE_WIDENING`].
pub(super) struct Jackknife {
    pub(super) corrected: Vec<f64>,
    pub(super) errors: Vec<f64>,
}

/// The jackknife of the solution `full` from the delete-one-group moments `replicas`; `None`
/// where a group's solve fails or there are fewer than two.
pub(super) fn jackknife(
    replicas: &[CollisionMoments<f64>],
    full: &[f64],
    dim: &Dimension,
    state: State,
    scheme: Scheme,
    alpha: &Restitution,
    start: Option<&[f64]>,
) -> Result<Option<Jackknife>> {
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
    let mean = |p: usize| values.iter().map(|a| a[p]).sum::<f64>() / g;
    Ok(Some(Jackknife {
        corrected: (0..full.len())
            .map(|p| g * full[p] - (g - 1.0) * mean(p))
            .collect(),
        errors: (0..full.len())
            .map(|p| {
                let m = mean(p);
                let variance =
                    (g - 1.0) / g * values.iter().map(|a| (a[p] - m).powi(2)).sum::<f64>();
                JACKKNIFE_WIDENING * variance.sqrt()
            })
            .collect(),
    }))
}

/// The longest alpha, in bits of its numerator and denominator together, that the linear
/// scheme at order `N` solves exactly: `max(16, 128 (12 / N)^2)`, so 128 bits (every `f64`
/// alpha, whose sign of `a_2` the paper's zero is bisected on) to N = 12, 46 at N = 20 and 16
/// (every decimal of four digits) from N = 35. The exact evaluation's numbers grow with
/// alpha's size times the polynomials' degree: at N = 20 an exact row took 0.13 s at 1/2,
/// 1.7 s at 1e-20 and 14 s at 1e-77; at N = 40, 2.2 s at 1/2, 38 s at 1 - 1e-12 and 161 s at
/// 1e-28.
pub fn exact_alpha_bits(truncation: Truncation) -> u64 {
    let n = truncation.order() as u64;
    (128 * 144 / (n * n)).max(16)
}

/// The size of `alpha`'s exact value: the bits of its numerator and of its denominator.
fn alpha_bits(alpha: &Restitution) -> u64 {
    use dashu::base::{BitTest, UnsignedAbs};
    let (num, den) = (alpha.value().numerator(), alpha.value().denominator());
    (num.unsigned_abs().bit_len() + den.bit_len()) as u64
}

/// The linear scheme at one alpha, `J(0) a = -R(0)`: exactly, by rational Gaussian elimination,
/// for an alpha of at most [`exact_alpha_bits`]; a longer alpha (`1e-400`, a 200-digit
/// decimal) in double-double, at a cost that does not depend on how alpha is written: the
/// tensor by Horner's rule at alpha's nearest double-double (with a bound on each entry's
/// error), the system solved and refined in double-double, and every error bar from that
/// assessment (the row's precision is then 106 bits, and it has no exact rational).
pub fn solve_linear(
    tensor: &CollisionTensor,
    state: State,
    alpha: &Restitution,
) -> Result<Solution> {
    if alpha_bits(alpha) > exact_alpha_bits(tensor.truncation()) {
        solve_linear_double_double(tensor, state, alpha)
    } else {
        solve_linear_exact(tensor, state, alpha)
    }
}

/// [`solve_linear`] exactly, by rational Gaussian elimination.
fn solve_linear_exact(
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

/// [`solve_linear`] for a long alpha, in double-double.
fn solve_linear_double_double(
    tensor: &CollisionTensor,
    state: State,
    alpha: &Restitution,
) -> Result<Solution> {
    let dim = tensor.dim();
    let equations =
        MomentEquations::<fx128>::new(&tensor.at_double_double(alpha), dim, state, Scheme::Linear)?;
    let (r0, j0) = equations.linearization();
    let rhs: Vec<fx128> = r0.into_iter().map(|r| -r).collect();
    let Some(x) = solve_dense(j0, rhs) else {
        return Ok(Solution::failed(alpha, Status::Singular, 0));
    };
    let x: Vec<f64> = x.iter().map(Scalar::to_f64).collect();
    let bounds = MomentEquations::<f64>::new(
        &tensor.horner_error_bounds(alpha),
        dim,
        state,
        Scheme::Linear,
    )?;
    let assessed = assess(&equations, alpha, &x, 106, true, Some(&bounds))?;
    let float_eq =
        MomentEquations::<f64>::new(&tensor.at_rounded(alpha), dim, state, Scheme::Linear)?;
    let solution = Solution {
        alpha: alpha.clone(),
        status: Status::Converged,
        rational: None,
        derived: Some(Derived::of(&float_eq, &assessed.x, dim, alpha)),
        iterations: assessed.iterations,
        residual: Some(max_norm(&float_eq.residual(&assessed.x))),
        errors: Some(assessed.errors),
        digits: Some(assessed.digits),
        coefficients: Some(assessed.x),
        bits: Some(106),
    };
    Ok(unresolved(&solution, alpha).unwrap_or(solution))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expansion::collision::Scope;

    /// A long alpha takes the double-double route, whose every coefficient lies within its
    /// error bar of the exact solution (the exact route, forced here at an alpha it would not
    /// take on its own: 399 bits at N = 8, where it takes 288), with the row's precision 106.
    #[test]
    fn a_long_alpha_is_solved_in_double_double_within_its_bars() {
        let dim = Dimension::integer(3).unwrap();
        let truncation = Truncation::new(8).unwrap();
        let tensor = CollisionTensor::build(&dim, truncation, Scope::Linear);
        let alpha =
            Restitution::parse("0.123456789012345678901234567890123456789012345678901234567890")
                .unwrap();
        assert!(alpha_bits(&alpha) > exact_alpha_bits(truncation));
        for state in [State::Cooling, State::Heated] {
            let dd = solve_linear(&tensor, state, &alpha).unwrap();
            let exact = solve_linear_exact(&tensor, state, &alpha).unwrap();
            assert_eq!((dd.bits, exact.bits), (Some(106), None));
            assert!(dd.rational.is_none() && exact.rational.is_some());
            let (x, bars) = (dd.coefficients.unwrap(), dd.errors.unwrap());
            for ((a, e), b) in x.iter().zip(&bars).zip(exact.coefficients.unwrap()) {
                assert!((a - b).abs() <= *e, "{state:?}: {a} vs {b} ± {e}");
            }
            assert!(dd.digits.unwrap() >= 14.0, "{:?}", dd.digits);
        }
        // the alphas of the tables stay exact at every order, and every f64 alpha to N = 12
        for (alpha, order) in [
            (Restitution::parse("0.37").unwrap(), 40),
            (Restitution::parse("999999999999/1000000000000").unwrap(), 8),
            (Restitution::from_f64(0.6967466527348248).unwrap(), 12),
            (Restitution::from_f64(f64::MIN_POSITIVE.sqrt()).unwrap(), 4),
        ] {
            assert!(alpha_bits(&alpha) <= exact_alpha_bits(Truncation::new(order).unwrap()));
        }
    }
}
