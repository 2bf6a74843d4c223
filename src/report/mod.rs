//! The HTML report: one self-contained file (inline SVG figures, no JavaScript, no
//! network), rendered from what a run found ([`RunResult`]): [`render`] is a pure
//! function of that result — it reads no file, runs no analysis and simulates nothing.
//! `wearwork report DIR` loads the result of a saved folder
//! ([`crate::runner::open`]) and calls the same function.
//!
//! Pieces: [`figures`] (plotters SVG → String), [`markdown`] (narrative text, no raw HTML),
//! [`provenance`], and minijinja templates (`templates/`, embedded in the binary; a study
//! may name its own folder with `report.templates`, copied into the run folder at run time
//! and carried in the result).

pub mod figures;
pub mod markdown;
pub mod provenance;

use crate::analysis::{self, CaseAnalysis};
use crate::runner::store::{CaseSummary, ModelKind};
use crate::runner::{CaseResult, RunResult, Trace};
use crate::sampling::Distribution;
use crate::study::schema::Basis;
use crate::study::{self, LoadedStudy, ResolvedCase};
use serde::Serialize;

/// Why a report could not be rendered.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A template (the report's, the study's own, or the calibration page's) does not
    /// compile or render; the message names which.
    #[error("{0}")]
    Template(String),
}

/// The embedded template.
pub const REPORT_TEMPLATE: &str = include_str!("../../templates/report.html");

#[derive(Serialize)]
struct ModeRow {
    n: usize,
    f: String,
    m: String,
    k: String,
    xi: String,
    phi_c: String,
    phi_d: String,
    /// The study's reference table, same row (empty: none, or the table is shorter).
    ref_f: String,
    ref_m: String,
    ref_k: String,
    ref_xi: String,
}

#[derive(Serialize)]
struct Param {
    group: String,
    name: String,
    value: String,
}

#[derive(Serialize)]
struct VarRow {
    variable: String,
    unit: String,
    values: Vec<String>,
}

#[derive(Serialize)]
struct Motion {
    label: String,
    role: String,
    index: u64,
    wbar: String,
    regime: String,
    inputs: String,
    orbit_svg: String,
    force_svg: String,
    note: String,
}

#[derive(Serialize)]
struct SensRow {
    variable: String,
    spearman: String,
    spearman_ci: String,
    prcc: String,
    s1: String,
    st: String,
}

#[derive(Serialize)]
struct Figure {
    title: String,
    svg: String,
}

#[derive(Serialize)]
struct CaseView {
    name: String,
    description_html: String,
    verdict: String,
    /// The serialised verdict (CSS class of the badge).
    verdict_class: String,
    suitable: bool,
    reasons: Vec<(String, bool)>,
    summary_line: String,
    samples: u64,
    failed: u64,
    design: String,
    seed: u64,
    stats: Vec<(String, String)>,
    regimes: Vec<(String, String)>,
    pdf_svg: String,
    scatter: Vec<Figure>,
    motions: Vec<Motion>,
    sensitivity: Vec<SensRow>,
    sensitivity_svg: String,
    convergence_svg: String,
    convergence: Vec<Vec<String>>,
    samples_link: String,
    unit: String,
    /// The measured test against the prediction, in words (empty: none given).
    measured_text: String,
    /// The wear forecast (None: the study gives no wear coefficient).
    wear: Option<WearView>,
}

#[derive(Serialize)]
struct WearView {
    text: String,
    rows: Vec<(String, String)>,
    svg: String,
}

#[derive(Serialize)]
struct Prov {
    study_text: String,
    study_file: String,
    sha256: String,
    build: provenance::Build,
    threads: String,
    wall_time: String,
    date: String,
    overrides: String,
    /// How the samples were made when that is more than one invocation: the invocations
    /// of a resumed run, or the shards of a merged one (empty otherwise).
    history: String,
}

