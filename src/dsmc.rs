//! Direct Simulation Monte Carlo of the spatially homogeneous Enskog–Boltzmann equation for
//! inelastic hard spheres: the ground truth the Sonine truncations are checked against.
//!
//! Units: `chi n sigma^(d-1) = 1`. Pair `(i, j)` collides with direction `s` (in `ds` on the
//! unit sphere) at rate `(1/N) (g.s)_+`, so a particle collides at rate
//! `E_{v2} ∫' (g.s) ds` as in `eq:boltz`. Majorant acceptance–rejection: trials pick a random
//! pair and `s` uniform on the sphere and are accepted with probability `|g.s| / w`,
//! `w = 2 max_i |v_i| >= |g|` (an exact bound: no bias); each trial advances time by
//! `4 / ((N - 1) Omega_d w)`. An accepted collision is `eq:collr` with `s` oriented so `g.s > 0`.
//!
//! - cooling state: velocities are rescaled to `<v^2> = d/2` (and the mean removed) every
//!   `N/2` collisions — the scaled distribution is what is measured;
//! - heated state: [`kicks_per_sweep`] times per `N/2` collisions each velocity gets a Gaussian
//!   kick of variance `xi_0^2 Δt` per component (`eq:fp`), then the total momentum is removed;
//!   measurements average the values just before and just after the last kick of a sweep
//!   (the time average of the sawtooth).
//!
//! Measured after a relaxation stretch, on snapshots every `N/2` collisions (one collision per
//! particle): `a_k = <S_k(c^2)> / N_k` for `k = 2, 3, 4` with `c` scaled to `<c^2> = d/2` (the
//! definition of the Sonine coefficients; it uses the moments `<c^{2k}>` and below); the cooling
//! rate `mu_2 = -(d<v^2>/dt)_coll / v_0^3` from the energy each collision removes, as
//! `gamma_ratio = mu_2 / (K_d eps / 2)`; the histogram of `c`. Error bars: snapshots are averaged
//! in blocks of [`BLOCK`] snapshots (long against the correlation time, about one collision per
//! particle), and the standard error is that of the block means over all blocks of all
//! replicas. Replicas run in parallel (rayon), each from its own Xoshiro256++ stream of the seed
//! (`jump`), and are combined in order: the same seed gives the same numbers on any number of
//! threads.

use crate::basis::SonineBasis;
use crate::derived::{collision_prefactor, sphere_area};
use crate::equations::State;
use crate::error::{Result, SonineError};
use crate::params::{Dimension, Restitution, Truncation};
use crate::report::format_float;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
use std::io::Write;

/// Snapshots per block of the block average.
pub const BLOCK: usize = 20;
/// Histogram bins of `c` on `[0, HISTOGRAM_MAX)`.
pub const HISTOGRAM_BINS: usize = 60;
/// Upper end of the histogram of `c`.
pub const HISTOGRAM_MAX: f64 = 6.0;

