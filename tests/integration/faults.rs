//! Faults during `wearwork run`: SIGKILL at chosen points (rows, the sorted rewrite of
//! samples.csv, summary.json, index.html), a read-only or unusable output folder, a full
//! disk at chosen points, damaged `samples.csv` files on resume, and the estimated
//! duration of a long run. The points are reached through the test hooks of
//! `src/runner/hooks.rs`; every kill is a real SIGKILL of the process.
//!
//! After each fault the folder must hold intact earlier results, and `--resume` must end
//! with the files of an uninterrupted run, byte for byte: no sample lost or duplicated.

use crate::support::{
    ABORT, BIN, DISK, NOBODY, PAUSE, SAMPLE_SECONDS, Scratch, StudyVariant, assert_crashed,
    assert_ok_silent, assert_same_run, bad_input_limited, command, command_as, computed, crashed,
    csv_path, data_rows, indices, ok_silent, output, read, read_json, skipped, small, wearwork,
    wearwork_env,
};
use std::fs;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

/// Start the binary with `WEARWORK_TEST_PAUSE_AT=point`, wait until it reports that it
/// paused there, SIGKILL it, and return what it printed on stderr.
fn kill_at(args: &[&str], point: &str) -> String {
    let (child, seen) = paused_at(args, point);
    kill(child);
    seen
}

/// SIGKILL a child and check that the signal is what ended it.
fn kill(mut child: std::process::Child) {
    child.kill().expect("cannot kill wearwork"); // SIGKILL
    let status = child.wait().expect("wait");
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        assert_eq!(status.signal(), Some(9), "not killed by SIGKILL: {status}");
    }
}

/// Start the binary with `WEARWORK_TEST_PAUSE_AT=point` and wait until it reports that it
/// paused there: the running child (still paused) and what it printed on stderr.
fn paused_at(args: &[&str], point: &str) -> (std::process::Child, String) {
    let mut child = command(args)
        .env(PAUSE, point)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("cannot start wearwork");
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let mut seen = String::new();
    let t0 = Instant::now();
    let marker = format!("wearwork test hook: paused at {point}");
    loop {
        match rx.recv_timeout(Duration::from_millis(50)) {
            Ok(line) => {
                seen.push_str(&line);
                seen.push('\n');
                if line == marker {
                    break;
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                let status = child.wait().unwrap();
                panic!("wearwork {args:?} ended ({status}) before pausing at {point}: {seen}");
            }
        }
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("wearwork {args:?} did not reach {point} in 60 s: {seen}");
        }
    }
    (child, seen)
}

/// Two runs into one folder at the same time: the second is refused at once by the
/// folder's lock (exit 2, naming the folder), even with --resume, and writes nothing;
/// after the first is killed (its lock file left behind, unlocked), a resume takes the
/// folder over and ends with the files of an uninterrupted run.
#[test]
fn a_second_run_into_a_locked_folder_is_refused() {
    let t = Scratch::new("locked");
    let study = small();
    let dir = t.at("run");
    let reference = t.at("reference");
    let args = |d: &str| {
        [
            "run",
            &study,
            "--samples",
            "12",
            "--threads",
            "1",
            "--out",
            d,
        ]
        .map(String::from)
        .to_vec()
    };
    let first = args(&dir);
    let first: Vec<&str> = first.iter().map(|s| s.as_str()).collect();
    let (child, _) = paused_at(&first, "append:3");
    let lock = Path::new(&dir).join(".wearwork.lock");
    assert!(lock.exists(), "no lock file while the first run works");
    let before = read(csv_path(&dir));
    for extra in [&[][..], &["--resume"][..]] {
        let mut second = first.clone();
        second.extend(extra);
        let o = bad_input_limited(&second);
        assert!(
            o.stderr.contains("is in use by another wearwork run") && o.stderr.contains(&dir),
            "{}",
            o.describe()
        );
    }
    assert_eq!(read(csv_path(&dir)), before, "the refused run wrote");
    kill(child);
    assert!(
        lock.exists(),
        "a killed run leaves its (unlocked) lock file"
    );
    let mut resume = first.clone();
    resume.push("--resume");
    let o = ok_silent(&resume);
    assert_eq!(computed(&o), 12 - 3, "{}", o.describe());
    assert!(!lock.exists(), "the lock file outlives the run");
    let r = args(&reference);
    let r: Vec<&str> = r.iter().map(|s| s.as_str()).collect();
    ok_silent(&r);
    assert_same_run(&dir, &reference);
}

