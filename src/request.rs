//! A solve requested in text, as the command line and the Python module take it: every
//! setting validated once, here, with the same messages (naming the setting and its range), and
//! the rows written by the same CSV writers — so a notebook and the `sonine solve` command print
//! the same numbers, the same empty cells and the same refusals.

use crate::dsmc::DsmcSize;
use crate::error::{Result, SonineError};
use crate::expansion::equations::{Scheme, State};
use crate::method::Method;
use crate::params::{Dimension, Restitution, Truncation};
use crate::solve::{Expansion, Precision, Solution};
use crate::tail::{TAIL_SCALE_MIN, TailExpansion, TailSolution};

/// A whole number in `[min, max]`, or an error naming `setting` and the range.
pub fn whole_number(setting: &'static str, text: &str, min: u64, max: u64) -> Result<u64> {
    match text.trim().parse::<u64>() {
        Ok(n) if (min..=max).contains(&n) => Ok(n),
        _ => Err(SonineError::invalid(
            setting,
            format!("'{text}' is not a whole number in {min}..={max}"),
        )),
    }
}

/// A whole number `>= min`, or an error naming `setting`.
pub fn count(setting: &'static str, text: &str, min: u64) -> Result<u64> {
    match text.trim().parse::<u64>() {
        Ok(n) if n >= min => Ok(n),
        _ => Err(SonineError::invalid(
            setting,
            format!("'{text}' is not a whole number >= {min}"),
        )),
    }
}

/// A DSMC run size from its counts as text: each a whole number, then the size's own rules
/// ([`DsmcSize::new`], one message per rule).
pub fn dsmc_size(
    particles: &str,
    collisions_per_particle: &str,
    relaxation: &str,
    replicas: &str,
    seed: &str,
) -> Result<DsmcSize> {
    let whole = |setting, text| count(setting, text, 0).map(|n| n as usize);
    Ok(DsmcSize::new(
        whole("particles", particles)?,
        whole("collisions-per-particle", collisions_per_particle)?,
        whole("relaxation", relaxation)?,
        whole("replicas", replicas)?,
        count("seed", seed, 0)?,
    )?)
}

/// A truncation order `N >= 2` (bounded by [`Truncation::new`]).
pub fn order(text: &str) -> Result<Truncation> {
    let order: usize = text.trim().parse().map_err(|_| {
        SonineError::invalid("order", format!("'{text}' is not a whole number >= 2"))
    })?;
    Ok(Truncation::new(order)?)
}

/// The method named `name` with its settings; a setting of another method is an error, not
/// silently ignored. Defaults: quadrature `3N + 1` nodes (exact), Monte Carlo 100 000 samples,
/// seed 1.
pub fn method(
    name: &str,
    nodes: Option<&str>,
    samples: Option<&str>,
    seed: Option<&str>,
    truncation: Truncation,
) -> Result<Method> {
    let not_for = |setting: &'static str, given: bool, method: &str| {
        if given {
            Err(SonineError::invalid(
                setting,
                format!("applies to --method {method} only"),
            ))
        } else {
            Ok(())
        }
    };
    not_for(
        "nodes",
        nodes.is_some() && name != "quadrature",
        "quadrature",
    )?;
    not_for(
        "samples",
        samples.is_some() && name != "montecarlo",
        "montecarlo",
    )?;
    not_for("seed", seed.is_some() && name != "montecarlo", "montecarlo")?;
    match name {
        "exact" => Ok(Method::Exact),
        "quadrature" => Ok(Method::Quadrature {
            nodes: match nodes {
                Some(k) => whole_number("nodes", k, 1, crate::method::MAX_NODES as u64)? as usize,
                None => Method::exact_nodes(truncation),
            },
        }),
        "montecarlo" => Ok(Method::MonteCarlo {
            samples: whole_number(
                "samples",
                samples.unwrap_or("100000"),
                crate::method::montecarlo::MIN_SAMPLES,
                crate::method::montecarlo::MAX_SAMPLES,
            )?,
            seed: count("seed", seed.unwrap_or("1"), 0)?,
        }),
        other => Err(SonineError::invalid(
            "method",
            format!("unknown method '{other}' (expected exact, quadrature or montecarlo)"),
        )),
    }
}

