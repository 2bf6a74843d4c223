//! The study file schema (YAML). Every struct denies unknown fields; enums are
//! externally tagged (`{tabulated: {...}}`), which keeps serde_yaml's line numbers.
//!
//! Units: SI everywhere (m, kg, s, N, Pa) except where the key says otherwise
//! (`f_hz` in hertz, `beta_deg` in degrees). Damping ratios `xi` are fractions (0.0037, not 0.37 %).

//!
//! One file per block's types (`rig`, `support`, `friction`, `drive`, `time`, `sampling`,
//! `model`, `report`, `reference`, `assumption`, `case`, `wear`, `sweep`, `drift`,
//! `plausibility`, `calibration`, `signoff`), the values they share (`values`) and the
//! random variables' names (`variables`); [`Study`] composes them here. Each block's
//! checks are in the study module of the same name (they read the schema only).

pub mod assumption;
pub mod calibration;
pub mod case;
pub mod drift;
pub mod drive;
pub mod drive_random;
pub mod friction;
pub mod model;
pub mod plausibility;
pub mod reference;
pub mod report;
pub mod rig;
pub mod sampling;
pub mod signoff;
pub mod support;
pub mod sweep;
pub mod time;
pub mod values;
pub mod variables;
pub mod wear;

pub use assumption::Assumption;
pub use case::{Case, Measured};
pub use drive::{
    Component, Drive, Eccentric, Form as DriveForm, Harmonic, MeasuredDrive, Overtone,
};
pub use friction::{DEFAULT_K_T, Friction};
pub use model::{DriftCheckSpec, IshigamiSpec, Model, SobolGSpec};
pub use plausibility::Plausibility;
pub use reference::{Reference, ReferenceFigures, ReferenceModalTable, ReferenceMode};
pub use report::ReportSettings;
pub use rig::{
    Basis, BeamBasis, BeamFit, FitUnknown, FitWeights, HybridBasis, MeasuredMode,
    NormalisationSpec, Rig, Tabulated, TabulatedMode,
};
pub use sampling::Sampling;
pub use support::{MAX_SUPPORTS, NamedSupport, ShapeKind, Support};
pub use sweep::{Point, Sweep};
pub use time::{DtAuto, DtChosen, DtRung, DtRungCase, Time};
pub use values::{OrderedMap, Scalar};
pub use variables::{VARIABLES, normalise_path, variable_path};
pub use wear::Wear;

// The schema composes the lower layers' types (each owned where it is used).
use crate::analysis::expect::Expectation;
use crate::dynamics::Regimes;
use serde::{Deserialize, Serialize};

/// A whole study: the rig, the fixed parameters, and the cases to run.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Study {
    /// Short name; used as the output folder name (`reports/<name>/`).
    pub name: String,
    /// Free text (Markdown) describing the purpose of the study.
    #[serde(default)]
    pub description: String,
    /// The rig: its modal basis and shape normalisation (`rig:`). This and the four
    /// sections below are required for the rig (the loader says which is missing); a study
    /// of an analytic `model` may leave them out (they are not read).
    #[serde(default = "unused::rig")]
    pub rig: Rig,
    /// The one support: shape, impact stiffness, damping, gap and offset (`support:`);
    /// a rig study writes it or `supports:` (the loader says when it has neither). Read it
    /// through [`Study::specimen`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub support: Option<Support>,
    /// Several supports along the tube (`supports:`, instead of `support:`), in the
    /// study's order; one is the wear specimen ([`Study::specimen_index`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub supports: Vec<NamedSupport>,
    /// The friction law and its coefficients (`friction:`).
    #[serde(default = "unused::friction")]
    pub friction: Friction,
    /// The drive (`drive:`): the eccentric-mass generator or a prescribed harmonic force
    /// ([`Drive::form`]).
    #[serde(default = "unused::drive")]
    pub drive: Drive,
    /// Time step, duration and averaging window (`time:`).
    #[serde(default = "unused::time")]
    pub time: Time,
    /// Regime classification thresholds (`regimes:`); defaults as in [`Regimes`].
    #[serde(default)]
    pub regimes: Regimes,
    /// Design, sample count and seed.
    #[serde(default)]
    pub sampling: Sampling,
    /// Statistics settings: KDE, modes, bootstrap, verdict rules.
    #[serde(default)]
    pub analysis: crate::analysis::AnalysisSettings,
    /// Report settings.
    #[serde(default)]
    pub report: ReportSettings,
    /// What a sample computes: the rig (default), or an analytic test function that
    /// validates designs, indices and report end to end against known Sobol indices.
    #[serde(default)]
    pub model: Model,
    /// Assumptions the source does not settle, shown in the report.
    #[serde(default)]
    pub assumptions: Vec<Assumption>,
    /// Published values the study compares itself with (`reference:`): a source's modal
    /// table, shown beside the study's modal basis, and the numbers of the source's tables
    /// and figures that the report's tables and figures correspond to. Without it the
    /// report cites no source.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<Reference>,
    /// Named cases; each may override any value (`set`) and declares its random variables.
    pub cases: Vec<Case>,
    /// Published results to reproduce, each a measure of a case and an acceptance band
    /// ([`crate::study::expect`]); `wearwork regress` prints the scorecard.
    #[serde(default)]
    pub expect: Vec<Expectation>,
    /// Wear forecast: wear coefficient k and planned test duration ([`crate::study::planning`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wear: Option<Wear>,
    /// Sweeps over excitation settings: one Monte-Carlo study per grid point.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sweeps: Vec<Sweep>,
    /// Wear drift over the planned test: stages whose gaps widen with each sample's wear
    /// ([`crate::study::drift`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drift: Option<drift::Drift>,
    /// Plausibility warnings the study silences by name ([`crate::study::plausible`]).
    #[serde(default, skip_serializing_if = "Plausibility::is_empty")]
    pub plausibility: Plausibility,
    /// The study's unknowns and their plausible ranges, for `wearwork calibrate`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibration: Option<calibration::Calibration>,
    /// The study as a controlled document: document number, revision, the roles that
    /// sign it and its revision history ([`crate::study::signoff`]); the report opens with a
    /// title page, and `wearwork sign` records signatures of its roles.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub signoff: Option<signoff::Signoff>,
}

