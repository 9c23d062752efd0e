//! The arithmetic of the nonlinear solve: `f64`, double-double, any width, or adaptive.

use crate::error::{Result, SonineError};

/// Arithmetic of Newton's method for the nonlinear scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// `f64` (53 bits): argmin Newton with continuation.
    Double,
    /// Double-double (106 bits, [`faer::fx128`]): the `f64` continuation, then Newton in
    /// double-double at every requested alpha, on the tensor in double-double: by Horner's
    /// rule with a bound on each entry's error, or exactly where that bound would cost digits.
    DoubleDouble,
    /// Binary floats of this many significant bits (dashu's `FBig`, 54 to [`MAX_BITS`]): the
    /// `f64` continuation, then Newton at that width at every requested alpha, on the exact
    /// tensor rounded to it.
    Bits(usize),
    /// The `f64` continuation, then, wherever a row has fewer than [`ADAPTIVE_DIGITS`] correct
    /// digits in any coefficient, Newton in double-double, and where that is not enough either,
    /// at the width the double-double row's lost digits call for (`log10` of the condition),
    /// doubled until the row has them or the width reaches [`MAX_BITS`].
    Adaptive,
}

/// Correct digits below which [`Precision::Adaptive`] refines a row.
pub const ADAPTIVE_DIGITS: f64 = 12.0;

/// The widest arithmetic offered (about 1233 decimal digits).
pub const MAX_BITS: usize = 4096;

impl Precision {
    /// The bits of a fixed precision (`None` for [`Precision::Adaptive`]).
    pub fn bits(self) -> Option<usize> {
        match self {
            Precision::Double => Some(53),
            Precision::DoubleDouble => Some(106),
            Precision::Bits(b) => Some(b),
            Precision::Adaptive => None,
        }
    }
}

impl std::str::FromStr for Precision {
    type Err = SonineError;
    fn from_str(s: &str) -> Result<Self> {
        let refuse = |what: &str| {
            SonineError::invalid(
                "precision",
                format!(
                    "'{what}' is not available: auto (f64, refined where a row has fewer than {ADAPTIVE_DIGITS} correct digits), 53 (f64), 106 (double-double) or any number of bits from 54 to {MAX_BITS}"
                ),
            )
        };
        match s.trim() {
            "auto" => Ok(Precision::Adaptive),
            "53" => Ok(Precision::Double),
            "106" => Ok(Precision::DoubleDouble),
            other => match other.parse::<usize>() {
                Ok(b) if (54..=MAX_BITS).contains(&b) => Ok(Precision::Bits(b)),
                _ => Err(refuse(other)),
            },
        }
    }
}
