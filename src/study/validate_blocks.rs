//! The validation of a study's blocks beside its physics (used by [`super::validate`]):
//! the rig's modal basis (tabulated, beam, hybrid), the `reference:` block's labels and
//! published modes, measured modal tables, their masses against the normalisation, and a
//! beam's `fit:` block.

use super::checks::Check;
use super::error::number;
use super::limits::{MAX_MODES, mode_count};
use super::schema::{Basis, BeamBasis, HybridBasis, NormalisationSpec, Study, Tabulated};

/// The rig's modal basis (`rig:`): its modes, model and measured tables.
pub(crate) fn rig(c: &mut Check, s: &Study) {
    let norm = s.rig.normalisation;
    match &s.rig.basis {
        Basis::Tabulated(t) => tabulated(c, s, t, norm),
        Basis::Beam(b) => beam(c, b, norm),
        Basis::Hybrid(h) => hybrid(c, h, norm),
    }
}

/// A tabulated basis: each mode's values, its stiffness against its mass and frequency,
/// the declared normalisation.
fn tabulated(c: &mut Check, s: &Study, t: &Tabulated, norm: NormalisationSpec) {
    if t.modes.is_empty() {
        c.err(
            "rig.basis.tabulated.modes",
            "no modes given".into(),
            "at least one mode",
        );
    }
    c.out.extend(mode_count(s));
    for (i, m) in t.modes.iter().enumerate() {
        let p = format!("rig.basis.tabulated.modes[{i}]");
        c.positive(&format!("{p}.f_hz"), m.f_hz);
        c.positive(&format!("{p}.m_kg"), m.m_kg);
        c.ratio(&format!("{p}.xi"), m.xi);
        c.finite(&format!("{p}.phi_contact"), m.phi_contact);
        c.finite(&format!("{p}.phi_drive"), m.phi_drive);
        if let Some(k) = m.k_n_per_m {
            c.positive(&format!("{p}.k_n_per_m"), k);
            let w = 2.0 * std::f64::consts::PI * m.f_hz;
            let kd = m.m_kg * w * w;
            if k.is_finite() && kd.is_finite() && kd > 0.0 && ((k - kd) / kd).abs() > 0.01 {
                c.err(
                    &format!("{p}.k_n_per_m"),
                    format!(
                        "k = {k:.4e} N/m disagrees with m (2π f)² = {kd:.4e} N/m by {:.1} %",
                        100.0 * (k - kd) / kd
                    ),
                    "k_n_per_m within 1 % of m_kg·(2π·f_hz)², or leave it out to derive it",
                );
            }
        }
        match norm {
            NormalisationSpec::Contact if (m.phi_contact - 1.0).abs() > 1e-9 => c.err(
                &format!("{p}.phi_contact"),
                format!(
                    "is {} but the normalisation is `contact`",
                    number(m.phi_contact)
                ),
                "phi_contact: 1 for every mode (or another rig.normalisation)",
            ),
            NormalisationSpec::UnitMass if (m.m_kg - 1.0).abs() > 1e-9 => c.err(
                &format!("{p}.m_kg"),
                format!("is {} but the normalisation is `unit_mass`", number(m.m_kg)),
                "m_kg: 1 for every mode (or another rig.normalisation)",
            ),
            _ => {}
        }
    }
    if !t.modes.is_empty() && t.modes.iter().all(|m| m.phi_contact == 0.0) {
        c.err(
            "rig.basis.tabulated.modes",
            "no mode moves the contact point (every phi_contact is 0)".into(),
            "at least one non-zero phi_contact",
        );
    }
}

/// A beam basis: the model, the modes kept, their damping, the measured table and fit.
fn beam(c: &mut Check, b: &BeamBasis, norm: NormalisationSpec) {
    let p = "rig.basis.beam";
    if let Err(e) = b.model.validate() {
        c.err(&format!("{p}.model"), e.to_string(), "a valid beam model");
    }
    if b.n_modes == 0 || b.n_modes > MAX_MODES {
        c.err(
            &format!("{p}.n_modes"),
            format!("must be 1 to {MAX_MODES}, got {}", b.n_modes),
            &format!("1 to {MAX_MODES} modes"),
        );
    }
    if b.xi.is_empty() {
        c.err(
            &format!("{p}.xi"),
            "no damping ratio given".into(),
            "a list of at least one damping ratio",
        );
    }
    for (i, x) in b.xi.iter().enumerate() {
        c.ratio(&format!("{p}.xi[{i}]"), *x);
    }
    measured(c, &format!("{p}.measured"), &b.measured, false);
    masses_match_normalisation(c, p, &b.measured, norm);
    if let Some(f) = &b.fit {
        fit(c, p, &b.model, &b.measured, f);
    }
}

/// A hybrid basis: the model, the measured modes and the normalisation of their masses.
fn hybrid(c: &mut Check, h: &HybridBasis, norm: NormalisationSpec) {
    let p = "rig.basis.hybrid";
    if let Err(e) = h.model.validate() {
        c.err(&format!("{p}.model"), e.to_string(), "a valid beam model");
    }
    if h.measured.is_empty() || h.measured.len() > MAX_MODES {
        c.err(
            &format!("{p}.measured"),
            format!("{} measured modes given", h.measured.len()),
            &format!("1 to {MAX_MODES} measured modes"),
        );
    }
    measured(c, &format!("{p}.measured"), &h.measured, true);
    if norm == NormalisationSpec::AsGiven {
        c.err(
            "rig.normalisation",
            "is `as_given`, but a hybrid basis scales the beam's shapes to go with its measured masses, so it must say how".into(),
            "contact, max_abs or unit_mass: the normalisation the measured masses are in",
        );
    }
    masses_match_normalisation(c, p, &h.measured, norm);
    if let Some(f) = &h.fit {
        fit(c, p, &h.model, &h.measured, f);
    }
}

/// A label the report prints (a source, a table or figure name): some text, on one line.
pub(crate) fn label(c: &mut Check, path: &str, text: &str, example: &str) {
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
pub(crate) fn reference(c: &mut Check, r: &super::schema::Reference) {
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
pub(crate) fn masses_match_normalisation(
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
pub(crate) fn fit(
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

/// The measured modes of a beam or hybrid basis: f > 0, m > 0 where given (a hybrid
/// basis takes the beam's mass where not), ξ a ratio (required when `need_xi`: hybrid).
pub(crate) fn measured(
    c: &mut Check,
    p: &str,
    list: &[super::schema::MeasuredMode],
    need_xi: bool,
) {
    for (i, m) in list.iter().enumerate() {
        c.positive(&format!("{p}[{i}].f_hz"), m.f_hz);
        // no m_kg: a hybrid basis takes the beam model's modal mass (crate::rig::hybrid)
        if let Some(x) = m.m_kg {
            c.positive(&format!("{p}[{i}].m_kg"), x);
        }
        match m.xi {
            Some(x) => c.ratio(&format!("{p}[{i}].xi"), x),
            None if need_xi => c.err(
                &format!("{p}[{i}]"),
                "no xi given".into(),
                "xi: the measured damping ratio",
            ),
            None => {}
        }
    }
}
