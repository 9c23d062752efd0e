//! Rising factorials `(x)_n` and factorials `n!`, exactly.

use dashu::rational::RBig;

/// Rising factorial `(x)_n = x (x+1) ... (x+n-1)`.
pub(crate) fn pochhammer(x: &RBig, n: usize) -> RBig {
    (0..n).fold(RBig::ONE, |acc, j| acc * (x + RBig::from(j)))
}

/// `n!` as a rational.
pub(crate) fn factorial(n: usize) -> RBig {
    (1..=n).fold(RBig::ONE, |acc, j| acc * RBig::from(j))
}
