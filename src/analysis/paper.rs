//! The numbers the paper states, reproduced by `sonine` (the closed forms themselves:
//! [`crate::expansion::closed_forms`]).

use crate::analysis::convergence::OrderStudy;
use crate::error::{Result, SolveError};
use crate::expansion::closed_forms::{a2, a2_goldshtein_shapiro};
use crate::expansion::collision::CollisionTensor;
use crate::expansion::derived::HeatedSystem;
use crate::expansion::equations::{Scheme, State};
use crate::params::{Dimension, Restitution, to_f64};
use crate::solve::Expansion;
use crate::solve::assessment::verdict::VerdictKind;

/// One number the paper states, reproduced.
#[derive(Clone, Debug)]
pub struct PaperLine {
    /// What it is.
    pub quantity: String,
    /// The paper's value, as printed.
    pub paper: String,
    /// `sonine`'s value at the paper's order (linear, N = 2, Maxwellian where the paper uses it).
    pub at_paper_order: f64,
    /// `at_paper_order` rounded as the paper prints it.
    pub rounded: String,
    /// Whether `rounded` reproduces the paper's printed value.
    pub matches: bool,
    /// The value with the best truncation (see `best_how`), if any.
    pub best: Option<f64>,
    /// How `best` was obtained.
    pub best_how: String,
    /// Disagreements between the paper's text and its formulas, or other remarks.
    pub note: String,
}

/// Whether the paper's printed `text` is reproduced: one of its numbers equals `rounded`, or it
/// states a bound (`< X`, or `<~ X` within 5%) that `value` satisfies.
fn printed_match(text: &str, rounded: &str, value: f64) -> bool {
    let words: Vec<&str> = text.split_whitespace().collect();
    words.contains(&rounded)
        || words.windows(2).any(|w| match (w[0], w[1].parse::<f64>()) {
            ("<", Ok(bound)) => value.abs() < bound,
            ("<~", Ok(bound)) => value.abs() <= 1.05 * bound,
            _ => false,
        })
}

impl PaperLine {
    /// The line of `quantity`: the paper's printed text, `sonine`'s value at the paper's order
    /// (printed by `digits` as the paper prints it), and the best truncation's value.
    fn new(
        quantity: &str,
        paper: &str,
        value: f64,
        digits: &dyn Fn(f64) -> String,
        best: Option<f64>,
        how: &str,
        note: &str,
    ) -> Self {
        let rounded = digits(value);
        PaperLine {
            quantity: quantity.into(),
            paper: paper.into(),
            at_paper_order: value,
            matches: printed_match(paper, &rounded, value),
            rounded,
            best,
            best_how: how.into(),
            note: note.into(),
        }
    }
}

/// The paper's stated numbers, section by section: where `a_2` vanishes, the cooling state's
/// `a_2`, the heated state's, the first-order cooling rate and the comparison with Peng and
/// Ohta's simulations.
pub fn report() -> Result<Vec<PaperLine>> {
    let mut lines = vec![zero_of_a2()?];
    lines.extend(cooling_a2()?);
    lines.extend(heated_a2()?);
    lines.push(cooling_rate()?);
    lines.extend(peng_ohta()?);
    Ok(lines)
}

/// `x` printed with `n` decimals.
fn fixed(n: usize) -> impl Fn(f64) -> String {
    move |x: f64| format!("{x:.n$}")
}

/// The paper's closed form `a_2` (linear, N = 2) at `a`.
fn exact_a2(state: State, dim: &Dimension, a: &str) -> Result<f64> {
    Ok(to_f64(&a2(state, dim, &Restitution::parse(a)?)))
}

/// The best estimate from the truncation-order verdict (nonlinear scheme, N = 2..12), and how
/// it was obtained.
fn best(state: State, dim: &Dimension, a: &str) -> Result<(Option<f64>, String)> {
    let study = OrderStudy::run(dim, state, &[Restitution::parse(a)?], 12)?;
    let v = study.verdict(Scheme::Nonlinear, 0);
    let how = match (v.kind, v.best_order, v.error) {
        (VerdictKind::Converged | VerdictKind::Asymptotic, Some(n), Some(e)) => {
            format!("nonlinear, {} at N = {n}, ± {e:.1e}", v.kind.label())
        }
        _ => format!("nonlinear: {}", v.kind.label()),
    };
    Ok((v.estimate, how))
}

