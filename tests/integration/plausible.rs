//! Plausibility warnings (`src/study/plausible.rs`): located on stderr by `check` and at
//! the start of `run`, never an error; silenced by name; the nominal-sample preview of
//! `check`. The studies are `tests/fixtures/small.yaml` with one value changed.

use crate::support::{Scratch, StudyVariant, bad_input, ok, read, small, study, wearwork};
use std::path::Path;

/// The case draws g in small.yaml: without it, the study's own gap is the case's.
const NO_RANDOM_G: (&str, &str) = ("      g: {uniform: {min: 0.85e-3, max: 1.0e-3}}\n", "");

fn warnings(stderr: &str) -> Vec<&str> {
    stderr
        .lines()
        .filter(|l| l.starts_with("warning: "))
        .collect()
}

#[test]
fn a_gap_in_millimetres_warns_at_its_line_and_never_touches() {
    let t = Scratch::new("plausible_gap");
    let f = StudyVariant::small()
        .edits(&[("gap: 0.925e-3", "gap: 1.2"), NO_RANDOM_G])
        .write(&t, "gap.yaml");
    let o = ok(&["check", &f]);
    let w = warnings(&o.stderr);
    assert_eq!(w.len(), 1, "{}", o.describe());
    assert!(
        w[0].starts_with(&format!(
            "warning: {f}:12:3: `support.gap`: value 1.2 m is outside the plausible range of the diametral gap g (plausible: at most 0.01 m = 10 mm;"
        )) && w[0].contains("[rule `gap_above_10mm`"),
        "{}",
        o.describe()
    );
    assert_eq!(o.stderr.lines().count(), 1, "{}", o.describe());
    // the preview: the case's line, then its nominal sample, which never touches
    let lines: Vec<&str> = o.stdout.lines().collect();
    assert!(lines[1].starts_with("  c1: "), "{}", o.describe());
    assert!(
        lines[2]
            .starts_with("    nominal sample: contact 0.0 % of the time, no_contact, W̄ 0.00 mW"),
        "{}",
        o.describe()
    );
    assert!(
        lines[3].starts_with(
            "    the nominal sample never touches the support: the gap (radial clearance g/2 = 600.0000 mm) is larger than its displacement (at most "
        ),
        "{}",
        o.describe()
    );
}

#[test]
fn a_random_gap_in_millimetres_warns_at_the_variable() {
    let t = Scratch::new("plausible_random_gap");
    let f = StudyVariant::small()
        .edits(&[(
            "g: {uniform: {min: 0.85e-3, max: 1.0e-3}}",
            "g: {uniform: {min: 1.0, max: 1.2}}",
        )])
        .write(&t, "g.yaml");
    let o = ok(&["check", &f]);
    let w = warnings(&o.stderr);
    assert_eq!(w.len(), 1, "{}", o.describe());
    assert!(
        w[0].starts_with(&format!(
            "warning: {f}:31:7: `cases[0].random.g`: case `c1`: the range of `g`, uniform [1, 1.2], reaches 1 m, outside the plausible range of the diametral gap g (plausible: at most 0.01 m = 10 mm;"
        )),
        "{}",
        o.describe()
    );
}

