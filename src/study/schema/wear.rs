//! The wear forecast (`wear:`): wear coefficient k and planned test duration (the
//! forecast: the analysis' planning).

use crate::sampling::Distribution;
use serde::{Deserialize, Serialize};

/// Wear forecast: V = k · W̄ · t (Archard / Frick, the paper's eq. 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wear {
    /// Wear coefficient k (Pa⁻¹, i.e. m³ of volume lost per joule of wear work).
    pub k: Distribution,
    /// Planned test duration (hours).
    pub duration_h: f64,
}
