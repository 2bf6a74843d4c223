//! One sample's row of the CSV (a pure function of the case and the index): its inputs
//! from the design, the caller's change of it ([`SampleHook`]), the analytic model
//! evaluated or the rig simulated (the rig's samples side by side in SIMD lanes).

use super::plan::{PreparedCase, set_values};
use super::result::predicted_whirl_n;
use super::store;
use super::store::csv::Row;
use crate::dynamics;

#[cfg(doc)]
use super::plan::SampleHook;

/// Simulate one sample: its row of the CSV (a pure function of the case and the index).
pub fn sample_row(pc: &PreparedCase, index: u64) -> Row {
    sample_rows(pc, &[index])
        .pop()
        .unwrap_or_else(|| unreachable!("one index in, one row out"))
}

/// What a sample needs before the batch runs: its row already (an analytic model's, or a
/// failure), or its parameters to simulate.
enum Todo {
    Done(Row),
    Sim(u64, Vec<f64>, Box<dynamics::Params>),
}

/// The rows of several samples, in the order of `indices`; the rig's samples are
/// simulated side by side on the case's lane kernel ([`dynamics::simulate_batch_on`],
/// [`PreparedCase::kernel`]), each row identical to the one [`sample_row`] gives alone.
pub fn sample_rows(pc: &PreparedCase, indices: &[u64]) -> Vec<Row> {
    let runs: Vec<(u64, u64)> = indices.iter().map(|&i| pc.id.run_of(i)).collect();
    rows_of(pc, indices, &runs)
        .into_iter()
        // several realisations per set: the row's set and realisation after its index
        .map(|mut r| {
            store::runs::with_run(&mut r.line, r.index, &pc.id);
            r
        })
        .collect()
}

/// The rows of runs `indices`, run k being parameter set `runs[k].0` with the random
/// force's realisation `runs[k].1` (a sample's own: [`sample_rows`]; a repeat's:
/// [`super::repeats`]).
pub(super) fn rows_of(pc: &PreparedCase, indices: &[u64], runs: &[(u64, u64)]) -> Vec<Row> {
    // each input in its column's unit (converted once, here)
    let columns = store::units::input_columns(&pc.rc);
    // the rig's failed rows leave every support's cells empty too
    let shape = (
        true,
        store::csv::Layout::of(&pc.id).map_or(0, |l| l.supports),
    );
    let todo: Vec<Todo> = indices
        .iter()
        .zip(runs)
        .map(|(&index, &(set, realisation))| {
            let values = set_values(pc, set);
            let failed = |msg| Todo::Done(Row::failed(index, &columns, &values, shape, msg));
            let model = &pc.rc.study.model;
            if model.inputs().is_some() {
                let mut x = values.clone();
                if let Some(h) = &pc.hook
                    && let Err(msg) = h.inputs(index, &mut x)
                {
                    return failed(msg);
                }
                if let Some(y) = model.evaluate(&x) {
                    return Todo::Done(Row::analytic(index, values, y));
                }
            }
            match pc.rc.params(&values) {
                Ok(mut p) => {
                    // a random drive's realisation is the run's: its set's, realisation r
                    p.drive.set_run(set, realisation);
                    match pc.hook.as_ref().map(|h| h.params(index, &mut p)) {
                        Some(Err(msg)) => failed(msg),
                        _ => Todo::Sim(index, values, Box::new(p)),
                    }
                }
                Err(msg) => failed(msg),
            }
        })
        .collect();
    let params: Vec<&dynamics::Params> = todo
        .iter()
        .filter_map(|t| match t {
            Todo::Sim(_, _, p) => Some(&**p),
            Todo::Done(_) => None,
        })
        .collect();
    let mut runs = dynamics::simulate_batch_on(pc.kernel, &params).into_iter();
    todo.into_iter()
        .map(|t| match t {
            Todo::Done(row) => row,
            Todo::Sim(index, values, p) => match runs.next() {
                Some(Ok(r)) => {
                    let mut row = Row::ok(
                        index,
                        &columns,
                        &values,
                        p.contact.x0.hypot(p.contact.y0),
                        &r.outputs,
                    );
                    if r.outputs.regime == dynamics::Regime::Rubbing {
                        // the whirl check's prediction, while the parameters are at hand
                        row.whirl_n = Some(
                            predicted_whirl_n(&p, r.outputs.orbit_turns_per_cycle)
                                .unwrap_or(f64::NAN),
                        );
                    }
                    row
                }
                Some(Err(err)) => Row::failed(index, &columns, &values, shape, err.to_string()),
                None => unreachable!("one run per simulated sample"),
            },
        })
        .collect()
}
