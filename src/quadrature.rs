//! The collision moments by Gauss quadrature, and the Gauss rules it needs.
//!
//! In the collision frame ([`crate::integrand`]) every average is a product of one-dimensional
//! Gaussian-type integrals, and the integrand is a polynomial in `u^2`, `v`, `P1`, `P2`
//! (odd powers of `u` cancel between `±u`):
//!
//! - `u`: `∫ |u| e^{-u^2} g(u) du = (1/2) ∫_0^∞ e^{-t} [g(√t) + g(-√t)] dt` — Gauss–Laguerre;
//! - `v`: `π^{-1/2} ∫ e^{-v^2} g(v) dv` — Gauss–Hermite;
//! - `P`: `Γ((d-1)/2)^{-1} ∫ P^{(d-3)/2} e^{-P} g(P) dP` — generalized Gauss–Laguerre
//!   (`P = 0` exactly for `d = 1`).
//!
//! With `K` nodes per rule the result is exact (to rounding) once `2K - 1` reaches the
//! polynomial degree: degree `<= 3N` in `t`, `<= 6N` in `v`, `<= 2N` in `P`, so `K >= 3N + 1`
//! suffices. The sum over `P1`, `P2` factorizes at each `(u, v)` node, so the cost is
//! `O(K^3 N^2 + K^2 N^3)`. The linear scope needs only `S_0 = 1` of the second particle and no
//! `N^3` outer products, but the `K^3 N^2` sums over the first particle are the same: it saves
//! about half, not an order (unlike the exact and Monte Carlo builders).
//!
//! # The rules
//!
//! `gauss-quad` builds its rules by Golub–Welsch, whose weights (from eigenvector components)
//! lose relative accuracy in the tails beyond about 30 nodes — exactly where the high powers of
//! this integrand live. Here the nodes are the eigenvalues of the Jacobi matrix (faer),
//! polished by Newton on the orthonormal three-term recurrence, and the weights are the
//! Christoffel numbers `w_i = μ_0 / sum_j p_j(x_i)^2` — a sum of positive terms, accurate to
//! rounding in relative terms even far in the tails.

use crate::basis::SonineBasis;
use crate::collision::{CollisionMoments, Scope};
use crate::integrand::{CollisionIntegrand, ParticleValues};
use crate::params::{Dimension, Restitution, Truncation};
use crate::real::Real;
use faer::{Mat, Side};

/// A Gauss rule for a probability measure: nodes and weights (summing to one).
#[derive(Clone, Debug, PartialEq)]
pub struct GaussRule<R> {
    /// Nodes.
    pub nodes: Vec<R>,
    /// Weights.
    pub weights: Vec<R>,
}

impl<R: Real> GaussRule<R> {
    /// The `n`-point rule of the orthonormal polynomials with recurrence
    /// `x p_j = sqrt(b_{j+1}) p_{j+1} + a_j p_j + sqrt(b_j) p_{j-1}`, `p_0 = 1`, for a
    /// probability measure: nodes from the Jacobi matrix's eigenvalues (faer, `f64`) polished
    /// by Newton in `R`, weights `1 / sum_{j<n} p_j(x_i)^2` in `R`.
    fn from_recurrence(n: usize, a: impl Fn(usize) -> R, b: impl Fn(usize) -> R) -> Self {
        let jacobi = Mat::from_fn(n, n, |i, j| {
            if i == j {
                a(i).to_f64()
            } else if i == j + 1 || j == i + 1 {
                b(i.max(j)).to_f64().sqrt()
            } else {
                0.0
            }
        });
        let guesses = jacobi.self_adjoint_eigenvalues(Side::Lower).expect(
            "faer's symmetric eigenvalue iteration converges on a tridiagonal Jacobi matrix",
        );
        let roots: Vec<R> = (0..=n).map(|j| b(j).sqrt()).collect();
        let zero = R::from_f64(0.0);
        // p_n(x), p_n'(x) and sum_{j<n} p_j(x)^2.
        let evaluate = |x: R| -> (R, R, R) {
            let (mut p_prev, mut p) = (zero, R::from_f64(1.0));
            let (mut d_prev, mut d) = (zero, zero);
            let mut squares = zero;
            for j in 0..n {
                squares += p * p;
                let next = ((x - a(j)) * p - roots[j] * p_prev) / roots[j + 1];
                let d_next = (p + (x - a(j)) * d - roots[j] * d_prev) / roots[j + 1];
                (p_prev, p) = (p, next);
                (d_prev, d) = (d, d_next);
            }
            (p, d, squares)
        };
        let mut nodes = Vec::with_capacity(n);
        let mut weights = Vec::with_capacity(n);
        for guess in guesses {
            let mut x = R::from_f64(guess);
            for _ in 0..6 {
                let (p, d, _) = evaluate(x);
                let step = p / d;
                if !step.to_f64().is_finite() {
                    break;
                }
                x = x - step;
            }
            let (_, _, squares) = evaluate(x);
            nodes.push(x);
            weights.push(R::from_f64(1.0) / squares);
        }
        GaussRule { nodes, weights }
    }

