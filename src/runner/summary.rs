//! The statistics of a run: each case's summary (counts, W̄ statistics, regime fractions)
//! and analysis (verdict, modes, sensitivity, convergence), the test-planning figures
//! (measured test, wear forecast) and the scorecard of the study's expectations.

use super::store::csv::{NO_REGIME, OUTPUTS, Row};
use super::store::{CaseIdentity, CaseSummary, WbarStats};
use crate::analysis;
use crate::analysis::expect::Expectation;
use crate::dynamics::Regime;
use crate::sampling::Design;

/// One case's analysed data: what the analysis read and what it said.
pub struct Analysed {
    /// The case's name.
    pub name: String,
    /// The study's analysis settings.
    pub settings: analysis::AnalysisSettings,
    /// The successful samples, as the analysis sees them.
    pub samples: analysis::Samples,
    /// What the analysis says.
    pub analysis: analysis::CaseAnalysis,
    /// Whether any sample succeeded (a case whose every sample failed is analysed for its
    /// report, but has no statistics in the summary and no place in the scorecard).
    pub has_samples: bool,
}

/// The test-planning figures of each analysed case, added to its summary: the measured
/// result against the predicted W̄ (`measured`) and the wear forecast (`wear_forecast`,
/// without the per-sample volumes).
pub fn add_planning(
    study: &crate::study::schema::Study,
    analysed: &[Analysed],
    cases: &mut [CaseSummary],
) {
    use crate::study::planning;
    for a in analysed.iter().filter(|a| a.has_samples) {
        let Some(cs) = cases.iter_mut().find(|c| c.name == a.name) else {
            continue;
        };
        let Some(case) = study.cases.iter().find(|c| c.name == a.name) else {
            continue;
        };
        if let Some(m) = &case.measured
            && let Some(pos) = planning::measured_position(m, &a.samples.response)
            && let Ok(v) = serde_json::to_value(pos)
        {
            cs.analysis.insert("measured".into(), v);
        }
        if let Some(w) = &study.wear {
            let wbar_w: Vec<f64> = a.samples.response.iter().map(|x| x * 1e-3).collect();
            let mut f = planning::wear_forecast(w, &wbar_w, &a.samples.index, a.settings.seed);
            f.volumes_mm3.clear();
            if let Ok(v) = serde_json::to_value(f) {
                cs.analysis.insert("wear_forecast".into(), v);
            }
        }
    }
}

/// The scorecard of a study's expectations on analysed cases (None without expectations).
pub fn scorecard(
    expect: &[Expectation],
    analysed: &[Analysed],
) -> Option<analysis::expect::Scorecard> {
    scorecard_of(expect, &analysed.iter().collect::<Vec<_>>())
}

/// [`scorecard`] of cases held elsewhere.
pub fn scorecard_of(
    expect: &[Expectation],
    analysed: &[&Analysed],
) -> Option<analysis::expect::Scorecard> {
    if expect.is_empty() {
        return None;
    }
    let data: Vec<analysis::expect::CaseData> = analysed
        .iter()
        .filter(|a| a.has_samples)
        .map(|a| analysis::expect::CaseData {
            name: &a.name,
            samples: &a.samples,
            analysis: &a.analysis,
            settings: &a.settings,
        })
        .collect();
    Some(analysis::expect::evaluate(expect, &data))
}