/// small.yaml with a second case (another variable, another seed): two journals.
fn two_case_study(t: &Scratch) -> String {
    StudyVariant::small()
        .append("  - name: c2\n    set:\n      sampling.seed: 7\n    random:\n      mu: {uniform: {min: 0.15, max: 0.3}}\n")
        .write(t, "two.yaml")
}

/// Every deterministic file of a two-case run folder, byte for byte.
fn assert_same_two_case_run(a: &str, b: &str) {
    assert_same_run(a, b); // c1 and summary.json
    for rel in ["c2/samples.csv", "c2/run.json", "study.yaml"] {
        let (x, y) = (read(Path::new(a).join(rel)), read(Path::new(b).join(rel)));
        assert!(x == y, "{rel} differs between {a} and {b}");
    }
}

/// Each index of 0..n once, in order.
fn assert_all_samples_once(csv: &Path, n: u64) {
    assert_eq!(
        indices(csv),
        (0..n).collect::<Vec<u64>>(),
        "{}",
        csv.display()
    );
}

/// A run stopped after every sample was saved (all journals complete and sorted, no
/// summary yet: a kill in the statistics, or between two cases' rewrites) is an
/// interrupted run: a plain rerun is refused and `--resume` completes it without
/// simulating again. Deterministic form of the race in the next test (a kill inside c1's
/// rewrite while c2's samples were all journalled already).
#[test]
fn complete_journals_without_a_summary_are_an_interrupted_run() {
    let t = Scratch::new("complete-no-summary");
    let study = two_case_study(&t);
    let dir = t.at("out");
    let args = [
        "run",
        &study,
        "--samples",
        "12",
        "--threads",
        "2",
        "--out",
        &dir,
    ];
    ok_silent(&args);
    fs::remove_file(Path::new(&dir).join("summary.json")).unwrap();
    let o = bad_input_limited(&args);
    assert!(o.stderr.contains("--resume"), "{}", o.describe());
    let mut resume = args.to_vec();
    resume.push("--resume");
    let o = ok_silent(&resume);
    assert_eq!(computed(&o), 0, "{}", o.describe());
    assert!(Path::new(&dir).join("summary.json").exists());
}

/// SIGKILL after 0, 1, 5, 12 (with the cases in sequence the last row of case c1, before
/// its sorted rewrite; c2 may have begun) and 19 rows, inside the sorted rewrite of c1's samples.csv, inside the write of summary.json
/// and inside the write of index.html; each time `--resume` completes the run with the
/// files of an uninterrupted run, computing exactly the missing samples.
#[test]
fn sigkill_at_several_points_then_resume() {
    let t = Scratch::new("kill-points");
    let study = two_case_study(&t);
    let n = 12u64; // per case
    let reference = t.at("reference");
    let args = |dir: &str| -> Vec<String> {
        [
            "run",
            &study,
            "--samples",
            "12",
            "--threads",
            "2",
            "--out",
            dir,
        ]
        .map(String::from)
        .to_vec()
    };
    let reference_args = args(&reference);
    let refs: Vec<&str> = reference_args.iter().map(|s| s.as_str()).collect();
    ok_silent(&refs);
    for case in ["c1", "c2"] {
        assert_all_samples_once(&Path::new(&reference).join(case).join("samples.csv"), n);
    }

    // (point, rows on disk after the kill (at least, at most), whether a plain rerun must
    // be refused, the temporary file left half written: FOLDER/.NAME. is the start of its
    // unique name)
    type Point<'a> = (&'a str, (u64, u64), bool, Option<&'a str>);
    let points: [Point; 10] = [
        ("append:0", (0, 0), true, None),
        ("append:1", (1, 1), true, None),
        ("append:5", (5, 5), true, None),
        ("append:12", (12, 12), true, None),
        ("append:19", (19, 19), true, None),
        // c1's journal being created: nothing saved yet
        (
            "write:samples.csv:1",
            (0, 0),
            false,
            Some("c1/.samples.csv."),
        ),
        // c1 done, its sorted rewrite half written (the files are finished in case
        // order): its 12 rows, and whatever of c2 was journalled already (c2 starts on a
        // worker that would wait for c1's last batch)
        (
            "write:samples.csv:3",
            (12, 24),
            true,
            Some("c1/.samples.csv."),
        ),
        (
            "write:samples.csv:4",
            (24, 24),
            false,
            Some("c2/.samples.csv."),
        ),
        (
            "write:summary.json",
            (24, 24),
            false,
            Some(".summary.json."),
        ),
        ("write:index.html", (24, 24), false, Some(".index.html.")),
    ];
    for (k, (point, (least, most), refused, tmp)) in points.into_iter().enumerate() {
        let dir = t.at(&format!("killed-{k}"));
        let a = args(&dir);
        let a: Vec<&str> = a.iter().map(|s| s.as_str()).collect();
        kill_at(&a, point);
        let d = Path::new(&dir);
        let rows = |case: &str| {
            let p = d.join(case).join("samples.csv");
            if p.exists() {
                data_rows(&p).len() as u64
            } else {
                0
            }
        };
        let rows_saved = rows("c1") + rows("c2");
        assert!(
            (least..=most).contains(&rows_saved),
            "{rows_saved} rows on disk after a kill at {point}, not {least}..={most}"
        );
        if point == "write:samples.csv:3" {
            assert_eq!(rows("c1"), n, "c1's rows after a kill in its rewrite");
        }
        let summary_written = d.join("summary.json").exists();
        assert_eq!(
            summary_written,
            point == "write:index.html",
            "summary.json after a kill at {point}"
        );
        if let Some(tmp) = tmp {
            assert!(
                temporary_of(d, tmp),
                "no {tmp}*.tmp after a kill at {point}"
            );
        }
        // a plain rerun would start again: refused while saved samples are unfinished
        if refused {
            let o = bad_input_limited(&a);
            assert!(o.stderr.contains("--resume"), "{point}: {}", o.describe());
        }
        let mut resume = a.clone();
        resume.push("--resume");
        let o = ok_silent(&resume);
        assert_eq!(
            computed(&o),
            2 * n - rows_saved,
            "{point}: {}",
            o.describe()
        );
        if let Some(tmp) = tmp {
            assert!(!temporary_of(d, tmp), "{tmp}*.tmp left after the resume");
        }
        assert_same_two_case_run(&dir, &reference);
        for case in ["c1", "c2"] {
            assert_all_samples_once(&d.join(case).join("samples.csv"), n);
        }
        assert!(d.join("index.html").exists(), "{point}: no report");
    }
}

