//! The keys of summary.json in columns.json: the run's, each case's (counts, regimes,
//! statistics, test planning, drift), the scorecard's and the sweeps' — a table of key,
//! unit and meaning, written out section by section.

mod realisation;
use super::super::csv::Y_COLUMN;
use super::super::{CaseIdentity, FORMAT, Summary};
use super::{Entry, csv_columns, entry};

/// The keys of a case's wear drift (`cases[].drift`, a study with `drift:`; see
/// `crate::runner::drift`).
fn drift_entries(v: &dyn Fn(&str, &str, &str) -> Entry) -> Vec<Entry> {
    let mut e = vec![
        v(
            "drift",
            "",
            "wear drift over the planned test, per stage (a study with `drift:`)",
        ),
        v("drift.duration_h", "h", "planned test duration"),
        v(
            "drift.stages",
            "",
            "number of stages (stage 0: the new-specimen gap)",
        ),
        v("drift.stage_h", "h", "duration of one stage"),
        v("drift.k", "Pa⁻¹", "the wear coefficient as given (text)"),
        v(
            "drift.scar",
            "",
            "the scar model and its parameters, in words",
        ),
        v(
            "drift.end_gap_q05_mm",
            "mm",
            "5 % quantile of the diametral gap at the end of the test",
        ),
        v(
            "drift.end_gap_q50_mm",
            "mm",
            "median diametral gap at the end of the test",
        ),
        v(
            "drift.end_gap_q95_mm",
            "mm",
            "95 % quantile of the diametral gap at the end of the test",
        ),
        v(
            "drift.samples_with_failures",
            "",
            "samples that failed in at least one stage (they add no wear there)",
        ),
        v("drift.stage[]", "", "one entry per stage, in order"),
        v("drift.stage[].stage", "", "stage number"),
        v(
            "drift.stage[].start_h",
            "h",
            "test hours at the start of the stage (the gaps it runs with)",
        ),
        v("drift.stage[].end_h", "h", "test hours at its end"),
        v("drift.stage[].samples", "", "samples of the stage"),
        v(
            "drift.stage[].failed",
            "",
            "samples whose simulation failed in the stage",
        ),
        v(
            "drift.stage[].gap_q05_mm",
            "mm",
            "5 % quantile of the diametral gap the stage runs with",
        ),
        v("drift.stage[].gap_q50_mm", "mm", "median diametral gap"),
        v(
            "drift.stage[].gap_q95_mm",
            "mm",
            "95 % quantile of the diametral gap",
        ),
        v(
            "drift.stage[].growth_q05_mm",
            "mm",
            "5 % quantile of the widening since the new specimens",
        ),
        v("drift.stage[].growth_q50_mm", "mm", "median widening"),
        v(
            "drift.stage[].growth_q95_mm",
            "mm",
            "95 % quantile of the widening",
        ),
        v(
            "drift.stage[].wbar_q05_mw",
            "mW",
            "5 % quantile of W̄ of the successful samples (null without any)",
        ),
        v("drift.stage[].wbar_q50_mw", "mW", "median W̄"),
        v("drift.stage[].wbar_q95_mw", "mW", "95 % quantile of W̄"),
        v(
            "drift.stage[].regimes",
            "",
            "fraction of the successful samples per motion regime (empty for the verification model)",
        ),
        v(
            "drift.stage[].changed_regime",
            "1",
            "fraction of the samples (successful here and at stage 0) in another regime than at stage 0",
        ),
        v("drift.stage[].verdict", "", "the stage's verdict"),
    ];
    for r in crate::analysis::REGIMES {
        e.push(v(
            &format!("drift.stage[].regimes.{r}"),
            "1",
            &format!("fraction of the successful samples of the stage in regime {r}"),
        ));
    }
    e
}

/// How the response is named in summary.json's keys: its unit, the unit of a density of
/// it, its words, and the key of a representative's value.
struct Response {
    r: &'static str,
    inv: &'static str,
    resp: &'static str,
    resp_key: &'static str,
}