/// `Some(expansion)` for the basis `tail` (degree `order`, optional scale), `None` for
/// `sonine` (where a tail scale is an error).
pub fn tail_basis(
    basis: &str,
    tail_scale: Option<&str>,
    dim: &Dimension,
    state: State,
    order: &str,
) -> Result<Option<TailExpansion>> {
    match basis {
        "sonine" => match tail_scale {
            Some(_) => Err(SonineError::invalid(
                "tail-scale",
                "applies to --basis tail only",
            )),
            None => Ok(None),
        },
        "tail" => {
            let k = count("order", order, 2)? as usize;
            let expansion = TailExpansion::new(dim, state, k)?;
            Ok(Some(match tail_scale {
                None => expansion,
                Some(text) => {
                    let scale = text.trim().parse::<f64>().map_err(|_| {
                        SonineError::invalid(
                            "tail-scale",
                            format!("'{text}' is not a number >= {TAIL_SCALE_MIN}"),
                        )
                    })?;
                    expansion.with_tail_scale(scale)?
                }
            }))
        }
        other => Err(SonineError::invalid(
            "basis",
            format!("unknown basis '{other}' (expected sonine or tail)"),
        )),
    }
}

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
    /// Validate every setting (before any work), then solve.
    pub fn run(&self) -> Result<SolveRows> {
        let dim = Dimension::parse(&self.dim)?;
        let state = self.state.parse::<State>()?;
        let tail = tail_basis(
            &self.basis,
            self.tail_scale.as_deref(),
            &dim,
            state,
            &self.order,
        )?;
        if let Some(tail) = tail {
            if self.scheme.parse::<Scheme>()? != Scheme::Nonlinear {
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
            let rows = tail.solve(&Restitution::parse_list(&self.alpha)?)?;
            return Ok(SolveRows::Tail(Box::new(tail), rows));
        }
        let truncation = order(&self.order)?;
        let expansion = Expansion::new(dim, state, truncation.order())?
            .with_scheme(self.scheme.parse::<Scheme>()?)
            .with_method(method(
                &self.method,
                self.nodes.as_deref(),
                self.samples.as_deref(),
                self.seed.as_deref(),
                truncation,
            )?);
        let precision = self
            .precision
            .as_deref()
            .unwrap_or("auto")
            .parse::<Precision>()?;
        if self.precision.is_some() && *expansion.method() != Method::Exact {
            return Err(SonineError::invalid(
                "precision",
                "applies to --method exact only (the approximate methods are solved in f64 and assessed on the exact equations)",
            ));
        }
        let expansion = expansion.with_precision(precision)?;
        let rows = expansion.solve(&Restitution::parse_list(&self.alpha)?)?;
        Ok(SolveRows::Sonine(Box::new(expansion), rows))
    }
}

/// The settings of one `distribution` (the truncated `f / phi` along `c`), as text.
#[derive(Clone, Debug, Default)]
pub struct DistributionRequest {
    /// Dimension.
    pub dim: String,
    /// `hcs` or `heated`.
    pub state: String,
    /// `linear` or `nonlinear` (the Sonine basis).
    pub scheme: String,
    /// Order `N` (degree `K` for the tail basis).
    pub order: String,
    /// One alpha.
    pub alpha: String,
    /// Largest `c` (default 6, or 12 for the tail basis).
    pub cmax: Option<String>,
    /// Step in `c`.
    pub step: String,
    /// `sonine` or `tail`.
    pub basis: String,
    /// Tail basis: the scale of the weight's tail.
    pub tail_scale: Option<String>,
}

/// A distribution, or the status of the row that has none.
pub type DistributionOutcome = std::result::Result<crate::analysis::distribution::Profile, String>;

impl DistributionRequest {
    /// The alpha, validated (exactly one).
    pub fn alpha(&self) -> Result<Restitution> {
        let alphas = Restitution::parse_list(&self.alpha)?;
        crate::analysis::distribution::single_alpha(&alphas).cloned()
    }

    /// Validate every setting, solve at the alpha and tabulate `f / phi`; `Ok(Err(status))`
    /// when the row has no solution.
    pub fn run(&self) -> Result<DistributionOutcome> {
        let number = |setting: &'static str, text: &str| -> Result<f64> {
            text.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| SonineError::invalid(setting, format!("'{text}' is not a number")))
        };
        let (dim, state) = (Dimension::parse(&self.dim)?, self.state.parse::<State>()?);
        let alpha = self.alpha()?;
        let tail = tail_basis(
            &self.basis,
            self.tail_scale.as_deref(),
            &dim,
            state,
            &self.order,
        )?;
        let default_cmax = if tail.is_some() { "12" } else { "6" };
        let cmax = number("cmax", self.cmax.as_deref().unwrap_or(default_cmax))?;
        let step = number("step", &self.step)?;
        match tail {
            Some(tail) => {
                let solution = tail.solve_at(&alpha)?;
                if solution.last().is_none() {
                    return Ok(Err(solution.status.label()));
                }
                Ok(Ok(crate::analysis::distribution::Profile::tail(
                    &tail, &solution, cmax, step,
                )?))
            }
            None => {
                let truncation = order(&self.order)?;
                let expansion = Expansion::new(dim.clone(), state, truncation.order())?
                    .with_scheme(self.scheme.parse::<Scheme>()?)
                    .with_precision(Precision::Double)?;
                let solution = expansion.solve(std::slice::from_ref(&alpha))?.remove(0);
                if !solution.converged() {
                    return Ok(Err(solution.status.label()));
                }
                Ok(Ok(crate::analysis::distribution::Profile::new(
                    &solution, &dim, state, truncation, cmax, step,
                )?))
            }
        }
    }
}

/// The root search of `roots` from its settings as text: every real root of the nonlinear
/// equations at one alpha, from `starts` random points besides the branch.
pub fn roots(
    dim: &str,
    state: &str,
    order_text: &str,
    alpha: &str,
    starts: &str,
    seed: &str,
) -> Result<crate::solve::roots::RootSearch> {
    crate::solve::roots::RootSearch::run(
        &Dimension::parse(dim)?,
        state.parse::<State>()?,
        order(order_text)?,
        &Restitution::parse(alpha)?,
        count("starts", starts, 0)? as usize,
        count("seed", seed, 0)?,
    )
}
