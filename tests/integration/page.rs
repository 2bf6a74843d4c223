//! What the report's page holds for a signer (issue 30): the motion features and the
//! labelling rules in force, both study hashes, no empty section, marks that stay small
//! in print.

use crate::support::{Scratch, fixture_path, read, small, svg_texts, svgs, wearwork};
use sha2::{Digest, Sha256};
use std::path::Path;

/// `run` of `samples` samples per case on 2 threads into `out`, with `extra` arguments:
/// its standard output.
fn run(study: &Path, out: &Path, samples: u64, extra: &[&str]) -> String {
    let samples = samples.to_string();
    let mut args = vec![
        "run",
        study.to_str().unwrap(),
        "--samples",
        &samples,
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = wearwork(&args);
    assert!(o.status.success(), "{}", o.stderr);
    o.stdout
}

/// SHA-256 in hex, as `sha256sum` prints it.
fn sha256sum(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The page's text between `from` and `to` (both found).
fn between<'a>(html: &'a str, from: &str, to: &str) -> &'a str {
    let a = html.find(from).unwrap_or_else(|| panic!("no `{from}`"));
    let b = a + html[a..]
        .find(to)
        .unwrap_or_else(|| panic!("no `{to}` after `{from}`"));
    &html[a..b]
}

/// The hash of the study file as given, computed here from its bytes (what `sha256sum`
/// shows), is on the title page and in the provenance under that name, beside the hash of
/// the study as run (study.yaml's bytes); `run` prints both, and every page's footer
/// carries both.
#[test]
fn the_page_names_the_file_hash_a_signer_checks() {
    let scratch = Scratch::new("page-hashes");
    let out = scratch.join("out");
    let study = fixture_path("signoff/study.yaml");
    let stdout = run(&study, &out, 8, &["--set", "mu=0.25"]);
    let file = sha256sum(&std::fs::read(&study).unwrap());
    let as_run = sha256sum(&std::fs::read(out.join("study.yaml")).unwrap());
    assert_ne!(file, as_run);
    assert!(
        stdout.contains(&format!("study file as given (sha256sum): {file}"))
            && stdout.contains(&format!("study as run (with overrides): {as_run}")),
        "{stdout}"
    );
    let html = read(out.join("index.html"));
    let title = between(&html, "id=\"title-page\"", "</section>");
    let prov = between(&html, "id=\"provenance\"", "</table>");
    for (part, what) in [(title, "title page"), (prov, "provenance")] {
        assert!(
            part.contains("study file as given (sha256sum)") && part.contains(&file),
            "{what} lacks the file's hash {file}"
        );
        assert!(
            part.contains("study as run (with overrides)") && part.contains(&as_run),
            "{what} lacks the study as run's hash"
        );
    }
    assert!(html.contains(&format!(
        "study file {} · as run {}",
        &file[..12],
        &as_run[..12]
    )));
}

/// A study without `expect:`, `reference:`, sweeps, drift or designs to compare prints
/// none of their sections (nor a link to one), and no section or heading stands empty.
#[test]
fn a_plain_study_prints_no_empty_section() {
    let scratch = Scratch::new("page-no-empty");
    let out = scratch.join("out");
    run(Path::new(&small()), &out, 16, &[]);
    let html = read(out.join("index.html"));
    for absent in [
        "id=\"published\"",
        "Published vs reproduced",
        "href=\"#published\"",
        "id=\"designs\"",
        "id=\"sweep-",
        "id=\"drift-",
        "carries no published expectations",
    ] {
        assert!(!html.contains(absent), "the page has `{absent}`");
    }
    // every section and every h3 has something after its heading
    let body = &html[html.find("<body>").unwrap()..];
    for (k, sec) in body.split("<section").skip(1).enumerate() {
        let sec = &sec[..sec.find("</section>").unwrap_or(sec.len())];
        let after = &sec[sec.find("</h2>").map_or(0, |e| e + 5)..];
        assert!(
            after.contains("<p") || after.contains("<table") || after.contains("<figure"),
            "section {k} is empty: {sec}"
        );
    }
    for h in body.split("</h3>").skip(1) {
        let next = h.trim_start();
        assert!(
            !(next.starts_with("<h2") || next.starts_with("<h3") || next.starts_with("</section")),
            "a heading with nothing under it: {}",
            &next[..next.len().min(80)]
        );
    }
}

