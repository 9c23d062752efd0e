//! The collision moments of the tail-adapted basis,
//! $\mu_p(b) = \sum_{j,k} b_j b_k\, T_p^{(jk)}$, by quadrature.
//!
//! Collision frame (theory.md#eq-muapp): by rotation invariance the $s$ integral is $\Omega_d$ times its
//! value at $s = e_z$; a collision then changes only the $z$ components,
//! $z_1^* = z_1 - \tfrac{1+\alpha}{2}(z_1 - z_2)$, $z_2^* = z_2 + \tfrac{1+\alpha}{2}(z_1 - z_2)$,
//! the hemisphere is $z_1 > z_2$ with weight $z_1 - z_2$, and the perpendicular parts enter
//! through $\rho_i^2 = |c_{i\perp}|^2$ only. With $c_i^{2q} = \sum_r \binom{q}{r} \rho_i^{2r}
//! z_i^{2(q-r)}$,
//!
//! $$ T_{2q}^{(jk)} = -\tfrac{\Omega_d}{2} \iint_{z_1 > z_2} (z_1 - z_2) \sum_{r<q}
//!    \binom{q}{r} \Big[ e^{(1)}_{q-r} M_{j,r}(z_1) M_{k,0}(z_2)
//!    + e^{(2)}_{q-r} M_{j,0}(z_1) M_{k,r}(z_2) \Big] dz_1\, dz_2, $$
//!
//! with $e^{(i)}_n = z_i^{*2n} - z_i^{2n}$ and the one-particle transverse integrals
//! $M_{j,r}(z) = \Omega_{d-1} \int_0^\infty \rho^{d-2} w(z^2 + \rho^2) P_j(z^2 + \rho^2)
//! \rho^{2r} d\rho$. By the symmetry of a collision under exchanging the particles and
//! reflecting `z`, the second bracket's term is the transpose of the first's. So the
//! four-dimensional integral is, per node `z_1`, a sum over the nodes `z_2 < z_1` of
//! `e^{(1)}_n M_{k,0}(z_2)` (`O(K^2)` per pair of nodes) and one `O(K^4)` contraction with
//! `M_{j,r}(z_1)`.
//!
//! The quadrature: composite Gauss–Legendre on panels of `z` (width 1/2 in the bulk, growing
//! by 1.25 in the tail, `[-c_max, c_max]`), the pairs of panels above the diagonal as
//! products, the diagonal panels as triangles `z_2 < z_1` (the kink of `(z_1 - z_2)_+` on an
//! edge, never inside); the transverse integral on a half-line rule (Gauss–Jacobi with weight
//! `ρ^(d-2)` on the first panel). For `w = e^{-c^2}` the entries equal the exact Sonine tensor
//! to rounding (tested). `mu_2` is built divided by `1 - alpha^2`
//! (`Δ(c_1^2 + c_2^2) = -(1 - α^2)(z_1 - z_2)^2 / 2` pointwise), so it is exact at `alpha = 1`.

use super::polynomials::Orthonormal;
use super::weight::{PanelRule, TailWeight, breakpoints};
use crate::numeric::gauss::GaussRule;
use rayon::prelude::*;

/// `T_{2q}`, `q = 1..=K`, as `(K+1) x (K+1)` row-major symmetric matrices; `q = 1` divided by
/// `1 - alpha^2`.
#[derive(Clone, Debug)]
pub(crate) struct TailTensor {
    /// Basis size `K + 1`.
    pub size: usize,
    /// `cooling[j][k] = T_2[j][k] / (1 - alpha^2)`.
    pub cooling: Vec<f64>,
    /// `mu[q-2] = T_{2q}`, `q = 2..=K`.
    pub mu: Vec<Vec<f64>>,
}

/// What the tensor needs of the basis.
pub(crate) struct Frame<'a> {
    pub dim: f64,
    pub weight: &'a TailWeight,
    pub poly: &'a Orthonormal,
    pub c_max: f64,
    pub m: usize,
}

/// `Omega_d = 2 pi^(d/2) / Γ(d/2)` for real `d`.
pub(crate) fn sphere(d: f64) -> f64 {
    2.0 * std::f64::consts::PI.powf(d / 2.0) / libm::tgamma(d / 2.0)
}

/// The transverse integrals `M_{j,r}(z)`, `j = 0..=K`, `r = 0..K`, as `[j * K + r]`.
struct Transverse<'a> {
    frame: &'a Frame<'a>,
    rho: Option<PanelRule>,
    factor: f64,
}

