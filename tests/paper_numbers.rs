//! The paper's closed forms and every number it states (theory.md#eq-a2, "Numbers stated in the
//! paper"), reproduced by the solver.

use dashu::rational::RBig;
use sonine::analysis::paper;
use sonine::expansion::closed_forms;
use sonine::expansion::derived::HeatedSystem;
use sonine::expansion::equations::{Scheme, State};
use sonine::params::to_f64;
use sonine::solve::{Expansion, Precision, Status};
use sonine::{Dimension, Restitution};

fn r(n: i64, d: u64) -> RBig {
    RBig::from_parts(n.into(), d.into())
}

fn linear2(dim: &Dimension, state: State) -> Expansion {
    Expansion::new(dim.clone(), state, 2)
        .unwrap()
        .with_scheme(Scheme::Linear)
        .with_precision(Precision::Double)
        .unwrap()
}

fn alphas(list: &str) -> Vec<Restitution> {
    Restitution::parse_list(list).unwrap()
}

/// `N = 2`, linear: exactly `theory.md#eq-a2` (cooling) and `theory.md#eq-a2h` (heated), as rationals.
#[test]
fn order_two_linear_is_the_paper_exactly() {
    let dims: Vec<Dimension> = (1..=5)
        .map(|d| Dimension::integer(d).unwrap())
        .chain([Dimension::parse("5/2").unwrap()])
        .collect();
    let grid = alphas("0,1/10,1/3,1/2,7/10,9/10,99/100,123/457,1");
    for dim in &dims {
        for state in [State::Cooling, State::Heated] {
            let solutions = linear2(dim, state).solve(&grid).unwrap();
            for s in &solutions {
                let hard_rod_elastic = dim.to_f64() == 1.0 && *s.alpha() == Restitution::elastic();
                if hard_rod_elastic {
                    // d = 1, alpha = 1: theory.md#eq-a2 and theory.md#eq-a2h are 0/0 (elastic rods exchange
                    // velocities; nothing relaxes) and the linear system is singular.
                    assert_eq!(s.status(), &Status::Singular);
                    continue;
                }
                let exact = s.rational().expect("linear solutions are exact");
                assert_eq!(
                    exact[0],
                    closed_forms::a2(state, dim, s.alpha()),
                    "d={dim} {state} alpha={}",
                    s.alpha()
                );
                // omega_ratio = 1 - a_2 / 16 (theory.md#eq-omega2), to the last bit.
                let omega = RBig::ONE - &exact[0] / RBig::from(16);
                assert_eq!(s.derived().unwrap().omega_ratio, to_f64(&omega));
                // gamma_ratio = 1 + 3 a_2 / 16 (theory.md#eq-gamma2), to the last bit.
                assert_eq!(
                    s.gamma_ratio().unwrap(),
                    to_f64(&closed_forms::gamma_ratio(&exact[0]))
                );
            }
        }
    }
}

/// The linear `a_2` vanishes at `alpha = 1/sqrt 2` in both states and every `d`.
#[test]
fn zero_at_one_over_root_two() {
    for d in 1..=5 {
        let dim = Dimension::integer(d).unwrap();
        for state in [State::Cooling, State::Heated] {
            let s = linear2(&dim, state)
                .solve(&alphas("7071067/10000000,7071068/10000000"))
                .unwrap();
            let (below, above) = (
                s[0].coefficients().unwrap()[0],
                s[1].coefficients().unwrap()[0],
            );
            assert!(below > 0.0 && above < 0.0, "d={d} {state}: {below} {above}");
            assert!(below < 1e-6 && above > -1e-6);
        }
    }
}

fn max_abs_a2(dim: &Dimension, state: State, grid: &str) -> (f64, f64) {
    linear2(dim, state)
        .solve(&alphas(grid))
        .unwrap()
        .iter()
        .map(|s| (s.coefficients().unwrap()[0].abs(), s.alpha().to_f64()))
        .fold((0.0, 0.0), |m, x| if x.0 > m.0 { x } else { m })
}

