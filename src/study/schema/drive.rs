//! The drive (`drive:`): the eccentric-mass generator or a prescribed harmonic force.
//!
//! One of (docs/STUDY.md, "`drive`"):
//! - `eccentric: {m1, m2, r, alpha, beta_deg, f_hz}` — the paper's generator, eqs. (5)–(6);
//! - `harmonic: {f_hz, fx: {amplitude_n, phase_deg}, fy: {…}, harmonics: [{order, fx, fy}]}`
//!   — a prescribed force at the drive point (a shaker);
//! - `random: {x: {band_hz, rms_n} | {psd}, y: {…}, coherence, lines}` — a stationary
//!   Gaussian force of given one-sided PSDs ([`super::drive_random`]);
//! - the generator's keys written directly under `drive:` (the form of every study before
//!   the harmonic drive existed), read as `eccentric:`; a study written so is written back
//!   so (`study.yaml` of a run, the same bytes as before).
//!
//! `drive.at` (m from the clamp) moves a prescribed force along a beam or hybrid basis's
//! tube; the generator stays where the beam model puts it (`drive_at`). The sections are
//! mappings of optional keys here, so that `at` can stand beside the choice and the flat
//! form can stand for it; which form a study wrote, and that it wrote one, is checked in
//! [`crate::study::validate`] ([`Drive::form`]).

use serde::{Deserialize, Serialize};

/// The generator's keys, in the order the flat form writes them.
pub const ECCENTRIC_KEYS: [&str; 6] = ["m1", "m2", "r", "alpha", "beta_deg", "f_hz"];

/// The drive section: the flat eccentric keys, or one of `eccentric:` and `harmonic:`,
/// and the drive point `at`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drive {
    /// The generator's first eccentric mass (kg), written directly under `drive:`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m1: Option<f64>,
    /// The second eccentric mass (kg), flat form.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m2: Option<f64>,
    /// The gyration radius (m), flat form.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r: Option<f64>,
    /// The correction factor α, flat form.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// The generator angle β (degrees), flat form.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta_deg: Option<f64>,
    /// The drive frequency (Hz), flat form.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub f_hz: Option<f64>,
    /// The eccentric-mass generator (`drive.eccentric`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eccentric: Option<Eccentric>,
    /// A prescribed harmonic force (`drive.harmonic`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub harmonic: Option<Harmonic>,
    /// A measured force history replayed (`drive.measured`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured: Option<MeasuredDrive>,
    /// A random force of given spectra (`drive.random`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub random: Option<super::drive_random::Random>,
    /// Where a prescribed force acts, m from the clamp (beam and hybrid bases); None: the
    /// beam model's `drive_at` (a tabulated basis: its `phi_drive`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<f64>,
}

/// The eccentric-mass generator, paper eqs. (5)–(6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Eccentric {
    /// First eccentric mass (kg).
    pub m1: f64,
    /// Second eccentric mass (kg).
    pub m2: f64,
    /// Gyration radius r of the masses (m). Not given in the paper.
    pub r: f64,
    /// Correction factor α on the forces (paper: 0.7).
    pub alpha: f64,
    /// Generator angle β (degrees) between its (u, v) frame and (x, y).
    pub beta_deg: f64,
    /// Excitation frequency f (Hz).
    pub f_hz: f64,
}

/// One direction's force A cos(h ω t + φ).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Component {
    /// Amplitude A (N), ≥ 0.
    pub amplitude_n: f64,
    /// Phase φ (degrees), default 0.
    #[serde(default)]
    pub phase_deg: f64,
}

/// A prescribed harmonic force at the drive point:
/// F_x = A_x cos(2π f t + φ_x) + Σ_h A_x,h cos(2π h f t + φ_x,h), F_y likewise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Harmonic {
    /// Fundamental frequency f (Hz).
    pub f_hz: f64,
    /// Force along x at f; absent: none.
    #[serde(default)]
    pub fx: Component,
    /// Force along y at f; absent: none.
    #[serde(default)]
    pub fy: Component,
    /// Further harmonics of the force (orders ≥ 2, each once).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub harmonics: Vec<Overtone>,
}

