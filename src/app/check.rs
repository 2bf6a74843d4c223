//! `wearwork check`: validate a study and print one line per case, each followed by a
//! preview of its nominal sample; the plausibility warnings ([`crate::study::plausible`])
//! go to standard error and never change the exit code. A study none of whose cases'
//! nominal samples can be simulated is not usable: `check` prints its lines, then fails
//! with exit code 2 ([`AppError::Unusable`]) and the first case's cause.

use super::AppError;
use super::args::CheckArgs;
use crate::runner::nominal;
pub use crate::runner::nominal::PREVIEW_MAX_STEPS;
use crate::runner::store::ModelKind;
use crate::study::{CaseSummary, LoadedStudy, ResolvedCase, ValidStudy};
use crate::units::{MM, MW};
use std::fmt::Write as _;
use std::io::Write;
use std::process::ExitCode;

mod dt;
pub use dt::{
    BottomLine, DT_CHECK_BOOTSTRAP, DT_CHECK_SAMPLES, DtCase, DtCheck, dt_check, dt_text,
};

/// `wearwork check`: validate the study and print one line per case to `out`.
pub fn execute(args: &CheckArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let s = super::load(&args.study)?;
    let s = s.validate(&crate::study::Overrides::parse(&args.sets.sets)?)?;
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
    o.push_str(&crate::study::regime_rules::verdict_text(&s));
    o.push_str(&drift_plan(&s));
    // a hybrid basis mixes measured and computed numbers: its table says which is which
    if let (crate::study::schema::Basis::Hybrid(_), Some(b)) = (&s.study.rig.basis, &s.basis) {
        o.push_str(&super::modes::table(&s.study, None, b));
    }
    o.push_str(&dt::auto_line(
        &s,
        &cases.iter().map(|c| c.dt_limit).collect::<Vec<_>>(),
    ));
    if args.dt_check && s.study.time.auto {
        if args.dt_samples.is_some() {
            return Err(AppError::Usage(
                "--dt-samples: a `time.dt: auto` study's pilot takes its samples from `time.dt_auto.samples` (a run uses the same)".into(),
            ));
        }
        if let Some(l) = dt::ladder(&s)? {
            if args.json {
                out.write_all(super::error::json_text("the pilot", &l)?.as_bytes())?;
                return Ok(ExitCode::SUCCESS);
            }
            o.push_str(&crate::runner::dtauto::ladder_text(&l.chosen));
        }
    } else if args.dt_check {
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

/// The preview lines of a resolved case ([`nominal::preview`]), and why its nominal
/// sample could not be simulated (None when it was).
fn preview_of(rc: &ResolvedCase) -> (String, Option<String>) {
    preview_lines(rc, nominal::preview(rc))
}

/// The preview lines of a simulated preview (pure): the wear specimen's line, then for a
/// rig with several supports one line per support (W̄, contact fraction, motion type; the
/// wear specimen first), and why the sample could not be simulated (None when it was).
fn preview_lines(rc: &ResolvedCase, pv: nominal::Preview) -> (String, Option<String>) {
    let mut head = String::from("    nominal sample");
    if let Some((t_end, t_avg, full)) = pv.shortened {
        let _ = write!(
            head,
            " (first {t_end:.3} s of {full} s, averaged from {t_avg:.3} s, to keep check fast)"
        );
    }
    let run = match pv.outcome {
        Ok(run) => run,
        Err(e) => return (format!("{head}: could not be simulated: {e}\n"), Some(e)),
    };
    let o = &run.outputs;
    let mut line = format!(
        "{head}: contact {:.1} % of the time, {}, W̄ {:.2} mW\n",
        100.0 * o.contact_fraction,
        o.regime.as_str(),
        MW.display(o.wbar_w)
    );
    if o.contact_fraction == 0.0 {
        let _ = write!(
            line,
            "    the nominal sample never touches the support: the gap (radial clearance g/2 = {:.4} mm) is larger than its displacement",
            MM.display(run.half_gap)
        );
        match run.reach {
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
    line.push_str(&drive_line(&rc.nominal_params().drive));
    if !o.others.is_empty() {
        line.push_str("    at each support:\n");
        line.push_str(&super::simulate::supports_text(rc, o, "      "));
    }
    (line, None)
}

/// The nominal sample's drive force in one line: the generator's amplitudes along its
/// axes, or a prescribed force's per direction (and its largest value at once).
fn drive_line(d: &crate::dynamics::params::DriveParams) -> String {
    use crate::analysis::words::num;
    use crate::dynamics::params::DriveParams;
    match d {
        DriveParams::Eccentric(e) => {
            let (au, av) = e.amplitudes();
            format!(
                "    drive: the eccentric-mass generator at f = {} Hz, force amplitudes α (2πf)² r (m1 + m2) = {} N and α (2πf)² r |m1 − m2| = {} N along its axes\n",
                num(e.f_hz),
                num(au.abs()),
                num(av.abs())
            )
        }
        DriveParams::Harmonic(h) => format!(
            "    drive: a prescribed harmonic force at f = {} Hz, amplitudes F_x {} N, F_y {} N{}, at most {} N\n",
            num(h.f_hz),
            num(h.fx.amplitude_n),
            num(h.fy.amplitude_n),
            super::simulate::further_harmonics(h),
            num(d.force_bound_n())
        ),
        DriveParams::Measured(m) => format!(
            "    drive: the measured force history `{}` ({} rows over {} s, SHA-256 {}…), replayed {} × {}, at most {} N, mean frequency {}\n",
            m.file,
            m.rows,
            num(m.span_s),
            &m.sha256[..m.sha256.len().min(12)],
            if m.repeat {
                format!("every {} s", num(m.period_s))
            } else {
                "once".to_string()
            },
            num(m.scale),
            num(d.force_bound_n()),
            if m.mean_hz.is_finite() {
                format!("{} Hz", num(m.mean_hz))
            } else {
                "none (the force never crosses its mean)".to_string()
            }
        ),
        DriveParams::Random(r) => format!(
            "    drive: a random force, {} (4 × the rms of |F| = {} N)\n",
            crate::analysis::words::random_drive(&r.spec),
            num(d.force_bound_n())
        ),
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The preview gives each support's W̄, contact fraction and motion type when the rig
    /// has several, and no such lines for one support.
    #[test]
    fn the_preview_has_a_line_per_support() {
        let rc = super::super::simulate::tests::case1();
        let mut o = crate::dynamics::simulate(
            &{
                let mut p = rc.nominal_params();
                p.time.t_end = 0.05;
                p.time.t_avg = 0.025;
                p
            },
            &crate::dynamics::Options::default(),
            &mut crate::dynamics::NoHistory,
        )
        .unwrap()
        .outputs;
        let pv = |o: &crate::dynamics::Outputs| nominal::Preview {
            shortened: None,
            outcome: Ok(nominal::PreviewRun {
                outputs: o.clone(),
                half_gap: 0.5e-3,
                reach: None,
            }),
        };
        let (one, _) = preview_lines(&rc, pv(&o));
        assert!(!one.contains("at each support"), "{one}");
        o = super::super::simulate::tests::two_supports(&o);
        let (two, err) = preview_lines(&rc, pv(&o));
        assert_eq!(err, None);
        assert!(two.contains("at each support:\n"), "{two}");
        assert!(
            two.contains(
                "support `support` (the wear specimen): W̄ 4.25 mW, contact 37.5 % of the time"
            ),
            "{two}"
        );
        assert!(
            two.contains("support `guide`: W̄ 0 mW, contact 0 % of the time, 0 impacts per drive cycle, no-contact"),
            "{two}"
        );
    }
}
