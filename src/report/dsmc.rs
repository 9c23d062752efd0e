//! The CSVs of a DSMC run ([`crate::dsmc::DsmcResult`]): its estimates and its speed histogram.

use crate::dsmc::{DsmcResult, DsmcSetup, Estimate};
use crate::error::{OutputError, Result, SonineError};
use crate::expansion::equations::State;
use crate::numeric::float::format::format_float;
use crate::params::{Dimension, Restitution};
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
        write_runs(std::slice::from_ref(self), out)
    }

    /// The cells of [`DsmcResult::write`]'s row.
    fn record(&self) -> Vec<String> {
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
            State::Heated => self.violations.to_string(),
            State::Cooling => String::new(),
        });
        record.push(self.collisions.to_string());
        record.push(format!("{:.3}", self.seconds));
        record
    }
}

/// The columns of [`DsmcResult::write`].
const COLUMNS: [&str; 21] = [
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
];

/// Several runs as CSV, one row each in the columns of [`DsmcResult::write`].
pub(crate) fn write_runs<W: Write>(runs: &[DsmcResult], out: W) -> Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record(COLUMNS)?;
    for run in runs {
        w.write_record(run.record())?;
    }
    flush(w, "<stdout>")
}

/// Runs written by [`write_runs`] read back (without their histograms): the setup, the
/// estimates, the violations, collisions and time. `path` names the file in errors.
///
/// # Errors
/// [`OutputError::Reference`] for a file that is not such a table.
pub(crate) fn read_runs(text: &str, path: &str) -> Result<Vec<DsmcResult>> {
    let bad = |message: String| -> SonineError {
        OutputError::Reference {
            path: path.to_string(),
            message,
        }
        .into()
    };
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers()?.clone();
    if header.iter().ne(COLUMNS) {
        return Err(bad(format!("the columns are not {}", COLUMNS.join(","))));
    }
    reader
        .records()
        .enumerate()
        .map(|(i, record)| {
            let record = record?;
            let row = i + 2;
            let cell = |k: usize| record.get(k).unwrap_or("");
            let number = |k: usize| -> Result<f64> {
                cell(k)
                    .parse::<f64>()
                    .map_err(|_| bad(format!("line {row}: {} is not a number", COLUMNS[k])))
            };
            let count = |k: usize| -> Result<u64> {
                cell(k)
                    .parse::<u64>()
                    .map_err(|_| bad(format!("line {row}: {} is not a whole number", COLUMNS[k])))
            };
            let estimate = |k: usize| -> Result<Estimate> {
                Ok(Estimate {
                    value: number(k)?,
                    error: number(k + 1)?,
                })
            };
            let optional = |k: usize| -> Result<Option<Estimate>> {
                if cell(k).is_empty() {
                    Ok(None)
                } else {
                    estimate(k).map(Some)
                }
            };
            let setup = DsmcSetup {
                dim: Dimension::parse(cell(0))?,
                state: cell(1).parse()?,
                alpha: Restitution::parse(cell(2))?,
                particles: count(3)? as usize,
                replicas: count(4)? as usize,
                collisions_per_particle: count(5)? as usize,
                relaxation: count(6)? as usize,
                seed: count(7)?,
            };
            Ok(DsmcResult {
                violations: if cell(18).is_empty() { 0 } else { count(18)? },
                a: [estimate(8)?, estimate(10)?, estimate(12)?],
                gamma_ratio: optional(14)?,
                mean_square_speed: optional(16)?,
                histogram: Vec::new(),
                collisions: count(19)?,
                seconds: number(20)?,
                setup,
            })
        })
        .collect()
}
