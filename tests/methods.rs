//! The three builders of the collision moments: quadrature reaches the exact tensor to
//! rounding, Monte Carlo is unbiased with honest, n^{-1/2} standard errors and reproducible on
//! any thread count, and the linear scope builds only what it needs.

use sonine::analysis::convergence::{MethodStudy, default_settings};
use sonine::expansion::collision::{CollisionMoments, CollisionTensor, Scope};
use sonine::expansion::equations::{Scheme, State};
use sonine::method::Method;
use sonine::solve::{Expansion, Precision};
use sonine::{Dimension, Restitution, Truncation, method::montecarlo, method::quadrature};

fn entries(m: &CollisionMoments<f64>) -> Vec<f64> {
    m.mu.iter()
        .flatten()
        .flatten()
        .chain(m.cooling.iter().flatten())
        .copied()
        .collect()
}

#[test]
fn quadrature_with_enough_nodes_equals_exact_to_1e_13_on_every_entry() {
    // N = 10 as well: the `t` and `P` rules are capped where their degrees make them exact
    // (`ceil((3N + 1)/2)`, `N + 1`; `N` would do for `P`), so a `t` rule one node short or a
    // `P` rule two short fails here
    for (order, alphas) in [(6, &["0.3", "0.8", "1"][..]), (10, &["0.5"][..])] {
        let t = Truncation::new(order).unwrap();
        for d in [2, 3] {
            let dim = Dimension::integer(d).unwrap();
            let tensor = CollisionTensor::build(&dim, t, Scope::Quadratic);
            for alpha in alphas {
                let alpha = Restitution::parse(alpha).unwrap();
                let exact = entries(&tensor.at::<f64>(&alpha));
                let nodes = Method::exact_nodes(t);
                let quad = entries(
                    &quadrature::moments(&dim, t, Scope::Quadratic, &alpha, nodes).unwrap(),
                );
                for (k, (q, e)) in quad.iter().zip(&exact).enumerate() {
                    // exact zeros (M_2 at alpha = 1): double-double rounding only
                    let tolerance = if *e == 0.0 { 1e-25 } else { 1e-13 * e.abs() };
                    assert!(
                        (q - e).abs() <= tolerance,
                        "d={d} N={order} alpha={alpha} entry {k}: {q} vs {e}"
                    );
                }
                // too few nodes is visibly wrong: the rules are not silently padded
                let coarse = entries(
                    &quadrature::moments(&dim, t, Scope::Quadratic, &alpha, nodes / 3).unwrap(),
                );
                let worst = coarse
                    .iter()
                    .zip(&exact)
                    .map(|(q, e)| (q - e).abs())
                    .fold(0.0, f64::max);
                assert!(
                    worst > 1e-6,
                    "{} nodes cannot be exact at N = {order}",
                    nodes / 3
                );
            }
        }
    }
}

#[test]
fn quadrature_in_real_dimension() {
    // d = 5/2: the perpendicular rule is a generalized Laguerre rule with parameter -1/4
    let t = Truncation::new(4).unwrap();
    let dim = Dimension::parse("5/2").unwrap();
    let alpha = Restitution::parse("0.6").unwrap();
    let exact = entries(&CollisionTensor::build(&dim, t, Scope::Quadratic).at::<f64>(&alpha));
    let quad = entries(
        &quadrature::moments(&dim, t, Scope::Quadratic, &alpha, Method::exact_nodes(t)).unwrap(),
    );
    for (q, e) in quad.iter().zip(&exact) {
        assert!((q - e).abs() <= 1e-13 * e.abs().max(1e-300), "{q} vs {e}");
    }
}

#[test]
fn monte_carlo_is_within_4_standard_errors_and_errors_shrink_as_n_to_the_minus_half() {
    let t = Truncation::new(4).unwrap();
    for d in [2, 3] {
        let dim = Dimension::integer(d).unwrap();
        let alpha = Restitution::parse("0.5").unwrap();
        let exact = entries(&CollisionTensor::build(&dim, t, Scope::Quadratic).at::<f64>(&alpha));
        let small = montecarlo::moments(&dim, t, Scope::Quadratic, &alpha, 100_000, 7).unwrap();
        let large = montecarlo::moments(&dim, t, Scope::Quadratic, &alpha, 400_000, 7).unwrap();
        for mc in [&small, &large] {
            let (mean, err) = (entries(&mc.mean), entries(&mc.stderr));
            for (k, ((m, s), e)) in mean.iter().zip(&err).zip(&exact).enumerate() {
                if *s == 0.0 {
                    // entries the scheme does not touch, and M_2 at alpha = 1 only
                    assert_eq!(*m, *e);
                    continue;
                }
                assert!(
                    (m - e).abs() <= 4.0 * s,
                    "d={d} n={} entry {k}: {m} ± {s} vs {e}",
                    mc.samples
                );
            }
        }
        // 4x the samples: every standard error about halves
        let ratios: Vec<f64> = entries(&small.stderr)
            .iter()
            .zip(entries(&large.stderr))
            .filter(|(a, _)| **a > 0.0)
            .map(|(a, b)| a / b)
            .collect();
        let mut sorted = ratios.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        assert!(
            (1.8..2.2).contains(&median),
            "d={d}: median stderr ratio {median}"
        );
        assert!(
            sorted[0] > 1.4 && sorted[sorted.len() - 1] < 2.8,
            "d={d}: ratios {sorted:?}"
        );
    }
}