/// The run history line of the provenance table (empty for one uninterrupted run).
fn history(p: Option<&crate::runner::store::Provenance>) -> String {
    let Some(p) = p else {
        return String::new();
    };
    let one = |i: &crate::runner::store::Invocation| {
        format!(
            "{} ({} thread{}, {:.1} s, {} samples computed)",
            i.date_utc,
            i.threads,
            if i.threads == 1 { "" } else { "s" },
            i.wall_time_s,
            i.samples_computed
        )
    };
    if !p.shards.is_empty() {
        let parts: Vec<String> = p
            .shards
            .iter()
            .map(|s| {
                let runs: Vec<String> = s.invocations.iter().map(one).collect();
                if runs.is_empty() {
                    format!("{}: no provenance", s.dir)
                } else {
                    format!("{}: {}", s.dir, runs.join(", then "))
                }
            })
            .collect();
        return format!(
            "merged from {} shards — {}",
            p.shards.len(),
            parts.join("; ")
        );
    }
    let all = p.all_invocations();
    if let [only] = all.as_slice() {
        return if only.resumed {
            format!(
                "resumed: {}; the other samples were saved by an earlier invocation that was interrupted (its wall time is not known)",
                one(only)
            )
        } else {
            String::new()
        };
    }
    if all.is_empty() {
        return String::new();
    }
    let total: f64 = all.iter().map(|i| i.wall_time_s).sum();
    format!(
        "{} invocations (interrupted and resumed), {:.1} s of wall time in all — {}",
        all.len(),
        total,
        all.iter().map(one).collect::<Vec<_>>().join("; ")
    )
}

#[derive(Serialize)]
struct DesignComparison {
    title: String,
    cases: String,
    svg: String,
}

#[derive(Serialize)]
struct Context {
    title: String,
    name: String,
    description_html: String,
    date: String,
    rig: bool,
    basis_source: String,
    normalisation: String,
    modal_table: Vec<ModeRow>,
    /// The name of the reference's modal table beside the basis (empty: none).
    ref_table: String,
    /// The sentence introducing the reference table (empty: none).
    ref_table_text: String,
    /// Section titles and figure captions: the study's reference cited, or neutral.
    captions: Captions,
    fixed: Vec<Param>,
    case_names: Vec<String>,
    random_table: Vec<VarRow>,
    assumptions: Vec<(String, String, String)>,
    cases: Vec<CaseView>,
    /// Cases that differ only in their sampling design, their convergence side by side.
    designs: Vec<DesignComparison>,
    /// The study's expectations against this run (None: the study has none).
    scorecard: Option<ScoreView>,
    /// Suitability maps, one per sweep.
    sweeps: Vec<SweepView>,
    provenance: Prov,
}

/// The titles and captions of the report that may cite the study's reference: each the
/// neutral text, with "(as in Fig. N of SOURCE)" only when the study declares that figure.
#[derive(Serialize)]
struct Captions {
    random_title: String,
    assumptions_title: String,
    pdf: String,
    measured: String,
    scatter: String,
    orbits: String,
    forces: String,
    convergence: String,
}

impl Captions {
    fn of(reference: Option<&crate::study::schema::Reference>, rig: bool) -> Captions {
        let cite = |label: Option<&String>| match (reference, label) {
            (Some(r), Some(l)) => format!(" (as in {l} of {})", r.source),
            _ => String::new(),
        };
        let figs = reference.map(|r| &r.figures);
        let fig = |f: fn(&crate::study::schema::ReferenceFigures) -> &Option<String>| {
            cite(figs.and_then(|x| f(x).as_ref()))
        };
        Captions {
            random_title: match reference.and_then(|r| r.variables_table.as_ref().map(|t| (r, t))) {
                Some((r, t)) => format!("Random variables (in the layout of {t} of {})", r.source),
                None => "Random variables".into(),
            },
            assumptions_title: match reference {
                Some(r) => format!("Assumptions not settled by {}", r.source),
                None => "Assumptions".into(),
            },
            pdf: format!(
                "Histogram and kernel density estimate of {}{}, each sample as a tick on the axis",
                if rig { "W̄" } else { "the response y" },
                fig(|f| &f.pdf)
            ),
            measured: format!("; “test” is the measured result{}", fig(|f| &f.measured)),
            scatter: if rig {
                format!(
                    ", one point per sample, coloured by type of motion{}",
                    fig(|f| &f.scatter)
                )
            } else {
                format!(", one point per sample{}", fig(|f| &f.scatter))
            },
            orbits: format!(
                "Tube orbit at the support, inside the clearance circle{}",
                fig(|f| &f.orbits)
            ),
            forces: format!(
                "Normal contact force over the last four drive cycles{}",
                fig(|f| &f.forces)
            ),
            convergence: format!(
                "Statistics of the first n samples with 90 % bootstrap bands{}{}",
                fig(|f| &f.convergence),
                match reference.and_then(|r| r.sample_count.as_ref().map(|t| (r, t))) {
                    Some((r, t)) => format!(" ({}: {t})", r.source),
                    None => String::new(),
                }
            ),
        }
    }
}

#[derive(Serialize)]
struct SweepView {
    name: String,
    case: String,
    text: String,
    maps: Vec<Figure>,
    head: Vec<String>,
    rows: Vec<SweepRow>,
}

