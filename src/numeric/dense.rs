//! Dense Gaussian elimination in any [`Scalar`]: exactly in rationals, in double-double or in
//! [`crate::numeric::float::wide::Wide`] floats. Written here because faer's LU needs its SIMD kernels, which
//! panic for non-native types beyond small sizes, and the systems (at most a few hundred
//! unknowns) are small enough for a plain elimination.

use crate::numeric::scalar::Scalar;

/// `P A = L U` by partial pivoting (largest magnitude), `L` unit lower triangular, stored in
/// one matrix.
pub(crate) struct Lu<T> {
    lu: Vec<Vec<T>>,
    /// Row `i` of `P A` is row `permutation[i]` of `A`.
    permutation: Vec<usize>,
    /// `det P`: `+1` or `-1`.
    parity: f64,
}

impl<T: Scalar> Lu<T> {
    /// The factorization of the square matrix `a`; `None` if it is singular.
    pub(crate) fn factor(mut a: Vec<Vec<T>>) -> Option<Self> {
        let n = a.len();
        let mut permutation: Vec<usize> = (0..n).collect();
        let mut parity = 1.0;
        for col in 0..n {
            let pivot = (col..n)
                .filter(|&r| a[r][col] != T::zero())
                .max_by(|&r, &s| a[r][col].magnitude().total_cmp(&a[s][col].magnitude()))?;
            a.swap(col, pivot);
            permutation.swap(col, pivot);
            if pivot != col {
                parity = -parity;
            }
            let pivot_row = a[col].clone();
            let mut factors: Vec<T> = a[col + 1..].iter().map(|row| row[col].clone()).collect();
            T::div_all(&mut factors, &pivot_row[col]);
            for (row, factor) in a.iter_mut().skip(col + 1).zip(factors) {
                if row[col] == T::zero() {
                    continue;
                }
                T::sub_scaled(&mut row[col + 1..], &factor, &pivot_row[col + 1..]);
                row[col] = factor;
            }
        }
        Some(Lu {
            lu: a,
            permutation,
            parity,
        })
    }

    /// `min |u_ii| / max |u_ii|`: a cheap lower estimate of how near `A` is to singular (a
    /// value near the arithmetic's precision means its determinant's sign is not to be trusted).
    pub(crate) fn pivot_ratio(&self) -> f64 {
        let pivots = self
            .lu
            .iter()
            .enumerate()
            .map(|(i, row)| row[i].magnitude());
        let (lo, hi) = pivots.fold((f64::INFINITY, 0.0f64), |(lo, hi), p| {
            (lo.min(p), hi.max(p))
        });
        lo / hi
    }

    /// The sign of `det A` (`+1` or `-1`; the factorization exists only for a regular `A`).
    pub(crate) fn determinant_sign(&self) -> f64 {
        self.lu
            .iter()
            .enumerate()
            .fold(self.parity, |sign, (i, row)| {
                sign * row[i].to_f64().signum()
            })
    }

    /// `A^{-1} b`.
    pub(crate) fn solve(&self, b: &[T]) -> Vec<T> {
        let rows = self
            .permutation
            .iter()
            .map(|&i| vec![b[i].clone()])
            .collect();
        self.substitute(rows).into_iter().flatten().collect()
    }

    /// The rows of `A^{-1}`: the solves of the unit vectors side by side, each column the
    /// same, value for value, as [`Lu::solve`] of its unit vector.
    pub(crate) fn inverse(&self) -> Vec<Vec<T>> {
        let n = self.lu.len();
        let one = T::from_rational(&dashu::rational::RBig::ONE);
        let rows = self
            .permutation
            .iter()
            .map(|&i| {
                (0..n)
                    .map(|j| if i == j { one.clone() } else { T::zero() })
                    .collect()
            })
            .collect();
        self.substitute(rows)
    }

