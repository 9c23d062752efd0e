//! The tensor and the right-hand sides one continuation shares over all its steps and rows:
//! the equations at any alpha, in `f64` or double-double, from the tensor evaluated there once,
//! and the sign of their Jacobian's determinant, which tells the physical branch from the
//! others.

use crate::error::Result;
use crate::expansion::collision::{CollisionMoments, CollisionTensor};
use crate::expansion::equations::{MomentEquations, RightHandSides, Scheme, State};
use crate::numeric::dense::Lu;
use crate::params::Restitution;
use faer::fx128;

/// The tensor and the right-hand sides of one continuation, shared by all its steps (the
/// sides exact, and converted once to each arithmetic of the steps and rows).
pub(super) struct Branch<'a> {
    pub(super) tensor: &'a CollisionTensor,
    pub(super) sides: RightHandSides,
    pub(super) f64_sides: RightHandSides<f64>,
    pub(super) double_double_sides: RightHandSides<fx128>,
}

impl<'a> Branch<'a> {
    pub(super) fn new(tensor: &'a CollisionTensor, state: State) -> Self {
        let sides = RightHandSides::new(tensor.dim(), tensor.truncation(), state);
        Branch {
            tensor,
            f64_sides: sides.to(),
            double_double_sides: sides.to(),
            sides,
        }
    }

    /// The tensor at `alpha`, to be evaluated there on first use.
    pub(super) fn at(&self, alpha: Restitution) -> AtAlpha<'a> {
        AtAlpha {
            tensor: self.tensor,
            alpha,
            horner: std::cell::OnceCell::new(),
        }
    }

    /// The `f64` equations at an intermediate alpha: the double-double Horner tensor rounded
    /// to `f64` ([`CollisionTensor::at_rounded`]).
    pub(super) fn equations(&self, at: &AtAlpha) -> Result<MomentEquations<f64>> {
        MomentEquations::assemble(
            at.horner().nearest_f64(),
            &self.f64_sides,
            Scheme::Nonlinear,
        )
    }

    /// The double-double equations at an intermediate alpha
    /// ([`CollisionTensor::at_double_double`]).
    pub(super) fn double_double(&self, at: &AtAlpha) -> Result<MomentEquations<fx128>> {
        MomentEquations::assemble(
            at.horner().clone(),
            &self.double_double_sides,
            Scheme::Nonlinear,
        )
    }

    /// The sign of the Jacobian's determinant at `x` (0 if singular): from the `f64` LU, or,
    /// where its pivots span more than [`F64_SIGN_PIVOTS`] (the sign is then rounding), from
    /// the double-double one.
    pub(super) fn determinant_sign(
        &self,
        equations: &MomentEquations<f64>,
        at: &AtAlpha,
        x: &[f64],
    ) -> Result<f64> {
        match Lu::factor(equations.jacobian(x)) {
            Some(lu) if lu.pivot_ratio() > F64_SIGN_PIVOTS => Ok(lu.determinant_sign()),
            _ => Ok(double_double_sign(&self.double_double(at)?, x).unwrap_or(0.0)),
        }
    }
}

/// The tensor at one alpha by double-double Horner ([`CollisionTensor::at_double_double`]),
/// evaluated on first use and then shared by everything done there: a requested alpha's step,
/// its `f64` and double-double equations and its printed row (each evaluated it before: twice
/// on every printed row).
pub(super) struct AtAlpha<'a> {
    tensor: &'a CollisionTensor,
    pub(super) alpha: Restitution,
    horner: std::cell::OnceCell<CollisionMoments<fx128>>,
}

impl AtAlpha<'_> {
    /// The tensor's entries at this alpha in double-double.
    pub(super) fn horner(&self) -> &CollisionMoments<fx128> {
        self.horner
            .get_or_init(|| self.tensor.at_double_double(&self.alpha))
    }
}

/// The smallest ratio of `f64` LU pivots at which the determinant's sign is taken from them.
pub(super) const F64_SIGN_PIVOTS: f64 = 1e-8;

/// The sign of the Jacobian's determinant at `x` in double-double (`None` if singular).
pub(super) fn double_double_sign(equations: &MomentEquations<fx128>, x: &[f64]) -> Option<f64> {
    let x: Vec<fx128> = x.iter().map(|v| fx128::from_f64(*v)).collect();
    Lu::factor(equations.jacobian(&x)).map(|lu| lu.determinant_sign())
}
