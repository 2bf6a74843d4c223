//! Damaged data is bad input (issue 28, finding 8): a samples.csv whose W̄ (or any
//! output) is NaN, infinite or negative, an empty journal, a finished case with rows
//! missing, a summary that does not read back — each refused by `report`, `compare`,
//! `merge` and `--resume` with exit 2 and the file, line and column, never a loop (every
//! command here has a time limit); and every statistic of `src/analysis/` answers a
//! response holding NaN, ±inf or −1e308 with a defined value — never a hang, never a
//! panic — each on its own thread with a time limit, so that a regression fails here
//! instead of hanging the suite.

use crate::support::{
    Scratch, bad_input, bad_input_limited, crashed, csv_path, ok, read, small, wearwork_limited,
};
use std::fs;
use std::path::Path;
use std::sync::mpsc;
use std::time::Duration;
use wearwork::analysis::{
    self, AnalysisSettings, Samples, compare, convergence, expect, modes, pdf, sensitivity, step,
    twosample, verdict, whirl,
};

/// The limit of one statistic (each takes milliseconds on these 60 values).
const LIMIT: Duration = Duration::from_secs(30);

/// Run `f` on its own thread; Err when it panicked or did not return within [`LIMIT`].
fn bounded<T: Send + 'static>(
    what: &str,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, String> {
    let (tx, rx) = mpsc::channel();
    let name = what.to_string();
    std::thread::Builder::new()
        .name(name.clone())
        .spawn(move || {
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
            let _ = tx.send(r);
        })
        .expect("cannot start a thread");
    match rx.recv_timeout(LIMIT) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(_)) => Err(format!("{name}: panicked")),
        Err(_) => Err(format!(
            "{name}: no answer within {LIMIT:?} (a loop that does not end?)"
        )),
    }
}

/// 60 responses of two groups, with `bad` written over a few of them.
fn response(bad: f64) -> Vec<f64> {
    let mut y: Vec<f64> = (0..60)
        .map(|i| {
            let u = (i as f64 * 0.618_034).fract();
            if i % 3 == 0 {
                20.0 + 5.0 * u
            } else {
                80.0 + 10.0 * u
            }
        })
        .collect();
    for k in [3, 17, 59] {
        y[k] = bad;
    }
    y
}

fn samples(y: &[f64]) -> Samples {
    let n = y.len();
    Samples {
        index: (0..n as u64).collect(),
        names: vec!["f".into(), "g".into()],
        inputs: vec![
            (0..n)
                .map(|i| 15.65 + 0.5 * (i as f64 * 0.381_966).fract())
                .collect(),
            (0..n)
                .map(|i| 0.85 + 0.15 * (i as f64 * 0.754_877).fract())
                .collect(),
        ],
        e: Some(vec![0.0; n]),
        motion: Vec::new(),
        response: y.to_vec(),
        regimes: Some(
            (0..n)
                .map(|i| {
                    if i % 3 == 0 {
                        "impacting"
                    } else {
                        "impact_sliding"
                    }
                    .to_string()
                })
                .collect(),
        ),
        failed: 0,
        first_error: None,
        runs_per_set: 0,
    }
}

fn settings() -> AnalysisSettings {
    AnalysisSettings {
        bootstrap: 40,
        dip_simulations: 40,
        ..Default::default()
    }
}

