//! `wearwork bench`'s floor (issue 33): the least time per step a lane kernel can take on
//! this machine with the operations the kernel does, against which its measured time is
//! read.
//!
//! The kernel's operations per time step per sample are counted on its own code
//! ([`dynamics::tally`]: the real time loop on a counting lane type, the branch-free
//! form every vector kernel runs). Its multiplications and fused multiply-adds all run on
//! the processor's multiply pipes; the machine's rate of vector fused multiply-adds on
//! one thread is measured on each instruction set's widest vector ([`dynamics::ceiling`]'s
//! loop of twelve independent chains, which nothing but those pipes limits). Their
//! quotient, over the lanes of one vector, is the floor: no arrangement of the same
//! operations beats it, and everything else the kernel does (additions, comparisons,
//! selects, the square root and the division, loads and stores) comes on top.

use crate::dynamics::{self, Isa, LaneKernel, Params, tally};
use serde::Serialize;
use std::time::Instant;

/// The floor of one lane kernel.
#[derive(Debug, Clone, Serialize)]
pub struct FloorRow {
    /// The lane kernel ([`LaneKernel::name`]).
    pub kernel: String,
    /// Its vector operations per time step per sample, counted on a group of its width.
    pub ops: tally::Ops,
    /// Samples in one vector (one operation steps this many).
    pub vector_lanes: usize,
    /// Vector fused multiply-adds per nanosecond on one thread: the faster of the two
    /// measurements, before and after the kernel rows (the faster rate gives the lower
    /// floor: the host's clock may move between them).
    pub fma_per_ns: f64,
    /// The rate measured before the kernel rows.
    pub fma_per_ns_before: f64,
    /// The rate measured after them.
    pub fma_per_ns_after: f64,
    /// The floor (ns per step per sample).
    pub floor_ns: f64,
    /// The kernel's measured time side by side on the same case's samples (the bench's
    /// batch row of this kernel; ns per step per sample), where it was measured.
    pub measured_ns: Option<f64>,
}

/// The floor of every lane kernel measured.
#[derive(Debug, Clone, Serialize)]
pub struct Floor {
    /// The samples counted (e.g. `case1's samples of the kernel rows`).
    pub what: String,
    /// One row per instruction set.
    pub rows: Vec<FloorRow>,
}

/// Samples in one vector of `isa`'s widest lane type, as [`dynamics::ceiling`] runs it.
fn vector_lanes(isa: Isa) -> usize {
    match LaneKernel::best_for(isa).isa() {
        Isa::Scalar => 1,
        Isa::Sse2 => 2,
        Isa::Avx2 => 4,
        Isa::Avx512 => 8,
    }
}

/// The instruction sets of `isas` that have a floor row here: the vector ones this
/// processor runs (the scalar reference runs the law with branches, not the vectors'
/// branch-free form that is counted).
fn floor_isas(isas: &[Isa]) -> Vec<Isa> {
    isas.iter()
        .copied()
        .filter(|&i| i != Isa::Scalar && i.available())
        .collect()
}

/// The machine's rate of vector fused multiply-adds on each of `isas`' floor instruction
/// sets ([`fma_rate`]), to measure before the kernel rows.
pub fn rates(isas: &[Isa], repeat: usize) -> Vec<(Isa, f64)> {
    floor_isas(isas)
        .into_iter()
        .map(|i| (i, fma_rate(i, repeat)))
        .collect()
}

/// Vector fused multiply-adds per ns on one thread on `isa`'s widest vector: about 50 ms
/// of the ceiling's loop (twelve per round), best of `repeat`.
fn fma_rate(isa: Isa, repeat: usize) -> f64 {
    let probe = 1u64 << 14;
    let t = Instant::now();
    std::hint::black_box(dynamics::ceiling::arithmetic(isa, probe));
    let per_s = probe as f64 / t.elapsed().as_secs_f64().max(1e-9);
    let rounds = ((per_s * 0.05) as u64).max(probe);
    let mut best = f64::INFINITY;
    for _ in 0..repeat.max(1) {
        let t = Instant::now();
        std::hint::black_box(dynamics::ceiling::arithmetic(isa, rounds));
        best = best.min(t.elapsed().as_secs_f64());
    }
    12.0 * rounds as f64 / (best * 1e9)
}

/// The operations per step per sample of `kernel` on the samples of `group`: each group of
/// its lanes (a kernel of two interleaved groups does per lane what one group does; the
/// last group filled from the first samples, as the kernel fills it with copies) counted
/// over its first 2000 steps ([`tally::per_step`]), the mean over the groups; None when a
/// sample fails within them.
pub fn kernel_ops(kernel: LaneKernel, group: &[Params]) -> Option<tally::Ops> {
    let w = kernel.one_group().width();
    let n = group.len();
    if n == 0 {
        return None;
    }
    let counts: Vec<tally::Ops> = (0..n.div_ceil(w))
        .map(|g| {
            let lanes: Vec<Params> = (0..w).map(|i| group[(g * w + i) % n].clone()).collect();
            tally::per_step(&lanes, 2000)
        })
        .collect::<Option<_>>()?;
    Some(tally::Ops::mean(&counts))
}

