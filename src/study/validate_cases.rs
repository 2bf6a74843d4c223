//! The structure of a study's cases: names (folder-safe, unique, not wearwork's own),
//! overrides, random variables (known, distinct, their distributions), the design; and the
//! ends of a variable's range, where resolution validates the case again.

use super::checks::Check;
use super::error::{Diagnostic, number};
use super::names::valid_name;
use super::schema::{Case, Sampling, Study, VARIABLES};
use super::tree;
use crate::sampling::Distribution;

/// The sampling of case `ci`, with its `set: {sampling.…}` overrides.
pub fn case_sampling(s: &Study, ci: usize) -> Sampling {
    let mut t = tree::to_tree(&tree::shell(s));
    for (k, v) in s.cases[ci].set.iter() {
        let path = tree::normalise_path(k);
        if path.starts_with("sampling.") {
            let _ = tree::set(&mut t, &path, v);
        }
    }
    tree::from_tree(&t)
        .map(|st| st.sampling)
        .unwrap_or_else(|_| s.sampling.clone())
}

/// The names at a run folder's top level that are wearwork's own (its files and the
/// folders that are not cases): a case of one of these names would share its folder with
/// them. Compared without regard to case (a case-insensitive file system).
pub const RESERVED_CASE_NAMES: [&str; 10] = [
    "templates",
    "drift",
    "inputs",
    "study.yaml",
    "study-original.yaml",
    "summary.json",
    "provenance.json",
    "columns.json",
    "index.html",
    "signoff.json",
];

/// The two ends of a distribution's range, with the key they come from (for unbounded
/// distributions, the 1e-9 and 1 − 1e-9 quantiles).
pub fn range_ends(d: &Distribution) -> Vec<(&'static str, f64)> {
    match d {
        Distribution::Uniform(b) => vec![("uniform.min", b.min), ("uniform.max", b.max)],
        Distribution::TruncatedNormal(t) => vec![
            ("truncated_normal.min", t.min),
            ("truncated_normal.max", t.max),
        ],
        Distribution::Triangular(t) => vec![("triangular.min", t.min), ("triangular.max", t.max)],
        Distribution::Normal(_) => vec![
            ("normal", d.quantile(1e-9)),
            ("normal", d.quantile(1.0 - 1e-9)),
        ],
        Distribution::Lognormal(_) => vec![
            ("lognormal", d.quantile(1e-9)),
            ("lognormal", d.quantile(1.0 - 1e-9)),
        ],
        Distribution::Discrete(v) => vec![
            (
                "discrete.values",
                v.values.iter().cloned().fold(f64::INFINITY, f64::min),
            ),
            (
                "discrete.values",
                v.values.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            ),
        ],
        Distribution::Fixed(_) => vec![],
    }
}

/// A distribution's own parameters.
fn distribution(c: &mut Check, vp: &str, d: &Distribution) {
    let inverted = |c: &mut Check, path: &str, lo: f64, hi: f64| {
        if lo.is_finite() && hi.is_finite() && lo >= hi {
            c.err(
                path,
                format!(
                    "the bounds are inverted or empty: min = {} ≥ max = {}",
                    number(lo),
                    number(hi)
                ),
                "min < max (use `fixed: VALUE` for a constant)",
            );
        }
    };
    match d {
        Distribution::Uniform(b) => {
            c.finite(&format!("{vp}.uniform.min"), b.min);
            c.finite(&format!("{vp}.uniform.max"), b.max);
            inverted(c, &format!("{vp}.uniform.max"), b.min, b.max);
        }
        Distribution::Normal(n) => {
            c.finite(&format!("{vp}.normal.mean"), n.mean);
            c.positive(&format!("{vp}.normal.sd"), n.sd);
        }
        Distribution::TruncatedNormal(t) => {
            let p = format!("{vp}.truncated_normal");
            c.finite(&format!("{p}.mean"), t.mean);
            c.positive(&format!("{p}.sd"), t.sd);
            c.finite(&format!("{p}.min"), t.min);
            c.finite(&format!("{p}.max"), t.max);
            inverted(c, &format!("{p}.max"), t.min, t.max);
        }
        Distribution::Lognormal(l) => {
            c.finite(&format!("{vp}.lognormal.mu"), l.mu);
            c.positive(&format!("{vp}.lognormal.sigma"), l.sigma);
        }
        Distribution::Triangular(t) => {
            let p = format!("{vp}.triangular");
            c.finite(&format!("{p}.min"), t.min);
            c.finite(&format!("{p}.mode"), t.mode);
            c.finite(&format!("{p}.max"), t.max);
            inverted(c, &format!("{p}.max"), t.min, t.max);
            if t.min.is_finite() && t.max.is_finite() && !(t.min..=t.max).contains(&t.mode) {
                c.err(
                    &format!("{p}.mode"),
                    format!("mode {} is outside [{}, {}]", t.mode, t.min, t.max),
                    "min ≤ mode ≤ max",
                );
            }
        }
        Distribution::Discrete(v) => {
            if v.values.is_empty() {
                c.err(
                    &format!("{vp}.discrete.values"),
                    "no values given".into(),
                    "a list of at least one value",
                );
            }
            for (i, x) in v.values.iter().enumerate() {
                c.finite(&format!("{vp}.discrete.values[{i}]"), *x);
            }
        }
        Distribution::Fixed(x) => c.finite(&format!("{vp}.fixed"), *x),
    }
}

