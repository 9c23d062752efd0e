//! `a_2` of the homogeneous cooling state (d = 3) against alpha: the paper's closed form (the
//! linear scheme at N = 2) beside every nonlinear term kept at N = 2 and N = 8.
//!
//! ```sh
//! cargo run --release --example a2_table
//! ```

use sonine::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let alphas = Restitution::parse_list("0.3:0.1:1")?;
    let dim = Dimension::integer(3)?;
    let solve = |scheme, order| -> Result<Vec<Solution>, sonine::SonineError> {
        Expansion::new(dim.clone(), State::Cooling, order)?
            .with_scheme(scheme)
            .solve(&alphas)
    };
    let paper = solve(Scheme::Linear, 2)?;
    let (n2, n8) = (solve(Scheme::Nonlinear, 2)?, solve(Scheme::Nonlinear, 8)?);
    println!("alpha   paper (N = 2)   nonlinear N = 2   nonlinear N = 8");
    for (((alpha, p), a), b) in alphas.iter().zip(&paper).zip(&n2).zip(&n8) {
        let a2 = |s: &Solution| s.coefficients().map(|a| format!("{:+.6}", a[0]));
        println!(
            "{:<7} {:>13}   {:>15}   {:>15}",
            alpha.to_string(),
            a2(p).unwrap_or_default(),
            a2(a).unwrap_or_else(|| "no solution".into()),
            a2(b).unwrap_or_else(|| "no solution".into()),
        );
    }
    Ok(())
}
