//! The collision moments by Gauss quadrature (the rules: `numeric::gauss`).
//!
//! In the collision frame (`method::integrand`) every average is a product of one-dimensional
//! Gaussian-type integrals, and the integrand is a polynomial in `u^2`, `v`, `P1`, `P2`
//! (odd powers of `u` cancel between `±u`):
//!
//! - `u`: `∫ |u| e^{-u^2} g(u) du = (1/2) ∫_0^∞ e^{-t} [g(√t) + g(-√t)] dt` — Gauss–Laguerre;
//! - `v`: `π^{-1/2} ∫ e^{-v^2} g(v) dv` — Gauss–Hermite;
//! - `P`: `Γ((d-1)/2)^{-1} ∫ P^{(d-3)/2} e^{-P} g(P) dP` — generalized Gauss–Laguerre
//!   (`P = 0` exactly for `d = 1`).
//!
//! Each rule is exact (to rounding) once `2K - 1` reaches its variable's polynomial degree:
//! `<= 3N` in `t`, `<= 6N` in `v`, `<= 2N - 1` in `P` (`S_k(A)` has degree `k <= N` in `P1`,
//! `A*^q - A^q` degree `q - 1`). The `v` rule takes the `K` nodes asked for (`K >= 3N + 1`
//! makes the whole integral exact); the `t` and `P` rules take `K` nodes too, but never more
//! than `ceil((3N + 1)/2)` and `N + 1`, where they are already exact: a larger rule integrates
//! the same polynomial to the same value, so below those caps nothing changes and above them
//! only the rounding could (`N` nodes would do for `P`; the one more keeps every row compared
//! bit for bit what the uncapped rules gave, for `1/N` of the cost). At `K = 3N + 1` the frame
//! has `2 ceil((3N+1)/2) (3N+1) (N+1)` points instead of `2 (3N+1)^3`, a sixth. The `P` rule
//! of `N + 1` nodes is the closed-form integral over `P` (the `ρ` coefficients of
//! [`crate::expansion::collision`]) without its monomial sums, whose alternating terms cancel
//! catastrophically in floating point (`E_P[S_N(x + P)]` in monomials, d = 3, `x` in
//! `0.5..80`: the terms' absolute sum is up to `8e7` times the result at N = 16, `4e14` at
//! N = 30): the Sonine polynomials are evaluated by their
//! recurrence at each node instead. The sum over `P1`, `P2` factorizes at each `(u, v)` node,
//! so the cost is `O(K_t K_v (K_P N^2 + N^3))`: `K^2` points of the `(u, v)` plane times
//! polynomial work in `N`, where it was `K^3` points. The linear scope needs only `S_0 = 1`
//! of the second particle and no `N^3` outer products, but the sums over the first particle
//! are the same: it saves about half, not an order (unlike the exact and Monte Carlo
//! builders).

use crate::error::{Result, SonineError};
use crate::expansion::basis::SonineBasis;
use crate::expansion::collision::{CollisionMoments, Scope};
use crate::method::integrand::{CollisionIntegrand, ParticleValues};
use crate::numeric::float::real::Real;
use crate::numeric::gauss::GaussRule;
use crate::params::{Dimension, Restitution, Truncation};

/// The three rules of the collision frame (probability measures).
#[derive(Clone, Debug)]
pub(crate) struct FrameRules<R> {
    /// `u` with density `|u| e^{-u^2}` (signed nodes `±√t`).
    pub u: GaussRule<R>,
    /// `v` with density `e^{-v^2} / sqrt(pi)`.
    pub v: GaussRule<R>,
    /// `P` with the Gamma(`(d-1)/2`) density.
    pub p: GaussRule<R>,
}

