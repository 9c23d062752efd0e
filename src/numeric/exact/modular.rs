//! `Z[1/b]` modulo a word prime, the primes themselves, and the way back to the integers (the
//! Chinese remainder theorem in Garner's mixed-radix form).
//!
//! The Montgomery multiplication is `num-modular`'s (already under `dashu`); a reduction
//! written for primes below `2^63` (no overflow branches) was no faster — whole-process wall
//! time 0.98 of this at N = 20 and 1.12 at N = 30, where the smaller primes needed one more.
//! What is written here is what `num-modular` does not offer: sums of products (the build's
//! dot products and linear combinations of polynomials) added unreduced, exactly in 192 bits,
//! and reduced once per sum by Montgomery's reduction on the same representation — one word
//! product per term instead of three; the exact N = 20 build in 0.54 of the time.
//! The primes are the largest ones below `2^64` that do not divide `b`, found by a
//! deterministic Miller–Rabin test (the first twelve primes as witnesses decide every 64-bit
//! integer): a few lines, where a primality crate would be a dependency for them alone. Rebuilding an integer from its
//! residues is Garner's algorithm with the final Horner sum on 64-bit limbs (one pass, no
//! big-integer allocation per digit).

use super::arithmetic::Arithmetic;
use dashu::base::{BitTest, Sign, UnsignedAbs};
use dashu::integer::{IBig, UBig};
use dashu::rational::RBig;
use num_modular::{Montgomery, Reducer};

/// `Z[1/b]` modulo a prime `p` not dividing `b`; elements in Montgomery form (`x R mod p`,
/// `R = 2^64`, as `num-modular` keeps them).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Modular {
    prime: u64,
    reducer: Montgomery<u64>,
    /// `-p^{-1} mod 2^64`.
    neg_inverse: u64,
    /// `2^128 mod p`.
    r_squared: u64,
}

/// A sum of products of elements, exact: 128-bit products added into 192 bits (`carries`
/// counts the overflows of `low`), reduced once at the end.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct WideSum {
    low: u128,
    carries: u64,
}

impl Modular {
    /// Arithmetic modulo `prime` (odd, above `2^63`).
    pub(crate) fn new(prime: u64) -> Self {
        assert!(prime > 1 << 63, "word primes above 2^63");
        // p^{-1} mod 2^64 by Newton's iteration (each step doubles the correct low bits; p is
        // its own inverse modulo 8)
        let inverse = (0..5).fold(prime, |x, _| {
            x.wrapping_mul(2u64.wrapping_sub(prime.wrapping_mul(x)))
        });
        let r = prime.wrapping_neg(); // 2^64 mod p, as p > 2^63
        Modular {
            prime,
            reducer: Montgomery::<u64>::new(prime),
            neg_inverse: inverse.wrapping_neg(),
            r_squared: (u128::from(r) * u128::from(r) % u128::from(prime)) as u64,
        }
    }

    /// Montgomery's reduction: `(high 2^64 + low) / 2^64 mod p` in `0..p`, for `high < p`.
    fn redc(&self, high: u64, low: u64) -> u64 {
        let m = low.wrapping_mul(self.neg_inverse);
        let value = (u128::from(high) << 64) | u128::from(low);
        let (t, overflow) = value.overflowing_add(u128::from(m) * u128::from(self.prime));
        let t = (t >> 64) as u64;
        if overflow {
            t.wrapping_sub(self.prime)
        } else if t >= self.prime {
            t - self.prime
        } else {
            t
        }
    }

    /// The element of the integer `x` (any word, not only a residue): `x R mod p`, one
    /// Montgomery product with `R^2` where `num-modular`'s transform divides.
    fn element(&self, x: u64) -> u64 {
        let product = u128::from(x) * u128::from(self.r_squared);
        self.redc((product >> 64) as u64, product as u64)
    }

    /// The element a sum of products of elements stands for (`sum x y / R`).
    fn reduce(&self, sum: WideSum) -> u64 {
        let (mut high, low) = ((sum.low >> 64) as u64, sum.low as u64);
        if high >= self.prime {
            high -= self.prime;
        }
        let value = self.redc(high, low);
        if sum.carries == 0 {
            return value;
        }
        // carries 2^128 = carries (2^128 mod p), below 2^64 p
        let rest = u128::from(sum.carries) * u128::from(self.r_squared);
        self.reducer
            .add(&value, &self.redc((rest >> 64) as u64, rest as u64))
    }

    /// The residue in `0..p` of an element.
    pub(crate) fn residue(&self, x: u64) -> u64 {
        self.reducer.residue(x)
    }

    fn natural(&self, n: &UBig) -> u64 {
        self.element(n % self.prime)
    }
}

impl Arithmetic for Modular {
    type Elem = u64;
    type Sum = WideSum;

    fn rational(&self, x: &RBig) -> u64 {
        let den = self
            .reducer
            .inv(self.natural(x.denominator()))
            .expect("the prime does not divide the base, so not the denominator");
        self.mul(self.integer(x.numerator()), den)
    }

