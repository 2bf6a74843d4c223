//! A random drive's values (`drive.random`): at least one direction; each direction a
//! flat band (`band_hz: [lo, hi]`, 0 < lo < hi, `rms_n` ≥ 0) or a PSD table (at least 2
//! points [f, S], f > 0 strictly increasing, S > 0: the log-log interpolation needs it);
//! every frequency at most 1/(8 dt), the highest the force's coarse grid represents (8
//! points per period, docs/MODEL.md §2.2a; the Nyquist frequency 1/(2 dt) is 4 times
//! higher); the coherence in [0, 1], and above 0 only with both directions over the same
//! range; the lines from 1 to [`MAX_LINES`].

use super::checks::Check;
use super::error::number;
use super::schema::drive_random::{Direction, MAX_LINES, MAX_REALISATIONS, Random};
use super::schema::sampling::Sampling;

/// `drive.random`, on the time step `dt`.
pub(crate) fn random(c: &mut Check, r: &Random, dt: f64) {
    let p = "drive.random";
    if r.x.is_none() && r.y.is_none() {
        c.err(
            p,
            "`drive.random` has no force: neither `x` nor `y` is given".into(),
            "`x: {band_hz: [lo, hi], rms_n: R}` or `x: {psd: [[f_hz, S_N2_per_hz], …]}`, and/or the same for `y`",
        );
    }
    let mut ranges = Vec::new();
    for (k, d) in [("x", &r.x), ("y", &r.y)] {
        if let Some(d) = d {
            ranges.push(direction(c, &format!("{p}.{k}"), d, dt));
        }
    }
    if let Some(g) = r.coherence {
        let at = format!("{p}.coherence");
        c.fraction(&at, g);
        if g > 0.0 && g <= 1.0 {
            match ranges.as_slice() {
                [Some(a), Some(b)] if a != b => c.err(
                    &at,
                    format!(
                        "a coherence needs x and y over the same frequencies; x spans {}–{} Hz and y {}–{} Hz",
                        number(a.0),
                        number(a.1),
                        number(b.0),
                        number(b.1)
                    ),
                    "the same band edges (or table end points) in x and y, or coherence 0",
                ),
                [_] => c.err(
                    &at,
                    "a coherence relates the x and y forces; only one direction is given".into(),
                    "both `x` and `y`, or no `coherence`",
                ),
                _ => {}
            }
        }
    }
    if let Some(k) = r.lines
        && !(1..=MAX_LINES).contains(&k)
    {
        c.err(
            &format!("{p}.lines"),
            format!("{k} lines per direction"),
            &format!(
                "a whole number from 1 to {MAX_LINES} (each line costs a rotation per coarse step)"
            ),
        );
    }
}

/// `drive.random.realisations` (1 to [`MAX_REALISATIONS`]; above 1 not with a Saltelli
/// design, whose rows are the estimator's blocks) and `drive.random.repeat_sets` (0, or 2
/// to `sampling.samples`; only with one realisation per set).
pub(crate) fn runs(c: &mut Check, r: &Random, sampling: &Sampling) {
    let p = "drive.random";
    if let Some(k) = r.realisations {
        let at = format!("{p}.realisations");
        if !(1..=MAX_REALISATIONS).contains(&k) {
            c.err(
                &at,
                format!("{k} realisations per parameter set"),
                &format!(
                    "a whole number from 1 to {MAX_REALISATIONS} (the case runs sampling.samples × realisations simulations)"
                ),
            );
        } else if k > 1 && sampling.design == crate::sampling::Design::Saltelli {
            c.err(
                &at,
                format!(
                    "{k} realisations per parameter set with the saltelli design (its rows are the sensitivity estimator's blocks)"
                ),
                "`sampling.design: mc`, `sobol` or `lhs` with several realisations, or `realisations: 1`",
            );
        }
    }
    if let Some(k) = r.repeat_sets {
        let at = format!("{p}.repeat_sets");
        let n = sampling.samples;
        if r.realisations() > 1 {
            c.err(
                &at,
                format!(
                    "`repeat_sets` with {} realisations per set (the repeats are for one realisation per set)",
                    r.realisations()
                ),
                "no `repeat_sets` when `realisations` is above 1 (every set has its repeats)",
            );
        } else if k != 0 && !(2..=n).contains(&k) {
            c.err(
                &at,
                format!("{k} parameter sets repeated out of {n}"),
                &format!(
                    "0 (no estimate of the realisation's share) or a whole number from 2 to sampling.samples = {n}"
                ),
            );
        }
    }
}

