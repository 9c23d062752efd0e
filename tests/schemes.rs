//! The linear and nonlinear schemes: residuals checked in exact arithmetic, agreement to
//! leading order as alpha -> 1, a second (floating-point, faer) solve of the linear system, the
//! order-2 cubic solved independently, and the honest loss of the cooling-state branch.

use dashu::rational::RBig;
use faer::Mat;
use faer::linalg::solvers::Solve;
use sonine::expansion::collision::{CollisionTensor, Scope};
use sonine::expansion::equations::{MomentEquations, Scheme, State};
use sonine::solve::{Expansion, Precision, Status};
use sonine::{Dimension, Restitution};

fn expansion(d: u32, state: State, scheme: Scheme, order: usize) -> Expansion {
    Expansion::new(Dimension::integer(d).unwrap(), state, order)
        .unwrap()
        .with_scheme(scheme)
        .with_precision(Precision::Double)
        .unwrap()
}

fn alphas(list: &str) -> Vec<Restitution> {
    Restitution::parse_list(list).unwrap()
}

/// Nonlinear solutions satisfy their (scaled) equations to 1e-12, the residual evaluated in
/// exact rational arithmetic at the printed `f64` coefficients.
#[test]
fn nonlinear_residuals_are_below_1e_12_exactly() {
    let grid = alphas("0,0.2,0.5,0.8,0.95");
    for d in [2, 3] {
        for state in [State::Cooling, State::Heated] {
            for order in 2..=6 {
                let e = expansion(d, state, Scheme::Nonlinear, order);
                let tensor = CollisionTensor::build(e.dim(), e.truncation(), Scope::Quadratic);
                let solutions = e.solve_with(&tensor, &grid).unwrap();
                for s in solutions {
                    // The heated branch exists everywhere; the cooling one at least for alpha >= 0.5.
                    if state == State::Heated || s.alpha().to_f64() >= 0.5 {
                        assert!(
                            s.converged(),
                            "d={d} {state} N={order} alpha={}: {:?}",
                            s.alpha(),
                            s.status()
                        );
                    }
                    let Some(x) = &s.coefficients() else { continue };
                    let exact = MomentEquations::<RBig>::from_tensor(
                        &tensor,
                        state,
                        Scheme::Nonlinear,
                        s.alpha(),
                    )
                    .unwrap();
                    let x_exact: Vec<RBig> =
                        x.iter().map(|v| RBig::try_from(*v).unwrap()).collect();
                    for r in exact.residual(&x_exact) {
                        assert!(
                            r.to_f64().value().abs() < 1e-12,
                            "d={d} {state} N={order} alpha={}: {r}",
                            s.alpha()
                        );
                    }
                }
            }
        }
    }
}

/// Linear and nonlinear coincide to leading order as alpha -> 1:
/// `(a_lin - a_nl) / (1 - alpha)^2` stays bounded (and settles) for `1 - alpha = 2^-k`.
#[test]
fn schemes_agree_to_leading_order_near_elastic() {
    let grid: Vec<Restitution> = (3..=14)
        .map(|k| {
            Restitution::new(
                RBig::ONE - RBig::from_parts(1.into(), dashu::integer::UBig::from(2u8).pow(k)),
            )
            .unwrap()
        })
        .collect();
    for d in [2, 3] {
        for state in [State::Cooling, State::Heated] {
            let lin = expansion(d, state, Scheme::Linear, 4).solve(&grid).unwrap();
            let non = expansion(d, state, Scheme::Nonlinear, 4)
                .solve(&grid)
                .unwrap();
            let mut ratios = Vec::new();
            for (l, n) in lin.iter().zip(&non) {
                let gap = 1.0 - l.alpha().to_f64();
                let (al, an) = (l.coefficients().unwrap(), n.coefficients().unwrap());
                for p in 0..3 {
                    let ratio = (al[p] - an[p]) / (gap * gap);
                    assert!(
                        ratio.abs() < 1.0,
                        "d={d} {state} a_{} ratio {ratio} at 1-alpha={gap}",
                        p + 2
                    );
                }
                ratios.push((al[0] - an[0]) / (gap * gap));
                // and the coefficients themselves are O(1 - alpha), not O(1)
                assert!(al[0].abs() < gap, "a_2 = {} at 1 - alpha = {gap}", al[0]);
            }
            let last = ratios.len() - 1;
            assert!(
                (ratios[last] - ratios[last - 1]).abs() < 1e-2 * ratios[last].abs().max(1e-3),
                "d={d} {state}: ratios do not settle: {ratios:?}"
            );
        }
    }
}

