//! The tensor at one alpha: every entry evaluated exactly ([`CollisionTensor::at`]), rounded
//! exactly to double-double without the exact evaluation where a bound allows
//! ([`CollisionTensor::at_nearest_double_double`], for the printed rows), or by Horner's rule
//! in double-double on coefficients converted once (for the many intermediate alphas of a
//! continuation), as the [`CollisionMoments`] the moment equations are assembled from.

use super::{CollisionTensor, Scope};
use crate::numeric::float::triple_double::{self, Triple};
use crate::numeric::poly::horner::{DoubleDoublePolys, TripleDoublePolys};
use crate::numeric::poly::{AlphaPoly, AlphaPowers, PackedPolys, Scalar};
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

impl<T> CollisionMoments<T> {
    /// The moments with `f` applied to every entry.
    pub(crate) fn map<U>(&self, f: impl Fn(&T) -> U) -> CollisionMoments<U> {
        let matrix = |m: &Vec<Vec<T>>| -> Vec<Vec<U>> {
            m.iter().map(|row| row.iter().map(&f).collect()).collect()
        };
        CollisionMoments {
            truncation: self.truncation,
            scope: self.scope,
            mu: self.mu.iter().map(matrix).collect(),
            cooling: matrix(&self.cooling),
            frequency: matrix(&self.frequency),
        }
    }
}

impl CollisionMoments<fx128> {
    /// Each entry rounded to `f64` (`hi + lo`): [`CollisionTensor::at_rounded`] of moments
    /// already evaluated by [`CollisionTensor::at_double_double`].
    pub(crate) fn nearest_f64(&self) -> CollisionMoments<f64> {
        self.map(|v| v.0 + v.1)
    }
}

/// One value per matrix of the tensor (`entries[q-1]` as in [`CollisionTensor`], the cooling
/// rate's, the collision frequency's), each made from that matrix's entries once: the packed
/// coefficients of Horner's rule ([`RoundedMatrix`]) or of the exact evaluation
/// ([`ExactMatrix`]).
#[derive(Clone, Debug)]
pub(super) struct PerMatrix<M> {
    entries: Vec<M>,
    cooling: M,
    frequency: M,
}

impl<M> PerMatrix<M> {
    /// Each matrix's value beside the same matrix's of `other`.
    fn zip<'a, N>(&'a self, other: &'a PerMatrix<N>) -> PerMatrix<(&'a M, &'a N)> {
        PerMatrix {
            entries: self.entries.iter().zip(&other.entries).collect(),
            cooling: (&self.cooling, &other.cooling),
            frequency: (&self.frequency, &other.frequency),
        }
    }
}

impl<M: Sync> PerMatrix<M> {
    /// The collision moments whose every matrix is `value` of its own (the moments in
    /// parallel when `parallel`).
    fn moments<T: Send>(
        &self,
        tensor: &CollisionTensor,
        parallel: bool,
        value: impl Fn(&M) -> Vec<Vec<T>> + Sync,
    ) -> CollisionMoments<T> {
        CollisionMoments {
            truncation: tensor.truncation,
            scope: tensor.scope,
            mu: if parallel {
                self.entries.par_iter().map(&value).collect()
            } else {
                self.entries.iter().map(&value).collect()
            },
            cooling: value(&self.cooling),
            frequency: value(&self.frequency),
        }
    }
}

/// The value of `cell`, made by `make` on first use — outside the cell's lock: `make` runs
/// rayon tasks, and a thread waiting for them takes up other tasks, one of which may ask for the
/// same cell (the rows of a continuation do), which inside the lock would be a reentrant
/// initialization, a deadlock. Two threads asking first both make it; one value is kept.
fn made_once<M>(cell: &std::sync::OnceLock<M>, make: impl FnOnce() -> M) -> &M {
    if let Some(value) = cell.get() {
        return value;
    }
    let value = make();
    cell.get_or_init(|| value)
}

