//! The particles of one replica and what happens to them: the collision by majorant thinning
//! (`eq:collr`), the cooling state's rescaling, the heated state's white-noise kicks
//! (`eq:fp`), and the snapshot of the Sonine coefficients `a_2, a_3, a_4`.

use super::{HISTOGRAM_BINS, HISTOGRAM_MAX};
use crate::error::Result;
use crate::expansion::basis::SonineBasis;
use crate::params::{Dimension, Truncation};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

/// The cooling state's rescalings between two full recentrings (mean velocity removed): the
/// rescalings amplify the rounding-level mean velocity, by at most about `1.2` per sweep
/// (alpha = 0), so it stays negligible over this many.
const RECENTER_EVERY: usize = 8;

/// `S_2, S_3, S_4` in powers of `x = c^2`, with their norms `N_k`: from the moments
/// `m_j = <c^2j>` (`m_0 = 1`, `m_1 = d/2`), `a_k = sum_j [x^j] S_k m_j / N_k`. Written out
/// with `(d/2)_k` the Maxwellian's `<c^2k>`, this is
/// `a_2 = m_2/(d/2)_2 - 1`, `a_3 = 1 + 3 a_2 - m_3/(d/2)_3`,
/// `a_4 = m_4/(d/2)_4 - 1 - 6 a_2 + 4 a_3` (`m_k/(d/2)_k = sum_j C(k,j) (-1)^j a_j`).
pub(super) struct SonineMoments {
    pub(super) polynomials: Vec<(Vec<f64>, f64)>,
}

impl SonineMoments {
    /// For dimension `dim`.
    pub(super) fn new(dim: &Dimension) -> Result<Self> {
        let basis = SonineBasis::new(dim, Truncation::new(4)?);
        let polynomials = (2..=4)
            .map(|k| (basis.coefficients_f64(k), basis.norm(k).to_f64().value()))
            .collect();
        Ok(SonineMoments { polynomials })
    }

    /// `a_2, a_3, a_4` from the moments `<c^0>, <c^2>, .., <c^8>`.
    pub(super) fn coefficients(&self, moments: &[f64; 5]) -> [f64; 3] {
        [0, 1, 2].map(|k| {
            let (c, norm) = &self.polynomials[k];
            c.iter().zip(moments).map(|(c, m)| c * m).sum::<f64>() / norm
        })
    }
}

/// The particles of one replica in `D` dimensions (a const parameter: every loop over the
/// components is unrolled).
pub(super) struct Gas<const D: usize> {
    pub(super) particles: Vec<Particle<D>>,
    pub(super) alpha: f64,
    /// `>= max_i |v_i|`: the bound of the speed-proportional draw.
    pub(super) max_speed: f64,
    /// `sum_i |v_i|`, kept up to date by the collisions (it sets the trial rate).
    pub(super) speed_sum: f64,
    /// `beta_1 = ∫ (ĝ.s)_+ ds` (`eq:beta`).
    pub(super) beta_1: f64,
    pub(super) time: f64,
    /// `sum_i v_i^2`, kept up to date by the collisions.
    pub(super) energy: f64,
    /// Calls of [`Gas::rescale`] so far.
    pub(super) rescales: usize,
}

/// One particle: its velocity and speed side by side, so that a collision partner's speed (the
/// majorant's weight, read for every candidate) and velocity come in one cache line (32 bytes
/// in 3D) — at 10^5..10^6 particles the candidate draws are random reads beyond L1.
#[derive(Clone, Copy, Debug)]
#[repr(C)]
pub(super) struct Particle<const D: usize> {
    pub(super) v: [f64; D],
    /// `|v|`, the pair majorant's weight.
    pub(super) speed: f64,
}

/// `2^-32`: a 32-bit word as a uniform number in `[0, 1)`.
const UNIT_32: f64 = 1.0 / 4_294_967_296.0;

/// A standard normal draw, `rand_distr`'s ziggurat called as `Distribution::sample`, inlined:
/// called through `Rng::sample` (which wraps it) it was not inlined into the white-noise
/// kicks' loop, and they took 1.45 times as long (`farm-bench`, the same numbers drawn).
#[inline(always)]
fn normal<R: Rng>(rng: &mut R) -> f64 {
    StandardNormal.sample(rng)
}

pub(super) fn dot<const D: usize>(x: &[f64; D], y: &[f64; D]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

impl<const D: usize> Gas<D> {
    /// `N` particles from a Maxwellian, centred, at `<v^2> = d/2`.
    pub(super) fn maxwellian<R: Rng>(n: usize, alpha: f64, beta_1: f64, rng: &mut R) -> Self {
        let mut gas = Gas {
            particles: (0..n)
                .map(|_| Particle {
                    v: std::array::from_fn(|_| normal(rng) * std::f64::consts::FRAC_1_SQRT_2),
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

    pub(super) fn n(&self) -> usize {
        self.particles.len()
    }

    pub(super) fn mean_square(&self) -> f64 {
        self.energy / self.n() as f64
    }

    /// Remove the mean velocity and, with `target`, rescale to `<v^2> = target`; recompute the
    /// energy, the speeds, their bound and their sum exactly. Two passes over the velocities.
    pub(super) fn recenter(&mut self, target: Option<f64>) {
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
    pub(super) fn rescale(&mut self, target: f64) {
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
    /// velocity (`eq:fp`), then the total momentum removed. Kept out of the sweep (inlined
    /// there, the heated run was measured 3 to 20 % slower), and apart from
    /// [`Gas::recenter`] (fusing the kicks with its first pass was 15 % slower).
    #[inline(never)]
    pub(super) fn kick<R: Rng>(&mut self, rng: &mut R, dt: f64) {
        let sd = dt.sqrt();
        for p in self.particles.iter_mut() {
            for x in p.v.iter_mut() {
                *x += sd * normal(rng);
            }
        }
        self.recenter(None);
    }

    /// One snapshot: the Sonine coefficients `a_2, a_3, a_4` of the velocities scaled to
    /// `<c^2> = d/2` (from the moments `<c^2j>`, `j <= 4`), `<v^2>`, and the speeds `c` added
    /// to `histogram`.
    pub(super) fn snapshot(
        &self,
        sonine: &SonineMoments,
        histogram: &mut [f64],
    ) -> ([f64; 3], f64) {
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

    /// `count` collisions ([`Gas::collide`]), each one's energy loss added to `loss` in turn.
    pub(super) fn collide_many<R: Rng>(&mut self, count: usize, rng: &mut R, loss: &mut f64) {
        for _ in 0..count {
            *loss += self.collide(rng);
        }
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
    pub(super) fn collide<R: Rng>(&mut self, rng: &mut R) -> f64 {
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
            // through `Rng::sample`, a call: inlined ([`normal`]), the collision was measured
            // 5 % slower (criterion `dsmc/d3_one_core_205k_collisions`, 25.5 against 24.0 ms)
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

#[cfg(test)]
mod tests;
