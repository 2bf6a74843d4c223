//! The `calibration:` block of a study: the values it does not know (rig unknowns), each
//! with the plausible range it may take and why, for `wearwork calibrate`.
//!
//! ```yaml
//! calibration:
//!   samples: 100            # per case and variant
//!   unknowns:
//!     - path: drive.r
//!       what: gyration radius r of the eccentric masses
//!       unit: mm
//!       scale: 1000         # shown value = value × scale
//!       values: [0.010, 0.015, 0.020, 0.030, 0.040]
//!       bounds: 10 to 40 mm
//!       why: the masses turn inside the generator body, 110 mm across
//! ```
//!
//! `wearwork calibrate` runs the study as written (the baseline) and, one unknown at a time,
//! the study with that unknown set to each listed value (everything else as written, the
//! same seed: common random numbers), and shows every expectation against every value.
//!
//! A `joint:` block adds a joint design: its unknowns are drawn together (a seeded Sobol
//! design of `points` points over the unknowns: a continuous unknown between `min` and
//! `max`, a discrete one among its `values`), each point runs at every seed of `seeds`
//! (the same seeds at every point: common random numbers), and the point that reproduces
//! the most expectations is chosen (ties: the fewest departures from the values the paper
//! states, `paper:`; then the closest to the study as written).
//!
//! ```yaml
//! calibration:
//!   samples: 100
//!   unknowns: [...]            # one at a time, as above
//!   joint:
//!     points: 32
//!     seed: 7                  # of the Sobol design of the points
//!     seeds: [1, 2]            # sampling seeds each point runs at
//!     unknowns:
//!       - {path: drive.r, min: 0.020, max: 0.040, unit: mm, scale: 1000, why: ...}
//!       - {path: support.cc, min: 0.0, max: 1000.0, paper: 0.0, why: ...}
//!       - {path: friction.model, values: [stick_slip, regularized], paper: stick_slip, why: ...}
//! ```

pub use super::schema::calibration::{
    Calibration, Joint, JointUnknown, MAX_POINTS, MAX_SEEDS, MAX_VARIANTS, Unknown,
};

use super::error::Diagnostic;
use super::schema::{Scalar, Study};

/// Check the `calibration:` block (sample count, variant count, paths, values, scale);
/// empty when there is no block or nothing is wrong.
pub fn validate(s: &Study) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let Some(c) = &s.calibration else {
        return out;
    };
    if c.samples < 8 || c.samples > 100_000 {
        out.push(
            Diagnostic::new(
                "calibration.samples",
                &format!("{} samples per variant", c.samples),
            )
            .expected("8 to 100000"),
        );
    }
    if c.unknowns.is_empty() {
        out.push(
            Diagnostic::new("calibration.unknowns", "no unknown listed")
                .expected("a list of {path, what, values, bounds, why}"),
        );
    }
    let total: usize = c.unknowns.iter().map(|u| u.values.len()).sum();
    if total > MAX_VARIANTS {
        out.push(
            Diagnostic::new("calibration.unknowns", &format!("{total} variants in all"))
                .expected(&format!("at most {MAX_VARIANTS}")),
        );
    }
    let tree = super::tree::to_tree(s);
    // an analytic model reads none of the rig sections: an unknown there would change
    // nothing that is computed
    if !matches!(s.model, super::schema::Model::Rig) {
        let paths = c
            .unknowns
            .iter()
            .enumerate()
            .map(|(i, u)| (format!("calibration.unknowns[{i}].path"), &u.path))
            .chain(c.joint.iter().flat_map(|j| {
                j.unknowns
                    .iter()
                    .enumerate()
                    .map(|(i, u)| (format!("calibration.joint.unknowns[{i}].path"), &u.path))
            }));
        for (key, path) in paths {
            let head = path.split(['.', '[']).next().unwrap_or("");
            if super::schema::RIG_SECTIONS.contains(&head) {
                out.push(
                    Diagnostic::new(
                        &key,
                        &format!("`{path}`: the study's analytic model does not read `{head}`"),
                    )
                    .expected("a value the model reads, e.g. model.sobol_g.a[0]"),
                );
            }
        }
    }
    if let Some(j) = &c.joint {
        validate_joint(j, &tree, &mut out);
    }
    for (i, u) in c.unknowns.iter().enumerate() {
        let p = format!("calibration.unknowns[{i}]");
        let path = super::tree::normalise_path(&u.path);
        let mut bad_path = false;
        for (k, v) in u.values.iter().enumerate() {
            let mut probe = tree.clone();
            if let Err(m) = super::tree::set(&mut probe, &path, v) {
                let (where_, what) = if super::tree::get(&tree, &path).is_none() {
                    if bad_path {
                        continue;
                    }
                    bad_path = true;
                    (
                        format!("{p}.path"),
                        "a dotted path of a value the study sets, e.g. drive.r",
                    )
                } else {
                    (
                        format!("{p}.values[{k}]"),
                        "a value of the kind the study holds there",
                    )
                };
                out.push(Diagnostic::new(&where_, &m).expected(what));
            }
        }
        if u.values.is_empty() {
            out.push(
                Diagnostic::new(&format!("{p}.values"), "no value listed")
                    .expected("a list of values to try"),
            );
        }
        if !(u.scale.is_finite() && u.scale > 0.0) {
            out.push(
                Diagnostic::new(&format!("{p}.scale"), &format!("got {}", u.scale))
                    .expected("a finite number > 0"),
            );
        }
        for (k, v) in u.values.iter().enumerate() {
            if let Scalar::Number(x) = v
                && !x.is_finite()
            {
                out.push(
                    Diagnostic::new(&format!("{p}.values[{k}]"), &format!("got {x}"))
                        .expected("a finite number"),
                );
            }
        }
    }
    out
}

