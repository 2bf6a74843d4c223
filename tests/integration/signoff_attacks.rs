//! The attacks on a signed folder of issue 28, each reproduced as written and caught:
//! a rewritten report with its hash and program patched (finding 1); the last signature
//! removed, its comment rewritten, a W̄ tripled with the last manifest entry patched
//! (finding 2); two signers at once (finding 3, two real processes); a FIFO, a link to
//! /dev/zero, a signed file swapped for a link to an identical copy, a linked outside
//! folder (finding 12); names that impersonate (finding 13); the record format bump; keys
//! (`keygen`, `sign --key`, `verify --trust`).

use crate::signoff::{run, sign, study, verify};
use crate::support::{
    Out, PAUSE, Scratch, StudyVariant, bad_input, command, ok, read, read_json, wearwork,
    wearwork_limited,
};
use serde_json::Value;
use std::fs;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Stdio};
use std::time::{Duration, Instant};
use wearwork::report::signoff::Record;
use wearwork::runner::store::sha256_hex;

/// The hook variable naming the file whose creation ends a `sign:read` pause.
const RESUME: &str = "WEARWORK_TEST_RESUME_FILE";

/// A run of the signoff fixture in `s/run`, signed by `prepared` (A. Preparer) and, with
/// a comment, by `checked` (B. Checker, "REJECTED: do not use").
fn signed_twice(s: &Scratch) -> PathBuf {
    let dir = s.join("run");
    run(&study(), &dir);
    assert_eq!(sign(&dir, "prepared", "A. Preparer").code, Some(0));
    fs::copy(dir.join("index.html"), s.join("index-after-1.html")).unwrap();
    ok(&[
        "sign",
        dir.to_str().unwrap(),
        "--role",
        "checked",
        "--name",
        "B. Checker",
        "--comment",
        "REJECTED: do not use",
    ]);
    assert_eq!(verify(&dir).code, Some(0));
    dir
}

