//! What the template sees: the serialisable view of a report (tables, figures and words,
//! all already formatted), built by the other report modules from a run's result.

use super::*;

#[derive(Serialize)]
pub(super) struct ModeRow {
    pub(super) n: usize,
    pub(super) f: String,
    pub(super) m: String,
    pub(super) k: String,
    pub(super) xi: String,
    pub(super) phi_c: String,
    pub(super) phi_d: String,
    /// The shape at each other support (the modal table's `φ NAME` columns).
    pub(super) phi_others: Vec<String>,
    /// Where the numbers come from (`measured f ξ; computed m k φc φd`).
    pub(super) source: String,
    /// The study's reference table, same row (empty: none, or the table is shorter).
    pub(super) ref_f: String,
    pub(super) ref_m: String,
    pub(super) ref_k: String,
    pub(super) ref_xi: String,
}

#[derive(Serialize)]
pub(super) struct Param {
    pub(super) group: String,
    pub(super) name: String,
    pub(super) value: String,
}

#[derive(Serialize)]
pub(super) struct VarRow {
    pub(super) variable: String,
    /// The study path a case's declared short name stands for (`supports.guide.gap` of
    /// `gg`); empty for a built-in short name or a path.
    pub(super) stands_for: String,
    pub(super) unit: String,
    pub(super) values: Vec<String>,
}

#[derive(Serialize)]
pub(super) struct Motion {
    pub(super) label: String,
    pub(super) role: String,
    pub(super) index: u64,
    /// The row by name: "sample 9", or "run 9 (parameter set 4, realisation 1)".
    pub(super) which: String,
    pub(super) wbar: String,
    pub(super) regime: String,
    pub(super) inputs: String,
    pub(super) orbit_svg: String,
    /// One orbit panel per support besides the wear specimen (a rig with several).
    pub(super) support_orbits: Vec<Figure>,
    pub(super) force_svg: String,
    pub(super) note: String,
}

/// One support's row of a case's per-support table: W̄ (mean, 5 %, median, 95 %), the
/// mean contact fraction and the shares of the motion types at it.
#[derive(Serialize)]
pub(super) struct SupportRow {
    pub(super) name: String,
    /// "wear specimen (the verdict and the pdf use it)", or empty.
    pub(super) role: String,
    pub(super) mean: String,
    pub(super) q05: String,
    pub(super) median: String,
    pub(super) q95: String,
    pub(super) contact: String,
    pub(super) motion: String,
}

#[derive(Serialize)]
pub(super) struct SensRow {
    pub(super) variable: String,
    pub(super) spearman: String,
    pub(super) spearman_ci: String,
    pub(super) prcc: String,
    pub(super) s1: String,
    pub(super) st: String,
}

#[derive(Serialize)]
pub(super) struct Figure {
    pub(super) title: String,
    pub(super) svg: String,
}

#[derive(Serialize)]
pub(super) struct CaseView {
    pub(super) name: String,
    /// The sentence shown instead of statistics, figures and tables when no sample of the
    /// case simulated (empty: there are statistics); the template links samples.csv.
    pub(super) no_statistics: String,
    /// The response's symbol: W̄ for the rig, y for an analytic model.
    pub(super) response: String,
    /// The heading of the distribution's section.
    pub(super) pdf_title: String,
    pub(super) description_html: String,
    pub(super) verdict: String,
    /// The serialised verdict (CSS class of the badge).
    pub(super) verdict_class: String,
    pub(super) suitable: bool,
    pub(super) reasons: Vec<(String, bool)>,
    pub(super) summary_line: String,
    /// With a `drift:` block, the verdict over the planned test in words ("suitable for
    /// the first 300 h, then inconclusive"); empty without one.
    pub(super) over_test: String,
    /// The verdict over the planned test as one (its CSS class); empty without drift.
    pub(super) over_test_class: String,
    /// [`Self::over_test_class`] in words.
    pub(super) over_test_word: String,
    pub(super) samples: u64,
    /// The sample count in words (with R > 1: the parameter sets, realisations, runs).
    pub(super) samples_words: String,
    /// A random drive's share of W̄'s variance from the force's realisation, in words
    /// (empty for another drive).
    pub(super) realisation: String,
    pub(super) failed: u64,
    pub(super) design: String,
    pub(super) seed: u64,
    pub(super) stats: Vec<(String, String)>,
    pub(super) regimes: Vec<(String, String)>,
    /// A rig with several supports: W̄ and the motion types at each (the wear specimen
    /// first); empty for one support.
    pub(super) supports: Vec<SupportRow>,
    pub(super) pdf_svg: String,
    /// The drive figure (a random or harmonic force; empty for the generator).
    pub(super) drive_svg: String,
    /// Its caption.
    pub(super) drive_caption: String,
    pub(super) scatter: Vec<Figure>,
    pub(super) motions: Vec<Motion>,
    /// The pdf caption's words on its marks ("; A and B are the samples whose motions…").
    pub(super) marks_caption: String,
    /// The title of the motions' part, naming the samples shown.
    pub(super) motions_title: String,
    /// The bumps of the pdf not counted as peaks, in words (empty: none).
    pub(super) shoulders_text: String,
    pub(super) sensitivity: Vec<SensRow>,
    pub(super) sensitivity_svg: String,
    /// What the sensitivity figure draws.
    pub(super) sensitivity_caption: String,
    /// Each sensitivity measure in plain words: (name, meaning).
    pub(super) sensitivity_terms: Vec<(String, String)>,
    /// Negative index estimates explained (empty: none).
    pub(super) sensitivity_notes: Vec<String>,
    pub(super) convergence_svg: String,
    pub(super) convergence: Vec<Vec<String>>,
    pub(super) samples_link: String,
    pub(super) unit: String,
    /// The measured test against the prediction, in words (empty: none given).
    pub(super) measured_text: String,
    /// The rubbing samples' mean normal force beside the whirl force balance's
    /// prediction, in words (empty: no rubbing samples, or the prediction does not hold).
    pub(super) whirl_text: String,
    /// The samples' batch-means standard error of W̄ against `analysis.batch_se_max_pct`,
    /// in words (empty: an analytic model, or samples saved without the column).
    pub(super) batch_se_text: String,
    /// Whether any sample exceeds that limit (the paragraph's class).
    pub(super) batch_se_flagged: bool,
    /// The wear forecast (None: the study gives no wear coefficient).
    pub(super) wear: Option<WearView>,
    /// The motion-feature figure and the labelling rules in force (None: an analytic
    /// model, or no successful sample).
    pub(super) features: Option<super::motion::FeaturesView>,
    /// The verdict's rule parameters in force (empty: an analytic model).
    pub(super) verdict_rules: Vec<super::motion::VerdictRuleRow>,
}

