//! The collision integrand at one point of the collision frame, in any [`Real`]: what the
//! quadrature and Monte Carlo builders integrate.
//!
//! In the frame of [`crate::collision`] (`s = e_z`, `u = (x1 - x2)/sqrt 2`, `v = (x1 + x2)/sqrt 2`,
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

use crate::basis::SonineBasis;
use crate::collision::sonine_index;
use crate::real::{Real, from_rational};

/// Evaluates Sonine polynomials and collisional changes of `c^{2q}` at points.
#[derive(Clone, Debug)]
pub struct CollisionIntegrand<R> {
    /// Coefficients of `S_k` for the positions `{0, 2, .., N}`.
    sonine: Vec<Vec<R>>,
    order: usize,
    alpha: R,
}

/// One particle's values at a point: `S_k(A)` for every position and `A*^q - A^q`, `q = 1..N`.
#[derive(Clone, Debug, Default)]
pub struct ParticleValues<R> {
    /// `S_{k_i}(A)`.
    pub sonine: Vec<R>,
    /// `A*^q - A^q` at index `q - 1`.
    pub change: Vec<R>,
}

impl<R: Real> CollisionIntegrand<R> {
    /// For the basis of a truncation and one alpha.
    pub fn new(basis: &SonineBasis, alpha: &dashu::rational::RBig) -> Self {
        let order = basis.order();
        let sonine = (0..order)
            .map(|pos| {
                basis
                    .coefficients(sonine_index(pos))
                    .iter()
                    .map(from_rational)
                    .collect()
            })
            .collect();
        CollisionIntegrand {
            sonine,
            order,
            alpha: from_rational(alpha),
        }
    }

    /// Values for particle 1 at `(u, v, P1)`; particle 2 is particle 1 at `(-u, v, P2)`.
    pub fn particle(&self, u: R, v: R, p: R, out: &mut ParticleValues<R>) {
        let half = R::from_f64(0.5);
        let before = half * (v + u) * (v + u) + p;
        let after = half * (v - self.alpha * u) * (v - self.alpha * u) + p;
        out.sonine.clear();
        out.sonine.extend(self.sonine.iter().map(|c| {
            c.iter()
                .rev()
                .fold(R::from_f64(0.0), |acc, ci| acc * before + *ci)
        }));
        out.change.clear();
        let (mut pa, mut pb) = (R::from_f64(1.0), R::from_f64(1.0));
        for _ in 0..self.order {
            pa *= after;
            pb *= before;
            out.change.push(pa - pb);
        }
    }

    /// Number of positions `{0, 2, .., N}`.
    pub fn positions(&self) -> usize {
        self.sonine.len()
    }

    /// The truncation order `N`.
    pub fn order(&self) -> usize {
        self.order
    }
}
