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

use crate::basis::SonineBasis;
use crate::derived::{beta_1, collision_prefactor, sphere_area};
use crate::equations::State;
use crate::error::{Result, SonineError};
#[cfg(feature = "report")]
use crate::format::format_float;
use crate::params::{Dimension, Restitution, Truncation};
use crate::quadrature::GaussRule;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
#[cfg(feature = "report")]
use std::io::Write;

/// Snapshots per block of the block average.
pub const BLOCK: usize = 20;
/// The cooling state's rescalings between two full recentrings (mean velocity removed): the
/// rescalings amplify the rounding-level mean velocity, by at most about `1.2` per sweep
/// (alpha = 0), so it stays negligible over this many.
pub(crate) const RECENTER_EVERY: usize = 8;
/// Histogram bins of `c` on `[0, HISTOGRAM_MAX)`.
pub const HISTOGRAM_BINS: usize = 60;
/// Most particles per replica.
pub const MAX_PARTICLES: usize = 50_000_000;
/// Most replicas.
pub const MAX_REPLICAS: usize = 64;
/// Most collisions per particle (measured, and relaxation).
pub const MAX_COLLISIONS_PER_PARTICLE: usize = 10_000_000;
/// Collisions per particle, times `1 - alpha^2`, that the heated state relaxes at least
/// ([`DsmcSetup::effective_relaxation`]).
pub const HEATED_RELAXATION: f64 = 20.0;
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

/// `S_2, S_3, S_4` in powers of `x = c^2`, with their norms `N_k`: from the moments
/// `m_j = <c^2j>` (`m_0 = 1`, `m_1 = d/2`), `a_k = sum_j [x^j] S_k m_j / N_k`. Written out
/// with `(d/2)_k` the Maxwellian's `<c^2k>`, this is
/// `a_2 = m_2/(d/2)_2 - 1`, `a_3 = 1 + 3 a_2 - m_3/(d/2)_3`,
/// `a_4 = m_4/(d/2)_4 - 1 - 6 a_2 + 4 a_3` (`m_k/(d/2)_k = sum_j C(k,j) (-1)^j a_j`).
struct SonineMoments {
    polynomials: Vec<(Vec<f64>, f64)>,
}

impl SonineMoments {
    /// For dimension `dim`.
    fn new(dim: &Dimension) -> Result<Self> {
        let basis = SonineBasis::new(dim, Truncation::new(4)?);
        let polynomials = (2..=4)
            .map(|k| (basis.coefficients_f64(k), basis.norm(k).to_f64().value()))
            .collect();
        Ok(SonineMoments { polynomials })
    }

    /// `a_2, a_3, a_4` from the moments `<c^0>, <c^2>, .., <c^8>`.
    fn coefficients(&self, moments: &[f64; 5]) -> [f64; 3] {
        [0, 1, 2].map(|k| {
            let (c, norm) = &self.polynomials[k];
            c.iter().zip(moments).map(|(c, m)| c * m).sum::<f64>() / norm
        })
    }
}

/// The particles of one replica in `D` dimensions (a const parameter: every loop over the
/// components is unrolled).
struct Gas<const D: usize> {
    particles: Vec<Particle<D>>,
    alpha: f64,
    /// `>= max_i |v_i|`: the bound of the speed-proportional draw.
    max_speed: f64,
    /// `sum_i |v_i|`, kept up to date by the collisions (it sets the trial rate).
    speed_sum: f64,
    /// `beta_1 = ∫ (ĝ.s)_+ ds` (`eq:beta`).
    beta_1: f64,
    time: f64,
    /// `sum_i v_i^2`, kept up to date by the collisions.
    energy: f64,
    /// Calls of [`Gas::rescale`] so far.
    rescales: usize,
}

/// One particle: its velocity and speed side by side, so that a collision partner's speed (the
/// majorant's weight, read for every candidate) and velocity come in one cache line (32 bytes
/// in 3D) — at 10^5..10^6 particles the candidate draws are random reads beyond L1.
#[derive(Clone, Copy, Debug)]
#[repr(C)]
struct Particle<const D: usize> {
    v: [f64; D],
    /// `|v|`, the pair majorant's weight.
    speed: f64,
}

