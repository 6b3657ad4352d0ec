//! Owns the random helpers every seeded part of the solver shares (engine, improver,
//! crossover): uniform indices, uniform floats and Fisher–Yates shuffles, all drawn from
//! `next_u64` so a seed reproduces a run on every platform, and [`Seeded`], the same helpers
//! as methods of a part that owns its generator.

use rand_core::RngCore;

/// A uniform index below `n` (0 when `n == 0`; modulo bias is irrelevant at these sizes).
pub(crate) fn below<R: RngCore + ?Sized>(rng: &mut R, n: usize) -> usize {
    if n == 0 {
        0
    } else {
        (rng.next_u64() % n as u64) as usize
    }
}

/// A uniform float in `[0, 1)` (53 random bits).
pub(crate) fn unit<R: RngCore + ?Sized>(rng: &mut R) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// Shuffles `v` in place (Fisher–Yates, from the back).
pub(crate) fn shuffle<R: RngCore + ?Sized, T>(rng: &mut R, v: &mut [T]) {
    for i in (1..v.len()).rev() {
        let j = below(rng, i + 1);
        v.swap(i, j);
    }
}

/// A part of the solver that owns a seeded generator (the engine, the improver): the
/// helpers above as methods, written once.
pub(crate) trait Seeded {
    /// The generator.
    type Rng: RngCore;

    /// The part's generator.
    fn rng(&mut self) -> &mut Self::Rng;

    /// [`below`] on the part's generator.
    fn rand_below(&mut self, n: usize) -> usize {
        below(self.rng(), n)
    }

    /// [`unit`] on the part's generator.
    fn rand_unit(&mut self) -> f64 {
        unit(self.rng())
    }

    /// [`shuffle`] on the part's generator.
    fn shuffle<T>(&mut self, v: &mut [T]) {
        shuffle(self.rng(), v)
    }
}
