//! Which lane kernel runs a batch of samples, and the kernel's entry points compiled for
//! each instruction set (docs/MODEL.md §3.6–3.7).
//!
//! Every kernel performs, for each sample, the same IEEE operations in the same order
//! ([`super::simd`]), fused multiply-adds included, so every kernel gives the same results
//! bit for bit; they differ in speed only. The vector kernels need the FMA instruction
//! (FMA3; AVX-512F has its own): on a processor without it only the scalar reference
//! runs, each fused multiply-add a call of the C library's `fma` (software there) — the
//! same bits, slower.
//!
//! The choice is explicit: a caller names the widest instruction set it allows ([`Isa`]:
//! the runner's `RunOptions::kernel`, `wearwork bench --kernel`) and
//! [`LaneKernel::best_for`] picks the fastest kernel of it that this processor runs.

use super::contact::ContactLaw;
use super::history::{HistorySink, LaneHistories, NoHistory, VecHistory};
use super::kernel::{Options, Run, SimError, lanes, unit_phi_c};
use super::params::Params;
#[cfg(target_arch = "x86_64")]
use super::simd::{F64x2, F64x4, F64x8, X2};
use serde::Serialize;

/// Samples simulated together in one call of the lane kernel by [`simulate_batch`] (a
/// multiple of every [`LaneKernel`] width).
pub const BATCH: usize = 16;

/// An instruction set the kernels are compiled for (what `wearwork bench --kernel` names),
/// narrowest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum Isa {
    /// One sample at a time (any processor; the FMA instruction when it has one).
    Scalar,
    /// Two lanes in xmm registers with FMA3 (VEX-encoded: every processor with FMA3 has
    /// AVX).
    Sse2,
    /// Four lanes in ymm registers (AVX2 and FMA3).
    Avx2,
    /// Eight lanes in zmm registers (AVX-512F).
    Avx512,
}

impl Isa {
    /// Every instruction set, narrowest first.
    pub const ALL: [Isa; 4] = [Isa::Scalar, Isa::Sse2, Isa::Avx2, Isa::Avx512];

    /// The command-line name: `scalar`, `sse2`, `avx2`, `avx512`.
    pub fn key(self) -> &'static str {
        match self {
            Isa::Scalar => "scalar",
            Isa::Sse2 => "sse2",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }

    /// The instruction set of a command-line name ([`Isa::key`]).
    pub fn parse(s: &str) -> Option<Isa> {
        Isa::ALL.into_iter().find(|i| i.key() == s)
    }

    /// What a processor needs for it, in words.
    pub fn needs(self) -> &'static str {
        match self {
            Isa::Scalar => "nothing",
            Isa::Sse2 => "FMA3",
            Isa::Avx2 => "AVX2 and FMA3",
            Isa::Avx512 => "AVX-512F",
        }
    }

    /// Whether this processor runs a kernel of it.
    pub fn available(self) -> bool {
        LaneKernel::ALL
            .into_iter()
            .any(|k| k.isa() == self && k.available())
    }

    /// Why this processor cannot run it, in words (None: it can).
    pub fn refusal(self) -> Option<String> {
        self.refusal_on(Isa::available)
    }

    /// [`Isa::refusal`] on a processor that runs the instruction sets `runs` says it does.
    pub fn refusal_on(self, runs: impl Fn(Isa) -> bool) -> Option<String> {
        if runs(self) {
            return None;
        }
        let here: Vec<&str> = Isa::ALL
            .into_iter()
            .filter(|&i| runs(i))
            .map(Isa::key)
            .collect();
        Some(format!(
            "this processor cannot run the {} kernel (it needs {}); it runs {}",
            self.key(),
            self.needs(),
            here.join(", ")
        ))
    }

    /// The widest instruction set this processor runs.
    pub fn widest() -> Isa {
        Isa::ALL
            .into_iter()
            .rev()
            .find(|i| i.available())
            .unwrap_or(Isa::Scalar)
    }
}

