//! The CSVs and figures of [`crate::analysis::convergence`]: error against run time
//! (`tables/convergence_*`) and the truncation-order study (`tables/orders_*`).

use crate::analysis::convergence::{
    MethodPoint, MethodStudy, OrderStudy, STUDY_COEFFICIENTS, Study,
};
use crate::error::Result;
use crate::expansion::equations::Scheme;
use crate::method::Method;
use crate::numeric::float::format::format_float;
use crate::report::cell;
use crate::report::flush;
use crate::report::legend;
use crate::report::plot_error;
use crate::solve::Solution;
use std::io::Write;

/// A quantity read off a point.
type Metric<'a> = &'a dyn Fn(&MethodPoint) -> Option<f64>;

impl MethodStudy {
    /// The study as CSV.
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        let unknowns = self.expansion.truncation().order();
        let mut header: Vec<String> = [
            "method",
            "setting",
            "seconds",
            "tensor_error",
            "tensor_stderr",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        header.extend((2..=unknowns).map(|p| format!("a{p}_error")));
        w.write_record(&header)?;
        for p in &self.points {
            let mut record = vec![
                p.method.name().to_string(),
                p.method.setting(),
                format!("{:.6e}", p.seconds),
                format_float(p.tensor_error),
                p.tensor_stderr.map(format_float).unwrap_or_default(),
            ];
            match &p.coefficient_errors {
                Some(e) => record.extend(e.iter().map(|x| format_float(*x))),
                None => record.extend(std::iter::repeat_n(String::new(), unknowns - 1)),
            }
            w.write_record(record)?;
        }
        flush(w, "<convergence>")
    }

    /// The summary as CSV: per method the cheapest setting reaching `1e-6`, `1e-9`, `1e-12` on
    /// every `a_p`, and the Monte Carlo slopes of error against time.
    pub fn write_summary<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(["method", "measure", "value", "seconds"])?;
        for (name, target, hit) in self.fastest(&[1e-6, 1e-9, 1e-12]) {
            let measure = format!("cheapest_setting_reaching_{target:e}");
            match hit {
                Some(p) => w.write_record([
                    name,
                    &measure,
                    &if p.method.setting().is_empty() {
                        "exact".to_string()
                    } else {
                        p.method.setting()
                    },
                    &format!("{:.6e}", p.seconds),
                ])?,
                None => w.write_record([name, &measure, "not reached", ""])?,
            }
        }
        for (measure, slope) in [
            (
                "slope_log_tensor_error_vs_log_time",
                self.monte_carlo_slope(|p| Some(p.tensor_error)),
            ),
            (
                "slope_log_tensor_stderr_vs_log_time",
                self.monte_carlo_slope(|p| p.tensor_stderr),
            ),
            (
                "slope_log_worst_a_error_vs_log_time",
                self.monte_carlo_slope(|p| p.worst_coefficient_error()),
            ),
        ] {
            w.write_record([
                "montecarlo",
                measure,
                &slope.map(|s| format!("{s:.3}")).unwrap_or_default(),
                "",
            ])?;
        }
        let saturation = self
            .points
            .iter()
            .filter(|p| matches!(p.method, Method::Quadrature { .. }))
            .find(|p| p.tensor_error <= 4.0 * f64::EPSILON);
        w.write_record([
            "quadrature",
            "tensor_exact_to_rounding_from",
            &saturation
                .map(|p| p.method.setting())
                .unwrap_or_else(|| "not reached".into()),
            &saturation
                .map(|p| format!("{:.6e}", p.seconds))
                .unwrap_or_default(),
        ])?;
        flush(w, "<summary>")
    }

    /// SVG plot: worst `a_p` error and tensor error against build time, log-log (errors that
    /// are exactly zero are drawn at `1e-17`).
    pub fn plot(&self, path: &std::path::Path) -> Result<()> {
        use plotters::prelude::*;
        let io = plot_error(path);
        let floor = 1e-17;
        let series = |name: &str, y: Metric| -> Vec<(f64, f64)> {
            self.points
                .iter()
                .filter(|p| p.method.name() == name)
                .filter_map(|p| y(p).map(|v| (p.seconds.max(1e-7), v.max(floor))))
                .collect()
        };
        let all: Vec<(f64, f64)> = ["quadrature", "montecarlo"]
            .iter()
            .flat_map(|n| series(n, &|p| Some(p.tensor_error)))
            .collect();
        let (xmin, xmax) = all
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
        let root = SVGBackend::new(path, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| io(e.to_string()))?;
        let title = format!(
            "d = {}, {}, {} scheme, N = {}, alpha = {}: error against build time",
            self.expansion.dim(),
            self.expansion.state(),
            self.expansion.scheme(),
            self.expansion.truncation().order(),
            self.alpha
        );
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(
                (xmin / 2.0..xmax * 2.0).log_scale(),
                (floor..10.0).log_scale(),
            )
            .map_err(|e| io(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("build time [s]")
            .y_desc("relative error")
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .draw()
            .map_err(|e| io(e.to_string()))?;
        let lines: [(&str, &str, Metric, RGBColor); 4] = [
            (
                "quadrature",
                "quadrature: tensor",
                &|p| Some(p.tensor_error),
                BLUE,
            ),
            (
                "quadrature",
                "quadrature: worst a_p",
                &|p| p.worst_coefficient_error(),
                CYAN,
            ),
            (
                "montecarlo",
                "Monte Carlo: tensor",
                &|p| Some(p.tensor_error),
                RED,
            ),
            (
                "montecarlo",
                "Monte Carlo: worst a_p",
                &|p| p.worst_coefficient_error(),
                MAGENTA,
            ),
        ];
        for (name, label, y, color) in lines {
            let data = series(name, y);
            chart
                .draw_series(LineSeries::new(data.clone(), color.stroke_width(2)))
                .map_err(|e| io(e.to_string()))?
                .label(label)
                .legend(move |(x, yy)| {
                    PathElement::new(vec![(x, yy), (x + 20, yy)], color.stroke_width(2))
                });
            chart
                .draw_series(data.into_iter().map(|p| Circle::new(p, 3, color.filled())))
                .map_err(|e| io(e.to_string()))?;
        }
        // reference line: error ∝ time^(-1/2), through the largest Monte Carlo run
        if let Some(&(t, e)) = series("montecarlo", &|p| Some(p.tensor_error)).last() {
            let reference: Vec<(f64, f64)> = [t / 1000.0, t]
                .iter()
                .map(|&x| (x, (e * (x / t).powf(-0.5)).min(10.0)))
                .collect();
            chart
                .draw_series(LineSeries::new(reference, BLACK.stroke_width(1)))
                .map_err(|e| io(e.to_string()))?
                .label("time^(-1/2)")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1))
                });
        }
        legend(&mut chart, SeriesLabelPosition::LowerRight, 0.8).map_err(&io)?;
        root.present().map_err(|e| io(e.to_string()))?;
        Ok(())
    }
}

