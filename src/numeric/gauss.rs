//! Gauss rules for probability measures, accurate far into the tails.
//!
//! `gauss-quad` builds its rules by Golub–Welsch, whose weights (from eigenvector components)
//! lose relative accuracy in the tails beyond about 30 nodes — exactly where the high powers of
//! this integrand live. Here the nodes are the eigenvalues of the Jacobi matrix (faer),
//! polished by Newton on the orthonormal three-term recurrence, and the weights are the
//! Christoffel numbers `w_i = μ_0 / sum_j p_j(x_i)^2` — a sum of positive terms, accurate to
//! rounding in relative terms even far in the tails.

use crate::numeric::float::real::Real;
use faer::{Mat, Side};

/// A Gauss rule for a probability measure: nodes and weights (summing to one).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct GaussRule<R> {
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
    pub(crate) fn hermite(n: usize) -> Self {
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
    pub(crate) fn laguerre(n: usize, a: R) -> Self {
        let one = R::from_f64(1.0);
        Self::from_recurrence(
            n,
            |j| R::from_f64(2.0 * j as f64) + a + one,
            |j| R::from_f64(j as f64) * (R::from_f64(j as f64) + a),
        )
    }

    /// Gauss–Legendre for the uniform density `1/2` on `[-1, 1]`.
    pub(crate) fn legendre(n: usize) -> Self {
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
    pub(crate) fn jacobi(n: usize, a: f64, b: f64) -> Self {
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
    pub(crate) fn integrate(&self, g: impl Fn(R) -> R) -> R {
        self.nodes
            .iter()
            .zip(&self.weights)
            .fold(R::from_f64(0.0), |acc, (x, w)| acc + *w * g(*x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::exact::pochhammer::pochhammer;
    use crate::numeric::float::real::from_rational;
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