#[test]
fn monte_carlo_is_reproducible_on_any_thread_count() {
    let t = Truncation::new(3).unwrap();
    let dim = Dimension::integer(3).unwrap();
    let alpha = Restitution::parse("0.7").unwrap();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| montecarlo::moments(&dim, t, Scope::Quadratic, &alpha, 50_000, 42).unwrap())
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(entries(&one.mean), entries(&two.mean));
    assert_eq!(entries(&one.stderr), entries(&two.stderr));
    let other_seed = montecarlo::moments(&dim, t, Scope::Quadratic, &alpha, 50_000, 43).unwrap();
    assert_ne!(entries(&one.mean), entries(&other_seed.mean));
}

#[test]
fn linear_scope_builds_only_the_first_row() {
    let t = Truncation::new(4).unwrap();
    let dim = Dimension::integer(2).unwrap();
    let alpha = Restitution::parse("0.4").unwrap();
    let full = quadrature::moments(&dim, t, Scope::Quadratic, &alpha, 13).unwrap();
    let lin = quadrature::moments(&dim, t, Scope::Linear, &alpha, 13).unwrap();
    let mc = montecarlo::moments(&dim, t, Scope::Linear, &alpha, 10_000, 1)
        .unwrap()
        .mean;
    for m in [&lin, &mc] {
        for q in 0..t.order() {
            for i in 0..t.order() {
                for j in 0..t.order() {
                    if i == 0 || j == 0 {
                        if std::ptr::eq(m, &lin) {
                            assert_eq!(m.mu[q][i][j], full.mu[q][i][j]);
                        }
                    } else {
                        assert_eq!(
                            m.mu[q][i][j], 0.0,
                            "entry ({i},{j}) outside the linear scope"
                        );
                    }
                }
            }
        }
    }
}

/// Solutions from quadrature equal the exact ones; Monte Carlo ones carry jackknife errors that
/// cover the exact value.
#[test]
fn solves_by_every_method() {
    let t = Truncation::new(3).unwrap();
    let alphas = Restitution::parse_list("0.3,0.9").unwrap();
    for scheme in [Scheme::Linear, Scheme::Nonlinear] {
        let make = |method| {
            Expansion::new(Dimension::integer(3).unwrap(), State::Heated, t.order())
                .unwrap()
                .with_scheme(scheme)
                .with_precision(Precision::Double)
                .unwrap()
                .with_method(method)
        };
        let exact = make(Method::Exact).solve(&alphas).unwrap();
        let quad = make(Method::Quadrature { nodes: 10 })
            .solve(&alphas)
            .unwrap();
        let mc = make(Method::MonteCarlo {
            samples: 400_000,
            seed: 3,
        })
        .solve(&alphas)
        .unwrap();
        for ((e, q), m) in exact.iter().zip(&quad).zip(&mc) {
            let (e, q, m) = (e.coefficients().unwrap(), q.coefficients().unwrap(), m);
            for (x, y) in e.iter().zip(q) {
                assert!(
                    (x - y).abs() <= 1e-13 * x.abs(),
                    "{scheme}: quadrature {y} vs exact {x}"
                );
            }
            let errors = m.errors().expect("Monte Carlo rows carry errors");
            for ((x, y), s) in e.iter().zip(m.coefficients().unwrap()).zip(errors) {
                assert!(
                    *s > 0.0 && (x - y).abs() <= 4.0 * s,
                    "{scheme}: Monte Carlo {y} ± {s} vs exact {x}"
                );
            }
        }
    }
}

