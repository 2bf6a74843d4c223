//! Bounded work, refused or stated before it starts (issue 28, findings 9, 10, 11 and 14):
//! counts computed with checked arithmetic and refused above their caps (sweep grid points,
//! cases, samples and time steps of a study), YAML aliases bounded before deserialising,
//! every numeric command-line option range-checked, `--threads` capped at the CPUs, a mode
//! cap for the stability limit's cost, `check` linear in the number of cases, and the
//! duration estimate and the peak memory said before a run. The large inputs are generated
//! here, not committed. Every invocation has a time limit: a regression that starts the
//! unbounded work fails the test instead of hanging it.

use crate::support::{
    MEMORY, Out, SAMPLE_SECONDS, STATS_SECONDS, Scratch, StudyVariant, assert_bad_input, command,
    read, read_json, small, wearwork_limited,
};
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

/// The bound on one invocation of these tests (each takes well under a second here).
const LIMIT: Duration = Duration::from_secs(20);

/// small.yaml's text with its two tabulated modes replaced by the lines `modes`.
fn with_modes(small: String, modes: &str) -> String {
    let start = small.find("        - {f_hz: 11.1").unwrap();
    let end = small.find("support:").unwrap();
    format!("{}{modes}{}", &small[..start], &small[end..])
}

/// `check FILE`, required to be refused (exit 2), within [`LIMIT`].
fn refused(file: &str) -> Out {
    let args = ["check", file];
    let o = wearwork_limited(&args, LIMIT);
    assert_bad_input(&o, &args);
    o
}

/// The 1-based line of the first line of `text` that starts (after blanks) with `prefix`.
fn line_of(text: &str, prefix: &str) -> usize {
    text.lines()
        .position(|l| l.trim_start().starts_with(prefix))
        .unwrap_or_else(|| panic!("no line starts with {prefix:?}"))
        + 1
}

/// Finding 9: 16 variables × 16 values are 2^64 grid points, which a wrapping product
/// counted as 0 ("valid, 1 case(s)"); the count is checked and refused at the grid's line
/// with the cap and the count. So is a study whose sweeps together pass the case cap.
#[test]
fn sweep_grid_counts_do_not_wrap() {
    let t = Scratch::new("bounds-grid");
    let axes = [
        "drive.m1",
        "drive.m2",
        "drive.r",
        "drive.alpha",
        "drive.beta_deg",
        "drive.f_hz",
        "support.kc",
        "support.cc",
        "support.gap",
        "friction.mu",
        "friction.v_stick",
        "friction.v_reg",
        "time.t_end",
        "time.t_avg",
        "regimes.no_contact_below",
        "regimes.sticking_above",
    ];
    let values: Vec<String> = (1..=16).map(|i| format!("{i}")).collect();
    let mut sweep = String::from("sweeps:\n  - name: big\n    case: c1\n    grid:\n");
    for a in axes {
        sweep.push_str(&format!("      {a}: [{}]\n", values.join(", ")));
    }
    let file = StudyVariant::small().append(&sweep).write(&t, "grid.yaml");
    let o = refused(&file);
    let text = read(&file);
    let grid = format!(
        "{file}:{}:5: `sweeps[0].grid`: 16 × 16 × 16 × 16 × 16 × 16 × 16 × 16 × 16 × 16 × 16 × 16 × 16 × 16 × 16 × 16 = 18446744073709551616 grid points (expected at most 10000 grid points per sweep",
        line_of(&text, "grid:")
    );
    assert!(o.stderr.contains(&grid), "{}", o.describe());
    // two sweeps of 10 000 points and the written case: 20 001 cases, one past the cap
    let axis: Vec<String> = (0..10_000)
        .map(|i| format!("{}", 15.0 + i as f64 * 1e-4))
        .collect();
    let two = format!(
        "sweeps:\n  - name: a\n    case: c1\n    grid:\n      drive.f_hz: [{0}]\n  - name: b\n    case: c1\n    grid:\n      drive.f_hz: [{0}]\n",
        axis.join(", ")
    );
    let file = StudyVariant::small().append(&two).write(&t, "cases.yaml");
    let o = refused(&file);
    assert!(
        o.stderr.contains(
            "`sweeps[1].grid`: with this sweep's 10000 grid points the study has 20001 cases (1 written and the grid points of sweeps 0 to 1) (expected at most 20000 cases in a study"
        ),
        "{}",
        o.describe()
    );
}

