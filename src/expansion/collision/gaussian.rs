//! The Gaussian averages behind the collision tensor: `F(a, b, e) = E[A^a B^b δ^e]` through
//! `D(a, b, n, m) = E[A^a B^b u^n v^m]` and `Ê(r, s, n, m) = E[w1^r w2^s u^n v^m]` (the module
//! doc of [`super`] derives them), in dense tables indexed by the recursion's small integers,
//! every value in `Z[1/(2m)]` and computed in any [`Arithmetic`] (the bounds, and the residues
//! modulo each prime, of the modular build).

use crate::numeric::exact::arithmetic::Arithmetic;
use crate::numeric::exact::pochhammer::{factorial, pochhammer};
use crate::params::Dimension;
use dashu::integer::{IBig, UBig};
use dashu::rational::RBig;

pub(super) fn factorial_int(n: usize) -> IBig {
    (1..=n).fold(IBig::ONE, |acc, j| acc * IBig::from(j))
}

/// The index of `(e, f)`, `f <= e`, among such pairs.
pub(super) fn pair(e: usize, f: usize) -> usize {
    e * (e + 1) / 2 + f
}

/// The exact numbers the recursion starts from, made once per `(d, N)` and mapped into each
/// arithmetic (the bounds and every prime).
pub(super) struct Seeds {
    /// The base `b` of `Z[1/b]`.
    pub(super) base: UBig,
    /// The largest exponent of `b` the seeds' denominators reach (a bound).
    pub(super) max_exp: usize,
    /// Pascal's triangle.
    binomial: Vec<Vec<IBig>>,
    /// `ω(n) = ∫ |u| u^n e^{-u^2} du`.
    omega: Vec<RBig>,
    /// `ν(m) = π^{-1/2} ∫ v^m e^{-v^2} dv`.
    nu: Vec<RBig>,
    /// `π_m = ((d-1)/2)_m`.
    perp: Vec<RBig>,
    /// `2^-n`.
    half: Vec<RBig>,
    /// `(1 + alpha)^e (1 - alpha)^f` in powers of alpha, at `e * (e + 1) / 2 + f`.
    alpha_basis: Vec<Vec<IBig>>,
    order: usize,
}

impl Seeds {
    pub(super) fn new(dim: &Dimension, order: usize) -> Self {
        let base = UBig::from(2u8) * dim.value().denominator();
        let max_power = 8 * order + 4;
        let half = RBig::from_parts(1.into(), 2u8.into());
        let omega = (0..=max_power)
            .map(|n| {
                if n % 2 == 0 {
                    factorial(n / 2)
                } else {
                    RBig::ZERO
                }
            })
            .collect();
        let nu = (0..=max_power)
            .map(|m| {
                if m % 2 == 0 {
                    pochhammer(&half, m / 2)
                } else {
                    RBig::ZERO
                }
            })
            .collect();
        let mut binomial: Vec<Vec<IBig>> = vec![vec![IBig::ONE]];
        for m in 1..=4 * order + 4 {
            let prev = &binomial[m - 1];
            let row = (0..=m)
                .map(
                    |k| match (k.checked_sub(1).map(|j| &prev[j]), prev.get(k)) {
                        (Some(a), Some(b)) => a + b,
                        (Some(a), None) | (None, Some(a)) => a.clone(),
                        (None, None) => unreachable!(),
                    },
                )
                .collect();
            binomial.push(row);
        }
        let perp_half = (dim.value() - RBig::ONE) / RBig::from(2);
        let perp = (0..=2 * order).map(|m| pochhammer(&perp_half, m)).collect();
        let half = (0..=3 * order + 1).map(half_power_rational).collect();
        let alpha_basis = (0..=order)
            .flat_map(|e| (0..=e).map(move |f| plus_minus_product(e, f)))
            .collect();
        Seeds {
            base,
            max_exp: 16 * order + 16,
            binomial,
            omega,
            nu,
            perp,
            half,
            alpha_basis,
            order,
        }
    }
}

