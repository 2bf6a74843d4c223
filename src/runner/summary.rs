//! The statistics of a run: each case's summary (counts, W̄ statistics, regime fractions)
//! and analysis (verdict, modes, sensitivity, convergence), the test-planning figures
//! (measured test, wear forecast) and the scorecard of the study's expectations.

use super::store::csv::{Layout, NO_REGIME, Row};
use super::store::files::{CaseStats, SavedRepresentative};
use super::store::{CaseIdentity, CaseSummary, SweepAxis, SweepPoint, SweepSummary, WbarStats};
use crate::analysis;
use crate::analysis::expect::Expectation;
use crate::analysis::planning::WearForecast;
use crate::analysis::verdict::Decision;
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
    /// For the rig: each analysed sample's mean normal force over all time (N) and orbit
    /// turns per drive cycle, in `samples` order (what the whirl check reads,
    /// `analysis::whirl`); empty for an analytic model.
    pub whirl_outputs: Vec<(f64, f64)>,
    /// The whirl force balance's predicted mean normal force (N) of each analysed
    /// sample, in `samples` order, where the run computed it beside the simulation
    /// (`Some(None)`: no solution); None where it was not (rows read from a file, samples
    /// that do not rub): the whirl check computes those itself.
    pub whirl_predicted: Vec<Option<Option<f64>>>,
    /// For the rig: each analysed sample's motion features, in `samples` order (what its
    /// regime label is decided on, and what the report's motion-feature figure plots);
    /// empty for an analytic model.
    pub motion: Vec<crate::dynamics::MotionFeatures>,
    /// The case's test planning (measured result, wear forecast), once [`plan_case`] has
    /// computed it (a case with samples of a study that asks for it).
    pub planning: analysis::planning::CasePlanning,
    /// For a rig with several supports: each support's statistics over the successful
    /// samples (the wear specimen first, [`super::store::supports`]); empty for one
    /// support.
    pub supports: Vec<SupportStats>,
}

/// One support's W̄ and motion types over a case's successful samples.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportStats {
    /// The support's name.
    pub name: String,
    /// Whether it is the wear specimen (the one the verdict and the pdf use).
    pub wear_specimen: bool,
    /// Samples counted (the successful ones).
    pub samples: usize,
    /// W̄ at it (mW): mean, 5 % quantile, median, 95 % quantile (type 7,
    /// `analysis::stats::quantile`).
    pub wbar_mw: [f64; 4],
    /// The mean fraction of the window in contact with it.
    pub contact_mean: f64,
    /// Samples with any contact with it (contact fraction above 0).
    pub touched: usize,
    /// The share of the samples in each motion regime at it, in [`Regime::ALL`] order.
    pub regimes: Vec<(Regime, f64)>,
}

/// Each support's statistics over the successful rows `ok` (index order) of a case
/// whose header `columns` has per-support columns; empty for a one-support rig or when
/// there is no successful row.
pub fn support_stats(columns: &[String], ok: &[&Row]) -> Vec<SupportStats> {
    let Some(names) = super::store::supports::names_in_header(columns) else {
        return Vec::new();
    };
    if ok.is_empty() || ok.iter().any(|r| r.supports.len() != names.len()) {
        return Vec::new();
    }
    names
        .into_iter()
        .enumerate()
        .map(|(j, name)| {
            let mut w: Vec<f64> = ok.iter().map(|r| r.supports[j].wbar_mw).collect();
            let contact: Vec<f64> = ok.iter().map(|r| r.supports[j].contact_fraction).collect();
            let mean = analysis::stats::mean(&w);
            w.sort_by(f64::total_cmp);
            let q = |p| analysis::stats::quantile(&w, p);
            SupportStats {
                name,
                wear_specimen: j == 0,
                samples: ok.len(),
                wbar_mw: [mean, q(0.05), q(0.5), q(0.95)],
                contact_mean: analysis::stats::mean(&contact),
                touched: contact.iter().filter(|c| **c > 0.0).count(),
                regimes: Regime::ALL
                    .into_iter()
                    .map(|g| {
                        let k = ok.iter().filter(|r| r.supports[j].regime == g).count();
                        (g, k as f64 / ok.len() as f64)
                    })
                    .collect(),
            }
        })
        .collect()
}

