//! Sampling of a study (`sampling:`): design, sample count and seed.

use crate::sampling::Design;
use serde::{Deserialize, Serialize};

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