/// Whether this processor has the FMA instruction (FMA3), which every vector kernel and
/// the fast scalar path need.
pub fn has_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The lane kernels a batch can run on. Every one gives the same results bit for bit;
/// they differ in speed only.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LaneKernel {
    /// One sample at a time, compiled without FMA: each fused multiply-add is a call of
    /// the C library's `fma` (in software on a processor without FMA; the path such a
    /// processor runs).
    ScalarLibm,
    /// One sample at a time with the FMA instruction (x86-64 with FMA).
    Scalar,
    /// Two samples side by side in xmm registers with FMA3 (x86-64 with FMA).
    Sse2,
    /// Four samples side by side in ymm registers (x86-64 with AVX2 and FMA).
    Avx2,
    /// Two groups of four ymm lanes interleaved in one loop (8 samples).
    Avx2x2,
    /// Eight samples side by side in zmm registers (x86-64 with AVX-512F).
    Avx512,
    /// Two groups of eight zmm lanes interleaved in one loop (16 samples).
    Avx512x2,
}

impl LaneKernel {
    /// Every kernel, narrowest (and slowest) first.
    pub const ALL: [LaneKernel; 7] = [
        LaneKernel::ScalarLibm,
        LaneKernel::Scalar,
        LaneKernel::Sse2,
        LaneKernel::Avx2,
        LaneKernel::Avx2x2,
        LaneKernel::Avx512,
        LaneKernel::Avx512x2,
    ];

    /// The fastest kernel this processor runs (measured with `wearwork bench`: with
    /// AVX-512, two interleaved 8-lane groups; with AVX2 only, two 4-lane groups).
    pub fn best() -> Self {
        LaneKernel::best_for(Isa::Avx512)
    }

    /// The fastest kernel of instruction set `widest` or a narrower one that this
    /// processor runs (the scalar reference without FMA at worst).
    pub fn best_for(widest: Isa) -> Self {
        LaneKernel::best_for_on(widest, LaneKernel::available)
    }

    /// [`LaneKernel::best_for`] on a processor that runs the kernels `runs` says it does.
    pub fn best_for_on(widest: Isa, runs: impl Fn(LaneKernel) -> bool) -> Self {
        LaneKernel::ALL
            .into_iter()
            .rev()
            .find(|&k| k.isa() <= widest && runs(k))
            .unwrap_or(LaneKernel::ScalarLibm)
    }

    /// Its instruction set.
    pub fn isa(self) -> Isa {
        match self {
            LaneKernel::ScalarLibm | LaneKernel::Scalar => Isa::Scalar,
            LaneKernel::Sse2 => Isa::Sse2,
            LaneKernel::Avx2 | LaneKernel::Avx2x2 => Isa::Avx2,
            LaneKernel::Avx512 | LaneKernel::Avx512x2 => Isa::Avx512,
        }
    }

    /// The kernel of one group of the same lanes (itself when it is one group).
    pub fn one_group(self) -> Self {
        match self {
            LaneKernel::Avx2x2 => LaneKernel::Avx2,
            LaneKernel::Avx512x2 => LaneKernel::Avx512,
            k => k,
        }
    }

