//! One case's section of the report: its verdict and reasons, statistics, the pdf with
//! its representatives, W̄ against every variable, the motions of A, B, C, sensitivity,
//! convergence, the measured test and the wear forecast.

use super::planning::{measured_text, wear_view};
use super::*;
use crate::analysis::planning::MeasuredPosition;
use crate::analysis::verdict::{Role, Rows, Verdict, regime_words};
use crate::dynamics::Regime;
use crate::units::MM;

/// The most points a scatter plot draws: 5000 circles make a figure of about 0.4 MB; the
/// 100 000 of a large run made 8 MB each, and a page a browser struggles with.
pub(super) const SCATTER_POINTS: usize = 5000;

pub(super) fn case_view(cr: &CaseResult, cs: &CaseSummary, rig: bool) -> CaseView {
    let (rc, id) = (&cr.rc, &cr.id);
    let s: &analysis::Samples = &cr.analysed.samples;
    // what a row is: a sample, or a run of a random drive's several realisations per set
    let rows = s.rows();
    let a: &CaseAnalysis = &cr.analysed.analysis;
    let planning = &cr.analysed.planning;
    let unit = if rig { "mW" } else { "" };
    let ylab = if rig {
        "W̄ (mW)".to_string()
    } else {
        "y".to_string()
    };
    let position = planning.measured.as_ref().filter(|_| rig);
    let wear = planning
        .wear
        .as_ref()
        .filter(|_| rig)
        .map(|w| wear_view(w, rows));
    let pdf_svg = pdf_svg(a, s, position, &ylab);
    let (drive_svg, drive_caption) = super::drive::drive_figure(cr.drive.as_ref(), rows);
    let columns = crate::runner::store::units::input_columns(rc);
    let scatter = scatter_figures(a, s, &columns, rig, &ylab);
    let wear_name = crate::runner::store::supports::wear_specimen_name(&cr.rc.study);
    let motions: Vec<Motion> = (cr.traces.iter())
        .filter(|_| rig)
        .map(|t| motion(t, &columns, &wear_name, rows))
        .collect();
    let (marks_caption, motions_title) = motion_words(a, &motions, rig, rows);
    let shoulders_text = shoulder_text(&a.shoulders, id.analysis.prominence, rig);
    let response = if rig { "W̄" } else { "y" };
    let sens = sensitivity_section(&a.sensitivity, response, rows.word(2));
    let (convergence_svg, convergence) = convergence_section(&a.convergence, &ylab, rows);
    let d = &a.dispersion;
    let stats = stats_rows(a, s, unit);
    let regimes = regime_rows(a);
    let (reasons, summary_line) = verdict_lines(a.verdict, &a.reasons);
    let over = cs.drift.as_ref().and_then(crate::runner::DriftVerdict::of);
    // no successful sample: one sentence instead of statistics, figures and tables drawn
    // from no data
    let empty = d.n == 0;
    let no_statistics = no_statistics(empty, rows, cs);
    let keep = |x: String| if empty { String::new() } else { x };
    let whirl_text = cr
        .whirl
        .filter(|w| w.holds && rig)
        .map(|w| whirl_words(&w))
        .unwrap_or_default();
    let (stats, scatter, sensitivity, convergence) = if empty {
        (Vec::new(), Vec::new(), Vec::new(), Vec::new())
    } else {
        (stats, scatter, sens.rows, convergence)
    };
    CaseView {
        no_statistics,
        name: rc.name.clone(),
        description_html: markdown::to_html(&rc.description),
        suitable: a.verdict == Verdict::Suitable,
        verdict_class: a.verdict.as_str().to_string(),
        verdict: a.verdict.words().to_string(),
        reasons,
        summary_line,
        over_test: over.as_ref().map(|d| d.sentence()).unwrap_or_default(),
        over_test_class: over
            .as_ref()
            .map_or(String::new(), |d| d.overall().as_str().into()),
        over_test_word: over
            .as_ref()
            .map_or(String::new(), |d| d.overall().words().into()),
        samples: cs.done,
        samples_words: super::realisation::samples_words(id, cs.done),
        realisation: super::realisation::realisation_text(&rc.study, id, cs)
            .filter(|_| rig)
            .unwrap_or_default(),
        failed: cs.failed,
        design: id.design.as_str().to_string(),
        seed: id.seed,
        stats,
        regimes,
        supports: super::supports::support_rows(&cr.analysed.supports),
        pdf_svg: keep(pdf_svg),
        drive_svg,
        drive_caption,
        scatter,
        motions,
        marks_caption,
        motions_title,
        shoulders_text,
        measured_text: keep(position.map(measured_text).unwrap_or_default()),
        whirl_text: keep(whirl_text),
        batch_se_text: keep(
            cs.batch_se
                .as_ref()
                .filter(|_| rig)
                .map(|b| b.sentence_of(rows))
                .unwrap_or_default(),
        ),
        batch_se_flagged: cs.batch_se.as_ref().is_some_and(|b| b.flagged > 0),
        wear: wear.filter(|_| !empty),
        features: None,
        verdict_rules: Vec::new(),
        sensitivity,
        sensitivity_svg: keep(sens.svg),
        sensitivity_caption: sens.caption,
        sensitivity_terms: sens.terms,
        sensitivity_notes: sens.notes,
        convergence_svg: keep(convergence_svg),
        convergence,
        samples_link: format!("{}/samples.csv", rc.name),
        unit: unit.into(),
        response: response.into(),
        pdf_title: if rig {
            "Distribution of the mean wear work rate W̄".into()
        } else {
            "Distribution of the response y".into()
        },
    }
}