impl<R: Real> FrameRules<R> {
    /// `nodes` nodes per rule (`2 nodes` signed nodes for `u`), the `t` and `P` rules capped
    /// where they are exact for the polynomials of `truncation`.
    pub(crate) fn new(dim: &Dimension, nodes: usize, truncation: Truncation) -> Self {
        let order = truncation.order();
        let t = GaussRule::<R>::laguerre(nodes.min((3 * order + 2) / 2), R::from_f64(0.0));
        let half = R::from_f64(0.5);
        let mut u = GaussRule {
            nodes: Vec::with_capacity(2 * t.nodes.len()),
            weights: Vec::with_capacity(2 * t.nodes.len()),
        };
        for (x, w) in t.nodes.iter().zip(&t.weights) {
            for sign in [1.0, -1.0] {
                u.nodes.push(R::from_f64(sign) * x.sqrt());
                u.weights.push(half * *w);
            }
        }
        let shape = (dim.value() - dashu::rational::RBig::ONE) / dashu::rational::RBig::from(2);
        let p = if shape == dashu::rational::RBig::ZERO {
            GaussRule {
                nodes: vec![R::from_f64(0.0)],
                weights: vec![R::from_f64(1.0)],
            }
        } else {
            GaussRule::laguerre(
                nodes.min(order + 1),
                crate::numeric::float::real::from_rational::<R>(&shape) - R::from_f64(1.0),
            )
        };
        FrameRules {
            u,
            v: GaussRule::hermite(nodes),
            p,
        }
    }
}

/// Per-particle sums over the `P` rule at one `(u, v)`: `y[k] = sum w S_k(A)` and
/// `x[k][q] = sum w S_k(A) (A*^q - A^q)`.
#[derive(Clone, Debug, Default)]
pub(crate) struct ParticleSums<R> {
    pub y: Vec<R>,
    pub x: Vec<R>,
    order: usize,
}

impl<R: Real> ParticleSums<R> {
    pub(crate) fn new(positions: usize, order: usize) -> Self {
        ParticleSums {
            y: vec![R::from_f64(0.0); positions],
            x: vec![R::from_f64(0.0); positions * order],
            order,
        }
    }

    pub(crate) fn clear(&mut self) {
        self.y.iter_mut().for_each(|y| *y = R::from_f64(0.0));
        self.x.iter_mut().for_each(|x| *x = R::from_f64(0.0));
    }

    pub(crate) fn add(&mut self, weight: R, values: &ParticleValues<R>) {
        for (k, s) in values.sonine.iter().enumerate() {
            let ws = weight * *s;
            self.y[k] += ws;
            for (q, c) in values.change.iter().enumerate() {
                self.x[k * self.order + q] += ws * *c;
            }
        }
    }

    /// `S_k(A) S_l(B) ((A*^q - A^q) + (B*^q - B^q))` summed over the two particles' points
    /// (`q` counted from 0 for `p = 2`).
    pub(crate) fn pair(&self, other: &ParticleSums<R>, q: usize, k: usize, l: usize) -> R {
        self.x[k * self.order + q] * other.y[l] + self.y[k] * other.x[l * self.order + q]
    }
}

/// The `(i, j)` position pairs, `i <= j`, that a scope needs.
pub(crate) fn scope_pairs(scope: Scope, positions: usize) -> Vec<(usize, usize)> {
    (0..positions)
        .flat_map(|i| (i..positions).map(move |j| (i, j)))
        .filter(|&(i, _)| scope == Scope::Quadratic || i == 0)
        .collect()
}

/// Empty moments of a truncation, to be filled.
pub(crate) fn empty_moments(truncation: Truncation, scope: Scope) -> CollisionMoments<f64> {
    let n = truncation.unknowns() + 1;
    CollisionMoments {
        truncation,
        scope,
        mu: vec![vec![vec![0.0; n]; n]; truncation.order()],
        cooling: vec![vec![0.0; n]; n],
        frequency: vec![vec![0.0; n]; n],
    }
}

