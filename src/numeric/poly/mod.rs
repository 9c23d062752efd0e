//! Polynomials in the coefficient of restitution `alpha` with rational coefficients, and their
//! evaluation in the scalar types the moment equations are solved in.
//!
//! Every collision-moment entry is `K_d ×` such a polynomial (theory.md#eq-muapp). It is held as integer
//! numerators over one common denominator, so evaluating it at a rational alpha is an integer
//! dot product followed by a single division: exact, and rounded to `f64` once, at the end.
//! (Evaluating the alternating, growing coefficients in `f64` Horner form would cancel digits
//! exactly where the equations are delicate.) No polynomial crate offers exact rational
//! coefficients with this evaluation, hence this small module. Two pieces of it are written
//! at the word level because `dashu`'s general operations cost most of an evaluation: the dot
//! product of numerators and weights (`words`: schoolbook products added into two word
//! buffers, no allocation per term, and many polynomials' numerators packed in one buffer) and
//! the rounding of the fraction to double-double (`crate::numeric::scalar`, beside the number
//! types it rounds to: one division to a 121-bit quotient and a sticky bit, where two conversions and a
//! rational subtraction were needed; it declines, to that general route, where the quotient
//! cannot decide).

pub(crate) mod horner;
mod words;

pub use crate::numeric::scalar::Scalar;
pub(crate) use words::PackedPolys;

use dashu::base::{Gcd, UnsignedAbs};
use dashu::integer::{IBig, UBig};
use dashu::rational::RBig;

/// `p(alpha) = sum_n numerators[n] alpha^n / denominator`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AlphaPoly {
    numerators: Vec<IBig>,
    denominator: UBig,
}

/// Powers of a rational alpha `= num/den`, shared by all the polynomials evaluated at it, and
/// per degree `D` the weights `num^n den^(D-n)` of a degree-`D` polynomial's numerators (made
/// once, on first use: one big multiplication per term instead of two).
#[derive(Clone, Debug)]
pub struct AlphaPowers {
    alpha: RBig,
    num_powers: Vec<IBig>,
    den_powers: Vec<IBig>,
    weights: Vec<std::sync::OnceLock<Vec<IBig>>>,
}

impl AlphaPowers {
    /// Powers up to `max_degree`.
    pub fn new(alpha: &RBig, max_degree: usize) -> Self {
        let (num, den) = (
            alpha.numerator().clone(),
            IBig::from(alpha.denominator().clone()),
        );
        let mut num_powers = vec![IBig::ONE];
        let mut den_powers = vec![IBig::ONE];
        for n in 1..=max_degree {
            num_powers.push(&num_powers[n - 1] * &num);
            den_powers.push(&den_powers[n - 1] * &den);
        }
        AlphaPowers {
            alpha: alpha.clone(),
            num_powers,
            den_powers,
            weights: (0..=max_degree)
                .map(|_| std::sync::OnceLock::new())
                .collect(),
        }
    }

    /// `num^n den^(top-n)`, `n = 0..=top`.
    fn weights(&self, top: usize) -> &[IBig] {
        self.weights[top].get_or_init(|| {
            (0..=top)
                .map(|n| &self.num_powers[n] * &self.den_powers[top - n])
                .collect()
        })
    }

    /// The alpha these are powers of.
    pub fn alpha(&self) -> &RBig {
        &self.alpha
    }
}

impl AlphaPoly {
    /// From rational coefficients in increasing powers of alpha.
    pub fn from_coefficients(coefficients: &[RBig]) -> Self {
        let mut denominator = UBig::ONE;
        for c in coefficients {
            let g = (&denominator).gcd(c.denominator());
            denominator = &denominator / g * c.denominator();
        }
        let common = RBig::from(denominator.clone());
        let mut numerators: Vec<IBig> = coefficients
            .iter()
            .map(|c| {
                let scaled = c * &common;
                debug_assert!(scaled.is_int());
                scaled.numerator().clone()
            })
            .collect();
        while numerators.last().is_some_and(|n| *n == IBig::ZERO) {
            numerators.pop();
        }
        AlphaPoly {
            numerators,
            denominator,
        }
    }

