//! How the collision moments are built, at given `d`, alpha, order and scope: exactly (the
//! tensor of [`crate::expansion::collision`], evaluated at alpha), by Gauss quadrature
//! ([`quadrature`]) or by Monte Carlo ([`montecarlo`]), chosen by a [`Method`]; both
//! approximate builders integrate the same integrand of the collision frame ([`integrand`]).

pub mod integrand;
pub mod montecarlo;
pub mod quadrature;

use crate::params::Truncation;
use std::fmt;

/// Most quadrature nodes per rule (exact from `3N + 1`, so 121 at the largest order).
pub const MAX_NODES: usize = 200;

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
