//! The difference of two studies as dotted key paths (`wearwork compare`): every value
//! that differs, old → new, and the keys or sections present in only one of them. Pure:
//! two loaded studies in, a list out.
//!
//! Both studies are compared as the schema reads them (the generic tree of
//! [`super::tree::to_tree`], every key present, absent options null), so a key left to its
//! default in one file and written with the same value in the other is no difference,
//! and a run folder's `study.yaml` (every key written out) compares like its source.
//! Paths are the `--set` paths (`friction.mu`, `cases[0].random.mu.uniform.max`); lists
//! are compared entry by entry, by position; a section present in one study only is one
//! row (its whole value). Sweep grid points are not compared (they follow from the
//! `sweeps:` block, which is). Numbers are equal when they are the same f64 (`1` and `1.0`
//! are equal).

use super::loaded::LoadedStudy;
use serde_json::Value;

pub use crate::analysis::compare::{ChangeKind, KeyChange};

/// The keys that differ from `old` to `new`, in path order (the schema's key order within
/// a section, alphabetical; list entries by position).
pub fn diff(old: &LoadedStudy, new: &LoadedStudy) -> Vec<KeyChange> {
    diff_trees(&file_tree(old), &file_tree(new))
}

/// The study's tree without its sweep grid points.
fn file_tree(s: &LoadedStudy) -> Value {
    let mut st = s.study.clone();
    st.cases.truncate(s.file_cases);
    super::tree::to_tree(&st)
}

/// [`diff`] of two generic trees.
pub fn diff_trees(old: &Value, new: &Value) -> Vec<KeyChange> {
    let mut out = Vec::new();
    walk("", old, new, &mut out);
    out
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

fn text(v: &Value) -> String {
    serde_json::to_string(v).unwrap_or_else(|_| "?".into())
}

fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64() == y.as_f64(),
        _ => a == b,
    }
}

fn walk(path: &str, old: &Value, new: &Value, out: &mut Vec<KeyChange>) {
    match (old, new) {
        (Value::Object(a), Value::Object(b)) => {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                let null = Value::Null;
                walk(
                    &join(path, k),
                    a.get(k).unwrap_or(&null),
                    b.get(k).unwrap_or(&null),
                    out,
                );
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            for i in 0..a.len().max(b.len()) {
                let null = Value::Null;
                walk(
                    &format!("{path}[{i}]"),
                    a.get(i).unwrap_or(&null),
                    b.get(i).unwrap_or(&null),
                    out,
                );
            }
        }
        (Value::Null, Value::Null) => {}
        (Value::Null, v) => out.push(KeyChange {
            path: path.to_string(),
            kind: ChangeKind::Added,
            old: None,
            new: Some(text(v)),
        }),
        (v, Value::Null) => out.push(KeyChange {
            path: path.to_string(),
            kind: ChangeKind::Removed,
            old: Some(text(v)),
            new: None,
        }),
        (a, b) if same(a, b) => {}
        (a, b) => out.push(KeyChange {
            path: path.to_string(),
            kind: ChangeKind::Changed,
            old: Some(text(a)),
            new: Some(text(b)),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "name: small
rig:
  normalisation: contact
  basis:
    tabulated:
      modes:
        - {f_hz: 11.1, m_kg: 0.83, xi: 0.0037, phi_contact: 1.0, phi_drive: 1.7}
support:
  kc: 2.4e6
  gap: 0.925e-3
friction:
  model: stick_slip
  mu: 0.2
drive:
  m1: 8.0e-3
  m2: 16.0e-3
  r: 0.02
  alpha: 0.7
  beta_deg: 45.0
  f_hz: 15.9
time:
  dt: 3.0e-5
  t_end: 2.0
  t_avg: 1.0
cases:
  - name: c1
    random:
      f: {uniform: {min: 15.65, max: 16.15}}
";

    fn load(text: &str) -> LoadedStudy {
        crate::study::load_str(text, "t.yaml").unwrap()
    }

    #[test]
    fn a_study_against_itself_differs_nowhere() {
        let a = load(BASE);
        assert!(diff(&a, &a).is_empty());
        // the same values written differently (2.4e6 as 2400000, a key in another order)
        let b = load(&BASE.replace("kc: 2.4e6", "kc: 2400000").replace(
            "  kc: 2400000\n  gap: 0.925e-3\n",
            "  gap: 0.925e-3\n  kc: 2400000\n",
        ));
        assert!(diff(&a, &b).is_empty(), "{:?}", diff(&a, &b));
    }

    #[test]
    fn the_known_pair_lists_exactly_its_changes() {
        let a = load(BASE);
        let b = load(
            &(BASE
                .replace("  mu: 0.2\n", "  mu: 0.3\n")
                .replace("{min: 15.65, max: 16.15}", "{min: 15.65, max: 16.25}")
                .replace("    random:\n", "    description: second\n    random:\n")
                + "  - name: c2\n    random:\n      f: {uniform: {min: 15.0, max: 16.0}}\n"),
        );
        let d = diff(&a, &b);
        let paths: Vec<&str> = d.iter().map(|c| c.path.as_str()).collect();
        assert_eq!(
            paths,
            [
                "cases[0].description",
                "cases[0].random.f.uniform.max",
                "cases[1]",
                "friction.mu",
            ],
            "{d:#?}"
        );
        // a case's description defaults to the empty text: a change, not an addition
        assert_eq!(d[0].kind, ChangeKind::Changed);
        assert_eq!(
            (d[0].old.as_deref(), d[0].new.as_deref()),
            (Some("\"\""), Some("\"second\""))
        );
        assert_eq!(d[1].kind, ChangeKind::Changed);
        assert_eq!(
            (d[1].old.as_deref(), d[1].new.as_deref()),
            (Some("16.15"), Some("16.25"))
        );
        assert_eq!(d[2].kind, ChangeKind::Added);
        assert!(d[2].new.as_deref().unwrap().contains("\"c2\""));
        assert_eq!(
            (d[3].old.as_deref(), d[3].new.as_deref()),
            (Some("0.2"), Some("0.3"))
        );
        // and back: the same keys, added ↔ removed
        let r = diff(&b, &a);
        assert_eq!(r.len(), 4);
        assert_eq!(r[2].kind, ChangeKind::Removed);
        assert_eq!(r[3].old.as_deref(), Some("0.3"));
    }
}