/// The cases' structure: names, overrides, random variables.
pub fn cases(s: &Study) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    if s.cases.is_empty() {
        out.push(
            Diagnostic::new("cases", "the study has no case")
                .expected("at least one case with a name"),
        );
    }
    // each name's first case (one pass, not a search of the cases before each)
    let mut first = std::collections::HashMap::new();
    for (i, case) in s.cases.iter().enumerate() {
        let j = *first.entry(case.name.as_str()).or_insert(i);
        if j != i {
            let m = format!("case name `{}` is already used by cases[{j}]", case.name);
            let d = Diagnostic::new(&format!("cases[{i}].name"), &m);
            out.push(d.expected("a unique name per case"));
        }
        out.extend(case_structure(s, i));
    }
    out
}

/// One case's structure (not its physics, which needs the overrides applied).
pub fn case_structure(s: &Study, ci: usize) -> Vec<Diagnostic> {
    let mut c = Check::new();
    let case = &s.cases[ci];
    let p = format!("cases[{ci}]");
    name(&mut c, &p, &case.name);
    let t = tree::to_tree(&tree::shell(s));
    names(&mut c, s, &p, case, &t);
    overrides(&mut c, &p, case, &t);
    if let Some(k) = s.model.inputs() {
        // an analytic model: the variables are its inputs, in order, with any names
        if case.random.len() != k {
            c.err(
                &format!("{p}.random"),
                format!(
                    "the analytic model takes {k} inputs, {} random variables are declared",
                    case.random.len()
                ),
                &format!("{k} random variables, in the order of the model's inputs"),
            );
        }
        for (name, d) in case.random.iter() {
            distribution(&mut c, &format!("{p}.random.{name}"), d);
        }
    } else {
        let drawn = variables(&mut c, s, &p, case, &t);
        set_and_drawn(&mut c, s, &p, case, &drawn);
    }
    let sampling = case_sampling(s, ci);
    if let Err(m) =
        crate::sampling::Plan::check(sampling.design, case.random.len(), sampling.samples)
    {
        c.err(&format!("{p}.random"), m, "a design the sampler can make");
    }
    c.out
}

/// A case's name: folder-safe, and not the name of one of wearwork's own files.
fn name(c: &mut Check, p: &str, name: &str) {
    if !valid_name(name) {
        c.err(
            &format!("{p}.name"),
            format!("`{name}` cannot be used as a folder name"),
            "letters, digits, `-`, `_` or `.` (not first)",
        );
    }
    if let Some(r) = RESERVED_CASE_NAMES
        .iter()
        .find(|r| r.eq_ignore_ascii_case(name))
    {
        c.err(
            &format!("{p}.name"),
            format!(
                "`{name}` is the name of wearwork's own `{r}` in a run folder: the case's folder would share it"
            ),
            &format!(
                "a case name other than {}",
                RESERVED_CASE_NAMES.join(", ")
            ),
        );
    }
}

/// A case's `set:`: each key an existing value of the study (`t`: its tree), never the
/// cases.
fn overrides(c: &mut Check, p: &str, case: &Case, t: &serde_json::Value) {
    for (k, v) in case.set.iter() {
        let path = case.path_of(k);
        if path.starts_with("cases") {
            c.err(
                &format!("{p}.set.{k}"),
                "a case cannot override the cases".into(),
                "a path into rig, support, supports, friction, drive, time or regimes",
            );
            continue;
        }
        let mut probe = t.clone();
        if let Err(m) = tree::set(&mut probe, &path, v) {
            c.err(
                &format!("{p}.set.{k}"),
                format!("cannot override: {m}"),
                "an existing value's dotted path, e.g. drive.m1",
            );
        }
    }
}