/// The summary of one case's rows (index order), and for a whole (not shard) run its
/// analysed data. The analysis runs here, once per case.
pub fn analyse_case(id: &CaseIdentity, rows: &[Row]) -> (CaseSummary, Option<Analysed>) {
    let ok: Vec<&Row> = rows.iter().filter(|r| r.error.is_empty()).collect();
    // W̄ statistics in mW (none for an analytic test model, whose response is not a W̄)
    let mut w: Vec<f64> = ok.iter().map(|r| r.wbar_w * 1e3).collect();
    let wbar_mw = if w.is_empty() || !id.model.is_wear_rate() {
        None
    } else {
        let mean = w.iter().sum::<f64>() / w.len() as f64;
        w.sort_by(f64::total_cmp);
        let n = w.len();
        let median = if n % 2 == 1 {
            w[n / 2]
        } else {
            0.5 * (w[n / 2 - 1] + w[n / 2])
        };
        Some(WbarStats {
            min: w[0],
            median,
            mean,
            max: w[n - 1],
        })
    };
    let regimes = analysis::REGIMES
        .iter()
        .map(|name| {
            let k = ok
                .iter()
                .filter(|r| r.regime.is_some_and(|g| g.as_str() == *name))
                .count();
            (
                name.to_string(),
                if ok.is_empty() {
                    0.0
                } else {
                    k as f64 / ok.len() as f64
                },
            )
        })
        .collect();
    let mut analysis = serde_json::Map::new();
    let mut analysed = None;
    if id.shard.is_none() {
        let (samples, saltelli) = analysis_input(id, rows);
        let a = analysis::analyse(&id.analysis, &samples, saltelli.as_ref());
        if !ok.is_empty()
            && let Ok(serde_json::Value::Object(m)) = serde_json::to_value(&a)
        {
            // `regimes` is already a field of the summary
            analysis = m.into_iter().filter(|(k, _)| k != "regimes").collect();
        } else if ok.is_empty() {
            // no statistics, but the verdict (no_verdict) and its reason
            analysis.insert("verdict".into(), a.verdict.clone().into());
            if let Ok(r) = serde_json::to_value(&a.reasons) {
                analysis.insert("reasons".into(), r);
            }
        }
        analysed = Some(Analysed {
            name: id.case.clone(),
            settings: id.analysis.clone(),
            samples,
            analysis: a,
            has_samples: !ok.is_empty(),
        });
    }
    let summary = CaseSummary {
        name: id.case.clone(),
        design: id.design.as_str().to_string(),
        seed: id.seed,
        samples: id.samples,
        done: rows.len() as u64,
        failed: (rows.len() - ok.len()) as u64,
        wbar_mw,
        regimes,
        analysis,
    };
    (summary, analysed)
}

/// What the analysis reads from a case's rows (index order): the successful samples, and
/// for a Saltelli design the A, B and AB_i responses (the pdf uses the A and B rows, which
/// are independent draws of the inputs; AB_i rows mix them).
pub fn analysis_input(
    id: &CaseIdentity,
    rows: &[Row],
) -> (analysis::Samples, Option<analysis::SaltelliRuns>) {
    let n_inputs = id.columns.len() - 3 - OUTPUTS.len() - 1;
    let names: Vec<String> = id.columns[1..=n_inputs].to_vec();
    let width = n_inputs as u64 + 2;
    let saltelli = id.design == Design::Saltelli;
    // W̄ in mW for the rig; an analytic model's value as it is
    let scale = id.model.response_scale();
    let regimes = id.model.is_wear_rate().then(Vec::new);
    let role = |r: &Row| {
        if saltelli {
            (r.index % width) as usize
        } else {
            0
        }
    };
    let mut s = analysis::Samples {
        names,
        inputs: vec![Vec::new(); n_inputs],
        e: regimes.as_ref().map(|_| Vec::new()),
        regimes,
        failed: rows.iter().filter(|r| !r.error.is_empty()).count(),
        first_error: rows
            .iter()
            .find(|r| !r.error.is_empty())
            .map(|r| format!("sample {}: {}", r.index, r.error)),
        ..Default::default()
    };
    for r in rows.iter().filter(|r| r.error.is_empty() && role(r) <= 1) {
        s.index.push(r.index);
        for (c, x) in s.inputs.iter_mut().zip(&r.inputs) {
            c.push(*x);
        }
        if let Some(e) = s.e.as_mut() {
            e.push(r.e);
        }
        if let Some(g) = s.regimes.as_mut() {
            g.push(r.regime.map_or(NO_REGIME, Regime::as_str).to_string());
        }
        s.response.push(r.wbar_w * scale);
    }
    let runs = saltelli.then(|| {
        let base = (id.samples / width) as usize;
        let mut ya = vec![f64::NAN; base];
        let mut yb = vec![f64::NAN; base];
        let mut yab = vec![vec![f64::NAN; base]; n_inputs];
        for r in rows.iter().filter(|r| r.error.is_empty()) {
            let (k, j) = ((r.index / width) as usize, (r.index % width) as usize);
            let y = r.wbar_w * scale;
            match j {
                0 => ya[k] = y,
                1 => yb[k] = y,
                _ => yab[j - 2][k] = y,
            }
        }
        analysis::SaltelliRuns { ya, yb, yab }
    });
    (s, runs)
}
