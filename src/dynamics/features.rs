//! The motion features of one sample (what its regime label is decided on, [`classify`],
//! and what the report plots the samples in), and the regime thresholds as a list of
//! settings (key, value, default, what it does) for the report's table, `check` and
//! `init`.
//!
//! Every feature is a column of samples.csv or a ratio of two of them: the sliding to
//! impact speed ratio is `sliding_speed_m_s / impact_speed_m_s` (undefined, NaN, for a
//! sample without impacts), as [`classify`] computes it.
//!
//! [`classify`]: super::regime::classify

use super::regime::{Motion, Regimes};

/// The motion features of one sample.
#[derive(Debug, Clone, Copy, Default)]
pub struct MotionFeatures {
    /// What the regime is decided on (contact and stick fractions, speeds, orbit turns).
    pub motion: Motion,
    /// Impacts (starts of contact) per drive cycle.
    pub impacts_per_cycle: f64,
}

/// One motion feature (the report's axes and the verdict's motion rule,
/// `analysis::verdict::motion`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Feature {
    /// Fraction of the averaging window in contact.
    ContactFraction,
    /// Impacts per drive cycle.
    ImpactsPerCycle,
    /// Net turns round the support per drive cycle (signed).
    #[serde(rename = "orbit_turns_per_cycle")]
    OrbitTurns,
    /// Fraction of the contact time spent sticking.
    StickFraction,
    /// Mean sliding speed in contact / mean normal impact speed.
    SlideImpactRatio,
}

impl Feature {
    /// Every feature, in the order the report lists them.
    pub const ALL: [Feature; 5] = [
        Feature::ContactFraction,
        Feature::ImpactsPerCycle,
        Feature::OrbitTurns,
        Feature::StickFraction,
        Feature::SlideImpactRatio,
    ];

    /// Its name in words (an axis label; every feature is dimensionless).
    pub const fn words(self) -> &'static str {
        match self {
            Feature::ContactFraction => "contact fraction",
            Feature::ImpactsPerCycle => "impacts per drive cycle",
            Feature::OrbitTurns => "orbit turns per drive cycle",
            Feature::StickFraction => "stick share of the contact time",
            Feature::SlideImpactRatio => "sliding / impact speed",
        }
    }

    /// The smallest spread q95 − q05 at which the feature takes part in the verdict's
    /// motion rule: below it the samples do not differ in this feature by more than its
    /// resolution (a fraction 0.02, a turn count 0.05, impacts per cycle 0.1, a speed
    /// ratio 0.05; docs/MODEL.md §9.12).
    pub const fn resolution(self) -> f64 {
        match self {
            Feature::ContactFraction | Feature::StickFraction => 0.02,
            Feature::ImpactsPerCycle => 0.1,
            Feature::OrbitTurns | Feature::SlideImpactRatio => 0.05,
        }
    }

    /// Where it is in samples.csv (a column, or a ratio of two).
    pub const fn column(self) -> &'static str {
        match self {
            Feature::ContactFraction => "contact_fraction",
            Feature::ImpactsPerCycle => "impacts_per_cycle",
            Feature::OrbitTurns => "orbit_turns_per_cycle",
            Feature::StickFraction => "stick_fraction",
            Feature::SlideImpactRatio => "sliding_speed_m_s / impact_speed_m_s",
        }
    }

    /// Its value for one sample (NaN where undefined: the speed ratio without impacts).
    pub fn of(self, f: &MotionFeatures) -> f64 {
        let m = &f.motion;
        match self {
            Feature::ContactFraction => m.contact,
            Feature::ImpactsPerCycle => f.impacts_per_cycle,
            Feature::OrbitTurns => m.turns_per_cycle,
            Feature::StickFraction => m.stick,
            Feature::SlideImpactRatio => {
                if m.impact_speed > 0.0 {
                    m.slide_speed / m.impact_speed
                } else {
                    f64::NAN
                }
            }
        }
    }
}

