//! `wearwork modes`: the modal basis of a study (or of one case), computed here (a beam
//! source runs the finite-element solver), printed as a table or JSON.

use super::AppError;
use super::args::ModesArgs;
use super::error::json_text;
use crate::rig::ModalBasis;
use crate::rig::beam::fit::{self as beamfit, Evaluation, FitResult, Target, Unknown, Weights};
use crate::study::schema::{Basis, BeamFit, MeasuredMode, Study};
use crate::study::{Diagnostic, StudyError, build_basis, hybrid_modes, modal_sources};
use serde::Serialize;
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

/// `modes --json`: one object per mode, with `source` (where each number comes from:
/// measured, computed, tabulated) and, for a hybrid basis, `beam_f_hz`.
pub fn json(study: &Study, basis: &ModalBasis) -> Result<String, AppError> {
    let sources = modal_sources(study);
    let beam_f = beam_frequencies(study);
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
    if !beam_f.is_empty() {
        o.push_str("  beam f: the beam model's own frequency of the mode, Δf its difference from the measured f; a mode without a measured m takes the beam's modal mass with its shape (docs/MODEL.md §5.4)\n");
    }
    o
}

/// What `modes --fit` computes: the study's beam model and the best fit, against the
/// measured table, under each normalisation of the `fit:` block.
#[derive(Debug, Serialize)]
pub struct FitReport {
    /// Key path of the fit block (`rig.basis.hybrid.fit`).
    pub block: String,
    /// The normalisation the study simulates with.
    pub study_normalisation: String,
    /// The study's model as written, one comparison per normalisation.
    pub current: Vec<Evaluation>,
    /// The best fit, one per normalisation.
    pub fits: Vec<FitResult>,
    /// Why each unknown has its bounds (the study's `why`), in the unknowns' order.
    pub why: Vec<String>,
}

/// Runs the fits of a study's `fit:` block (exit 2 if it has none).
pub fn fit_report(study: &Study) -> Result<FitReport, AppError> {
    if !matches!(study.model, crate::study::schema::Model::Rig) {
        return Err(AppError::Unusable(format!(
            "study `{}` computes an analytic model, not the rig: there is no modal basis to fit (`modes --fit` needs a beam or hybrid basis with a `fit:` block)",
            study.name
        )));
    }
    let (block, model, measured, fit): (&str, _, &[MeasuredMode], Option<&BeamFit>) = match &study
        .rig
        .basis
    {
        Basis::Tabulated(_) => {
            return Err(AppError::Unusable(format!(
                "study `{}` has a tabulated basis: there is no beam model to fit (`modes --fit` needs a beam or hybrid basis with a `fit:` block)",
                study.name
            )));
        }
        Basis::Beam(b) => ("rig.basis.beam", &b.model, &b.measured, b.fit.as_ref()),
        Basis::Hybrid(h) => ("rig.basis.hybrid", &h.model, &h.measured, h.fit.as_ref()),
    };
    let Some(fit) = fit else {
        return Err(AppError::Unusable(format!(
            "study `{}` declares no fit: `{block}` has no `fit:` block (its unknowns, their bounds and the normalisations to compare; see docs/STUDY.md)",
            study.name
        )));
    };
    let targets: Vec<Target> = measured
        .iter()
        .map(|m| Target {
            f_hz: m.f_hz,
            m_kg: m.m_kg,
        })
        .collect();
    let unknowns: Vec<Unknown> = fit.unknowns.iter().map(|u| u.to_fit()).collect();
    let weights = Weights {
        f: fit.weights.f,
        m: fit.weights.m,
    };
    let options = beamfit::Options {
        starts: fit.starts,
        ..beamfit::Options::default()
    };
    let fail = |e: beamfit::FitError| {
        AppError::Unusable(format!("`{block}.fit`: the fit cannot be made: {e}"))
    };
    let mut current = Vec::new();
    let mut fits = Vec::new();
    for &n in &fit.normalisations {
        current.push(beamfit::evaluate(model, &targets, n, weights).map_err(fail)?);
        fits.push(beamfit::fit(model, &unknowns, &targets, n, weights, options).map_err(fail)?);
    }
    Ok(FitReport {
        block: format!("{block}.fit"),
        study_normalisation: study.rig.normalisation.as_str().to_string(),
        current,
        fits,
        why: fit.unknowns.iter().map(|u| u.why.clone()).collect(),
    })
}

