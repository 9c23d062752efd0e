//! CSV output: the rows of `sonine solve` and the tables of `tables/`.
//!
//! Computed numbers are printed with 17 significant digits (`{:.16e}`, round-trip exact);
//! the inputs `dim` and `alpha` are echoed in their shortest round-trip form. A cell with no
//! value (a row that did not converge) is empty, never `NaN`.

mod beyond;
mod compare;
mod convergence;
mod cumulants;
mod distribution;
mod dsmc;
pub mod folds;
pub mod paper;
pub mod roots;
pub mod stability;
pub mod tail;

use crate::analysis::beyond::Beyond;
use crate::analysis::convergence::{MethodStudy, OrderStudy, default_settings};
pub use crate::analysis::cumulants::{CumulantTable, TABLE_ORDERS};
use crate::error::{Result, SonineError};
use crate::expansion::equations::{Scheme, State};
use crate::numeric::format::format_float;
use crate::params::{Dimension, Restitution};
use crate::solve::{Expansion, Solution};
use crate::tail::TailExpansion;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The CSV header of `sonine solve`: the coefficients `a2 .. aN`, derived quantities, and the
/// error bar of every coefficient `a2_err .. aN_err`.
pub fn solution_header(expansion: &Expansion) -> Vec<String> {
    let truncation = expansion.truncation();
    let mut header: Vec<String> = [
        "dim",
        "state",
        "scheme",
        "method",
        "setting",
        "order",
        "alpha",
        "converged",
        "status",
        "iterations",
        "residual",
        "digits",
        "precision",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend((2..=truncation.order()).map(|p| format!("a{p}")));
    header.extend(["gamma_ratio", "omega_ratio", "temperature_ratio", "tail_A"].map(String::from));
    header.extend((2..=truncation.order()).map(|p| format!("a{p}_err")));
    header
}

/// One CSV record of `sonine solve`.
pub fn solution_record(expansion: &Expansion, solution: &Solution) -> Vec<String> {
    let mut record = vec![
        expansion.dim().to_string(),
        expansion.state().name().to_string(),
        expansion.scheme().name().to_string(),
        expansion.method().name().to_string(),
        expansion.method().setting(),
        expansion.truncation().order().to_string(),
        solution.alpha.to_string(),
        solution.converged().to_string(),
        solution.status.label(),
        solution.iterations.to_string(),
        cell(solution.residual),
        solution
            .digits
            .map(|d| format!("{d:.1}"))
            .unwrap_or_default(),
        match (solution.converged(), solution.bits) {
            (false, _) => String::new(),
            (true, None) => "exact".into(),
            (true, Some(bits)) => bits.to_string(),
        },
    ];
    let unknowns = expansion.truncation().unknowns();
    let cells = |values: &Option<Vec<f64>>| -> Vec<String> {
        match values {
            Some(a) => a.iter().map(|x| format_float(*x)).collect(),
            None => vec![String::new(); unknowns],
        }
    };
    record.extend(cells(&solution.coefficients));
    let d = solution.derived.as_ref();
    record.push(cell(d.map(|d| d.gamma_ratio)));
    record.push(cell(d.map(|d| d.omega_ratio)));
    record.push(cell(d.and_then(|d| d.temperature_ratio)));
    record.push(cell(d.and_then(|d| d.tail_coefficient)));
    record.extend(cells(&solution.errors));
    record
}

/// Write the rows of `sonine solve`.
pub fn write_solutions<W: Write>(
    out: W,
    expansion: &Expansion,
    solutions: &[Solution],
) -> Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(solution_header(expansion))?;
    for s in solutions {
        writer.write_record(solution_record(expansion, s))?;
    }
    writer.flush().map_err(|source| SonineError::Io {
        path: "<stdout>".into(),
        source,
    })
}

/// The dimensions and states of `tables/`.
pub fn table_cases() -> Vec<(Dimension, State)> {
    let mut cases = Vec::new();
    for d in [2, 3] {
        for state in [State::Cooling, State::Heated] {
            cases.push((
                Dimension::integer(d).expect("2 and 3 are valid dimensions"),
                state,
            ));
        }
    }
    cases
}

/// The alpha grid of `tables/`: `0:0.01:1`.
pub fn table_alphas() -> Vec<Restitution> {
    Restitution::parse_list("0:0.01:1").expect("the table grid is valid")
}

/// A file written atomically: [`OutputFile::prepare`] creates a temporary file beside `path`
/// at once (so that a path that cannot be written fails before any work), the writers write
/// into it, and [`OutputFile::commit`] renames it over `path`; dropped uncommitted, it is
/// removed and `path` is untouched.
#[derive(Debug)]
pub struct OutputFile {
    path: PathBuf,
    temp: PathBuf,
    committed: bool,
}

/// The CSV cell of an optional number: empty where there is none.
pub(crate) fn cell(x: Option<f64>) -> String {
    x.map(format_float).unwrap_or_default()
}

/// The error for a failed plot into `path` (plotters reports its errors as text).
pub(crate) fn plot_error(path: &Path) -> impl Fn(String) -> SonineError + '_ {
    move |e| SonineError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e),
    }
}

