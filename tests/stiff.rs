//! Stiff and extreme cases: alpha = 0 exactly, alpha = 1 - 1e-12, hard rods (d = 1), large d,
//! high order in f64 against double-double, and the digits the rows claim.

use dashu::rational::RBig;
use sonine::expansion::closed_forms;
use sonine::expansion::collision::{CollisionTensor, Scope};
use sonine::expansion::equations::{MomentEquations, Scheme, State};
use sonine::params::to_f64;
use sonine::solve::{Expansion, F64_DIGITS, Precision, Status};
use sonine::{Dimension, Restitution, Truncation};

fn expansion(
    d: &str,
    state: State,
    scheme: Scheme,
    order: usize,
    precision: Precision,
) -> Expansion {
    Expansion::new(Dimension::parse(d).unwrap(), state, order)
        .unwrap()
        .with_scheme(scheme)
        .with_precision(precision)
        .unwrap()
}

fn near_elastic() -> Restitution {
    Restitution::new(RBig::ONE - RBig::from_parts(1.into(), 1_000_000_000_000u64.into())).unwrap()
}

/// alpha = 1 - 1e-12: no cancellation garbage. `a_2 / (1 - alpha)` is finite; at N = 2 it is
/// the closed form to the last digit; at higher orders and in the nonlinear scheme it agrees
/// with its value at `1 - alpha = 1e-9` to O(1e-9), and the schemes agree to O(1 - alpha).
#[test]
fn near_elastic_coefficients_scale_smoothly() {
    let tiny = near_elastic();
    let small =
        Restitution::new(RBig::ONE - RBig::from_parts(1.into(), 1_000_000_000u64.into())).unwrap();
    let gap = 1e-12f64;
    for d in ["2", "3"] {
        for state in [State::Cooling, State::Heated] {
            let closed = to_f64(&closed_forms::a2(
                state,
                &Dimension::parse(d).unwrap(),
                &tiny,
            ));
            let lin2 = expansion(d, state, Scheme::Linear, 2, Precision::Double)
                .solve(std::slice::from_ref(&tiny))
                .unwrap();
            let a2 = lin2[0].coefficients().unwrap()[0];
            assert!(
                ((a2 - closed) / closed).abs() < 1e-10,
                "d={d} {state}: {a2} vs {closed}"
            );
            // leading order: a_2 = -(1 - alpha) / (2 (d - 1)) (HCS), derived from theory.md#eq-a2
            if state == State::Cooling {
                let limit = -1.0 / (2.0 * (d.parse::<f64>().unwrap() - 1.0));
                assert!(
                    (a2 / gap - limit).abs() < 1e-9,
                    "d={d}: a_2/(1-alpha) = {}",
                    a2 / gap
                );
            }
            for order in [4, 6] {
                let lin = expansion(d, state, Scheme::Linear, order, Precision::Double)
                    .solve(&[tiny.clone(), small.clone()])
                    .unwrap();
                let non = expansion(d, state, Scheme::Nonlinear, order, Precision::Double)
                    .solve(std::slice::from_ref(&tiny))
                    .unwrap();
                let (at_tiny, at_small) = (
                    lin[0].coefficients().unwrap(),
                    lin[1].coefficients().unwrap(),
                );
                let nl = non[0]
                    .coefficients()
                    .expect("the branch starts at alpha = 1");
                for p in 0..order - 1 {
                    let (r_tiny, r_small) = (at_tiny[p] / gap, at_small[p] / 1e-9);
                    assert!(
                        r_tiny.is_finite()
                            && (r_tiny - r_small).abs() <= 1e-7 * r_tiny.abs().max(1e-3),
                        "d={d} {state} N={order} a_{}: {r_tiny} vs {r_small}",
                        p + 2
                    );
                    assert!(
                        (nl[p] / gap - r_tiny).abs() <= 1e-6 * r_tiny.abs().max(1e-3),
                        "d={d} {state} N={order} a_{}: nonlinear {} vs linear {r_tiny}",
                        p + 2,
                        nl[p] / gap
                    );
                }
            }
        }
    }
}

/// alpha = 0 exactly (perfectly inelastic): heated N = 2 is 16/241 (d = 3) exactly; the
/// nonlinear heated branch reaches alpha = 0 at every order tried, with a full set of digits.
#[test]
fn perfectly_inelastic() {
    let zero = Restitution::parse("0").unwrap();
    let lin = expansion("3", State::Heated, Scheme::Linear, 2, Precision::Double)
        .solve(std::slice::from_ref(&zero))
        .unwrap();
    assert_eq!(
        lin[0].rational().unwrap()[0],
        RBig::from_parts(16.into(), 241u8.into())
    );
    for order in [2, 5, 8] {
        let s = expansion(
            "3",
            State::Heated,
            Scheme::Nonlinear,
            order,
            Precision::Double,
        )
        .solve(std::slice::from_ref(&zero))
        .unwrap();
        assert!(s[0].converged());
        assert!(
            s[0].digits().unwrap() > 10.0,
            "N={order}: digits {:?}",
            s[0].digits()
        );
        // a_2 stays close to the paper's 16/241 = 0.0664 at every order
        assert!((s[0].coefficients().unwrap()[0] - 0.0664).abs() < 0.002);
    }
}