/// The keys of summary.json (all that it can hold for this run: the rig's or an analytic
/// model's, its variables, its sweeps).
pub fn summary_keys(summary: &Summary, ids: &[&CaseIdentity]) -> Vec<Entry> {
    let rig = ids.first().is_none_or(|id| id.model.is_wear_rate());
    // the response and its unit
    let resp = if rig {
        Response {
            r: "mW",
            inv: "1/mW",
            resp: "W̄",
            resp_key: "wbar_mw",
        }
    } else {
        Response {
            r: "1",
            inv: "1",
            resp: "the model's value y",
            resp_key: Y_COLUMN,
        }
    };
    let mut e = head_keys();
    e.extend(analysis_keys(&resp, ids));
    e.extend(sensitivity_keys(&resp));
    e.extend(planning_keys(&resp));
    e.extend(realisation::realisation_keys());
    e.extend(expectation_keys());
    e.extend(sweep_keys(summary, resp.resp));
    e.extend(dt_chosen_keys());
    e
}

/// The keys of the step a pilot chose (`time.dt: auto`).
fn dt_chosen_keys() -> Vec<Entry> {
    let d = |k: &str, u: &str, m: &str| entry(format!("dt_chosen{k}"), u, m);
    vec![
        d(
            "",
            "",
            "the time step a pilot chose and its evidence (a study with `time.dt: auto`)",
        ),
        d(".dt", "s", "the step chosen: time.dt of the study as run"),
        d(".samples", "1", "pilot samples per case"),
        d(
            ".tolerance_pct",
            "%",
            "the largest shift of W̄'s mean (its whole 95 % interval) a candidate may show against the smallest",
        ),
        d(
            ".max_dt",
            "s",
            "the largest candidate allowed: max_share_of_limit × the smallest stability limit of the cases",
        ),
        d(".ladder[]", "", "the candidates piloted, smallest first"),
        d(".ladder[].dt", "s", "the candidate step"),
        d(
            ".ladder[].pass",
            "",
            "true when it agrees with the smallest in every case and no scorecard row moves",
        ),
        d(
            ".ladder[].rows_moved[]",
            "",
            "the scorecard rows whose status differs from the smallest's",
        ),
        d(".ladder[].cases[]", "", "each case at this candidate"),
        d(".ladder[].cases[].case", "", "the case's name"),
        d(
            ".ladder[].cases[].verdict",
            "",
            "its verdict on the pilot samples",
        ),
        d(
            ".ladder[].cases[].mean_mw",
            "mW",
            "W̄'s mean on the pilot samples",
        ),
        d(
            ".ladder[].cases[].shift_pct",
            "%",
            "the mean's shift against the smallest candidate (null: not a percentage)",
        ),
        d(
            ".ladder[].cases[].interval_pct[]",
            "%",
            "its 95 % paired bootstrap interval (low, high)",
        ),
        d(
            ".ladder[].cases[].failed",
            "1",
            "samples that failed at this candidate or at the smallest",
        ),
        d(
            ".ladder[].cases[].pass",
            "",
            "true when the case agrees with the smallest (verdict, no more failed samples, the shift's interval within the tolerance)",
        ),
    ]
}

