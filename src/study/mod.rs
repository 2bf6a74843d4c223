//! Study files: schema, loading, validation, and resolution of a case (+ sample) into the
//! parameters of one simulation.
//!
//! The parts, lowest first (each names only parts before it): [`error`] (diagnostics and
//! their positions), [`schema`] (the types, one file per block), [`names`], [`limits`],
//! `tree` (dotted-path overrides), [`shape`], [`yaml`] (the one parser), [`overrides`],
//! [`template`]; the checks of each block ([`calibration`], [`planning`], [`drift`],
//! [`expect`], [`signoff`], `validate`, `validate_blocks`, `validate_cases`, on `checks`);
//! `params` (a study's basis and kernel parameters); [`LoadedStudy`] (`loaded`: the file
//! read and parsed); [`ResolvedCase`] (`resolve`: one case resolved);
//! [`plausible`] (warnings); [`ValidStudy`] (`valid`: the study validated once, every
//! case resolved); [`AsRun`] (`as_run`: the study as run); [`diff`].

pub mod calibration;
mod checks;
pub mod diff;
pub mod drift;
pub mod dt_auto;
pub mod error;
pub mod expect;
pub mod limits;
pub mod measured;
pub mod names;
pub mod overrides;
pub mod planning;
pub mod plausible;
pub mod regime_rules;
pub mod schema;
pub mod shape;
pub mod signoff;
pub mod template;
pub mod yaml;

mod as_run;
mod loaded;
mod params;
mod resolve;
mod tree;
mod valid;
mod validate;
mod validate_blocks;
mod validate_cases;
pub mod validate_drive;
pub mod validate_drive_random;
pub mod validate_supports;

pub use as_run::AsRun;
pub use error::{Diagnostic, Loc, StudyError, number};
pub use limits::{
    MAX_MODES, MAX_SAMPLES, MAX_STEPS, MAX_STUDY_BYTES, MAX_STUDY_SAMPLES, MAX_STUDY_STEPS,
    study_totals,
};
pub use loaded::{LoadedStudy, load_bytes, load_file, load_str};
pub use overrides::{Overrides, parse_sets};
pub use params::{
    build_basis, hybrid_modes, modal_sources, other_supports, params_from, params_with,
    support_shapes,
};
pub use resolve::{RandomVar, ResolvedCase};
pub use schema::{Study, VARIABLES, variable_path};
pub use valid::{CaseSummary, ValidStudy};
pub use validate_cases::RESERVED_CASE_NAMES;

/// The paper study, embedded in the binary.
pub const DELAUNE2000: &str = include_str!("../../studies/delaune2000.yaml");

/// A dotted path as the study tree spells it (`a.b.2.c` → `a.b[2].c`).
pub fn tree_path(p: &str) -> String {
    tree::normalise_path(p)
}

/// The value at a dotted path of a study tree (`serde_json::to_value(&study)`).
pub fn tree_get(t: &serde_json::Value, path: &str) -> Option<serde_json::Value> {
    tree::get(t, path)
}
