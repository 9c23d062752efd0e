//! Sonine polynomials `S_p(x) = L_p^{(d/2-1)}(x)` in dimension `d`, exactly.
//!
//! The truncated scaled distribution is (`theory.md#eq-expansion`)
//!
//! ```text
//! f(c) = phi(c) [1 + sum_{p=2..N} a_p S_p(c^2)],   phi(c) = pi^(-d/2) exp(-c^2),
//! ```
//!
//! with `a_1 = 0` (temperature). Everything here is a rational function of `d`, so it is held
//! as exact rationals for any rational `d >= 1`.

use crate::numeric::exact::pochhammer::{factorial, pochhammer};
use crate::params::{Dimension, Truncation};
use dashu::rational::RBig;

/// The Sonine basis of a truncation: `S_0 .. S_N` in dimension `d`.
#[derive(Clone, Debug)]
pub struct SonineBasis {
    dim: Dimension,
    /// `coefficients[p][i]` is the coefficient of `x^i` in `S_p(x)`.
    coefficients: Vec<Vec<RBig>>,
}

impl SonineBasis {
    /// `S_p` for `p = 0 ..= truncation.order`:
    /// `S_p(x) = sum_i (-1)^i (d/2 + i)_{p-i} / (i! (p-i)!) x^i`, the generalized Laguerre
    /// polynomial `L_p^{(d/2-1)}`.
    pub fn new(dim: &Dimension, truncation: Truncation) -> Self {
        let half_d = dim.value() / RBig::from(2);
        let coefficients = (0..=truncation.order())
            .map(|p| {
                (0..=p)
                    .map(|i| {
                        let c = pochhammer(&(&half_d + RBig::from(i)), p - i)
                            / (factorial(i) * factorial(p - i));
                        if i % 2 == 1 { -c } else { c }
                    })
                    .collect()
            })
            .collect();
        SonineBasis {
            dim: dim.clone(),
            coefficients,
        }
    }

    /// The dimension.
    pub fn dim(&self) -> &Dimension {
        &self.dim
    }

    /// The highest polynomial held.
    pub fn order(&self) -> usize {
        self.coefficients.len() - 1
    }

    /// Coefficients of `S_p(x)` in powers of `x`.
    pub fn coefficients(&self, p: usize) -> &[RBig] {
        &self.coefficients[p]
    }

    /// Coefficients of `S_p(x)` in powers of `x`, rounded to `f64`.
    pub fn coefficients_f64(&self, p: usize) -> Vec<f64> {
        self.coefficients[p]
            .iter()
            .map(|c| c.to_f64().value())
            .collect()
    }

    /// `S_p(x)`, exactly.
    pub fn eval(&self, p: usize, x: &RBig) -> RBig {
        self.coefficients[p]
            .iter()
            .rev()
            .fold(RBig::ZERO, |acc, c| acc * x + c)
    }

    /// The norm `N_p = ∫ dc phi S_p(c^2)^2 = Γ(p + d/2) / (Γ(d/2) p!) = (d/2)_p / p!`.
    pub fn norm(&self, p: usize) -> RBig {
        pochhammer(&self.half_d(), p) / factorial(p)
    }

    /// Gaussian moment `∫ dc phi (c^2)^n = (d/2)_n`.
    pub fn gaussian_moment(&self, n: usize) -> RBig {
        pochhammer(&self.half_d(), n)
    }

    fn half_d(&self) -> RBig {
        self.dim.value() / RBig::from(2)
    }
}

