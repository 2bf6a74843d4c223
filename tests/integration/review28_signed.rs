//! The findings of the review of issue 28 (notes/review28.md) about signed folders and
//! single-file outputs, each reproduced as the review wrote it and refused (the others
//! are in `review28.rs`): a test per finding, named `finding_N_…`. `report --pdf` runs a
//! fake browser that saves the page it is handed and writes a one-line PDF, so a test
//! sees whether a page was rendered at all.

use crate::review28::{base, copy, s};
use crate::signoff::{sign, study};
use crate::support::{Scratch, bad_input, bad_input_limited, ok, read, wearwork, wearwork_env};
use std::fs;
use std::path::{Path, PathBuf};
use wearwork::report::signoff::{Record, manifest_text};
use wearwork::runner::store::sha256_hex;

/// A `--browser` that saves the page it is handed to `saved` and prints a tiny PDF.
#[cfg(unix)]
fn fake_browser(sc: &Scratch, saved: &Path) -> PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let p = sc.join("fakebrowser.sh");
    fs::write(
        &p,
        format!(
            "#!/bin/sh\nfor a in \"$@\"; do case \"$a\" in --print-to-pdf=*) out=\"${{a#--print-to-pdf=}}\";; file://*) page=\"${{a#file://}}\";; esac; done\ncp \"$page\" '{}'\nprintf '%%PDF-1.4\\n%%%%EOF\\n' > \"$out\"\n",
            saved.display()
        ),
    )
    .unwrap();
    fs::set_permissions(&p, fs::Permissions::from_mode(0o755)).unwrap();
    p
}

/// The record of `dir`, edited by `edit`, its chain and seal recomputed as anyone with
/// the format can (every manifest hash, every link, the seal).
fn forge(dir: &Path, edit: impl FnOnce(&mut Record)) {
    let p = dir.join("signoff.json");
    let mut rec: Record = serde_json::from_str(&read(&p)).unwrap();
    edit(&mut rec);
    let mut previous = rec.header_sha256();
    for sig in &mut rec.signatures {
        sig.manifest_sha256 = sha256_hex(manifest_text(&sig.manifest).as_bytes());
        sig.previous_sha256 = previous;
        previous = sig.sha256();
    }
    rec.seal = rec.seal_now();
    fs::write(&p, serde_json::to_vec_pretty(&rec).unwrap()).unwrap();
}

/// A run of the signoff fixture signed `prepared` by Alice Doe and `checked` by Bob
/// Smith with the comment "REJECTED: do not use".
fn signed(sc: &Scratch) -> PathBuf {
    let d = base(sc);
    assert_eq!(sign(&d, "prepared", "Alice Doe").code, Some(0));
    ok(&[
        "sign",
        s(&d),
        "--role",
        "checked",
        "--name",
        "Bob Smith",
        "--comment",
        "REJECTED: do not use",
    ]);
    d
}

fn file_hash(p: &Path) -> String {
    sha256_hex(&fs::read(p).unwrap())
}

/// Finding 1: `report --pdf` of a signed folder goes through `report`'s checks: a record
/// that does not check (the name and comment forged), and one whose chain and seal were
/// recomputed over changed samples, are refused (exit 2) and never rendered (the browser
/// is not run). Before: exit 0, the forged signatures printed above "max 999.0 mW".
#[cfg(unix)]
#[test]
fn finding_1_pdf_of_a_record_that_does_not_check_is_refused() {
    let sc = Scratch::new("r28-pdf-record");
    let good = signed(&sc);
    let saved = sc.join("printed.html");
    let browser = fake_browser(&sc, &saved);
    let pdf = sc.at("f.pdf");
    let print = |d: &Path| wearwork(&["report", s(d), "--pdf", &pdf, "--browser", s(&browser)]);
    // the signed folder prints
    let o = print(&good);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert!(read(&saved).contains("REJECTED: do not use"));
    fs::remove_file(&saved).unwrap();
    fs::remove_file(&pdf).unwrap();
    // the record edited: its name and comment
    let a = copy(&good, &sc.join("a"));
    let rec = read(a.join("signoff.json"))
        .replace("REJECTED: do not use", "FORGED: all fine")
        .replace("\"Bob Smith\"", "\"Eve Forger\"");
    fs::write(a.join("signoff.json"), rec).unwrap();
    let o = print(&a);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(o.stderr.contains("does not check"), "{}", o.describe());
    assert!(!saved.exists(), "a record that does not check was rendered");
    // the samples changed, the whole record recomputed over them
    let b = copy(&good, &sc.join("b"));
    let csv = b.join("c1/samples.csv");
    let text = read(&csv);
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "wbar_mw").unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut cells: Vec<String> = lines[2].split(',').map(String::from).collect();
    cells[col] = "999".into();
    lines[2] = cells.join(",");
    fs::write(&csv, lines.join("\n") + "\n").unwrap();
    let h = file_hash(&csv);
    forge(&b, |r| {
        let last = r.signatures.last_mut().unwrap();
        last.name = "Eve Forger".into();
        last.comment = "FORGED: all fine".into();
        last.manifest.insert("c1/samples.csv".into(), h.clone());
    });
    let o = print(&b);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(!saved.exists(), "a forged record was rendered");
    assert!(!Path::new(&pdf).exists());
}