/// The exact rational solve of the linear scheme against faer's partially pivoted LU on the
/// same system in `f64`.
#[test]
fn exact_linear_solve_matches_faer() {
    for d in [2, 3] {
        for state in [State::Cooling, State::Heated] {
            let order = 8;
            let e = expansion(d, state, Scheme::Linear, order);
            let tensor = CollisionTensor::build(e.dim(), e.truncation(), Scope::Linear);
            for alpha in alphas("0.1,0.5,0.9") {
                let exact = e
                    .solve_with(&tensor, std::slice::from_ref(&alpha))
                    .unwrap()
                    .remove(0);
                let eq =
                    MomentEquations::<f64>::from_tensor(&tensor, state, Scheme::Linear, &alpha)
                        .unwrap();
                let (r0, j0) = eq.linearization();
                let n = r0.len();
                let j = Mat::from_fn(n, n, |i, k| j0[i][k]);
                let rhs = Mat::from_fn(n, 1, |i, _| -r0[i]);
                let x = j.partial_piv_lu().solve(&rhs);
                for (k, a) in exact.coefficients().unwrap().iter().enumerate() {
                    assert!(
                        (x[(k, 0)] - a).abs() < 1e-12 * (1.0 + a.abs()),
                        "d={d} {state} a_{}: {} vs {a}",
                        k + 2,
                        x[(k, 0)]
                    );
                }
            }
        }
    }
}

/// At `N = 2` the nonlinear equation is a cubic in `a_2`. Its coefficients are recovered
/// exactly from four exact evaluations of the residual (Lagrange interpolation at
/// `a_2 = -1, 0, 1, 2`); its real roots are bracketed by sign changes on a fine grid and
/// bisected. The Newton/continuation answer is the real root nearest the linear solution, and
/// it is the smallest root in magnitude (the one that goes to zero as alpha -> 1).
#[test]
fn order_two_nonlinear_is_the_physical_root_of_the_cubic() {
    for d in [2, 3] {
        for state in [State::Cooling, State::Heated] {
            let e = expansion(d, state, Scheme::Nonlinear, 2);
            let tensor = CollisionTensor::build(e.dim(), e.truncation(), Scope::Quadratic);
            for alpha in alphas("0,0.3,0.7,0.99") {
                let newton = e
                    .solve_with(&tensor, std::slice::from_ref(&alpha))
                    .unwrap()
                    .remove(0);
                let eq =
                    MomentEquations::<RBig>::from_tensor(&tensor, state, Scheme::Nonlinear, &alpha)
                        .unwrap();
                let value = |x: i64| eq.residual(&[RBig::from(x)])[0].clone();
                let (m1, z, p1, p2) = (value(-1), value(0), value(1), value(2));
                let six = RBig::from(6);
                let two = RBig::from(2);
                // c0 + c1 x + c2 x^2 + c3 x^3 through the four points
                let c0 = z.clone();
                let c2 = (&p1 + &m1) / &two - &z;
                let c3 = (&p2 - RBig::from(3) * &p1 + RBig::from(3) * &z - &m1) / &six;
                let c1 = &p1 - &z - &c2 - &c3;
                // Heated: <c^2> = d/2 does not involve a_2, so the cubic term vanishes exactly.
                assert_eq!(c3 == RBig::ZERO, state == State::Heated);
                let mut c: Vec<f64> = [c0, c1, c2, c3]
                    .iter()
                    .map(|x| x.to_f64().value())
                    .collect();
                while c.last() == Some(&0.0) {
                    c.pop();
                }
                let top = *c.last().unwrap();
                let cubic = |x: f64| c.iter().rev().fold(0.0, |acc, ci| acc * x + ci);
                // real roots lie within the Cauchy bound 1 + max |c_i / c_top|
                let bound = 1.0
                    + c[..c.len() - 1]
                        .iter()
                        .map(|ci| (ci / top).abs())
                        .fold(0.0, f64::max);
                let steps = 2_000_000;
                let mut roots = Vec::new();
                for i in 0..steps {
                    let (mut lo, mut hi) = (
                        -bound + 2.0 * bound * i as f64 / steps as f64,
                        -bound + 2.0 * bound * (i + 1) as f64 / steps as f64,
                    );
                    if cubic(lo).signum() == cubic(hi).signum() {
                        continue;
                    }
                    for _ in 0..80 {
                        let mid = 0.5 * (lo + hi);
                        if cubic(mid).signum() == cubic(lo).signum() {
                            lo = mid
                        } else {
                            hi = mid
                        }
                    }
                    roots.push(0.5 * (lo + hi));
                }
                assert!(
                    !roots.is_empty() && roots.len() < c.len(),
                    "{} roots",
                    roots.len()
                );
                let a2 = newton.coefficients().unwrap()[0];
                let nearest = roots.iter().copied().fold(f64::INFINITY, |m, r| {
                    if (r - a2).abs() < (m - a2).abs() {
                        r
                    } else {
                        m
                    }
                });
                assert!(
                    (nearest - a2).abs() < 1e-9 * (1.0 + a2.abs()),
                    "d={d} {state} alpha={alpha}: Newton {a2}, roots {roots:?}"
                );
                let smallest = roots
                    .iter()
                    .copied()
                    .fold(f64::INFINITY, |m, r| if r.abs() < m.abs() { r } else { m });
                assert_eq!(
                    nearest, smallest,
                    "the physical root is the smallest one: {roots:?}"
                );
            }
        }
    }
}

