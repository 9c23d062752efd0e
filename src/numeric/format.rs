//! Formatting shared by every table and figure: how a computed number is printed, the cell of
//! an optional one, and the error of a failed plot. The bottom of the reporting layer: the
//! studies above import it, it imports nothing of theirs.

#[cfg(feature = "report")]
use crate::error::SonineError;
#[cfg(feature = "report")]
use std::path::Path;

/// The error for a failed plot into `path` (plotters reports its errors as text).
#[cfg(feature = "report")]
pub(crate) fn plot_error(path: &Path) -> impl Fn(String) -> SonineError + '_ {
    move |e| SonineError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e),
    }
}

/// A computed number, 17 significant digits.
pub fn format_float(x: f64) -> String {
    format!("{x:.16e}")
}

/// The CSV cell of an optional number: empty where there is none.
pub(crate) fn cell(x: Option<f64>) -> String {
    x.map(format_float).unwrap_or_default()
}
