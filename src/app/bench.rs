//! `wearwork bench`: the arguments mapped to the runner's measurements
//! ([`crate::runner::bench`]: the kernel, the study end to end, the peak memory), printed
//! as text or JSON (pure functions of the [`Bench`] result).

use super::AppError;
use super::args::BenchArgs;
use super::error::json_text;
use crate::dynamics::Isa;
pub use crate::runner::bench::{
    AnalysisTime, Bench, BenchOptions, KernelTime, LARGE_T_AVG, LARGE_T_END, LARGE_TARGET_MB,
    LARGE_TARGET_S, LargeRun, Machine, StudyTime, load, peak_rss_mb,
};
use crate::units::MW;
use std::fmt::Write as _;
use std::io::Write;
use std::process::ExitCode;

/// `wearwork bench`: measure, then print the text or the JSON to `out`.
pub fn execute(args: &BenchArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let s = super::load(&args.study)?;
    let kernel = args.kernel.as_deref().map(forced_kernel).transpose()?;
    let opts = BenchOptions {
        kernel,
        quick: args.quick,
        samples: args.sampling.samples,
        repeat: args.repeat.map(|r| r as usize),
        kernel_only: args.kernel_only,
        kernel_seconds: args.kernel_seconds,
        large: args.large,
    };
    let save = |r: &crate::runner::RunResult| super::save_report(r).map(|_| ());
    let b = crate::runner::bench::bench(&s, &opts, &save)?;
    let text = if args.json { json(&b)? } else { text(&b) };
    out.write_all(text.as_bytes())?;
    Ok(ExitCode::SUCCESS)
}

/// The instruction set of `--kernel NAME`, refused (a usage error, exit 2) when this
/// processor does not run it.
pub fn forced_kernel(name: &str) -> Result<Isa, AppError> {
    forced_kernel_on(name, Isa::available)
}

/// [`forced_kernel`] on a processor that runs the instruction sets `runs` says it does.
pub fn forced_kernel_on(name: &str, runs: impl Fn(Isa) -> bool) -> Result<Isa, AppError> {
    let isa = Isa::parse(name).ok_or_else(|| {
        AppError::Usage(format!(
            "--kernel {name}: not a kernel path (scalar, sse2, avx2 or avx512)"
        ))
    })?;
    match isa.refusal_on(runs) {
        Some(why) => Err(AppError::Usage(format!("--kernel {name}: {why}"))),
        None => Ok(isa),
    }
}

