//! Direct Simulation Monte Carlo of the spatially homogeneous Enskog–Boltzmann equation for
//! inelastic hard spheres: the ground truth the Sonine truncations are checked against.
//!
//! Units: `chi n sigma^(d-1) = 1`. Pair `(i, j)` collides with direction `s` (in `ds` on the
//! unit sphere) at rate `(1/N) (g.s)_+`, so a particle collides at rate
//! `E_{v2} ∫' (g.s) ds` as in `eq:boltz`. Majorant thinning with the exact bound
//! `|g_ab| <= |v_a| + |v_b|` (no bias): trial pairs are drawn with probability
//! `∝ |v_a| + |v_b|`, collide with probability `|g| / (|v_a| + |v_b|)`, and the direction is then
//! drawn from its law `∝ (ĝ.s)_+` directly; each trial advances the time by
//! `N / (beta_1 (N - 1) sum_i |v_i|)`, `beta_1 = ∫ (ĝ.s)_+ ds`. An accepted collision is
//! `eq:collr`. The gas is generic over the dimension (a const parameter, 1 to 16),
//! so every loop over components is unrolled.
//!
//! - cooling state: velocities are rescaled to `<v^2> = d/2` every `N/2` collisions (and the
//!   mean removed every 8 of them) — the scaled distribution is what is
//!   measured;
//! - heated state: [`kicks_per_sweep`] times per `N/2` collisions each velocity gets a Gaussian
//!   kick of variance `xi_0^2 Δt` per component (`eq:fp`), then the total momentum is removed;
//!   measurements average the values just before and just after the last kick of a sweep
//!   (the time average of the sawtooth).
//!
//! Measured after a relaxation stretch, on snapshots every `N/2` collisions (one collision per
//! particle): `a_k = <S_k(c^2)> / N_k` for `k = 2, 3, 4` with `c` scaled to `<c^2> = d/2` (the
//! definition of the Sonine coefficients: `S_k` expanded in powers, it is a sum of the moments
//! `<c^{2j}>`, `j <= k`, i.e. of the 4th, 6th and 8th moments and below); the cooling
//! rate `mu_2 = -(d<v^2>/dt)_coll / v_0^3` from the energy each collision removes, as
//! `gamma_ratio = mu_2 / (K_d eps / 2)`; the histogram of `c`. Error bars: snapshots are averaged
//! in blocks of [`BLOCK`] snapshots (long against the correlation time, about one collision per
//! particle), and the standard error is that of the block means over all blocks of all
//! replicas. Replicas run in parallel (rayon), each from its own Xoshiro256++ stream of the seed
//! (`jump`), and are combined in order: the same seed gives the same numbers on any number of
//! threads.

mod gas;
mod histogram;
mod lookahead;
mod memory;
mod size;

use crate::error::{Result, SonineError};
use crate::expansion::derived::{beta_1, collision_prefactor};
use crate::expansion::equations::State;
use crate::params::{Dimension, Restitution};
use gas::{Gas, SonineMoments};
use lookahead::Lookahead;
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
pub use size::{DsmcSize, MAX_COLLISIONS_PER_PARTICLE, MAX_PARTICLES, MAX_REPLICAS, MIN_PARTICLES};

/// Snapshots per block of the block average.
pub const BLOCK: usize = 20;
/// Histogram bins of `c` on `[0, HISTOGRAM_MAX)`.
pub const HISTOGRAM_BINS: usize = 60;
/// Collisions per particle, times `1 - alpha^2`, that the heated state relaxes at least
/// ([`DsmcSetup::effective_relaxation`]).
pub const HEATED_RELAXATION: f64 = 20.0;
/// The size of the particle records from which the collisions' random stream prefetches the
/// candidates ([`lookahead`]): beyond the last-level cache, where the reads wait on memory.
/// Measured on this machine (16 MiB L3, d = 3, 32-byte records; `sonine dsmc --state hcs
/// --replicas 1`): with the prefetch, 10^6 particles 0.60 of the time without, 5 × 10^5 (16 MB)
/// 0.67, 2 × 10^5 (6.4 MB) 1.04, 10^5 1.04.
const PREFETCH_BYTES: usize = 8 << 20;

/// Upper end of the histogram of `c`.
pub const HISTOGRAM_MAX: f64 = 6.0;

