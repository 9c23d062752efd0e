//! How a computed number is printed (every table and label).

/// A computed number, 17 significant digits.
pub(crate) fn format_float(x: f64) -> String {
    format!("{x:.16e}")
}

/// The error bar printed beside `value` (printed by [`format_float`]): `error`, the bar of the
/// `f64`, plus the rounding of the 17-digit decimal text itself (up to half a unit in its last
/// digit), widened by four ulps so that the bar's own printing and the power of ten cannot
/// shrink it. What a user reads then covers the text they read, not only the `f64` behind it.
#[cfg(any(feature = "report", test))]
pub(crate) fn covering_error(value: f64, error: f64) -> f64 {
    let text = format_float(value);
    let exponent: i32 = text
        .rsplit_once('e')
        .and_then(|(_, e)| e.parse().ok())
        .unwrap_or(0);
    let half_unit = if value == 0.0 {
        0.0
    } else {
        0.5 * 10f64.powi(exponent - 16)
    };
    (error + half_unit) * (1.0 + 4.0 * f64::EPSILON)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_printed_bar_covers_the_printed_digits() {
        assert_eq!(format_float(0.1), "1.0000000000000001e-1");
        // the text is 1e-17 above 0.1's double; an exact zero has no rounding
        assert!(covering_error(0.1, 0.0) >= 5e-18);
        assert!(covering_error(0.1, 0.0) < 6e-18);
        assert_eq!(covering_error(0.0, 0.0), 0.0);
        assert!(covering_error(-2.5e-30, 1e-50) >= 5e-47);
    }

    /// For values over many decades, the exact distance between the printed text and the
    /// `f64` it prints lies within the bar of an `f64` without error of its own: the text's
    /// rounding is in the bar (it was not: a bar of the `f64` alone left a printed coefficient
    /// outside it by up to half a unit in its 17th digit).
    #[test]
    fn the_text_of_any_value_lies_within_its_bar() {
        use crate::params::parse_rational;
        use dashu::rational::RBig;
        let mut outside_a_bare_bar = 0;
        for e in -40..=40 {
            for k in 1..=60u32 {
                let x = f64::from(k) / 7.0 * 10f64.powi(e);
                for x in [x, -x] {
                    let text = parse_rational(&format_float(x)).unwrap();
                    let exact = RBig::try_from(x).unwrap();
                    let off = if text > exact {
                        &text - &exact
                    } else {
                        &exact - &text
                    };
                    let bar = RBig::try_from(covering_error(x, 0.0)).unwrap();
                    assert!(off <= bar, "{x:e}: {}", format_float(x));
                    outside_a_bare_bar += usize::from(off > RBig::ZERO);
                }
            }
        }
        // the text differs from the f64 for most values: the bare bar would fail
        assert!(outside_a_bare_bar > 4000, "{outside_a_bare_bar}");
    }
}
