//! The study file schema (YAML). Every struct denies unknown fields; enums are
//! externally tagged (`{tabulated: {...}}`), which keeps serde_yaml's line numbers.
//!
//! Units: SI everywhere (m, kg, s, N, Pa) except where the key says otherwise
//! (`f_hz` in hertz, `beta_deg` in degrees). Damping ratios `xi` are fractions (0.0037, not 0.37 %).

// The schema composes the lower layers' types (each owned where it is used).
use crate::analysis::expect::Expectation;
use crate::dynamics::FrictionModel;
use crate::dynamics::Regimes;
use crate::rig::beam::{BeamSpec, Normalisation};
use crate::sampling::Design;
use crate::sampling::distributions::Distribution;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::ser::{SerializeMap, Serializer};
use serde::{Deserialize, Serialize};
use std::fmt;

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
    /// The annular support: impact stiffness, damping, gap and offset (`support:`).
    #[serde(default = "unused::support")]
    pub support: Support,
    /// The friction law and its coefficients (`friction:`).
    #[serde(default = "unused::friction")]
    pub friction: Friction,
    /// The eccentric-mass generator (`drive:`).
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
    /// ([`super::expect`]); `wearwork regress` prints the scorecard.
    #[serde(default)]
    pub expect: Vec<Expectation>,
    /// Wear forecast: wear coefficient k and planned test duration ([`super::planning`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wear: Option<super::planning::Wear>,
    /// Sweeps over excitation settings: one Monte-Carlo study per grid point.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sweeps: Vec<super::planning::Sweep>,
    /// Wear drift over the planned test: stages whose gaps widen with each sample's wear
    /// ([`super::drift`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drift: Option<super::drift::Drift>,
    /// Plausibility warnings the study silences by name ([`super::plausible`]).
    #[serde(
        default,
        skip_serializing_if = "super::plausible::Plausibility::is_empty"
    )]
    pub plausibility: super::plausible::Plausibility,
    /// The study's unknowns and their plausible ranges, for `wearwork calibrate`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibration: Option<super::calibration::Calibration>,
    /// The study as a controlled document: document number, revision, the roles that
    /// sign it and its revision history ([`super::signoff`]); the report opens with a
    /// title page, and `wearwork sign` records signatures of its roles.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub signoff: Option<super::signoff::Signoff>,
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

/// The stand-ins of the rig sections that a study of an analytic model leaves out
/// ([`super::yaml`] holds them).
mod unused {
    use super::*;
    pub(super) fn rig() -> Rig {
        super::super::yaml::unused_rig_sections().rig.clone()
    }
    pub(super) fn support() -> Support {
        super::super::yaml::unused_rig_sections().support.clone()
    }
    pub(super) fn friction() -> Friction {
        super::super::yaml::unused_rig_sections().friction.clone()
    }
    pub(super) fn drive() -> Drive {
        super::super::yaml::unused_rig_sections().drive.clone()
    }
    pub(super) fn time() -> Time {
        super::super::yaml::unused_rig_sections().time.clone()
    }
}

/// One stated assumption: what was chosen and why.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Assumption {
    /// What the assumption is about (e.g. "gyration radius r").
    pub what: String,
    /// The value chosen, as text (e.g. "15 mm").
    pub value: String,
    /// Why.
    pub why: String,
}

/// A study's reference (`reference:`): what a published source gives that the report
/// shows beside the study's own values. Every label is the source's own wording
/// ("Table 1", "Fig. 10"); the report cites it as "Table 1 of SOURCE".
///
/// ```yaml
/// reference:
///   source: "Delaune, de Langre & Phalippou (2000)"
///   modal_table:
///     name: Table 1
///     caption: modal characteristics in water
///     modes:
///       - {f_hz: 11.1, m_kg: 0.83, k_n_per_m: 4.04e3, xi: 0.0037}
///   variables_table: Table 2
///   figures: {pdf: "Figs. 6–7", measured: Fig. 8, orbits: Fig. 9, scatter: Fig. 10}
///   sample_count: 400 samples were sufficient (§3.4)
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    /// The source, as the report cites it (e.g. "Delaune, de Langre & Phalippou (2000)").
    pub source: String,
    /// A modal table of the source, shown beside the study's modal basis, row by row.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modal_table: Option<ReferenceModalTable>,
    /// The source's table of the random variables whose layout the report's table of
    /// random variables follows (one row per variable, one column per case), e.g. "Table 2".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub variables_table: Option<String>,
    /// The source's figures that the report's figures correspond to.
    #[serde(default)]
    pub figures: ReferenceFigures,
    /// What the source says of the number of samples, shown with the convergence figure
    /// (e.g. "400 samples were sufficient (§3.4)").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_count: Option<String>,
}

