//! Continuation in alpha along the physical branch of the nonlinear equations, from
//! `alpha = 1` down, and each requested alpha solved from the branch point above it (its
//! printed row is finished in `row`).

mod branch;
pub mod fold;
mod row;

use crate::error::{Result, SolveError};
use crate::expansion::collision::CollisionTensor;
use crate::expansion::equations::{MomentEquations, Scheme, State};
use crate::params::{Restitution, to_f64};
use crate::solve::assessment::precision::Precision;
use crate::solve::assessment::{assess, relative_difference};
use crate::solve::assessment::{distance, norm};
use crate::solve::moments::solve_moments;
use crate::solve::newton::{MAX_ITERATIONS, NewtonOutcome, TOLERANCE, newton_to_floor};
use crate::solve::solution::{Solution, Status};
use branch::{AtAlpha, Branch, double_double_sign};
use dashu::rational::RBig;
use faer::fx128;
use rayon::prelude::*;

/// Continuation in alpha along the physical branch, from `alpha = 1` downwards.
#[derive(Clone, Debug)]
pub struct Continuation {
    /// Largest alpha step: the step doubles after each accepted one, up to this.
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
            max_step: RBig::from_parts(1.into(), 10u8.into()),
            min_step: RBig::from_parts(1.into(), 100_000u32.into()),
            tolerance: TOLERANCE,
            max_iters: MAX_ITERATIONS,
            precision: Precision::Double,
        }
    }
}

/// A point accepted on the branch.
#[derive(Clone)]
pub(super) struct BranchPoint {
    alpha: RBig,
    x: Vec<f64>,
    det_sign: f64,
    /// Newton's iterations to reach it.
    iterations: u64,
}

/// The result of one predicted Newton step along the branch.
enum Step {
    /// Accepted.
    Accepted(BranchPoint),
    /// Rejected, and why.
    Rejected(String),
}

impl Continuation {
    /// One step from `current` (and `previous`, for the secant predictor) to the alpha of
    /// `next`: Newton in `f64` from the prediction (polished in double-double where `f64`
    /// stalls), accepted where it converged near the prediction with the Jacobian
    /// determinant's sign unchanged.
    fn step(
        &self,
        branch: &Branch,
        current: &BranchPoint,
        previous: Option<&BranchPoint>,
        next: &AtAlpha,
    ) -> Result<Step> {
        let alpha = next.alpha.value();
        let equations = branch.equations(next)?;
        let guess = predict(current, previous, alpha);
        let mut outcome = newton_to_floor(
            &equations,
            guess.clone(),
            self.tolerance,
            1e-11,
            self.max_iters,
        );
        let mut sign = None;
        if !outcome.converged() {
            // the f64 residual's rounding floor can lie above the tolerance at high order, or
            // f64 Newton fail altogether (N >= 35): Newton in double-double from where f64
            // stalled (or from the prediction), accepted only near its start (never a jump to
            // another root), its determinant's sign taken in double-double too
            let start = if outcome.residual < STALL_RESIDUAL {
                outcome.x
            } else {
                guess.clone()
            };
            let dd = branch.double_double(next)?;
            outcome = double_double_newton(&dd, &next.alpha, start);
            if outcome.converged() {
                sign = double_double_sign(&dd, &outcome.x);
            }
        }
        if let Some(failure) = outcome.failure {
            return Ok(Step::Rejected(failure));
        }
        // Newton near the secant prediction: long steps only where the branch is nearly
        // straight, and never far enough to reach another root
        if previous.is_some()
            && distance(&outcome.x, &guess)
                > PREDICTION_REACH * norm(&outcome.x).max(norm(&current.x))
        {
            return Ok(Step::Rejected(
                "Newton's root lay far from the predicted one".to_string(),
            ));
        }
        let sign = match sign {
            Some(sign) => sign,
            None => branch.determinant_sign(&equations, next, &outcome.x)?,
        };
        if sign != current.det_sign {
            return Ok(Step::Rejected(
                "the Jacobian's determinant changed sign".to_string(),
            ));
        }
        Ok(Step::Accepted(BranchPoint {
            alpha: alpha.clone(),
            x: outcome.x,
            det_sign: sign,
            iterations: outcome.iterations,
        }))
    }