/// The cooling state at order 6 (d = 3) loses its physical root below alpha ≈ 0.128: the row
/// says so and carries no coefficients. Independent confirmation that this is a fold of the
/// equations, not a solver failure: along the branch the smallest singular value of the
/// Jacobian falls towards zero as the reported alpha is approached.
#[test]
fn cooling_branch_loss_is_reported_and_is_a_fold() {
    let e = expansion(3, State::Cooling, Scheme::Nonlinear, 6);
    let tensor = CollisionTensor::build(e.dim(), e.truncation(), Scope::Quadratic);
    let lost = e.solve_with(&tensor, &alphas("0")).unwrap().remove(0);
    let &Status::BranchLost { at } = lost.status() else {
        panic!("expected a lost branch, got {:?}", lost.status())
    };
    assert!(lost.coefficients().is_none() && lost.derived().is_none());
    assert!((0.12..0.14).contains(&at), "lost at {at}");
    let sigma_min = |alpha: f64| {
        let a = Restitution::from_f64(alpha).unwrap();
        let s = e
            .solve_with(&tensor, std::slice::from_ref(&a))
            .unwrap()
            .remove(0);
        let x = s.coefficients().expect("on the branch above the fold");
        let eq =
            MomentEquations::<f64>::from_tensor(&tensor, State::Cooling, Scheme::Nonlinear, &a)
                .unwrap();
        let j = eq.jacobian(x);
        let n = j.len();
        let m = Mat::from_fn(n, n, |i, k| j[i][k]);
        m.singular_values()
            .unwrap()
            .into_iter()
            .fold(f64::INFINITY, f64::min)
    };
    let far = sigma_min(0.5);
    let near = sigma_min(at);
    eprintln!("sigma_min(0.5) = {far:e}, sigma_min({at}) = {near:e}");
    assert!(near < 1e-2 * far, "no fold signature: {near} vs {far}");
    // the heated state at the same order has no such loss
    let heated = expansion(3, State::Heated, Scheme::Nonlinear, 6)
        .solve(&alphas("0"))
        .unwrap();
    assert!(heated[0].converged());
}

