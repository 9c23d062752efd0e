//! The truncated scaled distribution `f(c) = phi(c) [1 + sum_p a_p S_p(c^2)]` on a grid of
//! speeds, where it turns negative (a truncated Sonine series can), and the high-energy tail
//! law beside it.

use crate::basis::SonineBasis;
use crate::derived::tail_coefficient;
use crate::equations::State;
use crate::error::{Result, SonineError};
use crate::params::{Dimension, Restitution, Truncation};
use crate::report::format_float;
use crate::solve::Solution;
use std::io::Write;

/// `f / phi` and `phi` on a grid of `c`.
#[derive(Clone, Debug)]
pub struct Profile {
    /// State (for the tail law).
    pub state: State,
    /// Speeds.
    pub c: Vec<f64>,
    /// `f(c) / phi(c) = 1 + sum_p a_p S_p(c^2)`.
    pub ratio: Vec<f64>,
    /// `phi(c) = pi^(-d/2) exp(-c^2)`.
    pub phi: Vec<f64>,
    /// Tail coefficient `A` (MATH.md), if there is a tail (alpha < 1).
    pub tail_coefficient: Option<f64>,
    /// The smallest `c` at which `f / phi` crosses zero, located by bisection.
    pub first_negative: Option<f64>,
}

impl Profile {
    /// The profile of a solved row on `c = 0, step, .., c_max`.
    pub fn new(
        solution: &Solution,
        dim: &Dimension,
        state: State,
        truncation: Truncation,
        c_max: f64,
        step: f64,
    ) -> Result<Self> {
        let a = solution.coefficients.as_ref().ok_or_else(|| {
            SonineError::invalid(
                "alpha",
                format!(
                    "no solution at alpha = {} ({})",
                    solution.alpha,
                    solution.status.label()
                ),
            )
        })?;
        if !(c_max > 0.0 && step > 0.0 && c_max / step <= 1e6) {
            return Err(SonineError::invalid(
                "cmax",
                "need cmax > 0, step > 0, at most 1e6 points",
            ));
        }
        let basis = SonineBasis::new(dim, truncation);
        let coefficients: Vec<Vec<f64>> = (0..=truncation.order)
            .map(|p| basis.coefficients_f64(p))
            .collect();
        let ratio_at = |c: f64| -> f64 {
            let x = c * c;
            1.0 + a
                .iter()
                .enumerate()
                .map(|(i, ap)| {
                    ap * coefficients[i + 2]
                        .iter()
                        .rev()
                        .fold(0.0, |acc, s| acc * x + s)
                })
                .sum::<f64>()
        };
        let d = dim.to_f64();
        let count = (c_max / step).round() as usize;
        let c: Vec<f64> = (0..=count).map(|i| i as f64 * step).collect();
        let ratio: Vec<f64> = c.iter().map(|&v| ratio_at(v)).collect();
        let phi = c
            .iter()
            .map(|&v| std::f64::consts::PI.powf(-d / 2.0) * (-v * v).exp())
            .collect();
        let first_negative = ratio
            .windows(2)
            .zip(c.windows(2))
            .find(|(r, _)| r[0] > 0.0 && r[1] <= 0.0)
            .map(|(_, cw)| {
                let (mut lo, mut hi) = (cw[0], cw[1]);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if ratio_at(mid) > 0.0 {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                0.5 * (lo + hi)
            });
        Ok(Profile {
            state,
            tail_coefficient: solution
                .gamma_ratio()
                .and_then(|g| tail_coefficient(state, dim, &solution.alpha, g)),
            c,
            ratio,
            phi,
            first_negative,
        })
    }

    /// The tail law's exponent `-A c` (HCS) or `-A c^(3/2)` (heated) at `c`.
    pub fn tail_log(&self, c: f64) -> Option<f64> {
        // `+ 0.0` turns -0 at c = 0 into 0
        self.tail_coefficient.map(|a| match self.state {
            State::Cooling => -a * c + 0.0,
            State::Heated => -a * c.powf(1.5) + 0.0,
        })
    }

    /// CSV: `c, f_over_phi, phi, f, log_f, tail_log` (`log_f` empty where `f <= 0`).
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(["c", "f_over_phi", "phi", "f", "log_f", "tail_log"])?;
        for ((c, r), p) in self.c.iter().zip(&self.ratio).zip(&self.phi) {
            let f = r * p;
            w.write_record([
                format!("{c}"),
                format_float(*r),
                format_float(*p),
                format_float(f),
                if f > 0.0 {
                    format_float(f.ln())
                } else {
                    String::new()
                },
                self.tail_log(*c).map(format_float).unwrap_or_default(),
            ])?;
        }
        w.flush().map_err(|source| SonineError::Io {
            path: "<stdout>".into(),
            source,
        })
    }
}

/// `alpha` of a profile request, checked to be a single value.
pub fn single_alpha(list: &[Restitution]) -> Result<&Restitution> {
    match list {
        [a] => Ok(a),
        _ => Err(SonineError::invalid(
            "alpha",
            "the distribution is drawn at one alpha",
        )),
    }
}
