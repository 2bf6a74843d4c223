//! The motion-feature figure: a case's samples in the plane of two motion features,
//! coloured by regime label, with the regime thresholds in force drawn as lines.
//!
//! Which two features: the two whose values differ most between the labels, by the
//! correlation ratio η² = (between-label sum of squares) / (total sum of squares) of each
//! feature over the samples where it is defined (1: the labels split the feature into
//! separate values, 0: every label has the same mean). Ties keep the order of
//! [`Feature::ALL`]. With fewer than two labels, or when no feature separates them
//! (every η² is 0 or undefined), the plane is contact fraction × orbit turns per drive
//! cycle.

use crate::dynamics::{Feature, MotionFeatures, RegimeSetting};

use super::scatter::{Line, regime_scatter};

/// The figure and what chose its plane.
#[derive(Debug, Clone)]
pub struct FeaturesFigure {
    /// The SVG.
    pub svg: String,
    /// The features on the x and y axes.
    pub axes: (Feature, Feature),
    /// The η² of each axis's feature (None: the default plane, no separation measured).
    pub separation: Option<(f64, f64)>,
    /// The threshold lines drawn, as `key = value` (the whirl rule at ±value).
    pub lines: Vec<String>,
}

/// The correlation ratio η² of feature values `v` between the labels `labels` (NaN
/// values left out); None when fewer than two labels have a value or `v` is constant.
pub fn separation(v: &[f64], labels: &[String]) -> Option<f64> {
    let mut by: std::collections::BTreeMap<&str, (f64, usize)> = Default::default();
    let (mut sum, mut n) = (0.0, 0usize);
    for (x, l) in v.iter().zip(labels) {
        if x.is_finite() {
            let e = by.entry(l.as_str()).or_default();
            e.0 += x;
            e.1 += 1;
            sum += x;
            n += 1;
        }
    }
    if by.len() < 2 {
        return None;
    }
    let mean = sum / n as f64;
    let total: f64 = v
        .iter()
        .filter(|x| x.is_finite())
        .map(|x| (x - mean).powi(2))
        .sum();
    if total.is_nan() || total <= 0.0 {
        return None;
    }
    let between: f64 = by
        .values()
        .map(|(s, k)| *k as f64 * (s / *k as f64 - mean).powi(2))
        .sum();
    Some((between / total).clamp(0.0, 1.0))
}

/// The two features that separate the labels best (module docs), with their η²; the
/// default plane (contact fraction × orbit turns) and None when none does.
pub fn best_pair(
    samples: &[MotionFeatures],
    labels: &[String],
) -> ((Feature, Feature), Option<(f64, f64)>) {
    let mut scored: Vec<(Feature, f64)> = Feature::ALL
        .iter()
        .filter_map(|f| {
            let v: Vec<f64> = samples.iter().map(|s| f.of(s)).collect();
            separation(&v, labels).filter(|e| *e > 0.0).map(|e| (*f, e))
        })
        .collect();
    // stable: ties keep Feature::ALL's order
    scored.sort_by(|a, b| b.1.total_cmp(&a.1));
    match scored.as_slice() {
        [a, b, ..] => ((a.0, b.0), Some((a.1, b.1))),
        _ => ((Feature::ContactFraction, Feature::OrbitTurns), None),
    }
}

/// The threshold lines of `settings` on the axis of `feature` (vertical: the x axis): each
/// setting in force on that feature; the whirl rule at ±value on the orbit turns.
fn lines_on(
    settings: &[RegimeSetting],
    feature: Feature,
    vertical: bool,
    names: &mut Vec<String>,
) -> Vec<Line> {
    let whirl_on = settings
        .iter()
        .any(|s| s.key == "whirl_above" && s.value.is_some());
    let mut out = Vec::new();
    for s in settings.iter().filter(|s| s.feature == feature) {
        let Some(v) = s.value else { continue };
        if s.key == "whirl_contact_above" && !whirl_on {
            continue;
        }
        if s.key == "whirl_above" {
            names.push(format!("regimes.{} = ±{}", s.key, number(v)));
            for (sign, v) in [("", v), ("−", -v)] {
                out.push(Line {
                    name: format!("{} {sign}{}", s.key, number(v.abs())),
                    value: v,
                    vertical,
                });
            }
        } else {
            names.push(format!("regimes.{} = {}", s.key, number(v)));
            out.push(Line {
                name: format!("{} {}", s.key, number(v)),
                value: v,
                vertical,
            });
        }
    }
    out
}

/// A threshold's value as written in the study (shortest round-trip form).
fn number(v: f64) -> String {
    format!("{v}")
}

/// The motion-feature figure of one case: `samples`' features in the best plane
/// ([`best_pair`]), points coloured by `labels`, the thresholds of `settings` in force on
/// those features drawn as named lines.
pub fn features_figure(
    samples: &[MotionFeatures],
    labels: &[String],
    settings: &[RegimeSetting],
) -> FeaturesFigure {
    features_figure_of(samples, labels, settings, "Samples")
}

