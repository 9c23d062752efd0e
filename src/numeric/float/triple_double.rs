//! Triple-double: a real as the unevaluated sum of three `f64`s (about 159 bits), for one job —
//! the exact rounding of a polynomial's value to double-double (the nearest `f64`, and the
//! nearest `f64` to what is left) without its exact evaluation.
//!
//! A printed row near alpha = 1 is assessed on the tensor whose every entry is the nearest
//! double-double to its exact value (`from_ratio` of [`crate::numeric::scalar::Scalar`]): an exact
//! evaluation costs big-integer dot products and a division per entry. Here the same pair comes
//! from Horner's rule in triple-double ([`mul_add`], in lanes in [`crate::numeric::poly::horner`])
//! and a bound on its error: where every value within the bound rounds to the same pair
//! ([`nearest_pair`]) that pair is the exact evaluation's, bit for bit; where the bound
//! reaches a rounding boundary (rare), or the value may be zero or an exact double (about one
//! entry in a hundred at a decimal alpha), or is outside the normal range, [`nearest_pair`]
//! declines and the caller evaluates exactly.
//!
//! The bound. One step `a x + c` of [`mul_add`] keeps `a_0 x_0`, `a_0 x_1` and `a_1 x_0` as
//! exact products and their sums exactly (two-sums), rounds the terms of order `2^-106 |a x|`
//! once or twice in `f64` (`~6 · 2^-53 · 2^-106`) and drops `a_1 x_2 + a_2 x_1 + a_2 x_2`
//! (`~2 · 2^-158`): with the parts of `a` and `x` each at most `2^-52` of the one before,
//! it errs by about `2^-153 (|a| |x| + |c|)`. The coefficients and `x` converted from their
//! rationals ([`from_ratio`], truncated at 170 bits) add `2^-158` relative each. Horner's
//! error over a degree-`D` polynomial is then at most `(D + 1)` such steps times
//! `sum_k |c_k| |x|^k` (Higham's bound for Horner's rule); [`ERROR_PER_STEP`] takes
//! `2^-136` per step, a margin of `2^17` over the analysis, for parts not quite
//! normalized after a cancellation. The unit tests of `expansion::collision::at_alpha` check the
//! resulting pairs bit for bit against the exact evaluation over whole tensors at 105 alphas.
//!
//! No crate offers triple-double (the double-double of `faer`/`qd` carries 106 bits, fewer
//! than a correctly rounded double-double needs once the polynomials cancel).

use dashu::base::{BitTest, UnsignedAbs};
use dashu::integer::{IBig, UBig};

/// A triple-double, leading part first.
pub(crate) type Triple = [f64; 3];

/// The bound on one Horner step's error, per unit of `|a| |x| + |c|` (see the module doc).
pub(crate) const ERROR_PER_STEP: f64 = 1.0 / (1u128 << 68) as f64 / (1u128 << 68) as f64;

/// `a + b` exactly as `(s, e)` (Knuth's two-sum, for any magnitudes).
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `a b` exactly as `(p, e)` (one `fma`).
#[inline(always)]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// One step of Horner's rule, `a x + c`, in triple-double (the error is bounded in the
/// module doc).
#[inline(always)]
pub(crate) fn mul_add(a: Triple, x: Triple, c: Triple) -> Triple {
    let (p, e) = two_prod(a[0], x[0]);
    let (q1, f1) = two_prod(a[0], x[1]);
    let (q2, f2) = two_prod(a[1], x[0]);
    // the terms of order 2^-106 |a x|
    let t = a[0].mul_add(x[2], a[1].mul_add(x[1], a[2] * x[0])) + (f1 + f2);
    let (s, g0) = two_sum(p, c[0]);
    let (m, g1) = two_sum(q1, q2);
    let (m, g2) = two_sum(m, e);
    let (m, g3) = two_sum(m, c[1]);
    let (m, g4) = two_sum(m, g0);
    let low = t + c[2] + ((g1 + g2) + (g3 + g4));
    let (u, v) = two_sum(m, low);
    let (r0, w) = two_sum(s, u);
    let (r1, r2) = two_sum(w, v);
    [r0, r1, r2]
}

