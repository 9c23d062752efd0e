//! The Gaussian averages behind the collision tensor: `F(a, b, e) = E[A^a B^b δ^e]` through
//! `D(a, b, n, m) = E[A^a B^b u^n v^m]` and `Ê(r, s, n, m) = E[w1^r w2^s u^n v^m]` (the module
//! doc of [`super`] derives them), memoized in dense tables indexed by the recursion's small
//! integers, every value an integer over a power of two in `Z[1/(2m)]`.

use crate::numeric::pochhammer::{factorial, pochhammer};
use crate::numeric::scaled::{Ring, Scaled, ScaledPoly};
use crate::params::Dimension;
use dashu::integer::{IBig, UBig};
use dashu::rational::RBig;

pub(super) fn factorial_int(n: usize) -> IBig {
    (1..=n).fold(IBig::ONE, |acc, j| acc * IBig::from(j))
}

/// A memo over keys `(x, y, z)` of the recursion's small integers, stored densely (an index,
/// not a hash).
pub(super) struct Memo<T> {
    pub(super) values: Vec<Option<T>>,
    ny: usize,
    nz: usize,
}

impl<T> Memo<T> {
    pub(super) fn new(nx: usize, ny: usize, nz: usize) -> Self {
        Memo {
            values: std::iter::repeat_with(|| None).take(nx * ny * nz).collect(),
            ny,
            nz,
        }
    }

    pub(super) fn index(&self, x: usize, y: usize, z: usize) -> usize {
        (x * self.ny + y) * self.nz + z
    }
}

/// The index of `(e, f)`, `f <= e`, among such pairs.
pub(super) fn pair(e: usize, f: usize) -> usize {
    e * (e + 1) / 2 + f
}

/// The Gaussian averages of the reduction, in `Z[1/b]`, memoized.
pub(super) struct GaussianMoments {
    pub(super) ring: Ring,
    /// Pascal's triangle.
    binomial: Vec<Vec<IBig>>,
    /// `ω(n) = ∫ |u| u^n e^{-u^2} du`.
    omega: Vec<Scaled>,
    /// `ν(m) = π^{-1/2} ∫ v^m e^{-v^2} dv`.
    nu: Vec<Scaled>,
    /// `ρ_a[r] = C(a, r) π_{a-r}`.
    rho: Vec<Vec<Scaled>>,
    /// `2^-n`.
    half: Vec<Scaled>,
    /// `(1 + alpha)^e (1 - alpha)^f` in powers of alpha, at `e * (e + 1) / 2 + f`.
    alpha_basis: Vec<ScaledPoly>,
    /// Coefficient of `u^κ v^{2r+2s-κ}` in `(v+u)^{2r} (v-u)^{2s}`, at `[r][s]`.
    uv: Vec<Vec<Option<Vec<IBig>>>>,
    e_hat: Memo<Scaled>,
    d1: Memo<Scaled>,
    /// `D(a, b, n, m)`.
    pub(super) d: Memo<Scaled>,
    /// `F(a, b, e)`.
    f: Memo<ScaledPoly>,
}