    /// Forward and back substitution of permuted right-hand sides held by rows (`y[r]`: the
    /// `r`-th component of each), row `r` of all of them updated by one row operation.
    fn substitute(&self, mut y: Vec<Vec<T>>) -> Vec<Vec<T>> {
        let n = y.len();
        for r in 0..n {
            let (done, rest) = y.split_at_mut(r);
            for (c, yc) in done.iter().enumerate() {
                T::sub_scaled(&mut rest[0], &self.lu[r][c], yc);
            }
        }
        for r in (0..n).rev() {
            let (head, done) = y.split_at_mut(r + 1);
            let yr = &mut head[r];
            for (c, yc) in done.iter().enumerate() {
                T::sub_scaled(yr, &self.lu[r][r + 1 + c], yc);
            }
            T::div_all(yr, &self.lu[r][r]);
        }
        y
    }
}

/// Solve `A x = b`; `None` if `A` is singular.
pub(crate) fn solve_dense<T: Scalar>(a: Vec<Vec<T>>, b: Vec<T>) -> Option<Vec<T>> {
    Some(Lu::factor(a)?.solve(&b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use dashu::rational::RBig;

    #[test]
    fn exact_solution_with_pivoting() {
        // the first pivot is zero: a row exchange is needed
        let r = |v: i64| RBig::from(v);
        let a_copy = || {
            vec![
                vec![r(0), r(2), r(1)],
                vec![r(1), r(1), r(0)],
                vec![r(3), r(0), r(5)],
            ]
        };
        let a = a_copy();
        let x = vec![r(1), r(-2), r(3)];
        let b: Vec<RBig> = a
            .iter()
            .map(|row| row.iter().zip(&x).fold(r(0), |acc, (p, q)| acc + p * q))
            .collect();
        assert_eq!(solve_dense(a, b), Some(x));
        // det = 0 (2 5 - 1 0) - 2 (1 5 - 0 3) + 1 (1 0 - 1 3) = -13
        assert_eq!(Lu::factor(a_copy()).unwrap().determinant_sign(), -1.0);
        // the inverse, exactly: A A^{-1} = I
        let inverse = Lu::factor(a_copy()).unwrap().inverse();
        for (i, row) in a_copy().iter().enumerate() {
            for j in 0..3 {
                let entry = row
                    .iter()
                    .zip(&inverse)
                    .fold(r(0), |acc, (a, column)| acc + a * &column[j]);
                assert_eq!(entry, r(i64::from(i == j)));
            }
        }
        let singular = vec![vec![r(1), r(2)], vec![r(2), r(4)]];
        assert!(Lu::factor(singular).is_none());
    }

    /// In double-double (whose row operations are the written-out kernels), the solves and each
    /// column of the inverse are bit for bit the forward and back substitution written in
    /// `fx128`'s own operations.
    #[test]
    fn substitution_is_fx128_arithmetic_bit_for_bit() {
        use faer::fx128;
        let mut state = 0x2545f4914f6cdd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let n = 7;
        let a: Vec<Vec<fx128>> = (0..n)
            .map(|_| {
                (0..n)
                    .map(|_| qd::Quad(next(), 0.0) / qd::Quad(3.0, 0.0))
                    .collect()
            })
            .collect();
        let lu = Lu::factor(a).unwrap();
        let reference = |b: &[fx128]| -> Vec<fx128> {
            let mut y: Vec<fx128> = lu.permutation.iter().map(|&i| b[i]).collect();
            for r in 0..n {
                for c in 0..r {
                    y[r] = y[r] - lu.lu[r][c] * y[c];
                }
            }
            for r in (0..n).rev() {
                for c in r + 1..n {
                    y[r] = y[r] - lu.lu[r][c] * y[c];
                }
                y[r] /= lu.lu[r][r];
            }
            y
        };
        let bits = |x: &fx128| (x.0.to_bits(), x.1.to_bits());
        let inverse = lu.inverse();
        for j in 0..n {
            let mut unit = vec![fx128::ZERO; n];
            unit[j] = fx128::ONE;
            let expected = reference(&unit);
            for ((row, solved), e) in inverse.iter().zip(lu.solve(&unit)).zip(&expected) {
                assert_eq!(bits(&row[j]), bits(e));
                assert_eq!(bits(&solved), bits(e));
            }
        }
        let b: Vec<fx128> = (0..n).map(|_| qd::Quad(next(), 0.0)).collect();
        for (solved, e) in lu.solve(&b).iter().zip(reference(&b)) {
            assert_eq!(bits(solved), bits(&e));
        }
    }
}
