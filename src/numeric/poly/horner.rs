//! Horner's rule in double-double, for the thousands of polynomials in alpha that a
//! continuation step evaluates at one alpha, and in triple-double with the bound on its error
//! (for the exactly rounded entries of a printed row, [`crate::numeric::float::triple_double`]).
//!
//! `p(x) = (..((c_D x + c_{D-1}) x + ..) x + c_0`, each step one double-double product and one
//! sum with exactly the operations of faer's [`faer::fx128`] (written out in `double_double`),
//! so the value is the same bit for bit. Each polynomial's chain of dependent steps leaves the
//! CPU idle (`qd`'s out-of-line operations were 60 % of a continuation step at N = 20): here
//! eight polynomials run side by side, and on a CPU with AVX2 and fused multiply-add (detected
//! at run time) each `fma` is one vector instruction; elsewhere the same code calls the
//! library's `fma` (the same correctly rounded result). No crate offers a double-double Horner
//! kernel.

use crate::numeric::float::double_double::{add, mul};
use crate::numeric::float::triple_double::{self, Triple};
use faer::fx128;

/// Double-double lanes evaluated side by side: independent Horner chains, so that the long
/// dependency chain of each step (about fifteen dependent operations) overlaps with the
/// others' and the lanes fill the CPU's vector registers (three AVX2 registers of four doubles
/// per part; against eight lanes, twelve took 0.2 instead of 0.25-0.4 ms for the N = 20 tensor on one
/// core, sixteen 0.33 ms: they no longer fit the sixteen registers).
const DOUBLE_DOUBLE_LANES: usize = 12;

/// Triple-double lanes side by side (twelve were slower than eight: 0.7 against 0.65 ms for
/// the N = 20 tensor's nearest double-doubles on one core).
const TRIPLE_DOUBLE_LANES: usize = 8;

/// Polynomials in double-double, packed.
pub(crate) type DoubleDoublePolys = Packed<2, DOUBLE_DOUBLE_LANES>;

/// Polynomials in triple-double, packed.
pub(crate) type TripleDoublePolys = Packed<3, TRIPLE_DOUBLE_LANES>;

/// Many polynomials with coefficients of `PARTS` doubles each (double- or triple-double),
/// packed for evaluation at one `x` at a time: sorted by degree into groups of `LANES`, each
/// group's coefficients stored from the top, lane by lane (a shorter polynomial padded with
/// leading zeros, which leave Horner's `0` exactly `+0`: the same value bit for bit as its own
/// evaluation).
#[derive(Clone, Debug)]
pub(crate) struct Packed<const PARTS: usize, const LANES: usize> {
    /// `order[g * LANES + l]`: the polynomial in lane `l` of group `g` (`None`: an empty lane).
    order: Vec<Option<usize>>,
    /// Per group, its coefficients from the top degree down, part by part.
    groups: Vec<Vec<[[f64; LANES]; PARTS]>>,
    len: usize,
}

impl<const PARTS: usize, const LANES: usize> Packed<PARTS, LANES> {
    /// Pack `polynomials` (coefficients in increasing powers of `x`).
    pub(crate) fn new(polynomials: &[Vec<[f64; PARTS]>]) -> Self {
        let mut by_degree: Vec<usize> = (0..polynomials.len()).collect();
        by_degree.sort_by_key(|&k| polynomials[k].len());
        let mut order = Vec::new();
        let mut groups = Vec::new();
        for chunk in by_degree.chunks(LANES) {
            let top = chunk
                .iter()
                .map(|&k| polynomials[k].len())
                .max()
                .unwrap_or(0);
            let mut group = vec![[[0.0; LANES]; PARTS]; top];
            for (lane, &k) in chunk.iter().enumerate() {
                let p = &polynomials[k];
                for (power, c) in p.iter().enumerate() {
                    for (row, part) in group[top - 1 - power].iter_mut().zip(c) {
                        row[lane] = *part;
                    }
                }
            }
            order.extend((0..LANES).map(|lane| chunk.get(lane).copied()));
            groups.push(group);
        }
        Packed {
            order,
            groups,
            len: polynomials.len(),
        }
    }

    /// `lane_values` of each group, in the order given to [`Packed::new`] (`zero` until set).
    fn values<T: Copy>(
        &self,
        zero: T,
        lane_values: impl Fn(&[[[f64; LANES]; PARTS]]) -> [T; LANES],
    ) -> Vec<T> {
        let mut out = vec![zero; self.len];
        for (g, group) in self.groups.iter().enumerate() {
            let values = lane_values(group);
            for (lane, value) in values.into_iter().enumerate() {
                if let Some(k) = self.order[g * LANES + lane] {
                    out[k] = value;
                }
            }
        }
        out
    }
}

impl DoubleDoublePolys {
    /// Pack polynomials with `fx128` coefficients ([`Packed::new`] of their parts).
    pub(crate) fn from_double_doubles(polynomials: &[Vec<fx128>]) -> Self {
        let parts: Vec<Vec<[f64; 2]>> = polynomials
            .iter()
            .map(|p| p.iter().map(|c| [c.0, c.1]).collect())
            .collect();
        Self::new(&parts)
    }

