//! The tail-adapted basis (`sonine::tail`) through its API: its quadrature, its limits, a
//! second method (the converged Sonine series where it converges) and the DSMC where the
//! Sonine series does not. Its tensor against the exact one and the constraints at a solution
//! are unit tests (`src/tail/tests.rs`).

use sonine::analysis::convergence::OrderStudy;
use sonine::dsmc::DsmcSize;
use sonine::expansion::equations::{Scheme, State};
use sonine::tail::{TailExpansion, TailStatus};
use sonine::{Dimension, Restitution};

fn dim(d: u32) -> Dimension {
    Dimension::integer(d).unwrap()
}

fn alpha(text: &str) -> Restitution {
    Restitution::parse(text).unwrap()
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
        particles: 5_000,
        collisions_per_particle: 300,
        relaxation: 50,
        replicas: 16,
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
    for k in [
        0.0,
        -1.0,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0099,
        1e-300,
    ] {
        assert!(e.clone().with_tail_scale(k).is_err(), "{k}");
    }
    // any finite scale from 0.01 up: the defaults reach 2.6e3 (d = 300, alpha = 0.99)
    for k in [0.01, 1000.0, 1e4, 1e300] {
        assert!(e.clone().with_tail_scale(k).is_ok(), "{k}");
    }
    assert!(e.clone().with_points(2).is_err());
}

#[test]
fn an_overflowing_basis_fails_and_prints_no_nan() {
    // d = 300: the radial weight c^(d-1) overflows f64 in the bulk (c ~ 12); the residual was
    // all NaN, its max-norm 0, and the rows printed NaN coefficients marked converged
    let e = TailExpansion::new(&dim(300), State::Cooling, 20).unwrap();
    let s = e.solve_at(&alpha("0.5")).unwrap();
    assert!(!s.converged(), "{:?}", s.status);
    assert!(
        matches!(s.status, TailStatus::NewtonFailed { .. }),
        "{:?}",
        s.status
    );
    for o in &s.orders {
        assert!(o.sonine.iter().all(|v| v.is_finite()), "{:?}", o.sonine);
    }
}