/// The mean normal force over all time (N) and the orbit turns per cycle of the rows of
/// `index` (the analysed samples); empty unless every one of them has the rig's outputs.
fn whirl_outputs(rows: &[Row], index: &[u64]) -> Vec<(f64, f64)> {
    use super::store::csv::OUTPUTS;
    let col = |n: &str| OUTPUTS.iter().position(|c| *c == n);
    let (Some(f), Some(t)) = (col("fn_mean_all_n"), col("orbit_turns_per_cycle")) else {
        return Vec::new();
    };
    let by: std::collections::HashMap<u64, &Row> = rows.iter().map(|r| (r.index, r)).collect();
    let out: Option<Vec<(f64, f64)>> = index
        .iter()
        .map(|i| {
            let r = by.get(i)?;
            Some((*r.outputs.get(f)?, *r.outputs.get(t)?))
        })
        .collect();
    out.unwrap_or_default()
}

/// The motion features of one row (None unless it has the rig's outputs,
/// [`super::store::csv::OUTPUTS`]): the one reader of them, for the labels' figure
/// ([`motion_features`]) and the verdict's motion rule ([`motion_columns`]).
fn motion_of(r: &Row) -> Option<crate::dynamics::MotionFeatures> {
    use super::store::csv::OUTPUTS;
    use crate::dynamics::{MotionFeatures, regime::Motion};
    let v = |name: &str| {
        let at = OUTPUTS.iter().position(|c| *c == name)?;
        r.outputs.get(at).copied()
    };
    Some(MotionFeatures {
        motion: Motion {
            contact: v("contact_fraction")?,
            stick: v("stick_fraction")?,
            slide_speed: v("sliding_speed_m_s")?,
            impact_speed: v("impact_speed_m_s")?,
            turns_per_cycle: v("orbit_turns_per_cycle")?,
        },
        impacts_per_cycle: v("impacts_per_cycle")?,
    })
}

/// The motion features of the rows of `index` (the analysed samples), in that order;
/// empty unless every one of them has the rig's outputs.
fn motion_features(rows: &[Row], index: &[u64]) -> Vec<crate::dynamics::MotionFeatures> {
    let by: std::collections::HashMap<u64, &Row> = rows.iter().map(|r| (r.index, r)).collect();
    let out: Option<Vec<_>> = index.iter().map(|i| motion_of(by.get(i)?)).collect();
    out.unwrap_or_default()
}

/// The whirl predictions the run computed for the rows of `index` (the analysed
/// samples), in that order ([`Row::whirl_n`]; NaN: no solution).
fn whirl_predicted(rows: &[Row], index: &[u64]) -> Vec<Option<Option<f64>>> {
    // rows and index are both in index order: one merge pass
    let mut it = rows.iter().peekable();
    index
        .iter()
        .map(|&i| {
            while it.peek().is_some_and(|r| r.index < i) {
                it.next();
            }
            it.peek()
                .filter(|r| r.index == i)
                .and_then(|r| r.whirl_n)
                .map(|v| v.is_finite().then_some(v))
        })
        .collect()
}

/// The test planning of an analysed case ([`analysis::planning::plan`]: the measured
/// result against the predicted W̄, the wear forecast with its figure's histogram and
/// KDE), kept in `a.planning` for the report; nothing for a case without samples or an
/// analytic model (whose response is not a W̄).
pub fn plan_case(study: &crate::study::schema::Study, a: &mut Analysed) {
    use analysis::planning::{MeasuredInput, WearInput, plan};
    if !a.has_samples || !super::store::ModelKind::of(&study.model).is_wear_rate() {
        return;
    }
    let measured = study
        .cases
        .iter()
        .find(|c| c.name == a.name)
        .and_then(|c| c.measured.as_ref())
        .map(|m| MeasuredInput {
            wbar_mw: m.wbar_mw,
            uncertainty_mw: m.uncertainty_mw,
            note: &m.note,
        });
    let wear = study.wear.as_ref().map(|w| WearInput {
        k: &w.k,
        duration_h: w.duration_h,
    });
    a.planning = plan(
        measured,
        wear,
        &a.samples.response,
        &a.samples.index,
        a.settings.seed,
    );
}

