//! The `sonine` command line. Exit codes: 0 success; 2 bad input (one line on stderr naming
//! the flag); 3 some rows did not converge (the CSV is still written, with `converged=false`
//! and empty coefficients in those rows); 1 anything else (I/O).

use clap::{Parser, Subcommand};
use sonine::equations::{Scheme, State};
use sonine::report::OutputFile;
use sonine::solve::{Expansion, Precision};
use sonine::tail::TailExpansion;
use sonine::{Dimension, Restitution, SonineError};
use sonine::{convergence, report};
use std::path::PathBuf;
use std::process::ExitCode;

/// Sonine-polynomial expansion of the homogeneous Enskog-Boltzmann equation for inelastic
/// hard spheres (van Noije & Ernst 1998), to any order, in any dimension.
#[derive(Parser)]
#[command(name = "sonine", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Solve the truncated moment equations and print one CSV row per alpha to stdout.
    Solve {
        /// Spatial dimension d >= 1 (integer, decimal or fraction: 2, 3, 2.5, 5/2).
        #[arg(long, value_name = "D", allow_hyphen_values = true)]
        dim: String,
        /// hcs (homogeneous cooling state, eq:mu2) or heated (white-noise thermostat, eq:rec1).
        #[arg(long, value_name = "STATE")]
        state: String,
        /// linear (first order in the a's, the paper's scheme; exact rationals) or nonlinear
        /// (every term; Newton with continuation from alpha = 1 on the physical branch).
        #[arg(long, value_name = "SCHEME")]
        scheme: String,
        /// Truncation order N >= 2: unknowns a_2 .. a_N, equations for p = 4, 6, .., 2N.
        #[arg(long, value_name = "N", allow_hyphen_values = true)]
        order: String,
        /// Coefficients of restitution in [0, 1]: a comma list (0,0.5,0.9) or a range
        /// start:step:stop (0:0.05:1). Decimals are taken as exact rationals.
        #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
        alpha: String,
        #[command(flatten)]
        method: MethodArgs,
        #[command(flatten)]
        basis: BasisArgs,
        /// Arithmetic of the nonlinear solve: auto (f64 Newton with continuation, then Newton in
        /// double-double at every alpha whose f64 row has fewer than 12 correct digits in some
        /// coefficient, and wider where the condition asks for it), 53 (f64 only), 106
        /// (double-double at every alpha) or any width from 54 to 4096 bits. Every row's
        /// `digits` is the fewest correct digits over its coefficients, `precision` the bits used
        /// [default: auto; --method exact only].
        #[arg(long, value_name = "BITS", allow_hyphen_values = true)]
        precision: Option<String>,
    },
    /// Convergence reports at one alpha: error against run time of the three methods
    /// (--over method), or the change of a_p and gamma_ratio with truncation order
    /// (--over order, both schemes, orders 2..N).
    Convergence {
        /// Spatial dimension d >= 1.
        #[arg(long, value_name = "D", allow_hyphen_values = true)]
        dim: String,
        /// hcs or heated.
        #[arg(long, value_name = "STATE")]
        state: String,
        /// Truncation order N (--over order: the highest order).
        #[arg(long, value_name = "N", allow_hyphen_values = true)]
        order: String,
        /// Coefficient of restitution in [0, 1] (--over order: a list, 0,0.5 or 0:0.1:1).
        #[arg(long, value_name = "A", allow_hyphen_values = true)]
        alpha: String,
        /// The scheme of the solved a_p in --over method (linear or nonlinear).
        #[arg(long, value_name = "SCHEME", default_value = "linear")]
        scheme: String,
        /// method (quadrature nodes 1..3N+4 and Monte Carlo 1e3..4.1e6 samples against exact)
        /// or order.
        #[arg(long, value_name = "WHAT", default_value = "method")]
        over: String,
        /// Monte Carlo seed.
        #[arg(
            long,
            value_name = "S",
            default_value = "1",
            allow_hyphen_values = true
        )]
        seed: String,
        /// Write the CSV here instead of stdout (--over method also writes FILE's stem +
        /// "_summary.csv"; without --out the summary goes to stderr).
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// Also draw an SVG: error against time (--over method) or a_2 against N per alpha
        /// (--over order).
        #[arg(long, value_name = "FILE.svg")]
        plot: Option<PathBuf>,
        #[command(flatten)]
        basis: BasisArgs,
    },
    /// All the real roots the search finds of the nonlinear equations at one alpha, each
    /// marked physical (the branch continued from alpha = 1) or spurious, with residuals.
    Roots {
        /// Spatial dimension d >= 1.
        #[arg(long, value_name = "D", allow_hyphen_values = true)]
        dim: String,
        /// hcs or heated.
        #[arg(long, value_name = "STATE")]
        state: String,
        /// Truncation order N >= 2.
        #[arg(long, value_name = "N", allow_hyphen_values = true)]
        order: String,
        /// One coefficient of restitution in [0, 1].
        #[arg(long, value_name = "A", allow_hyphen_values = true)]
        alpha: String,
        /// Random Newton starts (besides a = 0, the linear solution and the branch).
        #[arg(
            long,
            value_name = "K",
            default_value = "200",
            allow_hyphen_values = true
        )]
        starts: String,
        /// Seed of the random starts.
        #[arg(
            long,
            value_name = "S",
            default_value = "1",
            allow_hyphen_values = true
        )]
        seed: String,
    },
    /// The truncated distribution f(c)/phi(c) = 1 + sum a_p S_p(c^2) on a grid of speeds, with
    /// phi, f, log f and the high-energy tail law; reports on stderr where f turns negative.
    Distribution {
        /// Spatial dimension d >= 1.
        #[arg(long, value_name = "D", allow_hyphen_values = true)]
        dim: String,
        /// hcs or heated.
        #[arg(long, value_name = "STATE")]
        state: String,
        /// linear or nonlinear.
        #[arg(long, value_name = "SCHEME", default_value = "nonlinear")]
        scheme: String,
        /// Truncation order N >= 2.
        #[arg(long, value_name = "N", allow_hyphen_values = true)]
        order: String,
        /// One coefficient of restitution in [0, 1].
        #[arg(long, value_name = "A", allow_hyphen_values = true)]
        alpha: String,
        /// Largest speed c, at most 100 [default: 6 for the Sonine basis, 12 for the tail basis].
        #[arg(long, value_name = "C", allow_hyphen_values = true)]
        cmax: Option<String>,
        /// Grid step in c.
        #[arg(
            long,
            value_name = "H",
            default_value = "0.05",
            allow_hyphen_values = true
        )]
        step: String,
        #[command(flatten)]
        basis: BasisArgs,
        /// Also draw f/phi on a log scale into FILE.svg, with the speed histogram of a DSMC run
        /// (2 replicas x 20 000 particles x 200 collisions per particle) on it.
        #[arg(long, value_name = "FILE.svg")]
        plot: Option<PathBuf>,
    },
    /// Direct Simulation Monte Carlo of the homogeneous Enskog-Boltzmann equation (ground
    /// truth): a_2, a_3, a_4 with block-average errors, gamma_ratio, and for the heated state
    /// <v^2> at xi_0^2 = 1. One CSV row on stdout; progress on stderr.
    Dsmc {
        /// Spatial dimension, a whole number 1..16.
        #[arg(long, value_name = "D", allow_hyphen_values = true)]
        dim: String,
        /// hcs or heated.
        #[arg(long, value_name = "STATE")]
        state: String,
        /// One coefficient of restitution in [0, 1].
        #[arg(long, value_name = "A", allow_hyphen_values = true)]
        alpha: String,
        /// Particles per replica.
        #[arg(
            long,
            value_name = "N",
            default_value = "10000",
            allow_hyphen_values = true
        )]
        particles: String,
        /// Measured collisions per particle (after relaxation), per replica.
        #[arg(
            long,
            value_name = "C",
            default_value = "200",
            allow_hyphen_values = true
        )]
        collisions_per_particle: String,
        /// Relaxation, collisions per particle, before measuring.
        #[arg(
            long,
            value_name = "C",
            default_value = "50",
            allow_hyphen_values = true
        )]
        relaxation: String,
        /// Independent replicas, run in parallel.
        #[arg(
            long,
            value_name = "R",
            default_value = "2",
            allow_hyphen_values = true
        )]
        replicas: String,
        /// Seed (same seed, same output, on any number of threads).
        #[arg(
            long,
            value_name = "S",
            default_value = "1",
            allow_hyphen_values = true
        )]
        seed: String,
        /// Also write the histogram of the scaled speed c (and the Maxwellian's) to FILE.
        #[arg(long, value_name = "FILE")]
        histogram: Option<PathBuf>,
    },
    /// DSMC beside the paper's formula, the linear and nonlinear Sonine a_2, a_3 at orders
    /// 2..8, and the convergence verdict with its best estimate, per alpha (CSV on stdout).
    Compare {
        /// Spatial dimension, a whole number.
        #[arg(long, value_name = "D", allow_hyphen_values = true)]
        dim: String,
        /// hcs or heated.
        #[arg(long, value_name = "STATE")]
        state: String,
        /// Coefficients of restitution: a comma list or start:step:stop.
        #[arg(
            long,
            value_name = "LIST",
            default_value = "0.1,0.3,0.5,0.7,0.9",
            allow_hyphen_values = true
        )]
        alpha: String,
        /// DSMC particles per replica.
        #[arg(
            long,
            value_name = "N",
            default_value = "20000",
            allow_hyphen_values = true
        )]
        particles: String,
        /// DSMC measured collisions per particle.
        #[arg(
            long,
            value_name = "C",
            default_value = "1000",
            allow_hyphen_values = true
        )]
        collisions_per_particle: String,
        /// DSMC replicas.
        #[arg(
            long,
            value_name = "R",
            default_value = "2",
            allow_hyphen_values = true
        )]
        replicas: String,
        /// DSMC seed.
        #[arg(
            long,
            value_name = "S",
            default_value = "1",
            allow_hyphen_values = true
        )]
        seed: String,
        #[command(flatten)]
        basis: BasisArgs,
        /// Tail basis: the degree K (the verdict runs over the degrees of its parity).
        #[arg(
            long,
            value_name = "K",
            default_value = "20",
            allow_hyphen_values = true
        )]
        order: String,
    },
    /// The stability report: stiff and extreme cases (alpha = 0, alpha = 1 - 1e-12, d = 1,
    /// d = 20, high order, a lost branch) in f64 and double-double, with condition numbers,
    /// residuals, digits and the f64-versus-double-double difference.
    Stability {
        /// Where to write the CSV.
        #[arg(long, value_name = "FILE", default_value = "tables/stability.csv")]
        out: PathBuf,
    },
    /// Where the nonlinear cooling branch ends for d = 2, 3 and orders 4..24: the fold alpha
    /// (Newton on the Moore-Spence extended system), newton-failed, or kept to alpha = 0.
    Folds {
        /// Where to write the CSV.
        #[arg(long, value_name = "FILE", default_value = "tables/folds.csv")]
        out: PathBuf,
    },
    /// Every number the paper states: the paper's value, sonine's at the paper's order, and
    /// with the best truncation; disagreements between the paper's text and its formulas are
    /// flagged, never fudged.
    Paper {
        /// table (aligned text) or csv.
        #[arg(long, value_name = "FORMAT", default_value = "table")]
        format: String,
    },
    /// Regenerate the CSV tables of tables/ (a_2, a_3 against alpha for d = 2, 3, both states,
    /// orders 2..8, linear and nonlinear, beside the paper's closed form).
    Table {
        /// Directory to write into.
        #[arg(long, value_name = "DIR", default_value = "tables")]
        out: PathBuf,
        /// Also draw the paper's Fig. 1 and Fig. 2 (a_2 against alpha, d = 2, 3, orders 2..8,
        /// both schemes) into DIR/figures/.
        #[arg(long)]
        plots: bool,
    },
}

