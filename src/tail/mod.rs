//! Beyond the Sonine series: a trial space whose weight carries the high-energy tail, so that
//! the scaled distribution converges at every alpha.
//!
//! In the cooling state the tail $f \sim e^{-A c}$ makes $\int f^2/\phi$ diverge for every
//! Gaussian weight: the Sonine coefficients grow factorially and the truncated Sonine systems
//! approximate an asymptotic series (theory.md#eq-tail-weight). Here
//!
//! $$ f(c) = w(c) \sum_{j=0}^{K} b_j P_j(c^2), \qquad
//!    w(c) = \exp\!\Big(-\frac{c^2}{(1 + c^2/c_t^2)^{(2-\gamma)/2}}\Big), $$
//!
//! Gaussian in the bulk and $e^{-k c^\gamma}$ far out ($\gamma = 1$ cooling, $3/2$ heated,
//! $k = c_t^{2-\gamma}$; `weight`), with $P_j$ orthonormal for $w(c) c^{d-1} dc$
//! (`polynomials`). The `K + 1` equations (`equations`) are normalization, temperature and
//! the exact moment relations `theory.md#eq-mu2` / `theory.md#eq-rec1` for $p = 4, .., 2K$, with the collision
//! moments $\mu_p = b^T T_p b$ by quadrature in the collision frame (`tensor`); Newton
//! (`solve::newton`) solves degree `K` from degree `K - 1` padded with a zero, degree 2
//! from the Maxwellian's projection. The answer is reported as the Sonine coefficients of the
//! computed `f`, $a_k = \langle S_k(c^2) \rangle / N_k$ (what DSMC measures), with an error
//! bar from the convergence in `K`.
//!
//! The tail scale: convergence needs $k < 2A$ (beyond it $\int f^2/w$ diverges and the
//! sequence wanders like plain Sonine); the default is $k = 1.5 A_2$ with $A_2$ the tail
//! coefficient of the paper's `N = 2` solution (`theory.md#eq-a2`, `theory.md#eq-a2h`, `theory.md#eq-gamma2`), which differs
//! from the converged one by under 1 %. At `alpha = 1` there is no tail and `w = e^{-c^2}`.

mod basis;
mod equations;
mod polynomials;
mod tensor;
mod weight;

use basis::TailBasis;
pub use basis::{PANEL_POINTS, TAIL_SONINE};
use equations::TailEquations;

use crate::error::{Result, SonineError};
use crate::expansion::derived::tail_coefficient;
use crate::expansion::equations::State;
use crate::params::{Dimension, Restitution, to_f64};
use crate::solve::assessment::verdict::{Verdict, VerdictKind, verdict_with_floor};
use crate::solve::{F64_DIGITS, SquareSystem, newton_to_floor};

/// Highest degree `K` of the tail basis.
pub const TAIL_ORDER_MAX: usize = 40;

/// The default tail scale in units of the tail coefficient `A`: `k = 1.5 A`.
pub const TAIL_SCALE_FACTOR: f64 = 1.5;

/// The smallest tail scale `k` a caller may set ([`TailExpansion::with_tail_scale`]; any finite
/// `k` above it is taken: a large one makes the weight Gaussian out to its crossover `c_t`, `k`
/// cooling and `k^2` heated, and the basis the Sonine one). The defaults (`1.5 A`) grow with `d` and alpha: measured from 2.2 (d = 1 heated,
/// alpha = 0) to 2.6e3 (d = 300 HCS, alpha = 0.99). Far below, the weight `exp(-k c)` reaches
/// out to `c ~ 6K / k` and the radial rules' panels with it: measured at d = 3 HCS, alpha =
/// 0.5, K = 40: 0.85 s at `k = 0.1`, 1.2 s at 0.01, 8.4 s at `1e-10`, 58 s at `1e-30`, and no
/// end in sight from `1e-100` (below `1e-154` the crossover `c_t^2 = k^2` underflows and the
/// weight's cutoff search never ends).
pub const TAIL_SCALE_MIN: f64 = 0.01;