/// White-noise kicks per sweep of `N/2` collisions in the heated state: `1 + 60 eps`, rounded
/// (61 at alpha = 0, 1 at alpha = 1), so that the temperature changes by well under a percent
/// between kicks. Measured at alpha = 0.1, d = 3 (20 000 particles × 1000 collisions per particle):
/// `a_2 = 0.06322` with 1 kick per sweep, `0.06154` with 16, `0.06209 ± 0.0002` with 60 — the
/// converged Sonine value is 0.062113.
pub fn kicks_per_sweep(alpha: &Restitution) -> usize {
    let eps = 1.0 - alpha.to_f64().powi(2);
    (1.0 + 60.0 * eps).round() as usize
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
    /// Heated: `<v^2>` against the white-noise strength `xi_0^2 = 1` (`None` for HCS).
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

struct Gas {
    d: usize,
    v: Vec<f64>,
    n: usize,
    alpha: f64,
    max_speed: f64,
    time: f64,
    /// `sum_i v_i^2`, kept up to date by the collisions.
    energy: f64,
}

impl Gas {
    fn speed2(&self, i: usize) -> f64 {
        self.v[i * self.d..(i + 1) * self.d]
            .iter()
            .map(|x| x * x)
            .sum()
    }

    fn mean_square(&self) -> f64 {
        self.energy / self.n as f64
    }

    /// Remove the mean velocity and, with `target`, rescale to `<v^2> = target`; recompute the
    /// energy and the speed bound exactly. Two passes over the velocities.
    fn recenter(&mut self, target: Option<f64>) {
        let d = self.d;
        let mut mean = [0.0f64; 16];
        let mut sum2 = 0.0;
        for chunk in self.v.chunks_exact(d) {
            for (m, x) in mean.iter_mut().zip(chunk) {
                *m += x;
                sum2 += x * x;
            }
        }
        let nf = self.n as f64;
        mean.iter_mut().for_each(|m| *m /= nf);
        let centred = sum2 - nf * mean.iter().map(|m| m * m).sum::<f64>();
        let factor = target.map_or(1.0, |t| (t * nf / centred).sqrt());
        let (mut energy, mut max2) = (0.0f64, 0.0f64);
        for chunk in self.v.chunks_exact_mut(d) {
            let mut s2 = 0.0;
            for (x, m) in chunk.iter_mut().zip(&mean) {
                *x = (*x - m) * factor;
                s2 += *x * *x;
            }
            energy += s2;
            max2 = max2.max(s2);
        }
        self.energy = energy;
        self.max_speed = max2.sqrt();
    }

    /// One accepted collision. Trials pick a pair, accepted first with probability
    /// `|g| / w` (cheap: no direction drawn), then a direction `s` uniform on the sphere,
    /// accepted with probability `|ĝ.s|`; together `|g.s| / w` per trial, each trial
    /// advancing the time by `dt_trial`. Returns the energy removed, in units of `v_0^3`.
    fn collide<R: Rng>(&mut self, rng: &mut R, omega: f64) -> f64 {
        let d = self.d;
        let mut s = [0.0f64; 16];
        let w = 2.0 * self.max_speed;
        let dt_trial = 4.0 / ((self.n as f64 - 1.0) * omega * w);
        let mut trials = 0u64;
        loop {
            trials += 1;
            // both indices from one 64-bit draw (multiply-shift; non-uniformity below n / 2^32)
            let r: u64 = rng.random();
            let i = (((r & 0xffff_ffff) * self.n as u64) >> 32) as usize;
            let mut j = (((r >> 32) * (self.n as u64 - 1)) >> 32) as usize;
            if j >= i {
                j += 1;
            }
            let (vi, vj) = (i * d, j * d);
            let mut g2 = 0.0;
            for k in 0..d {
                let g = self.v[vi + k] - self.v[vj + k];
                g2 += g * g;
            }
            let u: f64 = rng.random::<f64>() * w;
            if u * u >= g2 {
                continue;
            }
            let mut s2 = 0.0;
            let mut gs = 0.0;
            for (k, x) in s.iter_mut().enumerate().take(d) {
                *x = rng.sample(StandardNormal);
                s2 += *x * *x;
                gs += (self.v[vi + k] - self.v[vj + k]) * *x;
            }
            // accept with |ĝ.ŝ| = |g.s| / (|g| |s|)
            let r: f64 = rng.random();
            if r * r * g2 * s2 >= gs * gs {
                continue;
            }
            self.time += trials as f64 * dt_trial;
            // with s unnormalized: (g.ŝ) ŝ = (g.s) s / |s|^2, oriented so that g.s > 0 either way
            let kick = 0.5 * (1.0 + self.alpha) * gs / s2;
            for (k, sk) in s.iter().enumerate().take(d) {
                self.v[vi + k] -= kick * sk;
                self.v[vj + k] += kick * sk;
            }
            let removed = 0.5 * (1.0 - self.alpha * self.alpha) * gs * gs / s2;
            self.energy -= removed;
            let fastest = self.speed2(i).max(self.speed2(j));
            if fastest > self.max_speed * self.max_speed {
                self.max_speed = fastest.sqrt();
            }
            let v0 = (2.0 * self.energy / (self.n * d) as f64).sqrt();
            return removed / (v0 * v0 * v0);
        }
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
        if self.collisions_per_particle < BLOCK || self.replicas == 0 {
            return Err(SonineError::invalid(
                "collisions-per-particle",
                format!("at least {BLOCK} collisions per particle (one block) and one replica"),
            ));
        }
        Ok(d as usize)
    }

    /// Run every replica and combine.
    pub fn run(&self, progress: Option<&indicatif::ProgressBar>) -> Result<DsmcResult> {
        let d = self.check()?;
        let start = std::time::Instant::now();
        let basis = SonineBasis::new(&self.dim, Truncation::new(4)?);
        let sonine: Vec<(Vec<f64>, f64)> = (2..=4)
            .map(|k| {
                (
                    basis
                        .coefficients(k)
                        .iter()
                        .map(|c| c.to_f64().value())
                        .collect(),
                    basis.norm(k).to_f64().value(),
                )
            })
            .collect();
        let omega = sphere_area(&self.dim);
        let blocks: Vec<ReplicaBlocks> = (0..self.replicas)
            .into_par_iter()
            .map(|r| {
                let out = self.replica(r as u64, d, omega, &sonine);
                if let Some(p) = progress {
                    p.inc(1);
                }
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
        let mean_square_speed = (self.state == State::Heated)
            .then(|| combine(blocks.iter().flat_map(|b| b.v2.iter().copied()).collect()));
        let mut histogram = vec![0.0; HISTOGRAM_BINS];
        for b in &blocks {
            for (h, x) in histogram.iter_mut().zip(&b.histogram) {
                *h += x / self.replicas as f64;
            }
        }
        Ok(DsmcResult {
            setup: self.clone(),
            a,
            gamma_ratio,
            mean_square_speed,
            histogram,
            collisions: blocks.iter().map(|b| b.collisions).sum(),
            seconds: start.elapsed().as_secs_f64(),
        })
    }

    fn replica(&self, r: u64, d: usize, omega: f64, sonine: &[(Vec<f64>, f64)]) -> ReplicaBlocks {
        // replica r: the seed's stream advanced by r jumps of 2^128 draws
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(self.seed);
        for _ in 0..r {
            rng.jump();
        }
        let n = self.particles;
        let half_d = d as f64 / 2.0;
        let mut gas = Gas {
            d,
            v: (0..n * d)
                .map(|_| rng.sample::<f64, _>(StandardNormal) * std::f64::consts::FRAC_1_SQRT_2)
                .collect(),
            n,
            alpha: self.alpha.to_f64(),
            max_speed: 0.0,
            time: 0.0,
            energy: 0.0,
        };
        gas.recenter(Some(half_d));
        let heated = self.state == State::Heated;
        let sweep = (n / 2).max(1);
        let mut collisions = 0u64;
        // N/2 collisions (one per particle); returns mu_2 = -(d<v^2>/dt)_coll / v_0^3 (each
        // collision's loss in units of its v_0^3) and the time elapsed
        // heated: white-noise kicks for the elapsed time; cooling: back to <v^2> = d/2
        let thermostat = |gas: &mut Gas, rng: &mut Xoshiro256PlusPlus, dt: f64| {
            if heated {
                let sd = dt.sqrt();
                for x in gas.v.iter_mut() {
                    *x += sd * rng.sample::<f64, _>(StandardNormal);
                }
                gas.recenter(None);
            } else {
                gas.recenter(Some(half_d));
            }
        };
        // heated: the kicks are applied `kicks` times per sweep (the last by the caller), so
        // that the energy sawtooth between kicks stays small even at strong dissipation
        let kicks = if heated {
            kicks_per_sweep(&self.alpha)
        } else {
            1
        };
        let mut collide_sweep = |gas: &mut Gas, rng: &mut Xoshiro256PlusPlus| {
            let mut scaled_loss = 0.0;
            let mut total = 0.0;
            let mut since_kick = 0.0;
            for step in 0..kicks {
                let t0 = gas.time;
                let count = sweep * (step + 1) / kicks - sweep * step / kicks;
                for _ in 0..count {
                    scaled_loss += gas.collide(rng, omega);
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
        // a_k = <S_k(c^2)> / N_k with c scaled to <c^2> = d/2, <v^2>, and the histogram
        let measure = |gas: &Gas, histogram: &mut [f64]| -> ([f64; 3], f64) {
            let v2 = gas.mean_square();
            let scale = half_d / v2;
            let mut sums = [0.0; 3];
            for i in 0..n {
                let x = gas.speed2(i) * scale;
                for (k, (c, _)) in sonine.iter().enumerate() {
                    sums[k] += c.iter().rev().fold(0.0, |acc, ci| acc * x + ci);
                }
                let bin = (x.sqrt() / HISTOGRAM_MAX * HISTOGRAM_BINS as f64) as usize;
                if bin < HISTOGRAM_BINS {
                    histogram[bin] += 1.0;
                }
            }
            ([0, 1, 2].map(|k| sums[k] / n as f64 / sonine[k].1), v2)
        };
        for _ in 0..self.relaxation.max(1) {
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
                let (a_before, v2_before) = measure(&gas, &mut histogram);
                thermostat(&mut gas, &mut rng, dt);
                let (a_after, v2_after) = measure(&gas, &mut histogram);
                (
                    [0, 1, 2].map(|k| 0.5 * (a_before[k] + a_after[k])),
                    0.5 * (v2_before + v2_after),
                )
            } else {
                thermostat(&mut gas, &mut rng, dt);
                measure(&gas, &mut histogram)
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
    /// The histogram of the scaled speed as CSV: bin centre `c`, the measured density of `|c|`,
    /// the Maxwellian's `Omega_d c^(d-1) pi^(-d/2) exp(-c^2)`, and their ratio (the tail's
    /// departure from the Maxwellian).
    pub fn write_histogram<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(["c", "density", "maxwell", "ratio"])?;
        let d = self.setup.dim.to_f64();
        let width = HISTOGRAM_MAX / HISTOGRAM_BINS as f64;
        for (k, h) in self.histogram.iter().enumerate() {
            let c = (k as f64 + 0.5) * width;
            let maxwell = sphere_area(&self.setup.dim)
                * c.powf(d - 1.0)
                * std::f64::consts::PI.powf(-d / 2.0)
                * (-c * c).exp();
            w.write_record([
                format!("{c:.3}"),
                format_float(*h),
                format_float(maxwell),
                if *h > 0.0 {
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

    /// CSV like `sonine solve`: one row with `a2, a2_err, a3, a3_err, a4, a4_err`,
    /// `gamma_ratio, gamma_ratio_err`, the heated `<v^2>`, collisions and time.
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record([
            "dim",
            "state",
            "alpha",
            "particles",
            "replicas",
            "collisions_per_particle",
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