/// A kill while summary.json is being rewritten (a resume of a finished run) leaves the
/// previous summary.json as it was: complete, valid JSON.
#[test]
fn sigkill_during_a_summary_rewrite_keeps_the_previous_summary() {
    let t = Scratch::new("kill-summary");
    let s = small();
    let dir = t.at("out");
    let args = [
        "run",
        &s,
        "--samples",
        "10",
        "--threads",
        "2",
        "--out",
        &dir,
    ];
    ok_silent(&args);
    let summary = Path::new(&dir).join("summary.json");
    let before = read(&summary);
    let csv_before = read(csv_path(&dir));
    let mut resume = args.to_vec();
    resume.push("--resume");
    kill_at(&resume, "write:summary.json");
    assert_eq!(read(&summary), before, "summary.json changed by the kill");
    read_json(&summary);
    assert_eq!(read(csv_path(&dir)), csv_before);
    let o = ok_silent(&resume);
    assert_eq!(computed(&o), 0);
    assert_eq!(read(&summary), before);
}

/// Whether this process can create a file in a folder it made read-only (root can).
fn read_only_is_enforced(dir: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    fs::create_dir_all(dir).unwrap();
    fs::set_permissions(dir, fs::Permissions::from_mode(0o555)).unwrap();
    let probe = dir.join("probe");
    let enforced = fs::write(&probe, b"x").is_err();
    let _ = fs::remove_file(&probe);
    fs::set_permissions(dir, fs::Permissions::from_mode(0o755)).unwrap();
    enforced
}

