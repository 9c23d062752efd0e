//! The rows of `sonine solve`: one CSV record per solved alpha, with its provenance.

use crate::error::Result;
use crate::numeric::float::format::{covering_error, format_float};
use crate::report::cell;
use crate::report::flush;
use crate::solve::{Expansion, Solution};
use std::io::Write;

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
    // each bar covers its coefficient's printed text, not only its f64
    record.extend(cells(&solution.errors.as_ref().map(|errors| {
        errors
            .iter()
            .zip(solution.coefficients.iter().flatten())
            .map(|(e, a)| covering_error(*a, *e))
            .collect()
    })));
    record
}

/// The table of `sonine solve` written a row at a time (the header at once), each row flushed:
/// for rows printed as they are solved.
pub struct SolutionWriter<W: Write> {
    writer: csv::Writer<W>,
    expansion: Expansion,
}

impl<W: Write> SolutionWriter<W> {
    /// Write the header of `expansion`'s table.
    ///
    /// # Errors
    /// The writer's.
    pub fn new(out: W, expansion: &Expansion) -> Result<Self> {
        let mut writer = csv::Writer::from_writer(out);
        writer.write_record(solution_header(expansion))?;
        writer
            .flush()
            .map_err(|e| crate::error::SonineError::io("<stdout>", e))?;
        Ok(SolutionWriter {
            writer,
            expansion: expansion.clone(),
        })
    }

    /// Write one row and flush it.
    ///
    /// # Errors
    /// The writer's.
    pub fn write(&mut self, solution: &Solution) -> Result<()> {
        self.writer
            .write_record(solution_record(&self.expansion, solution))?;
        self.writer
            .flush()
            .map_err(|e| crate::error::SonineError::io("<stdout>", e))
    }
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
    flush(writer, "<stdout>")
}
