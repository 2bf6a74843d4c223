//! `wearwork check`: validate a study and print one line per case, each followed by a
//! preview of its nominal sample; the plausibility warnings ([`crate::study::plausible`])
//! go to standard error and never change the exit code. A study none of whose cases'
//! nominal samples can be simulated is not usable: `check` prints its lines, then fails
//! with exit code 2 ([`AppError::Unusable`]) and the first case's cause.

use super::AppError;
use super::args::CheckArgs;
use crate::dynamics::{self, NoHistory, Options, VecHistory};
use crate::runner::store::ModelKind;
use crate::study::{CaseSummary, LoadedStudy, ResolvedCase, ValidStudy};
use crate::units::{MM, MW};
use std::fmt::Write as _;
use std::io::Write;
use std::process::ExitCode;

/// `wearwork check`: validate the study and print one line per case to `out`.
pub fn execute(args: &CheckArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    args.shared.only("check", &[])?;
    let s = super::load(&args.study)?;
    let s = s.validate(&crate::study::Overrides::none())?;
    let cases = s.summaries();
    print_warnings(&s, None);
    let mut o = text(&s, &cases);
    let mut failures: Vec<(String, String)> = Vec::new();
    if s.study.model.inputs().is_none() {
        // one preview line after each case's line
        let lines: Vec<String> = o.lines().map(str::to_string).collect();
        o.clear();
        o.push_str(&lines[0]);
        o.push('\n');
        for (line, c) in lines[1..].iter().zip(&cases) {
            o.push_str(line);
            o.push('\n');
            let (p, failed) = match s.resolved(&c.name) {
                Some(rc) => preview_of(rc),
                None => preview_checked(&s, &c.name),
            };
            o.push_str(&p);
            if let Some(why) = failed {
                failures.push((c.name.clone(), why));
            }
        }
    }
    o.push_str(&crate::study::regime_rules::text(&s));
    o.push_str(&drift_plan(&s));
    if args.dt_check {
        let d = dt_check(&s, args.dt_samples.unwrap_or(DT_CHECK_SAMPLES))?;
        if args.json {
            // the JSON alone on standard output (the check's lines are not JSON)
            out.write_all(super::error::json_text("the step check", &d)?.as_bytes())?;
            return Ok(ExitCode::SUCCESS);
        }
        o.push_str(&dt_text(&d));
    }
    out.write_all(o.as_bytes())?;
    if !cases.is_empty() && failures.len() == cases.len() {
        let (case, why) = &failures[0];
        let which = if cases.len() == 1 {
            format!("the nominal sample of case `{case}`")
        } else {
            format!(
                "the nominal sample of every one of the {} cases (the first, `{case}`)",
                cases.len()
            )
        };
        return Err(AppError::Unusable(format!(
            "{which} cannot be simulated, so the study is not usable as it is: {why}"
        )));
    }
    Ok(ExitCode::SUCCESS)
}

/// The drift plan of a study with `drift:` (empty otherwise): the stages, their hours and
/// folders, the wear coefficient and the scar model.
pub fn drift_plan(s: &LoadedStudy) -> String {
    let Some(d) = &s.study.drift else {
        return String::new();
    };
    let mut o = String::new();
    let cases = crate::runner::drift::drift_cases(s);
    let _ = writeln!(
        o,
        "drift: {} h in {} stage(s) of {} h, cases {}; k = {} Pa⁻¹ (per sample, as the wear forecast draws it)",
        d.duration_h,
        d.stages,
        d.stage_h(),
        cases.join(", "),
        d.k(&s.study).map(|k| k.describe()).unwrap_or_default()
    );
    let _ = writeln!(o, "  {}", d.scar_words());
    for st in 0..d.stages {
        let dir = if st == 0 {
            "OUT/<case>/ (the ordinary run)".to_string()
        } else {
            format!("OUT/drift/<case>/stage-{st:02}/ (`run --stage {st}`)")
        };
        let _ = writeln!(
            o,
            "  stage {st}: {} – {} h, gaps widened by the wear of stages 0–{} → {dir}",
            st as f64 * d.stage_h(),
            (st + 1) as f64 * d.stage_h(),
            st as i64 - 1
        );
    }
    o.replace("stages 0–-1", "no stage (new specimens)")
}

