//! Typed errors of the library. Every failure the CLI can meet is one of these variants; the
//! binary prints the message on one line and exits non-zero (never a panic, never a NaN).

use thiserror::Error;

/// Everything that can go wrong in `sonine`.
#[derive(Debug, Error)]
pub enum SonineError {
    /// A parameter is out of its domain (the command line prints it as `--{flag}: ...`).
    #[error("{flag}: {message}")]
    InvalidParameter {
        /// The name of the parameter that is wrong (the command line's flag without `--`).
        flag: &'static str,
        /// What is wrong with it.
        message: String,
    },

    /// The linear system of the truncated moment equations is singular at this alpha.
    #[error(
        "the linearized moment equations are singular at alpha = {alpha} (order {order}): the truncated Sonine system has no unique linear solution here"
    )]
    SingularLinearSystem {
        /// Coefficient of restitution.
        alpha: f64,
        /// Truncation order.
        order: usize,
    },

    /// The requested tensor entry was not built for this scope (e.g. a quadratic entry of a
    /// tensor built for the linear scheme).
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

    /// Newton's method failed in a way argmin reported.
    #[error("Newton iteration failed: {0}")]
    Newton(String),

    /// Writing a table failed.
    #[error("I/O error on {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        #[source]
        source: std::io::Error,
    },

    /// Writing CSV failed.
    #[error("CSV error: {0}")]
    #[cfg(feature = "report")]
    Csv(#[from] csv::Error),
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, SonineError>;

/// A conversion that cannot fail (a [`crate::Dimension`] passed where one is converted into).
impl From<std::convert::Infallible> for SonineError {
    fn from(never: std::convert::Infallible) -> Self {
        match never {}
    }
}

impl SonineError {
    /// An [`SonineError::InvalidParameter`] for `flag`.
    pub fn invalid(flag: &'static str, message: impl Into<String>) -> Self {
        SonineError::InvalidParameter {
            flag,
            message: message.into(),
        }
    }
}
