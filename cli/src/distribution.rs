//! `sonine distribution`.

use crate::args::{BasisArgs, ProblemArgs};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub(crate) struct DistributionArgs {
    #[command(flatten)]
    pub(crate) problem: ProblemArgs,
    /// linear or nonlinear.
    #[arg(long, value_name = "SCHEME", default_value = "nonlinear")]
    pub(crate) scheme: String,
    /// Truncation order N, 2..=40 (the degree K of the tail basis, 2..=40).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub(crate) order: String,
    /// One coefficient of restitution in [0, 1].
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub(crate) alpha: String,
    /// Largest speed c, at most 100 [default: 6 for the Sonine basis, 12 for the tail basis].
    #[arg(long, value_name = "C", allow_hyphen_values = true)]
    pub(crate) cmax: Option<String>,
    /// Grid step in c.
    #[arg(
        long,
        value_name = "H",
        default_value = "0.05",
        allow_hyphen_values = true
    )]
    pub(crate) step: String,
    #[command(flatten)]
    pub(crate) basis: BasisArgs,
    /// Also draw f/phi on a log scale into FILE.svg, with the speed histogram of a DSMC run
    /// (16 replicas x 2 500 particles x 200 collisions per particle) on it.
    #[arg(long, value_name = "FILE.svg")]
    pub(crate) plot: Option<PathBuf>,
}

pub(crate) fn run(
    DistributionArgs {
        problem: ProblemArgs { dim, state },
        scheme,
        order,
        alpha,
        cmax,
        step,
        basis,
        plot,
    }: DistributionArgs,
) -> sonine::Result<ExitCode> {
    let request = sonine::request::DistributionRequest {
        dim,
        state,
        scheme,
        order,
        alpha,
        cmax,
        step,
        basis: basis.basis,
        tail_scale: basis.tail_scale,
    };
    let plan = request.parse()?;
    let alpha = &plan.alpha;
    let svg_file = crate::prepare_plot(plot.as_deref())?;
    let profile = match plan.run()? {
        Ok(profile) => profile,
        Err(status) => {
            say!("sonine: no solution at alpha = {alpha} ({status}): no distribution to draw");
            return Ok(ExitCode::from(3));
        }
    };
    crate::print(|w| profile.write(w))?;
    if let Some(svg) = svg_file {
        let dsmc = sonine::analysis::distribution::histogram_run(
            plan.trial.dim(),
            plan.trial.state(),
            alpha,
        )?;
        svg.draw(|p| profile.plot(p, Some(&dsmc)))?;
        svg.commit()?;
    }
    match (profile.unresolved_below, profile.unresolved_from) {
        (None, None) => {}
        (None, Some(from)) => say!(
            "sonine: f is resolved (its change from degree K - 2 within 1 % of f) only for c < {from:.4}: the rows from there on are marked resolved=false"
        ),
        (Some(below), from) => say!(
            "sonine: f is resolved (its change from degree K - 2 within 1 % of f) only for {below:.4} < c{}: the other rows are marked resolved=false",
            from.map(|c| format!(" < {c:.4}")).unwrap_or_default()
        ),
    }
    if let Some(c) = profile.first_negative {
        say!(
            "sonine: f turns negative at c = {c:.6} (a truncated series is not a distribution there)"
        );
    }
    Ok(ExitCode::SUCCESS)
}
