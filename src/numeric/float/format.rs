//! How a computed number is printed (every table and label).

/// A computed number, 17 significant digits.
pub(crate) fn format_float(x: f64) -> String {
    format!("{x:.16e}")
}
