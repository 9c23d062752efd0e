//! `sonine solve`.

use crate::args::{BasisArgs, MethodArgs, ProblemArgs};
use crate::{rows_exit, tail_exit};
use sonine::report::SolutionWriter;
use sonine::request::Trial;
use sonine::solve::{Expansion, Solution};
use sonine::{Restitution, SonineError};
use std::collections::BTreeMap;
use std::process::ExitCode;
use std::sync::Mutex;

#[derive(clap::Args)]
pub(crate) struct SolveArgs {
    #[command(flatten)]
    pub(crate) problem: ProblemArgs,
    /// linear (first order in the a's, the paper's scheme; exact rationals) or nonlinear
    /// (every term; Newton with continuation from alpha = 1 on the physical branch).
    #[arg(long, value_name = "SCHEME")]
    pub(crate) scheme: String,
    /// Truncation order N, 2..=40: unknowns a_2 .. a_N, equations for p = 4, 6, .., 2N.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub(crate) order: String,
    /// Coefficients of restitution in [0, 1]: a comma list (0,0.5,0.9) or a range
    /// start:step:stop (0:0.05:1). Decimals are taken as exact rationals.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub(crate) alpha: String,
    #[command(flatten)]
    pub(crate) method: MethodArgs,
    #[command(flatten)]
    pub(crate) basis: BasisArgs,
    /// Arithmetic of the nonlinear solve: auto (f64 Newton with continuation, then Newton in
    /// double-double at every alpha whose f64 row has fewer than 12 correct digits in some
    /// coefficient, and wider where the condition asks for it), 53 (f64 only), 106
    /// (double-double at every alpha) or any width from 54 to 4096 bits. Every row's
    /// `digits` is the fewest correct digits over its coefficients, `precision` the bits used
    /// [default: auto; --method exact only].
    #[arg(long, value_name = "BITS", allow_hyphen_values = true)]
    pub(crate) precision: Option<String>,
}

pub(crate) fn run(
    SolveArgs {
        problem: ProblemArgs { dim, state },
        scheme,
        order,
        alpha,
        method,
        basis,
        precision,
    }: SolveArgs,
) -> sonine::Result<ExitCode> {
    // the remedy of an unresolved row depends on what built its equations
    let unresolved_remedy = match method.method.as_str() {
        "quadrature" => {
            "an unresolved quadrature row: its equations are rounded to f64 (--precision is for --method exact); a lower order, or --method exact"
        }
        "montecarlo" => "an unresolved Monte Carlo row needs more --samples or a lower order",
        _ => "an unresolved row needs a wider --precision (e.g. 256) or a lower order",
    };
    let request = sonine::request::SolveRequest {
        dim,
        state,
        scheme,
        order,
        alpha,
        method: method.method,
        nodes: method.nodes,
        samples: method.samples,
        seed: method.seed,
        precision,
        basis: basis.basis,
        tail_scale: basis.tail_scale,
    };
    let plan = request.parse()?;
    let solutions = match &plan.trial {
        Trial::Tail(tail) => {
            let bar = crate::Progress::new(plan.alphas.len(), "rows");
            let solutions = tail.solve_reporting(&plan.alphas, &|| bar.step())?;
            bar.finish();
            crate::print(|w| sonine::report::tail::write_solutions(w, tail, &solutions))?;
            return Ok(tail_exit(&solutions));
        }
        Trial::Sonine(expansion) => stream(expansion, &plan.alphas)?,
    };
    let failed: Vec<&sonine::solve::Solution> =
        solutions.iter().filter(|s| !s.converged()).collect();
    let mut remedies: Vec<String> = Vec::new();
    let seen = |f: fn(&sonine::solve::Status) -> bool| failed.iter().any(|s| f(s.status()));
    if seen(|s| matches!(s, sonine::solve::Status::BranchLost { .. })) {
        remedies.push("a lost branch is a property of the truncated equations: try a lower order, the linear scheme or --basis tail".into());
    }
    if seen(|s| matches!(s, sonine::solve::Status::Unresolved { .. })) {
        remedies.push(unresolved_remedy.into());
    }
    // why the first newton-failed row failed, in the library's words (the continuation stopped
    // without a fold, the branch not followed to its fold, Newton's iteration limit, ...)
    if let Some((alpha, reason)) = failed.iter().find_map(|s| match s.status() {
        sonine::solve::Status::NotConverged { reason } => Some((s.alpha(), reason)),
        _ => None,
    }) {
        remedies.push(format!(
            "newton-failed at alpha={alpha}: {reason}; a lower order or the linear scheme may reach it"
        ));
    }
    if seen(|s| matches!(s, sonine::solve::Status::Singular)) {
        remedies.push(
            "singular: the linear system has no unique solution at that alpha (d = 1 at alpha = 1)"
                .into(),
        );
    }
    let remedy = remedies.join("; ") + ".";
    Ok(rows_exit(
        failed
            .iter()
            .map(|s| format!("alpha={} ({})", s.alpha(), s.status().label()))
            .collect(),
        solutions.len(),
        "have no solution",
        &remedy,
    ))
}

/// The rows not yet printed: each row is printed once every row before it is (in the order of
/// the alphas given), as the solve finishes them.
struct Pending {
    next: usize,
    waiting: BTreeMap<usize, Solution>,
    out: SolutionWriter<std::io::Stdout>,
    failed: Option<SonineError>,
}

/// Solve with a progress bar, printing the rows as they come (in the order given).
fn stream(expansion: &Expansion, alphas: &[Restitution]) -> sonine::Result<Vec<Solution>> {
    let at_stdout = |e: SonineError| e.at_path("standard output");
    let out = SolutionWriter::new(std::io::stdout(), expansion).map_err(at_stdout)?;
    let pending = Mutex::new(Pending {
        next: 0,
        waiting: BTreeMap::new(),
        out,
        failed: None,
    });
    let bar = crate::Progress::new(alphas.len(), "rows");
    let solutions = expansion.solve_reporting(alphas, &|i, row| {
        bar.step();
        let mut pending = pending.lock().unwrap_or_else(|e| e.into_inner());
        pending.waiting.insert(i, row.clone());
        loop {
            let next = pending.next;
            let Some(row) = pending.waiting.remove(&next) else {
                break;
            };
            if pending.failed.is_none()
                && let Err(e) = pending.out.write(&row)
            {
                pending.failed = Some(e);
            }
            pending.next += 1;
        }
    })?;
    bar.finish();
    match pending
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .failed
    {
        Some(e) => Err(at_stdout(e)),
        None => Ok(solutions),
    }
}
