//! The collision law and the snapshot of one replica, checked against their closed forms.

use super::*;
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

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
    let mut gas = Gas::<D>::maxwellian(2, alpha, 1.0, false, &mut rng);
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
    let mut gas = Gas::<3>::maxwellian(200, 0.0, std::f64::consts::PI, false, &mut rng);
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
    let mut gas = Gas::<D>::maxwellian(5000, 0.5, 1.0, false, &mut rng);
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
    // the finite gas's correction, (M/2)_k / (M/2)^k with M = (N - 1) d
    let half_m = 4999.0 * half_d;
    let maxwell = |k: i32| {
        (0..k)
            .map(|j| (half_d + j as f64) * half_m / (half_m + j as f64))
            .product::<f64>()
    };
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

/// The collision moments of a Maxwellian, `mu_p = -(d<v^p>/dt)_coll / v_0^(p+1)`, measured
/// on fresh Maxwellian gases over 0.05 collisions per particle (the shape has no time to
/// change), against the closed forms `mu_2 = K_d eps / 2` and
/// `mu_4 = K_d eps (d + 3/2 + alpha^2) / 2` (van Noije & Ernst's appendix, checked exactly
/// against the collision tensor in `tests/collision_tensor.rs`), d = 2, 3, 5; and the energy
/// lost per collision, `(1 - alpha^2) <(g.s)^2>/2` in `sum v^2`, against `(1 - alpha^2) v_0^2`
/// (for a Maxwellian the collision average of `(g.s)^2` is `2 v_0^2` in every dimension).
fn check_maxwellian_collision_moments<const D: usize>() {
    use crate::expansion::derived::{beta_1, collision_prefactor};
    let dim = Dimension::integer(D as u32).unwrap();
    let alpha = 0.6;
    let eps = 1.0 - alpha * alpha;
    let (n, per_batch, batches) = (4000, 100, 800);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
    let (mut mu2, mut mu4, mut loss) = (Vec::new(), Vec::new(), Vec::new());
    let power_sum = |gas: &Gas<D>, p: i32| {
        gas.particles
            .iter()
            .map(|q| dot(&q.v, &q.v).powi(p / 2))
            .sum::<f64>()
    };
    for _ in 0..batches {
        let mut gas = Gas::<D>::maxwellian(n, alpha, beta_1(&dim), false, &mut rng);
        let (s2, s4, t0) = (power_sum(&gas, 2), power_sum(&gas, 4), gas.time);
        let mut lost = 0.0;
        for _ in 0..per_batch {
            // the loss in units of v_0^3, v_0 = 1 to 0.01 % over the batch
            lost += gas.collide(&mut rng);
        }
        let dt = gas.time - t0;
        mu2.push((s2 - power_sum(&gas, 2)) / n as f64 / dt);
        mu4.push((s4 - power_sum(&gas, 4)) / n as f64 / dt);
        loss.push(lost / per_batch as f64);
    }
    let k = collision_prefactor(&dim);
    let d = D as f64;
    for (name, values, expected) in [
        ("mu_2", &mu2, k * eps / 2.0),
        ("mu_4", &mu4, k * eps * (d + 1.5 + alpha * alpha) / 2.0),
        ("loss per collision", &loss, eps),
    ] {
        let (mean, error) = crate::dsmc::standard_error(values);
        assert!(
            (mean - expected).abs() < 3.5 * error && error < 0.015 * expected,
            "d = {D}, {name}: {mean} ± {error}, closed form {expected}"
        );
    }
}

#[test]
fn maxwellian_collision_moments_are_the_closed_forms() {
    check_maxwellian_collision_moments::<2>();
    check_maxwellian_collision_moments::<3>();
    check_maxwellian_collision_moments::<5>();
}

/// An elastic gas of 100 particles started far from equilibrium (uniform velocity components,
/// `a_2 = -0.24` in 3D) relaxes to the Maxwellian: `a_2 = 0` within 3σ over 16 independent
/// gases, once the moments are corrected for the finite gas; uncorrected they would give the
/// sphere's `-2 / (M + 2) = -6.7e-3` (`M = 297`), which the test resolves by far more than 3σ.
#[test]
fn elastic_gas_relaxes_to_the_maxwellian() {
    let dim = Dimension::integer(3).unwrap();
    let sonine = SonineMoments::new(&dim).unwrap();
    let n = 100;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(9);
    let means: Vec<f64> = (0..16)
        .map(|_| {
            let mut gas = Gas::<3>::maxwellian(n, 1.0, std::f64::consts::PI, false, &mut rng);
            gas.set_velocities(
                (0..n)
                    .map(|_| std::array::from_fn(|_| rng.random::<f64>() - 0.5))
                    .collect(),
            );
            gas.recenter(Some(1.5));
            let mut histogram = vec![0.0; HISTOGRAM_BINS];
            let (start, _) = gas.snapshot(&sonine, &mut histogram);
            assert!(start[0] < -0.1, "far from equilibrium: {start:?}");
            let mut sum = 0.0;
            for sweep in 0..2020 {
                for _ in 0..n / 2 {
                    gas.collide(&mut rng);
                }
                gas.rescale(1.5);
                if sweep >= 20 {
                    sum += gas.snapshot(&sonine, &mut histogram).0[0];
                }
            }
            sum / 2000.0
        })
        .collect();
    let (mean, error) = crate::dsmc::standard_error(&means);
    let sphere = -2.0 / (297.0 + 2.0);
    assert!(mean.abs() < 3.0 * error, "a_2 = {mean} ± {error}");
    assert!(
        (mean - sphere).abs() > 5.0 * error,
        "a_2 = {mean} ± {error}"
    );
}
