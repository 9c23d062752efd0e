//! The change of the solution with truncation order, per alpha and scheme.

use crate::error::{Result, SonineError};
use crate::expansion::equations::{Scheme, State};
#[cfg(feature = "report")]
use crate::numeric::format::{cell, plot_error};
use crate::params::{Dimension, Restitution};
use crate::solve::verdict::{Verdict, verdict};
use crate::solve::{Expansion, Solution};
#[cfg(feature = "report")]
use std::io::Write;

/// The change of the solution with truncation order, per alpha, in both schemes (exact
/// method), with a verdict per alpha and scheme on `a_2`.
#[derive(Clone, Debug)]
pub struct OrderStudy {
    /// Dimension.
    pub dim: Dimension,
    /// State.
    pub state: State,
    /// Alphas.
    pub alphas: Vec<Restitution>,
    /// Highest order.
    pub max_order: usize,
    /// `(scheme, order, one solution per alpha)`.
    pub rows: Vec<(Scheme, usize, Vec<Solution>)>,
}

/// Coefficients shown by the order study: `a_2 .. a_6`.
pub const STUDY_COEFFICIENTS: usize = 6;

impl OrderStudy {
    /// Solve at orders `2..=max_order` in both schemes at every alpha.
    pub fn run(
        dim: &Dimension,
        state: State,
        alphas: &[Restitution],
        max_order: usize,
    ) -> Result<Self> {
        OrderStudy {
            dim: dim.clone(),
            state,
            alphas: alphas.to_vec(),
            max_order: 1,
            rows: Vec::new(),
        }
        .extended(max_order)
    }

    /// The study extended to `max_order` at its alphas: only the orders above its own are
    /// solved (a study at or above `max_order` is returned as it is).
    pub fn extended(self, max_order: usize) -> Result<Self> {
        let mut old = self.rows.into_iter();
        let mut rows = Vec::new();
        for scheme in [Scheme::Linear, Scheme::Nonlinear] {
            for order in 2..=max_order.max(self.max_order) {
                if order <= self.max_order {
                    rows.push(old.next().expect("a study holds every (scheme, order)"));
                } else {
                    let expansion = Expansion::exact(&self.dim, self.state, scheme, order)?;
                    rows.push((scheme, order, expansion.solve(&self.alphas)?));
                }
            }
        }
        Ok(OrderStudy {
            max_order: max_order.max(self.max_order),
            rows,
            ..self
        })
    }