#[derive(Serialize)]
struct SweepRow {
    case: String,
    link: String,
    cells: Vec<String>,
    suitable: bool,
    verdict: String,
}

/// The suitability map of one sweep, from the summaries of its grid points.
fn sweep_view(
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
            maps.push(Figure {
                title: format!(
                    "Verdict over {} and {}: 1 = suitable, 0 = unsuitable",
                    vars[0], vars[1]
                ),
                svg: figures::map_figure_marked(
                    &xs_sorted,
                    &ys_sorted,
                    &grid_of(&|c| {
                        if verdict(c) == "suitable" {
                            1.0
                        } else if verdict(c) == "unsuitable" {
                            0.0
                        } else {
                            f64::NAN
                        }
                    }),
                    &axis(&vars[0]),
                    &axis(&vars[1]),
                    "suitable (1) / unsuitable (0)",
                    "",
                    &marks,
                    Some((0.0, 1.0)),
                ),
            });
            maps.push(Figure {
                title: format!("Median W̄ over {} and {}", vars[0], vars[1]),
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

#[derive(Serialize)]
struct ScoreView {
    summary: String,
    gate: bool,
    rows: Vec<ScoreRow>,
}

#[derive(Serialize)]
struct ScoreRow {
    id: String,
    case: String,
    published: String,
    source: String,
    measure: String,
    reproduced: String,
    detail: String,
    band: String,
    /// css class: pass, fail, known, unexpected, none
    class: String,
    label: String,
    known_failure: String,
}

fn score_view(sc: &crate::analysis::expect::Scorecard) -> ScoreView {
    use crate::analysis::expect::Status;
    ScoreView {
        summary: sc.summary_line(),
        gate: sc.gate,
        rows: sc
            .outcomes
            .iter()
            .map(|o| ScoreRow {
                id: o.id.clone(),
                case: o.case.clone(),
                published: o.published.clone(),
                source: o.source.clone(),
                measure: o.measure.clone(),
                reproduced: o.reproduced.clone(),
                detail: o.detail.clone(),
                band: o.band.clone(),
                class: match o.status {
                    Status::Pass => "pass",
                    Status::Fail => "fail",
                    Status::KnownFailure => "known",
                    Status::UnexpectedPass => "unexpected",
                    Status::NotEvaluated => "none",
                }
                .into(),
                label: o.status.label().into(),
                known_failure: o.known_failure.clone().unwrap_or_default(),
            })
            .collect(),
    }
}

fn g(x: f64) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{x:.3e}")
    } else if a >= 100.0 {
        format!("{x:.1}")
    } else {
        format!("{x:.4}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    }
}

/// The report of a run, as HTML: a pure function of the result.
pub fn render(r: &RunResult) -> Result<String, ReportError> {
    let template = r.template.as_deref().unwrap_or(REPORT_TEMPLATE);
    render_template("report template", "report.html", template, &context(r))
}

/// Render a minijinja template with the setup every page of wearwork uses: undefined
/// values are errors (a misspelt field never renders as empty text), and every value is
/// HTML-escaped. `what` names the template in an error ("report template: …"), `name` is
/// its file name (in minijinja's messages).
pub fn render_template(
    what: &str,
    name: &str,
    template: &str,
    ctx: &impl Serialize,
) -> Result<String, ReportError> {
    let mut env = minijinja::Environment::new();
    env.set_undefined_behavior(minijinja::UndefinedBehavior::Strict);
    env.set_auto_escape_callback(|_| minijinja::AutoEscape::Html);
    let fail = |e: minijinja::Error| ReportError::Template(format!("{what}: {e}"));
    env.add_template_owned(name.to_string(), template.to_string())
        .map_err(fail)?;
    let tpl = env.get_template(name).map_err(fail)?;
    tpl.render(minijinja::Value::from(minijinja::value::Serde(ctx)))
        .map_err(|e| ReportError::Template(format!("{what}: {e:#}")))
}

fn context(r: &RunResult) -> Context {
    let loaded = &r.study;
    let summary = &r.summary;
    let st = &loaded.study;
    let rig = ModelKind::of(&st.model).is_wear_rate();
    let mut cases = Vec::new();
    let mut resolved: Vec<&ResolvedCase> = Vec::new();
    // (signature, case, design, convergence)
    let mut by_signature: Vec<Signed> = Vec::new();
    let mut sweep_points: Vec<(crate::study::planning::Point, CaseSummary)> = Vec::new();
    for cs in &summary.cases {
        if let Some(p) = crate::study::planning::point_of(st, &cs.name) {
            sweep_points.push((p, cs.clone()));
            continue;
        }
        let Some(cr) = r.cases.iter().find(|c| c.id.case == cs.name) else {
            continue;
        };
        let a = &cr.analysed.analysis;
        cases.push(case_view(cr, cs, rig));
        by_signature.push((
            design_signature(loaded, &cr.rc),
            cr.rc.name.clone(),
            cr.id.design.as_str().to_string(),
            a.convergence.clone(),
        ));
        resolved.push(&cr.rc);
    }
    // the study tables (from the first case's resolved study, per-case values beside)
    let reference = st.reference.as_ref();
    let ref_table = reference.and_then(|r| r.modal_table.as_ref().map(|t| (r, t)));
    let (basis_source, modal_table, normalisation) = if let Some(basis) = r.basis.as_ref() {
        let src = match &st.rig.basis {
            Basis::Tabulated(_) => "tabulated modes",
            Basis::Beam(_) => "beam finite elements",
            Basis::Hybrid(_) => "hybrid: beam shapes with measured frequencies, masses and damping",
        };
        let published: &[crate::study::schema::ReferenceMode] =
            ref_table.map(|(_, t)| t.modes.as_slice()).unwrap_or(&[]);
        let rows = (0..basis.modes.len().max(published.len()))
            .map(|i| {
                let m = basis.modes.get(i);
                let p = published.get(i);
                let own = |f: &dyn Fn(&crate::rig::Mode) -> String| {
                    m.map(f).unwrap_or_else(|| "–".into())
                };
                ModeRow {
                    n: i + 1,
                    f: own(&|m| g(m.f_hz)),
                    m: own(&|m| g(m.m_kg)),
                    k: own(&|m| format!("{:.3e}", m.k_n_per_m)),
                    xi: own(&|m| format!("{:.2}", 100.0 * m.xi)),
                    phi_c: own(&|m| g(m.phi_contact)),
                    phi_d: own(&|m| g(m.phi_drive)),
                    ref_f: p.map(|p| g(p.f_hz)).unwrap_or_default(),
                    ref_m: p.map(|p| g(p.m_kg)).unwrap_or_default(),
                    ref_k: p
                        .map(|p| {
                            p.k_n_per_m
                                .map(|k| format!("{k:.3e}"))
                                .unwrap_or_else(|| "–".into())
                        })
                        .unwrap_or_default(),
                    ref_xi: p
                        .map(|p| format!("{:.2}", 100.0 * p.xi))
                        .unwrap_or_default(),
                }
            })
            .collect();
        (
            src.to_string(),
            rows,
            format!("{:?}", st.rig.normalisation).to_lowercase(),
        )
    } else {
        (String::new(), Vec::new(), String::new())
    };
    let (ref_table_name, ref_table_text) = match ref_table {
        Some((r, t)) if !modal_table.is_empty() => (
            t.name.clone(),
            format!(
                "Beside it, {} of {}{}.",
                t.name,
                r.source,
                if t.caption.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", t.caption)
                }
            ),
        ),
        _ => (String::new(), String::new()),
    };
    let fixed = if rig {
        let f = &st.friction;
        let p = |group: &str, name: &str, value: String| Param {
            group: group.into(),
            name: name.into(),
            value,
        };
        let params = resolved.first().map(|rc| rc.nominal_params());
        let mut v = vec![
            p(
                "support",
                "impact stiffness K_c",
                format!("{} N/m", g(st.support.kc)),
            ),
            p(
                "support",
                "contact damping C_c",
                format!("{} N·s/m", g(st.support.cc)),
            ),
            p("friction", "law", f.model.as_str().to_string()),
            p(
                "friction",
                "μ_s / μ_d",
                if f.mu_static.is_some() {
                    "set separately".into()
                } else {
                    "equal (μ_s = μ_d = μ)".into()
                },
            ),
        ];
        if let Some(pp) = &params {
            v.push(p(
                "friction",
                "stick stiffness K_t",
                format!("{} N/m", g(pp.friction.k_t)),
            ));
            v.push(p(
                "friction",
                "stick damping C_t",
                format!("{} N·s/m", g(pp.friction.c_t)),
            ));
        }
        v.extend([
            p(
                "friction",
                "stick speed threshold",
                format!("{} m/s", g(f.v_stick)),
            ),
            p(
                "drive",
                "gyration radius r",
                format!("{} mm", g(st.drive.r * 1e3)),
            ),
            p("drive", "correction factor α", g(st.drive.alpha)),
            p("time", "time step dt", format!("{} s", g(st.time.dt))),
            p("time", "simulated time", format!("{} s", g(st.time.t_end))),
            p(
                "time",
                "averaging window",
                format!("last {} s", g(st.time.t_end - st.time.t_avg)),
            ),
        ]);
        v
    } else {
        Vec::new()
    };
    // rows = variables (m1, m2 first for the rig), columns = cases
    let mut names: Vec<String> = if rig {
        vec!["m1".into(), "m2".into()]
    } else {
        Vec::new()
    };
    for rc in &resolved {
        for v in &rc.vars {
            if !names.contains(&v.name) {
                names.push(v.name.clone());
            }
        }
    }
    let random_table = names
        .iter()
        .map(|n| {
            let unit = study::VARIABLES
                .iter()
                .find(|(v, _, _)| v == n)
                .map(|(_, _, u)| u.to_string())
                .unwrap_or_default();
            VarRow {
                variable: n.clone(),
                unit,
                values: resolved
                    .iter()
                    .map(|rc| match rc.vars.iter().find(|v| &v.name == n) {
                        Some(v) => v.dist.describe(),
                        None => rc
                            .value(n)
                            .map(|x| format!("{} (fixed)", g(x)))
                            .unwrap_or_else(|| "–".into()),
                    })
                    .collect(),
            }
        })
        .collect();
    let designs = design_comparisons(&by_signature, rig);
    let prov = r.provenance.as_ref();
    Context {
        title: format!("Wear-test dynamics: {}", st.name),
        name: st.name.clone(),
        description_html: markdown::to_html(&st.description),
        date: r.report_date.clone(),
        rig,
        basis_source,
        normalisation,
        modal_table,
        ref_table: ref_table_name,
        ref_table_text,
        captions: Captions::of(reference, rig),
        fixed,
        case_names: resolved.iter().map(|r| r.name.clone()).collect(),
        random_table,
        assumptions: st
            .assumptions
            .iter()
            .map(|a| (a.what.clone(), a.value.clone(), a.why.clone()))
            // the plausibility warnings the study silences (`plausibility.silence`)
            .chain(crate::study::plausible::silenced(st).into_iter().map(|r| {
                (
                    format!("plausibility warning `{}`", r.name),
                    "silenced by the study".to_string(),
                    format!("{} outside {}: {}", r.what, r.plausible, r.why),
                )
            }))
            .collect(),
        cases,
        designs,
        scorecard: summary.expectations.as_ref().map(score_view),
        sweeps: st
            .sweeps
            .iter()
            .map(|sw| {
                let pts: Vec<_> = sweep_points
                    .iter()
                    .filter(|(p, _)| p.sweep == sw.name)
                    .cloned()
                    .collect();
                sweep_view(loaded, sw, &pts)
            })
            .filter(|v| !v.rows.is_empty())
            .collect(),
        provenance: Prov {
            study_text: loaded.text.clone(),
            study_file: "study.yaml".into(),
            sha256: summary.study_sha256.clone(),
            build: provenance::build(),
            threads: prov
                .and_then(|p| p.threads)
                .map(|t| t.to_string())
                .unwrap_or_else(|| "–".into()),
            wall_time: prov
                .and_then(|p| p.wall_time_s)
                .map(|s| format!("{s:.1} s"))
                .unwrap_or_else(|| "–".into()),
            date: prov
                .and_then(|p| p.date_utc.clone())
                .unwrap_or_else(|| "–".into()),
            history: history(prov),
            overrides: if summary.overrides.is_empty() {
                "none".into()
            } else {
                summary.overrides.join(" ")
            },
        },
    }
}

type Signed = (
    String,
    String,
    String,
    Vec<analysis::convergence::ConvergencePoint>,
);

/// What a case samples, apart from its design: the random variables and the overrides
/// that are not `sampling.*`. Cases with the same signature differ only in their design.
fn design_signature(loaded: &LoadedStudy, rc: &ResolvedCase) -> String {
    let sets: Vec<String> = loaded
        .study
        .cases
        .iter()
        .find(|c| c.name == rc.name)
        .map(|c| {
            c.set
                .iter()
                .filter(|(k, _)| !k.starts_with("sampling."))
                .map(|(k, v)| format!("{k}={v}"))
                .collect()
        })
        .unwrap_or_default();
    let vars: Vec<String> = rc
        .vars
        .iter()
        .map(|v| format!("{}:{}", v.name, v.dist.describe()))
        .collect();
    format!("{}|{}", vars.join(";"), sets.join(";"))
}

/// Cases that differ only in their design (e.g. MC and Sobol): the convergence of their
/// mean in one figure.
fn design_comparisons(by_signature: &[Signed], rig: bool) -> Vec<DesignComparison> {
    let mut out = Vec::new();
    let mut seen: Vec<&str> = Vec::new();
    for (sig, ..) in by_signature {
        if seen.contains(&sig.as_str()) {
            continue;
        }
        seen.push(sig);
        let group: Vec<&Signed> = by_signature.iter().filter(|x| &x.0 == sig).collect();
        let mut kinds: Vec<&str> = group.iter().map(|x| x.2.as_str()).collect();
        kinds.sort();
        kinds.dedup();
        if kinds.len() < 2 {
            continue;
        }
        let bands: Vec<figures::Band> = group
            .iter()
            .map(|(_, name, design, c)| figures::Band {
                label: format!("{name} ({design})"),
                n: c.iter().map(|p| p.n as f64).collect(),
                value: c.iter().map(|p| p.mean.value).collect(),
                lo: c.iter().map(|p| p.mean.lo).collect(),
                hi: c.iter().map(|p| p.mean.hi).collect(),
            })
            .collect();
        out.push(DesignComparison {
            title: format!("Mean against sample count: {}", kinds.join(" vs ")),
            cases: group
                .iter()
                .map(|x| format!("{} ({})", x.1, x.2))
                .collect::<Vec<_>>()
                .join(", "),
            svg: figures::convergence_figure(&bands, if rig { "mean W̄ (mW)" } else { "mean of y" }),
        });
    }
    out
}

fn case_view(cr: &CaseResult, cs: &CaseSummary, rig: bool) -> CaseView {
    let (rc, id) = (&cr.rc, &cr.id);
    let s: &analysis::Samples = &cr.analysed.samples;
    let a: &CaseAnalysis = &cr.analysed.analysis;
    let unit = if rig { "mW" } else { "" };
    let ylab = if rig {
        "W̄ (mW)".to_string()
    } else {
        "y".to_string()
    };
    let marks: Vec<figures::Mark> = a
        .representatives
        .iter()
        .map(|r| figures::Mark {
            label: r.label.clone(),
            x: r.wbar,
        })
        .collect();
    let mut marks = marks;
    let measured = rc
        .study
        .cases
        .iter()
        .find(|c| c.name == rc.name)
        .and_then(|c| c.measured.as_ref())
        .filter(|_| rig);
    let position = measured.and_then(|m| crate::study::planning::measured_position(m, &s.response));
    let measured_text = match &position {
        Some(p) => {
            marks.push(figures::Mark {
                label: "test".into(),
                x: p.wbar_mw,
            });
            let unc = p
                .uncertainty_mw
                .map(|u| format!(" ± {}", g(u)))
                .unwrap_or_default();
            let range = p
                .percentile_range
                .map(|(a, b)| format!(" (percentiles {:.1}–{:.1} % within its uncertainty)", a, b))
                .unwrap_or_default();
            format!(
                "The measured test, W̄ = {}{unc} mW{}, is at the {:.1} % percentile of the predicted distribution{range}; it is {} the predicted range [{}, {}] mW{}.",
                g(p.wbar_mw),
                if p.note.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", p.note)
                },
                p.percentile,
                if p.inside_range { "inside" } else { "outside" },
                g(p.predicted_min_mw),
                g(p.predicted_max_mw),
                if p.inside_90 {
                    " and inside its central 90 %"
                } else {
                    ", outside its central 90 %"
                }
            )
        }
        None => String::new(),
    };
    let wear = rc.study.wear.as_ref().filter(|_| rig).map(|w| {
        let wbar_w: Vec<f64> = s.response.iter().map(|x| x * 1e-3).collect();
        let f = crate::study::planning::wear_forecast(w, &wbar_w, &s.index, id.analysis.seed);
        let h = analysis::pdf::histogram(&f.volumes_mm3, None);
        let k = analysis::pdf::kde(&f.volumes_mm3, analysis::pdf::Bandwidth::Silverman, 256);
        let marks = vec![
            figures::Mark {
                label: "5 %".into(),
                x: f.v05_mm3,
            },
            figures::Mark {
                label: "50 %".into(),
                x: f.v50_mm3,
            },
            figures::Mark {
                label: "95 %".into(),
                x: f.v95_mm3,
            },
        ];
        WearView {
            text: format!(
                "Predicted volume loss V = k · W̄ · t of a {} h test with k = {} Pa⁻¹ (m³/J): 5 % {} mm³, median {} mm³, 95 % {} mm³ (mean {} mm³). Each sample's W̄ is multiplied by the test duration and by a wear coefficient{}.",
                g(f.duration_h),
                f.k,
                g(f.v05_mm3),
                g(f.v50_mm3),
                g(f.v95_mm3),
                g(f.mean_mm3),
                if matches!(w.k, Distribution::Fixed(_)) {
                    ""
                } else {
                    " drawn independently from its distribution"
                }
            ),
            rows: vec![
                ("test duration".into(), format!("{} h", g(f.duration_h))),
                ("wear coefficient k".into(), format!("{} Pa⁻¹", f.k)),
                ("V, 5 % quantile".into(), format!("{} mm³", g(f.v05_mm3))),
                ("V, median".into(), format!("{} mm³", g(f.v50_mm3))),
                ("V, 95 % quantile".into(), format!("{} mm³", g(f.v95_mm3))),
            ],
            svg: figures::pdf_figure(
                &h.edges,
                &h.density,
                &k.grid,
                &k.density,
                &f.volumes_mm3,
                &marks,
                "volume loss V (mm³)",
            ),
        }
    });
    let pdf_svg = figures::pdf_figure(
        &a.histogram.edges,
        &a.histogram.density,
        &a.kde.grid,
        &a.kde.density,
        &s.response,
        &marks,
        &ylab,
    );
    let regimes_of = s
        .regimes
        .clone()
        .unwrap_or_else(|| vec!["none".into(); s.response.len()]);
    let mut scatter: Vec<Figure> = s
        .names
        .iter()
        .zip(&s.inputs)
        .map(|(n, x)| {
            let unit = study::VARIABLES
                .iter()
                .find(|(v, _, _)| v == n)
                .map(|(_, _, u)| *u)
                .unwrap_or("");
            let label = if unit.is_empty() || unit == "-" {
                n.clone()
            } else {
                format!("{n} ({unit})")
            };
            Figure {
                title: format!("W̄ against {n}"),
                svg: figures::scatter_figure(x, &s.response, &regimes_of, &label, &ylab),
            }
        })
        .collect();
    if let Some(e) = &s.e
        && a.sensitivity.iter().any(|v| v.variable == "e")
    {
        let e_mm: Vec<f64> = e.iter().map(|x| x * 1e3).collect();
        scatter.push(Figure {
            title: "W̄ against the eccentricity e".into(),
            svg: figures::scatter_figure(
                &e_mm,
                &s.response,
                &regimes_of,
                "e = sqrt(x² + y²) (mm)",
                &ylab,
            ),
        });
    }
    let motions = if rig {
        cr.traces.iter().map(motion).collect()
    } else {
        Vec::new()
    };
    let sens_groups: Vec<String> = a.sensitivity.iter().map(|v| v.variable.clone()).collect();
    let mut series = vec![
        (
            "|Spearman|".to_string(),
            a.sensitivity
                .iter()
                .map(|v| v.spearman.abs())
                .collect::<Vec<_>>(),
        ),
        (
            "|PRCC|".to_string(),
            a.sensitivity.iter().map(|v| v.prcc.abs()).collect(),
        ),
        (
            "S1 (given data)".to_string(),
            a.sensitivity.iter().map(|v| v.s1).collect(),
        ),
    ];
    if a.sensitivity.iter().any(|v| v.st.is_some()) {
        series.push((
            "S1 (Saltelli)".to_string(),
            a.sensitivity
                .iter()
                .map(|v| v.s1_saltelli.unwrap_or(f64::NAN))
                .collect(),
        ));
        series.push((
            "ST (Jansen)".to_string(),
            a.sensitivity
                .iter()
                .map(|v| v.st.unwrap_or(f64::NAN))
                .collect(),
        ));
    }
    let sensitivity_svg = figures::bars_figure(&sens_groups, &series, "index");
    let sensitivity = a
        .sensitivity
        .iter()
        .map(|v| SensRow {
            variable: v.variable.clone(),
            spearman: g(v.spearman),
            spearman_ci: format!("[{}, {}]", g(v.spearman_ci.0), g(v.spearman_ci.1)),
            prcc: g(v.prcc),
            s1: g(v.s1),
            st: v.st.map(g).unwrap_or_else(|| "–".into()),
        })
        .collect();
    let c = &a.convergence;
    let band = |label: &str,
                f: &dyn Fn(
        &analysis::convergence::ConvergencePoint,
    ) -> analysis::convergence::Banded| figures::Band {
        label: label.into(),
        n: c.iter().map(|p| p.n as f64).collect(),
        value: c.iter().map(|p| f(p).value).collect(),
        lo: c.iter().map(|p| f(p).lo).collect(),
        hi: c.iter().map(|p| f(p).hi).collect(),
    };
    let convergence_svg = figures::convergence_figure(
        &[
            band("5 % quantile", &|p| p.q05),
            band("mean", &|p| p.mean),
            band("median", &|p| p.q50),
            band("95 % quantile", &|p| p.q95),
        ],
        &ylab,
    );
    let convergence = c
        .iter()
        .map(|p| {
            vec![
                p.n.to_string(),
                format!("{} [{}, {}]", g(p.mean.value), g(p.mean.lo), g(p.mean.hi)),
                format!("{} [{}, {}]", g(p.q05.value), g(p.q05.lo), g(p.q05.hi)),
                format!("{} [{}, {}]", g(p.q95.value), g(p.q95.lo), g(p.q95.hi)),
                format!(
                    "{} [{}, {}]",
                    g(p.extremes_ratio.value),
                    g(p.extremes_ratio.lo),
                    g(p.extremes_ratio.hi)
                ),
            ]
        })
        .collect();
    let d = &a.dispersion;
    let stats = vec![
        ("samples used".into(), d.n.to_string()),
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
        ("modes of the pdf".into(), a.modes.to_string()),
        (
            "deepest valley / lower peak".into(),
            a.valley_ratio
                .map(g)
                .unwrap_or_else(|| "– (one peak)".into()),
        ),
        (
            "bimodality coefficient (> 0.555: bimodal)".into(),
            g(a.bimodality_coefficient),
        ),
        (
            "Hartigan's dip (p-value)".into(),
            format!("{} (p = {})", g(a.dip), g(a.dip_p_value)),
        ),
        (
            "KDE bandwidth".into(),
            format!("{} {unit} ({})", g(a.kde.bandwidth), a.kde.method),
        ),
    ];
    let regimes = analysis::REGIMES
        .iter()
        .filter_map(|r| {
            a.regimes
                .get(*r)
                .map(|f| (r.replace('_', "-"), format!("{:.1} %", 100.0 * f)))
        })
        .collect();
    let reasons: Vec<(String, bool)> = a.reasons.iter().map(|r| (r.text.clone(), r.pass)).collect();
    let word = analysis::verdict::verdict_words(&a.verdict);
    let conclusive =
        a.verdict == analysis::verdict::SUITABLE || a.verdict == analysis::verdict::UNSUITABLE;
    let summary_line = if !conclusive {
        format!(
            "{word}: {}",
            a.reasons.first().map(|r| r.text.as_str()).unwrap_or("")
        )
    } else {
        let failing: Vec<&str> = a
            .reasons
            .iter()
            .filter(|r| !r.pass)
            .map(|r| r.text.as_str())
            .collect();
        if failing.is_empty() {
            format!(
                "{}: one regime, one peak — {}",
                a.verdict,
                reasons
                    .iter()
                    .map(|r| r.0.as_str())
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        } else {
            format!("{}: {}", a.verdict, failing.join("; "))
        }
    };
    CaseView {
        name: rc.name.clone(),
        description_html: markdown::to_html(&rc.description),
        suitable: a.verdict == "suitable",
        verdict_class: a.verdict.clone(),
        verdict: word,
        reasons,
        summary_line,
        samples: cs.done,
        failed: cs.failed,
        design: id.design.as_str().to_string(),
        seed: id.seed,
        stats,
        regimes,
        pdf_svg,
        scatter,
        motions,
        measured_text,
        wear,
        sensitivity,
        sensitivity_svg,
        convergence_svg,
        convergence,
        samples_link: format!("{}/samples.csv", rc.name),
        unit: unit.into(),
    }
}

/// One representative's motion: its trace (simulated by the runner) as figures.
fn motion(tr: &Trace) -> Motion {
    let r = &tr.representative;
    let inputs = r
        .inputs
        .iter()
        .map(|(n, x)| format!("{n} = {}", g(*x)))
        .collect::<Vec<_>>()
        .join(", ");
    let mut m = Motion {
        label: r.label.clone(),
        role: r.role.clone(),
        index: r.index,
        wbar: g(r.wbar),
        regime: r.regime.replace('_', "-"),
        inputs,
        orbit_svg: String::new(),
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
    let ux: Vec<f64> = h.ux.iter().map(|x| x * 1e3).collect();
    let uy: Vec<f64> = h.uy.iter().map(|y| y * 1e3).collect();
    m.orbit_svg = figures::orbit_figure(
        &ux,
        &uy,
        h.support_x * 1e3,
        h.support_y * 1e3,
        h.clearance * 1e3,
        &format!("{}: tube orbit in the clearance", r.label),
    );
    m.force_svg = figures::series_figure(
        &h.t,
        &h.f_n,
        "t (s)",
        "F_n (N)",
        &format!("{}: normal force, last 4 drive cycles", r.label),
    );
    m
}