/// [`features_figure`], its points called `rows` in its title ("Samples", or "Runs" for
/// a random drive of several force realisations per parameter set).
pub fn features_figure_of(
    samples: &[MotionFeatures],
    labels: &[String],
    settings: &[RegimeSetting],
    rows: &str,
) -> FeaturesFigure {
    let (axes, separation) = best_pair(samples, labels);
    let x: Vec<f64> = samples.iter().map(|s| axes.0.of(s)).collect();
    let y: Vec<f64> = samples.iter().map(|s| axes.1.of(s)).collect();
    let mut names = Vec::new();
    let mut lines = lines_on(settings, axes.0, true, &mut names);
    lines.extend(lines_on(settings, axes.1, false, &mut names));
    let aria = format!(
        "{rows} by {} and {}, coloured by motion regime, with the regime thresholds",
        axes.1.words(),
        axes.0.words()
    );
    let svg = regime_scatter(
        &x,
        &y,
        labels,
        axes.0.words(),
        axes.1.words(),
        &aria,
        &lines,
    );
    FeaturesFigure {
        svg,
        axes,
        separation,
        lines: names,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::Regimes;
    use crate::dynamics::regime::Motion;
    use crate::report::figures::testutil::{check, has_text, texts};

    fn sample(contact: f64, turns: f64, stick: f64) -> MotionFeatures {
        MotionFeatures {
            motion: Motion {
                contact,
                stick,
                slide_speed: 0.1,
                impact_speed: 0.2,
                turns_per_cycle: turns,
            },
            impacts_per_cycle: 2.0,
        }
    }

    /// Two labels that differ in the stick share and the orbit turns (and not in the
    /// contact fraction): the plane is those two, the whirl threshold is drawn at ±0.98
    /// on the turns axis and named; byte-identical on a second drawing.
    #[test]
    fn the_plane_is_the_two_features_that_separate_the_labels() {
        let mut s = Vec::new();
        let mut l = Vec::new();
        for i in 0..100 {
            let u = i as f64 / 100.0;
            let rub = i % 2 == 0;
            s.push(sample(
                0.5 + 0.1 * ((i * 7) % 10) as f64 / 10.0,
                if rub {
                    -0.99 + 0.005 * u
                } else {
                    -0.5 + 0.3 * u
                },
                if rub { 0.05 } else { 0.3 + 0.01 * u },
            ));
            l.push(if rub { "rubbing" } else { "impact_sliding" }.to_string());
        }
        let r = Regimes {
            whirl_above: Some(0.98),
            ..Regimes::default()
        };
        let f = features_figure(&s, &l, &r.settings());
        check(&f.svg);
        let pair = [f.axes.0, f.axes.1];
        assert!(pair.contains(&Feature::OrbitTurns) && pair.contains(&Feature::StickFraction));
        assert!(f.separation.unwrap().0 > 0.8);
        assert!(has_text(&f.svg, "whirl_above 0.98"), "{:?}", texts(&f.svg));
        assert!(has_text(&f.svg, "whirl_above −0.98"));
        assert!(has_text(&f.svg, "sticking_above 0.5"));
        assert!(f.lines.contains(&"regimes.whirl_above = ±0.98".to_string()));
        assert!(
            f.lines
                .contains(&"regimes.sticking_above = 0.5".to_string())
        );
        assert_eq!(f.svg, features_figure(&s, &l, &r.settings()).svg);
    }

    /// One label: the default plane, contact fraction × orbit turns, with the contact
    /// thresholds; the whirl lines only when the rule is on.
    #[test]
    fn one_label_gives_the_default_plane() {
        let s: Vec<_> = (0..50)
            .map(|i| sample(0.6 + 0.001 * i as f64, -1.0 + 0.001 * i as f64, 0.1))
            .collect();
        let l = vec!["impact_sliding".to_string(); 50];
        let f = features_figure(&s, &l, &Regimes::default().settings());
        check(&f.svg);
        assert_eq!(f.axes, (Feature::ContactFraction, Feature::OrbitTurns));
        assert!(f.separation.is_none());
        assert!(has_text(&f.svg, "rubbing_above 0.9"));
        assert!(!texts(&f.svg).iter().any(|t| t.contains("whirl")));
        assert_eq!(
            f.lines,
            [
                "regimes.no_contact_below = 0.001",
                "regimes.rubbing_above = 0.9"
            ]
        );
    }

    #[test]
    fn separation_is_the_correlation_ratio() {
        let l: Vec<String> = ["a", "a", "b", "b"].map(String::from).to_vec();
        assert_eq!(separation(&[0.0, 0.0, 1.0, 1.0], &l), Some(1.0));
        assert_eq!(separation(&[0.0, 1.0, 0.0, 1.0], &l), Some(0.0));
        assert_eq!(separation(&[1.0; 4], &l), None);
        assert_eq!(separation(&[f64::NAN, f64::NAN, 1.0, 2.0], &l), None);
    }
}