impl<'a> Transverse<'a> {
    fn new(frame: &'a Frame<'a>) -> Self {
        let d = frame.dim;
        if d == 1.0 {
            return Transverse {
                frame,
                rho: None,
                factor: 1.0,
            };
        }
        Transverse {
            frame,
            rho: Some(PanelRule::half_line(frame.c_max, d - 2.0, frame.m)),
            factor: sphere(d - 1.0),
        }
    }

    /// `M_{j,r}(z)` for `r < rs` into `out[j * kk + r]` (`kk = max(K, 1)`).
    fn at(&self, z: f64, out: &mut [f64], p: &mut [f64]) {
        self.moments(z, out, p, usize::MAX)
    }

    /// Only `M_{j,0}(z)`.
    fn at0(&self, z: f64, out: &mut [f64], p: &mut [f64]) {
        self.moments(z, out, p, 1)
    }

    fn moments(&self, z: f64, out: &mut [f64], p: &mut [f64], rs: usize) {
        let k1 = self.frame.poly.degree() + 1;
        let k = k1 - 1;
        let rs = rs.min(k.max(1));
        out.iter_mut().for_each(|v| *v = 0.0);
        let z2 = z * z;
        let c2max = self.frame.c_max * self.frame.c_max;
        let mut add = |x: f64, weight: f64, rho2: f64| {
            let lw = self.frame.weight.ln_w(x);
            if lw < -740.0 {
                return;
            }
            let ww = weight * lw.exp();
            self.frame.poly.eval_into(x, p);
            for j in 0..k1 {
                let mut v = ww * p[j];
                for r in 0..rs {
                    out[j * k.max(1) + r] += v;
                    v *= rho2;
                }
            }
        };
        match &self.rho {
            None => add(z2, 1.0, 0.0),
            Some(rule) => {
                for (rho, w) in rule.nodes.iter().zip(&rule.weights) {
                    let x = z2 + rho * rho;
                    if x > c2max {
                        break;
                    }
                    add(x, self.factor * w, rho * rho);
                }
            }
        }
    }
}

