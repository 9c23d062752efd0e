//! The cumulant tables of `tables/`: `a_2` and `a_3` against alpha, the paper's closed form
//! (`eq:a2`, `eq:a2h`) beside the linear and nonlinear values at every order of
//! [`TABLE_ORDERS`].

use crate::analysis::convergence::OrderStudy;
use crate::error::{Result, SonineError};
use crate::expansion::closed_forms;
use crate::expansion::equations::{Scheme, State};
#[cfg(feature = "report")]
use crate::numeric::format::{cell, plot_error};
use crate::params::{Dimension, Restitution, to_f64};
use crate::solve::Solution;
#[cfg(feature = "report")]
use std::io::Write;
#[cfg(feature = "report")]
use std::path::Path;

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

    /// Write as CSV.
    #[cfg(feature = "report")]
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut writer = csv::Writer::from_writer(out);
        writer.write_record(&self.header)?;
        for (alpha, cells) in &self.rows {
            let mut record = vec![alpha.to_string()];
            record.extend(cells.iter().map(|c| cell(*c)));
            writer.write_record(record)?;
        }
        writer.flush().map_err(|source| SonineError::Io {
            path: "<table>".into(),
            source,
        })
    }

    /// The paper's Fig. 1 (cooling) or Fig. 2 (heated) extended: `a_2` against alpha, the
    /// paper's formula beside the linear (blue) and nonlinear (red) values at orders 2..8;
    /// empty cells (lost branches) are gaps. SVG at `path`.
    #[cfg(feature = "report")]
    pub fn plot(&self, dim: &Dimension, state: State, path: &Path) -> Result<()> {
        use plotters::prelude::*;
        let io = plot_error(path);
        let column = |name: &str| self.header.iter().position(|h| h == name).map(|i| i - 1);
        let series = |c: usize| -> Vec<Vec<(f64, f64)>> {
            // contiguous runs of present values
            let mut runs = vec![Vec::new()];
            for (alpha, cells) in &self.rows {
                match cells[c] {
                    Some(v) if v.abs() <= 0.5 => {
                        runs.last_mut().expect("one run").push((alpha.to_f64(), v))
                    }
                    _ => runs.push(Vec::new()),
                }
            }
            runs.into_iter().filter(|r| r.len() > 1).collect()
        };
        let all: Vec<f64> = (0..self.header.len() - 1)
            .filter(|&c| self.header[c + 1].starts_with("a2"))
            .flat_map(|c| series(c).into_iter().flatten().map(|p| p.1))
            .collect();
        let (lo, hi) = all
            .iter()
            .fold((0.0f64, 0.0f64), |(a, b), v| (a.min(*v), b.max(*v)));
        let pad = 0.05 * (hi - lo);
        let root = SVGBackend::new(path, (1000, 650)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| io(e.to_string()))?;
        let figure = match state {
            State::Cooling => "Fig. 1: homogeneous cooling state",
            State::Heated => "Fig. 2: white-noise heated state",
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{figure}, d = {dim}: fourth cumulant a_2 against alpha"),
                ("sans-serif", 20),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .build_cartesian_2d(0.0f64..1.0, (lo - pad)..(hi + pad))
            .map_err(|e| io(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("coefficient of restitution alpha")
            .y_desc("a_2")
            .draw()
            .map_err(|e| io(e.to_string()))?;
        let mut lines: Vec<(String, usize, RGBAColor, u32)> = Vec::new();
        if let Some(c) = column("a2_paper") {
            lines.push(("paper, eq:a2 / eq:a2h".into(), c, BLACK.to_rgba(), 3));
        }
        for (scheme, base) in [
            ("linear", (30u8, 90u8, 220u8)),
            ("nonlinear", (220u8, 40u8, 40u8)),
        ] {
            for order in TABLE_ORDERS {
                if let Some(c) = column(&format!("a2_{scheme}_N{order}")) {
                    let fade = 0.35 + 0.65 * (order - 2) as f64 / 6.0;
                    let shade = |x: u8| (255.0 - (255.0 - x as f64) * fade) as u8;
                    let color = RGBColor(shade(base.0), shade(base.1), shade(base.2)).to_rgba();
                    lines.push((format!("{scheme} N = {order}"), c, color, 1));
                }
            }
        }
        for (label, c, color, width) in lines {
            for (k, run) in series(c).into_iter().enumerate() {
                let drawn = chart
                    .draw_series(LineSeries::new(run, color.stroke_width(width)))
                    .map_err(|e| io(e.to_string()))?;
                if k == 0 {
                    drawn.label(label.clone()).legend(move |(x, y)| {
                        PathElement::new(
                            vec![(x, y), (x + 20, y)],
                            color.stroke_width(width.max(2)),
                        )
                    });
                }
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| io(e.to_string()))?;
        root.present().map_err(|e| io(e.to_string()))?;
        Ok(())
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