/// The Gaussian averages of the reduction in one [`Arithmetic`]: `Ê` all at once, `D1` and `D`
/// in rows over `(e, f)` as far as they are read (the linear scope reads a fraction), `F`
/// memoized.
pub(super) struct GaussianMoments<'a, A: Arithmetic> {
    pub(super) arithmetic: &'a A,
    order: usize,
    binomial: Vec<Vec<A::Elem>>,
    /// `ρ_a[r] = C(a, r) π_{a-r}`.
    rho: Vec<Vec<A::Elem>>,
    half: Vec<A::Elem>,
    alpha_basis: Vec<Vec<A::Elem>>,
    /// `Ê(r, s, e, f)` at [`e_hat_index`]: contiguous in `r`, the index `D1` sums over.
    e_hat: Vec<A::Elem>,
    /// Per `(a, s)` at `a * (N + 1) + s`, `D1(a, s, e, f)` at `pair(e, f)`, as far as made.
    d1: Vec<Vec<A::Elem>>,
    /// Per `(a, b)` at `a * (N + 1) + b`, `D(a, b, e+f, e-f)` at `pair(e, f)`.
    d: Vec<Vec<A::Elem>>,
    /// `F(a, b, e)` (`2e + 1` coefficients) in the block of `(b, a + e)` at `e^2` (blocks
    /// made on first use; [`f_block`]), and whether it is made.
    f: Vec<Vec<A::Elem>>,
    f_made: Vec<Vec<bool>>,
}

impl<'a, A: Arithmetic> GaussianMoments<'a, A> {
    pub(super) fn new(seeds: &Seeds, arithmetic: &'a A) -> Self {
        let order = seeds.order;
        let rational = |x: &RBig| arithmetic.rational(x);
        let integers = |v: &[IBig]| v.iter().map(|n| arithmetic.integer(n)).collect::<Vec<_>>();
        let binomial: Vec<Vec<A::Elem>> = seeds.binomial.iter().map(|row| integers(row)).collect();
        let perp: Vec<A::Elem> = seeds.perp.iter().map(rational).collect();
        let rho = (0..=2 * order)
            .map(|a| {
                (0..=a)
                    .map(|r| arithmetic.mul(binomial[a][r], perp[a - r]))
                    .collect()
            })
            .collect();
        // keys: a = i + q - e <= 2N, b, s <= N, f <= e <= N, a + e <= 2N
        let (na, nb) = (2 * order + 1, order + 1);
        let omega: Vec<A::Elem> = seeds.omega.iter().map(rational).collect();
        let nu: Vec<A::Elem> = seeds.nu.iter().map(rational).collect();
        let half: Vec<A::Elem> = seeds.half.iter().map(rational).collect();
        GaussianMoments {
            arithmetic,
            order,
            e_hat: e_hat_table(arithmetic, order, &omega, &nu, &half),
            rho,
            half,
            alpha_basis: seeds.alpha_basis.iter().map(|p| integers(p)).collect(),
            binomial,
            d1: vec![Vec::new(); na * nb],
            d: vec![Vec::new(); na * nb],
            f: vec![Vec::new(); nb * na],
            f_made: vec![Vec::new(); nb * na],
        }
    }

    /// Compute every `F` that [`GaussianMoments::gain_minus_loss`] reads for `(i, j, q)`.
    pub(super) fn prepare_gain_minus_loss(&mut self, i: usize, j: usize, q: usize) {
        for e in 1..=q {
            self.f(i + q - e, j, e);
        }
    }

    /// `W_q[i][j] = V_q[i][j] + V_q[j][i]` with `V_q[i][j] = E[A^i B^j (A*^q - A^q)]
    /// = sum_{e=1..q} C(q,e) F(i+q-e, j, e)`, from the `F`s computed by
    /// [`GaussianMoments::prepare_gain_minus_loss`] for `(i, j, q)` and `(j, i, q)`.
    pub(super) fn symmetric_gain_minus_loss(&self, i: usize, j: usize, q: usize) -> Vec<A::Elem> {
        let f = |a: usize, b: usize, e: usize| {
            let block = f_block(self.order, a, b, e);
            debug_assert!(self.f_made[block][e], "prepared");
            &self.f[block][e * e..=e * e + 2 * e]
        };
        self.arithmetic.combination((1..=q).flat_map(|e| {
            let c = self.binomial[q][e];
            [(c, f(i + q - e, j, e)), (c, f(j + q - e, i, e))]
        }))
    }

    /// `F(a,b,e) = E[A^a B^b δ^e]
    ///  = (-1)^e sum_f C(e,f) 2^-f D(a,b,e+f,e-f) (1+alpha)^e (1-alpha)^f`.
    fn f(&mut self, a: usize, b: usize, e: usize) {
        let block = f_block(self.order, a, b, e);
        if self.f_made[block].get(e) == Some(&true) {
            return;
        }
        self.prepare_d(a, b, e);
        let arithmetic = self.arithmetic;
        let d = &self.d[a * (self.order + 1) + b];
        let total = arithmetic.combination((0..=e).map(|f| {
            let c = arithmetic.mul(self.binomial[e][f], d[pair(e, f)]);
            let c = arithmetic.mul(c, self.half[f]);
            let c = if e % 2 == 1 { arithmetic.neg(c) } else { c };
            (c, self.alpha_basis[pair(e, f)].as_slice())
        }));
        if self.f[block].is_empty() {
            let n = self.order + 1;
            self.f[block] = vec![arithmetic.zero(); n * n];
            self.f_made[block] = vec![false; n];
        }
        self.f[block][e * e..=e * e + 2 * e].copy_from_slice(&total);
        self.f_made[block][e] = true;
    }

