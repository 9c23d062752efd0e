//! The moment equations of the truncated Sonine expansion, with residual and Jacobian.
//!
//! Unknowns `a_2 .. a_N`; one equation for each `p = 2q = 4, 6, .., 2N`:
//!
//! - cooling state (HCS, `theory.md#eq-mu2`): `mu_p = (mu_2 / d) p <c^p>`;
//! - white-noise heated state (`theory.md#eq-rec1`): `mu_p = (mu_2 / (2d)) p (p + d - 2) <c^(p-2)>`.
//!
//! Both read `R_q(a) = s_q [mu_{2q}(a) - mu_2(a) L_q(a)] = 0` with `L_q` linear in the `a`'s
//! (`<c^p>` of the truncated `f` is exact Gaussian moments) and `mu_p = a^T M_p a` quadratic.
//! `K_d` cancels and is left out. The scale `s_q = 1 / (q (d/2)_q)` (one over `q` times the
//! Maxwellian `<c^{2q}>`) brings every equation to order one; the residual norms reported
//! everywhere are of these scaled equations.
//!
//! Schemes: [`Scheme::Linear`] replaces `R` by its first-order expansion about `a = 0` (what the
//! paper does); [`Scheme::Nonlinear`] keeps every term (quadratic `mu_p`, cubic right-hand side).

use crate::error::{Result, SonineError};
use crate::expansion::basis::moment_form;
use crate::expansion::collision::{CollisionMoments, CollisionTensor, Scope, sonine_index};
use crate::numeric::exact::pochhammer::pochhammer;
use crate::numeric::scalar::Scalar;
use crate::params::{Dimension, Restitution};
use dashu::rational::RBig;
use std::fmt;
use std::str::FromStr;

/// The homogeneous state whose scaled distribution is sought.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum State {
    /// Homogeneous cooling state (`theory.md#eq-mu2`).
    Cooling,
    /// Steady state under a white-noise thermostat (`theory.md#eq-rec1`).
    Heated,
}

/// Which terms of the truncated equations are kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scheme {
    /// First order in all the `a`'s (the paper's scheme).
    Linear,
    /// Every term of the truncated equations.
    Nonlinear,
}

impl State {
    /// The CLI name: `hcs` or `heated`.
    pub fn name(self) -> &'static str {
        match self {
            State::Cooling => "hcs",
            State::Heated => "heated",
        }
    }
}

impl Scheme {
    /// The CLI name: `linear` or `nonlinear`.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Linear => "linear",
            Scheme::Nonlinear => "nonlinear",
        }
    }

    /// The tensor entries this scheme needs.
    pub fn scope(self) -> Scope {
        match self {
            Scheme::Linear => Scope::Linear,
            Scheme::Nonlinear => Scope::Quadratic,
        }
    }
}

impl fmt::Display for State {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Scheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for State {
    type Err = SonineError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "hcs" | "cooling" => Ok(State::Cooling),
            "heated" => Ok(State::Heated),
            _ => Err(SonineError::invalid(
                "state",
                format!("unknown state '{s}' (expected hcs or heated)"),
            )),
        }
    }
}

impl FromStr for Scheme {
    type Err = SonineError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "linear" => Ok(Scheme::Linear),
            "nonlinear" => Ok(Scheme::Nonlinear),
            _ => Err(SonineError::invalid(
                "scheme",
                format!("unknown scheme '{s}' (expected linear or nonlinear)"),
            )),
        }
    }
}

/// The moment equations at one alpha, with every coefficient evaluated (exactly, then
/// converted to `T`).
///
/// Vectors of unknowns `x` hold `a_2 .. a_N`; internally `a = (1, x)` with `a_0 = 1` first.
#[derive(Clone, Debug)]
pub struct MomentEquations<T> {
    state: State,
    scheme: Scheme,
    /// `mu[q-1][i][j] = M_{2q}[k_i][k_j] / K_d`, `q = 1..N` (zero where not built).
    mu: Vec<Vec<Vec<T>>>,
    /// `M_2[k_i][k_j] / (K_d (1 - alpha^2))`.
    cooling: Vec<Vec<T>>,
    /// `E[S_{k_i}(A) S_{k_j}(B)]`, the collision-frequency matrix.
    frequency: Vec<Vec<T>>,
    /// `rhs[q-2][i]`: `L_q(a) = sum_i rhs[q-2][i] a_i`, `q = 2..N`.
    rhs: Vec<Vec<T>>,
    /// `s_q`, `q = 2..N`.
    scale: Vec<T>,
}