impl CollisionTensor {
    /// [`PerMatrix`] of `make` (the moments in parallel).
    fn per_matrix<M: Send>(
        &self,
        make: impl Fn(usize, &[Option<AlphaPoly>]) -> M + Sync,
    ) -> PerMatrix<M> {
        let n = self.truncation.unknowns() + 1;
        PerMatrix {
            entries: self.entries.par_iter().map(|row| make(n, row)).collect(),
            cooling: make(n, &self.cooling),
            frequency: make(n, &self.frequency),
        }
    }
}

/// The built entries of one symmetric matrix (upper triangle, row-major positions) and their
/// polynomials' numerators in one buffer.
#[derive(Clone, Debug)]
pub(super) struct ExactMatrix {
    positions: Vec<usize>,
    polynomials: PackedPolys,
}

impl ExactMatrix {
    fn new(n: usize, entries: &[Option<AlphaPoly>]) -> Self {
        let (positions, polynomials): (Vec<usize>, Vec<&AlphaPoly>) = built(n, entries).unzip();
        ExactMatrix {
            positions,
            polynomials: PackedPolys::new(polynomials.into_iter()),
        }
    }

    /// The `n × n` matrix at the alpha of `powers`, each entry the nearest `T` to its exact
    /// value (zero where not built).
    fn at<T: Scalar>(&self, n: usize, powers: &AlphaPowers) -> Vec<Vec<T>> {
        symmetric(
            n,
            &self.positions,
            self.polynomials.values(powers).into_iter(),
        )
    }

    /// Built entry `k` (in the order of `positions`) at the alpha of `powers`, as in
    /// [`ExactMatrix::at`].
    fn entry<T: Scalar>(&self, k: usize, powers: &AlphaPowers) -> T {
        self.polynomials.value(k, powers)
    }
}

/// The built entries of a symmetric matrix stored row-major: their positions in the upper
/// triangle, in order, and their polynomials.
fn built(n: usize, entries: &[Option<AlphaPoly>]) -> impl Iterator<Item = (usize, &AlphaPoly)> {
    entries
        .iter()
        .enumerate()
        .filter(move |(k, _)| k % n >= k / n)
        .filter_map(|(k, e)| e.as_ref().map(|p| (k, p)))
}

/// The symmetric `n × n` matrix with `values` at `positions` of its upper triangle (zero
/// elsewhere).
fn symmetric<T: Scalar>(
    n: usize,
    positions: &[usize],
    values: impl Iterator<Item = T>,
) -> Vec<Vec<T>> {
    let mut m = vec![vec![T::zero(); n]; n];
    for (&k, v) in positions.iter().zip(values) {
        let (i, j) = (k / n, k % n);
        m[j][i] = v.clone();
        m[i][j] = v;
    }
    m
}

/// The built entries of one symmetric matrix (upper triangle, row-major positions), their
/// polynomials, and the polynomials of the coefficients' magnitudes with each one's degree (for
/// the bound on Horner's error).
#[derive(Clone, Debug)]
pub(super) struct RoundedMatrix {
    positions: Vec<usize>,
    polynomials: DoubleDoublePolys,
    magnitudes: DoubleDoublePolys,
    degrees: Vec<usize>,
}

/// A bound on the error of an entry evaluated by double-double Horner at `alpha`, per degree and
/// per unit of `sum_k |c_k| alpha^k`, in units of `u^2 = 2^-106`: each product and each sum of
/// `qd`'s double-double operations errs by at most `8 u^2` times its operands' magnitudes, the
/// coefficients and alpha are rounded to double-double (`u^2` each), so the error of a
/// degree-`D` polynomial is at most `(16 D + D + 2) u^2 sum_k |c_k| alpha^k` (Higham's Horner
/// bound); taken as `32 (D + 1)`.
const HORNER_ERROR_PER_DEGREE: f64 = 32.0;