/// The keys of the run and each case's counts and regimes.
fn head_keys() -> Vec<Entry> {
    let mut e = vec![
        entry("format", "1", format!("run-folder format ({FORMAT})")),
        entry("study", "", "the study's name"),
        entry(
            "study_sha256",
            "",
            "SHA-256 of the study file as given (study-original.yaml; hex)",
        ),
        entry(
            "study_as_run_sha256",
            "",
            "SHA-256 of the study as run (study.yaml: the file with every --set override applied; hex)",
        ),
        entry("design", "", "the first case's sampling design"),
        entry("seed", "1", "the first case's sampling seed"),
        entry(
            "overrides[]",
            "",
            "the command line's --set overrides, each NAME=VALUE as typed",
        ),
        entry(
            "shard",
            "",
            "the shard this folder holds (null: the whole run)",
        ),
        entry("shard.index", "1", "which shard, from 0"),
        entry("shard.count", "1", "how many shards"),
        entry("cases[]", "", "every case of the run, one object each"),
        entry("cases[].name", "", "the case's name (its folder)"),
        entry("cases[].design", "", "its sampling design"),
        entry("cases[].seed", "1", "its sampling seed"),
        entry(
            "cases[].samples",
            "1",
            "samples of the whole run (all shards)",
        ),
        entry("cases[].done", "1", "samples in this folder"),
        entry("cases[].failed", "1", "samples whose simulation failed"),
        entry(
            "cases[].wbar_mw",
            "",
            "W̄ statistics of the successful samples (null for an analytic model or when none succeeded)",
        ),
        entry("cases[].wbar_mw.min", "mW", "smallest W̄"),
        entry("cases[].wbar_mw.median", "mW", "median W̄"),
        entry("cases[].wbar_mw.mean", "mW", "mean W̄"),
        entry("cases[].wbar_mw.max", "mW", "largest W̄"),
        entry(
            "cases[].regimes",
            "",
            "fraction of the successful samples in each motion regime",
        ),
    ];
    for g in crate::dynamics::Regime::NAMES {
        e.push(entry(
            format!("cases[].regimes.{g}"),
            "1",
            format!("fraction of the successful samples whose regime is {g}"),
        ));
    }
    e
}

/// The keys of a case's verdict, peaks, dispersion and representatives.
fn analysis_keys(resp: &Response, ids: &[&CaseIdentity]) -> Vec<Entry> {
    let Response {
        r,
        inv,
        resp,
        resp_key,
    } = *resp;
    let v = |k: &str, u: &str, m: &str| entry(format!("cases[].{k}"), u, m);
    let mut e = Vec::new();
    e.extend([
        v(
            "verdict",
            "",
            "the case's verdict: suitable, unsuitable, inconclusive or no_verdict",
        ),
        v("reasons[]", "", "the verdict's rules' outcomes, in order"),
        v("reasons[].rule", "", "the rule's name"),
        v(
            "reasons[].value",
            "as the rule's measure",
            "the measured value the rule compares (null when not finite)",
        ),
        v(
            "reasons[].threshold",
            "as the rule's measure",
            "the rule's threshold",
        ),
        v("reasons[].pass", "", "whether the rule passes"),
        v("reasons[].text", "", "the rule's outcome in words"),
        v("modes", "1", &format!("number of peaks of the pdf of {resp}")),
        v("peaks[]", "", "the pdf's peaks, in ascending order"),
        v("peaks[].x", r, &format!("where the peak is ({resp})")),
        v("peaks[].density", inv, "the pdf at the peak"),
        v(
            "peaks[].prominence",
            inv,
            "the peak's prominence (its height above the higher of its valleys)",
        ),
        v(
            "valley_ratio",
            "1",
            "deepest valley between consecutive peaks / lower peak density (null with fewer than 2 peaks)",
        ),
        v(
            "bimodality_coefficient",
            "1",
            "Sarle's bimodality coefficient (above 5/9 suggests bimodality)",
        ),
        v("dip", "1", "Hartigan's dip statistic D"),
        v(
            "dip_p_value",
            "1",
            "simulated p-value of the dip against the uniform null",
        ),
        v(
            "extremes_ratio",
            "1",
            &format!("max / min of {resp} over the samples"),
        ),
        v(
            "dispersion",
            "",
            &format!("dispersion statistics of {resp}"),
        ),
        v("dispersion.n", "1", "successful samples"),
        v("dispersion.min", r, "smallest value"),
        v("dispersion.max", r, "largest value"),
        v("dispersion.mean", r, "mean"),
        v("dispersion.sd", r, "standard deviation"),
        v("dispersion.cv", "1", "coefficient of variation sd / mean"),
        v("dispersion.extremes_ratio", "1", "max / min"),
        v("dispersion.q05", r, "5 % quantile"),
        v("dispersion.q25", r, "25 % quantile"),
        v("dispersion.q50", r, "median"),
        v("dispersion.q75", r, "75 % quantile"),
        v("dispersion.q95", r, "95 % quantile"),
        v("dispersion.q95_q05", "1", "q95 / q05"),
        v(
            "representatives[]",
            "",
            "the representative samples A, B, C, … (ascending response)",
        ),
        v("representatives[].label", "", "its label (A, B, C, …)"),
        v("representatives[].role", "", "why this sample, in words"),
        v("representatives[].index", "", "its sample index"),
        v(
            &format!("representatives[].{resp_key}"),
            r,
            &format!("its {resp}"),
        ),
        v(
            "representatives[].regime",
            "",
            "its motion regime (empty for an analytic model)",
        ),
        v(
            "representatives[].inputs",
            "",
            "its inputs, by samples.csv column name",
        ),
    ]);
    // each input column of any case, with its unit
    let mut seen = std::collections::BTreeSet::new();
    for id in ids {
        for c in csv_columns(id).into_iter().skip(1).take(id.variables.len()) {
            if seen.insert(c.name.clone()) {
                e.push(entry(
                    format!("cases[].representatives[].inputs.{}", c.name),
                    c.unit,
                    format!("the representative's value of column {}", c.name),
                ));
            }
        }
    }
    e
}

