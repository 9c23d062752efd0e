//! The verdict on a sequence of truncations: converged, asymptotic (best at the smallest
//! difference) or not converging, with the best estimate and its error bar.

use crate::numeric::float::format::format_float;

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
/// 5. **undetermined** with fewer than three values, or any of them not finite (`f64::max`
///    drops a NaN: a NaN sequence had zero differences and passed for converged).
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
    if values.len() < 3 || values.iter().any(|v| !v.is_finite()) {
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

#[cfg(test)]
mod tests {
    use super::*;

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
        // a NaN anywhere (an overflowed basis) is no verdict, not a converged NaN
        let mut broken = geometric.clone();
        broken[5] = f64::NAN;
        assert_eq!(verdict(&orders, &broken).kind, VerdictKind::Undetermined);
        let nans = vec![f64::NAN; orders.len()];
        let v = verdict(&orders, &nans);
        assert_eq!((v.kind, v.estimate), (VerdictKind::Undetermined, None));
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
