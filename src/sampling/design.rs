//! The sampling design of a study (`sampling.design:` in a study file).

use serde::{Deserialize, Serialize};

/// How the random variables are sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Design {
    /// Monte Carlo: ChaCha20, one stream per sample index.
    Mc,
    /// Owen-scrambled Sobol points (sobol_burley), at most 2^16 per seed.
    Sobol,
    /// Latin hypercube: one point per stratum in every dimension.
    Lhs,
    /// Saltelli's design for Sobol indices: matrices A and B (Sobol points from disjoint
    /// dimension blocks) and, per variable i, AB_i (A with column i from B). `samples` is
    /// the base count N; the run has N·(d + 2) rows.
    Saltelli,
}

impl Design {
    /// The design's name as written in a study (`mc`, `sobol`, `lhs`, `saltelli`).
    pub fn as_str(self) -> &'static str {
        match self {
            Design::Mc => "mc",
            Design::Sobol => "sobol",
            Design::Lhs => "lhs",
            Design::Saltelli => "saltelli",
        }
    }
}