/// One direction: its form and values; its range (Hz) when they are valid.
fn direction(c: &mut Check, p: &str, d: &Direction, dt: f64) -> Option<(f64, f64)> {
    let expected = "either `band_hz: [lo, hi]` with `rms_n`, or `psd: [[f_hz, S_N2_per_hz], …]`";
    let range = match (&d.band_hz, &d.psd) {
        (Some(_), Some(_)) => {
            c.err(
                &format!("{p}.psd"),
                "a direction has both a flat band (`band_hz`) and a table (`psd`)".into(),
                expected,
            );
            None
        }
        (None, None) => {
            c.err(p, "the direction gives no spectrum".into(), expected);
            None
        }
        (Some(b), None) => band(c, p, b, d.rms_n),
        (None, Some(t)) => {
            if d.rms_n.is_some() {
                c.err(
                    &format!("{p}.rms_n"),
                    "`rms_n` belongs to a flat band; a table's rms is its integral".into(),
                    expected,
                );
            }
            table(c, &format!("{p}.psd"), t)
        }
    };
    let (lo, hi) = range?;
    let top = 0.125 / dt;
    if dt.is_finite() && dt > 0.0 && hi > top {
        let at = if d.psd.is_some() {
            format!("{p}.psd")
        } else {
            format!("{p}.band_hz[1]")
        };
        c.err(
            &at,
            format!(
                "the spectrum reaches {} Hz, above 1/(8 dt) = {} Hz, the highest frequency the random force's grid represents with dt = {} s (8 points per period; the Nyquist frequency 1/(2 dt) is {} Hz)",
                number(hi),
                number(top),
                number(dt),
                number(0.5 / dt)
            ),
            &format!(
                "frequencies up to {} Hz, or a smaller `time.dt`",
                number(top)
            ),
        );
        return None;
    }
    Some((lo, hi))
}

/// A flat band: two edges 0 < lo < hi, and an rms ≥ 0.
fn band(c: &mut Check, p: &str, b: &[f64], rms: Option<f64>) -> Option<(f64, f64)> {
    let mut ok = true;
    match rms {
        Some(x) => {
            let n = c.out.len();
            c.non_negative(&format!("{p}.rms_n"), x);
            ok &= c.out.len() == n;
        }
        None => {
            c.err(
                &format!("{p}.rms_n"),
                "missing field `rms_n`: a flat band's rms (N)".into(),
                "`rms_n: R` beside `band_hz`",
            );
            ok = false;
        }
    }
    let at = format!("{p}.band_hz");
    let [lo, hi] = b else {
        c.err(
            &at,
            format!("a band has 2 edges, got {}", b.len()),
            "`band_hz: [lo, hi]` in Hz, 0 < lo < hi",
        );
        return None;
    };
    if !(lo.is_finite() && *lo > 0.0) {
        c.err(
            &format!("{at}[0]"),
            format!(
                "the band's lower edge must be above 0 Hz, got {}",
                number(*lo)
            ),
            "a frequency above 0 (the bins are of equal ratio)",
        );
        return None;
    }
    if !(hi.is_finite() && hi > lo) {
        c.err(
            &format!("{at}[1]"),
            format!(
                "the band's upper edge {} Hz is not above its lower edge {} Hz",
                number(*hi),
                number(*lo)
            ),
            "`band_hz: [lo, hi]` with lo < hi",
        );
        return None;
    }
    ok.then_some((*lo, *hi))
}

/// A PSD table: at least 2 points [f, S], f > 0 strictly increasing, S > 0.
fn table(c: &mut Check, p: &str, t: &[Vec<f64>]) -> Option<(f64, f64)> {
    let expected = "at least 2 points [f_hz, S_N2_per_hz], f above 0 and increasing, S above 0 (log-log interpolated)";
    if t.len() < 2 {
        c.err(
            p,
            format!("a PSD table needs at least 2 points, got {}", t.len()),
            expected,
        );
        return None;
    }
    let n = c.out.len();
    let mut prev = 0.0f64;
    for (i, row) in t.iter().enumerate() {
        let at = format!("{p}[{i}]");
        let [f, s] = row.as_slice() else {
            c.err(
                &at,
                format!("a point is [f_hz, S_N2_per_hz], got {} numbers", row.len()),
                expected,
            );
            continue;
        };
        if !(f.is_finite() && *f > prev) {
            let msg = if i == 0 {
                format!("the first frequency must be above 0 Hz, got {}", number(*f))
            } else {
                format!(
                    "the frequencies must increase: {} Hz after {} Hz",
                    number(*f),
                    number(prev)
                )
            };
            c.err(&format!("{at}[0]"), msg, expected);
        }
        if !(s.is_finite() && *s > 0.0) {
            c.err(
                &format!("{at}[1]"),
                format!(
                    "the PSD must be above 0 N²/Hz (the log-log interpolation needs it), got {}",
                    number(*s)
                ),
                expected,
            );
        }
        if f.is_finite() {
            prev = prev.max(*f);
        }
    }
    (c.out.len() == n).then(|| (t[0][0], t[t.len() - 1][0]))
}
