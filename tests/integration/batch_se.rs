//! Issue 32 point 3 (second half): each sample's batch-means standard error of W̄ over the
//! averaging window (docs/MODEL.md §4.1a) — against an independent computation from the
//! recorded history, zero without contact, near zero for a steady motion, bit for bit in
//! every lane kernel, flagged in the report and summary.json above
//! `analysis.batch_se_max_pct`, and that key refused when it is not a positive number.

use crate::support::{Scratch, bad_input, read, read_json, small, wearwork};
use std::f64::consts::PI;
use wearwork::dynamics::params::{Component, DriveParams, HarmonicParams, Params};
use wearwork::dynamics::{self, NoHistory, Options, VecHistory};
use wearwork::study::{self, DELAUNE2000};

fn paper_case(name: &str, t_end: f64, t_avg: f64) -> Params {
    let s = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
    let mut p = s.case(name, &[]).unwrap().nominal_params();
    p.time.t_end = t_end;
    p.time.t_avg = t_avg;
    p
}

/// The relative batch-means SE of W̄ recomputed here from the history of every window
/// step (F_n and v_t as recorded): 10 batches by step count, the last taking the
/// remainder, SE = sd(batch means)/√10 with sd over 9, over the window's W̄.
fn independent_se(p: &Params) -> (f64, f64, f64) {
    let (n, i0) = p.time.steps();
    let mut h = VecHistory::new(p, 0.0, p.time.t_end, n + 10);
    let run = dynamics::simulate(p, &Options::default(), &mut h).unwrap();
    assert_eq!(h.every, 1, "every step recorded");
    // the window's steps: k + 1 > i0, the row at t = (k + 1) dt
    let w: Vec<f64> = h
        .rows
        .iter()
        .filter(|r| (r.t / p.time.dt).round() as usize > i0)
        .map(|r| r.f_n * r.v_t.abs())
        .collect();
    assert_eq!(w.len(), n - i0, "one row per window step");
    let size = w.len() / 10;
    let means: Vec<f64> = (0..10)
        .map(|b| {
            let end = if b == 9 { w.len() } else { (b + 1) * size };
            let batch = &w[b * size..end];
            batch.iter().sum::<f64>() / batch.len() as f64
        })
        .collect();
    let m = means.iter().sum::<f64>() / 10.0;
    let sd = (means.iter().map(|x| (x - m).powi(2)).sum::<f64>() / 9.0).sqrt();
    let wbar = w.iter().sum::<f64>() / w.len() as f64;
    (
        run.outputs.wbar_batch_se_rel,
        (sd / 10f64.sqrt()) / wbar,
        run.outputs.contact_fraction,
    )
}

/// The kernel's relative SE equals the one recomputed from the recorded history within
/// 1e-9 relative (the rounding of the sums only), on two samples of the paper's cases with
/// contact, one with a window whose step count is not a multiple of 10.
#[test]
fn batch_se_matches_an_independent_computation_from_the_history() {
    for (case, t_end, t_avg) in [("case1", 0.6, 0.3), ("case2", 0.7, 0.40003)] {
        let p = paper_case(case, t_end, t_avg);
        let (n, i0) = p.time.steps();
        let (kernel, ours, contact) = independent_se(&p);
        assert!(contact > 0.0, "{case}: no contact");
        assert!(kernel > 0.0 && kernel.is_finite(), "{case}: {kernel}");
        let rel = (kernel - ours).abs() / ours;
        eprintln!("{case}: relative SE {kernel:e}, recomputed {ours:e}, {rel:e} apart");
        assert!(
            rel < 1e-9,
            "{case} ({} window steps): kernel {kernel:e}, recomputed {ours:e}, {rel:e} apart",
            n - i0
        );
    }
}