/// The zero of `a_2` at `1/sqrt 2`: bisection on the exact solution of order `order` (linear,
/// d = 3) down to two adjacent doubles (the sign of an exact solution at an exact alpha is
/// exact), the one with the smaller `|a_2|`, right to the 17 digits printed.
fn zero_at_order(order: usize) -> Result<f64> {
    let e = Expansion::double(
        &Dimension::integer(3)?,
        State::Cooling,
        Scheme::Linear,
        order,
    )?;
    let tensor = CollisionTensor::build(e.dim(), e.truncation(), e.scheme().scope());
    let value = |a: f64| -> Result<f64> {
        let s = e
            .solve_with(&tensor, &[Restitution::from_f64(a)?])?
            .remove(0);
        Ok(s.coefficients().map(|c| c[0]).unwrap_or(f64::NAN))
    };
    let (mut lo, mut hi) = (0.6f64, 0.8f64);
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if value(mid)? > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    Ok(if value(lo)?.abs() <= value(hi)?.abs() {
        lo
    } else {
        hi
    })
}

/// The linear N = 2 `a_2` vanishes at `alpha = 1/sqrt 2`; N = 12 moves the zero.
fn zero_of_a2() -> Result<PaperLine> {
    Ok(PaperLine::new(
        "alpha where a_2 = 0 (d = 3, HCS)",
        "1/sqrt(2) = 0.7071",
        zero_at_order(2)?,
        &fixed(4),
        Some(zero_at_order(12)?),
        "linear N = 12 (converged there)",
        "same zero in every d and in the heated state at N = 2 (numerator 1 - 2 alpha^2)",
    ))
}

/// The cooling state: `a_2(0) = 16/81`, the bound on Goldshtein and Shapiro's `a_2`, and the
/// bounds for `0.6 <= alpha < 1` (which the text gives with the dimensions swapped).
fn cooling_a2() -> Result<Vec<PaperLine>> {
    let (d2, d3) = (Dimension::integer(2)?, Dimension::integer(3)?);
    let (b, how) = best(State::Cooling, &d3, "0")?;
    let mut lines = vec![PaperLine::new(
        "HCS a_2 at alpha = 0 (d = 3)",
        "16/81 = 0.198 (|a_2| <~ 0.2)",
        exact_a2(State::Cooling, &d3, "0")?,
        &fixed(3),
        b,
        &how,
        "",
    )];
    let gs_max = Restitution::parse_list("0:0.001:1")?
        .iter()
        .map(|a| to_f64(&a2_goldshtein_shapiro(a)).abs())
        .fold(0.0, f64::max);
    lines.push(PaperLine::new(
        "max |a_2^GS| over alpha (d = 3)",
        "<~ 0.04",
        gs_max,
        &fixed(2),
        None,
        "",
        "Goldshtein-Shapiro's formula, correct only to first order in 1 - alpha",
    ));
    for (dim, text, other, other_dim) in
        [(&d3, "<~ 0.04", "0.024", 2), (&d2, "<~ 0.024", "0.04", 3)]
    {
        let v = exact_a2(State::Cooling, dim, "0.6")?.abs();
        lines.push(PaperLine::new(
            &format!("max |a_2| for 0.6 <= alpha < 1 (d = {dim}, HCS)"),
            text,
            v,
            &fixed(3),
            None,
            "",
            &format!(
                "the text has the dimensions swapped: its closed form gives {v:.4} (at alpha = 0.6) in d = {dim}, which is the text's {other} for d = {other_dim}"
            ),
        ));
    }
    Ok(lines)
}

/// The heated state: the maxima of `a_2`, at `alpha = 0`, which the text rounds.
fn heated_a2() -> Result<Vec<PaperLine>> {
    let (d2, d3) = (Dimension::integer(2)?, Dimension::integer(3)?);
    let mut lines = Vec::new();
    for (dim, text, exact) in [(&d2, "< 0.086", "16/185"), (&d3, "< 0.067", "16/241")] {
        let v = exact_a2(State::Heated, dim, "0")?;
        let (b, how) = best(State::Heated, dim, "0")?;
        lines.push(PaperLine::new(
            &format!("heated max a_2 = a_2(alpha = 0) (d = {dim})"),
            text,
            v,
            &fixed(3),
            b,
            &how,
            &format!("its closed form's maximum is {exact} = {v:.4}; the text rounds it"),
        ));
    }
    Ok(lines)
}