fn io_error(path: &Path) -> impl Fn(std::io::Error) -> SonineError + '_ {
    move |source| SonineError::Io {
        path: path.display().to_string(),
        source,
    }
}

impl OutputFile {
    /// Check that `path` can be written by creating its temporary file now.
    ///
    /// # Errors
    /// [`SonineError::Io`] naming `path` if it is a directory or its directory cannot be
    /// written.
    pub fn prepare(path: &Path) -> Result<Self> {
        let io = io_error(path);
        if path.is_dir() {
            return Err(io(std::io::Error::other("is a directory")));
        }
        let name = path
            .file_name()
            .ok_or_else(|| io(std::io::Error::other("not a file name")))?;
        let temp = path.with_file_name(format!(
            ".{}.sonine-{}.tmp",
            name.to_string_lossy(),
            std::process::id()
        ));
        std::fs::File::create(&temp).map_err(&io)?;
        Ok(OutputFile {
            path: path.to_path_buf(),
            temp,
            committed: false,
        })
    }

    /// The temporary file, opened for writing (truncated).
    pub fn file(&self) -> Result<std::fs::File> {
        std::fs::File::create(&self.temp).map_err(io_error(&self.path))
    }

    /// The temporary file's path (for writers that open the file themselves, like plots).
    pub fn temp_path(&self) -> &Path {
        &self.temp
    }