/// A source's modal table (`reference.modal_table`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceModalTable {
    /// The table's name in the source, e.g. "Table 1".
    pub name: String,
    /// What the table gives, in the source's words (e.g. "modal characteristics in
    /// water"); optional.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub caption: String,
    /// The published modes, in order (row i is shown beside the basis' mode i).
    pub modes: Vec<ReferenceMode>,
}

/// One published mode (`reference.modal_table.modes[i]`), values as published.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceMode {
    /// Natural frequency (Hz).
    pub f_hz: f64,
    /// Modal mass (kg).
    pub m_kg: f64,
    /// Modal stiffness (N/m), when the source gives it (not checked against m (2π f)²:
    /// these are the source's numbers).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_n_per_m: Option<f64>,
    /// Damping ratio (fraction, e.g. 0.0037 for 0.37 %).
    pub xi: f64,
}

/// The source's figure numbers (`reference.figures`), each optional: the report's figure
/// of the same content says "as in LABEL of SOURCE".
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceFigures {
    /// The pdf of W̄ (histogram and density).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pdf: Option<String>,
    /// A measured test result drawn on the pdf.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured: Option<String>,
    /// W̄ against each variable, coloured by type of motion.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scatter: Option<String>,
    /// The orbits of the representative samples at the support.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orbits: Option<String>,
    /// The contact forces of the representative samples.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub forces: Option<String>,
    /// Statistics against the number of samples.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub convergence: Option<String>,
}

impl ReferenceFigures {
    /// Every label given, with its key (`pdf`, `measured`, …).
    pub fn labels(&self) -> Vec<(&'static str, &str)> {
        [
            ("pdf", &self.pdf),
            ("measured", &self.measured),
            ("scatter", &self.scatter),
            ("orbits", &self.orbits),
            ("forces", &self.forces),
            ("convergence", &self.convergence),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.as_deref().map(|v| (k, v)))
        .collect()
    }
}

/// The rig: where its modal basis comes from and how the shapes are normalised.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rig {
    /// Where the modal basis comes from: `tabulated`, `beam` or `hybrid`.
    pub basis: Basis,
    /// How mode shapes (and so modal masses) are normalised. For a tabulated basis this is
    /// a declaration that is checked (`contact` requires every `phi_contact` = 1).
    pub normalisation: NormalisationSpec,
}

/// Shape normalisation as written in the study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NormalisationSpec {
    /// phi_contact = 1 for every mode: modal masses are referred to the contact point.
    Contact,
    /// Mass-normalised shapes: every modal mass is 1 kg.
    UnitMass,
    /// Largest transverse displacement along the beam = 1.
    MaxAbs,
    /// Tabulated data taken as given, no check.
    AsGiven,
}

impl NormalisationSpec {
    /// The name a study writes (`contact`, `unit_mass`, `max_abs`, `as_given`).
    pub fn as_str(self) -> &'static str {
        match self {
            NormalisationSpec::Contact => "contact",
            NormalisationSpec::UnitMass => "unit_mass",
            NormalisationSpec::MaxAbs => "max_abs",
            NormalisationSpec::AsGiven => "as_given",
        }
    }

    /// The beam solver's normalisation (as_given falls back to contact for beam shapes).
    pub fn for_beam(self) -> Normalisation {
        match self {
            NormalisationSpec::Contact | NormalisationSpec::AsGiven => Normalisation::Contact,
            NormalisationSpec::UnitMass => Normalisation::UnitMass,
            NormalisationSpec::MaxAbs => Normalisation::MaxAbs,
        }
    }
}

/// Source of the modal basis.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Basis {
    /// Modes given in a table (e.g. the paper's Table 1).
    Tabulated(Tabulated),
    /// Euler–Bernoulli beam finite elements.
    Beam(BeamBasis),
    /// Shapes from the beam model, frequencies / masses / damping from measured values
    /// (what the paper did, section 3.2).
    Hybrid(HybridBasis),
}

/// A tabulated modal basis (`rig.basis.tabulated`), e.g. the paper's Table 1.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tabulated {
    /// The modes, one entry per kept mode (`modes:`).
    pub modes: Vec<TabulatedMode>,
}

