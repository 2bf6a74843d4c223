//! The run folder's data loads cleanly: one unit convention (W̄ in mW, lengths in mm,
//! angles in °, …) with the unit in every column name of samples.csv, the data dictionary
//! columns.json describing every column and every summary.json key, the representatives'
//! inputs as an object, the sweeps in summary.json, and a folder of the old format
//! (W̄ in W, lengths in m) refused rather than read in the wrong units.
//!
//! Fixture: `tests/fixtures/units.yaml` (every kind of input column and a two-axis sweep,
//! 1 s simulated per sample).

use crate::support::{
    SamplesCsv, Scratch, StudyVariant, bad_input, fixture, ok, ok_silent, read, read_json, study,
};
use serde_json::Value;
use std::collections::{BTreeSet, HashMap};
use std::fs;
use std::path::Path;

/// Header and rows (column → field) of a samples.csv.
fn samples_table(p: &Path) -> (Vec<String>, Vec<HashMap<String, String>>) {
    let csv = SamplesCsv::read(p);
    let rows = csv.maps();
    (csv.header, rows)
}

fn num(r: &HashMap<String, String>, k: &str) -> f64 {
    r[k].parse()
        .unwrap_or_else(|_| panic!("{k} = `{}` is not a number", r[k]))
}

/// Every key path of a JSON value: members joined with `.`, `[]` after an array (its
/// elements' keys follow it).
fn key_paths(v: &Value, at: &str, out: &mut BTreeSet<String>) {
    match v {
        Value::Object(m) => {
            if !at.is_empty() {
                out.insert(at.to_string());
            }
            for (k, x) in m {
                let p = if at.is_empty() {
                    k.clone()
                } else {
                    format!("{at}.{k}")
                };
                key_paths(x, &p, out);
            }
        }
        Value::Array(a) => {
            let p = format!("{at}[]");
            out.insert(p.clone());
            for x in a {
                if x.is_object() || x.is_array() {
                    key_paths(x, &p, out);
                }
            }
        }
        _ => {
            out.insert(at.to_string());
        }
    }
}

fn run_units(t: &Scratch) -> String {
    let dir = t.at("units");
    ok_silent(&["run", &fixture("units.yaml"), "--out", &dir]);
    dir
}

/// studies/shaker_random.yaml, short (0.6 s, 32 lines), R = 2 force realisations per
/// set, 4 sets: a summary.json with `realisations` and `realisation_share`.
fn run_random(t: &Scratch) -> String {
    let f = StudyVariant::of(study("shaker_random.yaml"))
        .edits(&[
            (
                "    lines: 128     # cosines per direction (docs/MODEL.md §2.2a)\n",
                "    lines: 32\n    realisations: 2\n",
            ),
            ("t_end: 12.0", "t_end: 0.6"),
            ("t_avg: 4.0", "t_avg: 0.3"),
        ])
        .write(t, "random.yaml");
    let dir = t.at("random");
    ok(&["run", &f, "--samples", "4", "--out", &dir]);
    let s = read_json(format!("{dir}/summary.json"));
    assert_eq!(s["cases"][0]["realisations"], 2, "{s}");
    assert_eq!(s["cases"][0]["realisation_share"]["method"], "anova", "{s}");
    dir
}

fn run_analytic(t: &Scratch) -> String {
    let dir = t.at("analytic");
    ok_silent(&[
        "run",
        &fixture("ishigami_bare.yaml"),
        "--samples",
        "8",
        "--out",
        &dir,
    ]);
    dir
}

