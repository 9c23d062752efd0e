//! The size of a DSMC run (particles, collisions, replicas, seed) and its rules, stated once:
//! [`DsmcSize::new`] and [`DsmcSize::check`] are what the command line, the Python module and
//! [`DsmcSetup::check`](super::DsmcSetup::check) call, so every entry point refuses the same
//! sizes with the same message.

use super::DsmcSetup;
use crate::error::{ParameterError, Result};
use crate::expansion::equations::State;
use crate::params::{Dimension, Restitution};

/// Fewest particles per replica.
pub const MIN_PARTICLES: usize = 16;
/// Most particles per replica.
pub const MAX_PARTICLES: usize = 50_000_000;
/// Fewest replicas: the error bars are those of the replica means.
pub const MIN_REPLICAS: usize = 2;
/// Most replicas.
pub const MAX_REPLICAS: usize = 64;
/// The replicas of a run unless told otherwise: error bars with 15 degrees of freedom (with 7,
/// the reported error itself scattered by a factor 2 from seed to seed).
pub const DEFAULT_REPLICAS: usize = 16;
/// Most collisions per particle (measured, and relaxation).
pub const MAX_COLLISIONS_PER_PARTICLE: usize = 10_000_000;

/// How large a DSMC run is: the same at every alpha of a study.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DsmcSize {
    /// Particles per replica, [`MIN_PARTICLES`]`..=`[`MAX_PARTICLES`].
    pub particles: usize,
    /// Collisions per particle in the measured stretch (after relaxation), `1..=`
    /// [`MAX_COLLISIONS_PER_PARTICLE`]: one snapshot each.
    pub collisions_per_particle: usize,
    /// Collisions per particle of relaxation before measuring, at most
    /// [`MAX_COLLISIONS_PER_PARTICLE`].
    pub relaxation: usize,
    /// Independent replicas (run in parallel), [`MIN_REPLICAS`]`..=`[`MAX_REPLICAS`]: the error
    /// bars are the standard errors of their means.
    pub replicas: usize,
    /// Seed: the same seed gives the same numbers on any number of threads.
    pub seed: u64,
}

impl DsmcSize {
    /// A size, checked ([`DsmcSize::check`]).
    ///
    /// # Errors
    /// A [`ParameterError`] naming the first count out of range.
    pub fn new(
        particles: usize,
        collisions_per_particle: usize,
        relaxation: usize,
        replicas: usize,
        seed: u64,
    ) -> std::result::Result<Self, ParameterError> {
        let size = DsmcSize {
            particles,
            collisions_per_particle,
            relaxation,
            replicas,
            seed,
        };
        size.check()?;
        Ok(size)
    }

    /// The rules of a size, one message each: the particles in
    /// [`MIN_PARTICLES`]`..=`[`MAX_PARTICLES`], the replicas in
    /// [`MIN_REPLICAS`]`..=`[`MAX_REPLICAS`] (so that every value has an error bar), each
    /// count of collisions at most [`MAX_COLLISIONS_PER_PARTICLE`], and at least one measured
    /// collision per particle.
    ///
    /// # Errors
    /// A [`ParameterError`] naming the first count out of range.
    pub fn check(&self) -> std::result::Result<(), ParameterError> {
        if self.particles < MIN_PARTICLES {
            return Err(ParameterError::new(
                "particles",
                format!("at least {MIN_PARTICLES} particles, got {}", self.particles),
            ));
        }
        if self.particles > MAX_PARTICLES {
            return Err(ParameterError::new(
                "particles",
                format!("at most {MAX_PARTICLES} particles per replica (about 1.6 GB in 3D)"),
            ));
        }
        if !(MIN_REPLICAS..=MAX_REPLICAS).contains(&self.replicas) {
            return Err(ParameterError::new(
                "replicas",
                format!(
                    "the replicas must number {MIN_REPLICAS}..={MAX_REPLICAS} (the error bars are the spread of their means), got {}",
                    self.replicas
                ),
            ));
        }
        for (parameter, what, count) in [
            (
                "collisions-per-particle",
                "measured",
                self.collisions_per_particle,
            ),
            ("relaxation", "of relaxation", self.relaxation),
        ] {
            if count > MAX_COLLISIONS_PER_PARTICLE {
                return Err(ParameterError::new(
                    parameter,
                    format!(
                        "at most {MAX_COLLISIONS_PER_PARTICLE} collisions per particle {what}, got {count}"
                    ),
                ));
            }
        }
        if self.collisions_per_particle == 0 {
            return Err(ParameterError::new(
                "collisions-per-particle",
                "at least 1 measured collision per particle (one snapshot each)",
            ));
        }
        Ok(())
    }

    /// The DSMC run of this size for `d`, `state` and `alpha`.
    pub fn setup(&self, dim: &Dimension, state: State, alpha: &Restitution) -> DsmcSetup {
        DsmcSetup {
            dim: dim.clone(),
            state,
            alpha: alpha.clone(),
            particles: self.particles,
            collisions_per_particle: self.collisions_per_particle,
            relaxation: self.relaxation,
            replicas: self.replicas,
            seed: self.seed,
        }
    }

    /// Refuse runs of this size at any of `alphas` before any work ([`DsmcSetup::check`]): a
    /// comparison solves the Sonine equations first, and its DSMC would fail only after them.
    ///
    /// # Errors
    /// As [`DsmcSetup::check`].
    pub fn check_at(&self, dim: &Dimension, state: State, alphas: &[Restitution]) -> Result<()> {
        alphas
            .iter()
            .try_for_each(|alpha| self.setup(dim, state, alpha).check())
    }
}
