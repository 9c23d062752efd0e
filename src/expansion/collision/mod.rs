//! The exact collision-moment tensor `M_p[k][l]` (`theory.md#eq-mu`, `theory.md#eq-muapp`).
//!
//! ```text
//! mu_p = -(1/2) ∫dc1 ∫dc2 ∫' ds (g.s) f(c1) f(c2) Δ(c1^p + c2^p) = sum_{k,l} a_k a_l M_p[k][l]
//! ```
//!
//! with `a_0 = 1`, `a_1 = 0`, `p = 2q` even. Each entry is `K_d = Omega_d / sqrt(2 pi)` times a
//! polynomial in alpha with rational coefficients; this module computes that polynomial exactly
//! ([`AlphaPoly`]) and leaves `K_d` out (every moment equation is homogeneous in the `mu`'s).
//!
//! # Reduction (theory.md#eq-muapp)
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
//! `w2 = (v-u)^2/2`. All of it is Gaussian moments: exact rationals, in `Z[1/b]` (`b = 2m` for
//! `d = n/m`). The build runs this recursion in word arithmetic (`numeric::exact::arithmetic`): once
//! on majorants, which give every coefficient `x` a denominator `b^E` and a bound on
//! `|x b^E|`, then once modulo each of as many 64-bit primes as that bound needs (the passes
//! in parallel), and rebuilds each `x b^E` by the Chinese remainder theorem. Work grows as
//! `O(N^5)` word operations per prime, and the number of primes as `N` (7 at N = 20, d = 3);
//! the linear scheme builds only the entries `k = 0` or `l = 0`.

mod at_alpha;
mod gaussian;

use crate::error::TensorError;
use crate::expansion::basis::SonineBasis;
use crate::numeric::exact::arithmetic::Arithmetic;
use crate::numeric::exact::bound::{Bound, Majorant};
use crate::numeric::exact::modular::{self, Crt, Modular};
use crate::numeric::exact::pochhammer::factorial;
use crate::numeric::poly::AlphaPoly;
use crate::params::{Dimension, Truncation};
pub use at_alpha::CollisionMoments;
use at_alpha::{ExactMatrix, PerMatrix, RoundedMatrix, TripleMatrix};
use dashu::base::UnsignedAbs;
use dashu::integer::IBig;
use dashu::rational::RBig;
use gaussian::{GaussianMoments, Seeds, factorial_int};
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
    /// distribution is `sum_{k,l} a_k a_l F[k][l]` (`theory.md#eq-omega2` at first order, N = 2).
    frequency: Vec<Option<AlphaPoly>>,
    /// The entries' coefficients in double-double, converted on first use by
    /// [`CollisionTensor::at_double_double`].
    rounded: std::sync::OnceLock<PerMatrix<RoundedMatrix>>,
    /// The entries' numerators packed for [`CollisionTensor::at`], on first use.
    exact: std::sync::OnceLock<PerMatrix<ExactMatrix>>,
    /// The entries' coefficients in triple-double, converted on the second use of
    /// [`CollisionTensor::at_nearest_double_double`] (`asked_nearest`: the first came).
    triple: std::sync::OnceLock<PerMatrix<TripleMatrix>>,
    asked_nearest: std::sync::OnceLock<()>,
}

/// Which Sonine rows and columns a scope needs, and the scaled Sonine coefficients.
struct Layout {
    /// `p! s_{p,i}`, which lie in `Z[1/b]`.
    sonine: Vec<Vec<RBig>>,
    /// The Sonine indices `0, 2, .., N`.
    rows: Vec<usize>,
    /// For each row `k`, the columns `l >= k` needed.
    columns: Vec<Vec<usize>>,
    /// Positions.
    n: usize,
    scope: Scope,
}

/// The tensor's entries in one [`Arithmetic`], each before its divisor `scale k! l!`: per
/// moment `q` (and for the collision frequency), per pair `k <= l` in the order of
/// [`Layout::entry_pairs`], the coefficients in increasing powers of alpha.
struct Images<E> {
    moments: Vec<Vec<Vec<E>>>,
    frequency: Vec<Vec<E>>,
}

/// The monomial moments of one pair of positions `(i, j)` (one matrix entry's terms), as
/// [`CollisionTensor`]'s transform takes them.
type Monomial<'a, A> =
    dyn Fn(&GaussianMoments<A>, usize, usize) -> Vec<<A as Arithmetic>::Elem> + 'a;

