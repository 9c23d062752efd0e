//! Binary floating point of any width: dashu's [`FBig`] (pure Rust, round half to even), for
//! Newton's method on the nonlinear equations where double-double is not enough (from
//! `N ≈ 26` the Jacobian's condition passes `1e30`).
//!
//! A [`Wide`] value carries its own precision and the result of an operation takes the larger
//! of its operands' (dashu's rule); the one value without an operand to inherit from, a rational
//! converted by [`Wide::rounded`], is rounded to the working width of the current
//! thread, set for the duration of a computation by [`at_width`] — the `mpmath`/MPFR
//! "default precision" model, scoped instead of global. Written here (a newtype, not a crate)
//! because no crate gives `FBig` the `Scalar` interface (`crate::numeric::scalar`) the equations are generic over.

use dashu::float::FBig;
use dashu::float::round::mode::HalfEven;
use dashu::rational::RBig;
use std::cell::Cell;
use std::ops::{Add, Div, Mul, Neg, Sub};

type Float = FBig<HalfEven, 2>;

/// A binary float of the working width set by [`at_width`].
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Wide(Float);

thread_local! {
    static WIDTH: Cell<usize> = const { Cell::new(0) };
}

/// Run `work` with [`Wide`] conversions rounded to `bits` significant bits on this thread
/// (the previous width is restored afterwards, also on unwinding).
pub(crate) fn at_width<T>(bits: usize, work: impl FnOnce() -> T) -> T {
    struct Restore(usize);
    impl Drop for Restore {
        fn drop(&mut self) {
            WIDTH.with(|w| w.set(self.0));
        }
    }
    let _restore = Restore(WIDTH.with(|w| w.replace(bits)));
    work()
}

fn width() -> usize {
    // outside `at_width`, the width of an f64: never an unlimited (exact) float by accident
    WIDTH.with(|w| w.get()).max(53)
}

impl Wide {
    /// Zero of unlimited precision: sums take the width of their other operand.
    pub(crate) fn zero() -> Self {
        Wide(Float::ZERO)
    }

    /// `x` rounded to the working width of this thread ([`at_width`]).
    pub(crate) fn rounded(x: &RBig) -> Self {
        Wide(x.to_float::<HalfEven, 2>(width()).value())
    }

    /// The nearest `f64`.
    pub(crate) fn to_f64(&self) -> f64 {
        self.0.to_f64().value()
    }
}

macro_rules! binary {
    ($trait:ident, $method:ident) => {
        impl $trait for Wide {
            type Output = Wide;
            fn $method(self, rhs: Wide) -> Wide {
                Wide($trait::$method(self.0, rhs.0))
            }
        }
    };
}
binary!(Add, add);
binary!(Sub, sub);
binary!(Mul, mul);
binary!(Div, div);

impl Neg for Wide {
    type Output = Wide;
    fn neg(self) -> Wide {
        Wide(-self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_third_to_the_working_width() {
        let third = RBig::from_parts(1.into(), 3u8.into());
        for bits in [64usize, 256, 1000] {
            let x = at_width(bits, || Wide::rounded(&third));
            // against 1/3 at twice the width: the rounding error, below 2^-bits and not zero
            let finer = at_width(2 * bits, || Wide::rounded(&third));
            let e = (finer - x).to_f64().abs() * 3.0;
            assert!(e > 0.0 && e <= 2f64.powi(-(bits as i32)), "{bits}: {e}");
        }
    }

    #[test]
    fn the_width_is_restored() {
        at_width(300, || assert_eq!(width(), 300));
        assert_eq!(width(), 53);
        let nested = at_width(200, || at_width(400, width) + width());
        assert_eq!(nested, 600);
    }
}