/// Whether `v` can be written at `path` of the study tree: None when it can, else the
/// diagnostic's (key, message, expected) with the key `{p}.path` when the path is not a
/// value of the study, `{p}.{at}` otherwise.
fn probe(
    tree: &serde_json::Value,
    path: &str,
    v: &Scalar,
    p: &str,
    at: &str,
) -> Option<(String, String, &'static str)> {
    let mut t = tree.clone();
    let m = match super::tree::set(&mut t, path, v) {
        // the value must also be one the study can hold there (an enum's word)
        Ok(()) => super::tree::from_tree(&t).err().map(|(_, m)| m)?,
        Err(m) => m,
    };
    Some(if super::tree::get(tree, path).is_none() {
        (
            format!("{p}.path"),
            m,
            "a dotted path of a value the study sets, e.g. drive.r",
        )
    } else {
        (
            format!("{p}.{at}"),
            m,
            "a value of the kind the study holds there",
        )
    })
}

fn validate_joint(j: &Joint, tree: &serde_json::Value, out: &mut Vec<Diagnostic>) {
    joint_counts(j, out);
    for (i, u) in j.unknowns.iter().enumerate() {
        joint_unknown(j, i, u, tree, out);
    }
}

/// A diagnostic at `k`: what is wrong, what was expected.
fn diag(k: &str, m: &str, e: &str) -> Diagnostic {
    Diagnostic::new(k, m).expected(e)
}

/// The joint design's counts: points, samples, seeds (each once), unknowns.
fn joint_counts(j: &Joint, out: &mut Vec<Diagnostic>) {
    let d = diag;
    if j.points < 2 || j.points > MAX_POINTS {
        out.push(d(
            "calibration.joint.points",
            &format!("{} points", j.points),
            &format!("2 to {MAX_POINTS}"),
        ));
    }
    if let Some(n) = j.samples
        && !(8..=100_000).contains(&n)
    {
        out.push(d(
            "calibration.joint.samples",
            &format!("{n} samples per case and point"),
            "8 to 100000",
        ));
    }
    if j.seeds.len() < 2 || j.seeds.len() > MAX_SEEDS {
        out.push(d(
            "calibration.joint.seeds",
            &format!("{} seed(s)", j.seeds.len()),
            &format!("a list of 2 to {MAX_SEEDS} different seeds, e.g. [1, 2]"),
        ));
    }
    for (k, s) in j.seeds.iter().enumerate() {
        if j.seeds[..k].contains(s) {
            out.push(d(
                &format!("calibration.joint.seeds[{k}]"),
                &format!("seed {s} is listed twice"),
                "different seeds",
            ));
        }
    }
    if j.unknowns.is_empty() {
        out.push(d(
            "calibration.joint.unknowns",
            "no unknown listed",
            "a list of {path, min, max, why} or {path, values, why}",
        ));
    }
    if j.unknowns.len() > crate::sampling::SOBOL_MAX_DIMS {
        out.push(d(
            "calibration.joint.unknowns",
            &format!("{} unknowns", j.unknowns.len()),
            &format!("at most {}", crate::sampling::SOBOL_MAX_DIMS),
        ));
    }
}

