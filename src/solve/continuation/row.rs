//! A printed row of the continuation: the branch point at a requested alpha polished in `f64`,
//! refined and assessed in double-double on the tensor by Horner's rule with a bound on its
//! error, or on the exact tensor rounded to double-double where that bound would cost digits,
//! or in a wider arithmetic where the adaptive precision asks for it.

use super::branch::{AtAlpha, Branch};
use crate::error::Result;
use crate::expansion::derived::Derived;
use crate::expansion::equations::{MomentEquations, Scheme};
use crate::numeric::float::wide::{self, Wide};
use crate::solve::assessment::{adaptive, assess, unresolved};
use crate::solve::continuation::Continuation;
use crate::solve::newton::max_norm;
use crate::solve::newton::newton_to_floor;
use crate::solve::solution::{Solution, Status};
use faer::fx128;

impl Continuation {
    /// The row for a converged `x` at `alpha`: taken on by `f64` Newton to its residual's
    /// rounding floor (the continuation's tolerance, 1e-13, left ill-conditioned rows up to five
    /// digits short of what `f64` holds: d = 2 HCS, N = 3, alpha = 0.99 had 8.9 digits, now
    /// 14.1), then assessed (and, in double-double or where the adaptive precision asks for it,
    /// refined) in double-double on the tensor evaluated by Horner with a bound on each entry's
    /// error, or, where that bound would cost the row more than [`HORNER_COST_DIGITS`] digits,
    /// on the exact tensor (near alpha = 1, where the entries' polynomials cancel). A row whose
    /// largest error bar exceeds a tenth of the size of the solution, `max(max_k |a_k|, 1e-4 (1
    /// - alpha))`, is [`Status::Unresolved`], without coefficients: judged on absolute errors
    /// against the size of the solution, so that a coefficient crossing zero (`a_2` near
    /// `1/sqrt 2`) is printed.
    pub(super) fn finish(
        &self,
        branch: &Branch,
        at: &AtAlpha,
        x: &[f64],
        iterations: u64,
    ) -> Result<Solution> {
        let alpha = &at.alpha;
        // the tensor by double-double Horner with a bound on each entry's error: its leading
        // parts the f64 equations, and the check in double-double where that bound costs the
        // assessment no digits ([`HORNER_COST_DIGITS`]); elsewhere the exact tensor rounded to
        // double-double (by triple-double Horner where its bound decides the rounding, else
        // evaluated exactly: the same numbers either way)
        let equations = MomentEquations::assemble(
            at.horner().map(|v| v.0),
            &branch.f64_sides,
            Scheme::Nonlinear,
        )?;
        let approximate = branch.double_double(at)?;
        let entry_errors = MomentEquations::assemble(
            branch.tensor.horner_error_bounds(alpha),
            &branch.f64_sides,
            Scheme::Nonlinear,
        )?;
        let exact = std::cell::OnceCell::new();
        let checked = || -> Result<&MomentEquations<fx128>> {
            if let Some(checked) = exact.get() {
                return Ok(checked);
            }
            let checked = MomentEquations::assemble(
                branch.tensor.at_nearest_double_double(alpha),
                &branch.double_double_sides,
                Scheme::Nonlinear,
            )?;
            Ok(exact.get_or_init(|| checked))
        };
        // the continuation's tolerance is the branch's; a printed row is taken on to the
        // rounding floor of the f64 residual (Newton until a step no longer halves it)
        let polished = newton_to_floor(&equations, x.to_vec(), 0.0, 1e-11, self.max_iters);
        let (x, iterations) = match polished.failure {
            None => (polished.x.as_slice(), iterations + polished.iterations),
            Some(_) => (x, iterations),
        };
        let at = |bits: usize| match bits {
            53 | 106 => {
                let refine = bits == 106;
                let row = assess(&approximate, alpha, x, 106, refine, Some(&entry_errors))?;
                if row.entry_cost <= HORNER_COST_DIGITS {
                    Ok(row)
                } else {
                    assess(checked()?, alpha, x, 106, refine, None)
                }
            }
            _ => wide::at_width(bits, || {
                let wide = MomentEquations::<Wide>::assemble(
                    branch.tensor.at(alpha),
                    &branch.sides.to(),
                    Scheme::Nonlinear,
                )?;
                assess(&wide, alpha, x, bits, true, None)
            }),
        };
        let (assessed, bits) = match self.precision.bits() {
            Some(bits) => (at(bits)?, bits),
            None => adaptive(at)?,
        };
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
            rational: None,
            iterations: iterations + assessed.iterations,
            errors: Some(assessed.errors),
            digits: Some(assessed.digits),
            bits: Some(bits),
        };
        Ok(unresolved(&solution, alpha).unwrap_or(solution))
    }
}

/// The digits a printed row's assessment may lose to the bound on double-double Horner's
/// error before the tensor is evaluated exactly there instead.
pub(super) const HORNER_COST_DIGITS: f64 = 0.05;
