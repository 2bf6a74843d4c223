//! `time.dt: auto` in the study: the smallest candidate's default (set when the study is
//! loaded) and the checks of `time.dt_auto` and `time.dt_chosen`. The pilot itself is the
//! runner's (`runner::dtstep::choose`).

use super::checks::Check;
use super::error::number;
use super::params::{build_basis, params_from};
use super::schema::Study;
use super::schema::time::DT_AUTO_RUNGS;

/// The most pilot samples per case (as `check --dt-samples`).
pub const DT_AUTO_SAMPLES_MAX: u64 = 100_000;

/// The stability limit (s) of the study's own rig and contact (its nominal values, no
/// case's `set:`), None when its basis cannot be built (validation says why).
pub fn study_limit(s: &Study) -> Option<f64> {
    let basis = build_basis(s).ok()?;
    let l = params_from(s, basis).stability_limit();
    (l.is_finite() && l > 0.0).then_some(l)
}

/// With `dt: auto` and no `dt_auto.dt0`: `time.dt` and `dt_auto.dt0` set to the default
/// smallest candidate, the largest (`max_share_of_limit` × the stability limit of the
/// study's own rig and contact) halved `DT_AUTO_RUNGS − 1` times (written into `dt0` so
/// that a case resolved from the study keeps it). Left at 0 when the limit is not known
/// (the basis cannot be built, or the model is analytic: validation says so).
pub fn set_default_dt0(s: &mut Study) {
    let Some(a) = s.time.pilot() else { return };
    if a.dt0.is_some() || s.model.inputs().is_some() {
        return;
    }
    let share = a.share();
    if !(share.is_finite() && share > 0.0 && share <= 1.0) {
        return;
    }
    if let Some(l) = study_limit(s) {
        let dt0 = share * l / f64::from(1u32 << (DT_AUTO_RUNGS - 1));
        s.time.dt = dt0;
        s.time.dt_auto.get_or_insert_with(Default::default).dt0 = Some(dt0);
    }
}

/// The checks of `time.dt: auto`, `time.dt_auto` and `time.dt_chosen` (the stability of
/// dt0 is [`dt0_stable`]'s, on the basis).
pub(crate) fn check(c: &mut Check, s: &Study) {
    let t = &s.time;
    if t.dt_auto.is_some() && !t.auto {
        c.err(
            "time.dt_auto",
            "the pilot's settings of an automatic time step, but `time.dt` is a number".into(),
            "`time.dt: auto` with `time.dt_auto`, or a number without it",
        );
    }
    if let Some(ch) = &t.dt_chosen {
        if t.auto {
            c.err(
                "time.dt_chosen",
                "a chosen step's record with `time.dt: auto` (a run writes it with the number it chose)".into(),
                "`time.dt: auto` without `time.dt_chosen`",
            );
        } else if ch.dt.to_bits() != t.dt.to_bits() {
            c.err(
                "time.dt_chosen.dt",
                format!(
                    "the chosen step {} s is not `time.dt` = {} s",
                    number(ch.dt),
                    number(t.dt)
                ),
                "the step `time.dt` holds",
            );
        }
    }
    let Some(a) = t.pilot() else { return };
    if s.model.inputs().is_some() {
        c.err(
            "time.dt",
            "`auto`, but an analytic model has no time step".into(),
            "a number, or no `time:` block",
        );
        return;
    }
    let samples = a.samples();
    if !(2..=DT_AUTO_SAMPLES_MAX).contains(&samples) {
        c.err(
            "time.dt_auto.samples",
            format!("{samples} pilot samples per case"),
            &format!("2 to {DT_AUTO_SAMPLES_MAX}"),
        );
    }
    if let Some(x) = a.tolerance_pct {
        c.non_negative("time.dt_auto.tolerance_pct", x);
    }
    if let Some(x) = a.dt0 {
        c.positive("time.dt_auto.dt0", x);
    }
    if let Some(x) = a.max_share_of_limit
        && !(x.is_finite() && x > 0.0 && x <= 1.0)
    {
        c.err(
            "time.dt_auto.max_share_of_limit",
            format!("got {}", number(x)),
            "a share of the stability limit, > 0 and ≤ 1",
        );
    }
    let share_ok = a.share().is_finite() && a.share() > 0.0 && a.share() <= 1.0;
    if share_ok && a.dt0.is_none() && !(t.dt.is_finite() && t.dt > 0.0) {
        c.err(
            "time.dt",
            "`auto`, but no smallest candidate: `auto` is written in the study's own `time:` block (not in a case's `set:` or a `--set`), and its default dt0 needs the rig's stability limit".into(),
            "`time.dt: auto` in the study's `time:` block, or `time.dt_auto.dt0`",
        );
    }
}

/// `dt: auto`: the smallest candidate is within the largest allowed (the share of the
/// stability limit `limit` of this study's basis and contact).
pub(crate) fn dt0_stable(c: &mut Check, s: &Study, limit: f64) {
    let Some(a) = s.time.pilot() else { return };
    let share = a.share();
    if !(share.is_finite() && share > 0.0 && share <= 1.0) {
        return;
    }
    let top = share * limit;
    if s.time.dt > top * (1.0 + 1e-12) {
        let path = if a.dt0.is_some() {
            "time.dt_auto.dt0"
        } else {
            "time.dt"
        };
        c.err(
            path,
            format!(
                "the smallest candidate step {:.3e} s is above {} of the stability limit {limit:.3e} s",
                s.time.dt,
                number(share)
            ),
            &format!("dt0 ≤ {top:.3e} s (max_share_of_limit × the limit)"),
        );
    }
}
