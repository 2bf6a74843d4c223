//! A property test over study parsing and validation: random mutations of the real
//! studies (`studies/`, `tests/fixtures/`, and the bad studies) must never make the
//! library panic, and every refusal must say something.
//!
//! The mutation engine is seeded (ChaCha20 from `rand_chacha`, already a dependency), so a
//! failure reproduces from its seed and iteration. Each mutated input goes through
//! `study::load_bytes`, `LoadedStudy::validate`, and for the studies that validate,
//! `runner::prepare` (with 4 samples), the design points and `ResolvedCase::params` of
//! the first samples: everything `check` and `run` do before simulating.
//!
//! Bounded by default (`ITERATIONS` mutations, a few seconds in release). For a longer
//! run: `WEARWORK_FUZZ_SECONDS=300 cargo test --release fuzz -- --nocapture`
//! (`WEARWORK_FUZZ_ITERATIONS=N` for a count, `WEARWORK_FUZZ_SEED=S` for another seed).
//! Inputs that panic are written to `target/fuzz-failures/` and make the test fail; keep
//! them in `tests/fuzz_regressions/`, which `fuzz_regressions_stay_fixed` replays.

use rand_chacha::ChaCha20Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use wearwork::study::{self, StudyError};

use crate::support::ROOT;

/// Mutations in the bounded test.
const ITERATIONS: u64 = 3000;

/// One input's load + validate must stay below this (a hang or a blow-up is a finding).
const SLOW: Duration = Duration::from_secs(5);

fn env_u64(name: &str) -> Option<u64> {
    std::env::var(name).ok().and_then(|s| s.parse().ok())
}

/// The seed inputs: every study and fixture (valid ones first, so that they can be
/// weighted), with their names.
fn corpus() -> (Vec<(String, Vec<u8>)>, usize) {
    let mut valid = Vec::new();
    for dir in ["studies", "tests/fixtures", "tests/fixtures/report"] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
            .collect();
        files.sort();
        for f in files {
            valid.push((
                format!("{dir}/{}", f.file_name().unwrap().to_string_lossy()),
                std::fs::read(&f).unwrap(),
            ));
        }
    }
    let n_valid = valid.len();
    let mut bad: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("tests/bad_studies"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    bad.sort();
    for f in bad {
        valid.push((
            format!(
                "tests/bad_studies/{}",
                f.file_name().unwrap().to_string_lossy()
            ),
            std::fs::read(&f).unwrap(),
        ));
    }
    (valid, n_valid)
}

fn below(rng: &mut ChaCha20Rng, n: usize) -> usize {
    if n == 0 {
        0
    } else {
        (rng.next_u64() % n as u64) as usize
    }
}

fn pick<'a, T>(rng: &mut ChaCha20Rng, xs: &'a [T]) -> &'a T {
    &xs[below(rng, xs.len())]
}

/// Values that replace a number: edge cases of f64, u64 and YAML's types.
const VALUES: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1",
    ".nan",
    ".NaN",
    ".inf",
    "-.inf",
    "1e300",
    "-1e300",
    "1e-300",
    "5e-324",
    "1e308",
    "18446744073709551615",
    "18446744073709551616",
    "-9223372036854775809",
    "4294967296",
    "65537",
    "10000001",
    "1000000000000",
    "1e-30",
    "1e30",
    "1e15",
    "0.5",
    "0.9999999",
    "2",
    "7",
    "64",
    "65",
    "100000",
    "0x10",
    "0o17",
    "1_000",
    "1.",
    ".5",
    "+3",
    "abc",
    "\"1.5\"",
    "'x'",
    "~",
    "null",
    "true",
    "[]",
    "{}",
    "[1, 2]",
    "{a: 1}",
    "\"\"",
    "!!str 5",
    "!!float 1",
    "*nope",
    "&a 1",
    "|\n  text",
    "2.0e",
    "--1",
    "1e",
    "é",
];

/// Bytes and snippets inserted at random places.
const SNIPPETS: &[&str] = &[
    "\t",
    " ",
    "  ",
    "\n",
    "\r\n",
    "\r",
    ": ",
    ":",
    "- ",
    "-",
    "{",
    "}",
    "[",
    "]",
    ",",
    "#",
    "\"",
    "'",
    "&a ",
    "*a",
    "!!binary ",
    "? ",
    "---\n",
    "...\n",
    "|",
    ">",
    "%YAML 1.2\n",
    "<<: *a\n",
    "é",
    "𝕏",
    "\u{85}",
    "\u{feff}",
    "\u{fffe}",
    "\u{7}",
    "\u{0}",
    "\u{202e}",
    "name: x\n",
    "cases: []\n",
    "set: {drive.m1: 1}\n",
    "random: {f: {uniform: {min: 1, max: 2}}}\n",
];

