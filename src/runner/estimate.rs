//! What a run will cost, said before it starts: the time of the statistics after the last
//! sample (at large sample counts longer than the samples themselves: 10⁵ samples of a
//! short study take 1.5 s to simulate and 16 s to analyse on two threads), and the peak
//! memory (every sample of a case is held at once while it is finished and analysed).
//!
//! The statistics are timed on a synthetic sample of [`STATS_PROBE_SAMPLES`] values with
//! the case's analysis settings and number of variables, on the run's thread pool, and
//! scaled linearly to the case's count (their cost per sample is about constant: the
//! bootstrap, the dip test's null and the sensitivities are each linear or n log n in the
//! sample). The synthetic sample has two peaks, which takes the analysis's costlier path
//! (a resample's dip test against its own null), so the estimate is an upper one. The
//! memory is 1 KiB per sample and 64 bytes per sample and variable, measured: one case of
//! 100 000 and 200 000 samples of a 2-variable study peaked at 101 and 193 MB, two cases of
//! 100 000 at 190 MB (the first case's analysed data is kept for the report while the
//! second simulates).

use super::plan::PreparedCase;
use super::store::hooks;
use crate::analysis;
use crate::analysis::expect::Expectation;
use crate::units::{BYTES_PER_GB, BYTES_PER_MB};

/// Samples from which a case's statistics are timed (below, they take a few seconds at
/// most, within the estimate's precision, and are not counted).
pub const STATS_PROBE_FROM: u64 = 20_000;

/// Size of the synthetic sample the statistics are timed on.
pub const STATS_PROBE_SAMPLES: usize = 2_000;

/// The estimated wall time (s) of the statistics of `n` samples of case `pc` after its
/// last sample, on `pool`: the case's analysis, and the scorecard of the study's
/// expectations on this case (`expect`). 0 below [`STATS_PROBE_FROM`].
pub fn statistics_seconds(
    pc: &PreparedCase,
    expect: &[Expectation],
    n: u64,
    pool: &rayon::ThreadPool,
) -> f64 {
    if let Some(per_sample) = hooks::statistics_seconds() {
        return per_sample * n as f64;
    }
    if n < STATS_PROBE_FROM || pc.id.shard.is_some() {
        // a shard is not analysed (merge analyses the whole case)
        return 0.0;
    }
    let m = STATS_PROBE_SAMPLES;
    let s = synthetic_samples(pc, m);
    let mine: Vec<Expectation> = expect
        .iter()
        .filter(|e| e.case == pc.id.case)
        .cloned()
        .collect();
    let settings = &pc.id.analysis;
    let t0 = std::time::Instant::now();
    pool.install(|| {
        let a = analysis::analyse(settings, &s, None);
        if !mine.is_empty() {
            let data = analysis::expect::CaseData {
                name: &pc.id.case,
                samples: &s,
                analysis: &a,
                settings,
            };
            std::hint::black_box(analysis::expect::evaluate(&mine, &[data]));
        }
        std::hint::black_box(a);
    });
    t0.elapsed().as_secs_f64() * n as f64 / m as f64
}

/// `m` samples shaped like the case's: its variables' columns, the rig's eccentricity and
/// regimes, and a response with two peaks (a fixed stream: the probe is reproducible).
fn synthetic_samples(pc: &PreparedCase, m: usize) -> analysis::Samples {
    let rig = pc.id.model.is_wear_rate();
    let k = pc.rc.vars.len();
    let mut r = crate::rng::stream(0, "statistics-probe", 0);
    let mut s = analysis::Samples {
        names: pc.rc.vars.iter().map(|v| v.name.clone()).collect(),
        inputs: vec![Vec::with_capacity(m); k],
        e: rig.then(|| Vec::with_capacity(m)),
        regimes: rig.then(|| Vec::with_capacity(m)),
        ..Default::default()
    };
    for i in 0..m {
        let u: Vec<f64> = (0..k.max(1)).map(|_| crate::rng::open01(&mut r)).collect();
        for (c, x) in s.inputs.iter_mut().zip(&u) {
            c.push(*x);
        }
        // two peaks, at 100 and 160 (mW), each spread by the first input
        let peak = if crate::rng::open01(&mut r) < 0.6 {
            100.0
        } else {
            160.0
        };
        let y = peak + 15.0 * (u[0] - 0.5) + 5.0 * crate::rng::open01(&mut r);
        if let Some(e) = s.e.as_mut() {
            e.push(0.1 * u[0]);
        }
        if let Some(g) = s.regimes.as_mut() {
            g.push(
                if peak < 130.0 {
                    "impact_sliding"
                } else {
                    "rubbing"
                }
                .to_string(),
            );
        }
        s.index.push(i as u64);
        s.response.push(y);
    }
    s
}

/// The peak memory of a run of `cases` (of `shard`), against the machine's: Err (the
/// refusal) when it cannot fit, a warning on standard error (when `progress`) when it is
/// more than is free now.
pub fn check_memory(
    cases: &[PreparedCase],
    shard: Option<super::store::Shard>,
    progress: bool,
) -> Result<(), String> {
    let held: Vec<(u64, usize)> = cases
        .iter()
        .map(|pc| (shard_samples(pc.id.samples, shard), pc.rc.vars.len()))
        .collect();
    let samples: u64 = held.iter().map(|(n, _)| n).sum();
    if let Some(w) = memory_check(memory_estimate(&held), samples, machine_memory())?
        && progress
    {
        eprintln!("{w}");
    }
    Ok(())
}