/// The fold where the cooling branch ends is located by Newton on the extended system: the
/// same alpha for every alpha grid (to 1e-10), and where the smallest singular value of the
/// Jacobian along the branch, whose square falls linearly to zero at a fold, extrapolates to
/// zero (to 1e-5): an independent estimate from two branch points just above it.
#[test]
fn folds_are_located_exactly_and_independently_of_the_grid() {
    for (d, order) in [(3u32, 6usize), (2, 8)] {
        let dim = Dimension::integer(d).unwrap();
        let e = Expansion::double(&dim, State::Cooling, Scheme::Nonlinear, order).unwrap();
        let fold = |grid: &str| match e.solve(&Restitution::parse_list(grid).unwrap()).unwrap()[0]
            .status()
        {
            Status::BranchLost { at } => *at,
            other => panic!("d = {d}, N = {order}: {other:?}"),
        };
        let (a, b) = (fold("0,0.5"), fold("0.01:0.013:0.9"));
        assert!((a - b).abs() < 1e-10, "d = {d}, N = {order}: {a} vs {b}");
        let tensor = CollisionTensor::build(&dim, e.truncation(), e.scheme().scope());
        let sigma2 = |alpha: f64| {
            let r = Restitution::from_f64(alpha).unwrap();
            let x = e.solve_with(&tensor, std::slice::from_ref(&r)).unwrap()[0]
                .coefficients()
                .map(<[f64]>::to_vec)
                .unwrap();
            let j =
                MomentEquations::<f64>::from_tensor(&tensor, State::Cooling, Scheme::Nonlinear, &r)
                    .unwrap()
                    .jacobian(&x);
            let n = j.len();
            let s = faer::Mat::from_fn(n, n, |i, k| j[i][k])
                .singular_values()
                .unwrap();
            s.iter().fold(f64::INFINITY, |m, v| m.min(*v)).powi(2)
        };
        let (h1, h2) = (a + 1e-4, a + 2e-4);
        let (s1, s2) = (sigma2(h1), sigma2(h2));
        let extrapolated = h1 - s1 * (h2 - h1) / (s2 - s1);
        assert!(
            (extrapolated - a).abs() < 1e-5,
            "d = {d}, N = {order}: Moore-Spence {a}, sigma^2 extrapolation {extrapolated}"
        );
    }
}

/// A Newton solve that fails says why (argmin's error or the iteration limit), where the CSV
/// keeps its label: N = 8 from a 2-node quadrature tensor (far from exact, no root near the
/// linear start) at alpha = 0.
#[test]
fn a_failed_newton_solve_keeps_its_reason() {
    use sonine::method::quadrature;
    let dim = Dimension::integer(3).unwrap();
    let alpha = Restitution::parse("0").unwrap();
    let t = sonine::Truncation::new(8).unwrap();
    let m = quadrature::moments(&dim, t, Scope::Quadratic, &alpha, 2).unwrap();
    let s =
        sonine::solve::solve_moments(&m, &dim, State::Cooling, Scheme::Nonlinear, &alpha).unwrap();
    match &s.status() {
        Status::NotConverged { reason } => {
            assert!(
                reason.starts_with("no convergence in 40 iterations (residual "),
                "{reason}"
            )
        }
        other => panic!("expected a Newton failure, got {other:?}"),
    }
    assert_eq!(s.status().label(), "newton-failed");
    assert!(s.coefficients().is_none() && s.digits().is_none());
}

/// A row does not depend on the other alphas solved with it: the branch is followed on steps
/// of its own, and each requested alpha solved from the branch point above it — the same
/// coefficients, error bars and digits bit for bit alone and among other alphas (before, a
/// requested alpha cut the continuation's steps, and so moved the last bits of the rows below
/// it), in both precisions and past a fold.
#[test]
fn a_row_is_the_same_whichever_alphas_are_solved_with_it() {
    for (state, precision) in [
        (State::Heated, Precision::Double),
        (State::Cooling, Precision::Adaptive),
    ] {
        let e = expansion(3, state, Scheme::Nonlinear, 8)
            .with_precision(precision)
            .unwrap();
        let tensor = CollisionTensor::build(e.dim(), e.truncation(), Scope::Quadratic);
        let alone = e.solve_with(&tensor, &alphas("0.5")).unwrap().remove(0);
        let among = e
            .solve_with(&tensor, &alphas("0.2,0.505,0.37,0.5,0.5037,0.9"))
            .unwrap();
        let row = &among[3];
        assert_eq!(row.alpha(), alone.alpha());
        assert!(alone.converged() && row.converged());
        assert_eq!(row.coefficients(), alone.coefficients());
        assert_eq!(row.errors(), alone.errors());
        assert_eq!(row.digits(), alone.digits());
        // the cooling branch at N = 8 ends in its fold at 0.286: the row at 0.2 says so
        if state == State::Cooling {
            assert!(
                matches!(among[0].status(), Status::BranchLost { at } if (at - 0.28596104).abs() < 1e-8)
            );
        }
    }
}
