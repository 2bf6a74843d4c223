//! Overrides by dotted path (`drive.m1`, `rig.basis.tabulated.modes[0].f_hz`) applied to a
//! generic tree of the study (serde_json::Value, so that serde_yaml stays in `yaml.rs`).

use super::schema::{Scalar, Study};
use serde_json::Value;

pub use super::schema::normalise_path;

enum Seg<'a> {
    Key(&'a str),
    Index(usize),
}

fn segments(path: &str) -> Result<Vec<Seg<'_>>, String> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            out.push(Seg::Key(key));
        } else if rest.is_empty() {
            return Err(format!("`{path}` has an empty segment"));
        }
        let mut r = rest;
        while let Some(stripped) = r.strip_prefix('[') {
            let end = stripped
                .find(']')
                .ok_or_else(|| format!("`{path}`: unclosed `[`"))?;
            let idx: usize = stripped[..end]
                .parse()
                .map_err(|_| format!("`{path}`: `{}` is not an index", &stripped[..end]))?;
            out.push(Seg::Index(idx));
            r = &stripped[end + 1..];
        }
        if !r.is_empty() {
            return Err(format!("`{path}`: unexpected `{r}`"));
        }
    }
    Ok(out)
}

/// The study as a generic tree with every field present (absent options are null).
pub fn to_tree(study: &Study) -> Value {
    serde_json::to_value(study).unwrap_or(Value::Null)
}

/// The study without its cases and sweeps: what a case's overrides act on (a case cannot
/// set the cases), and, with the case alone, what a resolved case keeps. Its cost does not grow with the number
/// of cases, so resolving every case of a study is linear in their number (a tree of the
/// whole study per case made `check` quadratic: 1000 cases took minutes).
pub fn shell(study: &Study) -> Study {
    // every field named (no `..`): a new field of Study must be decided on here
    let Study {
        name,
        description,
        rig,
        support,
        supports,
        friction,
        drive,
        time,
        regimes,
        sampling,
        analysis,
        report,
        model,
        assumptions,
        reference,
        cases: _,
        expect,
        wear,
        sweeps: _,
        drift,
        plausibility,
        calibration,
        signoff,
    } = study;
    Study {
        name: name.clone(),
        description: description.clone(),
        rig: rig.clone(),
        support: support.clone(),
        supports: supports.clone(),
        friction: friction.clone(),
        drive: drive.clone(),
        time: time.clone(),
        regimes: regimes.clone(),
        sampling: sampling.clone(),
        analysis: analysis.clone(),
        report: report.clone(),
        model: model.clone(),
        assumptions: assumptions.clone(),
        reference: reference.clone(),
        cases: Vec::new(),
        expect: expect.clone(),
        wear: wear.clone(),
        sweeps: Vec::new(),
        drift: drift.clone(),
        plausibility: plausibility.clone(),
        calibration: calibration.clone(),
        signoff: signoff.clone(),
    }
}

/// Back from the tree. Err: (path, message).
pub fn from_tree(t: &Value) -> Result<Study, (String, String)> {
    serde_path_to_error::deserialize::<_, Study>(t).map_err(|e| {
        let p = e.path().to_string();
        (
            if p == "." { String::new() } else { p },
            e.into_inner().to_string(),
        )
    })
}

/// The path a value of the study's tree has: a one-support path (`support.gap`) of a
/// study of `supports:` is its wear specimen's (`supports[i].gap`: the support marked
/// `wear_specimen: true`, else the first), so that the short names x, y, g keep meaning
/// the wear specimen's values; any other path as it is.
pub fn alias(t: &Value, path: &str) -> String {
    if let Some(rest) = path.strip_prefix("drive.") {
        return drive_alias(t, rest).unwrap_or_else(|| path.to_string());
    }
    let Some(rest) = path.strip_prefix("support.") else {
        return path.to_string();
    };
    match (
        t.get("support"),
        t.get("supports").and_then(Value::as_array),
    ) {
        (None | Some(Value::Null), Some(list)) if !list.is_empty() => {
            let i = list
                .iter()
                .position(|s| s.get("wear_specimen") == Some(&Value::Bool(true)))
                .unwrap_or(0);
            format!("supports[{i}].{rest}")
        }
        _ => path.to_string(),
    }
}

