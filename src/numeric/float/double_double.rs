//! The operations of faer's [`faer::fx128`] (the `qd` crate's double-double) written out, and
//! the loops of dense linear algebra on them: a matrix times a vector, a row update
//! `x - f p` and a row divided by a pivot.
//!
//! Each product, sum and quotient has exactly the operations of `qd`'s `mul`, `add_estimate`
//! and `__div__` (behind `*`, `+` and `/`; `-` adds the negation), in the same order, so every value is the same bit for
//! bit as the generic code on `fx128` (tests below). They are written out because `qd`'s are
//! out-of-line calls, each product calling the C library's `fma` three times, and a dot
//! product is one chain of dependent sums (about fifteen dependent operations each) that
//! leaves the CPU idle: here they inline, the rows of a matrix-vector product run
//! [`LANES`] side by side, and on a CPU with fused multiply-add (detected at run time) each
//! `fma` is one instruction; elsewhere the same code calls the library's `fma` (the same
//! correctly rounded result). No crate offers these kernels on a double-double type.

use faer::fx128;

/// A double-double as its leading and trailing parts.
pub(crate) type Pair = (f64, f64);

/// Rows of a matrix-vector product summed side by side: independent chains, so that each
/// sum's long dependency chain overlaps with the others'.
const LANES: usize = 4;

/// `qd`'s double-double product: `a.0 b.0` exactly as a pair, the cross terms by `fma`.
#[inline(always)]
pub(crate) fn mul(a: Pair, b: Pair) -> Pair {
    let p = a.0 * b.0;
    let e = a.0.mul_add(b.0, -p);
    let e = a.0.mul_add(b.1, e);
    let e = a.1.mul_add(b.0, e);
    quick_two_sum(p, e)
}

/// `qd`'s `add_estimate`: the leading parts summed exactly, the trailing parts added to the
/// error.
#[inline(always)]
pub(crate) fn add(a: Pair, b: Pair) -> Pair {
    let (large, small) = if a.0.abs() > b.0.abs() {
        (a.0, b.0)
    } else {
        (b.0, a.0)
    };
    let (s, e) = quick_two_sum(large, small);
    quick_two_sum(s, e + (a.1 + b.1))
}

/// `qd`'s `add_accurate`: both parts summed exactly (two-sums ordered by magnitude).
#[inline(always)]
fn add_accurate(a: Pair, b: Pair) -> Pair {
    let (s0, e1) = ordered_two_sum(a.0, b.0);
    let (s1, e2) = ordered_two_sum(a.1, b.1);
    let (s0, e1) = quick_two_sum(s0, e1 + s1);
    quick_two_sum(s0, e1 + e2)
}

/// `qd`'s quotient: three `f64` quotients, each remainder by `mul` and `add_accurate`.
#[inline(always)]
fn div(a: Pair, b: Pair) -> Pair {
    let q0 = a.0 / b.0;
    let p = mul(b, (q0, 0.0));
    let r = add_accurate(a, (-p.0, -p.1));
    let q1 = r.0 / b.0;
    let p = mul(b, (q1, 0.0));
    let r = add_accurate(r, (-p.0, -p.1));
    let update = r.0 / b.0;
    add_accurate(quick_two_sum(q0, q1), (update, 0.0))
}

/// `qd`'s `two_sum`: the larger magnitude first, then [`quick_two_sum`].
#[inline(always)]
fn ordered_two_sum(a: f64, b: f64) -> Pair {
    if a.abs() > b.abs() {
        quick_two_sum(a, b)
    } else {
        quick_two_sum(b, a)
    }
}

#[inline(always)]
fn quick_two_sum(large: f64, small: f64) -> Pair {
    let s = large + small;
    (s, small - (s - large))
}

#[inline(always)]
fn pair(x: &fx128) -> Pair {
    (x.0, x.1)
}

/// `m a`: each row's products summed from zero, left to right, as `fold(0, acc + m_k a_k)` on
/// `fx128` does.
pub(crate) fn mat_vec(m: &[Vec<fx128>], a: &[fx128]) -> Vec<fx128> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has the `fma` instruction (checked just above)
        return unsafe { mat_vec_fma(m, a) };
    }
    mat_vec_body(m, a)
}

/// [`mat_vec_body`] compiled with the `fma` instruction.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn mat_vec_fma(m: &[Vec<fx128>], a: &[fx128]) -> Vec<fx128> {
    mat_vec_body(m, a)
}

#[inline(always)]
fn mat_vec_body(m: &[Vec<fx128>], a: &[fx128]) -> Vec<fx128> {
    let mut out = Vec::with_capacity(m.len());
    let mut rows = m.chunks_exact(LANES);
    for block in rows.by_ref() {
        let mut sums = [(0.0, 0.0); LANES];
        let len = block.iter().map(Vec::len).min().unwrap_or(0).min(a.len());
        for k in 0..len {
            let x = pair(&a[k]);
            for (sum, row) in sums.iter_mut().zip(block) {
                *sum = add(*sum, mul(pair(&row[k]), x));
            }
        }
        // rows longer than the shortest (never in the equations' square matrices)
        for (sum, row) in sums.iter_mut().zip(block) {
            for (m, x) in row.iter().zip(a).skip(len) {
                *sum = add(*sum, mul(pair(m), pair(x)));
            }
        }
        out.extend(sums.iter().map(|s| qd::Quad(s.0, s.1)));
    }
    for row in rows.remainder() {
        let sum = row
            .iter()
            .zip(a)
            .fold((0.0, 0.0), |sum, (m, x)| add(sum, mul(pair(m), pair(x))));
        out.push(qd::Quad(sum.0, sum.1));
    }
    out
}