    /// Rename the temporary file over the target.
    pub fn commit(mut self) -> Result<()> {
        std::fs::rename(&self.temp, &self.path).map_err(io_error(&self.path))?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// Refuse two outputs that name the same file: `flags` are `(flag, path)` in order; the later
/// of two equal paths is named in the error.
pub fn distinct_outputs(flags: &[(&'static str, &Path)]) -> Result<()> {
    let absolute = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    for (i, (flag, path)) in flags.iter().enumerate() {
        if let Some((first, _)) = flags[..i]
            .iter()
            .find(|(_, other)| absolute(other) == absolute(path))
        {
            return Err(SonineError::invalid(
                flag,
                format!("{} is also the file of --{first}", path.display()),
            ));
        }
    }
    Ok(())
}

/// Write `path` atomically with `write`.
pub fn write_file(path: &Path, write: impl FnOnce(std::fs::File) -> Result<()>) -> Result<()> {
    let out = OutputFile::prepare(path)?;
    write(out.file()?)?;
    out.commit()
}

/// Draw `path` atomically with `draw` (given the temporary path).
pub fn plot_file(path: &Path, draw: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let out = OutputFile::prepare(path)?;
    draw(out.temp_path())?;
    out.commit()
}

/// The error-against-time study of `tables/`: d = 3, cooling state, linear scheme, N = 6,
/// alpha = 0.5, Monte Carlo seed 1.
pub fn convergence_case() -> (Expansion, Restitution) {
    (
        Expansion::exact(
            &Dimension::integer(3).expect("3 is a valid dimension"),
            State::Cooling,
            Scheme::Linear,
            6,
        )
        .expect("6 is a valid order"),
        Restitution::parse("0.5").expect("0.5 is a valid alpha"),
    )
}

/// File stem of the error-against-time study in `tables/`.
pub const CONVERGENCE_STEM: &str = "convergence_d3_hcs_N6_alpha0.5";
/// The fold table in `tables/`.
pub const FOLD_FILE: &str = "folds.csv";
/// Orders of the fold table.
pub const FOLD_ORDERS: std::ops::RangeInclusive<usize> = 4..=24;

/// Dimensions of the fold table: 2 and 3.
pub fn fold_dims() -> Vec<Dimension> {
    [2, 3]
        .map(|d| Dimension::integer(d).expect("2 and 3 are valid dimensions"))
        .to_vec()
}

/// The figure of the tail basis's distribution in `tables/figures/`.
pub const TAIL_DISTRIBUTION_FIGURE: &str = "tail_distribution_d3_hcs_alpha0.svg";
/// The stability report in `tables/`.
pub const STABILITY_FILE: &str = "stability.csv";
/// Highest order of the truncation-order studies in `tables/`.
pub const ORDER_MAX: usize = 12;

/// The alphas of the truncation-order studies in `tables/`: `0:0.1:1`.
pub fn order_alphas() -> Vec<Restitution> {
    Restitution::parse_list("0:0.1:1").expect("the grid is valid")
}

/// The tail basis of `tables/beyond_*.csv`: degree [`crate::analysis::beyond::TAIL_ORDER`], default
/// tail scale.
pub fn beyond_tail(dim: &Dimension, state: State) -> Result<TailExpansion> {
    TailExpansion::new(dim, state, crate::analysis::beyond::TAIL_ORDER)
}

/// The order studies of `tables/` for `d`, `state`, both schemes, each (scheme, order, alpha)
/// solved once: orders 2..8 ([`TABLE_ORDERS`]) on [`table_alphas`] — the cumulant table — and
/// the same study on [`order_alphas`] extended to [`ORDER_MAX`] — the truncation-order study,
/// of which the comparison is a view.
pub fn table_studies(dim: &Dimension, state: State) -> Result<(OrderStudy, OrderStudy)> {
    let fine = OrderStudy::run(dim, state, &table_alphas(), *TABLE_ORDERS.end())?;
    let order = fine
        .restricted(&order_alphas(), *TABLE_ORDERS.end())?
        .extended(ORDER_MAX)?;
    Ok((fine, order))
}

/// File stem of a truncation-order study in `tables/`: `convergence_d{d}_{state}`.
pub fn order_stem(dim: &Dimension, state: State) -> String {
    format!("convergence_d{dim}_{}", state.name())
}

/// Compute and write every table into `dir` (and, with `plots`, the figures into
/// `dir/figures`); returns the paths written.
pub fn write_tables(dir: &Path, plots: bool) -> Result<Vec<String>> {
    std::fs::create_dir_all(dir).map_err(|source| SonineError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let mut written = Vec::new();
    let figures = dir.join("figures");
    std::fs::create_dir_all(&figures).map_err(|source| SonineError::Io {
        path: figures.display().to_string(),
        source,
    })?;
    // per (d, state) the cumulant table's study and the truncation-order study, the
    // comparison a view of the latter: each (scheme, order, alpha) solved once
    let mut comparisons = Vec::new();
    for (dim, state) in table_cases() {
        let (fine, study) = table_studies(&dim, state)?;
        let table = CumulantTable::from_study(&fine)?;
        let path = dir.join(CumulantTable::file_name(&dim, state));
        write_file(&path, |f| table.write(f))?;
        written.push(path);
        if plots {
            let svg = figures.join(CumulantTable::figure_name(&dim, state));
            plot_file(&svg, |p| table.plot(&dim, state, p))?;
            written.push(svg);
        }
        let stem = order_stem(&dim, state);
        let (csv, svg) = (
            dir.join(format!("{stem}.csv")),
            dir.join(format!("{stem}.svg")),
        );
        write_file(&csv, |f| study.write(f))?;
        plot_file(&svg, |p| study.plot(p))?;
        written.extend([csv, svg]);
        let beyond = Beyond::theory(&study, beyond_tail(&dim, state)?)?
            .with_dsmc(&crate::analysis::beyond::table_size())?;
        let stem = Beyond::stem(&dim, state);
        let (csv, svg) = (
            dir.join(format!("{stem}.csv")),
            figures.join(format!("{stem}.svg")),
        );
        write_file(&csv, |f| beyond.write(f))?;
        plot_file(&svg, |p| beyond.plot(p))?;
        written.extend([csv, svg]);
        comparisons.push((
            dim,
            state,
            study.restricted(&crate::analysis::compare::table_alphas(), ORDER_MAX)?,
        ));
    }
    let (expansion, alpha) = convergence_case();
    let settings = default_settings(expansion.truncation(), 1);
    let study = MethodStudy::run(&expansion, &alpha, &settings)?;
    let csv = dir.join(format!("{CONVERGENCE_STEM}.csv"));
    let summary = dir.join(format!("{CONVERGENCE_STEM}_summary.csv"));
    let svg = dir.join(format!("{CONVERGENCE_STEM}.svg"));
    write_file(&csv, |f| study.write(f))?;
    write_file(&summary, |f| study.write_summary(f))?;
    plot_file(&svg, |p| study.plot(p))?;
    written.extend([csv, summary, svg]);
    for (dim, state, study) in comparisons {
        let comparison = crate::analysis::compare::Comparison::from_study(
            study,
            &crate::analysis::compare::table_size(),
        )?;
        let path = dir.join(format!("compare_d{dim}_{}.csv", state.name()));
        write_file(&path, |f| comparison.write(f))?;
        written.push(path);
    }
    // the tail basis's f / phi far out, with a DSMC histogram (d = 3, HCS, alpha = 0)
    let (dim, alpha) = (
        Dimension::integer(3).expect("3 is a valid dimension"),
        Restitution::parse("0").expect("0 is a valid alpha"),
    );
    let tail = beyond_tail(&dim, State::Cooling)?;
    let profile =
        crate::analysis::distribution::Profile::tail(&tail, &tail.solve_at(&alpha)?, 12.0, 0.05)?;
    let svg = figures.join(TAIL_DISTRIBUTION_FIGURE);
    let dsmc = crate::analysis::distribution::histogram_run(&dim, State::Cooling, &alpha)?;
    plot_file(&svg, |p| profile.plot(p, Some(&dsmc)))?;
    written.push(svg);
    let path = dir.join(FOLD_FILE);
    let folds = crate::analysis::folds::fold_table(&fold_dims(), FOLD_ORDERS)?;
    write_file(&path, |f| crate::report::folds::write_fold_table(&folds, f))?;
    written.push(path);
    let path = dir.join(STABILITY_FILE);
    let rows = crate::analysis::stability::run(&crate::analysis::stability::default_cases())?;
    write_file(&path, |f| crate::report::stability::write(&rows, f))?;
    written.push(path);
    Ok(written.iter().map(|p| p.display().to_string()).collect())
}
