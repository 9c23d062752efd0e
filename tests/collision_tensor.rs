//! The exact collision tensor against Appendix A, conservation laws, and an independent
//! nested-quadrature integration of the full d-dimensional collision integral.

use dashu::rational::RBig;
use sonine::expansion::basis::SonineBasis;
use sonine::expansion::collision::{CollisionTensor, Scope};
use sonine::numeric::poly::AlphaPowers;
use sonine::{Dimension, Truncation};

fn r(n: i64, d: u64) -> RBig {
    RBig::from_parts(n.into(), d.into())
}

fn eval(tensor: &CollisionTensor, p: usize, k: usize, l: usize, alpha: &RBig) -> RBig {
    tensor
        .entry(p, k, l)
        .unwrap()
        .eval(&AlphaPowers::new(alpha, tensor.max_degree()))
}

/// `mu_2 = (1/2) eps K_d (1 + 3 a_2 / 16)` and `mu_4 = 2 K_d (T1 + a_2 T2)` (theory.md#eq-mu2app,
/// theory.md#eq-mu4app), exactly, as polynomials in alpha, for d = 1..5 and d = 5/2.
#[test]
fn appendix_a_mu2_and_mu4_exactly() {
    let dims: Vec<RBig> = (1..=5).map(RBig::from).chain([r(5, 2)]).collect();
    for d in dims {
        let dim = Dimension::new(d.clone()).unwrap();
        for scope in [Scope::Linear, Scope::Quadratic] {
            let tensor = CollisionTensor::build(&dim, Truncation::new(2).unwrap(), scope);
            for alpha in [r(0, 1), r(1, 3), r(7, 10), r(1, 1), r(123, 457)] {
                let a2 = &alpha * &alpha;
                let eps = RBig::ONE - &a2;
                let t1 = r(1, 4) * &eps * (&d + r(3, 2) + &a2);
                let t2 = r(3, 128) * &eps * (r(10, 1) * &d + r(39, 1) + r(10, 1) * &a2)
                    + r(1, 4) * (RBig::ONE + &alpha) * (&d - RBig::ONE);
                assert_eq!(eval(&tensor, 2, 0, 0, &alpha), r(1, 2) * &eps);
                // mu_2 = M[0][0] + 2 a_2 M[0][2]: the a_2 coefficient is (1/2) eps (3/16).
                assert_eq!(r(2, 1) * eval(&tensor, 2, 0, 2, &alpha), r(3, 32) * &eps);
                assert_eq!(eval(&tensor, 4, 0, 0, &alpha), r(2, 1) * &t1);
                assert_eq!(r(2, 1) * eval(&tensor, 4, 0, 2, &alpha), r(2, 1) * &t2);
            }
        }
    }
}

/// Energy is conserved in elastic collisions: every `M_2[k][l]` carries `1 - alpha^2`, and
/// every `M_p[0][0]` (the Maxwellian) vanishes at `alpha = 1` (theory.md#eq-mu).
#[test]
fn elastic_maxwellian_is_stationary_and_energy_conserved() {
    for d in [1u32, 2, 3, 7] {
        let dim = Dimension::integer(d).unwrap();
        let order = 12;
        let tensor =
            CollisionTensor::build(&dim, Truncation::new(order).unwrap(), Scope::Quadratic);
        for q in 1..=order {
            assert_eq!(
                eval(&tensor, 2 * q, 0, 0, &RBig::ONE),
                RBig::ZERO,
                "mu_{} at alpha = 1, d = {d}",
                2 * q
            );
        }
        let ks: Vec<usize> = std::iter::once(0).chain(2..=order).collect();
        for &k in &ks {
            for &l in &ks {
                assert_eq!(
                    eval(&tensor, 2, k, l, &RBig::ONE),
                    RBig::ZERO,
                    "M_2[{k}][{l}] at alpha = 1"
                );
                let reduced = tensor.cooling_entry(k, l).unwrap();
                let alpha = r(3, 7);
                let back = reduced.eval(&AlphaPowers::new(&alpha, 2 * order))
                    * (RBig::ONE - &alpha * &alpha);
                assert_eq!(back, eval(&tensor, 2, k, l, &alpha));
            }
        }
    }
}

