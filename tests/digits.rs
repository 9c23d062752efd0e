//! Every printed coefficient is right to the digits its row claims: the error bar of each
//! coefficient bounds its true error (against the double-double solution, itself checked to
//! full `f64` digits), `digits` is never optimistic for any single coefficient, and a
//! coefficient crossing zero is printed, not refused.

use sonine::equations::{Scheme, State};
use sonine::method::Method;
use sonine::solve::{Expansion, Precision, Solution, Status};
use sonine::{Dimension, Restitution, Truncation};

fn solve(d: u32, state: State, order: usize, alpha: &str, precision: Precision) -> Solution {
    Expansion {
        dim: Dimension::integer(d).unwrap(),
        state,
        scheme: Scheme::Nonlinear,
        truncation: Truncation::new(order).unwrap(),
        method: Method::Exact,
        precision,
    }
    .solve(&Restitution::parse_list(alpha).unwrap())
    .unwrap()
    .remove(0)
}

/// The f64 rows the issue found over-claimed (norm-wise `digits` hid bad small coefficients):
/// now each coefficient's error bar covers its distance to the double-double solution, and
/// `digits` is at most the worst coefficient's true digits.
#[test]
fn per_coefficient_error_bars_bound_the_true_errors() {
    for (d, state, order, alpha) in [
        (3, State::Heated, 20, "0.8"),
        (3, State::Cooling, 20, "0.8"),
        (3, State::Cooling, 4, "0.697194194975"),
        (2, State::Heated, 16, "0.3"),
    ] {
        let plain = solve(d, state, order, alpha, Precision::Double);
        let reference = solve(d, state, order, alpha, Precision::DoubleDouble);
        assert!(
            reference.digits.unwrap() > 15.0,
            "the reference is exact to f64"
        );
        let (x, y) = (
            plain.coefficients.as_ref().unwrap(),
            reference.coefficients.as_ref().unwrap(),
        );
        let errors = plain.errors.as_ref().unwrap();
        let mut true_digits = f64::INFINITY;
        for k in 0..x.len() {
            let err = (x[k] - y[k]).abs();
            assert!(
                err <= errors[k],
                "d = {d} {state:?} N = {order} alpha = {alpha}: a{} off by {err:e}, claimed {:e}",
                k + 2,
                errors[k]
            );
            if err > 0.0 {
                true_digits = true_digits.min(-(err / y[k].abs()).log10());
            }
        }
        let claimed = plain.digits.unwrap();
        assert!(
            claimed <= true_digits + 0.5,
            "d = {d} {state:?} N = {order} alpha = {alpha}: claims {claimed:.1} digits, has {true_digits:.1}"
        );
    }
}

/// By default (`Precision::Adaptive`) every coefficient of those rows has 12 or more correct
/// digits: the rows with fewer in `f64` are refined in double-double.
#[test]
fn the_default_prints_twelve_digits_in_every_coefficient() {
    for (d, state, order, alpha) in [
        (3, State::Heated, 20, "0.8"),
        (3, State::Cooling, 20, "0.8"),
    ] {
        let s = solve(d, state, order, alpha, Precision::Adaptive);
        assert!(s.digits.unwrap() >= 12.0, "{:?}", s.digits);
        assert_eq!(s.bits, Some(106), "refined");
        let easy = solve(d, state, 4, alpha, Precision::Adaptive);
        assert_eq!(easy.bits, Some(53), "an f64 row with 12 digits is kept");
        assert!(easy.digits.unwrap() >= 12.0);
    }
}

/// `a_2` crosses zero near `1/sqrt 2` (exactly there at N = 2, linear): the nonlinear row is
/// printed at every order, its absolute error far below the size of the solution.
#[test]
fn the_zero_crossing_prints_a_value_at_every_order() {
    for order in 2..=10 {
        for precision in [Precision::Adaptive, Precision::Double] {
            let s = solve(3, State::Cooling, order, "0.7071067811865476", precision);
            assert_eq!(s.status, Status::Converged, "N = {order} {precision:?}");
            // right in absolute terms against the size of the solution (at N = 2 the only
            // coefficient vanishes: the scale of a_2 nearby, 1e-4 (1 - alpha), as the solver's
            // own rule)
            let (a, errors) = (s.coefficients.unwrap(), s.errors.unwrap());
            let size = a
                .iter()
                .fold(1e-4 * (1.0 - 0.7071067811865476), |m: f64, v| {
                    m.max(v.abs())
                });
            assert!(
                errors[0] < 1e-9 * size,
                "N = {order}: {:e} against {size:e}",
                errors[0]
            );
        }
    }
}