/// Every statistic on a response damaged with `bad`; the problems found.
fn every_statistic(bad: f64) -> Vec<String> {
    let y = response(bad);
    let clean = response(50.0);
    let mut problems = Vec::new();
    let mut check = |r: Result<(), String>| {
        if let Err(e) = r {
            problems.push(format!("{bad}: {e}"));
        }
    };
    let v = y.clone();
    check(bounded("pdf::kde (isj)", move || {
        let _ = pdf::kde(&v, pdf::Bandwidth::Isj, 128);
    }));
    let v = y.clone();
    check(bounded("pdf::kde_fixed_fast", move || {
        let _ = pdf::kde_fixed_fast(&v, 2.0, 128);
    }));
    let v = y.clone();
    check(bounded("pdf::histogram", move || {
        let _ = pdf::histogram(&v, None);
    }));
    let v = y.clone();
    check(bounded("pdf::bandwidth", move || {
        for b in [
            pdf::Bandwidth::Isj,
            pdf::Bandwidth::Silverman,
            pdf::Bandwidth::Scott,
        ] {
            let _ = pdf::bandwidth(&v, b);
        }
    }));
    let v = y.clone();
    check(bounded("stats::quantile", move || {
        let mut s = v.clone();
        s.sort_by(f64::total_cmp);
        let _ = wearwork::analysis::stats::quantile(&s, 0.5);
    }));
    let v = y.clone();
    check(bounded("modes::kde_modes", move || {
        let k = pdf::kde(&v, pdf::Bandwidth::Silverman, 128);
        let _ = modes::kde_modes(&k, 0.05);
        let _ = pdf::shoulders(&k, 0.05);
    }));
    let v = y.clone();
    check(bounded("modes::dip and p-value", move || {
        let _ = modes::dip(&v);
        let _ = modes::dip_p_value(&v, 40, 1);
        let _ = modes::bimodality_coefficient(&v);
    }));
    let v = y.clone();
    check(bounded("verdict::dispersion", move || {
        let _ = verdict::dispersion(&v);
    }));
    let v = y.clone();
    check(bounded("verdict::representatives", move || {
        let k = pdf::kde(&v, pdf::Bandwidth::Silverman, 128);
        let m = modes::kde_modes(&k, 0.05);
        let _ = verdict::representatives(&v, &m);
    }));
    let v = y.clone();
    check(bounded("verdict::resample_verdict", move || {
        let r: Vec<&str> = vec!["impacting"; v.len()];
        let _ = verdict::resample_verdict(&Default::default(), &v, Some(&r), None, 1, &|_| 0.5);
    }));
    let v = y.clone();
    check(bounded(
        "sensitivity (spearman, prcc, s1, saltelli)",
        move || {
            let x: Vec<f64> = (0..v.len()).map(|i| i as f64).collect();
            let _ = sensitivity::spearman(&x, &v);
            let _ = sensitivity::spearman_ci(&x, &v, 40, 0.95, 1);
            let _ = sensitivity::spearman_cis(&[&x], &v, 40, 0.95, 1);
            let _ = sensitivity::prcc(std::slice::from_ref(&x), &v);
            let _ = sensitivity::s1_given_data(&x, &v, None);
            let _ = sensitivity::saltelli_indices(&v, &v, std::slice::from_ref(&v), 40, 0.95, 1);
        },
    ));
    let v = y.clone();
    check(bounded("convergence::convergence", move || {
        let _ = convergence::convergence(&v, 40, 1);
    }));
    let v = y.clone();
    check(bounded("step::step_check", move || {
        let _ = step::step_check(&v, &v, 40, 1);
    }));
    let v = y.clone();
    check(bounded("whirl::check", move || {
        let p: Vec<Option<f64>> = v.iter().map(|x| Some(*x)).collect();
        let _ = whirl::check(&v, &p);
    }));
    let (v, c) = (y.clone(), clean.clone());
    check(bounded("twosample (ks, wilcoxon, shifts)", move || {
        let _ = twosample::ks_2samp(&v, &c);
        let _ = twosample::ks_2samp(&c, &v);
        let d: Vec<f64> = v.iter().zip(&c).map(|(a, b)| a - b).collect();
        let _ = twosample::wilcoxon_signed_rank(&d);
        let _ = twosample::quantile_shifts(&v, &c, true, 40, 0.95, 1);
        let _ = twosample::quantile_shifts(&v, &c, false, 40, 0.95, 1);
    }));
    let v = y.clone();
    check(bounded("analysis::analyse", move || {
        let _ = analysis::analyse(&settings(), &samples(&v), None);
    }));
    let (v, c) = (y.clone(), clean.clone());
    check(bounded("compare::compare_case", move || {
        let st = settings();
        let (sa, sb) = (samples(&v), samples(&c));
        let (aa, ab) = (
            analysis::analyse(&st, &sa, None),
            analysis::analyse(&st, &sb, None),
        );
        let side = |s, a| compare::Side {
            samples: s,
            analysis: a,
            design: "mc",
            seed: 0,
        };
        let _ = compare::compare_case("c1", side(&sa, &aa), side(&sb, &ab), 0);
    }));
    let v = y.clone();
    check(bounded("expect::evaluate", move || {
        let st = settings();
        let s = samples(&v);
        let a = analysis::analyse(&st, &s, None);
        let rows: Vec<expect::Expectation> = serde_json::from_value(serde_json::json!([
            {"id": "m", "case": "c1", "published": "1", "measure": "modes", "band": {"max": 1}},
            {"id": "r", "case": "c1", "published": "1", "measure": "extremes_ratio", "band": {"max": 3}},
            {"id": "s", "case": "c1", "published": "1", "measure": {"spearman": "f"}, "band": {"min": 0}},
            {"id": "w", "case": "c1", "published": "1", "measure": {"regime_wbar_ratio": {"high": "impact_sliding", "low": "impacting"}}, "band": {"min": 1}},
            {"id": "c", "case": "c1", "published": "1", "measure": {"converged": {"at": 30, "reference": 60}}, "band": {"max": 1}},
            {"id": "v", "case": "c1", "published": "1", "measure": "verdict", "band": {"equals": "suitable"}}
        ]))
        .expect("expectations");
        let data = [expect::CaseData {
            name: "c1",
            samples: &s,
            analysis: &a,
            settings: &st,
        }];
        let _ = expect::evaluate_with(&rows, &data, 20);
    }));
    problems
}

