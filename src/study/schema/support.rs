//! The supports: one (`support:`) or a list along the tube (`supports:`), each a ring,
//! two flat bars or a broached hole of N lands (docs/STUDY.md "support", "supports").

use super::friction::Friction;
use serde::{Deserialize, Serialize};

/// A support's geometry as a study writes it (`shape:`); the angle and the number of
/// lands are keys of the support beside it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    /// An annular hole (a drilled support): today's support.
    #[default]
    Ring,
    /// Two parallel flat bars (anti-vibration bars): `angle_deg` the bars' normal.
    FlatBars,
    /// A broached hole of `lands: N` equal flat lands: `angle_deg` land 0's normal.
    Lands,
}

impl ShapeKind {
    /// Whether this is the default (a ring): the study as run leaves it out.
    pub fn is_ring(&self) -> bool {
        *self == ShapeKind::Ring
    }
}

/// The one support of a one-support rig (`support:`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Support {
    /// Impact stiffness K_c (N/m), including ovalisation (paper: 2.4e6).
    pub kc: f64,
    /// Contact damping C_c (N·s/m); 0 = purely elastic impacts.
    #[serde(default)]
    pub cc: f64,
    /// Diametral gap g (m): a ring's diameter, the distance between the bars or the
    /// lands' inscribed diameter, minus the tube's diameter; the clearance is g/2.
    pub gap: f64,
    /// Support centre offset from the tube rest position, x (m).
    #[serde(default)]
    pub x: f64,
    /// Support centre offset from the tube rest position, y (m).
    #[serde(default)]
    pub y: f64,
    /// The support's geometry (default `ring`).
    #[serde(default, skip_serializing_if = "ShapeKind::is_ring")]
    pub shape: ShapeKind,
    /// Direction of the bars' normal (flat_bars) or of land 0's normal (lands) in the
    /// (x, y) frame (°); required for those shapes, refused on a ring.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    /// Number of lands N ≥ 3 (lands only: 3 trefoil, 4 quatrefoil).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lands: Option<u32>,
}

/// One support of a rig with several (`supports:` entries).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedSupport {
    /// The support's name: unique in the list; names it in paths (`supports.guide.gap`),
    /// in a tabulated mode's `phi_at` and in the outputs.
    pub name: String,
    /// Distance from the clamp (m), for a beam or hybrid basis (the wear specimen's may be
    /// left out: it is the beam's `contact_at`); refused for a tabulated basis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<f64>,
    /// Whether this support is the wear specimen (the only or the first by default): the
    /// verdict and the pdf use its W̄.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wear_specimen: Option<bool>,
    /// Impact stiffness K_c (N/m).
    pub kc: f64,
    /// Contact damping C_c (N·s/m).
    #[serde(default)]
    pub cc: f64,
    /// Diametral gap g (m), as for `support:`.
    pub gap: f64,
    /// Support centre offset x (m).
    #[serde(default)]
    pub x: f64,
    /// Support centre offset y (m).
    #[serde(default)]
    pub y: f64,
    /// The support's geometry (default `ring`).
    #[serde(default, skip_serializing_if = "ShapeKind::is_ring")]
    pub shape: ShapeKind,
    /// As `support.angle_deg` (°).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    /// As `support.lands`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lands: Option<u32>,
    /// This support's friction law (the same keys as `friction:`); default: the study's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<Friction>,
}

impl NamedSupport {
    /// Its contact values as a one-support block (shape, K_c, C_c, gap, offsets).
    pub fn contact(&self) -> Support {
        Support {
            kc: self.kc,
            cc: self.cc,
            gap: self.gap,
            x: self.x,
            y: self.y,
            shape: self.shape,
            angle_deg: self.angle_deg,
            lands: self.lands,
        }
    }
}

/// The most supports a rig may have (the kernel holds at most 4).
pub const MAX_SUPPORTS: usize = 4;
