//! The one-at-a-time part of a calibration: the study as written, then each unknown of
//! `calibration.unknowns` at each of its values, every other value as written.

use super::variant::{
    CalibrateOptions, SaveRun, json_value, run_variant, scalar_json, shown, slug,
};
use crate::analysis::expect::Scorecard;
use crate::runner::RunError;
use crate::runner::calibration::{UnknownResult, Variant};
use crate::study::LoadedStudy;

/// The one-at-a-time part: the baseline, then each unknown at each value (a value equal
/// to the study's, or one already run, is not run again); an unknown's numeric values
/// sorted, the baseline among them.
pub fn one_at_a_time<E: From<RunError>>(
    study: &LoadedStudy,
    opts: &CalibrateOptions,
    save: SaveRun<'_, E>,
    samples: u64,
) -> Result<(Variant, Vec<UnknownResult>), E> {
    let st = &study.study;
    let Some(cal) = &st.calibration else {
        return Ok((
            Variant {
                dir: String::new(),
                set: String::new(),
                scorecard: Scorecard::default(),
            },
            Vec::new(),
        ));
    };
    let tree = json_value("the study", st)?;
    let total = 1 + cal.unknowns.iter().map(|u| u.values.len()).sum::<usize>();
    let mut k = 1;
    let say = |k: usize, what: &str, sc: &Scorecard| {
        if opts.progress {
            eprintln!("[{k}/{total}] {what}: {}", sc.summary_line());
        }
    };
    let baseline = run_variant(study, opts, save, samples, "baseline", Vec::new())?;
    say(k, "the study as written", &baseline.scorecard);
    let mut unknowns = Vec::new();
    for u in &cal.unknowns {
        let path = crate::study::tree_path(&u.path);
        let base_v = crate::study::tree_get(&tree, &path).unwrap_or(serde_json::Value::Null);
        let mut entries: Vec<(serde_json::Value, Variant)> =
            vec![(base_v.clone(), baseline.clone())];
        for v in &u.values {
            k += 1;
            let vj = scalar_json(v)?;
            let same = match (&vj, &base_v) {
                (serde_json::Value::Number(a), serde_json::Value::Number(b)) => {
                    a.as_f64() == b.as_f64()
                }
                (a, b) => a == b,
            };
            if same || entries.iter().any(|(e, _)| *e == vj) {
                continue;
            }
            let dir = slug(&format!("{}={}", u.path, v));
            let var = run_variant(
                study,
                opts,
                save,
                samples,
                &dir,
                vec![(u.path.clone(), v.clone())],
            )?;
            say(k, &format!("{} = {v}", u.path), &var.scorecard);
            entries.push((vj, var));
        }
        let numeric = entries.iter().all(|(v, _)| v.is_number());
        if numeric {
            entries.sort_by(|a, b| {
                a.0.as_f64()
                    .unwrap_or(0.0)
                    .total_cmp(&b.0.as_f64().unwrap_or(0.0))
            });
        }
        let baseline_index = entries
            .iter()
            .position(|(_, v)| v.dir == "baseline")
            .unwrap_or(0);
        unknowns.push(UnknownResult {
            path: u.path.clone(),
            what: u.what.clone(),
            unit: u.unit.clone(),
            bounds: u.bounds.clone(),
            why: u.why.clone(),
            choice: u.choice.clone(),
            baseline: shown(&base_v, u.scale),
            values: entries.iter().map(|(v, _)| shown(v, u.scale)).collect(),
            baseline_index,
            variants: entries.into_iter().map(|(_, v)| v).collect(),
        });
    }
    Ok((baseline, unknowns))
}
