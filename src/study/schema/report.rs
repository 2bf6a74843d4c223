//! Report settings (`report:`).

use serde::{Deserialize, Serialize};

/// Report settings (`report:` in a study file).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSettings {
    /// A folder with a `report.html` minijinja template replacing the embedded one,
    /// relative to the study file and inside its folder (no absolute path, no `..`; the
    /// file itself a regular file inside the folder: [`crate::study::template`]).
    #[serde(default)]
    pub templates: Option<String>,
}