/// White-noise kicks per sweep of `N/2` collisions in the heated state: `1 + 16 eps`, rounded
/// (17 at alpha = 0, 1 at alpha = 1), so that the temperature changes by about 2% at most
/// between kicks. Measured at alpha = 0.1, d = 3 (2 replicas × 20 000 particles × 1000
/// collisions per particle, seed 1 unless stated; the converged Sonine value is 0.062113):
///
/// | kicks per sweep | `a_2`                                   | `<v^2>` |
/// |-----------------|-----------------------------------------|---------|
/// | 1               | 0.06360 ± 0.00019                       | 1.7085  |
/// | 4               | 0.06220 ± 0.00020                       | 1.6905  |
/// | 8               | 0.06209 ± 0.00020, 0.06191 (seeds 2, 3) | 1.6892  |
/// | 16              | 0.06222, 0.06208, 0.06223 (seeds 1–3)   | 1.6883  |
/// | 60              | 0.06175 ± 0.00021                       | 1.6889  |
///
/// One kick per sweep is biased by 8σ (the temperature sawtooth); from 4 kicks on the
/// results agree with each other and with the Sonine value within their errors.
pub fn kicks_per_sweep(alpha: &Restitution) -> usize {
    let eps = 1.0 - alpha.to_f64().powi(2);
    (1.0 + 16.0 * eps).round() as usize
}

/// What to simulate.
#[derive(Clone, Debug)]
pub struct DsmcSetup {
    /// Dimension (a whole number).
    pub dim: Dimension,
    /// Cooling or heated.
    pub state: State,
    /// Coefficient of restitution.
    pub alpha: Restitution,
    /// Particles per replica.
    pub particles: usize,
    /// Collisions per particle in the measured stretch (after relaxation).
    pub collisions_per_particle: usize,
    /// Collisions per particle of relaxation before measuring.
    pub relaxation: usize,
    /// Independent replicas (run in parallel).
    pub replicas: usize,
    /// Seed.
    pub seed: u64,
}

/// A measured value with its standard error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Mean.
    pub value: f64,
    /// Standard error.
    pub error: f64,
}

/// What a run measures.
#[derive(Clone, Debug)]
pub struct DsmcResult {
    /// The setup.
    pub setup: DsmcSetup,
    /// `a_2, a_3, a_4`.
    pub a: [Estimate; 3],
    /// `gamma_ratio = mu_2 / mu_2(Maxwellian)` (`None` at alpha = 1).
    pub gamma_ratio: Option<Estimate>,
    /// Heated: the stationary `<v^2>` at white-noise strength `xi_0^2 = 1` (`None` for HCS and
    /// at alpha = 1, where the heated gas has no stationary temperature).
    pub mean_square_speed: Option<Estimate>,
    /// Histogram of the scaled speed `c` (normalized counts per bin).
    pub histogram: Vec<f64>,
    /// Accepted collisions, all replicas.
    pub collisions: u64,
    /// Wall time, seconds.
    pub seconds: f64,
}

/// Block means of one replica.
struct ReplicaBlocks {
    a: Vec<[f64; 3]>,
    mu2: Vec<f64>,
    v2: Vec<f64>,
    histogram: Vec<f64>,
    collisions: u64,
}

impl DsmcSetup {
    /// Refuse a setup out of range, before any work (as [`DsmcSetup::run`] would).
    ///
    /// # Errors
    /// [`SonineError::InvalidParameter`] naming the parameter: the dimension, particles,
    /// replicas or collisions out of range.
    pub fn check(&self) -> Result<()> {
        self.checked_dimension().map(|_| ())
    }

    /// The whole dimension `d` of a setup in range.
    fn checked_dimension(&self) -> Result<usize> {
        let d = self.dim.to_f64();
        if d.fract() != 0.0 || d > 16.0 {
            return Err(SonineError::invalid(
                "dim",
                "DSMC needs a whole dimension from 1 to 16",
            ));
        }
        self.size().check()?;
        // the replicas run at once on every thread rayon has
        let concurrent = self.replicas.min(rayon::current_num_threads());
        memory::check(
            memory::run_bytes(d as usize, self.particles, concurrent),
            memory::available_bytes(),
            || {
                format!(
                    "a run of {} particles in d = {d} with {concurrent} replica(s) at once",
                    self.particles
                )
            },
        )?;
        Ok(d as usize)
    }

    /// The collisions this run makes: `(relaxation + measured) N / 2` per replica (one
    /// collision per particle is `N / 2` collisions), with the relaxation actually run.
    pub fn collisions(&self) -> f64 {
        let per_particle = (self.effective_relaxation() + self.collisions_per_particle) as f64;
        self.replicas as f64 * per_particle * self.particles as f64 / 2.0
    }

