//! A case's motion features on the page: the figure of its samples in the plane of the
//! two features that separate its regime labels best, with the thresholds in force drawn
//! as lines, and the tables of the rules in force: the labelling rules (each `regimes:`
//! threshold, its value and where it comes from) and the verdict's rules (each parameter
//! the verdict rests on, its value, default, source and how the robustness check moves it).

use super::figures::{FeaturesFigure, features_figure_of};
use crate::analysis::limits_text;
use crate::analysis::verdict::{Move, Rows, RuleSetting};
use crate::runner::{CaseResult, RunResult};
use crate::study::regime_rules::{RuleRow, regime_rules};
use serde::Serialize;

/// One parameter the verdict rests on, as the page shows it.
#[derive(Serialize)]
pub(super) struct VerdictRuleRow {
    /// Its key path (`analysis.verdict.max_extremes_ratio`) or built-in name.
    key: String,
    /// The value in force (shortest exact form).
    value: String,
    /// Its default.
    default: String,
    /// "study", "command line", "default" or "built in".
    source: &'static str,
    /// How the robustness check moves it ("±20 %", "±2 points", "not moved: an integer").
    moved: &'static str,
    /// What it does (and, when it does not decide this case, why).
    what: String,
}

/// [`verdict_rules`] of an analysed case, its rows in their words.
pub(super) fn verdict_rules_of(
    a: &crate::runner::Analysed,
    overrides: &[String],
) -> Vec<VerdictRuleRow> {
    verdict_rules(&a.analysis.rule_settings, overrides, a.samples.rows())
}

/// The verdict's rule parameters of a case (`settings`, [`RuleSetting`]) for the page;
/// `overrides`: the run's `--set` arguments (a key given there is "command line"); the
/// rows counted in `rows`' words.
pub(super) fn verdict_rules(
    settings: &[RuleSetting],
    overrides: &[String],
    rows: Rows,
) -> Vec<VerdictRuleRow> {
    settings
        .iter()
        .map(|s| {
            let built_in = s.key.ends_with("(built in)");
            let on_line = overrides
                .iter()
                .any(|o| o.split_once('=').is_some_and(|(k, _)| k.trim() == s.key));
            let source = match (built_in, on_line, s.from_study) {
                (true, _, _) => "built in",
                (false, true, _) => "command line",
                (false, false, true) => "study",
                _ => "default",
            };
            let moved = match s.moved {
                Move::Relative => "±20 %",
                Move::Points => "±2 points",
                Move::NotMoved => "not moved: an integer",
            };
            let what = if s.decides {
                rule_what(&s.key, rows)
            } else {
                format!(
                    "{} (does not decide here: the {} have no motion features)",
                    rule_what(&s.key, rows),
                    rows.word(2)
                )
            };
            VerdictRuleRow {
                key: s.key.clone(),
                value: limits_text::limit(s.value),
                default: limits_text::limit(s.default),
                source,
                moved,
                what,
            }
        })
        .collect()
}

/// What a verdict rule parameter does, in one sentence (docs/MODEL.md §9.12), the rows
/// counted in `rows`' words (samples, or runs of a random drive's realisations).
fn rule_what(key: &str, rows: Rows) -> String {
    let many = rows.word(2);
    match key.rsplit('.').next().unwrap_or(key) {
        "min_dominant_regime" => {
            return format!(
                "1 − this is the smallest group of {many} that counts as a second type of motion"
            );
        }
        "min_samples" => {
            return format!("fewest successful {many} a verdict needs (fewer: inconclusive)");
        }
        _ => {}
    }
    match key.rsplit('.').next().unwrap_or(key) {
        "max_modes" => {
            "most peaks the pdf of W̄ may have (peaks confirmed by the dip test or the bimodality coefficient)"
        }
        "max_extremes_ratio" => "largest W̄ over smallest W̄ above which the case is unsuitable",
        "motion_dip_alpha" => {
            "family-wise level of the dip tests on the motion features (Bonferroni over the features that vary)"
        }
        "max_flip_share" => {
            "largest share of bootstrap resamples whose verdict may differ (more: inconclusive)"
        }
        "prominence" => {
            "smallest prominence, as a share of the highest density, of a peak of the pdf of W̄"
        }
        "peaks_dip_alpha (built in)" => {
            "level at which Hartigan's dip test confirms several peaks of the pdf of W̄"
        }
        "peaks_bc_bimodal (built in)" => {
            "bimodality coefficient at or above which several peaks of the pdf of W̄ are confirmed"
        }
        "motion_valley_ratio (built in)" => {
            "deepest valley, as a share of the lower peak, that still separates two groups in a motion feature"
        }
        _ => "a rule parameter of the verdict",
    }
    .to_string()
}

/// What the page shows of a rig case's motion features.
#[derive(Serialize)]
pub(super) struct FeaturesView {
    /// The figure (empty: no sample has its features, e.g. rows of an older folder).
    pub(super) svg: String,
    /// Its caption (no final full stop).
    pub(super) caption: String,
    /// The labelling rules in force.
    pub(super) rules: Vec<RuleRow>,
}

/// The motion-feature figure and the rules of case `cr` of run `r`; None for an analytic
/// model or a case without a successful sample.
pub(super) fn features_view(r: &RunResult, cr: &CaseResult, rig: bool) -> Option<FeaturesView> {
    let a = &cr.analysed;
    if !rig || !a.has_samples {
        return None;
    }
    let regimes = &cr.rc.study.regimes;
    let rules = regime_rules(&r.study.study.regimes, regimes, &r.summary.overrides);
    let labels = a.samples.regimes.clone().unwrap_or_default();
    let (svg, caption) = if a.motion.is_empty() || a.motion.len() != labels.len() {
        (String::new(), String::new())
    } else {
        let rows = if a.samples.rows().are_runs() {
            "Runs"
        } else {
            "Samples"
        };
        let f = features_figure_of(&a.motion, &labels, &regimes.settings(), rows);
        let caption = caption(&f, a.motion.len(), &cr.rc.name, a.samples.rows());
        (f.svg, caption)
    };
    Some(FeaturesView {
        svg,
        caption,
        rules,
    })
}

/// The caption: what is drawn, why these two features, which thresholds are the lines.
fn caption(f: &FeaturesFigure, n: usize, case: &str, rows: Rows) -> String {
    let (x, y) = f.axes;
    let why = match f.separation {
        Some((ex, ey)) => format!(
            "the two motion features whose values differ most between the regime labels (correlation ratio η² of {} and {}: the share of each feature's variance that lies between the labels' means)",
            fixed2(ex),
            fixed2(ey)
        ),
        None => "the default plane: no feature separates the regime labels (one label, or the same mean for every label)".to_string(),
    };
    let lines = if f.lines.is_empty() {
        "no regime threshold acts on these two features".to_string()
    } else {
        format!(
            "the lines are the thresholds in force: {}",
            f.lines.join(", ")
        )
    };
    format!(
        "The {n} {} of case {case} by {} (across) and {} (up), coloured by the motion regime each was labelled with: {why}; {lines}",
        rows.word(n),
        x.words(),
        y.words()
    )
}

/// A ratio in [0, 1] with two decimals.
fn fixed2(v: f64) -> String {
    format!("{v:.2}")
}
