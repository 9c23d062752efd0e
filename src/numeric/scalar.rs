//! The number types the moment equations are evaluated in, and the rounding of an exact
//! fraction to them.

use crate::numeric::float::wide::Wide;
use dashu::base::UnsignedAbs;
use dashu::integer::{IBig, UBig};
use dashu::rational::{RBig, Relaxed};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// The number types the moment equations are evaluated in: exact rationals (the linear scheme
/// at rational alpha), `f64` (Newton's method) and double-double `fx128` (refinement).
pub trait Scalar:
    Clone
    + Send
    + PartialEq
    + std::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Zero.
    fn zero() -> Self;
    /// Whether values may be made on any thread (false for a type whose precision is set per
    /// thread, as the binary width of the solves in more than 106 bits).
    const ANY_THREAD: bool = true;
    /// The nearest value of an exact rational.
    fn from_rational(x: &RBig) -> Self;
    /// The nearest value of `numerator / denominator` (not necessarily in lowest terms).
    fn from_ratio(numerator: IBig, denominator: UBig) -> Self {
        Self::from_rational(&RBig::from_parts(numerator, denominator))
    }
    /// The double `v` in `Self`, as [`Scalar::from_rational`] of its exact value (zero for a
    /// non-finite `v`, `+0` for `-0`).
    fn from_double(v: f64) -> Self {
        Self::from_rational(&RBig::try_from(v).unwrap_or(RBig::ZERO))
    }
    /// The nearest `f64`.
    fn to_f64(&self) -> f64;
    /// `|x|` as `f64`, for choosing pivots.
    fn magnitude(&self) -> f64 {
        self.to_f64().abs()
    }
    /// The matrix-vector product `m a`, each row's products summed from zero, left to right.
    fn mat_vec(m: &[Vec<Self>], a: &[Self]) -> Vec<Self> {
        m.iter()
            .map(|row| {
                row.iter()
                    .zip(a)
                    .fold(Self::zero(), |acc, (x, y)| acc + x.clone() * y.clone())
            })
            .collect()
    }
    /// `x_k <- x_k - f p_k` for each `k` (a row operation of elimination).
    fn sub_scaled(x: &mut [Self], f: &Self, p: &[Self]) {
        for (x, p) in x.iter_mut().zip(p) {
            *x = x.clone() - f.clone() * p.clone();
        }
    }
    /// `x_k <- x_k / d` for each `k` (elimination's multipliers, substitution's last step).
    fn div_all(x: &mut [Self], d: &Self) {
        for x in x.iter_mut() {
            *x = x.clone() / d.clone();
        }
    }
}

impl Scalar for f64 {
    fn zero() -> Self {
        0.0
    }
    fn from_rational(x: &RBig) -> Self {
        x.to_f64().value()
    }
    fn from_double(v: f64) -> Self {
        // `+ 0.0` turns `-0` into `+0`, as the exact value zero gives
        if v.is_finite() { v + 0.0 } else { 0.0 }
    }
    fn from_ratio(numerator: IBig, denominator: UBig) -> Self {
        Relaxed::from_parts(numerator, denominator).to_f64().value()
    }
    fn to_f64(&self) -> f64 {
        *self
    }
}

impl Scalar for faer::fx128 {
    fn zero() -> Self {
        faer::fx128::ZERO
    }
    fn from_rational(x: &RBig) -> Self {
        crate::numeric::float::real::from_rational(x)
    }
    fn from_double(v: f64) -> Self {
        // the nearest pair of an exact double: itself and `+0` (`+0` twice for zero)
        if v.is_finite() && v != 0.0 {
            qd::Quad(v, 0.0)
        } else {
            qd::Quad(0.0, 0.0)
        }
    }
    fn from_ratio(numerator: IBig, denominator: UBig) -> Self {
        // the leading part is the value rounded to f64, the trailing part the remainder
        // `(numerator - hi denominator) / denominator` rounded: as `from_rational`, without a gcd
        let (hi, rest) = nearest_pair(&numerator, &denominator)
            .unwrap_or_else(|| nearest_pair_by_dashu(numerator, denominator));
        crate::numeric::float::real::from_pair(hi, rest)
    }
    fn to_f64(&self) -> f64 {
        self.0 + self.1
    }
    fn mat_vec(m: &[Vec<Self>], a: &[Self]) -> Vec<Self> {
        crate::numeric::float::double_double::mat_vec(m, a)
    }
    fn sub_scaled(x: &mut [Self], f: &Self, p: &[Self]) {
        crate::numeric::float::double_double::sub_scaled(x, f, p)
    }
    fn div_all(x: &mut [Self], d: &Self) {
        crate::numeric::float::double_double::div_all(x, d)
    }
}

