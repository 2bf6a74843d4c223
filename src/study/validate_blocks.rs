//! The validation of a study's blocks beside its physics (split from [`super::validate`]):
//! the `reference:` block's labels and published modes, measured modal tables, their
//! masses against the normalisation, and a beam's `fit:` block.

use super::error::number;
use super::schema::NormalisationSpec;
use super::validate::Check;

/// A label the report prints (a source, a table or figure name): some text, on one line.
pub(super) fn label(c: &mut Check, path: &str, text: &str, example: &str) {
    if text.trim().is_empty() {
        c.err(path, "is empty".into(), example);
    } else if text.chars().any(char::is_control) {
        c.err(
            path,
            "contains a line break or another control character".into(),
            example,
        );
    } else if text.chars().count() > 200 {
        c.err(
            path,
            format!("is {} characters long", text.chars().count()),
            "at most 200 characters",
        );
    }
}

/// The `reference:` block: labels that can be printed, published modes that are numbers.
pub(super) fn reference(c: &mut Check, r: &super::schema::Reference) {
    label(
        c,
        "reference.source",
        &r.source,
        "the source as cited, e.g. \"Delaune, de Langre & Phalippou (2000)\"",
    );
    if let Some(t) = &r.modal_table {
        let p = "reference.modal_table";
        label(
            c,
            &format!("{p}.name"),
            &t.name,
            "the table's name, e.g. \"Table 1\"",
        );
        if !t.caption.is_empty() {
            label(
                c,
                &format!("{p}.caption"),
                &t.caption,
                "what the table gives, on one line",
            );
        }
        if t.modes.is_empty() || t.modes.len() > 64 {
            c.err(
                &format!("{p}.modes"),
                format!("{} modes given", t.modes.len()),
                "1 to 64 published modes",
            );
        }
        for (i, m) in t.modes.iter().enumerate() {
            let q = format!("{p}.modes[{i}]");
            c.positive(&format!("{q}.f_hz"), m.f_hz);
            c.positive(&format!("{q}.m_kg"), m.m_kg);
            if let Some(k) = m.k_n_per_m {
                c.positive(&format!("{q}.k_n_per_m"), k);
            }
            c.ratio(&format!("{q}.xi"), m.xi);
        }
    }
    if let Some(t) = &r.variables_table {
        label(
            c,
            "reference.variables_table",
            t,
            "the table's name, e.g. \"Table 2\"",
        );
    }
    for (k, v) in r.figures.labels() {
        label(
            c,
            &format!("reference.figures.{k}"),
            v,
            "the figure's name, e.g. \"Fig. 10\"",
        );
    }
    if let Some(t) = &r.sample_count {
        label(
            c,
            "reference.sample_count",
            t,
            "what the source says of the sample count, on one line",
        );
    }
}

/// Measured masses that cannot be in the declared normalisation: under `unit_mass` every
/// modal mass is 1 kg by definition, so a measured table with other masses is in another one.
pub(super) fn masses_match_normalisation(
    c: &mut Check,
    p: &str,
    list: &[super::schema::MeasuredMode],
    norm: NormalisationSpec,
) {
    if norm != NormalisationSpec::UnitMass {
        return;
    }
    if let Some((i, m)) = list
        .iter()
        .enumerate()
        .find_map(|(i, m)| m.m_kg.filter(|x| (x - 1.0).abs() > 1e-9).map(|x| (i, x)))
    {
        c.err(
            &format!("{p}.measured[{i}].m_kg"),
            format!(
                "is {} kg but rig.normalisation is `unit_mass`, under which every modal mass is 1 kg: these masses are in another normalisation",
                number(m)
            ),
            "the normalisation the measured masses are in (contact or max_abs), or m_kg: 1",
        );
    }
}

