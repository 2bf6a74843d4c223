//! The HTML report: one self-contained file (inline SVG figures, no JavaScript, no
//! network), rendered from what a run found ([`RunResult`]): [`render`] is a pure
//! function of that result — it reads no file, runs no analysis and simulates nothing.
//! `wearwork report DIR` loads the result of a saved folder
//! ([`crate::runner::open`]) and calls the same function.
//!
//! Pieces: [`figures`] (plotters SVG → String), [`markdown`] (narrative text: no raw HTML,
//! no image, links by an allow-list), [`provenance`], [`page`] (the start of every page,
//! with its Content-Security-Policy), and minijinja templates (`templates/`, embedded in
//! the binary; a study may name its own folder with `report.templates`, copied into the
//! run folder at run time and carried in the result; its page says it is not the standard
//! one, and the policy stays).

pub mod bounded;
pub mod calibration;
mod case;
pub mod compare;
mod drift;
mod drive;
mod dt_auto;
pub mod figures;
mod format;
pub mod markdown;
mod motion;
pub mod page;
mod planning;
pub mod provenance;
mod realisation;
mod score;
pub mod signoff;
mod supports;
mod sweep;
mod view;

use case::case_view;
use format::g;
use provenance::history;
use score::score_view;
use sweep::sweep_view;
use view::*;

use crate::analysis::{self, CaseAnalysis};
use crate::runner::store::{CaseSummary, ModelKind, units};
use crate::runner::{CaseResult, RunResult, Trace};
use crate::sampling::Distribution;
use crate::study::schema::Basis;
use crate::study::{LoadedStudy, ResolvedCase};
use serde::Serialize;

/// Why a report could not be rendered.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A template (the report's, the study's own, or the calibration page's) does not
    /// compile or render; the message names which.
    #[error("{0}")]
    Template(String),
    /// The study's own template could not be rendered for a reason of the machine (its
    /// renderer's process could not be started).
    #[error("{0}")]
    Machine(String),
}

/// The embedded template.
pub const REPORT_TEMPLATE: &str = include_str!("../../templates/report.html");

/// The stylesheet every page of wearwork shares (the report, the comparison, the
/// calibration page), included by each as `{% include "style.css" %}`.
pub const STYLESHEET: &str = include_str!("../../templates/style.css");

/// The report of a run, as HTML: a pure function of the result.
pub fn render(r: &RunResult) -> Result<String, ReportError> {
    render_signed(r, None)
}

/// The report of a run with the signatures of its `signoff.json` in the title page's
/// approval table (`record`: None when the folder has none): a pure function of both.
pub fn render_signed(
    r: &RunResult,
    record: Option<&signoff::Record>,
) -> Result<String, ReportError> {
    render_for_print(r, record, None)
}

/// [`render_signed`] with the printed page size `paper` instead of the study's
/// (`signoff.paper`, else A4): the page `report --pdf --paper` prints.
pub fn render_for_print(
    r: &RunResult,
    record: Option<&signoff::Record>,
    paper: Option<crate::study::signoff::Paper>,
) -> Result<String, ReportError> {
    let mut ctx = context(r);
    ctx.title_page = signoff::title_page(r, &ctx.cases, &ctx.title, record);
    if let Some(p) = paper {
        ctx.print.paper = p.css().to_string();
    }
    match own_template(r) {
        None => render_template("report template", "report.html", REPORT_TEMPLATE, &ctx),
        Some((named, text)) => {
            let what = format!("the study's own report template {named}");
            // bounded: fuel, output, and (the program's renderer) memory and time
            let body = bounded::render_own(&what, "report.html", text, &ctx)?;
            let sha = crate::runner::store::sha256_hex(text.as_bytes());
            page::own(&named, &sha, &body)
        }
    }
}