/// A rig case's random variables: each a known name or a numeric study value, each value
/// drawn by one variable, each distribution valid. Returns (name, path) of each.
fn variables(
    c: &mut Check,
    s: &Study,
    p: &str,
    case: &Case,
    t: &serde_json::Value,
) -> Vec<(String, String)> {
    let mut seen: Vec<(String, String)> = Vec::new();
    for (name, d) in case.random.iter() {
        let vp = format!("{p}.random.{name}");
        let path = case.path_of(name);
        let known = VARIABLES.iter().any(|(n, _, _)| *n == name) || case.names.get(name).is_some();
        if path.starts_with("cases") || path.starts_with("name") || path.starts_with("description")
        {
            c.err(
                &vp,
                format!("`{name}` cannot be a random variable"),
                "a numeric study value",
            );
            continue;
        }
        if let Err(m) = tree::is_number_slot(t, &path) {
            // the built-in short names, then the case's own
            let names: Vec<&str> = VARIABLES
                .iter()
                .map(|(n, _, _)| *n)
                .chain(case.names.iter().map(|(n, _)| n.as_str()))
                .collect();
            c.err(
                &vp,
                if known {
                    m
                } else {
                    format!("unknown random variable `{name}`: {m}")
                },
                &format!(
                    "one of {} or the dotted path of a numeric study value",
                    names.join(", ")
                ),
            );
            continue;
        }
        let key = s.canonical_in(case, name);
        if let Some((other, _)) = seen.iter().find(|(_, q)| *q == key) {
            c.err(
                &vp,
                if *name == path {
                    format!("`{path}` is already drawn by random variable `{other}`")
                } else {
                    format!("`{name}` sets `{path}`, already set by random variable `{other}`")
                },
                "each study value drawn by one variable (by its path or by a short name, not both)",
            );
        }
        seen.push((name.clone(), key));
        distribution(c, &vp, d);
    }
    seen
}

/// A value both set and drawn: the draw would silently replace the set value.
/// `drawn`: each random variable's name and canonical path.
fn set_and_drawn(c: &mut Check, s: &Study, p: &str, case: &Case, drawn: &[(String, String)]) {
    for (k, _) in case.set.iter() {
        let path = case.path_of(k);
        let key = s.canonical_in(case, k);
        if let Some((name, _)) = drawn.iter().find(|(_, q)| *q == key) {
            c.err(
                &format!("{p}.set.{k}"),
                format!(
                    "`{path}` is set here and also drawn by random variable `{name}`, which would replace the set value"
                ),
                "a value either set or drawn, not both",
            );
        }
    }
}

/// A case's declared short names (`cases[].names`): each an identifier, none a built-in
/// short name, each naming an existing number of the study, no value under two names.
fn names(c: &mut Check, s: &Study, p: &str, case: &Case, t: &serde_json::Value) {
    let mut seen: Vec<(&str, String)> = Vec::new();
    for (name, target) in case.names.iter() {
        let np = format!("{p}.names.{name}");
        if !is_identifier(name) {
            c.err(
                &np,
                format!("`{name}` is not a short name"),
                "an identifier: a letter, then letters, digits or `_` (at most 32)",
            );
            continue;
        }
        if let Some((_, path, _)) = VARIABLES.iter().find(|(n, _, _)| *n == name) {
            c.err(
                &np,
                format!("`{name}` is a built-in short name (it stands for `{path}`)"),
                &format!(
                    "a name other than {}",
                    VARIABLES
                        .iter()
                        .map(|(n, _, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            );
            continue;
        }
        let path = tree::normalise_path(target);
        if path.starts_with("cases") || path.starts_with("sweeps") {
            c.err(
                &np,
                format!("`{target}` is not a value a case sets"),
                "the dotted path of a numeric study value, e.g. supports.guide.gap",
            );
            continue;
        }
        if let Err(m) = tree::is_number_slot(t, &path) {
            c.err(
                &np,
                format!("`{name}` stands for `{target}`: {m}"),
                "the dotted path of a numeric study value, e.g. supports.guide.gap",
            );
            continue;
        }
        let key = super::schema::canonical_path(s, &path);
        if let Some((other, _)) = seen.iter().find(|(_, q)| *q == key) {
            c.err(
                &np,
                format!("`{target}` is already named `{other}` in this case"),
                "one short name per study value",
            );
        }
        seen.push((name, key));
    }
}

/// A letter, then letters, digits or `_`, at most 32 characters (ASCII).
pub fn is_identifier(name: &str) -> bool {
    let mut b = name.bytes();
    name.len() <= 32
        && b.next().is_some_and(|f| f.is_ascii_alphabetic())
        && b.all(|x| x.is_ascii_alphanumeric() || x == b'_')
}