/// How the collision moments are built.
#[derive(clap::Args)]
struct MethodArgs {
    /// exact (rational polynomials in alpha; the reference), quadrature (Gauss rules, exact to
    /// rounding from --nodes 3N+1) or montecarlo (seeded sampling, with standard errors).
    #[arg(long, value_name = "METHOD", default_value = "exact")]
    method: String,
    /// Quadrature: nodes per one-dimensional rule [default: 3N+1, where it is exact].
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    nodes: Option<String>,
    /// Monte Carlo: number of samples, 4096..2^27 [default: 100000].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    samples: Option<String>,
    /// Monte Carlo: seed (same seed, same numbers, on any number of threads) [default: 1].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    seed: Option<String>,
}

/// Which trial space.
#[derive(clap::Args)]
struct BasisArgs {
    /// sonine (phi times Sonine polynomials, the paper's expansion) or tail (a weight that
    /// carries the high-energy tail, exp(-k c) cooling, exp(-k c^(3/2)) heated: converges at
    /// every alpha; --order is then the polynomial degree K in c^2, 2..40, and the scheme
    /// nonlinear).
    #[arg(long, value_name = "BASIS", default_value = "sonine")]
    basis: String,
    /// Tail basis: the scale k of the weight's tail, in (0, 1000] [default: 1.5 A at each
    /// alpha, A the tail coefficient of the paper's N = 2 solution].
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    tail_scale: Option<String>,
}