/// A drive value named without its form (`drive.f_hz`, `drive.m1`: the flat form's
/// paths) in a study whose drive is written `eccentric:` or `harmonic:`: the path inside
/// it (`drive.harmonic.f_hz`), so that the short names (`f`, `beta`, …) and today's
/// paths keep meaning the drive's values whichever form it is written in. None: the path
/// as it is.
fn drive_alias(t: &Value, rest: &str) -> Option<String> {
    let head = rest.split(['.', '[']).next().unwrap_or(rest);
    if matches!(head, "eccentric" | "harmonic" | "at") {
        return None;
    }
    let drive = t.get("drive")?;
    ["eccentric", "harmonic"]
        .into_iter()
        .find(|k| drive.get(*k).is_some_and(|v| !v.is_null()))
        .map(|k| format!("drive.{k}.{rest}"))
}

pub use super::schema::drive_canonical as canonical;

/// The entry of a list of named entries (`supports:`) whose `name` is `key`: a path
/// names a support by its name (`supports.guide.gap`).
fn named(list: &[Value], key: &str) -> Option<usize> {
    list.iter()
        .position(|e| e.get("name").and_then(Value::as_str) == Some(key))
}

/// Set an existing value at `path` (which must exist and hold a value, not a section).
/// A key on a list of named entries is the entry of that name ([`named`]); a one-support
/// path of a `supports:` study the wear specimen's ([`alias`]).
pub fn set(t: &mut Value, path: &str, v: &Scalar) -> Result<(), String> {
    let path = &alias(t, path);
    let segs = segments(path)?;
    let mut cur = t;
    let mut walked = String::new();
    for s in &segs {
        cur = match s {
            Seg::Key(k) if cur.is_array() => {
                let arr = cur.as_array_mut().ok_or("unreachable")?;
                let Some(i) = named(arr, k) else {
                    let names: Vec<&str> = arr
                        .iter()
                        .filter_map(|e| e.get("name").and_then(Value::as_str))
                        .collect();
                    return Err(format!(
                        "`{walked}` has no entry named `{k}` (it has: {})",
                        names.join(", ")
                    ));
                };
                walked = format!("{walked}.{k}");
                arr.get_mut(i).ok_or("unreachable")?
            }
            Seg::Key(k) => {
                let here = if walked.is_empty() {
                    "the study".to_string()
                } else {
                    format!("`{walked}`")
                };
                let obj = cur
                    .as_object_mut()
                    .ok_or_else(|| format!("{here} is a value, it has no key `{k}`"))?;
                if !obj.contains_key(*k) {
                    let mut keys: Vec<&String> = obj.keys().collect();
                    keys.sort();
                    let keys: Vec<&str> = keys.iter().map(|s| s.as_str()).collect();
                    return Err(format!(
                        "{here} has no key `{k}` (it has: {})",
                        keys.join(", ")
                    ));
                }
                walked = if walked.is_empty() {
                    k.to_string()
                } else {
                    format!("{walked}.{k}")
                };
                obj.get_mut(*k).ok_or("unreachable")?
            }
            Seg::Index(i) => {
                let arr = cur
                    .as_array_mut()
                    .ok_or_else(|| format!("`{walked}` is not a list, it has no index {i}"))?;
                let len = arr.len();
                walked = format!("{walked}[{i}]");
                arr.get_mut(*i).ok_or_else(|| {
                    format!(
                        "`{walked}`: index {i} is out of range (the list has {len} {})",
                        if len == 1 { "entry" } else { "entries" }
                    )
                })?
            }
        };
    }
    match (&*cur, v) {
        (Value::Object(_), _) | (Value::Array(_), _) => {
            return Err(format!("`{path}` is a section, not a single value"));
        }
        (Value::Number(_), Scalar::Number(_)) | (Value::Null, _) => {}
        (Value::Number(_), _) => {
            return Err(format!("`{path}` takes a number, not `{}`", v.text()));
        }
        (Value::Bool(_), Scalar::Bool(_)) => {}
        (Value::Bool(_), _) => {
            return Err(format!("`{path}` takes true or false, not `{}`", v.text()));
        }
        (Value::String(_), Scalar::Text(_)) => {}
        (Value::String(_), _) => return Err(format!("`{path}` takes a word, not `{}`", v.text())),
    }
    *cur = match v {
        Scalar::Bool(b) => Value::Bool(*b),
        Scalar::Text(s) => Value::String(s.clone()),
        // integral values stay integers so that counts (usize) accept them
        Scalar::Number(x) if x.fract() == 0.0 && x.abs() < 9.0e15 => {
            Value::Number(serde_json::Number::from(*x as i64))
        }
        Scalar::Number(x) => serde_json::Number::from_f64(*x)
            .map(Value::Number)
            .ok_or_else(|| {
                format!(
                    "`{path}`: {} is not a finite number",
                    super::error::number(*x)
                )
            })?,
    };
    Ok(())
}