/// The study's own template of a run, as the study names it (`<report.templates>/report.html`)
/// and its text: only when the study as run names one (the run folder's loader reads a
/// copy only then; a result that carries a template its study does not name renders with
/// the standard one).
fn own_template(r: &RunResult) -> Option<(String, &str)> {
    let folder = r.study.study.report.templates.as_deref()?;
    let text = r.template.as_deref()?;
    Some((
        format!(
            "{}/{}",
            folder.trim_end_matches('/'),
            crate::study::template::TEMPLATE_FILE
        ),
        text,
    ))
}

/// A page of one of wearwork's own templates: the page's start ([`page::start`]: doctype,
/// head, charset, Content-Security-Policy) and the template rendered by [`render_body`].
/// `what` names the template in an error ("report template: …"), `name` is its file name
/// (in minijinja's messages).
pub fn render_template(
    what: &str,
    name: &str,
    template: &str,
    ctx: &impl Serialize,
) -> Result<String, ReportError> {
    Ok(page::standard(&render_body(what, name, template, ctx)?))
}

/// Render a minijinja template with the setup every page of wearwork uses: undefined
/// values are errors (a misspelt field never renders as empty text), every value is
/// HTML-escaped, and the shared stylesheet is there to include ([`STYLESHEET`]).
fn render_body(
    what: &str,
    name: &str,
    template: &str,
    ctx: &impl Serialize,
) -> Result<String, ReportError> {
    let mut env = minijinja::Environment::new();
    env.set_undefined_behavior(minijinja::UndefinedBehavior::Strict);
    env.set_auto_escape_callback(|_| minijinja::AutoEscape::Html);
    let fail = |e: minijinja::Error| ReportError::Template(format!("{what}: {e}"));
    env.add_template("style.css", STYLESHEET).map_err(fail)?;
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
    let sections = case_sections(r, rig);
    let tables = modal_tables(r);
    let resolved = &sections.resolved;
    // the values each case ran with (the study's, its `set:` and the command line's
    // overrides applied); one value when every case ran with the same
    let fixed = if rig {
        let per_case: Vec<Vec<Param>> = if resolved.is_empty() {
            vec![fixed_params(st, None, &[])]
        } else {
            resolved
                .iter()
                .map(|rc| {
                    let drawn: Vec<String> = rc.vars.iter().map(|v| v.path.clone()).collect();
                    fixed_params(&rc.study, Some(&rc.nominal_params()), &drawn)
                })
                .collect()
        };
        merge_per_case(&per_case, resolved)
    } else {
        Vec::new()
    };
    Context {
        title_page: None,
        print: signoff::print_info(r),
        title: if rig {
            format!("Wear-test dynamics: {}", st.name)
        } else {
            format!("Sensitivity study: {}", st.name)
        },
        name: st.name.clone(),
        description_html: markdown::to_html(&st.description),
        date: r.report_date.clone(),
        rig,
        basis_source: tables.basis_source,
        normalisation: tables.normalisation,
        modal_table: tables.modal_table,
        other_supports: tables.other_supports,
        wear_specimen: crate::runner::store::supports::wear_specimen_name(st),
        ref_table: tables.ref_table,
        ref_table_text: tables.ref_table_text,
        captions: Captions::of(
            st.reference.as_ref(),
            rig,
            &view::outline_words(
                &r.cases
                    .iter()
                    .map(|c| c.rc.nominal_params().contact.shape)
                    .collect::<Vec<_>>(),
            ),
            realisation::study_rows(st),
        ),
        fixed,
        case_names: resolved.iter().map(|r| r.name.clone()).collect(),
        random_table: random_table(r, resolved, rig),
        plausibility: if rig {
            loaded
                .warnings(None)
                .iter()
                .map(|w| format!("`{}`: {}", w.path, w.message))
                .collect()
        } else {
            Vec::new()
        },
        dt_auto: dt_auto::view(st.time.dt_chosen.as_ref()),
        plausibility_results: r
            .cases
            .iter()
            .flat_map(|c| supports::untouched_notes_of(&c.analysed))
            .collect(),
        assumptions: assumptions(st),
        designs: design_comparisons(&sections.by_signature, rig),
        cases: sections.cases,
        scorecard: summary.expectations.as_ref().map(score_view),
        sweeps: st
            .sweeps
            .iter()
            .map(|sw| {
                let pts: Vec<_> = sections
                    .sweep_points
                    .iter()
                    .filter(|(p, _)| p.sweep == sw.name)
                    .cloned()
                    .collect();
                sweep_view(loaded, sw, &pts)
            })
            .filter(|v| !v.rows.is_empty())
            .collect(),
        drifts: drift::drift_views(summary),
        provenance: provenance_view(r),
    }
}

