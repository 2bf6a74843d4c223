//! The calibration page (`OUT/index.html` of `wearwork calibrate`): a pure function of
//! the calibration result (the one-at-a-time tables, the joint design's figures, ranking
//! and chosen point) and the study's reference and assumptions, through
//! templates/calibration.html.

use super::ReportError;
use crate::analysis::expect::{Scorecard, Status, show};
use crate::runner::calibration::{CalibrationResult, JointResult, PointResult};
use crate::study::schema::Study;
use serde::Serialize;

/// Template of the calibration page (embedded).
pub const CALIBRATION_TEMPLATE: &str = include_str!("../../templates/calibration.html");

#[derive(Serialize)]
struct Cell {
    text: String,
    class: &'static str,
}

#[derive(Serialize)]
struct Row {
    id: String,
    published: String,
    band: String,
    cells: Vec<Cell>,
}

#[derive(Serialize)]
struct Table {
    path: String,
    what: String,
    unit: String,
    bounds: String,
    why: String,
    choice: String,
    baseline: String,
    values: Vec<(String, bool, String)>,
    rows: Vec<Row>,
    counts: Vec<String>,
}

fn class(s: Status) -> &'static str {
    match s {
        Status::Pass => "pass",
        Status::Fail => "fail",
        Status::Fragile => "none",
        Status::KnownFailure => "fail",
        Status::UnexpectedPass => "pass",
        Status::NotEvaluated => "none",
    }
}

/// A cell's class: reproduced or not, regardless of a known-failure note.
fn cell_class(s: Status) -> &'static str {
    class(match s {
        Status::UnexpectedPass => Status::Pass,
        Status::KnownFailure => Status::Fail,
        s => s,
    })
}

/// What the page shows of the joint design.
fn joint_view(j: &JointResult) -> serde_json::Value {
    use super::figures::calibration_figure;
    let scores: Vec<f64> = j.points.iter().map(|p| p.score.rows as f64).collect();
    let figures: Vec<serde_json::Value> = j
        .unknowns
        .iter()
        .enumerate()
        .map(|(k, u)| {
            let label = if u.unit.is_empty() {
                u.path.clone()
            } else {
                format!("{} [{}]", u.path, u.unit)
            };
            // a discrete unknown: x = the place of the point's value in the list
            let svg = if u.values.is_empty() {
                let x: Vec<f64> = j
                    .points
                    .iter()
                    .map(|p| p.raw[k].as_f64().map_or(f64::NAN, |v| v * u.scale))
                    .collect();
                calibration_figure(&x, &scores, Some(j.chosen), None, &label, "rows reproduced")
            } else {
                let x: Vec<f64> = j
                    .points
                    .iter()
                    .map(|p| {
                        u.values
                            .iter()
                            .position(|v| *v == p.values[k])
                            .map_or(f64::NAN, |i| i as f64)
                    })
                    .collect();
                calibration_figure(
                    &x,
                    &scores,
                    Some(j.chosen),
                    Some(&u.values),
                    &label,
                    "rows reproduced",
                )
            };
            serde_json::json!({"what": u.what, "path": u.path, "svg": svg})
        })
        .collect();
    let point = |p: &PointResult, rank: usize| {
        serde_json::json!({
            "rank": rank,
            "index": p.index,
            "dir": p.dir,
            "values": p.values.iter().zip(&p.departs).map(|(v, d)| (v.clone(), *d)).collect::<Vec<_>>(),
            "rows": p.score.rows,
            "of": p.score.of,
            "fragile": p.score.fragile,
            "per_seed": p.score.per_seed,
            "departures": p.departures,
            "distance": show(p.distance),
            "chosen": p.index == j.chosen,
        })
    };
    let points: Vec<serde_json::Value> = j
        .ranking
        .iter()
        .enumerate()
        .map(|(r, &i)| point(&j.points[i], r + 1))
        .collect();
    let c = &j.points[j.chosen];
    let rows: Vec<serde_json::Value> = c
        .scorecards
        .first()
        .map(|first| {
            first
                .outcomes
                .iter()
                .map(|o| {
                    let cells: Vec<(String, &str)> = c
                        .scorecards
                        .iter()
                        .map(|sc| match sc.outcomes.iter().find(|x| x.id == o.id) {
                            Some(x) => (x.reproduced.clone(), cell_class(x.status)),
                            None => ("—".into(), "none"),
                        })
                        .collect();
                    serde_json::json!({"id": o.id, "published": o.published, "band": o.band, "cells": cells})
                })
                .collect()
        })
        .unwrap_or_default();
    serde_json::json!({
        "seeds": j.seeds,
        "samples": j.samples,
        "design_seed": j.design_seed,
        "unknowns": j.unknowns,
        "rule": j.rule,
        "decided_by": j.decided_by,
        "chosen": point(c, 1),
        "chosen_set": c.set.join(" "),
        "chosen_rows": rows,
        "points": points,
        "figures": figures,
    })
}

/// The calibration page.
pub fn render(study: &Study, r: &CalibrationResult) -> Result<String, ReportError> {
    let empty = Scorecard::default();
    let base_card = r.baseline.as_ref().map_or(&empty, |b| &b.scorecard);
    let tables: Vec<Table> = r
        .unknowns
        .iter()
        .map(|u| {
            let ids: Vec<&crate::analysis::expect::Outcome> = base_card.outcomes.iter().collect();
            let rows = ids
                .iter()
                .map(|o| Row {
                    id: o.id.clone(),
                    published: o.published.clone(),
                    band: o.band.clone(),
                    cells: u
                        .variants
                        .iter()
                        .map(|v| {
                            match v.scorecard.outcomes.iter().find(|x| x.id == o.id) {
                                Some(x) => Cell {
                                    text: x.reproduced.clone(),
                                    // reproduced or not, regardless of a known-failure note
                                    class: cell_class(x.status),
                                },
                                None => Cell {
                                    text: "—".into(),
                                    class: "none",
                                },
                            }
                        })
                        .collect(),
                })
                .collect();
            Table {
                path: u.path.clone(),
                what: u.what.clone(),
                unit: u.unit.clone(),
                bounds: u.bounds.clone(),
                why: u.why.clone(),
                choice: u.choice.clone(),
                baseline: u.baseline.clone(),
                values: u
                    .values
                    .iter()
                    .zip(&u.variants)
                    .enumerate()
                    .map(|(i, (v, var))| {
                        (
                            v.clone(),
                            i == u.baseline_index,
                            format!("{}/index.html", var.dir),
                        )
                    })
                    .collect(),
                rows,
                counts: u
                    .variants
                    .iter()
                    .map(|v| {
                        format!(
                            "{} / {}",
                            v.scorecard.reproduced + v.scorecard.unexpected_passes,
                            v.scorecard.outcomes.len()
                        )
                    })
                    .collect(),
            }
        })
        .collect();
    let ctx = serde_json::json!({
        "study": r.study,
        "source": study.reference.as_ref().map(|r| r.source.clone()),
        "samples": r.samples,
        "seed": r.seed,
        "baseline_summary": r.baseline.as_ref().map(|b| b.scorecard.summary_line()),
        "joint": r.joint.as_ref().map(joint_view),
        "tables": tables,
        "assumptions": study.assumptions.iter().map(|a| (a.what.clone(), a.value.clone(), a.why.clone())).collect::<Vec<_>>(),
        "variants": 1 + r.unknowns.iter().map(|u| u.variants.len() - 1).sum::<usize>(),
    });
    crate::report::render_template(
        "calibration template",
        "calibration.html",
        CALIBRATION_TEMPLATE,
        &ctx,
    )
}