    /// Whether this processor runs it.
    pub fn available(self) -> bool {
        match self {
            LaneKernel::ScalarLibm => true,
            #[cfg(target_arch = "x86_64")]
            LaneKernel::Scalar | LaneKernel::Sse2 => has_fma(),
            #[cfg(target_arch = "x86_64")]
            LaneKernel::Avx2 | LaneKernel::Avx2x2 => {
                std::arch::is_x86_feature_detected!("avx2") && has_fma()
            }
            #[cfg(target_arch = "x86_64")]
            LaneKernel::Avx512 | LaneKernel::Avx512x2 => {
                std::arch::is_x86_feature_detected!("avx512f") && has_fma()
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// Samples per group.
    pub fn width(self) -> usize {
        match self {
            LaneKernel::ScalarLibm | LaneKernel::Scalar => 1,
            LaneKernel::Sse2 => 2,
            LaneKernel::Avx2 => 4,
            LaneKernel::Avx2x2 | LaneKernel::Avx512 => 8,
            LaneKernel::Avx512x2 => 16,
        }
    }

    /// Name for messages and the benchmark ("scalar, libm fma", "scalar, FMA",
    /// "SSE2+FMA (2 lanes)", "AVX2 (4 lanes)", "AVX2 (2×4 lanes)", "AVX-512F (8 lanes)",
    /// "AVX-512F (2×8 lanes)").
    pub fn name(self) -> &'static str {
        match self {
            LaneKernel::ScalarLibm => "scalar, libm fma",
            LaneKernel::Scalar => "scalar, FMA",
            LaneKernel::Sse2 => "SSE2+FMA (2 lanes)",
            LaneKernel::Avx2 => "AVX2 (4 lanes)",
            LaneKernel::Avx2x2 => "AVX2 (2×4 lanes)",
            LaneKernel::Avx512 => "AVX-512F (8 lanes)",
            LaneKernel::Avx512x2 => "AVX-512F (2×8 lanes)",
        }
    }
}

/// Simulate one sample on the scalar reference (with the FMA instruction when this
/// processor has it: the same bits either way).
pub fn simulate<H: HistorySink>(p: &Params, opts: &Options, hist: &mut H) -> Result<Run, SimError> {
    scalar(LaneKernel::Scalar.available(), p, opts, hist)
}

/// One sample on the scalar reference compiled with FMA (`fma`, when this processor has
/// it) or without.
fn scalar<H: HistorySink>(
    fma: bool,
    p: &Params,
    opts: &Options,
    hist: &mut H,
) -> Result<Run, SimError> {
    let ps = [p];
    #[cfg(target_arch = "x86_64")]
    let mut out = if fma && LaneKernel::Scalar.available() {
        // SAFETY: FMA detected just above
        unsafe { scalar_fma(&ps, opts, hist) }
    } else {
        scalar_libm(&ps, opts, hist)
    };
    #[cfg(not(target_arch = "x86_64"))]
    let mut out = {
        let _ = fma;
        scalar_libm(&ps, opts, hist)
    };
    out.pop()
        .unwrap_or_else(|| unreachable!("one sample in, one result out"))
}

/// The scalar kernel's three forms: with the energy balance, φc = 1, any φc.
#[inline(always)]
fn scalar_lanes<H: HistorySink>(
    ps: &[&Params],
    opts: &Options,
    hist: &mut H,
) -> Vec<Result<Run, SimError>> {
    if super::multi::needed(ps[0]) {
        return if opts.energy {
            super::multi::lanes::<f64, H, true>(ps, opts, hist)
        } else {
            super::multi::lanes::<f64, H, false>(ps, opts, hist)
        };
    }
    match (opts.energy, unit_phi_c(ps)) {
        (true, _) => lanes::<f64, H, true, false>(ps, opts, hist),
        (false, true) => lanes::<f64, H, false, true>(ps, opts, hist),
        (false, false) => lanes::<f64, H, false, false>(ps, opts, hist),
    }
}

/// The scalar kernel with each `mul_add` a call of the C library's `fma`.
#[inline(never)]
fn scalar_libm<H: HistorySink>(
    ps: &[&Params],
    opts: &Options,
    hist: &mut H,
) -> Vec<Result<Run, SimError>> {
    scalar_lanes(ps, opts, hist)
}

/// The scalar kernel with each `mul_add` the FMA instruction.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
#[inline(never)]
fn scalar_fma<H: HistorySink>(
    ps: &[&Params],
    opts: &Options,
    hist: &mut H,
) -> Vec<Result<Run, SimError>> {
    scalar_lanes(ps, opts, hist)
}

/// Simulate several samples (no history, no energy balance, initial rest) on the widest
/// lane kernel of this processor ([`LaneKernel::best`]).
pub fn simulate_batch(ps: &[&Params]) -> Vec<Result<Run, SimError>> {
    simulate_batch_on(LaneKernel::best(), ps)
}

/// Simulate several samples on lane kernel `kernel` (or on the scalar reference when
/// this processor does not run it): groups of its width run side by side in one time
/// loop, one sample per vector lane. Each result is bit-for-bit the one [`simulate`]
/// gives for that sample alone: the samples share nothing but the loop, and each sample's
/// floating-point operations are the same IEEE operations, in the same order (see
/// [`super::simd`]). Samples of a group must have the same number of modes, time grid
/// and friction law (and a random drive's grid and line counts, or none); a sample that
/// does not fit the group before it starts a new group,
/// and a group short of the width is filled with copies of its last sample whose results
/// are dropped.
pub fn simulate_batch_on(kernel: LaneKernel, ps: &[&Params]) -> Vec<Result<Run, SimError>> {
    batch_on(kernel, ps, None)
}

/// Simulate several samples side by side as [`simulate_batch_on`] does, recording sample
/// i's history in `hists[i]` (one history per sample; bit for bit the rows [`simulate`]
/// records for that sample alone). The kernel is the narrowest one-group vector kernel of
/// instruction set `widest` or narrower that this processor runs and that holds them all
/// side by side, or the widest such kernel.
pub fn simulate_batch_history(
    widest: Isa,
    ps: &[&Params],
    hists: &mut [VecHistory],
) -> Vec<Result<Run, SimError>> {
    let kernels = [LaneKernel::Sse2, LaneKernel::Avx2, LaneKernel::Avx512];
    let allowed = || {
        kernels
            .into_iter()
            .filter(|k| k.isa() <= widest && k.available())
    };
    let kernel = allowed()
        .find(|k| k.width() >= ps.len())
        .or_else(|| allowed().next_back())
        .unwrap_or_else(|| LaneKernel::best_for(Isa::Scalar));
    simulate_batch_history_on(kernel, ps, hists)
}

/// [`simulate_batch_history`] on lane kernel `kernel` (a kernel of two interleaved groups
/// runs as one group of its lane type).
pub fn simulate_batch_history_on(
    kernel: LaneKernel,
    ps: &[&Params],
    hists: &mut [VecHistory],
) -> Vec<Result<Run, SimError>> {
    assert_eq!(ps.len(), hists.len(), "one history per sample");
    let kernel = match kernel {
        LaneKernel::Avx2x2 => LaneKernel::Avx2,
        LaneKernel::Avx512x2 => LaneKernel::Avx512,
        k => k,
    };
    batch_on(kernel, ps, Some(hists))
}

/// [`simulate_batch_on`], with the histories of [`simulate_batch_history_on`] when given
/// (which runs no kernel of two interleaved groups: they do not record histories).
fn batch_on(
    kernel: LaneKernel,
    ps: &[&Params],
    mut hists: Option<&mut [VecHistory]>,
) -> Vec<Result<Run, SimError>> {
    let kernel = if kernel.available() {
        kernel
    } else {
        LaneKernel::best_for(Isa::Scalar)
    };
    let mut out = Vec::with_capacity(ps.len());
    let mut rest = ps;
    while !rest.is_empty() {
        let first = rest[0];
        // three or four supports: one group of lanes, not two interleaved (the loop over
        // supports then holds more values than two groups' worth of registers); faces or
        // a second support run two groups, as the ring does (on a Zen 3, two supports
        // 1.57 → 1.43× the ring's time per step, lands no change: docs/PERFORMANCE.md)
        let kernel = if first.others.len() >= 2 {
            kernel.one_group()
        } else {
            kernel
        };
        let w = kernel.width();
        let fits = |q: &&Params| {
            q.basis.modes.len() == first.basis.modes.len()
                && q.time.dt.to_bits() == first.time.dt.to_bits()
                && q.time.steps() == first.time.steps()
                && q.friction.model == first.friction.model
                && q.drive.lanes_key() == first.drive.lanes_key()
                && super::multi::needed(q) == super::multi::needed(first)
                && super::multi::structure(q) == super::multi::structure(first)
                && q.drive.random_structure(q.time.dt)
                    == first.drive.random_structure(first.time.dt)
        };
        let n = rest.iter().take(w).take_while(|q| fits(q)).count();
        let (this, tail) = rest.split_at(n);
        let g: Vec<&Params> = (0..w).map(|i| this[i.min(n - 1)]).collect();
        let pc1 = unit_phi_c(&g);
        let runs = match hists.take() {
            Some(h) => {
                let (mine, later) = h.split_at_mut(n);
                hists = Some(later);
                group(kernel, &g, pc1, &mut LaneHistories(mine))
            }
            None => group(kernel, &g, pc1, &mut NoHistory),
        };
        out.extend(runs.into_iter().take(n));
        rest = tail;
    }
    out
}

/// One group of `kernel`'s width (`g`, padded), history in `h`; `kernel` is available.
fn group<H: HistorySink>(
    kernel: LaneKernel,
    g: &[&Params],
    pc1: bool,
    h: &mut H,
) -> Vec<Result<Run, SimError>> {
    let opts = &Options::default();
    match kernel {
        LaneKernel::ScalarLibm => vec![scalar(false, g[0], opts, h)],
        LaneKernel::Scalar => vec![scalar(true, g[0], opts, h)],
        // SAFETY (every arm below): `batch_on` checked `available`, which detected the
        // instruction sets the called function is compiled for
        #[cfg(target_arch = "x86_64")]
        LaneKernel::Sse2 => unsafe { lanes_sse2::<F64x2, H>(g, pc1, h) },
        #[cfg(target_arch = "x86_64")]
        LaneKernel::Avx2 => unsafe { lanes_avx2::<F64x4, H>(g, pc1, h) },
        #[cfg(target_arch = "x86_64")]
        LaneKernel::Avx2x2 => unsafe { lanes_avx2::<X2<F64x4>, _>(g, pc1, &mut NoHistory) },
        #[cfg(target_arch = "x86_64")]
        LaneKernel::Avx512 => unsafe { lanes_avx512::<F64x8, H>(g, pc1, h) },
        #[cfg(target_arch = "x86_64")]
        LaneKernel::Avx512x2 => unsafe { lanes_avx512::<X2<F64x8>, _>(g, pc1, &mut NoHistory) },
        #[cfg(not(target_arch = "x86_64"))]
        _ => unreachable!("only the scalar kernel is available here"),
    }
}

/// The lane kernel in φc = 1 form or not.
#[inline(always)]
fn lanes_pc<V: ContactLaw, H: HistorySink>(
    ps: &[&Params],
    pc1: bool,
    h: &mut H,
) -> Vec<Result<Run, SimError>> {
    let opts = &Options::default();
    if super::multi::needed(ps[0]) {
        super::multi::lanes::<V, H, false>(ps, opts, h)
    } else if pc1 {
        lanes::<V, H, false, true>(ps, opts, h)
    } else {
        lanes::<V, H, false, false>(ps, opts, h)
    }
}

/// The lane kernel on 128-bit vectors with FMA3 (`V` is [`F64x2`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
#[inline(never)]
fn lanes_sse2<V: ContactLaw, H: HistorySink>(
    ps: &[&Params],
    pc1: bool,
    h: &mut H,
) -> Vec<Result<Run, SimError>> {
    lanes_pc::<V, H>(ps, pc1, h)
}

/// The lane kernel on 256-bit vectors (`V` is [`F64x4`] or two of them).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline(never)]
fn lanes_avx2<V: ContactLaw, H: HistorySink>(
    ps: &[&Params],
    pc1: bool,
    h: &mut H,
) -> Vec<Result<Run, SimError>> {
    lanes_pc::<V, H>(ps, pc1, h)
}

/// The lane kernel on 512-bit AVX-512 vectors (`V` is [`F64x8`] or two of them).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,fma")]
#[inline(never)]
fn lanes_avx512<V: ContactLaw, H: HistorySink>(
    ps: &[&Params],
    pc1: bool,
    h: &mut H,
) -> Vec<Result<Run, SimError>> {
    lanes_pc::<V, H>(ps, pc1, h)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The choice within a limit, on processors with and without FMA, AVX2, AVX-512F: the
    /// widest kernel of the instruction sets allowed; without FMA the scalar reference
    /// with the library's `fma`, whatever the limit.
    #[test]
    fn the_kernel_is_the_widest_the_processor_runs_within_the_limit() {
        let all = |_: LaneKernel| true;
        assert_eq!(
            LaneKernel::best_for_on(Isa::Avx512, all),
            LaneKernel::Avx512x2
        );
        assert_eq!(LaneKernel::best_for_on(Isa::Avx2, all), LaneKernel::Avx2x2);
        assert_eq!(LaneKernel::best_for_on(Isa::Sse2, all), LaneKernel::Sse2);
        assert_eq!(
            LaneKernel::best_for_on(Isa::Scalar, all),
            LaneKernel::Scalar
        );
        let avx2_fma = |k: LaneKernel| k.isa() <= Isa::Avx2;
        assert_eq!(
            LaneKernel::best_for_on(Isa::Avx512, avx2_fma),
            LaneKernel::Avx2x2
        );
        let no_fma = |k: LaneKernel| k == LaneKernel::ScalarLibm;
        for isa in Isa::ALL {
            assert_eq!(LaneKernel::best_for_on(isa, no_fma), LaneKernel::ScalarLibm);
            assert!(isa == Isa::Scalar || isa.refusal_on(|i| i == Isa::Scalar).is_some());
        }
        // every vector kernel needs FMA here: none is available without it
        for k in LaneKernel::ALL {
            if k.width() > 1 || k == LaneKernel::Scalar {
                assert!(!k.available() || has_fma(), "{k:?}");
            }
        }
        assert_eq!(LaneKernel::best(), LaneKernel::best_for(Isa::widest()));
    }
}
