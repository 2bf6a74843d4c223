//! SLURM job arrays (issue 20, point 2): `--shard auto` from the array's environment is
//! the explicit `--shard I/N`, and `--threads` follows `SLURM_CPUS_PER_TASK`.

use crate::support::{Scratch, command, output, read, read_json, small};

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
    // --threads still wins over the environment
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
    assert_eq!(read_json(t.join("two/provenance.json"))["threads"], 2);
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
