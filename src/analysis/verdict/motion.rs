//! The motion rule `motion_groups`: whether a case's samples form separated groups in
//! their motion features (docs/MODEL.md §9.12). The labels of [`crate::dynamics::Regime`]
//! cut a continuum at thresholds; they name the motions but do not decide. What decides
//! is the same evidence standard as the pdf's peaks: Hartigan's dip test on each motion
//! feature that varies by more than its resolution, with a Bonferroni level over them.
//!
//! The dip test alone is not enough at a thousand samples: it rejects one family for two
//! overlapping lobes (the paper's case 1: contact fraction in two lobes whose density
//! between them stays at 76–89 % of the lower lobe's peak) and for a group of 20 samples
//! (case 1's 2 % rubbing). Separated groups are those the paper means: "several peaks
//! separated by" a near-empty range. So, for each feature whose dip test rejects, the
//! valleys of its KDE (Silverman bandwidth; the lowest density between consecutive peaks
//! of prominence ≥ 1 % of the highest density, [`SPLIT_PROMINENCE`]) are examined:
//!
//! - **Depth**: a valley separates two groups when its density is at most
//!   [`VALLEY_RATIO`] (one half) of the lower of its two peaks — the two groups are
//!   resolved at half height, the classical resolution criterion for two peaks (two equal
//!   normal groups 3.3 standard deviations apart, where the mixture turns bimodal at 2).
//! - **Size**: the smaller side of the samples split there holds at least
//!   `1 − min_dominant_regime` of them (default 5 %, the paper's "the type of motion remains
//!   the same" for 95 %).
//!
//! The rule fails only if some rejecting feature has a valley that is deep enough and a
//! smaller side large enough; overlapping lobes and smaller separated minorities are
//! described in the reason ("a separate group of 2.1 % of the samples in contact fraction
//! (p = 0.002), below the 5 % a second regime needs").

use super::{Rule, RuleOutcome, rule};
use crate::analysis::limits_text::{self, Kind};
use crate::analysis::stats::quantile;
use crate::analysis::{modes, pdf};
use serde::Serialize;

/// A motion feature of a sample (samples.csv columns, or a ratio of two): the one list
/// of [`crate::dynamics::features`], which the labels and the report's figure use too.
pub use crate::dynamics::features::Feature as MotionFeature;

/// Each sample's motion features (successful samples, index order), by feature.
pub type MotionColumns = Vec<(MotionFeature, Vec<f64>)>;

/// One feature's part in the motion rule.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FeatureTest {
    /// The feature.
    pub feature: MotionFeature,
    /// 5 % quantile of its finite values.
    pub q05: f64,
    /// 95 % quantile.
    pub q95: f64,
    /// Whether q95 − q05 exceeds [`MotionFeature::resolution`].
    pub takes_part: bool,
    /// The dip test's simulated p-value (features taking part only).
    pub dip_p: Option<f64>,
    /// Every valley of the feature's KDE with the smaller side's share when the values
    /// are split there, [`splits`] (features taking part only; empty otherwise).
    pub splits: Vec<Split>,
}

/// A valley of a feature's KDE as a possible split into two groups.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Split {
    /// The valley's density / the lower of its two peaks' (0: an empty range between them).
    pub ratio: f64,
    /// The smaller side's share of the finite values split at the valley.
    pub minority: f64,
}

impl FeatureTest {
    /// The valley at most `max_ratio` deep with the largest smaller side (the first on
    /// ties; None: no such valley — one peak, or lobes that overlap).
    pub fn split(&self, max_ratio: f64) -> Option<Split> {
        self.splits.iter().filter(|s| s.ratio <= max_ratio).fold(
            None,
            |a: Option<Split>, s| match a {
                Some(a) if a.minority >= s.minority => Some(a),
                _ => Some(*s),
            },
        )
    }

    /// The largest smaller side among the valleys at most `max_ratio` deep, [`Self::split`].
    pub fn minority(&self, max_ratio: f64) -> Option<f64> {
        self.split(max_ratio).map(|s| s.minority)
    }

