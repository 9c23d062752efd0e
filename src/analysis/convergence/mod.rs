//! Convergence reports: error against run time for the three methods, and the change of the
//! solution with truncation order.
//!
//! Errors are measured against the exact method:
//! - `tensor_error`: `max_{q,k,l} |M_{2q}[k][l] - exact| / max_{k,l} |exact M_{2q}[k][l]|` over
//!   the entries the scheme needs (each `p = 2q` normalized by its largest entry, since single
//!   entries can vanish);
//! - `tensor_stderr`: the same normalization of the Monte Carlo standard errors;
//! - `a{p}_error`: `|a_p - a_p^exact| / |a_p^exact|` of the solved coefficients (same scheme).

mod method_study;
mod order_study;
mod study;

pub use method_study::{MethodPoint, MethodStudy, SLOPE_MIN_SAMPLES, default_settings};
pub use order_study::{OrderStudy, STUDY_COEFFICIENTS};
pub use study::{Over, Study, StudyPlan};