/// Print the plausibility warnings of a valid study on standard error (`check`, and `run`
/// before it starts).
pub fn print_warnings(s: &ValidStudy, case: Option<&str>) {
    for w in s.warnings(case) {
        eprintln!("{}", w.line(&s.file));
    }
}

/// Most time steps the preview simulates (about 0.1 s of one core); a longer study is
/// previewed over its first `PREVIEW_MAX_STEPS` steps, and the line says so.
pub const PREVIEW_MAX_STEPS: usize = 2_000_000;

/// The preview of one case: its nominal sample (every random variable at its nominal
/// value) simulated, as one indented line (two when it never touches the support).
pub fn preview(s: &LoadedStudy, case: &str) -> String {
    preview_checked(s, case).0
}

/// [`preview`], and why the nominal sample could not be simulated (None when it was).
fn preview_checked(s: &LoadedStudy, case: &str) -> (String, Option<String>) {
    match s.case(case, &[]) {
        Ok(rc) => preview_of(&rc),
        Err(e) => (
            format!("    nominal sample: not simulated: {e}\n"),
            Some(e.to_string()),
        ),
    }
}

fn preview_of(rc: &ResolvedCase) -> (String, Option<String>) {
    let mut p = rc.nominal_params();
    let (steps, _) = p.time.steps();
    let mut head = String::from("    nominal sample");
    if steps > PREVIEW_MAX_STEPS {
        let t_end = PREVIEW_MAX_STEPS as f64 * p.time.dt;
        let t_avg = p.time.t_avg * t_end / p.time.t_end;
        let _ = write!(
            head,
            " (first {t_end:.3} s of {} s, averaged from {t_avg:.3} s, to keep check fast)",
            p.time.t_end
        );
        p.time.t_end = t_end;
        p.time.t_avg = t_avg;
    }
    let o = match dynamics::simulate(&p, &Options::default(), &mut NoHistory) {
        Ok(r) => r.outputs,
        Err(e) => {
            return (
                format!("{head}: could not be simulated: {e}\n"),
                Some(e.to_string()),
            );
        }
    };
    let mut line = format!(
        "{head}: contact {:.1} % of the time, {}, W̄ {:.2} mW\n",
        100.0 * o.contact_fraction,
        o.regime.as_str(),
        MW.display(o.wbar_w)
    );
    if o.contact_fraction == 0.0 {
        // how far the tube goes in the averaging window, from the support's centre
        let mut h = VecHistory::new(&p, p.time.t_avg, p.time.t_end, 20_000);
        let reach = dynamics::simulate(&p, &Options::default(), &mut h)
            .ok()
            .map(|_| {
                h.rows
                    .iter()
                    .map(|r| (r.ux - p.contact.x0).hypot(r.uy - p.contact.y0))
                    .fold(0.0, f64::max)
            });
        let _ = write!(
            line,
            "    the nominal sample never touches the support: the gap (radial clearance g/2 = {:.4} mm) is larger than its displacement",
            MM.display(0.5 * p.contact.gap)
        );
        match reach {
            Some(d) => {
                let _ = writeln!(
                    line,
                    " (at most {:.4} mm from the support's centre in the averaging window)",
                    MM.display(d)
                );
            }
            None => line.push('\n'),
        }
    }
    (line, None)
}

/// One line for the study, one per case.
pub fn text(s: &LoadedStudy, cases: &[CaseSummary]) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{}: study `{}` is valid, {} case(s)",
        s.file,
        s.study.name,
        cases.len()
    );
    let random = |c: &CaseSummary| {
        if c.vars.is_empty() {
            "none".to_string()
        } else {
            c.vars.join(", ")
        }
    };
    for c in cases {
        // an analytic test function has no modes, friction or time step (the rig sections
        // of its study, written or not, are not read)
        if let Some(n) = s.study.model.inputs() {
            let _ = writeln!(
                o,
                "  {}: analytic model `{}` of {n} inputs, random: {}",
                c.name,
                ModelKind::of(&s.study.model).as_str(),
                random(c)
            );
            continue;
        }
        let _ = writeln!(
            o,
            "  {}: {} modes ({} coordinates), {} friction, dt {:.2e} s (stability limit {:.2e} s), {} steps per sample, random: {}",
            c.name,
            c.n_modes,
            2 * c.n_modes,
            c.friction.as_str(),
            c.dt,
            c.dt_limit,
            c.steps,
            random(c)
        );
    }
    o
}

