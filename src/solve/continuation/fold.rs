//! Folds of the physical branch of the nonlinear moment equations, located exactly.
//!
//! At a fold `(a*, alpha*)` the branch `F(a, alpha) = 0` turns back: the Jacobian
//! `J = dF/da` is singular there, with a null vector `v`. Newton on the extended system of
//! Moore and Spence,
//!
//! $$ F(a, \alpha) = 0, \qquad J(a, \alpha)\, v = 0, \qquad \ell^T v = 1, $$
//!
//! (`2n + 1` equations in `a`, `v`, `alpha`) converges quadratically to it from a nearby
//! branch point, whatever alpha grid the continuation that got there used. The second
//! derivatives it needs are central differences, exact for the quadratic `J(a)` (the
//! equations are cubic in `a`); the alpha derivatives are central differences of the exact
//! tensor evaluated at `alpha ± h`: they only shape the Newton steps, never the residual, so
//! the fold is as accurate as `F` and `J v` evaluate (in double-double: far below the 1e-10
//! in alpha the fold table prints).

use crate::error::Result;
use crate::expansion::collision::CollisionTensor;
use crate::expansion::equations::{MomentEquations, Scheme, State};
use crate::numeric::dense::solve_dense;
use crate::numeric::scalar::Scalar;
use crate::params::Restitution;
use dashu::rational::RBig;
use faer::{Mat, fx128};

/// A located fold.
#[derive(Clone, Debug, PartialEq)]
pub struct Fold {
    /// The fold's alpha.
    pub alpha: f64,
    /// `a_2 .. a_N` at the fold.
    pub x: Vec<f64>,
    /// Newton iterations on the extended system.
    pub iterations: usize,
    /// Max-norm of the extended system's residual at the fold.
    pub residual: f64,
}

fn equations<T: Scalar>(
    tensor: &CollisionTensor,
    state: State,
    alpha: f64,
) -> Result<MomentEquations<T>> {
    MomentEquations::<T>::from_tensor(
        tensor,
        state,
        Scheme::Nonlinear,
        &Restitution::from_f64(alpha.clamp(0.0, 1.0))?,
    )
}

fn dot<T: Scalar>(a: &[T], b: &[T]) -> T {
    a.iter()
        .zip(b)
        .fold(T::zero(), |acc, (x, y)| acc + x.clone() * y.clone())
}

/// `(a - b) / h` per entry.
fn difference<T: Scalar>(a: &[T], b: &[T], h: f64) -> Vec<T> {
    let h = T::from_rational(&RBig::try_from(h).unwrap_or(RBig::ONE));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x.clone() - y.clone()) / h.clone())
        .collect()
}

/// The fold nearest the branch point `(x0, alpha0)` by Newton on the extended system, or
/// `None` if Newton does not converge there (or lands outside `[0, 1]`). The residuals and
/// steps are in double-double (the `f64` rounding floor of `F` at `N >= 23` lies above the
/// accuracy a fold needs); alpha itself is an `f64`, which resolves the fold to `1e-16`.
pub fn moore_spence(
    tensor: &CollisionTensor,
    state: State,
    alpha0: f64,
    x0: &[f64],
) -> Result<Option<Fold>> {
    type T = fx128;
    let n = x0.len();
    // start: the right singular vector of the smallest singular value
    let j0 = equations::<f64>(tensor, state, alpha0)?.jacobian(x0);
    let svd = Mat::from_fn(n, n, |i, k| j0[i][k]).svd().map_err(|_| {
        crate::error::SolveError::SvdNotConverged {
            alpha: alpha0,
            size: n,
        }
    })?;
    let v_mat = svd.V();
    let lift = |v: f64| T::from_f64(v);
    let mut v: Vec<T> = (0..n).map(|i| lift(v_mat[(i, n - 1)])).collect();
    let l = v.clone();
    let mut x: Vec<T> = x0.iter().map(|v| lift(*v)).collect();
    let mut alpha = alpha0;
    let h_alpha = 1.0 / 65536.0;
    let mut last_step = f64::INFINITY;
    for iteration in 0..40 {
        let eq = equations::<T>(tensor, state, alpha)?;
        let f = eq.residual(&x);
        let j = eq.jacobian(&x);
        let jv = T::mat_vec(&j, &v);
        let lv = dot(&l, &v) - lift(1.0);
        let residual = f
            .iter()
            .chain(&jv)
            .chain(std::iter::once(&lv))
            .fold(0.0f64, |m, r| m.max(r.magnitude()));
        if !residual.is_finite() {
            return Ok(None);
        }
        // converged: alpha no longer moving by more than a few of its f64 ulps (the residual
        // then sits on the floor `|dF/dalpha| ulp(alpha)` of an f64 alpha), or the residual far
        // below any such floor
        if (residual < 1e-9 && last_step < 1e-14) || residual < 1e-24 {
            return Ok(Some(Fold {
                alpha,
                x: x.iter().map(Scalar::to_f64).collect(),
                iterations: iteration,
                residual,
            }));
        }
        let (up, down) = (
            equations::<T>(tensor, state, alpha + h_alpha)?,
            equations::<T>(tensor, state, alpha - h_alpha)?,
        );
        let f_alpha = difference(&up.residual(&x), &down.residual(&x), 2.0 * h_alpha);
        let jv_alpha = difference(
            &T::mat_vec(&up.jacobian(&x), &v),
            &T::mat_vec(&down.jacobian(&x), &v),
            2.0 * h_alpha,
        );
        // d(J v)/da_k, exact by central differences for the quadratic J(a)
        let h = 1.0 / 1024.0;
        let djv: Vec<Vec<T>> = (0..n)
            .map(|k| {
                let mut plus = x.clone();
                let mut minus = x.clone();
                plus[k] += lift(h);
                minus[k] -= lift(h);
                difference(
                    &T::mat_vec(&eq.jacobian(&plus), &v),
                    &T::mat_vec(&eq.jacobian(&minus), &v),
                    2.0 * h,
                )
            })
            .collect();
        let size = 2 * n + 1;
        let big: Vec<Vec<T>> = (0..size)
            .map(|r| {
                (0..size)
                    .map(|c| match (r < n, r < 2 * n) {
                        // F rows
                        (true, _) if c < n => j[r][c],
                        (true, _) if c < 2 * n => T::ZERO,
                        (true, _) => f_alpha[r],
                        // J v rows
                        (false, true) if c < n => djv[c][r - n],
                        (false, true) if c < 2 * n => j[r - n][c - n],
                        (false, true) => jv_alpha[r - n],
                        // normalization
                        (false, false) if (n..2 * n).contains(&c) => l[c - n],
                        (false, false) => T::ZERO,
                    })
                    .collect()
            })
            .collect();
        let rhs: Vec<T> = f
            .iter()
            .chain(&jv)
            .chain(std::iter::once(&lv))
            .map(|r| -*r)
            .collect();
        let Some(step) = solve_dense(big, rhs) else {
            return Ok(None);
        };
        if step.iter().any(|s| !s.magnitude().is_finite()) {
            return Ok(None);
        }
        for k in 0..n {
            x[k] += step[k];
            v[k] += step[n + k];
        }
        let d_alpha = step[2 * n].to_f64();
        alpha += d_alpha;
        last_step = d_alpha.abs();
        if !(0.0..=1.0).contains(&alpha) {
            return Ok(None);
        }
    }
    Ok(None)
}