/// Keys of the schema, to rename keys into other real keys (reaching deeper checks).
const KEYS: &[&str] = &[
    "name",
    "description",
    "rig",
    "basis",
    "tabulated",
    "beam",
    "hybrid",
    "modes",
    "normalisation",
    "support",
    "kc",
    "cc",
    "gap",
    "x",
    "y",
    "friction",
    "model",
    "mu",
    "mu_static",
    "k_t",
    "c_t",
    "v_stick",
    "v_reg",
    "drive",
    "m1",
    "m2",
    "r",
    "alpha",
    "beta_deg",
    "f_hz",
    "time",
    "dt",
    "t_end",
    "t_avg",
    "sampling",
    "design",
    "samples",
    "seed",
    "analysis",
    "bandwidth",
    "grid_points",
    "report",
    "templates",
    "cases",
    "set",
    "random",
    "uniform",
    "normal",
    "min",
    "max",
    "mean",
    "sd",
    "fixed",
    "discrete",
    "values",
    "n_modes",
    "xi",
    "measured",
    "m_kg",
    "phi_contact",
    "phi_drive",
    "k_n_per_m",
    "ishigami",
    "sobol_g",
    "plausibility",
    "silence",
    "a",
    "b",
    // the signoff, drift, calibration and reference blocks
    "signoff",
    "document",
    "title",
    "revision",
    "purpose",
    "roles",
    "role",
    "label",
    "function",
    "history",
    "date",
    "paper",
    "drift",
    "duration_h",
    "stages",
    "scar",
    "shape",
    "tube_radius",
    "contact_width",
    "tube_share",
    "calibration",
    "unknowns",
    "joint",
    "points",
    "seeds",
    "path",
    "what",
    "unit",
    "scale",
    "bounds",
    "why",
    "choice",
    "reference",
    "source",
    "modal_table",
    "caption",
    "variables_table",
    "figures",
    "sample_count",
];

/// Byte ranges of the numbers in `text` (a digit run with sign, point and exponent).
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        if text[i].is_ascii_digit() {
            let mut start = i;
            if start > 0 && (text[start - 1] == b'-' || text[start - 1] == b'.') {
                start -= 1;
            }
            let mut end = i;
            while end < text.len() && (text[end].is_ascii_digit() || b".eE-+".contains(&text[end]))
            {
                end += 1;
            }
            out.push((start, end));
            i = end;
        } else {
            i += 1;
        }
    }
    out
}

/// Byte ranges of keys (`word:` at the start of a line's content or after `{`/`, `).
fn keys(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (i, _) in text.iter().enumerate().filter(|(_, c)| **c == b':') {
        let mut s = i;
        while s > 0 && (text[s - 1].is_ascii_alphanumeric() || text[s - 1] == b'_') {
            s -= 1;
        }
        if s < i {
            out.push((s, i));
        }
    }
    out
}

fn lines(text: &[u8]) -> Vec<Vec<u8>> {
    text.split(|&c| c == b'\n').map(|l| l.to_vec()).collect()
}

fn join(lines: &[Vec<u8>]) -> Vec<u8> {
    lines.join(&b'\n')
}

/// Replace one number of the text by an edge value.
fn replace_number(rng: &mut ChaCha20Rng, text: &mut Vec<u8>) {
    let nums = numbers(text);
    if !nums.is_empty() {
        let (s, e) = *pick(rng, &nums);
        text.splice(s..e, pick(rng, VALUES).bytes());
    }
}

