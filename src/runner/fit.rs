//! `wearwork modes --fit`'s computation: the fits a study's `fit:` block declares (its
//! beam model fitted to the measured modal table under each normalisation, by
//! [`crate::rig::beam::fit`]), beside the model as written. The app prints them.

use crate::rig::beam::fit::{self as beamfit, Evaluation, FitResult, Target, Unknown, Weights};
use crate::runner::RunError;
use crate::study::schema::{Basis, BeamFit, MeasuredMode, Study};
use serde::Serialize;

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
pub fn fit_report(study: &Study) -> Result<FitReport, RunError> {
    if !matches!(study.model, crate::study::schema::Model::Rig) {
        return Err(RunError::Unusable(format!(
            "study `{}` computes an analytic model, not the rig: there is no modal basis to fit (`modes --fit` needs a beam or hybrid basis with a `fit:` block)",
            study.name
        )));
    }
    let (block, model, measured, fit): (&str, _, &[MeasuredMode], Option<&BeamFit>) = match &study
        .rig
        .basis
    {
        Basis::Tabulated(_) => {
            return Err(RunError::Unusable(format!(
                "study `{}` has a tabulated basis: there is no beam model to fit (`modes --fit` needs a beam or hybrid basis with a `fit:` block)",
                study.name
            )));
        }
        Basis::Beam(b) => ("rig.basis.beam", &b.model, &b.measured, b.fit.as_ref()),
        Basis::Hybrid(h) => ("rig.basis.hybrid", &h.model, &h.measured, h.fit.as_ref()),
    };
    let Some(fit) = fit else {
        return Err(RunError::Unusable(format!(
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
        RunError::Unusable(format!("`{block}.fit`: the fit cannot be made: {e}"))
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
