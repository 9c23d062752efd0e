//! `solve`: its settings as text, parsed into a [`SolvePlan`], which runs.

use super::{method, order, tail_basis};
use crate::error::{Result, SonineError};
use crate::expansion::equations::{Scheme, State};
use crate::method::Method;
use crate::params::{Dimension, Restitution};
use crate::solve::{Expansion, Precision, Solution};
use crate::tail::{TailExpansion, TailSolution};

/// The settings of one `solve`, as text.
#[derive(Clone, Debug, Default)]
pub struct SolveRequest {
    /// Dimension (`3`, `2`, `5/2`, ...).
    pub dim: String,
    /// `hcs` or `heated`.
    pub state: String,
    /// `linear` or `nonlinear`.
    pub scheme: String,
    /// Truncation order `N` (the degree `K` for the tail basis).
    pub order: String,
    /// Alphas: a list `a,b,..` or a range `start:step:stop`.
    pub alpha: String,
    /// `exact`, `quadrature` or `montecarlo`.
    pub method: String,
    /// Quadrature nodes per rule.
    pub nodes: Option<String>,
    /// Monte Carlo samples.
    pub samples: Option<String>,
    /// Monte Carlo seed.
    pub seed: Option<String>,
    /// `auto`, `53`, `106` or a width in bits (exact method only).
    pub precision: Option<String>,
    /// `sonine` or `tail`.
    pub basis: String,
    /// Tail basis: the scale of the weight's tail.
    pub tail_scale: Option<String>,
}

/// The trial space of a request, parsed: the Sonine expansion (with its scheme, method and
/// precision) or the tail-adapted basis.
#[derive(Clone, Debug)]
pub enum Trial {
    /// `phi` times Sonine polynomials, the paper's expansion.
    Sonine(Box<Expansion>),
    /// A weight that carries the high-energy tail.
    Tail(Box<TailExpansion>),
}

impl Trial {
    /// The dimension.
    pub fn dim(&self) -> &Dimension {
        match self {
            Trial::Sonine(e) => e.dim(),
            Trial::Tail(t) => t.dim(),
        }
    }

    /// The state.
    pub fn state(&self) -> State {
        match self {
            Trial::Sonine(e) => e.state(),
            Trial::Tail(t) => t.state(),
        }
    }
}

/// A solve with every setting parsed and validated ([`SolveRequest::parse`]): what to solve, and
/// where.
#[derive(Clone, Debug)]
pub struct SolvePlan {
    /// The expansion.
    pub trial: Trial,
    /// The alphas, in the order given.
    pub alphas: Vec<Restitution>,
}

/// The rows of a solve.
#[derive(Clone, Debug)]
pub enum SolveRows {
    /// The Sonine expansion's rows, with the expansion that produced them.
    Sonine(Box<Expansion>, Vec<Solution>),
    /// The tail-adapted basis's rows.
    Tail(Box<TailExpansion>, Vec<TailSolution>),
}

impl SolveRows {
    /// The CSV table of `sonine solve` for these rows.
    #[cfg(feature = "report")]
    pub fn write<W: std::io::Write>(&self, out: W) -> Result<()> {
        match self {
            SolveRows::Sonine(expansion, rows) => {
                crate::report::write_solutions(out, expansion, rows)
            }
            SolveRows::Tail(tail, rows) => crate::report::tail::write_solutions(out, tail, rows),
        }
    }
}

impl SolveRequest {
    /// Parse and validate every setting, before any work: a refusal names the setting.
    ///
    /// # Errors
    /// [`SonineError::InvalidParameter`] naming the first setting out of range, or a
    /// combination the basis does not take (the tail basis is nonlinear, builds its own
    /// collision moments and is solved in `f64`).
    pub fn parse(&self) -> Result<SolvePlan> {
        let dim = Dimension::parse(&self.dim)?;
        let state = self.state.parse::<State>()?;
        let scheme = self.scheme.parse::<Scheme>()?;
        let tail = tail_basis(
            &self.basis,
            self.tail_scale.as_deref(),
            &dim,
            state,
            &self.order,
        )?;
        let trial = match tail {
            Some(tail) => {
                if scheme != Scheme::Nonlinear {
                    return Err(SonineError::invalid(
                        "scheme",
                        "the tail basis solves the full moment equations: use --scheme nonlinear",
                    ));
                }
                if self.method != "exact" || self.nodes.is_some() {
                    return Err(SonineError::invalid(
                        "method",
                        "the tail basis builds its own collision moments (quadrature in the collision frame): leave --method and --nodes out",
                    ));
                }
                if self
                    .precision
                    .as_deref()
                    .is_some_and(|p| p.trim() != "53" && p.trim() != "auto")
                {
                    return Err(SonineError::invalid(
                        "precision",
                        "the tail basis is solved in f64 only (its error bars come from the convergence in K)",
                    ));
                }
                Trial::Tail(Box::new(tail))
            }
            None => {
                let truncation = order(&self.order)?;
                let method = method(
                    &self.method,
                    self.nodes.as_deref(),
                    self.samples.as_deref(),
                    self.seed.as_deref(),
                    truncation,
                )?;
                let precision = self
                    .precision
                    .as_deref()
                    .unwrap_or("auto")
                    .parse::<Precision>()?;
                if self.precision.is_some() && method != Method::Exact {
                    return Err(SonineError::invalid(
                        "precision",
                        "applies to --method exact only (the approximate methods are solved in f64 and assessed on the exact equations)",
                    ));
                }
                let expansion = Expansion::new(dim, state, truncation.order())?
                    .with_scheme(scheme)
                    .with_method(method)
                    .with_precision(precision)?;
                Trial::Sonine(Box::new(expansion))
            }
        };
        Ok(SolvePlan {
            trial,
            alphas: Restitution::parse_list(&self.alpha)?,
        })
    }

    /// [`SolveRequest::parse`], then [`SolvePlan::run`].
    ///
    /// # Errors
    /// As [`SolveRequest::parse`]; a row without solution is not an error (its status says
    /// why).
    pub fn run(&self) -> Result<SolveRows> {
        self.parse()?.run()
    }
}

impl SolvePlan {
    /// Solve at every alpha.
    ///
    /// # Errors
    /// Only what the solve itself reports (every setting was checked by the parse).
    pub fn run(self) -> Result<SolveRows> {
        Ok(match self.trial {
            Trial::Sonine(expansion) => {
                let rows = expansion.solve(&self.alphas)?;
                SolveRows::Sonine(expansion, rows)
            }
            Trial::Tail(tail) => {
                let rows = tail.solve(&self.alphas)?;
                SolveRows::Tail(tail, rows)
            }
        })
    }
}