/// Apply one random mutation.
fn mutate(rng: &mut ChaCha20Rng, text: &mut Vec<u8>, donors: &[(String, Vec<u8>)]) {
    match below(rng, 12) {
        0 => {
            // delete a line
            let mut l = lines(text);
            if l.len() > 1 {
                let i = below(rng, l.len());
                l.remove(i);
            }
            *text = join(&l);
        }
        1 => {
            // duplicate a line
            let mut l = lines(text);
            let i = below(rng, l.len());
            let dup = l[i].clone();
            l.insert(i, dup);
            *text = join(&l);
        }
        2 => {
            // swap two lines
            let mut l = lines(text);
            let (i, j) = (below(rng, l.len()), below(rng, l.len()));
            l.swap(i, j);
            *text = join(&l);
        }
        3 => {
            // change a line's indentation
            let mut l = lines(text);
            let i = below(rng, l.len());
            let line = &mut l[i];
            let lead = line.iter().take_while(|c| **c == b' ').count();
            match below(rng, 4) {
                0 => {
                    let add = *pick(rng, &[&b" "[..], b"  ", b"   ", b"\t"]);
                    line.splice(0..0, add.iter().copied());
                }
                1 => {
                    line.drain(..lead.min(1 + below(rng, 3)));
                }
                2 => {
                    let add = *pick(rng, &[&b"- "[..], b"  - ", b"\t "]);
                    line.splice(0..0, add.iter().copied());
                }
                _ => {
                    line.drain(..lead);
                }
            }
            *text = join(&l);
        }
        4 | 5 => replace_number(rng, text),
        6 => {
            // truncate at a random byte
            let at = below(rng, text.len() + 1);
            text.truncate(at);
        }
        7 => {
            // insert random bytes
            let at = below(rng, text.len() + 1);
            let n = 1 + below(rng, 8);
            let bytes: Vec<u8> = (0..n).map(|_| rng.next_u64() as u8).collect();
            text.splice(at..at, bytes);
        }
        8 => {
            // insert a snippet (tab, unicode, YAML punctuation, a key)
            let at = below(rng, text.len() + 1);
            text.splice(at..at, pick(rng, SNIPPETS).bytes());
        }
        9 => {
            // rename a key into another real key
            let ks = keys(text);
            if !ks.is_empty() {
                let (s, e) = *pick(rng, &ks);
                text.splice(s..e, pick(rng, KEYS).bytes());
            }
        }
        10 => {
            // a line from another study
            let donor = lines(&pick(rng, donors).1);
            let line = pick(rng, &donor).clone();
            let mut l = lines(text);
            let i = below(rng, l.len() + 1);
            l.insert(i, line);
            *text = join(&l);
        }
        _ => {
            // flip a byte
            if !text.is_empty() {
                let i = below(rng, text.len());
                text[i] ^= 1 << below(rng, 8);
            }
        }
    }
}

/// What one input gave: Ok (valid), Err with its message, or a panic.
enum Verdict {
    Valid,
    Refused,
    Panicked(String),
    EmptyMessage(String),
}

/// The library's whole pre-simulation path on one input.
fn exercise(bytes: &[u8]) -> Verdict {
    let r = catch_unwind(AssertUnwindSafe(|| -> Result<(), StudyError> {
        let s = study::load_bytes(bytes, "fuzz.yaml")?;
        let s = s.validate(&study::Overrides::none())?;
        // the plausibility warnings of a valid study (what `check` and `run` print)
        for w in s.warnings(None) {
            assert!(!w.message.is_empty() && !w.path.is_empty(), "{w:?}");
        }
        // beam bases take tens of ms to build: the deeper path is for the quick rigs
        if !matches!(s.study.rig.basis, study::schema::Basis::Tabulated(_))
            && s.study.model.inputs().is_none()
        {
            return Ok(());
        }
        let opts = wearwork::runner::RunOptions {
            samples: Some(4),
            threads: Some(1),
            ..Default::default()
        };
        let cases = wearwork::runner::prepare(&s, &opts).map_err(|e| match e {
            wearwork::runner::RunError::Study(se) => se,
            other => StudyError::Usage(other.to_string()),
        })?;
        for pc in &cases {
            let mut u = vec![0.0; pc.rc.vars.len()];
            for i in 0..pc.plan.samples().min(2) {
                pc.plan.point(i, &mut u);
                let values: Vec<f64> = pc
                    .rc
                    .vars
                    .iter()
                    .zip(&u)
                    .map(|(v, &x)| v.dist.quantile(x))
                    .collect();
                if s.study.model.inputs().is_none() {
                    let _ = pc.rc.params(&values);
                }
            }
        }
        Ok(())
    }));
    match r {
        Ok(Ok(())) => Verdict::Valid,
        Ok(Err(e)) => {
            let m = e.to_string();
            let empty_diag = match &e {
                StudyError::Invalid { diagnostics, .. } => {
                    diagnostics.is_empty()
                        || diagnostics.iter().any(|d| d.message.trim().is_empty())
                }
                _ => false,
            };
            if m.trim().is_empty() || empty_diag || m.contains("panicked") {
                Verdict::EmptyMessage(m)
            } else {
                Verdict::Refused
            }
        }
        Err(p) => Verdict::Panicked(
            p.downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "(no message)".into()),
        ),
    }
}

