//! The tail basis against the exact Sonine tensor (the Gaussian weight), and the constraints
//! at a solution.

use super::{TailBasis, TailEquations, TailExpansion};
use crate::expansion::collision::{CollisionTensor, Scope, position};
use crate::expansion::equations::State;
use crate::solve::SquareSystem;
use crate::{Dimension, Restitution, Truncation};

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
                let sign = if (j + k).is_multiple_of(2) { 1.0 } else { -1.0 };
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