/// samples.csv names every column with its unit and holds every value in that unit: the
/// inputs (lengths in mm whether named short or by path), e_mm = hypot(x_mm, y_mm), W̄ in
/// mW; summary.json's W̄ statistics are the CSV's numbers, unconverted. An analytic model's
/// file has its inputs and `y` only.
#[test]
fn samples_csv_names_carry_their_units() {
    let t = Scratch::new("data-header");
    let dir = run_units(&t);
    let (header, rows) = samples_table(&Path::new(&dir).join("c1/samples.csv"));
    let want = "index,f_hz,beta_deg,mu,x_mm,y_mm,g_mm,m1_kg,drive.r_mm,e_mm,wbar_mw,contact_fraction,impacts_per_second,impacts_per_cycle,fn_mean_n,fn_rms_n,fn_max_n,fn_mean_all_n,impact_duration_s,stick_fraction,sliding_speed_m_s,impact_speed_m_s,orbit_turns_per_cycle,wbar_se_pct,regime,error";
    assert_eq!(header.join(","), want);
    assert_eq!(rows.len(), 6);
    let inside = |r: &HashMap<String, String>, k: &str, lo: f64, hi: f64| {
        let x = num(r, k);
        assert!((lo..=hi).contains(&x), "{k} = {x} outside [{lo}, {hi}]");
    };
    let mut w = Vec::new();
    for r in &rows {
        inside(r, "f_hz", 15.65, 16.15);
        inside(r, "beta_deg", 35.0, 55.0);
        inside(r, "x_mm", -0.045, 0.045);
        inside(r, "y_mm", -0.045, 0.045);
        inside(r, "g_mm", 0.85, 1.0);
        inside(r, "m1_kg", 7e-3, 9e-3);
        inside(r, "drive.r_mm", 18.0, 22.0);
        let e = num(r, "e_mm");
        let h = num(r, "x_mm").hypot(num(r, "y_mm"));
        assert!((e - h).abs() <= 1e-12 * h.max(1e-3), "e_mm {e} vs {h}");
        // mW: the rig's W̄ is tens to hundreds of mW (in W it would be below 1)
        inside(r, "wbar_mw", 1.0, 1e4);
        inside(r, "impact_duration_s", 0.0, 0.1);
        w.push(num(r, "wbar_mw"));
    }
    let summary = read_json(Path::new(&dir).join("summary.json"));
    let c1 = &summary["cases"][0];
    assert_eq!(c1["name"], "c1");
    w.sort_by(f64::total_cmp);
    assert_eq!(c1["wbar_mw"]["min"].as_f64(), Some(w[0]));
    assert_eq!(c1["wbar_mw"]["max"].as_f64(), Some(w[5]));
    assert_eq!(c1["wbar_mw"]["median"].as_f64(), Some(0.5 * (w[2] + w[3])));
    assert_eq!(summary["format"], 2);
    // the report speaks the same units: x in mm on its scatter plot
    let html = read(Path::new(&dir).join("index.html"));
    assert!(
        html.contains("x (mm)") && html.contains("g (mm)"),
        "scatter labels"
    );
    assert!(!html.contains("x (m)"), "a length in m in the report");

    let dir = run_analytic(&t);
    let (header, rows) = samples_table(&Path::new(&dir).join("saltelli/samples.csv"));
    assert_eq!(header.join(","), "index,x1,x2,x3,y,error");
    assert_eq!(rows.len(), 40, "8 Saltelli base points × (3 + 2)");
    let pi = std::f64::consts::PI;
    for r in &rows {
        inside(r, "x1", -pi, pi);
        let (x1, x2, x3) = (num(r, "x1"), num(r, "x2"), num(r, "x3"));
        let y = x1.sin() + 7.0 * x2.sin().powi(2) + 0.1 * x3.powi(4) * x1.sin();
        assert!((num(r, "y") - y).abs() < 1e-9, "y is Ishigami's value");
    }
}

