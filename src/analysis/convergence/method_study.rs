//! Error against run time: the three methods at one alpha, each against the exact tensor.

use crate::error::{Result, SonineError};
use crate::expansion::collision::{CollisionMoments, CollisionTensor};
use crate::method::Method;
#[cfg(feature = "report")]
use crate::numeric::format::{format_float, plot_error};
use crate::params::{Restitution, Truncation};
use crate::solve::{Expansion, Precision, Solution, solve_moments};
use crate::{method::montecarlo, method::quadrature};
#[cfg(feature = "report")]
use std::io::Write;
use std::time::Instant;

/// A quantity read off a point.
#[cfg(feature = "report")]
type Metric<'a> = &'a dyn Fn(&MethodPoint) -> Option<f64>;

/// Smallest Monte Carlo run included in the fitted slopes.
pub const SLOPE_MIN_SAMPLES: u64 = 64_000;

/// One (method, setting) of the error-against-time study.
#[derive(Clone, Debug)]
pub struct MethodPoint {
    /// Method and setting.
    pub method: Method,
    /// Wall time of building the collision moments, seconds.
    pub seconds: f64,
    /// Normalized max error of the tensor entries.
    pub tensor_error: f64,
    /// Normalized max standard error (Monte Carlo).
    pub tensor_stderr: Option<f64>,
    /// Relative errors of `a_2 .. a_N` (absent if the solve failed).
    pub coefficient_errors: Option<Vec<f64>>,
}

impl MethodPoint {
    /// Worst relative error over `a_2 .. a_N`.
    pub fn worst_coefficient_error(&self) -> Option<f64> {
        self.coefficient_errors
            .as_ref()
            .map(|e| e.iter().fold(0.0f64, |m, x| m.max(*x)))
    }
}

/// The error-against-time study at one alpha.
#[derive(Clone, Debug)]
pub struct MethodStudy {
    /// The expansion (its method is the exact reference).
    pub expansion: Expansion,
    /// Alpha.
    pub alpha: Restitution,
    /// Points, exact first, then quadrature by nodes, then Monte Carlo by samples.
    pub points: Vec<MethodPoint>,
}

/// The settings of the study for order `N`: quadrature `K = 1 ..= 3N + 4`, Monte Carlo
/// `10^3 * 4^k` samples, `k = 0..=6`, seed `seed`.
pub fn default_settings(truncation: Truncation, seed: u64) -> Vec<Method> {
    let mut methods = vec![Method::Exact];
    methods.extend(
        (1..=Method::exact_nodes(truncation) + 3).map(|nodes| Method::Quadrature { nodes }),
    );
    methods.extend((0..=6).map(|k| Method::MonteCarlo {
        samples: 1000 * 4u64.pow(k),
        seed,
    }));
    methods
}

/// Run `build` and time it: the minimum over repeats for builds faster than 0.2 s (start-up
/// and scheduling noise only ever add time), one run otherwise. Every run gives the same value.
fn timed<T>(build: impl Fn() -> T) -> (T, f64) {
    let start = Instant::now();
    let value = build();
    let mut best = start.elapsed().as_secs_f64();
    let mut spent = best;
    while spent < 0.2 && best < 0.05 {
        let start = Instant::now();
        let _ = build();
        let t = start.elapsed().as_secs_f64();
        best = best.min(t);
        spent += t;
    }
    (value, best)
}

fn tensor_error(approx: &CollisionMoments<f64>, exact: &CollisionMoments<f64>) -> f64 {
    approx
        .mu
        .iter()
        .zip(&exact.mu)
        .map(|(a, e)| {
            let scale = e.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            a.iter()
                .flatten()
                .zip(e.iter().flatten())
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs() / scale))
        })
        .fold(0.0, f64::max)
}

fn normalized_stderr(stderr: &CollisionMoments<f64>, exact: &CollisionMoments<f64>) -> f64 {
    stderr
        .mu
        .iter()
        .zip(&exact.mu)
        .map(|(s, e)| {
            let scale = e.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            s.iter().flatten().fold(0.0f64, |m, x| m.max(x / scale))
        })
        .fold(0.0, f64::max)
}

fn coefficient_errors(solution: &Solution, exact: &[f64]) -> Option<Vec<f64>> {
    solution.coefficients.as_ref().map(|a| {
        a.iter()
            .zip(exact)
            .map(|(x, e)| (x - e).abs() / e.abs())
            .collect()
    })
}

