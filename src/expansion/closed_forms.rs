//! The paper's closed forms, exactly (van Noije & Ernst 1998; theory.md#eq-a2): the linear `N = 2`
//! fourth cumulant of the cooling (`theory.md#eq-a2`) and heated (`theory.md#eq-a2h`) states, Goldshtein–Shapiro's
//! `a_2`, and the cooling-rate ratio (`theory.md#eq-gamma2`).

use crate::expansion::equations::State;
use crate::params::{Dimension, Restitution};
use dashu::rational::RBig;

fn int(n: i64) -> RBig {
    RBig::from(n)
}

/// `16 (1 - alpha)(1 - 2 alpha^2)`, the numerator shared by every closed form.
fn numerator(alpha: &RBig) -> RBig {
    int(16) * (int(1) - alpha) * (int(1) - int(2) * alpha * alpha)
}

/// Linear `N = 2` fourth cumulant `a_2`:
/// cooling (`theory.md#eq-a2`) `16(1-α)(1-2α²) / (9 + 24d + 8αd - 41α + 30(1-α)α²)`,
/// heated (`theory.md#eq-a2h`) `16(1-α)(1-2α²) / (73 + 56d - 24αd - 105α + 30(1-α)α²)`.
pub fn a2(state: State, dim: &Dimension, alpha: &Restitution) -> RBig {
    let (a, d) = (alpha.value(), dim.value());
    let tail = int(30) * (int(1) - a) * a * a;
    let denominator = match state {
        State::Cooling => int(9) + int(24) * d + int(8) * a * d - int(41) * a + tail,
        State::Heated => int(73) + int(56) * d - int(24) * a * d - int(105) * a + tail,
    };
    numerator(a) / denominator
}

/// Goldshtein–Shapiro's `a_2` (d = 3), correct only to linear order in `1 - alpha`:
/// `16(1-α)(1-2α²) / (401 - 337α + 190(1-α)α²)`.
pub fn a2_goldshtein_shapiro(alpha: &Restitution) -> RBig {
    let a = alpha.value();
    numerator(a) / (int(401) - int(337) * a + int(190) * (int(1) - a) * a * a)
}

/// Linear `N = 2` cooling-rate ratio `gamma / gamma_0 = 1 + 3 a_2 / 16` (`theory.md#eq-gamma2`).
pub fn gamma_ratio(a2: &RBig) -> RBig {
    int(1) + int(3) * a2 / int(16)
}
