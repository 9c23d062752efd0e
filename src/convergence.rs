//! Convergence reports: error against run time for the three methods, and the change of the
//! solution with truncation order.
//!
//! Errors are measured against the exact method:
//! - `tensor_error`: `max_{q,k,l} |M_{2q}[k][l] - exact| / max_{k,l} |exact M_{2q}[k][l]|` over
//!   the entries the scheme needs (each `p = 2q` normalized by its largest entry, since single
//!   entries can vanish);
//! - `tensor_stderr`: the same normalization of the Monte Carlo standard errors;
//! - `a{p}_error`: `|a_p - a_p^exact| / |a_p^exact|` of the solved coefficients (same scheme).

use crate::collision::{CollisionMoments, CollisionTensor};
use crate::equations::{Scheme, State};
use crate::error::{Result, SonineError};
use crate::format::format_float;
#[cfg(feature = "report")]
use crate::format::{cell, plot_error};
use crate::method::Method;
use crate::params::{Dimension, Restitution, Truncation};
use crate::solve::{Expansion, Precision, Solution, solve_moments};
use crate::{montecarlo, quadrature};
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

/// How a sequence of truncations behaves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VerdictKind {
    /// Successive differences shrink to the last order.
    Converged,
    /// Differences shrink, then grow: the series is asymptotic; best at the smallest one.
    Asymptotic,
    /// No shrinking run: the first difference is the smallest.
    Diverging,
    /// Fewer than three orders have a solution.
    Undetermined,
}

impl VerdictKind {
    /// CSV label.
    pub fn label(self) -> &'static str {
        match self {
            VerdictKind::Converged => "converged",
            VerdictKind::Asymptotic => "asymptotic",
            VerdictKind::Diverging => "diverging",
            VerdictKind::Undetermined => "undetermined",
        }
    }
}

/// The verdict on one sequence, with the best estimate and its error bar.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// Which behaviour.
    pub kind: VerdictKind,
    /// The order of the estimate.
    pub best_order: Option<usize>,
    /// The estimate.
    pub estimate: Option<f64>,
    /// Its error bar.
    pub error: Option<f64>,
}

impl Verdict {
    /// CSV cells `verdict, best_order, a2_estimate, a2_error`.
    pub fn cells(&self) -> [String; 4] {
        [
            self.kind.label().to_string(),
            self.best_order.map(|o| o.to_string()).unwrap_or_default(),
            self.estimate.map(format_float).unwrap_or_default(),
            self.error.map(format_float).unwrap_or_default(),
        ]
    }
}

/// The verdict rule, on the values `v_N` at the orders that have a solution:
///
/// 1. differences `d_i = |v_i - v_{i-1}|` between successive available orders, each at least
///    the noise floor `1e-13 max |v|`;
/// 2. **converged** if the smallest difference is the last one, smaller than the one before,
///    and every difference in the second half of the sequence is below the first one (the
///    series settles, rather than wandering off and back): estimate `v_last`, error the
///    geometric tail `d_last r / (1 - r)` with `r` the largest of the last two ratios
///    `d_i / d_{i-1}` (just `d_last` if `r >= 1`); also when the last difference is at the
///    noise floor;
/// 3. **asymptotic** if the smallest difference `d_m` is interior and smaller than the first:
///    optimal truncation the order of `v_m`, estimate `v_m`, error `d_m`;
/// 4. **diverging** if the first difference is the smallest (no shrinking run);
/// 5. **undetermined** with fewer than three values.
pub fn verdict(orders: &[usize], values: &[f64]) -> Verdict {
    verdict_with_floor(orders, values, 1e-13)
}

/// [`verdict`] with the noise floor `floor max |v|` (instead of `1e-13 max |v|`): for
/// sequences whose members carry more than rounding noise.
pub fn verdict_with_floor(orders: &[usize], values: &[f64], floor: f64) -> Verdict {
    let undetermined = Verdict {
        kind: VerdictKind::Undetermined,
        best_order: None,
        estimate: None,
        error: None,
    };
    if values.len() < 3 {
        return undetermined;
    }
    let floor = floor * values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let d: Vec<f64> = values
        .windows(2)
        .map(|w| (w[1] - w[0]).abs().max(floor))
        .collect();
    let m = (0..d.len()).fold(0, |best, i| if d[i] < d[best] { i } else { best });
    let last = d.len() - 1;
    let settles = d[d.len() / 2..].iter().all(|x| *x < d[0]);
    if m == last && d[last] < d[last - 1] && settles || d[last] <= floor {
        let ratios: Vec<f64> = d.windows(2).rev().take(2).map(|w| w[1] / w[0]).collect();
        let r = ratios.iter().fold(0.0f64, |a, b| a.max(*b));
        let tail = if r < 1.0 {
            d[last] * r / (1.0 - r)
        } else {
            d[last]
        };
        return Verdict {
            kind: VerdictKind::Converged,
            best_order: orders.last().copied(),
            estimate: values.last().copied(),
            error: Some(tail.max(floor)),
        };
    }
    if m > 0 && m < last && d[m] < d[0] {
        return Verdict {
            kind: VerdictKind::Asymptotic,
            best_order: Some(orders[m + 1]),
            estimate: Some(values[m + 1]),
            error: Some(d[m]),
        };
    }
    Verdict {
        kind: VerdictKind::Diverging,
        best_order: None,
        estimate: None,
        error: None,
    }
}

