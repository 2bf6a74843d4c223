//! The annular support (`support:`).

use serde::{Deserialize, Serialize};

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
