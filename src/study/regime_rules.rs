//! The labelling rules in force for one case: every `regimes:` threshold, its value and
//! where it comes from (the built-in default, the study file, the case's `set:`, or a
//! `--set` on the command line), for the report's table and `wearwork check`.

use super::ValidStudy;
use crate::dynamics::Regimes;

/// One threshold in force.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RuleRow {
    /// Its key path (`regimes.rubbing_above`).
    pub key: String,
    /// Its value as the study writes it ("off" for a rule that is not set).
    pub value: String,
    /// Where the value comes from: "default", "study", "case set:", "command line".
    pub source: &'static str,
    /// What it does.
    pub what: &'static str,
}

/// The rules of a case whose resolved thresholds are `case`, in a study whose file writes
/// `study` (at its top level) and that ran with the command line's `overrides` (its
/// `--set` arguments, `KEY=VALUE`).
pub fn regime_rules(study: &Regimes, case: &Regimes, overrides: &[String]) -> Vec<RuleRow> {
    let file = study.settings();
    case.settings()
        .into_iter()
        .zip(file)
        .map(|(c, f)| {
            let key = format!("regimes.{}", c.key);
            let same = |a: Option<f64>, b: Option<f64>| a.map(f64::to_bits) == b.map(f64::to_bits);
            let set = |o: &String| o.split_once('=').is_some_and(|(k, _)| k.trim() == key);
            let source = if overrides.iter().any(set) {
                "command line"
            } else if !same(c.value, f.value) {
                "case set:"
            } else if !same(c.value, c.default) {
                "study"
            } else {
                "default"
            };
            RuleRow {
                key,
                value: c
                    .value
                    .map_or_else(|| "off".to_string(), |v| format!("{v}")),
                source,
                what: c.what,
            }
        })
        .collect()
}

/// What `check` prints: one line of the labelling rules in force (one per case when
/// the cases differ), each threshold with its value and, when it is not the default,
/// where it comes from; nothing for an analytic model.
pub fn text(s: &ValidStudy) -> String {
    use std::fmt::Write;
    if s.study.model.inputs().is_some() {
        return String::new();
    }
    let rows: Vec<(&str, Vec<RuleRow>)> = s
        .cases
        .iter()
        .map(|rc| {
            let r = regime_rules(&s.study.regimes, &rc.study.regimes, s.overrides.args());
            (rc.name.as_str(), r)
        })
        .collect();
    let line = |r: &[RuleRow]| {
        let items: Vec<String> = r
            .iter()
            .map(|x| {
                let key = x.key.trim_start_matches("regimes.");
                match x.source {
                    "default" => format!("{key} {}", x.value),
                    src => format!("{key} {} ({src})", x.value),
                }
            })
            .collect();
        let all_default = r.iter().all(|x| x.source == "default");
        format!(
            "regimes.* {}{}",
            items.join(", "),
            if all_default { " (all defaults)" } else { "" }
        )
    };
    let mut o = String::new();
    if rows.windows(2).all(|w| w[0].1 == w[1].1) {
        if let Some((_, r)) = rows.first() {
            let _ = writeln!(o, "labelling rules in force: {}", line(r));
        }
    } else {
        for (n, r) in &rows {
            let _ = writeln!(o, "labelling rules in force, case `{n}`: {}", line(r));
        }
    }
    o
}

/// What `check` prints of the verdict's rules: one line of the parameters the verdict
/// rests on (one per case when the cases differ), each with its value and "(study)" when
/// it is not the default, the built-in ones, and how the robustness check moves them
/// (docs/MODEL.md §9.12); nothing for an analytic model.
pub fn verdict_text(s: &ValidStudy) -> String {
    use crate::analysis::limits_text::limit;
    use crate::analysis::verdict::{Move, rule_settings};
    use std::fmt::Write;
    if s.study.model.inputs().is_some() {
        return String::new();
    }
    let line = |a: &crate::analysis::AnalysisSettings| {
        let rows = rule_settings(&a.verdict, a.prominence, true);
        let (built, set): (Vec<_>, Vec<_>) =
            rows.iter().partition(|r| r.key.ends_with("(built in)"));
        let item = |r: &&crate::analysis::verdict::RuleSetting| {
            let key = r.key.trim_start_matches("analysis.verdict.");
            let key = key.trim_end_matches(" (built in)");
            let tail = match (r.from_study, r.moved) {
                (true, _) => " (study)",
                (false, Move::NotMoved) => " (not moved)",
                _ => "",
            };
            format!("{key} {}{tail}", limit(r.value))
        };
        format!(
            "{}; built in: {}; the robustness check moves each ±20 % (shares ±2 points)",
            set.iter().map(item).collect::<Vec<_>>().join(", "),
            built.iter().map(item).collect::<Vec<_>>().join(", ")
        )
    };
    let lines: Vec<(&str, String)> = s
        .cases
        .iter()
        .map(|rc| (rc.name.as_str(), line(&rc.study.analysis)))
        .collect();
    let mut o = String::new();
    if lines.windows(2).all(|w| w[0].1 == w[1].1) {
        if let Some((_, l)) = lines.first() {
            let _ = writeln!(o, "verdict rules in force: {l}");
        }
    } else {
        for (n, l) in &lines {
            let _ = writeln!(o, "verdict rules in force, case `{n}`: {l}");
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each threshold's source: the command line before a case's `set:`, before the
    /// study's own value, before the default; a rule that is off is written "off".
    #[test]
    fn every_threshold_says_where_it_comes_from() {
        let study = Regimes {
            whirl_above: Some(0.98),
            ..Regimes::default()
        };
        let case = Regimes {
            whirl_above: Some(0.98),
            rubbing_above: 0.8,
            impacting_below: 0.2,
            ..Regimes::default()
        };
        let o = ["regimes.impacting_below=0.2".to_string()];
        let r = regime_rules(&study, &case, &o);
        let get = |k: &str| r.iter().find(|x| x.key == k).unwrap();
        assert_eq!(get("regimes.whirl_above").source, "study");
        assert_eq!(get("regimes.whirl_above").value, "0.98");
        assert_eq!(get("regimes.rubbing_above").source, "case set:");
        assert_eq!(get("regimes.impacting_below").source, "command line");
        assert_eq!(get("regimes.no_contact_below").source, "default");
        assert_eq!(get("regimes.no_contact_below").value, "0.001");
        let r = regime_rules(&Regimes::default(), &Regimes::default(), &[]);
        assert_eq!(get_value(&r, "regimes.whirl_above"), "off");
        assert!(r.iter().all(|x| x.source == "default"));
        assert_eq!(r.len(), 6);
    }

    fn get_value(r: &[RuleRow], k: &str) -> String {
        r.iter().find(|x| x.key == k).unwrap().value.clone()
    }
}