/// `numerator / denominator` as a triple-double, truncated to its leading 170 bits (relative
/// error below `2^-158`), or `None` outside the normal range.
pub(crate) fn from_ratio(numerator: &IBig, denominator: &UBig) -> Option<Triple> {
    use dashu::base::Sign;
    if *numerator == IBig::ZERO {
        return Some([0.0; 3]);
    }
    let a = numerator.unsigned_abs();
    let s = 170 + denominator.bit_len() as i64 - a.bit_len() as i64;
    let q = if s >= 0 {
        (a << s as usize) / denominator
    } else {
        a / (denominator << (-s) as usize)
    };
    // q has 170 or 171 bits: its top 53, the next 53 and the rest (rounded) as three doubles
    let b = q.bit_len();
    let (high, low) = (u128::try_from(&q >> 64).ok()?, q.as_words()[0]);
    let shift = b - 106; // 64 or 65 bits below the top 106
    let top = high >> (shift - 64);
    let rest = ((high & ((1 << (shift - 64)) - 1)) << 64) | u128::from(low);
    let sign = if numerator.sign() == Sign::Negative {
        -1.0
    } else {
        1.0
    };
    let parts = [
        (top >> 53) as f64 * pow2(b as i64 - 53 - s)?,
        (top & ((1 << 53) - 1)) as f64 * pow2(shift as i64 - s)?,
        // one rounding (u128 to f64 rounds to nearest)
        rest as f64 * pow2(-s)?,
    ];
    parts[0].is_normal().then(|| parts.map(|p| sign * p))
}

/// `2^e` exactly (`None` outside the normal range).
fn pow2(e: i64) -> Option<f64> {
    (-1022..=1023)
        .contains(&e)
        .then(|| f64::from_bits(((e + 1023) as u64) << 52))
}

/// The distances from a normal `x` to the midpoints between it and its neighbours above and
/// below: half an ulp, a quarter on the side toward zero of a power of two.
fn half_gaps(x: f64) -> Option<(f64, f64)> {
    if !x.is_normal() {
        return None;
    }
    let bits = x.abs().to_bits();
    let half = pow2(((bits >> 52) as i64 - 1023) - 53)?;
    let toward_zero = if bits & ((1 << 52) - 1) == 0 {
        half / 2.0
    } else {
        half
    };
    Some(if x > 0.0 {
        (half, toward_zero)
    } else {
        (toward_zero, half)
    })
}

/// `true` if `x + d` rounds to `x` for every `d` within `slack` of `d0 + d1`.
fn rounds_to(x: f64, d0: f64, d1: f64, slack: f64) -> bool {
    let Some((above, below)) = half_gaps(x) else {
        return false;
    };
    let d = d0 + d1;
    // the rounding of d0 + d1 itself, generously
    let slack = slack + d.abs() * f64::EPSILON;
    d + slack < above && d - slack > -below
}

