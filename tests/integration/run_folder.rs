//! What wearwork writes into (issue 28, findings 4 and 6; docs/RUN-FOLDER.md): a signed
//! folder is never run, resumed, merged or calibrated into (exit 2, naming the
//! signatures; `report DIR` still renders it), and no `--out` of `run`, `merge`,
//! `compare` or `calibrate` overwrites a file wearwork did not write — a user's own
//! `index.html`, the study file itself, a folder of the user's — nor names a file; the
//! inputs are never the output. Re-running a study into its own folder and `--resume`
//! still work.

use crate::support::{Scratch, assert_bad_input, bad_input, fixture, ok, read, small, wearwork};
use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

/// Every file under `dir` (relative path → bytes): what a refusal must leave as it was.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, d: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().display().to_string();
                out.insert(rel, fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// `small.yaml` with 8 samples into `out`, with extra arguments.
fn run_small(out: &str, extra: &[&str]) {
    let s = small();
    let mut args = vec!["run", s.as_str(), "--samples", "8", "--out", out];
    args.extend_from_slice(extra);
    ok(&args);
}

/// Finding 4: a run, a resume, a merge, a calibration and a drift stage into a folder
/// holding signoff.json are refused with exit 2 before anything is written, naming each
/// signature (role, name, time) and saying what to do; `report DIR` re-renders it.
#[test]
fn a_signed_folder_is_never_written_with_new_data() {
    let t = Scratch::new("run-folder-signed");
    let study = fixture("signoff/study.yaml");
    let dir = t.at("signed");
    ok(&["run", &study, "--samples", "8", "--out", &dir]);
    ok(&["sign", &dir, "--role", "prepared", "--name", "Alice Smith"]);
    ok(&["sign", &dir, "--role", "checked", "--name", "Bob Jones"]);
    let record = crate::support::read_json(Path::new(&dir).join("signoff.json"));
    let times: Vec<String> = record["signatures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["time_utc"].as_str().unwrap_or("?").to_string())
        .collect();
    let before = snapshot(Path::new(&dir));
    // two shards of the same study, to merge into the signed folder
    for i in 0..2 {
        ok(&[
            "run",
            &study,
            "--samples",
            "8",
            "--shard",
            &format!("{i}/2"),
            "--out",
            &t.at(&format!("shard{i}")),
        ]);
    }
    let (s0, s1) = (t.at("shard0"), t.at("shard1"));
    let cal = fixture("calibrate_g.yaml");
    for args in [
        vec!["run", &study, "--samples", "8", "--out", &dir],
        vec!["run", &study, "--samples", "12", "--out", &dir],
        vec!["run", &study, "--samples", "8", "--resume", "--out", &dir],
        vec!["merge", &s0, &s1, "--out", &dir],
        vec!["calibrate", &cal, "--out", &dir],
    ] {
        let o = bad_input(&args);
        for want in [
            "is signed",
            "Prepared by Alice Smith",
            "Checked by Bob Jones",
            &times[0],
            &times[1],
            "write into a new --out folder",
        ] {
            assert!(
                o.stderr.contains(want),
                "{args:?}: no `{want}`: {}",
                o.describe()
            );
        }
        assert_eq!(
            snapshot(Path::new(&dir)),
            before,
            "{args:?} wrote the signed folder"
        );
    }
    // the signed folder's report can still be rendered again
    ok(&["report", &dir]);
    let after = snapshot(Path::new(&dir));
    let data = |m: &BTreeMap<String, Vec<u8>>| {
        m.iter()
            .filter(|(k, _)| k.as_str() != "index.html")
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(data(&after), data(&before), "report changed the data");
    // and a new folder is the way out
    ok(&[
        "run",
        &study,
        "--samples",
        "8",
        "--out",
        &t.at("revision-c"),
    ]);
}

/// Finding 6: `run study.yaml --out .` in a folder holding the user's own index.html
/// (and the study) is refused, both files untouched; so is a folder holding any file
/// wearwork did not write (listed), beside a run folder's own files too.
#[test]
fn a_run_never_overwrites_what_wearwork_did_not_write() {
    let t = Scratch::new("run-folder-strangers");
    let user = t.join("user");
    fs::create_dir_all(&user).unwrap();
    fs::write(user.join("study.yaml"), read(small())).unwrap();
    fs::write(user.join("index.html"), "<p>my own page</p>\n").unwrap();
    let before = snapshot(&user);
    let mut cmd = crate::support::command(&["run", "study.yaml", "--samples", "8", "--out", "."]);
    cmd.current_dir(&user);
    let o = crate::support::output(&mut cmd);
    assert_bad_input(&o, &["run", "study.yaml", "--out", "."]);
    assert!(o.stderr.contains("study.yaml"), "{}", o.describe());
    assert_eq!(snapshot(&user), before, "the user's folder was written");
    // the study elsewhere, the folder with the user's page only: the page is named
    let web = t.join("web");
    fs::create_dir_all(&web).unwrap();
    fs::write(web.join("index.html"), "<p>mine</p>\n").unwrap();
    fs::write(web.join("notes.txt"), "mine too\n").unwrap();
    let o = bad_input(&[
        "run",
        &small(),
        "--samples",
        "8",
        "--out",
        web.to_str().unwrap(),
    ]);
    assert!(
        o.stderr.contains("wearwork did not write")
            && o.stderr.contains("`index.html`")
            && o.stderr.contains("`notes.txt`"),
        "{}",
        o.describe()
    );
    assert_eq!(read(web.join("index.html")), "<p>mine</p>\n");
    assert_eq!(
        fs::read_dir(&web).unwrap().count(),
        2,
        "something was written"
    );
    // a run folder of wearwork's with a stranger in it: the stranger is named, nothing
    // replaced; moved away, the same study runs again into its own folder
    let dir = t.at("run");
    run_small(&dir, &[]);
    let notes = Path::new(&dir).join("c1").join("notes.txt");
    fs::write(&notes, "mine\n").unwrap();
    let before = snapshot(Path::new(&dir));
    let o = bad_input(&["run", &small(), "--samples", "8", "--out", &dir]);
    assert!(o.stderr.contains("`c1/notes.txt`"), "{}", o.describe());
    assert_eq!(snapshot(Path::new(&dir)), before);
    fs::remove_file(&notes).unwrap();
    run_small(&dir, &[]);
    run_small(&dir, &["--resume"]);
    // the documented resume command gives the folder's own copy of the study: it is left
    // as it is
    let original = Path::new(&dir).join("study-original.yaml");
    let text = read(&original);
    ok(&[
        "run",
        original.to_str().unwrap(),
        "--samples",
        "8",
        "--resume",
        "--out",
        &dir,
    ]);
    assert_eq!(read(&original), text);
    // the study as run given as the study: its own target, refused
    let as_run = Path::new(&dir).join("study.yaml");
    let o = bad_input(&[
        "run",
        as_run.to_str().unwrap(),
        "--samples",
        "8",
        "--out",
        &dir,
    ]);
    assert!(
        o.stderr.contains("holds the study file"),
        "{}",
        o.describe()
    );
}

/// Finding 6: `--out` naming a file is exit 2 in run, merge, compare and calibrate (not an
/// OS message with exit 1), and the file is left as it was.
#[test]
fn out_naming_a_file_is_bad_input() {
    let t = Scratch::new("run-folder-file");
    let dir = t.at("a");
    run_small(&dir, &[]);
    let file = t.join("report.txt");
    fs::write(&file, "mine\n").unwrap();
    let f = file.to_str().unwrap();
    for (i, _) in [0, 1].iter().enumerate() {
        run_small(&t.at(&format!("s{i}")), &["--shard", &format!("{i}/2")]);
    }
    let (s0, s1) = (t.at("s0"), t.at("s1"));
    let cal = fixture("calibrate_g.yaml");
    let s = small();
    for args in [
        vec!["run", s.as_str(), "--samples", "8", "--out", f],
        vec!["merge", &s0, &s1, "--out", f],
        vec!["compare", &dir, &dir, "--out", f],
        vec!["calibrate", &cal, "--out", f],
    ] {
        let o = bad_input(&args);
        assert!(
            o.stderr.contains("is a file, not a folder"),
            "{args:?}: {}",
            o.describe()
        );
        assert_eq!(read(&file), "mine\n");
    }
}

/// Finding 6: `compare A B --out web/` does not replace the user's web/index.html; the
/// output is never one of the compared folders nor inside one, nor inside a shard of a
/// merge; a comparison wearwork wrote is replaced by the next one.
#[test]
fn compare_and_merge_write_only_their_own_folders() {
    let t = Scratch::new("run-folder-compare");
    let a = t.at("a");
    run_small(&a, &[]);
    let web = t.join("web");
    fs::create_dir_all(&web).unwrap();
    fs::write(web.join("index.html"), "<p>mine</p>\n").unwrap();
    let o = bad_input(&["compare", &a, &a, "--out", web.to_str().unwrap()]);
    assert!(o.stderr.contains("`index.html`"), "{}", o.describe());
    assert_eq!(read(web.join("index.html")), "<p>mine</p>\n");
    let inside = Path::new(&a).join("cmp");
    let o = bad_input(&["compare", &a, &a, "--out", inside.to_str().unwrap()]);
    assert!(
        o.stderr.contains("inside the compared run folder"),
        "{}",
        o.describe()
    );
    assert!(!inside.exists());
    // a comparison folder of wearwork's own is written again
    let cmp = t.at("cmp");
    for _ in 0..2 {
        let o = wearwork(&["compare", &a, &a, "--out", &cmp]);
        assert_eq!(o.code, Some(0), "{}", o.describe());
    }
    // merge: never inside a shard
    for i in 0..2 {
        run_small(&t.at(&format!("s{i}")), &["--shard", &format!("{i}/2")]);
    }
    let (s0, s1) = (t.at("s0"), t.at("s1"));
    let inner = Path::new(&s0).join("merged");
    let o = bad_input(&["merge", &s0, &s1, "--out", inner.to_str().unwrap()]);
    assert!(
        o.stderr.contains("inside the shard folder"),
        "{}",
        o.describe()
    );
    assert!(!inner.exists());
    // into a folder of the user's: refused, listed
    let o = bad_input(&["merge", &s0, &s1, "--out", web.to_str().unwrap()]);
    assert!(o.stderr.contains("`index.html`"), "{}", o.describe());
    // into a new folder, twice (the merged folder is wearwork's)
    let m = t.at("merged");
    ok(&["merge", &s0, &s1, "--out", &m]);
    ok(&["merge", &s0, &s1, "--out", &m]);
}

/// Finding 4: the drift stages of a signed folder are its data too: `run --stage 1` is
/// refused (the record read leniently, whatever its format), and a drift run folder's own
/// layout (`drift/<case>/stage-NN/` with drift.csv) is wearwork's: it runs again into it.
#[test]
fn the_drift_stages_of_a_signed_folder_are_refused() {
    let t = Scratch::new("run-folder-drift");
    let study = t.join("drift.yaml");
    fs::write(
        &study,
        "name: driftcheck
model:
  drift_check: {wbar_mw: 400, per_mm: 0}
sampling: {samples: 6, seed: 3}
wear: {k: {fixed: 1.0e-13}, duration_h: 300}
drift:
  duration_h: 300
  stages: 3
  scar: {tube_radius: 6.9e-3, contact_width: 5.0e-3, tube_share: 0.4}
cases:
  - name: c
    random:
      g: {uniform: {min: 0.85e-3, max: 1.0e-3}}
",
    )
    .unwrap();
    let st = study.to_str().unwrap();
    let dir = t.at("run");
    ok(&["run", st, "--out", &dir]);
    assert!(Path::new(&dir).join("drift/c/stage-02/drift.csv").is_file());
    // its own folder again, whole and stage by stage
    ok(&["run", st, "--out", &dir]);
    ok(&["run", st, "--stage", "1", "--out", &dir]);
    // a record of another format still makes the folder signed
    fs::write(
        Path::new(&dir).join("signoff.json"),
        r#"{"signatures": [{"role": "approved", "name": "C. Approver", "time": "2026-12-01"}]}"#,
    )
    .unwrap();
    let before = snapshot(Path::new(&dir));
    for extra in [&["--stage", "1"][..], &["--stage", "2"][..], &[][..]] {
        let mut args = vec!["run", st, "--out", &dir];
        args.extend_from_slice(extra);
        let o = bad_input(&args);
        assert!(
            o.stderr.contains("is signed") && o.stderr.contains("approved C. Approver, 2026-12-01"),
            "{args:?}: {}",
            o.describe()
        );
        assert_eq!(
            snapshot(Path::new(&dir)),
            before,
            "{args:?} wrote the signed folder"
        );
    }
}
