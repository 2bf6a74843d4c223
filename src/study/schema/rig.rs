//! The rig (`rig:`): where its modal basis comes from (tabulated, beam finite elements,
//! hybrid) and how the shapes are normalised.

use super::values::OrderedMap;
use crate::rig::beam::{BeamSpec, Normalisation};
use serde::{Deserialize, Serialize};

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
    /// Mode shape at each support of `supports:` by name (dimensionless): every support
    /// but the wear specimen needs one (the wear specimen's is `phi_contact`; written here
    /// too, it must equal it).
    #[serde(default, skip_serializing_if = "OrderedMap::is_empty")]
    pub phi_at: OrderedMap<f64>,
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

/// A hybrid basis (`rig.basis.hybrid`): beam shapes with measured frequencies and damping,
/// and measured modal masses where given, the beam's where not (paper §3.2).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HybridBasis {
    /// Beam model giving the shapes (phi_contact, phi_drive).
    pub model: BeamSpec,
    /// Measured frequency, damping and (optionally) modal mass per mode; one entry per kept
    /// mode, matched in order to the beam's modes (ascending frequency).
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
    /// Measured modal mass (kg), in the declared normalisation; a hybrid basis takes the
    /// beam model's modal mass of the mode when absent (`crate::rig::hybrid`).
    #[serde(default)]
    pub m_kg: Option<f64>,
    /// Measured damping ratio (fraction); required by a hybrid basis.
    #[serde(default)]
    pub xi: Option<f64>,
}
