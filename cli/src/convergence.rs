//! `sonine convergence`.

use crate::args::{BasisArgs, ProblemArgs};
use crate::tail_exit;
use sonine::Restitution;
use sonine::analysis::convergence::{Over, Study, StudyPlan};
use sonine::expansion::equations::Scheme;
use sonine::report::{self, OutputFile};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub(crate) struct ConvergenceArgs {
    #[command(flatten)]
    pub(crate) problem: ProblemArgs,
    /// Truncation order N (--over order: the highest order).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub(crate) order: String,
    /// Coefficient of restitution in [0, 1] (--over order: a list, 0,0.5 or 0:0.1:1).
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub(crate) alpha: String,
    /// The scheme of the solved a_p in --over method (linear or nonlinear).
    #[arg(long, value_name = "SCHEME", default_value = "linear")]
    pub(crate) scheme: String,
    /// method (quadrature nodes 1..3N+4 and Monte Carlo 1e3..4.1e6 samples against exact)
    /// or order.
    #[arg(long, value_name = "WHAT", default_value = "method")]
    pub(crate) over: String,
    /// Monte Carlo seed.
    #[arg(
        long,
        value_name = "S",
        default_value = "1",
        allow_hyphen_values = true
    )]
    pub(crate) seed: String,
    /// Write the CSV here instead of stdout (--over method also writes FILE's stem +
    /// "_summary.csv"; without --out the summary goes to stderr).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
    /// Also draw an SVG: error against time (--over method) or a_2 against N per alpha
    /// (--over order).
    #[arg(long, value_name = "FILE.svg")]
    pub(crate) plot: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) basis: BasisArgs,
}

pub(crate) fn run(
    ConvergenceArgs {
        problem,
        order,
        alpha,
        scheme,
        over,
        seed,
        out,
        plot,
        basis,
    }: ConvergenceArgs,
) -> sonine::Result<ExitCode> {
    let (dim, state) = problem.parse()?;
    let alphas = Restitution::parse_list(&alpha)?;
    // every output is checked (and distinct) before the work; written atomically
    // `--out -` is the standard output; its summary goes to stderr, as without `--out`
    let summary_path = out.as_ref().filter(|p| p.as_os_str() != "-").map(|path| {
        path.with_file_name(format!(
            "{}_summary.csv",
            path.file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("convergence")
        ))
    });
    let mut flags: Vec<(&'static str, &std::path::Path)> = Vec::new();
    if let Some(p) = &out {
        flags.push(("out", p));
    }
    if over == "method"
        && let Some(p) = &summary_path
    {
        flags.push(("out", p));
    }
    if let Some(p) = &plot {
        flags.push(("plot", p));
    }
    report::distinct_outputs(&flags)?;
    let csv_file = out.as_deref().map(OutputFile::prepare).transpose()?;
    let svg_file = crate::prepare_plot(plot.as_deref())?;
    let over = over.parse::<Over>()?;
    let plan = match basis.tail(&dim, state, &order)? {
        Some(tail) => StudyPlan::tail(tail, &alphas, over)?,
        None => StudyPlan::sonine(
            &dim,
            state,
            &alphas,
            sonine::request::order(&order)?,
            over,
            scheme.parse::<Scheme>()?,
            sonine::request::count("seed", &seed, 0)?,
        )?,
    };
    let summary_file = match over {
        Over::Method => summary_path
            .as_deref()
            .map(OutputFile::prepare)
            .transpose()?,
        Over::Order => None,
    };
    let bar = crate::Progress::new(plan.steps(), "steps");
    let study = plan.run(&|| bar.step())?;
    bar.finish();
    match &csv_file {
        Some(f) => f.write(|w| study.write(w))?,
        None => crate::print(|w| study.write(w))?,
    }
    if over == Over::Method {
        match &summary_file {
            Some(f) => f.write(|w| study.write_summary(w))?,
            None => study.write_summary(crate::Stderr)?,
        }
    }
    if let Some(svg) = &svg_file {
        svg.draw(|p| study.plot(p))?;
    }
    for file in [summary_file, csv_file, svg_file].into_iter().flatten() {
        file.commit()?;
    }
    let (failed, total) = study.unsolved();
    if failed == 0 {
        return Ok(ExitCode::SUCCESS);
    }
    if let Study::Tail { solutions, .. } = &study {
        return Ok(tail_exit(solutions));
    }
    say!(
        "sonine: {failed} of {total} (scheme, order, alpha) rows have no solution; their status column says why"
    );
    Ok(ExitCode::from(3))
}