impl OrderStudy {
    /// CSV, one row per (scheme, alpha, order): `a_2 .. a_6` (empty above the order), the
    /// derived `gamma_ratio`, `omega_ratio`, `temperature_ratio` (heated), `tail_A`, the differences from the previous order of the same scheme (a coefficient
    /// absent there counts as 0), and the verdict on `a_2` for that (scheme, alpha).
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        let ps: Vec<usize> = (2..=STUDY_COEFFICIENTS.min(self.max_order)).collect();
        let mut header: Vec<String> = [
            "dim",
            "state",
            "scheme",
            "alpha",
            "order",
            "converged",
            "status",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        header.extend(ps.iter().map(|p| format!("a{p}")));
        header.extend(
            ["gamma_ratio", "omega_ratio", "temperature_ratio", "tail_A"].map(String::from),
        );
        header.extend(ps.iter().map(|p| format!("delta_a{p}")));
        header.push("delta_gamma_ratio".into());
        header.extend(["verdict", "best_order", "a2_estimate", "a2_error"].map(String::from));
        w.write_record(&header)?;
        let value =
            |s: &Solution, p: usize| s.coefficients.as_ref().and_then(|a| a.get(p - 2).copied());
        for scheme in [Scheme::Linear, Scheme::Nonlinear] {
            for (index, alpha) in self.alphas.iter().enumerate() {
                let v = self.verdict(scheme, index);
                let mut previous: Option<&Solution> = None;
                for (_, order, sols) in self.rows.iter().filter(|(s, _, _)| *s == scheme) {
                    let s = &sols[index];
                    let mut record = vec![
                        self.dim.to_string(),
                        self.state.to_string(),
                        scheme.to_string(),
                        alpha.to_string(),
                        order.to_string(),
                        s.converged().to_string(),
                        s.status.label(),
                    ];
                    record.extend(ps.iter().map(|&p| cell(value(s, p))));
                    let d = s.derived.as_ref();
                    record.push(cell(d.map(|d| d.gamma_ratio)));
                    record.push(cell(d.map(|d| d.omega_ratio)));
                    record.push(cell(d.and_then(|d| d.temperature_ratio)));
                    record.push(cell(d.and_then(|d| d.tail_coefficient)));
                    let before = previous.filter(|p| p.converged());
                    let delta = |now: Option<f64>, then: Option<f64>| match (now, before) {
                        (Some(x), Some(_)) => Some(x - then.unwrap_or(0.0)),
                        _ => None,
                    };
                    record.extend(
                        ps.iter()
                            .map(|&p| cell(delta(value(s, p), before.and_then(|b| value(b, p))))),
                    );
                    record.push(cell(delta(
                        s.gamma_ratio(),
                        before.and_then(|b| b.gamma_ratio()),
                    )));
                    record.extend(v.cells());
                    w.write_record(record)?;
                    previous = Some(s);
                }
            }
        }
        flush(w, "<convergence>")
    }

