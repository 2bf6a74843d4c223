//! The wear drift of a study's cases over the planned test ([`crate::study::drift`] states
//! the model): stage 0 is the ordinary case (`OUT/<case>/`); stage s ≥ 1 is an ordinary
//! run folder `OUT/drift/<case>/stage-NN/` whose samples run with their gaps widened by
//! their own wear in the stages before (`drift.csv` beside it records, per sample, the
//! wear coefficient, the volume so far, the depths and the widening the stage ran with).
//!
//! Why this design: sample i's widening before stage s depends only on sample i's own W̄
//! in the stages before s (and on its k and new-specimen gap). So
//! - a stage is an ordinary unit of work: resumable (`--resume`), shardable (`--shard`),
//!   mergeable (`merge` merges the stage folders too), journaled sample by sample;
//! - a shard runs every stage of its own share of the samples without waiting for the
//!   other shards (its stage s−1 holds exactly the samples its stage s needs);
//! - every stage is a pure function of (study, seed, index): byte-identical whatever the
//!   thread count, the shard split or the interruptions. The volumes are accumulated in
//!   stage order for each sample (never across samples), and every summary figure is a
//!   quantile or fraction over samples sorted by index.
//!
//! A stage needs the stage before it complete (its samples.csv finished and sorted).
//! `wearwork run` on a drift study runs stage 0 (every case), then each drift case's
//! stages in order; `wearwork run --case C --stage S` runs one stage (with `--shard`,
//! `--resume` as any run). Once every stage of a case is complete (a whole run, not a
//! shard), its per-stage figures are added to `OUT/summary.json` under the case's `drift`.

use super::RunError;
use super::plan::{PreparedCase, RunOptions, SampleHook, default_out, prepare, sample_values};
use super::result::StageRun;
use super::store::casefile::CaseFile;
use super::store::csv::{Row, parse_rows};
pub use super::store::files::{DriftStage, DriftSummary};
use super::store::names::{DRIFT, SUMMARY};
use super::store::{self, Summary, io, write_atomic};
use crate::analysis::verdict::Verdict;
use crate::dynamics::Params;
use crate::study::ResolvedCase;
use crate::study::drift::Drift;
use crate::study::{AsRun, ValidStudy};
use crate::units::{H, MM, MM3, MW};
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Each sample's widening of the diametral gap (m), by sample index.
pub type GapGrowth = BTreeMap<u64, f64>;

/// The record of each stage's per-sample state, beside the stage's run folder.
pub use super::store::names::DRIFT_CSV;

/// A drift stage's change of each sample ([`SampleHook`]): its diametral gap widened by
/// its own wear in the stages before (`gaps`, m, by index); for the analytic verification
/// model, its gap input (`gap`: the input's position) widened.
struct Widened {
    gaps: GapGrowth,
    gap: Option<usize>,
}

impl Widened {
    fn widening(&self, index: u64) -> Result<f64, String> {
        self.gaps
            .get(&index)
            .copied()
            .ok_or_else(|| format!("no gap growth for sample {index} in this drift stage"))
    }
}

impl SampleHook for Widened {
    fn inputs(&self, index: u64, x: &mut [f64]) -> Result<(), String> {
        let dg = self.widening(index)?;
        if let Some(g) = self.gap
            && dg != 0.0
        {
            x[g] += dg;
        }
        Ok(())
    }

    fn params(&self, index: u64, p: &mut Params) -> Result<(), String> {
        p.contact.gap += self.widening(index)?;
        Ok(())
    }
}

/// Fraction of samples in another regime than at the new-specimen gap above which the
/// report says the test leaves its regime.
pub const LEAVE_FRACTION: f64 = 0.10;

/// The position of the gap among a case's random variables (the analytic verification
/// model reads it there), if the gap is random.
pub fn gap_input(rc: &ResolvedCase) -> Option<usize> {
    rc.vars.iter().position(|v| v.path == "support.gap")
}