/// The keys of a case's sensitivity indices and convergence.
fn sensitivity_keys(resp: &Response) -> Vec<Entry> {
    let Response { r, resp, .. } = *resp;
    let v = |k: &str, u: &str, m: &str| entry(format!("cases[].{k}"), u, m);
    let mut e = Vec::new();
    e.extend([
        v(
            "sensitivity[]",
            "",
            &format!(
                "sensitivity of {resp} to each random variable (by the study's name), then to e (rig)"
            ),
        ),
        v(
            "sensitivity[].variable",
            "",
            "the variable as the study names it (e: the eccentricity)",
        ),
        v(
            "sensitivity[].spearman",
            "1",
            "Spearman's rank correlation with the response",
        ),
        v(
            "sensitivity[].spearman_ci[]",
            "1",
            "its 95 % bootstrap interval [lo, hi]",
        ),
        v(
            "sensitivity[].prcc",
            "1",
            "partial rank correlation coefficient (null for e)",
        ),
        v(
            "sensitivity[].s1",
            "1",
            "first-order Sobol index from the given sample",
        ),
        v(
            "sensitivity[].s1_saltelli",
            "1",
            "first-order Sobol index from a Saltelli design",
        ),
        v(
            "sensitivity[].s1_ci[]",
            "1",
            "its 95 % bootstrap interval [lo, hi]",
        ),
        v(
            "sensitivity[].st",
            "1",
            "Jansen total-effect index (Saltelli design)",
        ),
        v(
            "sensitivity[].st_ci[]",
            "1",
            "its 95 % bootstrap interval [lo, hi]",
        ),
        v(
            "convergence[]",
            "",
            "statistics over the first n samples, with bootstrap bands, per n",
        ),
        v("convergence[].n", "1", "samples"),
    ]);
    for (k, u, m) in [
        ("mean", r, "mean"),
        ("q05", r, "5 % quantile"),
        ("q50", r, "median"),
        ("q95", r, "95 % quantile"),
        ("extremes_ratio", "1", "max / min"),
    ] {
        e.push(v(
            &format!("convergence[].{k}"),
            "",
            &format!("{m} of {resp} over the first n samples"),
        ));
        e.push(v(&format!("convergence[].{k}.value"), u, "the statistic"));
        e.push(v(
            &format!("convergence[].{k}.lo"),
            u,
            "lower end of its band (5 % bootstrap quantile)",
        ));
        e.push(v(
            &format!("convergence[].{k}.hi"),
            u,
            "upper end of its band (95 % bootstrap quantile)",
        ));
    }
    e
}

