//! Ensemble accuracy of the kernel's time step (issue 17): the paper study at ≥ 200
//! samples per case, each sample at the study's dt and at dt/4 (the same samples), the
//! mean and the 5/50/95 % quantiles of W̄ per case within 0.5 % of the dt/4 reference.
//! Ignored by default: `cargo test --release --test integration ensemble -- --ignored
//! --nocapture` runs 16 000 samples per case (about 15 min on 2 cores;
//! `WEARWORK_ENSEMBLE_SAMPLES=N` for another count, at least 200). It also prints the floor
//! set by chaos: the same samples at dt (1 − 1e-5), a step too close to dt to change any
//! integration error. Each sample's W̄ depends chaotically on its impacts and sticking, so
//! a quantile carries that noise: at 200 samples the floor moves case 2's 5 % quantile by
//! about 9 %, and the check says nothing about the integrator; at 16 000 the floor is
//! about 1 % or less and 7 of the 8 statistics are within 0.5 % (README, "Accuracy").

use rayon::prelude::*;
use wearwork::dynamics::{self, params::Params};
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

#[test]
#[ignore = "minutes: the ensemble time-step check of issue 17 (run with --ignored)"]
fn ensemble_wbar_within_half_a_percent_of_dt_over_4() {
    let samples: u64 = std::env::var("WEARWORK_ENSEMBLE_SAMPLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(16_000)
        .max(200);
    let s = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
    let opts = RunOptions {
        case: None,
        samples: Some(samples),
        threads: None,
        out: None,
        sets: Vec::new(),
        set_args: Vec::new(),
        resume: false,
        shard: None,
        progress: false,
        interrupt: None,
    };
    let cases = runner::prepare(&s, &opts).unwrap();
    eprintln!(
        "lane kernel {}; {samples} samples per case; relative difference (dt − dt/4)/(dt/4)",
        dynamics::LaneKernel::best().name()
    );
    let mut worst = 0.0f64;
    for pc in &cases {
        let base: Vec<Params> = (0..samples)
            .map(|i| pc.rc.params(&runner::sample_values(pc, i)).unwrap())
            .collect();
        let fine: Vec<Params> = base
            .iter()
            .cloned()
            .map(|mut p| {
                p.time.dt *= 0.25;
                p
            })
            .collect();
        // the floor: the same samples at dt (1 − 1e-5), a change of the time step far too
        // small to change the integration error, so whatever moves is the sensitivity of
        // each sample's W̄ to any perturbation of its trajectory (chaos), not accuracy
        let nudged: Vec<Params> = base
            .iter()
            .cloned()
            .map(|mut p| {
                p.time.dt *= 1.0 - 1e-5;
                p
            })
            .collect();
        let (a, b, c) = (wbar(&base), wbar(&fine), wbar(&nudged));
        let ok: Vec<(f64, f64)> = a
            .iter()
            .zip(&b)
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|(&x, &y)| (x, y))
            .collect();
        assert!(
            ok.len() as u64 >= samples * 99 / 100,
            "{} diverged",
            samples as usize - ok.len()
        );
        let mut sa: Vec<f64> = ok.iter().map(|p| p.0).collect();
        let mut sb: Vec<f64> = ok.iter().map(|p| p.1).collect();
        sa.sort_by(f64::total_cmp);
        sb.sort_by(f64::total_cmp);
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let mut pair: Vec<f64> = ok
            .iter()
            .filter(|p| p.1 > 0.0)
            .map(|p| ((p.0 - p.1) / p.1).abs())
            .collect();
        pair.sort_by(f64::total_cmp);
        eprintln!(
            "{}: pairwise |ΔW̄|/W̄ median {:.2} %, 90 % {:.2} %",
            pc.id.case,
            100.0 * quantile(&pair, 0.5),
            100.0 * quantile(&pair, 0.9)
        );
        let mut sc: Vec<f64> = c.iter().copied().filter(|x| x.is_finite()).collect();
        sc.sort_by(f64::total_cmp);
        eprintln!(
            "  floor, dt (1 − 1e-5) against dt: mean {:+.2} %, q05 {:+.2} %, q50 {:+.2} %, q95 {:+.2} %",
            100.0 * (mean(&sc) / mean(&sa) - 1.0),
            100.0 * (quantile(&sc, 0.05) / quantile(&sa, 0.05) - 1.0),
            100.0 * (quantile(&sc, 0.5) / quantile(&sa, 0.5) - 1.0),
            100.0 * (quantile(&sc, 0.95) / quantile(&sa, 0.95) - 1.0),
        );
        for (what, x, y) in [
            ("mean", mean(&sa), mean(&sb)),
            ("q05", quantile(&sa, 0.05), quantile(&sb, 0.05)),
            ("q50", quantile(&sa, 0.5), quantile(&sb, 0.5)),
            ("q95", quantile(&sa, 0.95), quantile(&sb, 0.95)),
        ] {
            let d = (x - y) / y;
            worst = worst.max(d.abs());
            eprintln!(
                "  {what}: {:.4} mW at dt, {:.4} mW at dt/4, {:+.2} %",
                1e3 * x,
                1e3 * y,
                100.0 * d
            );
        }
    }
    assert!(
        worst <= 0.005,
        "worst relative difference {:.2} % > 0.5 %",
        100.0 * worst
    );
}