/// The alpha-independent parts of the moment equations of one state: the right-hand sides
/// `L_q` and the scales `s_q`, exact (`T = RBig`) or converted once to the arithmetic of the
/// equations ([`RightHandSides::to`]). Built once per (dimension, order, state) and shared by
/// the equations at every alpha.
#[derive(Clone, Debug)]
pub struct RightHandSides<T = RBig> {
    state: State,
    /// `rhs[q-2][i]`, `q = 2..N`.
    rhs: Vec<Vec<T>>,
    /// `s_q`, `q = 2..N`.
    scale: Vec<T>,
}

impl RightHandSides {
    /// The same, each value the nearest of `T`.
    pub fn to<T: Scalar>(&self) -> RightHandSides<T> {
        let convert = |v: &[RBig]| -> Vec<T> { v.iter().map(T::from_rational).collect() };
        RightHandSides {
            state: self.state,
            rhs: self.rhs.iter().map(|r| convert(r)).collect(),
            scale: convert(&self.scale),
        }
    }

    /// `L_q` and `s_q` of `state` for `d` and `truncation`.
    pub fn new(dim: &Dimension, truncation: crate::params::Truncation, state: State) -> Self {
        let order = truncation.order();
        let n = truncation.unknowns() + 1;
        let d = dim.value();
        let half_d = d / RBig::from(2);
        let mut rhs = Vec::with_capacity(order - 1);
        let mut scale = Vec::with_capacity(order - 1);
        for q in 2..=order {
            let qq = RBig::from(q);
            let (factor, form) = match state {
                // (mu_2 / d) p <c^p>,  p = 2q
                State::Cooling => (RBig::from(2) * &qq / d, moment_form(dim, order, q)),
                // (mu_2 / 2d) p (p + d - 2) <c^(p-2)>
                State::Heated => (
                    &qq * (RBig::from(2) * &qq + d - RBig::from(2)) / d,
                    moment_form(dim, order, q - 1),
                ),
            };
            rhs.push((0..n).map(|i| &factor * &form[sonine_index(i)]).collect());
            scale.push(RBig::ONE / (&qq * pochhammer(&half_d, q)));
        }
        RightHandSides { state, rhs, scale }
    }
}

impl<T: Scalar> MomentEquations<T> {
    /// The equations of `state` in `scheme` from the exact tensor evaluated at `alpha`.
    pub fn from_tensor(
        tensor: &CollisionTensor,
        state: State,
        scheme: Scheme,
        alpha: &Restitution,
    ) -> Result<Self> {
        Self::new(&tensor.at(alpha), tensor.dim(), state, scheme)
    }

    /// The equations of `state` in `scheme` from collision moments evaluated at one alpha
    /// (built by any [`crate::method::Method`], with at least the scope the scheme needs).
    pub fn new(
        moments: &CollisionMoments<T>,
        dim: &Dimension,
        state: State,
        scheme: Scheme,
    ) -> Result<Self> {
        let sides = RightHandSides::new(dim, moments.truncation, state);
        Self::assemble(moments.clone(), &sides.to(), scheme)
    }

    /// The equations from collision moments at one alpha and the right-hand sides of their
    /// state (of the same truncation, in the same arithmetic).
    pub fn assemble(
        moments: CollisionMoments<T>,
        sides: &RightHandSides<T>,
        scheme: Scheme,
    ) -> Result<Self> {
        if scheme == Scheme::Nonlinear && moments.scope == Scope::Linear {
            return Err(SonineError::invalid(
                "scheme",
                "the nonlinear scheme needs a tensor built with Scope::Quadratic",
            ));
        }
        Ok(MomentEquations {
            state: sides.state,
            scheme,
            mu: moments.mu,
            cooling: moments.cooling,
            frequency: moments.frequency,
            rhs: sides.rhs.clone(),
            scale: sides.scale.clone(),
        })
    }

    /// The state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The scheme.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// Number of unknowns `N - 1`.
    pub fn unknowns(&self) -> usize {
        self.scale.len()
    }