#[test]
fn a_radius_in_millimetres_warns_at_drive_r() {
    let t = Scratch::new("plausible_r");
    let f = StudyVariant::small()
        .edits(&[("r: 0.02", "r: 25")])
        .write(&t, "r.yaml");
    // the warning does not change the exit code; the nominal sample, which diverges with
    // r = 25 m, does: a study no case of which can be simulated fails `check` (exit 2)
    let o = wearwork(&["check", &f]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(
        o.stderr
            .contains("error: the nominal sample of case `c1` cannot be simulated"),
        "{}",
        o.describe()
    );
    let w = warnings(&o.stderr);
    assert_eq!(w.len(), 1, "{}", o.describe());
    assert!(
        w[0].starts_with(&format!(
            "warning: {f}:19:3: `drive.r`: value 25 m is outside the plausible range of the gyration radius r of the eccentric masses (plausible: at most 0.2 m;"
        )) && w[0].contains("[rule `radius_above_0.2m`"),
        "{}",
        o.describe()
    );
}

#[test]
fn a_silenced_warning_is_not_printed_and_the_report_lists_it() {
    let t = Scratch::new("plausible_silence");
    let silence = "plausibility:\n  silence: [gap_above_10mm]\ncases:";
    let f = StudyVariant::small()
        .edits(&[
            ("gap: 0.925e-3", "gap: 1.2"),
            NO_RANDOM_G,
            ("cases:", silence),
        ])
        .write(&t, "silenced.yaml");
    let o = ok(&["check", &f]);
    assert_eq!(o.stderr, "", "{}", o.describe());
    // the report of a run of a plausible study that silences the rule lists it
    let f = StudyVariant::small()
        .edits(&[("cases:", silence)])
        .write(&t, "run.yaml");
    let dir = t.at("out");
    let o = ok(&["run", &f, "--samples", "8", "--threads", "1", "--out", &dir]);
    assert_eq!(o.stderr, "", "{}", o.describe());
    let html = read(Path::new(&dir).join("index.html"));
    assert!(
        html.contains("plausibility warning `gap_above_10mm`")
            && html.contains("silenced by the study"),
        "the report's assumptions do not list the silenced warning"
    );
}

#[test]
fn an_unknown_silenced_name_is_an_error_with_its_line() {
    let t = Scratch::new("plausible_unknown");
    let f = StudyVariant::small()
        .edits(&[(
            "cases:",
            "plausibility: {silence: [gap_above_10mm, gap_in_mm]}\ncases:",
        )])
        .write(&t, "unknown.yaml");
    let never = t.at("never");
    for args in [vec!["check", &f], vec!["run", &f, "--out", &never]] {
        let o = bad_input(&args);
        assert!(
            o.stderr.starts_with(&format!(
                "error: {f}:27:42: `plausibility.silence[1]`: no plausibility warning is named `gap_in_mm` (expected one of gap_above_10mm, radius_above_0.2m, "
            )),
            "{}",
            o.describe()
        );
    }
    assert!(!Path::new(&t.at("never")).exists());
}

#[test]
fn run_prints_the_warnings_of_check_before_it_starts() {
    let t = Scratch::new("plausible_run");
    // 1 s is 15.65 periods of the lowest f (15.65 Hz), the last 0.5 s 7.8
    let f = StudyVariant::small()
        .edits(&[("t_end: 2.0", "t_end: 1.0"), ("t_avg: 1.0", "t_avg: 0.5")])
        .write(&t, "short.yaml");
    let checked = ok(&["check", &f]);
    let w = warnings(&checked.stderr);
    assert_eq!(w.len(), 2, "{}", checked.describe());
    assert!(
        w[0].starts_with(&format!("warning: {f}:25:3: `time.t_end`: case `c1`: t_end 1 s is 15.7 drive periods at f = 15.65 Hz, the low end of `f`, outside the plausible range of the simulated time t_end (plausible: at least 20 drive periods (20 / f);"))
            && w[1].starts_with(&format!("warning: {f}:26:3: `time.t_avg`: case `c1`: the averaging window t_end − t_avg 0.5 s is 7.8 drive periods"))
            && w[1].contains("[rule `window_below_10_periods`"),
        "{}",
        checked.describe()
    );
    let o = ok(&[
        "run",
        &f,
        "--samples",
        "4",
        "--threads",
        "1",
        "--out",
        &t.at("out"),
    ]);
    assert!(
        o.stderr.starts_with(&checked.stderr),
        "run's stderr should start with check's warnings: {}",
        o.describe()
    );
}

#[test]
fn shipped_studies_print_no_plausibility_warning() {
    let mut names: Vec<String> = std::fs::read_dir(study(""))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".yaml"))
        .collect();
    names.sort();
    assert!(names.len() >= 6, "{names:?}");
    for n in &names {
        let o = ok(&["check", &study(n)]);
        assert_eq!(o.stderr, "", "{n}: {}", o.describe());
    }
    let o = ok(&["check"]);
    assert_eq!(o.stderr, "", "{}", o.describe());
}

/// The report states the plausibility warnings of the study as run (a value set on the
/// command line included), and says so when there are none.
#[test]
fn the_report_states_the_plausibility_warnings() {
    let t = Scratch::new("plausible_report");
    let dir = t.at("out");
    let s = small();
    let o = crate::support::wearwork(&[
        "run",
        &s,
        "--samples",
        "4",
        "--threads",
        "1",
        "--set",
        "drive.r=25",
        "--out",
        &dir,
    ]);
    assert!(
        o.stderr.contains("`drive.r`: value 25 m"),
        "{}",
        o.describe()
    );
    let html = read(Path::new(&dir).join("index.html"));
    let i = html
        .find("<ul class=\"plausibility\"")
        .expect("no plausibility list in the report");
    let list = &html[i..i + html[i..].find("</ul>").unwrap()];
    assert!(
        list.contains("drive.r") && list.contains("value 25 m is outside the plausible range"),
        "{list}"
    );
    let dir = t.at("plain");
    ok(&["run", &s, "--samples", "4", "--threads", "1", "--out", &dir]);
    let html = read(Path::new(&dir).join("index.html"));
    assert!(
        html.contains("<p id=\"plausibility\">Every value the plausibility rules check is within its usual range"),
        "the report of a plausible study does not say so"
    );
}
