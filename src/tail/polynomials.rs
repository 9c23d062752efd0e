//! Polynomials in $X = c^2$ orthonormal for the radial measure $w(c)\,c^{d-1}\,dc$ on
//! $[0, \infty)$, by the discretized Stieltjes procedure on a fine composite Gauss rule.
//!
//! The three-term recurrence
//! $X P_j = \sqrt{\beta_{j+1}} P_{j+1} + \alpha_j P_j + \sqrt{\beta_j} P_{j-1}$,
//! $P_0 = \beta_0^{-1/2}$, is what the tensor evaluates at its own nodes; the basis is nested
//! (degree `K` contains degree `K - 1`), so one build serves every order up to `K`.
//!
//! Written here because no crate builds orthogonal polynomials for a user-given measure
//! (`gauss-quad` and friends know the classical weights only).

use super::weight::{PanelRule, TailWeight};

/// Orthonormal polynomials `P_0 .. P_K` in `X = c^2`.
#[derive(Clone, Debug)]
pub(crate) struct Orthonormal {
    /// `alpha_j`, `j = 0..K`.
    diagonal: Vec<f64>,
    /// `sqrt(beta_j)`, `j = 0..=K` (`sqrt(beta_0)` = the root of the measure's mass).
    off: Vec<f64>,
}

impl Orthonormal {
    /// Degrees `0..=degree` for the measure `weight(c) c^(d-1) dc` discretized by `rule` (which
    /// carries `c^(d-1)` in its weights).
    pub(crate) fn stieltjes(weight: &TailWeight, rule: &PanelRule, degree: usize) -> Self {
        let x: Vec<f64> = rule.nodes.iter().map(|c| c * c).collect();
        let mu: Vec<f64> = rule
            .weights
            .iter()
            .zip(&x)
            .map(|(w, x)| w * weight.w(*x))
            .collect();
        let mass: f64 = mu.iter().sum();
        let mut off = vec![mass.sqrt()];
        let mut diagonal = Vec::with_capacity(degree + 1);
        let mut previous = vec![0.0; x.len()];
        let mut current = vec![1.0 / mass.sqrt(); x.len()];
        for j in 0..=degree {
            let a: f64 = (0..x.len())
                .map(|i| mu[i] * x[i] * current[i] * current[i])
                .sum();
            diagonal.push(a);
            if j == degree {
                break;
            }
            let b = if j == 0 { 0.0 } else { off[j] };
            let mut next: Vec<f64> = (0..x.len())
                .map(|i| (x[i] - a) * current[i] - b * previous[i])
                .collect();
            let norm: f64 = (0..x.len())
                .map(|i| mu[i] * next[i] * next[i])
                .sum::<f64>()
                .sqrt();
            next.iter_mut().for_each(|v| *v /= norm);
            off.push(norm);
            previous = std::mem::replace(&mut current, next);
        }
        Orthonormal { diagonal, off }
    }

    /// The highest degree.
    pub(crate) fn degree(&self) -> usize {
        self.diagonal.len() - 1
    }

    /// `P_0(x) .. P_K(x)` into `out` (length `K + 1`).
    pub(crate) fn eval_into(&self, x: f64, out: &mut [f64]) {
        let mut previous = 0.0;
        let mut current = 1.0 / self.off[0];
        out[0] = current;
        for j in 0..self.degree() {
            let b = if j == 0 { 0.0 } else { self.off[j] };
            let next = ((x - self.diagonal[j]) * current - b * previous) / self.off[j + 1];
            out[j + 1] = next;
            previous = current;
            current = next;
        }
    }

    /// `P_0(x) .. P_K(x)`.
    pub(crate) fn eval(&self, x: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.degree() + 1];
        self.eval_into(x, &mut out);
        out
    }
}