impl GaussianMoments {
    pub(super) fn new(dim: &Dimension, order: usize) -> Self {
        let base = UBig::from(2u8) * dim.value().denominator();
        let ring = Ring::new(base, 16 * order + 16);
        let max_power = 8 * order + 4;
        let half = RBig::from_parts(1.into(), 2u8.into());
        let omega = (0..=max_power)
            .map(|n| {
                let x = if n % 2 == 0 {
                    factorial(n / 2)
                } else {
                    RBig::ZERO
                };
                ring.element(&x)
            })
            .collect();
        let nu = (0..=max_power)
            .map(|m| {
                let x = if m % 2 == 0 {
                    pochhammer(&half, m / 2)
                } else {
                    RBig::ZERO
                };
                ring.element(&x)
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
        let perp: Vec<Scaled> = (0..=2 * order)
            .map(|m| ring.element(&pochhammer(&perp_half, m)))
            .collect();
        let rho = (0..=2 * order)
            .map(|a| {
                (0..=a)
                    .map(|r| Ring::mul(&Ring::integer(binomial[a][r].clone()), &perp[a - r]))
                    .collect()
            })
            .collect();
        // keys: a = i + q - e < 2N, b, s <= N, f <= e <= N; r + s < 3N
        let (na, nb) = (2 * order + 1, order + 1);
        let half_powers = (0..=3 * order + 1)
            .map(|n| ring.element(&half_power_rational(n)))
            .collect();
        let alpha_basis = (0..=order)
            .flat_map(|e| {
                (0..=e).map(move |f| ScaledPoly {
                    nums: plus_minus_product(e, f),
                    exp: 0,
                })
            })
            .collect();
        GaussianMoments {
            ring,
            binomial,
            omega,
            nu,
            rho,
            half: half_powers,
            alpha_basis,
            uv: vec![vec![None; nb]; na],
            e_hat: Memo::new(na, nb, pair(order + 1, 0)),
            d1: Memo::new(na, nb, pair(order + 1, 0)),
            d: Memo::new(na, nb, pair(order + 1, 0)),
            f: Memo::new(na, nb, order + 1),
        }
    }

    /// Compute every `F` that [`GaussianMoments::gain_minus_loss`] reads for `(i, j, q)`.
    pub(super) fn prepare_gain_minus_loss(&mut self, i: usize, j: usize, q: usize) {
        for e in 1..=q {
            self.f(i + q - e, j, e);
        }
    }

    /// `V_q[i][j] = E[A^i B^j (A*^q - A^q)] = sum_{e=1..q} C(q,e) F(i+q-e, j, e)`, from the
    /// `F`s computed by [`GaussianMoments::prepare_gain_minus_loss`].
    pub(super) fn gain_minus_loss(&self, i: usize, j: usize, q: usize) -> ScaledPoly {
        let mut total = ScaledPoly::default();
        for e in 1..=q {
            let c = Ring::integer(self.binomial[q][e].clone());
            let f = self.f.values[self.f.index(i + q - e, j, e)]
                .as_ref()
                .expect("prepared");
            self.ring.add_scaled(&mut total, &c, f);
        }
        total
    }

    /// `F(a,b,e) = E[A^a B^b δ^e]
    ///  = (-1)^e sum_f C(e,f) 2^-f D(a,b,e+f,e-f) (1+alpha)^e (1-alpha)^f`; returns its index.
    pub(super) fn f(&mut self, a: usize, b: usize, e: usize) -> usize {
        let k = self.f.index(a, b, e);
        if self.f.values[k].is_some() {
            return k;
        }
        let mut total = ScaledPoly::default();
        for f in 0..=e {
            let d = self.d(a, b, e, f);
            let d = self.d.values[d].as_ref().expect("computed");
            let mut c = Ring::mul(&Ring::integer(self.binomial[e][f].clone()), d);
            if e % 2 == 1 {
                c.num = -c.num;
            }
            let c = Ring::mul(&c, &self.half[f]);
            let basis = &self.alpha_basis[pair(e, f)];
            self.ring.add_scaled(&mut total, &c, basis);
        }
        self.f.values[k] = Some(total);
        k
    }

    /// `D(a,b,e+f,e-f) = E[A^a B^b u^{e+f} v^{e-f}] = sum_s ρ_b[s] D1(a,s,e,f)`; returns its
    /// index.
    pub(super) fn d(&mut self, a: usize, b: usize, e: usize, f: usize) -> usize {
        let k = self.d.index(a, b, pair(e, f));
        if self.d.values[k].is_none() {
            for s in 0..=b {
                self.d1(a, s, e, f);
            }
            let d1 = &self.d1;
            let value = self.ring.dot((0..=b).map(|s| {
                (
                    &self.rho[b][s],
                    d1.values[d1.index(a, s, pair(e, f))]
                        .as_ref()
                        .expect("computed"),
                )
            }));
            self.d.values[k] = Some(value);
        }
        k
    }

    /// `D1(a,s,e,f) = E[A^a w2^s u^{e+f} v^{e-f}] = sum_r ρ_a[r] Ê(r,s,e,f)`.
    pub(super) fn d1(&mut self, a: usize, s: usize, e: usize, f: usize) {
        let k = self.d1.index(a, s, pair(e, f));
        if self.d1.values[k].is_some() {
            return;
        }
        for r in 0..=a {
            self.e_hat(r, s, e, f);
        }
        let e_hat = &self.e_hat;
        let value = self.ring.dot((0..=a).map(|r| {
            (
                &self.rho[a][r],
                e_hat.values[e_hat.index(r, s, pair(e, f))]
                    .as_ref()
                    .expect("computed"),
            )
        }));
        self.d1.values[k] = Some(value);
    }

    /// `Ê(r,s,e,f) = E[w1^r w2^s u^{e+f} v^{e-f}]
    ///  = 2^-(r+s) sum_κ c_{rs}[κ] ω(κ + e + f) ν(2r + 2s - κ + e - f)`.
    pub(super) fn e_hat(&mut self, r: usize, s: usize, e: usize, f: usize) {
        let k = self.e_hat.index(r, s, pair(e, f));
        if self.e_hat.values[k].is_some() {
            return;
        }
        let uv = self.uv[r][s].get_or_insert_with(|| plus_minus_product(2 * r, 2 * s));
        let total_degree = 2 * (r + s);
        let (omega, nu, ring) = (&self.omega, &self.nu, &self.ring);
        let terms = uv.iter().enumerate().filter_map(|(kappa, c)| {
            let (nu_power, nv_power) = (kappa + e + f, total_degree - kappa + e - f);
            (nu_power % 2 == 0 && nv_power % 2 == 0 && *c != IBig::ZERO)
                .then(|| (c, &omega[nu_power], &nu[nv_power]))
        });
        let exp = terms
            .clone()
            .map(|(_, o, n)| o.exp + n.exp)
            .max()
            .unwrap_or(0);
        let num = terms.fold(IBig::ZERO, |acc, (c, o, n)| {
            acc + ring.lift(c * &o.num * &n.num, exp - o.exp - n.exp)
        });
        let value = Ring::mul(&Scaled { num, exp }, &self.half[r + s]);
        self.e_hat.values[k] = Some(value);
    }
}

pub(super) fn half_power_rational(n: usize) -> RBig {
    RBig::from_parts(IBig::ONE, UBig::from(2u8).pow(n))
}

/// Coefficients of `x^n` in `(1 + x)^plus (1 - x)^minus`: both `(1+alpha)^e (1-alpha)^f` and,
/// with `x = u/v`, the `u^κ v^{2r+2s-κ}` coefficients of `(v+u)^{2r} (v-u)^{2s}`.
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