/// Finding 9: the samples and time steps of a whole study are added up with checked
/// arithmetic and refused above their caps, at the `cases` key; `run --samples` is
/// checked the same way before anything is written.
#[test]
fn study_totals_are_capped() {
    let t = Scratch::new("bounds-totals");
    let cases: String = (0..11)
        .map(|i| format!("  - name: k{i}\n"))
        .collect::<String>();
    let file = StudyVariant::small()
        .without_cases()
        .append("sampling:\n  samples: 10000000\ncases:\n")
        .append(&cases)
        .write(&t, "samples.yaml");
    let o = refused(&file);
    let line = line_of(&read(&file), "cases:");
    assert!(
        o.stderr.contains(&format!(
            "{file}:{line}:1: `cases`: 110000000 samples in all over the study's 11 case(s), beyond the limit of 100000000 per study"
        )),
        "{}",
        o.describe()
    );
    // 2 cases × 10^7 samples × 10^9 steps: 2e16 steps
    let file = StudyVariant::small()
        .without_cases()
        .edit_all("t_end: 2.0", "t_end: 3.0e4")
        .append("sampling:\n  samples: 10000000\ncases:\n  - name: a\n  - name: b\n")
        .write(&t, "steps.yaml");
    let o = refused(&file);
    assert!(
        o.stderr
            .contains("2.000e16 time steps in all (samples × steps per sample over the study's 2 case(s)), beyond the limit of 1e16 per study"),
        "{}",
        o.describe()
    );
    // the command line's --samples: 11 cases × 10^7
    let file = StudyVariant::small().cases(&cases).write(&t, "eleven.yaml");
    let out = t.at("out");
    let args = ["run", &file, "--samples", "10000000", "--out", &out];
    let o = wearwork_limited(&args, LIMIT);
    assert_bad_input(&o, &args);
    assert!(
        o.stderr
            .contains("--samples 10000000: 110000000 samples in all over the study's 11 case(s)"),
        "{}",
        o.describe()
    );
    assert!(!Path::new(&out).exists(), "a refused run wrote {out}");
}

/// The study text with `uses` aliases of a text of `size` bytes, each an assumption's
/// `what` (a valid place for a text): what the review used to exhaust `check`'s memory.
fn amplified(size: usize, uses: usize) -> String {
    let list: String = (0..uses)
        .map(|_| "  - {what: *big, value: v, why: w}\n".to_string())
        .collect();
    StudyVariant::small()
        .edit(
            "name: small\n",
            &format!(
                "name: small\ndescription: &big {}\nassumptions:\n",
                "x".repeat(size)
            ),
        )
        .edit("assumptions:\n", &format!("assumptions:\n{list}"))
        .text()
        .to_string()
}