    /// Gauss–Hermite for the density `e^{-x^2} / sqrt(pi)`; nodes exactly symmetric, so that
    /// odd powers cancel pairwise.
    pub fn hermite(n: usize) -> Self {
        let half = R::from_f64(0.5);
        let mut rule =
            Self::from_recurrence(n, |_| R::from_f64(0.0), |j| R::from_f64(j as f64) * half);
        for i in 0..n / 2 {
            let (x, w) = (
                half * (rule.nodes[n - 1 - i] - rule.nodes[i]),
                half * (rule.weights[i] + rule.weights[n - 1 - i]),
            );
            (rule.nodes[i], rule.nodes[n - 1 - i]) = (-x, x);
            (rule.weights[i], rule.weights[n - 1 - i]) = (w, w);
        }
        if n % 2 == 1 {
            rule.nodes[n / 2] = R::from_f64(0.0);
        }
        rule
    }

    /// Generalized Gauss–Laguerre for the Gamma density `x^a e^{-x} / Γ(a+1)`, `a > -1`.
    pub fn laguerre(n: usize, a: R) -> Self {
        let one = R::from_f64(1.0);
        Self::from_recurrence(
            n,
            |j| R::from_f64(2.0 * j as f64) + a + one,
            |j| R::from_f64(j as f64) * (R::from_f64(j as f64) + a),
        )
    }

    /// Gauss–Legendre for the uniform density `1/2` on `[-1, 1]`.
    pub fn legendre(n: usize) -> Self {
        Self::from_recurrence(
            n,
            |_| R::from_f64(0.0),
            |j| {
                let j = j as f64;
                R::from_f64(j * j / (4.0 * j * j - 1.0))
            },
        )
    }

    /// Gauss–Jacobi for the density `∝ (1-x)^a (1+x)^b` on `[-1, 1]`, `a, b > -1`
    /// (normalized to one). Recurrence of the monic Jacobi polynomials.
    pub fn jacobi(n: usize, a: f64, b: f64) -> Self {
        let s = a + b;
        let diagonal = move |j: usize| {
            let j = j as f64;
            if j == 0.0 {
                (b - a) / (s + 2.0)
            } else {
                (b * b - a * a) / ((2.0 * j + s) * (2.0 * j + s + 2.0))
            }
        };
        let off = move |j: usize| {
            let j = j as f64;
            if j == 0.0 {
                0.0
            } else if j == 1.0 {
                4.0 * (1.0 + a) * (1.0 + b) / ((2.0 + s).powi(2) * (3.0 + s))
            } else {
                4.0 * j * (j + a) * (j + b) * (j + s)
                    / ((2.0 * j + s).powi(2) * (2.0 * j + s + 1.0) * (2.0 * j + s - 1.0))
            }
        };
        Self::from_recurrence(n, |j| R::from_f64(diagonal(j)), |j| R::from_f64(off(j)))
    }

    /// `sum_i w_i g(x_i)`.
    pub fn integrate(&self, g: impl Fn(R) -> R) -> R {
        self.nodes
            .iter()
            .zip(&self.weights)
            .fold(R::from_f64(0.0), |acc, (x, w)| acc + *w * g(*x))
    }
}

/// The three rules of the collision frame (probability measures).
#[derive(Clone, Debug)]
pub struct FrameRules<R> {
    /// `u` with density `|u| e^{-u^2}` (signed nodes `±√t`).
    pub u: GaussRule<R>,
    /// `v` with density `e^{-v^2} / sqrt(pi)`.
    pub v: GaussRule<R>,
    /// `P` with the Gamma(`(d-1)/2`) density.
    pub p: GaussRule<R>,
}

