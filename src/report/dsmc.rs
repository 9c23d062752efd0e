//! The CSVs of a DSMC run ([`crate::dsmc::DsmcResult`]): its estimates and its speed histogram.

use crate::dsmc::{DsmcResult, Estimate};
use crate::error::Result;
use crate::numeric::float::format::format_float;
use crate::report::flush;
use std::io::Write;

impl DsmcResult {
    /// The histogram of the scaled speed as CSV: bin centre `c`, the measured density of `|c|`
    /// (averaged over the bin), the Maxwellian's `Omega_d c^(d-1) pi^(-d/2) exp(-c^2)` averaged
    /// over the same bin (8-point Gauss–Legendre: at small `c` the density `∝ c^(d-1)` is far
    /// from its value at the centre), and their ratio (the departure from the Maxwellian).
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
        flush(w, "<histogram>")
    }

    /// CSV like `sonine solve`: one row with `a2, a2_err, a3, a3_err, a4, a4_err`,
    /// `gamma_ratio, gamma_ratio_err`, the heated `<v^2>` and its noise's bound violations
    /// ([`DsmcResult::violations`], empty cooling), collisions and time.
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
            "noise_violations",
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
        record.push(match s.state {
            crate::expansion::equations::State::Heated => self.violations.to_string(),
            crate::expansion::equations::State::Cooling => String::new(),
        });
        record.push(self.collisions.to_string());
        record.push(format!("{:.3}", self.seconds));
        w.write_record(record)?;
        flush(w, "<stdout>")
    }
}