/// Finding 10: a 300 kB study referencing one 100 kB text 3000 times (300 MB expanded:
/// `check` used 1.8 GB and called it valid) and one of 1 MB (an allocation failure) are
/// refused while the text is scanned, at the alias that passes 16 MiB; so are more than
/// 10 000 alias uses of a small node. A study sharing a few settings by aliases is fine.
#[test]
fn yaml_alias_amplification_is_refused() {
    let t = Scratch::new("bounds-alias");
    for (size, name) in [(100_000, "100k.yaml"), (1_000_000, "1m.yaml")] {
        let text = amplified(size, 3000);
        let file = t.at(name);
        std::fs::write(&file, &text).unwrap();
        let t0 = Instant::now();
        let o = refused(&file);
        assert!(t0.elapsed() < Duration::from_secs(5), "{:?}", t0.elapsed());
        assert!(
            o.stderr.contains("alias `*big` expands the study to")
                && o.stderr.contains("beyond the limit of 16.0 MiB"),
            "{}",
            o.describe()
        );
        // at the alias: `FILE:LINE:COL: `assumptions[K].what``, and the text there is it
        let at = o.stderr.strip_prefix(&format!("error: {file}:")).unwrap();
        let mut parts = at.splitn(3, ':');
        let line: usize = parts.next().unwrap().parse().unwrap();
        let col: usize = parts.next().unwrap().parse().unwrap();
        let src = text.lines().nth(line - 1).unwrap();
        assert!(src[col - 1..].starts_with("*big"), "{line}:{col}: {src}");
        assert!(parts.next().unwrap().starts_with(" `assumptions["), "{at}");
    }
    // 10 001 uses of a one-character text
    let list: String = (0..10_001)
        .map(|_| "  - {what: *d, value: v, why: w}\n")
        .collect();
    let count = StudyVariant::small()
        .edit(
            "name: small\n",
            "name: small\ndescription: &d x\nassumptions:\n",
        )
        .edit("assumptions:\n", &format!("assumptions:\n{list}"));
    let text = count.text().to_string();
    let file = count.write(&t, "count.yaml");
    let o = refused(&file);
    assert!(
        o.stderr.contains(&format!(
            "{file}:{}:",
            line_of(&text, "assumptions:") + 10_001
        )) && o
            .stderr
            .contains("alias `*d` is alias use number 10001: more than the 10000 alias uses"),
        "{}",
        o.describe()
    );
    // three uses of a shared range: a valid study
    let file = StudyVariant::small()
        .edit(
            "      f: {uniform: {min: 15.65, max: 16.15}}\n",
            "      f: &f {uniform: {min: 15.65, max: 16.15}}\n",
        )
        .append("  - name: c2\n    random: {f: *f}\n  - name: c3\n    random: {f: *f}\n  - name: c4\n    random: {f: *f}\n")
        .write(&t, "shared.yaml");
    let args = ["check", file.as_str()];
    let o = wearwork_limited(&args, LIMIT);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert!(o.stdout.contains("is valid, 4 case(s)"), "{}", o.describe());
}

/// Finding 11: every numeric command-line option is range-checked when it is read: exit
/// 2 with the allowed range, never a panic (`report --pdf --timeout 1e300` panicked turning
/// into a Duration) and never an unbounded request.
#[test]
fn numeric_cli_options_are_range_checked() {
    let t = Scratch::new("bounds-cli");
    let s = small();
    let out = t.at("out");
    let pdf = t.at("x.pdf");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["report", &out, "--pdf", &pdf, "--timeout", "1e300"],
            "a duration in seconds above 0 and at most 3600 is expected, not 1e300",
        ),
        (
            vec!["report", &out, "--pdf", &pdf, "--timeout", "0"],
            "above 0 and at most 3600",
        ),
        (
            vec!["bench", &s, "--kernel-seconds", "1e300"],
            "above 0 and at most 3600 is expected, not 1e300",
        ),
        (
            vec!["simulate", &s, "--case", "c1", "--history-from", "1e300"],
            "a time in seconds from 0 to 1e9 is expected, not 1e300",
        ),
        (
            vec!["run", &s, "--samples", "0", "--out", &out],
            "--samples 0: expected 1 to 10000000 samples per case",
        ),
        (
            vec!["calibrate", &s, "--samples", "100000000000", "--out", &out],
            "--samples 100000000000: expected 1 to 10000000 samples per case",
        ),
        (
            vec!["run", &s, "--threads", "0", "--out", &out],
            "--threads 0: at least one thread is needed",
        ),
        (
            vec!["run", &s, "--threads", "many", "--out", &out],
            "is not a whole number of threads",
        ),
    ];
    for (args, fragment) in &cases {
        let o = wearwork_limited(args, LIMIT);
        assert_bad_input(&o, args);
        assert!(o.stderr.contains(fragment), "{args:?}: {}", o.describe());
    }
    assert!(!Path::new(&out).exists(), "a refused command wrote {out}");
}

/// Finding 11: `run --threads 100000 --samples 4` started some 16 000 threads and never
/// finished; more threads than the CPUs available are clamped to them with a notice on
/// standard error (the results do not depend on the count), SLURM's count when set.
#[test]
fn threads_beyond_the_cpus_are_clamped() {
    let t = Scratch::new("bounds-threads");
    let s = small();
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    let out = t.at("out");
    let args = [
        "run",
        s.as_str(),
        "--threads",
        "100000",
        "--samples",
        "4",
        "--out",
        out.as_str(),
    ];
    let o = wearwork_limited(&args, LIMIT);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert!(
        o.stderr.contains(&format!(
            "note: --threads 100000 is more than the {cpus} CPU{} available (the CPUs this process may run on): using {cpus} thread",
            if cpus == 1 { "" } else { "s" }
        )),
        "{}",
        o.describe()
    );
    let prov = read_json(Path::new(&out).join("provenance.json"));
    assert_eq!(prov["threads"], cpus as u64, "{prov}");
    // in a SLURM task: its CPUs
    let out1 = t.at("out1");
    let mut child = command(&[
        "run",
        &s,
        "--threads",
        "64",
        "--samples",
        "2",
        "--out",
        &out1,
    ]);
    child.env("SLURM_CPUS_PER_TASK", "1");
    let o = crate::support::output(&mut child);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert!(
        o.stderr.contains(
            "note: --threads 64 is more than the 1 CPU available (SLURM_CPUS_PER_TASK): using 1 thread"
        ),
        "{}",
        o.describe()
    );
    assert_eq!(
        read_json(Path::new(&out1).join("provenance.json"))["threads"],
        1
    );
}

