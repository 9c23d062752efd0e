//! The CSV of [`crate::analysis::folds`] (`tables/folds.csv`).

use crate::analysis::folds::FoldRow;
use crate::error::Result;
use crate::report::flush;

/// CSV: `dim, state, order, fold_alpha, outcome` (`fold_alpha` to 10 decimals, empty where no
/// fold was located).
pub fn write_fold_table<W: std::io::Write>(rows: &[FoldRow], out: W) -> Result<()> {
    use crate::solve::Status;
    let mut w = csv::Writer::from_writer(out);
    w.write_record(["dim", "state", "order", "fold_alpha", "outcome"])?;
    for r in rows {
        let (alpha, outcome) = match &r.status {
            Status::BranchLost { at } => (format!("{at:.10}"), "fold".to_string()),
            Status::Converged => (String::new(), "branch-kept-to-alpha=0".to_string()),
            other => (String::new(), other.label()),
        };
        w.write_record([
            r.dim.to_string(),
            "hcs".to_string(),
            r.order.to_string(),
            alpha,
            outcome,
        ])?;
    }
    flush(w, "<folds>")
}
