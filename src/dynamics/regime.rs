//! Motion regimes of one sample: the names ([`Regime`], the one list of them), the
//! thresholds that pick one ([`Regimes`], `regimes:` in a study file) and the rule that
//! does ([`classify`], docs/MODEL.md §4.5).
//!
//! The rule first asks what kind of contact the sample has, then how it moves in it:
//! no contact; lasting contact (contact fraction ≥ `rubbing_above`), which is sticking when
//! mostly stuck and rubbing otherwise; a whirl (the study's `whirl_above`), rubbing;
//! intermittent contact, impacting when its contacts mostly stick or slide slowly against
//! the impact speed, impact-sliding otherwise. Sticking is a lasting contact that does not
//! slide: a tube that strikes the support and rebounds without sliding (a one-directional
//! drive, m1 = m2 and β = 0, hits the ring square on) sticks through each short contact,
//! and is impacting, not sticking.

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
    /// Intermittent contact with little sliding: contact mostly sticking (stick fraction
    /// at least `sticking_above`) or sliding / impact speed below `impacting_below`.
    Impacting,
    /// Impacts with sliding (none of the other rules holds).
    ImpactSliding,
    /// Lasting contact: contact fraction at least `rubbing_above`, or whirling in contact.
    Rubbing,
    /// Lasting contact (contact fraction at least `rubbing_above`) spent mostly sticking
    /// (stick fraction at least `sticking_above`).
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

/// Regimes are ordered by name, so that a map keyed by regime (`BTreeMap<Regime, _>`)
/// lists them as summary.json always has: alphabetically.
impl Ord for Regime {
    fn cmp(&self, other: &Regime) -> std::cmp::Ordering {
        self.as_str().cmp(other.as_str())
    }
}