    /// Follow the physical branch of the nonlinear equations and return the solutions at
    /// `alphas` (in the order given).
    ///
    /// The branch is followed on steps of its own, from `alpha = 1` down: each doubled after
    /// an accepted step up to [`Continuation::max_step`], halved after a rejected one, and
    /// independent of the alphas asked for. Each requested alpha is then solved from the
    /// branch point just above it (the secant through the two above predicting it), so that a
    /// row is the same, bit for bit, whichever other alphas are solved with it; where that one
    /// step is rejected, it is taken in halves.
    pub fn follow(
        &self,
        tensor: &CollisionTensor,
        state: State,
        alphas: &[Restitution],
    ) -> Result<Vec<Solution>> {
        self.follow_reporting(tensor, state, alphas, &|_, _| {})
    }

    /// [`Continuation::follow`], calling `row_done(i, row)` as the row of `alphas[i]` is
    /// finished (from the thread that finished it, in any order): for progress and for rows
    /// printed as they come.
    pub fn follow_reporting(
        &self,
        tensor: &CollisionTensor,
        state: State,
        alphas: &[Restitution],
        row_done: &(dyn Fn(usize, &Solution) + Sync),
    ) -> Result<Vec<Solution>> {
        let branch = Branch::new(tensor, state);
        let unknowns = tensor.truncation().unknowns();
        let elastic = branch.at(Restitution::elastic());
        let origin = vec![0.0; unknowns];
        let det_sign = branch.determinant_sign(&branch.equations(&elastic)?, &elastic, &origin)?;
        if det_sign == 0.0 || det_sign.is_nan() {
            // d = 1: elastic rods only exchange velocities, every distribution is stationary and
            // the Jacobian at (alpha = 1, a = 0) is singular — there is no branch to start from.
            // Solve each alpha by Newton from its own linear solution instead.
            return alphas
                .iter()
                .enumerate()
                .map(|(i, a)| {
                    let moments = tensor.at::<f64>(a);
                    let s = solve_moments(&moments, tensor.dim(), state, Scheme::Nonlinear, a)?;
                    let row = match &s.coefficients {
                        Some(x) => self.finish(&branch, &branch.at(a.clone()), x, s.iterations)?,
                        None => s,
                    };
                    row_done(i, &row);
                    Ok(row)
                })
                .collect();
        }
        // the branch points, from alpha = 1 down to the lowest alpha asked for, or to where
        // the branch is lost (and whether it ends in a located fold)
        let mut points = vec![BranchPoint {
            alpha: RBig::ONE,
            det_sign,
            x: origin,
            iterations: 0,
        }];
        let mut lost: Option<Status> = None;
        let mut step = self.max_step.clone();
        let lowest = alphas.iter().map(Restitution::value).min();
        while let Some(lowest) = lowest {
            let current = &points[points.len() - 1];
            if lost.is_some() || &current.alpha <= lowest {
                break;
            }
            let h = if current.alpha < step {
                current.alpha.clone()
            } else {
                step.clone()
            };
            let next = branch.at(Restitution::new(&current.alpha - &h)?);
            let previous = points.len().checked_sub(2).map(|k| &points[k]);
            match self.step(&branch, current, previous, &next)? {
                Step::Accepted(point) => {
                    points.push(point);
                    if h == step && step < self.max_step {
                        step = &step * RBig::from(2);
                    }
                }
                Step::Rejected(why) => {
                    step = &h / RBig::from(2);
                    if step < self.min_step {
                        lost = Some(self.branch_end(tensor, state, current, &why)?);
                    }
                }
            }
        }
        // each requested alpha solved from the branch point just above it and its row
        // finished (polished, refined, assessed), in parallel: each depends on its branch
        // points alone
        let mut rows: Vec<Result<Solution>> = alphas
            .par_iter()
            .enumerate()
            .map(|(i, target)| {
                let row = self.row_from(&branch, &points, lost.as_ref(), target);
                if let Ok(row) = &row {
                    row_done(i, row);
                }
                row
            })
            .collect();
        // the first failure in the order the alphas lie on the branch, from alpha = 1 down
        let mut order: Vec<usize> = (0..alphas.len()).collect();
        order.sort_by(|&i, &j| alphas[j].cmp(&alphas[i]));
        if let Some(first) = order.into_iter().find(|&i| rows[i].is_err()) {
            rows.swap_remove(first)?;
        }
        rows.into_iter().collect()
    }

