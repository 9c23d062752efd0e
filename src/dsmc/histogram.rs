//! The histogram of the scaled speed beside the Maxwellian's.

use super::{DsmcResult, HISTOGRAM_BINS, HISTOGRAM_MAX};
use crate::expansion::derived::sphere_area;
use crate::numeric::gauss::GaussRule;

impl DsmcResult {
    /// Per bin of the speed histogram: its centre `c`, the measured density of `|c|`, and the
    /// Maxwellian's averaged over the bin (8-point Gauss–Legendre: at small `c` the density
    /// `∝ c^(d-1)` is far from its value at the centre).
    pub fn histogram_bins(&self) -> Vec<(f64, f64, f64)> {
        let d = self.setup.dim.to_f64();
        let width = HISTOGRAM_MAX / HISTOGRAM_BINS as f64;
        let density = |c: f64| {
            sphere_area(&self.setup.dim)
                * c.powf(d - 1.0)
                * std::f64::consts::PI.powf(-d / 2.0)
                * (-c * c).exp()
        };
        let rule = GaussRule::<f64>::legendre(8);
        self.histogram
            .iter()
            .enumerate()
            .map(|(k, h)| {
                let c = (k as f64 + 0.5) * width;
                (c, *h, rule.integrate(|x| density(c + 0.5 * width * x)))
            })
            .collect()
    }
}
