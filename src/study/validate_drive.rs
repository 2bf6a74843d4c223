//! The drive's values (`drive:`): one form written, the generator's numbers, a harmonic
//! force's amplitudes, phases, orders and frequencies (below the Nyquist frequency of the
//! time step), and where a prescribed force acts (`drive.at`, on the beam).

use super::checks::Check;
use super::error::number;
use super::schema::{Basis, DriveForm, Harmonic, Study};

/// Most further harmonics of a harmonic drive (each costs a rotation per step).
pub const MAX_HARMONICS: usize = 32;

/// The drive section (`drive:`).
pub(crate) fn drive(c: &mut Check, s: &Study) {
    let form = match s.drive.form() {
        Ok(f) => f,
        Err((path, msg, expected)) => return c.err(&path, msg, &expected),
    };
    match form {
        DriveForm::Eccentric(e) => {
            let p = if s.drive.eccentric.is_some() {
                "drive.eccentric"
            } else {
                "drive"
            };
            c.positive(&format!("{p}.m1"), e.m1);
            c.positive(&format!("{p}.m2"), e.m2);
            c.positive(&format!("{p}.r"), e.r);
            c.positive(&format!("{p}.alpha"), e.alpha);
            c.angle(&format!("{p}.beta_deg"), e.beta_deg);
            c.positive(&format!("{p}.f_hz"), e.f_hz);
        }
        DriveForm::Harmonic(h) => harmonic(c, h, s.time.dt),
        DriveForm::Measured(m) => {
            // the file's contents are checked where it is read
            // (`crate::study::measured::load`), with the run's duration
            c.non_negative("drive.measured.scale", m.scale);
            if let Some(p) = m.period_s {
                c.positive("drive.measured.period_s", p);
            }
            if m.period_s.is_some() && !m.repeat {
                c.err(
                    "drive.measured.period_s",
                    "a replay period is given but `repeat` is false (the history is replayed once)"
                        .into(),
                    "`repeat: true` with `period_s`, or no `period_s`",
                );
            }
        }
        DriveForm::Random(r) => {
            super::validate_drive_random::random(c, r, s.time.dt);
            super::validate_drive_random::runs(c, r, &s.sampling);
        }
    }
    at(c, s, matches!(form, DriveForm::Eccentric(_)));
}

/// A harmonic force: f > 0, amplitudes ≥ 0, phases angles, orders ≥ 2 and each once, at
/// most [`MAX_HARMONICS`], every frequency h f below 1/(2 dt).
fn harmonic(c: &mut Check, h: &Harmonic, dt: f64) {
    let p = "drive.harmonic";
    c.positive(&format!("{p}.f_hz"), h.f_hz);
    let component = |c: &mut Check, at: &str, x: &super::schema::Component| {
        c.non_negative(&format!("{at}.amplitude_n"), x.amplitude_n);
        c.angle(&format!("{at}.phase_deg"), x.phase_deg);
    };
    component(c, &format!("{p}.fx"), &h.fx);
    component(c, &format!("{p}.fy"), &h.fy);
    let nyquist = 0.5 / dt;
    let below = |c: &mut Check, at: &str, what: &str, f: f64| {
        if dt.is_finite() && dt > 0.0 && f.is_finite() && f >= nyquist {
            c.err(
                at,
                format!(
                    "{what} {} Hz is at or above the Nyquist frequency 1/(2 dt) = {} Hz of the time step dt = {} s: the time grid cannot represent it",
                    number(f),
                    number(nyquist),
                    number(dt)
                ),
                &format!("a frequency below {} Hz, or a smaller `time.dt`", number(nyquist)),
            );
        }
    };
    below(c, &format!("{p}.f_hz"), "the drive frequency", h.f_hz);
    if h.harmonics.len() > MAX_HARMONICS {
        c.err(
            &format!("{p}.harmonics"),
            format!(
                "{} further harmonics, more than the {MAX_HARMONICS} a drive may have",
                h.harmonics.len()
            ),
            &format!("at most {MAX_HARMONICS} entries (each costs a rotation per time step)"),
        );
    }
    for (i, o) in h.harmonics.iter().enumerate() {
        let at = format!("{p}.harmonics[{i}]");
        if o.order < 2 {
            c.err(
                &format!("{at}.order"),
                format!(
                    "order {} is not a further harmonic{}",
                    o.order,
                    if o.order == 1 {
                        " (order 1 is the fundamental: its force is `drive.harmonic.fx`, `fy`)"
                    } else {
                        ""
                    }
                ),
                "a whole number ≥ 2 (the harmonic's frequency is order × f_hz)",
            );
        } else if let Some(j) = h.harmonics[..i].iter().position(|q| q.order == o.order) {
            c.err(
                &format!("{at}.order"),
                format!("order {} is given twice (also `harmonics[{j}]`)", o.order),
                "each order once",
            );
        } else {
            below(
                c,
                &format!("{at}.order"),
                &format!("harmonic {} at", o.order),
                o.order as f64 * h.f_hz,
            );
        }
        component(c, &format!("{at}.fx"), &o.fx);
        component(c, &format!("{at}.fy"), &o.fy);
    }
}

/// `drive.at`: a prescribed force's point on a beam or hybrid basis's tube, (0, length].
fn at(c: &mut Check, s: &Study, eccentric: bool) {
    let Some(x) = s.drive.at else { return };
    let expected = "a distance from the clamp within the beam, for a prescribed force on a `beam` or `hybrid` basis";
    if eccentric {
        return c.err(
            "drive.at",
            "the eccentric-mass generator acts where the beam model places it (`rig.basis.beam.model.drive_at` or `rig.basis.hybrid.model.drive_at`, usually its body); `drive.at` moves a prescribed force only".into(),
            expected,
        );
    }
    let model = match &s.rig.basis {
        Basis::Beam(b) => &b.model,
        Basis::Hybrid(h) => &h.model,
        Basis::Tabulated(_) => {
            return c.err(
                "drive.at",
                "a tabulated basis gives the modes' shape at the drive point itself (`phi_drive`); `drive.at` needs a beam or hybrid basis to evaluate the shapes at".into(),
                expected,
            );
        }
    };
    let length = model.total_length();
    if !(x.is_finite() && x > 0.0 && x <= length + crate::rig::beam::POS_TOL) {
        c.err(
            "drive.at",
            format!(
                "{} m is not on the beam, which runs from the clamp (0) to {} m",
                number(x),
                number(length)
            ),
            &format!("a distance above 0 and at most {} m", number(length)),
        );
    }
}
