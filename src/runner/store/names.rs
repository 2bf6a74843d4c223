//! The names of the files and folders wearwork writes in a run folder, each written once
//! here (every one of them is a name a case may not take:
//! `crate::study::RESERVED_CASE_NAMES`, checked by a test).

/// `DIR/summary.json`: per case, counts and W̄ statistics (deterministic).
pub const SUMMARY: &str = "summary.json";
/// The folder of a run folder's copies of the files its study reads.
pub use crate::study::measured::INPUTS_DIR;
/// `DIR/provenance.json`: threads, wall time, versions, date (not deterministic).
pub const PROVENANCE: &str = "provenance.json";
/// `DIR/columns.json` and `DIR/<case>/columns.json`: the data dictionary.
pub const COLUMNS: &str = "columns.json";
/// `DIR/study.yaml`: the study as run (the file with every command-line override applied).
pub const STUDY_AS_RUN: &str = "study.yaml";
/// `DIR/study-original.yaml`: the study file as given, kept beside the study as run.
pub const STUDY_ORIGINAL: &str = "study-original.yaml";
/// `DIR/index.html`: the report.
pub const REPORT: &str = "index.html";
/// `DIR/signoff.json`: the record of the folder's signatures (`wearwork sign`).
pub const SIGNOFF: &str = "signoff.json";
/// `DIR/drift/`: the stage folders of a wear drift.
pub const DRIFT: &str = "drift";
/// `DIR/<case>/run.json`: what a case's samples are.
pub const RUN_JSON: &str = "run.json";
/// `DIR/<case>/samples.csv`: one row per sample.
pub const SAMPLES: &str = "samples.csv";
/// `DIR/<case>/repeats.csv`: a random-drive case of one realisation per parameter set,
/// its first K sets run once more (realisation 1), for the realisation's variance share.
pub const REPEATS: &str = "repeats.csv";
/// `DIR/drift/<case>/stage-NN/drift.csv`: the state each sample runs a drift stage with.
pub const DRIFT_CSV: &str = "drift.csv";
/// `DIR/.wearwork.lock`: held by the one run that writes into the folder.
pub const LOCK: &str = ".wearwork.lock";

/// The names at a run folder's top level that are wearwork's own, besides its cases'
/// folders and the study's templates folder.
pub const TOP_LEVEL: [&str; 8] = [
    SUMMARY,
    PROVENANCE,
    COLUMNS,
    STUDY_AS_RUN,
    STUDY_ORIGINAL,
    REPORT,
    SIGNOFF,
    DRIFT,
];

#[cfg(test)]
mod tests {
    /// A case may take none of the run folder's own names (it would share its folder with
    /// the file), the templates folder's neither.
    #[test]
    fn every_own_name_is_reserved() {
        let reserved = crate::study::RESERVED_CASE_NAMES;
        for name in super::TOP_LEVEL
            .iter()
            .chain([&crate::study::template::TEMPLATES_DIR])
        {
            assert!(
                reserved.contains(name),
                "{name} is not a reserved case name"
            );
        }
    }
}