/// The floor of the samples `group` (named `what`) on the study's lane kernel of each
/// vector instruction set in `isas` that this processor runs, the machine's rate
/// measured now (best of `repeat`) and `before` (from [`rates`]), the faster taken; None
/// when a sample fails within the counted steps or no vector kernel is run here.
pub fn floor(
    what: &str,
    group: &[Params],
    isas: &[Isa],
    before: &[(Isa, f64)],
    repeat: usize,
) -> Option<Floor> {
    let rows = floor_isas(isas)
        .into_iter()
        .map(|isa| {
            let kernel = LaneKernel::best_for(isa);
            let ops = kernel_ops(kernel, group)?;
            let lanes = vector_lanes(isa);
            let after = fma_rate(isa, repeat);
            let before = before
                .iter()
                .find(|(i, _)| *i == isa)
                .map_or(after, |(_, r)| *r);
            let rate = before.max(after);
            Some(FloorRow {
                kernel: kernel.name().to_string(),
                ops,
                vector_lanes: lanes,
                fma_per_ns: rate,
                fma_per_ns_before: before,
                fma_per_ns_after: after,
                floor_ns: tally::floor_ns(ops.multiply_pipe(), rate, lanes),
                measured_ns: None,
            })
        })
        .collect::<Option<Vec<_>>>()?;
    (!rows.is_empty()).then(|| Floor {
        what: what.to_string(),
        rows,
    })
}

/// The floor of the samples `group` (named `what`) on each of `isas`' vector kernels
/// ([`floor`], the rates `before` the kernel rows and now), each row beside the measured
/// batch time of its kernel as `measured` gives it (by the kernel's name).
pub fn floor_of(
    what: &str,
    group: &[Params],
    measured: impl Fn(&str) -> Option<f64>,
    isas: &[Isa],
    before: &[(Isa, f64)],
    repeat: usize,
) -> Option<Floor> {
    let mut f = floor(what, group, isas, before, repeat)?;
    for r in &mut f.rows {
        r.measured_ns = measured(&r.kernel);
    }
    Some(f)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{self, DELAUNE2000};

    /// Every instruction set this processor runs has a row, with a positive rate and a
    /// floor that is the counted operations over rate × lanes.
    #[test]
    fn a_row_per_instruction_set_run_here() {
        let s = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
        let p = s.case("case1", &[]).unwrap().nominal_params();
        let before = rates(&Isa::ALL, 1);
        let f = floor(
            "case1 nominal",
            std::slice::from_ref(&p),
            &Isa::ALL,
            &before,
            1,
        )
        .unwrap();
        // a row per vector instruction set run here, none for the scalar reference
        let vectors = Isa::ALL
            .iter()
            .filter(|&&i| i != Isa::Scalar && i.available())
            .count();
        assert_eq!(f.rows.len(), vectors);
        assert_eq!(before.len(), vectors);
        assert!(floor("x", std::slice::from_ref(&p), &[Isa::Scalar], &[], 1).is_none());
        for r in &f.rows {
            // the paper study's step: well over a hundred multiply-pipe operations, the
            // same on every lane width (its one-ring kernel is branch-free)
            assert!(r.ops.multiply_pipe() > 100.0, "{r:?}");
            assert_eq!(r.ops, f.rows[0].ops, "{r:?}");
            assert!(r.fma_per_ns > 0.0 && r.fma_per_ns.is_finite(), "{r:?}");
            assert_eq!(r.fma_per_ns, r.fma_per_ns_before.max(r.fma_per_ns_after));
            let want = r.ops.multiply_pipe() / (r.fma_per_ns * r.vector_lanes as f64);
            assert_eq!(r.floor_ns, want, "{r:?}");
        }
        assert_eq!(vector_lanes(Isa::Scalar), 1);
        // every group of a batch is counted: 3 samples on a 2-lane kernel are two groups,
        // and with the ring's branch-free step each counts what one sample does
        let three = vec![p.clone(), p.clone(), p.clone()];
        if LaneKernel::Sse2.available() {
            let a = kernel_ops(LaneKernel::Sse2, &three).unwrap();
            let b = kernel_ops(LaneKernel::Sse2, std::slice::from_ref(&p)).unwrap();
            assert_eq!(a, b);
        }
        assert!(kernel_ops(LaneKernel::Sse2, &[]).is_none());
    }
}