    /// `D(a, b, 0, 0) = E[A^a B^b]`, from [`GaussianMoments::prepare_d`].
    pub(super) fn moment(&self, a: usize, b: usize) -> A::Elem {
        self.d[a * (self.order + 1) + b][0]
    }

    /// The row `D(a,b,e'+f,e'-f) = E[A^a B^b u^{e'+f} v^{e'-f}] = sum_s ρ_b[s] D1(a,s,e',f)`
    /// for every `0 <= f <= e' <= e` (rows grow as larger `e` are asked for: the linear
    /// scope's `D(a, b > 0)` need `e <= N - a` only).
    pub(super) fn prepare_d(&mut self, a: usize, b: usize, e: usize) {
        let (nb, len) = (self.order + 1, pair(e + 1, 0));
        let have = self.d[a * nb + b].len();
        if have >= len {
            return;
        }
        for s in 0..=b {
            self.prepare_d1(a, s, len);
        }
        let tail = self
            .arithmetic
            .combination((0..=b).map(|s| (self.rho[b][s], &self.d1[a * nb + s][have..len])));
        self.d[a * nb + b].extend(tail);
    }

    /// The row `D1(a,s,e,f) = E[A^a w2^s u^{e+f} v^{e-f}] = sum_r ρ_a[r] Ê(r,s,e,f)` up to the
    /// pair index `len` (only the `(s, e)` some `D` reads).
    fn prepare_d1(&mut self, a: usize, s: usize, len: usize) {
        let (order, arithmetic) = (self.order, self.arithmetic);
        let (e_hat, rho) = (&self.e_hat, &self.rho[a]);
        let row = &mut self.d1[a * (order + 1) + s];
        for p in row.len()..len {
            let e_hat = &e_hat[e_hat_index(order, 0, s, p)..][..=a];
            row.push(arithmetic.dot(rho.iter().copied().zip(e_hat.iter().copied())));
        }
    }
}

/// The block of [`GaussianMoments`]' `F` table that holds `F(a, b, e)`: one per `(b, a + e)`,
/// at `b (2N + 1) + a + e`, so that the `F(a, b, e)` one `W_q[i][j]` reads (`a + e = i + q`)
/// are contiguous, `e = 0, 1, ..` with `2e + 1` coefficients each (`(N + 1)^2` in all). Keys:
/// `b, e <= N`, `a + e <= 2N`.
fn f_block(order: usize, a: usize, b: usize, e: usize) -> usize {
    b * (2 * order + 1) + a + e
}

/// Where `Ê(r, s, e, f)` lies in the table of [`e_hat_table`]: at
/// `(s * n_pairs + pair(e, f)) * (2N + 1) + r`, with `p = pair(e, f)` and
/// `n_pairs = pair(N + 1, 0)`.
fn e_hat_index(order: usize, r: usize, s: usize, p: usize) -> usize {
    (s * pair(order + 1, 0) + p) * (2 * order + 1) + r
}