/// Newton's tolerance on the max-norm of the scaled equations.
const TOLERANCE: f64 = 1e-12;

/// A Newton run that stalls on the rounding floor below this residual is accepted.
const FLOOR: f64 = 1e-9;

/// Relative noise floor of the verdict in `K`: the degree sequences settle to about this (the
/// quadrature and the conditioning of the high equations); the tail basis claims at most 7 digits.
const VERDICT_FLOOR: f64 = 1e-7;

/// The verdict in `K` on each of `a_2 .. a_6`, over the degrees of the same parity as `order`
/// (odd and even degrees approach the limit on two interleaved paths).
fn order_verdicts(orders: &[TailOrder], order: usize) -> Vec<Verdict> {
    let same: Vec<&TailOrder> = orders.iter().filter(|o| o.order % 2 == order % 2).collect();
    let ks: Vec<usize> = same.iter().map(|o| o.order).collect();
    (0..TAIL_SONINE - 1)
        .map(|i| {
            let values: Vec<f64> = same.iter().map(|o| o.sonine[i]).collect();
            verdict_with_floor(&ks, &values, VERDICT_FLOOR)
        })
        .collect()
}

/// The default tail scale at `alpha`: `1.5 A_2`, from the paper's `N = 2` `a_2` and
/// `gamma / gamma_0 = 1 + 3 a_2 / 16`; `None` at `alpha = 1`.
pub fn default_tail_scale(state: State, dim: &Dimension, alpha: &Restitution) -> Option<f64> {
    let a2 = to_f64(&crate::expansion::closed_forms::a2(state, dim, alpha));
    tail_coefficient(state, dim, alpha, 1.0 + 3.0 * a2 / 16.0).map(|a| TAIL_SCALE_FACTOR * a)
}

/// A tail-basis problem: dimension, state, degree, and optionally a fixed tail scale.
#[derive(Clone, Debug)]
pub struct TailExpansion {
    dim: Dimension,
    state: State,
    order: usize,
    scale: Option<f64>,
    points: usize,
}

/// The solution at one degree.
#[derive(Clone, Debug)]
pub struct TailOrder {
    /// Degree `K`.
    pub order: usize,
    /// Newton iterations.
    pub iterations: u64,
    /// Max-norm of the scaled residual.
    pub residual: f64,
    /// `a_2 .. a_6` of the computed `f`.
    pub sonine: Vec<f64>,
    /// `gamma / gamma_0 = mu_2 / mu_2(Maxwellian)`.
    pub gamma_ratio: f64,
    /// The coefficients `b_0 .. b_K`.
    pub b: Vec<f64>,
}

/// How a tail-basis row ended.
#[derive(Clone, Debug, PartialEq)]
pub enum TailStatus {
    /// Newton converged at every degree and `a_2` converges in `K`.
    Converged,
    /// Newton converged at every degree, but `a_2` does not (yet) converge in `K`.
    OrderVerdict(VerdictKind),
    /// Newton failed at this degree.
    NewtonFailed {
        /// The degree.
        order: usize,
    },
}

impl TailStatus {
    /// CSV label: `ok`, `order-asymptotic` (etc.), `newton-failed-at-order=K`.
    pub fn label(&self) -> String {
        match self {
            TailStatus::Converged => "ok".into(),
            TailStatus::OrderVerdict(kind) => format!("order-{}", kind.label()),
            TailStatus::NewtonFailed { order } => format!("newton-failed-at-order={order}"),
        }
    }
}

/// One row: the tail-basis solution at one alpha and every degree `2..=K`.
#[derive(Clone, Debug)]
pub struct TailSolution {
    /// Coefficient of restitution.
    pub alpha: Restitution,
    /// The degree asked for.
    pub order: usize,
    /// The tail scale `k` used (`None`: Gaussian weight).
    pub tail_scale: Option<f64>,
    /// The solutions at degrees `2..=order` (fewer if Newton failed).
    pub orders: Vec<TailOrder>,
    /// The verdict in `K` on each of `a_2 .. a_6`.
    pub verdicts: Vec<Verdict>,
    /// What happened.
    pub status: TailStatus,
}