#[derive(Serialize)]
pub(super) struct WearView {
    pub(super) text: String,
    pub(super) rows: Vec<(String, String)>,
    pub(super) svg: String,
}

#[derive(Serialize)]
pub(super) struct Prov {
    /// The study file as given, verbatim (its comments included).
    pub(super) study_text: String,
    /// The study as run, beside the report.
    pub(super) study_file: String,
    /// The file as given, beside the report.
    pub(super) original_file: String,
    /// SHA-256 of the file as given.
    pub(super) sha256: String,
    /// SHA-256 of the study as run.
    pub(super) as_run_sha256: String,
    pub(super) build: provenance::Build,
    pub(super) threads: String,
    pub(super) wall_time: String,
    pub(super) date: String,
    pub(super) overrides: String,
    /// How the samples were made when that is more than one invocation: the invocations
    /// of a resumed run, or the shards of a merged one (empty otherwise).
    pub(super) history: String,
}

#[derive(Serialize)]
pub(super) struct DesignComparison {
    pub(super) title: String,
    pub(super) cases: String,
    pub(super) svg: String,
}

#[derive(Serialize)]
pub(super) struct Context {
    /// The title page of a study with a `signoff:` block (None: no title page).
    pub(super) title_page: Option<super::signoff::TitlePage>,
    /// The identity every printed page carries, and the page size.
    pub(super) print: super::signoff::PrintInfo,
    pub(super) title: String,
    /// The plausibility warnings of the study as run (`study::plausible`), one line each.
    pub(super) plausibility: Vec<String>,
    /// What the results say is implausible (a support no sample touches), one line each.
    pub(super) plausibility_results: Vec<String>,
    /// The section "Time step chosen automatically" (`time.dt: auto`), None otherwise.
    pub(super) dt_auto: Option<super::dt_auto::DtAutoView>,
    pub(super) name: String,
    pub(super) description_html: String,
    pub(super) date: String,
    pub(super) rig: bool,
    pub(super) basis_source: String,
    pub(super) normalisation: String,
    pub(super) modal_table: Vec<ModeRow>,
    /// The other supports' names (a modal-table column each; empty: one support).
    pub(super) other_supports: Vec<String>,
    /// The wear specimen's name.
    pub(super) wear_specimen: String,
    /// The name of the reference's modal table beside the basis (empty: none).
    pub(super) ref_table: String,
    /// The sentence introducing the reference table (empty: none).
    pub(super) ref_table_text: String,
    /// Section titles and figure captions: the study's reference cited, or neutral.
    pub(super) captions: Captions,
    pub(super) fixed: Vec<Param>,
    pub(super) case_names: Vec<String>,
    pub(super) random_table: Vec<VarRow>,
    pub(super) assumptions: Vec<(String, String, String)>,
    pub(super) cases: Vec<CaseView>,
    /// Cases that differ only in their sampling design, their convergence side by side.
    pub(super) designs: Vec<DesignComparison>,
    /// The study's expectations against this run (None: the study has none).
    pub(super) scorecard: Option<ScoreView>,
    /// Suitability maps, one per sweep.
    pub(super) sweeps: Vec<SweepView>,
    /// Wear drift over the planned test, one section per drifting case.
    pub(super) drifts: Vec<super::drift::DriftView>,
    pub(super) provenance: Prov,
}

