//! `sonine`: the Sonine-polynomial expansion of the homogeneous Enskog–Boltzmann equation for
//! inelastic hard spheres and disks (van Noije & Ernst, Granular Matter 1, 1998), to high
//! truncation order, in any dimension, with the provenance of every number.
//!
//! The pieces, in the order of the paper:
//! - [`basis`]: Sonine polynomials `S_p`, norms, Gaussian moments (`eq:expansion`, `eq:mom`);
//! - [`collision`]: the exact collision-moment tensor `M_p[k][l]` (`eq:mu`, `eq:muapp`);
//! - [`equations`]: the moment equations of the cooling (`eq:mu2`) and heated (`eq:rec1`) states;
//! - [`solve`]: the linear scheme (exact) and the nonlinear scheme (Newton + continuation);
//! - [`paper`]: the paper's closed forms (`eq:a2`, `eq:a2h`, Goldshtein–Shapiro);
//! - [`report`]: CSV rows and the tables of `tables/`.

pub mod basis;
pub mod collision;
pub mod derived;
pub mod equations;
pub mod error;
pub mod paper;
pub mod params;
pub mod poly;
pub mod report;
mod scaled;
pub mod solve;

pub use error::{Result, SonineError};
pub use params::{Dimension, Restitution, Truncation};
