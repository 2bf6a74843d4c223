//! SLURM job arrays (issue 20): `--shard auto` from the array's environment is the
//! explicit `--shard I/N`, and `--threads` follows `SLURM_CPUS_PER_TASK`; a run never
//! writes over finished work of another study, shard or shard count (the folder is byte
//! for byte as it was); `merge` checks every input before it writes, lists every problem
//! at once (exit 2, `--out` untouched), and takes the folder holding the shards; the
//! sbatch recipe `scripts/run.sbatch` (docs/CLUSTER.md) runs as is (here with bash and the
//! array's variables; on a real SLURM in `.ci/slurm`).

use crate::support::{
    BIN, FIXTURES, HOOKS, SLURM_VARS, Scratch, StudyVariant, assert_same_run, bad_input_limited,
    command, ok_silent, output, read, read_json, small,
};
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// The binary with `args` (the SLURM variables of this process removed) and `env` set.
fn run_with(args: &[&str], env: &[(&str, &str)]) -> crate::support::Out {
    output(command(args).envs(env.iter().copied()))
}

#[test]
fn shard_auto_is_the_array_task_and_threads_follow_the_cpus_given() {
    let t = Scratch::new("slurm");
    let study = small();
    let auto = t.join("auto");
    let explicit = t.join("explicit");
    let o = run_with(
        &[
            "run",
            &study,
            "--samples",
            "4",
            "--shard",
            "auto",
            "--out",
            auto.to_str().unwrap(),
        ],
        &[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
            ("SLURM_CPUS_PER_TASK", "1"),
        ],
    );
    assert!(o.status.success(), "{}", o.describe());
    let o = run_with(
        &[
            "run",
            &study,
            "--samples",
            "4",
            "--shard",
            "1/2",
            "--out",
            explicit.to_str().unwrap(),
        ],
        &[],
    );
    assert!(o.status.success(), "{}", o.describe());
    assert_eq!(
        read(auto.join("c1/samples.csv")),
        read(explicit.join("c1/samples.csv"))
    );
    let (a, e) = (
        read_json(auto.join("summary.json")),
        read_json(explicit.join("summary.json")),
    );
    assert_eq!(a["shard"], e["shard"]);
    assert_eq!(a["shard"]["index"], 1);
    // one CPU given, one thread used
    let p = read_json(auto.join("provenance.json"));
    assert_eq!(p["threads"], 1, "{p}");
    // --threads wins over the environment up to the CPUs given, and is clamped to them
    // beyond, with a notice
    let o = run_with(
        &[
            "run",
            &study,
            "--samples",
            "2",
            "--threads",
            "1",
            "--out",
            t.join("one").to_str().unwrap(),
        ],
        &[("SLURM_CPUS_PER_TASK", "2")],
    );
    assert!(o.status.success(), "{}", o.describe());
    assert_eq!(read_json(t.join("one/provenance.json"))["threads"], 1);
    let o = run_with(
        &[
            "run",
            &study,
            "--samples",
            "2",
            "--threads",
            "2",
            "--out",
            t.join("two").to_str().unwrap(),
        ],
        &[("SLURM_CPUS_PER_TASK", "1")],
    );
    assert!(o.status.success(), "{}", o.describe());
    assert!(
        o.stderr
            .contains("note: --threads 2 is more than the 1 CPU available (SLURM_CPUS_PER_TASK): using 1 thread"),
        "{}",
        o.describe()
    );
    assert_eq!(read_json(t.join("two/provenance.json"))["threads"], 1);
}

