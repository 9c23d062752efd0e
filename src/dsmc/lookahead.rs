//! The collision loop's random stream, with a copy of the generator running [`LOOKAHEAD`]
//! draws ahead of it, whose draws name the particles that will be read: each one's record is
//! prefetched into the cache then, a collision or two before it is read.
//!
//! At 10^5..10^6 particles the majorant's candidates are random reads beyond the cache, and the
//! loop waited on each (its acceptance test needs the candidate's speed). The numbers drawn are
//! the generator's own, in the same order — the copy only reads ahead, and whether its guesses
//! are read at all changes nothing but the time — so a run is the same bit for bit. A draw
//! that becomes a candidate `a` reads particle `floor(w_hi N / 2^32)`; one that becomes the
//! partner `b` reads that one or its neighbour, in the same or the next cache line; the rest
//! (directions, normals) prefetch a record that is not read, which costs one instruction.

use rand::RngCore;

/// Draws the copy runs ahead: about two collisions' worth (each takes about ten).
const LOOKAHEAD: usize = 16;

/// A random stream that prefetches the particle each draw [`LOOKAHEAD`] ahead would select.
pub(super) struct Lookahead<'a, R> {
    rng: &'a mut R,
    ahead: R,
    /// The particle records (never dereferenced: only prefetched).
    base: *const u8,
    n: u64,
    stride: usize,
}

impl<'a, R: RngCore + Clone> Lookahead<'a, R> {
    /// The stream of `rng`, prefetching from `particles` (which must not move while it is used
    /// for the prefetches to hit; nothing else depends on it).
    pub(super) fn new<T>(rng: &'a mut R, particles: &[T]) -> Self {
        let mut ahead = rng.clone();
        for _ in 0..LOOKAHEAD {
            ahead.next_u64();
        }
        Lookahead {
            rng,
            ahead,
            base: particles.as_ptr().cast(),
            n: particles.len() as u64,
            stride: std::mem::size_of::<T>(),
        }
    }

    /// Advance the copy by one draw (as one draw of `next_u32` or `next_u64` advances a
    /// 64-bit generator) and prefetch the particle it selects as a candidate.
    #[inline(always)]
    fn prefetch(&mut self) {
        let w = self.ahead.next_u64();
        let index = (((w >> 32) * self.n) >> 32) as usize;
        let address = self.base.wrapping_add(index * self.stride);
        #[cfg(target_arch = "x86_64")]
        // SAFETY: a prefetch is a hint: it reads nothing into the program and never faults,
        // whatever the address
        unsafe {
            use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
            _mm_prefetch::<_MM_HINT_T0>(address.cast());
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = address;
    }
}

impl<R: RngCore + Clone> RngCore for Lookahead<'_, R> {
    #[inline(always)]
    fn next_u32(&mut self) -> u32 {
        self.prefetch();
        self.rng.next_u32()
    }

    #[inline(always)]
    fn next_u64(&mut self) -> u64 {
        self.prefetch();
        self.rng.next_u64()
    }

    fn fill_bytes(&mut self, destination: &mut [u8]) {
        self.rng.fill_bytes(destination)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// The stream is the generator's own, draw for draw (64-bit, 32-bit, floats, booleans),
    /// and leaves the generator where it would be without it.
    #[test]
    fn draws_are_the_generators_own() {
        let particles = vec![[0.0f64; 4]; 1000];
        let mut plain = Xoshiro256PlusPlus::seed_from_u64(7);
        let mut wrapped = plain.clone();
        {
            let mut stream = Lookahead::new(&mut wrapped, &particles);
            for k in 0..500 {
                match k % 4 {
                    0 => assert_eq!(stream.next_u64(), plain.next_u64()),
                    1 => assert_eq!(stream.next_u32(), plain.next_u32()),
                    2 => assert_eq!(stream.random::<f64>(), plain.random::<f64>()),
                    _ => assert_eq!(stream.random::<bool>(), plain.random::<bool>()),
                }
            }
        }
        assert_eq!(wrapped.next_u64(), plain.next_u64());
    }
}