    fn integer(&self, n: &IBig) -> u64 {
        let magnitude = self.natural(&n.unsigned_abs());
        match n.sign() {
            Sign::Positive => magnitude,
            Sign::Negative => self.reducer.neg(magnitude),
        }
    }

    fn zero(&self) -> u64 {
        0
    }

    fn add(&self, a: u64, b: u64) -> u64 {
        self.reducer.add(&a, &b)
    }

    fn mul(&self, a: u64, b: u64) -> u64 {
        self.reducer.mul(&a, &b)
    }

    fn neg(&self, a: u64) -> u64 {
        self.reducer.neg(a)
    }

    fn empty_sum(&self) -> WideSum {
        WideSum::default()
    }

    fn add_product(&self, sum: &mut WideSum, a: u64, b: u64) {
        let (low, carry) = sum.low.overflowing_add(u128::from(a) * u128::from(b));
        sum.low = low;
        sum.carries += u64::from(carry);
    }

    fn sum_value(&self, sum: WideSum) -> u64 {
        self.reduce(sum)
    }
}

/// Whether `n` is prime (deterministic for every `u64`).
fn is_prime(n: u64) -> bool {
    const WITNESSES: [u64; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    if n < 2 {
        return false;
    }
    if let Some(&p) = WITNESSES.iter().find(|&&p| n.is_multiple_of(p)) {
        return n == p;
    }
    let m = Montgomery::<u64>::new(n);
    let (s, d) = (
        (n - 1).trailing_zeros(),
        (n - 1) >> (n - 1).trailing_zeros(),
    );
    let one = m.transform(1);
    let minus_one = m.neg(one);
    WITNESSES.iter().all(|&a| {
        let mut x = m.pow(m.transform(a), &d);
        if x == one || x == minus_one {
            return true;
        }
        (1..s).any(|_| {
            x = m.sqr(x);
            x == minus_one
        })
    })
}

/// The primes below `2^64` that do not divide `base`, largest first (the first 32 found once
/// per process).
pub(crate) fn primes(base: &UBig) -> impl Iterator<Item = u64> + '_ {
    static LARGEST: std::sync::OnceLock<Vec<u64>> = std::sync::OnceLock::new();
    let largest = LARGEST.get_or_init(|| primes_from(u64::MAX).take(32).collect());
    let last = *largest.last().expect("32 primes");
    largest
        .iter()
        .copied()
        .chain(primes_from(last - 2))
        .filter(move |&n| base % n != 0)
}

/// The primes at or below the odd `start`, largest first.
fn primes_from(start: u64) -> impl Iterator<Item = u64> {
    (1..=start).rev().step_by(2).filter(|&n| is_prime(n))
}

/// `log2` of the product of the primes, rounded down: the bits of the integers they rebuild,
/// with the sign.
pub(crate) fn bits(primes: &[u64]) -> f64 {
    let product: UBig = primes.iter().map(|&p| UBig::from(p)).product();
    (product.bit_len() - 1) as f64
}

/// Integers rebuilt from their residues modulo a fixed list of primes.
pub(crate) struct Crt {
    rings: Vec<Modular>,
    /// `inverses[i][j] = p_j^{-1} mod p_i` (Montgomery form), `j < i`.
    inverses: Vec<Vec<u64>>,
    modulus: IBig,
    half: IBig,
}

impl Crt {
    /// For the primes given.
    pub(crate) fn new(primes: &[u64]) -> Self {
        let rings: Vec<Modular> = primes.iter().map(|&p| Modular::new(p)).collect();
        let inverses = rings
            .iter()
            .map(|ring| {
                primes
                    .iter()
                    .take_while(|&&p| p != ring.prime)
                    .map(|&p| ring.reducer.inv(ring.element(p)).expect("distinct primes"))
                    .collect()
            })
            .collect();
        let modulus = primes.iter().fold(IBig::ONE, |m, &p| m * IBig::from(p));
        let half = &modulus / IBig::from(2u8);
        Crt {
            rings,
            inverses,
            modulus,
            half,
        }
    }

    /// The arithmetic modulo each prime.
    pub(crate) fn rings(&self) -> &[Modular] {
        &self.rings
    }