/// Samples per case of `--dt-check` by default.
pub const DT_CHECK_SAMPLES: u64 = 32;

/// Paired bootstrap resamples of the `--dt-check` intervals.
pub const DT_CHECK_BOOTSTRAP: usize = 1000;

/// What `check --dt-check` found (its JSON).
#[derive(Debug, Clone, serde::Serialize)]
pub struct DtCheck {
    /// Study name.
    pub study: String,
    /// Samples per case asked for.
    pub samples_per_case: u64,
    /// A shift whose interval lies within ± this (%) is called adequate.
    pub adequate_within_pct: f64,
    /// Bootstrap resamples of each interval (95 %, paired).
    pub bootstrap: usize,
    /// One entry per case.
    pub cases: Vec<DtCase>,
}

/// The step check of one case.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DtCase {
    /// Case name.
    pub case: String,
    /// Whether the check applies (not to an analytic model, which has no time step).
    pub applies: bool,
    /// The study's time step (s) of the case's nominal sample; None when it does not apply.
    pub dt_s: Option<f64>,
    /// Samples simulated at each step.
    pub samples: u64,
    /// Samples that failed at either step (left out).
    pub failed: usize,
    /// The first failure's message.
    pub first_error: Option<String>,
    /// Samples whose motion regime differs between dt and dt/2.
    pub regime_changes: usize,
    /// The shifts of W̄'s statistics (mW), None when it does not apply or no pair is left.
    pub check: Option<crate::analysis::step::StepCheck>,
    /// The conclusions in words, one per statistic, then the per-sample one.
    pub conclusions: Vec<String>,
}