/// One mode (f = 20 Hz, ξ = 20 %: its transient gone within the first second) driven by a
/// harmonic force.
fn harmonic(gap: f64, amplitude_n: f64, y_phase_deg: f64) -> Params {
    let mut p = paper_case("case1", 3.0, 1.0);
    p.basis.modes.truncate(1);
    let m = &mut p.basis.modes[0];
    let w = 2.0 * PI * 20.0;
    m.f_hz = 20.0;
    m.k_n_per_m = m.m_kg * w * w;
    m.xi = 0.2;
    p.contact.gap = gap;
    p.contact.x0 = 0.0;
    p.contact.y0 = 0.0;
    p.drive = DriveParams::Harmonic(HarmonicParams {
        f_hz: 25.0,
        fx: Component {
            amplitude_n,
            phase_rad: 0.0,
        },
        fy: Component {
            amplitude_n,
            phase_rad: y_phase_deg.to_radians(),
        },
        harmonics: Vec::new(),
    });
    // no friction: the force's whirl is a circular orbit pressed on the ring
    p.friction.mu_d = 0.0;
    p.friction.mu_s = 0.0;
    // 25 Hz: a period of 40 ms, 5 periods per batch of the 2-s window
    p.time.dt = 2.0e-5;
    p
}

/// A gap no motion reaches: W̄ = 0 and its SE 0 (not NaN), not flagged. A steady
/// periodic contact motion (a rotating harmonic force whirling the tube round the
/// support, the window a whole number of periods per batch after the transient has
/// decayed): the relative SE is near 0.
#[test]
fn no_contact_gives_zero_and_a_steady_motion_near_zero() {
    let free = dynamics::simulate(
        &harmonic(0.5, 1.0, 90.0),
        &Options::default(),
        &mut NoHistory,
    )
    .unwrap()
    .outputs;
    assert_eq!((free.wbar_w, free.contact_fraction), (0.0, 0.0));
    assert_eq!(free.wbar_batch_se_rel.to_bits(), 0f64.to_bits());
    let p = harmonic(0.925e-3, 12.0, 90.0);
    let steady = dynamics::simulate(&p, &Options::default(), &mut NoHistory)
        .unwrap()
        .outputs;
    assert!(
        steady.wbar_w > 0.0 && steady.contact_fraction > 0.99,
        "whirling in contact: {steady:?}"
    );
    eprintln!("steady whirl: relative SE {:e}", steady.wbar_batch_se_rel);
    assert!(
        steady.wbar_batch_se_rel < 1e-9,
        "steady: relative SE {:e}",
        steady.wbar_batch_se_rel
    );
}

/// Every lane kernel gives the scalar reference's standard error bit for bit (through
/// the whole outputs, on a ring, flat bars and two supports, in one batch) — and the
/// value is not trivially 0 there.
#[test]
fn batch_se_is_bit_identical_in_every_lane_kernel() {
    use wearwork::dynamics::params::{OtherSupport, Shape};
    let mut ps = Vec::new();
    for i in 0..9 {
        let mut p = paper_case(if i % 2 == 0 { "case1" } else { "case2" }, 0.5, 0.2);
        p.friction.mu_d = 0.15 + 0.01 * i as f64;
        p.friction.mu_s = p.friction.mu_d;
        match i / 3 {
            0 => {}
            1 => p.contact.shape = Shape::FlatBars { angle_rad: 0.4 },
            _ => {
                let mut g = OtherSupport {
                    name: "guide".into(),
                    phi: p.basis.modes.iter().map(|m| 0.5 * m.phi_contact).collect(),
                    contact: p.contact.clone(),
                    friction: p.friction.clone(),
                };
                g.contact.gap = 0.8 * p.contact.gap;
                p.others.push(g);
            }
        }
        ps.push(p);
    }
    let single: Vec<_> = ps
        .iter()
        .map(|p| dynamics::simulate(p, &Options::default(), &mut NoHistory).unwrap())
        .collect();
    assert!(
        single.iter().all(|r| r.outputs.wbar_batch_se_rel > 0.0),
        "{:?}",
        single
            .iter()
            .map(|r| r.outputs.wbar_batch_se_rel)
            .collect::<Vec<_>>()
    );
    for kernel in dynamics::LaneKernel::ALL {
        if !kernel.available() {
            eprintln!("SKIPPED: {} is not available here", kernel.name());
            continue;
        }
        let refs: Vec<&Params> = ps.iter().collect();
        for (i, (b, s)) in dynamics::simulate_batch_on(kernel, &refs)
            .iter()
            .zip(&single)
            .enumerate()
        {
            let b = b.as_ref().unwrap();
            assert_eq!(
                b.outputs.wbar_batch_se_rel.to_bits(),
                s.outputs.wbar_batch_se_rel.to_bits(),
                "sample {i} on {}",
                kernel.name()
            );
            assert_eq!(b, s, "sample {i} on {}", kernel.name());
        }
    }
}

