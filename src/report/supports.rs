//! The report's per-support parts (issue 31): the table of W̄ and motion types at each
//! support, and the result-based note on a support no sample touches.

use super::format::g;
use crate::analysis::verdict::regime_words;

/// The per-support table of a rig with several supports (every number finite: the rows'
/// values are; the motion types with a share above 0, in the regimes' order).
pub(super) fn support_rows(
    supports: &[crate::runner::summary::SupportStats],
) -> Vec<super::view::SupportRow> {
    supports
        .iter()
        .map(|s| {
            let [mean, q05, median, q95] = s.wbar_mw.map(g);
            let motion = s
                .regimes
                .iter()
                .filter(|(_, f)| *f > 0.0)
                .map(|(r, f)| format!("{} {:.1} %", regime_words(*r), 100.0 * f))
                .collect::<Vec<_>>()
                .join(", ");
            super::view::SupportRow {
                name: s.name.clone(),
                role: if s.wear_specimen {
                    "wear specimen (the verdict and the pdf use it)".into()
                } else {
                    String::new()
                },
                mean,
                q05,
                median,
                q95,
                contact: format!("{:.1} %", 100.0 * s.contact_mean),
                motion,
            }
        })
        .collect()
}

/// [`untouched_notes`] of an analysed case, its rows in their words.
pub(super) fn untouched_notes_of(a: &crate::runner::Analysed) -> Vec<String> {
    untouched_notes(&a.name, &a.supports, a.samples.rows())
}

/// The result-based plausibility notes of a case: each support that no successful sample
/// touches (contact fraction 0 at every one), named.
pub(super) fn untouched_notes(
    case: &str,
    supports: &[crate::runner::summary::SupportStats],
    rows: crate::analysis::verdict::Rows,
) -> Vec<String> {
    supports
        .iter()
        .filter(|s| s.samples > 0 && s.touched == 0)
        .map(|s| {
            let samples = if s.samples == 1 {
                format!("its one successful {}", rows.word(1))
            } else {
                format!("any of its {} successful {}", s.samples, rows.word(2))
            };
            format!(
                "case `{case}`: support `{}`{} is not touched in {samples} (contact fraction 0 throughout): it carries no load in this study, as if the rig did not have it; check its gap, offsets and position along the tube.",
                s.name,
                if s.wear_specimen { " (the wear specimen)" } else { "" }
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::verdict::Rows;
    use crate::dynamics::Regime;
    use crate::runner::summary::SupportStats;

    fn stats(name: &str, wear: bool, touched: usize) -> SupportStats {
        SupportStats {
            name: name.into(),
            wear_specimen: wear,
            samples: 40,
            wbar_mw: [1.25, 0.5, 1.0, 2.5],
            contact_mean: 0.125,
            touched,
            regimes: vec![
                (Regime::NoContact, 0.0),
                (Regime::Rubbing, 0.75),
                (Regime::Impacting, 0.25),
            ],
        }
    }

    /// The table has one row per support, the wear specimen named as the verdict's;
    /// only motion types that occur are listed.
    #[test]
    fn the_table_has_a_row_per_support() {
        let rows = support_rows(&[stats("spec", true, 40), stats("guide", false, 0)]);
        assert_eq!(rows.len(), 2);
        assert_eq!(
            rows[0].role,
            "wear specimen (the verdict and the pdf use it)"
        );
        assert_eq!(rows[1].role, "");
        assert_eq!(
            (
                rows[0].mean.as_str(),
                rows[0].q05.as_str(),
                rows[0].q95.as_str()
            ),
            ("1.25", "0.5", "2.5")
        );
        assert_eq!(rows[0].contact, "12.5 %");
        assert_eq!(rows[1].motion, "rubbing 75.0 %, impacting 25.0 %");
    }

    /// A support no sample touches gets a plausibility note naming it and the case; a
    /// touched one none.
    #[test]
    fn an_untouched_support_is_named() {
        let notes = untouched_notes(
            "c1",
            &[stats("spec", true, 40), stats("guide", false, 0)],
            Rows::SAMPLES,
        );
        assert_eq!(notes.len(), 1);
        assert!(
            notes[0].starts_with(
                "case `c1`: support `guide` is not touched in any of its 40 successful samples"
            ),
            "{}",
            notes[0]
        );
        assert!(untouched_notes("c1", &[stats("spec", true, 1)], Rows::SAMPLES).is_empty());
    }
}