    /// From integer numerators over one common denominator (in increasing powers of alpha),
    /// not necessarily in lowest terms: the same polynomial as [`AlphaPoly::from_coefficients`]
    /// gives for the fractions `numerators[n] / denominator`, with one running gcd in place of
    /// a gcd per coefficient (the lowest common denominator is `denominator / g`, `g` the gcd
    /// of the denominator and every numerator).
    pub fn from_fraction(mut numerators: Vec<IBig>, denominator: UBig) -> Self {
        while numerators.last().is_some_and(|n| *n == IBig::ZERO) {
            numerators.pop();
        }
        let mut g = denominator.clone();
        for n in &numerators {
            if g == UBig::ONE {
                break;
            }
            g = (&g).gcd(&n.unsigned_abs());
        }
        let divisor = IBig::from(g.clone());
        AlphaPoly {
            numerators: numerators.into_iter().map(|n| n / &divisor).collect(),
            denominator: denominator / g,
        }
    }

    /// Rational coefficients in increasing powers of alpha (empty for the zero polynomial).
    pub fn coefficients(&self) -> Vec<RBig> {
        self.numerators
            .iter()
            .map(|n| RBig::from_parts(n.clone(), self.denominator.clone()))
            .collect()
    }

    /// The coefficients in increasing powers of alpha, each the nearest `T`
    /// ([`Scalar::from_ratio`], without reducing the fractions).
    pub fn coefficients_in<T: Scalar>(&self) -> Vec<T> {
        self.numerators
            .iter()
            .map(|n| T::from_ratio(n.clone(), self.denominator.clone()))
            .collect()
    }

    /// The coefficients in increasing powers of alpha in triple-double
    /// ([`crate::numeric::float::triple_double::from_ratio`]), `None` if one is outside the normal
    /// range.
    pub(crate) fn coefficients_in_triple_double(
        &self,
    ) -> Option<Vec<crate::numeric::float::triple_double::Triple>> {
        self.numerators
            .iter()
            .map(|n| crate::numeric::float::triple_double::from_ratio(n, &self.denominator))
            .collect()
    }

