//! Where a report comes from: program version, git commit, toolchain, crate versions, date.

use serde::Serialize;

/// Build-time facts (see build.rs).
#[derive(Debug, Clone, Serialize)]
pub struct Build {
    /// Program name ("wearwork").
    pub program: &'static str,
    /// Crate version (`CARGO_PKG_VERSION`).
    pub version: &'static str,
    /// Git commit the binary was built from ("unknown" outside a repository).
    pub git_commit: &'static str,
    /// "clean", "dirty" or "unknown".
    pub git_state: &'static str,
    /// `rustc --version` of the toolchain that built it.
    pub rustc: &'static str,
    /// Versions of the key dependencies, from Cargo.lock ("nalgebra 0.33, …").
    pub crates: &'static str,
}

/// The build-time facts of this binary.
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