/// The linear build holds exactly the `k = 0` / `l = 0` entries of the quadratic one.
#[test]
fn linear_scope_is_a_sub_tensor() {
    let dim = Dimension::integer(3).unwrap();
    let t = Truncation::new(6).unwrap();
    let lin = CollisionTensor::build(&dim, t, Scope::Linear);
    let full = CollisionTensor::build(&dim, t, Scope::Quadratic);
    for p in (2..=12).step_by(2) {
        for k in std::iter::once(0).chain(2..=6) {
            assert_eq!(lin.entry(p, k, 0).unwrap(), full.entry(p, k, 0).unwrap());
            assert_eq!(lin.entry(p, 0, k).unwrap(), full.entry(p, 0, k).unwrap());
        }
    }
    assert!(lin.entry(4, 2, 2).is_err());
    assert!(full.entry(14, 0, 0).is_err());
    assert!(full.entry(4, 1, 0).is_err());
}

/// An order-8 tensor and an order-3 tensor agree on their common entries (truncation does not
/// change the collision integrals, only which are used).
#[test]
fn entries_do_not_depend_on_the_truncation() {
    let dim = Dimension::integer(2).unwrap();
    let small = CollisionTensor::build(&dim, Truncation::new(3).unwrap(), Scope::Quadratic);
    let large = CollisionTensor::build(&dim, Truncation::new(8).unwrap(), Scope::Quadratic);
    for p in [2, 4, 6] {
        for k in [0, 2, 3] {
            for l in [0, 2, 3] {
                assert_eq!(small.entry(p, k, l).unwrap(), large.entry(p, k, l).unwrap());
            }
        }
    }
}

/// Gauss–Legendre nodes and weights on `[lo, hi]` (Newton on the Legendre recurrence).
fn gauss_legendre(n: usize, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut derivative = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                derivative = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / derivative;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            let w = 2.0 / ((1.0 - x * x) * derivative * derivative);
            (0.5 * (hi - lo) * x + 0.5 * (hi + lo), 0.5 * (hi - lo) * w)
        })
        .collect()
}

/// Gauss–Hermite nodes and weights for the weight `exp(-2 x^2)`, `n` even: Newton on the
/// orthonormal Hermite recurrence for the `n/2` positive nodes of `exp(-t^2)` (initial guesses
/// as in Numerical Recipes' `gauher`), mirrored, then scaled by `1/sqrt 2`.
fn gauss_hermite_2(n: usize) -> Vec<(f64, f64)> {
    assert!(n.is_multiple_of(2) && n >= 4);
    let pi_quarter = std::f64::consts::PI.powf(-0.25);
    let mut roots: Vec<f64> = Vec::with_capacity(n / 2);
    let mut pairs = Vec::with_capacity(n);
    for i in 0..n / 2 {
        let mut z = match i {
            0 => (2.0 * n as f64 + 1.0).sqrt() - 1.85575 * (2.0 * n as f64 + 1.0).powf(-1.0 / 6.0),
            1 => roots[0] - 1.14 * (n as f64).powf(0.426) / roots[0],
            2 => 1.86 * roots[1] - 0.86 * roots[0],
            3 => 1.91 * roots[2] - 0.91 * roots[1],
            _ => 2.0 * roots[i - 1] - roots[i - 2],
        };
        let mut derivative = 0.0;
        for _ in 0..200 {
            let (mut p1, mut p2) = (pi_quarter, 0.0);
            for j in 1..=n {
                let p3 = p2;
                p2 = p1;
                p1 = z * (2.0 / j as f64).sqrt() * p2 - ((j - 1) as f64 / j as f64).sqrt() * p3;
            }
            derivative = (2.0 * n as f64).sqrt() * p2;
            let dz = p1 / derivative;
            z -= dz;
            if dz.abs() < 1e-15 {
                break;
            }
        }
        roots.push(z);
        let w = 2.0 / (derivative * derivative);
        let (x, wx) = (
            z * std::f64::consts::FRAC_1_SQRT_2,
            w * std::f64::consts::FRAC_1_SQRT_2,
        );
        pairs.push((x, wx));
        pairs.push((-x, wx));
    }
    pairs
}