impl TailSolution {
    /// Whether `a_2` converged in `K` (and Newton everywhere).
    pub fn converged(&self) -> bool {
        self.status == TailStatus::Converged
    }

    /// The solution at the degree asked for (if Newton reached it).
    pub fn last(&self) -> Option<&TailOrder> {
        self.orders.last().filter(|o| o.order == self.order)
    }

    /// `a_2 .. a_6` at the degree asked for.
    pub fn coefficients(&self) -> Option<&[f64]> {
        self.last().map(|o| o.sonine.as_slice())
    }

    /// Error bars of `a_2 .. a_6`: the verdict's geometric tail where the sequence in `K`
    /// converges, else the last change `|a_k(K) - a_k(K-1)|`.
    pub fn errors(&self) -> Option<Vec<f64>> {
        let last = self.last()?;
        // the previous degree of the same parity
        let previous = self.orders.iter().rev().nth(2)?;
        Some(
            self.verdicts
                .iter()
                .enumerate()
                .map(|(i, v)| match (v.kind, v.error) {
                    (VerdictKind::Converged, Some(e)) => e,
                    _ => (last.sonine[i] - previous.sonine[i]).abs(),
                })
                .collect(),
        )
    }

    /// The fewest correct significant digits over `a_2 .. a_6`, from [`TailSolution::errors`].
    pub fn digits(&self) -> Option<f64> {
        let a = self.coefficients()?;
        let e = self.errors()?;
        Some(
            a.iter()
                .zip(&e)
                .map(|(a, e)| {
                    if *a == 0.0 {
                        0.0
                    } else {
                        (-(e / a.abs() + 10f64.powf(-F64_DIGITS)).log10()).clamp(0.0, F64_DIGITS)
                    }
                })
                .fold(F64_DIGITS, f64::min),
        )
    }

    /// `gamma / gamma_0` at the degree asked for.
    pub fn gamma_ratio(&self) -> Option<f64> {
        self.last().map(|o| o.gamma_ratio)
    }
}

impl TailExpansion {
    /// The degree-`order` tail basis (`2 <= order <=` [`TAIL_ORDER_MAX`]) of `state` in `dim`,
    /// with the default tail scale at each alpha.
    ///
    /// # Errors
    /// [`SonineError::InvalidParameter`] for an order outside `2..=40`.
    pub fn new(dim: &Dimension, state: State, order: usize) -> Result<Self> {
        if !(2..=TAIL_ORDER_MAX).contains(&order) {
            return Err(SonineError::invalid(
                "order",
                format!("the tail basis takes degrees 2..={TAIL_ORDER_MAX}, got {order}"),
            ));
        }
        Ok(TailExpansion {
            dim: dim.clone(),
            state,
            order,
            scale: None,
            points: basis::PANEL_POINTS,
        })
    }

    /// The same with `points` Gauss points per panel of every quadrature (`4..=64`; the
    /// default [`PANEL_POINTS`]), to check that the quadrature is converged.
    ///
    /// # Errors
    /// [`SonineError::InvalidParameter`] outside `4..=64`.
    pub fn with_points(mut self, points: usize) -> Result<Self> {
        if !(4..=64).contains(&points) {
            return Err(SonineError::invalid(
                "points",
                format!("Gauss points per panel must lie in 4..=64, got {points}"),
            ));
        }
        self.points = points;
        Ok(self)
    }