impl RoundedMatrix {
    fn new(n: usize, entries: &[Option<AlphaPoly>]) -> Self {
        let (positions, polynomials): (Vec<usize>, Vec<Vec<fx128>>) = built(n, entries)
            .map(|(k, p)| (k, p.coefficients_in::<fx128>()))
            .unzip();
        let magnitudes: Vec<Vec<fx128>> = polynomials
            .iter()
            .map(|p| p.iter().map(|c| if c.0 < 0.0 { -*c } else { *c }).collect())
            .collect();
        RoundedMatrix {
            positions,
            degrees: polynomials
                .iter()
                .map(|p| p.len().saturating_sub(1))
                .collect(),
            polynomials: DoubleDoublePolys::from_double_doubles(&polynomials),
            magnitudes: DoubleDoublePolys::from_double_doubles(&magnitudes),
        }
    }

    /// A bound on the error of each entry of [`RoundedMatrix::at`] at `x` (`n × n`).
    fn errors(&self, n: usize, x: fx128) -> Vec<Vec<f64>> {
        let unit = 2f64.powi(-106) * (1.0 + 1e-10);
        let bounds = self
            .magnitudes
            .at(x)
            .into_iter()
            .zip(&self.degrees)
            .map(|(size, degree)| HORNER_ERROR_PER_DEGREE * (*degree as f64 + 1.0) * unit * size.0);
        symmetric(n, &self.positions, bounds)
    }

    /// The `n × n` matrix at `x` (zero where not built).
    fn at(&self, n: usize, x: fx128) -> Vec<Vec<fx128>> {
        symmetric(n, &self.positions, self.polynomials.at(x).into_iter())
    }
}

/// The built entries of one symmetric matrix (upper triangle, row-major positions) with their
/// coefficients in triple-double (`None` where one is outside the normal range) and their
/// degrees, for the nearest double-double to each entry without its exact evaluation; and the
/// constant entries' nearest double-doubles, the same at every alpha (often exact doubles,
/// which no bound on an error decides).
#[derive(Clone, Debug)]
pub(super) struct TripleMatrix {
    positions: Vec<usize>,
    polynomials: Option<TripleDoublePolys>,
    degrees: Vec<usize>,
    constants: Vec<Option<fx128>>,
}

impl TripleMatrix {
    fn new(n: usize, entries: &[Option<AlphaPoly>]) -> Self {
        let (positions, polynomials): (Vec<usize>, Vec<&AlphaPoly>) = built(n, entries).unzip();
        let coefficients: Option<Vec<Vec<Triple>>> = polynomials
            .iter()
            .map(|p| p.coefficients_in_triple_double())
            .collect();
        TripleMatrix {
            positions,
            degrees: polynomials.iter().map(|p| p.degree()).collect(),
            constants: polynomials
                .iter()
                .map(|p| {
                    (p.degree() == 0).then(|| {
                        p.coefficients_in::<fx128>()
                            .first()
                            .copied()
                            .unwrap_or(fx128::ZERO)
                    })
                })
                .collect(),
            polynomials: coefficients.map(|c| TripleDoublePolys::new(&c)),
        }
    }

    /// Each built entry at `x` (in the order of `positions`): the nearest double-double to its
    /// exact value where the bound on triple-double Horner's error decides it
    /// ([`triple_double::nearest_pair`]), `None` where it does not.
    fn nearest(&self, x: Triple) -> Vec<Option<fx128>> {
        let Some(polynomials) = &self.polynomials else {
            return self.constants.clone();
        };
        polynomials
            .at_triple(x)
            .into_iter()
            .zip(&self.degrees)
            .zip(&self.constants)
            .map(|(((value, size), degree), constant)| {
                if constant.is_some() {
                    return *constant;
                }
                let error = (*degree as f64 + 2.0) * triple_double::ERROR_PER_STEP * size;
                triple_double::nearest_pair(value, error)
                    .map(|(hi, rest)| crate::numeric::float::real::from_pair(hi, rest))
            })
            .collect()
    }
}

impl CollisionTensor {
    /// The tensor at one alpha, every entry evaluated exactly and converted to `T` once.
    pub fn at<T: Scalar>(&self, alpha: &Restitution) -> CollisionMoments<T> {
        let powers = AlphaPowers::new(alpha.value(), self.max_degree());
        let n = self.truncation.unknowns() + 1;
        let exact = made_once(&self.exact, || self.per_matrix(ExactMatrix::new));
        // the moments p = 2q are independent: one task each (rayon), unless the type's
        // precision is set per thread
        exact.moments(self, T::ANY_THREAD, |m| m.at(n, &powers))
    }