impl Study {
    /// The path a name given on the command line (`--set NAME=VALUE`) stands for: a short
    /// name declared by the cases (`cases[].names`; validation refuses one the cases
    /// declare for different values), else a built-in short name or a dotted path.
    pub fn set_path(&self, name: &str) -> String {
        match self.cases.iter().find(|c| c.names.get(name).is_some()) {
            Some(c) => c.path_of(name),
            None => variable_path(name),
        }
    }

    /// [`canonical_path`] of a name in case `case` (its own short names first).
    pub fn canonical_in(&self, case: &Case, name: &str) -> String {
        canonical_path(self, &case.path_of(name))
    }

    /// The index in `supports:` of the wear specimen: the one marked `wear_specimen: true`
    /// (the first of them, if several: validation refuses that), else the first; None for
    /// a one-support study.
    pub fn specimen_index(&self) -> Option<usize> {
        if self.supports.is_empty() {
            return None;
        }
        Some(
            self.supports
                .iter()
                .position(|s| s.wear_specimen == Some(true))
                .unwrap_or(0),
        )
    }

    /// The wear specimen's contact values: `support:`, or the wear specimen of
    /// `supports:` (a study of an analytic model that writes neither: the stand-in).
    pub fn specimen(&self) -> Support {
        match (&self.support, self.specimen_index()) {
            (Some(s), _) => s.clone(),
            (None, Some(i)) => self.supports[i].contact(),
            (None, None) => unused_rig_sections().support,
        }
    }

    /// The wear specimen's friction law: its own override, else `friction:`.
    pub fn specimen_friction(&self) -> &Friction {
        self.specimen_index()
            .and_then(|i| self.supports[i].friction.as_ref())
            .unwrap_or(&self.friction)
    }

    /// The tree path prefix of the wear specimen's values: `support`, or `supports[i]`.
    pub fn specimen_path(&self) -> String {
        match (&self.support, self.specimen_index()) {
            (None, Some(i)) => format!("supports[{i}]"),
            _ => "support".to_string(),
        }
    }
}

/// The sections of a study that describe the rig (what an analytic model does not read).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigSections {
    /// `rig:`.
    pub rig: Rig,
    /// `support:`.
    pub support: Support,
    /// `friction:`.
    pub friction: Friction,
    /// `drive:`.
    pub drive: Drive,
    /// `time:`.
    pub time: Time,
}

/// The rig sections' keys, in the schema's order.
pub const RIG_SECTIONS: [&str; 5] = ["rig", "support", "friction", "drive", "time"];

/// The rig sections of a study whose model is an analytic test function, which does not
/// read them: a study of such a model may leave them out, and these stand in (valid values,
/// so that validation passes; none of them changes an analytic sample). A study of the rig
/// must write every one of them (the loader says which it lacks).
pub fn unused_rig_sections() -> RigSections {
    RigSections {
        rig: Rig {
            normalisation: NormalisationSpec::Contact,
            basis: Basis::Tabulated(Tabulated {
                modes: vec![TabulatedMode {
                    f_hz: 11.1,
                    m_kg: 0.83,
                    k_n_per_m: None,
                    xi: 0.0037,
                    phi_contact: 1.0,
                    phi_drive: 1.7,
                    phi_at: OrderedMap::default(),
                }],
            }),
        },
        support: Support {
            kc: 2.4e6,
            cc: 0.0,
            gap: 0.925e-3,
            x: 0.0,
            y: 0.0,
            shape: ShapeKind::Ring,
            angle_deg: None,
            lands: None,
        },
        friction: Friction {
            model: crate::dynamics::FrictionModel::StickSlip,
            mu: 0.2,
            mu_static: None,
            k_t: None,
            c_t: None,
            v_stick: friction::DEFAULT_V_STICK,
            v_reg: friction::DEFAULT_V_REG,
        },
        drive: Drive::flat(drive::Eccentric {
            m1: 8.0e-3,
            m2: 16.0e-3,
            r: 0.02,
            alpha: 0.7,
            beta_deg: 45.0,
            f_hz: 15.9,
        }),
        time: Time::fixed(3.0e-5, 2.0, 1.0),
    }
}

