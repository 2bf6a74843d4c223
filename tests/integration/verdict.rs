//! Verdicts that can say no (issue 15 point 2): small throw-away studies made from
//! `tests/fixtures/small.yaml`, run through the binary — every sample failed, a gap typed
//! in millimetres, too few samples.

use crate::support::{Scratch, StudyVariant, read, read_json, small, wearwork};
use serde_json::Value;

/// The words of the report's text (tags, style and the study listing removed).
fn words_of_report(html: &str) -> Vec<String> {
    let mut text = String::new();
    let mut in_tag = false;
    let body = html.split("</style>").last().unwrap_or(html);
    for ch in body.chars() {
        match ch {
            '<' => in_tag = true,
            '>' => {
                in_tag = false;
                text.push(' ');
            }
            c if !in_tag => text.push(c),
            _ => {}
        }
    }
    text.split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(String::from)
        .collect()
}

fn assert_no_nan_inf(html: &str) {
    let w = words_of_report(html);
    for bad in ["NaN", "nan", "inf", "Inf", "infinity"] {
        assert!(!w.iter().any(|x| x == bad), "the report says {bad}");
    }
    assert!(!html.contains('∞'), "the report says ∞");
}

/// Run a study; (exit code, stdout, summary.json case 0, index.html).
fn run(study: &str, scratch: &Scratch, samples: &str) -> (Option<i32>, String, Value, String) {
    let out = scratch.at("out");
    let o = wearwork(&[
        "run",
        study,
        "--samples",
        samples,
        "--threads",
        "2",
        "--out",
        &out,
    ]);
    assert!(!o.stderr.contains("panicked"), "{}", o.describe());
    let summary = read_json(scratch.join("out/summary.json"));
    let html = read(scratch.join("out/index.html"));
    (
        o.code,
        o.stdout.clone() + &o.stderr,
        summary["cases"][0].clone(),
        html,
    )
}

fn first_reason(c: &Value) -> String {
    c["reasons"][0]["text"]
        .as_str()
        .unwrap_or_default()
        .to_string()
}

#[test]
fn every_sample_failed_exits_3_with_no_verdict() {
    let scratch = Scratch::new("verdict-all-failed");
    // the gyration radius in millimetres: every sample diverges
    let study = StudyVariant::small()
        .edits(&[("  r: 0.02", "  r: 25")])
        .write(&scratch, "failed.yaml");
    let (code, text, c, html) = run(&study, &scratch, "6");
    assert_eq!(code, Some(3), "{text}");
    assert_eq!(c["verdict"], "no_verdict", "{c}");
    let r = first_reason(&c);
    assert!(
        r.contains("every one of the 6 samples failed to simulate"),
        "{r}"
    );
    assert!(
        text.contains(&format!("verdict: no verdict: {r}")),
        "{text}"
    );
    assert!(
        text.contains("error: every sample of case c1 failed"),
        "{text}"
    );
    assert!(html.contains(&r), "the verdict box lacks the reason");
    assert_no_nan_inf(&html);
}

#[test]
fn a_gap_in_millimetres_never_touches_and_has_no_verdict() {
    let scratch = Scratch::new("verdict-gap-mm");
    let study = StudyVariant::small()
        .edits(&[
            ("  gap: 0.925e-3", "  gap: 1.2"),
            (
                "g: {uniform: {min: 0.85e-3, max: 1.0e-3}}",
                "g: {uniform: {min: 1.1, max: 1.3}}",
            ),
        ])
        .write(&scratch, "gap.yaml");
    let (code, text, c, html) = run(&study, &scratch, "8");
    assert_eq!(code, Some(0), "{text}");
    assert_eq!(c["verdict"], "no_verdict", "{c}");
    let r = first_reason(&c);
    assert!(r.contains("never touches"), "{r}");
    assert!(
        text.contains(&format!("verdict: no verdict: {r}")),
        "{text}"
    );
    assert!(html.contains(&r));
    assert_no_nan_inf(&html);
    // the density of W̄ ≥ 0 does not extend below 0
    let grid = c["kde"]["grid"].as_array().unwrap();
    assert!(
        grid.iter().all(|g| g.as_f64().unwrap() >= 0.0),
        "{:?}",
        &grid[..3]
    );
}

