//! The exact dot products of an evaluation on words: numerators against the weights
//! `num^n den^(D-n)` of one alpha, and many polynomials' numerators packed in one buffer.

use super::{AlphaPoly, AlphaPowers, Scalar};
use dashu::base::UnsignedAbs;
use dashu::integer::{IBig, UBig};

/// The value at the alpha `num/den` of `powers` of the polynomial with `count` numerators
/// `xs` (sign, words) over `denominator`, as an unreduced fraction: `sum_n x_n num^n
/// den^(D-n) / (denominator den^D)`, `D = count - 1` (0 for the zero polynomial).
pub(super) fn fraction<'a>(
    xs: impl Iterator<Item = (bool, &'a [u64])> + Clone,
    count: usize,
    denominator: &UBig,
    powers: &AlphaPowers,
    scratch: &mut Vec<u64>,
) -> (IBig, UBig) {
    let top = count.saturating_sub(1);
    let sum = dot_words(xs, powers.weights(top), scratch);
    (sum, denominator * (&powers.den_powers[top]).unsigned_abs())
}

/// The numerators `xs` as (sign, words) terms.
pub(super) fn signed_words(xs: &[IBig]) -> impl Iterator<Item = (bool, &[u64])> + Clone {
    xs.iter().map(|x| {
        let (sign, words) = x.as_sign_words();
        (sign == dashu::base::Sign::Negative, words)
    })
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
    /// Per polynomial, its first term and first word, its number of terms and its
    /// denominator.
    polys: Vec<(usize, usize, usize, UBig)>,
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
            let (term, word) = (packed.terms.len(), packed.words.len());
            for (negative, words) in signed_words(&p.numerators) {
                let len = i32::try_from(words.len()).expect("a numerator of < 2^31 words");
                packed.words.extend_from_slice(words);
                packed.terms.push(if negative { -len } else { len });
            }
            packed
                .polys
                .push((term, word, p.numerators.len(), p.denominator.clone()));
        }
        packed
    }

    /// Each polynomial's value at the alpha of `powers`, the nearest `T` to the exact value:
    /// the same as [`AlphaPoly::value`] of each.
    pub(crate) fn values<T: Scalar>(&self, powers: &AlphaPowers) -> Vec<T> {
        let mut scratch = Vec::new();
        (0..self.polys.len())
            .map(|k| self.value_with(k, powers, &mut scratch))
            .collect()
    }

    /// Polynomial `k`'s value at the alpha of `powers`, as in [`PackedPolys::values`].
    pub(crate) fn value<T: Scalar>(&self, k: usize, powers: &AlphaPowers) -> T {
        self.value_with(k, powers, &mut Vec::new())
    }

    fn value_with<T: Scalar>(&self, k: usize, powers: &AlphaPowers, scratch: &mut Vec<u64>) -> T {
        let (term, word, count, denominator) = &self.polys[k];
        let words = &self.words[*word..];
        let xs = self.terms[*term..term + count]
            .iter()
            .scan(0usize, move |offset, &t| {
                let len = t.unsigned_abs() as usize;
                let x = &words[*offset..*offset + len];
                *offset += len;
                Some((t < 0, x))
            });
        let (numerator, denominator) = fraction(xs, *count, denominator, powers, scratch);
        T::from_ratio(numerator, denominator)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dashu::rational::RBig;

    fn r(n: i64, d: u64) -> RBig {
        RBig::from_parts(n.into(), d.into())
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
            let one_by_one: Vec<RBig> = (0..polynomials.len())
                .map(|k| packed.value(k, &powers))
                .collect();
            assert_eq!(one_by_one, expected, "alpha = {alpha}");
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
