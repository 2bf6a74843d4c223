//! The comparison of two runs (`wearwork compare`): what it found ([`Comparison`], also
//! `compare.json`), its page ([`render_comparison`], `templates/compare.html`: pure, no
//! file read) and its text summary ([`text_summary`]). Every sentence is about the two
//! runs compared: their folders, studies, tests and numbers; never NaN or ∞ in words.

use super::figures::{OverlayCurve, overlay_figure};
use super::format::g;
use super::{ReportError, render_template};
use crate::analysis::compare::{CaseComparison, ChangeKind};
use crate::analysis::twosample::Shift;
use serde::Serialize;

/// The embedded comparison page template.
pub const COMPARE_TEMPLATE: &str = include_str!("../../templates/compare.html");

pub use crate::analysis::compare::{COMPARE_FORMAT, Changed, Comparison, RunInfo};
pub use crate::analysis::words::{p_text, test_text};

/// A share as a percentage ("97.5 %").
fn pct(x: f64) -> String {
    format!("{} %", g(100.0 * x))
}

fn signed(x: f64) -> String {
    if x > 0.0 { format!("+{}", g(x)) } else { g(x) }
}

/// A shift in words: "q50 +1.2 mW (95 % interval 0.8 to 1.6)".
pub fn shift_text(s: &Shift, unit: &str) -> String {
    let u = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    format!(
        "{} {}{u} (95 % interval {} to {})",
        s.statistic,
        signed(s.shift),
        g(s.lo),
        g(s.hi)
    )
}

#[derive(Serialize)]
struct TestRow {
    what: String,
    test: String,
    statistic: String,
    p: String,
    method: String,
    significant: bool,
}

#[derive(Serialize)]
struct ShiftRow {
    statistic: String,
    a: String,
    b: String,
    shift: String,
    interval: String,
    excludes_zero: bool,
}

#[derive(Serialize)]
struct RegimeRow {
    regime: String,
    a: String,
    b: String,
    test: String,
}

#[derive(Serialize)]
struct CaseView {
    name: String,
    figure: String,
    caption: String,
    samples: String,
    pairing: String,
    tests: Vec<TestRow>,
    shifts: Vec<ShiftRow>,
    paired_shifts: Vec<ShiftRow>,
    regimes: Vec<RegimeRow>,
    verdict: String,
    peaks: String,
    ranking: String,
}

#[derive(Serialize)]
struct RunView {
    label: String,
    dir: String,
    study: String,
    version: String,
    commit: String,
    sha: String,
    sha_as_run: String,
    date: String,
    overrides: String,
    cases: String,
}

#[derive(Serialize)]
struct DiffRow {
    path: String,
    kind: String,
    old: String,
    new: String,
}

#[derive(Serialize)]
struct View {
    title: String,
    response: String,
    headline: String,
    moved: bool,
    rule: String,
    runs: Vec<RunView>,
    diff: Vec<DiffRow>,
    diff_sentence: String,
    changes: Vec<Changed>,
    cases: Vec<CaseView>,
    only: String,
}

fn run_view(r: &RunInfo) -> RunView {
    let unknown = |o: &Option<String>, what: &str| {
        o.clone()
            .unwrap_or_else(|| format!("not recorded ({what})"))
    };
    RunView {
        label: r.label.clone(),
        dir: r.dir.clone(),
        study: r.study.clone(),
        version: unknown(&r.version, "no provenance.json"),
        commit: unknown(&r.git_commit, "written before commits were recorded"),
        sha: r.study_sha256.clone(),
        sha_as_run: r.study_as_run_sha256.clone(),
        date: unknown(&r.date_utc, "a merged folder"),
        overrides: if r.overrides.is_empty() {
            "none".into()
        } else {
            r.overrides.join(" ")
        },
        cases: r.cases.join("; "),
    }
}

fn shift_rows(v: &[Shift]) -> Vec<ShiftRow> {
    v.iter()
        .map(|s| ShiftRow {
            statistic: match s.statistic.as_str() {
                "q05" => "5 % quantile".into(),
                "q50" => "median".into(),
                "q95" => "95 % quantile".into(),
                o => o.to_string(),
            },
            a: g(s.a),
            b: g(s.b),
            shift: signed(s.shift),
            interval: format!("{} to {}", g(s.lo), g(s.hi)),
            excludes_zero: s.lo > 0.0 || s.hi < 0.0,
        })
        .collect()
}

/// The pairing of a case in words.
pub fn pairing_text(c: &CaseComparison) -> String {
    if c.pairing.paired {
        format!(
            "Paired: {}. The per-sample differences are tested (Wilcoxon signed-rank) and resampled together; the Kolmogorov–Smirnov test ignores the pairing.",
            c.pairing.reason
        )
    } else {
        format!(
            "Not paired: {}. The runs are compared as two independent samples.",
            c.pairing.reason
        )
    }
}

