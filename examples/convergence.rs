//! Does the Sonine expansion converge? `a_2` of the cooling state (d = 3) at orders 2..12,
//! every nonlinear term kept, and the verdict on the sequence, at a weak and a strong
//! inelasticity.
//!
//! ```sh
//! cargo run --release --example convergence
//! ```

use sonine::analysis::convergence::OrderStudy;
use sonine::expansion::equations::{Scheme, State};
use sonine::{Dimension, Restitution};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let alphas = Restitution::parse_list("0.9,0.3")?;
    let study = OrderStudy::run(&Dimension::integer(3)?, State::Cooling, &alphas, 12)?;
    for (i, alpha) in alphas.iter().enumerate() {
        println!("alpha = {alpha}");
        let (orders, values) = study.a2_sequence(Scheme::Nonlinear, i);
        for (n, a2) in orders.iter().zip(&values) {
            println!("  N = {n:>2}: a_2 = {a2:+.10}");
        }
        let v = study.verdict(Scheme::Nonlinear, i);
        println!(
            "  verdict: {} (best order {:?}, a_2 = {:?} ± {:?})",
            v.kind.label(),
            v.best_order,
            v.estimate,
            v.error
        );
    }
    Ok(())
}