/// Independent deterministic integration of the full collision integral, in coordinates the
/// library does not use: centre of mass `C` and relative velocity `g = G e_z` (rotated onto the
/// z axis), `s` at polar angle `θ` to `g`. `phi(c1) phi(c2) = pi^-d exp(-2 C^2 - G^2/2)`, so
///
/// ```text
/// M_p[k][l] / K_d = -(1/2) sqrt(2 pi) pi^-d ∫ G^{d-1} dG ∫' ds ∫ d^dC (G cos θ) e^{-2C^2 - G^2/2}
///                   S_k(c1^2) S_l(c2^2) Δ(c1^p + c2^p)
/// ```
///
/// with `∫' ds = ∫_{-π/2}^{π/2} dθ` (d = 2) or `2π ∫_0^{π/2} sin θ dθ` (d = 3, the azimuth
/// of `s` about `g` taken out by symmetry), and the vector collision rule
/// `c1* = c1 - (1+alpha)/2 (g.s) s`. `C` by Gauss–Hermite (exact: polynomial in `C`), `G` and
/// `θ` by Gauss–Legendre (spectral). `M[k][l]` and `M[l][k]` are integrated separately.
#[test]
fn tensor_entries_match_nested_quadrature() {
    let order = 4;
    let entries = [
        (6, 0, 3),
        (6, 2, 3),
        (6, 3, 2),
        (8, 3, 3),
        (4, 2, 2),
        (8, 4, 0),
        (8, 2, 4),
        (8, 4, 3),
    ];
    for d in [2usize, 3] {
        let dim = Dimension::integer(d as u32).unwrap();
        let tensor =
            CollisionTensor::build(&dim, Truncation::new(order).unwrap(), Scope::Quadratic);
        let basis = SonineBasis::new(&dim, Truncation::new(order).unwrap());
        let coefficients: Vec<Vec<f64>> = (0..=order)
            .map(|k| {
                basis
                    .coefficients(k)
                    .iter()
                    .map(|c| c.to_f64().value())
                    .collect()
            })
            .collect();
        let sonine = |k: usize, x: f64| -> f64 {
            coefficients[k].iter().rev().fold(0.0, |acc, c| acc * x + c)
        };
        let hermite = gauss_hermite_2(14);
        let radial = gauss_legendre(90, 0.0, 14.0);
        let (angles, s_measure): (Vec<(f64, f64)>, f64) = if d == 2 {
            (
                gauss_legendre(
                    40,
                    -std::f64::consts::FRAC_PI_2,
                    std::f64::consts::FRAC_PI_2,
                ),
                1.0,
            )
        } else {
            (
                gauss_legendre(30, 0.0, std::f64::consts::FRAC_PI_2),
                2.0 * std::f64::consts::PI,
            )
        };
        // Tensor-product Gauss–Hermite grid for C in d dimensions.
        let mut centres: Vec<(Vec<f64>, f64)> = vec![(Vec::new(), 1.0)];
        for _ in 0..d {
            centres = centres
                .iter()
                .flat_map(|(c, w)| {
                    hermite.iter().map(move |&(x, wx)| {
                        let mut next = c.clone();
                        next.push(x);
                        (next, w * wx)
                    })
                })
                .collect();
        }
        for alpha in [0.3f64, 0.8] {
            let mut sums = vec![0.0f64; entries.len()];
            for &(g, wg) in &radial {
                for &(theta, wt) in &angles {
                    let jac = if d == 2 { 1.0 } else { theta.sin() };
                    let mut s = vec![0.0; d];
                    s[0] = theta.sin();
                    s[d - 1] = theta.cos();
                    let gs = g * theta.cos();
                    let outer = wg
                        * wt
                        * s_measure
                        * jac
                        * g.powi(d as i32 - 1)
                        * gs
                        * (-0.5 * g * g).exp();
                    for (c, wc) in &centres {
                        let mut c1 = c.clone();
                        let mut c2 = c.clone();
                        c1[d - 1] += 0.5 * g;
                        c2[d - 1] -= 0.5 * g;
                        let kick = 0.5 * (1.0 + alpha) * gs;
                        let sq = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>();
                        let c1s: Vec<f64> = (0..d).map(|i| c1[i] - kick * s[i]).collect();
                        let c2s: Vec<f64> = (0..d).map(|i| c2[i] + kick * s[i]).collect();
                        let (x1, x2, x1s, x2s) = (sq(&c1), sq(&c2), sq(&c1s), sq(&c2s));
                        for (e, &(p, k, l)) in entries.iter().enumerate() {
                            let q = (p / 2) as i32;
                            let delta = x1s.powi(q) + x2s.powi(q) - x1.powi(q) - x2.powi(q);
                            sums[e] += outer * wc * sonine(k, x1) * sonine(l, x2) * delta;
                        }
                    }
                }
            }
            let prefactor =
                -0.5 * (2.0 * std::f64::consts::PI).sqrt() * std::f64::consts::PI.powi(-(d as i32));
            let alpha_exact = RBig::try_from(alpha).unwrap();
            for (e, &(p, k, l)) in entries.iter().enumerate() {
                let numeric = prefactor * sums[e];
                let exact = eval(&tensor, p, k, l, &alpha_exact).to_f64().value();
                // Scale of the integrand: the loss-free Maxwellian entry of the same p.
                let scale = eval(&tensor, p, 0, 0, &RBig::ZERO).to_f64().value().abs();
                assert!(
                    (numeric - exact).abs() < 1e-10 * scale,
                    "d={d} alpha={alpha} M_{p}[{k}][{l}]: exact {exact}, quadrature {numeric}"
                );
            }
        }
    }
}

