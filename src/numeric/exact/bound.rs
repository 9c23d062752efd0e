//! Majorants of the exact build's values: for each value `x` an exponent `E` with `x b^E` an
//! integer, and a bound `|x| <= 2^L` — the same recursion run on these instead of the numbers
//! says how many primes the modular build needs ([`super::modular`]).
//!
//! `E` follows the ring's rules (a product adds the exponents, a sum takes the largest), so it
//! is the denominator the big-integer build would have given every value, without looking at
//! which terms vanish. `L` is a base-2 logarithm (the averages pass `10^300` at the largest
//! orders and dimensions), propagated by `|a b| = |a| |b|` and `|a + b| <= |a| + |b|`:
//! `log2(2^h + 2^l) = h + g(h - l)` with `g(t) = log2(1 + 2^-t)` read from a table at
//! `t` rounded down to a multiple of `1/256` (`g` decreases, so the entry is an upper bound),
//! each entry rounded up. A sum of `n` terms is thus at most `n/512` bits above the sum of the
//! bounds; the rounding of the logarithms' own additions is below `10^-12` bits. The caller keeps
//! two bits of slack.

use super::arithmetic::Arithmetic;
use dashu::base::{BitTest, UnsignedAbs};
use dashu::integer::{IBig, UBig};
use dashu::rational::RBig;

/// Table steps per unit of `t`.
const STEPS: f64 = 256.0;

/// `|x| <= 2^log2` and `x b^denominator` an integer.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bound {
    /// `E`.
    pub denominator: u32,
    /// `L`; `-inf` for zero.
    log2: f64,
}

impl Bound {
    /// `log2` of the bound on `|x b^E|`, for the base `b` (given as `log2 b`).
    pub(crate) fn integer_bits(&self, log2_base: f64) -> f64 {
        self.log2 + f64::from(self.denominator) * log2_base
    }
}

/// `log2 n`, rounded down (`up = false`) or up, from the leading 64 bits.
fn log2(n: &UBig, up: bool) -> f64 {
    if *n == UBig::ZERO {
        return f64::NEG_INFINITY;
    }
    let drop = n.bit_len().saturating_sub(64);
    let top = u64::try_from(n >> drop).expect("64 bits") as f64;
    if up {
        let top = if drop > 0 { top + 1.0 } else { top };
        top.log2() + drop as f64 + 1e-12
    } else {
        top.log2() + drop as f64 - 1e-12
    }
}

/// Majorants in `Z[1/b]`.
pub(crate) struct Majorant {
    /// `b^k`, `k = 0, 1, ..`
    powers: Vec<UBig>,
    /// `g(i / STEPS)`, rounded up, for `t` up to 64 (beyond, `g(t) < 2^-63`).
    steps: &'static [f64],
}

/// The table of `g`, made once per process.
fn steps() -> &'static [f64] {
    static TABLE: std::sync::OnceLock<Vec<f64>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        (0..64 * STEPS as usize)
            .map(|i| {
                ((-(i as f64) / STEPS).exp2().ln_1p() / std::f64::consts::LN_2)
                    .next_up()
                    .next_up()
            })
            .collect()
    })
}

impl Majorant {
    /// For the base `b`, with denominators up to `b^max_exp` (at least `b`) recognized.
    pub(crate) fn new(base: &UBig, max_exp: usize) -> Self {
        let mut powers = vec![UBig::ONE];
        for n in 1..=max_exp.max(1) {
            powers.push(&powers[n - 1] * base);
        }
        Majorant {
            powers,
            steps: steps(),
        }
    }

    /// `b^k` (from the table where it reaches).
    pub(crate) fn power(&self, k: usize) -> UBig {
        match self.powers.get(k) {
            Some(p) => p.clone(),
            None => self.powers[1].pow(k),
        }
    }
}

impl Arithmetic for Majorant {
    type Elem = Bound;
    type Sum = Bound;

    fn add(&self, a: Bound, b: Bound) -> Bound {
        let (high, low) = if a.log2 >= b.log2 {
            (a.log2, b.log2)
        } else {
            (b.log2, a.log2)
        };
        let log2 = if low == f64::NEG_INFINITY {
            high
        } else {
            // t >= 64 (and an infinite gap) saturate to the last entry
            let i = (((high - low) * STEPS) as usize).min(self.steps.len() - 1);
            high + self.steps[i]
        };
        Bound {
            denominator: a.denominator.max(b.denominator),
            log2,
        }
    }

    fn rational(&self, x: &RBig) -> Bound {
        let den = x.denominator();
        let denominator = self
            .powers
            .iter()
            .position(|p| p % den == UBig::ZERO)
            .unwrap_or_else(|| panic!("{x} is not in Z[1/b] up to the powers prepared"));
        Bound {
            denominator: u32::try_from(denominator).expect("a small exponent"),
            log2: log2(&x.numerator().unsigned_abs(), true) - log2(den, false),
        }
    }

    fn integer(&self, n: &IBig) -> Bound {
        Bound {
            denominator: 0,
            log2: log2(&n.unsigned_abs(), true),
        }
    }

    fn zero(&self) -> Bound {
        Bound {
            denominator: 0,
            log2: f64::NEG_INFINITY,
        }
    }

    fn mul(&self, a: Bound, b: Bound) -> Bound {
        Bound {
            denominator: a.denominator + b.denominator,
            log2: a.log2 + b.log2,
        }
    }

    fn neg(&self, a: Bound) -> Bound {
        a
    }

    fn empty_sum(&self) -> Bound {
        self.zero()
    }

    fn add_product(&self, sum: &mut Bound, a: Bound, b: Bound) {
        *sum = self.mul_add(*sum, a, b);
    }

    fn sum_value(&self, sum: Bound) -> Bound {
        sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log2_exact(n: &UBig) -> f64 {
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
            let exact = log2_exact(&scaled.numerator().unsigned_abs());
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
        // the powers of the base, in the table and past it
        assert_eq!(majorant.power(6), base.pow(6));
        assert_eq!(majorant.power(50), base.pow(50));
        assert!(exact.numerator().unsigned_abs().bit_len() > 2900);
    }
}
