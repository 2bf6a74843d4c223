//! The caps on the work a study can ask for, each with why (the table of every limit,
//! the command line's too, is docs/STUDY.md, "Limits"): the counts are checked with
//! checked arithmetic, before the work they bound starts. The sweeps' caps are with the
//! sweeps ([`super::planning::MAX_POINTS`], [`super::planning::MAX_CASES`]), the YAML
//! text's with its parser ([`MAX_STUDY_BYTES`], [`super::yaml::MAX_DEPTH`],
//! [`super::yaml::MAX_ALIASES`], [`super::yaml::MAX_EXPANDED_BYTES`]).

use super::checks::Check;
use super::error::{Diagnostic, number};
use super::schema::{Basis, Study};
use crate::analysis::AnalysisSettings;

/// Largest study file read (16 MiB; the paper study is 8 KiB).
pub const MAX_STUDY_BYTES: u64 = 16 << 20;

/// Largest number of time steps a sample may take (a 16-s paper sample is 5.3e5).
pub const MAX_STEPS: f64 = 1.0e9;
/// Largest number of samples per case. The statistics hold every sample of a case in
/// memory at once (about 1 KiB each while a case is finished and analysed: 10 GB at this
/// cap), so a run also estimates its peak memory before it starts
/// (`runner::estimate::memory_estimate`).
pub const MAX_SAMPLES: u64 = 10_000_000;

/// Most modes of a modal basis (tabulated, beam or hybrid). The stability limit of the
/// time step is found from the spectral radius of the (2n + 1)-square step map, about
/// 400 probes of (2n + 1)³ operations each and more probes for more modes: 32 modes take
/// about 0.5 s, 64 about 5 s, 100 about 30 s and 200 four minutes, per basis (a random
/// variable that sets a `rig` value gives each sample its own basis).
pub const MAX_MODES: usize = 64;

/// Most samples of a whole study: the samples of every case (the cases written and the
/// sweeps' grid points) added up.
pub const MAX_STUDY_SAMPLES: u64 = 100_000_000;

/// Most time steps of a whole study: each case's samples × its steps per sample, added
/// up (about three years of one core at 10 ns per step; the paper's study is 4.2e8).
pub const MAX_STUDY_STEPS: u64 = 10_000_000_000_000_000;

/// Points of the KDE grid (`analysis.grid_points`).
pub const GRID_POINTS: std::ops::RangeInclusive<usize> = 16..=65536;
/// Histogram bins (`analysis.histogram_bins`).
pub const HISTOGRAM_BINS: std::ops::RangeInclusive<usize> = 1..=10_000;
/// Most uniform samples simulated for the dip test's p-value (`analysis.dip_simulations`).
pub const MAX_DIP_SIMULATIONS: usize = 100_000;
/// Most bootstrap resamples (`analysis.bootstrap`).
pub const MAX_BOOTSTRAP: usize = 100_000;