/// Store `value` at `(i, j)` and `(j, i)`.
pub(crate) fn set_symmetric(m: &mut [Vec<f64>], i: usize, j: usize, value: f64) {
    m[i][j] = value;
    m[j][i] = value;
}

/// Most quadrature nodes per rule (exact from `3N + 1`, so 121 at the largest order).
pub const MAX_NODES: usize = 200;

/// Refuse a number of nodes per rule outside `1..=MAX_NODES`.
///
/// # Errors
///
/// [`SonineError::InvalidParameter`] naming `nodes`.
pub fn check_nodes(nodes: usize) -> Result<()> {
    if (1..=MAX_NODES).contains(&nodes) {
        Ok(())
    } else {
        Err(SonineError::invalid(
            "nodes",
            format!("quadrature takes 1..={MAX_NODES} nodes per rule, got {nodes}"),
        ))
    }
}

/// The collision moments at `alpha` by Gauss quadrature with `nodes` nodes per rule, summed
/// in double-double ([`faer::fx128`]) so that every entry, however small against the terms
/// that cancel into it, is right to `f64` rounding once the rules are exact.
///
/// # Errors
///
/// [`SonineError::InvalidParameter`] if `nodes` is outside `1..=MAX_NODES`.
pub fn moments(
    dim: &Dimension,
    truncation: Truncation,
    scope: Scope,
    alpha: &Restitution,
    nodes: usize,
) -> Result<CollisionMoments<f64>> {
    check_nodes(nodes)?;
    type R = faer::fx128;
    let basis = SonineBasis::new(dim, truncation);
    let integrand = CollisionIntegrand::<R>::new(&basis, alpha.value());
    let rules = FrameRules::<R>::new(dim, nodes, truncation);
    let (positions, order) = (integrand.positions(), integrand.order());
    let pairs = scope_pairs(scope, positions);
    let second = if scope == Scope::Linear { 1 } else { positions };
    let zero = R::from_f64(0.0);
    let mut mu_sums = vec![zero; pairs.len() * order];
    let mut cooling_sums = vec![zero; pairs.len()];
    let mut frequency_sums = vec![zero; pairs.len()];
    let mut one = ParticleSums::new(positions, order);
    let mut two = ParticleSums::new(positions, order);
    let mut values = ParticleValues {
        sonine: Vec::new(),
        change: Vec::new(),
    };
    for (&u, &wu) in rules.u.nodes.iter().zip(&rules.u.weights) {
        for (&v, &wv) in rules.v.nodes.iter().zip(&rules.v.weights) {
            one.clear();
            two.clear();
            for (&p, &wp) in rules.p.nodes.iter().zip(&rules.p.weights) {
                integrand.particle(u, v, p, positions, &mut values);
                one.add(wp, &values);
                integrand.particle(-u, v, p, second, &mut values);
                two.add(wp, &values);
            }
            let w = wu * wv;
            for (e, &(i, j)) in pairs.iter().enumerate() {
                // linear scope: the entry (0, j) is computed as its mirror (j, 0), which needs
                // only S_0 = 1 of the second particle
                let (i, j) = if scope == Scope::Linear {
                    (j, i)
                } else {
                    (i, j)
                };
                for q in 0..order {
                    mu_sums[e * order + q] += w * one.pair(&two, q, i, j);
                }
                let both = w * one.y[i] * two.y[j];
                cooling_sums[e] += u * u * both;
                frequency_sums[e] += both;
            }
        }
    }
    let mut out = empty_moments(truncation, scope);
    for (e, &(i, j)) in pairs.iter().enumerate() {
        for q in 0..order {
            set_symmetric(&mut out.mu[q], i, j, -0.5 * mu_sums[e * order + q].to_f64());
        }
        set_symmetric(&mut out.cooling, i, j, 0.5 * cooling_sums[e].to_f64());
        set_symmetric(&mut out.frequency, i, j, frequency_sums[e].to_f64());
    }
    Ok(out)
}