/// Hard rods, d = 1: the elastic limit is singular (elastic rods exchange velocities). The
/// linear system at alpha = 1 is singular and said so; below it both schemes are defined, and
/// the coefficients do not vanish as alpha -> 1: theory.md#eq-a2 tends to -16/63.
#[test]
fn hard_rods() {
    let rods = Dimension::integer(1).unwrap();
    let grid = Restitution::parse_list("0.5,0.999999,1").unwrap();
    let lin = expansion("1", State::Cooling, Scheme::Linear, 2, Precision::Double)
        .solve(&grid)
        .unwrap();
    assert_eq!(lin[2].status(), &Status::Singular);
    assert_eq!(
        lin[0].rational().unwrap()[0],
        closed_forms::a2(State::Cooling, &rods, &grid[0])
    );
    assert!((lin[1].coefficients().unwrap()[0] + 16.0 / 63.0).abs() < 1e-5);
    let non = expansion("1", State::Cooling, Scheme::Nonlinear, 3, Precision::Double)
        .solve(&grid[..2])
        .unwrap();
    for s in &non {
        assert!(s.converged(), "{:?}", s.status());
        let tensor = CollisionTensor::build(&rods, Truncation::new(3).unwrap(), Scope::Quadratic);
        let eq = MomentEquations::<RBig>::from_tensor(
            &tensor,
            State::Cooling,
            Scheme::Nonlinear,
            s.alpha(),
        )
        .unwrap();
        let x: Vec<RBig> = s
            .coefficients()
            .unwrap()
            .iter()
            .map(|v| RBig::try_from(*v).unwrap())
            .collect();
        assert!(
            eq.residual(&x)
                .iter()
                .all(|r| r.to_f64().value().abs() < 1e-12)
        );
    }
}

/// Large d: N = 2 is the closed form exactly at d = 20, and the coefficients shrink like 1/d.
#[test]
fn large_dimension() {
    let half = Restitution::parse("0.5").unwrap();
    let d20 = Dimension::integer(20).unwrap();
    let lin = expansion("20", State::Cooling, Scheme::Linear, 2, Precision::Double)
        .solve(std::slice::from_ref(&half))
        .unwrap();
    assert_eq!(
        lin[0].rational().unwrap()[0],
        closed_forms::a2(State::Cooling, &d20, &half)
    );
    for state in [State::Cooling, State::Heated] {
        let s = expansion("20", state, Scheme::Nonlinear, 6, Precision::Double)
            .solve(&[Restitution::parse("0").unwrap(), half.clone()])
            .unwrap();
        for row in &s {
            // digits of the worst coefficient (the smallest, a_6, here)
            assert!(
                row.converged() && row.digits().unwrap() > 8.0,
                "{:?} {:?}",
                row.status(),
                row.digits()
            );
        }
        let a2_20 = s[1].coefficients().unwrap()[0];
        let a2_3 = expansion("3", state, Scheme::Nonlinear, 6, Precision::Double)
            .solve(std::slice::from_ref(&half))
            .unwrap()[0]
            .coefficients()
            .unwrap()[0];
        assert!(
            a2_20.abs() < a2_3.abs() / 3.0,
            "{state}: d=20 {a2_20}, d=3 {a2_3}"
        );
    }
}

/// High order: f64 and double-double solutions agree to at least the digits the f64 row claims,
/// and the double-double row claims a full f64 of digits.
#[test]
fn high_order_f64_against_double_double() {
    let alphas = Restitution::parse_list("0,0.5").unwrap();
    for (state, order) in [(State::Heated, 16), (State::Cooling, 9)] {
        let plain = expansion("3", state, Scheme::Nonlinear, order, Precision::Double)
            .solve(&alphas)
            .unwrap();
        let refined = expansion(
            "3",
            state,
            Scheme::Nonlinear,
            order,
            Precision::DoubleDouble,
        )
        .solve(&alphas)
        .unwrap();
        for (p, r) in plain.iter().zip(&refined) {
            let (Some(x), Some(y)) = (p.coefficients(), r.coefficients()) else {
                continue;
            };
            let norm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
            let diff = x
                .iter()
                .zip(y)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            let claimed = p.digits().unwrap();
            assert!(
                diff / norm <= 10f64.powf(-claimed),
                "{state} N={order} alpha={}: difference {:e}, claimed {claimed} digits",
                p.alpha(),
                diff / norm
            );
            assert!(
                claimed > 5.0,
                "{state} N={order}: only {claimed} digits in f64"
            );
            assert!(
                r.digits().unwrap() > F64_DIGITS - 0.01,
                "double-double row: {:?} digits",
                r.digits()
            );
        }
    }
}

/// The largest order exercised by default: exact tensors and solves at N = 30 take about 25 s
/// here (`cargo test --release -- --ignored` runs it).
#[test]
#[ignore]
fn order_thirty() {
    let s = expansion(
        "3",
        State::Heated,
        Scheme::Nonlinear,
        30,
        Precision::DoubleDouble,
    )
    .solve(&Restitution::parse_list("0.5").unwrap())
    .unwrap();
    assert!(s[0].converged());
    assert!((s[0].coefficients().unwrap()[0] - 0.025015).abs() < 1e-5);
}
