//! The wear drift over a planned test (`drift:`): stages, wear coefficient and scar
//! geometry ([`crate::study::drift`] states the model).

use crate::sampling::Distribution;
use serde::{Deserialize, Serialize};

/// Most stages of a drift.
pub const MAX_STAGES: u32 = 50;

/// The `drift:` block of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drift {
    /// Planned test duration (hours).
    pub duration_h: f64,
    /// Number of stages (≥ 1); stage 0 is the ordinary case at the new-specimen gap.
    pub stages: u32,
    /// The cases that drift (default: every case written in the study file).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cases: Vec<String>,
    /// Wear coefficient k (Pa⁻¹ = m³/J); default: `wear.k`. Drawn per sample exactly as
    /// the wear forecast draws it (stream `wear-k`), so the two agree. May be 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k: Option<Distribution>,
    /// How a volume becomes a depth and a gap widening.
    pub scar: Scar,
}

/// The scar geometry (`drift.scar`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scar {
    /// `ring` (default) or `flat`.
    #[serde(default)]
    pub shape: ScarShape,
    /// Tube outer radius R_t (m).
    pub tube_radius: f64,
    /// Axial contact width w of the support (m).
    pub contact_width: f64,
    /// Fraction ρ of the volume lost by the tube (the support loses 1 − ρ); default 0.5.
    #[serde(default = "half")]
    pub tube_share: f64,
}

fn half() -> f64 {
    0.5
}

/// The shape of a scar.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScarShape {
    /// A uniform ring of the contact width all round (Δg = 2 (h_t + h_s)).
    #[default]
    Ring,
    /// A flat scar on one side (Δg = h_t + h_s).
    Flat,
}

impl ScarShape {
    /// The name a study writes.
    pub fn as_str(self) -> &'static str {
        match self {
            ScarShape::Ring => "ring",
            ScarShape::Flat => "flat",
        }
    }
}