/// The sentence of a case without a successful row (`empty`; the link to samples.csv
/// follows), else nothing.
fn no_statistics(empty: bool, rows: Rows, cs: &CaseSummary) -> String {
    if !empty {
        return String::new();
    }
    format!(
        "No {} of this case simulated ({} of {} failed): there are no statistics; the errors are in",
        rows.word(1),
        cs.failed,
        cs.done
    )
}

/// The share of each regime among the samples, in words and % (the regimes present).
fn regime_rows(a: &CaseAnalysis) -> Vec<(String, String)> {
    Regime::ALL
        .into_iter()
        .filter_map(|r| {
            a.regimes
                .get(&r)
                .map(|f| (regime_words(r), format!("{:.1} %", 100.0 * f)))
        })
        .collect()
}

/// The pdf of the response: its histogram and KDE, the representatives marked (and the
/// measured test, `position`).
fn pdf_svg(
    a: &CaseAnalysis,
    s: &analysis::Samples,
    position: Option<&MeasuredPosition>,
    ylab: &str,
) -> String {
    let mut marks: Vec<figures::Mark> = a
        .representatives
        .iter()
        .map(|r| figures::Mark {
            label: r.label.clone(),
            x: r.wbar,
        })
        .collect();
    if let Some(p) = position {
        marks.push(figures::Mark {
            label: "test".into(),
            x: p.wbar_mw,
        });
    }
    let rows = s.rows().word(2);
    let marks_legend = if position.is_some() {
        format!("representative {rows}; test: the measured result")
    } else {
        format!("representative {rows}")
    };
    figures::pdf_figure_with(
        &figures::PdfData {
            edges: &a.histogram.edges,
            density: &a.histogram.density,
            grid: &a.kde.grid,
            kde: &a.kde.density,
            samples: &s.response,
            rug: &format!("{rows} (one tick each)"),
        },
        &marks,
        &marks_legend,
        ylab,
    )
}

