//! The CSV and figure of [`crate::analysis::beyond`] (`tables/beyond_*`).

use crate::analysis::beyond::{Beyond, agrees};
use crate::dsmc::Estimate;
use crate::error::Result;
use crate::numeric::float::format::format_float;
use crate::report::cell;
use crate::report::flush;
use crate::report::legend;
use crate::report::plot_error;
use std::io::Write;

impl Beyond {
    /// CSV, one row per alpha (DSMC cells empty when not run).
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(self.header())?;
        for (i, row) in self.rows.iter().enumerate() {
            let dsmc = self.dsmc.get(i);
            let est = |k: usize| dsmc.map(|d| d.a[k]);
            let tail = row.tail.coefficients();
            let errors = row.tail.errors();
            let [verdict, order, a2, a2_err] = row.sonine.cells();
            let mut record = vec![row.alpha.to_string()];
            for k in 0..2 {
                record.push(cell(est(k).map(|e| e.value)));
                record.push(cell(est(k).map(|e| e.error)));
            }
            record.extend([format_float(row.paper_a2), verdict, order, a2, a2_err]);
            record.push(cell(row.sonine_a3));
            record.push(cell(row.tail.tail_scale));
            record.push(cell(self.tail.tail_coefficient(&row.tail)));
            record.push(row.tail.order.to_string());
            record.push(row.tail.verdicts[0].kind.label().to_string());
            for k in 0..2 {
                record.push(cell(tail.map(|a| a[k])));
                record.push(cell(errors.as_ref().map(|e| e[k])));
            }
            record.push(match (tail, dsmc) {
                (Some(t), Some(d)) => agrees(t, &d.a).to_string(),
                _ => String::new(),
            });
            w.write_record(record)?;
        }
        flush(w, "<beyond>")
    }

    /// SVG: `a_2(alpha)` and `a_3(alpha)`: the tail basis and the paper as curves, the best
    /// Sonine estimate as open circles, DSMC as points with error bars.
    pub fn plot(&self, path: &std::path::Path) -> Result<()> {
        use plotters::prelude::*;
        let io = plot_error(path);
        let root = SVGBackend::new(path, (1200, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| io(e.to_string()))?;
        let panels = root.split_evenly((1, 2));
        for (k, panel) in panels.iter().enumerate() {
            let tail: Vec<(f64, f64)> = self
                .rows
                .iter()
                .filter_map(|r| r.tail.coefficients().map(|a| (r.alpha.to_f64(), a[k])))
                .collect();
            let sonine: Vec<(f64, f64)> = self
                .rows
                .iter()
                .filter_map(|r| {
                    let v = if k == 0 {
                        r.sonine.estimate
                    } else {
                        r.sonine_a3
                    };
                    v.map(|v| (r.alpha.to_f64(), v))
                })
                .collect();
            let paper: Vec<(f64, f64)> = if k == 0 {
                self.rows
                    .iter()
                    .map(|r| (r.alpha.to_f64(), r.paper_a2))
                    .collect()
            } else {
                Vec::new()
            };
            let dsmc: Vec<(f64, Estimate)> = self
                .rows
                .iter()
                .zip(&self.dsmc)
                .map(|(r, d)| (r.alpha.to_f64(), d.a[k]))
                .collect();
            let values = tail
                .iter()
                .chain(&paper)
                .map(|p| p.1)
                .chain(dsmc.iter().map(|p| p.1.value))
                .chain(sonine.iter().map(|p| p.1));
            let (lo, hi) = values.fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
            let pad = 0.08 * (hi - lo).max(1e-6);
            let name = if k == 0 { "a_2" } else { "a_3" };
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!("d = {}, {}: {name} against alpha", self.dim, self.state),
                    ("sans-serif", 18),
                )
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0f64..1.0, (lo - pad)..(hi + pad))
                .map_err(|e| io(e.to_string()))?;
            chart
                .configure_mesh()
                .x_desc("coefficient of restitution alpha")
                .y_desc(name)
                .draw()
                .map_err(|e| io(e.to_string()))?;
            let red = RGBColor(200, 30, 30);
            chart
                .draw_series(LineSeries::new(tail, red.stroke_width(2)))
                .map_err(|e| io(e.to_string()))?
                .label(format!("tail basis, K = {}", self.tail.order()))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], red.stroke_width(2))
                });
            if !paper.is_empty() {
                chart
                    .draw_series(LineSeries::new(paper, BLACK.stroke_width(1)))
                    .map_err(|e| io(e.to_string()))?
                    .label("paper, N = 2 closed form")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
            }
            let blue = RGBColor(30, 90, 220);
            chart
                .draw_series(
                    sonine
                        .iter()
                        .map(|p| Circle::new(*p, 4, blue.stroke_width(1))),
                )
                .map_err(|e| io(e.to_string()))?
                .label("best Sonine (nonlinear, N <= 12)")
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, blue.stroke_width(1)));
            let green = RGBColor(20, 140, 60);
            chart
                .draw_series(dsmc.iter().map(|(a, e)| {
                    ErrorBar::new_vertical(
                        *a,
                        e.value - e.error,
                        e.value,
                        e.value + e.error,
                        green.filled(),
                        6,
                    )
                }))
                .map_err(|e| io(e.to_string()))?
                .label("DSMC (±1 sigma)")
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, green.filled()));
            chart
                .draw_series(
                    dsmc.iter()
                        .map(|(a, e)| Circle::new((*a, e.value), 3, green.filled())),
                )
                .map_err(|e| io(e.to_string()))?;
            legend(
                &mut chart,
                if k == 0 {
                    SeriesLabelPosition::UpperRight
                } else {
                    SeriesLabelPosition::LowerRight
                },
                0.85,
            )
            .map_err(&io)?;
        }
        root.present().map_err(|e| io(e.to_string()))?;
        Ok(())
    }
}
