//! How the joint design's points are scored and one is chosen (the one place that
//! decides it): [`score`] scores a point from its scorecards, [`rank`] orders them — the
//! highest score, then the fewest departures from the values the paper states
//! (`paper:`), then the closest to the study as written, then the lowest index — and
//! [`result`] gives the page's [`JointResult`].

use super::joint::{PlannedPoint, PointRecord, point_dir};
use super::variant::{json_value, shown};
use crate::analysis::expect::{Scorecard, Status, combine_seeds, show};
use crate::runner::RunError;
pub use crate::runner::calibration::{JointResult, JointUnknownResult, PointResult, Score};
use crate::study::LoadedStudy;
use crate::study::calibration::{Joint, JointUnknown};
use crate::study::schema::Scalar;

/// Whether an outcome counts as reproduced (inside its band, known failure or not).
fn reproduced(s: Status) -> bool {
    matches!(s, Status::Pass | Status::UnexpectedPass)
}

/// How a point is scored from its scorecards, one per seed (the one place that decides
/// it): the seeds' cards are combined into one ([`combine_seeds`]: a row's pass
/// probability is the mean over the seeds, and it is reproduced only when its value is
/// inside the band at every seed with that mean at least 0.9); the point's score is the
/// combined card's confidently reproduced rows. The rest of the calibration (ranking,
/// page, calibration.json) reads only this [`Score`].
pub fn score(cards: &[Scorecard]) -> Score {
    let of = cards.first().map_or(0, |c| c.outcomes.len());
    let combined = combine_seeds(cards);
    let rows = combined
        .outcomes
        .iter()
        .filter(|o| reproduced(o.status))
        .count();
    let fragile = combined
        .outcomes
        .iter()
        .filter(|o| o.status == Status::Fragile)
        .count();
    Score {
        rows,
        fragile,
        of,
        per_seed: cards
            .iter()
            .map(|c| c.outcomes.iter().filter(|o| reproduced(o.status)).count())
            .collect(),
    }
}

/// A scalar as JSON (numbers compare as numbers).
fn same(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

fn json(v: &Scalar) -> serde_json::Value {
    match v {
        Scalar::Bool(b) => serde_json::Value::Bool(*b),
        Scalar::Number(x) => serde_json::Number::from_f64(*x)
            .map(serde_json::Value::Number)
            .unwrap_or(serde_json::Value::Null),
        Scalar::Text(s) => serde_json::Value::String(s.clone()),
    }
}

/// Whether a value departs from the value the paper states (none stated: never).
pub fn departs(u: &JointUnknown, v: &Scalar) -> bool {
    match (&u.paper, v) {
        (None, _) => false,
        (Some(Scalar::Number(p)), Scalar::Number(x)) if u.range().is_some() => {
            (x - p).abs() > u.tolerance()
        }
        (Some(p), v) => !same(&json(p), &json(v)),
    }
}

/// How far a value is from the study's own: |value − study's| / (max − min) for a
/// continuous unknown, 0 or 1 (same or other) for a discrete one.
pub fn distance(u: &JointUnknown, v: &Scalar, study: &serde_json::Value) -> f64 {
    match (u.range(), v, study.as_f64()) {
        (Some((a, b)), Scalar::Number(x), Some(s)) => (x - s).abs() / (b - a),
        _ => {
            if same(&json(v), study) {
                0.0
            } else {
                1.0
            }
        }
    }
}

/// The points' order, best first: highest score, then fewest departures, then the
/// smallest distance to the study as written, then the lowest index.
pub fn rank(points: &[PointResult]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        let (p, q) = (&points[a], &points[b]);
        q.score
            .rows
            .cmp(&p.score.rows)
            .then(p.departures.cmp(&q.departures))
            .then(p.distance.total_cmp(&q.distance))
            .then(p.index.cmp(&q.index))
    });
    order.into_iter().map(|i| points[i].index).collect()
}

fn decided_by(first: &PointResult, second: Option<&PointResult>) -> String {
    let Some(s) = second else {
        return "the only point".into();
    };
    if first.score.rows != s.score.rows {
        format!(
            "the score: {} rows against {} for point {}",
            first.score.rows, s.score.rows, s.index
        )
    } else if first.departures != s.departures {
        format!(
            "the departures from the paper: {} against {} for point {} (same score, {} rows)",
            first.departures, s.departures, s.index, first.score.rows
        )
    } else if first.distance != s.distance {
        format!(
            "the distance to the study as written: {} against {} for point {} (same score and departures)",
            show(first.distance),
            show(s.distance),
            s.index
        )
    } else {
        format!(
            "the index: point {} ties with point {} on score, departures and distance",
            first.index, s.index
        )
    }
}