impl BasisArgs {
    /// `Some(expansion)` for `--basis tail`, `None` for `sonine`.
    fn tail(
        &self,
        dim: &Dimension,
        state: State,
        order: &str,
    ) -> sonine::Result<Option<TailExpansion>> {
        sonine::request::tail_basis(&self.basis, self.tail_scale.as_deref(), dim, state, order)
    }
}

/// Exit code 3 with the failed rows (`alpha=A (status)`) and the remedy on stderr if any row
/// failed, else 0.
fn rows_exit(failed: Vec<String>, total: usize, what: &str, remedy: &str) -> ExitCode {
    if failed.is_empty() {
        return ExitCode::SUCCESS;
    }
    eprintln!(
        "sonine: {} of {total} rows {what}: {}. {remedy}",
        failed.len(),
        failed.join(", ")
    );
    ExitCode::from(3)
}

/// [`rows_exit`] for tail-basis rows.
fn tail_exit(solutions: &[sonine::tail::TailSolution]) -> ExitCode {
    rows_exit(
        solutions
            .iter()
            .filter(|s| !s.converged())
            .map(|s| format!("alpha={} ({})", s.alpha, s.status.label()))
            .collect(),
        solutions.len(),
        "did not converge in the degree K",
        "Raise --order, or set --tail-scale below 2A (README, \"Beyond the Sonine series\").",
    )
}