fn norm_name(n: crate::rig::beam::Normalisation) -> &'static str {
    match n {
        crate::rig::beam::Normalisation::Contact => "contact",
        crate::rig::beam::Normalisation::MaxAbs => "max_abs",
        crate::rig::beam::Normalisation::UnitMass => "unit_mass",
    }
}

fn pct(e: Option<f64>) -> String {
    e.map(|e| format!("{:+.1}", 100.0 * e))
        .unwrap_or_else(|| "-".into())
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map(|x| format!("{x:.digits$}"))
        .unwrap_or_else(|| "-".into())
}

/// Per-mode comparison of several evaluations side by side (one column group each).
fn side_by_side(o: &mut String, evals: &[&Evaluation]) {
    let Some(first) = evals.first() else {
        return;
    };
    let _ = write!(o, "{:>4} {:>9} {:>8}", "mode", "f meas", "m meas");
    for e in evals {
        let _ = write!(
            o,
            " | {:<9} {:>9} {:>7} {:>8} {:>7}",
            norm_name(e.normalisation),
            "f (Hz)",
            "Δf (%)",
            "m (kg)",
            "Δm (%)"
        );
    }
    o.push('\n');
    for (i, r) in first.rows.iter().enumerate() {
        let _ = write!(
            o,
            "{:>4} {:>9.2} {:>8}",
            r.mode,
            r.f_measured,
            opt(r.m_measured, 3)
        );
        for e in evals {
            let x = &e.rows[i];
            let _ = write!(
                o,
                " | {:<9} {:>9.2} {:>7} {:>8.3} {:>7}",
                "",
                x.f_model,
                pct(Some(x.f_error)),
                x.m_model,
                pct(x.m_error)
            );
        }
        o.push('\n');
    }
    let _ = write!(o, "{:>4} {:>9} {:>8}", "RMS", "", "");
    for e in evals {
        let _ = write!(
            o,
            " | {:<9} {:>9} {:>7.1} {:>8} {:>7.1}",
            format!("{:.1} %", 100.0 * e.rms),
            "",
            100.0 * e.rms_f,
            "",
            100.0 * e.rms_m
        );
    }
    o.push('\n');
}

/// `modes --fit`: the comparisons and the fits as text.
pub fn fit_table(study: &Study, case: Option<&str>, r: &FitReport) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "model updating of `{}`{} ({}): the beam model's lowest {} modes against the measured table, by relative error; RMS over frequencies and masses together",
        study.name,
        case.map(|c| format!(" case `{c}`")).unwrap_or_default(),
        r.block,
        r.current.first().map(|e| e.rows.len()).unwrap_or(0)
    );
    let _ = writeln!(
        o,
        "the simulation uses the study's values and rig.normalisation `{}`; the fit is a diagnostic only\n",
        r.study_normalisation
    );
    let _ = writeln!(o, "the study's model as written:");
    side_by_side(&mut o, &r.current.iter().collect::<Vec<_>>());
    let _ = writeln!(o, "\nbest fit under each normalisation:");
    side_by_side(
        &mut o,
        &r.fits.iter().map(|f| &f.evaluation).collect::<Vec<_>>(),
    );
    fit_shapes(&mut o, r);
    fit_unknowns(&mut o, r);
    fit_notes(&mut o, r);
    o
}