/// Score every finished point and choose one.
pub fn result(
    study: &LoadedStudy,
    j: &Joint,
    samples: u64,
    planned: &[PlannedPoint],
    records: &[PointRecord],
) -> Result<JointResult, RunError> {
    let tree = json_value("the study", &study.study)?;
    let study_v: Vec<serde_json::Value> = j
        .unknowns
        .iter()
        .map(|u| {
            crate::study::tree_get(&tree, &crate::study::tree_path(&u.path))
                .unwrap_or(serde_json::Value::Null)
        })
        .collect();
    let points: Vec<PointResult> = planned
        .iter()
        .zip(records)
        .map(|(p, r)| point_result(j, p, r, &study_v))
        .collect();
    let ranking = rank(&points);
    let chosen = ranking.first().copied().unwrap_or(0);
    let decided = decided_by(&points[chosen], ranking.get(1).map(|&i| &points[i]));
    let unknowns = j
        .unknowns
        .iter()
        .zip(&study_v)
        .map(|(u, s)| unknown_result(u, s))
        .collect();
    Ok(JointResult {
        design_seed: j.seed,
        seeds: j.seeds.clone(),
        samples,
        unknowns,
        points,
        ranking,
        chosen,
        rule: choice_rule(j),
        decided_by: decided,
    })
}

/// Finished point `p` (its record `r`) as the page shows it: its values, its departures
/// from `paper:`, its distance from the study's values `study_v` (one per unknown) and
/// its score.
fn point_result(
    j: &Joint,
    p: &PlannedPoint,
    r: &PointRecord,
    study_v: &[serde_json::Value],
) -> PointResult {
    let departs: Vec<bool> = j
        .unknowns
        .iter()
        .zip(&p.values)
        .map(|(u, v)| departs(u, v))
        .collect();
    PointResult {
        index: p.index,
        dir: format!("joint/{}", point_dir(p.index)),
        set: r.set.clone(),
        values: j
            .unknowns
            .iter()
            .zip(&p.values)
            .map(|(u, v)| shown(&json(v), u.scale))
            .collect(),
        raw: p.values.iter().map(json).collect(),
        departures: departs.iter().filter(|d| **d).count(),
        departs,
        distance: j
            .unknowns
            .iter()
            .zip(&p.values)
            .zip(study_v)
            .map(|((u, v), s)| distance(u, v, s))
            .sum(),
        score: score(&r.scorecards),
        scorecards: r.scorecards.clone(),
    }
}

/// The rule that chose the point, in words: the seeds, then the reference values the
/// study states (`paper:`), then the distance from the study as written.
fn choice_rule(j: &Joint) -> String {
    let papers: Vec<String> = j
        .unknowns
        .iter()
        .filter_map(|u| {
            let p = u.paper.as_ref()?;
            Some(match u.range() {
                Some(_) => format!(
                    "{} = {} ± {}",
                    u.path,
                    shown(&json(p), u.scale),
                    show(u.tolerance() * u.scale)
                ),
                None => format!("{} = {p}", u.path),
            })
        })
        .collect();
    let seeds: Vec<String> = j.seeds.iter().map(u64::to_string).collect();
    format!(
        "the most expectations reproduced with confidence over the seeds ({}: inside the band at every seed and, for a row with a pass probability, inside in at least 90 % of the bootstrap resamples on average over the seeds; a row whose seeds disagree, or whose resamples pass between 10 % and 90 % of the time, is fragile and does not count); then the fewest departures from the reference values the study states (`paper:`; {}); then the closest to the study as written (the sum over the unknowns of |value − the study's| / (max − min), and 1 for a discrete value other than the study's); then the lowest index",
        seeds.join(", "),
        if papers.is_empty() {
            "none stated".to_string()
        } else {
            papers.join(", ")
        }
    )
}