/// The number at `path`, if there is one.
pub fn get_number(t: &Value, path: &str) -> Option<f64> {
    get_ref(t, path)?.as_f64()
}

/// The value at `path` (names and aliases as [`set`] takes them).
fn get_ref<'a>(t: &'a Value, path: &str) -> Option<&'a Value> {
    let path = alias(t, path);
    let mut cur = t;
    for s in segments(&path).ok()? {
        cur = match (s, cur) {
            (Seg::Key(k), Value::Array(list)) => &list[named(list, k)?],
            (Seg::Key(k), c) => c.get(k)?,
            (Seg::Index(i), c) => c.get(i)?,
        };
    }
    Some(cur)
}

/// Whether `path` exists and holds a number (or an unset optional value).
pub fn is_number_slot(t: &Value, path: &str) -> Result<(), String> {
    let mut probe = t.clone();
    set(&mut probe, path, &Scalar::Number(0.0))
}

/// The value at `path`, if there is one (a copy).
pub fn get(t: &Value, path: &str) -> Option<Value> {
    get_ref(t, path).cloned()
}

/// The first path at which two study trees differ (None when equal).
pub(super) fn first_difference(
    a: &serde_json::Value,
    b: &serde_json::Value,
    at: &str,
) -> Option<String> {
    use serde_json::Value;
    let join = |k: &str| {
        if at.is_empty() {
            k.to_string()
        } else {
            format!("{at}.{k}")
        }
    };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            keys.into_iter().find_map(|k| match (x.get(k), y.get(k)) {
                (Some(p), Some(q)) => first_difference(p, q, &join(k)),
                _ => Some(join(k)),
            })
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (p, q))| first_difference(p, q, &format!("{at}[{i}]"))),
        _ => (a != b).then(|| at.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths() {
        assert_eq!(normalise_path("a.b.2.c"), "a.b[2].c");
        assert_eq!(normalise_path("a.b[2].c"), "a.b[2].c");
        let mut t = serde_json::json!({"a": {"b": [{"c": 1.0}, {"c": 2.0}], "s": "x", "n": null}});
        set(&mut t, "a.b[1].c", &Scalar::Number(5.0)).unwrap();
        assert_eq!(t["a"]["b"][1]["c"], 5.0);
        set(&mut t, "a.n", &Scalar::Number(1.0)).unwrap();
        assert!(
            set(&mut t, "a.zz", &Scalar::Number(1.0))
                .unwrap_err()
                .contains("no key `zz`")
        );
        assert!(
            set(&mut t, "a.b[5].c", &Scalar::Number(1.0))
                .unwrap_err()
                .contains("out of range")
        );
        assert!(
            set(&mut t, "a.s", &Scalar::Number(1.0))
                .unwrap_err()
                .contains("takes a word")
        );
        assert!(
            set(&mut t, "a.b", &Scalar::Number(1.0))
                .unwrap_err()
                .contains("section")
        );
    }

    /// A key on a list of named entries is the entry of that name; a one-support path
    /// of a `supports:` tree the wear specimen's (the one marked, else the first); a
    /// one-support tree keeps its paths.
    #[test]
    fn named_entries_and_the_wear_specimens_alias() {
        let mut t = serde_json::json!({"supports": [
            {"name": "guide", "gap": 1.0},
            {"name": "specimen", "gap": 2.0, "wear_specimen": true}
        ]});
        assert_eq!(alias(&t, "support.gap"), "supports[1].gap");
        set(&mut t, "supports.guide.gap", &Scalar::Number(3.0)).unwrap();
        set(&mut t, "support.gap", &Scalar::Number(4.0)).unwrap();
        assert_eq!(get_number(&t, "supports.guide.gap"), Some(3.0));
        assert_eq!(get_number(&t, "supports[1].gap"), Some(4.0));
        assert_eq!(get_number(&t, "support.gap"), Some(4.0));
        let e = set(&mut t, "supports.guard.gap", &Scalar::Number(1.0)).unwrap_err();
        assert!(
            e.contains("no entry named `guard` (it has: guide, specimen)"),
            "{e}"
        );
        t["supports"][1]["wear_specimen"] = serde_json::Value::Null;
        assert_eq!(alias(&t, "support.gap"), "supports[0].gap");
        let one = serde_json::json!({"support": {"gap": 1.0}});
        assert_eq!(alias(&one, "support.gap"), "support.gap");
    }
}
