//! `sonine`: the Sonine-polynomial expansion of the homogeneous Enskog–Boltzmann equation for
//! inelastic hard spheres and disks (van Noije & Ernst, Granular Matter 1, 1998), to high
//! truncation order, in any dimension, with the provenance of every number.
//!
//! The pieces, in the order of the paper:
//! - [`basis`]: Sonine polynomials `S_p`, norms, Gaussian moments (`eq:expansion`, `eq:mom`);
//! - [`collision`]: the exact collision-moment tensor `M_p[k][l]` (`eq:mu`, `eq:muapp`);
//!   [`method`], [`quadrature`], [`montecarlo`]: the other two builders of it;
//! - [`equations`]: the moment equations of the cooling (`eq:mu2`) and heated (`eq:rec1`) states;
//! - [`solve`]: the linear scheme (exact) and the nonlinear scheme (Newton + continuation in
//!   `f64`, refined in double-double or any wider binary width), with the digits each result
//!   carries; [`roots`]: all real roots;
//!   [`fold`], [`folds`]: where the cooling branch ends, located exactly;
//! - [`paper`]: the paper's closed forms and stated numbers (`eq:a2`, `eq:a2h`, Goldshtein–Shapiro);
//! - [`derived`], [`distribution`]: physical quantities, the truncated `f` and its tail;
//! - [`convergence`], [`stability`]: error against run time, truncation order, stiff cases;
//! - [`dsmc`], [`compare`]: Direct Simulation Monte Carlo, and the comparison with it;
//! - [`tail`], [`beyond`]: beyond the Sonine series, a basis whose weight carries the
//!   high-energy tail (converges at every alpha), and its comparison with DSMC;
//! - `report` (feature `report`): CSV rows, tables and figures of `tables/`.
//!
//! Layers, from the bottom (each imports only from its own layer and those below; no import
//! cycle between modules — `tests/layers.rs` reads every `crate::` path and checks both):
//! numbers (`error`, `real`, `scaled`, `poly`, `params`, `format`, `wide`, `dense`); the
//! expansion (`basis`, `method`, `collision`, `integrand`, `quadrature`, `montecarlo`,
//! `equations`, `derived`); solving (`solve`, `fold`, `folds`, `roots`, `stability`); studies
//! (`convergence`, `paper`, `dsmc`, `tail`, `cumulants`, `compare`, `distribution`, `beyond`);
//! output (`report`, `request`). The command line (`src/bin/sonine/`, feature `cli`) sits on
//! top: one module per command, each parsing its flags and calling the library.
//!
//! In three lines (d = 3, cooling state, order 6, every nonlinear term, alpha = 0.5):
//!
//! ```
//! use sonine::prelude::*;
//! let s = Expansion::new(3, State::Cooling, 6)?.with_scheme(Scheme::Nonlinear).solve_at(0.5)?;
//! let a = s.coefficients().unwrap(); // a_2 .. a_6
//! assert_eq!(s.status(), &Status::Converged);
//! assert!((a[0] - 0.048392767355633).abs() < 1e-14 && s.digits().unwrap() >= 12.0);
//! # Ok::<(), sonine::SonineError>(())
//! ```
//!
//! The tail-adapted basis in three lines (d = 3, cooling state, alpha = 0, degree 12):
//!
//! ```
//! use sonine::{Dimension, Restitution, equations::State, tail::TailExpansion};
//! let s = TailExpansion::new(&Dimension::integer(3)?, State::Cooling, 12)?
//!     .solve_at(&Restitution::parse("0")?)?;
//! let a = s.coefficients().unwrap(); // a_2 .. a_6 of the computed f
//! assert!((a[0] - 0.1627).abs() < 5e-4); // DSMC: 0.16292 ± 0.00027
//! # Ok::<(), sonine::SonineError>(())
//! ```
//!
//! ```
//! use sonine::equations::{Scheme, State};
//! use sonine::method::Method;
//! use sonine::solve::{Expansion, Precision};
//! use sonine::{Dimension, Restitution, Truncation};
//!
//! let expansion = Expansion::new(Dimension::integer(3)?, State::Cooling, 2)?
//!     .with_scheme(Scheme::Linear)
//!     .with_method(Method::Exact)
//!     .with_precision(Precision::Double)?;
//! let rows = expansion.solve(&Restitution::parse_list("0,0.5")?)?;
//! // eq:a2 exactly: a_2(alpha = 0) = 16/81 in three dimensions
//! let a2 = &rows[0].exact.as_ref().unwrap()[0];
//! assert_eq!(*a2, sonine::paper::a2(State::Cooling, expansion.dim(), &rows[0].alpha));
//! assert_eq!(a2.to_string(), "16/81");
//! # Ok::<(), sonine::SonineError>(())
//! ```

pub mod basis;
pub mod beyond;
pub mod collision;
pub mod compare;
pub mod convergence;
pub mod cumulants;
mod dense;
pub mod derived;
pub mod distribution;
pub mod dsmc;
pub mod equations;
pub mod error;
pub mod fold;
pub mod folds;
mod format;
pub mod integrand;
pub mod method;
pub mod montecarlo;
pub mod paper;
pub mod params;
pub mod poly;
pub mod quadrature;
pub mod real;
#[cfg(feature = "report")]
pub mod report;
pub mod request;
pub mod roots;
mod scaled;
pub mod solve;
pub mod stability;
pub mod tail;
mod wide;

pub use error::{Result, SonineError};

/// The types a solve needs: `use sonine::prelude::*;`.
pub mod prelude {
    pub use crate::equations::{Scheme, State};
    pub use crate::error::{Result, SonineError};
    pub use crate::method::Method;
    pub use crate::params::{Dimension, Restitution, Truncation};
    pub use crate::solve::{Expansion, Precision, Solution, Status};
}
pub use params::{Dimension, Restitution, Truncation};
