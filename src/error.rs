//! Typed errors, one type per layer, and [`SonineError`], the crate's error, which holds any of
//! them. A function that can only fail in its own layer's way returns that layer's type (the
//! parameters: [`ParameterError`]; a tensor entry: [`TensorError`]); the rest return
//! [`SonineError`], into which every layer's error converts with `?`. The command line prints
//! the message on one line and exits non-zero (never a panic, never a NaN).
//!
//! No error names a command-line flag: a wrong parameter displays as `alpha: ...`; the command
//! line and the Python module print it as `--alpha: ...`.

use thiserror::Error;

/// A parameter out of its domain (bottom layer: [`crate::params`], and every setting checked
/// where it is used).
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[error("{parameter}: {message}")]
#[non_exhaustive]
pub struct ParameterError {
    /// The name of the parameter that is wrong (`alpha`, `dim`, `order`, `nodes`, ...).
    pub parameter: &'static str,
    /// What is wrong with it.
    pub message: String,
}

impl ParameterError {
    /// `parameter` is wrong: `message`.
    pub fn new(parameter: &'static str, message: impl Into<String>) -> Self {
        ParameterError {
            parameter,
            message: message.into(),
        }
    }
}

/// A failure of the collision tensor ([`crate::expansion::collision`]).
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[non_exhaustive]
pub enum TensorError {
    /// The requested entry was not built for this scope (e.g. a quadratic entry of a tensor
    /// built for the linear scheme).
    #[error(
        "collision tensor entry M_{p}[{k}][{l}] was not built (the tensor was built for the linear scheme only)"
    )]
    MissingEntry {
        /// Power of `c` of the test function.
        p: usize,
        /// Sonine index of particle 1.
        k: usize,
        /// Sonine index of particle 2.
        l: usize,
    },
    /// The requested entry is outside the tensor: `p` odd or outside `2..=2N`, or an index
    /// outside `{0, 2, .., N}`.
    #[error("entry: M_{p}[{k}][{l}] is outside the tensor of order {order}")]
    OutsideTensor {
        /// Power of `c` of the test function.
        p: usize,
        /// Sonine index of particle 1.
        k: usize,
        /// Sonine index of particle 2.
        l: usize,
        /// The tensor's truncation order.
        order: usize,
    },
}

/// A failure of a solve ([`crate::solve`], [`crate::tail`], the studies above them) that no
/// parameter explains, with what a caller needs to act on it: where (alpha), in which
/// arithmetic, after how many iterations.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum SolveError {
    /// The Jacobian of the moment equations is singular in the checking arithmetic (a double
    /// root, or a fold of the branch at this alpha).
    #[error("singular Jacobian in {bits}-bit arithmetic at alpha = {alpha}")]
    SingularJacobian {
        /// Where.
        alpha: f64,
        /// The bits of the arithmetic (106 for double-double).
        bits: usize,
    },
    /// Newton's method in extended precision diverged (a step became infinite or NaN); there
    /// is no fallback there.
    #[error(
        "Newton in {bits}-bit arithmetic diverged at alpha = {alpha} after {iterations} iterations"
    )]
    NewtonDiverged {
        /// Where.
        alpha: f64,
        /// The bits of the arithmetic.
        bits: usize,
        /// The iterations taken, the diverging one included.
        iterations: u64,
    },
    /// faer's singular value decomposition of a Jacobian did not converge.
    #[error(
        "the singular value decomposition of the {size} x {size} Jacobian did not converge at alpha = {alpha}"
    )]
    SvdNotConverged {
        /// Where.
        alpha: f64,
        /// The number of unknowns.
        size: usize,
    },
    /// A requested alpha got no row, not even one without solution (an internal error: every
    /// requested alpha gets its row, and the continuation passes through each).
    #[error("no row was produced at alpha = {alpha} (an internal error)")]
    MissingRow {
        /// The alpha without a row.
        alpha: f64,
    },
    /// A row that a computation needs has no solution there.
    #[error("no solution at alpha = {alpha} ({status})")]
    NoSolution {
        /// Where.
        alpha: f64,
        /// The row's status label (`newton-failed`, `branch-lost-below-alpha=...`).
        status: String,
    },
}