    /// SVG: `a_2` against `N`, one curve per alpha, linear and nonlinear side by side (the
    /// vertical range is that of the values with `|a_2| <= 1`; wilder ones run off the chart).
    pub fn plot(&self, path: &std::path::Path) -> Result<()> {
        use plotters::prelude::*;
        let io = plot_error(path);
        let root = SVGBackend::new(path, (1200, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| io(e.to_string()))?;
        let panels = root.split_evenly((1, 2));
        let all: Vec<f64> = [Scheme::Linear, Scheme::Nonlinear]
            .iter()
            .flat_map(|s| (0..self.alphas.len()).flat_map(move |i| self.a2_sequence(*s, i).1))
            .collect();
        // values beyond |a_2| = 1 (wild high-order truncations) run off the chart
        let (lo, hi) = all
            .iter()
            .filter(|v| v.abs() <= 1.0)
            .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
        let pad = 0.05 * (hi - lo).max(1e-6);
        // the orders take the left 3/4 of the axis; the legend sits in the empty right quarter,
        // clear of the high orders where the sequences part
        let last = self.max_order as f64 + 0.5;
        let room = (last - 1.5) / 3.0;
        for (panel, scheme) in panels.iter().zip([Scheme::Linear, Scheme::Nonlinear]) {
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!(
                        "d = {}, {}, {} scheme: a_2 against N",
                        self.dim, self.state, scheme
                    ),
                    ("sans-serif", 18),
                )
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(1.5f64..last + room, (lo - pad)..(hi + pad))
                .map_err(|e| io(e.to_string()))?;
            chart
                .configure_mesh()
                .x_desc("truncation order N")
                .y_desc("a_2")
                .x_label_formatter(&|x| {
                    if *x < last {
                        format!("{x:.0}")
                    } else {
                        String::new()
                    }
                })
                .draw()
                .map_err(|e| io(e.to_string()))?;
            for (i, alpha) in self.alphas.iter().enumerate() {
                let (orders, values) = self.a2_sequence(scheme, i);
                let color = Palette99::pick(i).to_rgba();
                let data: Vec<(f64, f64)> = orders.iter().map(|o| *o as f64).zip(values).collect();
                chart
                    .draw_series(LineSeries::new(data.clone(), color.stroke_width(2)))
                    .map_err(|e| io(e.to_string()))?
                    .label(format!("alpha = {alpha}"))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                    });
                chart
                    .draw_series(data.into_iter().map(|p| Circle::new(p, 3, color.filled())))
                    .map_err(|e| io(e.to_string()))?;
            }
            legend(&mut chart, SeriesLabelPosition::UpperRight, 0.85).map_err(&io)?;
        }
        root.present().map_err(|e| io(e.to_string()))?;
        Ok(())
    }
}

impl Study {
    /// The study's CSV table (`sonine convergence`).
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        match self {
            Study::Method(study) => study.write(out),
            Study::Order(study) => study.write(out),
            Study::Tail {
                expansion,
                solutions,
            } => crate::report::tail::write_orders(out, expansion, solutions),
        }
    }

    /// The method study's summary (fastest setting per target, slopes); nothing for the others.
    pub fn write_summary<W: Write>(&self, out: W) -> Result<()> {
        match self {
            Study::Method(study) => study.write_summary(out),
            _ => Ok(()),
        }
    }

    /// The study's SVG figure at `path`.
    pub fn plot(&self, path: &std::path::Path) -> Result<()> {
        match self {
            Study::Method(study) => study.plot(path),
            Study::Order(study) => study.plot(path),
            Study::Tail { solutions, .. } => crate::report::tail::plot_orders(path, solutions),
        }
    }
}
