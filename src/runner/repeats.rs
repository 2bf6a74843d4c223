//! A random-drive case of one realisation per parameter set (`drive.random.realisations`
//! 1, `repeat_sets` K ≥ 2, default min(16, N)): its first K parameter sets run once more
//! with the force's realisation 1, so that the share of W̄'s variance from the
//! realisation can be estimated ([`crate::analysis::realisation::repeats_share`]). The
//! repeats are kept in the case's `repeats.csv` (samples.csv's columns with `realisation`
//! after `index`; `index` is the parameter set), never in samples.csv nor in the pdf.
//! They are made by whoever completes the case (a whole run, or `merge`), once: a folder
//! whose repeats.csv holds them all is read, not simulated again; each row is a pure
//! function of the study and its set (the same for any thread count and shard split).

use super::RunError;
use super::plan::PreparedCase;
use super::sample::rows_of;
use super::store::csv::{Layout, Row};
use super::store::{self, CaseIdentity};
use crate::dynamics::LaneKernel;
use crate::study::ResolvedCase;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The realisation of a repeat.
pub const REALISATION: u64 = 1;

/// A case's repeats: their rows (set order) and, when they were simulated here, the file
/// to write.
pub(super) struct Repeats {
    /// Row k: parameter set k's run with realisation 1.
    pub(super) rows: Vec<Row>,
    /// repeats.csv's path and bytes (None: read from the folder).
    pub(super) write: Option<(PathBuf, Vec<u8>)>,
}

/// repeats.csv's header: the case's columns with `realisation` after `index`.
pub fn header(id: &CaseIdentity) -> String {
    let mut c = id.columns.clone();
    c.insert(1.min(c.len()), "realisation".into());
    c.join(",")
}

/// A repeat's line: its row's line with the realisation after the index.
fn line(row: &Row) -> String {
    match row.line.split_once(',') {
        Some((i, rest)) => format!("{i},{REALISATION},{rest}"),
        None => row.line.clone(),
    }
}

/// The bytes of repeats.csv.
fn bytes(id: &CaseIdentity, rows: &[Row]) -> Vec<u8> {
    let mut s = header(id);
    s.push('\n');
    for r in rows {
        s.push_str(&line(r));
        s.push('\n');
    }
    s.into_bytes()
}

/// The K repeats a folder's repeats.csv holds, in set order; None when it is missing,
/// unreadable or not exactly sets 0..K of this case (they are then simulated again).
fn read(path: &Path, id: &CaseIdentity, k: u64) -> Option<Vec<Row>> {
    let text = store::read::text(path).ok()?;
    let layout = Layout::of(id).ok()?;
    let mut lines = text.split('\n');
    if lines.next()? != header(id) {
        return None;
    }
    let mut rows = Vec::new();
    for l in lines.filter(|l| !l.is_empty()) {
        let (i, rest) = l.split_once(',')?;
        let (r, rest) = rest.split_once(',')?;
        if r != REALISATION.to_string() {
            return None;
        }
        let mut row = Row::parse(&format!("{i},{rest}"), layout).ok()?;
        if row.index != rows.len() as u64 {
            return None;
        }
        row.line = format!("{i},{rest}");
        rows.push(row);
    }
    (rows.len() as u64 == k && text.ends_with('\n')).then_some(rows)
}

/// The repeats of case `id` (resolved as `rc`) in the run folder `out`: None when the case
/// has none (not a random drive, R > 1, K < 2, an analytic model); read from its
/// repeats.csv when that holds them, else simulated on `kernel` (on the current rayon
/// pool, in lane batches, collected in set order).
pub(super) fn repeats(
    out: &Path,
    rc: &Arc<ResolvedCase>,
    id: &CaseIdentity,
    kernel: LaneKernel,
) -> Result<Option<Repeats>, RunError> {
    let k = rc.repeat_sets(id.sets());
    if k < 2 || id.r() > 1 || !id.model.is_wear_rate() {
        return Ok(None);
    }
    let path = out.join(&id.case).join(store::names::REPEATS);
    if let Some(rows) = read(&path, id, k) {
        return Ok(Some(Repeats { rows, write: None }));
    }
    let plan = crate::sampling::Plan::new(id.design, id.seed, rc.vars.len(), id.sets())
        .map_err(|m| RunError::Options(format!("case `{}`: {m}", id.case)))?;
    let pc = PreparedCase {
        rc: Arc::clone(rc),
        plan,
        id: id.clone(),
        kernel,
        hook: None,
    };
    let sets: Vec<u64> = (0..k).collect();
    let rows: Vec<Row> = {
        use rayon::prelude::*;
        sets.par_chunks(crate::dynamics::BATCH)
            .map(|c| {
                let runs: Vec<(u64, u64)> = c.iter().map(|&i| (i, REALISATION)).collect();
                rows_of(&pc, c, &runs)
            })
            .collect::<Vec<_>>()
            .into_iter()
            .flatten()
            .collect()
    };
    let b = bytes(id, &rows);
    Ok(Some(Repeats {
        rows,
        write: Some((path, b)),
    }))
}
