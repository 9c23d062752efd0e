//! Continuation in alpha along the physical branch of the nonlinear equations, from
//! `alpha = 1` down, and the row of each requested alpha.

use super::*;
use crate::error::{Result, SolveError};
use crate::expansion::collision::{CollisionMoments, CollisionTensor};
use crate::expansion::derived::Derived;
use crate::expansion::equations::{MomentEquations, RightHandSides, Scheme, State};
use crate::numeric::dense::Lu;
use crate::numeric::wide::{self, Wide};
use crate::params::{Restitution, to_f64};
use dashu::rational::RBig;
use faer::fx128;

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
            rational: None,
            iterations: iterations + assessed.iterations,
            errors: Some(assessed.errors),
            digits: Some(assessed.digits),
            bits: Some(bits),
        };
        Ok(unresolved(&solution, alpha).unwrap_or(solution))
    }
}

/// The tensor and the right-hand sides of one continuation, shared by all its steps.
pub(super) struct Branch<'a> {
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
pub(super) const F64_SIGN_PIVOTS: f64 = 1e-8;

/// The `f64` moments whose entries are the leading parts of double-double moments converted
/// from exact rationals (the correctly rounded entries).
pub(super) fn leading_parts(moments: &CollisionMoments<fx128>) -> CollisionMoments<f64> {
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
pub(super) struct BranchPoint {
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
                if !outcome.converged() {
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
                    if outcome.converged() {
                        sign = double_double_sign(&dd, &outcome.x);
                    }
                }
                let sign = match sign {
                    Some(sign) => sign,
                    None => branch.determinant_sign(&equations, &next, &outcome.x)?,
                };
                if outcome.converged() && sign == current.det_sign {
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
                        let why = match &outcome.failure {
                            Some(failure) => failure.clone(),
                            None => "the Jacobian's determinant changed sign".to_string(),
                        };
                        // a fold is claimed only where it is located: by Newton on the
                        // extended system (in double-double), within 0.05 below the last
                        // point followed — the same fold for every alpha grid; otherwise the
                        // continuation failed (a sign change of an f64 determinant or a small
                        // f64 singular value is no evidence at high order, where the
                        // Jacobian's condition passes 1e16)
                        let last = to_f64(&current.alpha);
                        let located =
                            crate::solve::fold::moore_spence(tensor, state, last, &current.x)?
                                .map(|f| f.alpha)
                                .filter(|a| *a <= last + 1e-9 && *a >= last - 0.05);
                        lost = Some(match located {
                            Some(at) => Status::BranchLost { at },
                            None => Status::NotConverged {
                                reason: format!(
                                    "the continuation stopped below alpha = {last} ({why}) with no fold located within 0.05 below it"
                                ),
                            },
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
            .map(|s| {
                s.ok_or_else(|| SolveError::Numerical("continuation skipped a point".into()).into())
            })
            .collect()
    }
}

/// Newton in double-double on the exact equations at `alpha` from `guess`: converged when the
/// last correction has left at least [`DOUBLE_DOUBLE_NEWTON_DIGITS`] digits in every
/// coefficient and the root is within [`DOUBLE_DOUBLE_NEWTON_REACH`] (relative) of `guess`.
pub(super) fn double_double_newton(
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
                iterations: row.iterations,
                residual: 0.0,
                x: row.x,
                failure: None,
            }
        }
        outcome => NewtonOutcome {
            x: guess,
            iterations: 0,
            residual: f64::INFINITY,
            failure: Some(match outcome {
                Ok(row) if row.digits < DOUBLE_DOUBLE_NEWTON_DIGITS => format!(
                    "double-double Newton left {:.1} digits (needs {DOUBLE_DOUBLE_NEWTON_DIGITS})",
                    row.digits
                ),
                Ok(_) => "double-double Newton went to another root".to_string(),
                Err(error) => error.to_string(),
            }),
        },
    }
}

/// The largest scaled residual at which a stalled f64 Newton step is polished in
/// double-double.
pub(super) const STALL_RESIDUAL: f64 = 1e-8;

/// How far (relative) [`double_double_newton`] may move from its start: about the secant
/// predictor's error at the largest step, far below the distance to any other root.
pub(super) const DOUBLE_DOUBLE_NEWTON_REACH: f64 = 1e-3;

/// The sign of the Jacobian's determinant at `x` in double-double (`None` if singular).
pub(super) fn double_double_sign(equations: &MomentEquations<fx128>, x: &[f64]) -> Option<f64> {
    let x: Vec<fx128> = x.iter().map(|v| fx128::from_f64(*v)).collect();
    Lu::factor(equations.jacobian(&x)).map(|lu| lu.determinant_sign())
}

/// Correct digits at which [`double_double_newton`] counts as converged.
pub(super) const DOUBLE_DOUBLE_NEWTON_DIGITS: f64 = 8.0;

/// Secant predictor from the last two branch points (the last point alone at the start).
pub(super) fn predict(
    current: &BranchPoint,
    previous: Option<&BranchPoint>,
    alpha: &RBig,
) -> Vec<f64> {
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
pub(super) fn beyond_reach(status: &Status, target: &Restitution) -> Status {
    match status {
        Status::BranchLost { at } if target.to_f64() >= *at => Status::NotConverged {
            reason: format!(
                "the branch exists here (its fold is at alpha = {at:.10}) but the continuation did not follow it this far"
            ),
        },
        other => other.clone(),
    }
}
