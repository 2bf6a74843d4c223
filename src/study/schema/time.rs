//! Time integration (`time:`).

use serde::{Deserialize, Serialize};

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
