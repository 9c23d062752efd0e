//! The tail-adapted basis (`sonine::tail`): its tensor against the exact Sonine tensor, its
//! quadrature, its limits and constraints, a second method (the converged Sonine series where
//! it converges) and the DSMC where the Sonine series does not.

use sonine::analysis::compare::DsmcSize;
use sonine::analysis::convergence::OrderStudy;
use sonine::expansion::collision::{CollisionTensor, Scope, position};
use sonine::expansion::equations::{Scheme, State};
use sonine::solve::SquareSystem;
use sonine::tail::{TailBasis, TailEquations, TailExpansion, TailStatus};
use sonine::{Dimension, Restitution, Truncation};

fn dim(d: u32) -> Dimension {
    Dimension::integer(d).unwrap()
}

fn alpha(text: &str) -> Restitution {
    Restitution::parse(text).unwrap()
}

/// `h_j = ∫_0^∞ e^{-c^2} S_j(c^2)^2 c^(d-1) dc = N_j Γ(d/2) / 2`.
fn gaussian_norm(d: f64, j: usize) -> f64 {
    let n = (0..j).fold(1.0, |acc, i| acc * (d / 2.0 + i as f64) / (i as f64 + 1.0));
    n * libm::tgamma(d / 2.0) / 2.0
}

/// With `w = e^{-c^2}` the basis is the Sonine basis, `P_j = (-1)^j S_j / sqrt(h_j)`, and
/// `T_p[j][k] pi^{-d} (-1)^{j+k} sqrt(h_j h_k) / K_d = M_p[j][k] / K_d` for every `j, k` in
/// `{0, 2, .., N}`: the collision-frame quadrature against the exact rational tensor.
#[test]
fn gaussian_weight_reproduces_the_exact_tensor() {
    for (d, order) in [(3u32, 6usize), (2, 6), (3, 10)] {
        let df = d as f64;
        let exact =
            CollisionTensor::build(&dim(d), Truncation::new(order).unwrap(), Scope::Quadratic);
        let basis = TailBasis::with_points(df, State::Cooling, None, order, 12);
        for a in ["0", "0.5", "0.9"] {
            let a = alpha(a);
            let m = exact.at::<f64>(&a);
            let t = basis.tensor(a.to_f64());
            let kd = 2.0 * std::f64::consts::PI.powf(df / 2.0)
                / libm::tgamma(df / 2.0)
                / (2.0 * std::f64::consts::PI).sqrt();
            let indices: Vec<usize> = std::iter::once(0).chain(2..=order).collect();
            let convert = |j: usize, k: usize, value: f64| {
                let sign = if (j + k) % 2 == 0 { 1.0 } else { -1.0 };
                value
                    * std::f64::consts::PI.powf(-df)
                    * sign
                    * (gaussian_norm(df, j) * gaussian_norm(df, k)).sqrt()
                    / kd
            };
            let mut worst = 0.0f64;
            for q in 1..=order {
                let reference = |j: usize, k: usize| {
                    if q == 1 {
                        m.cooling[position(j)][position(k)]
                    } else {
                        m.mu[q - 1][position(j)][position(k)]
                    }
                };
                let scale = indices
                    .iter()
                    .flat_map(|&j| indices.iter().map(move |&k| (j, k)))
                    .fold(0.0f64, |s, (j, k)| s.max(reference(j, k).abs()));
                for &j in &indices {
                    for &k in &indices {
                        let mine = if q == 1 {
                            t.cooling[j * t.size + k]
                        } else {
                            t.mu[q - 2][j * t.size + k]
                        };
                        worst = worst.max((convert(j, k, mine) - reference(j, k)).abs() / scale);
                    }
                }
            }
            assert!(
                worst < 1e-13,
                "d = {d}, N = {order}, alpha = {}: worst relative error {worst:e}",
                a
            );
        }
    }
}

/// The default quadrature (8 points per panel) and twice as many give the same solution at
/// degree 20 (to 1e-9, far below the error bars from the convergence in K).
#[test]
fn the_quadrature_is_converged() {
    for (d, state) in [(3, State::Cooling), (2, State::Cooling), (3, State::Heated)] {
        let e = TailExpansion::new(&dim(d), state, 20).unwrap();
        let coarse = e.solve_at(&alpha("0")).unwrap();
        let fine = e
            .clone()
            .with_points(16)
            .unwrap()
            .solve_at(&alpha("0"))
            .unwrap();
        for (x, y) in coarse
            .coefficients()
            .unwrap()
            .iter()
            .zip(fine.coefficients().unwrap())
        {
            assert!((x - y).abs() < 1e-9, "d = {d} {state:?}: {x} vs {y}");
        }
    }
}