/// The run folder of stage `stage` of `case` under `out` (stage 0: `out` itself).
pub fn stage_dir(out: &Path, case: &str, stage: u32) -> PathBuf {
    if stage == 0 {
        out.to_path_buf()
    } else {
        out.join(DRIFT).join(case).join(format!("stage-{stage:02}"))
    }
}

/// The cases of a drift study that drift (none without `drift:`).
pub fn drift_cases(study: &crate::study::LoadedStudy) -> Vec<String> {
    match &study.study.drift {
        Some(d) => d.case_names(&study.study, study.file_cases),
        None => Vec::new(),
    }
}

/// One sample's state at the start of a stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleState {
    /// Sample index.
    pub index: u64,
    /// Wear coefficient k (Pa⁻¹).
    pub k: f64,
    /// New-specimen diametral gap g (m).
    pub gap0_m: f64,
    /// Volume lost in the stages before (m³), tube and support together.
    pub volume_m3: f64,
    /// Failed stages so far (a failed stage adds no wear).
    pub failed: u32,
}

impl SampleState {
    /// The sample's wear in a stage of `dt_s` seconds with row `r`: V += k · W̄ · Δt (W̄
    /// from mW to W); a failed stage adds none and is counted.
    fn wear(&mut self, r: &Row, dt_s: f64) {
        if r.error.is_empty() && r.response.is_finite() {
            self.volume_m3 += self.k * MW.to_si(r.response).max(0.0) * dt_s;
        } else {
            self.failed += 1;
        }
    }
}

/// The rows of the case of a finished run folder (refused unless finished).
fn finished_rows(dir: &Path, case: &str, what: &str) -> Result<Vec<Row>, RunError> {
    let cdir = dir.join(case);
    let file = CaseFile::new(&cdir);
    let unfinished = || {
        RunError::Unfinished(format!(
            "{what} of case `{case}` is not complete in {} (run it first, or complete it with --resume)",
            cdir.display()
        ))
    };
    let Some(id) = file.read_identity()? else {
        return Err(unfinished());
    };
    if file.has_unfinished()? {
        return Err(unfinished());
    }
    let p = file.csv();
    let text = store::read::text(&p)?;
    Ok(parse_rows(&text, &id, &p)?)
}

/// The per-sample states at the start of stage `stage` (0 … stages): V accumulated from
/// the finished stages before it, sample by sample in stage order.
pub fn states_at(
    drift: &Drift,
    study: &ValidStudy,
    pc: &PreparedCase,
    out: &Path,
    stage: u32,
) -> Result<(Vec<SampleState>, Vec<Vec<Row>>), RunError> {
    let case = &pc.id.case;
    let k = drift
        .k(&study.study)
        .ok_or_else(|| RunError::Options("the drift has no wear coefficient".into()))?;
    let gi = gap_input(&pc.rc);
    let base_gap = pc.rc.study.specimen().gap;
    let dt_s = H.to_si(drift.stage_h());
    let mut states: Vec<SampleState> = Vec::new();
    let mut all_rows = Vec::new();
    for s in 0..stage {
        let rows = finished_rows(&stage_dir(out, case, s), case, &format!("stage {s}"))?;
        if s == 0 {
            states = rows
                .iter()
                .map(|r| SampleState {
                    index: r.index,
                    k: crate::analysis::planning::wear_k(k, pc.id.analysis.seed, r.index),
                    gap0_m: gi.map_or(base_gap, |g| sample_values(pc, r.index)[g]),
                    volume_m3: 0.0,
                    failed: 0,
                })
                .collect();
        } else if rows.len() != states.len()
            || rows.iter().zip(&states).any(|(r, st)| r.index != st.index)
        {
            return Err(RunError::Merge(format!(
                "stage {s} of case `{case}` holds other samples than stage 0 ({} rows, stage 0: {}): the stages of a drift are run on the same samples (same --samples, --shard)",
                rows.len(),
                states.len()
            )));
        }
        for (st, r) in states.iter_mut().zip(&rows) {
            st.wear(r, dt_s);
        }
        all_rows.push(rows);
    }
    Ok((states, all_rows))
}