/// The keys of a case's histogram and KDE, its measured test and wear forecast, and its drift.
fn planning_keys(resp: &Response) -> Vec<Entry> {
    let Response { r, inv, resp, .. } = *resp;
    let v = |k: &str, u: &str, m: &str| entry(format!("cases[].{k}"), u, m);
    let mut e = Vec::new();
    e.extend([
        v("histogram", "", &format!("histogram of {resp}")),
        v("histogram.edges[]", r, "bin edges"),
        v("histogram.counts[]", "1", "samples per bin"),
        v("histogram.density[]", inv, "density per bin"),
        v(
            "kde",
            "",
            &format!("kernel density estimate of the pdf of {resp}"),
        ),
        v("kde.grid[]", r, "evaluation points"),
        v("kde.density[]", inv, "the pdf at each point"),
        v("kde.bandwidth", r, "the kernel's bandwidth"),
        v("kde.method", "", "how the bandwidth was chosen"),
        v(
            "measured",
            "",
            "the case's measured test against the predicted W̄ (a case with `measured:`)",
        ),
        v("measured.wbar_mw", "mW", "measured W̄"),
        v(
            "measured.uncertainty_mw",
            "mW",
            "its uncertainty ± (null if not given)",
        ),
        v("measured.note", "", "the measurement's note"),
        v(
            "measured.percentile",
            "%",
            "its percentile in the predicted distribution",
        ),
        v(
            "measured.percentile_range[]",
            "%",
            "percentiles of measured ∓ uncertainty [lo, hi]",
        ),
        v(
            "measured.inside_range",
            "",
            "inside [min, max] of the predicted samples",
        ),
        v(
            "measured.inside_90",
            "",
            "inside the central 90 % (5–95 % quantiles)",
        ),
        v("measured.predicted_min_mw", "mW", "smallest predicted W̄"),
        v("measured.predicted_max_mw", "mW", "largest predicted W̄"),
        v(
            "batch_se",
            "",
            "the samples' batch-means standard error of W̄ over the averaging window (10 batches), against `analysis.batch_se_max_pct` (the rig)",
        ),
        v("batch_se.samples", "1", "successful samples with a standard error"),
        v(
            "batch_se.flagged",
            "1",
            "samples whose standard error exceeds the limit (their window may be too short)",
        ),
        v("batch_se.threshold_pct", "%", "the limit, in % of W̄"),
        v("batch_se.max_pct", "%", "the largest standard error, in % of W̄"),
        v("batch_se.max_index", "1", "the sample that has it"),
        v(
            "wear_forecast",
            "",
            "predicted volume loss V = k · W̄ · t (a study with `wear:`)",
        ),
        v("wear_forecast.duration_h", "h", "planned test duration"),
        v(
            "wear_forecast.k",
            "Pa⁻¹",
            "the wear coefficient as given (text)",
        ),
        v("wear_forecast.v05_mm3", "mm³", "5 % quantile of V"),
        v("wear_forecast.v50_mm3", "mm³", "median of V"),
        v("wear_forecast.v95_mm3", "mm³", "95 % quantile of V"),
        v("wear_forecast.mean_mm3", "mm³", "mean of V"),
    ]);
    e.extend(drift_entries(&v));
    e
}