    /// The tensor at one alpha in double-double, by Horner's rule on coefficients converted
    /// once: for the many intermediate alphas of a continuation, where the exact evaluation of
    /// [`CollisionTensor::at`] (big-integer dot products and a gcd per entry) would dominate.
    /// Horner's error is about `2 deg 2^-104 sum_k |c_k| alpha^k` per entry: far below an `f64`
    /// ulp (see [`CollisionTensor::at_rounded`]), and the printed rows are evaluated exactly in
    /// any case.
    pub fn at_double_double(&self, alpha: &Restitution) -> CollisionMoments<fx128> {
        let n = self.truncation.unknowns() + 1;
        let x: fx128 = crate::numeric::float::real::from_rational(alpha.value());
        self.rounded().moments(self, true, |m| m.at(n, x))
    }

    /// [`CollisionTensor::at_double_double`] rounded to `f64`: equal to `at::<f64>`, the exact
    /// value rounded once, entry by entry (`tests/collision_tensor.rs`).
    pub fn at_rounded(&self, alpha: &Restitution) -> CollisionMoments<f64> {
        self.at_double_double(alpha).nearest_f64()
    }

    /// A bound on the error of each entry of [`CollisionTensor::at_double_double`] (in `f64`,
    /// indexed alike): `32 (D + 1) 2^-106 sum_k |c_k| alpha^k` for an entry of degree `D` with
    /// coefficients `c_k`, what lets a printed row's assessment do without the exact
    /// evaluation where that bound costs it no digits.
    pub(crate) fn horner_error_bounds(&self, alpha: &Restitution) -> CollisionMoments<f64> {
        let n = self.truncation.unknowns() + 1;
        let x: fx128 = crate::numeric::float::real::from_rational(alpha.value());
        self.rounded().moments(self, true, |m| m.errors(n, x))
    }

    /// [`CollisionTensor::at`] in double-double, the nearest double-double to each entry,
    /// bit for bit, at a fraction of its cost: each entry by Horner's rule in triple-double
    /// with a bound on its error, which decides the rounding of almost every entry; an entry it
    /// does not decide (a rounding boundary within the bound, a zero or a value that may be an
    /// exact double) evaluated exactly ([`triple_double`]). The first request is evaluated
    /// exactly: converting the coefficients to triple-double costs a few exact evaluations,
    /// repaid only where more rows ask (a sweep), not by one.
    pub(crate) fn at_nearest_double_double(&self, alpha: &Restitution) -> CollisionMoments<fx128> {
        let (num, den) = (alpha.value().numerator(), alpha.value().denominator());
        let first = self.triple.get().is_none() && self.asked_nearest.set(()).is_ok();
        let x = match triple_double::from_ratio(num, den) {
            Some(x) if !first => x,
            _ => return self.at(alpha),
        };
        let n = self.truncation.unknowns() + 1;
        let triple = made_once(&self.triple, || self.per_matrix(TripleMatrix::new));
        let exact = made_once(&self.exact, || self.per_matrix(ExactMatrix::new));
        let powers = std::sync::OnceLock::new();
        triple.zip(exact).moments(self, true, |(triple, exact)| {
            let values = triple.nearest(x).into_iter().enumerate().map(|(k, v)| {
                v.unwrap_or_else(|| {
                    let powers =
                        powers.get_or_init(|| AlphaPowers::new(alpha.value(), self.max_degree()));
                    exact.entry(k, powers)
                })
            });
            symmetric(n, &triple.positions, values)
        })
    }

