//! The eccentric-mass generator (`drive:`).

use serde::{Deserialize, Serialize};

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