/// Simulate the first `samples` samples of each case of `s` (the run's design and seed)
/// at the study's dt and at dt/2 (every other parameter the same, the averaging window
/// too), on the thread pool, and compare W̄'s ensemble statistics
/// ([`crate::analysis::step::step_check`]).
pub fn dt_check(s: &ValidStudy, samples: u64) -> Result<DtCheck, AppError> {
    use crate::analysis::step::{ADEQUATE_PCT, shift_words, step_check};
    use rayon::prelude::*;
    let opts = crate::runner::RunOptions {
        samples: Some(samples),
        ..Default::default()
    };
    let prepared = crate::runner::prepare(s, &opts)?;
    let mut cases = Vec::new();
    for pc in &prepared {
        let n = pc.id.samples;
        if !ModelKind::of(&pc.rc.study.model).is_wear_rate() {
            cases.push(DtCase {
                case: pc.id.case.clone(),
                applies: false,
                dt_s: None,
                samples: 0,
                failed: 0,
                first_error: None,
                regime_changes: 0,
                check: None,
                conclusions: vec!["does not apply: an analytic model has no time step".to_string()],
            });
            continue;
        }
        let params: Vec<Result<dynamics::Params, String>> = (0..n)
            .into_par_iter()
            .map(|i| pc.rc.params(&crate::runner::sample_values(pc, i)))
            .collect();
        let ok: Vec<&dynamics::Params> = params.iter().filter_map(|p| p.as_ref().ok()).collect();
        let halves: Vec<dynamics::Params> = ok
            .iter()
            .map(|p| {
                let mut h = (*p).clone();
                h.time.dt *= 0.5;
                h
            })
            .collect();
        let half_refs: Vec<&dynamics::Params> = halves.iter().collect();
        // BATCH samples side by side per task, as the runner runs them; in order
        let sim = |ps: &[&dynamics::Params]| -> Vec<Result<dynamics::Run, String>> {
            ps.par_chunks(dynamics::BATCH)
                .flat_map_iter(|c| {
                    dynamics::simulate_batch(c)
                        .into_iter()
                        .map(|r| r.map_err(|e| e.to_string()))
                })
                .collect()
        };
        let (at_dt, at_half) = (sim(&ok), sim(&half_refs));
        let mut first_error = params.iter().find_map(|p| p.as_ref().err().cloned());
        let (mut w1, mut w2, mut failed, mut changes) = (Vec::new(), Vec::new(), 0, 0);
        failed += params.len() - ok.len();
        for (a, b) in at_dt.iter().zip(&at_half) {
            match (a, b) {
                (Ok(a), Ok(b)) => {
                    w1.push(MW.display(a.outputs.wbar_w));
                    w2.push(MW.display(b.outputs.wbar_w));
                    changes += usize::from(a.outputs.regime != b.outputs.regime);
                }
                (Err(e), _) | (_, Err(e)) => {
                    failed += 1;
                    first_error.get_or_insert_with(|| e.clone());
                }
            }
        }
        let check =
            (!w1.is_empty()).then(|| step_check(&w1, &w2, DT_CHECK_BOOTSTRAP, pc.id.analysis.seed));
        let mut conclusions: Vec<String> = check
            .iter()
            .flat_map(|c| c.shifts.iter().map(shift_words))
            .collect();
        if let Some(c) = &check {
            if let Some(m) = c.median_sample_change_pct {
                conclusions.push(if m > ADEQUATE_PCT {
                    format!(
                        "one sample's W̄ moves by a median of {m:.2} % between dt and dt/2: the motion itself depends on the step (chaotic, or near a regime boundary), so only the ensemble's statistics can converge, and they are judged by their intervals above"
                    )
                } else {
                    format!(
                        "one sample's W̄ moves by a median of {m:.2} % between dt and dt/2 (within ±{ADEQUATE_PCT} %)"
                    )
                });
            }
        } else {
            conclusions.push("no sample succeeded at both steps: nothing to compare".into());
        }
        cases.push(DtCase {
            case: pc.id.case.clone(),
            applies: true,
            dt_s: Some(pc.rc.nominal_params().time.dt),
            samples: n,
            failed,
            first_error,
            regime_changes: changes,
            check,
            conclusions,
        });
    }
    Ok(DtCheck {
        study: s.study.name.clone(),
        samples_per_case: samples,
        adequate_within_pct: ADEQUATE_PCT,
        bootstrap: DT_CHECK_BOOTSTRAP,
        cases,
    })
}

/// `check --dt-check` as text (appended to the check's lines).
pub fn dt_text(d: &DtCheck) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "step check: {} samples per case at dt and at dt/2 (the same samples), W̄'s mean and 5/50/95 % quantiles, 95 % paired bootstrap intervals ({} resamples); adequate: the interval within ±{} %",
        d.samples_per_case, d.bootstrap, d.adequate_within_pct
    );
    for c in &d.cases {
        let mut head = format!("  {}:", c.case);
        if let Some(dt) = c.dt_s {
            let _ = write!(
                head,
                " dt {dt:.2e} s and {:.2e} s, {} of {} samples compared",
                dt / 2.0,
                c.check.as_ref().map_or(0, |k| k.pairs),
                c.samples
            );
            if c.failed > 0 {
                let _ = write!(head, " ({} failed", c.failed);
                if let Some(e) = &c.first_error {
                    let _ = write!(head, ": {e}");
                }
                head.push(')');
            }
            let _ = write!(
                head,
                ", {} changed regime at dt/2",
                match c.regime_changes {
                    0 => "none".to_string(),
                    k => k.to_string(),
                }
            );
        }
        let _ = writeln!(o, "{head}");
        if let Some(k) = &c.check {
            for sh in &k.shifts {
                let _ = writeln!(
                    o,
                    "    {:<5} {:>10.3} mW at dt, {:>10.3} mW at dt/2",
                    sh.statistic, sh.at_dt, sh.at_half
                );
            }
        }
        for line in &c.conclusions {
            let _ = writeln!(o, "    {line}");
        }
    }
    o
}
