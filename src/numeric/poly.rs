//! Polynomials in the coefficient of restitution `alpha` with rational coefficients, and the
//! scalar types the moment equations are evaluated in.
//!
//! Every collision-moment entry is `K_d ×` such a polynomial (MATH.md). It is held as integer
//! numerators over one common denominator, so evaluating it at a rational alpha is an integer
//! dot product followed by a single division: exact, and rounded to `f64` once, at the end.
//! (Evaluating the alternating, growing coefficients in `f64` Horner form would cancel digits
//! exactly where the equations are delicate.) No polynomial crate offers exact rational
//! coefficients with this evaluation, hence this small module. Two pieces of it are written
//! at the word level because `dashu`'s general operations cost most of an evaluation: the dot
//! product of numerators and weights (schoolbook products added into two word buffers, no
//! allocation per term) and the rounding of the fraction to double-double (one division to a
//! 121-bit quotient and a sticky bit, where two conversions and a rational subtraction were
//! needed; it declines, to that general route, where the quotient cannot decide).

use crate::numeric::real::Real;
use dashu::base::{Gcd, UnsignedAbs};
use dashu::integer::{IBig, UBig};
use dashu::rational::{RBig, Relaxed};
use std::ops::{Add, Div, Mul, Neg, Sub};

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
        let top = self.degree();
        let sum = dot(&self.numerators, powers.weights(top));
        let den = &self.denominator * (&powers.den_powers[top]).unsigned_abs();
        (sum, den)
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

/// `sum_n x_n y_n` exactly (see [`dot_words`]).
fn dot(xs: &[IBig], ys: &[IBig]) -> IBig {
    let xs = xs.iter().map(|x| {
        let (sign, words) = x.as_sign_words();
        (sign == dashu::base::Sign::Negative, words)
    });
    dot_words(xs, ys, &mut Vec::new())
}

/// `sum_n x_n y_n` exactly, each `x_n` given by its sign (`true`: negative) and magnitude's
/// words: schoolbook products of the words added into two buffers (the positive and the
/// negative terms, in `scratch`, reused across calls) and one big integer made at the end,
/// where `dashu` would allocate every product and every partial sum (most of an exact
/// evaluation's time).
fn dot_words<'a>(
    xs: impl Iterator<Item = (bool, &'a [u64])> + Clone,
    ys: &[IBig],
    scratch: &mut Vec<u64>,
) -> IBig {
    let longest_x = xs.clone().map(|(_, x)| x.len()).max().unwrap_or(0);
    let longest_y = ys
        .iter()
        .map(|y| y.as_sign_words().1.len())
        .max()
        .unwrap_or(0);
    // D + 1 <= 2^64 terms add at most one word
    let width = longest_x + longest_y + 1;
    scratch.clear();
    scratch.resize(2 * width, 0);
    let (positive, negative) = scratch.split_at_mut(width);
    for ((negative_x, x), y) in xs.zip(ys) {
        let (sy, y) = y.as_sign_words();
        let sum = if negative_x != (sy == dashu::base::Sign::Negative) {
            &mut *negative
        } else {
            &mut *positive
        };
        for (i, &xi) in x.iter().enumerate() {
            let mut carry = 0u64;
            for (j, &yj) in y.iter().enumerate() {
                let t =
                    u128::from(xi) * u128::from(yj) + u128::from(sum[i + j]) + u128::from(carry);
                sum[i + j] = t as u64;
                carry = (t >> 64) as u64;
            }
            for word in &mut sum[i + y.len()..] {
                if carry == 0 {
                    break;
                }
                let (w, overflow) = word.overflowing_add(carry);
                *word = w;
                carry = u64::from(overflow);
            }
        }
    }
    IBig::from(UBig::from_words(positive)) - IBig::from(UBig::from_words(negative))
}

/// Many polynomials' numerators in one buffer of words, in the order they are evaluated (the
/// terms of one polynomial after another), each term's sign and length and each polynomial's
/// denominator beside: an exact evaluation of all of them at one alpha then reads memory in
/// one stream. (Read from the polynomials' own `IBig`s, scattered over the heap, the cache
/// misses were most of the evaluation's time.)
#[derive(Clone, Debug)]
pub(crate) struct PackedPolys {
    words: Vec<u64>,
    /// Per term, its length in words, negated for a negative numerator.
    terms: Vec<i32>,
    /// Per polynomial, its number of terms and its denominator.
    polys: Vec<(usize, UBig)>,
}

