//! Majorants of the exact build's values: for each value `x` an exponent `E` with `x b^E` an
//! integer, and a bound `|x| <= B` — the same recursion run on these instead of the numbers
//! says how many primes the modular build needs ([`super::modular`]).
//!
//! `E` follows the ring's rules (a product adds the exponents, a sum takes the largest), so it
//! is the denominator the big-integer build would have given every value, without looking at
//! which terms vanish. `B` is a floating-point number with its own binary exponent (the
//! averages reach `10^300` at the largest orders and dimensions), propagated by
//! `|a b| = |a| |b|` and `|a + b| <= |a| + |b|`. Each operation rounds to nearest, a relative
//! error below `2^-52`, and no bound passes through `2^20` operations, so a computed `B` is
//! short of the true majorant by less than `2^-32` of it — the caller keeps two bits of slack.

use super::arithmetic::Arithmetic;
use dashu::base::{BitTest, UnsignedAbs};
use dashu::integer::{IBig, UBig};
use dashu::rational::RBig;

/// `|x| <= mantissa 2^exponent` and `x b^denominator` an integer.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Bound {
    /// `E`.
    pub denominator: u32,
    /// In `[1, 2)`, or zero.
    mantissa: f64,
    exponent: i32,
}

impl Bound {
    /// `log2` of the bound on `|x b^E|`, for the base `b` (given as `log2 b`).
    pub fn integer_bits(&self, log2_base: f64) -> f64 {
        if self.mantissa == 0.0 {
            return 0.0;
        }
        self.mantissa.log2() + f64::from(self.exponent) + f64::from(self.denominator) * log2_base
    }

    fn normalized(mantissa: f64, exponent: i32, denominator: u32) -> Self {
        if mantissa == 0.0 {
            return Bound {
                denominator,
                ..Bound::default()
            };
        }
        let shift = ((mantissa.to_bits() >> 52) & 0x7ff) as i32 - 1023;
        Bound {
            denominator,
            mantissa: mantissa * power_of_two(-shift),
            exponent: exponent + shift,
        }
    }

    /// A bound on `|n|` (its leading 64 bits, rounded up).
    fn of_integer(n: &UBig) -> Self {
        let bits = n.bit_len();
        let drop = bits.saturating_sub(64);
        let top = u64::try_from(n >> drop).expect("64 bits");
        let top = top as f64 + if drop > 0 { 1.0 } else { 0.0 };
        Bound::normalized(top, drop as i32, 0)
    }
}

/// `2^k` for `|k| <= 1022`.
fn power_of_two(k: i32) -> f64 {
    f64::from_bits(((1023 + k) as u64) << 52)
}

/// Majorants in `Z[1/b]`.
pub(crate) struct Majorant {
    /// `b^k`, `k = 0, 1, ..`
    powers: Vec<UBig>,
}

impl Majorant {
    /// For the base `b`, with denominators up to `b^max_exp` recognized.
    pub fn new(base: &UBig, max_exp: usize) -> Self {
        let mut powers = vec![UBig::ONE];
        for n in 1..=max_exp {
            powers.push(&powers[n - 1] * base);
        }
        Majorant { powers }
    }

    /// `b^k`.
    pub fn power(&self, k: usize) -> &UBig {
        &self.powers[k]
    }
}

impl Arithmetic for Majorant {
    type Elem = Bound;

    fn add(&self, a: Bound, b: Bound) -> Bound {
        let denominator = a.denominator.max(b.denominator);
        let (hi, lo) = if a.exponent >= b.exponent || b.mantissa == 0.0 {
            (a, b)
        } else {
            (b, a)
        };
        if hi.mantissa == 0.0 {
            return Bound { denominator, ..lo };
        }
        // a term below 2^-1022 of the other is within the module doc's slack
        let gap = hi.exponent - lo.exponent;
        let low = if lo.mantissa == 0.0 || gap > 1022 {
            0.0
        } else {
            lo.mantissa * power_of_two(-gap)
        };
        Bound::normalized(hi.mantissa + low, hi.exponent, denominator)
    }

