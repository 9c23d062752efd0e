//! Beyond the Sonine series, measured: per alpha the DSMC `a_2, a_3`, the paper's `a_2`, the
//! best Sonine estimate with its verdict, and the tail-adapted basis ([`crate::tail`]) with
//! its verdict in the degree `K`; `tables/beyond_d{d}_{state}.csv` and its figure.

use crate::analysis::compare::DsmcSize;
use crate::analysis::convergence::OrderStudy;
use crate::dsmc::{DsmcResult, Estimate};
use crate::error::Result;
#[cfg(feature = "report")]
use crate::error::SonineError;
use crate::expansion::equations::{Scheme, State};
#[cfg(feature = "report")]
use crate::numeric::format::{cell, format_float, plot_error};
use crate::params::{Dimension, Restitution, to_f64};
use crate::solve::verdict::Verdict;
use crate::tail::{TailExpansion, TailSolution};
#[cfg(feature = "report")]
use std::io::Write;

/// Highest Sonine order of the verdict.
pub const SONINE_ORDER: usize = 12;

/// The tail-basis degree of the tables.
pub const TAIL_ORDER: usize = 20;

/// The acceptance rule of the tail basis against DSMC: `|a_2 - a_2^DSMC| <=
/// max(0.005 |a_2^DSMC|, 3 sigma)` and `|a_3 - a_3^DSMC| <= max(0.01 |a_3^DSMC|, 3 sigma)`.
pub fn agrees(tail: &[f64], dsmc: &[Estimate]) -> bool {
    let within = |x: f64, e: &Estimate, rel: f64| {
        (x - e.value).abs() <= (rel * e.value.abs()).max(3.0 * e.error)
    };
    within(tail[0], &dsmc[0], 0.005) && within(tail[1], &dsmc[1], 0.01)
}

/// The theory side of one row (everything but the DSMC).
#[derive(Clone, Debug)]
pub struct TheoryRow {
    /// Coefficient of restitution.
    pub alpha: Restitution,
    /// The paper's `a_2` (`eq:a2`, `eq:a2h`).
    pub paper_a2: f64,
    /// The verdict on the nonlinear Sonine `a_2` over orders `2..=12`.
    pub sonine: Verdict,
    /// The Sonine `a_3` at the verdict's order.
    pub sonine_a3: Option<f64>,
    /// The tail basis.
    pub tail: TailSolution,
}

/// The comparison at a list of alphas.
#[derive(Clone, Debug)]
pub struct Beyond {
    /// Dimension.
    pub dim: Dimension,
    /// State.
    pub state: State,
    /// The tail problem.
    pub tail: TailExpansion,
    /// Theory, per alpha.
    pub rows: Vec<TheoryRow>,
    /// DSMC per alpha (empty when not run).
    pub dsmc: Vec<DsmcResult>,
}

