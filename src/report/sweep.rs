//! The sweeps' part of the report: per sweep a table of its grid points and, for two
//! swept variables, the verdict and median-W̄ maps.

use super::*;
use crate::analysis::verdict::Verdict;
use crate::runner::CaseSummary;
use crate::study::planning::{Point, Sweep};

/// The swept variables of a sweep with their display units (store::units: a length in
/// mm), and what a value looks like in words.
struct Axes {
    vars: Vec<String>,
    columns: Vec<units::InputColumn>,
}

impl Axes {
    fn of(st: &crate::study::Study, sw: &Sweep, analytic: bool) -> Axes {
        let vars: Vec<String> = sw.grid.iter().map(|(k, _)| k.clone()).collect();
        // an axis named by the case's own short name: the unit of the path it stands for
        let base = st.cases.iter().find(|c| c.name == sw.case);
        let columns = vars
            .iter()
            .map(|v| match base {
                Some(c) => units::input_column(v, &c.path_of(v), analytic),
                None => units::variable_column(v, analytic),
            })
            .collect();
        Axes { vars, columns }
    }

    /// Axis k's unit as shown (none for a dimensionless or unconverted one).
    fn shown_unit(&self, k: usize) -> Option<&'static str> {
        Some(self.columns[k].unit).filter(|u| *u != "1" && *u != units::AS_DECLARED)
    }

    /// The study's (SI) value `si` of axis k in its display unit.
    fn display(&self, k: usize, si: f64) -> f64 {
        self.columns[k].display(si)
    }

    /// A value with its unit, in words (`f = 18.3 Hz`).
    fn with_unit(&self, k: usize, si: f64) -> String {
        let (v, x) = (&self.vars[k], g(self.display(k, si)));
        match self.shown_unit(k) {
            Some("°") => format!("{v} = {x}°"),
            Some(u) => format!("{v} = {x} {u}"),
            None => format!("{v} = {x}"),
        }
    }

    /// Axis k's name with its unit, `name` as given (`beta (°)`, `g (mm)`).
    fn labelled(&self, k: usize, name: &str) -> String {
        match self.shown_unit(k) {
            Some(u) => format!("{name} ({u})"),
            None if self.columns[k].unit == units::AS_DECLARED => format!("{name} (as declared)"),
            None => name.to_string(),
        }
    }
}

/// A grid point's verdict as its cell and CSS class write it (`not run` without one).
fn verdict_name(cs: &CaseSummary) -> String {
    cs.verdict().map_or("not run", Verdict::as_str).to_string()
}

/// A grid point's median W̄ (NaN without one).
fn median(cs: &CaseSummary) -> f64 {
    cs.wbar_mw.as_ref().map(|w| w.median).unwrap_or(f64::NAN)
}

/// The suitability map of one sweep, from the summaries of its grid points.
pub(super) fn sweep_view(
    loaded: &crate::study::ValidStudy,
    sw: &Sweep,
    points: &[(Point, CaseSummary)],
) -> SweepView {
    let st = &loaded.study;
    let ax = Axes::of(st, sw, !ModelKind::of(&st.model).is_wear_rate());
    let total: u64 = points.iter().map(|(_, c)| c.samples).sum();
    let per = points.first().map(|(_, c)| c.samples).unwrap_or(0);
    let text = format!(
        "Case `{}` run at every point of a grid over {} ({} points × {} samples = {} simulations, each {} s simulated). At each point the uncertain ranges are kept around the point's values; the verdict, number of peaks of the pdf, extremes ratio and median W̄ of each point are below.",
        sw.case,
        ax.vars.join(" × "),
        points.len(),
        per,
        total,
        g(st.time.t_end)
    );
    // grid order (points carry it): beta_f-2 before beta_f-10
    let mut head: Vec<String> = (0..ax.vars.len())
        .map(|k| ax.labelled(k, &ax.vars[k]))
        .collect();
    head.extend(
        ["verdict", "peaks", "max/min", "median W̄ (mW)", "samples"]
            .iter()
            .map(|s| s.to_string()),
    );
    SweepView {
        name: sw.name.clone(),
        case: sw.case.clone(),
        text,
        maps: if ax.vars.len() == 2 {
            sweep_maps(loaded, sw, points, &ax)
        } else {
            Vec::new()
        },
        head,
        rows: sweep_rows(points, &ax),
    }
}