    /// The row at `target` from the branch `points` (from alpha = 1 down; `lost`: where and
    /// how the branch ended above the lowest alpha asked for, if it did): the point itself
    /// where one lies at `target`, else [`Continuation::solve_from`] the point just above it,
    /// then [`Continuation::finish`]; below a lost branch the status that says so.
    fn row_from(
        &self,
        branch: &Branch,
        points: &[BranchPoint],
        lost: Option<&Status>,
        target: &Restitution,
    ) -> Result<Solution> {
        let newest = points.len() - 1;
        // the first point at or below the target: the branch reached it before any loss
        let (above, solved, lost) = match points.iter().position(|p| &p.alpha <= target.value()) {
            Some(k) if &points[k].alpha == target.value() => (
                k,
                Some(Ok((points[k].x.clone(), points[k].iterations))),
                None,
            ),
            Some(k) => (k - 1, None, None),
            // the branch exists down to its fold: the alphas between the last point followed
            // and the fold are solved from that point
            None => match lost {
                Some(Status::BranchLost { at }) if target.to_f64() >= *at => (newest, None, lost),
                Some(status) => (newest, Some(Err(beyond_reach(status, target))), lost),
                None => {
                    return Err(SolveError::MissingRow {
                        alpha: target.to_f64(),
                    }
                    .into());
                }
            },
        };
        let at = branch.at(target.clone());
        let solved = match solved {
            Some(solved) => solved,
            None => {
                let before = above.checked_sub(1).map(|k| &points[k]);
                self.solve_from(branch, &points[above], before, &at)?
                    .map_err(|reason| match lost {
                        Some(status) => beyond_reach(status, target),
                        None => Status::NotConverged { reason },
                    })
            }
        };
        match solved {
            Ok((x, iterations)) => self.finish(branch, &at, &x, iterations),
            Err(status) => Ok(Solution::failed(target, status, 0)),
        }
    }

    /// The solution at the alpha of `target` from the branch point `above` it (and the one
    /// `before` that, for the secant predictor): in one predicted step or, where that is
    /// rejected, in halves down to [`Continuation::min_step`]. Returns the coefficients and
    /// Newton's iterations, or why it failed.
    fn solve_from(
        &self,
        branch: &Branch,
        above: &BranchPoint,
        before: Option<&BranchPoint>,
        target: &AtAlpha,
    ) -> Result<std::result::Result<(Vec<f64>, u64), String>> {
        let (mut current, mut previous) = (above.clone(), before.cloned());
        let target_alpha = target.alpha.value();
        let mut h = &current.alpha - target_alpha;
        loop {
            let next = &current.alpha - &h;
            let between;
            let next = if &next == target_alpha {
                target
            } else {
                between = branch.at(Restitution::new(next)?);
                &between
            };
            match self.step(branch, &current, previous.as_ref(), next)? {
                Step::Accepted(point) => {
                    if &point.alpha == target_alpha {
                        return Ok(Ok((point.x, point.iterations)));
                    }
                    previous = Some(std::mem::replace(&mut current, point));
                    let gap = &current.alpha - target_alpha;
                    if gap < h {
                        h = gap;
                    }
                }
                Step::Rejected(why) => {
                    h = &h / RBig::from(2);
                    if h < self.min_step {
                        return Ok(Err(format!(
                            "the step from the branch point at alpha = {} to here failed ({why})",
                            to_f64(&above.alpha)
                        )));
                    }
                }
            }
        }
    }

    /// Where the branch ends, below `last` (the last point followed): a fold where Newton on
    /// the extended system (in double-double) locates one within 0.05 below it — the same fold
    /// for every alpha grid; otherwise the continuation failed (a sign change of an `f64`
    /// determinant or a small `f64` singular value is no evidence at high order, where the
    /// Jacobian's condition passes 1e16).
    fn branch_end(
        &self,
        tensor: &CollisionTensor,
        state: State,
        last: &BranchPoint,
        why: &str,
    ) -> Result<Status> {
        let at = to_f64(&last.alpha);
        let located = crate::solve::continuation::fold::moore_spence(tensor, state, at, &last.x)?
            .map(|f| f.alpha)
            .filter(|a| *a <= at + 1e-9 && *a >= at - 0.05);
        Ok(match located {
            Some(fold) => Status::BranchLost { at: fold },
            None => Status::NotConverged {
                reason: format!(
                    "the continuation stopped below alpha = {at} ({why}) with no fold located within 0.05 below it"
                ),
            },
        })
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
    match assess(equations, alpha, &guess, 106, true, None) {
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

/// Correct digits at which [`double_double_newton`] counts as converged.
pub(super) const DOUBLE_DOUBLE_NEWTON_DIGITS: f64 = 8.0;

/// How far Newton's root may lie from the secant prediction, relative to the size of the
/// solution (more says the step was too long for the branch's curvature).
pub(super) const PREDICTION_REACH: f64 = 0.25;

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