/// An output folder that cannot be written: a clear error naming the file and the OS
/// error, exit code 1, the saved samples unchanged and resumable once it can be written.
///
/// Root may write into a read-only folder, so when this process is root (CI) every run of
/// the binary in this test is made as `nobody` (uid and gid 65534, no supplementary
/// groups): the scratch folder is given to that user and holds copies of the binary and
/// of the study (mode 0755 / 0644), so that nothing outside it needs to be reachable.
#[cfg(unix)]
#[test]
fn read_only_output_folder() {
    use std::os::unix::fs::PermissionsExt;
    const TEST: &str = "read_only_output_folder";
    let t = Scratch::new("read-only");
    let user = if read_only_is_enforced(&t.join("probe-dir")) {
        None
    } else {
        Some(NOBODY)
    };
    let (bin, s) = match user {
        None => (PathBuf::from(BIN), small()),
        Some(id) => {
            if let Err(e) = std::os::unix::fs::chown(t.path(), Some(id), Some(id)) {
                skipped(
                    TEST,
                    &format!(
                        "this process can write into a read-only folder and cannot give a folder to uid {id}: {e}"
                    ),
                );
                return;
            }
            let bin = t.join("wearwork");
            fs::copy(BIN, &bin).expect("cannot copy the binary");
            fs::set_permissions(&bin, fs::Permissions::from_mode(0o755)).unwrap();
            let s = t.at("small.yaml");
            fs::copy(small(), &s).expect("cannot copy the study");
            fs::set_permissions(&s, fs::Permissions::from_mode(0o644)).unwrap();
            (bin, s)
        }
    };
    let run = |args: &[&str]| output(&mut command_as(&bin, args, user));
    if let Some(id) = user {
        // the binary runs as that user and reads the study, or the test cannot run here
        let o = run(&["check", &s]);
        if o.code != Some(0) {
            skipped(
                TEST,
                &format!(
                    "this process is root-like and the binary cannot run as uid {id}: {}",
                    o.describe()
                ),
            );
            return;
        }
        eprintln!(
            "{TEST}: this process can write into a read-only folder (root): the binary runs as uid {id}"
        );
    }
    let dir = t.at("out");
    let args = [
        "run",
        &s,
        "--samples",
        "20",
        "--threads",
        "1",
        "--out",
        &dir,
    ];
    let o = output(command_as(&bin, &args, user).env(ABORT, "6"));
    assert_crashed(&o, &args, 6);
    let csv = csv_path(&dir);
    let before = read(&csv);
    let set = |mode: u32| {
        for p in [Path::new(&dir).to_path_buf(), Path::new(&dir).join("c1")] {
            fs::set_permissions(&p, fs::Permissions::from_mode(mode)).unwrap();
        }
        let file_mode = if mode == 0o555 { 0o444 } else { 0o644 };
        fs::set_permissions(&csv, fs::Permissions::from_mode(file_mode)).unwrap();
    };
    set(0o555);
    let mut resume = args.to_vec();
    resume.push("--resume");
    let o = run(&resume);
    set(0o755);
    assert_eq!(o.status.code(), Some(1), "{}", o.describe());
    assert!(
        o.stderr.starts_with("error: ")
            && o.stderr.contains("Permission denied")
            && o.stderr.contains(&dir),
        "{}",
        o.describe()
    );
    assert!(!o.stderr.contains("panicked"), "{}", o.describe());
    assert_eq!(read(&csv), before, "the saved samples changed");
    // a fresh run into a read-only folder fails the same way
    let fresh = t.at("fresh");
    fs::create_dir_all(&fresh).unwrap();
    if let Some(id) = user {
        std::os::unix::fs::chown(&fresh, Some(id), Some(id)).unwrap();
    }
    fs::set_permissions(&fresh, fs::Permissions::from_mode(0o555)).unwrap();
    let o = run(&["run", &s, "--samples", "4", "--out", &fresh]);
    fs::set_permissions(&fresh, fs::Permissions::from_mode(0o755)).unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", o.describe());
    assert!(o.stderr.contains("Permission denied"), "{}", o.describe());

    let o = run(&resume);
    assert_ok_silent(&o, &resume);
    assert_eq!(computed(&o), 20 - 6, "{}", o.describe());
    let reference = t.at("reference");
    let reference_args = [
        "run",
        &s,
        "--samples",
        "20",
        "--threads",
        "2",
        "--out",
        &reference,
    ];
    assert_ok_silent(&run(&reference_args), &reference_args);
    assert_same_run(&dir, &reference);
}