    fn full(&self, x: &[T]) -> Vec<T> {
        assert_eq!(
            x.len(),
            self.unknowns(),
            "MomentEquations: x must hold a_2 .. a_N"
        );
        let mut a = Vec::with_capacity(x.len() + 1);
        a.push(T::from_double(1.0));
        a.extend_from_slice(x);
        a
    }

    /// `a^T M a` and `M a` for one matrix.
    fn quadratic(m: &[Vec<T>], a: &[T]) -> (T, Vec<T>) {
        let ma = T::mat_vec(m, a);
        (dot(&ma, a), ma)
    }

    /// The residuals `R_q`, `q = 2..N`, of the scheme at `x = (a_2 .. a_N)`.
    ///
    /// # Panics
    /// If `x` does not hold the [`MomentEquations::unknowns`] coefficients `a_2 .. a_N`.
    pub fn residual(&self, x: &[T]) -> Vec<T> {
        match self.scheme {
            Scheme::Nonlinear => self.nonlinear(x, false).0,
            Scheme::Linear => self.linear(x).0,
        }
    }

    /// The Jacobian `dR_q / da_k` (rows `q = 2..N`, columns `k = 2..N`) at `x`.
    ///
    /// # Panics
    /// If `x` does not hold the [`MomentEquations::unknowns`] coefficients `a_2 .. a_N`.
    pub fn jacobian(&self, x: &[T]) -> Vec<Vec<T>> {
        match self.scheme {
            Scheme::Nonlinear => self.nonlinear(x, true).1,
            Scheme::Linear => self.linearization().1,
        }
    }

    /// [`MomentEquations::residual`] and [`MomentEquations::jacobian`] at `x` together, the
    /// products `M_{2q} a` formed once for both (the same values as the two apart).
    ///
    /// # Panics
    /// If `x` does not hold the [`MomentEquations::unknowns`] coefficients `a_2 .. a_N`.
    pub fn residual_and_jacobian(&self, x: &[T]) -> (Vec<T>, Vec<Vec<T>>) {
        match self.scheme {
            Scheme::Nonlinear => self.nonlinear(x, true),
            Scheme::Linear => self.linear(x),
        }
    }

    /// The linear scheme's residual `R(0) + J(0) x` and its Jacobian `J(0)`.
    fn linear(&self, x: &[T]) -> (Vec<T>, Vec<Vec<T>>) {
        let (r0, j0) = self.linearization();
        let residual = r0
            .into_iter()
            .zip(&j0)
            .map(|(r, row)| r + dot(row, x))
            .collect();
        (residual, j0)
    }

    /// The nonlinear scheme's residuals `R_q = s_q (a^T M_{2q} a - a^T M_2 a L_q(a))` and,
    /// with `with_jacobian`, their derivatives `s_q (2 (M_{2q} a)_k - 2 (M_2 a)_k L_q(a) -
    /// a^T M_2 a [L_q]_k)` (empty without).
    fn nonlinear(&self, x: &[T], with_jacobian: bool) -> (Vec<T>, Vec<Vec<T>>) {
        let a = self.full(x);
        let (mu2, m2a) = Self::quadratic(&self.mu[0], &a);
        let two = T::from_double(2.0);
        let mut residual = Vec::with_capacity(self.unknowns());
        let mut jacobian = Vec::with_capacity(if with_jacobian { self.unknowns() } else { 0 });
        for e in 0..self.unknowns() {
            let (mup, mpa) = Self::quadratic(&self.mu[e + 1], &a);
            let l = dot(&self.rhs[e], &a);
            if with_jacobian {
                jacobian.push(
                    (1..a.len())
                        .map(|i| {
                            self.scale[e].clone()
                                * (two.clone() * mpa[i].clone()
                                    - two.clone() * m2a[i].clone() * l.clone()
                                    - mu2.clone() * self.rhs[e][i].clone())
                        })
                        .collect(),
                );
            }
            residual.push(self.scale[e].clone() * (mup - mu2.clone() * l));
        }
        (residual, jacobian)
    }

