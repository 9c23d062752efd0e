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
//! the fold is as accurate as `F` and `J v` evaluate (about 1e-12 in alpha here).

use crate::collision::CollisionTensor;
use crate::equations::{MomentEquations, Scheme, State};
use crate::error::Result;
use crate::params::Restitution;
use faer::Mat;
use faer::linalg::solvers::Solve;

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

fn equations(tensor: &CollisionTensor, state: State, alpha: f64) -> Result<MomentEquations<f64>> {
    MomentEquations::<f64>::exact(
        tensor,
        state,
        Scheme::Nonlinear,
        &Restitution::from_f64(alpha.clamp(0.0, 1.0))?,
    )
}

fn mat_vec(m: &[Vec<f64>], v: &[f64]) -> Vec<f64> {
    m.iter()
        .map(|row| row.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect()
}

/// The fold nearest the branch point `(x0, alpha0)` by Newton on the extended system, or
/// `None` if Newton does not converge there (or lands outside `[0, 1]`).
pub fn moore_spence(
    tensor: &CollisionTensor,
    state: State,
    alpha0: f64,
    x0: &[f64],
) -> Result<Option<Fold>> {
    let n = x0.len();
    // start: the right singular vector of the smallest singular value
    let j0 = equations(tensor, state, alpha0)?.jacobian(x0);
    let svd = Mat::from_fn(n, n, |i, k| j0[i][k])
        .svd()
        .map_err(|e| crate::error::SonineError::Newton(format!("SVD failed: {e:?}")))?;
    let v_mat = svd.V();
    let mut v: Vec<f64> = (0..n).map(|i| v_mat[(i, n - 1)]).collect();
    let l = v.clone();
    let (mut x, mut alpha) = (x0.to_vec(), alpha0);
    let h_alpha = 1e-5;
    let mut last_step = f64::INFINITY;
    for iteration in 0..40 {
        let eq = equations(tensor, state, alpha)?;
        let f = eq.residual(&x);
        let j = eq.jacobian(&x);
        let jv = mat_vec(&j, &v);
        let lv: f64 = l.iter().zip(&v).map(|(a, b)| a * b).sum::<f64>() - 1.0;
        let residual = f
            .iter()
            .chain(&jv)
            .chain(std::iter::once(&lv))
            .fold(0.0f64, |m, r| m.max(r.abs()));
        if !residual.is_finite() {
            return Ok(None);
        }
        // converged; or on the rounding floor of the residual (high orders), where the steps
        // have stopped moving alpha
        if residual < 1e-13 || (residual < 1e-10 && last_step < 1e-11) {
            return Ok(Some(Fold {
                alpha,
                x,
                iterations: iteration,
                residual,
            }));
        }
        let (up, down) = (
            equations(tensor, state, alpha + h_alpha)?,
            equations(tensor, state, alpha - h_alpha)?,
        );
        let f_alpha: Vec<f64> = up
            .residual(&x)
            .iter()
            .zip(down.residual(&x))
            .map(|(a, b)| (a - b) / (2.0 * h_alpha))
            .collect();
        let jv_alpha: Vec<f64> = mat_vec(&up.jacobian(&x), &v)
            .iter()
            .zip(mat_vec(&down.jacobian(&x), &v))
            .map(|(a, b)| (a - b) / (2.0 * h_alpha))
            .collect();
        // d(J v)/da_k, exact by central differences for the quadratic J(a)
        let h = 1e-3;
        let djv: Vec<Vec<f64>> = (0..n)
            .map(|k| {
                let mut plus = x.clone();
                let mut minus = x.clone();
                plus[k] += h;
                minus[k] -= h;
                mat_vec(&eq.jacobian(&plus), &v)
                    .iter()
                    .zip(mat_vec(&eq.jacobian(&minus), &v))
                    .map(|(a, b)| (a - b) / (2.0 * h))
                    .collect()
            })
            .collect();
        let size = 2 * n + 1;
        let big = Mat::from_fn(size, size, |r, c| match (r < n, r < 2 * n) {
            // F rows
            (true, _) => {
                if c < n {
                    j[r][c]
                } else if c < 2 * n {
                    0.0
                } else {
                    f_alpha[r]
                }
            }
            // J v rows
            (false, true) => {
                let i = r - n;
                if c < n {
                    djv[c][i]
                } else if c < 2 * n {
                    j[i][c - n]
                } else {
                    jv_alpha[i]
                }
            }
            // normalization
            (false, false) => {
                if (n..2 * n).contains(&c) {
                    l[c - n]
                } else {
                    0.0
                }
            }
        });
        let rhs = Mat::from_fn(size, 1, |r, _| {
            -(if r < n {
                f[r]
            } else if r < 2 * n {
                jv[r - n]
            } else {
                lv
            })
        });
        let step = big.partial_piv_lu().solve(&rhs);
        if (0..size).any(|i| !step[(i, 0)].is_finite()) {
            return Ok(None);
        }
        for k in 0..n {
            x[k] += step[(k, 0)];
            v[k] += step[(n + k, 0)];
        }
        alpha += step[(2 * n, 0)];
        last_step = step[(2 * n, 0)].abs();
        if !(0.0..=1.0).contains(&alpha) {
            return Ok(None);
        }
    }
    Ok(None)
}