    /// The deepest valley's ratio (None: one peak).
    pub fn deepest(&self) -> Option<f64> {
        self.splits
            .iter()
            .map(|s| s.ratio)
            .fold(None, |a: Option<f64>, r| Some(a.map_or(r, |a| a.min(r))))
    }
}

/// The motion rule's evidence: each feature's test and the Bonferroni decision.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotionGroups {
    /// Every feature with values, in [`MotionFeature::ALL`] order.
    pub features: Vec<FeatureTest>,
    /// The family-wise level α (`analysis.verdict.motion_dip_alpha`).
    pub alpha: f64,
    /// The smallest group a second regime needs, as a share of the samples
    /// (`1 − analysis.verdict.min_dominant_regime`).
    pub min_group: f64,
    /// Features taking part (m of the Bonferroni level α / m).
    pub taking_part: usize,
    /// The smallest dip p-value among them (NaN when none takes part).
    pub min_p: f64,
    /// The deepest valley ratio that separates two groups ([`VALLEY_RATIO`]).
    pub max_ratio: f64,
    /// Separated groups confirmed: some feature's p < α / m with a valley at most
    /// `max_ratio` deep whose smaller side holds at least `min_group`.
    pub separated: bool,
}

impl MotionGroups {
    /// Whether the groups are confirmed at the family-wise level `alpha`, with the
    /// smallest group `min_group` and the valley ratio `max_ratio`: some feature taking
    /// part has p < α / m and a valley at most `max_ratio` deep whose smaller side holds
    /// at least `min_group` of the samples.
    pub fn separated_at(&self, alpha: f64, min_group: f64, max_ratio: f64) -> bool {
        self.rejecting_at(alpha)
            .any(|t| t.minority(max_ratio).is_some_and(|s| s >= min_group))
    }

    /// The features whose dip test rejects one family at the level α / m.
    fn rejecting_at(&self, alpha: f64) -> impl Iterator<Item = &FeatureTest> {
        let level = alpha / self.taking_part.max(1) as f64;
        self.features
            .iter()
            .filter(move |t| t.dip_p.is_some_and(|p| p < level))
    }

    /// The Bonferroni level α / m (α when no feature takes part).
    pub fn level(&self) -> f64 {
        self.alpha / self.taking_part.max(1) as f64
    }
}

/// Relative prominence of the KDE peaks between which [`splits`] looks for valleys (1 %
/// of the highest density: a single outlier's bump at 1000 samples is about 0.4 %, a group
/// of 2 % is above it).
pub const SPLIT_PROMINENCE: f64 = 0.01;

/// The deepest a valley may be, as its density over the lower of its two peaks', and still
/// separate two groups: one half, the two groups resolved at half height (docs/MODEL.md
/// §9.12). Moved ±20 % by the robustness check.
pub const VALLEY_RATIO: f64 = 0.5;

/// The valleys of the sorted finite values `v`'s KDE (Silverman bandwidth, 512 points;
/// between consecutive peaks of prominence ≥ [`SPLIT_PROMINENCE`]), each with the smaller
/// side's share of `v` split there. Empty with fewer than 2 values or one peak.
pub fn splits(v: &[f64]) -> Vec<Split> {
    let n = v.len();
    if n < 2 {
        return Vec::new();
    }
    let kde = pdf::kde(v, pdf::Bandwidth::Silverman, 512);
    modes::kde_modes(&kde, SPLIT_PROMINENCE)
        .valleys
        .iter()
        .filter(|w| w.x.is_finite() && w.ratio.is_finite())
        .map(|w| {
            let below = v.partition_point(|&x| x < w.x);
            Split {
                // a density a rounding below 0 is an empty valley
                ratio: w.ratio.max(0.0),
                minority: below.min(n - below) as f64 / n as f64,
            }
        })
        .collect()
}

