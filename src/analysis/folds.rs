//! Where the physical cooling branch ends, per dimension and order (`tables/folds.csv`):
//! the continuation from alpha = 1 to 0 of [`crate::solve`], whose losses are located as folds
//! by [`crate::solve::fold`].

use crate::error::Result;
use crate::expansion::equations::{Scheme, State};
use crate::params::Restitution;

/// Where the physical cooling branch ends, per dimension and order: `tables/folds.csv`.
#[derive(Clone, Debug)]
pub struct FoldRow {
    /// Dimension.
    pub dim: crate::params::Dimension,
    /// Truncation order.
    pub order: usize,
    /// How the continuation from alpha = 1 to 0 ended.
    pub status: crate::solve::Status,
}

/// Follow the cooling branch from alpha = 1 to 0 (adaptive steps, no alpha grid) at every
/// order in `orders` and report how it ends: a located fold, `newton-failed`, or kept to 0.
pub fn fold_table(
    dims: &[crate::params::Dimension],
    orders: std::ops::RangeInclusive<usize>,
) -> Result<Vec<FoldRow>> {
    let zero = [Restitution::from_f64(0.0)?];
    let mut rows = Vec::new();
    for dim in dims {
        for order in orders.clone() {
            let e = crate::solve::Expansion::exact(dim, State::Cooling, Scheme::Nonlinear, order)?;
            let status = e.solve(&zero)?.remove(0).status;
            rows.push(FoldRow {
                dim: dim.clone(),
                order,
                status,
            });
        }
    }
    Ok(rows)
}

/// CSV: `dim, state, order, fold_alpha, outcome` (`fold_alpha` to 10 decimals, empty where no
/// fold was located).
#[cfg(feature = "report")]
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
    w.flush().map_err(|source| crate::error::SonineError::Io {
        path: "<folds>".into(),
        source,
    })
}
