//! Where the physical cooling branch ends, per dimension and order (`tables/folds.csv`):
//! the continuation from alpha = 1 to 0 of [`crate::solve`], whose losses are located as folds
//! by [`crate::solve::continuation::fold`].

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
            let e = crate::solve::Expansion::double(dim, State::Cooling, Scheme::Nonlinear, order)?;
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
