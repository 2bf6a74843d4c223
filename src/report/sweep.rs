//! The sweeps' part of the report: per sweep a table of its grid points and, for two
//! swept variables, the verdict and median-W̄ maps.

use super::*;

/// The suitability map of one sweep, from the summaries of its grid points.
pub(super) fn sweep_view(
    loaded: &crate::study::ValidStudy,
    sw: &crate::study::planning::Sweep,
    points: &[(crate::study::planning::Point, crate::runner::CaseSummary)],
) -> SweepView {
    let st = &loaded.study;
    let vars: Vec<String> = sw.grid.iter().map(|(k, _)| k.clone()).collect();
    let analytic = !ModelKind::of(&st.model).is_wear_rate();
    // each swept variable in its display unit (store::units): a length in mm
    let columns: Vec<units::InputColumn> = vars
        .iter()
        .map(|v| units::variable_column(v, analytic))
        .collect();
    let shown_unit =
        |k: usize| Some(columns[k].unit).filter(|u| *u != "1" && *u != units::AS_DECLARED);
    let display = |k: usize, si: f64| columns[k].display(si);
    // a value with its unit, in words (`f = 18.3 Hz`)
    let with_unit = |k: usize, si: f64| match shown_unit(k) {
        Some("°") => format!("{} = {}°", vars[k], g(display(k, si))),
        Some(u) => format!("{} = {} {u}", vars[k], g(display(k, si))),
        None => format!("{} = {}", vars[k], g(display(k, si))),
    };
    let num = |cs: &crate::runner::CaseSummary, k: &str| {
        cs.analysis
            .get(k)
            .and_then(|v| v.as_f64())
            .unwrap_or(f64::NAN)
    };
    let verdict = |cs: &crate::runner::CaseSummary| {
        cs.analysis
            .get("verdict")
            .and_then(|v| v.as_str())
            .unwrap_or("not run")
            .to_string()
    };
    let median =
        |cs: &crate::runner::CaseSummary| cs.wbar_mw.as_ref().map(|w| w.median).unwrap_or(f64::NAN);
    let rows: Vec<SweepRow> = points
        .iter()
        .map(|(p, cs)| {
            let mut cells: Vec<String> =
                p.at.iter()
                    .enumerate()
                    .map(|(k, (_, v))| g(display(k, *v)))
                    .collect();
            cells.push(verdict(cs));
            cells.push(g(num(cs, "modes")));
            cells.push(g(num(cs, "extremes_ratio")));
            cells.push(g(median(cs)));
            cells.push(format!("{}", cs.done));
            SweepRow {
                case: p.case.clone(),
                link: format!("{}/samples.csv", p.case),
                cells,
                suitable: verdict(cs) == "suitable",
                verdict: verdict(cs),
            }
        })
        .collect();
    // grid order (points carry it): beta_f-2 before beta_f-10
    let mut head: Vec<String> = (0..vars.len())
        .map(|k| match shown_unit(k) {
            Some(u) => format!("{} ({u})", vars[k]),
            None if columns[k].unit == units::AS_DECLARED => {
                format!("{} (as declared)", vars[k])
            }
            None => vars[k].clone(),
        })
        .collect();
    head.extend(
        ["verdict", "peaks", "max/min", "median W̄ (mW)", "samples"]
            .iter()
            .map(|s| s.to_string()),
    );
    let total: u64 = points.iter().map(|(_, c)| c.samples).sum();
    let per = points.first().map(|(_, c)| c.samples).unwrap_or(0);
    let text = format!(
        "Case `{}` run at every point of a grid over {} ({} points × {} samples = {} simulations, each {} s simulated). At each point the uncertain ranges are kept around the point's values; the verdict, number of peaks of the pdf, extremes ratio and median W̄ of each point are below.",
        sw.case,
        vars.join(" × "),
        points.len(),
        per,
        total,
        g(st.time.t_end)
    );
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
        match shown_unit(k) {
            Some(u) => format!("{symbol}{centre} ({u})"),
            None if columns[k].unit == units::AS_DECLARED => {
                format!("{symbol}{centre} (as declared)")
            }
            None => format!("{symbol}{centre}"),
        }
    };
    let mut maps = Vec::new();
    if vars.len() == 2 {
        let xs: Vec<f64> = sw.grid.0[0].1.clone();
        let ys: Vec<f64> = sw.grid.0[1].1.clone();
        let mut xs_sorted = xs.clone();
        xs_sorted.sort_by(f64::total_cmp);
        let mut ys_sorted = ys.clone();
        ys_sorted.sort_by(f64::total_cmp);
        let at = |xi: f64, yi: f64| {
            points
                .iter()
                .find(|(p, _)| p.at[0].1 == xi && p.at[1].1 == yi)
                .map(|(_, c)| c)
        };
        let grid_of = |f: &dyn Fn(&crate::runner::CaseSummary) -> f64| -> Vec<Vec<f64>> {
            ys_sorted
                .iter()
                .map(|y| {
                    xs_sorted
                        .iter()
                        .map(|x| at(*x, *y).map(f).unwrap_or(f64::NAN))
                        .collect()
                })
                .collect()
        };
        // where the study's own cases fall (their nominal values of the swept variables):
        // ringed when inside the grid's span; one outside it is named in the caption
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
        for c in &st.cases[..loaded.file_cases] {
            let Some(rc) = loaded.resolved(&c.name) else {
                continue;
            };
            let (Some(x), Some(y)) = (rc.value(&vars[0]), rc.value(&vars[1])) else {
                continue;
            };
            let (in_x, in_y) = (span(&xs_sorted, x), span(&ys_sorted, y));
            if in_x && in_y {
                marks.push(figures::MapMark {
                    label: c.name.clone(),
                    x: display(0, x),
                    y: display(1, y),
                });
            } else {
                let mut off = Vec::new();
                if !in_x {
                    off.push(with_unit(0, x));
                }
                if !in_y {
                    off.push(with_unit(1, y));
                }
                outside.push((c.name.clone(), off.join(", ")));
            }
        }
        let increasing = |v: &[f64]| v.windows(2).all(|w| w[0] < w[1]);
        if increasing(&xs_sorted) && increasing(&ys_sorted) {
            // the caption names the cases ringed on the maps, when there are any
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
            } + &match outside.as_slice() {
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
            };
            // the figures in display units (the grid's values are the study's, SI)
            let xs_shown: Vec<f64> = xs_sorted.iter().map(|x| display(0, *x)).collect();
            let ys_shown: Vec<f64> = ys_sorted.iter().map(|y| display(1, *y)).collect();
            let verdicts: Vec<Vec<String>> = ys_sorted
                .iter()
                .map(|y| {
                    xs_sorted
                        .iter()
                        .map(|x| at(*x, *y).map(verdict).unwrap_or_default())
                        .collect()
                })
                .collect();
            let shown: Vec<String> = [
                analysis::verdict::SUITABLE,
                analysis::verdict::UNSUITABLE,
                analysis::verdict::INCONCLUSIVE,
                analysis::verdict::NO_VERDICT,
            ]
            .iter()
            .filter(|v| verdicts.iter().flatten().any(|x| x == *v))
            .map(|v| analysis::verdict::verdict_words(v))
            .collect();
            let blank = verdicts.iter().flatten().any(|v| {
                ![
                    analysis::verdict::SUITABLE,
                    analysis::verdict::UNSUITABLE,
                    analysis::verdict::INCONCLUSIVE,
                    analysis::verdict::NO_VERDICT,
                ]
                .contains(&v.as_str())
            });
            maps.push(Figure {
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
            });
            maps.push(Figure {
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
            });
        }
    }
    SweepView {
        name: sw.name.clone(),
        case: sw.case.clone(),
        text,
        maps,
        head,
        rows,
    }
}