/// Missing parent folders of `--out` are created; a file in the way is bad input (exit 2,
/// the path: issue 28); a history file on a full disk is the machine's error (exit 1,
/// the path and the OS error); a device (/dev/full) is never written (exit 2).
#[test]
fn output_paths_that_cannot_be_folders() {
    let t = Scratch::new("out-paths");
    let s = small();
    let deep = t.at("a/b/c");
    ok_silent(&[
        "run",
        &s,
        "--samples",
        "3",
        "--threads",
        "1",
        "--out",
        &deep,
    ]);
    assert_eq!(indices(&csv_path(&deep)), vec![0, 1, 2]);

    let file = t.at("plain-file");
    fs::write(&file, b"not a folder\n").unwrap();
    for out in [file.clone(), format!("{file}/sub")] {
        let o = wearwork(&["run", &s, "--samples", "3", "--out", &out]);
        assert_eq!(o.status.code(), Some(2), "{}", o.describe());
        assert!(
            o.stderr.starts_with(&format!("error: --out {out}"))
                && o.stderr
                    .contains(&format!("{file} is a file, not a folder")),
            "{}",
            o.describe()
        );
        assert!(!o.stderr.contains("panicked"), "{}", o.describe());
    }
    assert_eq!(read(Path::new(&file)), "not a folder\n");

    // a device is never written (review of issue 28, finding 2): refused, exit 2
    if Path::new("/dev/full").exists() {
        let o = wearwork(&["simulate", &s, "--case", "c1", "--history", "/dev/full"]);
        assert_eq!(o.status.code(), Some(2), "{}", o.describe());
        assert!(
            o.stderr
                .contains("--history /dev/full: is a device, not a regular file"),
            "{}",
            o.describe()
        );
    }
    // a full disk under the history file is the machine's error (exit 1, the path and
    // the OS error), the file not written
    let history = t.at("history.csv");
    let o = wearwork_env(
        &["simulate", &s, "--case", "c1", "--history", &history],
        &[(DISK, "100")],
    );
    assert_eq!(o.status.code(), Some(1), "{}", o.describe());
    assert!(
        o.stderr.contains(&history) && o.stderr.contains("No space left on device"),
        "{}",
        o.describe()
    );
    assert!(!Path::new(&history).exists());
}

/// Sizes of the files a one-case run writes, in the order it writes them.
struct Sizes {
    header: u64,
    run_json: u64,
    study: u64,
    rows: u64,
    summary: u64,
}

fn sizes(dir: &str, study: &str) -> Sizes {
    let d = Path::new(dir);
    let len = |p: &Path| fs::metadata(p).unwrap().len();
    let csv = read(d.join("c1/samples.csv"));
    let header = csv.lines().next().unwrap().len() as u64 + 1;
    Sizes {
        header,
        run_json: len(&d.join("c1/run.json")),
        study: len(Path::new(study)),
        rows: csv.len() as u64 - header,
        summary: len(&d.join("summary.json")),
    }
}

/// A disk that fills up (`WEARWORK_TEST_DISK_BYTES`) while rows are appended, during the
/// sorted rewrite of samples.csv, during summary.json, and before anything fits: exit 1
/// with the file and `No space left on device`, the rows already saved intact, and a
/// resume on a disk with room ends with the uninterrupted run's files.
#[test]
fn disk_full_at_several_points() {
    let t = Scratch::new("disk-full");
    let s = small();
    let n = "16";
    let reference = t.at("reference");
    ok_silent(&[
        "run",
        &s,
        "--samples",
        n,
        "--threads",
        "1",
        "--out",
        &reference,
    ]);
    let z = sizes(&reference, &s);
    let before_rows = z.header + z.run_json + z.study;
    let all_rows = before_rows + z.rows;
    let points = [
        // (bytes of room, the file that fails, rows saved at least, at most)
        (before_rows + z.rows / 2, "samples.csv", 1, 15),
        (all_rows + (z.header + z.rows) / 2, "samples.csv", 16, 16),
        (
            all_rows + z.header + z.rows + z.summary / 2,
            "summary.json",
            16,
            16,
        ),
        (0, "samples.csv", 0, 0),
    ];
    for (k, (room, failing, least, most)) in points.into_iter().enumerate() {
        let dir = t.at(&format!("full-{k}"));
        let args = ["run", &s, "--samples", n, "--threads", "1", "--out", &dir];
        let room_s = room.to_string();
        let o = wearwork_env(&args, &[(DISK, &room_s)]);
        assert_eq!(o.status.code(), Some(1), "room {room}: {}", o.describe());
        assert!(
            o.stderr.starts_with("error: ")
                && o.stderr.contains(failing)
                && o.stderr.contains("No space left on device (os error 28)"),
            "room {room}: {}",
            o.describe()
        );
        assert!(!o.stderr.contains("panicked"), "{}", o.describe());
        let saved = if Path::new(&csv_path(&dir)).exists() {
            data_rows(&csv_path(&dir)).len() as u64
        } else {
            0
        };
        assert!(
            (least..=most).contains(&saved),
            "room {room}: {saved} rows saved"
        );
        assert!(!Path::new(&dir).join("summary.json").exists());
        // no temporary file is left behind to fill the disk further
        for sub in [Path::new(&dir).to_path_buf(), Path::new(&dir).join("c1")] {
            if let Ok(entries) = fs::read_dir(&sub) {
                for e in entries {
                    let name = e.unwrap().file_name().to_string_lossy().into_owned();
                    assert!(!name.ends_with(".tmp"), "room {room}: {name} left");
                }
            }
        }
        let o = ok_silent(&[
            "run",
            &s,
            "--samples",
            n,
            "--threads",
            "2",
            "--out",
            &dir,
            "--resume",
        ]);
        assert_eq!(computed(&o), 16 - saved, "room {room}: {}", o.describe());
        assert_same_run(&dir, &reference);
    }

    // a finished run, resumed on a full disk: every earlier file stays as it was
    let before: Vec<String> = [
        "c1/samples.csv",
        "c1/run.json",
        "summary.json",
        "study.yaml",
    ]
    .iter()
    .map(|f| read(Path::new(&reference).join(f)))
    .collect();
    let o = wearwork_env(
        &["run", &s, "--samples", n, "--out", &reference, "--resume"],
        &[(DISK, "0")],
    );
    assert_eq!(o.status.code(), Some(1), "{}", o.describe());
    let after: Vec<String> = [
        "c1/samples.csv",
        "c1/run.json",
        "summary.json",
        "study.yaml",
    ]
    .iter()
    .map(|f| read(Path::new(&reference).join(f)))
    .collect();
    assert!(before == after, "a failed write changed earlier results");
}

