//! The CSV and figure of [`crate::analysis::cumulants`] (`tables/cumulants_*`).

use crate::analysis::cumulants::{CumulantTable, TABLE_ORDERS};
use crate::error::Result;
use crate::expansion::equations::State;
use crate::params::Dimension;
use crate::report::cell;
use crate::report::flush;
use crate::report::legend;
use crate::report::plot_error;
use std::io::Write;
use std::path::Path;

impl CumulantTable {
    /// Write as CSV.
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut writer = csv::Writer::from_writer(out);
        writer.write_record(&self.header)?;
        for (alpha, cells) in &self.rows {
            let mut record = vec![alpha.to_string()];
            record.extend(cells.iter().map(|c| cell(*c)));
            writer.write_record(record)?;
        }
        flush(writer, "<table>")
    }

    /// The paper's Fig. 1 (cooling) or Fig. 2 (heated) extended: `a_2` against alpha, the
    /// paper's formula beside the linear (blue) and nonlinear (red) values at orders 2..8;
    /// empty cells (lost branches) are gaps. SVG at `path`.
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
            lines.push(("paper, N = 2 closed form".into(), c, BLACK.to_rgba(), 3));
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
        legend(&mut chart, SeriesLabelPosition::UpperRight, 0.85).map_err(&io)?;
        root.present().map_err(|e| io(e.to_string()))?;
        Ok(())
    }
}