/// The response against each input (and e when it varies), at most [`SCATTER_POINTS`]
/// points each: the first by sample index (a prefix of a design is a sample of the same
/// distribution); the title says how many are drawn. Each input in its column's
/// (display) unit, as saved: lengths in mm.
fn scatter_figures(
    a: &CaseAnalysis,
    s: &analysis::Samples,
    columns: &[units::InputColumn],
    rig: bool,
    ylab: &str,
) -> Vec<Figure> {
    let regimes_of = s
        .regimes
        .clone()
        .unwrap_or_else(|| vec!["none".into(); s.response.len()]);
    let n_all = s.response.len();
    let n_shown = n_all.min(SCATTER_POINTS);
    let shown_note = if n_shown < n_all {
        format!(
            " (the first {n_shown} of the {n_all} {})",
            s.rows().word(n_all)
        )
    } else {
        String::new()
    };
    let regimes_of = &regimes_of[..n_shown.min(regimes_of.len())];
    let response = &s.response[..n_shown];
    let mut scatter: Vec<Figure> = s
        .names
        .iter()
        .zip(&s.inputs)
        .map(|(n, x)| {
            let unit = columns
                .iter()
                .find(|c| c.variable == *n)
                .map(|c| c.unit)
                .filter(|u| *u != units::AS_DECLARED)
                .unwrap_or("");
            let label = if unit.is_empty() || unit == "1" {
                n.clone()
            } else {
                format!("{n} ({unit})")
            };
            Figure {
                title: format!("{} against {n}{shown_note}", if rig { "W̄" } else { "y" }),
                svg: figures::scatter_figure(
                    &x[..n_shown.min(x.len())],
                    response,
                    regimes_of,
                    &label,
                    ylab,
                ),
            }
        })
        .collect();
    if let Some(e) = &s.e
        && a.sensitivity.iter().any(|v| v.variable == "e")
    {
        // e is saved in mm
        scatter.push(Figure {
            title: format!("W̄ against the eccentricity e{shown_note}"),
            svg: figures::scatter_figure(
                &e[..n_shown.min(e.len())],
                response,
                regimes_of,
                "e = sqrt(x² + y²) (mm)",
                ylab,
            ),
        });
    }
    scatter
}

