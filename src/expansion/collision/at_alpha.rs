//! The tensor at one alpha: every entry evaluated exactly ([`CollisionTensor::at`]) or by
//! Horner's rule in double-double on coefficients converted once (for the many intermediate
//! alphas of a continuation), as the [`CollisionMoments`] the moment equations are assembled
//! from.

use super::{CollisionTensor, Scope};
use crate::numeric::horner::Packed;
use crate::numeric::poly::{AlphaPoly, AlphaPowers, Scalar};
use crate::params::{Restitution, Truncation};
use faer::fx128;
use rayon::prelude::*;

/// The collision moments at one alpha, in units of `K_d`, indexed by position
/// ([`super::position`]) in `{0, 2, .., N}`: what the moment equations are assembled from, whichever
/// [`crate::method::Method`] built them. Entries outside `scope` are zero.
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionMoments<T> {
    /// The truncation.
    pub truncation: Truncation,
    /// Which entries are present.
    pub scope: Scope,
    /// `mu[q-1][i][j] = M_{2q}[k_i][k_j] / K_d`, `q = 1..N`.
    pub mu: Vec<Vec<Vec<T>>>,
    /// `cooling[i][j] = M_2[k_i][k_j] / (K_d (1 - alpha^2))`, finite at `alpha = 1`.
    pub cooling: Vec<Vec<T>>,
    /// `frequency[i][j] = E[S_{k_i}(A) S_{k_j}(B)]` (collision frequency; empty when not built).
    pub frequency: Vec<Vec<T>>,
}

/// Every entry's coefficients in double-double, packed for Horner's rule per moment (`entries[q-1]`
/// as in [`CollisionTensor`]).
#[derive(Clone, Debug)]
pub(super) struct RoundedEntries {
    entries: Vec<RoundedMatrix>,
    cooling: RoundedMatrix,
    frequency: RoundedMatrix,
}

/// The built entries of one symmetric matrix (upper triangle, row-major positions) and their
/// polynomials.
#[derive(Clone, Debug)]
struct RoundedMatrix {
    positions: Vec<usize>,
    polynomials: Packed,
}

impl RoundedMatrix {
    fn new(n: usize, entries: &[Option<AlphaPoly>]) -> Self {
        let (positions, polynomials): (Vec<usize>, Vec<Vec<fx128>>) = entries
            .iter()
            .enumerate()
            .filter(|(k, _)| k % n >= k / n)
            .filter_map(|(k, e)| e.as_ref().map(|p| (k, p.coefficients_in::<fx128>())))
            .unzip();
        RoundedMatrix {
            positions,
            polynomials: Packed::new(&polynomials),
        }
    }

    /// The `n × n` matrix at `x` (zero where not built).
    fn at<T: Scalar>(&self, n: usize, x: fx128, out: impl Fn(fx128) -> T) -> Vec<Vec<T>> {
        let mut m = vec![vec![T::zero(); n]; n];
        for (&k, v) in self.positions.iter().zip(self.polynomials.at(x)) {
            let (i, j) = (k / n, k % n);
            let v = out(v);
            m[j][i] = v.clone();
            m[i][j] = v;
        }
        m
    }
}

/// The symmetric `n × n` matrices of `entries` (upper triangle stored, row-major), evaluated
/// by `value` (zero where not built).
fn matrix<P, T: Scalar>(n: usize, entries: &[Option<P>], value: impl Fn(&P) -> T) -> Vec<Vec<T>> {
    let mut m = vec![vec![T::zero(); n]; n];
    for i in 0..n {
        for j in i..n {
            if let Some(p) = &entries[i * n + j] {
                let v = value(p);
                m[j][i] = v.clone();
                m[i][j] = v;
            }
        }
    }
    m
}

impl CollisionTensor {
    /// The tensor at one alpha, every entry evaluated exactly and converted to `T` once.
    pub fn at<T: Scalar>(&self, alpha: &Restitution) -> CollisionMoments<T> {
        let powers = AlphaPowers::new(alpha.value(), self.max_degree());
        let n = self.truncation.unknowns() + 1;
        let evaluate =
            |entries: &[Option<AlphaPoly>]| matrix(n, entries, |p| p.value::<T>(&powers));
        CollisionMoments {
            truncation: self.truncation,
            scope: self.scope,
            // the moments p = 2q are independent: one task each (rayon), unless the type's
            // precision is set per thread
            mu: if T::ANY_THREAD {
                self.entries.par_iter().map(|row| evaluate(row)).collect()
            } else {
                self.entries.iter().map(|row| evaluate(row)).collect()
            },
            cooling: evaluate(&self.cooling),
            frequency: evaluate(&self.frequency),
        }
    }

    /// The tensor at one alpha in double-double, by Horner's rule on coefficients converted
    /// once: for the many intermediate alphas of a continuation, where the exact evaluation of
    /// [`CollisionTensor::at`] (big-integer dot products and a gcd per entry) would dominate.
    /// Horner's error is about `2 deg 2^-104 sum_k |c_k| alpha^k` per entry: far below an `f64`
    /// ulp (see [`CollisionTensor::at_rounded`]), and the printed rows are evaluated exactly in
    /// any case.
    pub fn at_double_double(&self, alpha: &Restitution) -> CollisionMoments<fx128> {
        self.horner(alpha, |v| v)
    }

    /// [`CollisionTensor::at_double_double`] rounded to `f64`: equal to `at::<f64>`, the exact
    /// value rounded once, entry by entry (`tests/collision_tensor.rs`).
    pub fn at_rounded(&self, alpha: &Restitution) -> CollisionMoments<f64> {
        self.horner(alpha, |v| v.0 + v.1)
    }

    fn horner<T: Scalar>(
        &self,
        alpha: &Restitution,
        out: impl Fn(fx128) -> T + Sync,
    ) -> CollisionMoments<T> {
        let n = self.truncation.unknowns() + 1;
        let rounded = self.rounded.get_or_init(|| RoundedEntries {
            entries: self
                .entries
                .par_iter()
                .map(|row| RoundedMatrix::new(n, row))
                .collect(),
            cooling: RoundedMatrix::new(n, &self.cooling),
            frequency: RoundedMatrix::new(n, &self.frequency),
        });
        let x: fx128 = crate::numeric::real::from_rational(alpha.value());
        CollisionMoments {
            truncation: self.truncation,
            scope: self.scope,
            mu: rounded
                .entries
                .par_iter()
                .map(|row| row.at(n, x, &out))
                .collect(),
            cooling: rounded.cooling.at(n, x, &out),
            frequency: rounded.frequency.at(n, x, &out),
        }
    }
}