fn case_view(c: &CaseComparison, cmp: &Comparison) -> CaseView {
    let unit = if cmp.response.ends_with("(mW)") {
        "mW"
    } else {
        ""
    };
    let median = |v: &[Shift], pick: fn(&Shift) -> f64| {
        v.iter()
            .find(|s| s.statistic == "q50")
            .map(pick)
            .unwrap_or(f64::NAN)
    };
    let la = format!("A: {}", cmp.a.dir);
    let lb = format!("B: {}", cmp.b.dir);
    let figure = overlay_figure(
        OverlayCurve {
            label: &la,
            x: &c.kde.0.x,
            y: &c.kde.0.y,
            median: median(&c.shifts, |s| s.a),
        },
        OverlayCurve {
            label: &lb,
            x: &c.kde.1.x,
            y: &c.kde.1.y,
            median: median(&c.shifts, |s| s.b),
        },
        &cmp.response,
    );
    let tests = c
        .tests()
        .into_iter()
        .map(|(what, t)| TestRow {
            what,
            test: t.test.clone(),
            statistic: g(t.statistic),
            p: p_text(t.p_value),
            method: t.method.clone(),
            significant: t.p_value < cmp.test_level,
        })
        .collect();
    let regimes = c
        .regimes
        .iter()
        .map(|r| RegimeRow {
            regime: r.regime.replace('_', " "),
            a: pct(r.a),
            b: pct(r.b),
            test: r
                .test
                .as_ref()
                .map(|t| format!("{}: p = {}", t.test, p_text(t.p_value)))
                .unwrap_or_else(|| "not tested".into()),
        })
        .collect();
    let peaks = |v: &[f64]| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.iter().map(|x| g(*x)).collect::<Vec<_>>().join(", ")
        }
    };
    let u = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    CaseView {
        name: c.case.clone(),
        figure,
        caption: format!(
            "Case {}: the smoothed probability density (KDE, each run's own bandwidth) of {} in run A ({} samples) and run B ({} samples), each run's median dashed.",
            c.case, cmp.response, c.samples.0, c.samples.1
        ),
        samples: format!(
            "{} successful samples in A ({} failed), {} in B ({} failed).",
            c.samples.0, c.failed.0, c.samples.1, c.failed.1
        ),
        pairing: pairing_text(c),
        tests,
        shifts: shift_rows(&c.shifts),
        paired_shifts: shift_rows(&c.paired_shifts),
        regimes,
        verdict: if c.verdict.0 == c.verdict.1 {
            format!("{} in both runs", c.verdict.0.words())
        } else {
            format!("{} in A, {} in B", c.verdict.0.words(), c.verdict.1.words())
        },
        peaks: format!(
            "{} peak{} in A (at {}{u}), {} in B (at {}{u})",
            c.modes.0,
            if c.modes.0 == 1 { "" } else { "s" },
            peaks(&c.peaks.0),
            c.modes.1,
            peaks(&c.peaks.1)
        ),
        ranking: format!(
            "by |Spearman ρ|: A {}; B {}",
            list_or_none(&c.ranking.0),
            list_or_none(&c.ranking.1)
        ),
    }
}

fn list_or_none(v: &[String]) -> String {
    if v.is_empty() {
        "none".into()
    } else {
        v.join(" > ")
    }
}

/// The rule of the gate in words.
pub fn rule_text(c: &Comparison) -> String {
    format!(
        "Level {} over {} test{} (Bonferroni: each test at {}); something moved when a test is significant at that level, a verdict changed, or an expectation's confident outcome changed (reproduced, not reproduced, known failure, unexpected pass; a change to or from fragile or not evaluated is listed, not counted). Peaks and the sensitivity ranking are reported, not counted; the 95 % intervals of the shifts are percentile-bootstrap intervals ({} resamples), descriptive.",
        g(c.level),
        c.tests,
        if c.tests == 1 { "" } else { "s" },
        g(c.test_level),
        crate::analysis::compare::SHIFT_RESAMPLES
    )
}

/// The headline: whether something moved.
pub fn headline(c: &Comparison) -> String {
    let n = c.changes.iter().filter(|x| x.counts).count();
    if c.moved {
        format!(
            "Something moved at level {}: {n} change{} (a significant test, a verdict or a confident expectation outcome; exit code 1).",
            g(c.level),
            if n == 1 { "" } else { "s" },
        )
    } else {
        format!(
            "Nothing moved at level {}: no test is significant, no verdict and no confident expectation outcome changed (exit code 0).",
            g(c.level)
        )
    }
}

fn diff_kind(k: ChangeKind) -> &'static str {
    match k {
        ChangeKind::Changed => "changed",
        ChangeKind::Added => "added in B",
        ChangeKind::Removed => "removed in B",
    }
}