/// The motion rule on `columns` at level `alpha`: a feature takes part when its spread
/// q95 − q05 (finite values) exceeds its resolution; each that does gets the dip test's
/// p-value (`dip_p` of its values, against the study's simulated null) and its minority
/// KDE's valleys ([`splits`]); separated groups are confirmed when some feature's p is
/// below α / m (Bonferroni over the m features) and one of its valleys is at most
/// [`VALLEY_RATIO`] deep with a smaller side of at least `min_group`
/// (`1 − min_dominant_regime`).
pub fn motion_groups(
    columns: &MotionColumns,
    alpha: f64,
    min_group: f64,
    dip_p: &dyn Fn(&[f64]) -> f64,
) -> MotionGroups {
    let mut features = Vec::new();
    for (f, col) in columns {
        let mut v: Vec<f64> = col.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            continue;
        }
        v.sort_unstable_by(f64::total_cmp);
        let (q05, q95) = (quantile(&v, 0.05), quantile(&v, 0.95));
        let takes_part = q95 - q05 > f.resolution();
        features.push(FeatureTest {
            feature: *f,
            q05,
            q95,
            takes_part,
            dip_p: takes_part.then(|| dip_p(&v)),
            splits: if takes_part { splits(&v) } else { Vec::new() },
        });
    }
    let taking_part = features.iter().filter(|t| t.takes_part).count();
    let min_p = features
        .iter()
        .filter_map(|t| t.dip_p)
        .fold(f64::NAN, |a, p| if a.is_nan() || p < a { p } else { a });
    let mut g = MotionGroups {
        features,
        alpha,
        min_group,
        taking_part,
        min_p,
        max_ratio: VALLEY_RATIO,
        separated: false,
    };
    g.separated = g.separated_at(alpha, min_group, VALLEY_RATIO);
    g
}

/// A feature's range in words: "orbit turns per drive cycle from −1.00 to −0.92".
fn range(t: &FeatureTest) -> String {
    let d = if t.feature == MotionFeature::ImpactsPerCycle {
        1
    } else {
        2
    };
    let num = |x: f64| format!("{x:.d$}").replace('-', "−");
    if num(t.q05) == num(t.q95) {
        format!("{} {}", t.feature.words(), num(t.q05))
    } else {
        format!(
            "{} from {} to {}",
            t.feature.words(),
            num(t.q05),
            num(t.q95)
        )
    }
}

/// Why the features whose dip test rejects do not make separated groups: a separated
/// minority too small, or lobes that overlap (a valley not deep enough), in words.
fn not_separated(g: &MotionGroups, bonferroni: &str) -> String {
    let level = g.level();
    let mut small = Vec::new();
    let mut overlap = Vec::new();
    for t in g.rejecting_at(g.alpha) {
        let p = limits_text::p_value_across(t.dip_p.unwrap_or(f64::NAN), level);
        match (t.split(g.max_ratio), t.deepest()) {
            (Some(s), _) => small.push(format!(
                "a separate group of {} of the samples in {} ({p})",
                limits_text::across(s.minority, g.min_group, Kind::Share),
                t.feature.words(),
            )),
            (None, Some(r)) => overlap.push(format!(
                "{} ({p}; the density between its lobes stays at {} of the lower lobe's peak)",
                t.feature.words(),
                limits_text::across(r, g.max_ratio, Kind::Share),
            )),
            (None, None) => overlap.push(format!(
                "{} ({p}; its density estimate has one peak)",
                t.feature.words()
            )),
        }
    }
    let mut parts = Vec::new();
    if !small.is_empty() {
        parts.push(format!(
            "{}, below the {} a second regime needs (1 − min_dominant_regime)",
            small.join(" and "),
            limits_text::share_limit(g.min_group)
        ));
    }
    if !overlap.is_empty() {
        parts.push(format!(
            "the dip test rejects one family in {}, but lobes that overlap are not separated groups (a valley must fall to at most {} of the lower peak)",
            overlap.join(" and "),
            limits_text::share_limit(g.max_ratio)
        ));
    }
    if parts.is_empty() {
        format!(
            "no dip test finds separated groups (smallest {}, not below {bonferroni})",
            limits_text::p_value_across(g.min_p, level)
        )
    } else {
        format!("{} (dip tests below {bonferroni})", parts.join("; "))
    }
}