    /// The same study at `alphas` (each one of this study's) and orders up to `max_order`: a
    /// view, nothing is solved again.
    ///
    /// # Errors
    /// An alpha that is not one of the study's, or `max_order` above the study's.
    pub fn restricted(&self, alphas: &[Restitution], max_order: usize) -> Result<OrderStudy> {
        if max_order > self.max_order {
            return Err(SonineError::invalid(
                "order",
                format!(
                    "the study was solved up to order {}, not {max_order}",
                    self.max_order
                ),
            ));
        }
        let index = alphas
            .iter()
            .map(|a| {
                self.alphas.iter().position(|b| b == a).ok_or_else(|| {
                    SonineError::invalid("alpha", format!("{a} is not one of the study's alphas"))
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let rows = self
            .rows
            .iter()
            .filter(|(_, order, _)| *order <= max_order)
            .map(|(scheme, order, solutions)| {
                (
                    *scheme,
                    *order,
                    index.iter().map(|&i| solutions[i].clone()).collect(),
                )
            })
            .collect();
        Ok(OrderStudy {
            dim: self.dim.clone(),
            state: self.state,
            alphas: alphas.to_vec(),
            max_order,
            rows,
        })
    }

    /// The solutions of `scheme` at `order`, one per alpha (`None` above the study's order).
    pub fn solutions(&self, scheme: Scheme, order: usize) -> Option<&[Solution]> {
        self.rows
            .iter()
            .find(|(s, o, _)| *s == scheme && *o == order)
            .map(|(_, _, solutions)| solutions.as_slice())
    }

    /// `(order, a_2)` of the converged rows of `scheme` at alpha number `index`.
    pub fn a2_sequence(&self, scheme: Scheme, index: usize) -> (Vec<usize>, Vec<f64>) {
        self.rows
            .iter()
            .filter(|(s, _, _)| *s == scheme)
            .filter_map(|(_, order, sols)| {
                sols[index].coefficients.as_ref().map(|a| (*order, a[0]))
            })
            .unzip()
    }

    /// The verdict on `a_2` for `scheme` at alpha number `index`.
    pub fn verdict(&self, scheme: Scheme, index: usize) -> Verdict {
        let (orders, values) = self.a2_sequence(scheme, index);
        verdict(&orders, &values)
    }

    /// CSV, one row per (scheme, alpha, order): `a_2 .. a_6` (empty above the order), the
    /// derived `gamma_ratio`, `omega_ratio`, `temperature_ratio` (heated), `tail_A`, the differences from the previous order of the same scheme (a coefficient
    /// absent there counts as 0), and the verdict on `a_2` for that (scheme, alpha).
    #[cfg(feature = "report")]
    pub fn write<W: Write>(&self, out: W) -> Result<()> {
        let mut w = csv::Writer::from_writer(out);
        let ps: Vec<usize> = (2..=STUDY_COEFFICIENTS.min(self.max_order)).collect();
        let mut header: Vec<String> = [
            "dim",
            "state",
            "scheme",
            "alpha",
            "order",
            "converged",
            "status",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        header.extend(ps.iter().map(|p| format!("a{p}")));
        header.extend(
            ["gamma_ratio", "omega_ratio", "temperature_ratio", "tail_A"].map(String::from),
        );
        header.extend(ps.iter().map(|p| format!("delta_a{p}")));
        header.push("delta_gamma_ratio".into());
        header.extend(["verdict", "best_order", "a2_estimate", "a2_error"].map(String::from));
        w.write_record(&header)?;
        let value =
            |s: &Solution, p: usize| s.coefficients.as_ref().and_then(|a| a.get(p - 2).copied());
        for scheme in [Scheme::Linear, Scheme::Nonlinear] {
            for (index, alpha) in self.alphas.iter().enumerate() {
                let v = self.verdict(scheme, index);
                let mut previous: Option<&Solution> = None;
                for (_, order, sols) in self.rows.iter().filter(|(s, _, _)| *s == scheme) {
                    let s = &sols[index];
                    let mut record = vec![
                        self.dim.to_string(),
                        self.state.to_string(),
                        scheme.to_string(),
                        alpha.to_string(),
                        order.to_string(),
                        s.converged().to_string(),
                        s.status.label(),
                    ];
                    record.extend(ps.iter().map(|&p| cell(value(s, p))));
                    let d = s.derived.as_ref();
                    record.push(cell(d.map(|d| d.gamma_ratio)));
                    record.push(cell(d.map(|d| d.omega_ratio)));
                    record.push(cell(d.and_then(|d| d.temperature_ratio)));
                    record.push(cell(d.and_then(|d| d.tail_coefficient)));
                    let before = previous.filter(|p| p.converged());
                    let delta = |now: Option<f64>, then: Option<f64>| match (now, before) {
                        (Some(x), Some(_)) => Some(x - then.unwrap_or(0.0)),
                        _ => None,
                    };
                    record.extend(
                        ps.iter()
                            .map(|&p| cell(delta(value(s, p), before.and_then(|b| value(b, p))))),
                    );
                    record.push(cell(delta(
                        s.gamma_ratio(),
                        before.and_then(|b| b.gamma_ratio()),
                    )));
                    record.extend(v.cells());
                    w.write_record(record)?;
                    previous = Some(s);
                }
            }
        }
        w.flush().map_err(|source| SonineError::Io {
            path: "<convergence>".into(),
            source,
        })
    }

    /// SVG: `a_2` against `N`, one curve per alpha, linear and nonlinear side by side (the
    /// vertical range is that of the values with `|a_2| <= 1`; wilder ones run off the chart).
    #[cfg(feature = "report")]
    pub fn plot(&self, path: &std::path::Path) -> Result<()> {
        use plotters::prelude::*;
        let io = plot_error(path);
        let root = SVGBackend::new(path, (1200, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| io(e.to_string()))?;
        let panels = root.split_evenly((1, 2));
        let all: Vec<f64> = [Scheme::Linear, Scheme::Nonlinear]
            .iter()
            .flat_map(|s| (0..self.alphas.len()).flat_map(move |i| self.a2_sequence(*s, i).1))
            .collect();
        // values beyond |a_2| = 1 (wild high-order truncations) run off the chart
        let (lo, hi) = all
            .iter()
            .filter(|v| v.abs() <= 1.0)
            .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
        let pad = 0.05 * (hi - lo).max(1e-6);
        // the orders take the left 3/4 of the axis; the legend sits in the empty right quarter,
        // clear of the high orders where the sequences part
        let last = self.max_order as f64 + 0.5;
        let room = (last - 1.5) / 3.0;
        for (panel, scheme) in panels.iter().zip([Scheme::Linear, Scheme::Nonlinear]) {
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!(
                        "d = {}, {}, {} scheme: a_2 against N",
                        self.dim, self.state, scheme
                    ),
                    ("sans-serif", 18),
                )
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(1.5f64..last + room, (lo - pad)..(hi + pad))
                .map_err(|e| io(e.to_string()))?;
            chart
                .configure_mesh()
                .x_desc("truncation order N")
                .y_desc("a_2")
                .x_label_formatter(&|x| {
                    if *x < last {
                        format!("{x:.0}")
                    } else {
                        String::new()
                    }
                })
                .draw()
                .map_err(|e| io(e.to_string()))?;
            for (i, alpha) in self.alphas.iter().enumerate() {
                let (orders, values) = self.a2_sequence(scheme, i);
                let color = Palette99::pick(i).to_rgba();
                let data: Vec<(f64, f64)> = orders.iter().map(|o| *o as f64).zip(values).collect();
                chart
                    .draw_series(LineSeries::new(data.clone(), color.stroke_width(2)))
                    .map_err(|e| io(e.to_string()))?
                    .label(format!("alpha = {alpha}"))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                    });
                chart
                    .draw_series(data.into_iter().map(|p| Circle::new(p, 3, color.filled())))
                    .map_err(|e| io(e.to_string()))?;
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(|e| io(e.to_string()))?;
        }
        root.present().map_err(|e| io(e.to_string()))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::Status;

    type Rows = Vec<(
        Scheme,
        usize,
        Vec<(Option<Vec<f64>>, Option<Vec<f64>>, Status)>,
    )>;
    /// Every row's scheme, order, and per alpha its coefficients (bit for bit), error bars
    /// and status.
    fn rows(study: &OrderStudy) -> Rows {
        study
            .rows
            .iter()
            .map(|(scheme, order, solutions)| {
                let cells = solutions
                    .iter()
                    .map(|s| (s.coefficients.clone(), s.errors.clone(), s.status.clone()))
                    .collect();
                (*scheme, *order, cells)
            })
            .collect()
    }

    /// A study restricted to some of its alphas and extended to higher orders is the study
    /// solved directly there (d = 3 cooling: the nonlinear branch at 0.2 and 0.7 does not
    /// depend on the other alphas solved with it); a view asks only for what the study holds.
    #[test]
    fn restricted_and_extended_studies_are_the_direct_ones() {
        let dim = Dimension::integer(3).unwrap();
        let alphas = Restitution::parse_list("0:0.1:1").unwrap();
        let some = Restitution::parse_list("0.2,0.7").unwrap();
        let fine = OrderStudy::run(&dim, State::Cooling, &alphas, 4).unwrap();
        let view = fine.restricted(&some, 4).unwrap().extended(6).unwrap();
        assert_eq!(
            rows(&view),
            rows(&OrderStudy::run(&dim, State::Cooling, &some, 6).unwrap())
        );
        assert_eq!(view.solutions(Scheme::Nonlinear, 6).unwrap().len(), 2);
        assert!(view.solutions(Scheme::Nonlinear, 7).is_none());
        assert!(fine.restricted(&some, 5).is_err());
        assert!(
            fine.restricted(&Restitution::parse_list("0.25").unwrap(), 4)
                .is_err()
        );
    }
}
