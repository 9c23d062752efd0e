//! How the collision moments are built, at given `d`, alpha, order and scope: exactly (the
//! tensor of [`crate::expansion::collision`], evaluated at alpha), by Gauss quadrature
//! ([`quadrature`]) or by Monte Carlo ([`montecarlo`]), chosen by a [`Method`]; both
//! approximate builders integrate the same integrand of the collision frame (`integrand`).

pub(crate) mod integrand;
pub mod montecarlo;
pub mod quadrature;

use crate::error::Result;
use crate::expansion::collision::{CollisionMoments, CollisionTensor, Scope};
use crate::params::{Dimension, Restitution, Truncation};
use montecarlo::MonteCarloMoments;
pub use quadrature::MAX_NODES;
use std::fmt;

/// A builder of the collision-moment tensor `M_p[k][l]` at given `d`, alpha, order and scope.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Method {
    /// Exact rational polynomials in alpha ([`crate::expansion::collision::CollisionTensor`]); the
    /// reference every other method is measured against.
    Exact,
    /// Gauss quadrature with `nodes` nodes per rule ([`crate::method::quadrature`]); exact to rounding
    /// from `nodes = 3N + 1`.
    Quadrature {
        /// Nodes per one-dimensional rule.
        nodes: usize,
    },
    /// Monte Carlo with `samples` samples from `seed` ([`crate::method::montecarlo`]).
    MonteCarlo {
        /// Number of samples.
        samples: u64,
        /// Seed.
        seed: u64,
    },
}

impl Method {
    /// The CLI name: `exact`, `quadrature` or `montecarlo`.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Exact => "exact",
            Method::Quadrature { .. } => "quadrature",
            Method::MonteCarlo { .. } => "montecarlo",
        }
    }

    /// The numerical setting, for provenance: `nodes=K`, `samples=M;seed=S` (empty for exact).
    pub fn setting(&self) -> String {
        match self {
            Method::Exact => String::new(),
            Method::Quadrature { nodes } => format!("nodes={nodes}"),
            Method::MonteCarlo { samples, seed } => format!("samples={samples};seed={seed}"),
        }
    }

    /// Refuse a setting the builder cannot run: outside `1..=MAX_NODES` nodes per rule, or
    /// `2..=MAX_SAMPLES` samples ([`montecarlo::check_samples`]).
    ///
    /// # Errors
    ///
    /// [`crate::SonineError::InvalidParameter`] naming `nodes` or `samples`.
    pub fn check(&self) -> Result<()> {
        match *self {
            Method::Exact => Ok(()),
            Method::Quadrature { nodes } => quadrature::check_nodes(nodes),
            Method::MonteCarlo { samples, .. } => montecarlo::check_samples(samples),
        }
    }

    /// [`Method::check`], and for Monte Carlo the samples a solve's jackknife errors need
    /// ([`montecarlo::check_jackknife`]).
    ///
    /// # Errors
    ///
    /// [`crate::SonineError::InvalidParameter`] naming `nodes` or `samples`.
    pub fn check_solvable(&self) -> Result<()> {
        match *self {
            Method::MonteCarlo { samples, .. } => montecarlo::check_jackknife(samples),
            _ => self.check(),
        }
    }

    /// The collision moments at `alpha` by this method: the exact tensor built and evaluated
    /// (rounded to `f64`), Gauss quadrature, or Monte Carlo with its standard errors. The one
    /// dispatch every solve and study builds its moments through.
    ///
    /// # Errors
    ///
    /// As [`Method::check`].
    pub fn moments(
        &self,
        dim: &Dimension,
        truncation: Truncation,
        scope: Scope,
        alpha: &Restitution,
    ) -> Result<BuiltMoments> {
        Ok(match *self {
            Method::Exact => {
                BuiltMoments::Exact(CollisionTensor::build(dim, truncation, scope).at::<f64>(alpha))
            }
            Method::Quadrature { nodes } => {
                BuiltMoments::Quadrature(quadrature::moments(dim, truncation, scope, alpha, nodes)?)
            }
            Method::MonteCarlo { samples, seed } => BuiltMoments::MonteCarlo(montecarlo::moments(
                dim, truncation, scope, alpha, samples, seed,
            )?),
        })
    }

    /// Nodes per rule at which quadrature is exact for order `N`: `3N + 1`.
    pub fn exact_nodes(truncation: Truncation) -> usize {
        3 * truncation.order() + 1
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The collision moments at one alpha, as [`Method::moments`] built them.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum BuiltMoments {
    /// The exact tensor evaluated at alpha (rounded to `f64`).
    Exact(CollisionMoments<f64>),
    /// By Gauss quadrature.
    Quadrature(CollisionMoments<f64>),
    /// By Monte Carlo, with standard errors and jackknife replicas.
    MonteCarlo(MonteCarloMoments),
}

impl BuiltMoments {
    /// The moments (the Monte Carlo mean).
    pub fn mean(&self) -> &CollisionMoments<f64> {
        match self {
            BuiltMoments::Exact(m) | BuiltMoments::Quadrature(m) => m,
            BuiltMoments::MonteCarlo(mc) => &mc.mean,
        }
    }

    /// The standard error of every entry (Monte Carlo only).
    pub fn stderr(&self) -> Option<&CollisionMoments<f64>> {
        match self {
            BuiltMoments::MonteCarlo(mc) => Some(&mc.stderr),
            _ => None,
        }
    }
}