/// The stand-ins of the rig sections that a study of an analytic model leaves out
/// ([`unused_rig_sections`]).
mod unused {
    use super::*;
    pub(super) fn rig() -> Rig {
        unused_rig_sections().rig
    }
    pub(super) fn friction() -> Friction {
        unused_rig_sections().friction
    }
    pub(super) fn drive() -> Drive {
        unused_rig_sections().drive
    }
    pub(super) fn time() -> Time {
        unused_rig_sections().time
    }
}

/// The one path of a drive value that has several (the inverse of the tree's alias
/// for the drive): `drive.eccentric.KEY` is `drive.KEY`, and so is `drive.harmonic.f_hz`
/// (`drive.f_hz`, the random variable `f`, whichever the form); any other path as it is.
pub fn drive_canonical(path: &str) -> String {
    if let Some(rest) = path.strip_prefix("drive.eccentric.") {
        return format!("drive.{rest}");
    }
    if path == "drive.harmonic.f_hz" {
        return "drive.f_hz".into();
    }
    path.to_string()
}

/// The one spelling of a study value's path, whatever way it names it: digits as indices
/// (`a.2.b` → `a[2].b`), a support of `supports:` by its index (`supports.guide.gap` →
/// `supports[0].gap`), and the one-support form of a `supports:` study as its wear
/// specimen's (`support.gap` → `supports[i].gap`, as [`crate::study`]'s tree sets it); a
/// drive's key by its form's path is the flat one (`drive.eccentric.m1` → `drive.m1`,
/// [`drive_canonical`]). Two names set the same value exactly when their canonical
/// paths are equal; a case's own short name is first turned into its path
/// ([`Case::path_of`]).
pub fn canonical_path(study: &Study, path: &str) -> String {
    let p = drive_canonical(&normalise_path(path));
    if study.supports.is_empty() {
        return p;
    }
    if study.support.is_none()
        && let Some(rest) = p.strip_prefix("support.")
    {
        let i = study.specimen_index().unwrap_or(0);
        return format!("supports[{i}].{rest}");
    }
    if let Some(rest) = p.strip_prefix("supports.") {
        let (head, tail) = match rest.find(['.', '[']) {
            Some(k) => (&rest[..k], &rest[k..]),
            None => (rest, ""),
        };
        if let Some(i) = study.supports.iter().position(|s| s.name == head) {
            return format!("supports[{i}]{tail}");
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::load_str;

    /// Every spelling of one value is one canonical path: a support by name, by index
    /// (`[0]` or `.0`), the one-support form of the wear specimen, a case's short name;
    /// a one-support study's paths only normalised.
    #[test]
    fn every_way_of_naming_a_value_is_one_path() {
        let two = load_str(
            include_str!("../../../studies/two_supports.yaml"),
            "two_supports.yaml",
        )
        .unwrap();
        let st = &two.study;
        for p in ["supports.guide.gap", "supports[0].gap", "supports.0.gap"] {
            assert_eq!(canonical_path(st, p), "supports[0].gap", "{p}");
        }
        let case = &st.cases[0];
        assert_eq!(st.canonical_in(case, "gg"), "supports[0].gap");
        // the wear specimen's (the second support): g, support.gap, by name, by index
        for p in [
            "g",
            "support.gap",
            "supports.specimen.gap",
            "supports[1].gap",
        ] {
            assert_eq!(st.canonical_in(case, p), "supports[1].gap", "{p}");
        }
        assert_eq!(
            canonical_path(st, "supports.guide.friction.mu"),
            "supports[0].friction.mu"
        );
        // not a support's name: as written (validation names the problem)
        assert_eq!(canonical_path(st, "supports.guid.gap"), "supports.guid.gap");
        assert_eq!(canonical_path(st, "drive.f_hz"), "drive.f_hz");
        let one = load_str(crate::study::DELAUNE2000, "delaune2000.yaml").unwrap();
        assert_eq!(canonical_path(&one.study, "support.gap"), "support.gap");
        assert_eq!(
            canonical_path(&one.study, "rig.basis.tabulated.modes.1.xi"),
            "rig.basis.tabulated.modes[1].xi"
        );
    }
}
