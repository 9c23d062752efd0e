use sonine::collision::{CollisionTensor, Scope};
use sonine::{Dimension, Truncation};
fn main() {
    let n: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    let scope = if std::env::args().nth(2).as_deref() == Some("lin") { Scope::Linear } else { Scope::Quadratic };
    let t = std::time::Instant::now();
    let tensor = CollisionTensor::build(&Dimension::integer(3).unwrap(), Truncation::new(n).unwrap(), scope);
    println!("N={n} {:?} {:?} deg={}", scope, t.elapsed(), tensor.max_degree());
}