impl MethodStudy {
    /// Run the study: build the collision moments by every method in `settings`, time the build,
    /// and compare tensor and solution with the exact ones.
    pub fn run(expansion: &Expansion, alpha: &Restitution, settings: &[Method]) -> Result<Self> {
        let (dim, truncation, scope) = (
            &expansion.dim(),
            expansion.truncation(),
            expansion.scheme().scope(),
        );
        let start = Instant::now();
        let tensor = CollisionTensor::build(dim, truncation, scope);
        let exact_moments = tensor.at::<f64>(alpha);
        let exact_seconds = start.elapsed().as_secs_f64();
        let exact = expansion
            .clone()
            .with_method(Method::Exact)
            .with_precision(Precision::Double)?
            .solve_with(&tensor, std::slice::from_ref(alpha))?
            .remove(0);
        let exact_a = exact.coefficients.clone().ok_or_else(|| {
            SonineError::invalid(
                "alpha",
                format!(
                    "the exact {} equations have no solution at alpha = {alpha} ({}); pick another alpha or order",
                    expansion.scheme(),
                    exact.status.label()
                ),
            )
        })?;
        let mut points = Vec::with_capacity(settings.len());
        for method in settings {
            let point = match *method {
                Method::Exact => MethodPoint {
                    method: method.clone(),
                    seconds: exact_seconds,
                    tensor_error: 0.0,
                    tensor_stderr: None,
                    coefficient_errors: Some(vec![0.0; exact_a.len()]),
                },
                Method::Quadrature { nodes } => {
                    let (m, seconds) =
                        timed(|| quadrature::moments(dim, truncation, scope, alpha, nodes));
                    let s = solve_moments(&m, dim, expansion.state(), expansion.scheme(), alpha)?;
                    MethodPoint {
                        method: method.clone(),
                        seconds,
                        tensor_error: tensor_error(&m, &exact_moments),
                        tensor_stderr: None,
                        coefficient_errors: coefficient_errors(&s, &exact_a),
                    }
                }
                Method::MonteCarlo { samples, seed } => {
                    let (mc, seconds) =
                        timed(|| montecarlo::moments(dim, truncation, scope, alpha, samples, seed));
                    let s =
                        solve_moments(&mc.mean, dim, expansion.state(), expansion.scheme(), alpha)?;
                    MethodPoint {
                        method: method.clone(),
                        seconds,
                        tensor_error: tensor_error(&mc.mean, &exact_moments),
                        tensor_stderr: Some(normalized_stderr(&mc.stderr, &exact_moments)),
                        coefficient_errors: coefficient_errors(&s, &exact_a),
                    }
                }
            };
            points.push(point);
        }
        Ok(MethodStudy {
            expansion: expansion.clone(),
            alpha: alpha.clone(),
            points,
        })
    }

    /// Least-squares slope of `log(y)` against `log(seconds)` over the Monte Carlo points with
    /// at least [`SLOPE_MIN_SAMPLES`] samples (below that, fixed start-up costs dominate the
    /// time).
    pub fn monte_carlo_slope(&self, y: impl Fn(&MethodPoint) -> Option<f64>) -> Option<f64> {
        let pts: Vec<(f64, f64)> = self
            .points
            .iter()
            .filter(|p| matches!(p.method, Method::MonteCarlo { samples, .. } if samples >= SLOPE_MIN_SAMPLES))
            .filter_map(|p| y(p).filter(|v| *v > 0.0).map(|v| (p.seconds.ln(), v.ln())))
            .collect();
        if pts.len() < 3 {
            return None;
        }
        let n = pts.len() as f64;
        let (mx, my) = (
            pts.iter().map(|p| p.0).sum::<f64>() / n,
            pts.iter().map(|p| p.1).sum::<f64>() / n,
        );
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
        Some(sxy / sxx)
    }

    /// For each method and target, the cheapest setting whose worst `a_p` error reaches it
    /// (settings are ordered by cost): `(method name, target, point)`.
    pub fn fastest(&self, targets: &[f64]) -> Vec<(&'static str, f64, Option<&MethodPoint>)> {
        let mut out = Vec::new();
        for name in ["exact", "quadrature", "montecarlo"] {
            for &target in targets {
                let hit = self
                    .points
                    .iter()
                    .filter(|p| p.method.name() == name)
                    .find(|p| p.worst_coefficient_error().is_some_and(|e| e <= target));
                out.push((name, target, hit));
            }
        }
        out
    }

    /// The study as CSV.
    #[cfg(feature = "report")]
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
        w.flush().map_err(|source| SonineError::Io {
            path: "<convergence>".into(),
            source,
        })
    }

    /// The summary as CSV: per method the cheapest setting reaching `1e-6`, `1e-9`, `1e-12` on
    /// every `a_p`, and the Monte Carlo slopes of error against time.
    #[cfg(feature = "report")]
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
        w.flush().map_err(|source| SonineError::Io {
            path: "<summary>".into(),
            source,
        })
    }

    /// SVG plot: worst `a_p` error and tensor error against build time, log-log (errors that
    /// are exactly zero are drawn at `1e-17`).
    #[cfg(feature = "report")]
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
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::LowerRight)
            .draw()
            .map_err(|e| io(e.to_string()))?;
        root.present().map_err(|e| io(e.to_string()))?;
        Ok(())
    }
}