/// One table row per grid point: its values, verdict, peaks, max/min, median W̄ and
/// samples.
fn sweep_rows(points: &[(Point, CaseSummary)], ax: &Axes) -> Vec<SweepRow> {
    points
        .iter()
        .map(|(p, cs)| {
            let stats = cs.stats.as_ref();
            let mut cells: Vec<String> =
                p.at.iter()
                    .enumerate()
                    .map(|(k, (_, v))| g(ax.display(k, *v)))
                    .collect();
            cells.push(verdict_name(cs));
            cells.push(g(stats.map_or(f64::NAN, |s| s.modes as f64)));
            cells.push(g(stats.map_or(f64::NAN, |s| s.extremes_ratio)));
            cells.push(g(median(cs)));
            cells.push(format!("{}", cs.done));
            SweepRow {
                case: p.case.clone(),
                link: format!("{}/samples.csv", p.case),
                cells,
                suitable: cs.verdict() == Some(Verdict::Suitable),
                verdict: verdict_name(cs),
            }
        })
        .collect()
}

/// The study's own cases on a two-variable map (their nominal values of the swept
/// variables): the marks of those inside the grid's span (`xs`, `ys`: its sorted values),
/// and the others with where they are, in words.
fn ringed_cases(
    loaded: &crate::study::ValidStudy,
    ax: &Axes,
    xs: &[f64],
    ys: &[f64],
) -> (Vec<figures::MapMark>, Vec<(String, String)>) {
    let span = |v: &[f64], x: f64| {
        if v.is_empty() {
            return false;
        }
        let (lo, hi) = (v[0], v[v.len() - 1]);
        let tol = 1e-9 * (hi - lo).abs().max(lo.abs()).max(hi.abs());
        x >= lo - tol && x <= hi + tol
    };
    let mut marks: Vec<figures::MapMark> = Vec::new();
    let mut outside: Vec<(String, String)> = Vec::new();
    for c in &loaded.study.cases[..loaded.file_cases] {
        let Some(rc) = loaded.resolved(&c.name) else {
            continue;
        };
        let (Some(x), Some(y)) = (rc.value(&ax.vars[0]), rc.value(&ax.vars[1])) else {
            continue;
        };
        let (in_x, in_y) = (span(xs, x), span(ys, y));
        if in_x && in_y {
            marks.push(figures::MapMark {
                label: c.name.clone(),
                x: ax.display(0, x),
                y: ax.display(1, y),
            });
        } else {
            let mut off = Vec::new();
            if !in_x {
                off.push(ax.with_unit(0, x));
            }
            if !in_y {
                off.push(ax.with_unit(1, y));
            }
            outside.push((c.name.clone(), off.join(", ")));
        }
    }
    (marks, outside)
}

/// The caption's words on the ringed cases and those outside the grid.
fn ringed_words(marks: &[figures::MapMark], outside: &[(String, String)]) -> String {
    let ringed = match marks.len() {
        0 => String::new(),
        1 => format!(
            "; the study’s case {} is ringed where its nominal settings fall",
            marks[0].label
        ),
        _ => format!(
            "; the study’s cases {} are ringed where their nominal settings fall",
            and_list(&marks.iter().map(|m| m.label.clone()).collect::<Vec<_>>())
        ),
    };
    ringed
        + &match outside {
            [] => String::new(),
            [(name, at)] => format!("; {name} lies outside the grid ({at}) and is not ringed"),
            many => format!(
                "; {} lie outside the grid and are not ringed",
                and_list(
                    &many
                        .iter()
                        .map(|(name, at)| format!("{name} ({at})"))
                        .collect::<Vec<_>>()
                )
            ),
        }
}