#[test]
fn four_samples_are_inconclusive() {
    let scratch = Scratch::new("verdict-four");
    let (code, text, c, html) = run(&small(), &scratch, "4");
    assert_eq!(code, Some(0), "{text}");
    assert_eq!(c["verdict"], "inconclusive", "{c}");
    let r = first_reason(&c);
    assert!(
        r.contains("only 4 successful samples, fewer than the 30"),
        "{r}"
    );
    assert!(
        text.contains(&format!("verdict: inconclusive: {r}")),
        "{text}"
    );
    assert!(html.contains(&r));
    assert_no_nan_inf(&html);
}

/// A KDE over-fitted to 30 samples (a bandwidth far too small) has many peaks; one regime,
/// a small spread, and neither the dip test nor the bimodality coefficient finds more than
/// one peak: inconclusive by `peaks_unconfirmed`, with both tests' values in the reason.
/// The motion rule is kept out of it (its smallest group raised to 50 %): these 30
/// samples have a separated group of 2 in orbit turns at a valley near the depth limit,
/// which would make the verdict rest on the robustness check instead.
#[test]
fn unconfirmed_peaks_are_inconclusive_with_their_reason() {
    let scratch = Scratch::new("verdict-peaks-unconfirmed");
    let study = StudyVariant::small()
        .edits(&[(
            "cases:",
            "analysis:\n  bandwidth: {fixed: 0.5}\n  verdict: {min_dominant_regime: 0.5}\ncases:",
        )])
        .write(&scratch, "peaks.yaml");
    let (code, text, c, html) = run(&study, &scratch, "30");
    assert_eq!(code, Some(0), "{text}");
    assert_eq!(c["verdict"], "inconclusive", "{c}");
    assert!(c["modes"].as_u64().unwrap() > 2, "{c}");
    let r0 = &c["reasons"][0];
    assert_eq!(r0["rule"], "peaks_unconfirmed", "{c}");
    assert_eq!(r0["pass"], false);
    let (p, bc) = (
        c["dip_p_value"].as_f64().unwrap(),
        c["bimodality_coefficient"].as_f64().unwrap(),
    );
    assert!(p >= 0.05 && bc < 0.555, "p = {p}, BC = {bc}");
    assert_eq!(r0["value"].as_f64(), Some(p));
    let r = first_reason(&c);
    assert!(
        r.contains(&format!(
            "peaks, but neither Hartigan's dip test (p = {p:.3}) nor the bimodality coefficient ({bc:.2}, below 0.555) finds more than one: about 120 samples (4 × 30) would settle it"
        )),
        "{r}"
    );
    assert!(
        text.contains(&format!("verdict: inconclusive: {r}")),
        "{text}"
    );
    // (the apostrophe of "Hartigan's" is escaped in HTML)
    assert!(
        html.contains(&r.replace('\'', "&#x27;")),
        "the verdict box lacks the reason"
    );
    assert_no_nan_inf(&html);
}

/// `drive.r` typed in millimetres (25 m): the time step is well below the stability limit,
/// so `check` does not blame it, names the drive instead, and fails (exit 2) because no
/// case's nominal sample can be simulated.
#[test]
fn check_of_a_radius_in_millimetres_names_the_drive_and_exits_2() {
    let scratch = Scratch::new("verdict-check-r25");
    let study = StudyVariant::small()
        .edits(&[("  r: 0.02", "  r: 25")])
        .write(&scratch, "r25.yaml");
    let o = wearwork(&["check", &study]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(!o.stderr.contains("panicked"), "{}", o.describe());
    let all = o.stdout.clone() + &o.stderr;
    assert!(!all.contains("time step is probably"), "{all}");
    assert!(all.contains("so the time step is not the cause"), "{all}");
    assert!(all.contains("`drive.r` (25 m)"), "{all}");
    assert!(
        o.stderr.contains(
            "error: the nominal sample of case `c1` cannot be simulated, so the study is not usable"
        ),
        "{}",
        o.describe()
    );
    // the per-case line still comes first, on standard output
    assert!(
        o.stdout.contains("nominal sample: could not be simulated"),
        "{}",
        o.describe()
    );
    // the same cause in the run's failed samples
    let (code, _, c, _) = run(&study, &scratch, "4");
    assert_eq!(code, Some(3));
    let r = first_reason(&c);
    assert!(
        r.contains("the time step is not the cause") && !r.contains("probably too large"),
        "{r}"
    );
}
