//! The plausibility warnings a study silences (`plausibility:`; the rules:
//! [`crate::study::plausible`]).

use serde::{Deserialize, Serialize};

/// The `plausibility:` block of a study.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plausibility {
    /// Names of the rules ([`crate::study::plausible::RULES`]) whose warnings the study silences.
    #[serde(default)]
    pub silence: Vec<String>,
}

impl Plausibility {
    /// True when nothing is silenced (the block is then not written out).
    pub fn is_empty(&self) -> bool {
        self.silence.is_empty()
    }
}
