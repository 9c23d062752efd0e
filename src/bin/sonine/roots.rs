//! `sonine roots`.

use std::process::ExitCode;

#[derive(clap::Args)]
pub(crate) struct RootsArgs {
    /// Spatial dimension d >= 1.
    #[arg(long, value_name = "D", allow_hyphen_values = true)]
    pub(crate) dim: String,
    /// hcs or heated.
    #[arg(long, value_name = "STATE")]
    pub(crate) state: String,
    /// Truncation order N >= 2.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub(crate) order: String,
    /// One coefficient of restitution in [0, 1].
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub(crate) alpha: String,
    /// Random Newton starts (besides a = 0, the linear solution and the branch).
    #[arg(
        long,
        value_name = "K",
        default_value = "200",
        allow_hyphen_values = true
    )]
    pub(crate) starts: String,
    /// Seed of the random starts.
    #[arg(
        long,
        value_name = "S",
        default_value = "1",
        allow_hyphen_values = true
    )]
    pub(crate) seed: String,
}

pub(crate) fn run(
    RootsArgs {
        dim,
        state,
        order,
        alpha,
        starts,
        seed,
    }: RootsArgs,
) -> sonine::Result<ExitCode> {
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