    fn rational(&self, x: &RBig) -> Bound {
        let den = x.denominator();
        let denominator = self
            .powers
            .iter()
            .position(|p| p % den == UBig::ZERO)
            .unwrap_or_else(|| panic!("{x} is not in Z[1/b] up to the powers prepared"));
        // |x| <= n / d, the numerator's leading bits rounded up, the denominator's down
        let n = Bound::of_integer(&x.numerator().unsigned_abs());
        let drop = den.bit_len().saturating_sub(64);
        let d = u64::try_from(den >> drop).expect("64 bits") as f64;
        Bound::normalized(
            n.mantissa / d,
            n.exponent - drop as i32,
            u32::try_from(denominator).expect("a small exponent"),
        )
    }

    fn integer(&self, n: &IBig) -> Bound {
        Bound::of_integer(&n.unsigned_abs())
    }

    fn zero(&self) -> Bound {
        Bound::default()
    }

    fn mul(&self, a: Bound, b: Bound) -> Bound {
        Bound::normalized(
            a.mantissa * b.mantissa,
            a.exponent + b.exponent,
            a.denominator + b.denominator,
        )
    }

    fn mul_add(&self, acc: Bound, a: Bound, b: Bound) -> Bound {
        self.add(acc, self.mul(a, b))
    }

    fn neg(&self, a: Bound) -> Bound {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log2(n: &UBig) -> f64 {
        let drop = n.bit_len().saturating_sub(64);
        (u64::try_from(n >> drop).unwrap() as f64).log2() + drop as f64
    }

    /// `x b^E` is an integer within the bound (and the bound within a bit of it), for
    /// rationals of `Z[1/6]` and a sum of their products from `10^-3` to `10^900`, past the
    /// range of `f64`.
    #[test]
    fn the_bound_covers_the_value_and_its_denominator() {
        let base = UBig::from(6u8);
        let majorant = Majorant::new(&base, 40);
        let values = [
            RBig::from_parts(5.into(), 36u8.into()),
            RBig::from_parts((-7).into(), 12u8.into()),
            RBig::from_parts(IBig::from(10u8).pow(300), 1u8.into()),
            RBig::from_parts((-1).into(), 1296u16.into()),
        ];
        let bounds: Vec<Bound> = values.iter().map(|x| majorant.rational(x)).collect();
        let check = |x: &RBig, b: Bound| {
            let scaled = x * RBig::from(base.pow(b.denominator as usize));
            assert!(scaled.is_int(), "{x} times 6^{}", b.denominator);
            let exact = log2(&scaled.numerator().unsigned_abs());
            let bound = b.integer_bits(base.to_f64().value().log2());
            assert!(
                bound >= exact - 1e-9 && bound <= exact + 1.0,
                "{bound} vs {exact}"
            );
        };
        for (x, &b) in values.iter().zip(&bounds) {
            check(x, b);
        }
        // x0 x2^3 + x1 x3 - x2 x1
        let terms = [(0, 2, 3, 1), (1, 3, 1, 1), (2, 1, 1, -1)];
        let (mut exact, mut bound) = (RBig::ZERO, majorant.zero());
        for (i, j, power, sign) in terms {
            exact += &values[i] * values[j].pow(power) * RBig::from(sign);
            let b_power = (1..power).fold(bounds[j], |acc, _| majorant.mul(acc, bounds[j]));
            let term = if sign < 0 {
                majorant.neg(bounds[i])
            } else {
                bounds[i]
            };
            bound = majorant.mul_add(bound, term, b_power);
        }
        check(&exact, bound);
        assert_eq!(bound.denominator, 6);
        assert!(exact.numerator().unsigned_abs().bit_len() > 2900);
    }
}