/// The change of the solution with truncation order, per alpha, in both schemes (exact
/// method), with a verdict per alpha and scheme on `a_2`.
#[derive(Clone, Debug)]
pub struct OrderStudy {
    /// Dimension.
    pub dim: Dimension,
    /// State.
    pub state: State,
    /// Alphas.
    pub alphas: Vec<Restitution>,
    /// Highest order.
    pub max_order: usize,
    /// `(scheme, order, one solution per alpha)`.
    pub rows: Vec<(Scheme, usize, Vec<Solution>)>,
}

/// Coefficients shown by the order study: `a_2 .. a_6`.
pub const STUDY_COEFFICIENTS: usize = 6;

impl OrderStudy {
    /// Solve at orders `2..=max_order` in both schemes at every alpha.
    pub fn run(
        dim: &Dimension,
        state: State,
        alphas: &[Restitution],
        max_order: usize,
    ) -> Result<Self> {
        OrderStudy {
            dim: dim.clone(),
            state,
            alphas: alphas.to_vec(),
            max_order: 1,
            rows: Vec::new(),
        }
        .extended(max_order)
    }

    /// The study extended to `max_order` at its alphas: only the orders above its own are
    /// solved (a study at or above `max_order` is returned as it is).
    pub fn extended(self, max_order: usize) -> Result<Self> {
        let mut old = self.rows.into_iter();
        let mut rows = Vec::new();
        for scheme in [Scheme::Linear, Scheme::Nonlinear] {
            for order in 2..=max_order.max(self.max_order) {
                if order <= self.max_order {
                    rows.push(old.next().expect("a study holds every (scheme, order)"));
                } else {
                    let expansion = Expansion::exact(&self.dim, self.state, scheme, order)?;
                    rows.push((scheme, order, expansion.solve(&self.alphas)?));
                }
            }
        }
        Ok(OrderStudy {
            max_order: max_order.max(self.max_order),
            rows,
            ..self
        })
    }