impl Scalar for Wide {
    // the width is thread-local (`at_width`)
    const ANY_THREAD: bool = false;
    fn zero() -> Self {
        Wide::zero()
    }
    fn from_rational(x: &RBig) -> Self {
        Wide::rounded(x)
    }
    fn to_f64(&self) -> f64 {
        Wide::to_f64(self)
    }
}

impl Scalar for RBig {
    fn zero() -> Self {
        RBig::ZERO
    }
    fn from_rational(x: &RBig) -> Self {
        x.clone()
    }
    fn to_f64(&self) -> f64 {
        RBig::to_f64(self).value()
    }
}

/// `x = n / d` rounded to the nearest `f64`, `hi`, and `x - hi` rounded to the nearest `f64`,
/// from one division: the quotient `q = floor(|n| 2^s / d)` of 121 or 122 bits (a `u128`) and
/// whether the remainder is zero. A value is rounded from an integer `T` of at least 55 bits
/// whose lowest bit is set when anything below it is not zero (the "sticky" bit: `T` then lies
/// strictly between two neighbours that round alike). `None` where that does not hold
/// (`x - hi` far below `2^-53 x`) or the exponents leave the normal range: the caller rounds
/// the fraction itself.
fn nearest_pair(n: &IBig, d: &UBig) -> Option<(f64, f64)> {
    use dashu::base::{BitTest, DivRem, Sign};
    if *n == IBig::ZERO {
        return Some((0.0, 0.0));
    }
    let (sign, a) = (n.sign(), n.unsigned_abs());
    let s = 121 + d.bit_len() as i64 - a.bit_len() as i64;
    let (q, r) = if s >= 0 {
        (a << s as usize).div_rem(d)
    } else {
        a.div_rem(d << (-s) as usize)
    };
    let q = u128::try_from(q).ok()?;
    let inexact = r != UBig::ZERO;
    // hi: the top 66 bits of q with the sticky bit
    let k = 128 - q.leading_zeros() as i64 - 66;
    let t = (q >> k) | u128::from(q & ((1u128 << k) - 1) != 0 || inexact);
    let rounded = t as f64;
    // x - hi = (q - H + r / d) 2^-s, H = rounded 2^k (an integer)
    let low = q as i128 - ((rounded as u128) << k) as i128;
    let t_low = 2 * low + i128::from(inexact);
    if t_low != 0 && t_low.unsigned_abs() < 1 << 54 {
        return None;
    }
    // 2^e from its bits (|e| < 900: a normal number), as `2f64.powi(e)` gives it exactly
    let scale =
        |x: f64, e: i64| (e.abs() < 900).then(|| x * f64::from_bits(((e + 1023) as u64) << 52));
    let hi = scale(rounded, k - s)?;
    let lo = scale(t_low as f64, -s - 1)?;
    if !hi.is_normal() || (lo != 0.0 && !lo.is_normal()) {
        return None;
    }
    Some(match sign {
        Sign::Positive => (hi, lo),
        Sign::Negative => (-hi, -lo),
    })
}

