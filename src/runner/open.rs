//! A saved run folder as a result: its study as run validated, its cases analysed again
//! (once) and their representatives simulated again, for `report`, `regress`, `compare`,
//! `sign` and `calibrate` ([`super::conclude`], the folder's own summary kept).

use super::RunError;
use super::conclude::{Ending, Record, Summarised, conclude};
use super::result::{RunResult, has_section, report_date};
use super::store::{self, SavedRun};
use super::summary::analyse_case;
use crate::dynamics::LaneKernel;

/// The result of a saved run folder: its cases analysed (once) and their representatives
/// simulated again, for `report`, `regress` and `calibrate`.
pub fn open(dir: &std::path::Path) -> Result<RunResult, RunError> {
    from_saved(store::load_run(dir)?)
}

/// [`open`] on a folder already read.
pub fn from_saved(saved: SavedRun) -> Result<RunResult, RunError> {
    let SavedRun {
        dir,
        study,
        original,
        summary,
        provenance,
        template,
        cases: saved_cases,
    } = saved;
    // the study as run has the overrides applied already
    let study = study.validate_as_run()?;
    let scored = !study.study.expect.is_empty();
    let this_build = provenance.as_ref().is_some_and(written_by_this_build);
    let mut summary = summary;
    let mut recomputed = Vec::new();
    let mut cases = Vec::new();
    for sc in saved_cases {
        // the cases that only the scorecard reads (sweep grid points) only when it does
        if !has_section(&study.study, &sc.id.case) && !scored {
            continue;
        }
        // the study as run: its case's analysis settings are the run.json's
        if let Some(rc) = study.resolved(&sc.id.case) {
            super::recheck::check_settings(&dir, &sc.id, &rc.study.analysis)?;
        }
        let (again, analysed) = analyse_case(&sc.id, &sc.rows);
        drop(sc.rows);
        // summary.json is what the samples give: from this build, exactly (a forged
        // verdict or mean is refused); from another build (whose analysis may differ),
        // the case's statistics are this build's, computed again, and said so
        if let Some(saved) = summary.cases.iter_mut().find(|c| c.name == again.name) {
            let path = dir.join(store::names::SUMMARY);
            match super::recheck::check_case(&path, saved, &again) {
                Ok(()) => {}
                Err(e) if this_build => return Err(e.into()),
                Err(e) => {
                    recomputed.push(e.to_string());
                    super::recheck::take_recomputed(saved, again);
                }
            }
        }
        if let Some(a) = analysed {
            cases.push((sc.id, Some(a)));
        }
    }
    let record = Record {
        original,
        threads: provenance.as_ref().and_then(|p| p.threads).unwrap_or(0),
        report_date: report_date(provenance.as_ref()),
        wall_s: provenance
            .as_ref()
            .and_then(|p| p.wall_time_s)
            .unwrap_or(f64::NAN),
        provenance,
        template,
        computed: 0,
        timing: Default::default(),
        recomputed,
    };
    let ending = Ending {
        out: dir,
        study,
        cases,
        summary: Summarised::Saved(summary),
        traces: true,
        whole: true,
        kernel: LaneKernel::best(),
        pool: None,
    };
    conclude(ending, record)
}

/// Whether `p` names this build as the one that wrote the folder (its version and commit,
/// `git describe`-style with a dirty mark, as provenance.json records them).
fn written_by_this_build(p: &store::Provenance) -> bool {
    p.version == env!("CARGO_PKG_VERSION")
        && p.git_commit.as_deref() == Some(env!("WEARWORK_GIT_COMMIT"))
}
