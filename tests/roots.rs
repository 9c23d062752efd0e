//! `sonine roots` against an independent count: at N = 2 the nonlinear equation is a cubic
//! (cooling) or a quadratic (heated, where `<c^2>` does not involve `a_2`) in `a_2`, whose number
//! of real roots follows from the sign of its discriminant, computed here in exact rationals.

use dashu::rational::RBig;
use sonine::expansion::collision::{CollisionTensor, Scope};
use sonine::expansion::equations::{MomentEquations, Scheme, State};
use sonine::solve::roots::{RootClass, RootSearch};
use sonine::{Dimension, Restitution, Truncation};

/// Exact coefficients `c0..c3` of the order-2 residual, by Lagrange interpolation through
/// `a_2 = -1, 0, 1, 2`.
fn cubic(d: u32, state: State, alpha: &Restitution) -> [RBig; 4] {
    let eq = order_two(d, state, alpha);
    let value = |x: i64| eq.residual(&[RBig::from(x)])[0].clone();
    let (m1, z, p1, p2) = (value(-1), value(0), value(1), value(2));
    let c2 = (&p1 + &m1) / RBig::from(2) - &z;
    let c3 = (&p2 - RBig::from(3) * &p1 + RBig::from(3) * &z - &m1) / RBig::from(6);
    let c1 = &p1 - &z - &c2 - &c3;
    [z, c1, c2, c3]
}

/// The exact order-2 nonlinear equations.
fn order_two(d: u32, state: State, alpha: &Restitution) -> MomentEquations<RBig> {
    let tensor = CollisionTensor::build(
        &Dimension::integer(d).unwrap(),
        Truncation::new(2).unwrap(),
        Scope::Quadratic,
    );
    MomentEquations::<RBig>::from_tensor(&tensor, state, Scheme::Nonlinear, alpha).unwrap()
}

/// The order-2 root search with `starts` random starts from `seed`.
fn search_order_two(
    d: u32,
    state: State,
    alpha: &Restitution,
    starts: usize,
    seed: u64,
) -> RootSearch {
    RootSearch::run(
        &Dimension::integer(d).unwrap(),
        state,
        Truncation::new(2).unwrap(),
        alpha,
        starts,
        seed,
    )
    .unwrap()
}

/// Number of distinct real roots from the discriminant.
fn real_roots([d, c, b, a]: [RBig; 4]) -> usize {
    let zero = RBig::ZERO;
    if a == zero {
        let disc = &c * &c - RBig::from(4) * &b * &d;
        return if b == zero {
            1
        } else if disc > zero {
            2
        } else if disc == zero {
            1
        } else {
            0
        };
    }
    let disc = RBig::from(18) * &a * &b * &c * &d - RBig::from(4) * &b * &b * &b * &d
        + &b * &b * &c * &c
        - RBig::from(4) * &a * &c * &c * &c
        - RBig::from(27) * &a * &a * &d * &d;
    if disc > zero {
        3
    } else if disc == zero {
        2
    } else {
        1
    }
}

#[test]
fn order_two_root_count_matches_the_discriminant() {
    for d in [2, 3] {
        for state in [State::Cooling, State::Heated] {
            for alpha in Restitution::parse_list("0,0.3,0.5,0.7,0.9").unwrap() {
                let expected = real_roots(cubic(d, state, &alpha));
                let search = search_order_two(d, state, &alpha, 300, 9);
                assert_eq!(
                    search.roots.len(),
                    expected,
                    "d={d} {state} alpha={alpha}: {:?}",
                    search.roots
                );
                let physical: Vec<_> = search
                    .roots
                    .iter()
                    .filter(|r| r.class == RootClass::Physical)
                    .collect();
                assert_eq!(physical.len(), 1);
                assert!(search.roots.iter().all(|r| r.residual < 1e-12));
                // the physical root is the continued branch
                let branch = search.branch.coefficients().unwrap();
                assert!((physical[0].x[0] - branch[0]).abs() < 1e-10);
            }
        }
    }
}

/// Where the cooling branch is lost (d = 3, N = 6, alpha = 0.1) no root is marked physical.
#[test]
fn no_physical_root_after_the_fold() {
    let search = RootSearch::run(
        &Dimension::integer(3).unwrap(),
        State::Cooling,
        Truncation::new(6).unwrap(),
        &Restitution::parse("0.1").unwrap(),
        100,
        1,
    )
    .unwrap();
    assert!(search.branch.coefficients().is_none());
    assert!(search.roots.iter().all(|r| r.class == RootClass::Spurious));
}

/// The digits a root claims hold against the exact root: at N = 2 each real root of the exact
/// cubic (quadratic, heated) is bisected to adjacent doubles on the exact residual's sign.
#[test]
fn each_root_is_right_to_the_digits_it_claims() {
    for d in [2, 3] {
        for state in [State::Cooling, State::Heated] {
            for alpha in Restitution::parse_list("0,0.5,0.9").unwrap() {
                let eq = order_two(d, state, &alpha);
                let sign = |x: f64| {
                    let r = eq.residual(&[RBig::try_from(x).unwrap()])[0].clone();
                    r.partial_cmp(&RBig::ZERO).unwrap()
                };
                let search = search_order_two(d, state, &alpha, 100, 3);
                for root in &search.roots {
                    let x = root.x[0];
                    let width = 1e-9 * x.abs().max(1e-3);
                    let (mut lo, mut hi) = (x - width, x + width);
                    let below = sign(lo);
                    assert_ne!(
                        below,
                        sign(hi),
                        "d={d} {state} {alpha}: no sign change at {x}"
                    );
                    loop {
                        let mid = 0.5 * (lo + hi);
                        if mid <= lo || mid >= hi {
                            break;
                        }
                        if sign(mid) == below {
                            lo = mid
                        } else {
                            hi = mid
                        }
                    }
                    let error = (x - lo).abs().max((x - hi).abs());
                    let right = -(error / lo.abs()).log10();
                    assert!(
                        root.digits >= 10.0 && root.digits <= right + 0.3,
                        "d={d} {state} alpha={alpha} root {x}: claims {} digits, has {right:.1}",
                        root.digits
                    );
                }
            }
        }
    }
}
