//! How many digits a row has: each coefficient's error bar from a Newton correction in a
//! wider arithmetic and the residual's rounding, the fewest digits over the coefficients, and
//! the adaptive choice of that arithmetic.

pub mod precision;
pub mod verdict;

use crate::error::{Result, SolveError, SonineError};
use crate::expansion::equations::MomentEquations;
use crate::numeric::dense::Lu;
use crate::numeric::scalar::Scalar;
use crate::params::Restitution;
use crate::solve::assessment::precision::{ADAPTIVE_DIGITS, MAX_BITS};
use crate::solve::solution::{F64_DIGITS, Solution, Status};

/// A solution checked (and, in double-double, refined) on the exact tensor.
pub(super) struct Assessed {
    pub(super) x: Vec<f64>,
    pub(super) errors: Vec<f64>,
    pub(super) digits: f64,
    pub(super) iterations: u64,
    /// The digits that the bound on the equations' own errors (`entry_errors` of [`assess`])
    /// cost: `digits` without it, less `digits`.
    pub(super) entry_cost: f64,
}

pub(super) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Euclidean distance `|x - y|`.
pub(super) fn distance(x: &[f64], y: &[f64]) -> f64 {
    x.iter()
        .zip(y)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        .sqrt()
}

/// Norm-wise relative difference `|x - y| / |y|` (`|x - y|` if `y = 0`).
pub fn relative_difference(x: &[f64], y: &[f64]) -> f64 {
    let scale = norm(y);
    if scale == 0.0 {
        distance(x, y)
    } else {
        distance(x, y) / scale
    }
}

/// The size of a solution against which its errors are judged: `max(max_k |a_k|,
/// 1e-4 (1 - alpha))` (the floor is the scale of `a_2` near its zero crossing, far below any
/// solution elsewhere).
pub(super) fn solution_size(x: &[f64], alpha: &Restitution) -> f64 {
    x.iter()
        .fold(1e-4 * (1.0 - alpha.to_f64()), |m, v| m.max(v.abs()))
}

/// `Some(row without coefficients, Status::Unresolved)` if the largest error bar of
/// `solution` exceeds a tenth of the size of the solution (or there is none).
pub(super) fn unresolved(solution: &Solution, alpha: &Restitution) -> Option<Solution> {
    let (x, errors) = (solution.coefficients.as_ref()?, solution.errors.as_ref());
    let largest = errors.map_or(f64::INFINITY, |e| e.iter().fold(0.0f64, |m, v| m.max(*v)));
    let digits = solution.digits.unwrap_or(0.0);
    // a NaN bar is not resolved either
    let resolved = largest <= 0.1 * solution_size(x, alpha);
    (!resolved).then(|| Solution {
        digits: Some(digits),
        ..Solution::failed(alpha, Status::Unresolved { digits }, solution.iterations)
    })
}

/// Half an ulp of each `f64`: the error of a correctly rounded value.
pub(super) fn rounding_errors(x: &[f64]) -> Vec<f64> {
    x.iter().map(|v| v.abs() * f64::EPSILON / 2.0).collect()
}

/// The fewest correct significant digits over coefficients `x` with error bars `errors`:
/// `min_k -log10(errors_k / |x_k| + 2^-53)` in `[0, F64_DIGITS]` (a coefficient that is exactly
/// zero with a zero error has all its digits).
pub(super) fn fewest_digits(errors: &[f64], x: &[f64]) -> f64 {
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
pub(super) fn adaptive(at: impl Fn(usize) -> Result<Assessed>) -> Result<(Assessed, usize)> {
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
pub(super) const DOUBLE_DOUBLE_DIGITS: f64 = 32.0;

/// Check `x` against the equations `eq` at `alpha` (the exact tensor evaluated in `T`, a
/// `bits`-bit arithmetic): with `refine` first refine it by Newton in `T`; then bound the error
/// of each coefficient by the Newton correction `δ = -J^{-1} R` at the final point and the
/// rounding of the residual it is computed from: `errors_k = 2 |δ_k| + sum_j |J^{-1}|_{kj}
/// ρ_j` with `ρ_j = 2^{5-bits}` times the size of the terms summed into `R_j`
/// ([`MomentEquations::residual_terms`]), plus the rounding of the printed `f64`. At the
/// rounding floor (condition times `2^-bits` near one) the correction is itself mostly rounding,
/// and the second term is what keeps the bar honest. Where the equations' entries are not the
/// exact ones rounded but carry errors of their own, `entry_errors` holds equations whose
/// entries are bounds on those errors, and `ρ_j` gains their terms at the final point.
pub(super) fn assess<T: Scalar>(
    eq: &MomentEquations<T>,
    alpha: &Restitution,
    x: &[f64],
    bits: usize,
    refine: bool,
    entry_errors: Option<&MomentEquations<f64>>,
) -> Result<Assessed> {
    let mut xd: Vec<T> = x.iter().map(|v| T::from_double(*v)).collect();
    let singular = || {
        SonineError::from(SolveError::SingularJacobian {
            alpha: alpha.to_f64(),
            bits,
        })
    };
    let step = |xd: &[T]| -> Result<(Vec<T>, Lu<T>)> {
        let (residual, jacobian) = eq.residual_and_jacobian(xd);
        let lu = Lu::factor(jacobian).ok_or_else(singular)?;
        let rhs: Vec<T> = residual.into_iter().map(|v| -v).collect();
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
                return Err(SolveError::NewtonDiverged {
                    alpha: alpha.to_f64(),
                    bits,
                    iterations,
                }
                .into());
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
    // the rounding of the residual, and the bound on the entries' errors, carried through
    // |J^{-1}|
    let rounding: Vec<f64> = eq
        .residual_terms(&xd)
        .iter()
        .map(|t| 32.0 * epsilon * t)
        .collect();
    let n = xd.len();
    let entries: Vec<f64> = match entry_errors {
        Some(bounds) => bounds.residual_terms(&out),
        None => vec![0.0; n],
    };
    let (mut floor, mut entry_floor) = (vec![0.0f64; n], vec![0.0f64; n]);
    let inverse = lu.inverse();
    for (j, (rho, e)) in rounding.iter().zip(&entries).enumerate() {
        for ((f, g), row) in floor.iter_mut().zip(&mut entry_floor).zip(&inverse) {
            *f += row[j].magnitude() * rho;
            *g += row[j].magnitude() * e;
        }
    }
    // the printed f64 differs from xd by its rounding; xd from the root by about δ
    let without_entries: Vec<f64> = delta
        .iter()
        .zip(&floor)
        .map(|(d, f)| 2.0 * d.magnitude() + f)
        .collect();
    let newton: Vec<f64> = without_entries
        .iter()
        .zip(&entry_floor)
        .map(|(w, g)| w + g)
        .collect();
    let errors: Vec<f64> = newton
        .iter()
        .zip(xd.iter().zip(&out))
        .map(|(n, (full, printed))| n + (full.clone() - T::from_double(*printed)).magnitude())
        .collect();
    let digits = fewest_digits(&newton, &out);
    Ok(Assessed {
        // the rounding to f64 is the floor `fewest_digits` adds itself
        digits,
        entry_cost: fewest_digits(&without_entries, &out) - digits,
        errors,
        x: out,
        iterations,
    })
}
