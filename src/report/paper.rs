//! The report of [`crate::analysis::paper`] (`tables/paper.txt`).

use crate::analysis::paper::PaperLine;
use crate::numeric::float::format::format_float;

/// The report as an aligned text table, or as CSV.
pub fn write_report<W: std::io::Write>(
    lines: &[PaperLine],
    csv_format: bool,
    mut out: W,
) -> crate::error::Result<()> {
    let io = |source| crate::error::SonineError::io("<stdout>", source);
    if csv_format {
        let mut w = csv::Writer::from_writer(out);
        w.write_record([
            "quantity",
            "paper",
            "at_paper_order",
            "rounded",
            "matches",
            "best",
            "best_how",
            "note",
        ])?;
        for l in lines {
            w.write_record([
                l.quantity.clone(),
                l.paper.clone(),
                format_float(l.at_paper_order),
                l.rounded.clone(),
                l.matches.to_string(),
                l.best.map(format_float).unwrap_or_default(),
                l.best_how.clone(),
                l.note.clone(),
            ])?;
        }
        return w.flush().map_err(io);
    }
    for l in lines {
        writeln!(
            out,
            "{:<48} paper {:<30} sonine {:<10} {}  best {}{}",
            l.quantity,
            l.paper,
            l.rounded,
            if l.matches { "ok " } else { "DIFFERS" },
            l.best
                .map(|b| format!("{b:.5} ({})", l.best_how))
                .unwrap_or_else(|| "-".into()),
            if l.note.is_empty() {
                String::new()
            } else {
                format!("\n{:<48} note: {}", "", l.note)
            }
        )
        .map_err(io)?;
    }
    Ok(())
}
