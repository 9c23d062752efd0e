//! CSV rows and the order plot of the tail-adapted basis.

use crate::error::Result;
use crate::expansion::derived::temperature_ratio;
use crate::expansion::equations::State;
use crate::numeric::float::format::format_float;
use crate::report::cell;
use crate::report::flush;
use crate::report::legend;
use crate::report::plot_error;
use crate::tail::{TAIL_SONINE, TailExpansion, TailSolution};
use std::io::Write;

fn sonine_names(suffix: &str) -> Vec<String> {
    (2..=TAIL_SONINE).map(|k| format!("a{k}{suffix}")).collect()
}

/// The header of `sonine solve --basis tail`.
pub fn solution_header() -> Vec<String> {
    let mut header: Vec<String> = [
        "dim",
        "state",
        "basis",
        "order",
        "tail_scale",
        "alpha",
        "converged",
        "status",
        "iterations",
        "residual",
        "digits",
    ]
    .map(String::from)
    .to_vec();
    header.extend(sonine_names(""));
    header.extend(["gamma_ratio", "temperature_ratio", "tail_A"].map(String::from));
    header.extend(sonine_names("_err"));
    header
}

/// One row of `sonine solve --basis tail`: the Sonine coefficients of the computed `f` at the
/// degree asked for, their error bars from the convergence in `K`, derived quantities.
pub fn solution_record(expansion: &TailExpansion, s: &TailSolution) -> Vec<String> {
    let last = s.last();
    let mut record = vec![
        expansion.dim().to_string(),
        expansion.state().name().to_string(),
        "tail".to_string(),
        s.order.to_string(),
        cell(s.tail_scale),
        s.alpha.to_string(),
        s.converged().to_string(),
        s.status.label(),
        last.map(|o| o.iterations.to_string()).unwrap_or_default(),
        cell(last.map(|o| o.residual)),
        s.digits().map(|d| format!("{d:.1}")).unwrap_or_default(),
    ];
    let values = |v: Option<&[f64]>| -> Vec<String> {
        match v {
            Some(a) => a.iter().map(|x| format_float(*x)).collect(),
            None => vec![String::new(); TAIL_SONINE - 1],
        }
    };
    record.extend(values(s.coefficients()));
    let gamma = s.gamma_ratio();
    record.push(cell(gamma));
    record.push(cell(
        gamma
            .filter(|_| expansion.state() == State::Heated)
            .map(temperature_ratio),
    ));
    record.push(cell(expansion.tail_coefficient(s)));
    record.extend(values(s.errors().as_deref()));
    record
}

/// Write the rows of `sonine solve --basis tail`.
pub fn write_solutions<W: Write>(
    out: W,
    expansion: &TailExpansion,
    solutions: &[TailSolution],
) -> Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record(solution_header())?;
    for s in solutions {
        w.write_record(solution_record(expansion, s))?;
    }
    flush(w, "<stdout>")
}

/// `sonine convergence --over order --basis tail`: one row per (alpha, degree `K`) with
/// `a_2 .. a_6`, `gamma_ratio`, the change from the previous degree of the same parity, and
/// the verdict in `K` on `a_2` for that alpha.
pub fn write_orders<W: Write>(
    out: W,
    expansion: &TailExpansion,
    solutions: &[TailSolution],
) -> Result<()> {
    let mut w = csv::Writer::from_writer(out);
    let mut header: Vec<String> = [
        "dim",
        "state",
        "basis",
        "tail_scale",
        "alpha",
        "order",
        "iterations",
        "residual",
    ]
    .map(String::from)
    .to_vec();
    header.extend(sonine_names(""));
    header.push("gamma_ratio".into());
    header.extend(sonine_names("").iter().map(|n| format!("delta_{n}")));
    header.extend(["verdict", "best_order", "a2_estimate", "a2_error"].map(String::from));
    w.write_record(&header)?;
    for s in solutions {
        let v = s.verdicts[0].cells();
        for (i, o) in s.orders.iter().enumerate() {
            let mut record = vec![
                expansion.dim().to_string(),
                expansion.state().name().to_string(),
                "tail".to_string(),
                cell(s.tail_scale),
                s.alpha.to_string(),
                o.order.to_string(),
                o.iterations.to_string(),
                format_float(o.residual),
            ];
            record.extend(o.sonine.iter().map(|x| format_float(*x)));
            record.push(format_float(o.gamma_ratio));
            let before = i.checked_sub(2).map(|j| &s.orders[j]);
            record.extend(
                (0..TAIL_SONINE - 1).map(|k| cell(before.map(|b| o.sonine[k] - b.sonine[k]))),
            );
            record.extend(v.iter().cloned());
            w.write_record(record)?;
        }
    }
    flush(w, "<convergence>")
}

/// SVG: `a_2` against the degree `K` (even and odd degrees as two marker rows), one curve per
/// alpha, each relative to its value at the highest degree (so that every alpha shows on one
/// axis: `a_2(K) / a_2(K_max) - 1`, clipped to ±5 %).
pub fn plot_orders(path: &std::path::Path, solutions: &[TailSolution]) -> Result<()> {
    use plotters::prelude::*;
    let io = plot_error(path);
    let root = SVGBackend::new(path, (900, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| io(e.to_string()))?;
    let k_max = solutions.iter().map(|s| s.order).max().unwrap_or(2) as f64;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "tail basis: a_2(K) / a_2(K_max) - 1 against the degree K",
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(1.5f64..k_max + 0.5, -0.05f64..0.05f64)
        .map_err(|e| io(e.to_string()))?;
    chart
        .configure_mesh()
        .x_desc("degree K")
        .y_desc("relative change of a_2")
        .draw()
        .map_err(|e| io(e.to_string()))?;
    for (i, s) in solutions.iter().enumerate() {
        let Some(reference) = s.coefficients().map(|a| a[0]) else {
            continue;
        };
        if reference == 0.0 {
            continue;
        }
        let color = Palette99::pick(i).to_rgba();
        let points: Vec<(f64, f64)> = s
            .orders
            .iter()
            .filter(|o| o.order % 2 == s.order % 2)
            .map(|o| {
                (
                    o.order as f64,
                    (o.sonine[0] / reference - 1.0).clamp(-0.05, 0.05),
                )
            })
            .collect();
        chart
            .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))
            .map_err(|e| io(e.to_string()))?
            .label(format!("alpha = {}", s.alpha))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        chart
            .draw_series(points.iter().map(|p| Circle::new(*p, 3, color.filled())))
            .map_err(|e| io(e.to_string()))?;
    }
    legend(&mut chart, SeriesLabelPosition::LowerRight, 0.8).map_err(&io)?;
    root.present().map_err(|e| io(e.to_string()))?;
    Ok(())
}
