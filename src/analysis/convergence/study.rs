//! A convergence report as one object: what it runs over ([`Over`]), its settings checked
//! before any work ([`StudyPlan`]), and the study it yields ([`Study`]) — so that the command
//! line only parses flags and prints, and the Python module calls the same.

use super::{MethodStudy, OrderStudy, default_settings};
use crate::error::{ParameterError, Result, SonineError};
use crate::expansion::equations::{Scheme, State};
use crate::method::Method;
use crate::params::{Dimension, Restitution, Truncation};
use crate::solve::{Expansion, Precision};
use crate::tail::{TailExpansion, TailSolution};

/// What a convergence report varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Over {
    /// The method of the collision moments (quadrature nodes, Monte Carlo samples) against the
    /// exact one, at one alpha: error against run time.
    Method,
    /// The truncation order (the degree, for the tail basis), both schemes.
    Order,
}

impl std::str::FromStr for Over {
    type Err = ParameterError;
    /// `method` or `order`.
    fn from_str(text: &str) -> std::result::Result<Self, ParameterError> {
        match text.trim() {
            "method" => Ok(Over::Method),
            "order" => Ok(Over::Order),
            other => Err(ParameterError::new(
                "over",
                format!("unknown '{other}' (expected method or order)"),
            )),
        }
    }
}

/// A convergence study with its settings checked: nothing is solved until [`StudyPlan::run`].
#[derive(Clone, Debug)]
pub enum StudyPlan {
    /// Every method setting at one alpha.
    Method {
        /// The expansion whose coefficients are compared (solved in `f64`).
        expansion: Box<Expansion>,
        /// The alpha.
        alpha: Restitution,
        /// The method settings, in the order run.
        settings: Vec<Method>,
    },
    /// The Sonine orders `2..=order`, both schemes, at each alpha.
    Order {
        /// Dimension.
        dim: Dimension,
        /// State.
        state: State,
        /// The alphas.
        alphas: Vec<Restitution>,
        /// The highest order.
        order: Truncation,
    },
    /// The tail basis at the degrees up to its own, at each alpha.
    Tail {
        /// The expansion at its highest degree.
        expansion: Box<TailExpansion>,
        /// The alphas.
        alphas: Vec<Restitution>,
    },
}

impl StudyPlan {
    /// The Sonine study over `over`: over the method at one alpha (the coefficients of
    /// `scheme`, Monte Carlo seeded with `seed`), or over the order at every alpha.
    ///
    /// # Errors
    /// [`SonineError::InvalidParameter`]: `alpha` when the method study is given more than one.
    pub fn sonine(
        dim: &Dimension,
        state: State,
        alphas: &[Restitution],
        order: Truncation,
        over: Over,
        scheme: Scheme,
        seed: u64,
    ) -> Result<Self> {
        Ok(match over {
            Over::Method => {
                let [alpha] = alphas else {
                    return Err(SonineError::invalid(
                        "alpha",
                        "the study over the method takes one alpha",
                    ));
                };
                StudyPlan::Method {
                    expansion: Box::new(
                        Expansion::new(dim.clone(), state, order.order())?
                            .with_scheme(scheme)
                            .with_precision(Precision::Double)?,
                    ),
                    alpha: alpha.clone(),
                    settings: default_settings(order, seed),
                }
            }
            Over::Order => StudyPlan::Order {
                dim: dim.clone(),
                state,
                alphas: alphas.to_vec(),
                order,
            },
        })
    }

    /// The tail basis over its degree (it has one method of its own).
    ///
    /// # Errors
    /// [`SonineError::InvalidParameter`]: `over` for [`Over::Method`].
    pub fn tail(expansion: TailExpansion, alphas: &[Restitution], over: Over) -> Result<Self> {
        if over != Over::Order {
            return Err(SonineError::invalid(
                "over",
                "the tail basis has one method of its own: use the study over the order",
            ));
        }
        Ok(StudyPlan::Tail {
            expansion: Box::new(expansion),
            alphas: alphas.to_vec(),
        })
    }

    /// The steps [`StudyPlan::run`] reports: the method settings, the tail basis's alphas, or
    /// one for the order study.
    pub fn steps(&self) -> usize {
        match self {
            StudyPlan::Method { settings, .. } => settings.len(),
            StudyPlan::Tail { alphas, .. } => alphas.len(),
            StudyPlan::Order { .. } => 1,
        }
    }

    /// Run the study, calling `step_done` after each of its [`StudyPlan::steps`].
    ///
    /// # Errors
    /// What the solves report; a row without solution is not an error.
    pub fn run(&self, step_done: &(dyn Fn() + Sync)) -> Result<Study> {
        Ok(match self {
            StudyPlan::Method {
                expansion,
                alpha,
                settings,
            } => Study::Method(Box::new(MethodStudy::run_reporting(
                expansion,
                alpha,
                settings,
                &|_| step_done(),
            )?)),
            StudyPlan::Order {
                dim,
                state,
                alphas,
                order,
            } => {
                let study = OrderStudy::run(dim, *state, alphas, order.order())?;
                step_done();
                Study::Order(study)
            }
            StudyPlan::Tail { expansion, alphas } => {
                let solutions = expansion.solve_reporting(alphas, step_done)?;
                Study::Tail {
                    expansion: expansion.clone(),
                    solutions,
                }
            }
        })
    }
}

/// A convergence study, run.
#[derive(Clone, Debug)]
pub enum Study {
    /// Error against run time of the methods.
    Method(Box<MethodStudy>),
    /// The Sonine series against the order.
    Order(OrderStudy),
    /// The tail basis against its degree.
    Tail {
        /// The expansion.
        expansion: Box<TailExpansion>,
        /// One solution per alpha, each with its degrees.
        solutions: Vec<TailSolution>,
    },
}

impl Study {
    /// The rows without solution and all rows: the (scheme, order, alpha) rows of the order
    /// study, the alphas of the tail basis that did not converge in the degree; none for the
    /// method study.
    pub fn unsolved(&self) -> (usize, usize) {
        match self {
            Study::Method(_) => (0, 0),
            Study::Order(study) => study.rows.iter().fold((0, 0), |(f, t), (_, _, rows)| {
                (
                    f + rows.iter().filter(|s| !s.converged()).count(),
                    t + rows.len(),
                )
            }),
            Study::Tail { solutions, .. } => (
                solutions.iter().filter(|s| !s.converged()).count(),
                solutions.len(),
            ),
        }
    }
}