/// [`nearest_pair`] by `dashu`'s rounding: the fraction to `f64`, then the remainder (`hi` again
/// where `hi` is not finite).
fn nearest_pair_by_dashu(numerator: IBig, denominator: UBig) -> (f64, f64) {
    let x = Relaxed::from_parts(numerator, denominator);
    let hi = x.to_f64().value();
    let rest = match Relaxed::try_from(hi) {
        Ok(h) => (x - h).to_f64().value(),
        Err(_) => hi,
    };
    (hi, rest)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An exact double converts as its exact value does, bit for bit, in `f64` and
    /// double-double: signed zeros, a subnormal, the extremes, non-finite values (zero).
    #[test]
    fn a_double_converts_as_its_exact_value() {
        let values = [
            0.0,
            -0.0,
            1.0,
            -2.5,
            0.1,
            5e-324,
            f64::MAX,
            -f64::MIN_POSITIVE,
            f64::INFINITY,
            f64::NAN,
        ];
        for v in values {
            let exact = RBig::try_from(v).unwrap_or(RBig::ZERO);
            let (double, reference) = (
                <f64 as Scalar>::from_double(v),
                <f64 as Scalar>::from_rational(&exact),
            );
            assert_eq!(double.to_bits(), reference.to_bits(), "{v}");
            let (pair, reference) = (
                <faer::fx128 as Scalar>::from_double(v),
                <faer::fx128 as Scalar>::from_rational(&exact),
            );
            assert_eq!(
                (pair.0.to_bits(), pair.1.to_bits()),
                (reference.0.to_bits(), reference.1.to_bits()),
                "{v}"
            );
        }
    }

    /// The one-division rounding of a fraction to `(hi, lo)` is dashu's rounding of the
    /// fraction and of its remainder, or declines: on fractions of 1 to 1500 bits, values exactly
    /// halfway between two doubles (in `hi` and in `lo`), exact doubles, and a remainder far
    /// below `2^-53 hi`.
    #[test]
    fn one_division_rounds_as_dashu() {
        let two = |k: usize| IBig::from(2u8).pow(k);
        let mut cases: Vec<(IBig, UBig)> = vec![
            (two(53) + IBig::ONE, UBig::from(2u8).pow(53)), // 1 + 2^-53: a tie in hi
            (two(53) + IBig::from(3u8), UBig::from(2u8).pow(53)), // a tie the other way
            // 1 + 2^-53 + 2^-200 / 3: a tie in the quotient's bits, broken by the remainder
            (
                (two(53) + IBig::ONE) * two(147) * 3 + IBig::ONE,
                UBig::from(3u8) * UBig::from(2u8).pow(200),
            ),
            // 1 + 2^-60 + 2^-113: lo halfway between 2^-60 and its upper neighbour
            (two(113) + two(53) + IBig::ONE, UBig::from(2u8).pow(113)),
            (IBig::from(-7), UBig::from(8u8)), // exact
            (two(200) + IBig::ONE, UBig::from(3u8)),
        ];
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut word = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for bits in [1usize, 40, 64, 130, 500, 1500] {
            for _ in 0..200 {
                let sign = if word() % 2 == 0 { 1 } else { -1 };
                let d_bits = bits / 2 + word() as usize % 90;
                let mut big = |len: usize| -> UBig {
                    let len = len.max(1);
                    let words: Vec<u64> = (0..len.div_ceil(64)).map(|_| word()).collect();
                    UBig::from_words(&words) >> (words.len() * 64 - len)
                };
                let n = IBig::from(big(bits)) * sign;
                let d = big(d_bits) + UBig::ONE;
                cases.push((n, d));
            }
        }
        let mut declined = 0;
        for (n, d) in &cases {
            match nearest_pair(n, d) {
                Some(pair) => assert_eq!(
                    pair,
                    nearest_pair_by_dashu(n.clone(), d.clone()),
                    "{n} / {d}"
                ),
                None => declined += 1,
            }
        }
        assert!(
            declined < cases.len() / 50,
            "{declined} of {} declined",
            cases.len()
        );
        // the remainder of 1 + 2^-200 is far below 2^-53: declined, not misrounded
        assert_eq!(
            nearest_pair(&(two(200) + IBig::ONE), &UBig::from(2u8).pow(200)),
            None
        );
    }
}