/// The benchmark as text.
pub fn text(b: &Bench) -> String {
    let mut o = String::new();
    let f = |x: Option<f64>| x.map(|v| format!("{v:.2}")).unwrap_or_else(|| "?".into());
    let _ = writeln!(
        o,
        "wearwork bench{}: study `{}`, {} case(s) × {} samples of {} s, dt {:.2e} s, {} modal coordinates",
        if b.quick { " --quick" } else { "" },
        b.study,
        b.cases,
        b.samples_per_case,
        b.t_end_s,
        b.dt_s,
        b.coordinates
    );
    let _ = writeln!(
        o,
        "machine: {}, {} cores; load average {} at the start, {} at the end; best of {}",
        b.machine.cpu,
        b.machine.cores,
        f(b.machine.load_start),
        f(b.machine.load_end),
        b.repeat
    );
    let _ = writeln!(
        o,
        "kernel paths: FMA {}; this processor runs {}{}",
        if b.machine.fma {
            "yes"
        } else {
            "no (the scalar reference only, each fused multiply-add in software)"
        },
        b.machine.paths.join(", "),
        b.machine
            .forced
            .map(|k| format!("; the whole table forced to {k} (--kernel)"))
            .unwrap_or_default()
    );
    let _ = writeln!(o, "kernel, one thread:");
    for k in &b.kernel {
        let _ = writeln!(
            o,
            "  {:<36} {:>7.1} ns per step per sample (cpu {:>6.1}), {:>7.2} ms per {}-step sample, W̄ {:.4} mW",
            k.what,
            k.ns_per_step,
            k.cpu_ns_per_step,
            k.ms_per_sample,
            k.steps,
            MW.display(k.wbar_w)
        );
    }
    let _ = writeln!(
        o,
        "  samples per second, one thread, batched: {:.1} ({} s samples)",
        b.kernel_samples_per_s, b.t_end_s
    );
    floor_rows(&mut o, b);
    rig_rows(&mut o, b);
    study_rows(&mut o, b);
    if !b.analysis.is_empty() {
        let _ = writeln!(o, "statistics:");
        for a in &b.analysis {
            let _ = writeln!(
                o,
                "  {}: {:.1} ms (cpu {:.1} ms), result {:.4}",
                a.what, a.ms, a.cpu_ms, a.value
            );
        }
    }
    if let Some(l) = &b.large {
        let _ = writeln!(
            o,
            "large run: {} samples of {} ({} s each), {} threads: run {:.2} s; after the last sample: statistics {:.2} s (cpu {:.2} s), report {:.2} s, together {:.2} s (target ≤ {} s); peak RSS {} MB (target ≤ {} MB): {}",
            l.samples,
            l.case,
            l.t_end_s,
            l.threads,
            l.run_s,
            l.statistics_s,
            l.statistics_cpu_s,
            l.report_s,
            l.after_last_sample_s,
            LARGE_TARGET_S,
            l.peak_rss_mb
                .map(|m| format!("{m:.1}"))
                .unwrap_or_else(|| "?".into()),
            LARGE_TARGET_MB,
            if l.pass { "pass" } else { "FAIL" }
        );
    }
    let _ = writeln!(
        o,
        "peak RSS (VmHWM): {} MB",
        b.peak_rss_mb
            .map(|m| format!("{m:.1}"))
            .unwrap_or_else(|| "?".into())
    );
    o
}

/// The benchmark as JSON (pretty, trailing newline).
pub fn json(b: &Bench) -> Result<String, AppError> {
    json_text("the benchmark", b)
}

/// The end-to-end study rows (`Bench::study_runs`) and the parallel efficiency.
fn study_rows(o: &mut String, b: &Bench) {
    if !b.study_runs.is_empty() {
        let _ = writeln!(*o, "study end to end (simulation, statistics, report):");
        for r in &b.study_runs {
            let _ = writeln!(
                *o,
                "  {} thread{}: {:>7.2} s wall (start {:.2} s, samples {:.2} s, after the last sample {:.2} s, report {:.2} s; {} case{} analysed while a later one simulated), {} samples, {:.1} samples/s, {}",
                r.threads,
                if r.threads == 1 { " " } else { "s" },
                r.wall_s,
                r.start_s,
                r.samples_s,
                r.tail_s,
                r.report_s,
                r.analysed_early,
                if r.analysed_early == 1 { "" } else { "s" },
                r.samples,
                r.samples_per_s,
                r.lanes
            );
        }
        if let Some(e) = b.parallel_efficiency {
            let _ = writeln!(*o, "  parallel efficiency T1/(2·T2): {:.1} %", 100.0 * e);
        }
        if let Some(c) = &b.ceiling {
            let _ = writeln!(
                *o,
                "  the machine's own ceiling, T1/(2·T2) of a pure arithmetic loop without memory traffic ({}, {:.2} s on 1 thread, {:.2} s on 2): {:.1} %",
                c.isa,
                c.t1_s,
                c.t2_s,
                100.0 * c.efficiency
            );
        }
        if let Some(r) = b.efficiency_of_ceiling {
            let _ = writeln!(
                *o,
                "  the study's efficiency is {:.1} % of that ceiling (target ≥ 95 %)",
                100.0 * r
            );
        }
    }
}