/// One unknown of the joint design (`i`-th): its path once and not the seed, its scale,
/// its range or values, and each value it takes set in the study.
fn joint_unknown(
    j: &Joint,
    i: usize,
    u: &JointUnknown,
    tree: &serde_json::Value,
    out: &mut Vec<Diagnostic>,
) {
    let d = diag;
    let p = format!("calibration.joint.unknowns[{i}]");
    let path = super::tree::normalise_path(&u.path);
    if j.unknowns[..i]
        .iter()
        .any(|o| super::tree::normalise_path(&o.path) == path)
    {
        out.push(d(
            &format!("{p}.path"),
            &format!("`{}` is listed twice", u.path),
            "each unknown once",
        ));
    }
    if path == "sampling.seed" {
        out.push(d(
            &format!("{p}.path"),
            "the sampling seed is set by `calibration.joint.seeds`",
            "a value of the rig or of the model",
        ));
    }
    if !(u.scale.is_finite() && u.scale > 0.0) {
        out.push(d(
            &format!("{p}.scale"),
            &format!("got {}", u.scale),
            "a finite number > 0",
        ));
    }
    let Some(tried) = joint_values(&p, u, out) else {
        return;
    };
    for (v, at) in &tried {
        if let Some((k, m, e)) = probe(tree, &path, v, &p, at) {
            let bad_path = k.ends_with(".path");
            out.push(d(&k, &m, e));
            if bad_path {
                break;
            }
        }
    }
}

/// The values a joint unknown takes (its range's ends, or its values), with the key each
/// is at; None when its shape is wrong (the problem said).
fn joint_values(
    p: &str,
    u: &JointUnknown,
    out: &mut Vec<Diagnostic>,
) -> Option<Vec<(Scalar, String)>> {
    let d = diag;
    let mut tried: Vec<(Scalar, String)> = Vec::new();
    match (u.min, u.max, &u.values) {
        (None, None, None) => {
            out.push(d(
                p,
                "neither `min` and `max` nor `values`",
                "a continuous unknown {path, min, max, why} or a discrete one {path, values, why}",
            ));
            return None;
        }
        (Some(_), _, Some(_)) | (_, Some(_), Some(_)) => {
            out.push(d(
                &format!("{p}.values"),
                "both a range (`min`, `max`) and `values`",
                "one of them: a range for a continuous unknown, values for a discrete one",
            ));
            return None;
        }
        (Some(_), None, None) | (None, Some(_), None) => {
            let missing = if u.min.is_none() { "min" } else { "max" };
            out.push(d(
                p,
                &format!("`{missing}` is missing"),
                "both `min` and `max` of a continuous unknown",
            ));
            return None;
        }
        (Some(a), Some(b), None) => {
            if !(a.is_finite() && b.is_finite()) {
                out.push(d(
                    &format!("{p}.{}", if a.is_finite() { "max" } else { "min" }),
                    "not a finite number",
                    "finite bounds",
                ));
                return None;
            }
            if a >= b {
                out.push(d(
                    &format!("{p}.max"),
                    &format!("max {b} is not above min {a}"),
                    "min < max",
                ));
                return None;
            }
            tried.push((Scalar::Number(a), "min".into()));
            tried.push((Scalar::Number(b), "max".into()));
            if let Some(t) = u.tolerance
                && !(t.is_finite() && t >= 0.0)
            {
                out.push(d(
                    &format!("{p}.tolerance"),
                    &format!("got {t}"),
                    "a finite number ≥ 0",
                ));
            }
            match &u.paper {
                None => {}
                Some(Scalar::Number(x)) if x.is_finite() && (a..=b).contains(x) => {}
                Some(other) => out.push(d(
                    &format!("{p}.paper"),
                    &format!("got {other}"),
                    &format!("a number from {a} to {b}"),
                )),
            }
        }
        (None, None, Some(vs)) => {
            if vs.len() < 2 {
                out.push(d(
                    &format!("{p}.values"),
                    &format!("{} value(s)", vs.len()),
                    "at least 2 values to choose from",
                ));
            }
            for (k, v) in vs.iter().enumerate() {
                if let Scalar::Number(x) = v
                    && !x.is_finite()
                {
                    out.push(d(
                        &format!("{p}.values[{k}]"),
                        &format!("got {x}"),
                        "a finite number",
                    ));
                }
                if vs[..k].contains(v) {
                    out.push(d(
                        &format!("{p}.values[{k}]"),
                        &format!("{v} is listed twice"),
                        "different values",
                    ));
                }
                tried.push((v.clone(), format!("values[{k}]")));
            }
            if u.tolerance.is_some() {
                out.push(d(
                    &format!("{p}.tolerance"),
                    "a tolerance on a discrete unknown",
                    "a tolerance only with `min` and `max`",
                ));
            }
            if let Some(pv) = &u.paper
                && !vs.contains(pv)
            {
                out.push(d(
                    &format!("{p}.paper"),
                    &format!("{pv} is not one of the values"),
                    "one of `values`",
                ));
            }
        }
    }
    Some(tried)
}