impl Beyond {
    /// The theory columns at the alphas of `study` (the Sonine truncation-order study, orders
    /// up to [`SONINE_ORDER`]) with the tail basis `tail`.
    pub fn theory(study: &OrderStudy, tail: TailExpansion) -> Result<Self> {
        let (dim, state) = (&study.dim, study.state);
        let rows = study
            .alphas
            .iter()
            .enumerate()
            .map(|(i, alpha)| {
                let sonine = study.verdict(Scheme::Nonlinear, i);
                let sonine_a3 = sonine.best_order.and_then(|n| {
                    study
                        .rows
                        .iter()
                        .find(|(s, o, _)| *s == Scheme::Nonlinear && *o == n)
                        .and_then(|(_, _, sols)| sols[i].coefficients.as_ref())
                        .and_then(|a| a.get(1).copied())
                });
                Ok(TheoryRow {
                    alpha: alpha.clone(),
                    paper_a2: to_f64(&crate::expansion::closed_forms::a2(state, dim, alpha)),
                    sonine,
                    sonine_a3,
                    tail: tail.solve_at(alpha)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Beyond {
            dim: dim.clone(),
            state,
            tail,
            rows,
            dsmc: Vec::new(),
        })
    }

    /// Add DSMC runs of `size` at every alpha.
    pub fn with_dsmc(mut self, size: &DsmcSize) -> Result<Self> {
        self.dsmc = self
            .rows
            .iter()
            .map(|row| size.setup(&self.dim, self.state, &row.alpha).run())
            .collect::<Result<Vec<_>>>()?;
        Ok(self)
    }

    /// Column names.
    pub fn header(&self) -> Vec<String> {
        [
            "alpha",
            "dsmc_a2",
            "dsmc_a2_err",
            "dsmc_a3",
            "dsmc_a3_err",
            "a2_paper",
            "sonine_verdict",
            "sonine_order",
            "sonine_a2",
            "sonine_a2_err",
            "sonine_a3",
            "tail_scale",
            "tail_A",
            "tail_order",
            "tail_verdict",
            "tail_a2",
            "tail_a2_err",
            "tail_a3",
            "tail_a3_err",
            "tail_agrees_with_dsmc",
        ]
        .map(String::from)
        .to_vec()
    }

    /// CSV, one row per alpha (DSMC cells empty when not run).
    #[cfg(feature = "report")]
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(self.header())?;
        for (i, row) in self.rows.iter().enumerate() {
            let dsmc = self.dsmc.get(i);
            let est = |k: usize| dsmc.map(|d| d.a[k]);
            let tail = row.tail.coefficients();
            let errors = row.tail.errors();
            let [verdict, order, a2, a2_err] = row.sonine.cells();
            let mut record = vec![row.alpha.to_string()];
            for k in 0..2 {
                record.push(cell(est(k).map(|e| e.value)));
                record.push(cell(est(k).map(|e| e.error)));
            }
            record.extend([format_float(row.paper_a2), verdict, order, a2, a2_err]);
            record.push(cell(row.sonine_a3));
            record.push(cell(row.tail.tail_scale));
            record.push(cell(self.tail.tail_coefficient(&row.tail)));
            record.push(row.tail.order.to_string());
            record.push(row.tail.verdicts[0].kind.label().to_string());
            for k in 0..2 {
                record.push(cell(tail.map(|a| a[k])));
                record.push(cell(errors.as_ref().map(|e| e[k])));
            }
            record.push(match (tail, dsmc) {
                (Some(t), Some(d)) => agrees(t, &d.a).to_string(),
                _ => String::new(),
            });
            w.write_record(record)?;
        }
        w.flush().map_err(|source| SonineError::Io {
            path: "<beyond>".into(),
            source,
        })
    }

    /// File stem in `tables/`: `beyond_d{d}_{state}`.
    pub fn stem(dim: &Dimension, state: State) -> String {
        format!("beyond_d{dim}_{}", state.name())
    }

    /// SVG: `a_2(alpha)` and `a_3(alpha)`: the tail basis and the paper as curves, the best
    /// Sonine estimate as open circles, DSMC as points with error bars.
    #[cfg(feature = "report")]
    pub fn plot(&self, path: &std::path::Path) -> Result<()> {
        use plotters::prelude::*;
        let io = plot_error(path);
        let root = SVGBackend::new(path, (1200, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| io(e.to_string()))?;
        let panels = root.split_evenly((1, 2));
        for (k, panel) in panels.iter().enumerate() {
            let tail: Vec<(f64, f64)> = self
                .rows
                .iter()
                .filter_map(|r| r.tail.coefficients().map(|a| (r.alpha.to_f64(), a[k])))
                .collect();
            let sonine: Vec<(f64, f64)> = self
                .rows
                .iter()
                .filter_map(|r| {
                    let v = if k == 0 {
                        r.sonine.estimate
                    } else {
                        r.sonine_a3
                    };
                    v.map(|v| (r.alpha.to_f64(), v))
                })
                .collect();
            let paper: Vec<(f64, f64)> = if k == 0 {
                self.rows
                    .iter()
                    .map(|r| (r.alpha.to_f64(), r.paper_a2))
                    .collect()
            } else {
                Vec::new()
            };
            let dsmc: Vec<(f64, Estimate)> = self
                .rows
                .iter()
                .zip(&self.dsmc)
                .map(|(r, d)| (r.alpha.to_f64(), d.a[k]))
                .collect();
            let values = tail
                .iter()
                .chain(&paper)
                .map(|p| p.1)
                .chain(dsmc.iter().map(|p| p.1.value))
                .chain(sonine.iter().map(|p| p.1));
            let (lo, hi) = values.fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
            let pad = 0.08 * (hi - lo).max(1e-6);
            let name = if k == 0 { "a_2" } else { "a_3" };
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!("d = {}, {}: {name} against alpha", self.dim, self.state),
                    ("sans-serif", 18),
                )
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0f64..1.0, (lo - pad)..(hi + pad))
                .map_err(|e| io(e.to_string()))?;
            chart
                .configure_mesh()
                .x_desc("coefficient of restitution alpha")
                .y_desc(name)
                .draw()
                .map_err(|e| io(e.to_string()))?;
            let red = RGBColor(200, 30, 30);
            chart
                .draw_series(LineSeries::new(tail, red.stroke_width(2)))
                .map_err(|e| io(e.to_string()))?
                .label(format!("tail basis, K = {}", self.tail.order()))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], red.stroke_width(2))
                });
            if !paper.is_empty() {
                chart
                    .draw_series(LineSeries::new(paper, BLACK.stroke_width(1)))
                    .map_err(|e| io(e.to_string()))?
                    .label("paper, eq:a2 / eq:a2h")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
            }
            let blue = RGBColor(30, 90, 220);
            chart
                .draw_series(
                    sonine
                        .iter()
                        .map(|p| Circle::new(*p, 4, blue.stroke_width(1))),
                )
                .map_err(|e| io(e.to_string()))?
                .label("best Sonine (nonlinear, N <= 12)")
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, blue.stroke_width(1)));
            let green = RGBColor(20, 140, 60);
            chart
                .draw_series(dsmc.iter().map(|(a, e)| {
                    ErrorBar::new_vertical(
                        *a,
                        e.value - e.error,
                        e.value,
                        e.value + e.error,
                        green.filled(),
                        6,
                    )
                }))
                .map_err(|e| io(e.to_string()))?
                .label("DSMC (±1 sigma)")
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, green.filled()));
            chart
                .draw_series(
                    dsmc.iter()
                        .map(|(a, e)| Circle::new((*a, e.value), 3, green.filled())),
                )
                .map_err(|e| io(e.to_string()))?;
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(if k == 0 {
                    SeriesLabelPosition::UpperRight
                } else {
                    SeriesLabelPosition::LowerRight
                })
                .draw()
                .map_err(|e| io(e.to_string()))?;
        }
        root.present().map_err(|e| io(e.to_string()))?;
        Ok(())
    }
}

/// The DSMC size of `tables/beyond_*.csv`: 2 replicas × 200 000 particles × 300 collisions per
/// particle after 50 of relaxation (1.4e8 collisions per alpha).
pub fn table_size() -> DsmcSize {
    DsmcSize {
        particles: 200_000,
        collisions_per_particle: 300,
        relaxation: 50,
        replicas: 2,
        seed: 1,
    }
}