/// columns.json describes every column of every real samples.csv (in the folder and in
/// the case's own folder, in the header's order) and every key of the real summary.json,
/// for a rig study with a sweep, an analytic study, a study with a measured test and a
/// wear forecast and a random drive of two realisations per set: a column or key added
/// without its description fails here.
#[test]
fn columns_json_describes_every_column_and_key() {
    let t = Scratch::new("data-dictionary");
    let sweep = t.at("sweep");
    // (its short simulated time warns)
    ok(&["run", &fixture("expect/sweep.yaml"), "--out", &sweep]);
    for dir in [run_units(&t), run_analytic(&t), sweep, run_random(&t)] {
        let d = Path::new(&dir);
        let dict = read_json(d.join("columns.json"));
        assert_eq!(dict["format"], 2, "{dir}");
        assert!(dict["units"].as_str().unwrap().contains("lengths in mm"));
        let described: BTreeSet<String> = dict["summary.json"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| {
                assert!(
                    !e["meaning"].as_str().unwrap().is_empty() && e["unit"].is_string(),
                    "{e}"
                );
                e["name"].as_str().unwrap().to_string()
            })
            .collect();
        let summary = read_json(d.join("summary.json"));
        let mut keys = BTreeSet::new();
        key_paths(&summary, "", &mut keys);
        let missing: Vec<_> = keys.difference(&described).collect();
        assert!(
            missing.is_empty(),
            "{dir}: summary.json keys not in columns.json: {missing:?}"
        );
        // every case's CSV: its header is the dictionary's list, here and in its folder
        let groups = dict["samples.csv"].as_array().unwrap();
        for c in summary["cases"].as_array().unwrap() {
            let name = c["name"].as_str().unwrap();
            let (header, _) = samples_table(&d.join(name).join("samples.csv"));
            let names = |cols: &Value| -> Vec<String> {
                cols.as_array()
                    .unwrap()
                    .iter()
                    .map(|e| {
                        assert!(!e["meaning"].as_str().unwrap().is_empty(), "{e}");
                        e["name"].as_str().unwrap().to_string()
                    })
                    .collect()
            };
            let mine: Vec<&Value> = groups
                .iter()
                .filter(|g| g["cases"].as_array().unwrap().iter().any(|x| x == name))
                .collect();
            assert_eq!(mine.len(), 1, "{dir}: case {name} in {} groups", mine.len());
            assert_eq!(
                names(&mine[0]["columns"]),
                header,
                "{dir}/columns.json, {name}"
            );
            let own = read_json(d.join(name).join("columns.json"));
            assert_eq!(own["case"], name);
            assert_eq!(
                names(&own["samples.csv"]),
                header,
                "{dir}/{name}/columns.json"
            );
            let unit = |col: &str| {
                own["samples.csv"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|e| e["name"] == col)
                    .map(|e| e["unit"].as_str().unwrap().to_string())
            };
            for (col, u) in [
                ("f_hz", "Hz"),
                ("beta_deg", "°"),
                ("g_mm", "mm"),
                ("drive.r_mm", "mm"),
                ("e_mm", "mm"),
                ("wbar_mw", "mW"),
                ("mu", "1"),
                ("y", "1"),
            ] {
                if header.iter().any(|h| h == col) {
                    assert_eq!(unit(col).as_deref(), Some(u), "{dir}/{name}: {col}");
                }
            }
        }
    }
}

/// The representatives' inputs are an object by samples.csv column name, each value that
/// sample's number in the CSV (bit for bit), and the response is named for what it is:
/// `wbar_mw` for the rig, `y` for an analytic model.
#[test]
fn representatives_inputs_are_an_object() {
    let t = Scratch::new("data-representatives");
    for (dir, case, response) in [
        (run_units(&t), "c1", "wbar_mw"),
        (run_analytic(&t), "saltelli", "y"),
    ] {
        let d = Path::new(&dir);
        let (header, rows) = samples_table(&d.join(case).join("samples.csv"));
        let summary = read_json(d.join("summary.json"));
        let c = summary["cases"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["name"] == case)
            .unwrap();
        let reps = c["representatives"].as_array().unwrap();
        assert!(!reps.is_empty(), "{dir}: no representatives");
        let n_inputs = if response == "y" { 3 } else { 8 };
        let input_cols: BTreeSet<String> = header[1..=n_inputs].iter().cloned().collect();
        for r in reps {
            let inputs = r["inputs"].as_object().unwrap_or_else(|| panic!("{r}"));
            assert_eq!(inputs.keys().cloned().collect::<BTreeSet<_>>(), input_cols);
            let index = r["index"].as_u64().unwrap().to_string();
            let row = rows.iter().find(|x| x["index"] == index).unwrap();
            for (k, v) in inputs {
                assert_eq!(v.as_f64().unwrap().to_bits(), num(row, k).to_bits(), "{k}");
            }
            assert_eq!(r[response].as_f64(), Some(num(row, response)), "{r}");
            assert!(r.get("wbar").is_none(), "{r}");
        }
    }
}