    /// The same study at `alphas` (each one of this study's) and orders up to `max_order`: a
    /// view, nothing is solved again.
    ///
    /// # Errors
    /// An alpha that is not one of the study's, or `max_order` above the study's.
    pub fn restricted(&self, alphas: &[Restitution], max_order: usize) -> Result<OrderStudy> {
        if max_order > self.max_order {
            return Err(SonineError::invalid(
                "order",
                format!(
                    "the study was solved up to order {}, not {max_order}",
                    self.max_order
                ),
            ));
        }
        let index = alphas
            .iter()
            .map(|a| {
                self.alphas.iter().position(|b| b == a).ok_or_else(|| {
                    SonineError::invalid("alpha", format!("{a} is not one of the study's alphas"))
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let rows = self
            .rows
            .iter()
            .filter(|(_, order, _)| *order <= max_order)
            .map(|(scheme, order, solutions)| {
                (
                    *scheme,
                    *order,
                    index.iter().map(|&i| solutions[i].clone()).collect(),
                )
            })
            .collect();
        Ok(OrderStudy {
            dim: self.dim.clone(),
            state: self.state,
            alphas: alphas.to_vec(),
            max_order,
            rows,
        })
    }

    /// The solutions of `scheme` at `order`, one per alpha (`None` above the study's order).
    pub fn solutions(&self, scheme: Scheme, order: usize) -> Option<&[Solution]> {
        self.rows
            .iter()
            .find(|(s, o, _)| *s == scheme && *o == order)
            .map(|(_, _, solutions)| solutions.as_slice())
    }

    /// `(order, a_2)` of the converged rows of `scheme` at alpha number `index`.
    pub fn a2_sequence(&self, scheme: Scheme, index: usize) -> (Vec<usize>, Vec<f64>) {
        self.rows
            .iter()
            .filter(|(s, _, _)| *s == scheme)
            .filter_map(|(_, order, sols)| {
                sols[index].coefficients.as_ref().map(|a| (*order, a[0]))
            })
            .unzip()
    }

    /// The verdict on `a_2` for `scheme` at alpha number `index`.
    pub fn verdict(&self, scheme: Scheme, index: usize) -> Verdict {
        let (orders, values) = self.a2_sequence(scheme, index);
        verdict(&orders, &values)
    }

    /// CSV, one row per (scheme, alpha, order): `a_2 .. a_6` (empty above the order), the
    /// derived `gamma_ratio`, `omega_ratio`, `temperature_ratio` (heated), `tail_A`, the differences from the previous order of the same scheme (a coefficient
    /// absent there counts as 0), and the verdict on `a_2` for that (scheme, alpha).
    #[cfg(feature = "report")]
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
        w.flush().map_err(|source| SonineError::Io {
            path: "<convergence>".into(),
            source,
        })
    }

    /// SVG: `a_2` against `N`, one curve per alpha, linear and nonlinear side by side (the
    /// vertical range is that of the values with `|a_2| <= 1`; wilder ones run off the chart).
    #[cfg(feature = "report")]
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
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(|e| io(e.to_string()))?;
        }
        root.present().map_err(|e| io(e.to_string()))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn csv(study: &OrderStudy) -> String {
        let mut out = Vec::new();
        study.write(&mut out).unwrap();
        String::from_utf8(out).unwrap()
    }

    /// A study restricted to some of its alphas and extended to higher orders is the study
    /// solved directly there (d = 3 cooling: the nonlinear branch at 0.2 and 0.7 does not
    /// depend on the other alphas solved with it); a view asks only for what the study holds.
    #[test]
    fn restricted_and_extended_studies_are_the_direct_ones() {
        let dim = Dimension::integer(3).unwrap();
        let alphas = Restitution::parse_list("0:0.1:1").unwrap();
        let some = Restitution::parse_list("0.2,0.7").unwrap();
        let fine = OrderStudy::run(&dim, State::Cooling, &alphas, 4).unwrap();
        let view = fine.restricted(&some, 4).unwrap().extended(6).unwrap();
        assert_eq!(
            csv(&view),
            csv(&OrderStudy::run(&dim, State::Cooling, &some, 6).unwrap())
        );
        assert_eq!(view.solutions(Scheme::Nonlinear, 6).unwrap().len(), 2);
        assert!(view.solutions(Scheme::Nonlinear, 7).is_none());
        assert!(fine.restricted(&some, 5).is_err());
        assert!(
            fine.restricted(&Restitution::parse_list("0.25").unwrap(), 4)
                .is_err()
        );
    }

    #[test]
    fn verdict_on_synthetic_sequences() {
        let orders: Vec<usize> = (2..=12).collect();
        // geometric convergence to 1 with ratio 0.4: the error bar covers the true limit
        let geometric: Vec<f64> = orders
            .iter()
            .map(|n| 1.0 + 0.4f64.powi(*n as i32))
            .collect();
        let v = verdict(&orders, &geometric);
        assert_eq!(v.kind, VerdictKind::Converged);
        assert_eq!(v.best_order, Some(12));
        assert!((v.estimate.unwrap() - 1.0).abs() <= v.error.unwrap() * 1.0001);
        // alternating asymptotic series: differences shrink to N = 7 then grow
        let asymptotic: Vec<f64> = orders
            .iter()
            .map(|&n| {
                0.05 + (-1f64).powi(n as i32) * 0.01 * 2f64.powf(((n as f64) - 7.0).abs() * 0.5)
                    / 2f64.powf(2.5)
            })
            .collect();
        let v = verdict(&orders, &asymptotic);
        assert_eq!(v.kind, VerdictKind::Asymptotic, "{asymptotic:?}");
        assert!(
            matches!(v.best_order, Some(7) | Some(8)),
            "{:?}",
            v.best_order
        );
        // growing differences from the start
        let diverging: Vec<f64> = orders
            .iter()
            .map(|&n| (1.5f64).powi(n as i32) * (-1f64).powi(n as i32))
            .collect();
        assert_eq!(verdict(&orders, &diverging).kind, VerdictKind::Diverging);
        // wandering off and back (the d = 3 cooling linear a_2 at alpha = 0): the last
        // difference is the smallest, but the series has not settled
        let wandering = [
            0.198, 0.121, 0.200, 0.110, 0.260, 0.028, 1.026, -0.210, -0.681, -0.419, -0.484,
        ];
        assert_eq!(verdict(&orders, &wandering).kind, VerdictKind::Diverging);
        // too few values
        assert_eq!(
            verdict(&[2, 3], &[0.1, 0.2]).kind,
            VerdictKind::Undetermined
        );
        // converged to the noise floor
        let flat = vec![0.25; 11];
        assert_eq!(verdict(&orders, &flat).kind, VerdictKind::Converged);
    }
}
