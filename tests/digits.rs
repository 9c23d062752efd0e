//! Every printed coefficient is right to the digits its row claims: the error bar of each
//! coefficient bounds its true error (against the 256-bit solution, itself checked to full
//! `f64` digits), `digits` is never optimistic for any single coefficient, and a
//! coefficient crossing zero is printed, not refused.

use sonine::expansion::equations::{Scheme, State};
use sonine::solve::{Expansion, Precision, Solution, Status};
use sonine::{Dimension, Restitution};

fn solve(d: u32, state: State, order: usize, alpha: &str, precision: Precision) -> Solution {
    Expansion::new(Dimension::integer(d).unwrap(), state, order)
        .unwrap()
        .with_scheme(Scheme::Nonlinear)
        .with_precision(precision)
        .unwrap()
        .solve(&Restitution::parse_list(alpha).unwrap())
        .unwrap()
        .remove(0)
}

/// The f64 rows the issue found over-claimed (norm-wise `digits` hid bad small coefficients):
/// now each coefficient's error bar covers its distance to the 256-bit solution, and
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
        let reference = solve(d, state, order, alpha, Precision::Bits(256));
        assert!(
            reference.digits().unwrap() > 15.0,
            "the reference is exact to f64"
        );
        let (x, y) = (
            plain.coefficients().unwrap(),
            reference.coefficients().unwrap(),
        );
        let errors = plain.errors().unwrap();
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
        let claimed = plain.digits().unwrap();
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
        assert!(s.digits().unwrap() >= 12.0, "{:?}", s.digits());
        assert_eq!(s.bits(), Some(106), "refined");
        let easy = solve(d, state, 4, alpha, Precision::Adaptive);
        assert_eq!(easy.bits(), Some(53), "an f64 row with 12 digits is kept");
        assert!(easy.digits().unwrap() >= 12.0);
    }
}

/// `a_2` crosses zero near `1/sqrt 2` (exactly there at N = 2, linear): the nonlinear row is
/// printed at every order, its absolute error far below the size of the solution.
#[test]
fn the_zero_crossing_prints_a_value_at_every_order() {
    for order in 2..=10 {
        for precision in [Precision::Adaptive, Precision::Double] {
            let s = solve(3, State::Cooling, order, "0.7071067811865476", precision);
            assert_eq!(s.status(), &Status::Converged, "N = {order} {precision:?}");
            // right in absolute terms against the size of the solution (at N = 2 the only
            // coefficient vanishes: the scale of a_2 nearby, 1e-4 (1 - alpha), as the solver's
            // own rule)
            let (a, errors) = (s.coefficients().unwrap(), s.errors().unwrap());
            let size = a.iter().fold(
                1e-4 * (1.0 - std::f64::consts::FRAC_1_SQRT_2),
                |m: f64, v| m.max(v.abs()),
            );
            assert!(
                errors[0] < 1e-9 * size,
                "N = {order}: {:e} against {size:e}",
                errors[0]
            );
        }
    }
}

/// Beyond double-double: at N = 30 (heated, alpha = 0.8) the double-double row has fewer than
/// 12 correct digits in some coefficient (the Jacobian's condition is ~1e30). The default
/// widens the arithmetic from that shortfall, and its row has 12 or more digits in every
/// coefficient, each error bar bounding the distance to a 1024-bit solution; the double-double
/// row's own error bars are honest too.
#[test]
fn the_default_widens_beyond_double_double_where_the_condition_asks() {
    let (d, state, order, alpha) = (3, State::Heated, 30, "0.8");
    let reference = solve(d, state, order, alpha, Precision::Bits(1024));
    assert_eq!(reference.bits(), Some(1024));
    let y = reference.coefficients().unwrap();
    let double_double = solve(d, state, order, alpha, Precision::DoubleDouble);
    assert!(
        double_double.digits().unwrap() < 12.0,
        "{:?}",
        double_double.digits()
    );
    let default = solve(d, state, order, alpha, Precision::Adaptive);
    assert!(default.bits().unwrap() > 106, "{:?}", default.bits());
    assert!(default.digits().unwrap() >= 12.0, "{:?}", default.digits());
    for row in [&double_double, &default] {
        let (x, errors) = (row.coefficients().unwrap(), row.errors().unwrap());
        for k in 0..x.len() {
            let err = (x[k] - y[k]).abs();
            assert!(
                err <= errors[k],
                "{:?} bits: a{} off by {err:e}, claimed {:e}",
                row.bits(),
                k + 2,
                errors[k]
            );
            if row.bits() == default.bits() {
                assert!(
                    err <= 1e-12 * y[k].abs(),
                    "a{}: {err:e} of {:e}",
                    k + 2,
                    y[k]
                );
            }
        }
    }
}

/// A width is any number of bits from 54 to 4096; others are refused naming the range.
#[test]
fn widths_parse_and_are_bounded() {
    assert_eq!("53".parse::<Precision>().unwrap(), Precision::Double);
    assert_eq!("106".parse::<Precision>().unwrap(), Precision::DoubleDouble);
    assert_eq!("300".parse::<Precision>().unwrap(), Precision::Bits(300));
    for bad in ["52", "4097", "-1", "1e3", "wide"] {
        let e = bad.parse::<Precision>().unwrap_err().to_string();
        assert!(e.contains("54 to 4096"), "{bad}: {e}");
    }
}

/// A printed `f64` row is at the rounding floor of `f64`, not at the continuation's tolerance:
/// d = 2 HCS, N = 3, alpha = 0.99 was printed with 8.9 digits (Newton stopped at a residual of
/// 7e-14); now at least 13, each coefficient within its error bar of the double-double row.
#[test]
fn an_f64_row_is_taken_to_the_floor_of_f64() {
    let plain = solve(2, State::Cooling, 3, "0.99", Precision::Double);
    let refined = solve(2, State::Cooling, 3, "0.99", Precision::DoubleDouble);
    assert!(plain.digits().unwrap() >= 13.0, "{:?}", plain.digits());
    let (x, y) = (
        plain.coefficients().unwrap(),
        refined.coefficients().unwrap(),
    );
    for ((a, b), e) in x.iter().zip(y).zip(plain.errors().unwrap()) {
        assert!((a - b).abs() <= *e, "{a} vs {b}: error bar {e}");
        assert!((a - b).abs() <= 1e-13 * b.abs(), "{a} vs {b}");
    }
}
