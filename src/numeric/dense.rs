//! Dense Gaussian elimination in any [`Scalar`]: exactly in rationals, in double-double or in
//! [`crate::numeric::wide::Wide`] floats. Written here because faer's LU needs its SIMD kernels, which
//! panic for non-native types beyond small sizes, and the systems (at most a few hundred
//! unknowns) are small enough for a plain elimination.

use crate::numeric::poly::Scalar;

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
            for row in a.iter_mut().skip(col + 1) {
                if row[col] == T::zero() {
                    continue;
                }
                let factor = row[col].clone() / pivot_row[col].clone();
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
        let n = b.len();
        let mut y: Vec<T> = self.permutation.iter().map(|&i| b[i].clone()).collect();
        for r in 0..n {
            for c in 0..r {
                y[r] = y[r].clone() - self.lu[r][c].clone() * y[c].clone();
            }
        }
        for r in (0..n).rev() {
            for c in r + 1..n {
                y[r] = y[r].clone() - self.lu[r][c].clone() * y[c].clone();
            }
            y[r] = y[r].clone() / self.lu[r][r].clone();
        }
        y
    }

    /// The rows of `A^{-1}`: the solves of the unit vectors side by side (row `r` of every
    /// right-hand side updated by one row operation), each column the same, value for value,
    /// as [`Lu::solve`] of its unit vector.
    pub(crate) fn inverse(&self) -> Vec<Vec<T>> {
        let n = self.lu.len();
        let one = T::from_rational(&dashu::rational::RBig::ONE);
        let mut y: Vec<Vec<T>> = self
            .permutation
            .iter()
            .map(|&i| {
                (0..n)
                    .map(|j| if i == j { one.clone() } else { T::zero() })
                    .collect()
            })
            .collect();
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
            let pivot = &self.lu[r][r];
            for v in yr.iter_mut() {
                *v = v.clone() / pivot.clone();
            }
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
        let singular = vec![vec![r(1), r(2)], vec![r(2), r(4)]];
        let lu = Lu::factor(a_copy()).unwrap();
        let inverse = lu.inverse();
        for j in 0..3 {
            let mut unit = vec![r(0); 3];
            unit[j] = r(1);
            let column: Vec<RBig> = inverse.iter().map(|row| row[j].clone()).collect();
            assert_eq!(column, lu.solve(&unit));
        }
        assert!(Lu::factor(singular).is_none());
    }

    /// In double-double (whose row operations are the written-out kernels), each column of the
    /// inverse is bit for bit the solve of its unit vector.
    #[test]
    fn inverse_columns_are_the_solves_bit_for_bit() {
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
        let inverse = lu.inverse();
        for j in 0..n {
            let mut unit = vec![fx128::ZERO; n];
            unit[j] = fx128::ONE;
            for (row, value) in inverse.iter().zip(lu.solve(&unit)) {
                assert_eq!(
                    (row[j].0.to_bits(), row[j].1.to_bits()),
                    (value.0.to_bits(), value.1.to_bits())
                );
            }
        }
    }
}
