//! Quantities derived from the scaled distribution, in physical units (theory.md#eq-gamma2): the Enskog collision frequency (`theory.md#eq-Efreq`), the stationary temperature of the
//! white-noise heated state (`theory.md#eq-Tstat0`, corrected by a Sonine `mu_2`) and its relaxation time.
//!
//! The dimensionless ratios (`gamma_ratio`) live with the equations
//! ([`crate::expansion::equations::MomentEquations::gamma_ratio`]); this module turns them into physical
//! numbers for a given system.

use crate::error::{Result, SonineError};
use crate::expansion::equations::{MomentEquations, State};
use crate::params::{Dimension, Restitution};

/// Surface area of the unit sphere in `d` dimensions, `Omega_d = 2 pi^(d/2) / Γ(d/2)`.
pub fn sphere_area(dim: &Dimension) -> f64 {
    let d = dim.to_f64();
    2.0 * std::f64::consts::PI.powf(d / 2.0) / libm::tgamma(d / 2.0)
}

/// `K_d = Omega_d / sqrt(2 pi)`, the factor every collision moment carries.
pub fn collision_prefactor(dim: &Dimension) -> f64 {
    sphere_area(dim) / (2.0 * std::f64::consts::PI).sqrt()
}

/// `beta_1 = pi^((d-1)/2) / Γ((d+1)/2)` (`theory.md#eq-beta` at n = 1).
pub fn beta_1(dim: &Dimension) -> f64 {
    let d = dim.to_f64();
    std::f64::consts::PI.powf((d - 1.0) / 2.0) / libm::tgamma((d + 1.0) / 2.0)
}

/// The dimensionless `mu_2 = K_d (eps / 2) gamma_ratio` (`theory.md#eq-mu2app`).
pub fn mu_2(dim: &Dimension, alpha: &Restitution, gamma_ratio: f64) -> f64 {
    let a = alpha.to_f64();
    collision_prefactor(dim) * 0.5 * (1.0 - a * a) * gamma_ratio
}

/// Coefficient `A` of the high-energy tail: HCS `f ~ exp(-A c)`, `A = beta_1 d / mu_2`;
/// heated `f ~ exp(-A c^(3/2))`, `A = (2/3) sqrt(2 d beta_1 / mu_2)`. `None` at `alpha = 1`
/// (no dissipation, no tail).
pub fn tail_coefficient(
    state: State,
    dim: &Dimension,
    alpha: &Restitution,
    gamma_ratio: f64,
) -> Option<f64> {
    let mu2 = mu_2(dim, alpha, gamma_ratio);
    if mu2 <= 0.0 || !mu2.is_finite() {
        return None;
    }
    let (d, b) = (dim.to_f64(), beta_1(dim));
    Some(match state {
        State::Cooling => b * d / mu2,
        State::Heated => 2.0 / 3.0 * (2.0 * d * b / mu2).sqrt(),
    })
}

/// Stationary temperature of the heated state relative to the paper's Maxwellian estimate
/// (`theory.md#eq-Tstat0`): `(mu_2(Maxwellian) / mu_2)^(2/3) = gamma_ratio^(-2/3)`.
pub fn temperature_ratio(gamma_ratio: f64) -> f64 {
    gamma_ratio.powf(-2.0 / 3.0)
}

/// The derived quantities of one solution.
#[derive(Clone, Debug, PartialEq)]
pub struct Derived {
    /// `gamma / gamma_0`.
    pub gamma_ratio: f64,
    /// `omega / omega_0`.
    pub omega_ratio: f64,
    /// Heated state: `T / T_0(Maxwellian)`.
    pub temperature_ratio: Option<f64>,
    /// Tail coefficient `A`.
    pub tail_coefficient: Option<f64>,
}

impl Derived {
    /// From a solution `x` of `equations` (the scheme's convention: linearized or full).
    pub fn of(
        equations: &MomentEquations<f64>,
        x: &[f64],
        dim: &Dimension,
        alpha: &Restitution,
    ) -> Self {
        Self::from_ratios(
            equations.state(),
            dim,
            alpha,
            equations.gamma_ratio(x),
            equations.omega_ratio(x),
        )
    }

    /// From the cooling-rate and collision-frequency ratios.
    pub fn from_ratios(
        state: State,
        dim: &Dimension,
        alpha: &Restitution,
        gamma_ratio: f64,
        omega_ratio: f64,
    ) -> Self {
        Derived {
            gamma_ratio,
            omega_ratio,
            temperature_ratio: (state == State::Heated).then(|| temperature_ratio(gamma_ratio)),
            tail_coefficient: tail_coefficient(state, dim, alpha, gamma_ratio),
        }
    }
}

/// A system of inelastic hard spheres under a white-noise thermostat (`theory.md#eq-random`), in any
/// consistent units.
#[derive(Clone, Debug)]
pub struct HeatedSystem {
    /// Dimension.
    pub dim: Dimension,
    /// Particle mass `m`.
    pub mass: f64,
    /// Diameter `sigma`.
    pub diameter: f64,
    /// Number density `n`.
    pub density: f64,
    /// Pair correlation at contact `chi`.
    pub chi: f64,
    /// Noise strength `xi_0^2`.
    pub noise: f64,
}

impl HeatedSystem {
    fn check(&self) -> Result<()> {
        for (flag, value) in [
            ("mass", self.mass),
            ("diameter", self.diameter),
            ("density", self.density),
            ("chi", self.chi),
            ("noise", self.noise),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(SonineError::invalid(
                    flag,
                    format!("must be a positive number, got {value}"),
                ));
            }
        }
        Ok(())
    }

    /// `chi n sigma^(d-1)`.
    fn collision_density(&self) -> f64 {
        self.chi * self.density * self.diameter.powf(self.dim.to_f64() - 1.0)
    }

    /// Stationary temperature (`theory.md#eq-Tstat0`, with `mu_2` = Maxwellian times `gamma_ratio`):
    /// `T_0 = m (d xi_0^2 sqrt(pi) / (eps Omega_d chi n sigma^(d-1)))^(2/3) / gamma_ratio^(2/3)`.
    /// `gamma_ratio = 1` is the paper's Maxwellian estimate. Undefined at `alpha = 1` (no
    /// dissipation balances the heating).
    pub fn temperature(&self, alpha: &Restitution, gamma_ratio: f64) -> Result<f64> {
        self.check()?;
        let a = alpha.to_f64();
        let eps = 1.0 - a * a;
        if eps <= 0.0 {
            return Err(SonineError::invalid(
                "alpha",
                "the heated state has no stationary temperature at alpha = 1",
            ));
        }
        let d = self.dim.to_f64();
        let base = d * self.noise * std::f64::consts::PI.sqrt()
            / (eps * sphere_area(&self.dim) * self.collision_density());
        Ok(self.mass * (base / gamma_ratio).powf(2.0 / 3.0))
    }

    /// Temperature relaxation time `tau_0 = 2 T_0 / (3 m xi_0^2)`.
    pub fn relaxation_time(&self, temperature: f64) -> f64 {
        2.0 * temperature / (3.0 * self.mass * self.noise)
    }

    /// Enskog collision frequency at temperature `T` (`theory.md#eq-Efreq`):
    /// `omega_0 = (Omega_d / sqrt(2 pi)) chi n sigma^(d-1) v_0`, `T = m v_0^2 / 2`.
    pub fn enskog_frequency(&self, temperature: f64) -> f64 {
        let v0 = (2.0 * temperature / self.mass).sqrt();
        collision_prefactor(&self.dim) * self.collision_density() * v0
    }
}
