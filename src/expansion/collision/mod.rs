//! The exact collision-moment tensor `M_p[k][l]` (`eq:mu`, `eq:muapp`).
//!
//! ```text
//! mu_p = -(1/2) ∫dc1 ∫dc2 ∫' ds (g.s) f(c1) f(c2) Δ(c1^p + c2^p) = sum_{k,l} a_k a_l M_p[k][l]
//! ```
//!
//! with `a_0 = 1`, `a_1 = 0`, `p = 2q` even. Each entry is `K_d = Omega_d / sqrt(2 pi)` times a
//! polynomial in alpha with rational coefficients; this module computes that polynomial exactly
//! ([`AlphaPoly`]) and leaves `K_d` out (every moment equation is homogeneous in the `mu`'s).
//!
//! # Reduction (MATH.md, "A convenient reduction")
//!
//! Rotating `s` to `e_z`, the collision changes only the z-components. In
//! `u = (x1 - x2)/sqrt 2`, `v = (x1 + x2)/sqrt 2` it is just `u -> -alpha u`, `v -> v`, and the
//! hemisphere `u > 0` with weight `u` is half of the whole line with weight `|u|`. So
//!
//! ```text
//! M_p[k][l] / K_d = -(1/2) E[ S_k(A) S_l(B) (A*^q + B*^q - A^q - B^q) ]
//! A = (v+u)^2/2 + P1,  B = (v-u)^2/2 + P2,  A* = (v - alpha u)^2/2 + P1,  B* = (v + alpha u)^2/2 + P2
//! E[u^n v^m P1^i P2^j] = ω(n) ν(m) π_i π_j,
//! ω(n) = (n/2)!,  ν(m) = (1/2)_{m/2}  (zero for odd powers),  π_i = ((d-1)/2)_i,
//! ```
//!
//! `P_i` being the squared velocity perpendicular to `s` (a Gaussian in `d - 1` dimensions).
//! Swapping the particles maps `u -> -u` and leaves `E` invariant, so with the monomial tensor
//! `V_q[i][j] = E[A^i B^j (A*^q - A^q)]` one has `W_q[i][j] = E[A^i B^j (A*^q + B*^q - A^q - B^q)]
//! = V_q[i][j] + V_q[j][i]` and `M_p[k][l] / K_d = -(1/2) sum_{i,j} s_{k,i} s_{l,j} W_q[i][j]`.
//!
//! The gain term shares `P1` between `A` and `A*`; writing `A* = A + δ` with
//! `δ = -(1+alpha) [u v + (1-alpha) u^2 / 2]`, free of `P`, decouples it:
//!
//! ```text
//! V_q[i][j] = sum_{e=1..q} C(q,e) F(i+q-e, j, e),      F(a,b,e) = E[A^a B^b δ^e]
//! F(a,b,e) = (-1)^e (1+alpha)^e sum_{f=0..e} C(e,f) 2^-f (1-alpha)^f D(a,b,e+f,e-f)
//! D(a,b,n,m) = E[A^a B^b u^n v^m] = sum_{r,s} ρ_a[r] ρ_b[s] E[w1^r w2^s u^n v^m]
//! ```
//!
//! where `ρ_a[r] = C(a,r) π_{a-r}` averages `P` out of `(w + P)^a`, `w1 = (v+u)^2/2`,
//! `w2 = (v-u)^2/2`. All of it is Gaussian moments: exact rationals. Work grows as `O(N^5)`
//! big-rational operations; the linear scheme builds only the entries `k = 0` or `l = 0`.

mod at_alpha;
mod gaussian;

use crate::error::TensorError;
use crate::expansion::basis::SonineBasis;
use crate::numeric::pochhammer::factorial;
use crate::numeric::poly::AlphaPoly;
use crate::numeric::scaled::{Ring, Scaled, ScaledPoly};
use crate::params::{Dimension, Truncation};
pub use at_alpha::CollisionMoments;
use at_alpha::RoundedEntries;
use dashu::integer::IBig;
use gaussian::{GaussianMoments, factorial_int};
use rayon::prelude::*;

/// Which entries of the tensor a scheme needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// Only `M_p[k][0] = M_p[0][k]`: enough for every equation to first order in the `a`'s.
    Linear,
    /// Every `M_p[k][l]`: the full quadratic form.
    Quadratic,
}

