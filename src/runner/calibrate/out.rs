//! The `--out` folder of `wearwork calibrate`: what it may hold before the calibration
//! writes into it (docs/RUN-FOLDER.md).

use super::variant::slug;
use crate::runner::RunError;
use std::path::Path;

/// The calibration's `--out` before anything is written (exit 2): not a file, not signed,
/// not a run folder, and holding nothing but what a calibration writes there — its
/// calibration.json and page (the page taken as wearwork's only beside a calibration.json
/// that reads as one), `joint/`, and run folders: those of this block's variants
/// (`baseline`, one per unknown and value; each checked in full when it runs), others
/// wearwork wrote (a value since removed from the block), and empty folders.
pub fn check_out(out: &Path, cal: &crate::study::calibration::Calibration) -> Result<(), RunError> {
    use crate::runner::outdir;
    outdir::refuse_not_folder(out)?;
    outdir::refuse_signed(out, "calibrate into")?;
    if outdir::is_run_folder(out) {
        return Err(RunError::Options(format!(
            "--out {} is a run folder: the calibration would replace its report; choose another folder",
            out.display()
        )));
    }
    let mut variants = vec!["baseline".to_string(), "joint".to_string()];
    for u in &cal.unknowns {
        variants.extend(u.values.iter().map(|v| slug(&format!("{}={}", u.path, v))));
    }
    let marked = outdir::is_json_with(
        &out.join("calibration.json"),
        &["study", "samples", "seed", "unknowns"],
    );
    let folder_ok = |name: &str, p: &Path| {
        variants.iter().any(|v| v == name)
            || outdir::is_run_folder(p)
            || std::fs::read_dir(p).is_ok_and(|mut d| d.next().is_none())
    };
    let strangers =
        outdir::strangers_of(out, &["calibration.json", "index.html"], marked, &folder_ok);
    outdir::refuse_strangers(out, &strangers, "a calibration")
}
