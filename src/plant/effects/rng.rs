//! Seeded Gaussian noise, one independent stream per effect.
//!
//! The generator is ChaCha8 (`rand_chacha`), whose output is specified word for word by its key
//! and stream, not by the platform: seeded with the run's `seed` (through
//! `SeedableRng::seed_from_u64`, itself a fixed PCG expansion) and with the stream number of the
//! effect ([`StreamId`]) set by `set_stream`, every effect reads its own sequence. Adding an effect,
//! or drawing more from one, never shifts another effect's numbers.
//!
//! A normal draw is Box–Muller on two 53-bit uniforms in (0, 1): z = sqrt(-2 ln u1) cos(2 pi u2).
//! Each draw takes exactly two words of the stream, so draw n of a stream is always made from the
//! same words. The uniforms are exact; `ln` and `cos` are the platform's (correctly rounded or
//! within an ulp on the usual targets), so the numbers are bit for bit the same on one platform
//! and agree to the last bit or so across platforms.

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The stream of each random effect. The numbers are part of the file format of a run: a
/// new effect takes a new number, an existing one never changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum StreamId {
    /// The right wheel encoder's reading error.
    EncoderRight = 1,
    /// The left wheel encoder's reading error.
    EncoderLeft = 2,
}

/// One effect's stream of standard normal numbers.
#[derive(Clone, Debug)]
pub struct NormalStream {
    rng: ChaCha8Rng,
}

impl NormalStream {
    /// The stream `id` of the run seeded with `seed`.
    pub fn new(seed: u64, id: StreamId) -> NormalStream {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(id as u64);
        NormalStream { rng }
    }

    /// A uniform number in (0, 1): the top 53 bits of one word, plus half a unit of the last
    /// place (so never 0, whose logarithm Box–Muller cannot take, and never 1).
    fn uniform_open(&mut self) -> f64 {
        ((self.rng.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// The next standard normal number (mean 0, variance 1).
    pub fn next_normal(&mut self) -> f64 {
        let u1 = self.uniform_open();
        let u2 = self.uniform_open();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}
