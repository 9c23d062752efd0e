//! The operations of the exact build, carried out in any [`Arithmetic`]: the integers modulo a
//! word prime ([`super::modular`]) or majorants that carry each value's denominator
//! ([`super::bound`]).
//!
//! Every Gaussian average of the collision tensor lies in `Z[1/b]` (`b = 2m` for `d = n/m`),
//! and the build only adds and multiplies them. So the same recursion, run once on bounds and
//! once per prime `p` (with `1/b` the inverse of `b` modulo `p`), gives each final coefficient
//! `x` a denominator `b^E` and a magnitude bound `|x b^E| <= B`, and `x b^E` modulo enough
//! primes that their product exceeds `2B`: the exact integer by the Chinese remainder theorem.
//! Word arithmetic replaces the big-integer products, their allocations and their exponent
//! alignment (the big-integer build spent half its time allocating and copying).

use dashu::integer::IBig;
use dashu::rational::RBig;

/// A commutative ring (or a majorant of one) holding the images of `Z[1/b]`.
pub(crate) trait Arithmetic: Sync {
    /// An element.
    type Elem: Copy + Send + Sync + std::fmt::Debug;

    /// A sum of products being formed: the arithmetic may keep it unreduced and reduce it once,
    /// in [`Arithmetic::sum_value`].
    type Sum: Copy;

    /// The image of a rational whose denominator divides a power of the base `b`.
    fn rational(&self, x: &RBig) -> Self::Elem;

    /// The image of an integer.
    fn integer(&self, n: &IBig) -> Self::Elem;

    /// Zero.
    fn zero(&self) -> Self::Elem;

    /// `a + b`.
    fn add(&self, a: Self::Elem, b: Self::Elem) -> Self::Elem;

    /// `a b`.
    fn mul(&self, a: Self::Elem, b: Self::Elem) -> Self::Elem;

    /// `-a`.
    fn neg(&self, a: Self::Elem) -> Self::Elem;

    /// The empty sum of products.
    fn empty_sum(&self) -> Self::Sum;

    /// `sum += a b`.
    fn add_product(&self, sum: &mut Self::Sum, a: Self::Elem, b: Self::Elem);

    /// The element a sum of products stands for.
    fn sum_value(&self, sum: Self::Sum) -> Self::Elem;

    /// `acc + a b`.
    fn mul_add(&self, acc: Self::Elem, a: Self::Elem, b: Self::Elem) -> Self::Elem {
        self.add(acc, self.mul(a, b))
    }

    /// `sum_t x_t y_t`.
    fn dot(&self, pairs: impl Iterator<Item = (Self::Elem, Self::Elem)>) -> Self::Elem {
        let mut sum = self.empty_sum();
        for (x, y) in pairs {
            self.add_product(&mut sum, x, y);
        }
        self.sum_value(sum)
    }

    /// `sum_t c_t p_t` for polynomials `p_t` in alpha (coefficients in increasing powers), as
    /// long as the longest.
    fn combination<'p>(
        &self,
        terms: impl IntoIterator<Item = (Self::Elem, &'p [Self::Elem])>,
    ) -> Vec<Self::Elem>
    where
        Self::Elem: 'p,
    {
        let mut sums = Vec::new();
        for (c, p) in terms {
            if sums.len() < p.len() {
                sums.resize(p.len(), self.empty_sum());
            }
            for (sum, &x) in sums.iter_mut().zip(p) {
                self.add_product(sum, c, x);
            }
        }
        sums.into_iter().map(|sum| self.sum_value(sum)).collect()
    }
}
