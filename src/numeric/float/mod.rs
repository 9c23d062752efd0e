//! Floating-point types beyond `f64` and their loops: double-double (`real`, with its written-out
//! operations in `double_double`), triple-double for exact roundings (`triple_double`), any
//! binary width (`wide`), and how a computed number is printed (`format`).

pub(crate) mod double_double;
pub(crate) mod format;
pub(crate) mod real;
pub(crate) mod triple_double;
pub(crate) mod wide;
