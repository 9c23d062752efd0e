//! Studies built on the solver: error against run time and against truncation order
//! ([`convergence`]), the cumulant tables ([`cumulants`]), stiff and extreme cases
//! ([`stability`]), where the cooling branch ends ([`folds`]), the paper's stated numbers
//! ([`paper`]), the comparison with DSMC ([`compare`]), the distribution and its tail
//! ([`distribution`]), and the tail basis measured against DSMC ([`beyond`]).

pub mod beyond;
pub mod compare;
pub mod convergence;
pub mod cumulants;
pub mod distribution;
pub mod folds;
pub mod paper;
pub mod stability;