impl PartialOrd for Regime {
    fn partial_cmp(&self, other: &Regime) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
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
    /// Fraction of contact time spent sticking at or above which a lasting contact
    /// (contact fraction ≥ `rubbing_above`) is "sticking" and intermittent contact is
    /// "impacting" (impacts that do not slide).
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

/// What the regime is decided on (fractions, m/s, turns per drive cycle).
#[derive(Debug, Clone, Copy, Default)]
pub struct Motion {
    /// Fraction of the window in contact.
    pub contact: f64,
    /// Fraction of contact time sticking.
    pub stick: f64,
    /// Mean sliding speed in contact.
    pub slide_speed: f64,
    /// Mean normal speed at impact.
    pub impact_speed: f64,
    /// Net turns around the support per drive cycle (signed).
    pub turns_per_cycle: f64,
}

/// Motion regime from the study's thresholds. First rule that holds, in this order:
///
/// 1. no contact: contact fraction < `no_contact_below`;
/// 2. lasting contact, contact fraction ≥ `rubbing_above`: sticking when the stick
///    fraction of contact time is ≥ `sticking_above`, else rubbing (continuous sliding
///    contact);
/// 3. rubbing when the study sets `whirl_above` and the tube goes round the support at
///    least that many turns per drive cycle while in contact at least
///    `whirl_contact_above` of the time (whirling on the support: it slides all the way
///    round, so it cannot be mostly stuck);
/// 4. intermittent contact: impacting when the contacts mostly stick (stick fraction ≥
///    `sticking_above`: the impacts do not slide) or slide slowly (sliding speed / impact
///    speed < `impacting_below`);
/// 5. impact-sliding otherwise.
///
/// Sticking is asked only of a lasting contact: before, it was asked first, and a tube
/// impacting without sliding (stuck through each short contact) was called sticking.
pub fn classify(r: &Regimes, m: &Motion) -> Regime {
    let whirl = r
        .whirl_above
        .is_some_and(|w| m.turns_per_cycle.abs() >= w && m.contact >= r.whirl_contact_above);
    let mostly_stuck = m.stick >= r.sticking_above;
    if m.contact < r.no_contact_below {
        Regime::NoContact
    } else if m.contact >= r.rubbing_above {
        if mostly_stuck {
            Regime::Sticking
        } else {
            Regime::Rubbing
        }
    } else if whirl {
        Regime::Rubbing
    } else if mostly_stuck
        || (m.impact_speed > 0.0 && m.slide_speed / m.impact_speed < r.impacting_below)
    {
        Regime::Impacting
    } else {
        Regime::ImpactSliding
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(contact: f64, stick: f64, slide: f64, impact: f64, turns: f64) -> Motion {
        Motion {
            contact,
            stick,
            slide_speed: slide,
            impact_speed: impact,
            turns_per_cycle: turns,
        }
    }

    /// The boundary between sticking and impacting: a mostly stuck contact is sticking
    /// only when it lasts (contact fraction ≥ `rubbing_above`); the same stick fraction
    /// in short contacts is impacting, whatever the sliding speed of its few sliding
    /// steps; below `sticking_above` the sliding decides as before.
    #[test]
    fn sticking_needs_lasting_contact() {
        let r = Regimes::default();
        let (stuck, slides) = (r.sticking_above, r.sticking_above - 1e-9);
        // lasting contact: the stick fraction splits sticking from rubbing at its threshold
        assert_eq!(
            classify(&r, &m(r.rubbing_above, stuck, 0.05, 0.1, 0.0)),
            Regime::Sticking
        );
        assert_eq!(
            classify(&r, &m(r.rubbing_above, slides, 0.05, 0.1, 0.0)),
            Regime::Rubbing
        );
        // just short of lasting contact, the same stick fraction is impacting
        let short = r.rubbing_above - 1e-9;
        assert_eq!(
            classify(&r, &m(short, stuck, 0.05, 0.1, 0.0)),
            Regime::Impacting
        );
        // impacts that never slide (stick 1, sliding speed 0): impacting, not sticking
        assert_eq!(
            classify(&r, &m(0.27, 1.0, 0.0, 0.024, 0.0)),
            Regime::Impacting
        );
        // short contacts mostly sliding, fast: impact-sliding; slow: impacting
        assert_eq!(
            classify(&r, &m(0.3, slides, 0.05, 0.1, 0.0)),
            Regime::ImpactSliding
        );
        assert_eq!(
            classify(&r, &m(0.3, slides, 0.005, 0.1, 0.0)),
            Regime::Impacting
        );
        // a whirl is rubbing, however the study's stick threshold is met
        let w = Regimes {
            whirl_above: Some(0.98),
            ..Regimes::default()
        };
        assert_eq!(
            classify(&w, &m(0.5, stuck, 0.05, 0.1, -0.99)),
            Regime::Rubbing
        );
        // no contact first
        assert_eq!(
            classify(&r, &m(r.no_contact_below - 1e-12, 1.0, 0.0, 0.1, 0.0)),
            Regime::NoContact
        );
    }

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

    #[test]
    fn regimes_by_threshold() {
        let r = Regimes::default();
        assert_eq!(classify(&r, &m(0.0, 0.0, 0.0, 0.0, 0.0)), Regime::NoContact);
        // short contacts mostly stuck are impacts that do not slide; lasting ones stick
        assert_eq!(classify(&r, &m(0.3, 0.8, 0.0, 0.1, 0.0)), Regime::Impacting);
        assert_eq!(classify(&r, &m(0.95, 0.8, 0.0, 0.1, 0.0)), Regime::Sticking);
        assert_eq!(classify(&r, &m(0.95, 0.1, 0.05, 0.0, 0.0)), Regime::Rubbing);
        assert_eq!(
            classify(&r, &m(0.2, 0.1, 0.001, 0.1, 0.0)),
            Regime::Impacting
        );
        assert_eq!(
            classify(&r, &m(0.2, 0.1, 0.05, 0.1, 0.0)),
            Regime::ImpactSliding
        );
        // without `whirl_above` the turns do not matter
        assert_eq!(
            classify(&r, &m(0.5, 0.1, 0.05, 0.1, 1.0)),
            Regime::ImpactSliding
        );
    }

    #[test]
    fn whirling_counts_as_rubbing_when_the_study_says_so() {
        let r = Regimes {
            whirl_above: Some(0.95),
            whirl_contact_above: 0.25,
            ..Regimes::default()
        };
        assert_eq!(
            classify(&r, &m(0.5, 0.1, 0.05, 0.1, -0.99)),
            Regime::Rubbing
        );
        assert_eq!(classify(&r, &m(0.5, 0.1, 0.05, 0.1, 0.97)), Regime::Rubbing);
        assert_eq!(
            classify(&r, &m(0.5, 0.1, 0.05, 0.1, 0.9)),
            Regime::ImpactSliding
        );
        assert_eq!(
            classify(&r, &m(0.2, 0.1, 0.05, 0.1, 1.0)),
            Regime::ImpactSliding
        );
        // a whirl slides round the support: rubbing, whatever its stick fraction
        assert_eq!(classify(&r, &m(0.5, 0.7, 0.05, 0.1, 1.0)), Regime::Rubbing);
    }
}