/// The cases of a report: the view of each case with a section, their resolved cases,
/// their design signatures (for the design comparisons), and the sweeps' grid points.
struct Sections<'a> {
    cases: Vec<CaseView>,
    resolved: Vec<&'a ResolvedCase>,
    by_signature: Vec<Signed>,
    sweep_points: Vec<(crate::study::planning::Point, CaseSummary)>,
}

fn case_sections(r: &RunResult, rig: bool) -> Sections<'_> {
    let st = &r.study.study;
    let mut out = Sections {
        cases: Vec::new(),
        resolved: Vec::new(),
        by_signature: Vec::new(),
        sweep_points: Vec::new(),
    };
    for cs in &r.summary.cases {
        if let Some(p) = crate::study::planning::point_of(st, &cs.name) {
            out.sweep_points.push((p, cs.clone()));
            continue;
        }
        let Some(cr) = r.cases.iter().find(|c| c.id.case == cs.name) else {
            continue;
        };
        let mut view = case_view(cr, cs, rig);
        view.features = motion::features_view(r, cr, rig);
        if rig {
            view.verdict_rules = motion::verdict_rules_of(&cr.analysed, &r.summary.overrides);
        }
        out.cases.push(view);
        out.by_signature.push((
            design_signature(&r.study, &cr.rc),
            cr.rc.name.clone(),
            cr.id.design.as_str().to_string(),
            cr.analysed.analysis.convergence.clone(),
        ));
        out.resolved.push(&cr.rc);
    }
    out
}

/// The modal basis' table beside the reference's, with their words.
struct ModalTables {
    basis_source: String,
    /// The other supports' names, a `φ NAME` column each (the first case's rig).
    other_supports: Vec<String>,
    modal_table: Vec<ModeRow>,
    normalisation: String,
    ref_table: String,
    ref_table_text: String,
}

/// The study tables' modal part: the basis (from the first case's resolved study) and the
/// study's reference table beside it, row by row.
fn modal_tables(r: &RunResult) -> ModalTables {
    let st = &r.study.study;
    let reference = st.reference.as_ref();
    let ref_table = reference.and_then(|r| r.modal_table.as_ref().map(|t| (r, t)));
    let Some(basis) = r.study.basis.as_ref() else {
        return ModalTables {
            basis_source: String::new(),
            other_supports: Vec::new(),
            modal_table: Vec::new(),
            normalisation: String::new(),
            ref_table: String::new(),
            ref_table_text: String::new(),
        };
    };
    let src = match &st.rig.basis {
        Basis::Tabulated(_) => "tabulated modes",
        Basis::Beam(_) => "beam finite elements",
        Basis::Hybrid(h) if h.measured.iter().all(|m| m.m_kg.is_some()) => {
            "hybrid: beam shapes with measured frequencies, masses and damping"
        }
        Basis::Hybrid(_) => {
            "hybrid: beam shapes with measured frequencies and damping, the modal masses measured where given and the beam model's where not"
        }
    };
    let sources = crate::study::modal_sources(st);
    let published: &[crate::study::schema::ReferenceMode] =
        ref_table.map(|(_, t)| t.modes.as_slice()).unwrap_or(&[]);
    // the shape at each other support: the first case's rig (every case has the same
    // supports; a case that draws a support's position has its nominal one here)
    let others = r
        .cases
        .first()
        .map(|c| c.rc.nominal_params().others)
        .unwrap_or_default();
    let modal_table: Vec<ModeRow> = (0..basis.modes.len().max(published.len()))
        .map(|i| {
            let mut row = mode_row(i, basis.modes.get(i), sources.get(i), published.get(i));
            row.phi_others = others
                .iter()
                .map(|o| o.phi.get(i).map(|&x| g(x)).unwrap_or_else(|| "–".into()))
                .collect();
            row
        })
        .collect();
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
    ModalTables {
        basis_source: src.to_string(),
        other_supports: others.iter().map(|o| o.name.clone()).collect(),
        modal_table,
        normalisation: st.rig.normalisation.as_str().to_string(),
        ref_table: ref_table_name,
        ref_table_text,
    }
}