/// The verdict map and the median-W̄ map of a sweep over two variables (none unless both
/// axes' values increase once sorted).
fn sweep_maps(
    loaded: &crate::study::ValidStudy,
    sw: &Sweep,
    points: &[(Point, CaseSummary)],
    ax: &Axes,
) -> Vec<Figure> {
    let vars = &ax.vars;
    let sorted = |k: usize| {
        let mut v: Vec<f64> = sw.grid.0[k].1.clone();
        v.sort_by(f64::total_cmp);
        v
    };
    let (xs, ys) = (sorted(0), sorted(1));
    let increasing = |v: &[f64]| v.windows(2).all(|w| w[0] < w[1]);
    if !(increasing(&xs) && increasing(&ys)) {
        return Vec::new();
    }
    let at = |xi: f64, yi: f64| {
        points
            .iter()
            .find(|(p, _)| p.at[0].1 == xi && p.at[1].1 == yi)
            .map(|(_, c)| c)
    };
    let grid_of = |f: &dyn Fn(&CaseSummary) -> f64| -> Vec<Vec<f64>> {
        ys.iter()
            .map(|y| {
                xs.iter()
                    .map(|x| at(*x, *y).map(f).unwrap_or(f64::NAN))
                    .collect()
            })
            .collect()
    };
    // where the study's own cases fall: ringed when inside the grid's span; one outside
    // it is named in the caption
    let (marks, outside) = ringed_cases(loaded, ax, &xs, &ys);
    let ringed = ringed_words(&marks, &outside);
    // a variable the sweep's case draws is swept by the centre of its range
    let drawn: Vec<String> = loaded
        .resolved(&sw.case)
        .map(|rc| rc.vars.iter().map(|v| v.name.clone()).collect())
        .unwrap_or_default();
    let axis = |k: usize| {
        let v = vars[k].as_str();
        let symbol = match v {
            "beta" => "β",
            "mu" => "μ",
            other => other,
        };
        let centre = if drawn.iter().any(|d| d == v) {
            ", centre"
        } else {
            ""
        };
        ax.labelled(k, &format!("{symbol}{centre}"))
    };
    // the figures in display units (the grid's values are the study's, SI)
    let xs_shown: Vec<f64> = xs.iter().map(|x| ax.display(0, *x)).collect();
    let ys_shown: Vec<f64> = ys.iter().map(|y| ax.display(1, *y)).collect();
    let verdicts: Vec<Vec<String>> = ys
        .iter()
        .map(|y| {
            xs.iter()
                .map(|x| at(*x, *y).map(verdict_name).unwrap_or_default())
                .collect()
        })
        .collect();
    let shown: Vec<String> = Verdict::ALL
        .iter()
        .filter(|v| verdicts.iter().flatten().any(|x| x == v.as_str()))
        .map(|v| v.words().to_string())
        .collect();
    let blank = verdicts
        .iter()
        .flatten()
        .any(|v| Verdict::parse(v).is_none());
    vec![
        Figure {
            title: format!(
                "Verdict of each grid point over {} and {}, one colour per verdict ({}{}){ringed}",
                vars[0],
                vars[1],
                and_list(&shown),
                if blank { "; blank: not run" } else { "" }
            ),
            svg: figures::verdict_map_figure(
                &xs_shown,
                &ys_shown,
                &verdicts,
                &axis(0),
                &axis(1),
                "",
                &marks,
            ),
        },
        Figure {
            title: format!(
                "Median W̄ of each grid point over {} and {}{ringed}",
                vars[0], vars[1]
            ),
            svg: figures::map_figure_marked(
                &xs_shown,
                &ys_shown,
                &grid_of(&median),
                &axis(0),
                &axis(1),
                "median W̄ (mW)",
                "",
                &marks,
                None,
            ),
        },
    ]
}
