//! `sonine dsmc`.

use crate::args::{DsmcSizeArgs, ProblemArgs};
use sonine::Restitution;
use sonine::report::OutputFile;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub(crate) struct DsmcArgs {
    #[command(flatten)]
    pub(crate) problem: ProblemArgs,
    /// One coefficient of restitution in [0, 1].
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub(crate) alpha: String,
    #[command(flatten)]
    pub(crate) size: DsmcSizeArgs,
    /// Relaxation, collisions per particle before measuring, at most 10000000.
    #[arg(
        long,
        value_name = "C",
        default_value = "50",
        allow_hyphen_values = true
    )]
    pub(crate) relaxation: String,
    /// Also write the histogram of the scaled speed c (and the Maxwellian's) to FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) histogram: Option<PathBuf>,
}

pub(crate) fn run(
    DsmcArgs {
        problem,
        alpha,
        size,
        relaxation,
        histogram,
    }: DsmcArgs,
) -> sonine::Result<ExitCode> {
    let (dim, state) = problem.parse()?;
    let setup =
        size.size("5000", "200", &relaxation)?
            .setup(&dim, state, &Restitution::parse(&alpha)?);
    setup.check()?;
    let estimate = setup.estimated_seconds();
    if estimate > 60.0 {
        say!(
            "sonine: {:.1e} collisions: about {:.0} min here",
            setup.collisions(),
            estimate / 60.0
        );
    }
    let histogram_file = histogram.as_deref().map(OutputFile::prepare).transpose()?;
    let bar = crate::Progress::new(setup.replicas, "replicas");
    let result = setup.run_reporting(&|| bar.step())?;
    bar.finish();
    crate::print(|w| result.write(w))?;
    if let Some(file) = histogram_file {
        file.write(|w| result.write_histogram(w))?;
        file.commit()?;
    }
    say!(
        "sonine: {} collisions in {:.2} s ({:.2e} per second)",
        result.collisions,
        result.seconds,
        result.collisions as f64 / result.seconds
    );
    Ok(ExitCode::SUCCESS)
}
