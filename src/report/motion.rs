//! A case's motion features on the page: the figure of its samples in the plane of the
//! two features that separate its regime labels best, with the thresholds in force drawn
//! as lines, and the table of the labelling rules in force (each `regimes:` threshold, its
//! value and where it comes from).

use super::figures::{FeaturesFigure, features_figure};
use crate::runner::{CaseResult, RunResult};
use crate::study::regime_rules::{RuleRow, regime_rules};
use serde::Serialize;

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
        let f = features_figure(&a.motion, &labels, &regimes.settings());
        let caption = caption(&f, a.motion.len(), &cr.rc.name);
        (f.svg, caption)
    };
    Some(FeaturesView {
        svg,
        caption,
        rules,
    })
}

/// The caption: what is drawn, why these two features, which thresholds are the lines.
fn caption(f: &FeaturesFigure, n: usize, case: &str) -> String {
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
        "The {n} samples of case {case} by {} (across) and {} (up), coloured by the motion regime each was labelled with: {why}; {lines}",
        x.words(),
        y.words()
    )
}

/// A ratio in [0, 1] with two decimals.
fn fixed2(v: f64) -> String {
    format!("{v:.2}")
}