/// Unknown `u` of the joint design as the page shows it: what it is, its range or
/// values, its reference value and the study's value `s`, in display units.
fn unknown_result(u: &JointUnknown, s: &serde_json::Value) -> JointUnknownResult {
    JointUnknownResult {
        path: u.path.clone(),
        what: if u.what.is_empty() {
            u.path.clone()
        } else {
            u.what.clone()
        },
        unit: u.unit.clone(),
        range: match (u.range(), &u.values) {
            (Some((a, b)), _) => format!("{} to {}", show(a * u.scale), show(b * u.scale)),
            (None, Some(vs)) => vs
                .iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            (None, None) => String::new(),
        },
        values: u
            .values
            .iter()
            .flatten()
            .map(|v| shown(&json(v), u.scale))
            .collect(),
        scale: u.scale,
        paper: match (&u.paper, u.range()) {
            (None, _) => String::new(),
            (Some(p), Some(_)) => format!(
                "{} ± {}",
                shown(&json(p), u.scale),
                show(u.tolerance() * u.scale)
            ),
            (Some(p), None) => p.to_string(),
        },
        why: u.why.clone(),
        study: shown(s, u.scale),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::expect::Outcome;

    /// A scorecard of rows given as (value inside the band, pass probability), each
    /// row's status by the scorecard's own rule.
    fn card(rows: &[(bool, f64)]) -> Scorecard {
        Scorecard {
            outcomes: rows
                .iter()
                .enumerate()
                .map(|(i, &(inside, p))| Outcome {
                    id: format!("e{i}"),
                    case: "c".into(),
                    published: String::new(),
                    source: String::new(),
                    measure: String::new(),
                    band: String::new(),
                    value: Some(if inside { 1.0 } else { 0.0 }),
                    reproduced: String::new(),
                    status: crate::analysis::expect::status_of(inside, Some(p), false),
                    detail: String::new(),
                    known_failure: None,
                    inside,
                    pass_probability: Some(p),
                    confidence: String::new(),
                    per_seed: Vec::new(),
                })
                .collect(),
            ..Scorecard::default()
        }
    }

    #[test]
    fn a_row_counts_when_reproduced_with_confidence_over_the_seeds() {
        // e0 confident at both seeds; e1 inside at seed 1 only (the seeds disagree:
        // fragile); e2 out at both; e3 inside at both but passing in 86 % of resamples
        // on average (fragile); e4 exactly at the 0.9 threshold (reproduced).
        let a = card(&[
            (true, 0.95),
            (true, 0.95),
            (false, 0.0),
            (true, 0.92),
            (true, 0.9),
        ]);
        let b = card(&[
            (true, 0.95),
            (false, 0.05),
            (false, 0.0),
            (true, 0.8),
            (true, 0.9),
        ]);
        let s = score(&[a, b]);
        assert_eq!((s.rows, s.fragile, s.of, s.per_seed), (2, 2, 5, vec![4, 2]));
        assert_eq!(score(&[]).rows, 0);
    }

    fn unknown(min: Option<f64>, max: Option<f64>, values: Option<Vec<Scalar>>) -> JointUnknown {
        JointUnknown {
            path: "support.cc".into(),
            what: String::new(),
            unit: String::new(),
            scale: 1.0,
            min,
            max,
            values,
            paper: None,
            tolerance: None,
            why: String::new(),
        }
    }

    #[test]
    fn departures_and_distance() {
        let mut c = unknown(Some(0.0), Some(1000.0), None);
        assert!(!departs(&c, &Scalar::Number(700.0)));
        c.paper = Some(Scalar::Number(0.0));
        assert!(!departs(&c, &Scalar::Number(50.0)));
        assert!(departs(&c, &Scalar::Number(50.1)));
        let study = serde_json::json!(100.0);
        assert_eq!(distance(&c, &Scalar::Number(600.0), &study), 0.5);
        let mut d = unknown(
            None,
            None,
            Some(vec![Scalar::Text("a".into()), Scalar::Text("b".into())]),
        );
        d.paper = Some(Scalar::Text("a".into()));
        assert!(!departs(&d, &Scalar::Text("a".into())));
        assert!(departs(&d, &Scalar::Text("b".into())));
        assert_eq!(
            distance(&d, &Scalar::Text("b".into()), &serde_json::json!("a")),
            1.0
        );
        assert_eq!(
            distance(&d, &Scalar::Text("a".into()), &serde_json::json!("a")),
            0.0
        );
    }
}