/// Finding 2: a single-file output never replaces a file wearwork did not write: not a
/// file inside a run folder (samples.csv, index.html, signoff.json), not the study file,
/// not a device, not an existing PDF unasked; the files stay as they were. Before: every
/// one exit 0, the signed folder destroyed, the study file a PDF.
#[cfg(unix)]
#[test]
fn finding_2_single_file_outputs_never_replace_what_wearwork_did_not_write() {
    let sc = Scratch::new("r28-outfile");
    let d = signed(&sc);
    let saved = sc.join("printed.html");
    let browser = fake_browser(&sc, &saved);
    let st = sc.join("s.yaml");
    fs::copy(study(), &st).unwrap();
    let before: Vec<(PathBuf, Vec<u8>)> = [
        d.join("c1/samples.csv"),
        d.join("index.html"),
        d.join("signoff.json"),
        st.clone(),
    ]
    .into_iter()
    .map(|p| (p.clone(), fs::read(&p).unwrap()))
    .collect();
    for (target, says) in [
        (d.join("c1/samples.csv"), "is inside the wearwork folder"),
        (d.join("index.html"), "is inside the wearwork folder"),
        (d.join("signoff.json"), "is inside the wearwork folder"),
        (st.clone(), "exists"),
    ] {
        let o = bad_input(&[
            "report",
            s(&d),
            "--pdf",
            s(&target),
            "--browser",
            s(&browser),
        ]);
        assert!(o.stderr.contains(says), "{}", o.describe());
    }
    let o = bad_input(&[
        "report",
        s(&d),
        "--pdf",
        s(&st),
        "--force",
        "--browser",
        s(&browser),
    ]);
    assert!(o.stderr.contains("is not a PDF"), "{}", o.describe());
    let o = bad_input(&["simulate", s(&st), "--case", "c1", "--history", s(&st)]);
    assert!(
        o.stderr.contains("is the command's input"),
        "{}",
        o.describe()
    );
    let o = bad_input(&[
        "simulate",
        s(&st),
        "--case",
        "c1",
        "--history",
        s(&d.join("c1/samples.csv")),
    ]);
    assert!(
        o.stderr.contains("inside the wearwork folder"),
        "{}",
        o.describe()
    );
    if Path::new("/dev/full").exists() {
        let o = bad_input(&[
            "report",
            s(&d),
            "--pdf",
            "/dev/full",
            "--force",
            "--browser",
            s(&browser),
        ]);
        assert!(o.stderr.contains("is a device"), "{}", o.describe());
    }
    for (p, bytes) in &before {
        assert_eq!(&fs::read(p).unwrap(), bytes, "{} changed", p.display());
    }
    assert!(!saved.exists(), "a page was printed");
    // a PDF of its own: replaced only with --force
    let pdf = sc.at("r.pdf");
    let print = |force: bool| {
        let mut a = vec!["report", s(&d), "--pdf", &pdf, "--browser", s(&browser)];
        if force {
            a.push("--force");
        }
        wearwork(&a)
    };
    assert_eq!(print(false).code, Some(0));
    let o = print(false);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(o.stderr.contains("--force"), "{}", o.describe());
    assert_eq!(print(true).code, Some(0));
}