/// A copy of a folder (regular files and folders).
fn copy(from: &Path, to: &Path) -> PathBuf {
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

/// signoff.json edited by hand (as JSON, the way a text editor would).
fn edit_record(dir: &Path, edit: impl FnOnce(&mut Value)) {
    let mut v = read_json(dir.join("signoff.json"));
    edit(&mut v);
    fs::write(
        dir.join("signoff.json"),
        serde_json::to_string_pretty(&v).unwrap(),
    )
    .unwrap();
}

fn last_signature(v: &mut Value) -> &mut Value {
    v["signatures"].as_array_mut().unwrap().last_mut().unwrap()
}

fn file_sha256(p: &Path) -> String {
    sha256_hex(&fs::read(p).unwrap())
}

/// `verify DIR` with more flags, killed after 60 s (a verify that blocks fails the test).
fn verify_with(dir: &Path, flags: &[&str]) -> Out {
    let mut args = vec!["verify", dir.to_str().unwrap()];
    args.extend_from_slice(flags);
    wearwork_limited(&args, Duration::from_secs(30))
}

/// `verify` found a problem: exit 1, and every `expected` line in its output.
fn not_verified(o: &Out, expected: &[&str]) {
    assert_eq!(o.code, Some(1), "{}", o.describe());
    assert!(o.stdout.contains("NOT VERIFIED: "), "{}", o.stdout);
    for e in expected {
        assert!(o.stdout.contains(e), "expected `{e}`: {}", o.stdout);
    }
}

/// The report edited (the verdict words flipped, a remote image added), its hash in the
/// record patched to the new file's and its program to another build's: caught by the
/// seal and by rendering it again; `--hash-only` still fails on the seal. An attacker who
/// recomputes every hash of a keyless record passes `--hash-only` only (the stated
/// limit), never the rendering.
#[test]
fn a_rewritten_report_with_its_hash_and_program_patched_is_caught() {
    let s = Scratch::new("attack-report");
    let dir = signed_twice(&s);
    let html = read(dir.join("index.html"))
        .replace("INCONCLUSIVE", "SUITABLE")
        .replace("inconclusive", "suitable")
        .replace("</h1>", "</h1><img src=\"http://example.invalid/x.png\">");
    fs::write(dir.join("index.html"), &html).unwrap();
    let new_hash = sha256_hex(html.as_bytes());
    edit_record(&dir, |v| {
        let r = &mut last_signature(v)["report"];
        r["sha256"] = Value::from(new_hash.clone());
        r["program"] = Value::from("wearwork 0.0.9, git 0000000 (clean)");
    });
    let o = verify_with(&dir, &[]);
    not_verified(
        &o,
        &[
            "BROKEN   signoff.json: the seal does not hold the hash of signature 2 as it is now",
            "ok       index.html is the report rendered with signature 2 (its hash)",
            "CHANGED  index.html cannot be rendered again byte for byte by this program: it was rendered by wearwork 0.0.9, git 0000000 (clean)",
        ],
    );
    let o = verify_with(&dir, &["--hash-only"]);
    not_verified(
        &o,
        &[
            "BROKEN   signoff.json: the seal does not hold",
            "note     index.html not rendered again (--hash-only)",
        ],
    );
    // the whole keyless record recomputed (what anyone with the format can do)
    let mut rec: Record = serde_json::from_str(&read(dir.join("signoff.json"))).unwrap();
    rec.seal = rec.seal_now();
    fs::write(
        dir.join("signoff.json"),
        serde_json::to_vec_pretty(&rec).unwrap(),
    )
    .unwrap();
    let o = verify_with(&dir, &[]);
    not_verified(
        &o,
        &["CHANGED  index.html cannot be rendered again byte for byte by this program"],
    );
    let o = verify_with(&dir, &["--hash-only"]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert!(
        o.stdout
            .contains("the report checked by its hash only (--hash-only)"),
        "{}",
        o.stdout
    );
    // the program left as it was: the rendering catches the edit
    rec.signatures[1].report.program = rec.signatures[1].program.clone();
    rec.seal = rec.seal_now();
    fs::write(
        dir.join("signoff.json"),
        serde_json::to_vec_pretty(&rec).unwrap(),
    )
    .unwrap();
    not_verified(
        &verify_with(&dir, &[]),
        &["CHANGED  index.html: not the report rendered again from the folder and signoff.json"],
    );
}

/// The last signature (a checker's "REJECTED: do not use") removed, `wearwork report DIR`
/// run (refused: the record does not check) and the report of the first signature put
/// back; the comment rewritten to "Checked, fine"; one W̄ tripled with only the last
/// signature's manifest entry and manifest_sha256 patched. Each is caught by the seal.
#[test]
fn the_last_signature_is_protected_by_the_seal() {
    let s = Scratch::new("attack-last");
    let signed = signed_twice(&s);
    // removed
    let dir = copy(&signed, &s.join("removed"));
    edit_record(&dir, |v| {
        v["signatures"].as_array_mut().unwrap().pop();
    });
    let o = bad_input(&["report", dir.to_str().unwrap()]);
    assert!(
        o.stderr.contains(
            "signoff.json does not check (the seal counts 2 signatures, the record holds 1"
        ),
        "{}",
        o.describe()
    );
    fs::copy(s.join("index-after-1.html"), dir.join("index.html")).unwrap();
    let o = verify_with(&dir, &[]);
    not_verified(
        &o,
        &[
            "BROKEN   signoff.json: the seal counts 2 signatures, the record holds 1: a signature was removed or added after the record was sealed",
            "ok       index.html is the report rendered with signature 1 (its hash)",
        ],
    );
    // and signing on top of it is refused
    let o = bad_input(&[
        "sign",
        dir.to_str().unwrap(),
        "--role",
        "checked",
        "--name",
        "E. Friend",
    ]);
    assert!(
        o.stderr
            .contains("does not hold an unbroken, sealed chain of signatures"),
        "{}",
        o.describe()
    );
    // the comment rewritten
    let dir = copy(&signed, &s.join("comment"));
    edit_record(&dir, |v| {
        last_signature(v)["comment"] = Value::from("Checked, fine");
    });
    not_verified(
        &verify_with(&dir, &[]),
        &[
            "BROKEN   signoff.json: the seal does not hold the hash of signature 2 as it is now: the last signature was edited",
        ],
    );
    not_verified(
        &verify_with(&dir, &["--hash-only"]),
        &["BROKEN   signoff.json: the seal does not hold the hash of signature 2"],
    );
    // one W̄ tripled, the last manifest entry and manifest_sha256 patched
    let dir = copy(&signed, &s.join("tripled"));
    let csv = dir.join("c1/samples.csv");
    let text = read(&csv);
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "wbar_mw").unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut cells: Vec<String> = lines[1].split(',').map(String::from).collect();
    let w: f64 = cells[col].parse().unwrap();
    cells[col] = format!("{}", 3.0 * w);
    lines[1] = cells.join(",");
    fs::write(&csv, lines.join("\n") + "\n").unwrap();
    let new_hash = file_sha256(&csv);
    edit_record(&dir, |v| {
        let last = last_signature(v);
        last["manifest"]["c1/samples.csv"] = Value::from(new_hash.clone());
        let m = last["manifest"].as_object().unwrap();
        let text: String = m
            .iter()
            .map(|(p, h)| format!("{}  {p}\n", h.as_str().unwrap()))
            .collect();
        last["manifest_sha256"] = Value::from(sha256_hex(text.as_bytes()));
    });
    let o = verify_with(&dir, &[]);
    not_verified(
        &o,
        &[
            "ok       c1/samples.csv",
            "BROKEN   signoff.json: the seal does not hold the hash of signature 2 as it is now",
        ],
    );
    assert!(!o.stdout.contains("manifest_sha256 is not"), "{}", o.stdout);
    // the signed folder itself still verifies, and with every role: --complete
    assert_eq!(verify_with(&signed, &[]).code, Some(0));
    let o = verify_with(&signed, &["--complete"]);
    not_verified(
        &o,
        &[
            "INCOMPLETE 2 of 3 roles signed (not signed: approved; a record cut back to an earlier signature looks like this too): --complete requires every role",
        ],
    );
}

/// Lines of a child's stderr, read on a thread.
fn stderr_lines(child: &mut Child) -> std::sync::mpsc::Receiver<String> {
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
    rx
}

/// Wait until a line of `rx` starts with `marker`; panic (killing the child) if the child
/// ends first or 60 s pass.
fn wait_for(child: &mut Child, rx: &std::sync::mpsc::Receiver<String>, marker: &str) -> String {
    let mut seen = String::new();
    let t0 = Instant::now();
    loop {
        match rx.recv_timeout(Duration::from_millis(20)) {
            Ok(line) => {
                seen.push_str(&line);
                seen.push('\n');
                if line.starts_with(marker) {
                    return seen;
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                let status = child.wait().unwrap();
                panic!("the signer ended ({status}) before `{marker}`: {seen}");
            }
        }
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("no `{marker}` in 60 s: {seen}");
        }
    }
}

/// The exit code and the rest of stderr of a child, killed after 60 s.
fn finish(mut child: Child, rx: &std::sync::mpsc::Receiver<String>) -> (Option<i32>, String) {
    let t0 = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break st;
        }
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("a signer still running after 60 s");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    std::thread::sleep(Duration::from_millis(50));
    (status.code(), rx.try_iter().collect::<Vec<_>>().join("\n"))
}