impl PackedPolys {
    /// Pack `polynomials`, in this order.
    pub(crate) fn new<'a>(polynomials: impl Iterator<Item = &'a AlphaPoly>) -> Self {
        let mut packed = PackedPolys {
            words: Vec::new(),
            terms: Vec::new(),
            polys: Vec::new(),
        };
        for p in polynomials {
            for n in &p.numerators {
                let (sign, words) = n.as_sign_words();
                let len = i32::try_from(words.len()).expect("a numerator of < 2^31 words");
                packed.words.extend_from_slice(words);
                packed.terms.push(if sign == dashu::base::Sign::Negative {
                    -len
                } else {
                    len
                });
            }
            packed
                .polys
                .push((p.numerators.len(), p.denominator.clone()));
        }
        packed
    }

    /// Each polynomial's value at the alpha of `powers`, the nearest `T` to the exact value:
    /// the same as [`AlphaPoly::value`] of each.
    pub(crate) fn values<T: Scalar>(&self, powers: &AlphaPowers) -> Vec<T> {
        let mut scratch = Vec::new();
        let (mut word, mut term) = (0, 0);
        self.polys
            .iter()
            .map(|(count, denominator)| {
                let terms = &self.terms[term..term + count];
                let words = &self.words[word..];
                term += count;
                let xs = terms.iter().scan(0usize, move |offset, &t| {
                    let len = t.unsigned_abs() as usize;
                    let x = &words[*offset..*offset + len];
                    *offset += len;
                    Some((t < 0, x))
                });
                word += terms
                    .iter()
                    .map(|t| t.unsigned_abs() as usize)
                    .sum::<usize>();
                let top = count.saturating_sub(1);
                let sum = dot_words(xs, powers.weights(top), &mut scratch);
                T::from_ratio(sum, denominator * (&powers.den_powers[top]).unsigned_abs())
            })
            .collect()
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
}

impl Scalar for f64 {
    fn zero() -> Self {
        0.0
    }
    fn from_rational(x: &RBig) -> Self {
        x.to_f64().value()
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
        crate::numeric::real::from_rational(x)
    }
    fn from_ratio(numerator: IBig, denominator: UBig) -> Self {
        // the leading part is the value rounded to f64, the trailing part the remainder
        // `(numerator - hi denominator) / denominator` rounded: as `from_rational`, without a gcd
        let (hi, rest) = nearest_pair(&numerator, &denominator)
            .unwrap_or_else(|| nearest_pair_by_dashu(numerator, denominator));
        <faer::fx128 as Real>::from_f64(hi) + <faer::fx128 as Real>::from_f64(rest)
    }
    fn to_f64(&self) -> f64 {
        self.0 + self.1
    }
    fn mat_vec(m: &[Vec<Self>], a: &[Self]) -> Vec<Self> {
        crate::numeric::double_double::mat_vec(m, a)
    }
    fn sub_scaled(x: &mut [Self], f: &Self, p: &[Self]) {
        crate::numeric::double_double::sub_scaled(x, f, p)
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
                let reference = crate::numeric::real::from_rational::<faer::fx128>(&exact);
                assert_eq!((dd.0, dd.1), (reference.0, reference.1), "alpha = {alpha}");
                assert_eq!(p.value::<RBig>(&powers), exact);
            }
            for (c, dd) in p
                .coefficients()
                .iter()
                .zip(p.coefficients_in::<faer::fx128>())
            {
                let reference = crate::numeric::real::from_rational::<faer::fx128>(c);
                assert_eq!((dd.0, dd.1), (reference.0, reference.1));
            }
        }
    }

    /// Packed, the polynomials evaluate to the same values as each alone: multi-word and
    /// single-word numerators of both signs, a constant, the zero polynomial, in one buffer.
    #[test]
    fn packed_values_are_each_polynomials_value() {
        let long: Vec<RBig> = (0..=24)
            .map(|n| {
                let sign = if n % 3 == 0 { -1 } else { 1 };
                RBig::from(IBig::from(sign) * IBig::from(10u8).pow(5 * n + 1)) / RBig::from(7 + n)
            })
            .collect();
        let polynomials = [
            AlphaPoly::from_coefficients(&long),
            AlphaPoly::from_coefficients(&[]),
            AlphaPoly::from_coefficients(&[r(-5, 9), r(2, 7), r(0, 1), r(-1, 3)]),
            AlphaPoly::from_coefficients(&[r(1, 3)]),
        ];
        let packed = PackedPolys::new(polynomials.iter());
        for alpha in [r(37, 100), r(999, 1000), r(0, 1), r(1, 1)] {
            let powers = AlphaPowers::new(&alpha, 24);
            let exact: Vec<RBig> = packed.values(&powers);
            let expected: Vec<RBig> = polynomials.iter().map(|p| p.eval(&powers)).collect();
            assert_eq!(exact, expected, "alpha = {alpha}");
            let rounded: Vec<faer::fx128> = packed.values(&powers);
            for (dd, p) in rounded.iter().zip(&polynomials) {
                let reference: faer::fx128 = p.value(&powers);
                assert_eq!(
                    (dd.0.to_bits(), dd.1.to_bits()),
                    (reference.0.to_bits(), reference.1.to_bits())
                );
            }
        }
    }
}