/// One tabulated mode. `k_n_per_m` is derived as m (2π f)² when absent, and checked
/// against it (1 %) when given.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TabulatedMode {
    /// Natural frequency f_n (Hz).
    pub f_hz: f64,
    /// Modal mass m_n (kg), in the declared normalisation.
    pub m_kg: f64,
    /// Modal stiffness k_n (N/m); derived as m (2π f)² when absent.
    #[serde(default)]
    pub k_n_per_m: Option<f64>,
    /// Modal damping ratio ξ_n (fraction, e.g. 0.0037).
    pub xi: f64,
    /// Mode shape at the contact point, φc_n (dimensionless).
    pub phi_contact: f64,
    /// Mode shape at the drive point, φd_n (dimensionless).
    pub phi_drive: f64,
}

/// A beam finite-element modal basis (`rig.basis.beam`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamBasis {
    /// The beam model (geometry, material, supports) the modes are solved from.
    pub model: BeamSpec,
    /// Number of bending modes kept per direction.
    pub n_modes: usize,
    /// Modal damping ratios; modes past the end of the list take its last value
    /// (the paper: "damping ratios of the three highest modes were assumed equal to the third").
    pub xi: Vec<f64>,
    /// Measured modes to compare with (`wearwork modes`); not used in the simulation.
    #[serde(default)]
    pub measured: Vec<MeasuredMode>,
    /// Model updating against `measured` (`wearwork modes --fit`); not used in the
    /// simulation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit: Option<BeamFit>,
}

/// A hybrid basis (`rig.basis.hybrid`): beam shapes with measured frequencies, masses
/// and damping (paper §3.2).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HybridBasis {
    /// Beam model giving the shapes (phi_contact, phi_drive).
    pub model: BeamSpec,
    /// Measured frequency, modal mass and damping per mode; one entry per kept mode.
    pub measured: Vec<MeasuredMode>,
    /// Model updating of `model` against `measured` (`wearwork modes --fit`); a planning
    /// tool, not used in the simulation (which takes the model's values as written).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit: Option<BeamFit>,
}

/// The model-updating block of a beam or hybrid basis (`fit:`): which numbers of the beam
/// model are unknown, within which bounds and why, and under which normalisations of the
/// modal masses the model is compared with the measured table (`crate::rig::beam::fit`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamFit {
    /// The readings of the measured masses to compare: `contact`, `max_abs` (and
    /// `unit_mass`, only if every measured mass is 1 kg). One fit each, side by side.
    pub normalisations: Vec<Normalisation>,
    /// The unknowns: numbers of the beam model with bounds and a reason.
    pub unknowns: Vec<FitUnknown>,
    /// Weights of the relative frequency and mass errors (default 1 and 1).
    #[serde(default)]
    pub weights: FitWeights,
    /// Number of optimiser starts: the model's values, then Halton points (default 16).
    #[serde(default = "default_fit_starts")]
    pub starts: usize,
}

fn default_fit_starts() -> usize {
    16
}

/// One unknown of a fit (`fit.unknowns[]`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitUnknown {
    /// Path of the number in the beam model, relative to `model` (`bodies.0.mass`,
    /// `root_k_rot`, `contact_at`, `segments.0.added_mass_per_length`, ...).
    pub path: String,
    /// Lower bound (the number's unit).
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// Why these bounds (what is known of the number).
    pub why: String,
}

impl FitUnknown {
    /// The fit's unknown as the beam fit takes it (path and bounds; the reason stays here).
    pub fn to_fit(&self) -> crate::rig::beam::fit::Unknown {
        crate::rig::beam::fit::Unknown {
            path: self.path.clone(),
            min: self.min,
            max: self.max,
        }
    }
}

/// Weights of a fit's residuals (`fit.weights`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitWeights {
    /// Weight of every relative frequency error (default 1).
    #[serde(default = "one")]
    pub f: f64,
    /// Weight of every relative modal-mass error (default 1).
    #[serde(default = "one")]
    pub m: f64,
}

fn one() -> f64 {
    1.0
}

impl Default for FitWeights {
    fn default() -> Self {
        FitWeights { f: 1.0, m: 1.0 }
    }
}

/// One measured mode (`measured:` entry of a beam or hybrid basis).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasuredMode {
    /// Measured natural frequency (Hz).
    pub f_hz: f64,
    /// Measured modal mass (kg), in the declared normalisation; required by a hybrid basis.
    #[serde(default)]
    pub m_kg: Option<f64>,
    /// Measured damping ratio (fraction); a hybrid basis takes 0 when absent.
    #[serde(default)]
    pub xi: Option<f64>,
}

/// The annular support.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Support {
    /// Impact stiffness K_c (N/m), including ovalisation (paper: 2.4e6).
    pub kc: f64,
    /// Contact damping C_c (N·s/m); 0 = purely elastic impacts.
    #[serde(default)]
    pub cc: f64,
    /// Diametral gap g (m); radial clearance is g/2.
    pub gap: f64,
    /// Support centre offset from the tube rest position, x (m).
    #[serde(default)]
    pub x: f64,
    /// Support centre offset from the tube rest position, y (m).
    #[serde(default)]
    pub y: f64,
}