/// Exact collision-moment tensor `M_p[k][l] / K_d` for `p = 2, 4, .., 2N` and Sonine indices
/// `k, l` in `{0, 2, 3, .., N}` (index 1 is absent: `a_1 = 0`).
#[derive(Clone, Debug)]
pub struct CollisionTensor {
    dim: Dimension,
    truncation: Truncation,
    scope: Scope,
    /// `entries[q - 1][pos(k) * n + pos(l)]`, `None` where the scope did not need it.
    entries: Vec<Vec<Option<AlphaPoly>>>,
    /// `M_2[k][l] / (1 - alpha^2)`: the cooling-rate entries with their exact zero at
    /// `alpha = 1` divided out.
    cooling: Vec<Option<AlphaPoly>>,
    /// `F[k][l] = E[S_k(A) S_l(B)]`: the collision frequency `omega / omega_0` of the truncated
    /// distribution is `sum_{k,l} a_k a_l F[k][l]` (`eq:omega2` at first order, N = 2).
    frequency: Vec<Option<AlphaPoly>>,
    /// The entries' coefficients in double-double, converted on first use by
    /// [`CollisionTensor::at_double_double`].
    rounded: std::sync::OnceLock<RoundedEntries>,
}

/// Which Sonine rows and columns a scope needs, and the scaled Sonine coefficients.
struct Layout {
    /// `p! s_{p,i}` in `Z[1/b]`.
    sonine: Vec<Vec<Scaled>>,
    /// The Sonine indices `0, 2, .., N`.
    rows: Vec<usize>,
    /// For each row `k`, the columns `l >= k` needed.
    columns: Vec<Vec<usize>>,
    /// Positions.
    n: usize,
}

impl Layout {
    /// `T[k][l] = sum_{i,j} s_{k,i} s_{l,j} W[i][j] / scale` in two passes
    /// (`X[k][j] = sum_i s_{k,i} W[i][j]`, then `sum_j s_{l,j} X[k][j]`), for the monomial
    /// matrix `W[i][j] = monomial(i, j)` (symmetric, computed once per pair).
    fn transform(
        &self,
        moments: &GaussianMoments,
        scale: IBig,
        monomial: &(dyn Fn(&GaussianMoments, usize, usize) -> ScaledPoly + Sync),
    ) -> Vec<Option<AlphaPoly>> {
        let n = self.n;
        // the symmetric monomial matrix, at `i.min(j) * n_monomials + i.max(j)`
        let monomials = self.sonine.len();
        let mut w: Vec<Option<ScaledPoly>> = vec![None; monomials * monomials];
        let mut row = vec![None; n * n];
        for (&k, ls) in self.rows.iter().zip(&self.columns) {
            let Some(&l_max) = ls.last() else { continue };
            let mut x = Vec::with_capacity(l_max + 1);
            for j in 0..=l_max {
                let mut acc = ScaledPoly::default();
                for (i, sk) in self.sonine[k].iter().enumerate() {
                    let wij = w[i.min(j) * monomials + i.max(j)]
                        .get_or_insert_with(|| monomial(moments, i, j));
                    moments.ring.add_scaled(&mut acc, sk, wij);
                }
                x.push(acc);
            }
            for &l in ls {
                let mut sum = ScaledPoly::default();
                for (j, sl) in self.sonine[l].iter().enumerate() {
                    moments.ring.add_scaled(&mut sum, sl, &x[j]);
                }
                let divisor = &scale * factorial_int(k) * factorial_int(l);
                let entry =
                    AlphaPoly::from_coefficients(&moments.ring.to_rationals(&sum, &divisor));
                row[position(k) * n + position(l)] = Some(entry.clone());
                row[position(l) * n + position(k)] = Some(entry);
            }
        }
        row
    }

    /// The monomial pairs `(i, j)` the transform reads (each once, `i <= j`).
    fn pairs(&self) -> Vec<(usize, usize)> {
        let monomials = self.sonine.len();
        let mut seen = vec![false; monomials * monomials];
        let mut pairs = Vec::new();
        for (&k, ls) in self.rows.iter().zip(&self.columns) {
            let Some(&l_max) = ls.last() else { continue };
            for j in 0..=l_max {
                for i in 0..=k {
                    let (a, b) = (i.min(j), i.max(j));
                    if !std::mem::replace(&mut seen[a * monomials + b], true) {
                        pairs.push((a, b));
                    }
                }
            }
        }
        pairs
    }
}

/// Position of Sonine index `k` among the tensor's indices `{0, 2, .., N}`: the index of
/// [`CollisionMoments`]' rows and columns.
pub fn position(k: usize) -> usize {
    if k == 0 { 0 } else { k - 1 }
}

/// Sonine index at position `pos` (inverse of [`position`]).
pub(crate) fn sonine_index(pos: usize) -> usize {
    if pos == 0 { 0 } else { pos + 1 }
}