/// `<c^{2n}>` of the truncated distribution of order `order` as a linear form in the Sonine
/// coefficients: entry `k` multiplies `a_k` (entry 0 is the Maxwellian part, entry 1 multiplies
/// `a_1 = 0`), `<c^{2n}> = (d/2)_n + sum_k a_k sum_i s_{k,i} (d/2)_{n+i}` (`theory.md#eq-mom`; `theory.md#eq-c4app`
/// at n = 2). The inner sum is the Gamma(`d/2`) average of `x^n S_k(x)`, which Rodrigues'
/// formula integrated by parts `k` times gives in closed form:
///
/// ```text
/// sum_i s_{k,i} (d/2)_{n+i} = <x^n S_k(x)> = (-1)^k C(n, k) (d/2)_n      (zero for k > n)
/// ```
///
/// — no sums over the basis, so the equations' right-hand sides cost `O(N^2)` exact products,
/// not `O(N^3)`.
pub fn moment_form(dim: &Dimension, order: usize, n: usize) -> Vec<RBig> {
    let gaussian = pochhammer(&(dim.value() / RBig::from(2)), n);
    let mut binomial = RBig::ONE;
    (0..=order)
        .map(|k| {
            if k > n {
                return RBig::ZERO;
            }
            if k > 0 {
                binomial = &binomial * RBig::from(n + 1 - k) / RBig::from(k);
            }
            let c = &binomial * &gaussian;
            if k % 2 == 1 { -c } else { c }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: u64) -> RBig {
        RBig::from_parts(n.into(), d.into())
    }

    #[test]
    fn first_polynomials_match_the_paper() {
        for d in 1..=5u32 {
            let basis =
                SonineBasis::new(&Dimension::integer(d).unwrap(), Truncation::new(2).unwrap());
            let dd = RBig::from(d);
            assert_eq!(basis.coefficients(1), &[&dd / RBig::from(2), -RBig::ONE]);
            assert_eq!(
                basis.coefficients(2),
                &[
                    &dd * (&dd + RBig::from(2)) / RBig::from(8),
                    -(&dd + RBig::from(2)) / RBig::from(2),
                    q(1, 2)
                ]
            );
        }
    }

    #[test]
    fn orthogonality_and_norms_from_gaussian_moments() {
        let basis = SonineBasis::new(
            &Dimension::parse("5/2").unwrap(),
            Truncation::new(6).unwrap(),
        );
        for p in 0..=6 {
            for r in 0..=6 {
                let inner = basis
                    .coefficients(p)
                    .iter()
                    .enumerate()
                    .flat_map(|(i, a)| {
                        basis
                            .coefficients(r)
                            .iter()
                            .enumerate()
                            .map(move |(j, b)| (i + j, a * b))
                    })
                    .fold(RBig::ZERO, |acc, (n, c)| acc + c * basis.gaussian_moment(n));
                let expected = if p == r { basis.norm(p) } else { RBig::ZERO };
                assert_eq!(inner, expected, "<S_{p} S_{r}>");
            }
        }
    }

    #[test]
    fn moment_form_is_the_basis_sum() {
        for d in ["1", "2", "3", "5/2", "7"] {
            let dim = Dimension::parse(d).unwrap();
            let basis = SonineBasis::new(&dim, Truncation::new(8).unwrap());
            for n in 0..=9 {
                let form = moment_form(&dim, 8, n);
                for (k, expected) in form.iter().enumerate() {
                    let sum = basis
                        .coefficients(k)
                        .iter()
                        .enumerate()
                        .fold(RBig::ZERO, |acc, (i, s)| {
                            acc + s * basis.gaussian_moment(n + i)
                        });
                    assert_eq!(*expected, sum, "d = {d}, n = {n}, k = {k}");
                }
            }
        }
    }

    #[test]
    fn fourth_moment_form_is_eq_c4app() {
        for d in 1..=4u32 {
            let m = moment_form(&Dimension::integer(d).unwrap(), 3, 2);
            let maxwell = RBig::from(d * (d + 2)) / RBig::from(4);
            assert_eq!(m[0], maxwell);
            assert_eq!(m[1], -RBig::from(d * (d + 2)) / RBig::from(2));
            assert_eq!(m[2], maxwell);
            assert_eq!(m[3], RBig::ZERO);
        }
    }
}
