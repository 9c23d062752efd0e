//! `sonine dsmc`.

use sonine::expansion::equations::State;
use sonine::report::OutputFile;
use sonine::{Dimension, Restitution};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub(crate) struct DsmcArgs {
    /// Spatial dimension, a whole number 1..16.
    #[arg(long, value_name = "D", allow_hyphen_values = true)]
    pub(crate) dim: String,
    /// hcs or heated.
    #[arg(long, value_name = "STATE")]
    pub(crate) state: String,
    /// One coefficient of restitution in [0, 1].
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub(crate) alpha: String,
    /// Particles per replica.
    #[arg(
        long,
        value_name = "N",
        default_value = "10000",
        allow_hyphen_values = true
    )]
    pub(crate) particles: String,
    /// Measured collisions per particle (after relaxation), per replica.
    #[arg(
        long,
        value_name = "C",
        default_value = "200",
        allow_hyphen_values = true
    )]
    pub(crate) collisions_per_particle: String,
    /// Relaxation, collisions per particle, before measuring.
    #[arg(
        long,
        value_name = "C",
        default_value = "50",
        allow_hyphen_values = true
    )]
    pub(crate) relaxation: String,
    /// Independent replicas, run in parallel.
    #[arg(
        long,
        value_name = "R",
        default_value = "2",
        allow_hyphen_values = true
    )]
    pub(crate) replicas: String,
    /// Seed (same seed, same output, on any number of threads).
    #[arg(
        long,
        value_name = "S",
        default_value = "1",
        allow_hyphen_values = true
    )]
    pub(crate) seed: String,
    /// Also write the histogram of the scaled speed c (and the Maxwellian's) to FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) histogram: Option<PathBuf>,
}

pub(crate) fn run(
    DsmcArgs {
        dim,
        state,
        alpha,
        particles,
        collisions_per_particle,
        relaxation,
        replicas,
        seed,
        histogram,
    }: DsmcArgs,
) -> sonine::Result<ExitCode> {
    let setup = sonine::request::dsmc_size(
        &particles,
        &collisions_per_particle,
        &relaxation,
        &replicas,
        &seed,
    )?
    .setup(
        &Dimension::parse(&dim)?,
        state.parse::<State>()?,
        &Restitution::parse(&alpha)?,
    );
    setup.check()?;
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