/// `Ê(r,s,e,f) = E[w1^r w2^s u^{e+f} v^{e-f}]` for `r <= 2N`, `s <= N`, `0 <= f <= e <= N`,
/// from `Ê(0,0,e,f) = ω(e+f) ν(e-f)` by multiplying with `w1 = (v² + 2uv + u²)/2` and
/// `w2 = (v² - 2uv + u²)/2`: in the indices `(e, f)` of `u^{e+f} v^{e-f}` the three terms are
/// `(e+1, f-1)`, `(e+1, f)` and `(e+1, f+1)`, so with `Ẽ = 2^{r+s} Ê`
///
/// ```text
/// Ẽ(r+1,s,e,f) = Ẽ(r,s,e+1,f-1) + 2 Ẽ(r,s,e+1,f) + Ẽ(r,s,e+1,f+1),
/// Ẽ(r,s+1,e,f) = Ẽ(r,s,e+1,f-1) - 2 Ẽ(r,s,e+1,f) + Ẽ(r,s,e+1,f+1),
/// ```
///
/// additions only, on layers `(r, s)` with `-e <= f <= e` and `e` as high as the steps still
/// to come need (`2N - r`, and `3N - s` on the column `r = 0` that the steps in `s` walk).
fn e_hat_table<A: Arithmetic>(
    arithmetic: &A,
    order: usize,
    omega: &[A::Elem],
    nu: &[A::Elem],
    half: &[A::Elem],
) -> Vec<A::Elem> {
    // a layer holds (e, f) at e^2 + e + f, f in -e..=e
    let at = |e: usize, f: isize| (e * e + e).wrapping_add_signed(f);
    let step = |layer: &[A::Elem], top: usize, sign: bool| -> Vec<A::Elem> {
        let mut next = Vec::with_capacity((top + 1) * (top + 1));
        for e in 0..=top {
            for f in -(e as isize)..=e as isize {
                let middle = layer[at(e + 1, f)];
                let middle = arithmetic.add(middle, middle);
                let middle = if sign { middle } else { arithmetic.neg(middle) };
                let outer = arithmetic.add(layer[at(e + 1, f - 1)], layer[at(e + 1, f + 1)]);
                next.push(arithmetic.add(outer, middle));
            }
        }
        next
    };
    let mut table = vec![arithmetic.zero(); e_hat_index(order, 0, order + 1, 0)];
    let mut column: Vec<A::Elem> = (0..=3 * order)
        .flat_map(|e| (-(e as isize)..=e as isize).map(move |f| (e, f)))
        .map(|(e, f)| {
            let (n, m) = (e.wrapping_add_signed(f), e.wrapping_add_signed(-f));
            arithmetic.mul(omega[n], nu[m])
        })
        .collect();
    for s in 0..=order {
        if s > 0 {
            column = step(&column, 3 * order - s, false);
        }
        let mut layer = column.clone();
        for r in 0..=2 * order {
            if r > 0 {
                layer = step(&layer, 2 * order - r, true);
            }
            for e in 0..=order.min(2 * order - r) {
                for f in 0..=e {
                    let value = layer[at(e, f as isize)];
                    table[e_hat_index(order, r, s, pair(e, f))] =
                        arithmetic.mul(value, half[r + s]);
                }
            }
        }
    }
    table
}

pub(super) fn half_power_rational(n: usize) -> RBig {
    RBig::from_parts(IBig::ONE, UBig::from(2u8).pow(n))
}

/// Coefficients of `x^n` in `(1 + x)^plus (1 - x)^minus`: `(1+alpha)^e (1-alpha)^f` (and, in
/// the tests, with `x = u/v`, the `u^κ v^{2r+2s-κ}` coefficients of `(v+u)^{2r} (v-u)^{2s}`).
pub(super) fn plus_minus_product(plus: usize, minus: usize) -> Vec<IBig> {
    let mut p = vec![IBig::ONE];
    for (count, sign) in [(plus, 1), (minus, -1)] {
        for _ in 0..count {
            let mut next = vec![IBig::ZERO; p.len() + 1];
            for (n, c) in p.iter().enumerate() {
                next[n] += c;
                next[n + 1] += c * IBig::from(sign);
            }
            p = next;
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::exact::modular::Modular;

    /// The additive recurrence gives the direct sum
    /// `Ê(r,s,e,f) = 2^-(r+s) sum_κ c_{rs}[κ] ω(κ+e+f) ν(2r+2s-κ+e-f)` (compared modulo two
    /// primes), for d = 5/2 and N = 4.
    #[test]
    fn e_hat_recurrence_is_the_direct_sum() {
        let order = 4;
        let dim = Dimension::new(RBig::from_parts(5.into(), 2u8.into())).unwrap();
        let seeds = Seeds::new(&dim, order);
        for prime in [u64::MAX - 58, u64::MAX - 82] {
            let ring = Modular::new(prime);
            let moments = GaussianMoments::new(&seeds, &ring);
            for r in 0..=2 * order {
                for s in 0..=order {
                    let c = plus_minus_product(2 * r, 2 * s);
                    for e in 0..=order.min(2 * order - r) {
                        for f in 0..=e {
                            let direct = c.iter().enumerate().fold(RBig::ZERO, |acc, (k, c)| {
                                let (n, m) = (k + e + f, 2 * (r + s) - k + e - f);
                                acc + RBig::from(c.clone()) * &seeds.omega[n] * &seeds.nu[m]
                            }) * half_power_rational(r + s);
                            let table = moments.e_hat[e_hat_index(order, r, s, pair(e, f))];
                            assert_eq!(
                                ring.residue(table),
                                ring.residue(ring.rational(&direct)),
                                "r {r} s {s} e {e} f {f}"
                            );
                        }
                    }
                }
            }
        }
    }
}
