//! `sonine convergence`.

use crate::{BasisArgs, tail_exit};
use sonine::expansion::equations::{Scheme, State};
use sonine::report::OutputFile;
use sonine::solve::{Expansion, Precision};
use sonine::{Dimension, Restitution, SonineError};
use sonine::{analysis::convergence, report};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub(crate) struct ConvergenceArgs {
    /// Spatial dimension d >= 1.
    #[arg(long, value_name = "D", allow_hyphen_values = true)]
    pub(crate) dim: String,
    /// hcs or heated.
    #[arg(long, value_name = "STATE")]
    pub(crate) state: String,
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
        dim,
        state,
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
    let dim = Dimension::parse(&dim)?;
    let state = state.parse::<State>()?;
    let alphas = Restitution::parse_list(&alpha)?;
    // every output is checked (and distinct) before the work; written atomically
    let summary_path = out.as_ref().map(|path| {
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
    let csv_out = |write: &dyn Fn(&mut dyn std::io::Write) -> sonine::Result<()>| match &csv_file {
        Some(f) => write(&mut f.file()?),
        None => write(&mut std::io::stdout().lock()),
    };
    let finish = |csv: Option<OutputFile>, svg: Option<OutputFile>| -> sonine::Result<()> {
        if let Some(f) = csv {
            f.commit()?;
        }
        if let Some(f) = svg {
            f.commit()?;
        }
        Ok(())
    };
    if let Some(tail) = basis.tail(&dim, state, &order)? {
        if over != "order" {
            return Err(SonineError::invalid(
                "over",
                "the tail basis has one method of its own: use --over order",
            ));
        }
        let solutions = tail.solve(&alphas)?;
        csv_out(&|w| sonine::report::tail::write_orders(w, &tail, &solutions))?;
        if let Some(svg) = &svg_file {
            sonine::report::tail::plot_orders(svg.temp_path(), &solutions)?;
        }
        finish(csv_file, svg_file)?;
        return Ok(tail_exit(&solutions));
    }
    let truncation = sonine::request::order(&order)?;
    match over.as_str() {
        "method" => {
            let [alpha] = alphas.as_slice() else {
                return Err(SonineError::invalid(
                    "alpha",
                    "--over method takes one alpha",
                ));
            };
            let summary_file = summary_path
                .as_deref()
                .map(OutputFile::prepare)
                .transpose()?;
            let expansion = Expansion::new(dim, state, truncation.order())?
                .with_scheme(scheme.parse::<Scheme>()?)
                .with_precision(Precision::Double)?;
            let settings = convergence::default_settings(
                truncation,
                sonine::request::count("seed", &seed, 0)?,
            );
            let bar = indicatif::ProgressBar::new(settings.len() as u64);
            let study =
                convergence::MethodStudy::run_reporting(&expansion, alpha, &settings, &|_| {
                    bar.inc(1)
                })?;
            bar.finish_and_clear();
            csv_out(&|w| study.write(w))?;
            match &summary_file {
                Some(f) => study.write_summary(f.file()?)?,
                None => study.write_summary(std::io::stderr().lock())?,
            }
            if let Some(svg) = &svg_file {
                study.plot(svg.temp_path())?;
            }
            if let Some(f) = summary_file {
                f.commit()?;
            }
            finish(csv_file, svg_file)?;
        }
        "order" => {
            let study = convergence::OrderStudy::run(&dim, state, &alphas, truncation.order())?;
            csv_out(&|w| study.write(w))?;
            if let Some(svg) = &svg_file {
                study.plot(svg.temp_path())?;
            }
            finish(csv_file, svg_file)?;
            let (total, failed) = study.rows.iter().fold((0, 0), |(t, f), (_, _, sols)| {
                (
                    t + sols.len(),
                    f + sols.iter().filter(|s| !s.converged()).count(),
                )
            });
            if failed > 0 {
                eprintln!(
                    "sonine: {failed} of {total} (scheme, order, alpha) rows have no solution; their status column says why"
                );
                return Ok(ExitCode::from(3));
            }
        }
        other => {
            return Err(SonineError::invalid(
                "over",
                format!("unknown '{other}' (expected method or order)"),
            ));
        }
    }
    Ok(ExitCode::SUCCESS)
}