/// HCS: `a_2(0) = 16/81` in 3D, `|a_2| <~ 0.2` for all alpha; Goldshtein–Shapiro's
/// `|a_2| <~ 0.04`; on `0.6 <= alpha < 1` the formula gives 0.0387 (d = 2) and 0.0239 (d = 3)
/// — the paper's text has the dimensions swapped.
#[test]
fn cooling_state_bounds() {
    let d3 = Dimension::integer(3).unwrap();
    let d2 = Dimension::integer(2).unwrap();
    let at_zero = linear2(&d3, State::Cooling).solve(&alphas("0")).unwrap();
    assert_eq!(at_zero[0].rational().unwrap()[0], r(16, 81));
    let (max3, at) = max_abs_a2(&d3, State::Cooling, "0:0.001:1");
    assert!(max3 <= 0.2 && max3 > 0.19, "max |a_2| = {max3} at {at}");
    let gs_max = alphas("0:0.001:1")
        .iter()
        .map(|a| to_f64(&closed_forms::a2_goldshtein_shapiro(a)).abs())
        .fold(0.0, f64::max);
    assert!(gs_max <= 0.04 && gs_max > 0.035, "max |a_2^GS| = {gs_max}");

    let (max2, at2) = max_abs_a2(&d2, State::Cooling, "0.6:0.001:0.999");
    let (max3, at3) = max_abs_a2(&d3, State::Cooling, "0.6:0.001:0.999");
    assert_eq!((at2, at3), (0.6, 0.6));
    assert_eq!(format!("{max2:.4}"), "0.0387");
    assert_eq!(format!("{max3:.4}"), "0.0239");
}

/// Heated: maxima at alpha = 0, `16/185 ≈ 0.0865` (d = 2) and `16/241 ≈ 0.0664` (d = 3); the
/// text's 0.086 and 0.067 are rounded.
#[test]
fn heated_state_bounds() {
    for (d, exact, text) in [(2, r(16, 185), 0.086), (3, r(16, 241), 0.067)] {
        let dim = Dimension::integer(d).unwrap();
        let s = linear2(&dim, State::Heated).solve(&alphas("0")).unwrap();
        assert_eq!(s[0].rational().unwrap()[0], exact);
        let (max, at) = max_abs_a2(&dim, State::Heated, "0:0.001:1");
        assert_eq!(at, 0.0);
        assert!(
            (max - text).abs() < 1e-3,
            "d={d}: {max} vs the text's {text}"
        );
    }
}

/// `gamma = gamma_0 (1 - 3 eps / 128)` to first order in `eps` (3D), i.e. `-0.0234 eps`
/// (Sela–Goldhirsch: `-0.0258 eps`).
#[test]
fn cooling_rate_to_first_order_in_eps() {
    let dim = Dimension::integer(3).unwrap();
    let s = linear2(&dim, State::Cooling)
        .solve(&alphas("0.999999"))
        .unwrap();
    let alpha = 0.999999f64;
    let eps = 1.0 - alpha * alpha;
    let slope = (s[0].gamma_ratio().unwrap() - 1.0) / eps;
    assert!((slope + 3.0 / 128.0).abs() < 1e-6, "slope {slope}");
    assert_eq!(format!("{:.4}", slope), "-0.0234");
}

/// Peng–Ohta comparison (d = 2, m = 2, area fraction 0.16, L/sigma = 70.9, dV = 1e-3,
/// tau_H = 2e-3, lengths in units of L): `T_0 = 1.15e-3` at alpha = 0.8, `c_0 ≈ 0.092`,
/// `tau_0 = 2.3`, Enskog `omega_0 ≈ 1.17, 1.22, 1.33, 1.44` at alpha = 0.2, 0.4, 0.6, 0.7.
#[test]
fn peng_ohta_numbers() {
    let phi = 0.16f64;
    let sigma = 1.0 / 70.9;
    let (dv, tau_h) = (1e-3f64, 2e-3f64);
    let system = HeatedSystem {
        dim: Dimension::integer(2).unwrap(),
        mass: 2.0,
        diameter: sigma,
        density: 4.0 * phi / (std::f64::consts::PI * sigma * sigma),
        chi: (1.0 - 7.0 * phi / 16.0) / (1.0 - phi).powi(2),
        noise: dv * dv / (3.0 * tau_h),
    };
    assert_eq!(format!("{:.2}", system.chi), "1.32");
    assert_eq!(format!("{:.3e}", system.noise), "1.667e-4");
    let t0 = system
        .temperature(&Restitution::parse("0.8").unwrap(), 1.0)
        .unwrap();
    assert_eq!(format!("{t0:.2e}"), "1.15e-3");
    let eps = 1.0 - 0.8f64 * 0.8;
    let c0 = t0 / (dv * dv / (tau_h * eps)).powf(2.0 / 3.0);
    assert_eq!(format!("{c0:.3}"), "0.092");
    assert_eq!(format!("{:.1}", system.relaxation_time(t0)), "2.3");
    for (alpha, omega) in [
        ("0.2", "1.17"),
        ("0.4", "1.22"),
        ("0.6", "1.33"),
        ("0.7", "1.44"),
    ] {
        let t = system
            .temperature(&Restitution::parse(alpha).unwrap(), 1.0)
            .unwrap();
        assert_eq!(
            format!("{:.2}", system.enskog_frequency(t)),
            omega,
            "alpha = {alpha}"
        );
    }
    assert!(system.temperature(&Restitution::elastic(), 1.0).is_err());
}