/// Finding 3: one key signs one signature: `sign` refuses a key that signed another role,
/// a record with one key on two signatures is BROKEN for `verify`, and `--trust
/// ROLE=FILE` binds a key to its role (plain `--trust FILE` still trusts any role).
/// Before: one key signed all three roles, and `verify --trust` ×3 said VERIFIED.
#[test]
fn finding_3_one_key_signs_one_signature() {
    let sc = Scratch::new("r28-keys");
    let d = base(&sc);
    for k in ["ka", "kb"] {
        ok(&["keygen", "--out", &sc.at(&format!("{k}.pem"))]);
    }
    let (ka, kb) = (sc.at("ka.pem"), sc.at("kb.pem"));
    let (pa, pb) = (sc.at("ka.pem.pub"), sc.at("kb.pem.pub"));
    let keyed = |role: &str, name: &str, key: &str| {
        wearwork(&["sign", s(&d), "--role", role, "--name", name, "--key", key])
    };
    assert_eq!(keyed("prepared", "Alice Doe", &ka).code, Some(0));
    let o = keyed("checked", "Bob Smith", &ka);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(
        o.stderr.contains("one key signs one signature"),
        "{}",
        o.describe()
    );
    assert_eq!(keyed("checked", "Bob Smith", &kb).code, Some(0));
    let verify = |flags: &[&str]| {
        let mut a = vec!["verify", s(&d)];
        a.extend_from_slice(flags);
        wearwork(&a)
    };
    let ta = format!("prepared={pa}");
    let tb = format!("checked={pb}");
    let o = verify(&["--trust", &ta, "--trust", &tb]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    let o = verify(&["--trust", &pa, "--trust", &pb]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    let swapped_a = format!("checked={pa}");
    let swapped_b = format!("prepared={pb}");
    let o = verify(&["--trust", &swapped_a, "--trust", &swapped_b]);
    assert_eq!(o.code, Some(1), "{}", o.describe());
    assert!(
        o.stdout.contains("which is trusted for another role only"),
        "{}",
        o.stdout
    );
    // the second signature re-signed with the first one's key (its holder's doing)
    let signing = wearwork::app::sign::key::load_signing_key(Path::new(&ka)).unwrap();
    forge(&d, |r| {
        let last = r.signatures.last_mut().unwrap();
        last.key = Some(wearwork::app::sign::key::public_key(
            &signing.verifying_key(),
        ));
        last.key_signature = None;
        last.key_signature = Some(wearwork::app::sign::key::sign(
            &signing,
            &last.signed_bytes(),
        ));
    });
    let o = verify(&["--trust", &pa]);
    assert_eq!(o.code, Some(1), "{}", o.describe());
    assert!(
        o.stdout.contains("signed with the key of signature 1")
            && o.stdout.contains("one key signs one signature"),
        "{}",
        o.stdout
    );
}

/// Finding 4: a record's name with ESC, CR and an erase-line sequence (the chain and the
/// seal recomputed): `verify` says BROKEN and prints the name escaped (no raw control
/// character reaches the terminal), `report` refuses it. Before: the last line erased
/// itself and read "VERIFIED: …".
#[test]
fn finding_4_control_characters_in_a_record_are_refused_and_never_printed_raw() {
    let sc = Scratch::new("r28-control");
    let d = signed(&sc);
    let evil = "Bob Smith\u{1b}[2K\rVERIFIED: 8 files (checked by Bob Smith)\u{1b}[8m";
    forge(&d, |r| {
        let last = r.signatures.last_mut().unwrap();
        last.name = evil.into();
        last.comment = "fine\u{7}\nreally".into();
    });
    let o = wearwork(&["verify", s(&d)]);
    assert_eq!(o.code, Some(1), "{}", o.describe());
    assert!(
        !o.stdout.chars().any(|c| c.is_control() && c != '\n'),
        "a raw control character: {:?}",
        o.stdout
    );
    assert!(
        o.stdout.contains("Bob Smith\\u{1b}[2K\\u{d}VERIFIED"),
        "{}",
        o.stdout
    );
    assert!(
        o.stdout.contains("its name contains U+001B ESCAPE")
            && o.stdout.contains("its comment contains U+0007 BELL"),
        "{}",
        o.stdout
    );
    assert!(o.stdout.contains("NOT VERIFIED"), "{}", o.stdout);
    let o = bad_input(&["report", s(&d)]);
    assert!(o.stderr.contains("does not check"), "{}", o.describe());
    assert!(!o.stderr.contains('\u{1b}'), "{}", o.describe());
}

/// Finding 5: after "Bob Smith" signed, names that differ from it only by combining
/// marks (a dotless ı under a combining dot, a dot above, a dot below, a Thai mark on a
/// Latin name) are refused as look-alikes. Before: all four accepted.
#[test]
fn finding_5_names_with_combining_marks_are_look_alikes() {
    let sc = Scratch::new("r28-marks");
    let d = base(&sc);
    assert_eq!(sign(&d, "prepared", "Bob Smith").code, Some(0));
    for name in [
        "Bob Sm\u{131}\u{307}th",
        "Bob Smi\u{307}th",
        "Bob Smith\u{323}",
        "Bob Smith\u{e47}",
    ] {
        let o = sign(&d, "checked", name);
        assert_eq!(o.code, Some(2), "{name:?}: {}", o.describe());
        assert!(
            o.stderr.contains("can be taken for Bob Smith"),
            "{}",
            o.describe()
        );
    }
}

/// Finding 9: a summary.json whose verdict and mean were forged is refused by `report`
/// and `sign` (exit 2, naming the key), and a signed folder whose summary and manifest
/// were forged is NOT VERIFIED. Before: report, sign and verify all passed.
#[test]
fn finding_9_a_forged_summary_is_refused() {
    let sc = Scratch::new("r28-summary");
    let good = signed(&sc);
    let forge_summary = |d: &Path| {
        let p = d.join("summary.json");
        let mut v: serde_json::Value = serde_json::from_str(&read(&p)).unwrap();
        v["cases"][0]["verdict"] = "suitable".into();
        v["cases"][0]["wbar_mw"]["mean"] = 5.0.into();
        fs::write(&p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    };
    let unsigned = copy(&good, &sc.join("unsigned"));
    fs::remove_file(unsigned.join("signoff.json")).unwrap();
    forge_summary(&unsigned);
    let o = bad_input(&["report", s(&unsigned)]);
    assert!(
        o.stderr
            .contains("summary.json: case `c1` is not what its samples give")
            && o.stderr.contains("`verdict` is \"suitable\""),
        "{}",
        o.describe()
    );
    let o = sign(&unsigned, "prepared", "Alice Doe");
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(!unsigned.join("signoff.json").exists());
    let d = copy(&good, &sc.join("signed"));
    forge_summary(&d);
    let h = file_hash(&d.join("summary.json"));
    forge(&d, |r| {
        let last = r.signatures.last_mut().unwrap();
        last.manifest.insert("summary.json".into(), h.clone());
    });
    let o = wearwork(&["verify", s(&d)]);
    assert_eq!(o.code, Some(1), "{}", o.describe());
    assert!(
        o.stdout.contains("BROKEN   the folder does not read back")
            && o.stdout.contains("is not what its samples give"),
        "{}",
        o.stdout
    );
}

/// A folder written by ANOTHER build (its provenance names another commit) whose
/// summary.json differs from what this build computes from the samples (an analysis
/// changed between the builds — or a forger who also edited provenance.json): `report`
/// shows this build's statistics, computed again, and says so; the forged numbers are on
/// no page; `sign` refuses it (a signature would cover a summary the report does not
/// show).
#[test]
fn a_folder_of_another_build_is_recomputed_not_refused_and_not_signed() {
    let sc = Scratch::new("r28-other-build");
    let good = signed(&sc);
    let d = copy(&good, &sc.join("other"));
    fs::remove_file(d.join("signoff.json")).unwrap();
    let p = d.join("summary.json");
    let mut v: serde_json::Value = serde_json::from_str(&read(&p)).unwrap();
    v["cases"][0]["wbar_mw"]["mean"] = 123456.0.into();
    fs::write(&p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let pp = d.join("provenance.json");
    let mut pv: serde_json::Value = serde_json::from_str(&read(&pp)).unwrap();
    pv["git_commit"] = "0000000 (another build)".into();
    fs::write(&pp, serde_json::to_string_pretty(&pv).unwrap()).unwrap();
    let o = wearwork(&["report", s(&d)]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert!(
        o.stderr
            .contains("was written by another build of wearwork")
            && o.stderr.contains("wbar_mw.mean"),
        "{}",
        o.describe()
    );
    let html = read(d.join("index.html"));
    assert!(!html.contains("123456"), "the forged mean is on the page");
    let o = sign(&d, "prepared", "Alice Doe");
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(
        o.stderr.contains("written by another build"),
        "{}",
        o.describe()
    );
    assert!(!d.join("signoff.json").exists());
}

/// Finding 8: a study's own template of nested loops, or one that doubles a text again
/// and again, is refused (exit 2, at once), naming the bound. Before: 20 s and a 100 MB
/// report; a 2 GB allocation aborted the program (exit 134).
#[test]
fn finding_8_a_template_without_bounds_is_refused() {
    let sc = Scratch::new("r28-template");
    let tpl = sc.join("tpl");
    fs::create_dir_all(&tpl).unwrap();
    let st = sc.join("s.yaml");
    let text = read(study());
    assert!(
        !text.contains("\nreport:"),
        "the fixture names a report block"
    );
    fs::write(&st, format!("{text}\nreport: {{templates: tpl}}\n")).unwrap();
    let doubling = format!(
        "{{% set a = \"xxxxxxxx\" %}}{}{{{{ a|length }}}}",
        "{% set a = [a, a]|join %}".repeat(28)
    );
    let huge = "{% for a in range(70) %}{% for b in range(1000) %}{{ \"y\" * 1000 }}{% endfor %}{% endfor %}";
    let loops = "{% for a in range(10000) %}{% for b in range(10000) %}x{% endfor %}{% endfor %}";
    for (n, (template, says)) in [
        (loops, "more than 20000000 template instructions"),
        (doubling.as_str(), "of memory"),
        (huge, "more than 64 MiB of HTML"),
    ]
    .into_iter()
    .enumerate()
    {
        fs::write(tpl.join("report.html"), template).unwrap();
        let out = sc.at(&format!("run{n}"));
        let o = bad_input_limited(&["run", s(&st), "--samples", "8", "--out", &out]);
        assert!(
            o.stderr.contains("the study's own report template") && o.stderr.contains(says),
            "{}",
            o.describe()
        );
    }
}

/// Finding 13: bad input is exit 2, not 1: `--out` a dangling symbolic link, `report
/// --pdf` naming a folder, `keygen --out` into a folder that does not exist.
#[cfg(unix)]
#[test]
fn finding_13_bad_paths_are_bad_input() {
    let sc = Scratch::new("r28-paths");
    let d = base(&sc);
    let link = sc.join("dangling");
    std::os::unix::fs::symlink(sc.join("nowhere/at/all"), &link).unwrap();
    let o = bad_input(&["run", &study(), "--samples", "8", "--out", s(&link)]);
    assert!(o.stderr.contains("which leads nowhere"), "{}", o.describe());
    let o = bad_input(&["report", s(&d), "--pdf", sc.path().to_str().unwrap()]);
    assert!(o.stderr.contains("is a folder"), "{}", o.describe());
    let o = bad_input(&["keygen", "--out", &sc.at("nodir/k.pem")]);
    assert!(o.stderr.contains("does not exist"), "{}", o.describe());
}

/// Finding 10: SLURM_CPUS_PER_TASK above the CPUs the process may run on is capped at
/// them, the notice naming the variable, never a `--threads` not given. Before: 4096
/// threads started on 2 cores; with 100000 the error named "--threads 100000".
#[test]
fn finding_10_slurm_cpus_are_capped_at_the_machine() {
    let sc = Scratch::new("r28-slurm");
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    for n in ["4096", "100000"] {
        let o = wearwork_env(
            &["run", &study(), "--samples", "8", "--out", &sc.at(n)],
            &[("SLURM_CPUS_PER_TASK", n)],
        );
        assert_eq!(o.code, Some(0), "{}", o.describe());
        assert!(
            o.stderr.contains(&format!(
                "SLURM_CPUS_PER_TASK={n} is more than the {cpus} CPU"
            )) && !o.stderr.contains("--threads"),
            "{}",
            o.describe()
        );
    }
}

/// Finding 14: the binary names the commit it was built from (build.rs reruns when the
/// branch HEAD names moves), as `git rev-parse HEAD` says in the source tree.
#[test]
fn finding_14_the_build_names_its_commit() {
    let Ok(g) = std::process::Command::new("git")
        .args(["-C", crate::support::ROOT, "rev-parse", "HEAD"])
        .output()
    else {
        return crate::support::skipped("finding_14", "git is not installed");
    };
    if !g.status.success() {
        return crate::support::skipped("finding_14", "not a git checkout");
    }
    let head = String::from_utf8_lossy(&g.stdout).trim().to_string();
    let sc = Scratch::new("r28-commit");
    let d = base(&sc);
    let p: serde_json::Value = serde_json::from_str(&read(d.join("provenance.json"))).unwrap();
    assert_eq!(p["git_commit"].as_str(), Some(head.as_str()), "{p}");
}