    /// The coefficients in double-double, packed (converted on first use).
    fn rounded(&self) -> &PerMatrix<RoundedMatrix> {
        made_once(&self.rounded, || self.per_matrix(RoundedMatrix::new))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Dimension;
    use dashu::rational::RBig;

    /// The triple-double route gives every entry of the exact evaluation rounded to
    /// double-double bit for bit, at N = 12 and N = 20 on alphas across [0, 1] (those of a
    /// 101-point sweep, and near 1, where the polynomials cancel), with few entries left to the
    /// exact evaluation (else it would be the exact evaluation under another name): fewer
    /// than one entry in fifty where alpha is not dyadic (the exact doubles that a polynomial
    /// takes there are left to it).
    #[test]
    fn nearest_double_double_is_the_exact_rounding_bit_for_bit() {
        let dim = Dimension::integer(3).unwrap();
        let bits = |m: &CollisionMoments<fx128>| -> Vec<(u64, u64)> {
            m.mu.iter()
                .chain([&m.cooling, &m.frequency])
                .flatten()
                .flatten()
                .map(|v| (v.0.to_bits(), v.1.to_bits()))
                .collect()
        };
        for order in [12, 20] {
            let tensor =
                CollisionTensor::build(&dim, Truncation::new(order).unwrap(), Scope::Quadratic);
            let mut alphas: Vec<String> = (0..=100).map(|k| format!("{k}/100")).collect();
            alphas.extend(["0.999", "0.9999999", "1/3", "7/11"].map(String::from));
            let triple = tensor
                .triple
                .get_or_init(|| tensor.per_matrix(TripleMatrix::new));
            let (mut undecided, mut entries) = (0, 0);
            for alpha in &alphas {
                let alpha = Restitution::parse(alpha).unwrap();
                let (fast, exact) = (
                    tensor.at_nearest_double_double(&alpha),
                    tensor.at::<fx128>(&alpha),
                );
                assert_eq!(bits(&fast), bits(&exact), "N = {order}, alpha = {alpha}");
                let x = triple_double::from_ratio(
                    alpha.value().numerator(),
                    alpha.value().denominator(),
                )
                .unwrap();
                for m in triple.entries.iter().chain([&triple.cooling]) {
                    let values = m.nearest(x);
                    // at a dyadic alpha many entries are exact doubles, which no bound decides
                    if alpha.value().denominator().count_ones() > 1 {
                        entries += values.len();
                        undecided += values.iter().filter(|v| v.is_none()).count();
                    }
                }
            }
            assert!(
                undecided * 50 < entries,
                "N = {order}: {undecided} of {entries} entries evaluated exactly"
            );
        }
    }

    /// The bound on each entry's Horner error covers its distance to the exact value (in
    /// rationals), at N = 12 on alphas where the polynomials cancel (near 1) and where they do
    /// not, and is within a factor 2^12 of it somewhere (not vacuous).
    #[test]
    fn horner_error_bounds_cover_the_exact_values() {
        let dim = Dimension::integer(3).unwrap();
        let tensor = CollisionTensor::build(&dim, Truncation::new(12).unwrap(), Scope::Quadratic);
        let mut tightest = f64::INFINITY;
        for alpha in ["0", "0.3", "0.77", "0.99", "1"] {
            let alpha = Restitution::parse(alpha).unwrap();
            let (values, bounds) = (
                tensor.at_double_double(&alpha),
                tensor.horner_error_bounds(&alpha),
            );
            let exact = tensor.at::<RBig>(&alpha);
            let matrices = values
                .mu
                .iter()
                .zip(&bounds.mu)
                .zip(&exact.mu)
                .chain([((&values.cooling, &bounds.cooling), &exact.cooling)]);
            for ((v, b), e) in matrices {
                for ((v, b), e) in v
                    .iter()
                    .flatten()
                    .zip(b.iter().flatten())
                    .zip(e.iter().flatten())
                {
                    let as_rational = RBig::try_from(v.0).unwrap() + RBig::try_from(v.1).unwrap();
                    let error = (as_rational - e).to_f64().value().abs();
                    assert!(error <= *b, "error {error:e} above its bound {b:e}");
                    if error > 0.0 {
                        tightest = tightest.min(b / error);
                    }
                }
            }
        }
        assert!(
            tightest < 4096.0,
            "bounds at least {tightest} times the errors"
        );
    }
}