/// The checks of the analysis settings (`analysis:`), each a factor of the statistics'
/// cost or a rule of the verdict: the study's (`validate`) and, read back, a case's
/// run.json's ([`analysis_settings`]), so a settings block edited in a run folder is held
/// to the same limits.
pub(super) fn analysis(c: &mut Check, a: &AnalysisSettings) {
    if !GRID_POINTS.contains(&a.grid_points) {
        c.err(
            "analysis.grid_points",
            format!("{} grid points", a.grid_points),
            "16 to 65536",
        );
    }
    if let Some(b) = a.histogram_bins
        && !HISTOGRAM_BINS.contains(&b)
    {
        c.err(
            "analysis.histogram_bins",
            format!("{b} bins"),
            "1 to 10000 (or leave it out for Freedman–Diaconis)",
        );
    }
    if !(a.prominence.is_finite() && (0.0..1.0).contains(&a.prominence)) {
        c.err(
            "analysis.prominence",
            format!("must be in [0, 1), got {}", number(a.prominence)),
            "a fraction of the highest density, e.g. 0.05",
        );
    }
    if a.dip_simulations > MAX_DIP_SIMULATIONS {
        c.err(
            "analysis.dip_simulations",
            format!("{} simulations", a.dip_simulations),
            "at most 100000",
        );
    }
    if a.bootstrap > MAX_BOOTSTRAP {
        c.err(
            "analysis.bootstrap",
            format!("{} resamples", a.bootstrap),
            "at most 100000",
        );
    }
    if let crate::analysis::pdf::Bandwidth::Fixed(h) = a.bandwidth {
        c.positive("analysis.bandwidth.fixed", h);
    }
    c.positive("analysis.batch_se_max_pct", a.batch_se_max_pct);
    c.fraction(
        "analysis.verdict.min_dominant_regime",
        a.verdict.min_dominant_regime,
    );
    c.positive(
        "analysis.verdict.max_extremes_ratio",
        a.verdict.max_extremes_ratio,
    );
    c.fraction("analysis.verdict.max_flip_share", a.verdict.max_flip_share);
    if a.verdict.min_samples == 0 {
        c.err(
            "analysis.verdict.min_samples",
            "must be at least 1".into(),
            "the fewest successful samples a verdict rests on, e.g. 30",
        );
    }
    if a.verdict.max_modes == 0 {
        c.err(
            "analysis.verdict.max_modes",
            "must be at least 1".into(),
            "1 (one peak) or more",
        );
    }
}

/// The problems of analysis settings read back (a run.json's), one sentence each
/// (`analysis.bootstrap: 4000000000 resamples (expected at most 100000)`); empty when
/// they keep the limits of a study's.
pub fn analysis_settings(a: &AnalysisSettings) -> Vec<String> {
    let mut c = Check { out: Vec::new() };
    analysis(&mut c, a);
    c.out
        .into_iter()
        .map(|d| match &d.expected {
            Some(e) => format!("{}: {} (expected {e})", d.path, d.message),
            None => format!("{}: {}", d.path, d.message),
        })
        .collect()
}

/// The totals of a study's cases, each (samples, time steps per sample; 0 for an analytic
/// model), checked against [`MAX_STUDY_SAMPLES`] and [`MAX_STUDY_STEPS`] with checked
/// arithmetic (a sum beyond u64 is beyond the caps). Err: what is too large, in words.
pub fn study_totals(cases: &[(u64, u64)]) -> Result<(), String> {
    let n = cases.len();
    let samples = cases
        .iter()
        .try_fold(0u64, |t, (s, _)| t.checked_add(*s))
        .filter(|t| *t <= MAX_STUDY_SAMPLES);
    if samples.is_none() {
        let total: u128 = cases.iter().map(|(s, _)| *s as u128).sum();
        return Err(format!(
            "{total} samples in all over the study's {n} case(s), beyond the limit of {MAX_STUDY_SAMPLES} per study"
        ));
    }
    let steps = cases
        .iter()
        .try_fold(0u64, |t, (s, k)| t.checked_add(s.checked_mul(*k)?))
        .filter(|t| *t <= MAX_STUDY_STEPS);
    if steps.is_none() {
        let total: f64 = cases.iter().map(|(s, k)| *s as f64 * *k as f64).sum();
        return Err(format!(
            "{total:.3e} time steps in all (samples × steps per sample over the study's {n} case(s)), beyond the limit of {MAX_STUDY_STEPS:.0e} per study"
        ));
    }
    Ok(())
}

/// A tabulated basis of more than [`MAX_MODES`] modes (a beam's and a hybrid's counts are
/// checked with their other settings): refused before its stability limit is computed.
pub fn mode_count(s: &Study) -> Option<Diagnostic> {
    let Basis::Tabulated(t) = &s.rig.basis else {
        return None;
    };
    (t.modes.len() > MAX_MODES).then(|| {
        Diagnostic::new(
            "rig.basis.tabulated.modes",
            &format!(
                "{} modes: more than the {MAX_MODES} a basis may have (the stability limit of the time step costs about n⁴: 64 modes take seconds per basis, 200 minutes)",
                t.modes.len()
            ),
        )
        .expected(&format!(
            "1 to {MAX_MODES} modes (the modes in the frequency range the drive and the impacts excite)"
        ))
    })
}
