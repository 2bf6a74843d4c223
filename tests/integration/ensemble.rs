//! Ensemble accuracy of the kernel's time step (issue 17): the paper study at ≥ 200
//! samples per case, each sample at the study's dt and at dt/4 (the same samples), the
//! mean and the 5/50/95 % quantiles of W̄ per case within 0.5 % of the dt/4 reference.
//! Ignored by default: `cargo test --release --test integration ensemble -- --ignored
//! --nocapture` (`WEARWORK_ENSEMBLE_SAMPLES=N` per case, default 262 144 = 2^18, at least 200;
//! docs/PERFORMANCE.md, "Accuracy", for the counts and times).
//!
//! Each sample's W̄ over its 16 s depends chaotically on its sequence of impacts and
//! sticking: any change of the trajectory, however small, moves one sample's W̄ by a few
//! per cent either way. So a paired shift of a quantile carries noise that only more
//! samples reduce. Beside each shift the check prints its 95 % paired bootstrap interval
//! (the same resampled pairs at both steps, so the interval measures the noise of the
//! shift, not the ensemble's spread) and, with `WEARWORK_ENSEMBLE_FLOOR=1`, the floor: the
//! same samples at dt (1 − 1e-5), a step too close to dt to change any integration error.
//! The assertion is on the shifts themselves, within 0.5 %, as the issue states it; the
//! intervals say whether a failure (or a pass) is resolved at the sample count run.

use rayon::prelude::*;
use wearwork::dynamics::{self, params::Params};
use wearwork::rng;
use wearwork::runner::{self, RunOptions};
use wearwork::study::{self, DELAUNE2000};

/// Quantile p of sorted data (linear interpolation between order statistics, type 7).
fn quantile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let (i, f) = (h.floor() as usize, h - h.floor());
    if i + 1 < sorted.len() {
        sorted[i] + f * (sorted[i + 1] - sorted[i])
    } else {
        sorted[i]
    }
}

/// W̄ (W) of each sample, in sample order (divergent samples as NaN).
fn wbar(ps: &[Params]) -> Vec<f64> {
    let refs: Vec<&Params> = ps.iter().collect();
    refs.par_chunks(dynamics::BATCH)
        .map(dynamics::simulate_batch)
        .collect::<Vec<_>>()
        .into_iter()
        .flatten()
        .map(|r| r.map(|r| r.outputs.wbar_w).unwrap_or(f64::NAN))
        .collect()
}

/// The statistics compared: name and value of sorted data.
const STATS: [(&str, Option<f64>); 4] = [
    ("mean", None),
    ("q05", Some(0.05)),
    ("q50", Some(0.5)),
    ("q95", Some(0.95)),
];

fn stat(sorted: &[f64], which: Option<f64>) -> f64 {
    match which {
        None => sorted.iter().sum::<f64>() / sorted.len() as f64,
        Some(p) => quantile(sorted, p),
    }
}

fn sorted(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = v.collect();
    v.sort_by(f64::total_cmp);
    v
}

/// The pairs (a_i, b_i) of the samples finite at both steps, in sample order.
fn pairs(a: &[f64], b: &[f64]) -> Vec<(f64, f64)> {
    a.iter()
        .zip(b)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(&x, &y)| (x, y))
        .collect()
}

/// Relative shifts (a − b)/b of every statistic of [`STATS`] on the pairs `ok`.
fn shifts(ok: &[(f64, f64)]) -> [f64; 4] {
    let sa = sorted(ok.iter().map(|p| p.0));
    let sb = sorted(ok.iter().map(|p| p.1));
    STATS.map(|(_, w)| stat(&sa, w) / stat(&sb, w) - 1.0)
}

/// 95 % paired bootstrap interval of each shift: `B` resamples of the pairs.
fn intervals(ok: &[(f64, f64)]) -> [(f64, f64); 4] {
    const B: u64 = 400;
    let reps: Vec<[f64; 4]> = (0..B)
        .into_par_iter()
        .map(|b| {
            let mut r = rng::stream(1, "ensemble-bootstrap", b);
            let n = ok.len();
            let pick: Vec<(f64, f64)> = (0..n)
                .map(|_| ok[((rng::open01(&mut r) * n as f64) as usize).min(n - 1)])
                .collect();
            shifts(&pick)
        })
        .collect();
    std::array::from_fn(|k| {
        let s = sorted(reps.iter().map(|r| r[k]));
        (quantile(&s, 0.025), quantile(&s, 0.975))
    })
}

