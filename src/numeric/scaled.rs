//! The ring `Z[1/b]` of rationals whose denominator is a power of one base `b`, with `b = 2m`
//! for a dimension `d = n/m` (`b = 2` for integer `d`).
//!
//! Every Gaussian average in the collision tensor (`ω`, `ν`, `π_m = ((d-1)/2)_m`, the scaled
//! Sonine coefficients `p! s_{p,i}`, powers of `1/2`) lies in this ring, so the whole build is
//! integer arithmetic: sums align exponents by a multiplication, and no gcd is taken until the
//! final entries. (General rationals — `dashu`'s `RBig` — reduce by a gcd on every operation,
//! which was most of the build time; see the closing note of the core issue.)

use dashu::base::PowerOfTwo;
use dashu::integer::{IBig, UBig};
use dashu::rational::RBig;

/// `num / b^exp`.
#[derive(Clone, Debug)]
pub(crate) struct Scaled {
    pub num: IBig,
    pub exp: usize,
}

/// `sum_n nums[n] alpha^n / b^exp`.
#[derive(Clone, Debug, Default)]
pub(crate) struct ScaledPoly {
    pub nums: Vec<IBig>,
    pub exp: usize,
}

/// Powers of the base, and the ring operations that need them.
pub(crate) struct Ring {
    base: UBig,
    powers: Vec<IBig>,
    /// `s` when the base is `2^s` (integer `d`): exponents are then aligned by shifts, not
    /// products.
    shift: Option<usize>,
}

impl Ring {
    /// The ring for base `b`, with powers precomputed up to `max_exp`.
    pub fn new(base: UBig, max_exp: usize) -> Self {
        let b = IBig::from(base.clone());
        let mut powers = vec![IBig::ONE];
        for n in 1..=max_exp {
            powers.push(&powers[n - 1] * &b);
        }
        let shift = base
            .is_power_of_two()
            .then(|| base.trailing_zeros().unwrap_or(0));
        Ring {
            base,
            powers,
            shift,
        }
    }

    pub fn power(&self, n: usize) -> &IBig {
        &self.powers[n]
    }

    /// `x b^n`: a shift for a base `2^s`, else a product.
    pub fn lift(&self, x: IBig, n: usize) -> IBig {
        match (n, self.shift) {
            (0, _) => x,
            (_, Some(s)) => x << (s * n),
            (_, None) => x * self.power(n),
        }
    }

    /// An element of the ring from an exact rational whose denominator divides a power of `b`.
    pub fn element(&self, x: &RBig) -> Scaled {
        let den = IBig::from(x.denominator().clone());
        let exp = (0..self.powers.len())
            .find(|&k| self.power(k) % &den == IBig::ZERO)
            .unwrap_or_else(|| panic!("{x} is not in Z[1/{}]", self.base));
        Scaled {
            num: x.numerator() * (self.power(exp) / den),
            exp,
        }
    }

    /// An integer.
    pub fn integer(n: IBig) -> Scaled {
        Scaled { num: n, exp: 0 }
    }

    /// Product.
    pub fn mul(a: &Scaled, b: &Scaled) -> Scaled {
        Scaled {
            num: &a.num * &b.num,
            exp: a.exp + b.exp,
        }
    }

    /// `sum_t x_t y_t`, exponents aligned once to the largest.
    pub fn dot<'a>(&self, pairs: impl Iterator<Item = (&'a Scaled, &'a Scaled)> + Clone) -> Scaled {
        let exp = pairs.clone().map(|(x, y)| x.exp + y.exp).max().unwrap_or(0);
        let num = pairs.fold(IBig::ZERO, |acc, (x, y)| {
            if x.num == IBig::ZERO || y.num == IBig::ZERO {
                acc
            } else {
                acc + self.lift(&x.num * &y.num, exp - x.exp - y.exp)
            }
        });
        Scaled { num, exp }
    }

    /// `acc += c * p`.
    pub fn add_scaled(&self, acc: &mut ScaledPoly, c: &Scaled, p: &ScaledPoly) {
        if c.num == IBig::ZERO || p.nums.is_empty() {
            return;
        }
        let exp = c.exp + p.exp;
        if acc.nums.is_empty() {
            acc.exp = exp;
        }
        if exp > acc.exp {
            let raise = exp - acc.exp;
            acc.nums
                .iter_mut()
                .for_each(|n| *n = self.lift(std::mem::take(n), raise));
            acc.exp = exp;
        }
        if acc.nums.len() < p.nums.len() {
            acc.nums.resize(p.nums.len(), IBig::ZERO);
        }
        let factor = self.lift(c.num.clone(), acc.exp - exp);
        for (a, x) in acc.nums.iter_mut().zip(&p.nums) {
            *a += &factor * x;
        }
    }

    /// The exact rational coefficients of `p / divisor`.
    pub fn to_rationals(&self, p: &ScaledPoly, divisor: &IBig) -> Vec<RBig> {
        let den = self.power(p.exp) * divisor;
        p.nums
            .iter()
            .map(|n| RBig::from_parts_signed(n.clone(), den.clone()))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// In base 6 (products align the exponents) and base 2 (shifts do).
    #[test]
    fn ring_arithmetic_is_exact() {
        for (base, x_den, y_den) in [(6u8, 36u8, 12u8), (2, 8, 4)] {
            ring_arithmetic_in(base, x_den, y_den);
        }
    }

    fn ring_arithmetic_in(base: u8, x_den: u8, y_den: u8) {
        let ring = Ring::new(UBig::from(base), 20);
        let x = RBig::from_parts(5.into(), x_den.into());
        let y = RBig::from_parts((-7).into(), y_den.into());
        let (sx, sy) = (ring.element(&x), ring.element(&y));
        let one = Ring::integer(IBig::ONE);
        let s = ring.dot([(&sx, &one), (&sx, &sy)].into_iter());
        let back = ring.to_rationals(
            &ScaledPoly {
                nums: vec![s.num],
                exp: s.exp,
            },
            &IBig::ONE,
        );
        assert_eq!(back[0], &x + &x * &y);
        // the same sum by add_scaled, in both orders: the accumulator lifted, then the term
        let poly = |v: &Scaled| ScaledPoly {
            nums: vec![v.num.clone()],
            exp: v.exp,
        };
        for first_small in [true, false] {
            let mut acc = ScaledPoly::default();
            let terms = [(&one, poly(&sx)), (&sx, poly(&sy))];
            let order: [usize; 2] = if first_small { [0, 1] } else { [1, 0] };
            for t in order {
                ring.add_scaled(&mut acc, terms[t].0, &terms[t].1);
            }
            assert_eq!(ring.to_rationals(&acc, &IBig::ONE)[0], &x + &x * &y);
        }
    }
}
