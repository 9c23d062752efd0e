//! Exact arithmetic of the collision tensor's build: its operations (`arithmetic`) carried out
//! modulo word primes and back by the Chinese remainder theorem (`modular`) or on majorants
//! with their denominators (`bound`), and rising factorials (`pochhammer`).

pub(crate) mod arithmetic;
pub(crate) mod bound;
pub(crate) mod modular;
pub(crate) mod pochhammer;