/// A harmonic of order h of a harmonic drive (frequency h f).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Overtone {
    /// The order h ≥ 2.
    pub order: u32,
    /// Force along x at h f; absent: none.
    #[serde(default)]
    pub fx: Component,
    /// Force along y at h f; absent: none.
    #[serde(default)]
    pub fy: Component,
}

/// A force history measured on a rig and replayed at the drive point
/// (`drive.measured`; docs/MODEL.md §2.2b): a CSV file `t_s,fx_n,fy_n`, interpolated
/// linearly at the step times, once or periodically.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasuredDrive {
    /// The CSV file, relative to the study file's folder (no absolute path, no `..`).
    pub file: String,
    /// Replay the history periodically (true) or once (false: it must last the run).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub repeat: bool,
    /// The replay period (s) when repeated; default: the record's span plus its last
    /// interval (the last row is not a repeat of the first).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period_s: Option<f64>,
    /// A factor on the force (≥ 0, default 1); a random variable may draw it
    /// (`drive.measured.scale`).
    #[serde(default = "one")]
    pub scale: f64,
}

fn one() -> f64 {
    1.0
}

/// The drive a section describes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Form<'a> {
    /// The generator (flat or `eccentric:`).
    Eccentric(Eccentric),
    /// A prescribed harmonic force.
    Harmonic(&'a Harmonic),
    /// A measured force history.
    Measured(&'a MeasuredDrive),
    /// A random force.
    Random(&'a super::drive_random::Random),
}

/// Why a section describes no drive: (the key path, the message, what was expected).
pub type FormError = (String, String, String);

impl Drive {
    /// The generator written flat (today's form).
    pub fn flat(e: Eccentric) -> Self {
        Drive {
            m1: Some(e.m1),
            m2: Some(e.m2),
            r: Some(e.r),
            alpha: Some(e.alpha),
            beta_deg: Some(e.beta_deg),
            f_hz: Some(e.f_hz),
            ..Drive::default()
        }
    }

    fn flat_values(&self) -> [Option<f64>; 6] {
        [
            self.m1,
            self.m2,
            self.r,
            self.alpha,
            self.beta_deg,
            self.f_hz,
        ]
    }

    /// The flat keys written.
    fn flat_written(&self) -> Vec<&'static str> {
        ECCENTRIC_KEYS
            .iter()
            .zip(self.flat_values())
            .filter(|(_, v)| v.is_some())
            .map(|(k, _)| *k)
            .collect()
    }

    /// The drive the section describes, or why it describes none: no form, two forms,
    /// the flat form with a key missing.
    pub fn form(&self) -> Result<Form<'_>, FormError> {
        let flat = self.flat_written();
        let expected = "one of `eccentric: {m1, m2, r, alpha, beta_deg, f_hz}`, `harmonic: {f_hz, fx, fy, harmonics}`, `random: {x, y, coherence, lines}` or `measured: {file, repeat, period_s, scale}` (or the generator's keys directly under `drive:`)".to_string();
        // a random force or a measured history: alone (the first of the others written
        // beside it is named)
        let alone = [
            ("random", self.random.as_ref().map(Form::Random)),
            ("measured", self.measured.as_ref().map(Form::Measured)),
        ];
        if let Some((kind, Some(form))) = alone.iter().find(|(_, f)| f.is_some()) {
            let other = [
                ("eccentric", self.eccentric.is_some()),
                ("harmonic", self.harmonic.is_some()),
                ("random", self.random.is_some() && *kind != "random"),
            ]
            .into_iter()
            .find(|(_, on)| *on);
            return match (other, flat.first()) {
                (Some((o, _)), _) => Err((
                    format!("drive.{kind}"),
                    format!("`drive` has both `{o}` and `{kind}`"),
                    expected,
                )),
                (None, Some(k)) => Err((
                    format!("drive.{k}"),
                    format!(
                        "`drive.{k}` is a key of the flat eccentric form; with `drive.{kind}` the drive's keys are inside it"
                    ),
                    expected,
                )),
                (None, None) => Ok(*form),
            };
        }
        match (&self.eccentric, &self.harmonic) {
            (Some(_), Some(_)) => Err((
                "drive.harmonic".into(),
                "`drive` has both `eccentric` and `harmonic`".into(),
                expected,
            )),
            (Some(_), None) | (None, Some(_)) if !flat.is_empty() => {
                let kind = if self.eccentric.is_some() {
                    "eccentric"
                } else {
                    "harmonic"
                };
                Err((
                    format!("drive.{}", flat[0]),
                    format!(
                        "`drive.{}` is a key of the flat eccentric form; with `drive.{kind}` the drive's keys are inside it",
                        flat[0]
                    ),
                    expected,
                ))
            }
            (Some(e), None) => Ok(Form::Eccentric(*e)),
            (None, Some(h)) => Ok(Form::Harmonic(h)),
            (None, None) => match self.flat_values() {
                [
                    Some(m1),
                    Some(m2),
                    Some(r),
                    Some(alpha),
                    Some(beta_deg),
                    Some(f_hz),
                ] => Ok(Form::Eccentric(Eccentric {
                    m1,
                    m2,
                    r,
                    alpha,
                    beta_deg,
                    f_hz,
                })),
                _ if flat.is_empty() => Err((
                    "drive".into(),
                    "`drive` describes no drive".into(),
                    expected,
                )),
                v => {
                    let missing = ECCENTRIC_KEYS
                        .iter()
                        .zip(v)
                        .find(|(_, v)| v.is_none())
                        .map_or("", |(k, _)| *k);
                    Err((
                        format!("drive.{missing}"),
                        format!("missing field `{missing}` of the eccentric generator"),
                        format!(
                            "the generator's keys {} (or `drive.harmonic` for a prescribed force)",
                            ECCENTRIC_KEYS.join(", ")
                        ),
                    ))
                }
            },
        }
    }

    /// Whether the section prescribes a force (harmonic, random or measured), which `drive.at`
    /// may place, rather than the generator.
    pub fn prescribed(&self) -> bool {
        self.harmonic.is_some() || self.measured.is_some() || self.random.is_some()
    }

    /// The generator, if the section is one.
    pub fn eccentric(&self) -> Option<Eccentric> {
        match self.form() {
            Ok(Form::Eccentric(e)) => Some(e),
            _ => None,
        }
    }

    /// The drive frequency f (Hz) (NaN when the section describes no drive).
    pub fn f_hz(&self) -> f64 {
        match self.form() {
            Ok(Form::Eccentric(e)) => e.f_hz,
            Ok(Form::Harmonic(h)) => h.f_hz,
            Ok(Form::Random(r)) => r.crossing_hz(),
            Ok(Form::Measured(_)) | Err(_) => f64::NAN,
        }
    }

    /// The path of the frequency in this section: `drive.f_hz` (flat),
    /// `drive.eccentric.f_hz`, `drive.harmonic.f_hz`.
    pub fn f_path(&self) -> &'static str {
        if self.random.is_some() {
            "drive.random"
        } else if self.harmonic.is_some() {
            "drive.harmonic.f_hz"
        } else if self.eccentric.is_some() {
            "drive.eccentric.f_hz"
        } else {
            "drive.f_hz"
        }
    }

    /// Set the value at the canonical path `drive.KEY` (KEY a generator key: the flat
    /// form's, `eccentric`'s; `f_hz` also a harmonic force's); false when the section
    /// has no such value.
    pub fn set(&mut self, key: &str, x: f64) -> bool {
        if self.random.is_some() {
            return false;
        }
        if let Some(h) = &mut self.harmonic {
            if key == "f_hz" {
                h.f_hz = x;
                return true;
            }
            return false;
        }
        if let Some(e) = &mut self.eccentric {
            let slot = match key {
                "m1" => &mut e.m1,
                "m2" => &mut e.m2,
                "r" => &mut e.r,
                "alpha" => &mut e.alpha,
                "beta_deg" => &mut e.beta_deg,
                "f_hz" => &mut e.f_hz,
                _ => return false,
            };
            *slot = x;
            return true;
        }
        let slot = match key {
            "m1" => &mut self.m1,
            "m2" => &mut self.m2,
            "r" => &mut self.r,
            "alpha" => &mut self.alpha,
            "beta_deg" => &mut self.beta_deg,
            "f_hz" => &mut self.f_hz,
            _ => return false,
        };
        match slot {
            Some(v) => {
                *v = x;
                true
            }
            None => false,
        }
    }
}
