//! The drive's rows of the parameter table, in the words of the drive the study has.

use super::view::Param;

/// The drive's rows of the parameter table, for the drive the study has: the generator's
/// masses, radius, α, β and f; or a prescribed force's frequency, each direction's
/// amplitude and phase per harmonic, and its point along the tube when `drive.at` gives it.
pub(super) fn drive_params(
    d: &crate::study::schema::Drive,
    q: &dyn Fn(&str, &str, &str, f64) -> Param,
    p: &dyn Fn(&str, &str, String) -> Param,
) -> Vec<Param> {
    use crate::study::schema::DriveForm;
    match d.form() {
        Ok(DriveForm::Eccentric(e)) => vec![
            q("drive", "eccentric mass m1", "drive.m1", e.m1),
            q("drive", "eccentric mass m2", "drive.m2", e.m2),
            q("drive", "gyration radius r", "drive.r", e.r),
            q("drive", "correction factor α", "drive.alpha", e.alpha),
            q("drive", "generator angle β", "drive.beta_deg", e.beta_deg),
            q("drive", "drive frequency f", "drive.f_hz", e.f_hz),
        ],
        Ok(DriveForm::Harmonic(h)) => {
            let mut v = vec![
                p(
                    "drive",
                    "kind",
                    "a prescribed harmonic force (a shaker)".into(),
                ),
                q("drive", "drive frequency f", "drive.f_hz", h.f_hz),
            ];
            let mut component = |what: &str, at: &str, c: &crate::study::schema::Component| {
                v.push(q(
                    "drive",
                    &format!("force amplitude {what}"),
                    &format!("{at}.amplitude_n"),
                    c.amplitude_n,
                ));
                v.push(q(
                    "drive",
                    &format!("force phase {what}"),
                    &format!("{at}.phase_deg"),
                    c.phase_deg,
                ));
            };
            component("F_x", "drive.harmonic.fx", &h.fx);
            component("F_y", "drive.harmonic.fy", &h.fy);
            for (i, o) in h.harmonics.iter().enumerate() {
                let at = format!("drive.harmonic.harmonics[{i}]");
                component(&format!("F_x at {} f", o.order), &format!("{at}.fx"), &o.fx);
                component(&format!("F_y at {} f", o.order), &format!("{at}.fy"), &o.fy);
            }
            if let Some(x) = d.at {
                v.push(q("drive", "drive point from the clamp", "drive.at", x));
            }
            v
        }
        Ok(DriveForm::Measured(m)) => {
            let mut v = vec![
                p(
                    "drive",
                    "kind",
                    "a measured force history, replayed (a shaker)".into(),
                ),
                p("drive", "force history file", format!("`{}`", m.file)),
                p(
                    "drive",
                    "replayed",
                    if m.repeat {
                        "periodically".into()
                    } else {
                        "once".into()
                    },
                ),
                q(
                    "drive",
                    "scale on the force",
                    "drive.measured.scale",
                    m.scale,
                ),
            ];
            if let Some(t) = m.period_s {
                v.push(q("drive", "replay period", "drive.measured.period_s", t));
            }
            if let Some(x) = d.at {
                v.push(q("drive", "drive point from the clamp", "drive.at", x));
            }
            v
        }
        Ok(DriveForm::Random(r)) => {
            let mut v = vec![p(
                "drive",
                "kind",
                "a random force of given spectra (a shaker)".into(),
            )];
            let spec = r.spec();
            v.push(p(
                "drive",
                "force",
                crate::analysis::words::random_drive(&spec),
            ));
            for (k, dir) in [("x", &r.x), ("y", &r.y)] {
                if let Some(dir) = dir
                    && let Some(rms) = dir.rms_n
                {
                    v.push(q(
                        "drive",
                        &format!("force rms F_{k}"),
                        &format!("drive.random.{k}.rms_n"),
                        rms,
                    ));
                }
            }
            if let Some(x) = d.at {
                v.push(q("drive", "drive point from the clamp", "drive.at", x));
            }
            v
        }
        Err(_) => Vec::new(),
    }
}

/// The drive figure of a case and its caption: a random force's target PSD against the
/// Welch estimate of the force generated for sample 0; a harmonic force's orbit
/// (F_x, F_y) over one period; a measured history's F_x(t) and F_y(t) as replayed;
/// nothing for the eccentric generator.
pub(super) fn drive_figure(
    d: Option<&crate::runner::drive_data::DriveData>,
    rows: crate::analysis::verdict::Rows,
) -> (String, String) {
    use super::figures::{
        SpectrumCurve, force_history_figure, force_orbit_figure, spectrum_figure,
    };
    use crate::analysis::words::num;
    use crate::runner::drive_data::DriveData;
    match d {
        None => (String::new(), String::new()),
        Some(DriveData::Orbit { fx, fy, f_hz }) => (
            force_orbit_figure(fx, fy, "Drive force over one period"),
            format!(
                "The prescribed force (F_x, F_y) at the drive point over one period of its fundamental (f = {} Hz), at the nominal values",
                num(*f_hz)
            ),
        ),
        Some(DriveData::History {
            t_s,
            fx,
            fy,
            rows,
            repeat,
            scale,
        }) => {
            let span = t_s.last().copied().unwrap_or(0.0);
            let how = if *repeat {
                format!("over one replay period ({} s)", num(span))
            } else {
                format!("over the {} s it is played (once)", num(span))
            };
            (
                force_history_figure(t_s, fx, fy, "Measured drive force"),
                format!(
                    "The measured force history ({rows} rows), interpolated as the simulation replays it and multiplied by the nominal scale {}, {how}",
                    num(*scale)
                ),
            )
        }
        Some(DriveData::Spectrum {
            f_hz,
            dirs,
            seconds,
            segment,
        }) => {
            let mut curves = Vec::new();
            for (k, target, est) in dirs {
                curves.push(SpectrumCurve {
                    label: format!("F_{k} generated (Welch)"),
                    s: est.clone(),
                    target: false,
                });
                curves.push(SpectrumCurve {
                    label: format!("F_{k} target"),
                    s: target.clone(),
                    target: true,
                });
            }
            (
                spectrum_figure(f_hz, &curves, "the PSD (N²/Hz)", "Drive force spectrum"),
                format!(
                    "The random force's target one-sided PSD against the Welch estimate (Hann segments of {segment} steps, half overlapping) of the force generated for {} at the nominal values, over {} s",
                    rows.name(0),
                    num(*seconds)
                ),
            )
        }
    }
}
