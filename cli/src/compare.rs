//! `sonine compare`.

use crate::{BasisArgs, rows_exit, tail_exit};
use sonine::expansion::equations::{Scheme, State};
use sonine::{Dimension, Restitution};
use std::process::ExitCode;

#[derive(clap::Args)]
pub(crate) struct CompareArgs {
    /// Spatial dimension, a whole number.
    #[arg(long, value_name = "D", allow_hyphen_values = true)]
    pub(crate) dim: String,
    /// hcs or heated.
    #[arg(long, value_name = "STATE")]
    pub(crate) state: String,
    /// Coefficients of restitution: a comma list or start:step:stop.
    #[arg(
        long,
        value_name = "LIST",
        default_value = "0.1,0.3,0.5,0.7,0.9",
        allow_hyphen_values = true
    )]
    pub(crate) alpha: String,
    /// DSMC particles per replica.
    #[arg(
        long,
        value_name = "N",
        default_value = "20000",
        allow_hyphen_values = true
    )]
    pub(crate) particles: String,
    /// DSMC measured collisions per particle.
    #[arg(
        long,
        value_name = "C",
        default_value = "1000",
        allow_hyphen_values = true
    )]
    pub(crate) collisions_per_particle: String,
    /// DSMC replicas.
    #[arg(
        long,
        value_name = "R",
        default_value = "2",
        allow_hyphen_values = true
    )]
    pub(crate) replicas: String,
    /// DSMC seed.
    #[arg(
        long,
        value_name = "S",
        default_value = "1",
        allow_hyphen_values = true
    )]
    pub(crate) seed: String,
    #[command(flatten)]
    pub(crate) basis: BasisArgs,
    /// Tail basis: the degree K (the verdict runs over the degrees of its parity).
    #[arg(
        long,
        value_name = "K",
        default_value = "20",
        allow_hyphen_values = true
    )]
    pub(crate) order: String,
}

pub(crate) fn run(
    CompareArgs {
        dim,
        state,
        alpha,
        particles,
        collisions_per_particle,
        replicas,
        seed,
        basis,
        order,
    }: CompareArgs,
) -> sonine::Result<ExitCode> {
    let size =
        sonine::request::dsmc_size(&particles, &collisions_per_particle, "50", &replicas, &seed)?;
    let (dim, state) = (Dimension::parse(&dim)?, state.parse::<State>()?);
    let alphas = Restitution::parse_list(&alpha)?;
    if let Some(tail) = basis.tail(&dim, state, &order)? {
        size.check_at(&dim, state, &alphas)?;
        let study = sonine::analysis::convergence::OrderStudy::run(
            &dim,
            state,
            &alphas,
            sonine::analysis::beyond::SONINE_ORDER,
        )?;
        let beyond = sonine::analysis::beyond::Beyond::theory(&study, tail)?.with_dsmc(&size)?;
        beyond.write(std::io::stdout().lock())?;
        let tails: Vec<_> = beyond.rows.into_iter().map(|r| r.tail).collect();
        return Ok(tail_exit(&tails));
    }
    let comparison = sonine::analysis::compare::Comparison::run(&dim, state, &alphas, &size)?;
    comparison.write(std::io::stdout().lock())?;
    let without: Vec<String> = alphas
        .iter()
        .enumerate()
        .filter(|(i, _)| {
            let verdict = comparison.study.verdict(Scheme::Nonlinear, *i);
            verdict.estimate.is_none()
        })
        .map(|(_, a)| format!("alpha={a}"))
        .collect();
    Ok(rows_exit(
        without,
        alphas.len(),
        "have no Sonine estimate of a_2 at any order",
        "The nonlinear branch is lost there at every order: use --basis tail (README, \"Beyond the Sonine series\").",
    ))
}