/// The titles and captions of the report that may cite the study's reference: each the
/// neutral text, with "(as in Fig. N of SOURCE)" only when the study declares that figure.
#[derive(Serialize)]
pub(super) struct Captions {
    pub(super) random_title: String,
    pub(super) assumptions_title: String,
    pub(super) pdf: String,
    pub(super) measured: String,
    pub(super) scatter: String,
    pub(super) orbits: String,
    pub(super) forces: String,
    pub(super) convergence: String,
    /// What a row of samples.csv is, in the report's words: "sample", or "run" for a
    /// random drive of several force realisations per parameter set (issue 32).
    pub(super) row: String,
    /// Its plural: "samples" or "runs".
    pub(super) rows: String,
}

/// Where the orbit figures show the tube, for the shapes of the wear specimen in the
/// cases that were run (each shape once, in the cases' order): "inside the clearance
/// circle" for rings alone, as the report always said.
pub(super) fn outline_words(shapes: &[crate::dynamics::params::Shape]) -> String {
    use crate::dynamics::params::Shape;
    let mut words: Vec<String> = Vec::new();
    for s in shapes {
        let w = match *s {
            Shape::Ring => "inside the clearance circle".to_string(),
            Shape::FlatBars { .. } => {
                "between the two flat bars (drawn at c = g/2 either side of the support centre)"
                    .to_string()
            }
            Shape::Lands { n, .. } => {
                format!("inside the {n} lands (the polygon of inscribed radius c = g/2)")
            }
        };
        if !words.contains(&w) {
            words.push(w);
        }
    }
    if words.is_empty() {
        "inside the clearance circle".to_string()
    } else {
        words.join("; or ")
    }
}

impl Captions {
    pub(super) fn of(
        reference: Option<&crate::study::schema::Reference>,
        rig: bool,
        outline: &str,
        rows: crate::analysis::verdict::Rows,
    ) -> Captions {
        let (row, many) = (rows.word(1), rows.word(2));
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
                "Histogram and kernel density estimate of {}{}, each {row} as a tick on the axis",
                if rig { "W̄" } else { "the response y" },
                fig(|f| &f.pdf)
            ),
            measured: format!("; “test” is the measured result{}", fig(|f| &f.measured)),
            scatter: if rig {
                format!(
                    ", one point per {row}, coloured by type of motion{}",
                    fig(|f| &f.scatter)
                )
            } else {
                format!(", one point per {row}{}", fig(|f| &f.scatter))
            },
            orbits: format!("Tube orbit at the support, {outline}{}", fig(|f| &f.orbits)),
            forces: format!(
                "Normal contact force over the last four drive cycles{}",
                fig(|f| &f.forces)
            ),
            convergence: format!(
                "Statistics of the first n {many} with 90 % bootstrap bands{}{}",
                fig(|f| &f.convergence),
                match reference.and_then(|r| r.sample_count.as_ref().map(|t| (r, t))) {
                    Some((r, t)) => format!(" ({}: {t})", r.source),
                    None => String::new(),
                }
            ),
            row: row.into(),
            rows: many.into(),
        }
    }
}

#[derive(Serialize)]
pub(super) struct SweepView {
    pub(super) name: String,
    pub(super) case: String,
    pub(super) text: String,
    pub(super) maps: Vec<Figure>,
    pub(super) head: Vec<String>,
    pub(super) rows: Vec<SweepRow>,
}

#[derive(Serialize)]
pub(super) struct SweepRow {
    pub(super) case: String,
    pub(super) link: String,
    pub(super) cells: Vec<String>,
    pub(super) suitable: bool,
    pub(super) verdict: String,
}

#[derive(Serialize)]
pub(super) struct ScoreView {
    pub(super) summary: String,
    pub(super) gate: bool,
    pub(super) rows: Vec<ScoreRow>,
    /// Bootstrap resamples per case behind each row's pass probability.
    pub(super) resamples: usize,
    /// Rows neither confidently reproduced nor confidently not.
    pub(super) fragile: usize,
}

#[derive(Serialize)]
pub(super) struct ScoreRow {
    pub(super) id: String,
    pub(super) case: String,
    pub(super) published: String,
    pub(super) source: String,
    pub(super) measure: String,
    pub(super) reproduced: String,
    pub(super) detail: String,
    pub(super) band: String,
    /// css class: pass, fail, fragile, known, unexpected, none
    pub(super) class: String,
    pub(super) label: String,
    pub(super) known_failure: String,
    /// The pass probability in words ("passes in 87 % of 200 resamples"), or why none.
    pub(super) confidence: String,
}

/// Names in a sentence: "A", "A and B", "A, B and C" (empty: "").
pub(super) fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::and_list;

    #[test]
    fn names_in_a_sentence() {
        let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        assert_eq!(and_list(&[]), "");
        assert_eq!(and_list(&s(&["A"])), "A");
        assert_eq!(and_list(&s(&["A", "B"])), "A and B");
        assert_eq!(and_list(&s(&["A", "B", "C"])), "A, B and C");
    }
}
