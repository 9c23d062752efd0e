//! Error against run time: the three methods at one alpha, each against the exact tensor.

use crate::error::{Result, SonineError};
use crate::expansion::collision::{CollisionMoments, CollisionTensor};
use crate::method::Method;
use crate::params::{Restitution, Truncation};
use crate::solve::{Expansion, Precision, Solution, solve_moments};
use std::time::Instant;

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
        Self::run_reporting(expansion, alpha, settings, &|_| {})
    }

    /// [`MethodStudy::run`], calling `setting_done` with each setting as its point is done (the
    /// settings run one after the other): for a progress display — at high order the
    /// quadrature rules near `3N + 1` nodes take seconds each (d = 3 HCS, N = 40: 124 rules).
    pub fn run_reporting(
        expansion: &Expansion,
        alpha: &Restitution,
        settings: &[Method],
        setting_done: &dyn Fn(&Method),
    ) -> Result<Self> {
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
        for method in settings {
            method.check()?;
        }
        let mut points = Vec::with_capacity(settings.len());
        for method in settings {
            let point = if *method == Method::Exact {
                MethodPoint {
                    method: method.clone(),
                    seconds: exact_seconds,
                    tensor_error: 0.0,
                    tensor_stderr: None,
                    coefficient_errors: Some(vec![0.0; exact_a.len()]),
                }
            } else {
                let (built, seconds) = timed(|| method.moments(dim, truncation, scope, alpha));
                let built = built?;
                let s = solve_moments(
                    built.mean(),
                    dim,
                    expansion.state(),
                    expansion.scheme(),
                    alpha,
                )?;
                MethodPoint {
                    method: method.clone(),
                    seconds,
                    tensor_error: tensor_error(built.mean(), &exact_moments),
                    tensor_stderr: built
                        .stderr()
                        .map(|stderr| normalized_stderr(stderr, &exact_moments)),
                    coefficient_errors: coefficient_errors(&s, &exact_a),
                }
            };
            points.push(point);
            setting_done(method);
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
}