/// summary.json has the sweep: its axes (column name with unit, the study's name, the
/// unit, the grid's values in that unit) and per grid point its case, where it is and the
/// verdict and statistics of that case's own summary.
#[test]
fn sweeps_are_in_the_summary() {
    let t = Scratch::new("data-sweeps");
    let dir = run_units(&t);
    let summary = read_json(Path::new(&dir).join("summary.json"));
    let sweeps = summary["sweeps"].as_array().expect("sweeps");
    assert_eq!(sweeps.len(), 1);
    let sw = &sweeps[0];
    assert_eq!(
        (sw["name"].as_str(), sw["case"].as_str()),
        (Some("bg"), Some("c1"))
    );
    let mm = |m: f64| m * 1e3;
    assert_eq!(
        sw["axes"],
        serde_json::json!([
            {"name": "beta_deg", "variable": "beta", "unit": "°", "values": [30.0, 45.0]},
            {"name": "g_mm", "variable": "g", "unit": "mm", "values": [mm(0.9e-3), mm(0.95e-3)]},
        ])
    );
    let points = sw["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    let mut at = BTreeSet::new();
    for (k, p) in points.iter().enumerate() {
        let name = format!("bg-{k}");
        assert_eq!(p["case"], name.as_str());
        let c = summary["cases"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["name"] == name.as_str())
            .unwrap_or_else(|| panic!("no case {name}"));
        assert_eq!(p["verdict"], c["verdict"], "{name}");
        assert_eq!(p["modes"], c["modes"], "{name}");
        assert_eq!(p["extremes_ratio"], c["extremes_ratio"], "{name}");
        assert_eq!(p["median_wbar_mw"], c["wbar_mw"]["median"], "{name}");
        assert_eq!((&p["done"], &p["failed"]), (&c["done"], &c["failed"]));
        assert_eq!(p["done"], 4);
        at.insert(format!("{}/{}", p["at"]["beta_deg"], p["at"]["g_mm"]));
    }
    let want: BTreeSet<String> = [30.0, 45.0]
        .iter()
        .flat_map(|b| {
            [mm(0.9e-3), mm(0.95e-3)].map(|g| format!("{}/{}", Value::from(*b), Value::from(g)))
        })
        .collect();
    assert_eq!(at, want, "every grid point once");
    // a study without sweeps has no `sweeps` key
    let dir = run_analytic(&t);
    assert!(
        read_json(Path::new(&dir).join("summary.json"))
            .get("sweeps")
            .is_none()
    );
}

/// A folder of the previous format (no `format` key: W̄ in W, lengths in m) is refused by
/// `run --resume`, `report` and `merge` with a message naming the file, its format and
/// what to do, exit code 2; a plain run into it replaces it.
#[test]
fn an_old_format_folder_is_refused() {
    let t = Scratch::new("data-old-format");
    let small = fixture("small.yaml");
    let dir = t.at("run");
    ok_silent(&["run", &small, "--samples", "4", "--out", &dir]);
    let d = Path::new(&dir);
    let strip = |p: &Path| {
        let mut v = read_json(p);
        assert_eq!(v["format"], 2, "{}", p.display());
        v.as_object_mut().unwrap().remove("format");
        fs::write(p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    };
    strip(&d.join("c1/run.json"));
    let args = ["run", &small, "--samples", "4", "--resume", "--out", &dir];
    let o = bad_input(&args);
    for part in [
        "c1/run.json",
        "run-folder format 1",
        "format 2",
        "run the study again",
    ] {
        assert!(
            o.stderr.contains(part),
            "missing `{part}`: {}",
            o.describe()
        );
    }
    let o = bad_input(&["report", &dir]);
    assert!(o.stderr.contains("run-folder format 1"), "{}", o.describe());
    strip(&d.join("summary.json"));
    let o = bad_input(&["report", &dir]);
    assert!(
        o.stderr.contains("summary.json") && o.stderr.contains("format 1"),
        "{}",
        o.describe()
    );
    let o = bad_input(&["merge", &dir, "--out", &t.at("merged")]);
    assert!(o.stderr.contains("run-folder format 1"), "{}", o.describe());
    // a fresh run (not --resume) replaces the old samples
    ok_silent(&["run", &small, "--samples", "4", "--out", &dir]);
    assert_eq!(read_json(d.join("c1/run.json"))["format"], 2);
}

/// A JSON value with each object's keys in the order of the text (serde_json's `Value`
/// sorts them: it is built without `preserve_order`).
enum Ordered {
    Leaf,
    List(Vec<Ordered>),
    Object(Vec<(String, Ordered)>),
}

impl<'de> serde::Deserialize<'de> for Ordered {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Ordered, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Ordered;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("JSON")
            }
            fn visit_bool<E>(self, _: bool) -> Result<Ordered, E> {
                Ok(Ordered::Leaf)
            }
            fn visit_i64<E>(self, _: i64) -> Result<Ordered, E> {
                Ok(Ordered::Leaf)
            }
            fn visit_u64<E>(self, _: u64) -> Result<Ordered, E> {
                Ok(Ordered::Leaf)
            }
            fn visit_f64<E>(self, _: f64) -> Result<Ordered, E> {
                Ok(Ordered::Leaf)
            }
            fn visit_str<E>(self, _: &str) -> Result<Ordered, E> {
                Ok(Ordered::Leaf)
            }
            fn visit_unit<E>(self) -> Result<Ordered, E> {
                Ok(Ordered::Leaf)
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut a: A,
            ) -> Result<Ordered, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = a.next_element()? {
                    v.push(x);
                }
                Ok(Ordered::List(v))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut a: A,
            ) -> Result<Ordered, A::Error> {
                let mut v = Vec::new();
                while let Some(kv) = a.next_entry()? {
                    v.push(kv);
                }
                Ok(Ordered::Object(v))
            }
        }
        d.deserialize_any(V)
    }
}