/// A failure to write output (the `report` layer).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum OutputError {
    /// Reading or writing a file failed.
    #[error("I/O error on {path}: {source}")]
    Io {
        /// The file (or the table, for a writer that has no path).
        path: String,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// Writing CSV failed.
    #[cfg(feature = "report")]
    #[error("CSV error: {0}")]
    Csv(#[from] csv::Error),
    /// Stored reference data is missing a value or cannot be read.
    #[error("reference data {path}: {message}")]
    Reference {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
}

/// Everything that can go wrong in `sonine`: one layer's error.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SonineError {
    /// A parameter is out of its domain.
    #[error(transparent)]
    InvalidParameter(#[from] ParameterError),
    /// The collision tensor cannot give what was asked of it.
    #[error(transparent)]
    Tensor(#[from] TensorError),
    /// A solve failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// Output could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The caller cancelled the computation (an interrupt).
    #[error("the computation was cancelled")]
    Cancelled,
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, SonineError>;

/// A conversion that cannot fail (a [`crate::Dimension`] passed where one is converted into).
impl From<std::convert::Infallible> for SonineError {
    fn from(never: std::convert::Infallible) -> Self {
        match never {}
    }
}

#[cfg(feature = "report")]
impl From<csv::Error> for SonineError {
    fn from(error: csv::Error) -> Self {
        SonineError::Output(OutputError::Csv(error))
    }
}

impl SonineError {
    /// A [`ParameterError`]: `parameter` is wrong, `message`.
    pub fn invalid(parameter: &'static str, message: impl Into<String>) -> Self {
        ParameterError::new(parameter, message).into()
    }

    /// An [`OutputError::Io`] on `path`.
    pub fn io(path: impl Into<String>, source: std::io::Error) -> Self {
        OutputError::Io {
            path: path.into(),
            source,
        }
        .into()
    }

    /// This error, where it is an output's (an I/O or CSV error of a writer that had no path,
    /// or a temporary file's), naming `path` instead: the file the user asked for.
    pub fn at_path(self, path: &str) -> Self {
        match self {
            SonineError::Output(OutputError::Io { source, .. }) => SonineError::io(path, source),
            #[cfg(feature = "report")]
            SonineError::Output(OutputError::Csv(error)) => match error.into_kind() {
                csv::ErrorKind::Io(source) => SonineError::io(path, source),
                other => SonineError::io(path, std::io::Error::other(format!("{other:?}"))),
            },
            other => other,
        }
    }

    /// The [`ParameterError`], if this is one.
    pub fn parameter(&self) -> Option<&ParameterError> {
        match self {
            SonineError::InvalidParameter(p) => Some(p),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each layer's error displays as itself through `SonineError` (the command line prints
    /// these messages), and converts with `?`.
    #[test]
    fn layer_errors_display_through_the_crate_error() {
        let p: SonineError = ParameterError::new("alpha", "must be in [0, 1]").into();
        assert_eq!(p.to_string(), "alpha: must be in [0, 1]");
        assert_eq!(p.parameter().map(|p| p.parameter), Some("alpha"));
        let t: SonineError = TensorError::MissingEntry { p: 4, k: 1, l: 2 }.into();
        assert!(
            t.to_string()
                .starts_with("collision tensor entry M_4[1][2]")
        );
        assert!(t.parameter().is_none());
        let s: SonineError = SolveError::SvdNotConverged {
            alpha: 0.5,
            size: 3,
        }
        .into();
        assert_eq!(
            s.to_string(),
            "the singular value decomposition of the 3 x 3 Jacobian did not converge at alpha = 0.5"
        );
        assert!(matches!(
            s,
            SonineError::Solve(SolveError::SvdNotConverged { size: 3, .. })
        ));
        let io = SonineError::io("x.csv", std::io::Error::other("disk full"));
        assert_eq!(io.to_string(), "I/O error on x.csv: disk full");
        fn parse() -> std::result::Result<(), ParameterError> {
            Err(ParameterError::new("order", "at least 2"))
        }
        fn solve() -> Result<()> {
            parse()?;
            Ok(())
        }
        assert!(matches!(solve(), Err(SonineError::InvalidParameter(_))));
    }
}