/// The comparison page, as HTML (self-contained, inline SVG).
pub fn render_comparison(c: &Comparison) -> Result<String, ReportError> {
    let view = View {
        title: format!("Comparison of {} and {}", c.a.dir, c.b.dir),
        response: c.response.clone(),
        headline: headline(c),
        moved: c.moved,
        rule: rule_text(c),
        runs: vec![run_view(&c.a), run_view(&c.b)],
        diff: c
            .study_diff
            .iter()
            .map(|d| DiffRow {
                path: d.path.clone(),
                kind: diff_kind(d.kind).into(),
                old: d.old.clone().unwrap_or_else(|| "–".into()),
                new: d.new.clone().unwrap_or_else(|| "–".into()),
            })
            .collect(),
        diff_sentence: match c.study_diff.len() {
            0 => "The two studies as run are identical (every key, defaults included).".into(),
            1 => "One key of the studies as run differs:".into(),
            n => format!("{n} keys of the studies as run differ:"),
        },
        changes: c.changes.clone(),
        cases: c.cases.iter().map(|x| case_view(x, c)).collect(),
        only: only_text(c),
    };
    render_template(
        "comparison template",
        "compare.html",
        COMPARE_TEMPLATE,
        &view,
    )
}

fn only_text(c: &Comparison) -> String {
    let mut s = Vec::new();
    if !c.only_in_a.is_empty() {
        s.push(format!(
            "Only in A (not compared): {}.",
            c.only_in_a.join(", ")
        ));
    }
    if !c.only_in_b.is_empty() {
        s.push(format!(
            "Only in B (not compared): {}.",
            c.only_in_b.join(", ")
        ));
    }
    s.join(" ")
}

/// The text summary `compare` prints.
pub fn text_summary(c: &Comparison) -> String {
    let mut o = String::new();
    let unit = if c.response.ends_with("(mW)") {
        "mW"
    } else {
        ""
    };
    for r in [&c.a, &c.b] {
        o += &format!(
            "{}: {} (study `{}`, wearwork {}, commit {}, run {})\n",
            r.label,
            r.dir,
            r.study,
            r.version.as_deref().unwrap_or("?"),
            r.git_commit.as_deref().unwrap_or("not recorded"),
            r.date_utc.as_deref().unwrap_or("date not recorded")
        );
    }
    o += &diff_text(c);
    o += &format!(
        "level {} over {} tests (Bonferroni: each at {})\n",
        g(c.level),
        c.tests,
        g(c.test_level)
    );
    for k in &c.cases {
        o += &case_text(k, c.test_level, unit);
    }
    if !c.only_in_a.is_empty() || !c.only_in_b.is_empty() {
        o += &format!("{}\n", only_text(c));
    }
    o += &changes_text(&c.changes);
    o += &format!("{}\n", headline(c));
    o
}

/// The keys of the studies as run that differ, one line each.
fn diff_text(c: &Comparison) -> String {
    match c.study_diff.len() {
        0 => "study as run: identical\n".into(),
        n => {
            let mut o = format!(
                "study as run: {n} key{} differ{}\n",
                if n == 1 { "" } else { "s" },
                if n == 1 { "s" } else { "" }
            );
            for d in &c.study_diff {
                o += &format!(
                    "  {}: {} → {}\n",
                    d.path,
                    d.old.as_deref().unwrap_or("(absent)"),
                    d.new.as_deref().unwrap_or("(absent)")
                );
            }
            o
        }
    }
}

/// One case of the text summary: its samples and pairing, each test (significant at
/// `test_level` or not), the shifts and the verdicts.
fn case_text(k: &CaseComparison, test_level: f64, unit: &str) -> String {
    let mut o = format!(
        "case {}: {} and {} samples; {}\n",
        k.case,
        k.samples.0,
        k.samples.1,
        if k.pairing.paired {
            format!("paired ({})", k.pairing.reason)
        } else {
            format!("not paired ({})", k.pairing.reason)
        }
    );
    for (what, t) in k.tests() {
        o += &format!(
            "  {what}: {}{}\n",
            test_text(t),
            if t.p_value < test_level {
                " — significant"
            } else {
                ""
            }
        );
    }
    let shifts = if k.paired_shifts.is_empty() {
        &k.shifts
    } else {
        &k.paired_shifts
    };
    if !shifts.is_empty() {
        o += &format!(
            "  shifts B − A ({}): {}\n",
            if k.paired_shifts.is_empty() {
                "independent bootstrap"
            } else {
                "paired bootstrap"
            },
            shifts
                .iter()
                .map(|s| shift_text(s, unit))
                .collect::<Vec<_>>()
                .join("; ")
        );
    }
    o += &format!(
        "  verdict: {} → {}\n",
        k.verdict.0.words(),
        k.verdict.1.words()
    );
    o
}

/// What changed, one line each (those not counted marked so).
fn changes_text(changes: &[Changed]) -> String {
    if changes.is_empty() {
        return "changed: nothing\n".into();
    }
    let mut o = String::from("changed:\n");
    for x in changes {
        o += &format!(
            "  {}{}: {} → {} ({}){}\n",
            if x.case.is_empty() {
                String::new()
            } else {
                format!("{}: ", x.case)
            },
            x.what,
            x.a,
            x.b,
            x.evidence,
            if x.counts {
                ""
            } else {
                " [reported, not counted]"
            }
        );
    }
    o
}