/// Every object in `v` has its keys in alphabetical order (`path` names it).
fn assert_sorted_keys(v: &Ordered, path: &str) {
    match v {
        Ordered::Leaf => {}
        Ordered::List(l) => l.iter().for_each(|x| assert_sorted_keys(x, path)),
        Ordered::Object(o) => {
            let keys: Vec<&str> = o.iter().map(|(k, _)| k.as_str()).collect();
            assert!(keys.is_sorted(), "{path}: keys not alphabetical: {keys:?}");
            for (k, x) in o {
                assert_sorted_keys(x, &format!("{path}.{k}"));
            }
        }
    }
}

/// The layout each case of summary.json has had since its analysis was a generic
/// (sorted) map: the counts in their order, then the analysis' keys alphabetically, every
/// object inside them with its keys alphabetically too.
fn assert_old_case_layout(bytes: &[u8], file: &Path) {
    const COUNTS: [&str; 8] = [
        "name", "design", "seed", "samples", "done", "failed", "wbar_mw", "regimes",
    ];
    let Ok(Ordered::Object(top)) = serde_json::from_slice::<Ordered>(bytes) else {
        panic!("{}: not an object", file.display());
    };
    let Some((_, Ordered::List(cases))) = top.iter().find(|(k, _)| k == "cases") else {
        panic!("{}: no cases", file.display());
    };
    for case in cases {
        let Ordered::Object(o) = case else {
            panic!("{}: a case is not an object", file.display())
        };
        let keys: Vec<&str> = o.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys[..COUNTS.len()], COUNTS, "{}: {keys:?}", file.display());
        let rest = &keys[COUNTS.len()..];
        assert!(
            rest.is_sorted(),
            "{}: analysis keys not alphabetical: {rest:?}",
            file.display()
        );
        for (k, x) in &o[COUNTS.len()..] {
            assert_sorted_keys(x, &format!("{}: {k}", file.display()));
        }
    }
}

/// summary.json reads back into its types and writes the same bytes again (issue 29):
/// the paper study at its own sample count (representatives, sensitivity, convergence,
/// the scorecard), the drift study (each case's `drift` and wear forecast), the sweep
/// fixture of the expectations (a measured test, the sweeps' points), the units fixture
/// (a two-axis sweep, every kind of column) and an analytic study
/// (`y` for the response), each through `Summary`'s Deserialize and Serialize.
#[test]
fn summary_json_reads_back_into_its_types_byte_for_byte() {
    let t = Scratch::new("summary-types-round-trip");
    let (paper, drift, sweep) = (t.at("paper"), t.at("drift"), t.at("sweep"));
    ok_silent(&["run", "--threads", "2", "--out", &paper]);
    let drift_study = crate::support::study("drift.yaml");
    ok_silent(&["run", &drift_study, "--samples", "8", "--out", &drift]);
    let sweep_study = fixture("expect/sweep.yaml");
    // a sweep prints each point's line on stderr
    ok(&["run", &sweep_study, "--samples", "12", "--out", &sweep]);
    let case0 = |dir: &str| read_json(Path::new(dir).join("summary.json"))["cases"][0].clone();
    let (d, w) = (case0(&drift), case0(&sweep));
    assert!(
        d["drift"].is_object() && d["wear_forecast"].is_object(),
        "{d}"
    );
    assert!(w["measured"].is_object(), "{w}");
    let folders = [paper, drift, sweep, run_units(&t), run_analytic(&t)];
    for dir in &folders {
        let path = Path::new(dir).join("summary.json");
        let bytes = fs::read(&path).unwrap();
        let summary: wearwork::runner::Summary =
            serde_json::from_slice(&bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let again = summary.json(&path).unwrap();
        assert!(
            again == bytes,
            "{} does not write back byte for byte",
            path.display()
        );
        // the typed readers see what the file says
        let v: Value = serde_json::from_slice(&bytes).unwrap();
        assert_old_case_layout(&bytes, &path);
        for (c, j) in summary.cases.iter().zip(v["cases"].as_array().unwrap()) {
            assert_eq!(
                c.verdict().map(|v| v.as_str()),
                j["verdict"].as_str(),
                "{}",
                c.name
            );
            assert_eq!(
                c.stats.as_ref().map(|s| s.modes as u64),
                j["modes"].as_u64(),
                "{}",
                c.name
            );
        }
    }
}