/// `drift.csv` of a stage: the state each sample runs it with (display units).
fn drift_csv(drift: &Drift, states: &[SampleState]) -> String {
    let mut o = String::from(
        "index,k_per_pa,volume_mm3,tube_depth_mm,support_depth_mm,gap0_mm,gap_growth_mm,gap_mm,failed_stages\n",
    );
    for st in states {
        let w = drift.scar.widening(st.volume_m3, st.gap0_m);
        o.push_str(&format!(
            "{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{}\n",
            st.index,
            st.k,
            MM3.display(st.volume_m3),
            MM.display(w.tube_m),
            MM.display(w.support_m),
            MM.display(st.gap0_m),
            MM.display(w.gap_m),
            MM.display(st.gap0_m + w.gap_m),
            st.failed
        ));
    }
    o
}

/// Run the drift stages (≥ 1) of the drift cases (of `opts.case` only, when given) into
/// `opts.out`, in order; `only`: that stage alone. Stage 0 is the ordinary run, done
/// before. Each stage is an ordinary run of the drift case with its gaps widened (a
/// [`SampleHook`]).
pub fn run_stages(
    study: &ValidStudy,
    as_run: &AsRun,
    opts: &RunOptions,
    only: Option<u32>,
) -> Result<Vec<StageRun>, RunError> {
    let Some(drift) = &study.study.drift else {
        if only.is_some() {
            return Err(RunError::Options(
                "--stage: the study has no `drift:` block".into(),
            ));
        }
        return Ok(Vec::new());
    };
    let out = opts
        .out
        .clone()
        .unwrap_or_else(|| default_out(study, opts.shard));
    // a signed run folder's stages are its data too
    super::outdir::refuse_not_folder(&out)?;
    super::outdir::refuse_signed(&out, "run the drift stages of")?;
    let mut cases = drift_cases(study);
    if let Some(c) = &opts.case {
        if !cases.contains(c) {
            if only.is_some() {
                return Err(RunError::Options(format!(
                    "--stage: case `{c}` does not drift (drift cases: {})",
                    cases.join(", ")
                )));
            }
            return Ok(Vec::new());
        }
        cases = vec![c.clone()];
    }
    if let Some(s) = only
        && (s == 0 || s >= drift.stages)
    {
        return Err(RunError::Options(format!(
            "--stage {s}: the drift's stages are 0 to {} (stage 0 is the ordinary run)",
            drift.stages - 1
        )));
    }
    let mut done = Vec::new();
    for case in cases {
        let copts = RunOptions {
            case: Some(case.clone()),
            ..opts.clone()
        };
        let pc = prepare(study, &copts)?
            .pop()
            .ok_or_else(|| RunError::Options(format!("no case `{case}`")))?;
        let stages: Vec<u32> = match only {
            Some(s) => vec![s],
            None => (1..drift.stages).collect(),
        };
        for s in stages {
            let (states, _) = states_at(drift, study, &pc, &out, s)?;
            let gaps: GapGrowth = states
                .iter()
                .map(|st| (st.index, drift.scar.widening(st.volume_m3, st.gap0_m).gap_m))
                .collect();
            let dir = stage_dir(&out, &case, s);
            // the stage's folder holds nothing wearwork did not write (its drift.csv is
            // written before the stage's own run checks it)
            let stage_folder = super::outdir::RunFolder {
                stage: true,
                ..Default::default()
            };
            super::outdir::refuse_not_folder(&dir)?;
            super::outdir::refuse_strangers(
                &dir,
                &super::outdir::run_strangers(&dir, &stage_folder),
                "a drift stage",
            )?;
            fs::create_dir_all(&dir).map_err(io("cannot create output folder", &dir))?;
            let record = drift_csv(drift, &states);
            let rec_path = dir.join(DRIFT_CSV);
            if opts.resume
                && let Ok(saved) = store::read::text(&rec_path)
                && saved != record
            {
                return Err(store::StoreError::Mismatch(format!(
                    "cannot resume {}: its {DRIFT_CSV} records other gaps than the stages before give (were they run again?); delete that folder to run the stage again",
                    dir.display()
                ))
                .into());
            }
            write_atomic(&rec_path, record.as_bytes())?;
            let sopts = RunOptions {
                out: Some(dir.clone()),
                ..copts.clone()
            };
            let widened = Widened {
                gaps,
                gap: gap_input(&pc.rc),
            };
            let r = super::execute::run_cases(study, as_run, &sopts, Some(Arc::new(widened)))?;
            done.push(StageRun {
                case: case.clone(),
                stage: s,
                dir,
                computed: r.computed,
                wall_s: r.wall_s,
                threads: r.threads,
            });
        }
    }
    Ok(done)
}