/// `2^-32`: a 32-bit word as a uniform number in `[0, 1)`.
const UNIT_32: f64 = 1.0 / 4_294_967_296.0;

fn dot<const D: usize>(x: &[f64; D], y: &[f64; D]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

impl<const D: usize> Gas<D> {
    /// `N` particles from a Maxwellian, centred, at `<v^2> = d/2`.
    fn maxwellian<R: Rng>(n: usize, alpha: f64, beta_1: f64, rng: &mut R) -> Self {
        let mut gas = Gas {
            particles: (0..n)
                .map(|_| Particle {
                    v: std::array::from_fn(|_| {
                        rng.sample::<f64, _>(StandardNormal) * std::f64::consts::FRAC_1_SQRT_2
                    }),
                    speed: 0.0,
                })
                .collect(),
            alpha,
            max_speed: 0.0,
            speed_sum: 0.0,
            beta_1,
            time: 0.0,
            energy: 0.0,
            rescales: 0,
        };
        gas.recenter(Some(D as f64 / 2.0));
        gas
    }

    fn n(&self) -> usize {
        self.particles.len()
    }

    fn mean_square(&self) -> f64 {
        self.energy / self.n() as f64
    }

    /// Remove the mean velocity and, with `target`, rescale to `<v^2> = target`; recompute the
    /// energy, the speeds, their bound and their sum exactly. Two passes over the velocities.
    fn recenter(&mut self, target: Option<f64>) {
        let mut mean = [0.0f64; D];
        let mut sum2 = 0.0;
        for p in &self.particles {
            for (m, x) in mean.iter_mut().zip(&p.v) {
                *m += x;
            }
            sum2 += dot(&p.v, &p.v);
        }
        let nf = self.n() as f64;
        mean.iter_mut().for_each(|m| *m /= nf);
        let centred = sum2 - nf * dot(&mean, &mean);
        let factor = target.map_or(1.0, |t| (t * nf / centred).sqrt());
        let (mut energy, mut max, mut sum) = (0.0f64, 0.0f64, 0.0f64);
        for p in self.particles.iter_mut() {
            for (x, m) in p.v.iter_mut().zip(&mean) {
                *x = (*x - m) * factor;
            }
            let s2 = dot(&p.v, &p.v);
            energy += s2;
            p.speed = s2.sqrt();
            max = max.max(p.speed);
            sum += p.speed;
        }
        self.energy = energy;
        self.max_speed = max;
        self.speed_sum = sum;
    }

    /// Rescale to `<v^2> = target`. The velocities, speeds and their bound and sum scale by
    /// one factor (one vectorizable pass, no square roots); every [`RECENTER_EVERY`]-th call
    /// is a full [`Gas::recenter`] instead, which keeps the mean velocity — left by rounding,
    /// and amplified by each rescaling — at rounding level, and the running sums exact.
    fn rescale(&mut self, target: f64) {
        self.rescales += 1;
        if self.rescales.is_multiple_of(RECENTER_EVERY) {
            return self.recenter(Some(target));
        }
        let factor = (target * self.n() as f64 / self.energy).sqrt();
        let (mut energy, mut max, mut sum) = (0.0f64, 0.0f64, 0.0f64);
        for p in self.particles.iter_mut() {
            for x in p.v.iter_mut() {
                *x *= factor;
                energy += *x * *x;
            }
            p.speed *= factor;
            max = max.max(p.speed);
            sum += p.speed;
        }
        self.energy = energy;
        self.max_speed = max;
        self.speed_sum = sum;
    }

    /// Heated state: a white-noise kick of variance `xi_0^2 dt = dt` per component to every
    /// velocity (`eq:fp`), then the total momentum removed. Its own function, so that the
    /// normal generator is inlined into its loop (inlined into the sweep, it was not, and
    /// the heated run was 20 % slower); fusing the kicks with [`Gas::recenter`]'s first pass
    /// was measured 15 % slower too.
    #[inline(never)]
    fn kick<R: Rng>(&mut self, rng: &mut R, dt: f64) {
        let sd = dt.sqrt();
        for p in self.particles.iter_mut() {
            for x in p.v.iter_mut() {
                *x += sd * rng.sample::<f64, _>(StandardNormal);
            }
        }
        self.recenter(None);
    }

    /// One snapshot: the Sonine coefficients `a_2, a_3, a_4` of the velocities scaled to
    /// `<c^2> = d/2` (from the moments `<c^2j>`, `j <= 4`), `<v^2>`, and the speeds `c` added
    /// to `histogram`.
    fn snapshot(&self, sonine: &SonineMoments, histogram: &mut [f64]) -> ([f64; 3], f64) {
        let v2 = self.mean_square();
        let scale = D as f64 / 2.0 / v2;
        let to_bin = scale.sqrt() / HISTOGRAM_MAX * HISTOGRAM_BINS as f64;
        let mut sums = [0.0; 4];
        for &Particle { speed: s, .. } in &self.particles {
            let y = s * s;
            let (y2, y3) = (y * y, y * y * y);
            sums[0] += y;
            sums[1] += y2;
            sums[2] += y3;
            sums[3] += y2 * y2;
            let bin = (s * to_bin) as usize;
            if bin < HISTOGRAM_BINS {
                histogram[bin] += 1.0;
            }
        }
        let mut moments = [1.0; 5];
        for j in 1..5 {
            moments[j] = sums[j - 1] / self.n() as f64 * scale.powi(j as i32);
        }
        (sonine.coefficients(&moments), v2)
    }

    /// One accepted collision, by majorant thinning with the exact bound
    /// `|g_ab| <= |v_a| + |v_b|`:
    ///
    /// 1. a trial pair `{a, b}` is drawn with probability `(|v_a| + |v_b|) / ((N - 1) sum_i |v_i|)`
    ///    — `a` with probability `|v_a| / sum_i |v_i|` (uniform `a`, kept with probability
    ///    `|v_a| / max|v|`), `b` uniform among the others;
    /// 2. it collides with probability `|g| / (|v_a| + |v_b|)`; every trial advances the time by
    ///    `N / (beta_1 (N - 1) sum_i |v_i|)`, so that pair `{a, b}` collides at rate
    ///    `beta_1 |g| / N = (1/N) ∫ (g.s)_+ ds` (`eq:boltz`);
    /// 3. the direction is drawn from its law given the collision, density `∝ (ĝ.s)_+`:
    ///    `x = ĝ.s` has `x^2 ~ Beta(1, (d-1)/2)`, i.e. `x^2 = 1 - U^(2/(d-1))` (`U` in 3D), and
    ///    the part of `s` normal to `ĝ` is uniform on that sphere (a Gaussian vector with `ĝ`
    ///    projected out; in 2D one of the two normals at random).
    ///
    /// Against the single bound `2 max|v|` with `s` drawn uniformly and kept with
    /// probability `|ĝ.s|` this needs 1.4 pair trials per collision instead of 9 (d = 3), and
    /// 3 speed-proportional candidates per trial.
    ///
    /// The velocities change by `eq:collr`. Returns the energy removed, in units of `v_0^3`.
    fn collide<R: Rng>(&mut self, rng: &mut R) -> f64 {
        let nf = self.n() as f64;
        let n = self.n() as u64;
        let dt_trial = nf / (self.beta_1 * (nf - 1.0) * self.speed_sum);
        let bound = self.max_speed * UNIT_32;
        let mut trials = 0u64;
        let (a, b, g, g2) = loop {
            // a with probability |v_a| / sum |v|: index and acceptance from one 64-bit draw
            let a = loop {
                let r: u64 = rng.random();
                let a = (((r >> 32) * n) >> 32) as usize;
                if (r & 0xffff_ffff) as f64 * bound < self.particles[a].speed {
                    break a;
                }
            };
            trials += 1;
            let r: u64 = rng.random();
            let mut b = (((r >> 32) * (n - 1)) >> 32) as usize;
            if b >= a {
                b += 1;
            }
            let (pa, pb) = (&self.particles[a], &self.particles[b]);
            let g: [f64; D] = std::array::from_fn(|k| pa.v[k] - pb.v[k]);
            let g2 = dot(&g, &g);
            let u = (r & 0xffff_ffff) as f64 * UNIT_32 * (pa.speed + pb.speed);
            if u * u < g2 {
                break (a, b, g, g2);
            }
        };
        self.time += trials as f64 * dt_trial;
        // s = x ĝ + sqrt(1 - x^2) t⊥/|t⊥|, t a Gaussian vector (in 2D: g turned by ±90°) and
        // t⊥ = t - (t.ĝ) ĝ its part normal to ĝ; then
        // (g.s) s = x^2 g + sqrt(x^2 (1 - x^2) / n) (g^2 t - (t.g) g), n = g^2 t^2 - (t.g)^2:
        // one square root and one division, no normalization of g
        let u: f64 = rng.random();
        let x2 = match D {
            1 => 1.0,
            2 => 1.0 - u * u,
            3 => u,
            _ => 1.0 - u.powf(2.0 / (D as f64 - 1.0)),
        };
        let t: [f64; D] = match D {
            1 => [0.0; D],
            // in 2D the normal part is ±g rotated by 90 degrees (t.g = 0, no cancellation)
            2 => {
                let sign = if rng.random::<bool>() { 1.0 } else { -1.0 };
                std::array::from_fn(|k| if k == 0 { -sign * g[1] } else { sign * g[0] })
            }
            _ => std::array::from_fn(|_| rng.sample(StandardNormal)),
        };
        let tg = dot(&t, &g);
        let normal = g2 * dot(&t, &t) - tg * tg;
        let c = if normal > 0.0 {
            (x2 * (1.0 - x2) / normal).sqrt()
        } else {
            0.0
        };
        // v_a -= (1 + alpha)/2 (g.s) s, v_b += the same (eq:collr)
        let half = 0.5 * (1.0 + self.alpha);
        let delta: [f64; D] =
            std::array::from_fn(|k| half * (x2 * g[k] + c * (g2 * t[k] - tg * g[k])));
        let (old_a, old_b) = (self.particles[a].speed, self.particles[b].speed);
        let pa = &mut self.particles[a];
        pa.v.iter_mut().zip(&delta).for_each(|(x, dx)| *x -= dx);
        let sa = dot(&pa.v, &pa.v).sqrt();
        pa.speed = sa;
        let pb = &mut self.particles[b];
        pb.v.iter_mut().zip(&delta).for_each(|(x, dx)| *x += dx);
        let sb = dot(&pb.v, &pb.v).sqrt();
        pb.speed = sb;
        // (g.s)^2 = g^2 x^2
        let removed = 0.5 * (1.0 - self.alpha * self.alpha) * g2 * x2;
        self.energy -= removed;
        self.speed_sum += sa + sb - old_a - old_b;
        self.max_speed = self.max_speed.max(sa).max(sb);
        let v0_2 = 2.0 * self.energy / (self.n() * D) as f64;
        removed / (v0_2 * v0_2.sqrt())
    }
}

impl DsmcSetup {
    fn check(&self) -> Result<usize> {
        let d = self.dim.to_f64();
        if d.fract() != 0.0 || d > 16.0 {
            return Err(SonineError::invalid(
                "dim",
                "DSMC needs a whole dimension from 1 to 16",
            ));
        }
        if self.particles < 16 {
            return Err(SonineError::invalid("particles", "at least 16 particles"));
        }
        if !(1..=MAX_REPLICAS).contains(&self.replicas) {
            return Err(SonineError::invalid(
                "replicas",
                format!("the replicas must number 1..={MAX_REPLICAS}"),
            ));
        }
        if self.particles > MAX_PARTICLES {
            return Err(SonineError::invalid(
                "particles",
                format!("at most {MAX_PARTICLES} particles per replica (about 1.6 GB in 3D)"),
            ));
        }
        if self.collisions_per_particle > MAX_COLLISIONS_PER_PARTICLE
            || self.relaxation > MAX_COLLISIONS_PER_PARTICLE
        {
            return Err(SonineError::invalid(
                "collisions-per-particle",
                format!(
                    "at most {MAX_COLLISIONS_PER_PARTICLE} collisions per particle (measured and relaxation each)"
                ),
            ));
        }
        // an error bar needs two block means
        if (self.collisions_per_particle / BLOCK) * self.replicas < 2 {
            return Err(SonineError::invalid(
                "collisions-per-particle",
                format!(
                    "at least two blocks of {BLOCK} collisions per particle in all replicas ({} with {} replica(s)), so that every value has an error bar",
                    (2usize).div_ceil(self.replicas) * BLOCK,
                    self.replicas
                ),
            ));
        }
        Ok(d as usize)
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
        let d = self.check()?;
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
                for _ in 0..count {
                    scaled_loss += gas.collide(rng);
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

impl DsmcResult {
    /// The histogram of the scaled speed as CSV: bin centre `c`, the measured density of `|c|`
    /// (averaged over the bin), the Maxwellian's `Omega_d c^(d-1) pi^(-d/2) exp(-c^2)` averaged
    /// over the same bin (8-point Gauss–Legendre: at small `c` the density `∝ c^(d-1)` is far
    /// from its value at the centre), and their ratio (the departure from the Maxwellian).
    #[cfg(feature = "report")]
    pub fn write_histogram<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(["c", "density", "maxwell", "ratio"])?;
        for (c, h, maxwell) in self.histogram_bins() {
            w.write_record([
                format!("{c:.3}"),
                format_float(h),
                format_float(maxwell),
                if h > 0.0 {
                    format_float(h / maxwell)
                } else {
                    String::new()
                },
            ])?;
        }
        w.flush().map_err(|source| SonineError::Io {
            path: "<histogram>".into(),
            source,
        })
    }

    /// Per bin of the speed histogram: its centre `c`, the measured density of `|c|`, and the
    /// Maxwellian's averaged over the bin (see [`DsmcResult::write_histogram`]).
    pub fn histogram_bins(&self) -> Vec<(f64, f64, f64)> {
        let d = self.setup.dim.to_f64();
        let width = HISTOGRAM_MAX / HISTOGRAM_BINS as f64;
        let density = |c: f64| {
            sphere_area(&self.setup.dim)
                * c.powf(d - 1.0)
                * std::f64::consts::PI.powf(-d / 2.0)
                * (-c * c).exp()
        };
        let rule = GaussRule::<f64>::legendre(8);
        self.histogram
            .iter()
            .enumerate()
            .map(|(k, h)| {
                let c = (k as f64 + 0.5) * width;
                (c, *h, rule.integrate(|x| density(c + 0.5 * width * x)))
            })
            .collect()
    }

    /// CSV like `sonine solve`: one row with `a2, a2_err, a3, a3_err, a4, a4_err`,
    /// `gamma_ratio, gamma_ratio_err`, the heated `<v^2>`, collisions and time.
    #[cfg(feature = "report")]
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record([
            "dim",
            "state",
            "alpha",
            "particles",
            "replicas",
            "collisions_per_particle",
            "relaxation",
            "seed",
            "a2",
            "a2_err",
            "a3",
            "a3_err",
            "a4",
            "a4_err",
            "gamma_ratio",
            "gamma_ratio_err",
            "mean_square_speed",
            "mean_square_speed_err",
            "collisions",
            "seconds",
        ])?;
        let s = &self.setup;
        let pair = |e: Option<Estimate>| match e {
            Some(e) => [format_float(e.value), format_float(e.error)],
            None => [String::new(), String::new()],
        };
        let mut record = vec![
            s.dim.to_string(),
            s.state.to_string(),
            s.alpha.to_string(),
            s.particles.to_string(),
            s.replicas.to_string(),
            s.collisions_per_particle.to_string(),
            s.relaxation.to_string(),
            s.seed.to_string(),
        ];
        for e in self.a {
            record.extend(pair(Some(e)));
        }
        record.extend(pair(self.gamma_ratio));
        record.extend(pair(self.mean_square_speed));
        record.push(self.collisions.to_string());
        record.push(format!("{:.3}", self.seconds));
        w.write_record(record)?;
        w.flush().map_err(|source| SonineError::Io {
            path: "<stdout>".into(),
            source,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    impl<const D: usize> Gas<D> {
        fn velocities(&self) -> Vec<[f64; D]> {
            self.particles.iter().map(|p| p.v).collect()
        }

        /// Replaces the velocities (speeds and sums are left to a [`Gas::recenter`]).
        fn set_velocities(&mut self, v: Vec<[f64; D]>) {
            self.particles = v.into_iter().map(|v| Particle { v, speed: 0.0 }).collect();
        }
    }

    /// Collide one pair from the same velocities many times; returns the collision directions
    /// `s` (from `Δv_a = -(1 + alpha)/2 (g.s) s`, `g.s > 0`) and checks momentum and energy on
    /// every collision.
    fn directions<const D: usize>(va: [f64; D], vb: [f64; D], alpha: f64) -> Vec<[f64; D]> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
        let mut gas = Gas::<D>::maxwellian(2, alpha, 1.0, &mut rng);
        (0..200_000)
            .map(|_| {
                gas.set_velocities(vec![va, vb]);
                gas.recenter(None);
                let before = gas.energy;
                let v_before = gas.velocities();
                let removed = gas.collide(&mut rng);
                let v_after = gas.velocities();
                let after: f64 = v_after.iter().map(|v| dot(v, v)).sum();
                let v0_2 = 2.0 * gas.energy / (2 * D) as f64;
                // the loss it reports, in units of v_0^3, is the energy the velocities lost
                approx::assert_relative_eq!(
                    removed * v0_2 * v0_2.sqrt(),
                    before - after,
                    max_relative = 1e-9
                );
                approx::assert_relative_eq!(gas.energy, after, max_relative = 1e-9);
                let momentum =
                    |v: &[[f64; D]]| -> [f64; D] { std::array::from_fn(|k| v[0][k] + v[1][k]) };
                for (p, p_before) in momentum(&v_after).iter().zip(momentum(&v_before)) {
                    approx::assert_abs_diff_eq!(*p, p_before, epsilon = 1e-12);
                }
                let dv: [f64; D] = std::array::from_fn(|k| v_before[0][k] - v_after[0][k]);
                let norm = dot(&dv, &dv).sqrt();
                let s: [f64; D] = dv.map(|x| x / norm);
                // restitution: the normal relative velocity is reversed and scaled by alpha
                let g: [f64; D] = std::array::from_fn(|k| v_before[0][k] - v_before[1][k]);
                let g_after: [f64; D] = std::array::from_fn(|k| v_after[0][k] - v_after[1][k]);
                approx::assert_relative_eq!(
                    dot(&g_after, &s),
                    -alpha * dot(&g, &s),
                    max_relative = 1e-9
                );
                s
            })
            .collect()
    }

    /// The law of `s` given a collision: density `∝ (ĝ.s)_+`, so `E[ĝ.s] = E[sqrt(Y)]` with
    /// `Y ~ Beta(1, (d-1)/2)` (`π/4` in 2D, `2/3` in 3D, `8/15` in 5D) and
    /// `E[s s^T] = (I + ĝ ĝ^T) / (d + 1)`.
    fn check_direction_law<const D: usize>(va: [f64; D], vb: [f64; D], mean_x: f64) {
        let s = directions(va, vb, 0.7);
        let g: [f64; D] = std::array::from_fn(|k| va[k] - vb[k]);
        let ghat = g.map(|x| x / dot(&g, &g).sqrt());
        let m = s.len() as f64;
        let x: Vec<f64> = s.iter().map(|s| dot(s, &ghat)).collect();
        assert!(x.iter().all(|&x| x >= 0.0));
        approx::assert_abs_diff_eq!(x.iter().sum::<f64>() / m, mean_x, epsilon = 3e-3);
        for i in 0..D {
            for j in 0..D {
                let second = s.iter().map(|s| s[i] * s[j]).sum::<f64>() / m;
                let expected = (f64::from(u8::from(i == j)) + ghat[i] * ghat[j]) / (D as f64 + 1.0);
                approx::assert_abs_diff_eq!(second, expected, epsilon = 4e-3);
            }
        }
    }

    #[test]
    fn collision_direction_law_2d() {
        check_direction_law([0.3, -1.1], [-0.4, 0.2], std::f64::consts::FRAC_PI_4);
    }

    #[test]
    fn collision_direction_law_3d() {
        check_direction_law([0.3, -1.1, 0.5], [-0.4, 0.2, 0.1], 2.0 / 3.0);
    }

    #[test]
    fn collision_direction_law_5d() {
        check_direction_law(
            [0.3, -1.1, 0.5, 0.0, 0.9],
            [-0.4, 0.2, 0.1, 0.3, -0.2],
            8.0 / 15.0,
        );
    }

    #[test]
    fn one_dimensional_direction_is_along_g() {
        // in 1D s = ĝ: v_a' = v_a - (1 + alpha)/2 g
        let s = directions([1.0], [-0.5], 0.5);
        assert!(s.iter().all(|s| s[0] == 1.0));
    }

    /// Rescaling amplifies the rounding-level mean velocity geometrically (by about 1.22 per
    /// sweep at alpha = 0): without the periodic recentring the rounding-level mean is 1e-5
    /// after 150 sweeps, and within about 200 the cooling gas moves as one block (all relative
    /// velocities ~0, so that almost every trial is rejected).
    #[test]
    fn cooling_gas_keeps_zero_mean_velocity() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        let mut gas = Gas::<3>::maxwellian(200, 0.0, std::f64::consts::PI, &mut rng);
        for _ in 0..150 {
            for _ in 0..100 {
                gas.collide(&mut rng);
            }
            gas.rescale(1.5);
        }
        let mean: [f64; 3] =
            std::array::from_fn(|k| gas.velocities().iter().map(|v| v[k]).sum::<f64>() / 200.0);
        assert!(dot(&mean, &mean).sqrt() < 1e-9, "mean velocity {mean:?}");
        approx::assert_relative_eq!(gas.mean_square(), 1.5, max_relative = 1e-12);
    }

    /// A snapshot's `a_2, a_3, a_4` are the documented closed forms in the moments, for a
    /// far-from-Maxwellian gas (uniform velocity components), in 2D and 3D.
    fn check_snapshot<const D: usize>() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
        let mut gas = Gas::<D>::maxwellian(5000, 0.5, 1.0, &mut rng);
        gas.set_velocities(
            (0..5000)
                .map(|_| std::array::from_fn(|_| rng.random::<f64>() - 0.5))
                .collect(),
        );
        gas.recenter(Some(0.8));
        let mut histogram = vec![0.0; HISTOGRAM_BINS];
        let sonine = SonineMoments::new(&Dimension::integer(D as u32).unwrap()).unwrap();
        let (a, v2) = gas.snapshot(&sonine, &mut histogram);
        approx::assert_relative_eq!(v2, 0.8, max_relative = 1e-12);
        assert_eq!(histogram.iter().sum::<f64>(), 5000.0);
        let half_d = D as f64 / 2.0;
        let moment = |k: i32| {
            gas.velocities()
                .iter()
                .map(|v| (dot(v, v) * half_d / v2).powi(k))
                .sum::<f64>()
                / 5000.0
        };
        let maxwell = |k: i32| (0..k).map(|j| half_d + j as f64).product::<f64>();
        let a2 = moment(2) / maxwell(2) - 1.0;
        let a3 = 1.0 + 3.0 * a2 - moment(3) / maxwell(3);
        let a4 = moment(4) / maxwell(4) - 1.0 - 6.0 * a2 + 4.0 * a3;
        assert!(a2.abs() > 0.05, "far from Maxwellian: a_2 = {a2}");
        for (got, want) in a.iter().zip([a2, a3, a4]) {
            approx::assert_abs_diff_eq!(*got, want, epsilon = 1e-12);
        }
    }

    #[test]
    fn snapshot_coefficients_are_the_moment_formulas() {
        check_snapshot::<2>();
        check_snapshot::<3>();
    }
}