/// The error-against-time study: quadrature saturates at rounding, the Monte Carlo standard
/// error falls as samples^{-1/2} (slope against the sample count, which unlike time is exact).
#[test]
fn method_study_shows_saturation_and_the_half_power_law() {
    let t = Truncation::new(4).unwrap();
    let expansion = Expansion::new(Dimension::integer(3).unwrap(), State::Cooling, t.order())
        .unwrap()
        .with_scheme(Scheme::Linear)
        .with_precision(Precision::Double)
        .unwrap();
    let alpha = Restitution::parse("0.5").unwrap();
    let settings: Vec<Method> = default_settings(t, 1)
        .into_iter()
        .filter(|m| !matches!(m, Method::MonteCarlo { samples, .. } if *samples > 300_000))
        .collect();
    // each setting reported once, in order, as its point is done (the CLI's progress bar)
    let reported = std::cell::RefCell::new(Vec::new());
    let study = MethodStudy::run_reporting(&expansion, &alpha, &settings, &|m| {
        reported.borrow_mut().push(m.clone())
    })
    .unwrap();
    assert_eq!(reported.into_inner(), settings);
    let quad: Vec<_> = study
        .points
        .iter()
        .filter(|p| p.method.name() == "quadrature")
        .collect();
    let exact_from = quad
        .iter()
        .position(|p| p.tensor_error <= 4.0 * f64::EPSILON)
        .expect("quadrature reaches rounding");
    assert!(
        quad[exact_from..]
            .iter()
            .all(|p| p.worst_coefficient_error().unwrap() <= 1e-12)
    );
    assert!(quad[0].tensor_error > 1e-2);
    let mc: Vec<(f64, f64)> = study
        .points
        .iter()
        .filter_map(|p| match p.method {
            Method::MonteCarlo { samples, .. } if samples >= 16_000 => {
                Some(((samples as f64).ln(), p.tensor_stderr.unwrap().ln()))
            }
            _ => None,
        })
        .collect();
    let n = mc.len() as f64;
    let (mx, my) = (
        mc.iter().map(|p| p.0).sum::<f64>() / n,
        mc.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let slope = mc.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / mc.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    assert!(
        (slope + 0.5).abs() < 0.1,
        "stderr slope against samples: {slope}"
    );
    let fastest = study.fastest(&[1e-9]);
    let quad_hit = fastest
        .iter()
        .find(|(name, _, _)| *name == "quadrature")
        .unwrap();
    assert!(quad_hit.2.is_some());
}

/// Monte Carlo error bars are honest across seeds: at 65 536 samples (N = 2 and 3, d = 3,
/// HCS, alpha = 0.5) the spread of `a_2` over 20 seeds is within a factor 1.6 of the mean
/// reported jackknife error; fewer samples than `MIN_SAMPLES` are refused, and a row whose
/// largest error exceeds a tenth of the solution is not printed as converged.
#[test]
fn monte_carlo_error_bars_are_honest_across_seeds() {
    use sonine::solve::Status;
    let dim = Dimension::integer(3).unwrap();
    let alpha = Restitution::parse_list("0.5").unwrap();
    let run = |order: usize, samples: u64, seed: u64| {
        Expansion::new(dim.clone(), State::Cooling, order)
            .unwrap()
            .with_scheme(Scheme::Linear)
            .with_precision(Precision::Double)
            .unwrap()
            .with_method(Method::MonteCarlo { samples, seed })
            .solve(&alpha)
    };
    for order in [2, 3] {
        let rows: Vec<_> = (1..=20)
            .map(|seed| run(order, 65_536, seed).unwrap().remove(0))
            .collect();
        assert!(rows.iter().all(|r| r.converged()));
        let a: Vec<f64> = rows.iter().map(|r| r.coefficients().unwrap()[0]).collect();
        let mean = a.iter().sum::<f64>() / 20.0;
        let spread = (a.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 19.0).sqrt();
        let reported = rows.iter().map(|r| r.errors().unwrap()[0]).sum::<f64>() / 20.0;
        let ratio = spread / reported;
        assert!(
            (1.0 / 1.6..1.6).contains(&ratio),
            "N = {order}: spread / error = {ratio}"
        );
        // omega_ratio is a number (it was NaN: the frequency entries were never sampled)
        assert!(
            rows.iter()
                .all(|r| r.derived().unwrap().omega_ratio.is_finite())
        );
    }
    assert!(run(2, 4095, 1).is_err());
    let small = run(3, 4096, 1).unwrap().remove(0);
    assert!(
        matches!(small.status(), Status::Unresolved { .. }),
        "{:?}",
        small.status()
    );
}

/// With an approximate tensor the nonlinear rows follow the exact physical branch: where it
/// is lost (d = 2, HCS, N = 8, below alpha = 0.437) quadrature and Monte Carlo report the same
/// status instead of a spurious root (quadrature used to print a_2 = -1.296 / -1.496 as
/// converged there), and where it exists quadrature lands on its root.
#[test]
fn approximate_methods_follow_the_exact_branch() {
    use sonine::solve::Status;
    let dim = Dimension::integer(2).unwrap();
    let alphas = Restitution::parse_list("0,0.2,0.6").unwrap();
    let run = |method: Method| {
        Expansion::new(dim.clone(), State::Cooling, 8)
            .unwrap()
            .with_scheme(Scheme::Nonlinear)
            .with_precision(Precision::Double)
            .unwrap()
            .with_method(method)
            .solve(&alphas)
            .unwrap()
    };
    let exact = run(Method::Exact);
    for method in [
        Method::Quadrature { nodes: 25 },
        Method::MonteCarlo {
            samples: 100_000,
            seed: 3,
        },
    ] {
        let rows = run(method.clone());
        for (row, reference) in rows.iter().zip(&exact).take(2) {
            assert!(
                matches!(row.status(), Status::BranchLost { .. }),
                "{method}: {:?}",
                row.status()
            );
            assert_eq!(row.status(), reference.status());
        }
    }
    let quadrature = run(Method::Quadrature { nodes: 25 });
    let (x, y) = (
        quadrature[2].coefficients().unwrap(),
        exact[2].coefficients().unwrap(),
    );
    assert!((x[0] - y[0]).abs() < 1e-12, "{} vs {}", x[0], y[0]);
}

/// The standardized errors `z = (a_2 - exact) / a_2_err` of Monte Carlo rows over `seeds`
/// seeds (2^18 samples; d = 3, HCS, alpha = 0.2), for each (order, scheme): the fractions
/// within one, two and three errors must be the normal's 68.3 %, 95.4 % and 99.7 %, each
/// within 2 %, and the mean (the bias, in errors) within `3 / sqrt(seeds)`.
fn assert_coverage(configurations: &[(usize, Scheme)], seeds: u64) {
    let dim = Dimension::integer(3).unwrap();
    let alpha = Restitution::parse_list("0.2").unwrap();
    for &(order, scheme) in configurations {
        let expansion = Expansion::new(dim.clone(), State::Cooling, order)
            .unwrap()
            .with_scheme(scheme)
            .with_precision(Precision::Double)
            .unwrap();
        let exact = expansion.solve(&alpha).unwrap()[0].coefficients().unwrap()[0];
        let z: Vec<f64> = (1..=seeds)
            .map(|seed| {
                let row = expansion
                    .clone()
                    .with_method(Method::MonteCarlo {
                        samples: 1 << 18,
                        seed,
                    })
                    .solve(&alpha)
                    .unwrap()
                    .remove(0);
                let (Some(a), Some(e)) = (row.coefficients(), row.errors()) else {
                    panic!("seed {seed}: {:?}", row.status())
                };
                (a[0] - exact) / e[0]
            })
            .collect();
        let within = |k: f64| z.iter().filter(|v| v.abs() < k).count() as f64 / seeds as f64;
        let bias = z.iter().sum::<f64>() / seeds as f64;
        let (one, two, three) = (within(1.0), within(2.0), within(3.0));
        eprintln!("N = {order} {scheme:?}: {one:.3} {two:.3} {three:.4} bias {bias:+.3}");
        assert!((one - 0.6827).abs() < 0.02, "N = {order} {scheme:?}: {one}");
        assert!((two - 0.9545).abs() < 0.02, "N = {order} {scheme:?}: {two}");
        assert!(
            (three - 0.9973).abs() < 0.02,
            "N = {order} {scheme:?}: {three}"
        );
        let limit = 3.0 / (seeds as f64).sqrt();
        assert!(bias.abs() < limit, "N = {order} {scheme:?}: bias {bias}");
    }
}

/// Monte Carlo error bars cover at the normal's rates, and the bias-corrected coefficients
/// carry no bias (the bars were 4-24 % too small, and `a_2` biased by +0.2 to +0.34 errors):
/// 400 seeds, N = 2 linear and N = 3 nonlinear.
#[test]
fn monte_carlo_error_bars_cover_at_nominal_rates() {
    assert_coverage(&[(2, Scheme::Linear), (3, Scheme::Nonlinear)], 400);
}

/// [`monte_carlo_error_bars_cover_at_nominal_rates`] over 1000 seeds in all four (order,
/// scheme) pairs: about 8 minutes on two cores, so not in the default run (`cargo test
/// --release --test methods -- --ignored`).
#[test]
#[ignore]
fn monte_carlo_error_bars_cover_at_nominal_rates_in_depth() {
    assert_coverage(
        &[
            (2, Scheme::Linear),
            (3, Scheme::Linear),
            (2, Scheme::Nonlinear),
            (3, Scheme::Nonlinear),
        ],
        1000,
    );
}