/// The test planning of each analysed case ([`plan_case`]), added to its summary: the
/// measured result against the predicted W̄ (`measured`) and the wear forecast
/// (`wear_forecast`, without the per-sample volumes).
pub fn add_planning(
    study: &crate::study::schema::Study,
    analysed: &mut [Analysed],
    cases: &mut [CaseSummary],
) {
    for a in analysed.iter_mut().filter(|a| a.has_samples) {
        plan_case(study, a);
        let Some(cs) = cases.iter_mut().find(|c| c.name == a.name) else {
            continue;
        };
        cs.measured = a.planning.measured.clone();
        cs.wear_forecast = a.planning.wear.as_ref().map(|w| WearForecast {
            volumes_mm3: Vec::new(),
            ..w.forecast.clone()
        });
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
    // W̄ statistics in mW, the rows' unit (none for an analytic test model, whose response
    // is not a W̄)
    let mut w: Vec<f64> = ok.iter().map(|r| r.response).collect();
    let wbar_mw = if w.is_empty() || !id.model.is_wear_rate() {
        None
    } else {
        let mean = analysis::stats::mean(&w);
        w.sort_by(f64::total_cmp);
        Some(WbarStats {
            min: w[0],
            median: analysis::stats::quantile(&w, 0.5),
            mean,
            max: w[w.len() - 1],
        })
    };
    let regimes = Regime::ALL
        .into_iter()
        .map(|g| {
            let k = ok.iter().filter(|r| r.regime == Some(g)).count();
            let f = if ok.is_empty() {
                0.0
            } else {
                k as f64 / ok.len() as f64
            };
            (g, f)
        })
        .collect();
    let mut summary = CaseSummary {
        name: id.case.clone(),
        design: id.design.as_str().to_string(),
        seed: id.seed,
        samples: id.samples,
        realisations: id.r(),
        done: rows.len() as u64,
        failed: (rows.len() - ok.len()) as u64,
        wbar_mw,
        regimes,
        decision: None,
        stats: None,
        measured: None,
        wear_forecast: None,
        drift: None,
        batch_se: batch_se(id, &ok),
        realisation_share: None,
    };
    if id.shard.is_some() {
        return (summary, None);
    }
    summary.realisation_share = anova_share(id, rows);
    let (samples, saltelli) = analysis_input(id, rows);
    let a = analysis::analyse(&id.analysis, &samples, saltelli.as_ref());
    // no successful sample: no statistics, but the verdict (no verdict) and its reason
    summary.decision = Some(Decision {
        verdict: a.verdict,
        reasons: a.reasons.clone(),
        settings: a.rule_settings.clone(),
    });
    if !ok.is_empty() {
        summary.stats = Some(case_stats(id, &a));
    }
    let whirl_outputs = if id.model.is_wear_rate() {
        whirl_outputs(rows, &samples.index)
    } else {
        Vec::new()
    };
    let whirl_predicted = if whirl_outputs.is_empty() {
        Vec::new()
    } else {
        whirl_predicted(rows, &samples.index)
    };
    let motion = if id.model.is_wear_rate() {
        motion_features(rows, &samples.index)
    } else {
        Vec::new()
    };
    let analysed = Analysed {
        name: id.case.clone(),
        motion,
        settings: id.analysis.clone(),
        samples,
        analysis: a,
        has_samples: !ok.is_empty(),
        whirl_outputs,
        whirl_predicted,
        planning: Default::default(),
        supports: support_stats(&id.columns, &ok),
    };
    (summary, Some(analysed))
}

/// The rig's successful rows `ok` against the study's limit on the relative standard
/// error of W̄ (`analysis.batch_se_max_pct`); None for an analytic model, and for rows
/// saved without the `wbar_se_pct` column (a folder written before it).
fn batch_se(id: &CaseIdentity, ok: &[&Row]) -> Option<analysis::batch_se::BatchSe> {
    if !id.model.is_wear_rate() {
        return None;
    }
    let se: Option<Vec<(u64, f64)>> = ok
        .iter()
        .map(|r| r.wbar_se_pct.map(|v| (r.index, v)))
        .collect();
    analysis::batch_se::check(&se?, id.analysis.batch_se_max_pct)
}

/// A random drive's share of W̄'s variance from the force's realisation, for a case of
/// R ≥ 2 realisations per set (its rows in run order, a failed run's W̄ NaN:
/// [`analysis::realisation::anova_share`], bootstrapped from the case's seed).
fn anova_share(id: &CaseIdentity, rows: &[Row]) -> Option<analysis::realisation::Share> {
    if id.r() < 2 || !id.model.is_wear_rate() {
        return None;
    }
    let mut w = vec![f64::NAN; id.samples as usize];
    for r in rows.iter().filter(|r| r.error.is_empty()) {
        if let Some(x) = w.get_mut(r.index as usize) {
            *x = r.response;
        }
    }
    analysis::realisation::anova_share(&w, id.r() as usize, id.seed)
}

/// The share from a case of one realisation per set and its repeats (`repeats[k]`: set
/// k's second run): [`analysis::realisation::repeats_share`] over its analysed rows.
pub fn repeats_share(
    id: &CaseIdentity,
    a: &Analysed,
    repeats: &[Row],
) -> Option<analysis::realisation::Share> {
    let mut w = vec![f64::NAN; id.samples as usize];
    for (&i, &x) in a.samples.index.iter().zip(&a.samples.response) {
        if let Some(v) = w.get_mut(i as usize) {
            *v = x;
        }
    }
    let again: Vec<f64> = repeats
        .iter()
        .map(|r| {
            if r.error.is_empty() {
                r.response
            } else {
                f64::NAN
            }
        })
        .collect();
    analysis::realisation::repeats_share(&w, &again, id.seed)
}

/// The statistics of a case as its summary keeps them: the analysis without its verdict,
/// regimes and the figures' parts, each representative's inputs by column name
/// (`{"f_hz": 15.9, "g_mm": 0.93}`) and its response named for what it is (`wbar_mw` for
/// the rig, `y` for an analytic model).
fn case_stats(id: &CaseIdentity, a: &analysis::CaseAnalysis) -> CaseStats {
    let rig = id.model.is_wear_rate();
    let column = |name: &str| {
        id.variables
            .iter()
            .position(|v| v == name)
            .and_then(|j| id.columns.get(1 + j))
            .cloned()
            .unwrap_or_else(|| name.to_string())
    };
    let representatives = a
        .representatives
        .iter()
        .map(|r| SavedRepresentative {
            index: r.index,
            inputs: r.inputs.iter().map(|(n, v)| (column(n), *v)).collect(),
            label: r.label.clone(),
            regime: r.regime.clone(),
            role: r.role,
            wbar_mw: rig.then_some(r.wbar),
            y: (!rig).then_some(r.wbar),
        })
        .collect();
    CaseStats::of(a, representatives)
}

/// What the analysis reads from a case's rows (index order): the successful samples, and
/// for a Saltelli design the A, B and AB_i responses (the pdf uses the A and B rows, which
/// are independent draws of the inputs; AB_i rows mix them).
pub fn analysis_input(
    id: &CaseIdentity,
    rows: &[Row],
) -> (analysis::Samples, Option<analysis::SaltelliRuns>) {
    // (a header too short for its model is refused when the rows are read)
    let n_inputs = Layout::of(id).map_or(0, |l| l.n_inputs);
    let names: Vec<String> = id.variables.iter().take(n_inputs).cloned().collect();
    let width = n_inputs as u64 + 2;
    let saltelli = id.design == Design::Saltelli;
    // the rows' numbers as they are: W̄ in mW for the rig, an analytic model's value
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
        runs_per_set: id.r() as usize,
        ..Default::default()
    };
    for r in rows.iter().filter(|r| r.error.is_empty() && role(r) <= 1) {
        s.index.push(r.index);
        for (c, x) in s.inputs.iter_mut().zip(&r.inputs) {
            c.push(*x);
        }
        if let Some(e) = s.e.as_mut() {
            e.push(r.e.unwrap_or(f64::NAN));
        }
        if let Some(g) = s.regimes.as_mut() {
            g.push(r.regime.map_or(NO_REGIME, Regime::as_str).to_string());
        }
        s.response.push(r.response);
    }
    if s.regimes.is_some() {
        s.motion = motion_columns(rows.iter().filter(|r| r.error.is_empty() && role(r) <= 1));
    }
    let runs = saltelli.then(|| {
        let base = (id.samples / width) as usize;
        let mut ya = vec![f64::NAN; base];
        let mut yb = vec![f64::NAN; base];
        let mut yab = vec![vec![f64::NAN; base]; n_inputs];
        for r in rows.iter().filter(|r| r.error.is_empty()) {
            let (k, j) = ((r.index / width) as usize, (r.index % width) as usize);
            let y = r.response;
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

/// The motion features of the rows by feature ([`motion_of`], in
/// [`analysis::verdict::MotionFeature::ALL`] order; the speed ratio NaN without impacts).
/// Empty when a row has not the rig's outputs.
fn motion_columns<'a>(rows: impl Iterator<Item = &'a Row>) -> analysis::verdict::MotionColumns {
    use analysis::verdict::MotionFeature as F;
    let Some(features) = rows.map(motion_of).collect::<Option<Vec<_>>>() else {
        return Vec::new();
    };
    F::ALL
        .iter()
        .map(|f| (*f, features.iter().map(|m| f.of(m)).collect()))
        .collect()
}

/// The sweeps of a whole run's summary: per sweep of the study its axes (column names and
/// display units, the grid's values converted) and per grid point the verdict and the
/// statistics the report's sweep section shows, from the points' case summaries. Empty
/// for a study without sweeps.
pub fn sweeps(study: &crate::study::schema::Study, cases: &[CaseSummary]) -> Vec<SweepSummary> {
    use super::store::units::input_column;
    let analytic = study.model.inputs().is_some();
    // by name, once (a search per grid point is quadratic in a sweep of 10 000 points)
    let mut by_name: std::collections::HashMap<&str, &CaseSummary> =
        std::collections::HashMap::new();
    for c in cases {
        by_name.entry(c.name.as_str()).or_insert(c);
    }
    study
        .sweeps
        .iter()
        .map(|sw| {
            // an axis named by the case's own short name is the path it stands for
            let base = study.cases.iter().find(|c| c.name == sw.case);
            let columns: Vec<_> = sw
                .grid
                .iter()
                .map(|(k, _)| {
                    let path =
                        base.map_or_else(|| crate::study::variable_path(k), |c| c.path_of(k));
                    input_column(k, &path, analytic)
                })
                .collect();
            let axes = sw
                .grid
                .iter()
                .zip(&columns)
                .map(|((k, values), c)| SweepAxis {
                    name: c.column.clone(),
                    variable: k.clone(),
                    unit: c.unit.to_string(),
                    values: values.iter().map(|v| c.display(*v)).collect(),
                })
                .collect();
            let points = sw
                .points()
                .into_iter()
                .map(|p| {
                    let cs = by_name.get(p.case.as_str()).copied();
                    let stats = cs.and_then(|c| c.stats.as_ref());
                    let at =
                        p.at.iter()
                            .zip(&columns)
                            .map(|((_, v), c)| (c.column.clone(), c.display(*v)))
                            .collect();
                    SweepPoint {
                        case: p.case.clone(),
                        at,
                        verdict: cs.and_then(CaseSummary::verdict),
                        modes: stats.map(|s| s.modes as u64),
                        extremes_ratio: stats.map(|s| s.extremes_ratio),
                        median_wbar_mw: cs.and_then(|c| c.wbar_mw.as_ref()).map(|w| w.median),
                        done: cs.map_or(0, |c| c.done),
                        failed: cs.map_or(0, |c| c.failed),
                    }
                })
                .collect();
            SweepSummary {
                name: sw.name.clone(),
                case: sw.case.clone(),
                axes,
                points,
            }
        })
        .collect()
}

#[cfg(test)]
mod support_tests {
    use super::*;
    use crate::runner::store::csv::SupportCells;

    fn row(index: u64, cells: &[(f64, f64, Regime)]) -> Row {
        let mut r = Row::analytic(index, vec![], 1.0);
        r.supports = cells
            .iter()
            .map(|&(w, c, g)| SupportCells {
                wbar_mw: w,
                contact_fraction: c,
                impacts_per_cycle: 0.0,
                regime: g,
            })
            .collect();
        r
    }

    /// Each support's W̄ statistics and motion shares are its own cells', in header
    /// order; a support untouched in every sample counts no touched sample.
    #[test]
    fn each_support_has_its_own_statistics() {
        let mut columns = vec!["index".to_string(), "regime".into()];
        for n in ["spec", "guide"] {
            columns.extend(crate::runner::store::supports::columns_of(n));
        }
        columns.push("error".into());
        let rows: Vec<Row> = (0..4)
            .map(|i| {
                let w = i as f64;
                let g = if i < 3 {
                    Regime::Rubbing
                } else {
                    Regime::Impacting
                };
                row(i, &[(w, 0.5, g), (0.0, 0.0, Regime::NoContact)])
            })
            .collect();
        let ok: Vec<&Row> = rows.iter().collect();
        let s = support_stats(&columns, &ok);
        assert_eq!(s.len(), 2);
        assert_eq!((s[0].name.as_str(), s[0].wear_specimen), ("spec", true));
        for (a, b) in s[0].wbar_mw.iter().zip([1.5, 0.15, 1.5, 2.85]) {
            assert!((a - b).abs() < 1e-12, "{:?}", s[0].wbar_mw);
        }
        assert_eq!((s[0].touched, s[0].contact_mean), (4, 0.5));
        let share = |st: &SupportStats, g| st.regimes.iter().find(|x| x.0 == g).unwrap().1;
        assert_eq!(share(&s[0], Regime::Rubbing), 0.75);
        assert_eq!(share(&s[0], Regime::Impacting), 0.25);
        assert_eq!((s[1].name.as_str(), s[1].wear_specimen), ("guide", false));
        assert_eq!((s[1].touched, s[1].wbar_mw), (0, [0.0; 4]));
        assert_eq!(share(&s[1], Regime::NoContact), 1.0);
        // a one-support header: none
        let one = vec!["index".to_string(), "regime".into(), "error".into()];
        assert!(support_stats(&one, &ok).is_empty());
    }
}
