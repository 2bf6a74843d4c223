//! Runs the paper study's first 16 samples of each case, shortened to a few tenths of a
//! second of simulated time, side by side on one lane kernel, once: a small, fixed amount
//! of kernel work for an instruction-count profiler (docs/PERFORMANCE.md):
//! `cargo run --release --example kernel_steps -- KERNEL SECONDS`, KERNEL one of
//! scalar-libm, scalar, sse2, avx2, avx2x2, avx512, avx512x2. Run it at two durations under
//! `valgrind --tool=callgrind`: the difference of the instruction counts over the
//! difference of the steps is the kernel's instructions per step per sample, without the
//! set-up. A third argument N runs the batch N times and prints the best time per step
//! per sample (wall clock, and the CPU time of the run that gave it).
use wearwork::dynamics::{self, LaneKernel, Params};
use wearwork::runner::{self, RunOptions};
use wearwork::study::{self, DELAUNE2000};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kernel = match args.get(1).map(String::as_str) {
        Some("scalar-libm") => LaneKernel::ScalarLibm,
        Some("scalar") => LaneKernel::Scalar,
        Some("sse2") => LaneKernel::Sse2,
        Some("avx2") => LaneKernel::Avx2,
        Some("avx2x2") => LaneKernel::Avx2x2,
        Some("avx512") => LaneKernel::Avx512,
        Some("avx512x2") => LaneKernel::Avx512x2,
        _ => panic!(
            "usage: kernel_steps scalar-libm|scalar|sse2|avx2|avx2x2|avx512|avx512x2 SECONDS"
        ),
    };
    assert!(
        kernel.available(),
        "{} is not available here",
        kernel.name()
    );
    let t: f64 = args
        .get(2)
        .and_then(|s| s.parse().ok())
        .expect("SECONDS: simulated time of each sample");
    let s = study::load_str(DELAUNE2000, "delaune2000.yaml").expect("embedded study parses");
    let s = s
        .validate(&study::Overrides::none())
        .expect("the paper study validates");
    let opts = RunOptions {
        samples: Some(16),
        threads: Some(1),
        ..Default::default()
    };
    let cases = runner::prepare(&s, &opts).expect("the paper study plans");
    let mut ps: Vec<Params> = Vec::new();
    for pc in &cases {
        for i in 0..16 {
            let mut p = pc.rc.params(&runner::sample_values(pc, i)).expect("sample");
            p.time.t_avg *= t / p.time.t_end;
            p.time.t_end = t;
            ps.push(p);
        }
    }
    let refs: Vec<&Params> = ps.iter().collect();
    let repeat: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let steps = refs[0].time.steps().0;
    let mut best = (f64::INFINITY, f64::NAN);
    let mut runs = Vec::new();
    for _ in 0..repeat {
        let (t0, c0) = (std::time::Instant::now(), cpu_seconds());
        runs = dynamics::simulate_batch_on(kernel, &refs);
        let (wall, cpu) = (t0.elapsed().as_secs_f64(), cpu_seconds() - c0);
        if wall < best.0 {
            best = (wall, cpu);
        }
    }
    if repeat > 1 {
        let per = 1e9 / (steps * refs.len()) as f64;
        println!(
            "{}: best of {repeat}: {:.2} ns per step per sample (cpu {:.2})",
            kernel.name(),
            best.0 * per,
            best.1 * per
        );
    }
    let sum: f64 = runs
        .iter()
        .map(|r| r.as_ref().map_or(0.0, |r| r.outputs.wbar_w))
        .sum();
    println!(
        "{}: {} samples × {steps} steps, Σ W̄ = {:.17e} W",
        kernel.name(),
        refs.len(),
        sum
    );
}

/// CPU time of this thread (s), from /proc/thread-self/schedstat (Linux; NaN elsewhere).
fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}
