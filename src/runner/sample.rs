//! One sample's row of the CSV (a pure function of the case and the index): its inputs
//! from the design, the caller's change of it ([`SampleHook`]), the analytic model
//! evaluated or the rig simulated (the rig's samples side by side in SIMD lanes).

use super::plan::{PreparedCase, sample_values};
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
    // each input in its column's unit (converted once, here)
    let columns = store::units::input_columns(&pc.rc);
    // the rig's failed rows leave every support's cells empty too
    let shape = (
        true,
        store::csv::Layout::of(&pc.id).map_or(0, |l| l.supports),
    );
    let todo: Vec<Todo> = indices
        .iter()
        .map(|&index| {
            let values = sample_values(pc, index);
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
                    // a random drive's realisation is the sample's
                    p.drive.set_sample(index);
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
