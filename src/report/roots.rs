//! The CSV of a root search ([`crate::solve::roots`]).

use crate::error::Result;
use crate::numeric::float::format::format_float;
use crate::report::flush;
use crate::solve::roots::RootSearch;
use std::io::Write;

impl RootSearch {
    /// The roots as CSV.
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        let mut header: Vec<String> = [
            "dim", "state", "order", "alpha", "root", "class", "hits", "residual", "digits",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        header.extend((2..=self.truncation.order()).map(|p| format!("a{p}")));
        w.write_record(&header)?;
        for (i, r) in self.roots.iter().enumerate() {
            let mut record = vec![
                self.dim.to_string(),
                self.state.to_string(),
                self.truncation.order().to_string(),
                self.alpha.to_string(),
                (i + 1).to_string(),
                r.class.label().to_string(),
                r.hits.to_string(),
                format_float(r.residual),
                format!("{:.1}", r.digits),
            ];
            record.extend(r.x.iter().map(|v| format_float(*v)));
            w.write_record(record)?;
        }
        flush(w, "<roots>")
    }
}