/// Row i of the modal table: the basis' mode `m` and the reference's `p` beside it.
fn mode_row(
    i: usize,
    m: Option<&crate::rig::Mode>,
    source: Option<&crate::rig::hybrid::Sources>,
    p: Option<&crate::study::schema::ReferenceMode>,
) -> ModeRow {
    let own = |f: &dyn Fn(&crate::rig::Mode) -> String| m.map(f).unwrap_or_else(|| "–".into());
    ModeRow {
        n: i + 1,
        f: own(&|m| g(m.f_hz)),
        m: own(&|m| g(m.m_kg)),
        k: own(&|m| format!("{:.3e}", m.k_n_per_m)),
        xi: own(&|m| format!("{:.2}", 100.0 * m.xi)),
        phi_c: own(&|m| g(m.phi_contact)),
        phi_d: own(&|m| g(m.phi_drive)),
        phi_others: Vec::new(),
        source: match (m, source) {
            (Some(_), Some(s)) => s.describe(),
            _ => "–".into(),
        },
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
}

/// The random-variable table: rows = variables (m1, m2 first for the generator's rig),
/// columns = cases, each value in its display unit (store::units: a length in mm, a
/// stiffness in N/m). The variables each case declares random in the file as given keep their row
/// when fixed on the command line, marked fixed (the study as run no longer draws them).
fn random_table(r: &RunResult, resolved: &[&ResolvedCase], rig: bool) -> Vec<VarRow> {
    let st = &r.study.study;
    let generator = resolved.iter().any(|rc| !rc.study.drive.prescribed());
    let mut names: Vec<String> = if rig && generator {
        vec!["m1".into(), "m2".into()]
    } else {
        Vec::new()
    };
    // (the study as run keeps each declared variable in its case, fixed in its place)
    let declared_in = st;
    for rc in resolved {
        let declared = declared_in
            .cases
            .iter()
            .find(|c| c.name == rc.name)
            .map(|c| c.random.iter().map(|(k, _)| k.clone()).collect::<Vec<_>>())
            .unwrap_or_default();
        for n in rc.vars.iter().map(|v| v.name.clone()).chain(declared) {
            if !names.contains(&n) {
                names.push(n);
            }
        }
    }
    names
        .iter()
        .map(|n| {
            // a case's own short name: the unit of the path it stands for
            let path = resolved
                .iter()
                .find_map(|rc| {
                    rc.vars
                        .iter()
                        .find(|v| &v.name == n)
                        .map(|v| v.path.clone())
                })
                .or_else(|| resolved.first().map(|rc| rc.path_of(n)))
                .unwrap_or_else(|| crate::study::variable_path(n));
            let (unit, factor) = unit_words(n, &path, !rig);
            let stands_for = st
                .cases
                .iter()
                .find_map(|c| c.names.get(n).cloned())
                .unwrap_or_default();
            VarRow {
                variable: n.clone(),
                stands_for,
                unit,
                values: resolved
                    .iter()
                    .map(|rc| match rc.vars.iter().find(|v| &v.name == n) {
                        Some(crate::study::RandomVar {
                            dist: crate::sampling::Distribution::Fixed(x),
                            ..
                        }) => format!("{} (fixed)", g(*x * factor)),
                        Some(v) => describe_in(&v.dist, factor),
                        None => rc
                            .value(n)
                            .map(|x| format!("{} (fixed)", g(x * factor)))
                            .unwrap_or_else(|| "–".into()),
                    })
                    .collect(),
            }
        })
        .collect()
}

/// The study's assumptions, and the plausibility warnings it silences
/// (`plausibility.silence`).
fn assumptions(st: &crate::study::schema::Study) -> Vec<(String, String, String)> {
    st.assumptions
        .iter()
        .map(|a| (a.what.clone(), a.value.clone(), a.why.clone()))
        .chain(crate::study::plausible::silenced(st).into_iter().map(|r| {
            (
                format!("plausibility warning `{}`", r.name),
                "silenced by the study".to_string(),
                format!("{} outside {}: {}", r.what, r.plausible, r.why),
            )
        }))
        .collect()
}

/// The provenance section: the study as given and as run, their hashes, the build, the
/// run's threads, wall time, date, overrides and history.
fn provenance_view(r: &RunResult) -> Prov {
    let summary = &r.summary;
    let prov = r.provenance.as_ref();
    Prov {
        study_text: r.original.clone(),
        study_file: crate::runner::store::STUDY_AS_RUN.into(),
        original_file: crate::runner::store::STUDY_ORIGINAL.into(),
        sha256: summary.study_sha256.clone(),
        as_run_sha256: summary.study_as_run_sha256.clone(),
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
        history: history(prov, realisation::study_rows(&r.study.study)),
        overrides: if summary.overrides.is_empty() {
            "none".into()
        } else {
            summary.overrides.join(" ")
        },
    }
}

/// What the fixed-parameter table says of a value a case draws at random.
const RANDOM_VALUE: &str = "random (see Random variables)";

/// A value of a study path for a table, in its display unit (store::units): a length in
/// mm, an angle in °, …; a path without a known unit as declared.
fn value_of_path(path: &str, si: f64) -> String {
    match units::of_path(path) {
        Some(u) => match u.symbol {
            "1" => g(si * u.factor),
            "°" => format!("{}°", g(si * u.factor)),
            s => format!("{} {s}", g(si * u.factor)),
        },
        None => g(si),
    }
}

/// The unit column of the random-variable table: the display unit of the path a variable
/// (or sweep axis) sets, or the words of a path the table does not know.
fn unit_words(name: &str, path: &str, analytic: bool) -> (String, f64) {
    let c = units::input_column(name, path, analytic);
    (c.unit.to_string(), c.factor)
}

/// A number as written after a conversion (`5.5e-4 m × 1e3` → `0.55`, not
/// `0.5500000000000001`): rounded to 13 significant digits.
fn clean(x: f64) -> f64 {
    format!("{x:.12e}").parse().unwrap_or(x)
}

/// A distribution described in the display unit of its variable (`factor` from SI):
/// `uniform [0.55, 0.65]` for a gap drawn from [5.5e-4, 6.5e-4] m.
fn describe_in(d: &Distribution, factor: f64) -> String {
    if factor == 1.0 {
        return d.describe();
    }
    let s = |x: &mut f64| *x = clean(*x * factor);
    let mut d = d.clone();
    match &mut d {
        Distribution::Uniform(b) => {
            s(&mut b.min);
            s(&mut b.max);
        }
        Distribution::Normal(n) => {
            s(&mut n.mean);
            s(&mut n.sd);
        }
        Distribution::TruncatedNormal(t) => {
            s(&mut t.mean);
            s(&mut t.sd);
            s(&mut t.min);
            s(&mut t.max);
        }
        Distribution::Lognormal(l) => {
            // the scale moves the log's mean: ln(k·X) = ln k + ln X
            return format!(
                "lognormal (median {}, sigma {} of the log)",
                clean(l.mu.exp() * factor),
                l.sigma
            );
        }
        Distribution::Triangular(t) => {
            s(&mut t.min);
            s(&mut t.mode);
            s(&mut t.max);
        }
        Distribution::Discrete(v) => v.values.iter_mut().for_each(s),
        Distribution::Fixed(v) => s(v),
    }
    d.describe()
}

/// The parameters of the rig as one case ran them, every value the simulation uses (`pp`:
/// its nominal parameters, for the derived stick stiffness and damping; `random`: the
/// study paths the case draws, which say so instead of a nominal value).
fn fixed_params(
    st: &crate::study::Study,
    pp: Option<&crate::dynamics::Params>,
    random: &[String],
) -> Vec<Param> {
    let f = &st.friction;
    let p = |group: &str, name: &str, value: String| Param {
        group: group.into(),
        name: name.into(),
        value,
    };
    let drawn = |path: &str| random.iter().any(|r| r == path);
    // a numeric value of the study at `path`, or the word for one drawn at random
    let q = |group: &str, name: &str, path: &str, si: f64| {
        p(
            group,
            name,
            if drawn(path) {
                RANDOM_VALUE.to_string()
            } else {
                value_of_path(path, si)
            },
        )
    };
    let s = &st.specimen();
    let d = &st.drive;
    let mut v = vec![
        q("support", "impact stiffness K_c", "support.kc", s.kc),
        q("support", "contact damping C_c", "support.cc", s.cc),
        q("support", "diametral gap g", "support.gap", s.gap),
        q("support", "support offset x", "support.x", s.x),
        q("support", "support offset y", "support.y", s.y),
        p("friction", "law", f.model.as_str().to_string()),
        q("friction", "friction coefficient μ", "friction.mu", f.mu),
        p(
            "friction",
            "static coefficient μ_s",
            if drawn("friction.mu_static") {
                RANDOM_VALUE.to_string()
            } else {
                match f.mu_static {
                    Some(m) => g(m),
                    None => "equal to μ (μ_s = μ_d)".into(),
                }
            },
        ),
    ];
    if let Some(pp) = pp {
        v.push(q(
            "friction",
            "stick stiffness K_t",
            "friction.k_t",
            pp.friction.k_t,
        ));
        v.push(q(
            "friction",
            "stick damping C_t",
            "friction.c_t",
            pp.friction.c_t,
        ));
    }
    v.extend([
        q(
            "friction",
            "stick speed threshold",
            "friction.v_stick",
            f.v_stick,
        ),
        q(
            "friction",
            "regularisation speed",
            "friction.v_reg",
            f.v_reg,
        ),
    ]);
    v.extend(drive::drive_params(d, &q, &p));
    v.extend([
        q("time", "time step dt", "time.dt", st.time.dt),
        q("time", "simulated time", "time.t_end", st.time.t_end),
        p(
            "time",
            "averaging window",
            format!("last {} s", g(st.time.t_end - st.time.t_avg)),
        ),
    ]);
    v
}

/// One row per parameter: its value when every case ran with the same, else each case's
/// (`case1: 30 mm; case2: 20 mm`).
fn merge_per_case(per_case: &[Vec<Param>], resolved: &[&ResolvedCase]) -> Vec<Param> {
    let Some(first) = per_case.first() else {
        return Vec::new();
    };
    first
        .iter()
        .enumerate()
        .map(|(k, row)| {
            let values: Vec<&str> = per_case
                .iter()
                .filter_map(|c| c.get(k).map(|p| p.value.as_str()))
                .collect();
            let value = if values.iter().all(|v| *v == row.value) {
                row.value.clone()
            } else {
                resolved
                    .iter()
                    .zip(&values)
                    .map(|(rc, v)| format!("{}: {v}", rc.name))
                    .collect::<Vec<_>>()
                    .join("; ")
            };
            Param {
                group: row.group.clone(),
                name: row.name.clone(),
                value,
            }
        })
        .collect()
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