/// The friction law at the support (`friction:`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Friction {
    /// Which law: Coulomb with stick and slip (`stick_slip`) or regularised Coulomb
    /// (`regularized`).
    pub model: FrictionModel,
    /// Sliding (dynamic) friction coefficient μ_d. The paper takes μ_s = μ_d = μ.
    pub mu: f64,
    /// Static coefficient μ_s; defaults to `mu`.
    #[serde(default)]
    pub mu_static: Option<f64>,
    /// Stick tangential stiffness K_t (N/m). Default: see `DEFAULT_K_T`.
    #[serde(default)]
    pub k_t: Option<f64>,
    /// Stick tangential damping C_t (N·s/m). Default: critical damping of the contact
    /// point's effective mass on K_t, 2 sqrt(K_t m_c), m_c = 1 / Σ φc²/m_n.
    #[serde(default)]
    pub c_t: Option<f64>,
    /// Sliding speed below which a sliding contact sticks (m/s).
    #[serde(default = "default_v_stick")]
    pub v_stick: f64,
    /// Regularisation speed of the regularised law (m/s).
    #[serde(default = "default_v_reg")]
    pub v_reg: f64,
}

/// Default stick stiffness K_t (N/m). Code_Aster's SDND104 notes 9e5 N/m as stable at
/// dt = 3e-5 s; 5e5 N/m keeps the stuck oscillator well resolved on the paper's basis.
pub const DEFAULT_K_T: f64 = 5.0e5;

fn default_v_stick() -> f64 {
    1.0e-4
}
fn default_v_reg() -> f64 {
    1.0e-3
}

/// The eccentric-mass generator, paper eqs. (5)–(6).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drive {
    /// Eccentric masses (kg).
    pub m1: f64,
    /// Second eccentric mass (kg).
    pub m2: f64,
    /// Gyration radius r of the masses (m). Not given in the paper.
    pub r: f64,
    /// Correction factor α on the forces (paper: 0.7).
    pub alpha: f64,
    /// Generator angle β (degrees) between its (u, v) frame and (x, y).
    pub beta_deg: f64,
    /// Excitation frequency f (Hz).
    pub f_hz: f64,
}

/// Time integration.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// Time step (s). Paper: 3e-5.
    pub dt: f64,
    /// Simulated duration (s). Paper: 16.
    pub t_end: f64,
    /// Start of the averaging window (s). Paper: 7 (the last 9 s are averaged).
    pub t_avg: f64,
}

/// A named case: overrides and random variables.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Case name; unique in the study, used in output paths and on the command line.
    pub name: String,
    /// Free text (Markdown) describing the case; empty by default.
    #[serde(default)]
    pub description: String,
    /// Overrides of study values by dotted path, e.g. `drive.m1: 8.0e-3`.
    #[serde(default)]
    pub set: OrderedMap<Scalar>,
    /// Random variables by name (`f`, `beta`, `mu`, `x`, `y`, `g`, `m1`, `m2`) or dotted path.
    #[serde(default)]
    pub random: OrderedMap<Distribution>,
    /// The measured result of a test run with these settings (drawn on the pdf).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured: Option<super::planning::Measured>,
}

/// Report settings (`report:` in a study file).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSettings {
    /// A folder with a `report.html` minijinja template replacing the embedded one,
    /// relative to the study file and inside its folder (no absolute path, no `..`; the
    /// file itself a regular file inside the folder: [`crate::study::template`]).
    #[serde(default)]
    pub templates: Option<String>,
}

/// The model evaluated for each sample.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Model {
    /// The tube–support dynamics of the study's rig.
    #[default]
    Rig,
    /// Ishigami function sin x1 + a sin² x2 + b x3⁴ sin x1 of three variables (their
    /// values are used as given: declare them uniform on [−π, π]). The rig sections of the
    /// study are then not used.
    Ishigami(IshigamiSpec),
    /// Sobol' G function Π (|4 x_i − 2| + a_i) / (1 + a_i) of len(a) variables in (0, 1).
    SobolG(SobolGSpec),
    /// VERIFICATION MODEL for the wear drift, not physics: W̄ (mW) = `wbar_mw` + `per_mm` ·
    /// g, g the sample's diametral gap in mm (its one input, the random variable `g` in m,
    /// widened by the drift). Its gap growth after N stages is known in closed form.
    DriftCheck(DriftCheckSpec),
}