/// Finding 14: a tabulated basis has a mode cap (the stability limit costs about n⁴:
/// 200 modes took 246 s of `check`); 65 modes are refused at once with the reason.
#[test]
fn a_tabulated_basis_has_a_mode_cap() {
    let t = Scratch::new("bounds-modes");
    let modes: String = (1..=65)
        .map(|i| {
            format!(
                "        - {{f_hz: {}, m_kg: 0.5, xi: 0.01, phi_contact: 1.0, phi_drive: 0.1}}\n",
                11.1 * i as f64
            )
        })
        .collect();
    let file = StudyVariant::small()
        .map(|s| with_modes(s, &modes))
        .write(&t, "modes.yaml");
    let t0 = Instant::now();
    let o = refused(&file);
    assert!(t0.elapsed() < Duration::from_secs(5), "{:?}", t0.elapsed());
    assert!(
        o.stderr.contains(&format!(
            "{file}:7:7: `rig.basis.tabulated.modes`: 65 modes: more than the 64 a basis may have (the stability limit of the time step costs about n⁴"
        )),
        "{}",
        o.describe()
    );
}

/// Finding 14: `check` is linear in the number of cases (each case was resolved against a
/// tree of the whole study: 1000 cases took 73 s, 500 took 19 s). 2000 cases of a short
/// study are checked within seconds.
#[test]
fn check_is_linear_in_the_cases() {
    let t = Scratch::new("bounds-linear");
    let cases: String = (0..2000)
        .map(|i| {
            format!(
                "  - name: c{i}\n    random:\n      f: {{uniform: {{min: 15.65, max: 16.15}}}}\n      g: {{uniform: {{min: 0.85e-3, max: 1.0e-3}}}}\n"
            )
        })
        .collect();
    let file = StudyVariant::small()
        .without_cases()
        .edit_all("t_end: 2.0", "t_end: 0.003")
        .edit_all("t_avg: 1.0", "t_avg: 0.0015")
        .append(
            "plausibility: {silence: [t_end_below_20_periods, window_below_10_periods]}\ncases:\n",
        )
        .append(&cases)
        .write(&t, "many.yaml");
    // its 4000 lines of output go to a file (a pipe read only at the end would fill)
    let (stdout, stderr) = (t.join("stdout"), t.join("stderr"));
    let mut child = command(&["check", &file])
        .stdout(std::fs::File::create(&stdout).unwrap())
        .stderr(std::fs::File::create(&stderr).unwrap())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break st;
        }
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("check of 2000 cases still running after 60 s");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let took = t0.elapsed();
    assert!(status.success(), "{status}: {}", read(&stderr));
    assert!(read(&stdout).contains("is valid, 2000 case(s)"));
    assert!(
        took < Duration::from_secs(15),
        "check of 2000 cases took {took:?}"
    );
}

/// Reads the first line the child prints on standard error (None after 60 s), then kills it.
fn first_stderr_line(mut child: std::process::Child) -> Option<String> {
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines() {
            let Ok(line) = line else { break };
            if !line.starts_with("warning: ") {
                let _ = tx.send(line);
                break;
            }
        }
    });
    let line = rx.recv_timeout(Duration::from_secs(60)).ok();
    let _ = child.kill();
    let _ = child.wait();
    line
}