    /// About how long this run takes on this machine's threads, for a warning before a long
    /// run: 150 ns per collision cooling, and 20 ns more per white-noise kick of a sweep heated
    /// (the costs measured at d = 3: 115-238 ns cooling, 433-507 ns heated at alpha = 0.5,
    /// whose sweeps have 13 kicks), the replicas spread over the threads. An estimate, not a
    /// bound: a loaded machine is slower.
    pub fn estimated_seconds(&self) -> f64 {
        let nanoseconds = match self.state {
            State::Cooling => 150.0,
            State::Heated => 150.0 + 20.0 * kicks_per_sweep(&self.alpha) as f64,
        };
        let threads = self.replicas.min(rayon::current_num_threads()).max(1) as f64;
        let rounds = (self.replicas as f64 / threads).ceil();
        self.collisions() / self.replicas as f64 * rounds * nanoseconds * 1e-9
    }

    /// The size of this run (the counts and the seed).
    pub fn size(&self) -> DsmcSize {
        DsmcSize {
            particles: self.particles,
            collisions_per_particle: self.collisions_per_particle,
            relaxation: self.relaxation,
            replicas: self.replicas,
            seed: self.seed,
        }
    }

    /// The relaxation actually run: the heated state's temperature relaxes over about
    /// `1 / (1 - alpha^2)` collisions per particle (its heating and cooling are both
    /// `∝ 1 - alpha^2`), so it is at least [`HEATED_RELAXATION`]` / (1 - alpha^2)` (capped at
    /// 20 000). Measured at alpha = 0.99, d = 3: `<v^2>` = 18.8 after 50 collisions per
    /// particle, 22.4 after 250, 22.98 after 1000, 23.04 after 3000 (stationary: 23.0).
    pub fn effective_relaxation(&self) -> usize {
        let eps = 1.0 - self.alpha.to_f64().powi(2);
        if self.state == State::Heated && eps > 0.0 {
            let needed = (HEATED_RELAXATION / eps).ceil().min(20_000.0) as usize;
            self.relaxation.max(needed)
        } else {
            self.relaxation
        }
    }

    /// Run every replica and combine.
    ///
    /// # Errors
    /// [`SonineError::InvalidParameter`] for a setup out of range (dimension, particles,
    /// replicas, collisions).
    pub fn run(&self) -> Result<DsmcResult> {
        self.run_reporting(&|| {})
    }

    /// [`DsmcSetup::run`], calling `replica_done` as each replica finishes (from the thread
    /// that ran it): for a progress display.
    ///
    /// # Errors
    /// As [`DsmcSetup::run`].
    pub fn run_reporting(&self, replica_done: &(dyn Fn() + Sync)) -> Result<DsmcResult> {
        let d = self.checked_dimension()?;
        let start = std::time::Instant::now();
        let sonine = SonineMoments::new(&self.dim)?;
        let beta_1 = beta_1(&self.dim);
        let blocks: Vec<ReplicaBlocks> = (0..self.replicas)
            .into_par_iter()
            .map(|r| {
                let out = self.replica_in(d, r as u64, beta_1, &sonine);
                replica_done();
                out
            })
            .collect();
        let combine = |values: Vec<f64>| -> Estimate {
            let n = values.len() as f64;
            let mean = values.iter().sum::<f64>() / n;
            let var = values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
            Estimate {
                value: mean,
                error: (var / n).sqrt(),
            }
        };
        let a = [0, 1, 2].map(|k| {
            combine(
                blocks
                    .iter()
                    .flat_map(|b| b.a.iter().map(|x| x[k]))
                    .collect(),
            )
        });
        let eps = 1.0 - self.alpha.to_f64().powi(2);
        let gamma_ratio = (eps > 0.0).then(|| {
            let maxwell = collision_prefactor(&self.dim) * eps / 2.0;
            let e = combine(blocks.iter().flat_map(|b| b.mu2.iter().copied()).collect());
            Estimate {
                value: e.value / maxwell,
                error: e.error / maxwell,
            }
        });
        // at alpha = 1 the heated gas has no stationary temperature: <v^2> grows without bound
        let mean_square_speed = (self.state == State::Heated && eps > 0.0)
            .then(|| combine(blocks.iter().flat_map(|b| b.v2.iter().copied()).collect()));
        let mut histogram = vec![0.0; HISTOGRAM_BINS];
        for b in &blocks {
            for (h, x) in histogram.iter_mut().zip(&b.histogram) {
                *h += x / self.replicas as f64;
            }
        }
        Ok(DsmcResult {
            setup: DsmcSetup {
                relaxation: self.effective_relaxation(),
                ..self.clone()
            },
            a,
            gamma_ratio,
            mean_square_speed,
            histogram,
            collisions: blocks.iter().map(|b| b.collisions).sum(),
            seconds: start.elapsed().as_secs_f64(),
        })
    }

    /// [`DsmcSetup::replica`] in the (checked) dimension `d`.
    fn replica_in(&self, d: usize, r: u64, beta_1: f64, sonine: &SonineMoments) -> ReplicaBlocks {
        macro_rules! in_dimension {
            ($($d:literal)*) => {
                match d {
                    $($d => self.replica::<$d>(r, beta_1, sonine),)*
                    _ => unreachable!("DsmcSetup::check admits d = 1..=16"),
                }
            };
        }
        in_dimension!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
    }