/// Nodes and weights of one panel, and the node list of a triangle above the diagonal.
struct ZPanel {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl TailTensor {
    /// Build `T_{2q}` for `q = 1..=K` at `alpha` (`K` the degree of `frame.poly`).
    ///
    /// By the symmetry of a collision under exchanging the particles and reflecting `z`, the
    /// second particle's term is the transpose of the first's, so only
    /// `R_q[j][k] = sum_r C(q,r) M_{j,r}(z_1) F_{q-r}[k](z_1)` is summed, with
    /// `F_n[k](z_1) = ∫_{z_2 < z_1} (z_1 - z_2) e^{(1)}_n M_{k,0}(z_2) dz_2` accumulated per
    /// node `z_1`: `O(n_z^2 K)` for the pairs and `O(n_z K^4)` for the rest.
    pub(crate) fn build(frame: &Frame<'_>, alpha: f64) -> Self {
        let k1 = frame.poly.degree() + 1;
        let kk = (k1 - 1).max(1);
        let q_max = k1 - 1;
        let lambda = 1.0 + alpha;
        let half = breakpoints(frame.c_max);
        let mut breaks: Vec<f64> = half.iter().rev().map(|b| -b).collect();
        breaks.extend(half.iter().skip(1));
        let rule = GaussRule::<f64>::legendre(frame.m);
        let panels: Vec<ZPanel> = breaks
            .windows(2)
            .map(|b| {
                let (nodes, weights) = PanelRule::legendre_on(b[0], b[1], &rule);
                ZPanel { nodes, weights }
            })
            .collect();
        let transverse = Transverse::new(frame);
        let stride = k1 * kk;
        // M at every panel node
        let panel_m: Vec<Vec<f64>> = panels
            .par_iter()
            .map(|panel| {
                let mut p = vec![0.0; k1];
                let mut out = vec![0.0; stride * panel.nodes.len()];
                for (i, z) in panel.nodes.iter().enumerate() {
                    transverse.at(*z, &mut out[i * stride..(i + 1) * stride], &mut p);
                }
                out
            })
            .collect();
        let binomial: Vec<Vec<f64>> = (0..=q_max)
            .map(|q| {
                let mut row = vec![1.0; q + 1];
                for r in 1..=q {
                    row[r] = row[r - 1] * (q + 1 - r) as f64 / r as f64;
                }
                row
            })
            .collect();
        let cell = k1 * k1;
        // [cooling, R_4, .., R_2K], each k1 x k1
        let blocks = q_max.max(1);
        let n_panels = panels.len();
        let partial: Vec<Vec<f64>> = (0..n_panels)
            .into_par_iter()
            .map(|i| {
                let mut acc = vec![0.0; blocks * cell];
                let mut f = vec![0.0; (q_max + 1) * k1];
                let mut cool = vec![0.0; k1];
                let mut e1 = vec![0.0; q_max + 1];
                let mut m2 = vec![0.0; stride];
                let mut p = vec![0.0; k1];
                let pi = &panels[i];
                for (a, (z1, w1)) in pi.nodes.iter().zip(&pi.weights).enumerate() {
                    let m1 = &panel_m[i][a * stride..(a + 1) * stride];
                    f.iter_mut().for_each(|v| *v = 0.0);
                    cool.iter_mut().for_each(|v| *v = 0.0);
                    let mut partner = |z2: f64, w: f64, m2: &[f64]| {
                        let g = z1 - z2;
                        let w = w1 * w * g;
                        let wc = w * g * g;
                        for k in 0..k1 {
                            cool[k] += wc * m2[k * kk];
                        }
                        let s1 = z1 - 0.5 * lambda * g;
                        let (x1, x1s) = (z1 * z1, s1 * s1);
                        let (mut p1, mut p1s) = (1.0, 1.0);
                        for e in &mut e1[1..=q_max] {
                            p1 *= x1;
                            p1s *= x1s;
                            *e = w * (p1s - p1);
                        }
                        for n in 1..=q_max {
                            let row = &mut f[n * k1..(n + 1) * k1];
                            for k in 0..k1 {
                                row[k] += e1[n] * m2[k * kk];
                            }
                        }
                    };
                    // full panels below
                    for jp in 0..i {
                        let pj = &panels[jp];
                        for (b, (z2, w2)) in pj.nodes.iter().zip(&pj.weights).enumerate() {
                            partner(*z2, *w2, &panel_m[jp][b * stride..(b + 1) * stride]);
                        }
                    }
                    // the triangle inside this panel: z2 in [lo, z1]
                    let (inner, inner_w) = PanelRule::legendre_on(breaks[i], *z1, &rule);
                    for (z2, w2) in inner.iter().zip(&inner_w) {
                        transverse.at0(*z2, &mut m2, &mut p);
                        partner(*z2, *w2, &m2);
                    }
                    for j in 0..k1 {
                        let a0 = m1[j * kk];
                        for k in 0..k1 {
                            acc[j * k1 + k] += a0 * cool[k];
                        }
                    }
                    for q in 2..=q_max {
                        let block = &mut acc[(q - 1) * cell..q * cell];
                        for r in 0..q {
                            let c = binomial[q][r];
                            let row_f = &f[(q - r) * k1..(q - r + 1) * k1];
                            for j in 0..k1 {
                                let a = c * m1[j * kk + r];
                                if a == 0.0 {
                                    continue;
                                }
                                let out = &mut block[j * k1..(j + 1) * k1];
                                for k in 0..k1 {
                                    out[k] += a * row_f[k];
                                }
                            }
                        }
                    }
                }
                acc
            })
            .collect();
        let mut total = vec![0.0; blocks * cell];
        for part in &partial {
            for (t, v) in total.iter_mut().zip(part) {
                *t += v;
            }
        }
        let omega = sphere(frame.dim);
        // factor * (R + R^T)
        let symmetric = |block: &[f64], factor: f64| -> Vec<f64> {
            let mut out = vec![0.0; cell];
            for j in 0..k1 {
                for k in 0..k1 {
                    out[j * k1 + k] = factor * (block[j * k1 + k] + block[k * k1 + j]);
                }
            }
            out
        };
        TailTensor {
            size: k1,
            // (Omega_d / 4) g^3 M M, symmetrized
            cooling: symmetric(&total[..cell], 0.125 * omega),
            // -(Omega_d / 2) (R + R^T)
            mu: (2..=q_max)
                .map(|q| symmetric(&total[(q - 1) * cell..q * cell], -0.5 * omega))
                .collect(),
        }
    }
}
