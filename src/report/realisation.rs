//! A random-drive case's "Where the spread of W̄ comes from": the share of W̄'s variance
//! from the force's realisation against the parameters, as the runner estimated it
//! (summary.json's `realisation_share`, [`crate::analysis::realisation`]), in words.
//! Never NaN or inf: a share without spread, or not estimated, is a sentence.

use crate::analysis::realisation::Method;
use crate::runner::store::{CaseIdentity, CaseSummary};

/// The case's sample count in words: "40 samples", or with several realisations per set
/// "20 parameter sets × 2 force realisations = 40 runs".
pub(super) fn samples_words(id: &CaseIdentity, done: u64) -> String {
    if id.r() > 1 {
        format!(
            "{} parameter sets × {} force realisations = {done} runs",
            done / id.r(),
            id.r()
        )
    } else {
        format!("{done} samples")
    }
}

/// What a row of the study's cases is, in words: a sample, or a run when its random drive
/// has R ≥ 2 force realisations per parameter set (`drive.random.realisations`).
pub(super) fn study_rows(st: &crate::study::schema::Study) -> crate::analysis::verdict::Rows {
    crate::analysis::verdict::Rows::per_set(
        st.drive.random.as_ref().map_or(1, |d| d.realisations()),
    )
}

fn pct(x: f64) -> String {
    format!("{:.0} %", 100.0 * x)
}

/// What the share means, in one sentence (`row`: "sample", or "run" with several
/// realisations per set).
fn meaning(s: f64, row: &str) -> String {
    if s > 0.5 {
        format!(
            "The pdf's shape reflects the force's randomness more than the settings: each {row}'s W̄ is one realisation's, and a longer averaging window (time.t_end − time.t_avg) or more realisations per set (drive.random.realisations) would narrow it."
        )
    } else {
        "The pdf's spread is mostly the settings': the force's randomness adds the smaller part, and the pdf's shape is that of the parameters' effect.".into()
    }
}

/// The section's paragraph for a random-drive case (None for another drive).
pub(super) fn realisation_text(
    study: &crate::study::Study,
    id: &CaseIdentity,
    cs: &CaseSummary,
) -> Option<String> {
    let random = study.drive.random.as_ref()?;
    let Some(s) = &cs.realisation_share else {
        return Some(if id.r() == 1 && random.repeat_sets(id.sets()) < 2 {
            "Not estimated: each parameter set ran with one realisation of the force and no set was repeated (drive.random.repeat_sets: 0, or fewer than 2 sets), so the pdf mixes the parameters' spread with the force's in unknown parts.".into()
        } else {
            "Not estimated: fewer than 2 parameter sets have all their runs successful.".into()
        });
    };
    let how = match s.method {
        Method::Anova => format!(
            "estimated from {} parameter sets × {} realisations of the force each (a one-way analysis of variance over the sets)",
            s.sets, s.realisations
        ),
        Method::Repeats => format!(
            "estimated from {} parameter sets run a second time with another realisation of the force (repeats.csv, not in the pdf) against the spread of all {} samples",
            s.repeats, s.sets
        ),
    };
    let Some(share) = s.share.filter(|x| x.is_finite()) else {
        return Some(format!(
            "W̄ has no spread across these {} ({how}): there is nothing to apportion between the force's realisation and the parameters.",
            crate::analysis::verdict::Rows::per_set(id.r()).word(2)
        ));
    };
    let interval = match s.interval {
        Some((lo, hi)) if lo.is_finite() && hi.is_finite() => {
            format!(
                " (95 % bootstrap interval over the sets {}–{})",
                pct(lo),
                pct(hi)
            )
        }
        _ => String::new(),
    };
    Some(format!(
        "{} of the variance of W̄{interval} comes from the random force's realisation, {} from the parameters; {how}. {}",
        pct(share),
        pct(1.0 - share),
        meaning(
            share,
            crate::analysis::verdict::Rows::per_set(id.r()).word(1)
        )
    ))
}
