//! Seeded random streams: one ChaCha20 generator per (seed, purpose, replicate), so that
//! each use of randomness has its own key and a draw never depends on which thread,
//! shard or run made it. The lowest layer: it imports no other module of the crate.

use rand_chacha::ChaCha20Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

/// SplitMix64 step (Steele, Lea & Flood 2014): expands a seed into key material.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// FNV-1a of a purpose string, so that each use of randomness has its own key.
fn purpose_hash(purpose: &str) -> u64 {
    purpose.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

/// A ChaCha20 generator keyed by (seed, purpose) on stream `stream`.
pub fn stream(seed: u64, purpose: &str, stream: u64) -> ChaCha20Rng {
    let mut st = seed ^ purpose_hash(purpose);
    let mut key = [0u8; 32];
    for chunk in key.chunks_mut(8) {
        chunk.copy_from_slice(&splitmix(&mut st).to_le_bytes());
    }
    let mut rng = ChaCha20Rng::from_seed(key);
    rng.set_stream(stream);
    rng
}

/// A uniform draw in the open interval (0, 1): 53 random bits, offset by half a step.
pub fn open01(rng: &mut ChaCha20Rng) -> f64 {
    ((rng.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}
