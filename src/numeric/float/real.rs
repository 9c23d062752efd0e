//! The floating-point types the numerical builders run in: `f64`, and faer's double-double
//! [`faer::fx128`] (about 32 significant digits), for quadrature sums whose terms cancel.

use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub};

/// A real floating-point type.
pub(crate) trait Real:
    Copy
    + PartialOrd
    + std::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + MulAssign
{
    /// Exact conversion from `f64`.
    fn from_f64(x: f64) -> Self;
    /// Nearest `f64`.
    fn to_f64(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
}

impl Real for f64 {
    fn from_f64(x: f64) -> Self {
        x
    }
    fn to_f64(self) -> f64 {
        self
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
}

impl Real for faer::fx128 {
    fn from_f64(x: f64) -> Self {
        faer::fx128::from_f64(x)
    }
    fn to_f64(self) -> f64 {
        self.0 + self.1
    }
    fn sqrt(self) -> Self {
        faer::fx128::sqrt(self)
    }
}

/// A rational as `R`: nearest double, plus the nearest double of the remainder.
pub(crate) fn from_rational<R: Real>(x: &dashu::rational::RBig) -> R {
    let hi = x.to_f64().value();
    let rest = x - dashu::rational::RBig::try_from(hi).unwrap_or(dashu::rational::RBig::ZERO);
    from_pair(hi, rest.to_f64().value())
}

/// `hi + rest` in `R`, from a value's nearest double `hi` and the nearest double `rest` to
/// the remainder: how every exactly rounded double-double is made.
pub(crate) fn from_pair<R: Real>(hi: f64, rest: f64) -> R {
    R::from_f64(hi) + R::from_f64(rest)
}
