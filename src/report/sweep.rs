//! The sweeps' part of the report: per sweep a table of its grid points and, for two
//! swept variables, the verdict and median-W̄ maps.

use super::*;

/// The suitability map of one sweep, from the summaries of its grid points.
pub(super) fn sweep_view(
    loaded: &LoadedStudy,
    sw: &crate::study::planning::Sweep,
    points: &[(crate::study::planning::Point, crate::runner::CaseSummary)],
) -> SweepView {
    let st = &loaded.study;
    let vars: Vec<String> = sw.grid.iter().map(|(k, _)| k.clone()).collect();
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
            let mut cells: Vec<String> = p.at.iter().map(|(_, v)| g(*v)).collect();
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
    let mut head = vars.clone();
    head.extend(
        ["verdict", "modes", "max/min", "median W̄ (mW)", "samples"]
            .iter()
            .map(|s| s.to_string()),
    );
    let total: u64 = points.iter().map(|(_, c)| c.samples).sum();
    let per = points.first().map(|(_, c)| c.samples).unwrap_or(0);
    let text = format!(
        "Case `{}` run at every point of a grid over {} ({} points × {} samples = {} simulations, each {} s simulated). At each point the uncertain ranges are kept around the point's values; the verdict, number of peaks, extremes ratio and median W̄ of each point are below.",
        sw.case,
        vars.join(" × "),
        points.len(),
        per,
        total,
        g(st.time.t_end)
    );
    let axis = |v: &str| match v {
        "beta" => "β, centre (°)".to_string(),
        "f" => "f, centre (Hz)".to_string(),
        "mu" => "μ, centre".to_string(),
        "g" => "g, centre (m)".to_string(),
        "x" | "y" => format!("{v}, centre (m)"),
        "m1" | "m2" => format!("{v} (kg)"),
        other => other.to_string(),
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
        // where the study's own cases fall (their nominal values of the swept variables)
        let marks: Vec<figures::MapMark> = st.cases[..loaded.file_cases]
            .iter()
            .filter_map(|c| {
                let rc = loaded.case(&c.name, &[]).ok()?;
                Some(figures::MapMark {
                    label: c.name.clone(),
                    x: rc.value(&vars[0])?,
                    y: rc.value(&vars[1])?,
                })
            })
            .collect();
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
            };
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
                    &xs_sorted,
                    &ys_sorted,
                    &verdicts,
                    &axis(&vars[0]),
                    &axis(&vars[1]),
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
                    &xs_sorted,
                    &ys_sorted,
                    &grid_of(&median),
                    &axis(&vars[0]),
                    &axis(&vars[1]),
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
