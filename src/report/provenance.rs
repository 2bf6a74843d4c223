//! Where a report comes from: program version, git commit, toolchain, crate versions, date.

use serde::Serialize;

/// Build-time facts (see build.rs).
#[derive(Debug, Clone, Serialize)]
pub struct Build {
    pub program: &'static str,
    pub version: &'static str,
    pub git_commit: &'static str,
    /// "clean", "dirty" or "unknown".
    pub git_state: &'static str,
    pub rustc: &'static str,
    pub crates: &'static str,
}

pub fn build() -> Build {
    Build {
        program: "wearwork",
        version: env!("CARGO_PKG_VERSION"),
        git_commit: env!("WEARWORK_GIT_COMMIT"),
        git_state: env!("WEARWORK_GIT_STATE"),
        rustc: env!("WEARWORK_RUSTC"),
        crates: env!("WEARWORK_CRATES"),
    }
}

pub use crate::runner::store::{utc_now, utc_string};