/// A copy of a crashed run's samples.csv with one kind of damage, and the line the error
/// must name.
struct Damage {
    what: &'static str,
    line: usize,
    message: &'static str,
    edit: fn(&mut Vec<String>),
}

/// Damaged samples.csv files are refused on resume with their line number, and left as
/// they are: a garbage line, a line with a field missing or added, a blank line, a sample
/// index twice, an index beyond the run, a word where a number goes, a changed header, an
/// input value edited (it no longer matches the design), invalid UTF-8, a shard's foreign
/// row. (A cut last line is the one damage a resume repairs: `resume_drops_a_cut_last_line`.)
#[test]
fn damaged_samples_csv_is_refused_with_its_line() {
    let t = Scratch::new("damage");
    let s = small();
    let dir = t.at("crashed");
    let args = [
        "run",
        &s,
        "--samples",
        "30",
        "--threads",
        "1",
        "--out",
        &dir,
    ];
    crashed(&args, 8);
    let csv = csv_path(&dir);
    let original = read(&csv);
    let kinds: Vec<Damage> = vec![
        Damage {
            what: "garbage line",
            line: 4,
            message: "fields instead of",
            edit: |l| l[3] = "#@!%&*".into(),
        },
        Damage {
            what: "a field missing",
            line: 3,
            message: "fields instead of",
            edit: |l| {
                let i = l[2].rfind(',').unwrap();
                l[2].truncate(i);
            },
        },
        Damage {
            what: "a blank line",
            line: 5,
            message: "fields instead of",
            edit: |l| l.insert(4, String::new()),
        },
        Damage {
            what: "an index twice",
            line: 6,
            message: "appears twice (first on line 2)",
            edit: |l| {
                let dup = l[1].clone();
                l.insert(5, dup);
            },
        },
        Damage {
            what: "an index beyond the run",
            line: 3,
            message: "sample index 30 is beyond the 30 samples",
            edit: |l| {
                let rest = l[2].split_once(',').unwrap().1.to_string();
                l[2] = format!("30,{rest}");
            },
        },
        Damage {
            what: "a word for a number",
            line: 7,
            message: "input `wide` is not a number",
            edit: |l| {
                let mut f: Vec<String> = l[6].split(',').map(String::from).collect();
                f[2] = "wide".into();
                l[6] = f.join(",");
            },
        },
        Damage {
            what: "a changed header",
            line: 1,
            message: "the header is",
            edit: |l| l[0] = l[0].replace(",g_mm,", ",gap_mm,"),
        },
        Damage {
            what: "an input edited",
            line: 2,
            message: "the design gives",
            edit: |l| {
                let mut f: Vec<String> = l[1].split(',').map(String::from).collect();
                let x: f64 = f[1].parse().unwrap();
                f[1] = format!("{}", x + 0.001);
                l[1] = f.join(",");
            },
        },
        Damage {
            what: "another sample's index",
            line: 4,
            message: "the design gives",
            edit: |l| {
                // a row moved to an index that is not saved: its inputs are another point's
                let rest = l[3].split_once(',').unwrap().1.to_string();
                l[3] = format!("29,{rest}");
            },
        },
    ];
    let mut resume = args.to_vec();
    resume.push("--resume");
    for d in &kinds {
        let mut lines: Vec<String> = original.lines().map(String::from).collect();
        (d.edit)(&mut lines);
        let damaged = lines.join("\n") + "\n";
        assert_ne!(damaged, original, "{}: no damage done", d.what);
        fs::write(&csv, &damaged).unwrap();
        let o = bad_input_limited(&resume);
        let at = format!("samples.csv:{}:", d.line);
        assert!(
            o.stderr.contains(&at) && o.stderr.contains(d.message),
            "{}: expected `{at}` and `{}`: {}",
            d.what,
            d.message,
            o.describe()
        );
        assert_eq!(
            read(&csv),
            damaged,
            "{}: the refused resume changed the file",
            d.what
        );
    }
    // invalid UTF-8 in the middle of line 3
    let mut bytes = original.clone().into_bytes();
    let third = original.match_indices('\n').nth(1).unwrap().0 + 3;
    bytes[third] = 0xFF;
    fs::write(&csv, &bytes).unwrap();
    let o = bad_input_limited(&resume);
    assert!(
        o.stderr.contains("samples.csv:3:") && o.stderr.contains("not UTF-8"),
        "{}",
        o.describe()
    );
    assert_eq!(fs::read(&csv).unwrap(), bytes);

    // a shard's journal holding a row of another shard
    let shard = t.at("shard");
    let sargs = [
        "run",
        &s,
        "--samples",
        "30",
        "--threads",
        "1",
        "--shard",
        "1/3",
        "--out",
        &shard,
    ];
    crashed(&sargs, 4);
    let scsv = csv_path(&shard);
    let mut lines: Vec<String> = read(&scsv).lines().map(String::from).collect();
    let first_row: Vec<&str> = original.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(first_row[0], "0");
    lines.insert(2, original.lines().nth(1).unwrap().to_string()); // sample 0: shard 0's
    fs::write(&scsv, lines.join("\n") + "\n").unwrap();
    let mut sresume = sargs.to_vec();
    sresume.push("--resume");
    let o = bad_input_limited(&sresume);
    assert!(
        o.stderr.contains("samples.csv:3:")
            && o.stderr.contains("not part of this run (shard 1/3)"),
        "{}",
        o.describe()
    );

    // undamaged, the same journal resumes into the uninterrupted run
    fs::write(&csv, &original).unwrap();
    let o = ok_silent(&resume);
    assert_eq!(computed(&o), 30 - 8);
    let reference = t.at("reference");
    ok_silent(&[
        "run",
        &s,
        "--samples",
        "30",
        "--threads",
        "2",
        "--out",
        &reference,
    ]);
    assert_same_run(&dir, &reference);
}