    /// The size of the terms summed into each residual at `x`: `s_q (|a|^T |M_{2q}| |a| +
    /// |a|^T |M_2| |a| |L_q| |a|)` (nonlinear) or `|R(0)| + |J(0)| |x|` (linear). Rounding in a
    /// `b`-bit arithmetic perturbs residual `q` by a small multiple of `2^-b` times it.
    ///
    /// # Panics
    /// If `x` does not hold the [`MomentEquations::unknowns`] coefficients `a_2 .. a_N`.
    pub fn residual_terms(&self, x: &[T]) -> Vec<f64> {
        let magnitudes = |v: &[T]| -> Vec<f64> { v.iter().map(Scalar::magnitude).collect() };
        let dot_abs = |row: &[T], a: &[f64]| -> f64 {
            row.iter().zip(a).map(|(m, v)| m.magnitude() * v).sum()
        };
        let quadratic_abs = |m: &[Vec<T>], a: &[f64]| -> f64 {
            m.iter().zip(a).map(|(row, v)| v * dot_abs(row, a)).sum()
        };
        match self.scheme {
            Scheme::Nonlinear => {
                let a = magnitudes(&self.full(x));
                let mu2 = quadratic_abs(&self.mu[0], &a);
                (0..self.unknowns())
                    .map(|e| {
                        self.scale[e].magnitude()
                            * (quadratic_abs(&self.mu[e + 1], &a) + mu2 * dot_abs(&self.rhs[e], &a))
                    })
                    .collect()
            }
            Scheme::Linear => {
                let (r0, j0) = self.linearization();
                let x = magnitudes(x);
                r0.iter()
                    .zip(&j0)
                    .map(|(r, row)| r.magnitude() + dot_abs(row, &x))
                    .collect()
            }
        }
    }

    /// `R(0)` and `J(0)`: the linear scheme is `J(0) x = -R(0)`.
    pub fn linearization(&self) -> (Vec<T>, Vec<Vec<T>>) {
        let two = T::from_double(2.0);
        let m2 = &self.mu[0];
        let r0 = (0..self.unknowns())
            .map(|e| {
                self.scale[e].clone()
                    * (self.mu[e + 1][0][0].clone() - m2[0][0].clone() * self.rhs[e][0].clone())
            })
            .collect();
        let j0 = (0..self.unknowns())
            .map(|e| {
                (1..=self.unknowns())
                    .map(|i| {
                        self.scale[e].clone()
                            * (two.clone() * self.mu[e + 1][0][i].clone()
                                - two.clone() * m2[0][i].clone() * self.rhs[e][0].clone()
                                - m2[0][0].clone() * self.rhs[e][i].clone())
                    })
                    .collect()
            })
            .collect();
        (r0, j0)
    }

    /// Cooling-rate ratio `gamma / gamma_0 = mu_2 / mu_2(Maxwellian)` (`theory.md#eq-gamma2`):
    /// linearized in the linear scheme, `1 + 2 sum_k a_k M_2[0][k] / M_2[0][0]`; with every
    /// term in the nonlinear one, `a^T M_2 a / M_2[0][0]`. Finite at `alpha = 1`, where the
    /// common factor `1 - alpha^2` is divided out exactly.
    pub fn gamma_ratio(&self, x: &[T]) -> T {
        self.ratio(&self.cooling, x)
    }

    /// Collision-frequency ratio `omega / omega_0` of the truncated distribution (`theory.md#eq-omega2`,
    /// `1 - a_2/16` at first order and N = 2): `sum a_k a_l F[k][l]` with
    /// `F[k][l] = E[S_k(A) S_l(B)]`, linearized in the linear scheme.
    pub fn omega_ratio(&self, x: &[T]) -> T {
        self.ratio(&self.frequency, x)
    }

    /// `a^T G a / G[0][0]` (nonlinear) or `1 + 2 sum_k a_k G[0][k] / G[0][0]` (linear).
    fn ratio(&self, g: &[Vec<T>], x: &[T]) -> T {
        let a = self.full(x);
        let value = match self.scheme {
            Scheme::Nonlinear => Self::quadratic(g, &a).0,
            Scheme::Linear => {
                let two = T::from_double(2.0);
                g[0][0].clone() + two * dot(&g[0][1..], x)
            }
        };
        value / g[0][0].clone()
    }
}

fn dot<T: Scalar>(a: &[T], b: &[T]) -> T {
    a.iter()
        .zip(b)
        .fold(T::zero(), |acc, (x, y)| acc + x.clone() * y.clone())
}