/// The `motion_groups` outcome in words; `labels`: the labels' shares in words
/// ("80 % rubbing, 20 % impact-sliding", empty: one label).
pub fn outcome(g: &MotionGroups, labels: &str) -> RuleOutcome {
    let level = g.level();
    let varying: Vec<&FeatureTest> = g.features.iter().filter(|t| t.takes_part).collect();
    let ranges: Vec<String> = varying.iter().map(|t| range(t)).collect();
    let bonferroni = format!(
        "{} / {} = {}, Bonferroni over the {} feature{} that vary",
        limits_text::limit(g.alpha),
        g.taking_part,
        limits_text::limit(level),
        g.taking_part,
        if g.taking_part == 1 { "" } else { "s" }
    );
    let labelled = if labels.is_empty() {
        String::new()
    } else {
        format!("; labels (which do not decide): {labels}")
    };
    let text = if g.taking_part == 0 {
        let fixed: Vec<String> = g.features.iter().map(range).collect();
        format!(
            "one family of motions: no motion feature varies by more than its resolution (q5–q95: {}){labelled}",
            fixed.join(", ")
        )
    } else if g.separated {
        let by: Vec<String> = g
            .rejecting_at(g.alpha)
            .filter_map(|t| Some((t, t.split(g.max_ratio)?)))
            .filter(|(_, s)| s.minority >= g.min_group)
            .map(|(t, s)| {
                format!(
                    "{} ({}, {}; the smaller group {} of the samples, at least the {} a second regime needs; the density between the groups {} of the lower group's peak, at most the {} that separates groups)",
                    t.feature.words(),
                    limits_text::p_value_across(t.dip_p.unwrap_or(f64::NAN), level),
                    range(t),
                    limits_text::across(s.minority, g.min_group, Kind::Share),
                    limits_text::share_limit(g.min_group),
                    limits_text::across(s.ratio, g.max_ratio, Kind::Share),
                    limits_text::share_limit(g.max_ratio)
                )
            })
            .collect();
        format!(
            "the motions form separated groups: Hartigan's dip test rejects one family in {} (below {bonferroni}){labelled}",
            by.join(" and ")
        )
    } else {
        let tests = not_separated(g, &bonferroni);
        format!(
            "one family of motions: {} (q5–q95); {tests}{labelled}",
            ranges.join(", ")
        )
    };
    rule(Rule::MotionGroups, g.min_p, level, !g.separated, text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::modes;

    /// A smooth family: orbit turns uniform in [−1.00, −0.92], contact fraction linear in
    /// them (0.6 to 0.7), stick fraction and speed ratio constant-ish, from seed `seed`.
    pub(crate) fn smooth_family(n: usize, seed: u64) -> MotionColumns {
        let mut rng = crate::rng::stream(seed, "test-motion-family", 0);
        let u: Vec<f64> = (0..n).map(|_| crate::rng::open01(&mut rng)).collect();
        family(&u)
    }

    fn family(u: &[f64]) -> MotionColumns {
        vec![
            (
                MotionFeature::ContactFraction,
                u.iter().map(|u| 0.6 + 0.1 * u).collect(),
            ),
            (
                MotionFeature::ImpactsPerCycle,
                u.iter().map(|u| 1.0 + 0.05 * u).collect(),
            ),
            (
                MotionFeature::OrbitTurns,
                u.iter().map(|u| -1.0 + 0.08 * u).collect(),
            ),
            (MotionFeature::StickFraction, vec![0.1; u.len()]),
            (
                MotionFeature::SlideImpactRatio,
                u.iter().map(|u| 2.0 + 0.2 * u).collect(),
            ),
        ]
    }

    /// Two separated groups: 70 % as the smooth family, 30 % with far fewer turns and
    /// less contact (an impact-sliding group beside a whirling one).
    pub(crate) fn two_groups(n: usize, seed: u64) -> MotionColumns {
        let mut rng = crate::rng::stream(seed, "test-motion-groups", 0);
        let u: Vec<f64> = (0..n).map(|_| crate::rng::open01(&mut rng)).collect();
        let mut c = family(&u);
        let k = (0.3 * n as f64) as usize;
        for (f, col) in c.iter_mut() {
            for x in col.iter_mut().take(k) {
                match f {
                    MotionFeature::ContactFraction => *x -= 0.35,
                    MotionFeature::OrbitTurns => *x += 0.8,
                    _ => {}
                }
            }
        }
        c
    }

    fn run(c: &MotionColumns, null: &modes::DipNull) -> MotionGroups {
        motion_groups(c, 0.05, 0.05, &|v| null.p_value(modes::dip(v)))
    }

    /// The test: a smooth family straddling the whirl threshold 0.98 (orbit turns
    /// from −1.00 to −0.92, about a quarter beyond it) is not separated groups in at least
    /// 19 of 20 seeds (the 95 %; measured with the depth and size criteria: 0 of
    /// 20, with the size criterion alone 1 of 20), while a two-group mixture is in every
    /// seed.
    #[test]
    fn a_smooth_family_is_one_group_and_a_mixture_two() {
        let null = modes::DipNull::new(400, 1000, 11);
        let mut false_positive = 0;
        for seed in 0..20 {
            let c = smooth_family(400, seed);
            let g = run(&c, &null);
            assert_eq!(g.taking_part, 3, "{g:?}");
            if g.separated {
                false_positive += 1;
            }
            let m = run(&two_groups(400, seed), &null);
            assert!(m.separated, "seed {seed}: {m:?}");
        }
        assert!(
            false_positive <= 1,
            "false-positive rate {false_positive} of 20 seeds ({} %)",
            5 * false_positive
        );
        let g = run(&smooth_family(400, 3), &null);
        let o = outcome(&g, "80 % rubbing, 20 % impact-sliding");
        assert!(o.pass);
        assert!(
            o.text
                .starts_with("one family of motions: contact fraction from 0.6"),
            "{}",
            o.text
        );
        assert!(
            o.text
                .contains("orbit turns per drive cycle from −1.00 to −0.9"),
            "{}",
            o.text
        );
        assert!(
            o.text
                .ends_with("labels (which do not decide): 80 % rubbing, 20 % impact-sliding")
        );
        let m = outcome(&run(&two_groups(400, 3), &null), "");
        assert!(!m.pass);
        assert!(
            m.text.starts_with("the motions form separated groups: Hartigan's dip test rejects one family in contact fraction (p < 0.001"),
            "{}",
            m.text
        );
    }

    /// A smooth family of `n` with its first `share` × n samples rubbing (contact fraction
    /// 1, no impacts), as the paper's case 1 at 1000 samples.
    fn with_rubbing_minority(n: usize, share: f64, seed: u64) -> MotionColumns {
        let mut c = smooth_family(n, seed);
        let k = (share * n as f64).round() as usize;
        for (f, col) in c.iter_mut() {
            for x in col.iter_mut().take(k) {
                match f {
                    MotionFeature::ContactFraction => *x = 1.0,
                    MotionFeature::ImpactsPerCycle => *x = 0.0,
                    _ => {}
                }
            }
        }
        c
    }

    /// The group-size criterion: a rubbing minority of 2 % of 4000 samples is a
    /// separated group to the dip test (at 1000 samples it does not reject a 2 % group at
    /// the edge: p ≈ 0.6) but not a second regime (smaller than the 5 % of
    /// 1 − min_dominant_regime): the rule passes and describes it; with 20 % it fails.
    #[test]
    fn a_small_separated_minority_is_described_not_a_second_regime() {
        let null = modes::DipNull::new(4000, 1000, 11);
        let small = run(&with_rubbing_minority(4000, 0.02, 5), &null);
        let rejecting: Vec<&FeatureTest> = small.rejecting_at(0.05).collect();
        assert!(!rejecting.is_empty(), "{small:?}");
        for t in &rejecting {
            let m = t.minority(VALLEY_RATIO).unwrap();
            assert!((m - 0.02).abs() < 0.005, "{t:?}");
        }
        assert!(!small.separated, "{small:?}");
        let o = outcome(&small, "");
        assert!(o.pass, "{}", o.text);
        assert!(
            o.text
                .contains("a separate group of 2 % of the samples in contact fraction (p = 0.0"),
            "{}",
            o.text
        );
        assert!(
            o.text.contains("below the 5 % a second regime needs"),
            "{}",
            o.text
        );
        let large = run(&with_rubbing_minority(4000, 0.2, 5), &null);
        assert!(large.separated, "{large:?}");
        let o = outcome(&large, "");
        assert!(!o.pass);
        assert!(
            o.text
                .contains("the smaller group 20 % of the samples, at least the 5 %"),
            "{}",
            o.text
        );
    }

    /// Two normal lobes of 2000 samples each in contact fraction, `sep` standard deviations
    /// (0.01) apart, the other features from the smooth family.
    fn two_lobes(sep: f64, seed: u64) -> MotionColumns {
        let mut c = smooth_family(4000, seed);
        let mut rng = crate::rng::stream(seed, "test-motion-lobes", 0);
        let normal = |rng: &mut _| {
            // Box–Muller from two open uniforms
            let (u, v) = (crate::rng::open01(rng), crate::rng::open01(rng));
            (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        };
        for (f, col) in c.iter_mut() {
            if *f == MotionFeature::ContactFraction {
                for (i, x) in col.iter_mut().enumerate() {
                    let centre = if i % 2 == 0 { 0.5 } else { 0.5 + sep * 0.01 };
                    *x = centre + 0.01 * normal(&mut rng);
                }
            }
        }
        c
    }

    /// The depth criterion: two equal normal lobes 2.6 standard deviations apart (the
    /// mixture's valley at about 80 % of its peaks, as the paper's case 1 at 1000
    /// samples) are rejected by the dip test at 4000 samples but are one family; 4.5
    /// standard deviations apart (valley about 15 %) they are separated groups.
    #[test]
    fn overlapping_lobes_are_one_family_and_separated_lobes_two() {
        let null = modes::DipNull::new(4000, 1000, 11);
        let near = run(&two_lobes(2.6, 7), &null);
        let cf = &near.features[0];
        assert_eq!(cf.feature, MotionFeature::ContactFraction);
        assert!(cf.dip_p.unwrap() < near.level(), "{cf:?}");
        let deepest = cf.deepest().unwrap();
        assert!(deepest > VALLEY_RATIO && deepest < 0.95, "{cf:?}");
        assert!(!near.separated, "{near:?}");
        let o = outcome(&near, "");
        assert!(o.pass, "{}", o.text);
        assert!(
            o.text
                .contains("the dip test rejects one family in contact fraction (p = 0.0")
                && o.text.contains("; the density between its lobes stays at "),
            "{}",
            o.text
        );
        assert!(
            o.text
                .contains("a valley must fall to at most 50 % of the lower peak"),
            "{}",
            o.text
        );
        let far = run(&two_lobes(4.5, 7), &null);
        assert!(far.separated, "{far:?}");
        let s = far.features[0].split(VALLEY_RATIO).unwrap();
        assert!(s.ratio < 0.3 && (s.minority - 0.5).abs() < 0.03, "{s:?}");
        // the depth limit decides: at a limit above the near lobes' valley they separate
        assert!(near.separated_at(0.05, 0.05, 0.99));
    }
}