#[test]
#[ignore = "an hour: the ensemble time-step check of issue 17 (run with --ignored)"]
fn ensemble_wbar_within_half_a_percent_of_dt_over_4() {
    let env = |k: &str| std::env::var(k).ok();
    let samples: u64 = env("WEARWORK_ENSEMBLE_SAMPLES")
        .and_then(|s| s.parse().ok())
        .unwrap_or(262_144)
        .max(200);
    let floor = env("WEARWORK_ENSEMBLE_FLOOR").is_some_and(|s| s == "1");
    let s = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
    let opts = RunOptions {
        samples: Some(samples),
        ..Default::default()
    };
    let s = s.validate(&study::Overrides::none()).unwrap();
    let cases = runner::prepare(&s, &opts).unwrap();
    eprintln!(
        "lane kernel {}; {samples} samples per case; relative difference (dt − dt/4)/(dt/4)",
        dynamics::LaneKernel::best().name()
    );
    let mut worst = 0.0f64;
    for pc in &cases {
        // in chunks, so that the parameters of a large count are not all held at once
        let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
        let chunk = 8192u64;
        for start in (0..samples).step_by(chunk as usize) {
            let base: Vec<Params> = (start..(start + chunk).min(samples))
                .map(|i| pc.rc.params(&runner::sample_values(pc, i)).unwrap())
                .collect();
            let scaled = |k: f64| -> Vec<Params> {
                base.iter()
                    .cloned()
                    .map(|mut p| {
                        p.time.dt *= k;
                        p
                    })
                    .collect()
            };
            a.extend(wbar(&base));
            b.extend(wbar(&scaled(0.25)));
            if floor {
                // the same samples at dt (1 − 1e-5): whatever moves is the sensitivity of
                // each sample's W̄ to any perturbation of its trajectory (chaos)
                c.extend(wbar(&scaled(1.0 - 1e-5)));
            }
        }
        let ok = pairs(&a, &b);
        assert!(
            ok.len() as u64 >= samples * 99 / 100,
            "{} diverged",
            samples as usize - ok.len()
        );
        let pair = sorted(
            ok.iter()
                .filter(|p| p.1 > 0.0)
                .map(|p| ((p.0 - p.1) / p.1).abs()),
        );
        eprintln!(
            "{}: pairwise |ΔW̄|/W̄ median {:.2} %, 90 % {:.2} %",
            pc.id.case,
            100.0 * quantile(&pair, 0.5),
            100.0 * quantile(&pair, 0.9)
        );
        if floor {
            let f = shifts(&pairs(&c, &a));
            eprintln!(
                "  floor, dt (1 − 1e-5) against dt: mean {:+.2} %, q05 {:+.2} %, q50 {:+.2} %, q95 {:+.2} %",
                100.0 * f[0],
                100.0 * f[1],
                100.0 * f[2],
                100.0 * f[3],
            );
        }
        let sa = sorted(ok.iter().map(|p| p.0));
        let sb = sorted(ok.iter().map(|p| p.1));
        let d = shifts(&ok);
        let ci = intervals(&ok);
        for (k, (what, w)) in STATS.iter().enumerate() {
            worst = worst.max(d[k].abs());
            eprintln!(
                "  {what}: {:.4} mW at dt, {:.4} mW at dt/4, {:+.2} % (95 % paired bootstrap {:+.2} … {:+.2} %)",
                1e3 * stat(&sa, *w),
                1e3 * stat(&sb, *w),
                100.0 * d[k],
                100.0 * ci[k].0,
                100.0 * ci[k].1,
            );
        }
    }
    assert!(
        worst <= 0.005,
        "worst relative difference {:.2} % > 0.5 %",
        100.0 * worst
    );
}