    /// Degree (0 for constants and for the zero polynomial).
    pub fn degree(&self) -> usize {
        self.numerators.len().saturating_sub(1)
    }

    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.numerators.is_empty()
    }

    /// Exact value at the alpha of `powers` (which must reach this degree).
    pub fn eval(&self, powers: &AlphaPowers) -> RBig {
        let (numerator, denominator) = self.ratio(powers);
        RBig::from_parts(numerator, denominator)
    }

    /// The value at the alpha of `powers` in `T`: the nearest `T` to the exact value
    /// ([`Scalar::from_ratio`]: for `f64` and double-double without reducing the fraction).
    pub fn value<T: Scalar>(&self, powers: &AlphaPowers) -> T {
        let (numerator, denominator) = self.ratio(powers);
        T::from_ratio(numerator, denominator)
    }

    /// The exact value as an unreduced fraction.
    fn ratio(&self, powers: &AlphaPowers) -> (IBig, UBig) {
        let xs = words::signed_words(&self.numerators);
        let count = self.numerators.len();
        words::fraction(xs, count, &self.denominator, powers, &mut Vec::new())
    }

    /// Exact quotient by `1 - alpha^2`, or `None` when it does not divide.
    pub fn div_one_minus_alpha_squared(&self) -> Option<AlphaPoly> {
        // p(alpha) = (1 - alpha^2) q(alpha): from the top, q_{n-2} = -p_n + q_n ...
        let p = self.coefficients();
        if p.is_empty() {
            return Some(self.clone());
        }
        let n = p.len();
        if n < 3 {
            return None;
        }
        let mut q = vec![RBig::ZERO; n - 2];
        let mut rem = p.clone();
        for m in (2..n).rev() {
            // rem_m alpha^m = -q_{m-2} alpha^m  => q_{m-2} = -rem_m, and rem_{m-2} -= q_{m-2}.
            let c = -rem[m].clone();
            rem[m - 2] = &rem[m - 2] - &c;
            rem[m] = RBig::ZERO;
            q[m - 2] = c;
        }
        (rem[0] == RBig::ZERO && rem[1] == RBig::ZERO).then(|| AlphaPoly::from_coefficients(&q))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(n: i64, d: u64) -> RBig {
        RBig::from_parts(n.into(), d.into())
    }

    #[test]
    fn exact_evaluation() {
        // p = 1/3 - alpha/2 + 5 alpha^2 / 7
        let p = AlphaPoly::from_coefficients(&[r(1, 3), r(-1, 2), r(5, 7)]);
        let alpha = r(3, 10);
        let expected = r(1, 3) - r(1, 2) * &alpha + r(5, 7) * &alpha * &alpha;
        assert_eq!(p.eval(&AlphaPowers::new(&alpha, 2)), expected);
    }

    /// Numerators over a common denominator not in lowest terms give the canonical polynomial:
    /// equal to the one built from the reduced fractions (a factor shared by all, one shared by
    /// some only, trailing zeros, the zero polynomial).
    #[test]
    fn from_fraction_is_in_lowest_terms() {
        let n = |v: &[i64]| v.iter().map(|&x| IBig::from(x)).collect::<Vec<_>>();
        for (numerators, denominator) in [
            (n(&[6, -18, 30]), 24u64),
            (n(&[4, 2, 0, 0]), 8),
            (n(&[-7, 14]), 21),
            (n(&[5, 3]), 1),
            (n(&[0, 0]), 12),
            (n(&[]), 5),
        ] {
            let coefficients: Vec<RBig> = numerators
                .iter()
                .map(|x| RBig::from_parts(x.clone(), denominator.into()))
                .collect();
            let built = AlphaPoly::from_fraction(numerators, denominator.into());
            assert_eq!(built, AlphaPoly::from_coefficients(&coefficients));
        }
        assert_eq!(
            AlphaPoly::from_fraction(n(&[6, -18, 30]), 24u8.into()),
            AlphaPoly {
                numerators: n(&[1, -3, 5]),
                denominator: 4u8.into()
            }
        );
    }

    #[test]
    fn division_by_one_minus_alpha_squared() {
        // (1 - a^2)(2 + 3a) = 2 + 3a - 2a^2 - 3a^3
        let p = AlphaPoly::from_coefficients(&[r(2, 1), r(3, 1), r(-2, 1), r(-3, 1)]);
        let q = p.div_one_minus_alpha_squared().unwrap();
        assert_eq!(q.coefficients(), vec![r(2, 1), r(3, 1)]);
        let not = AlphaPoly::from_coefficients(&[r(1, 1), r(0, 1), r(1, 1)]);
        assert!(not.div_one_minus_alpha_squared().is_none());
    }

    /// The unreduced conversion gives the same `f64` and double-double as rounding the reduced
    /// exact value (`from_rational`), on alternating coefficients whose terms cancel, at alphas
    /// with a decimal, a binary and a zero numerator, and for the zero polynomial.
    #[test]
    fn value_is_the_exact_value_rounded() {
        let coefficients: Vec<RBig> = (0..=24)
            .map(|n| {
                let sign = if n % 2 == 0 { 1 } else { -1 };
                r(
                    sign * (1i64 << 40) * (n as i64 + 1) + 7,
                    3u64.pow(n % 13) * 5,
                )
            })
            .collect();
        for p in [
            AlphaPoly::from_coefficients(&coefficients),
            AlphaPoly::from_coefficients(&[r(1, 3)]),
            AlphaPoly::from_coefficients(&[]),
        ] {
            for alpha in [r(37, 100), r(999, 1000), r(3, 8), r(0, 1), r(1, 1)] {
                let powers = AlphaPowers::new(&alpha, 24);
                let exact = p.eval(&powers);
                assert_eq!(p.value::<f64>(&powers), exact.to_f64().value());
                let dd: faer::fx128 = p.value(&powers);
                let reference = crate::numeric::float::real::from_rational::<faer::fx128>(&exact);
                assert_eq!((dd.0, dd.1), (reference.0, reference.1), "alpha = {alpha}");
                assert_eq!(p.value::<RBig>(&powers), exact);
            }
            for (c, dd) in p
                .coefficients()
                .iter()
                .zip(p.coefficients_in::<faer::fx128>())
            {
                let reference = crate::numeric::float::real::from_rational::<faer::fx128>(c);
                assert_eq!((dd.0, dd.1), (reference.0, reference.1));
            }
        }
    }
}