#[test]
fn shard_auto_outside_an_array_is_bad_input() {
    let t = Scratch::new("slurm-none");
    let out = t.join("out");
    let study = small();
    let o = run_with(
        &[
            "run",
            &study,
            "--shard",
            "auto",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(
        o.stderr.starts_with("error: --shard auto:")
            && o.stderr.contains("not a task of a SLURM job array"),
        "{}",
        o.stderr
    );
    assert!(!out.exists());
    let o = run_with(
        &[
            "run",
            &study,
            "--samples",
            "2",
            "--out",
            out.to_str().unwrap(),
        ],
        &[("SLURM_CPUS_PER_TASK", "0")],
    );
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(o.stderr.contains("SLURM_CPUS_PER_TASK=0"), "{}", o.stderr);
}

/// Every file under `dir` (relative path → bytes), to show that a refused command changed
/// nothing.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, d: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        let mut entries: Vec<PathBuf> = fs::read_dir(d)
            .unwrap_or_else(|e| panic!("cannot list {}: {e}", d.display()))
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().to_path_buf();
                out.insert(rel, fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// `wearwork run` of the small study with 8 samples (one thread) and `extra` into `out`.
fn run8<'a>(study: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "run",
        study,
        "--samples",
        "8",
        "--threads",
        "1",
        "--out",
        out,
    ];
    a.extend_from_slice(extra);
    a
}

/// Refused with exit 2, naming what the folder holds and what the run is, shards written
/// `I/N` (never Rust's Debug form), and the folder left byte for byte as it was.
fn refused(args: &[&str], dir: &Path, holds: &[&str]) {
    let before = snapshot(dir);
    let o = bad_input_limited(args);
    for h in holds {
        assert!(o.stderr.contains(h), "no `{h}` in: {}", o.describe());
    }
    assert!(
        !o.stderr.contains("Shard {") && !o.stderr.contains("Some("),
        "a Debug-printed shard: {}",
        o.stderr
    );
    assert_eq!(
        snapshot(dir),
        before,
        "wearwork {args:?} changed {}",
        dir.display()
    );
}

/// A shard (with or without --resume) into another shard's finished folder, a shard of
/// another count, another study, an unfinished run of another study, and a samples.csv
/// without run.json: each refused, the folder byte-identical afterwards.
#[test]
fn a_run_never_overwrites_finished_work_of_another_shard_or_study() {
    let t = Scratch::new("slurm-occupied");
    let study = small();
    let a = t.at("shard0");
    ok_silent(&run8(&study, &a, &["--shard", "0/4"]));
    let dir = Path::new(&a);
    for resume in [false, true] {
        let r: &[&str] = if resume { &["--resume"] } else { &[] };
        let mut args = run8(&study, &a, &["--shard", "1/4"]);
        args.extend_from_slice(r);
        refused(&args, dir, &["shard 0/4", "this run: shard 1/4"]);
        let mut args = run8(&study, &a, &["--shard", "0/2"]);
        args.extend_from_slice(r);
        refused(&args, dir, &["shard 0/4", "this run: shard 0/2"]);
        let mut args = run8(&study, &a, &[]);
        args.extend_from_slice(r);
        refused(&args, dir, &["shard 0/4", "this run: unsharded"]);
    }
    // another study (the same case names): with and without --resume
    let other = StudyVariant::small()
        .edit("name: small", "name: other_study")
        .write(&t, "other.yaml");
    refused(
        &run8(&other, &a, &["--shard", "0/4"]),
        dir,
        &["another study", "other_study", "`small`"],
    );
    refused(
        &run8(&other, &a, &["--shard", "0/4", "--resume"]),
        dir,
        &["another study"],
    );
    // an unfinished run of another study (no summary yet): refused too
    fs::remove_file(dir.join("summary.json")).unwrap();
    refused(
        &run8(&other, &a, &["--shard", "0/4", "--resume"]),
        dir,
        &["another study"],
    );
    // the same shard again still completes its own folder
    ok_silent(&run8(&study, &a, &["--shard", "0/4", "--resume"]));
    // data from elsewhere: a samples.csv without run.json
    let f = t.join("foreign");
    fs::create_dir_all(f.join("c1")).unwrap();
    fs::write(f.join("c1/samples.csv"), "index,x\n0,1.5\n1,2.5\n").unwrap();
    let fs_ = f.display().to_string();
    for extra in [&[][..], &["--resume"][..]] {
        refused(
            &run8(&study, &fs_, extra),
            &f,
            &["samples.csv", "no run.json", "2 row(s)"],
        );
    }
}

/// Four shards in one parent folder, as the recipe writes them.
fn four_shards(t: &Scratch, study: &str) -> PathBuf {
    let parent = t.join("shards");
    for i in 0..4 {
        let out = parent.join(i.to_string()).display().to_string();
        let shard = format!("{i}/4");
        ok_silent(&run8(study, &out, &["--shard", &shard]));
    }
    parent
}

/// A cancelled shard (no summary), a missing one and a duplicated one: merge lists all
/// three at once with exit 2 and writes nothing (a new --out is not created, an existing
/// one is unchanged); the advised command completes the shard, and the merge of the parent
/// folder then equals the merge of the explicit list and the unsharded run.
#[test]
fn merge_lists_every_problem_and_writes_nothing() {
    let t = Scratch::new("slurm-merge");
    let study = small();
    let parent = four_shards(&t, &study);
    let p = |i: u32| parent.join(i.to_string()).display().to_string();
    // shard 2 cancelled while it ran (its summary not written yet), shard 3 elsewhere,
    // shard 1 copied
    fs::remove_file(parent.join("2/summary.json")).unwrap();
    let away = t.join("away3");
    fs::rename(parent.join("3"), &away).unwrap();
    let dup = t.at("dup1");
    fs::create_dir_all(&dup).unwrap();
    for f in snapshot(&parent.join("1")).keys() {
        let to = Path::new(&dup).join(f);
        fs::create_dir_all(to.parent().unwrap()).unwrap();
        fs::copy(parent.join("1").join(f), to).unwrap();
    }
    let out = t.at("merged");
    let parent_s = parent.display().to_string();
    let o = bad_input_limited(&["merge", &parent_s, &dup, "--out", &out]);
    let e = &o.stderr;
    assert!(e.contains("3 problems"), "{e}");
    assert!(
        e.contains(&format!("{} (shard 2/4): unfinished or cancelled", p(2)))
            && e.contains("rerun it with --resume")
            && e.contains("--shard 2/4 --resume --out")
            && e.contains("sbatch --array=2 run.sbatch"),
        "no resume advice: {e}"
    );
    assert!(
        e.contains(&format!("shard 1/4 is given twice: {} and {dup}", p(1))),
        "{e}"
    );
    assert!(e.contains("1 of 4 shards missing: 3/4"), "{e}");
    assert!(!e.contains("Shard {"), "{e}");
    assert!(!Path::new(&out).exists(), "a refused merge created --out");
    // an existing --out (an earlier merge's leftovers) is left as it was
    let existing = t.join("existing");
    fs::create_dir_all(&existing).unwrap();
    fs::write(existing.join("notes.txt"), "mine\n").unwrap();
    let before = snapshot(&existing);
    let ex = existing.display().to_string();
    let o = bad_input_limited(&["merge", &p(0), &p(1), &p(2), "--out", &ex]);
    assert!(o.stderr.contains("unfinished or cancelled"), "{}", o.stderr);
    assert_eq!(
        snapshot(&existing),
        before,
        "a refused merge wrote into --out"
    );

    // the advice, as printed (the study file by its name), completes shard 2
    let cmd = e
        .split("rerun it with --resume: `")
        .nth(1)
        .and_then(|r| r.split('`').next())
        .expect("a command in backquotes");
    let words: Vec<String> = cmd
        .split_whitespace()
        .skip(1)
        .map(|w| w.replace(".../small.yaml", &format!("{FIXTURES}/small.yaml")))
        .collect();
    let words: Vec<&str> = words.iter().map(|s| s.as_str()).collect();
    ok_silent(&words);
    fs::rename(&away, parent.join("3")).unwrap();

    let from_parent = t.at("from-parent");
    ok_silent(&["merge", &parent_s, "--out", &from_parent]);
    let listed = t.at("listed");
    ok_silent(&["merge", &p(3), &p(1), &p(0), &p(2), "--out", &listed]);
    let whole = t.at("whole");
    ok_silent(&run8(&study, &whole, &[]));
    assert_same_run(&whole, &from_parent);
    assert_same_run(&listed, &from_parent);
    // --out inside the inputs: refused
    let o = bad_input_limited(&["merge", &parent_s, "--out", &p(0)]);
    assert!(
        o.stderr.contains("one of the folders being merged"),
        "{}",
        o.stderr
    );
}

/// A folder that is neither a shard nor holds shards, and one that does not exist: both
/// named, exit 2.
#[test]
fn merge_of_folders_that_hold_no_shards_is_bad_input() {
    let t = Scratch::new("slurm-merge-none");
    let empty = t.at("empty");
    fs::create_dir_all(&empty).unwrap();
    let none = t.at("none");
    let out = t.at("out");
    let o = bad_input_limited(&["merge", &empty, &none, "--out", &out]);
    assert!(
        o.stderr
            .contains(&format!("{empty} is neither a shard folder"))
            && o.stderr.contains(&format!("{none}: no such folder")),
        "{}",
        o.stderr
    );
    assert!(!Path::new(&out).exists());
}

/// The sbatch recipe of docs/CLUSTER.md, `scripts/run.sbatch` (which `.ci/slurm` submits).
fn recipe() -> String {
    read(concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/run.sbatch"))
}

/// The recipe as is, run by bash with the variables of an array task (2 tasks, the sample
/// count lowered through SAMPLES): each task a shard, the first run and the rerun the same
/// command (--resume), and the merge of the shards' folder the unsharded run. Outside an
/// array, and without the binary on PATH, the script says so (exit 2). docs/CLUSTER.md
/// names the script and the settings it reads.
#[test]
fn the_sbatch_recipe_runs_as_is() {
    let text = recipe();
    assert!(text.starts_with("#!/bin/bash\n"), "{text}");
    for want in [
        "#SBATCH --array=",
        "#SBATCH --output=logs/%A_%a.out",
        "--resume",
        "SAMPLES",
    ] {
        assert!(text.contains(want), "no `{want}` in the recipe:\n{text}");
    }
    let doc = read(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/CLUSTER.md"));
    for want in [
        "scripts/run.sbatch",
        "STUDY",
        "TASKS",
        "SHARDS",
        "SAMPLES",
        "ARGS",
    ] {
        assert!(doc.contains(want), "docs/CLUSTER.md does not name `{want}`");
    }
    let t = Scratch::new("slurm-recipe");
    let script = t.join("run.sbatch");
    fs::write(&script, &text).unwrap();
    let bin_dir = Path::new(BIN).parent().unwrap();
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    // bash from this process's PATH (the child's PATH may lack it)
    let bash = std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())
        .map(|d| d.join("bash"))
        .find(|p| p.is_file())
        .expect("no bash on PATH");
    let task = |id: &str, path: &str| {
        let mut c = std::process::Command::new(&bash);
        c.arg(&script)
            .current_dir(t.path())
            .env("PATH", path)
            .env("STUDY", small())
            .env("TASKS", "2")
            .env("SAMPLES", "8")
            .env("ARGS", "--threads 1")
            .env("SHARDS", "shards");
        for v in HOOKS.iter().chain(&SLURM_VARS) {
            c.env_remove(v);
        }
        if !id.is_empty() {
            c.env("SLURM_ARRAY_TASK_ID", id);
        }
        output(&mut c)
    };
    for id in ["0", "1", "1"] {
        let o = task(id, &path);
        assert_eq!(o.code, Some(0), "task {id}: {}", o.describe());
    }
    let merged = t.at("merged");
    ok_silent(&["merge", &t.at("shards"), "--out", &merged]);
    let whole = t.at("whole");
    ok_silent(&run8(&small(), &whole, &[]));
    assert_same_run(&whole, &merged);
    let o = task("", &path);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(
        o.stderr.contains("not a task of a SLURM job array"),
        "{}",
        o.stderr
    );
    let o = task("0", "/nonexistent");
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(o.stderr.contains("wearwork is not on PATH"), "{}", o.stderr);
}