/// The floor (`Bench::floor`): the counted operations, then per lane kernel the machine's
/// rate, the floor and the measured time as a multiple of it.
fn floor_rows(o: &mut String, b: &Bench) {
    let Some(f) = &b.floor else { return };
    let _ = writeln!(
        *o,
        "floor: the multiplications and fused multiply-adds per step per sample of {}, counted on the vector kernels' code (each group of a kernel's lanes), over this machine's rate of vector fused multiply-adds on one thread (the faster of its measurements before and after the kernel rows):",
        f.what
    );
    for r in &f.rows {
        let measured = r
            .measured_ns
            .map(|m| format!("; measured {m:.2} ns, {:.2}× the floor", m / r.floor_ns))
            .unwrap_or_default();
        let _ = writeln!(
            *o,
            "  {:<24} {:>6.1} of {:>6.1} operations; {:.2} per ns ({:.2} before, {:.2} after), {} samples per vector: floor {:>6.2} ns per step per sample{measured}",
            r.kernel,
            r.ops.multiply_pipe(),
            r.ops.total(),
            r.fma_per_ns,
            r.fma_per_ns_before,
            r.fma_per_ns_after,
            r.vector_lanes,
            r.floor_ns
        );
    }
}

/// The rig rows (`Bench::rig`): each variant's ns per step and its ratio to the study's
/// one-ring rig against the limit, and its counted operations against the ring's.
fn rig_rows(o: &mut String, b: &Bench) {
    if !b.rig.is_empty() {
        let _ = writeln!(
            *o,
            "other supports, the first case's samples side by side, timed in turn (ns per step per sample):"
        );
        for r in &b.rig {
            let limit = match r.limit {
                Some(l) => format!(
                    "{:.2}× the first row (limit {l}×: {})",
                    r.ratio,
                    if r.ratio <= l { "met" } else { "NOT met" }
                ),
                None => "the reference".into(),
            };
            let guide = r
                .guide_contact_fraction
                .map(|g| format!(" (the guide {:.0} %)", 100.0 * g))
                .unwrap_or_default();
            let reference = b.rig.first();
            let ops = match (
                r.multiply_ops,
                r.all_ops,
                reference.and_then(|f| f.multiply_ops),
                reference.and_then(|f| f.all_ops),
            ) {
                (Some(m), Some(a), Some(m0), Some(a0)) if m0 > 0.0 && a0 > 0.0 => format!(
                    "; operations {m:.1} multiply-pipe ({:.2}×), {a:.1} in all ({:.2}×)",
                    m / m0,
                    a / a0
                ),
                _ => String::new(),
            };
            let _ = writeln!(
                *o,
                "  {:<50} {:>7.2} ns  {limit}; contact {:.0} % of the window{guide}{ops}",
                r.what,
                r.ns_per_step,
                100.0 * r.contact_fraction
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--kernel` names an instruction set this processor runs, or is refused with a usage
    /// error (exit 2) that says what it needs and what the processor runs.
    #[test]
    fn a_kernel_the_processor_lacks_is_refused() {
        let avx2_only = |i: Isa| i <= Isa::Avx2;
        assert_eq!(forced_kernel_on("avx2", avx2_only).ok(), Some(Isa::Avx2));
        assert_eq!(
            forced_kernel_on("scalar", avx2_only).ok(),
            Some(Isa::Scalar)
        );
        let e = forced_kernel_on("avx512", avx2_only).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        let m = e.to_string();
        assert!(
            m.contains("--kernel avx512")
                && m.contains("needs AVX-512F")
                && m.contains("it runs scalar, sse2, avx2"),
            "{m}"
        );
        // a processor without FMA runs the scalar reference only
        let no_fma = |i: Isa| i == Isa::Scalar;
        for k in ["sse2", "avx2", "avx512"] {
            let m = forced_kernel_on(k, no_fma).unwrap_err().to_string();
            assert!(
                m.contains("it runs scalar") && !m.contains("it runs scalar,"),
                "{m}"
            );
        }
        assert!(
            forced_kernel_on("sse2", no_fma)
                .unwrap_err()
                .to_string()
                .contains("needs FMA3")
        );
        assert_eq!(
            forced_kernel_on("mmx", avx2_only).unwrap_err().exit_code(),
            2
        );
        // on this processor: what it runs is accepted, what it lacks refused
        for isa in Isa::ALL {
            assert_eq!(forced_kernel(isa.key()).is_ok(), isa.available(), "{isa:?}");
        }
    }
}