/// At alpha = 1 there is no tail: the weight is Gaussian and the solution the Maxwellian.
#[test]
fn alpha_one_gives_the_maxwellian() {
    for (d, state) in [(3, State::Cooling), (2, State::Heated)] {
        let s = TailExpansion::new(&dim(d), state, 8)
            .unwrap()
            .solve_at(&Restitution::elastic())
            .unwrap();
        assert_eq!(s.tail_scale, None);
        assert_eq!(s.status, TailStatus::Converged);
        for a in s.coefficients().unwrap() {
            assert!(a.abs() < 1e-13, "{a}");
        }
        assert!((s.gamma_ratio().unwrap() - 1.0).abs() < 1e-13);
    }
}

/// Normalization, temperature and every moment equation hold at the solution to rounding.
#[test]
fn the_constraints_hold_to_rounding() {
    let (order, a) = (14, 0.2);
    let e = TailExpansion::new(&dim(3), State::Cooling, order).unwrap();
    let s = e.solve_at(&Restitution::from_f64(a).unwrap()).unwrap();
    let b = &s.last().unwrap().b;
    let basis = e.basis_at(&Restitution::from_f64(a).unwrap());
    let tensor = basis.tensor(a);
    let equations = TailEquations::new(State::Cooling, &basis, &tensor, a, order, b);
    let r = equations.residual(b);
    // r[0] = <1> - 1, r[1] = <c^2>/(d/2) - 1, then the scaled moment equations
    assert!(
        r[0].abs() < 1e-14 && r[1].abs() < 1e-14,
        "{:e} {:e}",
        r[0],
        r[1]
    );
    for (q, x) in r.iter().enumerate().skip(2) {
        assert!(x.abs() < 1e-13, "p = {}: {x:e}", 2 * q);
    }
}

/// Where the Sonine series converges (the heated state at every alpha, the cooling state near
/// alpha = 1) the tail basis agrees with its converged value: a second method.
#[test]
fn agrees_with_the_converged_sonine_series() {
    for (d, state, a) in [
        (3, State::Heated, "0.1"),
        (2, State::Heated, "0.5"),
        (3, State::Cooling, "0.8"),
    ] {
        let alphas = [alpha(a)];
        let study = OrderStudy::run(&dim(d), state, &alphas, 12).unwrap();
        let v = study.verdict(Scheme::Nonlinear, 0);
        assert_eq!(v.kind.label(), "converged");
        let s = TailExpansion::new(&dim(d), state, 16)
            .unwrap()
            .solve_at(&alphas[0])
            .unwrap();
        let (tail, err) = (s.coefficients().unwrap()[0], s.errors().unwrap()[0]);
        let bound = 1e-7 + 3.0 * (err + v.error.unwrap());
        assert!(
            (tail - v.estimate.unwrap()).abs() < bound,
            "d = {d} {state:?} alpha = {a}: tail {tail} ± {err:e}, Sonine {:?}",
            v.estimate
        );
    }
}

/// The strongly inelastic cooling state: the tail basis matches the DSMC (the rule,
/// `max(0.5 %, 3 sigma)` on `a_2` and `max(1 %, 3 sigma)` on `a_3`), where the best Sonine
/// estimate misses it by far.
#[test]
fn matches_dsmc_where_the_sonine_series_fails() {
    let (d, a) = (3, alpha("0.1"));
    let size = DsmcSize {
        particles: 40_000,
        collisions_per_particle: 300,
        relaxation: 50,
        replicas: 2,
        seed: 7,
    };
    let dsmc = size.setup(&dim(d), State::Cooling, &a).run().unwrap();
    let s = TailExpansion::new(&dim(d), State::Cooling, 20)
        .unwrap()
        .solve_at(&a)
        .unwrap();
    assert!(s.converged(), "{}", s.status.label());
    let t = s.coefficients().unwrap();
    assert!(
        sonine::analysis::beyond::agrees(t, &dsmc.a),
        "tail {t:?} against DSMC {:?}",
        dsmc.a
    );
    // relative error bar of a_2 from the convergence in K below 1e-3
    assert!(s.errors().unwrap()[0] < 1e-3 * t[0].abs());
    let study = OrderStudy::run(&dim(d), State::Cooling, std::slice::from_ref(&a), 12).unwrap();
    let best = study.verdict(Scheme::Nonlinear, 0).estimate.unwrap();
    assert!(
        (best - dsmc.a[0].value).abs() > 0.05,
        "the Sonine best estimate {best} misses the DSMC {}",
        dsmc.a[0].value
    );
}

#[test]
fn bad_settings_are_refused() {
    assert!(TailExpansion::new(&dim(3), State::Cooling, 1).is_err());
    assert!(TailExpansion::new(&dim(3), State::Cooling, 41).is_err());
    let e = TailExpansion::new(&dim(3), State::Cooling, 4).unwrap();
    for k in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e4] {
        assert!(e.clone().with_tail_scale(k).is_err(), "{k}");
    }
    assert!(e.clone().with_points(2).is_err());
}
