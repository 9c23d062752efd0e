//! The stability report: stiff and extreme cases, each solved in `f64` and in double-double,
//! with the condition number of the Newton Jacobian, the residual, the estimated digits and the
//! measured difference between the two precisions.

use crate::error::Result;
use crate::expansion::collision::CollisionTensor;
use crate::expansion::equations::{MomentEquations, Scheme, State};
use crate::params::{Dimension, Restitution};
use crate::solve::{Expansion, Precision, Solution, relative_difference};
use faer::Mat;
use std::time::Instant;

/// One case of the report.
#[derive(Clone, Debug)]
pub struct StabilityCase {
    /// Short name.
    pub name: &'static str,
    /// What is solved (precision ignored: both are run).
    pub expansion: Expansion,
    /// Alpha.
    pub alpha: Restitution,
}

/// One row of the report.
#[derive(Clone, Debug)]
pub struct StabilityRow {
    /// The case.
    pub case: StabilityCase,
    /// The `f64` solution.
    pub double: Solution,
    /// The double-double solution.
    pub double_double: Solution,
    /// 2-norm condition number of the Jacobian at the `f64` solution.
    pub condition: Option<f64>,
    /// `|a_f64 - a_dd| / |a_dd|`.
    pub difference: Option<f64>,
    /// Wall time of the `f64` build and solve, seconds.
    pub seconds: f64,
}

fn case(
    name: &'static str,
    d: &str,
    state: State,
    scheme: Scheme,
    order: usize,
    alpha: RationalText,
) -> StabilityCase {
    StabilityCase {
        name,
        expansion: Expansion::double(
            &Dimension::parse(d).expect("case dimension"),
            state,
            scheme,
            order,
        )
        .expect("case order"),
        alpha: Restitution::parse(alpha).expect("case alpha"),
    }
}

type RationalText = &'static str;

/// The cases of `tables/stability.csv`.
pub fn default_cases() -> Vec<StabilityCase> {
    use Scheme::{Linear, Nonlinear};
    use State::{Cooling, Heated};
    vec![
        case("alpha=0", "3", Cooling, Nonlinear, 4, "0"),
        case("alpha=0", "3", Heated, Nonlinear, 8, "0"),
        case(
            "alpha=1-1e-12",
            "3",
            Cooling,
            Nonlinear,
            6,
            "999999999999/1000000000000",
        ),
        case(
            "alpha=1-1e-12",
            "3",
            Heated,
            Linear,
            8,
            "999999999999/1000000000000",
        ),
        case("hard rods d=1", "1", Cooling, Nonlinear, 4, "0.5"),
        case("hard rods d=1", "1", Heated, Linear, 4, "0.5"),
        case("large d=20", "20", Cooling, Nonlinear, 6, "0.5"),
        case("large d=20", "20", Heated, Nonlinear, 6, "0"),
        case("high order", "3", Heated, Nonlinear, 20, "0.5"),
        case("high order", "3", Cooling, Nonlinear, 12, "0.5"),
        case("high order", "2", Cooling, Linear, 20, "0.5"),
        case("lost branch", "3", Cooling, Nonlinear, 8, "0.1"),
    ]
}

fn condition(
    tensor: &CollisionTensor,
    e: &Expansion,
    alpha: &Restitution,
    s: &Solution,
) -> Result<Option<f64>> {
    let Some(x) = &s.coefficients else {
        return Ok(None);
    };
    let eq = MomentEquations::<f64>::from_tensor(tensor, e.state(), e.scheme(), alpha)?;
    let j = eq.jacobian(x);
    let n = j.len();
    let sv = Mat::from_fn(n, n, |a, b| j[a][b])
        .singular_values()
        .map_err(|_| crate::error::SolveError::SvdNotConverged {
            alpha: alpha.to_f64(),
            size: n,
        })?;
    let (max, min) = sv.iter().fold((0.0f64, f64::INFINITY), |(hi, lo), v| {
        (hi.max(*v), lo.min(*v))
    });
    Ok(Some(max / min))
}

impl StabilityRow {
    /// Solve one case in both precisions.
    pub fn run(case: &StabilityCase) -> Result<Self> {
        let alphas = std::slice::from_ref(&case.alpha);
        let start = Instant::now();
        let tensor = CollisionTensor::build(
            case.expansion.dim(),
            case.expansion.truncation(),
            case.expansion.scheme().scope(),
        );
        let double = case.expansion.solve_with(&tensor, alphas)?.remove(0);
        let seconds = start.elapsed().as_secs_f64();
        let refined = case
            .expansion
            .clone()
            .with_precision(Precision::DoubleDouble)?;
        let double_double = refined.solve_with(&tensor, alphas)?.remove(0);
        let difference = match (&double.coefficients, &double_double.coefficients) {
            (Some(x), Some(y)) => Some(relative_difference(x, y)),
            _ => None,
        };
        Ok(StabilityRow {
            condition: condition(&tensor, &case.expansion, &case.alpha, &double)?,
            case: case.clone(),
            double,
            double_double,
            difference,
            seconds,
        })
    }
}

/// Run every case.
pub fn run(cases: &[StabilityCase]) -> Result<Vec<StabilityRow>> {
    cases.iter().map(StabilityRow::run).collect()
}
