//! `wearwork modes`: the modal basis of a study (or of one case), computed here (a beam
//! source runs the finite-element solver), printed as a table or JSON.

use super::AppError;
use super::args::ModesArgs;
use super::error::json_text;
mod fit;

pub use crate::runner::fit::{FitReport, fit_report};
pub use fit::fit_table;

use crate::rig::ModalBasis;
use crate::study::schema::{Basis, MeasuredMode, Study};
use crate::study::{
    Diagnostic, StudyError, build_basis, hybrid_modes, modal_sources, support_shapes,
};
use serde_json::json;
use std::fmt::Write as _;
use std::io::Write;
use std::process::ExitCode;

/// `wearwork modes`: print the modal basis (a table, or JSON with `--json`) to `out`.
pub fn execute(args: &ModesArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let s = super::load(&args.study)?;
    s.validate(&crate::study::Overrides::none())?;
    let study = match &args.case {
        Some(name) => s.case(name, &[])?.study,
        None => s.study.clone(),
    };
    if args.fit {
        let report = fit_report(&study)?;
        let text = if args.json {
            json_text("the fit", &report)?
        } else {
            fit_table(&study, args.case.as_deref(), &report)
        };
        out.write_all(text.as_bytes())?;
        return Ok(ExitCode::SUCCESS);
    }
    let basis = build_basis(&study).map_err(|(p, m)| StudyError::Invalid {
        file: s.file.clone(),
        diagnostics: vec![Diagnostic::new(&p, &m)],
    })?;
    let text = if args.json {
        json(&study, &basis)?
    } else {
        table(&study, args.case.as_deref(), &basis)
    };
    out.write_all(text.as_bytes())?;
    Ok(ExitCode::SUCCESS)
}

/// Each support of a `supports:` study, in its order, with each mode's shape value there
/// (the wear specimen's its `phi_contact`); empty for a one-support study (or when the
/// shapes cannot be computed: then the study is not valid).
pub fn phi_at(study: &Study, basis: &ModalBasis) -> Vec<(String, Vec<f64>)> {
    let Some(spec) = study.specimen_index() else {
        return Vec::new();
    };
    let Ok(shapes) = support_shapes(study) else {
        return Vec::new();
    };
    let mut others = shapes.into_iter();
    study
        .supports
        .iter()
        .enumerate()
        .map(|(i, sp)| {
            let phi = if i == spec {
                basis.modes.iter().map(|m| m.phi_contact).collect()
            } else {
                others.next().unwrap_or_default()
            };
            (sp.name.clone(), phi)
        })
        .collect()
}

/// `modes --json`: one object per mode, with `source` (where each number comes from:
/// measured, computed, tabulated), for a hybrid basis `beam_f_hz`, and for a `supports:`
/// study `phi_at` (the mode's shape at each support by name, `phi_contact` the wear
/// specimen's).
pub fn json(study: &Study, basis: &ModalBasis) -> Result<String, AppError> {
    let sources = modal_sources(study);
    let beam_f = beam_frequencies(study);
    let at = phi_at(study, basis);
    let arr: Vec<_> = basis
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let mut o = json!({"f_hz": m.f_hz, "m_kg": m.m_kg, "k_n_per_m": m.k_n_per_m, "xi": m.xi,
                   "phi_contact": m.phi_contact, "phi_drive": m.phi_drive,
                   "source": sources.get(i)});
            if let Some(f) = beam_f.get(i) {
                o["beam_f_hz"] = json!(f);
            }
            if !at.is_empty() {
                let mut by_name = serde_json::Map::new();
                for (name, phi) in &at {
                    by_name.insert(name.clone(), json!(phi.get(i)));
                }
                o["phi_at"] = serde_json::Value::Object(by_name);
            }
            o
        })
        .collect();
    json_text("the modal basis", &arr)
}

