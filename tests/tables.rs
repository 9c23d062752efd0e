//! The checked-in tables of `tables/` are what the code produces now.
//!
//! Regenerate with `cargo run --release -- table`. Cells are compared to 1e-12 relative
//! (the linear columns are exact rationals rounded once; the nonlinear ones come from Newton in
//! `f64`, whose last bits may depend on the machine's SIMD paths); empty cells must match
//! exactly.

use sonine::report::{CumulantTable, table_alphas, table_cases};
use std::path::Path;

#[test]
fn checked_in_tables_are_current() {
    let alphas = table_alphas();
    for (dim, state) in table_cases() {
        let name = CumulantTable::file_name(&dim, state);
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tables")
            .join(&name);
        let checked_in =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let table = CumulantTable::compute(&dim, state, &alphas).unwrap();
        let mut fresh = Vec::new();
        table.write(&mut fresh).unwrap();
        let fresh = String::from_utf8(fresh).unwrap();
        let (old, new): (Vec<&str>, Vec<&str>) =
            (checked_in.lines().collect(), fresh.lines().collect());
        assert_eq!(
            old.len(),
            new.len(),
            "{name}: row count differs; regenerate with `sonine table`"
        );
        assert_eq!(old[0], new[0], "{name}: header differs");
        for (row, (a, b)) in old.iter().zip(&new).enumerate().skip(1) {
            for (col, (x, y)) in a.split(',').zip(b.split(',')).enumerate() {
                let same = match (x.parse::<f64>(), y.parse::<f64>()) {
                    (Ok(x), Ok(y)) => (x - y).abs() <= 1e-12 * x.abs().max(y.abs()),
                    _ => x == y,
                };
                assert!(
                    same,
                    "{name} row {row} column {col}: checked in {x}, now {y}; regenerate with `sonine table`"
                );
            }
        }
    }
}
