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

/// The run history line of the provenance table (empty for one uninterrupted run).
pub(super) fn history(
    p: Option<&crate::runner::store::Provenance>,
    rows: crate::analysis::verdict::Rows,
) -> String {
    let Some(p) = p else {
        return String::new();
    };
    let one = |i: &crate::runner::store::Invocation| {
        format!(
            "{} ({} thread{}, {:.1} s, {} {} computed)",
            i.date_utc,
            i.threads,
            if i.threads == 1 { "" } else { "s" },
            i.wall_time_s,
            i.samples_computed,
            rows.word(2)
        )
    };
    if !p.shards.is_empty() {
        let parts: Vec<String> = p
            .shards
            .iter()
            .map(|s| {
                let runs: Vec<String> = s.invocations.iter().map(one).collect();
                if runs.is_empty() {
                    format!("{}: no provenance", s.dir)
                } else {
                    format!("{}: {}", s.dir, runs.join(", then "))
                }
            })
            .collect();
        return format!(
            "merged from {} shards — {}",
            p.shards.len(),
            parts.join("; ")
        );
    }
    let all = p.all_invocations();
    if let [only] = all.as_slice() {
        return if only.resumed {
            format!(
                "resumed: {}; the other {} were saved by an earlier invocation that was interrupted (its wall time is not known)",
                one(only),
                rows.word(2)
            )
        } else {
            String::new()
        };
    }
    if all.is_empty() {
        return String::new();
    }
    let total: f64 = all.iter().map(|i| i.wall_time_s).sum();
    format!(
        "{} invocations (interrupted and resumed), {:.1} s of wall time in all — {}",
        all.len(),
        total,
        all.iter().map(one).collect::<Vec<_>>().join("; ")
    )
}