impl<R: Real> FrameRules<R> {
    /// `nodes` nodes per rule (`2 nodes` signed nodes for `u`).
    pub fn new(dim: &Dimension, nodes: usize) -> Self {
        let t = GaussRule::<R>::laguerre(nodes, R::from_f64(0.0));
        let half = R::from_f64(0.5);
        let mut u = GaussRule {
            nodes: Vec::with_capacity(2 * nodes),
            weights: Vec::with_capacity(2 * nodes),
        };
        for (x, w) in t.nodes.iter().zip(&t.weights) {
            for sign in [1.0, -1.0] {
                u.nodes.push(R::from_f64(sign) * x.sqrt());
                u.weights.push(half * *w);
            }
        }
        let shape = (dim.value() - dashu::rational::RBig::ONE) / dashu::rational::RBig::from(2);
        let p = if shape == dashu::rational::RBig::ZERO {
            GaussRule {
                nodes: vec![R::from_f64(0.0)],
                weights: vec![R::from_f64(1.0)],
            }
        } else {
            GaussRule::laguerre(
                nodes,
                crate::real::from_rational::<R>(&shape) - R::from_f64(1.0),
            )
        };
        FrameRules {
            u,
            v: GaussRule::hermite(nodes),
            p,
        }
    }
}

/// Per-particle sums over the `P` rule at one `(u, v)`: `y[k] = sum w S_k(A)` and
/// `x[k][q] = sum w S_k(A) (A*^q - A^q)`.
#[derive(Clone, Debug, Default)]
pub(crate) struct ParticleSums<R> {
    pub y: Vec<R>,
    pub x: Vec<R>,
    order: usize,
}

impl<R: Real> ParticleSums<R> {
    pub fn new(positions: usize, order: usize) -> Self {
        ParticleSums {
            y: vec![R::from_f64(0.0); positions],
            x: vec![R::from_f64(0.0); positions * order],
            order,
        }
    }

    pub fn clear(&mut self) {
        self.y.iter_mut().for_each(|y| *y = R::from_f64(0.0));
        self.x.iter_mut().for_each(|x| *x = R::from_f64(0.0));
    }

    pub fn add(&mut self, weight: R, values: &ParticleValues<R>) {
        for (k, s) in values.sonine.iter().enumerate() {
            let ws = weight * *s;
            self.y[k] += ws;
            for (q, c) in values.change.iter().enumerate() {
                self.x[k * self.order + q] += ws * *c;
            }
        }
    }

    /// `S_k(A) S_l(B) ((A*^q - A^q) + (B*^q - B^q))` summed over the two particles' points
    /// (`q` counted from 0 for `p = 2`).
    pub fn pair(&self, other: &ParticleSums<R>, q: usize, k: usize, l: usize) -> R {
        self.x[k * self.order + q] * other.y[l] + self.y[k] * other.x[l * self.order + q]
    }
}

/// The `(i, j)` position pairs, `i <= j`, that a scope needs.
pub(crate) fn scope_pairs(scope: Scope, positions: usize) -> Vec<(usize, usize)> {
    (0..positions)
        .flat_map(|i| (i..positions).map(move |j| (i, j)))
        .filter(|&(i, _)| scope == Scope::Quadratic || i == 0)
        .collect()
}

/// Empty moments of a truncation, to be filled.
pub(crate) fn empty_moments(truncation: Truncation, scope: Scope) -> CollisionMoments<f64> {
    let n = truncation.unknowns() + 1;
    CollisionMoments {
        truncation,
        scope,
        mu: vec![vec![vec![0.0; n]; n]; truncation.order()],
        cooling: vec![vec![0.0; n]; n],
        frequency: vec![vec![0.0; n]; n],
    }
}

/// Store `value` at `(i, j)` and `(j, i)`.
pub(crate) fn set_symmetric(m: &mut [Vec<f64>], i: usize, j: usize, value: f64) {
    m[i][j] = value;
    m[j][i] = value;
}

