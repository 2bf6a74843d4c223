//! A study's stated assumptions (`assumptions:`): what the source does not settle.

use serde::{Deserialize, Serialize};

/// One stated assumption: what was chosen and why.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Assumption {
    /// What the assumption is about (e.g. "gyration radius r").
    pub what: String,
    /// The value chosen, as text (e.g. "15 mm").
    pub value: String,
    /// Why.
    pub why: String,
}