impl CollisionTensor {
    /// Build the tensor exactly for `d`, order `N` and the entries `scope` needs.
    pub fn build(dim: &Dimension, truncation: Truncation, scope: Scope) -> Self {
        let order = truncation.order();
        let basis = SonineBasis::new(dim, truncation);
        let mut moments = GaussianMoments::new(dim, order);
        // Sonine coefficients scaled to p! s_{p,i}, which lie in Z[1/b].
        let sonine: Vec<Vec<Scaled>> = (0..=order)
            .map(|k| {
                let kf = factorial(k);
                basis
                    .coefficients(k)
                    .iter()
                    .map(|c| moments.ring.element(&(c * &kf)))
                    .collect()
            })
            .collect();
        let n = truncation.unknowns() + 1;
        let needed = |i: usize, j: usize| scope == Scope::Quadratic || i == 0 || j == 0;
        let rows: Vec<usize> = (0..=order).filter(|&k| k != 1).collect();
        // For each row k, the columns l >= k it needs.
        let columns: Vec<Vec<usize>> = rows
            .iter()
            .map(|&k| {
                rows.iter()
                    .copied()
                    .filter(|&l| l >= k && needed(k, l))
                    .collect()
            })
            .collect();

        let layout = Layout {
            sonine,
            rows,
            columns,
            n,
        };
        // every Gaussian average the transforms read, computed once (the memo is recursive
        // and sequential); then the transforms of the N moments in parallel, reading it
        let pairs = layout.pairs();
        for q in 1..=order {
            for &(i, j) in &pairs {
                moments.prepare_gain_minus_loss(i, j, q);
                moments.prepare_gain_minus_loss(j, i, q);
            }
        }
        for &(i, j) in &pairs {
            moments.d(i, j, 0, 0);
        }
        let moments = moments;
        let entries: Vec<Vec<Option<AlphaPoly>>> = (1..=order)
            .into_par_iter()
            .map(|q| {
                // W_q[i][j] = V_q[i][j] + V_q[j][i]; M = -(1/2) S W S^T
                layout.transform(&moments, IBig::from(-2), &|m, i, j| {
                    let mut sum = m.gain_minus_loss(i, j, q);
                    let other = m.gain_minus_loss(j, i, q);
                    m.ring
                        .add_scaled(&mut sum, &Ring::integer(IBig::ONE), &other);
                    sum
                })
            })
            .collect();
        // collision frequency: F = S E[A^i B^j] S^T (E[A^i B^j] is symmetric under u -> -u)
        let frequency = layout.transform(&moments, IBig::ONE, &|m, i, j| {
            let d = m.d.values[m.d.index(i.min(j), i.max(j), 0)]
                .as_ref()
                .expect("prepared");
            ScaledPoly {
                nums: vec![d.num.clone()],
                exp: d.exp,
            }
        });
        let cooling = entries[0]
            .iter()
            .map(|e| {
                e.as_ref().map(|p| {
                    p.div_one_minus_alpha_squared()
                        .expect("every M_2 entry carries the factor 1 - alpha^2 (energy is conserved at alpha = 1)")
                })
            })
            .collect();
        CollisionTensor {
            dim: dim.clone(),
            truncation,
            scope,
            entries,
            cooling,
            frequency,
            rounded: std::sync::OnceLock::new(),
        }
    }

    /// The dimension.
    pub fn dim(&self) -> &Dimension {
        &self.dim
    }

    /// The truncation.
    pub fn truncation(&self) -> Truncation {
        self.truncation
    }

    /// The entries built.
    pub fn scope(&self) -> Scope {
        self.scope
    }

    /// `M_p[k][l] / K_d` as a polynomial in alpha, for even `p` in `2..=2N` and `k, l` in
    /// `{0, 2, .., N}`.
    ///
    /// # Errors
    ///
    /// [`TensorError::OutsideTensor`] for indices outside the tensor,
    /// [`TensorError::MissingEntry`] for an entry its scope did not build.
    pub fn entry(&self, p: usize, k: usize, l: usize) -> Result<&AlphaPoly, TensorError> {
        let order = self.truncation.order();
        let valid = |x: usize| x == 0 || (2..=order).contains(&x);
        if p % 2 == 1 || p < 2 || p > 2 * order || !valid(k) || !valid(l) {
            return Err(TensorError::OutsideTensor { p, k, l, order });
        }
        let n = self.truncation.unknowns() + 1;
        self.entries[p / 2 - 1][position(k) * n + position(l)]
            .as_ref()
            .ok_or(TensorError::MissingEntry { p, k, l })
    }

    /// `M_2[k][l] / (K_d (1 - alpha^2))`.
    ///
    /// # Errors
    ///
    /// As [`CollisionTensor::entry`].
    pub fn cooling_entry(&self, k: usize, l: usize) -> Result<&AlphaPoly, TensorError> {
        self.entry(2, k, l)?;
        let n = self.truncation.unknowns() + 1;
        self.cooling[position(k) * n + position(l)]
            .as_ref()
            .ok_or(TensorError::MissingEntry { p: 2, k, l })
    }

    /// Highest alpha degree of any entry (`2N`).
    pub fn max_degree(&self) -> usize {
        2 * self.truncation.order()
    }
}