    fn replica<const D: usize>(
        &self,
        r: u64,
        beta_1: f64,
        sonine: &SonineMoments,
    ) -> ReplicaBlocks {
        // replica r: the seed's stream advanced by r jumps of 2^128 draws
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(self.seed);
        for _ in 0..r {
            rng.jump();
        }
        let n = self.particles;
        let half_d = D as f64 / 2.0;
        let mut gas = Gas::<D>::maxwellian(n, self.alpha.to_f64(), beta_1, &mut rng);
        let heated = self.state == State::Heated;
        let sweep = (n / 2).max(1);
        let mut collisions = 0u64;
        // heated: white-noise kicks for the elapsed time; cooling: back to <v^2> = d/2
        let thermostat = |gas: &mut Gas<D>, rng: &mut Xoshiro256PlusPlus, dt: f64| {
            if heated {
                gas.kick(rng, dt);
            } else {
                gas.rescale(half_d);
            }
        };
        // heated: the kicks are applied `kicks` times per sweep (the last by the caller), so
        // that the energy sawtooth between kicks stays small even at strong dissipation
        let kicks = if heated {
            kicks_per_sweep(&self.alpha)
        } else {
            1
        };
        // N/2 collisions (one per particle); returns mu_2 = -(d<v^2>/dt)_coll / v_0^3 (each
        // collision's loss in units of its v_0^3) and the time since the last kick
        let mut collide_sweep = |gas: &mut Gas<D>, rng: &mut Xoshiro256PlusPlus| {
            let mut scaled_loss = 0.0;
            let mut total = 0.0;
            let mut since_kick = 0.0;
            for step in 0..kicks {
                let t0 = gas.time;
                let count = sweep * (step + 1) / kicks - sweep * step / kicks;
                if gas.n() * std::mem::size_of::<gas::Particle<D>>() >= PREFETCH_BYTES {
                    let stream = &mut Lookahead::new(rng, &gas.particles);
                    gas.collide_many(count, stream, &mut scaled_loss);
                } else {
                    gas.collide_many(count, rng, &mut scaled_loss);
                }
                collisions += count as u64;
                since_kick = gas.time - t0;
                total += since_kick;
                if step + 1 < kicks {
                    thermostat(gas, rng, since_kick);
                }
            }
            (scaled_loss / n as f64 / total, since_kick)
        };
        for _ in 0..self.effective_relaxation().max(1) {
            let (_, dt) = collide_sweep(&mut gas, &mut rng);
            thermostat(&mut gas, &mut rng, dt);
        }
        let (mut a_blocks, mut mu2_blocks, mut v2_blocks) = (Vec::new(), Vec::new(), Vec::new());
        let (mut acc_a, mut acc_mu2, mut acc_v2, mut count) = ([0.0; 3], 0.0, 0.0, 0);
        let mut histogram = vec![0.0; HISTOGRAM_BINS];
        for _ in 0..self.collisions_per_particle {
            let (mu2, dt) = collide_sweep(&mut gas, &mut rng);
            // heated: the kicks make a sawtooth in time; its time average is the mean of the
            // values just before and just after them
            let (a, v2) = if heated {
                let (a_before, v2_before) = gas.snapshot(sonine, &mut histogram);
                thermostat(&mut gas, &mut rng, dt);
                let (a_after, v2_after) = gas.snapshot(sonine, &mut histogram);
                (
                    [0, 1, 2].map(|k| 0.5 * (a_before[k] + a_after[k])),
                    0.5 * (v2_before + v2_after),
                )
            } else {
                thermostat(&mut gas, &mut rng, dt);
                gas.snapshot(sonine, &mut histogram)
            };
            for k in 0..3 {
                acc_a[k] += a[k];
            }
            acc_mu2 += mu2;
            acc_v2 += v2;
            count += 1;
            if count == BLOCK {
                a_blocks.push(acc_a.map(|x| x / BLOCK as f64));
                mu2_blocks.push(acc_mu2 / BLOCK as f64);
                v2_blocks.push(acc_v2 / BLOCK as f64);
                (acc_a, acc_mu2, acc_v2, count) = ([0.0; 3], 0.0, 0.0, 0);
            }
        }
        let total: f64 = histogram.iter().sum();
        let width = HISTOGRAM_MAX / HISTOGRAM_BINS as f64;
        ReplicaBlocks {
            a: a_blocks,
            mu2: mu2_blocks,
            v2: v2_blocks,
            histogram: histogram.iter().map(|h| h / total / width).collect(),
            collisions,
        }
    }
}