impl Layout {
    /// The pairs `(k, l)`, `l >= k`, the scope needs, row by row.
    fn entry_pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.rows
            .iter()
            .zip(&self.columns)
            .flat_map(|(&k, ls)| ls.iter().map(move |&l| (k, l)))
    }

    /// Every entry, computed in `arithmetic`.
    fn images<A: Arithmetic>(&self, seeds: &Seeds, arithmetic: &A) -> Images<A::Elem> {
        let order = self.sonine.len() - 1;
        let mut moments = GaussianMoments::new(seeds, arithmetic);
        let sonine: Vec<Vec<A::Elem>> = self
            .sonine
            .iter()
            .map(|row| row.iter().map(|c| arithmetic.rational(c)).collect())
            .collect();
        // every Gaussian average the transforms read, computed once, before they read it
        let pairs = self.pairs();
        if self.scope == Scope::Quadratic {
            // every row of D is read in full: made at once rather than grown
            for a in 0..=2 * order {
                for b in 0..=order {
                    moments.prepare_d(a, b, order.min(2 * order - a));
                }
            }
        }
        for q in 1..=order {
            for &(i, j) in &pairs {
                moments.prepare_gain_minus_loss(i, j, q);
                moments.prepare_gain_minus_loss(j, i, q);
            }
        }
        for &(i, j) in &pairs {
            moments.prepare_d(i, j, 0);
        }
        let moments = moments;
        Images {
            // W_q[i][j] = V_q[i][j] + V_q[j][i]; M = -(1/2) S W S^T
            moments: (1..=order)
                .map(|q| {
                    self.transform(&moments, &sonine, &|m, i, j| {
                        m.symmetric_gain_minus_loss(i, j, q)
                    })
                })
                .collect(),
            // collision frequency: F = S E[A^i B^j] S^T (E[A^i B^j] is symmetric under u -> -u)
            frequency: self.transform(&moments, &sonine, &|m, i, j| {
                vec![m.moment(i.min(j), i.max(j))]
            }),
        }
    }

    /// `T[k][l] = sum_{i,j} s_{k,i} s_{l,j} W[i][j]` for the pairs of
    /// [`Layout::entry_pairs`], in two passes (`X[k][j] = sum_i s_{k,i} W[i][j]`, then
    /// `sum_j s_{l,j} X[k][j]`), for the monomial matrix `W[i][j] = monomial(i, j)`
    /// (symmetric, computed once per pair) of polynomials in alpha.
    fn transform<A: Arithmetic>(
        &self,
        moments: &GaussianMoments<A>,
        sonine: &[Vec<A::Elem>],
        monomial: &Monomial<'_, A>,
    ) -> Vec<Vec<A::Elem>> {
        let arithmetic = moments.arithmetic;
        // the symmetric monomial matrix, at `i.min(j) * n_monomials + i.max(j)`
        let monomials = sonine.len();
        let at = |i: usize, j: usize| i.min(j) * monomials + i.max(j);
        let mut w: Vec<Option<Vec<A::Elem>>> = vec![None; monomials * monomials];
        let mut entries = Vec::new();
        for (&k, ls) in self.rows.iter().zip(&self.columns) {
            let Some(&l_max) = ls.last() else { continue };
            let mut x = Vec::with_capacity(l_max + 1);
            for j in 0..=l_max {
                for i in 0..=k {
                    w[at(i, j)].get_or_insert_with(|| monomial(moments, i, j));
                }
                x.push(
                    arithmetic.combination(
                        sonine[k]
                            .iter()
                            .enumerate()
                            .map(|(i, &sk)| (sk, w[at(i, j)].as_deref().expect("made above"))),
                    ),
                );
            }
            for &l in ls {
                entries.push(
                    arithmetic.combination(sonine[l].iter().zip(&x).map(|(&sl, x)| (sl, &x[..]))),
                );
            }
        }
        entries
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

    /// Every entry exactly (the moments `q = 1..N`, and the collision frequency): the bounds
    /// say how many primes the integers need; the residues modulo each prime are independent
    /// passes, run in parallel — the first `sure` of them (as many as the order is sure to
    /// need) beside the bounds' pass.
    fn entries(
        &self,
        seeds: &Seeds,
        sure: usize,
    ) -> (Vec<Vec<Option<AlphaPoly>>>, Vec<Option<AlphaPoly>>) {
        let order = self.sonine.len() - 1;
        let majorant = Majorant::new(&seeds.base, seeds.max_exp);
        let mut primes = modular::primes(&seeds.base);
        let mut chosen: Vec<u64> = primes.by_ref().take(sure.max(1)).collect();
        let residues_modulo = |primes: &[u64]| {
            primes
                .par_iter()
                .map(|&p| self.images(seeds, &Modular::new(p)))
                .collect::<Vec<_>>()
        };
        let (bounds, mut residues) = rayon::join(
            || self.images(seeds, &majorant),
            || residues_modulo(&chosen),
        );
        let all = || {
            bounds
                .moments
                .iter()
                .chain(std::iter::once(&bounds.frequency))
                .flatten()
                .flatten()
        };
        let log2_base = seeds.base.to_f64().value().log2();
        let bits = all().map(|b| b.integer_bits(log2_base)).fold(0.0, f64::max);
        // |x| < M / 2 with a bit to spare (the bounds' rounding, `bound`'s module doc)
        let mut more = Vec::new();
        while modular::bits(&[chosen.as_slice(), &more].concat()) < bits + 2.0 {
            more.push(primes.next().expect("primes below 2^64"));
        }
        residues.extend(residues_modulo(&more));
        chosen.extend(more);
        let crt = Crt::new(&chosen);
        let max_exp = all().map(|b| b.denominator as usize).max().unwrap_or(0);
        let base_powers: Vec<Vec<u64>> = crt
            .rings()
            .iter()
            .map(|ring| {
                let b = ring.integer(&IBig::from(seeds.base.clone()));
                std::iter::successors(Some(ring.integer(&IBig::ONE)), |&x| Some(ring.mul(x, b)))
                    .take(max_exp + 1)
                    .collect()
            })
            .collect();
        let exact = |bounds: &[Vec<Bound>], images: Vec<&[Vec<u64>]>, scale: i8| {
            self.exact(bounds, &images, &crt, &majorant, &base_powers, scale)
        };
        let entries = (0..order)
            .into_par_iter()
            .map(|q| {
                let images = residues.iter().map(|r| r.moments[q].as_slice()).collect();
                exact(&bounds.moments[q], images, -2)
            })
            .collect();
        let images = residues.iter().map(|r| r.frequency.as_slice()).collect();
        (entries, exact(&bounds.frequency, images, 1))
    }

    /// The exact entries from their bounds and their residues modulo the primes of `crt`:
    /// each coefficient `x` with denominator `b^E` is `x b^E` rebuilt from its residues, over
    /// `b^E scale k! l!`. In the tensor's layout (`pos(k) * n + pos(l)`, both halves).
    fn exact(
        &self,
        bounds: &[Vec<Bound>],
        residues: &[&[Vec<u64>]],
        crt: &Crt,
        majorant: &Majorant,
        base_powers: &[Vec<u64>],
        scale: i8,
    ) -> Vec<Option<AlphaPoly>> {
        let n = self.n;
        let mut row = vec![None; n * n];
        for (t, (k, l)) in self.entry_pairs().enumerate() {
            // over the common denominator b^E scale k! l!, E the largest exponent
            let top = bounds[t]
                .iter()
                .map(|b| b.denominator as usize)
                .max()
                .unwrap_or(0);
            let divisor = IBig::from(scale) * factorial_int(k) * factorial_int(l);
            let numerators: Vec<IBig> = bounds[t]
                .iter()
                .enumerate()
                .map(|(c, bound)| {
                    let exp = bound.denominator as usize;
                    let integer: Vec<u64> = crt
                        .rings()
                        .iter()
                        .zip(residues)
                        .zip(base_powers)
                        .map(|((ring, images), powers)| {
                            ring.residue(ring.mul(images[t][c], powers[exp]))
                        })
                        .collect();
                    let x = crt.integer(&integer) * IBig::from(majorant.power(top - exp));
                    if divisor < IBig::ZERO { -x } else { x }
                })
                .collect();
            let denominator = majorant.power(top) * divisor.unsigned_abs();
            let entry = AlphaPoly::from_fraction(numerators, denominator);
            row[position(k) * n + position(l)] = Some(entry.clone());
            row[position(l) * n + position(k)] = Some(entry);
        }
        row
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
        // Sonine coefficients scaled to p! s_{p,i}, which lie in Z[1/b].
        let sonine: Vec<Vec<RBig>> = (0..=order)
            .map(|k| {
                let kf = factorial(k);
                basis.coefficients(k).iter().map(|c| c * &kf).collect()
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
            scope,
        };
        // the integers have at least 26 N - 95 bits (436 at N = 20, 701 at N = 30 for d = 3;
        // a few more for larger d), 18 N - 95 in the linear scope (447 at N = 30); primes of
        // 64 bits
        let slope = if scope == Scope::Linear { 18 } else { 26 };
        let sure = (slope * order).saturating_sub(93).div_ceil(64);
        let (entries, frequency) = layout.entries(&Seeds::new(dim, order), sure);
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
            exact: std::sync::OnceLock::new(),
            triple: std::sync::OnceLock::new(),
            asked_nearest: std::sync::OnceLock::new(),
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
