//! The CSV and figure of [`crate::analysis::distribution`] (`tables/distribution_*`).

use crate::analysis::distribution::Profile;
use crate::dsmc::DsmcResult;
use crate::error::Result;
use crate::numeric::float::format::format_float;
use crate::report::flush;
use crate::report::legend;
use crate::report::plot_error;
use std::io::Write;

impl Profile {
    /// CSV: `c, f_over_phi, phi, f, log_f, tail_log, f_err, resolved` (`log_f` empty where
    /// `f <= 0`, any cell empty where its value is not a finite number; `f_err` and `resolved`
    /// empty where the profile has no error estimate, `resolved` false from the first speed
    /// whose estimate exceeds a hundredth of `|f|` on).
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record([
            "c",
            "f_over_phi",
            "phi",
            "f",
            "log_f",
            "tail_log",
            "f_err",
            "resolved",
        ])?;
        let finite = |x: f64| {
            if x.is_finite() {
                format_float(x)
            } else {
                String::new()
            }
        };
        for (i, (((c, r), p), f)) in self
            .c
            .iter()
            .zip(&self.ratio)
            .zip(&self.phi)
            .zip(&self.f)
            .enumerate()
        {
            let error = self.f_error.as_ref().map(|e| e[i]);
            let resolved = self.resolved_at(*c);
            w.write_record([
                format!("{c}"),
                finite(*r),
                format_float(*p),
                format_float(*f),
                if *f > 0.0 {
                    format_float(f.ln())
                } else {
                    String::new()
                },
                self.tail_log(*c).map(format_float).unwrap_or_default(),
                error.map(format_float).unwrap_or_default(),
                resolved.map(|r| r.to_string()).unwrap_or_default(),
            ])?;
        }
        flush(w, "<stdout>")
    }

    /// SVG: `f / phi` on a log scale against `c`, the bulk and the onset of the tail
    /// (`c <= 4`) on the left, the whole grid on the right, with the DSMC histogram's ratio to
    /// the Maxwellian (bins with at least 25 counts, one snapshot per collision per particle)
    /// as points.
    pub fn plot(&self, path: &std::path::Path, dsmc: Option<&DsmcResult>) -> Result<()> {
        use plotters::prelude::*;
        let io = plot_error(path);
        let curve: Vec<(f64, f64)> = self
            .c
            .iter()
            .zip(&self.ratio)
            .filter(|(_, r)| r.is_finite() && **r > 0.0)
            .map(|(c, r)| (*c, *r))
            .collect();
        let points: Vec<(f64, f64)> = dsmc
            .map(|d| {
                let s = &d.setup;
                let samples = (s.particles * s.replicas * s.collisions_per_particle) as f64;
                let width = crate::dsmc::HISTOGRAM_MAX / crate::dsmc::HISTOGRAM_BINS as f64;
                d.histogram_bins()
                    .into_iter()
                    .filter(|(_, h, _)| *h * width * samples >= 25.0)
                    .map(|(c, h, m)| (c, h / m))
                    .collect()
            })
            .unwrap_or_default();
        let c_max = self.c.last().copied().unwrap_or(1.0);
        let root = SVGBackend::new(path, (1200, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| io(e.to_string()))?;
        let (top, bottom) = root.split_vertically(36);
        top.titled(&self.title, ("sans-serif", 18))
            .map_err(|e| io(e.to_string()))?;
        let panels = bottom.split_evenly((1, 2));
        for (panel, right) in panels.iter().zip([c_max.min(4.0), c_max]) {
            let within = |p: &&(f64, f64)| p.0 <= right;
            let (lo, hi) = curve
                .iter()
                .filter(within)
                .chain(points.iter().filter(within))
                .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
            let (lo, hi) = (lo.max(1e-300) / 2.0, hi.min(1e300) * 2.0);
            let mut chart = ChartBuilder::on(panel)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0f64..right, (lo..hi).log_scale())
                .map_err(|e| io(e.to_string()))?;
            chart
                .configure_mesh()
                .x_desc("scaled speed c")
                .y_desc("f / phi")
                .y_label_formatter(&|y| format!("{y:.0e}"))
                .draw()
                .map_err(|e| io(e.to_string()))?;
            let red = RGBColor(200, 30, 30);
            chart
                .draw_series(LineSeries::new(
                    curve.iter().copied().filter(|p| p.0 <= right),
                    red.stroke_width(2),
                ))
                .map_err(|e| io(e.to_string()))?
                .label("theory")
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], red.stroke_width(2))
                });
            if !points.is_empty() {
                let green = RGBColor(20, 140, 60);
                chart
                    .draw_series(
                        points
                            .iter()
                            .filter(within)
                            .map(|p| Circle::new(*p, 3, green.filled())),
                    )
                    .map_err(|e| io(e.to_string()))?
                    .label("DSMC histogram / Maxwellian")
                    .legend(move |(x, y)| Circle::new((x + 10, y), 3, green.filled()));
            }
            legend(&mut chart, SeriesLabelPosition::UpperLeft, 0.85).map_err(&io)?;
        }
        root.present().map_err(|e| io(e.to_string()))?;
        Ok(())
    }
}