/// `x_k <- x_k - f p_k` for each `k`, as `x - f * p` on `fx128`.
pub(crate) fn sub_scaled(x: &mut [fx128], f: &fx128, p: &[fx128]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has the `fma` instruction (checked just above)
        return unsafe { sub_scaled_fma(x, f, p) };
    }
    sub_scaled_body(x, f, p)
}

/// [`sub_scaled_body`] compiled with the `fma` instruction.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn sub_scaled_fma(x: &mut [fx128], f: &fx128, p: &[fx128]) {
    sub_scaled_body(x, f, p)
}

#[inline(always)]
fn sub_scaled_body(x: &mut [fx128], f: &fx128, p: &[fx128]) {
    let f = pair(f);
    for (x, p) in x.iter_mut().zip(p) {
        let product = mul(f, pair(p));
        let difference = add(pair(x), (-product.0, -product.1));
        *x = qd::Quad(difference.0, difference.1);
    }
}

/// `x_k <- x_k / d` for each `k`, as `x / d` on `fx128`.
pub(crate) fn div_all(x: &mut [fx128], d: &fx128) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has the `fma` instruction (checked just above)
        return unsafe { div_all_fma(x, d) };
    }
    div_all_body(x, d)
}

/// [`div_all_body`] compiled with the `fma` instruction.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn div_all_fma(x: &mut [fx128], d: &fx128) {
    div_all_body(x, d)
}

#[inline(always)]
fn div_all_body(x: &mut [fx128], d: &fx128) {
    let d = pair(d);
    for x in x.iter_mut() {
        let q = div(pair(x), d);
        *x = qd::Quad(q.0, q.1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numbers(count: usize, seed: u64) -> Vec<fx128> {
        let mut state = seed;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        (0..count)
            .map(|k| {
                let big = next() * 10f64.powi(k as i32 % 11 - 5);
                qd::Quad(big, big * next() * 1e-17) + qd::Quad(0.0, 0.0)
            })
            .collect()
    }

    fn bits(x: &fx128) -> (u64, u64) {
        (x.0.to_bits(), x.1.to_bits())
    }

    /// The same values, bit for bit, as faer's `fx128` arithmetic: full blocks of rows, a
    /// remainder, terms that cancel, an empty matrix, rows of unequal lengths.
    #[test]
    fn mat_vec_is_fx128_arithmetic_bit_for_bit() {
        // (rows, columns, ragged: row r one entry longer than the vector every third row, and
        // shorter by r % 3 otherwise)
        for (rows, columns, ragged) in [
            (19, 20, false),
            (4, 7, false),
            (3, 1, false),
            (9, 0, false),
            (0, 5, false),
            (9, 6, true),
        ] {
            let a = numbers(columns, 0x9e3779b97f4a7c15);
            let length = |r: usize| match (ragged, r % 3) {
                (false, _) => columns,
                (true, 0) => columns + 1,
                (true, k) => columns - k,
            };
            let m: Vec<Vec<fx128>> = (0..rows)
                .map(|r| numbers(length(r), 17 + r as u64))
                .collect();
            let values = mat_vec(&m, &a);
            assert_eq!(values.len(), rows);
            for (row, value) in m.iter().zip(&values) {
                let reference = row
                    .iter()
                    .zip(&a)
                    .fold(fx128::ZERO, |acc, (x, y)| acc + *x * *y);
                assert_eq!(bits(value), bits(&reference));
            }
        }
    }

    #[test]
    fn sub_scaled_is_fx128_arithmetic_bit_for_bit() {
        let p = numbers(23, 5);
        let f = numbers(1, 11)[0];
        let mut x = numbers(23, 7);
        let reference: Vec<fx128> = x.iter().zip(&p).map(|(x, p)| *x - f * *p).collect();
        sub_scaled(&mut x, &f, &p);
        for (value, reference) in x.iter().zip(&reference) {
            assert_eq!(bits(value), bits(reference));
        }
    }

    /// The written-out quotient is `fx128`'s `/` bit for bit, on quotients of mixed signs and
    /// magnitudes, one exact.
    #[test]
    fn div_all_is_fx128_arithmetic_bit_for_bit() {
        let mut x = numbers(41, 13);
        x.push(qd::Quad(6.0, 0.0));
        for d in numbers(5, 17).into_iter().chain([qd::Quad(3.0, 0.0)]) {
            let reference: Vec<fx128> = x.iter().map(|x| *x / d).collect();
            let mut quotients = x.clone();
            div_all(&mut quotients, &d);
            for (value, reference) in quotients.iter().zip(&reference) {
                assert_eq!(bits(value), bits(reference));
            }
        }
    }
}
