//! The collision integrand at one point of the collision frame, in any [`Real`]: what the
//! quadrature and Monte Carlo builders integrate.
//!
//! In the frame of [`crate::expansion::collision`] (`s = e_z`, `u = (x1 - x2)/sqrt 2`, `v = (x1 + x2)/sqrt 2`,
//! `P_i` the perpendicular squared speeds),
//!
//! ```text
//! M_{2q}[k][l] / K_d = -(1/2) E[ S_k(A) S_l(B) ((A*^q - A^q) + (B*^q - B^q)) ]
//! M_2[k][l] / (K_d (1 - alpha^2)) = (1/2) E[ S_k(A) S_l(B) u^2 ]
//! A = (v+u)^2/2 + P1,  A* = (v - alpha u)^2/2 + P1,  B = (v-u)^2/2 + P2,  B* = (v + alpha u)^2/2 + P2
//! ```
//!
//! with `E` over `u` (density `|u| e^{-u^2}`), `v` (`e^{-v^2}/sqrt pi`) and `P1`, `P2`
//! (Gamma(`(d-1)/2`)), all independent. The second line is the first at `q = 1` with the exact
//! factor `A* + B* - A - B = -(1 - alpha^2) u^2` divided out.

use crate::expansion::basis::SonineBasis;
use crate::numeric::float::real::{Real, from_rational};

/// Evaluates Sonine polynomials and collisional changes of `c^{2q}` at points. The
/// polynomials come from the Laguerre recurrence
/// `(k+1) S_{k+1} = (2k + 1 + β - x) S_k - (k + β) S_{k-1}`, `β = d/2 - 1` — `O(N)` per point
/// and free of the cancellation of the alternating monomial coefficients.
#[derive(Clone, Debug)]
pub(crate) struct CollisionIntegrand<R> {
    /// `(2k + 1 + β, k + β, 1/(k+1))` for `k = 0 .. N-1`.
    recurrence: Vec<(R, R, R)>,
    /// `1 + β = d/2`: `S_1(x) = d/2 - x`.
    half_d: R,
    order: usize,
    alpha: R,
}

/// One particle's values at a point: `S_k(A)` for every position and `A*^q - A^q`, `q = 1..N`.
#[derive(Clone, Debug, Default)]
pub(crate) struct ParticleValues<R> {
    /// `S_{k_i}(A)`.
    pub sonine: Vec<R>,
    /// `A*^q - A^q` at index `q - 1`.
    pub change: Vec<R>,
}

impl<R: Real> CollisionIntegrand<R> {
    /// For the basis of a truncation and one alpha.
    pub(crate) fn new(basis: &SonineBasis, alpha: &dashu::rational::RBig) -> Self {
        use dashu::rational::RBig;
        let order = basis.order();
        let beta = basis.dim().value() / RBig::from(2) - RBig::ONE;
        let recurrence = (0..order)
            .map(|k| {
                let kk = RBig::from(k);
                (
                    from_rational(&(RBig::from(2 * k + 1) + &beta)),
                    from_rational(&(&kk + &beta)),
                    from_rational(&(RBig::ONE / (kk + RBig::ONE))),
                )
            })
            .collect();
        CollisionIntegrand {
            recurrence,
            half_d: from_rational(&(beta + RBig::ONE)),
            order,
            alpha: from_rational(alpha),
        }
    }

    /// Values for particle 1 at `(u, v, P1)`, Sonine polynomials at the first `positions`
    /// positions only; particle 2 is particle 1 at `(-u, v, P2)`.
    pub(crate) fn particle(&self, u: R, v: R, p: R, positions: usize, out: &mut ParticleValues<R>) {
        let half = R::from_f64(0.5);
        let before = half * (v + u) * (v + u) + p;
        let after = half * (v - self.alpha * u) * (v - self.alpha * u) + p;
        out.sonine.clear();
        out.sonine.push(R::from_f64(1.0));
        if positions > 1 {
            let (mut previous, mut current) = (R::from_f64(1.0), self.half_d - before);
            // iteration k computes S_{k+1}, the polynomial at position k
            for &(a, b, inverse) in self.recurrence.iter().skip(1) {
                if out.sonine.len() == positions {
                    break;
                }
                let next = ((a - before) * current - b * previous) * inverse;
                (previous, current) = (current, next);
                out.sonine.push(current);
            }
        }
        out.change.clear();
        let (mut pa, mut pb) = (R::from_f64(1.0), R::from_f64(1.0));
        for _ in 0..self.order {
            pa *= after;
            pb *= before;
            out.change.push(pa - pb);
        }
    }

    /// Number of positions `{0, 2, .., N}`.
    pub(crate) fn positions(&self) -> usize {
        self.order
    }

    /// The truncation order `N`.
    pub(crate) fn order(&self) -> usize {
        self.order
    }
}