/// Finding 15: the estimated duration covers the statistics after the last sample (the
/// review's 10⁷-sample run said 3 min 16 s and took over 12 minutes): with the statistics'
/// cost per sample forced, and with the real probe on 10⁶ quick samples.
#[test]
fn the_estimate_counts_the_statistics() {
    let t = Scratch::new("bounds-eta");
    let s = small();
    let out = t.at("forced");
    let mut cmd = command(&[
        "run",
        &s,
        "--samples",
        "100000",
        "--threads",
        "2",
        "--set",
        "time.t_end=0.02",
        "--set",
        "time.t_avg=0.01",
        "--out",
        &out,
    ]);
    cmd.envs([(SAMPLE_SECONDS, "0.00001"), (STATS_SECONDS, "0.001")])
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    let line = first_stderr_line(cmd.spawn().unwrap()).expect("no estimate printed");
    assert_eq!(
        line,
        "estimated duration: 1 min 41 s for 100000 samples on 2 threads (about 10 µs per sample, then about 1 min 40 s of statistics); an interrupted run keeps its finished samples (--resume)"
    );
    // the probe: 10^6 samples of 0.02 s take seconds to simulate on one thread, their
    // statistics minutes
    let out = t.at("probed");
    let mut cmd = command(&[
        "run",
        &s,
        "--samples",
        "1000000",
        "--threads",
        "1",
        "--set",
        "time.t_end=0.02",
        "--set",
        "time.t_avg=0.01",
        "--out",
        &out,
    ]);
    cmd.stdout(Stdio::null()).stderr(Stdio::piped());
    let line = first_stderr_line(cmd.spawn().unwrap()).expect("no estimate printed");
    assert!(
        line.starts_with("estimated duration: ") && line.contains(" of statistics); "),
        "{line}"
    );
}

/// Finding 15: the peak memory is estimated before a run (about 1 KiB per sample, held at
/// once at the statistics: 10⁷ samples peaked at 9.1 GB) and a run that cannot fit in the
/// machine's memory is refused before anything is written.
#[test]
fn a_run_beyond_the_machines_memory_is_refused() {
    let t = Scratch::new("bounds-memory");
    let s = small();
    let out = t.at("out");
    let args = [
        "run",
        s.as_str(),
        "--samples",
        "100000",
        "--out",
        out.as_str(),
    ];
    let o = crate::support::output(command(&args).env(MEMORY, "50000000"));
    assert_bad_input(&o, &args);
    assert!(
        o.stderr.contains(
            "100000 samples need about 132 MB of memory at the statistics (about 1024 bytes per sample, held at once): more than this machine's 50 MB (run fewer samples per case, e.g. --samples 30"
        ),
        "{}",
        o.describe()
    );
    assert!(!Path::new(&out).exists(), "a refused run wrote {out}");
}

/// Finding 14: a random variable that sets a `rig` value gives each sample its own modal
/// basis, whose stability limit is found per sample (the limit is not monotonic in a modal
/// parameter: a kick-resonance window moves with each mode's frequency, so no end of the
/// range bounds it). That cost is measured and stated before the run: 10 000 quick
/// samples of a 24-mode basis with a random first frequency are announced as long.
#[test]
fn the_per_sample_stability_limit_is_in_the_estimate() {
    let t = Scratch::new("bounds-rig-var");
    let modes: String = (1..=24)
        .map(|i| {
            format!(
                "        - {{f_hz: {:.1}, m_kg: 0.5, xi: 0.01, phi_contact: 1.0, phi_drive: 0.1}}\n",
                11.1 * (i as f64).powf(1.3)
            )
        })
        .collect();
    let file = StudyVariant::small()
        .map(|s| with_modes(s, &modes))
        .edit_all("t_end: 2.0", "t_end: 0.02")
        .edit_all("t_avg: 1.0", "t_avg: 0.01")
        .append("      rig.basis.tabulated.modes[0].f_hz: {uniform: {min: 10.5, max: 11.5}}\n")
        .write(&t, "rigvar.yaml");
    let out = t.at("out");
    let mut cmd = command(&[
        "run",
        &file,
        "--samples",
        "10000",
        "--threads",
        "1",
        "--out",
        &out,
    ]);
    cmd.stdout(Stdio::null()).stderr(Stdio::piped());
    let line = first_stderr_line(cmd.spawn().unwrap())
        .expect("no estimate printed: the per-sample basis and limit were not counted");
    assert!(
        line.starts_with("estimated duration: ") && line.contains("for 10000 samples on 1 thread"),
        "{line}"
    );
}
