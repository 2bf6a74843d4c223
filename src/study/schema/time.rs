//! Time integration (`time:`): the time step (a number, or `auto`: chosen by a pilot at
//! run time, `time.dt_auto`), the simulated duration and the averaging window.

use serde::de::{self, Deserializer, Visitor};
use serde::ser::Serializer;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Pilot samples per case of `time.dt: auto` by default.
pub const DT_AUTO_SAMPLES: u64 = 32;

/// The largest candidate step of `time.dt: auto` by default, as a share of the stability
/// limit (the smallest of the cases' nominal limits).
pub const DT_AUTO_SHARE: f64 = 0.5;

/// Candidate steps of `time.dt: auto` when `dt0` is not given: dt0 is the top step (the
/// share of the limit) halved `DT_AUTO_RUNGS − 1` times, so that the ladder dt0·2^k,
/// k = 0 … 3, ends at the share of the limit.
pub const DT_AUTO_RUNGS: u32 = 4;

/// Time integration.
#[derive(Debug, Clone, PartialEq)]
pub struct Time {
    /// Time step (s). Paper: 3e-5. With [`Time::auto`], the smallest candidate of the
    /// pilot (`dt_auto.dt0`, or its default from the stability limit, set when the study
    /// is loaded) until the run chooses the step.
    pub dt: f64,
    /// Simulated duration (s). Paper: 16.
    pub t_end: f64,
    /// Start of the averaging window (s). Paper: 7 (the last 9 s are averaged).
    pub t_avg: f64,
    /// The file says `dt: auto`: the run chooses the step (`runner::dtstep::choose`).
    pub auto: bool,
    /// The pilot's settings (`time.dt_auto`; only with `dt: auto`).
    pub dt_auto: Option<DtAuto>,
    /// The step chosen by a pilot and its evidence (`time.dt_chosen`, written by a run
    /// into the study as run; the simulation reads only `dt`).
    pub dt_chosen: Option<DtChosen>,
}

/// The pilot of `time.dt: auto` (`time.dt_auto`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DtAuto {
    /// Pilot samples per case (default [`DT_AUTO_SAMPLES`], at least 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<u64>,
    /// The largest shift of W̄'s mean (%, its whole 95 % interval within ±this) a candidate
    /// may show against the smallest (default `analysis::step::ADEQUATE_PCT`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance_pct: Option<f64>,
    /// The smallest candidate (s); default: the top candidate halved
    /// `DT_AUTO_RUNGS − 1` times.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt0: Option<f64>,
    /// The largest candidate, as a share of the stability limit (0 < share ≤ 1, default
    /// [`DT_AUTO_SHARE`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_share_of_limit: Option<f64>,
}

impl DtAuto {
    /// Pilot samples per case.
    pub fn samples(&self) -> u64 {
        self.samples.unwrap_or(DT_AUTO_SAMPLES)
    }
    /// The tolerance on the mean's shift (%).
    pub fn tolerance_pct(&self) -> f64 {
        self.tolerance_pct
            .unwrap_or(crate::analysis::step::ADEQUATE_PCT)
    }
    /// The largest candidate's share of the stability limit.
    pub fn share(&self) -> f64 {
        self.max_share_of_limit.unwrap_or(DT_AUTO_SHARE)
    }
}

/// The step a pilot chose and its evidence (`time.dt_chosen` of a study as run).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DtChosen {
    /// The chosen step (s): `time.dt` of the study as run.
    pub dt: f64,
    /// Pilot samples per case.
    pub samples: u64,
    /// The tolerance on the mean's shift (%).
    pub tolerance_pct: f64,
    /// The largest step allowed (s): the share of the smallest stability limit.
    pub max_dt: f64,
    /// The candidates piloted, smallest first.
    pub ladder: Vec<DtRung>,
}

/// One candidate step of the pilot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DtRung {
    /// The candidate step (s).
    pub dt: f64,
    /// Whether it agrees with the smallest in every case (verdict, scorecard rows, the
    /// mean's shift within the tolerance; no more failed samples).
    pub pass: bool,
    /// The scorecard rows whose status differs from the smallest's (ids).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rows_moved: Vec<String>,
    /// Each case at this step.
    pub cases: Vec<DtRungCase>,
}

