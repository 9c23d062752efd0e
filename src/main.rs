//! The `sonine` command line. Exit codes: 0 success; 2 bad input (one line on stderr naming
//! the flag); 3 some rows did not converge (the CSV is still written, with `converged=false`
//! and empty coefficients in those rows); 1 anything else (I/O).

use clap::{Parser, Subcommand};
use sonine::equations::{Scheme, State};
use sonine::report;
use sonine::solve::Expansion;
use sonine::{Dimension, Restitution, SonineError, Truncation};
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
        #[arg(long, value_name = "D")]
        dim: String,
        /// hcs (homogeneous cooling state, eq:mu2) or heated (white-noise thermostat, eq:rec1).
        #[arg(long, value_name = "STATE")]
        state: String,
        /// linear (first order in the a's, the paper's scheme; exact rationals) or nonlinear
        /// (every term; Newton with continuation from alpha = 1 on the physical branch).
        #[arg(long, value_name = "SCHEME")]
        scheme: String,
        /// Truncation order N >= 2: unknowns a_2 .. a_N, equations for p = 4, 6, .., 2N.
        #[arg(long, value_name = "N")]
        order: String,
        /// Coefficients of restitution in [0, 1]: a comma list (0,0.5,0.9) or a range
        /// start:step:stop (0:0.05:1). Decimals are taken as exact rationals.
        #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
        alpha: String,
    },
    /// Regenerate the CSV tables of tables/ (a_2, a_3 against alpha for d = 2, 3, both states,
    /// orders 2..8, linear and nonlinear, beside the paper's closed form).
    Table {
        /// Directory to write into.
        #[arg(long, value_name = "DIR", default_value = "tables")]
        out: PathBuf,
    },
}

fn parse_order(text: &str) -> sonine::Result<Truncation> {
    let order: usize = text.trim().parse().map_err(|_| {
        SonineError::invalid("order", format!("'{text}' is not a whole number >= 2"))
    })?;
    Truncation::new(order)
}

fn run(cli: Cli) -> sonine::Result<ExitCode> {
    match cli.command {
        Command::Solve {
            dim,
            state,
            scheme,
            order,
            alpha,
        } => {
            let expansion = Expansion {
                dim: Dimension::parse(&dim)?,
                state: state.parse::<State>()?,
                scheme: scheme.parse::<Scheme>()?,
                truncation: parse_order(&order)?,
            };
            let alphas = Restitution::parse_list(&alpha)?;
            let solutions = expansion.solve(&alphas)?;
            report::write_solutions(std::io::stdout().lock(), &expansion, &solutions)?;
            let failed: Vec<String> = solutions
                .iter()
                .filter(|s| !s.converged())
                .map(|s| format!("alpha={} ({})", s.alpha, s.status.label()))
                .collect();
            if failed.is_empty() {
                return Ok(ExitCode::SUCCESS);
            }
            eprintln!(
                "sonine: {} of {} rows have no solution: {}. Try a lower order, or the linear scheme; see the README on the cooling state at strong inelasticity.",
                failed.len(),
                solutions.len(),
                failed.join(", ")
            );
            Ok(ExitCode::from(3))
        }
        Command::Table { out } => {
            for path in report::write_tables(&out)? {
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
            eprintln!("sonine: {error}");
            match error {
                SonineError::InvalidParameter { .. } => ExitCode::from(2),
                _ => ExitCode::FAILURE,
            }
        }
    }
}
