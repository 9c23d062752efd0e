//! The truncated distribution: its values, where it turns negative, and its tail law.

use sonine::analysis::distribution::Profile;
use sonine::expansion::equations::{Scheme, State};
use sonine::solve::{Expansion, Precision};
use sonine::{Dimension, Restitution};

fn profile(state: State, scheme: Scheme, order: usize, alpha: &str) -> Profile {
    let e = Expansion::new(Dimension::integer(3).unwrap(), state, order)
        .unwrap()
        .with_scheme(scheme)
        .with_precision(Precision::Double)
        .unwrap();
    let s = e
        .solve(&[Restitution::parse(alpha).unwrap()])
        .unwrap()
        .remove(0);
    Profile::new(
        &s,
        e.dim(),
        state,
        e.truncation(),
        &sonine::analysis::distribution::SpeedGrid::new(5.0, 0.25).unwrap(),
    )
    .unwrap()
}

#[test]
fn order_two_is_one_plus_a2_s2() {
    let p = profile(State::Cooling, Scheme::Linear, 2, "0");
    let a2 = 16.0 / 81.0;
    for (c, r) in p.c.iter().zip(&p.ratio) {
        let x = c * c;
        let s2 = x * x / 2.0 - 2.5 * x + 15.0 / 8.0; // S_2 in d = 3
        assert!((r - (1.0 + a2 * s2)).abs() < 1e-14, "c = {c}");
    }
    // 1 + a2 S_2 >= 1 - 1.25 a2 > 0: no negative region at N = 2
    assert!(p.first_negative.is_none());
    // HCS tail exp(-A c), A = beta_1 d / mu_2 = 3 pi / (K_3 * (1/2) * gamma_ratio)
    let gamma = 1.0 + 3.0 * a2 / 16.0;
    let k3 = 4.0 * std::f64::consts::PI / (2.0 * std::f64::consts::PI).sqrt();
    let a = 3.0 * std::f64::consts::PI / (k3 * 0.5 * gamma);
    assert!((p.tail_log(2.0).unwrap() + 2.0 * a).abs() < 1e-12);
}

#[test]
fn wild_truncations_turn_negative_and_it_is_located() {
    // the linear N = 8 cooling state at alpha = 0 (a_2 = 1.03): f < 0 near c = 0.6
    let p = profile(State::Cooling, Scheme::Linear, 8, "0");
    let c = p
        .first_negative
        .expect("this truncation is not a distribution");
    assert!((0.5..0.75).contains(&c), "{c}");
    // the heated state at the same order is positive on the grid
    let h = profile(State::Heated, Scheme::Nonlinear, 8, "0");
    assert!(h.first_negative.is_none());
    assert!(h.ratio.iter().all(|r| *r > 0.0));
}

#[test]
fn no_tail_at_alpha_one() {
    let p = profile(State::Heated, Scheme::Nonlinear, 4, "1");
    assert!(p.tail_log(1.0).is_none());
    assert!(
        p.ratio.iter().all(|r| (r - 1.0).abs() < 1e-15),
        "a = 0 at alpha = 1"
    );
}

/// The tail basis's profile says where it is resolved: each speed carries `|f_K - f_{K-2}|`,
/// and from the first speed where that exceeds a hundredth of `|f|` on, the rows are marked
/// unresolved. At K = 40 (d = 3, heated, alpha = 0.5) `f` turns negative near c = 6.9, inside
/// the range the DSMC samples, and was printed as if resolved there: the unresolved range
/// starts before it. At alpha = 0 in the cooling state, K = 40 is resolved on the whole grid.
#[test]
fn the_tail_profile_marks_where_it_is_not_resolved() {
    use sonine::analysis::distribution::{RESOLVED_FRACTION, SpeedGrid};
    use sonine::tail::TailExpansion;
    let dim = Dimension::integer(3).unwrap();
    let grid = SpeedGrid::new(12.0, 0.05).unwrap();
    let tail_profile = |state, alpha: &str| {
        let tail = TailExpansion::new(&dim, state, 40).unwrap();
        let solution = tail.solve_at(&Restitution::parse(alpha).unwrap()).unwrap();
        Profile::tail(&tail, &solution, &grid).unwrap()
    };
    let wiggly = tail_profile(State::Heated, "0.5");
    let negative = wiggly.first_negative.expect("f turns negative at K = 40");
    assert!((6.0..8.0).contains(&negative), "{negative}");
    let from = wiggly.unresolved_from.expect("an unresolved range");
    assert!(
        from < negative,
        "unresolved from {from}, negative at {negative}"
    );
    let errors = wiggly.f_error.as_ref().unwrap();
    for ((c, f), e) in wiggly.c.iter().zip(&wiggly.f).zip(errors) {
        if *c < from {
            assert!(*e <= RESOLVED_FRACTION * f.abs(), "c = {c}");
        }
    }
    // the bulk is resolved, to a part in 10^3 (K = 38 and 40 differ by 5e-4 of f at c = 0)
    assert!(
        from > 3.0 && errors[0] < 1e-3 * wiggly.f[0],
        "{from} {}",
        errors[0]
    );
    let smooth = tail_profile(State::Cooling, "0");
    assert_eq!(smooth.unresolved_from, None);
    assert!(smooth.first_negative.is_none());
    // a Sonine profile has no estimate of its own
    assert!(
        profile(State::Cooling, Scheme::Linear, 4, "0.5")
            .f_error
            .is_none()
    );
}

/// At high dimension the Maxwellian's `c^(d-1)` leaves almost no mass near `c = 0`: the tail
/// basis (d = 50, HCS, alpha = 0.9, K = 20) is not determined there (degrees 18 and 20 differ
/// by most of `f`, and `f / phi(0)` comes out 54), and says so; in the bulk it is resolved and
/// agrees with the converged Sonine profile (N = 8) to 1e-4 of `f / phi` on `3.5 <= c <= 6`
/// (1.2e-4 at 6.5, where the two expansions part).
#[test]
fn high_dimension_tail_profile_is_resolved_in_the_bulk_only() {
    use sonine::analysis::distribution::SpeedGrid;
    use sonine::tail::TailExpansion;
    let dim = Dimension::integer(50).unwrap();
    let alpha = Restitution::parse("0.9").unwrap();
    let grid = SpeedGrid::new(10.0, 0.5).unwrap();
    let tail = TailExpansion::new(&dim, State::Cooling, 20).unwrap();
    let t = Profile::tail(&tail, &tail.solve_at(&alpha).unwrap(), &grid).unwrap();
    let e = Expansion::new(dim.clone(), State::Cooling, 8)
        .unwrap()
        .with_scheme(Scheme::Nonlinear)
        .with_precision(Precision::Double)
        .unwrap();
    let s = e.solve(std::slice::from_ref(&alpha)).unwrap().remove(0);
    let sonine = Profile::new(&s, e.dim(), State::Cooling, e.truncation(), &grid).unwrap();
    assert_eq!(t.resolved_at(0.0), Some(false));
    let (below, from) = (t.unresolved_below.unwrap(), t.unresolved_from.unwrap());
    assert!(
        below < 3.0 && from > 7.0,
        "resolved on {below} < c < {from}"
    );
    for ((c, r), r_sonine) in t.c.iter().zip(&t.ratio).zip(&sonine.ratio) {
        if *c > below && *c < from {
            assert_eq!(t.resolved_at(*c), Some(true));
            if (3.5..=6.0).contains(c) {
                assert!(
                    (r - r_sonine).abs() < 1e-4,
                    "c = {c}: {r} against {r_sonine}"
                );
            }
        }
    }
}