    /// Every polynomial at `x`, in the order given to [`Packed::new`]: Horner's rule in
    /// double-double with the operations of faer's `fx128`.
    pub(crate) fn at(&self, x: fx128) -> Vec<fx128> {
        self.values(fx128::ZERO, |group| {
            let (hi, lo) = horner_group(group, (x.0, x.1));
            std::array::from_fn(|lane| qd::Quad(hi[lane], lo[lane]))
        })
    }
}

impl TripleDoublePolys {
    /// Every polynomial at `x` by Horner's rule in triple-double, each with `sum_k |c_k|
    /// |x|^k` (in `f64`, rounded up by a relative `2^-40`, far above its rounding), what the
    /// bound on its error is a multiple of ([`triple_double`]).
    pub(crate) fn at_triple(&self, x: Triple) -> Vec<(Triple, f64)> {
        self.values(([0.0; 3], 0.0), |group| triple_group(group, x))
    }
}

/// A group's values: leading and trailing parts per lane.
type Parts<const LANES: usize> = ([f64; LANES], [f64; LANES]);

fn horner_group<const LANES: usize>(group: &[[[f64; LANES]; 2]], x: (f64, f64)) -> Parts<LANES> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has the `avx2` and `fma` instructions (checked just above)
        return unsafe { horner_group_avx2(group, x) };
    }
    horner_body(group, x)
}

/// [`horner_body`] compiled with the `avx2` and `fma` instructions.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn horner_group_avx2<const LANES: usize>(
    group: &[[[f64; LANES]; 2]],
    x: (f64, f64),
) -> Parts<LANES> {
    horner_body(group, x)
}

#[inline(always)]
fn horner_body<const LANES: usize>(group: &[[[f64; LANES]; 2]], x: (f64, f64)) -> Parts<LANES> {
    let (mut hi, mut lo) = ([0.0f64; LANES], [0.0f64; LANES]);
    for [c_hi, c_lo] in group {
        for lane in 0..LANES {
            let product = mul((hi[lane], lo[lane]), x);
            (hi[lane], lo[lane]) = add(product, (c_hi[lane], c_lo[lane]));
        }
    }
    (hi, lo)
}

fn triple_group<const LANES: usize>(
    group: &[[[f64; LANES]; 3]],
    x: Triple,
) -> [(Triple, f64); LANES] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has the `avx2` and `fma` instructions (checked just above)
        return unsafe { triple_group_avx2(group, x) };
    }
    triple_body(group, x)
}

/// [`triple_body`] compiled with the `avx2` and `fma` instructions.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn triple_group_avx2<const LANES: usize>(
    group: &[[[f64; LANES]; 3]],
    x: Triple,
) -> [(Triple, f64); LANES] {
    triple_body(group, x)
}

#[inline(always)]
fn triple_body<const LANES: usize>(
    group: &[[[f64; LANES]; 3]],
    x: Triple,
) -> [(Triple, f64); LANES] {
    let (mut value, mut size) = ([[0.0f64; 3]; LANES], [0.0f64; LANES]);
    let x_size = x[0].abs();
    for c in group {
        for lane in 0..LANES {
            value[lane] =
                triple_double::mul_add(value[lane], x, [c[0][lane], c[1][lane], c[2][lane]]);
            size[lane] = size[lane].mul_add(x_size, c[0][lane].abs());
        }
    }
    std::array::from_fn(|lane| (value[lane], size[lane] * (1.0 + 2f64.powi(-40))))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The same values, bit for bit, as faer's `fx128` arithmetic, on polynomials of mixed
    /// degrees (a group padded, an empty one, a last group not full) whose terms cancel.
    #[test]
    fn packed_horner_is_fx128_arithmetic_bit_for_bit() {
        let mut state = 0x9e3779b97f4a7c15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let polynomials: Vec<Vec<fx128>> = (0..203)
            .map(|p| {
                (0..(p * 7) % 41)
                    .map(|k| {
                        let big = next() * 10f64.powi(k % 9);
                        qd::Quad(big, big * next() * 1e-17)
                    })
                    .collect()
            })
            .collect();
        let packed = DoubleDoublePolys::from_double_doubles(&polynomials);
        for _ in 0..20 {
            let x = qd::Quad(next() + 0.5, next() * 1e-17);
            let values = packed.at(x);
            assert_eq!(values.len(), polynomials.len());
            for (p, value) in polynomials.iter().zip(values) {
                let reference = p.iter().rev().fold(fx128::ZERO, |acc, c| acc * x + *c);
                assert_eq!(
                    (value.0.to_bits(), value.1.to_bits()),
                    (reference.0.to_bits(), reference.1.to_bits())
                );
            }
        }
        assert!(
            DoubleDoublePolys::new(&[])
                .at(qd::Quad(0.3, 0.0))
                .is_empty()
        );
    }
}