/// The first-order cooling rate `gamma = gamma_0 (1 + c eps)`: `c` from `(gamma/gamma_0 - 1)
/// / eps` near `alpha = 1`.
fn cooling_rate() -> Result<PaperLine> {
    let d3 = Dimension::integer(3)?;
    let slope = |order| -> Result<f64> {
        let a = "0.999999";
        let s = Expansion::double(&d3, State::Cooling, Scheme::Linear, order)?
            .solve(&[Restitution::parse(a)?])?
            .remove(0);
        let eps = 1.0 - 0.999999f64 * 0.999999;
        Ok((s.gamma_ratio().unwrap_or(f64::NAN) - 1.0) / eps)
    };
    Ok(PaperLine::new(
        "gamma/gamma_0 = 1 + c eps: c (d = 3)",
        "-3/128 = -0.0234",
        slope(2)?,
        &fixed(4),
        Some(slope(12)?),
        "linear N = 12 at alpha = 1 - 1e-6 (converged: -0.02506, -0.02521, -0.02525 at N = 3, 4, 6)",
        "Sela-Goldhirsch's numerical perturbation theory: -0.0258",
    ))
}

/// Peng and Ohta's heated simulation (d = 2, m = 2, area fraction 0.16, `L / sigma = 70.9`):
/// the stationary temperature, `c_0`, the relaxation time and the Enskog collision frequency.
fn peng_ohta() -> Result<Vec<PaperLine>> {
    let d2 = Dimension::integer(2)?;
    let phi = 0.16f64;
    let sigma = 1.0 / 70.9;
    let (dv, tau_h) = (1e-3f64, 2e-3f64);
    let system = HeatedSystem {
        dim: d2.clone(),
        mass: 2.0,
        diameter: sigma,
        density: 4.0 * phi / (std::f64::consts::PI * sigma * sigma),
        chi: (1.0 - 7.0 * phi / 16.0) / (1.0 - phi).powi(2),
        noise: dv * dv / (3.0 * tau_h),
    };
    let heated_best = |a: &str| -> Result<(f64, f64)> {
        let s = Expansion::double(&d2, State::Heated, Scheme::Nonlinear, 12)?
            .solve(&[Restitution::parse(a)?])?
            .remove(0);
        let d = s.derived().ok_or_else(|| SolveError::NoSolution {
            alpha: s.alpha().to_f64(),
            status: s.status().label(),
        })?;
        Ok((d.gamma_ratio, d.omega_ratio))
    };
    let point8 = Restitution::parse("0.8")?;
    let t0 = system.temperature(&point8, 1.0)?;
    let (g8, _) = heated_best("0.8")?;
    let t_best = system.temperature(&point8, g8)?;
    let how = "nonlinear N = 12 mu_2 (converged)";
    let eps = 1.0 - 0.64;
    let scale = (dv * dv / (tau_h * eps)).powf(2.0 / 3.0);
    let mut lines = vec![
        PaperLine::new(
            "Peng-Ohta T_0 at alpha = 0.8",
            "1.15e-3",
            t0,
            &|x| format!("{x:.2e}"),
            Some(t_best),
            how,
            "the paper uses the Maxwellian mu_2 in its stationary temperature",
        ),
        PaperLine::new(
            "Peng-Ohta c_0",
            "0.092",
            t0 / scale,
            &fixed(3),
            Some(t_best / scale),
            how,
            "",
        ),
        PaperLine::new(
            "Peng-Ohta tau_0 at alpha = 0.8",
            "2.3",
            system.relaxation_time(t0),
            &fixed(1),
            Some(system.relaxation_time(t_best)),
            how,
            "",
        ),
    ];
    for (a, printed) in [
        ("0.2", "1.17"),
        ("0.4", "1.22"),
        ("0.6", "1.33"),
        ("0.7", "1.44"),
    ] {
        let alpha = Restitution::parse(a)?;
        let t = system.temperature(&alpha, 1.0)?;
        let (g, w) = heated_best(a)?;
        let best = system.enskog_frequency(system.temperature(&alpha, g)?) * w;
        lines.push(PaperLine::new(
            &format!("Peng-Ohta Enskog omega_0 at alpha = {a}"),
            printed,
            system.enskog_frequency(t),
            &fixed(2),
            Some(best),
            "omega of the N = 12 nonlinear f at its own temperature",
            "",
        ));
    }
    Ok(lines)
}
