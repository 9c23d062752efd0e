//! DSMC against the Sonine solution and against itself: the elastic Maxwellian, agreement at
//! alpha = 0.9, the heated stationary temperature, reproducibility, and honest error bars.

use sonine::dsmc::{DsmcResult, DsmcSetup};
use sonine::expansion::derived::collision_prefactor;
use sonine::expansion::equations::{Scheme, State};
use sonine::solve::Expansion;
use sonine::{Dimension, Restitution};

fn run(d: u32, state: State, alpha: &str, seed: u64) -> DsmcResult {
    DsmcSetup {
        dim: Dimension::integer(d).unwrap(),
        state,
        alpha: Restitution::parse(alpha).unwrap(),
        particles: 2_500,
        collisions_per_particle: 200,
        relaxation: 20,
        replicas: 16,
        seed,
    }
    .run()
    .unwrap()
}

fn sonine(d: u32, state: State, alpha: &str) -> Vec<f64> {
    Expansion::double(&Dimension::integer(d).unwrap(), state, Scheme::Nonlinear, 8)
        .unwrap()
        .solve(&[Restitution::parse(alpha).unwrap()])
        .unwrap()
        .remove(0)
        .coefficients()
        .unwrap()
        .to_vec()
}

#[test]
fn elastic_gas_is_maxwellian() {
    let r = run(3, State::Cooling, "1", 3);
    for e in &r.a[..2] {
        assert!(e.value.abs() < 4.0 * e.error, "{e:?}");
        assert!(e.error < 2e-3);
    }
    assert!(r.gamma_ratio.is_none());
    // the histogram of c is the Maxwellian's, bin by bin (bin averages on both sides: at
    // c = 0.05 the Maxwellian at the bin centre would be 25% low)
    let mut out = Vec::new();
    r.write_histogram(&mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    let mut checked = 0;
    for line in text.lines().skip(1) {
        let cells: Vec<f64> = line
            .split(',')
            .map(|x| x.parse().unwrap_or(f64::NAN))
            .collect();
        if cells[0] < 2.5 {
            assert!(
                (cells[3] - 1.0).abs() < 0.05,
                "c = {}: ratio {}",
                cells[0],
                cells[3]
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 25);
}

#[test]
fn agrees_with_the_converged_sonine_solution_at_alpha_0_9() {
    for d in [2, 3] {
        for state in [State::Cooling, State::Heated] {
            let r = run(d, state, "0.9", 5);
            // the heated noise's bound held throughout
            assert_eq!(r.violations, 0);
            let a = sonine(d, state, "0.9");
            for (k, e) in r.a[..2].iter().enumerate() {
                assert!(
                    (e.value - a[k]).abs() < 4.0 * e.error,
                    "d={d} {state} a_{}: DSMC {e:?}, Sonine {}",
                    k + 2,
                    a[k]
                );
            }
            // the cooling rate of the truncated distribution
            let g = r.gamma_ratio.unwrap();
            let tensor_gamma =
                Expansion::double(&Dimension::integer(d).unwrap(), state, Scheme::Nonlinear, 8)
                    .unwrap()
                    .solve(&[Restitution::parse("0.9").unwrap()])
                    .unwrap()[0]
                    .gamma_ratio()
                    .unwrap();
            assert!(
                (g.value - tensor_gamma).abs() < 4.0 * g.error + 1e-3,
                "d={d} {state}: {g:?} vs {tensor_gamma}"
            );
        }
    }
}

/// Heated: `<v^2> = (d/2) v_0^2` with `v_0^3 = d xi_0^2 / mu_2` (`theory.md#eq-stat`, `xi_0^2 = 1`) and
/// `mu_2 = K_d (eps/2) gamma_ratio` of the converged Sonine solution.
#[test]
fn heated_temperature_reaches_the_stationary_value() {
    let dim = Dimension::integer(3).unwrap();
    let r = run(3, State::Heated, "0.8", 7);
    let gamma = Expansion::double(&dim, State::Heated, Scheme::Nonlinear, 8)
        .unwrap()
        .solve(&[Restitution::parse("0.8").unwrap()])
        .unwrap()[0]
        .gamma_ratio()
        .unwrap();
    let mu2 = collision_prefactor(&dim) * 0.5 * (1.0 - 0.64) * gamma;
    let v0 = (3.0 / mu2).powf(1.0 / 3.0);
    let predicted = 1.5 * v0 * v0;
    let m = r.mean_square_speed.unwrap();
    assert!(
        (m.value - predicted).abs() < 4.0 * m.error + 2e-3 * predicted,
        "{m:?} vs {predicted}"
    );
    // elastic: no stationary temperature to report, but the scaled distribution is Maxwellian
    let elastic = run(3, State::Heated, "1", 7);
    assert!(elastic.mean_square_speed.is_none() && elastic.gamma_ratio.is_none());
    assert!(elastic.a[0].value.abs() < 4.0 * elastic.a[0].error);
}

#[test]
fn same_seed_same_numbers_on_any_thread_count() {
    let setup = DsmcSetup {
        dim: Dimension::integer(2).unwrap(),
        state: State::Heated,
        alpha: Restitution::parse("0.7").unwrap(),
        particles: 2000,
        collisions_per_particle: 40,
        relaxation: 5,
        replicas: 3,
        seed: 11,
    };
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| setup.run().unwrap())
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(format!("{:?}", one.a), format!("{:?}", two.a));
    assert_eq!(one.histogram, two.histogram);
    let other = DsmcSetup {
        seed: 12,
        ..setup.clone()
    }
    .run()
    .unwrap();
    assert_ne!(format!("{:?}", one.a), format!("{:?}", other.a));
}

/// Across 20 seeds the spread of `a_2` matches the reported error within a factor 1.5
/// (20 × 2.2e6 collisions, a few seconds on two cores).
#[test]
fn error_bars_are_honest() {
    let runs: Vec<DsmcResult> = (100..120)
        .map(|s| run(3, State::Cooling, "0.8", s))
        .collect();
    let values: Vec<f64> = runs.iter().map(|r| r.a[0].value).collect();
    let mean = values.iter().sum::<f64>() / 20.0;
    let spread = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 19.0).sqrt();
    let reported = runs.iter().map(|r| r.a[0].error).sum::<f64>() / 20.0;
    assert!(
        spread / reported < 1.5 && reported / spread < 1.5,
        "spread {spread:e}, reported {reported:e}"
    );
}

/// A small `sonine compare`: one row per alpha, DSMC within 4 errors of the converged Sonine
/// value where the heated series converges.
#[test]
fn small_comparison() {
    use sonine::analysis::compare::Comparison;
    use sonine::dsmc::DsmcSize;
    let size = DsmcSize {
        particles: 500,
        collisions_per_particle: 100,
        relaxation: 10,
        replicas: 16,
        seed: 2,
    };
    let alphas = Restitution::parse_list("0.5,0.9").unwrap();
    let c = Comparison::run(
        &Dimension::integer(2).unwrap(),
        State::Heated,
        &alphas,
        &size,
    )
    .unwrap();
    let mut out = Vec::new();
    c.write(&mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    assert_eq!(text.lines().count(), 3);
    assert!(
        text.lines()
            .next()
            .unwrap()
            .starts_with("alpha,dsmc_a2,dsmc_a2_err,dsmc_a3,dsmc_a3_err,a2_paper")
    );
    for (i, d) in c.dsmc.iter().enumerate() {
        let best = c.study.verdict(Scheme::Nonlinear, i).estimate.unwrap();
        assert!(
            (d.a[0].value - best).abs() < 4.0 * d.a[0].error,
            "alpha {}: {:?} vs {best}",
            alphas[i],
            d.a[0]
        );
    }
}

#[test]
fn a_comparison_refuses_its_dsmc_size_before_solving() {
    use sonine::analysis::compare::Comparison;
    use sonine::dsmc::DsmcSize;
    let size = |particles, replicas| DsmcSize {
        particles,
        collisions_per_particle: 40,
        relaxation: 5,
        replicas,
        seed: 1,
    };
    let alphas = Restitution::parse_list("0.5,0.9").unwrap();
    let d3 = Dimension::integer(3).unwrap();
    for (bad, parameter) in [(size(8, 2), "particles"), (size(1000, 65), "replicas")] {
        let err = bad.check_at(&d3, State::Cooling, &alphas).unwrap_err();
        assert_eq!(err.parameter().unwrap().parameter, parameter, "{err}");
        // Comparison::run refuses it the same way (the Sonine study is not run first)
        let err = Comparison::run(&d3, State::Cooling, &alphas, &bad).unwrap_err();
        assert_eq!(err.parameter().unwrap().parameter, parameter, "{err}");
    }
    let half = Dimension::parse("5/2").unwrap();
    let err = size(1000, 2)
        .check_at(&half, State::Cooling, &alphas)
        .unwrap_err();
    assert_eq!(err.parameter().unwrap().parameter, "dim");
    assert!(size(1000, 2).check_at(&d3, State::Heated, &alphas).is_ok());
    // the DSMC setup itself: the same check as its run
    let setup = size(8, 1).setup(&d3, State::Cooling, &alphas[0]);
    assert!(setup.check().is_err() && setup.run().is_err());
}

/// A run's collisions and the estimate of its time that the command line prints before a long
/// run: `(relaxation + measured) N / 2` collisions per replica; the estimate grows with them
/// and is above a minute for a run of 10^10 collisions, below a second for the tests' runs.
#[test]
fn a_run_knows_its_size_and_about_its_time() {
    use sonine::dsmc::DsmcSize;
    let d3 = Dimension::integer(3).unwrap();
    let alpha = Restitution::parse("0.5").unwrap();
    let small = DsmcSize::new(1000, 40, 10, 2, 1)
        .unwrap()
        .setup(&d3, State::Cooling, &alpha);
    assert_eq!(small.collisions(), 2.0 * 50.0 * 1000.0 / 2.0);
    assert!(small.estimated_seconds() < 1.0);
    let large =
        DsmcSize::new(100_000, 100_000, 50, 2, 1)
            .unwrap()
            .setup(&d3, State::Cooling, &alpha);
    assert!(large.collisions() > 1e10);
    assert!(
        large.estimated_seconds() > 60.0,
        "{}",
        large.estimated_seconds()
    );
    // heated: the noise brought up to the present at every read costs more per collision
    let heated =
        DsmcSize::new(100_000, 100_000, 50, 2, 1)
            .unwrap()
            .setup(&d3, State::Heated, &alpha);
    assert!(heated.estimated_seconds() > 2.0 * large.estimated_seconds());
}

/// Coverage of the error bars over 100 seeds (16 replicas × 500 particles × 40 collisions per
/// particle, heated, alpha = 0.5, d = 3): the error bars are the replica means' standard
/// errors, so `z = (a_2 - mean over seeds) / err` follows Student's t with 15 degrees of
/// freedom — rms `sqrt(15/13) = 1.07`, 6.4 % beyond 2, 0.9 % beyond 3. The rms of z over the
/// 100 seeds must lie in 0.85..1.25 and at most 14 seeds beyond 2 (the block errors of before
/// gave an rms of 1.35). About 15 s on two cores.
#[test]
fn error_bars_cover_over_100_seeds() {
    let values: Vec<(f64, f64)> = (1..=100)
        .map(|seed| {
            let r = DsmcSetup {
                dim: Dimension::integer(3).unwrap(),
                state: State::Heated,
                alpha: Restitution::parse("0.5").unwrap(),
                particles: 500,
                collisions_per_particle: 40,
                relaxation: 30,
                replicas: 16,
                seed,
            }
            .run()
            .unwrap();
            (r.a[0].value, r.a[0].error)
        })
        .collect();
    let mean = values.iter().map(|v| v.0).sum::<f64>() / 100.0;
    let z: Vec<f64> = values.iter().map(|(v, e)| (v - mean) / e).collect();
    let rms = (z.iter().map(|z| z * z).sum::<f64>() / 100.0).sqrt();
    let beyond_2 = z.iter().filter(|z| z.abs() > 2.0).count();
    assert!((0.85..1.25).contains(&rms), "rms z = {rms}");
    assert!(beyond_2 <= 14, "{beyond_2} of 100 seeds beyond 2 sigma");
}