/// The continuation's fast evaluation (Horner in double-double on coefficients converted once)
/// gives the correctly rounded `f64` of every entry: equal, entry by entry, to the exact
/// evaluation rounded once, at N = 20 (d = 2, 3) on a grid of alphas including the ends.
#[test]
fn rounded_evaluation_is_the_exact_one_rounded() {
    for d in [2u32, 3] {
        let tensor = CollisionTensor::build(
            &Dimension::integer(d).unwrap(),
            Truncation::new(20).unwrap(),
            Scope::Quadratic,
        );
        let mut alphas = sonine::Restitution::parse_list("0:0.0625:1").unwrap();
        alphas.extend(sonine::Restitution::parse_list("0.3,0.7071067811865476,0.99").unwrap());
        for alpha in alphas {
            assert!(
                tensor.at_rounded(&alpha) == tensor.at::<f64>(&alpha),
                "d = {d}, alpha = {alpha}"
            );
        }
    }
}

/// An entry outside the tensor, or one its scope did not build, is a typed error naming it,
/// never a panic or a zero.
#[test]
fn entries_outside_the_tensor_or_its_scope_are_refused() {
    use sonine::error::{SonineError, TensorError};
    let dim = Dimension::integer(3).unwrap();
    let t = Truncation::new(4).unwrap();
    let linear = CollisionTensor::build(&dim, t, Scope::Linear);
    for (p, k, l) in [(3, 0, 0), (0, 0, 0), (10, 0, 0), (4, 1, 0), (4, 0, 5)] {
        assert_eq!(
            linear.entry(p, k, l).unwrap_err(),
            TensorError::OutsideTensor { p, k, l, order: 4 }
        );
    }
    // the linear scope builds k = 0 or l = 0 only
    assert!(linear.entry(4, 0, 2).is_ok() && linear.cooling_entry(2, 0).is_ok());
    let missing = linear.entry(4, 2, 2).unwrap_err();
    assert_eq!(missing, TensorError::MissingEntry { p: 4, k: 2, l: 2 });
    let message = SonineError::from(missing).to_string();
    assert!(
        message.starts_with("collision tensor entry M_4[2][2] was not built"),
        "{message}"
    );
    let quadratic = CollisionTensor::build(&dim, t, Scope::Quadratic);
    assert!(quadratic.entry(4, 2, 2).is_ok());
}