fn run(cli: Cli) -> sonine::Result<ExitCode> {
    match cli.command {
        Command::Solve {
            dim,
            state,
            scheme,
            order,
            alpha,
            method,
            basis,
            precision,
        } => {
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
            let rows = request.run()?;
            rows.write(std::io::stdout().lock())?;
            let solutions = match rows {
                sonine::request::SolveRows::Tail(_, solutions) => {
                    return Ok(tail_exit(&solutions));
                }
                sonine::request::SolveRows::Sonine(_, solutions) => solutions,
            };
            let failed: Vec<&sonine::solve::Solution> =
                solutions.iter().filter(|s| !s.converged()).collect();
            let mut remedies = Vec::new();
            let seen = |f: fn(&sonine::solve::Status) -> bool| failed.iter().any(|s| f(&s.status));
            if seen(|s| matches!(s, sonine::solve::Status::BranchLost { .. })) {
                remedies.push("a lost branch is a property of the truncated equations: try a lower order, the linear scheme or --basis tail (README, \"The cooling state at strong inelasticity\")");
            }
            if seen(|s| matches!(s, sonine::solve::Status::Unresolved { .. })) {
                remedies.push("an unresolved row needs a wider --precision (e.g. 256), a lower order, or (Monte Carlo) more --samples");
            }
            if seen(|s| matches!(s, sonine::solve::Status::NotConverged)) {
                remedies.push("newton-failed: a smaller --alpha spacing or --precision 106");
            }
            if seen(|s| matches!(s, sonine::solve::Status::Singular)) {
                remedies.push("singular: the linear system has no unique solution at that alpha (d = 1 at alpha = 1)");
            }
            let remedy = remedies.join("; ") + ".";
            Ok(rows_exit(
                failed
                    .iter()
                    .map(|s| format!("alpha={} ({})", s.alpha, s.status.label()))
                    .collect(),
                solutions.len(),
                "have no solution",
                &remedy,
            ))
        }
        Command::Convergence {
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
        } => {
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
            if over == "method" {
                if let Some(p) = &summary_path {
                    flags.push(("out", p));
                }
            }
            if let Some(p) = &plot {
                flags.push(("plot", p));
            }
            report::distinct_outputs(&flags)?;
            let csv_file = out.as_deref().map(OutputFile::prepare).transpose()?;
            let svg_file = plot.as_deref().map(OutputFile::prepare).transpose()?;
            let csv_out =
                |write: &dyn Fn(&mut dyn std::io::Write) -> sonine::Result<()>| match &csv_file {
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
                csv_out(&|w| sonine::tail::table::write_orders(w, &tail, &solutions))?;
                if let Some(svg) = &svg_file {
                    sonine::tail::table::plot_orders(svg.temp_path(), &solutions)?;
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
                    let study = convergence::MethodStudy::run(&expansion, alpha, &settings)?;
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
                    let study =
                        convergence::OrderStudy::run(&dim, state, &alphas, truncation.order())?;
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
        Command::Roots {
            dim,
            state,
            order,
            alpha,
            starts,
            seed,
        } => {
            let search = sonine::request::roots(&dim, &state, &order, &alpha, &starts, &seed)?;
            search.write(std::io::stdout().lock())?;
            if let sonine::solve::Status::BranchLost { at } = search.branch.status {
                eprintln!(
                    "sonine: the physical branch was lost below alpha = {at}; every root listed is spurious"
                );
                return Ok(ExitCode::from(3));
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Distribution {
            dim,
            state,
            scheme,
            order,
            alpha,
            cmax,
            step,
            basis,
            plot,
        } => {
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
            let (dim, state) = (
                Dimension::parse(&request.dim)?,
                request.state.parse::<State>()?,
            );
            let alpha = request.alpha()?;
            let svg_file = plot.as_deref().map(OutputFile::prepare).transpose()?;
            let profile = match request.run()? {
                Ok(profile) => profile,
                Err(status) => {
                    eprintln!(
                        "sonine: no solution at alpha = {alpha} ({status}): no distribution to draw"
                    );
                    return Ok(ExitCode::from(3));
                }
            };
            profile.write(std::io::stdout().lock())?;
            if let Some(svg) = svg_file {
                let dsmc = sonine::distribution::histogram_run(&dim, state, &alpha)?;
                profile.plot(svg.temp_path(), Some(&dsmc))?;
                svg.commit()?;
            }
            if let Some(c) = profile.first_negative {
                eprintln!(
                    "sonine: f turns negative at c = {c:.6} (a truncated series is not a distribution there)"
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Dsmc {
            dim,
            state,
            alpha,
            particles,
            collisions_per_particle,
            relaxation,
            replicas,
            seed,
            histogram,
        } => {
            let setup = sonine::dsmc::DsmcSetup {
                dim: Dimension::parse(&dim)?,
                state: state.parse::<State>()?,
                alpha: Restitution::parse(&alpha)?,
                particles: sonine::request::count("particles", &particles, 16)? as usize,
                collisions_per_particle: sonine::request::count(
                    "collisions-per-particle",
                    &collisions_per_particle,
                    1,
                )? as usize,
                relaxation: sonine::request::count("relaxation", &relaxation, 0)? as usize,
                replicas: sonine::request::count("replicas", &replicas, 1)? as usize,
                seed: sonine::request::count("seed", &seed, 0)?,
            };
            let histogram_file = histogram.as_deref().map(OutputFile::prepare).transpose()?;
            let bar = indicatif::ProgressBar::new(setup.replicas as u64);
            let result = setup.run_reporting(&|| bar.inc(1))?;
            bar.finish_and_clear();
            result.write(std::io::stdout().lock())?;
            if let Some(file) = histogram_file {
                result.write_histogram(file.file()?)?;
                file.commit()?;
            }
            eprintln!(
                "sonine: {} collisions in {:.2} s ({:.2e} per second)",
                result.collisions,
                result.seconds,
                result.collisions as f64 / result.seconds
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Compare {
            dim,
            state,
            alpha,
            particles,
            collisions_per_particle,
            replicas,
            seed,
            basis,
            order,
        } => {
            let size = sonine::compare::DsmcSize {
                particles: sonine::request::count("particles", &particles, 16)? as usize,
                collisions_per_particle: sonine::request::count(
                    "collisions-per-particle",
                    &collisions_per_particle,
                    1,
                )? as usize,
                relaxation: 50,
                replicas: sonine::request::count("replicas", &replicas, 1)? as usize,
                seed: sonine::request::count("seed", &seed, 0)?,
            };
            let (dim, state) = (Dimension::parse(&dim)?, state.parse::<State>()?);
            let alphas = Restitution::parse_list(&alpha)?;
            if let Some(tail) = basis.tail(&dim, state, &order)? {
                let study = sonine::convergence::OrderStudy::run(
                    &dim,
                    state,
                    &alphas,
                    sonine::beyond::SONINE_ORDER,
                )?;
                let beyond = sonine::beyond::Beyond::theory(&study, tail)?.with_dsmc(&size)?;
                beyond.write(std::io::stdout().lock())?;
                let tails: Vec<_> = beyond.rows.into_iter().map(|r| r.tail).collect();
                return Ok(tail_exit(&tails));
            }
            let comparison = sonine::compare::Comparison::run(&dim, state, &alphas, &size)?;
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
        Command::Stability { out } => {
            let file = OutputFile::prepare(&out)?;
            let rows = sonine::stability::run(&sonine::stability::default_cases())?;
            sonine::stability::write(&rows, file.file()?)?;
            file.commit()?;
            eprintln!("wrote {}", out.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Folds { out } => {
            let file = OutputFile::prepare(&out)?;
            let rows = sonine::folds::fold_table(&report::fold_dims(), report::FOLD_ORDERS)?;
            sonine::folds::write_fold_table(&rows, file.file()?)?;
            file.commit()?;
            eprintln!("wrote {}", out.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Paper { format } => {
            let csv_format = match format.as_str() {
                "table" => false,
                "csv" => true,
                other => {
                    return Err(SonineError::invalid(
                        "format",
                        format!("unknown format '{other}' (expected table or csv)"),
                    ));
                }
            };
            sonine::paper::write_report(
                &sonine::paper::report()?,
                csv_format,
                std::io::stdout().lock(),
            )?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Table { out, plots } => {
            for path in report::write_tables(&out, plots)? {
                eprintln!("wrote {path}");
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(code) => code,
        Err(error) => {
            match &error {
                SonineError::InvalidParameter { flag, message } => {
                    eprintln!("sonine: --{flag}: {message}")
                }
                other => eprintln!("sonine: {other}"),
            }
            match error {
                SonineError::InvalidParameter { .. } => ExitCode::from(2),
                _ => ExitCode::FAILURE,
            }
        }
    }
}
