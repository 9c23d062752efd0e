//! The CSV of [`crate::analysis::stability`] (`tables/stability.csv`).

use crate::analysis::stability::StabilityRow;
use crate::error::Result;
use crate::report::cell;
use crate::report::flush;
use std::io::Write;

/// The report as CSV.
pub fn write<W: Write>(rows: &[StabilityRow], out: W) -> Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record([
        "case",
        "dim",
        "state",
        "scheme",
        "order",
        "alpha",
        "converged",
        "status",
        "condition",
        "residual",
        "digits",
        "digits_dd",
        "f64_vs_dd",
        "a2",
        "a2_dd",
        "seconds",
    ])?;
    let digits = |x: Option<f64>| x.map(|d| format!("{d:.1}")).unwrap_or_default();
    for r in rows {
        let e = &r.case.expansion;
        w.write_record([
            r.case.name.to_string(),
            e.dim().to_string(),
            e.state().to_string(),
            e.scheme().to_string(),
            e.truncation().order().to_string(),
            r.case.alpha.to_string(),
            r.double.converged().to_string(),
            r.double.status.label(),
            cell(r.condition),
            cell(r.double.residual),
            digits(r.double.digits),
            digits(r.double_double.digits),
            cell(r.difference),
            cell(r.double.coefficients.as_ref().map(|a| a[0])),
            cell(r.double_double.coefficients.as_ref().map(|a| a[0])),
            format!("{:.6e}", r.seconds),
        ])?;
    }
    flush(w, "<stability>")
}
