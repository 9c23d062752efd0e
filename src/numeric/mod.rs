//! The numbers under everything, with no physics in them: the floating-point types
//! (`real`: `f64`, double-double; `wide`: any binary width), exact arithmetic (`arithmetic`:
//! the operations of the exact build, in `modular`: `Z[1/(2m)]` modulo word primes and back by
//! the Chinese remainder theorem, or on `bound`: majorants with their denominators;
//! `pochhammer`: rising factorials), polynomials in alpha ([`poly`]) and
//! their Horner evaluation (`horner`: in double-double, and in triple-double for the exact
//! rounding to double-double of `triple_double`), dense
//! elimination in any of them (`dense`, its double-double loops in `double_double`), Gauss rules accurate in the tails (`gauss`) and how
//! a computed number is printed (`format`).

pub(crate) mod arithmetic;
pub(crate) mod bound;
pub(crate) mod dense;
pub(crate) mod double_double;
pub(crate) mod format;
pub(crate) mod gauss;
pub(crate) mod horner;
pub(crate) mod modular;
pub(crate) mod pochhammer;
pub mod poly;
pub(crate) mod real;
pub(crate) mod triple_double;
pub(crate) mod wide;
