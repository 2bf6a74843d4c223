//! The verdict's robustness to its own rule parameters (docs/MODEL.md §9.12): each
//! parameter moved one at a time by ±20 % (relative; shares and fractions by ±2 points),
//! the verdict recomputed from the case's rule values (no new simulation, no new
//! bootstrap), and on a change the flip value found by bisection. A verdict that flips
//! inside the range is inconclusive, with a `robustness` reason naming the parameter.

use super::{
    DecideInput, Decision, MotionGroups, PEAKS_BC_BIMODAL, PEAKS_DIP_ALPHA, Rule, Verdict,
    VerdictRules, rule,
};
use crate::analysis::RegimeShares;
use crate::analysis::limits_text;
use serde::Serialize;

/// How the robustness check moves a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Move {
    /// By ±20 % of its value.
    Relative,
    /// By ±2 points (a share or fraction: ±0.02).
    Points,
    /// Not moved (an integer: `max_modes`, `min_samples`).
    NotMoved,
}

/// Relative move of [`Move::Relative`].
pub const RELATIVE: f64 = 0.2;
/// Move of [`Move::Points`].
pub const POINTS: f64 = 0.02;

/// One rule parameter the verdict rests on: its key, value, default and where the value
/// comes from (for the report's and `check`'s rules table).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RuleSetting {
    /// The study key (`analysis.verdict.max_extremes_ratio`), or a built-in constant's
    /// name (`peaks_dip_alpha (built in)`).
    pub key: String,
    /// The value in force.
    pub value: f64,
    /// Its default.
    pub default: f64,
    /// The value differs from the default (the study set it); built-in constants: false.
    pub from_study: bool,
    /// How the robustness check moves it.
    pub moved: Move,
    /// Whether it decides the verdict (false: `motion_dip_alpha` without motion features;
    /// `min_dominant_regime` decides either way: the labels' share without motion
    /// features, the smallest group a second regime needs with them).
    pub decides: bool,
}

/// The parameters of the verdict's rules, as the robustness check moves them.
#[derive(Debug, Clone, Copy)]
struct Params {
    max_extremes_ratio: f64,
    motion_dip_alpha: f64,
    peaks_dip_alpha: f64,
    peaks_bc: f64,
    prominence: f64,
    max_flip_share: f64,
    min_dominant: f64,
    valley_ratio: f64,
}

/// The case's rule values, fixed while the parameters move.
struct Facts<'a> {
    max_modes: usize,
    modes: usize,
    modes_at: Option<&'a (dyn Fn(f64) -> usize + Sync)>,
    extremes_ratio: f64,
    motion: Option<&'a MotionGroups>,
    dominant: f64,
    dip_p: f64,
    bc: f64,
    flip_share: Option<f64>,
}

/// The verdict [`super::decide`] gives with parameters `p` (the bootstrap's flip share
/// held at its nominal value).
fn outcome(p: &Params, f: &Facts) -> Verdict {
    let modes = f.modes_at.map_or(f.modes, |c| c(p.prominence));
    let others_fail = f.extremes_ratio.is_nan()
        || f.extremes_ratio > p.max_extremes_ratio
        || match f.motion {
            Some(g) => g.separated_at(p.motion_dip_alpha, 1.0 - p.min_dominant, p.valley_ratio),
            None => f.dominant < p.min_dominant,
        };
    if modes > f.max_modes && !others_fail && !(f.dip_p < p.peaks_dip_alpha || f.bc >= p.peaks_bc) {
        return Verdict::Inconclusive;
    }
    let v = if others_fail || modes > f.max_modes {
        Verdict::Unsuitable
    } else {
        Verdict::Suitable
    };
    match f.flip_share {
        Some(s) if s > p.max_flip_share => Verdict::Inconclusive,
        _ => v,
    }
}