/// The estimated duration is printed before a run that takes more than a minute (the
/// per-sample time forced by `WEARWORK_TEST_SAMPLE_SECONDS`), counting threads and only
/// the samples a resume still has to compute, and not before a shorter one.
#[test]
fn long_runs_print_their_estimated_duration() {
    let t = Scratch::new("eta");
    let s = small();
    let run = |dir: &str, threads: &str, seconds: &str, resume: bool| {
        let mut a = vec![
            "run",
            s.as_str(),
            "--samples",
            "40",
            "--threads",
            threads,
            "--out",
            dir,
        ];
        if resume {
            a.push("--resume");
        }
        wearwork_env(&a, &[(SAMPLE_SECONDS, seconds)])
    };
    // 40 samples of 2 s on one thread: 80 s
    let o = run(&t.at("one"), "1", "2", false);
    assert_eq!(o.status.code(), Some(0), "{}", o.describe());
    assert_eq!(
        o.stderr.lines().collect::<Vec<_>>(),
        vec![
            "estimated duration: 1 min 20 s for 40 samples on 1 thread (about 2.00 s per sample); an interrupted run keeps its finished samples (--resume)"
        ],
        "{}",
        o.describe()
    );
    // on two threads: 40 s, nothing printed; nor for quick samples
    let o = run(&t.at("two"), "2", "2", false);
    assert_eq!(o.stderr, "", "{}", o.describe());
    let o = run(&t.at("quick"), "1", "0.001", false);
    assert_eq!(o.stderr, "", "{}", o.describe());
    // a resume counts the missing samples only: 30 × 3 s
    let dir = t.at("resumed");
    crashed(
        &[
            "run",
            &s,
            "--samples",
            "40",
            "--threads",
            "1",
            "--out",
            &dir,
        ],
        10,
    );
    let saved = data_rows(&csv_path(&dir)).len();
    assert_eq!(saved, 10);
    let o = run(&dir, "1", "3", true);
    assert_eq!(o.status.code(), Some(0), "{}", o.describe());
    assert!(
        o.stderr
            .starts_with("estimated duration: 1 min 30 s for 30 samples on 1 thread"),
        "{}",
        o.describe()
    );
}

