//! The weight of the tail-adapted basis and the radial quadrature it needs.
//!
//! $$ w(c) = \exp\!\Big(-\frac{c^2}{(1 + c^2/c_t^2)^{(2-\gamma)/2}}\Big) $$
//!
//! is Gaussian in the bulk and decays like $\exp(-k c^\gamma)$ with $k = c_t^{2-\gamma}$ far
//! out: $\gamma = 1$ for the cooling state (its tail $f \sim e^{-A c}$, theory.md#eq-tail-weight) and
//! $\gamma = 3/2$ for the heated state ($f \sim e^{-A c^{3/2}}$). With no tail scale it is
//! the Maxwellian's $e^{-c^2}$, and the basis is the Sonine basis.
//!
//! `ln w` is an analytic function of $X = c^2$ on $X > -c_t^2$, so every integrand built from
//! it and from polynomials in $c^2$ is smooth on the real axis: composite Gauss rules on
//! panels converge spectrally.

use crate::expansion::equations::State;
use crate::numeric::gauss::GaussRule;

/// The weight `w(c)` of one state and tail scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TailWeight {
    /// The tail exponent `gamma` (1 cooling, 3/2 heated).
    power: f64,
    /// `c_t^2`, or `None` for the Gaussian.
    crossover: Option<f64>,
    /// The tail scale `k` of `exp(-k c^gamma)`.
    scale: Option<f64>,
}

impl TailWeight {
    /// The weight of `state` with tail `exp(-k c^gamma)` (`scale = Some(k)`, `k > 0`), or the
    /// Gaussian `exp(-c^2)` (`None`).
    pub(crate) fn new(state: State, scale: Option<f64>) -> Self {
        let power = match state {
            State::Cooling => 1.0,
            State::Heated => 1.5,
        };
        TailWeight {
            power,
            crossover: scale.map(|k| k.powf(2.0 / (2.0 - power))),
            scale,
        }
    }

    /// `ln w` at `x = c^2`.
    pub(crate) fn ln_w(&self, x: f64) -> f64 {
        match self.crossover {
            None => -x,
            Some(ct2) => -x / (1.0 + x / ct2).powf((2.0 - self.power) / 2.0),
        }
    }

    /// `w` at `x = c^2`.
    pub(crate) fn w(&self, x: f64) -> f64 {
        self.ln_w(x).exp()
    }

    /// The speed beyond which `c^n w(c)` stays `e^-40` below its maximum (`n = 6K + 2` for a
    /// degree-`K` basis: the highest power in a tensor entry); at least 6.
    pub(crate) fn cutoff(&self, n: usize) -> f64 {
        let n = n as f64;
        let h = |c: f64| n * c.ln() + self.ln_w(c * c);
        let mut c = 0.5;
        let mut peak = h(c);
        let mut peak_c = c;
        loop {
            c *= 1.01;
            let v = h(c);
            if v > peak {
                peak = v;
                peak_c = c;
            } else if v < peak - 40.0 && c > peak_c {
                return c.max(6.0);
            }
        }
    }
}

/// A quadrature rule on a half line `[0, c_max]` (or a symmetric interval), with the nodes and
/// the weights of `∫ c^power g(c) dc ≈ sum_i weights_i g(nodes_i)`.
#[derive(Clone, Debug)]
pub(crate) struct PanelRule {
    /// Nodes.
    pub nodes: Vec<f64>,
    /// Weights (with the power of `c` folded in).
    pub weights: Vec<f64>,
}

/// Panel breakpoints on `[0, c_max]`: width 0.5 up to 3, then growing by 1.25 per panel (the
/// bulk is Gaussian on a scale of one, the tail varies on the scale of `c` itself).
pub(super) fn breakpoints(c_max: f64) -> Vec<f64> {
    let mut breaks = vec![0.0];
    let mut t = 0.0f64;
    while t < c_max {
        let width = if t < 3.0 { 0.5 } else { 0.25 * t };
        t = (t + width).min(c_max);
        if c_max - t < 0.3 * width {
            t = c_max;
        }
        breaks.push(t);
    }
    breaks
}

impl PanelRule {
    /// `∫_0^{c_max} c^power g(c) dc` by `m` Gauss points per panel: Gauss–Jacobi (weight
    /// `c^power`) on the first panel, Gauss–Legendre with `c^power` folded into the weights on
    /// the others.
    pub(crate) fn half_line(c_max: f64, power: f64, m: usize) -> Self {
        let breaks = breakpoints(c_max);
        let legendre = GaussRule::<f64>::legendre(m);
        let jacobi = GaussRule::<f64>::jacobi(m, 0.0, power);
        let mut nodes = Vec::new();
        let mut weights = Vec::new();
        for (i, pair) in breaks.windows(2).enumerate() {
            let (lo, hi) = (pair[0], pair[1]);
            let half = 0.5 * (hi - lo);
            if i == 0 {
                // ∫_0^h c^b g = (h/2)^(b+1) ∫_{-1}^1 (1+x)^b g, and ∫ (1+x)^b = 2^(b+1)/(b+1)
                let total = (2.0 * half).powf(power + 1.0) / (power + 1.0);
                for (x, w) in jacobi.nodes.iter().zip(&jacobi.weights) {
                    nodes.push(half * (1.0 + x));
                    weights.push(total * w);
                }
            } else {
                for (x, w) in legendre.nodes.iter().zip(&legendre.weights) {
                    let c = lo + half * (1.0 + x);
                    nodes.push(c);
                    weights.push(2.0 * half * w * c.powf(power));
                }
            }
        }
        PanelRule { nodes, weights }
    }

    /// `∫ g` over one panel `[lo, hi]` by `m`-point Gauss–Legendre: `(nodes, weights)`.
    pub(crate) fn legendre_on(lo: f64, hi: f64, rule: &GaussRule<f64>) -> (Vec<f64>, Vec<f64>) {
        let half = 0.5 * (hi - lo);
        rule.nodes
            .iter()
            .zip(&rule.weights)
            .map(|(x, w)| (lo + half * (1.0 + x), 2.0 * half * w))
            .unzip()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_line_rule_integrates_gamma_functions() {
        // ∫_0^∞ c^b e^{-c^2} dc = Γ((b+1)/2) / 2 for b = 0, 1, 2, 1/2
        for b in [0.0, 1.0, 2.0, 0.5] {
            let rule = PanelRule::half_line(12.0, b, 12);
            let sum: f64 = rule
                .nodes
                .iter()
                .zip(&rule.weights)
                .map(|(c, w)| w * (-c * c).exp())
                .sum();
            let exact = libm::tgamma((b + 1.0) / 2.0) / 2.0;
            assert!(
                (sum - exact).abs() < 1e-14 * exact,
                "b = {b}: {sum} vs {exact}"
            );
        }
    }

    #[test]
    fn weight_has_the_tail_it_claims() {
        let w = TailWeight::new(State::Cooling, Some(5.0));
        // ln w / c -> -5 far out, Gaussian near zero
        let c: f64 = 1e4;
        assert!((w.ln_w(c * c) / c + 5.0).abs() < 1e-3);
        assert!((w.ln_w(1e-4) / -1e-4 - 1.0).abs() < 1e-5);
        let h = TailWeight::new(State::Heated, Some(2.0));
        assert!((h.ln_w(c * c) / c.powf(1.5) + 2.0).abs() < 1e-3);
        assert_eq!(TailWeight::new(State::Cooling, None).ln_w(2.0), -2.0);
    }
}
