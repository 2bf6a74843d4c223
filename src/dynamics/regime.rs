//! Motion regimes of one sample: the names ([`Regime`], the one list of them) and the
//! thresholds that pick one ([`Regimes`], `regimes:` in a study file).

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// The type of motion (the paper's "type of motion", §3.5). Serialised as its snake_case
/// name ([`Regime::as_str`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// Contact fraction below `no_contact_below`: the tube does not touch the support.
    NoContact,
    /// Impacts with little sliding (sliding / impact speed below `impacting_below`).
    Impacting,
    /// Impacts with sliding (none of the other rules holds).
    ImpactSliding,
    /// Lasting contact: contact fraction at least `rubbing_above`, or whirling in contact.
    Rubbing,
    /// Contact spent mostly sticking (stick fraction at least `sticking_above`).
    Sticking,
}

impl Regime {
    /// Every regime, in the order the report lists them.
    pub const ALL: [Regime; 5] = [
        Regime::NoContact,
        Regime::Impacting,
        Regime::ImpactSliding,
        Regime::Rubbing,
        Regime::Sticking,
    ];

    /// The names of [`Regime::ALL`], in the same order.
    pub const NAMES: [&'static str; 5] = {
        let mut names = [""; 5];
        let mut i = 0;
        while i < names.len() {
            names[i] = Regime::ALL[i].as_str();
            i += 1;
        }
        names
    };

    /// The snake_case name (as in the study file, samples.csv and the report).
    pub const fn as_str(self) -> &'static str {
        match self {
            Regime::NoContact => "no_contact",
            Regime::Impacting => "impacting",
            Regime::ImpactSliding => "impact_sliding",
            Regime::Rubbing => "rubbing",
            Regime::Sticking => "sticking",
        }
    }

    /// The regime of a name ([`Regime::as_str`]), None for any other text.
    pub fn parse(name: &str) -> Option<Regime> {
        Regime::ALL.into_iter().find(|r| r.as_str() == name)
    }
}

impl fmt::Display for Regime {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A name that is not one of [`Regime::NAMES`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownRegime(pub String);

impl fmt::Display for UnknownRegime {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown regime {:?}, expected one of: {}",
            self.0,
            Regime::NAMES.join(", ")
        )
    }
}

impl std::error::Error for UnknownRegime {}

impl FromStr for Regime {
    type Err = UnknownRegime;
    fn from_str(s: &str) -> Result<Regime, UnknownRegime> {
        Regime::parse(s).ok_or_else(|| UnknownRegime(s.to_string()))
    }
}

/// Thresholds that name the motion regime of one sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Regimes {
    /// Contact time fraction below which the motion is "no contact".
    #[serde(default = "default_no_contact")]
    pub no_contact_below: f64,
    /// Fraction of contact time spent sticking at or above which the motion is "sticking".
    #[serde(default = "default_sticking")]
    pub sticking_above: f64,
    /// Contact time fraction at or above which the motion is "rubbing" (continuous contact).
    #[serde(default = "default_rubbing")]
    pub rubbing_above: f64,
    /// Ratio (mean sliding speed in contact) / (mean normal impact speed) below which
    /// intermittent contact is "impacting" rather than "impact-sliding".
    #[serde(default = "default_impacting")]
    pub impacting_below: f64,
    /// When set: a tube going round the support at least this many turns per drive cycle
    /// (|orbit_turns_per_cycle|, e.g. 0.95) while in contact at least
    /// `whirl_contact_above` of the time is also "rubbing" (whirling on the support with
    /// short losses of contact). Off by default.
    #[serde(default)]
    pub whirl_above: Option<f64>,
    /// Contact time fraction the whirling rule needs (default 0.25).
    #[serde(default = "default_whirl_contact")]
    pub whirl_contact_above: f64,
}

fn default_whirl_contact() -> f64 {
    0.25
}

fn default_no_contact() -> f64 {
    1.0e-3
}
fn default_sticking() -> f64 {
    0.5
}
fn default_rubbing() -> f64 {
    0.9
}
fn default_impacting() -> f64 {
    0.1
}

impl Default for Regimes {
    fn default() -> Self {
        Regimes {
            no_contact_below: default_no_contact(),
            sticking_above: default_sticking(),
            rubbing_above: default_rubbing(),
            impacting_below: default_impacting(),
            whirl_above: None,
            whirl_contact_above: default_whirl_contact(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        assert_eq!(
            Regime::NAMES,
            [
                "no_contact",
                "impacting",
                "impact_sliding",
                "rubbing",
                "sticking"
            ]
        );
        for r in Regime::ALL {
            assert_eq!(r.as_str().parse::<Regime>(), Ok(r));
            assert_eq!(r.to_string(), r.as_str());
            let yaml = serde_yaml::to_string(&r).unwrap();
            assert_eq!(yaml.trim(), r.as_str());
            assert_eq!(serde_yaml::from_str::<Regime>(&yaml).unwrap(), r);
        }
        assert!("impact-sliding".parse::<Regime>().is_err());
        assert_eq!(Regime::parse("none"), None);
    }
}