/// The beam model's own frequency of each hybrid mode (empty for another basis, or when
/// the beam cannot be solved: then the basis cannot be built either).
fn beam_frequencies(study: &Study) -> Vec<f64> {
    match hybrid_modes(study) {
        Some(Ok(modes)) => modes.iter().map(|h| h.beam_f_hz).collect(),
        _ => Vec::new(),
    }
}

/// `modes`: the basis as a table, with the measured values of a beam source.
pub fn table(
    study: &crate::study::schema::Study,
    case: Option<&str>,
    basis: &ModalBasis,
) -> String {
    let (source, measured): (&str, &[MeasuredMode]) = match &study.rig.basis {
        Basis::Tabulated(_) => ("tabulated", &[]),
        Basis::Beam(b) => ("beam finite elements", &b.measured),
        Basis::Hybrid(h) => (
            "hybrid (beam shapes, measured f, ξ, and m where given)",
            &h.measured,
        ),
    };
    let sources = modal_sources(study);
    let beam_f = beam_frequencies(study);
    let at = phi_at(study, basis);
    let spec = study.specimen_index();
    let mut o = String::new();
    let _ = writeln!(
        o,
        "modal basis of `{}`{}: {source}, normalisation {}",
        study.name,
        case.map(|c| format!(" case `{c}`")).unwrap_or_default(),
        study.rig.normalisation.as_str()
    );
    let beam = matches!(study.rig.basis, Basis::Beam(_));
    let _ = write!(
        o,
        "{:>4} {:>10} {:>10} {:>12} {:>8} {:>12} {:>12}",
        "mode", "f (Hz)", "m (kg)", "k (N/m)", "ξ (%)", "φ contact", "φ drive"
    );
    // a column per support of a `supports:` study (the wear specimen's is φ contact)
    for (name, _) in &at {
        let _ = write!(o, " {:>12}", format!("φ {name}"));
    }
    if beam && !measured.is_empty() {
        let _ = write!(
            o,
            " {:>14} {:>8} {:>14}",
            "measured f", "Δf (%)", "measured m"
        );
    }
    if !beam_f.is_empty() {
        let _ = write!(o, " {:>10} {:>8}", "beam f", "Δf (%)");
    }
    o.push_str("  source\n");
    for (i, m) in basis.modes.iter().enumerate() {
        let _ = write!(
            o,
            "{:>4} {:>10.2} {:>10.4} {:>12.4e} {:>8.3} {:>12.5} {:>12.5}",
            i + 1,
            m.f_hz,
            m.m_kg,
            m.k_n_per_m,
            100.0 * m.xi,
            m.phi_contact,
            m.phi_drive
        );
        for (_, phi) in &at {
            let _ = write!(o, " {:>12.5}", phi.get(i).copied().unwrap_or(f64::NAN));
        }
        if beam && let Some(me) = measured.get(i) {
            let _ = write!(
                o,
                " {:>14.2} {:>+8.1} {:>14}",
                me.f_hz,
                100.0 * (m.f_hz - me.f_hz) / me.f_hz,
                me.m_kg
                    .map(|x| format!("{x:.4}"))
                    .unwrap_or_else(|| "-".into())
            );
        }
        if let Some(fb) = beam_f.get(i) {
            let _ = write!(o, " {fb:>10.2} {:>+8.1}", 100.0 * (fb - m.f_hz) / m.f_hz);
        }
        let _ = write!(
            o,
            "  {}",
            sources.get(i).map(|s| s.describe()).unwrap_or_default()
        );
        o.push('\n');
    }
    if let (Some(k), false) = (spec, at.is_empty()) {
        let _ = writeln!(
            o,
            "  φ NAME: the mode's shape at support NAME; `{}` is the wear specimen (its φ is φ contact)",
            study.supports[k].name
        );
    }
    if !beam_f.is_empty() {
        o.push_str("  beam f: the beam model's own frequency of the mode, Δf its difference from the measured f; a mode without a measured m takes the beam's modal mass with its shape (docs/MODEL.md §5.4)\n");
    }
    o
}
