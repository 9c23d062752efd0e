//! `sonine compare`.

use crate::args::{BasisArgs, DsmcSizeArgs, ProblemArgs};
use crate::{rows_exit, tail_exit};
use sonine::Restitution;
use sonine::expansion::equations::Scheme;
use std::process::ExitCode;

#[derive(clap::Args)]
pub(crate) struct CompareArgs {
    #[command(flatten)]
    pub(crate) problem: ProblemArgs,
    /// Coefficients of restitution: a comma list or start:step:stop.
    #[arg(
        long,
        value_name = "LIST",
        default_value = "0.1,0.3,0.5,0.7,0.9",
        allow_hyphen_values = true
    )]
    pub(crate) alpha: String,
    #[command(flatten)]
    pub(crate) size: DsmcSizeArgs,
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
        problem,
        alpha,
        size,
        basis,
        order,
    }: CompareArgs,
) -> sonine::Result<ExitCode> {
    // the relaxation of the tables' runs (sonine::analysis::compare::table_size)
    let size = size.size("10000", "250", "150")?;
    let (dim, state) = problem.parse()?;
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
        crate::print(|w| beyond.write(w))?;
        let tails: Vec<_> = beyond.rows.into_iter().map(|r| r.tail).collect();
        return Ok(tail_exit(&tails));
    }
    let comparison = sonine::analysis::compare::Comparison::run(&dim, state, &alphas, &size)?;
    crate::print(|w| comparison.write(w))?;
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
        "The nonlinear branch is lost there at every order: use --basis tail (a weight that carries the tail, which converges there).",
    ))
}