/// A run of the small study: samples.csv has `wbar_se_pct`; at a limit of 0.001 % every
/// sample is flagged in the report and in summary.json, at 1e9 % none is, each with its
/// sentence (never NaN or inf in words).
#[test]
fn the_flag_is_in_the_report_and_the_summary() {
    let scratch = Scratch::new("batch-se-flag");
    for (limit, flagged) in [("0.001", true), ("1e9", false)] {
        let out = scratch.join(&format!("out-{flagged}"));
        let o = wearwork(&[
            "run",
            &small(),
            "--samples",
            "3",
            "--threads",
            "2",
            "--set",
            &format!("analysis.batch_se_max_pct={limit}"),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", o.stderr);
        let csv = read(out.join("c1").join("samples.csv"));
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let k = header.iter().position(|c| *c == "wbar_se_pct").unwrap();
        assert_eq!(header[k + 1], "regime");
        let values: Vec<f64> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
            .collect();
        assert_eq!(values.len(), 3);
        let max = values.iter().cloned().fold(0.0, f64::max);
        assert!(max > 0.001, "{values:?}");
        let summary = read_json(out.join("summary.json"));
        let b = &summary["cases"][0]["batch_se"];
        assert_eq!(b["max_pct"].as_f64(), Some(max), "{b}");
        assert_eq!(b["samples"].as_u64(), Some(3), "{b}");
        let html = read(out.join("index.html"));
        let p = html
            .split("id=\"batch-se-c1\">")
            .nth(1)
            .and_then(|s| s.split("</p>").next())
            .unwrap_or_else(|| panic!("no batch-se paragraph in the report"));
        assert!(!p.contains("NaN") && !p.contains("inf"), "{p}");
        if flagged {
            assert_eq!(b["flagged"].as_u64(), Some(3), "{b}");
            assert!(p.contains("3 of the 3 samples exceed 0.001 %"), "{p}");
            assert!(p.contains("may be too short"), "{p}");
            assert!(html.contains("class=\"batch-se flagged\""));
        } else {
            assert_eq!(b["flagged"].as_u64(), Some(0), "{b}");
            assert!(p.contains("none of the 3 samples exceeds"), "{p}");
            assert!(p.contains("the largest is"), "{p}");
            assert!(!p.contains("too short"), "{p}");
        }
    }
}

/// `simulate --json` gives the sample's standard error (in % and as a fraction).
#[test]
fn simulate_json_gives_the_standard_error() {
    let o = wearwork(&["simulate", &small(), "--case", "c1", "--json"]);
    assert!(o.status.success(), "{}", o.stderr);
    let v: serde_json::Value = serde_json::from_str(&o.stdout).unwrap();
    let pct = v["wbar_se_pct"].as_f64().unwrap();
    let rel = v["wbar_batch_se_rel"].as_f64().unwrap();
    assert!(pct > 0.0 && pct == 100.0 * rel, "{v}");
}

/// `analysis.batch_se_max_pct` not a positive number: refused at check with its file,
/// line and column, exit 2.
#[test]
fn a_bad_batch_se_limit_is_refused() {
    let scratch = Scratch::new("batch-se-bad");
    let text = read(small());
    for (value, message) in [
        ("0", "must be a positive number, got 0"),
        ("-2", "must be a positive number, got -2"),
        ("five", "analysis.batch_se_max_pct"),
    ] {
        let f = scratch.join(&format!("bad-{value}.yaml"));
        std::fs::write(
            &f,
            format!("{text}\nanalysis:\n  batch_se_max_pct: {value}\n"),
        )
        .unwrap();
        let f = f.to_str().unwrap().to_string();
        let o = bad_input(&["check", &f]);
        let head = o.stderr.lines().next().unwrap_or_default();
        assert!(
            head.starts_with(&format!("error: {f}:")) && head.contains(message),
            "{value}: {head}"
        );
        let pos = head.strip_prefix(&format!("error: {f}:")).unwrap();
        let mut nums = pos.split(':');
        assert!(
            nums.next().is_some_and(|x| x.parse::<u32>().is_ok())
                && nums.next().is_some_and(|x| x.parse::<u32>().is_ok()),
            "{value}: no line:column in {head}"
        );
    }
}