    /// The same with the tail scale `k` fixed at every alpha (finite, at least
    /// [`TAIL_SCALE_MIN`]).
    ///
    /// # Errors
    /// [`SonineError::InvalidParameter`] for a scale below [`TAIL_SCALE_MIN`] or not finite.
    pub fn with_tail_scale(mut self, scale: f64) -> Result<Self> {
        if !(scale.is_finite() && scale >= TAIL_SCALE_MIN) {
            return Err(SonineError::invalid(
                "tail-scale",
                format!(
                    "the tail scale must be a finite number >= {TAIL_SCALE_MIN}, got {scale:?}"
                ),
            ));
        }
        self.scale = Some(scale);
        Ok(self)
    }

    /// Dimension.
    pub fn dim(&self) -> &Dimension {
        &self.dim
    }

    /// State.
    pub fn state(&self) -> State {
        self.state
    }

    /// The degree `K`.
    pub fn order(&self) -> usize {
        self.order
    }

    /// The tail scale used at `alpha`.
    pub fn tail_scale_at(&self, alpha: &Restitution) -> Option<f64> {
        self.scale
            .or_else(|| default_tail_scale(self.state, &self.dim, alpha))
    }

    /// The basis (weight, polynomials, functionals) used at `alpha`.
    pub(crate) fn basis_at(&self, alpha: &Restitution) -> TailBasis {
        TailBasis::with_points(
            self.dim.to_f64(),
            self.state,
            self.tail_scale_at(alpha),
            self.order,
            self.points,
        )
    }

    /// Solve at one alpha, at every degree `2..=K` (one tensor build).
    pub fn solve_at(&self, alpha: &Restitution) -> Result<TailSolution> {
        let scale = self.tail_scale_at(alpha);
        let basis = self.basis_at(alpha);
        let a = alpha.to_f64();
        let tensor = basis.tensor(a);
        let mut orders: Vec<TailOrder> = Vec::new();
        let mut start: Vec<f64> = basis.maxwellian()[..3].to_vec();
        let mut status = None;
        for order in 2..=self.order {
            let equations = TailEquations::new(self.state, &basis, &tensor, a, order, &start);
            let outcome = newton_to_floor(&equations, start.clone(), TOLERANCE, FLOOR, 60);
            if !outcome.converged() {
                status = Some(TailStatus::NewtonFailed { order });
                break;
            }
            let b = outcome.x;
            orders.push(TailOrder {
                order,
                iterations: outcome.iterations,
                residual: equations
                    .residual(&b)
                    .iter()
                    .fold(0.0f64, |m, r| m.max(r.abs())),
                sonine: basis.sonine_coefficients(&b),
                gamma_ratio: equations.gamma_ratio(&b),
                b: b.clone(),
            });
            start = b;
            start.push(0.0);
        }
        let verdicts = order_verdicts(&orders, self.order);
        let status = status.unwrap_or(match verdicts[0].kind {
            VerdictKind::Converged => TailStatus::Converged,
            kind => TailStatus::OrderVerdict(kind),
        });
        Ok(TailSolution {
            alpha: alpha.clone(),
            order: self.order,
            tail_scale: scale,
            orders,
            verdicts,
            status,
        })
    }

    /// Solve at every alpha (in the order given).
    pub fn solve(&self, alphas: &[Restitution]) -> Result<Vec<TailSolution>> {
        self.solve_reporting(alphas, &|| {})
    }

    /// [`TailExpansion::solve`], calling `row_done` as each alpha's row is finished: for a
    /// progress display (the rows are solved one after another, in the order given).
    pub fn solve_reporting(
        &self,
        alphas: &[Restitution],
        row_done: &(dyn Fn() + Sync),
    ) -> Result<Vec<TailSolution>> {
        alphas
            .iter()
            .map(|a| {
                let row = self.solve_at(a)?;
                row_done();
                Ok(row)
            })
            .collect()
    }

    /// The tail coefficient `A` of a solution (from its own `mu_2`).
    pub fn tail_coefficient(&self, solution: &TailSolution) -> Option<f64> {
        solution
            .gamma_ratio()
            .and_then(|g| tail_coefficient(self.state, &self.dim, &solution.alpha, g))
    }
}

#[cfg(test)]
mod tests;