/// The nearest double-double to a value known to lie within `error` of `v`: `(hi, rest)`,
/// `hi` the nearest `f64` to the value and `rest` the nearest `f64` to the value less `hi`,
/// if every value within `error` of `v` gives the same pair; `None` where one might not (a
/// rounding boundary within reach, a value that may be zero, or outside the normal range).
pub(crate) fn nearest_pair(v: Triple, error: f64) -> Option<(f64, f64)> {
    if !error.is_finite() || v.iter().any(|p| !p.is_finite()) {
        return None;
    }
    if v == [0.0; 3] && error == 0.0 {
        return Some((0.0, 0.0));
    }
    // v = hi + d1 + d2 exactly, hi = v rounded (nearly: checked below)
    let (t, e2) = two_sum(v[1], v[2]);
    let (hi, e1) = two_sum(v[0], t);
    let (d1, d2) = two_sum(e1, e2);
    if !rounds_to(hi, d1, d2, error) {
        return None;
    }
    // the value less hi is d1 + d2 (within error): its nearest f64
    if d1 == 0.0 {
        return (d2 == 0.0 && error == 0.0).then_some((hi, 0.0));
    }
    rounds_to(d1, d2, 0.0, error).then_some((hi, d1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use dashu::rational::RBig;

    /// The exact value of a triple-double.
    fn exact(v: Triple) -> RBig {
        v.iter()
            .map(|p| RBig::try_from(*p).unwrap())
            .fold(RBig::ZERO, |a, b| a + b)
    }

    fn random(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    /// The conversion of a rational is within `2^-158` of it, its parts each below an ulp of
    /// the one before.
    #[test]
    fn from_ratio_holds_170_bits() {
        let mut seed = 0x9e37_79b9_7f4a_7c15;
        for k in 0..300 {
            let n = IBig::from(10u8).pow(k % 47) * IBig::from((random(&mut seed) * 1e15) as i64)
                + IBig::from(k);
            let d = UBig::from(3u8).pow(k % 31) * UBig::from(7 + k);
            let v = from_ratio(&n, &d).unwrap();
            let value = RBig::from_parts(n.clone(), d.clone());
            let error = (exact(v) - &value).to_f64().value().abs();
            assert!(
                error <= value.to_f64().value().abs() * 2f64.powi(-158),
                "{n}/{d}: error {error:e}"
            );
            assert!(
                v[1].abs() < v[0].abs() * f64::EPSILON
                    && v[2].abs() <= v[0].abs() * 2f64.powi(-105)
            );
        }
        assert_eq!(from_ratio(&IBig::ZERO, &UBig::ONE), Some([0.0; 3]));
    }

    /// One step errs by far less than [`ERROR_PER_STEP`] of `|a| |x| + |c|`, also where `a x`
    /// and `c` cancel to a few bits.
    #[test]
    fn a_step_is_within_its_bound() {
        let mut seed = 0x2545_f491_4f6c_dd1d;
        let mut worst = 0.0f64;
        for k in 0..2000 {
            let mut triple = |scale: f64| {
                let n = IBig::from((random(&mut seed) * 2f64.powi(62)) as i64)
                    * IBig::from(3u8).pow(40)
                    + IBig::from(k + 1);
                let d = UBig::from(7u8).pow(30);
                let v = from_ratio(&n, &d).unwrap();
                v.map(|p| p * scale)
            };
            let (a, x) = (triple(1.0), triple(1.0));
            // c cancels a x to about 2^-20 on every other case
            let mut c = triple(1.0);
            if k % 2 == 0 {
                let ax = exact(a) * exact(x);
                let near = from_ratio(ax.numerator(), ax.denominator()).unwrap();
                c = [-near[0], -near[1] * (1.0 + 2f64.powi(-20)), 0.0];
            }
            let computed = mul_add(a, x, c);
            let error = (exact(computed) - (exact(a) * exact(x) + exact(c)))
                .to_f64()
                .value()
                .abs();
            let size =
                (exact(a) * exact(x)).to_f64().value().abs() + exact(c).to_f64().value().abs();
            worst = worst.max(error / size);
        }
        assert!(
            worst < ERROR_PER_STEP / 1000.0,
            "worst step error {worst:e}"
        );
    }

    /// The nearest double-double of an exact rational, as the exact evaluation rounds it
    /// (`hi` the value rounded, `rest` the remainder rounded).
    fn exact_pair(x: &RBig) -> (f64, f64) {
        let hi = x.to_f64().value();
        (hi, (x - RBig::try_from(hi).unwrap()).to_f64().value())
    }

    /// Where a pair is given it is the nearest double-double of every value within the error
    /// (checked at both ends, exactly), on values near ties in `hi` and in `rest` (below and
    /// above powers of two, both signs); it is given for almost all values far from them; and
    /// it is declined within the error of a midpoint, at zero and at an exact double.
    #[test]
    fn nearest_pair_rounds_or_declines() {
        let mut seed = 0x1234_5678_9abc_def1;
        let (mut given, mut cases) = (0, 0);
        for k in 0..4000 {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            let hi = sign * (1.0 + (random(&mut seed) + 0.5) * if k % 3 == 0 { 0.0 } else { 1.0 });
            let ulp = hi.abs() * f64::EPSILON;
            // a remainder anywhere, or within a few ulps of rest's own tie
            let mut rest = random(&mut seed) * ulp;
            if k % 5 == 0 {
                rest = sign * ulp / 2.0 * (1.0 - 2f64.powi(-(k % 60)));
            }
            let tail =
                rest * f64::EPSILON * random(&mut seed) * if k % 7 == 0 { 1.0 } else { 1e-3 };
            let error = rest.abs() * 2f64.powi(-60 - (k % 50));
            let v = [hi, rest, tail];
            cases += 1;
            if let Some(pair) = nearest_pair(v, error) {
                given += 1;
                let e = RBig::try_from(error).unwrap();
                for end in [exact(v) - &e, exact(v) + &e] {
                    assert_eq!(pair, exact_pair(&end), "{v:?} within {error:e}");
                }
            }
        }
        assert!(given * 10 > cases * 9, "given {given} of {cases}");
        let ulp = f64::EPSILON;
        // within the error of a midpoint in hi, below a power of two, in rest
        assert_eq!(nearest_pair([1.0, ulp / 2.0, 1e-40], 1e-39), None);
        assert_eq!(nearest_pair([1.0, -ulp / 4.0, 1e-40], 1e-39), None);
        let rest = 1.5 * ulp / 4.0;
        // rest in [2^-54, 2^-53): its midpoints 2^-107 away
        assert_eq!(nearest_pair([1.0, rest, 2f64.powi(-107)], 1e-60), None);
        assert_eq!(
            nearest_pair([1.0, rest, 2f64.powi(-109)], 1e-60),
            Some((1.0, rest))
        );
        // zero and exact doubles need an exact zero error
        assert_eq!(nearest_pair([0.0; 3], 0.0), Some((0.0, 0.0)));
        assert_eq!(nearest_pair([0.0; 3], 1e-300), None);
        assert_eq!(nearest_pair([3.0, 0.0, 0.0], 1e-40), None);
        assert_eq!(nearest_pair([-3.0, 0.0, 0.0], 0.0), Some((-3.0, 0.0)));
    }
}