/// Two `sign` processes at once: A takes the folder's lock, reads the record and pauses
/// there (the `sign:read` hook); B, for the same role, waits for the lock; A signs and
/// ends; B then reads A's signature and is refused (exit 2). No signature is lost: every
/// signer that exits 0 is in the record.
#[test]
fn two_signers_at_once_never_lose_a_signature() {
    let s = Scratch::new("attack-race");
    let dir = s.join("run");
    run(&study(), &dir);
    let d = dir.to_str().unwrap();
    let resume = s.join("resume");
    let mut a = command(&["sign", d, "--role", "prepared", "--name", "A. Preparer"])
        .env(PAUSE, "sign:read")
        .env(RESUME, &resume)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let a_err = stderr_lines(&mut a);
    wait_for(&mut a, &a_err, "wearwork test hook: paused at sign:read");
    let mut b = command(&["sign", d, "--role", "prepared", "--name", "D. Other"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let b_err = stderr_lines(&mut b);
    wait_for(&mut b, &b_err, "waiting for the lock of ");
    fs::write(&resume, "").unwrap();
    let (a_code, a_rest) = finish(a, &a_err);
    let (b_code, b_rest) = finish(b, &b_err);
    assert_eq!(a_code, Some(0), "A: {a_rest}");
    assert_eq!(b_code, Some(2), "B: {b_rest}");
    assert!(
        b_rest.contains("role `prepared` is already signed (by A. Preparer"),
        "B: {b_rest}"
    );
    let rec = read_json(dir.join("signoff.json"));
    let sigs = rec["signatures"].as_array().unwrap();
    assert_eq!(sigs.len(), 1, "{rec}");
    assert_eq!(sigs[0]["name"], "A. Preparer");
    assert_eq!(verify(&dir).code, Some(0));
}

fn mkfifo(p: &Path) {
    let st = std::process::Command::new("mkfifo")
        .arg(p)
        .status()
        .unwrap();
    assert!(st.success(), "mkfifo {}", p.display());
}

/// A FIFO in a signed folder (a data file, the record, the report) is refused at once by
/// verify and sign (exit 2, naming it), never waited on; a link to /dev/zero is listed as
/// a link (never read); a signed file replaced by a link to an identical copy outside is
/// changed; a linked outside folder is one extra link, not descended into. Each command
/// runs with a time limit: a regression fails, it does not hang.
#[cfg(unix)]
#[test]
fn special_files_are_refused_and_links_never_followed() {
    use std::os::unix::fs::symlink;
    let s = Scratch::new("attack-special");
    let dir = s.join("run");
    run(&study(), &dir);
    let fresh = copy(&dir, &s.join("unsigned"));
    assert_eq!(sign(&dir, "prepared", "A. Preparer").code, Some(0));
    let d = dir.to_str().unwrap();
    let sign_checked = || {
        wearwork_limited(
            &["sign", d, "--role", "checked", "--name", "B. Checker"],
            Duration::from_secs(30),
        )
    };
    let refused = |o: &Out, what: &str| {
        assert_eq!(o.code, Some(2), "{}", o.describe());
        assert!(
            o.stderr.contains(what),
            "expected `{what}`: {}",
            o.describe()
        );
    };
    // a FIFO among the data
    let pipe = dir.join("c1/pipe");
    mkfifo(&pipe);
    refused(
        &verify_with(&dir, &[]),
        "c1/pipe: a FIFO (named pipe), not a regular file",
    );
    refused(
        &sign_checked(),
        "c1/pipe: a FIFO (named pipe), not a regular file",
    );
    fs::remove_file(&pipe).unwrap();
    // a FIFO as the report, as the record
    for name in ["index.html", "signoff.json"] {
        let keep = s.join(name);
        fs::rename(dir.join(name), &keep).unwrap();
        mkfifo(&dir.join(name));
        refused(
            &verify_with(&dir, &[]),
            &format!("{name}: a FIFO (named pipe), not a regular file"),
        );
        fs::remove_file(dir.join(name)).unwrap();
        fs::rename(&keep, dir.join(name)).unwrap();
    }
    assert_eq!(verify(&dir).code, Some(0));
    // a link to /dev/zero: listed, never read
    symlink("/dev/zero", dir.join("zero")).unwrap();
    not_verified(
        &verify_with(&dir, &[]),
        &["EXTRA    zero (a symbolic link to /dev/zero, not followed)"],
    );
    refused(
        &sign_checked(),
        "extra: zero (a symbolic link to /dev/zero, not followed)",
    );
    fs::remove_file(dir.join("zero")).unwrap();
    // the first signature of a folder holding a link, a FIFO
    symlink("/dev/zero", fresh.join("zero")).unwrap();
    let sign_fresh = || {
        wearwork_limited(
            &[
                "sign",
                fresh.to_str().unwrap(),
                "--role",
                "prepared",
                "--name",
                "A. Preparer",
            ],
            Duration::from_secs(30),
        )
    };
    refused(
        &sign_fresh(),
        "zero is a symbolic link (to /dev/zero); a signed folder holds its files themselves",
    );
    fs::remove_file(fresh.join("zero")).unwrap();
    mkfifo(&fresh.join("study-notes"));
    refused(
        &sign_fresh(),
        "study-notes: a FIFO (named pipe), not a regular file",
    );
    assert!(!fresh.join("signoff.json").exists());
    // the report or the record as a link to /dev/zero
    let keep = s.join("report.html");
    fs::rename(dir.join("index.html"), &keep).unwrap();
    symlink("/dev/zero", dir.join("index.html")).unwrap();
    not_verified(
        &verify_with(&dir, &[]),
        &["CHANGED  index.html (now a symbolic link to /dev/zero, not followed)"],
    );
    fs::remove_file(dir.join("index.html")).unwrap();
    fs::rename(&keep, dir.join("index.html")).unwrap();
    let keep = s.join("record.json");
    fs::rename(dir.join("signoff.json"), &keep).unwrap();
    symlink("/dev/zero", dir.join("signoff.json")).unwrap();
    refused(
        &verify_with(&dir, &[]),
        "signoff.json: a symbolic link (to /dev/zero), not a regular file",
    );
    fs::remove_file(dir.join("signoff.json")).unwrap();
    fs::rename(&keep, dir.join("signoff.json")).unwrap();
    // a signed file replaced by a link to an identical copy outside the folder
    let outside = s.join("outside-samples.csv");
    fs::copy(dir.join("c1/samples.csv"), &outside).unwrap();
    fs::remove_file(dir.join("c1/samples.csv")).unwrap();
    symlink(&outside, dir.join("c1/samples.csv")).unwrap();
    not_verified(
        &verify_with(&dir, &[]),
        &[&format!(
            "CHANGED  c1/samples.csv (now a symbolic link to {}, not followed)",
            outside.display()
        )],
    );
    refused(&sign_checked(), "c1/samples.csv (now a symbolic link to");
    fs::remove_file(dir.join("c1/samples.csv")).unwrap();
    fs::copy(&outside, dir.join("c1/samples.csv")).unwrap();
    // a linked folder outside: one extra link, nothing under it hashed
    let ext = s.join("elsewhere");
    fs::create_dir_all(&ext).unwrap();
    fs::write(ext.join("secret.txt"), "not the lab's").unwrap();
    symlink(&ext, dir.join("more")).unwrap();
    let o = verify_with(&dir, &[]);
    not_verified(
        &o,
        &[&format!(
            "EXTRA    more (a symbolic link to {}, not followed)",
            ext.display()
        )],
    );
    assert!(!o.stdout.contains("secret.txt"), "{}", o.stdout);
    refused(&sign_checked(), "extra: more (a symbolic link to");
    fs::remove_file(dir.join("more")).unwrap();
    assert_eq!(verify(&dir).code, Some(0));
}

/// A study file with a `signoff:` block whose roles are `roles` (YAML flow list).
fn study_with_roles(s: &Scratch, roles: &str) -> String {
    StudyVariant::of(study())
        .edit_all(
            "  roles:\n    - {role: prepared, label: Prepared by, function: Test engineer}\n    - {role: checked, label: Checked by, function: Dynamics specialist}\n    - {role: approved, label: Approved by, name: C. Approver, function: Head of laboratory}\n",
            &format!("  roles: {roles}\n"),
        )
        .write(s, "study.yaml")
}

/// One person cannot sign two roles under two spellings: a name with a right-to-left
/// override or a zero-width space is refused naming the character, a name in look-alike
/// letters of another script is refused as confusable, a comment with a bidi override is
/// refused; a named role's person is not impersonated by look-alike letters; the study's
/// block refuses the same.
#[test]
fn names_that_impersonate_are_refused() {
    let s = Scratch::new("attack-names");
    let dir = s.join("run");
    run(&study(), &dir);
    assert_eq!(sign(&dir, "prepared", "Bob Smith").code, Some(0));
    let d = dir.to_str().unwrap();
    let refused = |name: &str, comment: &str, what: &str| {
        let before = fs::read(dir.join("signoff.json")).unwrap();
        let o = bad_input(&[
            "sign",
            d,
            "--role",
            "checked",
            "--name",
            name,
            "--comment",
            comment,
        ]);
        assert!(
            o.stderr.contains(what),
            "expected `{what}`: {}",
            o.describe()
        );
        assert!(before == fs::read(dir.join("signoff.json")).unwrap());
    };
    refused(
        "\u{202e}htimS boB",
        "",
        "--name: contains U+202E RIGHT-TO-LEFT OVERRIDE at character 1",
    );
    refused(
        "Bob\u{200b} Smith",
        "",
        "--name: contains U+200B ZERO WIDTH SPACE at character 4",
    );
    refused(
        "B. Checker",
        "fine \u{2066}REJECTED\u{2069}",
        "--comment: contains U+2066 LEFT-TO-RIGHT ISOLATE at character 6 (and 1 more hidden character)",
    );
    refused(
        "Воb Smith",
        "",
        "`Воb Smith` can be taken for Bob Smith, who signed role `prepared` of this revision (character 1 of `Воb Smith` is U+0412, not `B`",
    );
    refused("B0b Smith", "", "can be taken for Bob Smith");
    refused(
        "  bob   SMITH ",
        "",
        "Bob Smith already signed role `prepared` of this revision",
    );
    assert_eq!(sign(&dir, "checked", "B. Checker").code, Some(0));
    // the person the block names for `approved`, in Cyrillic look-alike letters
    let o = bad_input(&["sign", d, "--role", "approved", "--name", "C. Аpprover"]);
    assert!(
        o.stderr.contains(
            "the study names C. Approver for role `approved`; `C. Аpprover` looks like it but is another text"
        ),
        "{}",
        o.describe()
    );
    assert_eq!(sign(&dir, "approved", "C. Approver").code, Some(0));
    assert_eq!(verify(&dir).code, Some(0));
    // the block itself
    for (roles, path, what) in [
        (
            "[{role: prepared, name: \"\\u202Ehtims boB\"}]",
            "signoff.roles[0].name",
            "contains U+202E RIGHT-TO-LEFT OVERRIDE at character 1",
        ),
        (
            "[{role: prepared, name: Bob Smith}, {role: checked, name: \"Воb Smith\"}]",
            "signoff.roles[1].name",
            "is also named for role `prepared`",
        ),
        (
            "[{role: prepared, label: \"Prepared\\u200B by\"}]",
            "signoff.roles[0].label",
            "contains U+200B ZERO WIDTH SPACE",
        ),
    ] {
        let p = study_with_roles(&s, roles);
        let o = bad_input(&["check", &p]);
        assert!(
            o.stderr.contains(path) && o.stderr.contains(what),
            "expected `{path}` and `{what}`: {}",
            o.describe()
        );
    }
}

/// A record of format 1 (written by an earlier program) is refused with a message that
/// says what changed and what to do (exit 2).
#[test]
fn a_record_of_the_old_format_is_named() {
    let s = Scratch::new("attack-format");
    let dir = s.join("run");
    run(&study(), &dir);
    fs::write(
        dir.join("signoff.json"),
        r#"{"format": 1, "document": "WW-TEST-2026-001", "revision": "B", "study_as_run_sha256": "", "covered": "", "signatures": []}"#,
    )
    .unwrap();
    for args in [
        vec!["verify", dir.to_str().unwrap()],
        vec!["report", dir.to_str().unwrap()],
        vec![
            "sign",
            dir.to_str().unwrap(),
            "--role",
            "prepared",
            "--name",
            "A",
        ],
    ] {
        let o = bad_input(&args);
        assert!(
            o.stderr.contains(
                "signoff.json: a signature record of format 1: written by an earlier wearwork"
            ) && o.stderr.contains("this program reads format 2 only"),
            "{args:?}: {}",
            o.describe()
        );
    }
}

/// `keygen` writes a private key (mode 0600) and FILE.pub and never replaces a file;
/// `sign --key` records the public key and its fingerprint, shown in the approval table;
/// `verify` names whose key signed, `--trust` requires known keys; an edit of a keyed
/// signature with every hash recomputed is caught by its key signature.
#[test]
fn keyed_signatures_name_their_key_and_resist_a_full_rewrite() {
    let s = Scratch::new("attack-keys");
    let key = s.join("lab.pem");
    let k = key.to_str().unwrap();
    let o = ok(&["keygen", "--out", k]);
    assert!(o.stdout.contains("fingerprint: "), "{}", o.stdout);
    let fp = o
        .stdout
        .split("fingerprint: ")
        .nth(1)
        .unwrap()
        .trim()
        .to_string();
    assert_eq!(fp.len(), 64);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = fs::metadata(&key).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o600, "{mode:o}");
    }
    let before = fs::read(&key).unwrap();
    let o = bad_input(&["keygen", "--out", k]);
    assert!(
        o.stderr
            .contains("exists; `wearwork keygen` never replaces a file")
    );
    assert!(fs::read(&key).unwrap() == before);
    let other = s.join("other.pem");
    ok(&["keygen", "--out", other.to_str().unwrap()]);

    let dir = s.join("run");
    run(&study(), &dir);
    let d = dir.to_str().unwrap();
    let o = ok(&[
        "sign",
        d,
        "--role",
        "prepared",
        "--name",
        "A. Preparer",
        "--key",
        k,
    ]);
    assert!(o.stdout.contains(&format!("key: {fp}")), "{}", o.stdout);
    let rec = read_json(dir.join("signoff.json"));
    assert_eq!(rec["signatures"][0]["key"]["fingerprint"], fp.as_str());
    assert!(read(dir.join("index.html")).contains(&format!("key <code>{}</code>", &fp[..16])));
    let public = format!("{k}.pub");
    let o = verify_with(&dir, &["--trust", &public]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert!(
        o.stdout.contains(&format!(
            "ok       signature 1 (prepared by A. Preparer): signed with key {fp}, trusted ({public})"
        )),
        "{}",
        o.stdout
    );
    let other_pub = format!("{}.pub", other.display());
    not_verified(
        &verify_with(&dir, &["--trust", &other_pub]),
        &["UNTRUSTED signature 1 (prepared by A. Preparer): signed with key"],
    );
    // a keyless second signature is not trusted
    assert_eq!(sign(&dir, "checked", "B. Checker").code, Some(0));
    not_verified(
        &verify_with(&dir, &["--trust", &public]),
        &["UNTRUSTED signature 2 (checked by B. Checker): not signed with a key"],
    );
    // the keyed first signature's comment rewritten, every hash recomputed
    let mut rec: Record = serde_json::from_str(&read(dir.join("signoff.json"))).unwrap();
    rec.signatures[0].comment = "REJECTED".into();
    let first = rec.signatures[0].sha256();
    rec.signatures[1].previous_sha256 = first;
    rec.seal = rec.seal_now();
    fs::write(
        dir.join("signoff.json"),
        serde_json::to_vec_pretty(&rec).unwrap(),
    )
    .unwrap();
    not_verified(
        &verify_with(&dir, &["--hash-only"]),
        &[
            "BROKEN   signoff.json: signature 1 (prepared by A. Preparer): its key_signature does not verify",
        ],
    );
    // a bad key file is bad input
    let junk = s.join("junk.pem");
    fs::write(&junk, "not a key").unwrap();
    let o = bad_input(&[
        "sign",
        d,
        "--role",
        "approved",
        "--name",
        "C. Approver",
        "--key",
        junk.to_str().unwrap(),
    ]);
    assert!(
        o.stderr
            .contains("not an Ed25519 private key in PKCS#8 PEM")
    );
    let o = wearwork(&["verify", d, "--trust", junk.to_str().unwrap()]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
}
