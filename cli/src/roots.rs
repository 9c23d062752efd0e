//! `sonine roots`.

use crate::args::ProblemArgs;
use sonine::solve::Status;
use std::process::ExitCode;

#[derive(clap::Args)]
pub(crate) struct RootsArgs {
    #[command(flatten)]
    pub(crate) problem: ProblemArgs,
    /// Truncation order N, 2..=40.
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
        problem: ProblemArgs { dim, state },
        order,
        alpha,
        starts,
        seed,
    }: RootsArgs,
) -> sonine::Result<ExitCode> {
    let plan = sonine::request::roots(&dim, &state, &order, &alpha, &starts, &seed)?;
    let bar = crate::Progress::new(plan.starts + 3, "Newton starts");
    let search = plan.run(&|| bar.step())?;
    bar.finish();
    crate::print(|w| search.write(w))?;
    // exit 3 (as a row without solution) where no root can be marked physical or none is found
    let mut code = ExitCode::SUCCESS;
    match &search.branch.status() {
        Status::Converged => {}
        Status::BranchLost { at } => {
            say!(
                "sonine: the physical branch was lost below alpha = {at}; every root listed is spurious"
            );
            code = ExitCode::from(3);
        }
        other => {
            say!(
                "sonine: the physical branch was not followed to alpha = {} ({}); no root listed is marked physical",
                search.alpha,
                other.label()
            );
            code = ExitCode::from(3);
        }
    }
    if search.roots.is_empty() {
        say!(
            "sonine: Newton converged from none of the starts (a = 0, the linear solution, the branch where it was followed, and {} random ones): no root found",
            search.starts
        );
        code = ExitCode::from(3);
    }
    Ok(code)
}