/// The `fit:` block of a beam or hybrid basis.
pub(super) fn fit(
    c: &mut Check,
    p: &str,
    model: &crate::rig::beam::BeamSpec,
    list: &[super::schema::MeasuredMode],
    f: &super::schema::BeamFit,
) {
    use crate::rig::beam::Normalisation;
    use crate::rig::beam::fit::{FitError, Unknown, check_unknowns};
    let q = format!("{p}.fit");
    if list.is_empty() {
        c.err(
            &format!("{p}.measured"),
            "a fit needs measured modes to fit to".into(),
            "the measured table (f_hz and m_kg per mode)",
        );
    }
    if f.normalisations.is_empty() {
        c.err(
            &format!("{q}.normalisations"),
            "no normalisation given".into(),
            "a list such as [contact, max_abs]",
        );
    }
    for (i, n) in f.normalisations.iter().enumerate() {
        if f.normalisations[..i].contains(n) {
            c.err(
                &format!("{q}.normalisations[{i}]"),
                "is given twice".into(),
                "each normalisation once",
            );
        }
        if *n == Normalisation::UnitMass
            && let Some(j) = list
                .iter()
                .position(|m| m.m_kg.is_some_and(|x| (x - 1.0).abs() > 1e-9))
        {
            c.err(
                &format!("{q}.normalisations[{i}]"),
                format!(
                    "is `unit_mass`, under which every modal mass is 1 kg, but measured[{j}].m_kg is not 1 kg: the comparison means nothing"
                ),
                "contact or max_abs",
            );
        }
    }
    if f.unknowns.is_empty() {
        c.err(
            &format!("{q}.unknowns"),
            "no unknown given".into(),
            "at least one {path, min, max, why}",
        );
    }
    if !(1..=256).contains(&f.starts) {
        c.err(
            &format!("{q}.starts"),
            format!("must be 1 to 256, got {}", f.starts),
            "a number of starts such as 16",
        );
    }
    c.non_negative(&format!("{q}.weights.f"), f.weights.f);
    c.non_negative(&format!("{q}.weights.m"), f.weights.m);
    if f.weights.f == 0.0 && f.weights.m == 0.0 {
        c.err(
            &format!("{q}.weights"),
            "both weights are 0: nothing would be fitted".into(),
            "a positive weight for f or m",
        );
    }
    for (i, u) in f.unknowns.iter().enumerate() {
        if f.unknowns[..i].iter().any(|v| v.path == u.path) {
            c.err(
                &format!("{q}.unknowns[{i}].path"),
                format!("`{}` is given twice", u.path),
                "each unknown once",
            );
        }
        if u.why.trim().is_empty() {
            c.err(
                &format!("{q}.unknowns[{i}].why"),
                "is empty".into(),
                "why these bounds: what is known of the number",
            );
        }
    }
    let unknowns: Vec<Unknown> = f.unknowns.iter().map(|u| u.to_fit()).collect();
    if model.validate().is_ok()
        && let Err((i, e)) = check_unknowns(model, &unknowns)
    {
        let key = match &e {
            FitError::BadBounds { min, .. } if !min.is_finite() => "min",
            FitError::BadBounds { .. } => "max",
            FitError::BadPath { reason, .. } if reason.contains("at the bound") => {
                if reason.contains(&format!("bound {}:", unknowns[i].min)) {
                    "min"
                } else {
                    "max"
                }
            }
            _ => "path",
        };
        c.err(
            &format!("{q}.unknowns[{i}].{key}"),
            e.to_string(),
            "a number of the beam model (`bodies.0.mass`, `root_k_rot`, `contact_at`, `segments.0.added_mass_per_length`, ...) with finite bounds min < max inside the model's domain",
        );
    }
}

pub(super) fn measured(
    c: &mut Check,
    p: &str,
    list: &[super::schema::MeasuredMode],
    need_all: bool,
) {
    for (i, m) in list.iter().enumerate() {
        c.positive(&format!("{p}[{i}].f_hz"), m.f_hz);
        match m.m_kg {
            Some(x) => c.positive(&format!("{p}[{i}].m_kg"), x),
            None if need_all => c.err(
                &format!("{p}[{i}]"),
                "no m_kg given".into(),
                "m_kg: the measured modal mass (kg)",
            ),
            None => {}
        }
        match m.xi {
            Some(x) => c.ratio(&format!("{p}[{i}].xi"), x),
            None if need_all => c.err(
                &format!("{p}[{i}]"),
                "no xi given".into(),
                "xi: the measured damping ratio",
            ),
            None => {}
        }
    }
}