/// The statistics whose answer on a response with values that are not finite is their
/// answer on its finite values (the analysis' rule: such a value is no observation).
fn leaves_out(bad: f64) -> Vec<String> {
    let y = response(bad);
    let finite: Vec<f64> = y.iter().copied().filter(|v| v.is_finite()).collect();
    let clean = response(50.0);
    let mut problems = Vec::new();
    let mut same = |what: &str, a: String, b: String| {
        if a != b {
            problems.push(format!(
                "{bad}: {what}: {a} on the damaged response, {b} on its finite values"
            ));
        }
    };
    same(
        "ks_2samp",
        format!("{:?}", twosample::ks_2samp(&y, &clean)),
        format!("{:?}", twosample::ks_2samp(&finite, &clean)),
    );
    same(
        "quantile_shifts (independent)",
        format!(
            "{:?}",
            twosample::quantile_shifts(&y, &clean, false, 30, 0.95, 2)
        ),
        format!(
            "{:?}",
            twosample::quantile_shifts(&finite, &clean, false, 30, 0.95, 2)
        ),
    );
    let d: Vec<f64> = y.iter().zip(&clean).map(|(a, b)| a - b).collect();
    let df: Vec<f64> = d.iter().copied().filter(|v| v.is_finite()).collect();
    same(
        "wilcoxon_signed_rank",
        format!("{:?}", twosample::wilcoxon_signed_rank(&d)),
        format!("{:?}", twosample::wilcoxon_signed_rank(&df)),
    );
    same(
        "dispersion",
        format!("{:?}", verdict::dispersion(&y)),
        format!("{:?}", verdict::dispersion(&finite)),
    );
    same(
        "kde",
        format!("{:?}", pdf::kde(&y, pdf::Bandwidth::Isj, 64)),
        format!("{:?}", pdf::kde(&finite, pdf::Bandwidth::Isj, 64)),
    );
    same(
        "histogram",
        format!("{:?}", pdf::histogram(&y, None)),
        format!("{:?}", pdf::histogram(&finite, None)),
    );
    same(
        "dip",
        format!("{:?}", modes::dip(&y)),
        format!("{:?}", modes::dip(&finite)),
    );
    same(
        "convergence",
        format!("{:?}", convergence::convergence(&y, 20, 3)),
        format!("{:?}", convergence::convergence(&finite, 20, 3)),
    );
    problems
}