/// Without the forced estimate, the timed probe sees that a million samples of small.yaml
/// take more than a minute and says so before the samples start (the run is then killed).
#[test]
fn the_timed_probe_announces_a_long_run() {
    let t = Scratch::new("eta-probe");
    let s = small();
    let dir = t.at("out");
    let mut child = command(&[
        "run",
        &s,
        "--samples",
        "1000000",
        "--threads",
        "1",
        "--out",
        &dir,
    ])
    .stdout(Stdio::null())
    .stderr(Stdio::piped())
    .spawn()
    .expect("cannot start wearwork");
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = BufReader::new(stderr).read_line(&mut line);
        let _ = tx.send(line);
    });
    let line = rx.recv_timeout(Duration::from_secs(60));
    child.kill().expect("cannot kill wearwork");
    let _ = child.wait();
    let line = line.expect("no estimated duration within 60 s");
    assert!(
        line.starts_with("estimated duration: ")
            && line.contains("for 1000000 samples on 1 thread"),
        "{line}"
    );
    // the per-sample figure is plausible: 66 667 steps of 4 coordinates
    let per = line
        .split("(about ")
        .nth(1)
        .and_then(|r| r.split(" per sample").next())
        .and_then(|x| match x.split_once(' ') {
            Some((v, "µs")) => v.parse::<f64>().ok().map(|v| v * 1e-6),
            Some((v, "ms")) => v.parse::<f64>().ok().map(|v| v * 1e-3),
            Some((v, "s")) => v.parse::<f64>().ok(),
            _ => None,
        })
        .unwrap_or_else(|| panic!("no per-sample time in `{line}`"));
    assert!((1e-4..2.0).contains(&per), "{per} s per sample: `{line}`");
}

/// Whether `dir` holds a temporary file of an atomic write whose path starts with
/// `prefix` (`c1/.samples.csv.`: the folder, then the start of the unique name
/// `.NAME.<random>.tmp`).
fn temporary_of(dir: &Path, prefix: &str) -> bool {
    let (sub, start) = prefix.rsplit_once('/').unwrap_or(("", prefix));
    let Ok(entries) = std::fs::read_dir(dir.join(sub)) else {
        return false;
    };
    entries.flatten().any(|e| {
        let n = e.file_name().to_string_lossy().into_owned();
        n.starts_with(start) && n.ends_with(".tmp")
    })
}

/// A case's file is finished, and its statistics queued, as soon as its last row is in,
/// while the next case still simulates: killed inside c1's sorted rewrite, c2 has not all
/// its rows yet. (Before: a case was finished when the pool's call for it returned, and a
/// worker waiting in that call for the case's last batch took c2's batches meanwhile, so
/// c1's rewrite, and its statistics, came only once c2 had been simulated.)
#[test]
fn a_case_is_finished_while_the_next_one_simulates() {
    let t = Scratch::new("finished-early");
    let study = two_case_study(&t);
    let n = 160u64; // per case: ten batches each
    let mut early = 0;
    for k in 0..3 {
        let dir = t.at(&format!("run-{k}"));
        let n_text = n.to_string();
        let args = [
            "run",
            &study,
            "--samples",
            &n_text,
            "--threads",
            "2",
            "--out",
            &dir,
        ];
        kill_at(&args, "write:samples.csv:3");
        let d = Path::new(&dir);
        assert_eq!(data_rows(&d.join("c1").join("samples.csv")).len() as u64, n);
        let c2 = data_rows(&d.join("c2").join("samples.csv")).len() as u64;
        if c2 < n {
            early += 1;
        }
    }
    assert_eq!(
        early,
        3,
        "c1 was finished only after c2's last row (in {} of 3 runs)",
        3 - early
    );
}