/// Parameters of the drift verification model (`model.drift_check`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriftCheckSpec {
    /// W̄ at a zero gap (mW).
    pub wbar_mw: f64,
    /// Growth of W̄ per mm of gap (mW/mm); default 0 (a constant W̄).
    #[serde(default)]
    pub per_mm: f64,
}

/// Parameters of the Ishigami test function (`model.ishigami`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IshigamiSpec {
    /// Coefficient a of the sin² x2 term.
    pub a: f64,
    /// Coefficient b of the x3⁴ sin x1 term.
    pub b: f64,
}

/// Parameters of the Sobol' G test function (`model.sobol_g`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SobolGSpec {
    /// One coefficient a_i per variable; larger a_i makes variable i less important.
    pub a: Vec<f64>,
}

impl Model {
    /// Number of inputs an analytic model takes (None for the rig).
    pub fn inputs(&self) -> Option<usize> {
        match self {
            Model::Rig => None,
            Model::Ishigami(_) => Some(3),
            Model::SobolG(g) => Some(g.a.len()),
            Model::DriftCheck(_) => Some(1),
        }
    }

    /// Evaluate an analytic model (None for the rig).
    pub fn evaluate(&self, x: &[f64]) -> Option<f64> {
        use crate::analysis::sensitivity::{ishigami, sobol_g};
        match self {
            Model::Rig => None,
            Model::Ishigami(m) => Some(ishigami(&[x[0], x[1], x[2]], m.a, m.b)),
            Model::SobolG(g) => Some(sobol_g(x, &g.a)),
            // per mm of the gap (x[0] in m): (per_mm · x[0]) × 1e3, mm per m
            Model::DriftCheck(d) => Some(d.wbar_mw + crate::units::MM.display(d.per_mm * x[0])),
        }
    }
}

/// Sampling of a study (a case may override any key with `set: {sampling.samples: …}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sampling {
    /// Sampling design (`mc`, `sobol`, `lhs`, `saltelli`); default `mc`, the paper's.
    #[serde(default = "default_design")]
    pub design: Design,
    /// Number of samples M per case (the paper: 400).
    #[serde(default = "default_samples")]
    pub samples: u64,
    /// Seed of the design points and random streams; default 0.
    #[serde(default)]
    pub seed: u64,
}

fn default_design() -> Design {
    Design::Mc
}
fn default_samples() -> u64 {
    400
}

impl Default for Sampling {
    fn default() -> Self {
        Sampling {
            design: default_design(),
            samples: default_samples(),
            seed: 0,
        }
    }
}

/// A scalar override value (number, text or boolean).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Scalar {
    /// A boolean value.
    Bool(bool),
    /// A numeric value.
    Number(f64),
    /// A text value.
    Text(String),
}

impl Scalar {
    /// The value in a message: a number by [`super::number`] (`1e308`, not 309 digits).
    pub fn text(&self) -> String {
        match self {
            Scalar::Number(x) => super::number(*x),
            other => other.to_string(),
        }
    }
}

impl fmt::Display for Scalar {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Scalar::Bool(b) => write!(f, "{b}"),
            Scalar::Number(x) => write!(f, "{x}"),
            Scalar::Text(s) => write!(f, "{s}"),
        }
    }
}

/// A mapping that keeps the file's order and refuses duplicate keys.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderedMap<V>(pub Vec<(String, V)>);

impl<V> Default for OrderedMap<V> {
    fn default() -> Self {
        OrderedMap(Vec::new())
    }
}

impl<V> OrderedMap<V> {
    /// The value under `key`, if present.
    pub fn get(&self, key: &str) -> Option<&V> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }
    /// The (key, value) entries in the file's order.
    pub fn iter(&self) -> impl Iterator<Item = &(String, V)> {
        self.0.iter()
    }
    /// Number of entries.
    pub fn len(&self) -> usize {
        self.0.len()
    }
    /// True when there is no entry.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl<V: Serialize> Serialize for OrderedMap<V> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de, V: Deserialize<'de>> Deserialize<'de> for OrderedMap<V> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V2<V>(std::marker::PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for V2<V> {
            type Value = OrderedMap<V>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a mapping of names to values")
            }
            fn visit_unit<E: de::Error>(self) -> Result<Self::Value, E> {
                Ok(OrderedMap(Vec::new()))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut out: Vec<(String, V)> = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    if out.iter().any(|(k, _)| *k == key) {
                        return Err(de::Error::custom(format!("duplicate key `{key}`")));
                    }
                    let value = map.next_value::<V>()?;
                    out.push((key, value));
                }
                Ok(OrderedMap(out))
            }
        }
        d.deserialize_map(V2(std::marker::PhantomData))
    }
}
