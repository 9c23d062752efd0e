fn main() {
    let t = std::time::Instant::now();
    let d = sonine::Dimension::integer(3).unwrap();
    let n: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    let scope = if std::env::args().nth(2).is_some() { sonine::collision::Scope::Linear } else { sonine::collision::Scope::Quadratic };
    let t2 = sonine::collision::CollisionTensor::build(&d, sonine::Truncation::new(n).unwrap(), scope);
    println!("{:?}", t.elapsed());
    println!("{:?}", t2.entry(4,0,0).unwrap().coefficients());
    println!("{:?}", t2.entry(4,0,2).unwrap().coefficients());
    println!("{:?}", t2.entry(2,0,2).unwrap().coefficients());
}