/// Every statistic answers NaN, ±inf and −1e308 in the response, in bounded time and
/// without a panic (the two-sample KS test spun for ever on a NaN: its merge of the two
/// sorted samples never passed the NaN); those that leave such values out answer as on
/// the finite values.
#[test]
fn every_statistic_answers_damaged_input() {
    let mut problems = Vec::new();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1e308] {
        problems.extend(every_statistic(bad));
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match bounded("the statistics that leave values out", move || {
            leaves_out(bad)
        }) {
            Ok(p) => problems.extend(p),
            Err(e) => problems.push(format!("{bad}: {e}")),
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The limit of one command on a damaged folder (a few seconds when it refuses at once).
const COMMAND_LIMIT: Duration = Duration::from_secs(60);

/// Write `value` into column `column` of data line `row` (1-based after the header) of
/// `csv`; the 1-based line and column (in characters) of the field.
fn damage(csv: &Path, row: usize, column: &str, value: &str) -> (usize, usize) {
    let text = read(csv);
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let k = lines[0].split(',').position(|h| h == column).unwrap();
    let mut f: Vec<String> = lines[row].split(',').map(String::from).collect();
    let col = 1 + f[..k].iter().map(|x| x.chars().count() + 1).sum::<usize>();
    f[k] = value.to_string();
    lines[row] = f.join(",");
    fs::write(csv, lines.join("\n") + "\n").unwrap();
    (row + 1, col)
}

/// A copy of the run folder `from` at `to`.
fn copy_dir(from: &Path, to: &Path) {
    fs::create_dir_all(to).unwrap();
    for e in fs::read_dir(from).unwrap() {
        let p = e.unwrap().path();
        let q = to.join(p.file_name().unwrap());
        if p.is_dir() {
            copy_dir(&p, &q);
        } else {
            fs::copy(&p, &q).unwrap();
        }
    }
}

/// Finding 8: a W̄ of NaN, inf or −1e308 (and a NaN in another output column) is refused
/// by `report`, `compare` (which spun at 100 % CPU on a NaN), `merge` and `--resume`:
/// exit 2 with `samples.csv:LINE:COLUMN` and the column's name.
#[test]
fn a_damaged_value_is_refused_by_every_reader() {
    let t = Scratch::new("damaged-values");
    let s = small();
    let good = t.at("good");
    ok(&["run", &s, "--samples", "8", "--out", &good]);
    for i in 0..2 {
        ok(&[
            "run",
            &s,
            "--samples",
            "8",
            "--shard",
            &format!("{i}/2"),
            "--out",
            &t.at(&format!("s{i}")),
        ]);
    }
    let cases = [
        ("wbar_mw", "NaN"),
        ("wbar_mw", "inf"),
        ("wbar_mw", "-1e308"),
        ("fn_max_n", "NaN"),
        ("impact_speed_m_s", "-inf"),
    ];
    for (k, (column, value)) in cases.iter().enumerate() {
        let bad = t.at(&format!("bad{k}"));
        copy_dir(Path::new(&good), Path::new(&bad));
        let (line, col) = damage(&csv_path(&bad), 3, column, value);
        let at = format!("samples.csv:{line}:{col}:");
        let compare_out = t.at(&format!("cmp{k}"));
        for args in [
            vec!["report", bad.as_str()],
            vec![
                "compare",
                bad.as_str(),
                good.as_str(),
                "--out",
                &compare_out,
            ],
            vec![
                "compare",
                good.as_str(),
                bad.as_str(),
                "--out",
                &compare_out,
            ],
            vec!["regress", bad.as_str()],
        ] {
            let o = wearwork_limited(&args, COMMAND_LIMIT);
            crate::support::assert_bad_input(&o, &args);
            assert!(
                o.stderr.contains(&at) && o.stderr.contains(&format!("`{column}`")),
                "{args:?} with {column} = {value}: expected `{at}`: {}",
                o.describe()
            );
        }
        assert!(!Path::new(&compare_out).exists());
        // a damaged shard: the merge names it and writes nothing
        let shard = t.at(&format!("shard{k}"));
        copy_dir(Path::new(&t.at("s1")), Path::new(&shard));
        let (line, col) = damage(&csv_path(&shard), 2, column, value);
        let merged = t.at(&format!("merged{k}"));
        let o = bad_input_limited(&["merge", &t.at("s0"), &shard, "--out", &merged]);
        assert!(
            o.stderr.contains(&format!("samples.csv:{line}:{col}:")),
            "merge with {column} = {value}: {}",
            o.describe()
        );
        assert!(!Path::new(&merged).exists());
    }
    // --resume of an interrupted run whose journal holds a NaN W̄: refused, untouched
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
    crashed(&args, 6);
    let (line, col) = damage(&csv_path(&dir), 2, "wbar_mw", "NaN");
    let before = read(csv_path(&dir));
    let mut resume = args.to_vec();
    resume.push("--resume");
    let o = bad_input_limited(&resume);
    assert!(
        o.stderr.contains(&format!("samples.csv:{line}:{col}:")) && o.stderr.contains("`wbar_mw`"),
        "{}",
        o.describe()
    );
    assert_eq!(read(csv_path(&dir)), before);
    assert!(!Path::new(&dir).join("summary.json").exists());
}

/// Finding 8: a 0-byte samples.csv is not "0 samples", a finished case with rows missing
/// is not a smaller run, a missing samples.csv is bad input (exit 2, not the machine's 1),
/// in `report`, `compare` and `--resume`.
#[test]
fn an_empty_or_cut_journal_is_refused() {
    let t = Scratch::new("damaged-empty");
    let s = small();
    let good = t.at("good");
    ok(&["run", &s, "--samples", "8", "--out", &good]);
    let header = read(csv_path(&good)).lines().next().unwrap().to_string();
    let cmp = t.at("cmp");
    for (name, content, want) in [
        (
            "empty",
            Some(String::new()),
            "samples.csv:1: the file is empty",
        ),
        (
            "header",
            Some(format!("{header}\n")),
            "samples.csv:2: the file ends after 0 of the 8 samples",
        ),
        ("missing", None, "samples.csv is missing"),
    ] {
        let bad = t.at(name);
        copy_dir(Path::new(&good), Path::new(&bad));
        match content {
            Some(c) => fs::write(csv_path(&bad), c).unwrap(),
            None => fs::remove_file(csv_path(&bad)).unwrap(),
        }
        for args in [
            vec!["report", bad.as_str()],
            vec!["compare", bad.as_str(), good.as_str(), "--out", &cmp],
        ] {
            let o = bad_input_limited(&args);
            assert!(
                o.stderr.contains(want),
                "{args:?}: expected `{want}`: {}",
                o.describe()
            );
        }
    }
    // an interrupted run's journal emptied: the resume refuses it at line 1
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
    crashed(&args, 5);
    fs::write(csv_path(&dir), "").unwrap();
    let mut resume = args.to_vec();
    resume.push("--resume");
    let o = bad_input_limited(&resume);
    assert!(
        o.stderr.contains("samples.csv:1: the file is empty"),
        "{}",
        o.describe()
    );
    assert_eq!(read(csv_path(&dir)), "");
}

/// Finding 8: saved W̄ so large that their mean would overflow to inf (which JSON writes
/// as null) are refused at their place (beyond the physical range of a sample), and
/// nothing is written; a summary.json holding such a null is refused by `report` with its line
/// and column.
#[test]
fn a_summary_that_would_not_read_back_is_refused() {
    let t = Scratch::new("damaged-summary");
    let s = small();
    let dir = t.at("crashed");
    let args = [
        "run",
        &s,
        "--samples",
        "12",
        "--threads",
        "1",
        "--out",
        &dir,
    ];
    crashed(&args, 4);
    // two finite W̄ whose sum overflows
    damage(&csv_path(&dir), 1, "wbar_mw", "1.7e308");
    damage(&csv_path(&dir), 2, "wbar_mw", "1.7e308");
    let mut resume = args.to_vec();
    resume.push("--resume");
    let o = bad_input_limited(&resume);
    // the rows are refused first, at their line and column: a W̄ beyond the physical
    // range of a sample (finding 11 of the review of issue 28)
    assert!(
        o.stderr.contains("samples.csv:2:") && o.stderr.contains("is beyond 1e12 mW"),
        "{}",
        o.describe()
    );
    assert!(
        !Path::new(&dir).join("summary.json").exists(),
        "a summary was written"
    );
    // a summary.json with a null where a number is: report names the line and column
    let good = t.at("good");
    ok(&["run", &s, "--samples", "8", "--out", &good]);
    let p = Path::new(&good).join("summary.json");
    let text = read(&p);
    let i = text.find("\"mean\": ").unwrap() + "\"mean\": ".len();
    let j = i + text[i..].find([',', '\n']).unwrap();
    let line = text[..i].matches('\n').count() + 1;
    fs::write(&p, format!("{}null{}", &text[..i], &text[j..])).unwrap();
    let o = bad_input(&["report", &good]);
    assert!(
        o.stderr.contains(&format!("summary.json:{line}:")) && o.stderr.contains("null"),
        "{}",
        o.describe()
    );
}
