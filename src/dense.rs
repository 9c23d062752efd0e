//! Dense Gaussian elimination in any [`Scalar`]: exactly in rationals, in double-double or in
//! [`crate::wide::Wide`] floats. Written here because faer's LU needs its SIMD kernels, which
//! panic for non-native types beyond small sizes, and the systems (at most a few hundred
//! unknowns) are small enough for a plain elimination.

use crate::poly::Scalar;

/// `P A = L U` by partial pivoting (largest magnitude), `L` unit lower triangular, stored in
/// one matrix.
pub(crate) struct Lu<T> {
    lu: Vec<Vec<T>>,
    /// Row `i` of `P A` is row `permutation[i]` of `A`.
    permutation: Vec<usize>,
}

impl<T: Scalar> Lu<T> {
    /// The factorization of the square matrix `a`; `None` if it is singular.
    pub(crate) fn factor(mut a: Vec<Vec<T>>) -> Option<Self> {
        let n = a.len();
        let mut permutation: Vec<usize> = (0..n).collect();
        for col in 0..n {
            let pivot = (col..n)
                .filter(|&r| a[r][col] != T::zero())
                .max_by(|&r, &s| a[r][col].magnitude().total_cmp(&a[s][col].magnitude()))?;
            a.swap(col, pivot);
            permutation.swap(col, pivot);
            let pivot_row = a[col].clone();
            for row in a.iter_mut().skip(col + 1) {
                if row[col] == T::zero() {
                    continue;
                }
                let factor = row[col].clone() / pivot_row[col].clone();
                for (x, p) in row.iter_mut().zip(&pivot_row).skip(col + 1) {
                    *x = x.clone() - factor.clone() * p.clone();
                }
                row[col] = factor;
            }
        }
        Some(Lu { lu: a, permutation })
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
        let a = vec![
            vec![r(0), r(2), r(1)],
            vec![r(1), r(1), r(0)],
            vec![r(3), r(0), r(5)],
        ];
        let x = vec![r(1), r(-2), r(3)];
        let b: Vec<RBig> = a
            .iter()
            .map(|row| row.iter().zip(&x).fold(r(0), |acc, (p, q)| acc + p * q))
            .collect();
        assert_eq!(solve_dense(a, b), Some(x));
        let singular = vec![vec![r(1), r(2)], vec![r(2), r(4)]];
        assert!(Lu::factor(singular).is_none());
    }
}