/// The pdf caption's words on the marks it draws, and the motions' title naming the
/// motions shown.
fn motion_words(a: &CaseAnalysis, motions: &[Motion], rig: bool, rows: Rows) -> (String, String) {
    let shown: Vec<String> = motions.iter().map(|m| m.label.clone()).collect();
    let (row, many) = (rows.word(1), rows.word(2));
    let marks_caption = match (shown.len(), a.representatives.len()) {
        (0, 0) => String::new(),
        (0, _) => format!(
            "; the dashed lines mark the representative {many}: {}",
            a.representatives
                .iter()
                .map(|r| format!("{} ({})", r.label, role_words(r.role, rig)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        (1, _) => format!("; {} is the {row} whose motion is shown below", shown[0]),
        _ => format!(
            "; {} are the {many} whose motions are shown below",
            and_list(&shown)
        ),
    };
    let motions_title = match shown.len() {
        1 => format!("Motion of the {row} {}", shown[0]),
        _ => format!("Motions of the {many} {}", and_list(&shown)),
    };
    (marks_caption, motions_title)
}

/// The sensitivity part of a case: its table, figure, caption and words.
struct SensitivitySection {
    rows: Vec<SensRow>,
    svg: String,
    caption: String,
    terms: Vec<(String, String)>,
    notes: Vec<String>,
}

/// The sensitivity part of a case whose response is `response` (W̄ or y), its rows
/// called `many` ("samples", "runs").
fn sensitivity_section(
    sens: &[analysis::VariableSensitivity],
    response: &str,
    many: &str,
) -> SensitivitySection {
    let groups: Vec<String> = sens.iter().map(|v| v.variable.clone()).collect();
    let saltelli = sens.iter().any(|v| v.st.is_some());
    let mut series = vec![
        (
            "|Spearman|".to_string(),
            sens.iter().map(|v| v.spearman.abs()).collect::<Vec<_>>(),
        ),
        (
            "|PRCC|".to_string(),
            sens.iter().map(|v| v.prcc.abs()).collect(),
        ),
        (
            "S1 (given data)".to_string(),
            sens.iter().map(|v| at_least_0(v.s1)).collect(),
        ),
    ];
    if saltelli {
        series.push((
            "S1 (Saltelli)".to_string(),
            sens.iter()
                .map(|v| at_least_0(v.s1_saltelli.unwrap_or(f64::NAN)))
                .collect(),
        ));
        series.push((
            "ST (Jansen)".to_string(),
            sens.iter()
                .map(|v| at_least_0(v.st.unwrap_or(f64::NAN)))
                .collect(),
        ));
    }
    let svg = figures::bars_figure(&groups, &series, "index");
    let rows = sens
        .iter()
        .map(|v| SensRow {
            variable: v.variable.clone(),
            spearman: g(v.spearman),
            spearman_ci: format!("[{}, {}]", g(v.spearman_ci.0), g(v.spearman_ci.1)),
            prcc: g(v.prcc),
            s1: index(v.s1),
            st: v.st.map(index).unwrap_or_else(|| "–".into()),
        })
        .collect();
    let notes = negative_indices(sens, response);
    let caption = if sens.is_empty() {
        "No sensitivity indices: the case has no sampled variable to rank".to_string()
    } else {
        format!(
            "Sensitivity indices of each variable: |Spearman| and |PRCC| are the rank and partial rank correlations with the sign dropped; S1 (given data) is the first-order Sobol index estimated from the {many} themselves{}{}",
            if saltelli {
                "; S1 (Saltelli) and ST (Jansen) are the first-order and total-effect indices from the Saltelli design"
            } else {
                ""
            },
            if notes.is_empty() {
                ""
            } else {
                "; a negative estimate of an index is drawn as 0 (see below)"
            }
        )
    };
    SensitivitySection {
        rows,
        svg,
        caption,
        terms: sensitivity_terms(response, saltelli, many),
        notes,
    }
}

/// The convergence figure (each statistic with its bootstrap band) and table.
fn convergence_section(
    c: &[analysis::convergence::ConvergencePoint],
    ylab: &str,
    rows: Rows,
) -> (String, Vec<Vec<String>>) {
    use analysis::convergence::{Banded, ConvergencePoint};
    let band = |label: &str, f: &dyn Fn(&ConvergencePoint) -> Banded| figures::Band {
        label: label.into(),
        n: c.iter().map(|p| p.n as f64).collect(),
        value: c.iter().map(|p| f(p).value).collect(),
        lo: c.iter().map(|p| f(p).lo).collect(),
        hi: c.iter().map(|p| f(p).hi).collect(),
    };
    let svg = figures::convergence_figure_of(
        &[
            band("5 % quantile", &|p| p.q05),
            band("mean", &|p| p.mean),
            band("median", &|p| p.q50),
            band("95 % quantile", &|p| p.q95),
        ],
        ylab,
        rows.word(2),
    );
    let banded = |b: Banded| format!("{} [{}, {}]", g(b.value), g(b.lo), g(b.hi));
    let rows = c
        .iter()
        .map(|p| {
            vec![
                p.n.to_string(),
                banded(p.mean),
                banded(p.q05),
                banded(p.q95),
                banded(p.extremes_ratio),
            ]
        })
        .collect();
    (svg, rows)
}

/// The statistics table of a case (`unit`: the response's).
fn stats_rows(a: &CaseAnalysis, s: &analysis::Samples, unit: &str) -> Vec<(String, String)> {
    let d = &a.dispersion;
    let rows = s.rows();
    // a statistic that needs more successful samples than the case has: a dash and why
    let needs = |k: usize, value: String| {
        if d.n < k {
            format!(
                "– (needs at least {k} successful {}; this case has {})",
                rows.word(k),
                d.n
            )
        } else {
            value
        }
    };
    let dip = {
        let n = s.response.iter().filter(|v| v.is_finite()).count();
        let m = crate::analysis::modes::null_size(n);
        if m < n {
            // the null simulated at m values and scaled (`DIP_NULL_MAX_N`)
            format!(
                "{} ({}, approximate: the null of {m}-value samples, scaled by √({m}/{n}))",
                g(a.dip),
                crate::analysis::limits_text::p_value(a.dip_p_value)
            )
        } else {
            format!(
                "{} ({})",
                g(a.dip),
                crate::analysis::limits_text::p_value(a.dip_p_value)
            )
        }
    };
    vec![
        (format!("{} used", rows.word(2)), d.n.to_string()),
        (
            "min / median / max".into(),
            format!("{} / {} / {} {unit}", g(d.min), g(d.q50), g(d.max)),
        ),
        (
            "mean ± sd".into(),
            format!("{} ± {} {unit}", g(d.mean), g(d.sd)),
        ),
        ("extremes ratio max/min".into(), g(d.extremes_ratio)),
        (
            "5 %–95 % range (ratio)".into(),
            format!("{} – {} {unit} ({})", g(d.q05), g(d.q95), g(d.q95_q05)),
        ),
        ("peaks of the pdf".into(), a.modes.to_string()),
        (
            "deepest valley / lower peak".into(),
            a.valley_ratio
                .map(g)
                .unwrap_or_else(|| "– (one peak)".into()),
        ),
        (
            "bimodality coefficient (> 0.555: bimodal)".into(),
            needs(4, g(a.bimodality_coefficient)),
        ),
        ("Hartigan's dip (p-value)".into(), needs(3, dip)),
        (
            "KDE bandwidth".into(),
            format!("{} {unit} ({})", g(a.kde.bandwidth), a.kde.method),
        ),
    ]
}

/// Each reason in words with whether it passed, and the verdict's summary line: a
/// withheld verdict with its first reason, a definite one with the rules that fail (or,
/// suitable, every rule).
pub(super) fn verdict_lines(
    verdict: Verdict,
    reasons: &[analysis::verdict::RuleOutcome],
) -> (Vec<(String, bool)>, String) {
    let listed: Vec<(String, bool)> = reasons.iter().map(|r| (r.text.clone(), r.pass)).collect();
    let line = if !verdict.is_conclusive() {
        format!(
            "{}: {}",
            verdict.words(),
            reasons.first().map(|r| r.text.as_str()).unwrap_or("")
        )
    } else {
        let failing: Vec<&str> = reasons
            .iter()
            .filter(|r| !r.pass)
            .map(|r| r.text.as_str())
            .collect();
        if failing.is_empty() {
            format!(
                "{verdict}: one regime, one peak — {}",
                listed
                    .iter()
                    .map(|r| r.0.as_str())
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        } else {
            format!("{verdict}: {}", failing.join("; "))
        }
    };
    (listed, line)
}

/// A representative's role in the report's words. summary.json calls a representative
/// at a peak of the pdf "mode k (peak at x)"; the report calls it "peak k (at x mW)", with
/// the peak's position in the response's unit, so that "mode" is only ever the rig's
/// vibration mode (the modal table). A quantile's role as summary.json words it (y for
/// W̄ in an analytic study).
pub(super) fn role_words(role: Role, rig: bool) -> String {
    match role {
        Role::Peak { k, x } if x.is_finite() && rig => format!("peak {k} (at {} mW)", g(x)),
        Role::Peak { k, x } if x.is_finite() => format!("peak {k} (at y = {})", g(x)),
        Role::Peak { k, .. } => format!("peak {k}"),
        Role::Quantile(_) if rig => role.to_string(),
        Role::Quantile(_) => role.to_string().replace("W̄", "y"),
    }
}

/// An index for the figure: a negative estimate drawn as 0 (see [`negative_indices`]).
fn at_least_0(x: f64) -> f64 {
    if x < 0.0 { 0.0 } else { x }
}

/// A variance-based index (S1, ST) for a table: a negative estimate is "≈ 0".
fn index(x: f64) -> String {
    if x < 0.0 { "≈ 0".into() } else { g(x) }
}

/// One line on the negative estimates of the variance-based indices, which cannot be
/// below 0 in truth (empty when there are none).
fn negative_indices(sens: &[analysis::VariableSensitivity], response: &str) -> Vec<String> {
    let mut found: Vec<String> = Vec::new();
    for v in sens {
        if v.s1 < 0.0 {
            found.push(format!("S1 of {} = {}", v.variable, g(v.s1)));
        }
        if let Some(x) = v.s1_saltelli.filter(|x| *x < 0.0) {
            found.push(format!("S1 (Saltelli) of {} = {}", v.variable, g(x)));
        }
        if let Some(x) = v.st.filter(|x| *x < 0.0) {
            found.push(format!("ST of {} = {}", v.variable, g(x)));
        }
    }
    if found.is_empty() {
        return Vec::new();
    }
    vec![format!(
        "Negative estimates ({}) are shown as ≈ 0 and drawn as 0: a Sobol index is a share of the variance of {response} and cannot be below 0, so a small negative value is estimation noise around zero: the variable explains little or none of that variance.",
        and_list(&found)
    )]
}

/// What each sensitivity measure of the table means, one line each.
fn sensitivity_terms(response: &str, saltelli: bool, rows: &str) -> Vec<(String, String)> {
    let mut t = vec![
        (
            "Spearman ρ".to_string(),
            format!(
                "how steadily {response} rises (ρ > 0) or falls (ρ < 0) as this variable grows, while the other variables vary as sampled; from −1 to 1, 0 for no steady trend; the 95 % interval is its bootstrap uncertainty."
            ),
        ),
        (
            "PRCC (partial rank correlation)".to_string(),
            format!(
                "how strongly {response} rises or falls with this variable once the others are held fixed (their effect removed); from −1 to 1."
            ),
        ),
        (
            "S1 (first-order Sobol index)".to_string(),
            format!(
                "the share of the variance of {response} that this variable explains on its own; from 0 to 1, estimated here from the {rows} themselves."
            ),
        ),
    ];
    t.push((
        "ST (total-effect Sobol index)".to_string(),
        if saltelli {
            format!(
                "the share of the variance of {response} in which this variable takes part, alone or together with others; from 0 to 1, from the Saltelli design."
            )
        } else {
            "needs a Saltelli design, which this case does not use (hence “–”).".to_string()
        },
    ));
    t
}

/// The sentence naming the bumps of the pdf that are not counted as peaks (empty: none):
/// the most prominent four, their position and prominence, and the threshold.
fn shoulder_text(shoulders: &[analysis::pdf::Shoulder], threshold: f64, rig: bool) -> String {
    if shoulders.is_empty() {
        return String::new();
    }
    let at = |x: f64| {
        if rig {
            format!("{} mW", g(x))
        } else {
            format!("y = {}", g(x))
        }
    };
    let pct = |f: f64| format!("{} %", g(100.0 * f));
    let prom = |f: f64| {
        if 100.0 * f >= 0.1 {
            format!("{:.1} %", 100.0 * f)
        } else {
            "< 0.1 %".to_string()
        }
    };
    let mut named: Vec<&analysis::pdf::Shoulder> = shoulders.iter().collect();
    named.sort_by(|a, b| {
        b.prominence
            .total_cmp(&a.prominence)
            .then(a.x.total_cmp(&b.x))
    });
    named.truncate(4);
    named.sort_by(|a, b| a.x.total_cmp(&b.x));
    let more = shoulders.len() - named.len();
    let places = and_list(&named.iter().map(|s| at(s.x)).collect::<Vec<_>>());
    let proms = and_list(&named.iter().map(|s| prom(s.prominence)).collect::<Vec<_>>());
    if shoulders.len() == 1 {
        format!(
            "A shoulder at {places}, below the {} prominence threshold, is not counted as a peak (its prominence is {proms} of the highest density).",
            pct(threshold)
        )
    } else {
        format!(
            "Shoulders at {places}{}, below the {} prominence threshold, are not counted as peaks (prominences {proms} of the highest density).",
            if more > 0 {
                format!(" (and {more} smaller)")
            } else {
                String::new()
            },
            pct(threshold)
        )
    }
}

/// One representative's motion: its trace (simulated by the runner) as figures.
/// `wear`: the wear specimen's name (its panel's title names it when the rig has other
/// supports).
pub(super) fn motion(
    tr: &Trace,
    columns: &[crate::runner::store::units::InputColumn],
    wear: &str,
    rows: analysis::verdict::Rows,
) -> Motion {
    let r = &tr.representative;
    // each input in its saved (display) unit
    let unit = |n: &str| {
        columns
            .iter()
            .find(|c| c.variable == n)
            .map(|c| c.unit)
            .filter(|u| *u != "1" && *u != crate::runner::store::units::AS_DECLARED)
            .map(|u| {
                if u == "°" {
                    u.to_string()
                } else {
                    format!(" {u}")
                }
            })
            .unwrap_or_default()
    };
    let inputs = r
        .inputs
        .iter()
        .map(|(n, x)| format!("{n} = {}{}", g(*x), unit(n)))
        .collect::<Vec<_>>()
        .join(", ");
    let mut m = Motion {
        label: r.label.clone(),
        role: role_words(r.role, true),
        index: r.index,
        which: rows.name(r.index),
        wbar: g(r.wbar),
        regime: r.regime.replace('_', "-"),
        inputs,
        orbit_svg: String::new(),
        support_orbits: Vec::new(),
        force_svg: String::new(),
        note: String::new(),
    };
    let h = match &tr.motion {
        Ok(h) => h,
        Err(e) => {
            m.note = format!("could not be simulated again: {e}");
            return m;
        }
    };
    // mm at the edge (the trace is SI)
    let ux: Vec<f64> = h.ux.iter().map(|x| MM.display(*x)).collect();
    let uy: Vec<f64> = h.uy.iter().map(|y| MM.display(*y)).collect();
    let several = !h.others.is_empty();
    let at = if several {
        format!(" at the wear specimen `{wear}`")
    } else {
        String::new()
    };
    m.orbit_svg = figures::orbit_figure_of(
        &ux,
        &uy,
        (MM.display(h.support_x), MM.display(h.support_y)),
        MM.display(h.clearance),
        h.shape,
        &format!("{}: tube orbit in the clearance{at}", r.label),
    );
    // one panel per other support, its own orbit and outline
    m.support_orbits = h
        .others
        .iter()
        .map(|s| {
            let title = format!("{}: tube orbit at support `{}`", r.label, s.name);
            let ux: Vec<f64> = s.ux.iter().map(|x| MM.display(*x)).collect();
            let uy: Vec<f64> = s.uy.iter().map(|y| MM.display(*y)).collect();
            super::view::Figure {
                svg: figures::orbit_figure_of(
                    &ux,
                    &uy,
                    (MM.display(s.support_x), MM.display(s.support_y)),
                    MM.display(s.clearance),
                    s.shape,
                    &title,
                ),
                title,
            }
        })
        .collect();
    m.force_svg = figures::series_figure(
        &h.t,
        &h.f_n,
        "t (s)",
        "F_n (N)",
        &format!("{}: normal force, last 4 drive cycles", r.label),
    );
    m
}

/// The rubbing samples' mean normal force and the whirl force balance's prediction, in
/// words (a check that holds: every number finite).
fn whirl_words(w: &analysis::whirl::WhirlCheck) -> String {
    let (sm, slo, shi) = w.simulated;
    let (pm, plo, phi) = w.predicted;
    let samples = if w.samples == 1 {
        "its rubbing sample".to_string()
    } else {
        format!("its {} rubbing samples", w.samples)
    };
    let (simulated, predicted, each) = if w.samples == 1 {
        (
            format!("{sm:.2} N"),
            format!("{pm:.2} N"),
            "within {:.1} % of the simulated value",
        )
    } else {
        (
            format!("{sm:.2} N (median; {slo:.2} to {shi:.2} N)"),
            format!("{pm:.2} N ({plo:.2} to {phi:.2} N)"),
            "each sample within {:.1} % of its simulated value",
        )
    };
    let each = each.replace("{:.1}", &format!("{:.1}", 100.0 * w.max_deviation));
    format!(
        "What holds the tube on the support while it whirls: in {samples} the normal force averaged over the whole averaging window, time out of contact included, is {simulated}. A force balance of a tube going round the support ring at the drive frequency — the inertia of the tube and rig pressing it onto the ring, plus the outward part of the drive force that turns with it (the rest of that force makes up what friction and damping dissipate; docs/MODEL.md §9.13) — predicts {predicted} for the same inputs, {each} (the prediction is shown when every sample is within {:.0} %).",
        100.0 * analysis::whirl::TOLERANCE
    )
}

#[cfg(test)]
mod support_tests {
    use super::*;
    use crate::dynamics::params::Shape;
    use crate::runner::result::{Motion as Trajectory, SupportMotion};

    fn trace(others: Vec<SupportMotion>) -> Trace {
        let t: Vec<f64> = (0..200).map(|i| i as f64 * 1e-3).collect();
        let ux: Vec<f64> = t.iter().map(|t| 4e-4 * (60.0 * t).cos()).collect();
        let uy: Vec<f64> = t.iter().map(|t| 1e-4 * (60.0 * t).sin()).collect();
        Trace {
            representative: crate::analysis::verdict::Representative {
                label: "A".into(),
                role: crate::analysis::verdict::Role::Quantile(0.5),
                index: 3,
                wbar: 1.5,
                regime: "rubbing".into(),
                inputs: vec![],
            },
            motion: Ok(Trajectory {
                t,
                f_n: vec![0.0; 200],
                support_x: 0.0,
                support_y: 0.0,
                clearance: 4.6e-4,
                shape: Shape::Lands {
                    n: 3,
                    angle_rad: 0.0,
                },
                others,
                ux,
                uy,
            }),
        }
    }

    /// The wear specimen's panel draws its own shape; a rig with another support has
    /// one more panel, titled with that support's name and drawing its shape, and the
    /// wear specimen's panel names it.
    #[test]
    fn one_orbit_panel_per_support_each_its_shape() {
        let one = motion(
            &trace(vec![]),
            &[],
            "specimen",
            analysis::verdict::Rows::SAMPLES,
        );
        assert!(one.orbit_svg.contains("3 lands"), "{}", one.orbit_svg);
        assert!(!one.orbit_svg.contains("wear specimen"));
        assert!(one.support_orbits.is_empty());
        let guide = SupportMotion {
            name: "guide".into(),
            ux: vec![1e-4, -2e-4, 3e-4],
            uy: vec![0.0, 1e-4, -1e-4],
            support_x: 0.0,
            support_y: 0.0,
            clearance: 5e-4,
            shape: Shape::FlatBars { angle_rad: 0.0 },
        };
        let two = motion(
            &trace(vec![guide]),
            &[],
            "specimen",
            analysis::verdict::Rows::SAMPLES,
        );
        assert!(
            two.orbit_svg.contains("at the wear specimen `specimen`"),
            "{}",
            two.orbit_svg
        );
        assert_eq!(two.support_orbits.len(), 1);
        let f = &two.support_orbits[0];
        assert_eq!(f.title, "A: tube orbit at support `guide`");
        assert!(f.svg.contains("flat bars"), "{}", f.svg);
    }
}