/// The keys of the scorecard.
fn expectation_keys() -> Vec<Entry> {
    let mut e = Vec::new();
    let x = |k: &str, u: &str, m: &str| {
        let key = if k.is_empty() {
            "expectations".to_string()
        } else {
            format!("expectations.{k}")
        };
        entry(key, u, m)
    };
    e.extend([
        x(
            "",
            "",
            "the study's expectations measured on this run (a study with `expect:`)",
        ),
        x(
            "outcomes[]",
            "",
            "one outcome per expectation, in the study's order",
        ),
        x("outcomes[].id", "", "its id"),
        x("outcomes[].case", "", "the case it is measured on"),
        x(
            "outcomes[].published",
            "",
            "the published result, in the source's words",
        ),
        x("outcomes[].source", "", "where in the source"),
        x("outcomes[].measure", "", "what was measured, in words"),
        x("outcomes[].band", "", "the accepted band, as text"),
        x(
            "outcomes[].value",
            "that of the measure",
            "the reproduced value (null: a verdict, or not measurable)",
        ),
        x("outcomes[].reproduced", "", "the reproduced value as shown"),
        x("outcomes[].status", "", "the outcome"),
        x(
            "outcomes[].detail",
            "",
            "how the value was obtained, or why it could not be",
        ),
        x(
            "outcomes[].known_failure",
            "",
            "the declared reason the result is not reproduced, if any",
        ),
        x(
            "outcomes[].inside",
            "",
            "whether the measured value is inside the band",
        ),
        x(
            "outcomes[].pass_probability",
            "1",
            "share of the bootstrap resamples of the case's samples in which the row passes (null: not resampled, see confidence)",
        ),
        x(
            "outcomes[].confidence",
            "",
            "the pass probability in words, or why the row has none",
        ),
        x("reproduced", "1", "outcomes that pass (inside, p ≥ 0.9)"),
        x("failed", "1", "outcomes that fail (outside, p < 0.1)"),
        x(
            "fragile",
            "1",
            "outcomes neither confidently reproduced nor confidently not (0.1 ≤ p < 0.9, or value and resamples disagree)",
        ),
        x(
            "resamples",
            "1",
            "bootstrap resamples per case behind each pass probability",
        ),
        x("known_failures", "1", "declared known failures"),
        x("unexpected_passes", "1", "known failures that pass"),
        x("not_evaluated", "1", "outcomes not evaluated"),
        x(
            "gate",
            "",
            "true when no outcome is confidently lost: each is reproduced, fragile or a declared known failure",
        ),
    ]);
    e
}

/// The keys of the sweeps (`resp`: the response in words).
fn sweep_keys(summary: &Summary, resp: &str) -> Vec<Entry> {
    let mut e = Vec::new();
    let s = |k: &str, u: &str, m: &str| entry(format!("sweeps{k}"), u, m);
    e.extend([
        s("[]", "", "the study's sweeps (a study with `sweeps:`)"),
        s(
            "[].name",
            "",
            "the sweep's name (its grid points are the cases <name>-<k>)",
        ),
        s("[].case", "", "the case run at every grid point"),
        s("[].axes[]", "", "the swept variables, in the grid's order"),
        s(
            "[].axes[].name",
            "",
            "its column name with its unit, as in samples.csv",
        ),
        s(
            "[].axes[].variable",
            "",
            "the variable as the study names it",
        ),
        s("[].axes[].unit", "", "its unit"),
        s("[].axes[].values[]", "the axis' unit", "the grid's values"),
        s("[].points[]", "", "every grid point, in the grid's order"),
        s(
            "[].points[].case",
            "",
            "the point's case (its folder and its entry of cases)",
        ),
        s(
            "[].points[].at",
            "",
            "the point's value of each axis, by axis name",
        ),
    ]);
    let mut seen = std::collections::BTreeSet::new();
    for sw in &summary.sweeps {
        for a in &sw.axes {
            if seen.insert(a.name.clone()) {
                e.push(s(
                    &format!("[].points[].at.{}", a.name),
                    &a.unit,
                    &format!("the point's value of {}", a.variable),
                ));
            }
        }
    }
    e.extend([
        s("[].points[].verdict", "", "the point's verdict"),
        s("[].points[].modes", "1", "peaks of its pdf"),
        s(
            "[].points[].extremes_ratio",
            "1",
            &format!("max / min of {resp}"),
        ),
        s(
            "[].points[].median_wbar_mw",
            "mW",
            "its median W̄ (null for an analytic model)",
        ),
        s("[].points[].done", "1", "its samples in the folder"),
        s("[].points[].failed", "1", "its failed samples"),
    ]);
    e
}
