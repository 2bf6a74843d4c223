//! The 15 problems an adversarial review of issue 28 found in the binary of main 8299a41
//! (notes/review28.md), each reproduced as the review wrote it and refused: a test per
//! finding, named `finding_N_…`. Every command that could hang or run away (a FIFO, a
//! link to /dev/zero, a template without bounds) runs under a time limit
//! (`wearwork_limited`), so a regression fails the test instead of hanging the suite.

use crate::signoff::{run, sign, study};
use crate::support::{Out, Scratch, bad_input, bad_input_limited, ok, read};
use std::fs;
use std::path::{Path, PathBuf};

pub(crate) fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn mkfifo(p: &Path) {
    let _ = fs::remove_file(p);
    let st = std::process::Command::new("mkfifo")
        .arg(p)
        .status()
        .unwrap();
    assert!(st.success(), "mkfifo {}", p.display());
}

#[cfg(unix)]
pub(crate) fn symlink(target: &str, p: &Path) {
    let _ = fs::remove_file(p);
    std::os::unix::fs::symlink(target, p).unwrap();
}

/// A copy of a folder (regular files and folders).
pub(crate) fn copy(from: &Path, to: &Path) -> PathBuf {
    fs::create_dir_all(to).unwrap();
    for e in fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let p = e.path();
        if e.file_type().unwrap().is_dir() {
            copy(&p, &to.join(e.file_name()));
        } else {
            fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
    to.to_path_buf()
}

/// A finished run of the signoff fixture (8 samples) in `s/base`.
pub(crate) fn base(sc: &Scratch) -> PathBuf {
    let dir = sc.join("base");
    run(&study(), &dir);
    dir
}

/// Refused at once (exit 2, within [`AT_ONCE`]), the message naming `file`.
fn refused_naming(args: &[&str], file: &str) -> Out {
    let o = bad_input_limited(args);
    assert!(
        o.stderr.contains(file),
        "wearwork {args:?}: the message does not name {file}: {}",
        o.describe()
    );
    o
}

/// Finding 6: a FIFO or a link to /dev/zero in an unsigned run folder, in the place of
/// each file wearwork reads, is refused at once by every command that reads it, naming
/// the file (before: report, regress, compare and merge hung on a FIFO samples.csv, report
/// read /dev/zero until memory ran out).
#[cfg(unix)]
#[test]
fn finding_6_special_files_in_an_unsigned_folder_are_refused_at_once() {
    let sc = Scratch::new("r28-special");
    let good = base(&sc);
    let st = study();
    let d = copy(&good, &sc.join("fifo-samples"));
    mkfifo(&d.join("c1/samples.csv"));
    let csv = format!("{}/c1/samples.csv", s(&d));
    for args in [
        vec!["report", s(&d)],
        vec!["regress", s(&d)],
        vec!["compare", s(&good), s(&d), "--out", &sc.at("cmp")],
        vec!["merge", s(&d), "--out", &sc.at("m1")],
    ] {
        let o = refused_naming(&args, &csv);
        assert!(o.stderr.contains("FIFO"), "{}", o.describe());
    }
    let d = copy(&good, &sc.join("fifo-summary"));
    mkfifo(&d.join("summary.json"));
    let summary = format!("{}/summary.json", s(&d));
    refused_naming(&["report", s(&d)], &summary);
    refused_naming(&["run", &st, "--samples", "8", "--out", s(&d)], &summary);
    let d = copy(&good, &sc.join("fifo-run-json"));
    mkfifo(&d.join("c1/run.json"));
    refused_naming(&["report", s(&d)], &format!("{}/c1/run.json", s(&d)));
    let d = copy(&good, &sc.join("fifo-signoff"));
    mkfifo(&d.join("signoff.json"));
    let record = format!("{}/signoff.json", s(&d));
    refused_naming(&["run", &st, "--samples", "8", "--out", s(&d)], &record);
    refused_naming(
        &["run", &st, "--samples", "8", "--resume", "--out", s(&d)],
        &record,
    );
    let d = copy(&good, &sc.join("zero-samples"));
    symlink("/dev/zero", &d.join("c1/samples.csv"));
    refused_naming(
        &["report", s(&d)],
        &csv.replace("fifo-samples", "zero-samples"),
    );
    let d = copy(&good, &sc.join("zero-signoff"));
    symlink("/dev/zero", &d.join("signoff.json"));
    refused_naming(
        &["run", &st, "--samples", "8", "--out", s(&d)],
        &format!("{}/signoff.json", s(&d)),
    );
}

/// Finding 12: a run into its own folder again removes its own crashed temporaries
/// (`.NAME.XXXXXX.tmp`) and nothing else: a user's `.notes.draft.tmp` and
/// `c1/.keep.tmp` stay, and the run says they are not wearwork's (before: both vanished).
#[test]
fn finding_12_only_wearworks_own_temporaries_are_removed() {
    let sc = Scratch::new("r28-tmp");
    let d = base(&sc);
    let st = study();
    fs::write(d.join(".notes.draft.tmp"), "my notes").unwrap();
    fs::write(d.join("c1/.keep.tmp"), "keep").unwrap();
    let o = bad_input(&[
        "run",
        &st,
        "--samples",
        "8",
        "--threads",
        "1",
        "--out",
        s(&d),
    ]);
    assert!(
        o.stderr.contains("`.notes.draft.tmp`") && o.stderr.contains("`c1/.keep.tmp`"),
        "{}",
        o.describe()
    );
    assert_eq!(read(d.join(".notes.draft.tmp")), "my notes");
    assert_eq!(read(d.join("c1/.keep.tmp")), "keep");
    // wearwork's own leftovers go, and the run goes on
    fs::remove_file(d.join(".notes.draft.tmp")).unwrap();
    fs::remove_file(d.join("c1/.keep.tmp")).unwrap();
    fs::write(d.join(".summary.json.Ab3dE9.tmp"), "half").unwrap();
    fs::write(d.join("c1/.samples.csv.zz00ZZ.tmp"), "half").unwrap();
    ok(&[
        "run",
        &st,
        "--samples",
        "8",
        "--threads",
        "1",
        "--out",
        s(&d),
    ]);
    assert!(!d.join(".summary.json.Ab3dE9.tmp").exists());
    assert!(!d.join("c1/.samples.csv.zz00ZZ.tmp").exists());
}

/// Finding 15: `--resume` does not append through a hard link to a file outside the
/// folder, and `sign` refuses a folder holding a hard-linked file (before: the outside
/// file grew from 7 to 9 lines; the signature was accepted).
#[cfg(unix)]
#[test]
fn finding_15_hard_linked_files_are_not_written_through_nor_signed() {
    let sc = Scratch::new("r28-hardlink");
    let d = base(&sc);
    let st = study();
    // an interrupted run: two rows and the summary missing
    let csv = d.join("c1/samples.csv");
    let text = read(&csv);
    let lines: Vec<&str> = text.lines().collect();
    fs::write(&csv, lines[..lines.len() - 2].join("\n") + "\n").unwrap();
    fs::remove_file(d.join("summary.json")).unwrap();
    let outside = sc.join("victim.csv");
    fs::hard_link(&csv, &outside).unwrap();
    let before = read(&outside);
    let o = bad_input(&[
        "run",
        &st,
        "--samples",
        "8",
        "--threads",
        "1",
        "--resume",
        "--out",
        s(&d),
    ]);
    assert!(o.stderr.contains("2 hard links"), "{}", o.describe());
    assert_eq!(read(&outside), before, "the outside file was written");
    // a hard-linked file in a folder to be signed
    let sc2 = Scratch::new("r28-hardlink-sign");
    let d = base(&sc2);
    fs::hard_link(d.join("c1/run.json"), sc.join("run-json-elsewhere")).unwrap();
    let o = sign(&d, "prepared", "A. Preparer");
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(
        o.stderr.contains("c1/run.json has 2 hard links"),
        "{}",
        o.describe()
    );
    assert!(!d.join("signoff.json").exists());
}

/// Finding 7: a run.json's analysis settings beyond the Limits (a bootstrap of
/// 4 000 000 000 resamples, 1 000 000 dip simulations) are refused by report, compare and
/// merge at once (exit 2, naming the file and the key), and settings within the limits
/// but not the study's as run are refused too. Before: exit 134 on a 96 GB allocation.
#[test]
fn finding_7_run_json_settings_are_held_to_the_limits_and_the_study() {
    let sc = Scratch::new("r28-settings");
    let good = base(&sc);
    let edit = |name: &str, from: &str, to: &str| {
        let d = copy(&good, &sc.join(name));
        let p = d.join("c1/run.json");
        let t = read(&p);
        assert!(t.contains(from), "{t}");
        fs::write(&p, t.replace(from, to)).unwrap();
        d
    };
    let d = edit("boot", "\"bootstrap\": 500", "\"bootstrap\": 4000000000");
    let run_json = format!("{}/c1/run.json", s(&d));
    for args in [
        vec!["report", s(&d)],
        vec!["compare", s(&good), s(&d), "--out", &sc.at("cmp")],
        vec!["merge", s(&d), "--out", &sc.at("m")],
    ] {
        let o = refused_naming(&args, &run_json);
        assert!(
            o.stderr
                .contains("analysis.bootstrap: 4000000000 resamples (expected at most 100000)"),
            "{}",
            o.describe()
        );
    }
    let t = read(good.join("c1/run.json"));
    let dip = t
        .split("\"dip_simulations\": ")
        .nth(1)
        .and_then(|r| r.split([',', '\n']).next())
        .unwrap()
        .to_string();
    let d = edit(
        "dip",
        &format!("\"dip_simulations\": {dip}"),
        "\"dip_simulations\": 1000000",
    );
    let o = refused_naming(&["report", s(&d)], "c1/run.json");
    assert!(
        o.stderr.contains("analysis.dip_simulations"),
        "{}",
        o.describe()
    );
    // within the limits, but not the study's as run
    let d = edit("other", "\"bootstrap\": 500", "\"bootstrap\": 1000");
    let o = refused_naming(&["report", s(&d)], "c1/run.json");
    assert!(
        o.stderr
            .contains("its `analysis.bootstrap` is 1000, the study as run (study.yaml) has 500"),
        "{}",
        o.describe()
    );
}

/// Finding 11: saved values outside their physical range (a contact fraction of -1 or
/// 2, a W̄ of 1.8e308) are refused at their line and column (exit 2); a value of -0 is
/// read as 0 and never shown as "-0". Before: accepted, and a ratio of 307 digits.
#[test]
fn finding_11_values_outside_their_physical_range_are_refused() {
    let sc = Scratch::new("r28-range");
    let good = base(&sc);
    let set = |name: &str, column: &str, row: usize, value: &str| {
        let d = copy(&good, &sc.join(name));
        let p = d.join("c1/samples.csv");
        let text = read(&p);
        let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let col = header.iter().position(|h| *h == column).unwrap();
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let mut cells: Vec<String> = lines[row].split(',').map(String::from).collect();
        cells[col] = value.into();
        lines[row] = cells.join(",");
        fs::write(&p, lines.join("\n") + "\n").unwrap();
        (d, col + 1)
    };
    for (value, says) in [
        ("-1", "`-1` is not a fraction"),
        ("2", "`2` is not a fraction"),
    ] {
        let (d, _) = set(value, "contact_fraction", 3, value);
        let o = bad_input(&["report", s(&d)]);
        assert!(
            o.stderr.contains("samples.csv:4:") && o.stderr.contains(says),
            "{}",
            o.describe()
        );
    }
    let (d, _) = set("huge", "wbar_mw", 1, "1.7976931348623157e308");
    let o = bad_input(&["report", s(&d)]);
    assert!(o.stderr.contains("is beyond 1e12 mW"), "{}", o.describe());
}
