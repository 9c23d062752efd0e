//! The distribution itself at alpha = 0 (d = 3, cooling state), where the Sonine series is
//! only asymptotic: the tail-adapted basis's `f / phi` along the speed, its error estimate
//! (degree K against K - 2) and whether it is resolved there, far into the tail.
//!
//! ```sh
//! cargo run --release --example distribution
//! ```

use sonine::analysis::distribution::{Profile, SpeedGrid};
use sonine::expansion::equations::State;
use sonine::tail::TailExpansion;
use sonine::{Dimension, Restitution};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let tail = TailExpansion::new(&Dimension::integer(3)?, State::Cooling, 20)?;
    let solution = tail.solve_at(&Restitution::parse("0")?)?;
    println!("a_2 .. a_6 = {:?}", solution.coefficients());
    let profile = Profile::tail(&tail, &solution, &SpeedGrid::new(10.0, 1.0)?)?;
    let errors = profile.f_error.clone().unwrap_or_default();
    println!("   c        f / phi            f     error of f   resolved");
    for (i, c) in profile.c.iter().enumerate() {
        println!(
            "{c:>4} {:>14.6e} {:>12.4e} {:>12.2e}   {}",
            profile.ratio[i],
            profile.f[i],
            errors.get(i).copied().unwrap_or(f64::NAN),
            profile
                .resolved_at(*c)
                .map_or("-".into(), |r| r.to_string())
        );
    }
    Ok(())
}
