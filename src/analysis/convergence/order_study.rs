//! The change of the solution with truncation order, per alpha and scheme.

use crate::error::{Result, SonineError};
use crate::expansion::equations::{Scheme, State};
use crate::params::{Dimension, Restitution};
use crate::solve::assessment::verdict::{Verdict, verdict};
use crate::solve::{Expansion, Solution};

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
                    let expansion = Expansion::double(&self.dim, self.state, scheme, order)?;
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