/// The collision moments at `alpha` by Gauss quadrature with `nodes` nodes per rule, summed
/// in double-double ([`faer::fx128`]) so that every entry, however small against the terms
/// that cancel into it, is right to `f64` rounding once the rules are exact.
pub fn moments(
    dim: &Dimension,
    truncation: Truncation,
    scope: Scope,
    alpha: &Restitution,
    nodes: usize,
) -> CollisionMoments<f64> {
    type R = faer::fx128;
    let basis = SonineBasis::new(dim, truncation);
    let integrand = CollisionIntegrand::<R>::new(&basis, alpha.value());
    let rules = FrameRules::<R>::new(dim, nodes);
    let (positions, order) = (integrand.positions(), integrand.order());
    let pairs = scope_pairs(scope, positions);
    let second = if scope == Scope::Linear { 1 } else { positions };
    let zero = R::from_f64(0.0);
    let mut mu_sums = vec![zero; pairs.len() * order];
    let mut cooling_sums = vec![zero; pairs.len()];
    let mut frequency_sums = vec![zero; pairs.len()];
    let mut one = ParticleSums::new(positions, order);
    let mut two = ParticleSums::new(positions, order);
    let mut values = ParticleValues {
        sonine: Vec::new(),
        change: Vec::new(),
    };
    for (&u, &wu) in rules.u.nodes.iter().zip(&rules.u.weights) {
        for (&v, &wv) in rules.v.nodes.iter().zip(&rules.v.weights) {
            one.clear();
            two.clear();
            for (&p, &wp) in rules.p.nodes.iter().zip(&rules.p.weights) {
                integrand.particle(u, v, p, positions, &mut values);
                one.add(wp, &values);
                integrand.particle(-u, v, p, second, &mut values);
                two.add(wp, &values);
            }
            let w = wu * wv;
            for (e, &(i, j)) in pairs.iter().enumerate() {
                // linear scope: the entry (0, j) is computed as its mirror (j, 0), which needs
                // only S_0 = 1 of the second particle
                let (i, j) = if scope == Scope::Linear {
                    (j, i)
                } else {
                    (i, j)
                };
                for q in 0..order {
                    mu_sums[e * order + q] += w * one.pair(&two, q, i, j);
                }
                let both = w * one.y[i] * two.y[j];
                cooling_sums[e] += u * u * both;
                frequency_sums[e] += both;
            }
        }
    }
    let mut out = empty_moments(truncation, scope);
    for (e, &(i, j)) in pairs.iter().enumerate() {
        for q in 0..order {
            set_symmetric(&mut out.mu[q], i, j, -0.5 * mu_sums[e * order + q].to_f64());
        }
        set_symmetric(&mut out.cooling, i, j, 0.5 * cooling_sums[e].to_f64());
        set_symmetric(&mut out.frequency, i, j, frequency_sums[e].to_f64());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::basis::pochhammer;
    use crate::real::from_rational;
    use dashu::rational::RBig;

    /// Rules integrate monomials exactly up to degree 2n - 1, far into the tails:
    /// `E[x^{2m}] = (1/2)_m` (Hermite), `E[x^k] = (a+1)_k` (Laguerre).
    #[test]
    fn rules_are_exact_for_polynomials() {
        let n = 40;
        let h = GaussRule::<faer::fx128>::hermite(n);
        let half = RBig::from_parts(1.into(), 2u8.into());
        for k in 0..2 * n {
            let got = h
                .integrate(|x| (0..k).fold(faer::fx128::from_f64(1.0), |acc, _| acc * x))
                .to_f64();
            if k % 2 == 1 {
                let scale = pochhammer(&half, k.div_ceil(2)).to_f64().value();
                assert!(got.abs() <= 1e-28 * scale, "Hermite x^{k}: {got}");
            } else {
                let exact = pochhammer(&half, k / 2).to_f64().value();
                assert!(
                    (got - exact).abs() <= 1e-15 * exact,
                    "Hermite x^{k}: {got} vs {exact}"
                );
            }
        }
        for a in ["-1/2", "0", "1/2", "3"] {
            let a = crate::params::parse_rational(a).unwrap();
            let l = GaussRule::<faer::fx128>::laguerre(n, from_rational(&a));
            for k in 0..2 * n {
                let exact = pochhammer(&(&a + RBig::ONE), k).to_f64().value();
                let got = l
                    .integrate(|x| (0..k).fold(faer::fx128::from_f64(1.0), |acc, _| acc * x))
                    .to_f64();
                assert!(
                    (got - exact).abs() <= 1e-15 * exact,
                    "Laguerre({a}) x^{k}: {got} vs {exact}"
                );
            }
        }
        // Legendre: E[x^k] = 1/(k+1) for even k, 0 for odd
        let l = GaussRule::<f64>::legendre(8);
        approx::assert_relative_eq!(l.weights.iter().sum::<f64>(), 1.0, max_relative = 1e-14);
        for k in 0..16 {
            let got = l.integrate(|x| x.powi(k));
            let exact = if k % 2 == 0 {
                1.0 / (k + 1) as f64
            } else {
                0.0
            };
            approx::assert_abs_diff_eq!(got, exact, epsilon = 1e-14);
        }
    }
}