/// Every sample keeps its motion features in samples.csv; each case's page has the
/// figure of its samples in a plane of two of them, the thresholds in force named in its
/// caption, and the table of every labelling rule with its value and source; `check`
/// lists the same rules.
#[test]
fn each_case_shows_its_motion_features_and_the_rules_in_force() {
    let scratch = Scratch::new("page-features");
    let out = scratch.join("out");
    run(
        Path::new(&small()),
        &out,
        16,
        &["--set", "regimes.whirl_above=0.9"],
    );
    let header = read(out.join("c1/samples.csv"));
    let header = header.lines().find(|l| !l.starts_with('#')).unwrap();
    for col in [
        "contact_fraction",
        "impacts_per_cycle",
        "orbit_turns_per_cycle",
        "stick_fraction",
        "sliding_speed_m_s",
        "impact_speed_m_s",
    ] {
        assert!(
            header.split(',').any(|c| c == col),
            "samples.csv lacks {col}"
        );
    }
    let html = read(out.join("index.html"));
    let fig = between(&html, "id=\"motion-features-c1\"", "</figure>");
    assert!(fig.contains("<svg") && fig.contains("coloured by the motion regime"));
    assert!(
        fig.contains("the thresholds in force:") || fig.contains("no regime threshold acts"),
        "{fig}"
    );
    let table = between(&html, "id=\"regime-rules-c1\"", "</table>");
    for key in [
        "no_contact_below",
        "rubbing_above",
        "sticking_above",
        "whirl_above",
        "whirl_contact_above",
        "impacting_below",
    ] {
        assert!(
            table.contains(&format!("regimes.{key}")),
            "table lacks {key}"
        );
    }
    assert!(
        table.contains("<td>0.9</td><td class=\"l\">command line</td>"),
        "{table}"
    );
    let o = wearwork(&["check", &small()]);
    assert!(o.status.success(), "{}", o.stderr);
    assert!(
        o.stdout.contains("labelling rules in force"),
        "{}",
        o.stdout
    );
    assert!(
        o.stdout.contains(
            "labelling rules in force: regimes.* no_contact_below 0.001, rubbing_above 0.9, \
             sticking_above 0.5, whirl_above off, whirl_contact_above 0.25, impacting_below 0.1 \
             (all defaults)\n"
        ),
        "{}",
        o.stdout
    );
    assert!(
        o.stdout.contains(
            "verdict rules in force: max_modes 1 (not moved), max_extremes_ratio 5, \
             motion_dip_alpha 0.05, min_dominant_regime 0.95, min_samples 30 (not moved), \
             max_flip_share 0.1, analysis.prominence 0.05; built in: peaks_dip_alpha 0.05, \
             peaks_bc_bimodal 0.555, motion_valley_ratio 0.5; the robustness check moves \
             each ±20 % (shares ±2 points)\n"
        ),
        "{}",
        o.stdout
    );
    // check --set previews the rules as `run --set` would run them (review of issue 30:
    // check took no --set although its line names "command line" values)
    let o = wearwork(&["check", &small(), "--set", "regimes.whirl_above=0.9"]);
    assert!(o.status.success(), "{}", o.stderr);
    assert!(
        o.stdout.contains("whirl_above 0.9 (command line)"),
        "{}",
        o.stdout
    );
    let paper = wearwork(&["check"]);
    assert!(
        paper.stdout.contains("whirl_above 0.98 (study)"),
        "{}",
        paper.stdout
    );
}

/// Every parameter the verdict rests on is on the page, in each case's table of verdict
/// rules: its value, default, source (a `--set` one is "command line") and how the
/// robustness check moves it; and the verdict's reasons end with the robustness sentence
/// (it holds within ±20 %, or names the parameter and the value where it flips).
#[test]
fn each_case_lists_the_verdict_rules_and_their_robustness() {
    let scratch = Scratch::new("page-verdict-rules");
    let out = scratch.join("out");
    run(
        Path::new(&small()),
        &out,
        40,
        &["--set", "analysis.verdict.max_extremes_ratio=7"],
    );
    let html = read(out.join("index.html"));
    let table = between(&html, "id=\"verdict-rules-c1\"", "</table>");
    for key in [
        "analysis.verdict.max_modes",
        "analysis.verdict.max_extremes_ratio",
        "analysis.verdict.motion_dip_alpha",
        "analysis.verdict.min_dominant_regime",
        "analysis.verdict.min_samples",
        "analysis.verdict.max_flip_share",
        "analysis.prominence",
        "peaks_dip_alpha (built in)",
        "peaks_bc_bimodal (built in)",
        "motion_valley_ratio (built in)",
    ] {
        assert!(
            table.contains(&format!("<code>{key}</code>")),
            "table lacks {key}: {table}"
        );
    }
    assert!(
        table.contains(
            "<td>7</td><td>5</td><td class=\"l\">command line</td><td class=\"l\">±20 %</td>"
        ),
        "{table}"
    );
    assert!(table.contains("not moved: an integer"), "{table}");
    let badge = between(&html, "id=\"verdict-c1\"", "</ul>");
    // 40 samples of c1 are suitable with W̄'s extremes 1.8 apart, far from the limit 7
    assert!(
        badge.contains("<span class=\"word\">suitable</span>"),
        "{badge}"
    );
    assert!(
        badge.contains("the verdict holds for every rule parameter within ±20 %"),
        "{badge}"
    );
}

/// The scatter figures' points are opaque round-capped dots, not translucent circles: a
/// printed PDF makes a transparency group of every translucent element and 16 Bézier
/// segments of every circle (the paper study's PDF was 5.8 MB of them). Only the legend's
/// few symbols stay circles.
#[test]
fn scatter_points_print_small() {
    let scratch = Scratch::new("page-dots");
    let out = scratch.join("out");
    run(Path::new(&small()), &out, 40, &[]);
    let html = read(out.join("index.html"));
    let scatters: Vec<&str> = svgs(&html)
        .into_iter()
        .filter(|s| s.contains("versus") || s.contains("Samples by"))
        .collect();
    assert!(scatters.len() >= 3, "{} scatter figures", scatters.len());
    for s in scatters {
        let legend = svg_texts(s).iter().filter(|t| t.ends_with(')')).count();
        let dots = s.matches("h0\"").count();
        assert!(dots > 0, "no dot drawn");
        assert!(
            s.matches("<circle").count() <= legend,
            "{} circles for {legend} legend entries",
            s.matches("<circle").count()
        );
        assert!(s.matches("opacity=\"0.").count() <= legend);
    }
}