    /// The integer `x` with `|x| < M/2` (`M` the product of the primes) and the given residues
    /// (`residues[i]` modulo the `i`-th prime, in `0..p_i`).
    pub(crate) fn integer(&self, residues: &[u64]) -> IBig {
        // Garner: x = v_0 + p_0 (v_1 + p_1 (v_2 + ...)), v_i in 0..p_i
        let mut digits = Vec::with_capacity(residues.len());
        for (i, ring) in self.rings.iter().enumerate() {
            let r = &ring.reducer;
            let mut t = ring.element(residues[i]);
            for (j, &v) in digits.iter().enumerate() {
                t = r.mul(&r.sub(&t, &ring.element(v)), &self.inverses[i][j]);
            }
            digits.push(r.residue(t));
        }
        let mut limbs: Vec<u64> = vec![*digits.last().unwrap_or(&0)];
        for (ring, &v) in self.rings.iter().zip(&digits).rev().skip(1) {
            let mut carry = u128::from(v);
            for w in limbs.iter_mut() {
                let t = u128::from(*w) * u128::from(ring.prime) + carry;
                *w = t as u64;
                carry = t >> 64;
            }
            if carry != 0 {
                limbs.push(carry as u64);
            }
        }
        let bytes: Vec<u8> = limbs.iter().flat_map(|w| w.to_le_bytes()).collect();
        let x = IBig::from(UBig::from_le_bytes(&bytes));
        if x > self.half { x - &self.modulus } else { x }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest primes below `2^64` are `2^64 - 59, 83, 95, 179, 189, 257, 279, 323, 353,
    /// 363` (the published list of primes just below powers of two).
    #[test]
    fn the_primes_below_two_to_the_64() {
        let found: Vec<u64> = primes(&UBig::from(2u8)).take(10).collect();
        let known = [59, 83, 95, 179, 189, 257, 279, 323, 353, 363].map(|k| u64::MAX - k + 1);
        assert_eq!(found, known);
        assert!(is_prime(2) && is_prime(37) && is_prime(41) && !is_prime(1) && !is_prime(91));
        // a strong pseudoprime to bases 2, 3, 5, 7, 11, 13, 17, 19, 23 (Jaeschke)
        assert!(!is_prime(3_825_123_056_546_413_051));
    }

    /// Words into elements without a division; the sums reduced once equal the sums of
    /// reduced products, with the 192-bit sum's carries
    /// exercised (products near `p^2`, up to 300 terms) and for the smallest and largest primes
    /// the build can take.
    #[test]
    fn sums_reduced_once_are_the_sums_of_reduced_products() {
        for prime in [
            u64::MAX - 58,
            ((1 << 63) + 1..)
                .step_by(2)
                .find(|&n| is_prime(n))
                .expect("a prime"),
        ] {
            let m = Modular::new(prime);
            for x in [0, 1, prime - 1, prime, prime + 1, u64::MAX] {
                assert_eq!(
                    m.element(x),
                    m.reducer.transform(x % prime),
                    "{x} mod {prime}"
                );
            }
            // deterministic elements spread over 0..p, many of them near p
            let element = |k: u64| prime - 1 - k.wrapping_mul(0x9e37_79b9_7f4a_7c15) % (prime / 3);
            for n in [0, 1, 2, 7, 300] {
                let pairs: Vec<(u64, u64)> = (0..n)
                    .map(|k| (element(2 * k), element(2 * k + 1)))
                    .collect();
                let folded = pairs.iter().fold(0, |acc, &(x, y)| m.mul_add(acc, x, y));
                assert_eq!(m.dot(pairs.iter().copied()), folded, "p {prime} n {n}");
            }
            let polynomials: Vec<Vec<u64>> = (0..40)
                .map(|t| (0..1 + t % 5).map(|c| element(7 * t + c)).collect())
                .collect();
            let terms =
                || (0..40u64).map(|t| (element(1000 + t), polynomials[t as usize].as_slice()));
            let expected = terms().fold(vec![0; 5], |mut acc, (c, p)| {
                for (a, &x) in acc.iter_mut().zip(p) {
                    *a = m.mul_add(*a, c, x);
                }
                acc
            });
            assert_eq!(m.combination(terms()), expected);
        }
    }

    /// Sums and products of rationals in `Z[1/6]`, through the residues and back.
    #[test]
    fn the_residues_give_back_the_integer() {
        let primes: Vec<u64> = primes(&UBig::from(6u8)).take(4).collect();
        let crt = Crt::new(&primes);
        let x = RBig::from_parts((-5).into(), 36u8.into());
        let y = RBig::from_parts(IBig::from(7u8).pow(40), 12u8.into());
        // (x + x y) 6^4 is an integer of about 120 bits
        let exact = (&x + &x * &y) * RBig::from(1296u16);
        let residues: Vec<u64> = crt
            .rings()
            .iter()
            .map(|m| {
                let (a, b) = (m.rational(&x), m.rational(&y));
                let sum = m.mul_add(a, a, b);
                m.residue(m.mul(sum, m.integer(&IBig::from(1296u16))))
            })
            .collect();
        assert_eq!(RBig::from(crt.integer(&residues)), exact);
        assert!(exact < RBig::ZERO);
        // and a positive one, near the top of the range
        let big = IBig::from(3u8).pow(150);
        let residues: Vec<u64> = crt
            .rings()
            .iter()
            .map(|m| m.residue(m.integer(&big)))
            .collect();
        assert_eq!(crt.integer(&residues), big);
        assert_eq!(bits(&primes), 255.0);
    }
}