/// The high-energy tail coefficients of theory.md ("High-energy tails") at the paper's order, and the heated
/// temperature ratio `gamma_ratio^(-2/3)`.
#[test]
fn tail_coefficients_and_temperature_ratio() {
    use sonine::expansion::derived::{beta_1, collision_prefactor};
    let d3 = Dimension::integer(3).unwrap();
    let half = Restitution::parse("0.5").unwrap();
    for state in [State::Cooling, State::Heated] {
        let s = linear2(&d3, state)
            .solve(std::slice::from_ref(&half))
            .unwrap()
            .remove(0);
        let derived = s.derived().unwrap();
        let mu2 = collision_prefactor(&d3) * 0.5 * 0.75 * derived.gamma_ratio;
        let expected = match state {
            State::Cooling => beta_1(&d3) * 3.0 / mu2,
            State::Heated => 2.0 / 3.0 * (6.0 * beta_1(&d3) / mu2).sqrt(),
        };
        assert!((derived.tail_coefficient.unwrap() - expected).abs() < 1e-14 * expected);
        assert_eq!(derived.temperature_ratio.is_some(), state == State::Heated);
    }
    // beta_1 = pi in 3D, 2 in 2D
    assert!((beta_1(&d3) - std::f64::consts::PI).abs() < 1e-15);
    assert!((beta_1(&Dimension::integer(2).unwrap()) - 2.0).abs() < 1e-15);
    let elastic = linear2(&d3, State::Cooling)
        .solve(&[Restitution::elastic()])
        .unwrap()
        .remove(0);
    assert!(
        elastic.derived().unwrap().tail_coefficient.is_none(),
        "no tail without dissipation"
    );
}

/// `sonine paper`: every stated number is reproduced at the paper's order, except the one
/// where the paper's text contradicts its own formula, which is flagged, not fudged.
#[test]
fn paper_report_reproduces_every_stated_number() {
    let lines = paper::report().unwrap();
    assert_eq!(lines.len(), 15);
    for l in &lines {
        let swapped = l.quantity.contains("0.6 <= alpha < 1");
        if swapped {
            assert!(l.note.contains("swapped"), "{l:?}");
        }
        if swapped && l.quantity.contains("d = 2") {
            assert!(!l.matches, "the 2D bound of the text fails: {l:?}");
        } else {
            assert!(
                l.matches,
                "{}: paper {}, sonine {}",
                l.quantity, l.paper, l.rounded
            );
        }
    }
    let find = |q: &str| lines.iter().find(|l| l.quantity.starts_with(q)).unwrap();
    // the converged first-order cooling-rate coefficient, between the paper's and Sela-Goldhirsch's
    let c = find("gamma/gamma_0").best.unwrap();
    assert!((c + 0.025256).abs() < 1e-5, "{c}");
    // the heated state's converged a_2 at alpha = 0, d = 3
    assert!(
        (find("heated max a_2 = a_2(alpha = 0) (d = 3)")
            .best
            .unwrap()
            - 0.065373)
            .abs()
            < 1e-5
    );
    // the zero of a_2 moves slightly with the order; both are printed to 17 digits, so both are
    // the double next to the zero: N = 2 the correctly rounded 1/sqrt 2, N = 12 a double at
    // which the exact a_2 is closer to 0 than at either neighbour, with a sign change beside it
    let zero = find("alpha where a_2 = 0");
    assert_eq!(zero.at_paper_order, std::f64::consts::FRAC_1_SQRT_2);
    let best = zero.best.unwrap();
    assert!((best - 0.6967).abs() < 1e-3, "{best}");
    let n12 = Expansion::new(Dimension::integer(3).unwrap(), State::Cooling, 12)
        .unwrap()
        .with_scheme(Scheme::Linear);
    let a2 = |a: f64| {
        let s = n12.solve(&[Restitution::from_f64(a).unwrap()]).unwrap();
        to_f64(&s[0].rational().unwrap()[0])
    };
    let (below, at, above) = (a2(best.next_down()), a2(best), a2(best.next_up()));
    assert!(below > 0.0 && above < 0.0, "{below} {at} {above}");
    assert!(
        at.abs() <= below.abs() && at.abs() <= above.abs(),
        "{below} {at} {above}"
    );
}
