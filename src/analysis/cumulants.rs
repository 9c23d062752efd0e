//! The cumulant tables of `tables/`: `a_2` and `a_3` against alpha, the paper's closed form
//! (`theory.md#eq-a2`, `theory.md#eq-a2h`) beside the linear and nonlinear values at every order of
//! [`TABLE_ORDERS`].

use crate::analysis::convergence::OrderStudy;
use crate::error::{Result, SonineError};
use crate::expansion::closed_forms;
use crate::expansion::equations::{Scheme, State};
use crate::params::{Dimension, Restitution, to_f64};
use crate::solve::Solution;

/// The orders the `tables/` CSVs compare.
pub const TABLE_ORDERS: std::ops::RangeInclusive<usize> = 2..=8;

/// A table of `a_2` and `a_3` against alpha: the paper's closed form beside the linear and
/// nonlinear values at every order of [`TABLE_ORDERS`].
#[derive(Clone, Debug, PartialEq)]
pub struct CumulantTable {
    /// Column names.
    pub header: Vec<String>,
    /// `(alpha, cells)`, one per alpha.
    pub rows: Vec<(Restitution, Vec<Option<f64>>)>,
}

impl CumulantTable {
    /// Compute the table for `d` and `state` on `alphas`.
    pub fn compute(dim: &Dimension, state: State, alphas: &[Restitution]) -> Result<Self> {
        Self::from_study(&OrderStudy::run(dim, state, alphas, *TABLE_ORDERS.end())?)
    }

    /// The table as a view of an order study (solved at least to order 8): nothing is solved
    /// again.
    ///
    /// # Errors
    /// A study solved to less than the table's highest order.
    pub fn from_study(study: &OrderStudy) -> Result<Self> {
        let (dim, state, alphas) = (&study.dim, study.state, &study.alphas);
        let mut header = vec!["alpha".to_string(), "a2_paper".to_string()];
        let mut columns: Vec<Vec<Option<f64>>> = vec![
            alphas
                .iter()
                .map(|a| Some(to_f64(&closed_forms::a2(state, dim, a))))
                .collect(),
        ];
        let mut a3_header = Vec::new();
        let mut a3_columns = Vec::new();
        for scheme in [Scheme::Linear, Scheme::Nonlinear] {
            for order in TABLE_ORDERS {
                let solutions = study.solutions(scheme, order).ok_or_else(|| {
                    SonineError::invalid(
                        "order",
                        format!("the cumulant table needs the study to order {order}"),
                    )
                })?;
                let coefficient =
                    |s: &Solution, p: usize| s.coefficients.as_ref().map(|a| a[p - 2]);
                header.push(format!("a2_{}_N{order}", scheme.name()));
                columns.push(solutions.iter().map(|s| coefficient(s, 2)).collect());
                if order >= 3 {
                    a3_header.push(format!("a3_{}_N{order}", scheme.name()));
                    a3_columns.push(solutions.iter().map(|s| coefficient(s, 3)).collect());
                }
            }
        }
        header.extend(a3_header);
        columns.extend(a3_columns);
        let rows = alphas
            .iter()
            .enumerate()
            .map(|(i, a)| (a.clone(), columns.iter().map(|c| c[i]).collect()))
            .collect();
        Ok(CumulantTable { header, rows })
    }

    /// The figure's file name in `tables/figures/`: `fig1_hcs_d{d}.svg` or `fig2_heated_d{d}.svg`.
    pub fn figure_name(dim: &Dimension, state: State) -> String {
        match state {
            State::Cooling => format!("fig1_hcs_d{dim}.svg"),
            State::Heated => format!("fig2_heated_d{dim}.svg"),
        }
    }

    /// The file name in `tables/`: `a2_d{d}_{state}.csv`.
    pub fn file_name(dim: &Dimension, state: State) -> String {
        format!("a2_d{dim}_{}.csv", state.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table is a view of a study that reaches order 8, and refuses a shorter one.
    #[test]
    fn the_table_needs_the_study_to_order_8() {
        let dim = Dimension::integer(2).unwrap();
        let alphas = Restitution::parse_list("0.5").unwrap();
        let short = OrderStudy::run(&dim, State::Heated, &alphas, 7).unwrap();
        assert!(CumulantTable::from_study(&short).is_err());
        let table = CumulantTable::from_study(&short.extended(8).unwrap()).unwrap();
        assert_eq!(
            table,
            CumulantTable::compute(&dim, State::Heated, &alphas).unwrap()
        );
        // alpha, the paper, 7 orders x 2 schemes of a_2, 6 x 2 of a_3
        assert_eq!(table.header.len(), 2 + 14 + 12);
        assert_eq!(
            table.rows[0].1[0],
            Some(to_f64(&closed_forms::a2(State::Heated, &dim, &alphas[0])))
        );
    }
}
