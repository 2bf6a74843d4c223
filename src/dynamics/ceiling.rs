//! A pure arithmetic loop on the kernel's vector registers, without memory traffic: what
//! `wearwork bench` measures the machine's own parallel ceiling with — the same work on
//! one thread, then split over two threads at once; T1 / (2 T2) is what the hardware gives
//! two threads that share nothing (a shared physical core, a lower clock with two cores
//! busy, a hypervisor's scheduling all show in it), against which the study's parallel
//! efficiency is read.
//!
//! The loop is twelve independent chains of fused multiply-adds x ← a x + b on the lane
//! type of the study's kernel (a = 1 − 1e-7, b = 1e-7: every chain stays near 1, no
//! subnormal, no overflow): enough independent work to keep the floating-point pipes busy
//! (throughput-bound, as the kernel's interleaved groups are), twelve vector registers
//! and two constants, so that nothing is spilled to memory.

use super::dispatch::{Isa, LaneKernel};
use super::simd::Simd;
#[cfg(target_arch = "x86_64")]
use super::simd::{F64x2, F64x4, F64x8};
use std::hint::black_box;

/// Run `rounds` rounds of the loop on the widest lane type of `isa` that this processor
/// runs (each round: twelve fused multiply-adds on every lane); returns the sum of the
/// chains (near 12 × lanes), which depends on every operation.
pub fn arithmetic(isa: Isa, rounds: u64) -> f64 {
    match LaneKernel::best_for(isa).isa() {
        // SAFETY (each arm): `best_for` returns only kernels whose instruction sets this
        // processor has
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { chains_avx512(rounds) },
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { chains_avx2(rounds) },
        #[cfg(target_arch = "x86_64")]
        Isa::Sse2 => unsafe { chains_fma::<F64x2>(rounds) },
        #[cfg(target_arch = "x86_64")]
        Isa::Scalar if super::dispatch::has_fma() => unsafe { chains_fma::<f64>(rounds) },
        _ => chains::<f64>(rounds),
    }
}

/// The loop on lane type `V`.
#[inline(always)]
fn chains<V: Simd>(rounds: u64) -> f64 {
    let a = V::splat(black_box(1.0 - 1e-7));
    let b = V::splat(black_box(1e-7));
    let mut x: [V; 12] = std::array::from_fn(|i| V::splat(black_box(1.0 + i as f64 * 0.01)));
    for _ in 0..rounds {
        for v in x.iter_mut() {
            *v = v.mul_add(a, b);
        }
    }
    let mut sum = 0.0;
    for v in x {
        for i in 0..V::W {
            sum += v.lane(i);
        }
    }
    sum
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
#[inline(never)]
fn chains_fma<V: Simd>(rounds: u64) -> f64 {
    chains::<V>(rounds)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline(never)]
fn chains_avx2(rounds: u64) -> f64 {
    chains::<F64x4>(rounds)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,fma")]
#[inline(never)]
fn chains_avx512(rounds: u64) -> f64 {
    chains::<F64x8>(rounds)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The chains converge to 1 (the fixed point b / (1 − a)) on every instruction set:
    /// the work is done, and the same on every lane type.
    #[test]
    fn chains_converge_on_every_isa() {
        for isa in Isa::ALL {
            let lanes = LaneKernel::best_for(isa).isa();
            let w = match lanes {
                Isa::Scalar => 1.0,
                Isa::Sse2 => 2.0,
                Isa::Avx2 => 4.0,
                Isa::Avx512 => 8.0,
            };
            let s = arithmetic(isa, 200_000_000 / 1000);
            assert!(s.is_finite() && s > 0.0, "{isa:?}: {s}");
            // after 2e5 rounds each chain has moved 2 % of its way to 1
            let start: f64 = (0..12).map(|i| 1.0 + i as f64 * 0.01).sum::<f64>() * w;
            assert!(s < start && s > 12.0 * w, "{isa:?}: {s} against {start}");
        }
    }
}
