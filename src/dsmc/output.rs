//! A run's output: the CSV row of `sonine dsmc` and the histogram of the scaled speed beside
//! the Maxwellian's.

#[cfg(feature = "report")]
use super::Estimate;
use super::{DsmcResult, HISTOGRAM_BINS, HISTOGRAM_MAX};
#[cfg(feature = "report")]
use crate::error::{Result, SonineError};
use crate::expansion::derived::sphere_area;
#[cfg(feature = "report")]
use crate::numeric::format::format_float;
use crate::numeric::gauss::GaussRule;
#[cfg(feature = "report")]
use std::io::Write;

impl DsmcResult {
    /// The histogram of the scaled speed as CSV: bin centre `c`, the measured density of `|c|`
    /// (averaged over the bin), the Maxwellian's `Omega_d c^(d-1) pi^(-d/2) exp(-c^2)` averaged
    /// over the same bin (8-point Gauss–Legendre: at small `c` the density `∝ c^(d-1)` is far
    /// from its value at the centre), and their ratio (the departure from the Maxwellian).
    #[cfg(feature = "report")]
    pub fn write_histogram<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(["c", "density", "maxwell", "ratio"])?;
        for (c, h, maxwell) in self.histogram_bins() {
            w.write_record([
                format!("{c:.3}"),
                format_float(h),
                format_float(maxwell),
                if h > 0.0 {
                    format_float(h / maxwell)
                } else {
                    String::new()
                },
            ])?;
        }
        w.flush().map_err(|source| SonineError::Io {
            path: "<histogram>".into(),
            source,
        })
    }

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

    /// CSV like `sonine solve`: one row with `a2, a2_err, a3, a3_err, a4, a4_err`,
    /// `gamma_ratio, gamma_ratio_err`, the heated `<v^2>`, collisions and time.
    #[cfg(feature = "report")]
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record([
            "dim",
            "state",
            "alpha",
            "particles",
            "replicas",
            "collisions_per_particle",
            "relaxation",
            "seed",
            "a2",
            "a2_err",
            "a3",
            "a3_err",
            "a4",
            "a4_err",
            "gamma_ratio",
            "gamma_ratio_err",
            "mean_square_speed",
            "mean_square_speed_err",
            "collisions",
            "seconds",
        ])?;
        let s = &self.setup;
        let pair = |e: Option<Estimate>| match e {
            Some(e) => [format_float(e.value), format_float(e.error)],
            None => [String::new(), String::new()],
        };
        let mut record = vec![
            s.dim.to_string(),
            s.state.to_string(),
            s.alpha.to_string(),
            s.particles.to_string(),
            s.replicas.to_string(),
            s.collisions_per_particle.to_string(),
            s.relaxation.to_string(),
            s.seed.to_string(),
        ];
        for e in self.a {
            record.extend(pair(Some(e)));
        }
        record.extend(pair(self.gamma_ratio));
        record.extend(pair(self.mean_square_speed));
        record.push(self.collisions.to_string());
        record.push(format!("{:.3}", self.seconds));
        w.write_record(record)?;
        w.flush().map_err(|source| SonineError::Io {
            path: "<stdout>".into(),
            source,
        })
    }
}