/// A parameter to move: its key, how, and its slot in [`Params`].
type Slot = (&'static str, Move, fn(&mut Params) -> &mut f64);

fn slots(motion: bool, prominence: bool) -> Vec<Slot> {
    let mut s: Vec<Slot> = vec![
        ("analysis.verdict.max_extremes_ratio", Move::Relative, |p| {
            &mut p.max_extremes_ratio
        }),
    ];
    if motion {
        s.push(("analysis.verdict.motion_dip_alpha", Move::Relative, |p| {
            &mut p.motion_dip_alpha
        }));
        s.push(("motion_valley_ratio (built in)", Move::Relative, |p| {
            &mut p.valley_ratio
        }));
    }
    // the labels' dominant share without motion features; with them, the smallest
    // group a second regime needs (1 − min_dominant_regime)
    s.push(("analysis.verdict.min_dominant_regime", Move::Points, |p| {
        &mut p.min_dominant
    }));
    s.push(("peaks_dip_alpha (built in)", Move::Relative, |p| {
        &mut p.peaks_dip_alpha
    }));
    s.push(("peaks_bc_bimodal (built in)", Move::Relative, |p| {
        &mut p.peaks_bc
    }));
    if prominence {
        s.push(("analysis.prominence", Move::Points, |p| &mut p.prominence));
    }
    s.push(("analysis.verdict.max_flip_share", Move::Points, |p| {
        &mut p.max_flip_share
    }));
    s
}

/// The robustness check of the conclusive verdict `v` ([`super::decide`]): on a flip
/// inside the range the verdict becomes inconclusive with a failing `robustness` reason
/// first ("unsuitable if `analysis.verdict.max_extremes_ratio` ≤ 4.37, suitable above"),
/// otherwise a passing one last ("the verdict holds for every rule parameter within
/// ±20 % …"). A nominal recomputation that does not give `v` (it should always) leaves
/// `v` as it is.
pub(super) fn check(
    rules: &VerdictRules,
    modes: usize,
    regimes: &RegimeShares,
    extremes_ratio: f64,
    input: &DecideInput,
    mut v: Decision,
) -> Decision {
    let nominal = Params {
        max_extremes_ratio: rules.max_extremes_ratio,
        motion_dip_alpha: rules.motion_dip_alpha,
        peaks_dip_alpha: PEAKS_DIP_ALPHA,
        peaks_bc: PEAKS_BC_BIMODAL,
        prominence: input.prominence,
        max_flip_share: rules.max_flip_share,
        min_dominant: rules.min_dominant_regime,
        valley_ratio: super::motion::VALLEY_RATIO,
    };
    let facts = Facts {
        max_modes: rules.max_modes,
        modes,
        modes_at: input.modes_at,
        extremes_ratio,
        motion: input.motion,
        dominant: regimes.values().copied().fold(0.0, f64::max),
        dip_p: input.dip_p_value,
        bc: input.bimodality_coefficient,
        flip_share: v
            .reasons
            .iter()
            .find(|r| r.rule == Rule::Stability)
            .map(|r| r.value),
    };
    let v0 = outcome(&nominal, &facts);
    if v0 != v.verdict {
        return v;
    }
    let flips: Vec<Flip> = slots(input.motion.is_some(), input.modes_at.is_some())
        .into_iter()
        .filter_map(|s| flip(&nominal, &facts, v0, s))
        .collect();
    if let Some(f) = flips.first() {
        let more = if flips.len() > 1 {
            let keys: Vec<String> = flips[1..].iter().map(|f| format!("`{}`", f.key)).collect();
            format!("; {} also change it within the range", keys.join(", "))
        } else {
            String::new()
        };
        v.reasons.insert(
            0,
            rule(
                Rule::Robustness,
                f.at,
                f.nominal,
                false,
                format!(
                    "the verdict rests on a rule parameter: {} if `{}` {}, {} (the value in force, {}, is within 20 % of the flip{more})",
                    f.other.words(),
                    f.key,
                    f.shown,
                    match (f.strict, f.up) {
                        (true, true) => format!("{} at {} and below", v0.words(), f.shown_x),
                        (true, false) => format!("{} at {} and above", v0.words(), f.shown_x),
                        (false, true) => format!("{} below", v0.words()),
                        (false, false) => format!("{} above", v0.words()),
                    },
                    limits_text::limit(f.nominal),
                ),
            ),
        );
        v.verdict = Verdict::Inconclusive;
    } else {
        v.reasons.push(rule(
            Rule::Robustness,
            0.0,
            RELATIVE,
            true,
            "the verdict holds for every rule parameter within ±20 % (shares and fractions ±2 points), one at a time; max_modes and min_samples are integers and not moved, and the regimes.* thresholds change only the labels, which do not decide".into(),
        ));
    }
    v
}

/// The flip value `x` to five significant digits, rounded towards the flipped side (up
/// when the verdict flips at or above it, down when at or below), so that the printed
/// value itself gives the flipped verdict (3.30054 flipping at or below: "3.3005", not
/// "3.301"); trailing zeros trimmed.
fn toward(x: f64, up: bool) -> String {
    if !x.is_finite() || x == 0.0 {
        return limits_text::limit(x);
    }
    let mag = x.abs().log10().floor() as i32;
    let d = (4 - mag).max(0);
    let scale = 10f64.powi(d);
    let r = if up {
        (x * scale).ceil() / scale
    } else {
        (x * scale).floor() / scale
    };
    let s = format!("{r:.0$}", d as usize);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A parameter whose move flips the verdict.
struct Flip {
    key: &'static str,
    nominal: f64,
    /// The flip value nearest the nominal one (bisection, on the flipped side).
    at: f64,
    /// Moving up flips it.
    up: bool,
    other: Verdict,
    /// The flip in words ("≤ 3.3005", "< 4.5"), [`shown`].
    shown: String,
    /// Its number alone ("4.5").
    shown_x: String,
    /// The flip is at the printed number itself, which keeps the verdict ("< 4.5").
    strict: bool,
}

/// The flip value `at` (on the flipped side, found by bisection) as the page prints it,
/// so that what it says holds: the limit's 4 significant digits when that number gives
/// the flipped verdict (`≤ x`, `≥ x`), or when the flip is that number itself, which
/// keeps the nominal verdict (`< x`, `> x`: max/min 4.5 against a limit flips below
/// 4.5); else 5 significant digits rounded towards the flipped side ([`toward`]).
/// `gives(x)`: the verdict at parameter value x. Returns (words, number, strict).
fn shown(
    at: f64,
    up: bool,
    other: Verdict,
    gives: &dyn Fn(f64) -> Verdict,
) -> (String, String, bool) {
    let r: f64 = limits_text::limit(at).parse().unwrap_or(at);
    let (le, lt) = if up { ("≥", ">") } else { ("≤", "<") };
    if gives(r) == other {
        let x = limits_text::limit(r);
        return (format!("{le} {x}"), x, false);
    }
    if (r - at).abs() <= 1e-9 * r.abs().max(1e-300) {
        let x = limits_text::limit(r);
        return (format!("{lt} {x}"), x, true);
    }
    let x = toward(at, up);
    (format!("{le} {x}"), x, false)
}

/// Whether moving slot `s` within its range flips `v0`, and where (40 bisection steps
/// between the nominal value and the first end that flips it, down first).
fn flip(nominal: &Params, f: &Facts, v0: Verdict, s: Slot) -> Option<Flip> {
    let (key, how, slot) = s;
    let mut p = *nominal;
    let x0 = *slot(&mut p);
    let step = match how {
        Move::Relative => RELATIVE * x0.abs(),
        Move::Points => POINTS,
        Move::NotMoved => return None,
    };
    let at = |x: f64| {
        let mut q = *nominal;
        *slot(&mut q) = x;
        outcome(&q, f)
    };
    for up in [false, true] {
        let end = if up { x0 + step } else { (x0 - step).max(0.0) };
        let other = at(end);
        if other == v0 {
            continue;
        }
        let (mut inside, mut outside) = (x0, end);
        for _ in 0..40 {
            let mid = 0.5 * (inside + outside);
            if at(mid) == v0 {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        let other = at(outside);
        let (shown, shown_x, strict) = shown(outside, up, other, &at);
        return Some(Flip {
            key,
            nominal: x0,
            at: outside,
            up,
            other,
            shown,
            shown_x,
            strict,
        });
    }
    None
}

/// The rule parameters of `rules` and the study's prominence, with their defaults and
/// how the robustness check moves them; `motion`: the motion features are known (the
/// motion rule and its level then decide, and `min_dominant_regime` sets its smallest
/// group).
pub fn settings(rules: &VerdictRules, prominence: f64, motion: bool) -> Vec<RuleSetting> {
    let d = VerdictRules::default();
    let set = |key: &str, value: f64, default: f64, moved: Move, decides: bool| RuleSetting {
        key: key.into(),
        value,
        default,
        from_study: value != default,
        moved,
        decides,
    };
    vec![
        set(
            "analysis.verdict.max_modes",
            rules.max_modes as f64,
            d.max_modes as f64,
            Move::NotMoved,
            true,
        ),
        set(
            "analysis.verdict.max_extremes_ratio",
            rules.max_extremes_ratio,
            d.max_extremes_ratio,
            Move::Relative,
            true,
        ),
        set(
            "analysis.verdict.motion_dip_alpha",
            rules.motion_dip_alpha,
            d.motion_dip_alpha,
            Move::Relative,
            motion,
        ),
        set(
            "analysis.verdict.min_dominant_regime",
            rules.min_dominant_regime,
            d.min_dominant_regime,
            Move::Points,
            true,
        ),
        set(
            "analysis.verdict.min_samples",
            rules.min_samples as f64,
            d.min_samples as f64,
            Move::NotMoved,
            true,
        ),
        set(
            "analysis.verdict.max_flip_share",
            rules.max_flip_share,
            d.max_flip_share,
            Move::Points,
            true,
        ),
        set(
            "analysis.prominence",
            prominence,
            crate::analysis::AnalysisSettings::default().prominence,
            Move::Points,
            true,
        ),
        RuleSetting {
            from_study: false,
            ..set(
                "peaks_dip_alpha (built in)",
                PEAKS_DIP_ALPHA,
                PEAKS_DIP_ALPHA,
                Move::Relative,
                true,
            )
        },
        RuleSetting {
            from_study: false,
            ..set(
                "peaks_bc_bimodal (built in)",
                PEAKS_BC_BIMODAL,
                PEAKS_BC_BIMODAL,
                Move::Relative,
                true,
            )
        },
        RuleSetting {
            from_study: false,
            ..set(
                "motion_valley_ratio (built in)",
                super::motion::VALLEY_RATIO,
                super::motion::VALLEY_RATIO,
                Move::Relative,
                motion,
            )
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::super::{DecideInput, decide};
    use super::*;
    use crate::dynamics::Regime;

    fn decide_at(ratio: f64) -> Decision {
        let y: Vec<f64> = (0..100).map(|i| 100.0 + i as f64).collect();
        let regimes = vec!["impact_sliding".to_string(); 100];
        let shares: RegimeShares = [(Regime::ImpactSliding, 1.0)].into_iter().collect();
        let one = |_: &[f64]| 1;
        let p = |_: &[f64]| 0.5;
        let modes_at = |_: f64| 1;
        decide(
            &VerdictRules::default(),
            1,
            &shares,
            ratio,
            &DecideInput {
                response: &y,
                regimes: Some(&regimes),
                failed: 0,
                first_error: None,
                runs_per_set: 0,
                gap_range: None,
                bootstrap: 0,
                seed: 0,
                dip_p_value: 0.5,
                bimodality_coefficient: 0.3,
                bandwidth_fallback: None,
                resample_dip_p: &p,
                motion: None,
                modes_at: Some(&modes_at),
                prominence: 0.05,
            },
            &one,
        )
    }

    /// max/min 4.5 against the rule's 5: suitable at 5, unsuitable at 4 (−20 %), so the
    /// verdict is inconclusive, naming the parameter and its flip value; at 3.0 nothing
    /// within ±20 % flips it and the holding sentence is a passing reason.
    #[test]
    fn a_threshold_that_flips_the_verdict_is_named() {
        let v = decide_at(4.5);
        assert_eq!(v.verdict, Verdict::Inconclusive, "{v:?}");
        let r = &v.reasons[0];
        assert_eq!(r.rule, Rule::Robustness);
        assert!(!r.pass);
        assert!((r.value - 4.5).abs() < 1e-9, "{r:?}");
        assert!(
            r.text.starts_with(
                "the verdict rests on a rule parameter: unsuitable if `analysis.verdict.max_extremes_ratio` < 4.5, suitable at 4.5 and above"
            ),
            "{}",
            r.text
        );
        let v = decide_at(3.0);
        assert_eq!(v.verdict, Verdict::Suitable, "{v:?}");
        let r = v.reasons.last().unwrap();
        assert_eq!(r.rule, Rule::Robustness);
        assert!(r.pass);
        assert!(
            r.text
                .starts_with("the verdict holds for every rule parameter within ±20 %"),
            "{}",
            r.text
        );
    }

    /// The flip value is printed on its flipped side (review of issue 30: 3.30054 was
    /// printed "≤ 3.301", where 3.3008 is suitable).
    #[test]
    fn the_flip_value_is_printed_on_its_side() {
        assert_eq!(toward(3.300_54, false), "3.3005");
        assert_eq!(toward(3.300_54, true), "3.3006");
        assert_eq!(toward(2.852_5, false), "2.8525");
        assert_eq!(toward(0.049_999_7, false), "0.049999");
        assert_eq!(toward(4.5, false), "4.5");
        assert_eq!(toward(120.0, true), "120");
    }

    #[test]
    fn settings_list_values_defaults_and_source() {
        let rules = VerdictRules {
            max_extremes_ratio: 4.0,
            ..VerdictRules::default()
        };
        let s = settings(&rules, 0.05, true);
        let e = s
            .iter()
            .find(|s| s.key == "analysis.verdict.max_extremes_ratio")
            .unwrap();
        assert_eq!((e.value, e.default, e.from_study), (4.0, 5.0, true));
        let d = s
            .iter()
            .find(|s| s.key == "analysis.verdict.min_dominant_regime")
            .unwrap();
        assert!(d.decides && !d.from_study);
        assert!(
            s.iter()
                .any(|s| s.key == "analysis.verdict.motion_dip_alpha" && s.decides)
        );
    }
}