fn quantiles(v: &mut [f64]) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    let q = |p: f64| crate::analysis::stats::quantile(v, p);
    (q(0.05), q(0.5), q(0.95))
}

/// The drift figures of one case from its finished stages (None unless every stage is
/// complete).
pub fn summarise(
    study: &ValidStudy,
    out: &Path,
    case: &str,
    samples: Option<u64>,
) -> Result<Option<DriftSummary>, RunError> {
    let Some(drift) = &study.study.drift else {
        return Ok(None);
    };
    let opts = RunOptions {
        case: Some(case.to_string()),
        samples,
        ..Default::default()
    };
    let pc = prepare(study, &opts)?
        .pop()
        .ok_or_else(|| RunError::Options(format!("no case `{case}`")))?;
    let (end, rows) = match states_at(drift, study, &pc, out, drift.stages) {
        Ok(x) => x,
        Err(RunError::Unfinished(_)) => return Ok(None),
        Err(e) => return Err(e),
    };
    // the states at the start of each stage, recomputed in stage order
    let dt_s = H.to_si(drift.stage_h());
    let mut state: Vec<SampleState> = end
        .iter()
        .map(|st| SampleState {
            volume_m3: 0.0,
            failed: 0,
            ..*st
        })
        .collect();
    let mut stages = Vec::new();
    for (s, rs) in rows.iter().enumerate() {
        let dir = stage_dir(out, case, s as u32);
        let summary: Summary = store::read_json(&dir.join(SUMMARY), "run summary")?;
        let verdict = summary
            .cases
            .iter()
            .find(|c| c.name == case)
            .and_then(|c| c.verdict())
            .unwrap_or(Verdict::NoVerdict);
        stages.push(stage_of(drift, s as u32, rs, &rows[0], &state, verdict));
        for (st, r) in state.iter_mut().zip(rs) {
            st.wear(r, dt_s);
        }
    }
    let mut endgap: Vec<f64> = state
        .iter()
        .map(|st| MM.display(st.gap0_m + drift.scar.widening(st.volume_m3, st.gap0_m).gap_m))
        .collect();
    let (e05, e50, e95) = quantiles(&mut endgap);
    Ok(Some(DriftSummary {
        duration_h: drift.duration_h,
        stages: drift.stages,
        stage_h: drift.stage_h(),
        k: drift
            .k(&study.study)
            .map(|k| k.describe())
            .unwrap_or_default(),
        scar: drift.scar_words(),
        stage: stages,
        end_gap_q05_mm: e05,
        end_gap_q50_mm: e50,
        end_gap_q95_mm: e95,
        samples_with_failures: state.iter().filter(|s| s.failed > 0).count() as u64,
    }))
}