/// One case at one candidate step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DtRungCase {
    /// Case name.
    pub case: String,
    /// The case's verdict on the pilot samples (`suitable`, `unsuitable`, `inconclusive`).
    pub verdict: String,
    /// W̄'s mean on the pilot samples (mW).
    pub mean_mw: f64,
    /// The mean's shift against the smallest candidate (%), None when it is not a
    /// percentage.
    pub shift_pct: Option<f64>,
    /// Its 95 % paired bootstrap interval (%).
    pub interval_pct: Option<(f64, f64)>,
    /// Samples that failed at this step or at the smallest.
    pub failed: usize,
    /// Whether the case agrees with the smallest at this step.
    pub pass: bool,
}

/// The time step as written: a number or `auto`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Step {
    Number(f64),
    Auto,
}

impl Serialize for Step {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Step::Number(x) => s.serialize_f64(*x),
            Step::Auto => s.serialize_str("auto"),
        }
    }
}

impl<'de> Deserialize<'de> for Step {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Step;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number (the time step in s) or `auto`")
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> Result<Step, E> {
                Ok(Step::Number(x))
            }
            fn visit_i64<E: de::Error>(self, x: i64) -> Result<Step, E> {
                Ok(Step::Number(x as f64))
            }
            fn visit_u64<E: de::Error>(self, x: u64) -> Result<Step, E> {
                Ok(Step::Number(x as f64))
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<Step, E> {
                if s == "auto" {
                    Ok(Step::Auto)
                } else {
                    Err(E::invalid_value(de::Unexpected::Str(s), &self))
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// `time:` as a file writes it.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TimeFile {
    dt: Step,
    t_end: f64,
    t_avg: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    dt_auto: Option<DtAuto>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    dt_chosen: Option<DtChosen>,
}

impl Serialize for Time {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        TimeFile {
            dt: if self.auto {
                Step::Auto
            } else {
                Step::Number(self.dt)
            },
            t_end: self.t_end,
            t_avg: self.t_avg,
            dt_auto: self.dt_auto.clone(),
            dt_chosen: self.dt_chosen.clone(),
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for Time {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let f = TimeFile::deserialize(d)?;
        let (dt, auto) = match f.dt {
            Step::Number(x) => (x, false),
            // dt0, or 0 until the study's loading sets its default (`study::dt_auto`)
            Step::Auto => (f.dt_auto.as_ref().and_then(|a| a.dt0).unwrap_or(0.0), true),
        };
        Ok(Time {
            dt,
            t_end: f.t_end,
            t_avg: f.t_avg,
            auto,
            dt_auto: f.dt_auto,
            dt_chosen: f.dt_chosen,
        })
    }
}

impl Time {
    /// A time step of `dt` (s), `t_end` and `t_avg` as given, no pilot.
    pub fn fixed(dt: f64, t_end: f64, t_avg: f64) -> Time {
        Time {
            dt,
            t_end,
            t_avg,
            auto: false,
            dt_auto: None,
            dt_chosen: None,
        }
    }

    /// The pilot's settings of a `dt: auto` study (the defaults when `dt_auto` is absent);
    /// None for a number.
    pub fn pilot(&self) -> Option<DtAuto> {
        self.auto.then(|| self.dt_auto.clone().unwrap_or_default())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A number is written as before (no new key); `auto` is written back as `auto` with
    /// its settings; anything else is refused.
    #[test]
    fn the_step_is_a_number_or_auto() {
        let t: Time = serde_yaml::from_str("dt: 3.0e-5\nt_end: 2.0\nt_avg: 1.0\n").unwrap();
        assert_eq!(t, Time::fixed(3.0e-5, 2.0, 1.0));
        assert_eq!(
            serde_yaml::to_string(&t).unwrap(),
            "dt: 0.00003\nt_end: 2.0\nt_avg: 1.0\n"
        );
        let a: Time =
            serde_yaml::from_str("dt: auto\nt_end: 2.0\nt_avg: 1.0\ndt_auto: {dt0: 1.0e-5}\n")
                .unwrap();
        assert!(a.auto && a.dt == 1.0e-5 && a.pilot().unwrap().samples() == DT_AUTO_SAMPLES);
        let back = serde_yaml::to_string(&a).unwrap();
        assert!(back.starts_with("dt: auto\n"), "{back}");
        assert!(serde_yaml::from_str::<Time>("dt: fast\nt_end: 2.0\nt_avg: 1.0\n").is_err());
        assert_eq!(Time::fixed(1.0, 2.0, 1.0).pilot(), None);
    }
}