/// The fit table's shapes section: φ at the contact and at the drive of each mode, one
/// column pair per normalisation's best fit.
fn fit_shapes(o: &mut String, r: &FitReport) {
    let _ = writeln!(o, "\nshapes of the best fits (φ contact, φ drive):");
    let _ = write!(o, "{:>4}", "mode");
    for f in &r.fits {
        let _ = write!(
            o,
            " | {:<9} {:>10} {:>10}",
            norm_name(f.normalisation),
            "φ contact",
            "φ drive"
        );
    }
    o.push('\n');
    if let Some(first) = r.fits.first() {
        for i in 0..first.evaluation.rows.len() {
            let _ = write!(o, "{:>4}", i + 1);
            for f in &r.fits {
                let x = &f.evaluation.rows[i];
                let _ = write!(
                    o,
                    " | {:<9} {:>10.4} {:>10.4}",
                    "", x.phi_contact, x.phi_drive
                );
            }
            o.push('\n');
        }
    }
}

/// The fit table's unknowns section: each unknown's bounds and study value, then its
/// fitted value under each normalisation (`*min` / `*max` at a bound, `?` undetermined).
fn fit_unknowns(o: &mut String, r: &FitReport) {
    let _ = writeln!(
        o,
        "\nunknowns (the study's value, then the fitted value under each normalisation; * = at a bound):"
    );
    let _ = write!(
        o,
        "{:<36} {:>11} {:>11} {:>11}",
        "path", "min", "max", "study"
    );
    for f in &r.fits {
        let _ = write!(o, " {:>12}", norm_name(f.normalisation));
    }
    o.push('\n');
    if let Some(first) = r.fits.first() {
        for (j, u) in first.unknowns.iter().enumerate() {
            let _ = write!(
                o,
                "{:<36} {:>11.4e} {:>11.4e} {:>11.4e}",
                u.path, u.min, u.max, u.start
            );
            for f in &r.fits {
                let v = &f.unknowns[j];
                let flag = match v.at_bound {
                    Some(beamfit::Bound::Min) => "*min",
                    Some(beamfit::Bound::Max) => "*max",
                    None if v.undetermined => "?",
                    None => "",
                };
                let _ = write!(o, " {:>12}", format!("{:.4e}{flag}", v.value));
            }
            o.push('\n');
        }
    }
}

/// The fit table's closing notes: unknowns at a bound, unknowns the table does not
/// determine, how each normalisation's best fit was reached, and why the bounds are
/// what they are.
fn fit_notes(o: &mut String, r: &FitReport) {
    let at_bound: Vec<String> = r
        .fits
        .iter()
        .flat_map(|f| {
            f.unknowns.iter().filter_map(move |u| {
                u.at_bound.map(|b| {
                    format!(
                        "{} at its {} under {}",
                        u.path,
                        if b == beamfit::Bound::Min {
                            "min"
                        } else {
                            "max"
                        },
                        norm_name(f.normalisation)
                    )
                })
            })
        })
        .collect();
    if !at_bound.is_empty() {
        let _ = writeln!(
            o,
            "at a bound (the table asks for more than the bounds allow): {}",
            at_bound.join("; ")
        );
    }
    let loose: Vec<String> = r
        .fits
        .iter()
        .flat_map(|f| {
            f.unknowns
                .iter()
                .filter(|u| u.undetermined)
                .map(move |u| format!("{} under {}", u.path, norm_name(f.normalisation)))
        })
        .collect();
    if !loose.is_empty() {
        let _ = writeln!(
            o,
            "? not determined by the table (a tenth of its range moves the errors by < {:.1} %; choose it by other means): {}",
            100.0 * beamfit::UNDETERMINED,
            loose.join("; ")
        );
    }
    for f in &r.fits {
        let _ = writeln!(
            o,
            "{}: best of {} starts (start {}{}), reached by {} of them; {} beam solves",
            norm_name(f.normalisation),
            f.starts,
            f.best_start,
            if f.best_start == 0 {
                ", the study's values"
            } else {
                ""
            },
            f.starts_at_best,
            f.solves
        );
    }
    let _ = writeln!(o, "\nwhy these bounds:");
    if let Some(first) = r.fits.first() {
        for (u, why) in first.unknowns.iter().zip(&r.why) {
            let _ = writeln!(o, "  {}: {}", u.path, why);
        }
    }
}