/// The figures of stage `s` of a drift from its rows `rs` (`rows0`: stage 0's, for the
/// samples whose regime changed), the samples' states at its start and its verdict.
fn stage_of(
    drift: &Drift,
    s: u32,
    rs: &[Row],
    rows0: &[Row],
    state: &[SampleState],
    verdict: Verdict,
) -> DriftStage {
    let mut gap: Vec<f64> = Vec::with_capacity(state.len());
    let mut growth: Vec<f64> = Vec::with_capacity(state.len());
    for st in state {
        let w = drift.scar.widening(st.volume_m3, st.gap0_m);
        gap.push(MM.display(st.gap0_m + w.gap_m));
        growth.push(MM.display(w.gap_m));
    }
    let ok: Vec<&Row> = rs.iter().filter(|r| r.error.is_empty()).collect();
    let mut w: Vec<f64> = ok.iter().map(|r| r.response).collect();
    let (w05, w50, w95) = if w.is_empty() {
        (None, None, None)
    } else {
        let (a, b, c) = quantiles(&mut w);
        (Some(a), Some(b), Some(c))
    };
    let mut regimes = crate::analysis::RegimeShares::new();
    if ok.iter().any(|r| r.regime.is_some()) {
        for g in crate::dynamics::Regime::ALL {
            let n = ok.iter().filter(|r| r.regime == Some(g)).count();
            regimes.insert(g, n as f64 / ok.len() as f64);
        }
    }
    let (mut both, mut changed) = (0u64, 0u64);
    for (r, r0) in rs.iter().zip(rows0) {
        if let (Some(a), Some(b)) = (r.regime, r0.regime)
            && r.error.is_empty()
            && r0.error.is_empty()
        {
            both += 1;
            changed += u64::from(a != b);
        }
    }
    let (g05, g50, g95) = quantiles(&mut gap);
    let (d05, d50, d95) = quantiles(&mut growth);
    DriftStage {
        stage: s,
        start_h: s as f64 * drift.stage_h(),
        end_h: (s + 1) as f64 * drift.stage_h(),
        samples: rs.len() as u64,
        failed: (rs.len() - ok.len()) as u64,
        gap_q05_mm: g05,
        gap_q50_mm: g50,
        gap_q95_mm: g95,
        growth_q05_mm: d05,
        growth_q50_mm: d50,
        growth_q95_mm: d95,
        wbar_q05_mw: w05,
        wbar_q50_mw: w50,
        wbar_q95_mw: w95,
        regimes,
        changed_regime: if both == 0 {
            0.0
        } else {
            changed as f64 / both as f64
        },
        verdict,
    }
}

/// Add the drift figures of every drift case whose stages are complete to
/// `out/summary.json` (`cases[].drift`); a shard's folder is left as it is. Returns the
/// cases added. The samples are the run's (from its summary), the overrides the study's
/// (validated with them: the run's).
pub fn add_to_summary(study: &ValidStudy, out: &Path) -> Result<Vec<String>, RunError> {
    let path = out.join(SUMMARY);
    let mut summary: Summary = store::read_json(&path, "run summary")?;
    if summary.shard.is_some() {
        return Ok(Vec::new());
    }
    let mut added = Vec::new();
    for case in drift_cases(study) {
        let Some(n) = summary
            .cases
            .iter()
            .find(|c| c.name == case)
            .map(|c| c.samples)
        else {
            continue;
        };
        let Some(d) = summarise(study, out, &case, Some(n))? else {
            continue;
        };
        if let Some(c) = summary.cases.iter_mut().find(|c| c.name == case) {
            c.drift = Some(d);
            added.push(case);
        }
    }
    if !added.is_empty() {
        write_atomic(&path, &summary.json(&path)?)?;
    }
    Ok(added)
}

/// Merge the stage folders of shards (each `DIR/drift/<case>/stage-NN/`) into `out`, in
/// stage order, then add the drift figures to `out/summary.json`. Nothing to do without
/// stage folders.
pub fn merge_stages(
    study: &ValidStudy,
    dirs: &[PathBuf],
    out: &Path,
) -> Result<Vec<String>, RunError> {
    let Some(drift) = &study.study.drift else {
        return Ok(Vec::new());
    };
    for case in drift_cases(study) {
        for s in 1..drift.stages {
            let parts: Vec<PathBuf> = dirs
                .iter()
                .map(|d| stage_dir(d, &case, s))
                .filter(|d| d.join(SUMMARY).is_file())
                .collect();
            if parts.is_empty() {
                continue;
            }
            super::merge::merge(&parts, &stage_dir(out, &case, s))?;
        }
    }
    add_to_summary(study, out)
}
