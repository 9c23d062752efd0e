//! One solved row: its coefficients, their digits and error bars, and why a row has none.

use crate::expansion::derived::Derived;
use crate::params::Restitution;
use dashu::rational::RBig;

/// Why a row has or lacks coefficients.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Solved; coefficients present.
    Converged,
    /// The linear system is singular at this alpha.
    Singular,
    /// Newton's method did not reach the tolerance.
    NotConverged {
        /// Why: the iteration limit, argmin's error (a singular Jacobian, ...), or where the
        /// continuation stopped.
        reason: String,
    },
    /// Continuation lost the physical branch at this alpha (above the requested one).
    BranchLost {
        /// The last alpha at which the branch was still followed.
        at: f64,
    },
    /// Converged, but with fewer than one correct digit in this precision.
    Unresolved {
        /// The estimated digits.
        digits: f64,
    },
}

impl Status {
    /// Short CSV label.
    pub fn label(&self) -> String {
        match self {
            Status::Converged => "ok".into(),
            Status::Singular => "singular".into(),
            Status::NotConverged { .. } => "newton-failed".into(),
            Status::BranchLost { at } => format!("branch-lost-below-alpha={at:.10}"),
            Status::Unresolved { digits } => format!("unresolved-digits={digits:.1}"),
        }
    }
}

/// One solved (or honestly unsolved) row: the Sonine coefficients at one alpha.
#[derive(Clone, Debug)]
pub struct Solution {
    /// Coefficient of restitution.
    pub(crate) alpha: Restitution,
    /// What happened.
    pub(crate) status: Status,
    /// `a_2 .. a_N` (present only when converged).
    pub(crate) coefficients: Option<Vec<f64>>,
    /// `a_2 .. a_N` as exact rationals (the linear scheme with the exact tensor only).
    pub(crate) rational: Option<Vec<RBig>>,
    /// `gamma / gamma_0`, `omega / omega_0`, temperature ratio and tail coefficient, in the
    /// scheme's convention (present only when converged).
    pub(crate) derived: Option<Derived>,
    /// Newton iterations at this alpha (0 for the linear scheme).
    pub(crate) iterations: u64,
    /// Max-norm of the scaled residual at the reported coefficients (`f64` evaluation).
    pub(crate) residual: Option<f64>,
    /// Error bars of `a_2 .. a_N`, one per coefficient: exact rationals, their rounding to
    /// `f64`; Newton rows (exact tensor, and quadrature rows measured on it), twice the
    /// Newton correction on the exact equations in the checking arithmetic (double-double, or
    /// the row's own width), plus the residual's rounding carried through `|J^{-1}|`, plus the
    /// rounding to `f64`; Monte Carlo, the delete-one-group jackknife standard errors.
    pub(crate) errors: Option<Vec<f64>>,
    /// The fewest correct significant digits over the printed coefficients,
    /// `min_k -log10(errors_k / |a_k|)` in `[0, F64_DIGITS]`.
    pub(crate) digits: Option<f64>,
    /// Bits of the arithmetic that produced the coefficients (53 for `f64`, 106 for
    /// double-double, or the width of [`Precision::Bits`](super::Precision::Bits); `None` for exact rationals).
    pub(crate) bits: Option<usize>,
}

/// Significant decimal digits of a correctly rounded `f64`: `53 log10(2)`.
pub const F64_DIGITS: f64 = 15.95;

/// The fields are read through the accessors below.
impl Solution {
    /// The coefficient of restitution of this row.
    pub fn alpha(&self) -> &Restitution {
        &self.alpha
    }

    /// `gamma / gamma_0`, `omega / omega_0`, the temperature ratio and the tail coefficient, in
    /// the scheme's convention, when converged.
    pub fn derived(&self) -> Option<&Derived> {
        self.derived.as_ref()
    }

    /// Newton iterations at this alpha (0 for the linear scheme).
    pub fn iterations(&self) -> u64 {
        self.iterations
    }

    /// Max-norm of the scaled residual at the reported coefficients (`f64` evaluation).
    pub fn residual(&self) -> Option<f64> {
        self.residual
    }

    /// The error bars of `a_2 .. a_N`, one per coefficient (how each is made: the field's
    /// documentation above).
    pub fn errors(&self) -> Option<&[f64]> {
        self.errors.as_deref()
    }

    /// Bits of the arithmetic that produced the coefficients (53 for `f64`, 106 for
    /// double-double; `None` for exact rationals).
    pub fn bits(&self) -> Option<usize> {
        self.bits
    }

    /// `a_2 .. a_N`, when converged.
    pub fn coefficients(&self) -> Option<&[f64]> {
        self.coefficients.as_deref()
    }

    /// `a_2 .. a_N` as exact rationals, for the linear scheme with the exact tensor.
    pub fn rational(&self) -> Option<&[RBig]> {
        self.rational.as_deref()
    }

    /// The fewest correct significant digits over the coefficients, when converged.
    pub fn digits(&self) -> Option<f64> {
        self.digits
    }

    /// What happened at this alpha.
    pub fn status(&self) -> &Status {
        &self.status
    }

    /// Whether coefficients are present.
    pub fn converged(&self) -> bool {
        self.status == Status::Converged
    }

    /// `gamma / gamma_0`, when converged.
    pub fn gamma_ratio(&self) -> Option<f64> {
        self.derived.as_ref().map(|d| d.gamma_ratio)
    }

    pub(super) fn failed(alpha: &Restitution, status: Status, iterations: u64) -> Self {
        Solution {
            alpha: alpha.clone(),
            status,
            coefficients: None,
            rational: None,
            derived: None,
            iterations,
            residual: None,
            errors: None,
            digits: None,
            bits: None,
        }
    }
}