/// One regime threshold as a setting: its key under `regimes:`, value (None: off),
/// built-in default, the feature it cuts and what it does.
#[derive(Debug, Clone, PartialEq)]
pub struct RegimeSetting {
    /// The key under `regimes:` (`rubbing_above`).
    pub key: &'static str,
    /// The value in force (None: the rule is off).
    pub value: Option<f64>,
    /// The built-in default (None: off by default).
    pub default: Option<f64>,
    /// The feature it is compared with; the whirl threshold compares |orbit turns|.
    pub feature: Feature,
    /// What it does, in one sentence.
    pub what: &'static str,
}

impl Regimes {
    /// The thresholds as settings, in the order [`classify`](super::regime::classify)
    /// asks them.
    pub fn settings(&self) -> Vec<RegimeSetting> {
        let d = Regimes::default();
        let s = |key, value: f64, default: f64, feature, what| RegimeSetting {
            key,
            value: Some(value),
            default: Some(default),
            feature,
            what,
        };
        vec![
            s(
                "no_contact_below",
                self.no_contact_below,
                d.no_contact_below,
                Feature::ContactFraction,
                "contact fraction below which the motion is no contact",
            ),
            s(
                "rubbing_above",
                self.rubbing_above,
                d.rubbing_above,
                Feature::ContactFraction,
                "contact fraction at or above which the contact is lasting: rubbing, or sticking when mostly stuck",
            ),
            s(
                "sticking_above",
                self.sticking_above,
                d.sticking_above,
                Feature::StickFraction,
                "stick share of the contact time at or above which a lasting contact is sticking and intermittent contact impacting",
            ),
            RegimeSetting {
                key: "whirl_above",
                value: self.whirl_above,
                default: d.whirl_above,
                feature: Feature::OrbitTurns,
                what: "when set: |orbit turns per drive cycle| at or above which a tube in contact at least whirl_contact_above of the time is rubbing (whirling); off (null): an orbit with intermittent contact stays impact-sliding",
            },
            s(
                "whirl_contact_above",
                self.whirl_contact_above,
                d.whirl_contact_above,
                Feature::ContactFraction,
                "contact fraction the whirl rule needs (read only when whirl_above is set)",
            ),
            s(
                "impacting_below",
                self.impacting_below,
                d.impacting_below,
                Feature::SlideImpactRatio,
                "sliding / impact speed below which intermittent contact is impacting rather than impact-sliding",
            ),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every threshold of `Regimes` is a setting, with its value and default; the whirl
    /// rule's value is the study's and off by default.
    #[test]
    fn settings_list_every_threshold() {
        let r = Regimes {
            whirl_above: Some(0.98),
            rubbing_above: 0.8,
            ..Regimes::default()
        };
        let s = r.settings();
        let keys: Vec<&str> = s.iter().map(|x| x.key).collect();
        assert_eq!(
            keys,
            [
                "no_contact_below",
                "rubbing_above",
                "sticking_above",
                "whirl_above",
                "whirl_contact_above",
                "impacting_below"
            ]
        );
        let w = s.iter().find(|x| x.key == "whirl_above").unwrap();
        assert_eq!((w.value, w.default), (Some(0.98), None));
        let rb = s.iter().find(|x| x.key == "rubbing_above").unwrap();
        assert_eq!((rb.value, rb.default), (Some(0.8), Some(0.9)));
        // the serde schema has exactly these keys
        let yaml = serde_yaml_ng_keys();
        assert_eq!(yaml.len(), keys.len());
        for k in keys {
            assert!(yaml.contains(&k.to_string()), "{k}");
        }
    }

    fn serde_yaml_ng_keys() -> Vec<String> {
        match serde_json::to_value(Regimes::default()).unwrap() {
            serde_json::Value::Object(m) => m.keys().cloned().collect(),
            _ => unreachable!(),
        }
    }

    #[test]
    fn the_speed_ratio_is_undefined_without_impacts() {
        let mut f = MotionFeatures::default();
        f.motion.slide_speed = 0.2;
        assert!(Feature::SlideImpactRatio.of(&f).is_nan());
        f.motion.impact_speed = 0.1;
        assert_eq!(Feature::SlideImpactRatio.of(&f), 2.0);
    }
}
