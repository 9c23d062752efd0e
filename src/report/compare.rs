//! The CSV of [`crate::analysis::compare`] (`tables/compare_*.csv`).

use crate::analysis::compare::Comparison;
use crate::error::Result;
use crate::expansion::equations::Scheme;
use crate::numeric::float::format::format_float;
use crate::report::cell;
use crate::report::flush;
use std::io::Write;

impl Comparison {
    /// CSV: per alpha the DSMC `a_2, a_3` with errors, every column of the cumulant table, and
    /// the nonlinear verdict with its best estimate of `a_2`.
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        let mut header: Vec<String> = ["alpha", "dsmc_a2", "dsmc_a2_err", "dsmc_a3", "dsmc_a3_err"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        header.extend(self.table.header.iter().skip(1).cloned());
        header.extend(["verdict", "best_order", "a2_best", "a2_best_err"].map(String::from));
        w.write_record(&header)?;
        for (i, ((alpha, cells), d)) in self.table.rows.iter().zip(&self.dsmc).enumerate() {
            let v = self.study.verdict(Scheme::Nonlinear, i);
            let mut record = vec![
                alpha.to_string(),
                format_float(d.a[0].value),
                format_float(d.a[0].error),
                format_float(d.a[1].value),
                format_float(d.a[1].error),
            ];
            record.extend(cells.iter().map(|c| cell(*c)));
            record.extend(v.cells());
            w.write_record(record)?;
        }
        flush(w, "<compare>")
    }
}