/// Keep a failing input for inspection (target/fuzz-failures/), named by its hash.
fn keep(bytes: &[u8]) -> PathBuf {
    let dir = Path::new(ROOT).join("target").join("fuzz-failures");
    let _ = std::fs::create_dir_all(&dir);
    let h = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ *b as u64).wrapping_mul(0x100_0000_01b3)
    });
    let p = dir.join(format!("{h:016x}.yaml"));
    let _ = std::fs::write(&p, bytes);
    p
}

#[test]
fn mutated_studies_never_panic() {
    let seed = env_u64("WEARWORK_FUZZ_SEED").unwrap_or(8);
    let budget = env_u64("WEARWORK_FUZZ_SECONDS").map(Duration::from_secs);
    let iterations = env_u64("WEARWORK_FUZZ_ITERATIONS").unwrap_or(if budget.is_some() {
        u64::MAX
    } else {
        ITERATIONS
    });
    let (corpus, n_valid) = corpus();
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    let t0 = Instant::now();
    let (mut valid, mut refused) = (0u64, 0u64);
    let mut failures: Vec<String> = Vec::new();
    let mut slowest = (Duration::ZERO, String::new());
    let mut done = 0u64;
    while done < iterations && budget.is_none_or(|b| t0.elapsed() < b) {
        // three in four mutate a valid study (they reach the deep checks)
        let base = if below(&mut rng, 4) < 3 {
            below(&mut rng, n_valid)
        } else {
            below(&mut rng, corpus.len())
        };
        let (name, original) = &corpus[base];
        let mut text = original.clone();
        let n = 1 + below(&mut rng, 4);
        if below(&mut rng, 10) < 3 {
            // values only: the text stays YAML of the right shape, so the physical
            // validation, the modal bases, the stability limit and the designs are reached
            for _ in 0..n {
                replace_number(&mut rng, &mut text);
            }
        } else {
            for _ in 0..n {
                mutate(&mut rng, &mut text, &corpus);
            }
        }
        let t = Instant::now();
        let verdict = exercise(&text);
        let took = t.elapsed();
        if took > slowest.0 {
            slowest = (took, format!("iteration {done} (from {name})"));
        }
        match verdict {
            Verdict::Valid => valid += 1,
            Verdict::Refused => refused += 1,
            Verdict::Panicked(m) => {
                let p = keep(&text);
                failures.push(format!(
                    "iteration {done} (seed {seed}, from {name}): panicked: {m}; input in {}",
                    p.display()
                ));
            }
            Verdict::EmptyMessage(m) => {
                let p = keep(&text);
                failures.push(format!(
                    "iteration {done} (seed {seed}, from {name}): refused without a proper message `{m}`; input in {}",
                    p.display()
                ));
            }
        }
        if took > SLOW {
            let p = keep(&text);
            failures.push(format!(
                "iteration {done} (seed {seed}, from {name}): took {took:?}; input in {}",
                p.display()
            ));
        }
        done += 1;
    }
    eprintln!(
        "fuzz: seed {seed}, {done} mutated studies in {:.1} s: {valid} valid, {refused} refused, {} failures; slowest {:?} ({})",
        t0.elapsed().as_secs_f64(),
        failures.len(),
        slowest.0,
        slowest.1
    );
    assert!(
        valid > 0 && refused > 0,
        "the mutations should give both valid and refused studies"
    );
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// The blocks the uniform mutations seldom reach (a few lines of a long study), each
/// with a study that carries it.
const BLOCKS: &[(&str, &str)] = &[
    ("signoff", "tests/fixtures/signoff/study.yaml"),
    ("drift", "studies/drift.yaml"),
    ("calibration", "studies/delaune2000.yaml"),
    ("calibration", "tests/fixtures/calibrate_g.yaml"),
    ("reference", "studies/delaune2000.yaml"),
];

/// Mutants of the blocks, in all (a few seconds in release: the paper's and the drift
/// study's hybrid bases are solved by each validation).
const BLOCK_MUTANTS: u64 = 500;

/// The byte range of the top-level block `key` in `text`: from its `key:` line to the
/// next line that starts a top-level key (or the end).
fn block_range(text: &[u8], key: &str) -> Option<(usize, usize)> {
    let head = format!("{key}:");
    let mut at = 0;
    let mut start = None;
    for line in text.split_inclusive(|&c| c == b'\n') {
        let top = line.first().is_some_and(|c| c.is_ascii_alphabetic());
        match start {
            None if line.starts_with(head.as_bytes()) => start = Some(at),
            Some(s) if top => return Some((s, at)),
            _ => {}
        }
        at += line.len();
    }
    start.map(|s| (s, text.len()))
}

/// The signoff, drift, calibration and reference blocks mutated where they are (each
/// mutation inside the block, the rest of the study intact): the same path as
/// [`mutated_studies_never_panic`], no panic, every refusal with a message, and each
/// block both accepted and refused by some mutants (the mutations reach its checks).
#[test]
fn mutated_blocks_never_panic() {
    let seed = env_u64("WEARWORK_FUZZ_SEED").unwrap_or(28);
    let mutants = env_u64("WEARWORK_FUZZ_BLOCK_MUTANTS").unwrap_or(BLOCK_MUTANTS);
    let (corpus, _) = corpus();
    let inputs: Vec<(&str, &str, Vec<u8>)> = BLOCKS
        .iter()
        .map(|(key, file)| {
            let bytes = std::fs::read(Path::new(ROOT).join(file)).unwrap();
            assert!(block_range(&bytes, key).is_some(), "{file} has no `{key}:`");
            assert!(
                matches!(exercise(&bytes), Verdict::Valid),
                "{file} is not valid as shipped"
            );
            (*key, *file, bytes)
        })
        .collect();
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    let t0 = Instant::now();
    let mut counts = vec![(0u64, 0u64); inputs.len()];
    let mut failures: Vec<String> = Vec::new();
    for done in 0..mutants {
        let b = (done % inputs.len() as u64) as usize;
        let (key, file, original) = &inputs[b];
        let Some((s, e)) = block_range(original, key) else {
            unreachable!("checked above")
        };
        let mut block = original[s..e].to_vec();
        for _ in 0..1 + below(&mut rng, 3) {
            if below(&mut rng, 2) == 0 {
                replace_number(&mut rng, &mut block);
            } else {
                mutate(&mut rng, &mut block, &corpus);
            }
        }
        let mut text = original[..s].to_vec();
        text.extend_from_slice(&block);
        text.extend_from_slice(&original[e..]);
        let t = Instant::now();
        let verdict = exercise(&text);
        let took = t.elapsed();
        let what = format!("block mutant {done} (seed {seed}, `{key}` of {file})");
        match verdict {
            Verdict::Valid => counts[b].0 += 1,
            Verdict::Refused => counts[b].1 += 1,
            Verdict::Panicked(m) => {
                let p = keep(&text);
                failures.push(format!("{what}: panicked: {m}; input in {}", p.display()));
            }
            Verdict::EmptyMessage(m) => {
                let p = keep(&text);
                failures.push(format!(
                    "{what}: refused without a proper message `{m}`; input in {}",
                    p.display()
                ));
            }
        }
        if took > SLOW {
            let p = keep(&text);
            failures.push(format!("{what}: took {took:?}; input in {}", p.display()));
        }
    }
    eprintln!(
        "fuzz of the blocks: seed {seed}, {mutants} mutants in {:.1} s; (valid, refused) per block: {:?}",
        t0.elapsed().as_secs_f64(),
        inputs
            .iter()
            .zip(&counts)
            .map(|((k, f, _), c)| format!("{k} of {f}: {c:?}"))
            .collect::<Vec<_>>()
    );
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
    for ((key, file, _), (valid, refused)) in inputs.iter().zip(&counts) {
        assert!(
            *valid > 0 && *refused > 0,
            "`{key}` of {file}: {valid} valid, {refused} refused (the mutations should give both)"
        );
    }
}

/// Inputs that once made the library panic (kept from fuzzing in
/// `tests/fuzz_regressions/`; none so far) and the bad studies go through the same path
/// without a panic, each refusal with a message.
#[test]
fn fuzz_regressions_and_bad_studies_never_panic() {
    let mut files = Vec::new();
    // (folder, whether each of its files must be refused)
    for (dir, bad) in [
        ("tests/fuzz_regressions", false),
        ("tests/bad_studies", true),
    ] {
        if let Ok(entries) = std::fs::read_dir(Path::new(ROOT).join(dir)) {
            files.extend(entries.map(|e| (e.unwrap().path(), bad)));
        }
    }
    assert!(files.len() >= 45, "{} files", files.len());
    for (p, bad) in files {
        let bytes = std::fs::read(&p).unwrap();
        match exercise(&bytes) {
            Verdict::Refused => {}
            Verdict::Valid if !bad => {}
            Verdict::Valid => panic!("{}: accepted", p.display()),
            Verdict::Panicked(m) => panic!("{}: panicked: {m}", p.display()),
            Verdict::EmptyMessage(m) => panic!("{}: refused with `{m}`", p.display()),
        }
    }
}
