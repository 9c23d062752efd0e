//! The equations of the tail-adapted basis at degree `K`: `K + 1` equations in the `K + 1`
//! coefficients `b_0 .. b_K` of `f = w sum_j b_j P_j(c^2)`:
//!
//! - normalization and temperature: $\langle 1 \rangle = 1$, $\langle c^2 \rangle = d/2$;
//! - the moment equations for $p = 2q = 4, 6, .., 2K$, exact relations for every `f`:
//!   cooling (`theory.md#eq-mu2`) $\mu_p = (\mu_2 / d)\, p \langle c^p \rangle$, heated (`theory.md#eq-rec1`)
//!   $\mu_p = (\mu_2 / 2d)\, p (p + d - 2) \langle c^{p-2} \rangle$, with
//!   $\mu_p(b) = b^T T_p b$ quadratic and $\langle c^p \rangle$ linear in `b`.
//!
//! Each moment equation is scaled by $1 / (K_d\, c_q \langle c^{2n} \rangle_0)$, the size of
//! its right-hand side for the distribution Newton starts from (`c_q` and `n` as in the
//! equation): the moments of a tail grow factorially with `q`, far faster than the
//! Maxwellian's, and unscaled high equations would swamp the low ones. `mu_2` carries its
//! factor `1 - alpha^2` explicitly.

use super::basis::TailBasis;
use super::tensor::TailTensor;
use crate::expansion::equations::State;
use crate::solve::SquareSystem;

/// The degree-`order` equations on a tensor built to at least that degree.
pub(super) struct TailEquations<'a> {
    state: State,
    dim: f64,
    eps: f64,
    order: usize,
    basis: &'a TailBasis,
    tensor: &'a TailTensor,
    /// `s_q`, `q = 2..=order`.
    scale: Vec<f64>,
}

impl<'a> TailEquations<'a> {
    /// The equations at `alpha` of order `order <= basis.degree()`, scaled for the start
    /// `start` (`b_0 .. b_order`).
    pub(super) fn new(
        state: State,
        basis: &'a TailBasis,
        tensor: &'a TailTensor,
        alpha: f64,
        order: usize,
        start: &[f64],
    ) -> Self {
        let d = basis.dim;
        let kd = super::tensor::sphere(d) / (2.0 * std::f64::consts::PI).sqrt();
        let mut equations = TailEquations {
            state,
            dim: d,
            eps: 1.0 - alpha * alpha,
            order,
            basis,
            tensor,
            scale: Vec::new(),
        };
        equations.scale = (2..=order)
            .map(|q| {
                let (c, n) = equations.rhs(q);
                let poch = (0..n).fold(1.0, |acc, i| acc * (d / 2.0 + i as f64));
                let size = equations.linear(n, start).abs().max(poch);
                1.0 / (kd * c * size)
            })
            .collect();
        equations
    }

    fn quadratic(&self, m: &[f64], b: &[f64]) -> (f64, Vec<f64>) {
        let n = self.tensor.size;
        let k1 = self.order + 1;
        let mb: Vec<f64> = (0..k1)
            .map(|j| (0..k1).map(|k| m[j * n + k] * b[k]).sum())
            .collect();
        (mb.iter().zip(b).map(|(x, y)| x * y).sum(), mb)
    }

    fn linear(&self, n: usize, b: &[f64]) -> f64 {
        self.basis.moments[n]
            .iter()
            .zip(b)
            .map(|(m, v)| m * v)
            .sum()
    }

    /// `(c_q, n)`: the right-hand side is `mu_2 c_q <c^{2n}>`.
    fn rhs(&self, q: usize) -> (f64, usize) {
        let (qf, d) = (q as f64, self.dim);
        match self.state {
            State::Cooling => (2.0 * qf / d, q),
            State::Heated => (qf * (2.0 * qf + d - 2.0) / d, q - 1),
        }
    }

    /// `mu_2 / mu_2(Maxwellian) = b^T T_2 b / (K_d (1 - alpha^2) / 2)`.
    pub(super) fn gamma_ratio(&self, b: &[f64]) -> f64 {
        let kd = super::tensor::sphere(self.dim) / (2.0 * std::f64::consts::PI).sqrt();
        2.0 * self.quadratic(&self.tensor.cooling, b).0 / kd
    }
}

impl SquareSystem for TailEquations<'_> {
    fn residual(&self, b: &[f64]) -> Vec<f64> {
        let mut r = Vec::with_capacity(self.order + 1);
        r.push(self.linear(0, b) - 1.0);
        r.push(self.linear(1, b) / (self.dim / 2.0) - 1.0);
        let mu2 = self.eps * self.quadratic(&self.tensor.cooling, b).0;
        for q in 2..=self.order {
            let (mup, _) = self.quadratic(&self.tensor.mu[q - 2], b);
            let (c, n) = self.rhs(q);
            r.push(self.scale[q - 2] * (mup - mu2 * c * self.linear(n, b)));
        }
        r
    }

    fn jacobian(&self, b: &[f64]) -> Vec<Vec<f64>> {
        let k1 = self.order + 1;
        let mut jac = Vec::with_capacity(k1);
        jac.push(self.basis.moments[0][..k1].to_vec());
        jac.push(
            self.basis.moments[1][..k1]
                .iter()
                .map(|m| m / (self.dim / 2.0))
                .collect(),
        );
        let (mu2, m2b) = self.quadratic(&self.tensor.cooling, b);
        let mu2 = self.eps * mu2;
        for q in 2..=self.order {
            let (_, mpb) = self.quadratic(&self.tensor.mu[q - 2], b);
            let (c, n) = self.rhs(q);
            let l = self.linear(n, b);
            let s = self.scale[q - 2];
            jac.push(
                (0..k1)
                    .map(|j| {
                        s * (2.0 * mpb[j]
                            - 2.0 * self.eps * m2b[j] * c * l
                            - mu2 * c * self.basis.moments[n][j])
                    })
                    .collect(),
            );
        }
        jac
    }
}
