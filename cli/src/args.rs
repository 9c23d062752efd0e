//! The flags that several commands share, each spelled once with its range and help: the
//! problem (`--dim`, `--state`), how the collision moments are built, the trial space, and the
//! size of a DSMC run.

use sonine::Dimension;
use sonine::dsmc::DsmcSize;
use sonine::expansion::equations::State;
use sonine::tail::TailExpansion;

/// The problem: the dimension and the state.
#[derive(clap::Args)]
pub(crate) struct ProblemArgs {
    /// Spatial dimension d >= 1, at most 300: an integer, decimal or fraction (2, 3, 2.5, 5/2);
    /// the DSMC takes a whole number 1..16.
    #[arg(long, value_name = "D", allow_hyphen_values = true)]
    pub(crate) dim: String,
    /// hcs (the homogeneous cooling state; also spelled cooling) or heated (the white-noise
    /// thermostat).
    #[arg(long, value_name = "STATE")]
    pub(crate) state: String,
}

impl ProblemArgs {
    /// The dimension and the state, parsed.
    pub(crate) fn parse(&self) -> sonine::Result<(Dimension, State)> {
        Ok((Dimension::parse(&self.dim)?, self.state.parse::<State>()?))
    }
}

/// The size of a DSMC run. The particles and the collisions per particle have a default per
/// command (`dsmc` is a quick run, `compare` a longer one).
#[derive(clap::Args)]
pub(crate) struct DsmcSizeArgs {
    /// DSMC particles per replica, 16..=50000000 [default: 5000 for dsmc, 10000 for compare].
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub(crate) particles: Option<String>,
    /// DSMC collisions per particle measured after the relaxation, per replica, 1..=10000000
    /// (one snapshot each) [default: 200 for dsmc, 250 for compare].
    #[arg(long, value_name = "C", allow_hyphen_values = true)]
    pub(crate) collisions_per_particle: Option<String>,
    /// DSMC independent replicas, run in parallel on every core, 2..=64; the error bars are
    /// the larger of the standard errors of their means and of 10 batch means per replica.
    #[arg(
        long,
        value_name = "R",
        default_value = "16",
        allow_hyphen_values = true
    )]
    pub(crate) replicas: String,
    /// DSMC seed (same seed, same output, on any number of threads).
    #[arg(
        long,
        value_name = "S",
        default_value = "1",
        allow_hyphen_values = true
    )]
    pub(crate) seed: String,
}

impl DsmcSizeArgs {
    /// The size, with the command's defaults for the counts not given and its relaxation.
    pub(crate) fn size(
        &self,
        default_particles: &str,
        default_collisions: &str,
        relaxation: &str,
    ) -> sonine::Result<DsmcSize> {
        sonine::request::dsmc_size(
            self.particles.as_deref().unwrap_or(default_particles),
            self.collisions_per_particle
                .as_deref()
                .unwrap_or(default_collisions),
            relaxation,
            &self.replicas,
            &self.seed,
        )
    }
}

/// How the collision moments are built.
#[derive(clap::Args)]
pub(crate) struct MethodArgs {
    /// exact (rational polynomials in alpha; the reference), quadrature (Gauss rules, exact to
    /// rounding from --nodes 3N+1) or montecarlo (seeded sampling, with standard errors).
    #[arg(long, value_name = "METHOD", default_value = "exact")]
    pub(crate) method: String,
    /// Quadrature: nodes per one-dimensional rule [default: 3N+1, where it is exact].
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub(crate) nodes: Option<String>,
    /// Monte Carlo: number of samples, 4096..2^27 [default: 100000].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub(crate) samples: Option<String>,
    /// Monte Carlo: seed (same seed, same numbers, on any number of threads) [default: 1].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub(crate) seed: Option<String>,
}

/// Which trial space.
#[derive(clap::Args)]
pub(crate) struct BasisArgs {
    /// sonine (phi times Sonine polynomials, the paper's expansion) or tail (a weight that
    /// carries the high-energy tail, exp(-k c) cooling, exp(-k c^(3/2)) heated: converges at
    /// every alpha; --order is then the polynomial degree K in c^2, 2..40, and the scheme
    /// nonlinear).
    #[arg(long, value_name = "BASIS", default_value = "sonine")]
    pub(crate) basis: String,
    /// Tail basis: the scale k of the weight's tail, a finite number >= 0.01 [default: 1.5 A at each
    /// alpha, A the tail coefficient of the paper's N = 2 solution].
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub(crate) tail_scale: Option<String>,
}

impl BasisArgs {
    /// `Some(expansion)` for `--basis tail`, `None` for `sonine`.
    pub(crate) fn tail(
        &self,
        dim: &Dimension,
        state: State,
        order: &str,
    ) -> sonine::Result<Option<TailExpansion>> {
        sonine::request::tail_basis(&self.basis, self.tail_scale.as_deref(), dim, state, order)
    }
}