/// Peak memory per sample held at once (bytes), before its variables.
pub const BYTES_PER_SAMPLE: u64 = 1024;
/// Peak memory per sample and random variable (bytes).
pub const BYTES_PER_SAMPLE_VARIABLE: u64 = 64;
/// The program's memory besides the samples (bytes).
pub const BASE_BYTES: u64 = 16 << 20;

/// The estimated peak memory (bytes) of a run of these cases, each (samples this run holds,
/// random variables): every sample counted at once (see the module documentation).
pub fn memory_estimate(cases: &[(u64, usize)]) -> u64 {
    cases.iter().fold(BASE_BYTES, |t, (n, vars)| {
        let per = BYTES_PER_SAMPLE + BYTES_PER_SAMPLE_VARIABLE * *vars as u64;
        t.saturating_add(n.saturating_mul(per))
    })
}

/// The memory of the machine as this process sees it (bytes).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Memory {
    /// All of it: the physical memory, or the control group's limit when lower.
    pub total: Option<u64>,
    /// What is free for a new allocation now (MemAvailable; within the control group's
    /// limit).
    pub available: Option<u64>,
}

/// The machine's [`Memory`] (Linux: /proc/meminfo and the cgroup v2 limit; elsewhere
/// unknown). The test hook `WEARWORK_TEST_MEMORY_BYTES` sets both.
pub fn machine_memory() -> Memory {
    if let Some(b) = hooks::memory_bytes() {
        return Memory {
            total: Some(b),
            available: Some(b),
        };
    }
    let meminfo = std::fs::read_to_string("/proc/meminfo").unwrap_or_default();
    let field = |name: &str| -> Option<u64> {
        let line = meminfo.lines().find(|l| l.starts_with(name))?;
        let kb: u64 = line[name.len()..]
            .trim()
            .trim_end_matches("kB")
            .trim()
            .parse()
            .ok()?;
        kb.checked_mul(1024)
    };
    let read = |p: &str| -> Option<u64> { std::fs::read_to_string(p).ok()?.trim().parse().ok() };
    let limit = read("/sys/fs/cgroup/memory.max");
    let used = read("/sys/fs/cgroup/memory.current");
    let min = |a: Option<u64>, b: Option<u64>| match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    };
    Memory {
        total: min(field("MemTotal:"), limit),
        available: min(
            field("MemAvailable:"),
            limit.map(|l| l.saturating_sub(used.unwrap_or(0))),
        ),
    }
}

/// `1.2 GB`, `350 MB`.
pub fn bytes_words(b: u64) -> String {
    let gb = b as f64 / BYTES_PER_GB;
    if gb >= 1.0 {
        format!("{gb:.1} GB")
    } else {
        format!("{:.0} MB", b as f64 / BYTES_PER_MB)
    }
}

/// The peak memory `estimate` against the machine's: Err (the run is refused) when it is
/// more than all of the machine's memory, Ok with a warning when more than is available
/// now, Ok(None) otherwise or when the machine does not say.
pub fn memory_check(estimate: u64, samples: u64, mem: Memory) -> Result<Option<String>, String> {
    let what = format!(
        "{samples} samples need about {} of memory at the statistics (about {} bytes per sample, held at once)",
        bytes_words(estimate),
        BYTES_PER_SAMPLE
    );
    if let Some(total) = mem.total
        && estimate > total
    {
        return Err(format!(
            "{what}: more than this machine's {} (run fewer samples per case, e.g. --samples {})",
            bytes_words(total),
            (samples as f64 * total as f64 / estimate as f64 * 0.8).floor() as u64
        ));
    }
    if let Some(avail) = mem.available
        && estimate > avail
    {
        return Ok(Some(format!(
            "warning: {what}: more than the {} available now; the run may be stopped by the system for lack of memory",
            bytes_words(avail)
        )));
    }
    Ok(None)
}

/// Most worker threads of a run (the application clamps `--threads` to the CPUs first).
pub const MAX_THREADS: usize = 4096;

/// The samples of a case of `samples` that a run of `shard` holds.
pub fn shard_samples(samples: u64, shard: Option<super::store::Shard>) -> u64 {
    match shard {
        None => samples,
        Some(s) => samples / s.count + u64::from(samples % s.count > s.index),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_is_counted_per_sample_and_variable() {
        assert_eq!(memory_estimate(&[]), BASE_BYTES);
        assert_eq!(
            memory_estimate(&[(1000, 2), (10, 0)]),
            BASE_BYTES + 1000 * (1024 + 128) + 10 * 1024
        );
        // no overflow at absurd counts
        assert_eq!(memory_estimate(&[(u64::MAX, 8)]), u64::MAX);
    }

    /// 10⁷ samples (the cap) of a 2-variable case: about 11.5 GB, refused on an 8 GB
    /// machine with a count that fits, warned about when only 10 GB are free.
    #[test]
    fn memory_beyond_the_machine_is_refused() {
        let est = memory_estimate(&[(10_000_000, 2)]);
        assert!((11.0e9..12.0e9).contains(&(est as f64)), "{est}");
        let e = memory_check(
            est,
            10_000_000,
            Memory {
                total: Some(8_000_000_000),
                available: Some(6_000_000_000),
            },
        )
        .unwrap_err();
        assert!(
            e.starts_with("10000000 samples need about 11.5 GB of memory")
                && e.contains("more than this machine's 8.0 GB")
                && e.contains("--samples 55"),
            "{e}"
        );
        let w = memory_check(
            est,
            10_000_000,
            Memory {
                total: Some(32_000_000_000),
                available: Some(10_000_000_000),
            },
        )
        .unwrap()
        .unwrap();
        assert!(w.contains("more than the 10.0 GB available now"), "{w}");
        assert_eq!(memory_check(est, 1, Memory::default()), Ok(None));
    }
}
