//! The pass probability of each scorecard row: the share of bootstrap resamples of its
//! case's successful samples in which the row's measure, recomputed on the resample, is
//! inside its band.
//!
//! Resample b of a case draws n rows with replacement from the case's n successful samples
//! (`stream(seed, "expect-resample", b)` of the case's seed, so the same study and seed give
//! the same resamples); one resample serves every row of the case. The resamples run in
//! parallel and are collected in order; a probability is a count of passing resamples, so
//! it is the same for any thread count.
//!
//! What is recomputed on a resample, and how (the cheapest honest way for each measure):
//!
//! * `modes`, `valley_ratio`: the peaks of a KDE of the resample with the full sample's
//!   bandwidth ([`crate::analysis::resample_modes`], as the verdict's stability check
//!   counts them): the bandwidth is not selected again, since ISJ on a resample's repeated
//!   values selects smaller bandwidths and so spurious peaks.
//! * `dominant_regime`, `regime_fraction`, `regimes_present`, `regime_wbar_ratio`: the
//!   regimes and medians of the resampled rows.
//! * `representative_regimes`, `representative_ratio`: the resample's own A, B, C
//!   ([`crate::analysis::verdict::representatives`] on the resample and its peaks).
//! * `verdict`: [`crate::analysis::verdict::resample_verdict`]: the verdict's rules on the
//!   resample (peaks as above, confirmed or not by the resample's dip test against the
//!   null of resampled uniform samples, simulated once per case and only if needed, and by
//!   its bimodality coefficient), without the verdict's own stability bootstrap (a
//!   bootstrap inside each resample would cost B × that bootstrap).
//! * `spearman`, `abs_spearman`, `influence`: the rank correlation (and S1 given data) of
//!   the resampled pairs.
//! * `converged`: the value compares the first `at` samples with the whole run, so the
//!   resample keeps that split (a stratified bootstrap, `stream(seed,
//!   "expect-resample-strata", b)`): its first `at` rows are drawn from the first `at`
//!   samples, the others from the others; the resampled prefix's statistics against the
//!   resample's own, with the half-widths of the full run's 95 % bands (the band's width is
//!   an estimate of the sampling spread, not re-estimated per resample: that would need a
//!   bootstrap inside each resample). A plain resample of all n rows would mix the prefix
//!   with the rest and so could not see a prefix that differs from it.
//! * `extremes_ratio`: no probability. A resample cannot hold a value outside the sample's
//!   range, so its max/min is never above the sample's and equals it in about 40 % of the
//!   resamples (the naive bootstrap of an extreme is inconsistent): the share would say
//!   nothing about another run's extremes.

use super::super::resample::Groups;
use super::super::verdict::{Verdict, representatives, resample_verdict};
use super::super::{modes, resample_modes, sensitivity};
use super::{
    CaseData, Expectation, Measure, band_distance, converged_bands, regime_median,
    representative_ratio, statistic,
};
use crate::rng::{open01, stream};
use rayon::prelude::*;
use std::sync::OnceLock;

/// Why `extremes_ratio` has no pass probability.
const EXTREMES_WHY: &str = "a bootstrap resample cannot hold a value outside the sample's range, so its max/min is never above the sample's (and equals it in about 40 % of resamples): the resamples say nothing about another run's extremes";

/// How a row is recomputed on a resample.
enum Plan<'a> {
    /// Not resampled: why.
    Not(String),
    /// A number from the resample, compared with the band.
    Number(&'a Expectation, Option<usize>),
    /// The verdict, compared with `equals`.
    Verdict(Verdict),
}

/// One pass probability per row (`rows` all measured on case `c`), or why a row has none.
pub(super) fn probabilities(
    rows: &[&Expectation],
    c: &CaseData,
    resamples: usize,
) -> Vec<Result<f64, String>> {
    let plans = plans(rows, c);
    if plans.iter().all(|p| matches!(p, Plan::Not(_))) {
        return plans
            .into_iter()
            .map(|p| match p {
                Plan::Not(why) => Err(why),
                _ => unreachable!("all are Not"),
            })
            .collect();
    }
    let case = Case::new(rows, &plans, c);
    let passes: Vec<Vec<bool>> = (0..resamples as u64)
        .into_par_iter()
        .map(|b| {
            let mut r = case.draw(b);
            plans
                .iter()
                .zip(&case.bands)
                .zip(&case.col_groups)
                .map(|((plan, band), groups)| match plan {
                    Plan::Not(_) => false,
                    Plan::Verdict(want) => r.verdict(&case) == *want,
                    Plan::Number(e, j) => r
                        .value(&case, e, *j, band.as_deref(), groups.as_ref())
                        .is_some_and(|v| e.band.contains(v)),
                })
                .collect()
        })
        .collect();
    plans
        .into_iter()
        .enumerate()
        .map(|(k, p)| match p {
            Plan::Not(why) => Err(why),
            _ => {
                let count = passes.iter().filter(|v| v[k]).count();
                Ok(count as f64 / resamples as f64)
            }
        })
        .collect()
}

/// The measures that count a resample's peaks.
fn counts_peaks(m: &Measure) -> bool {
    matches!(
        m,
        Measure::Modes
            | Measure::ValleyRatio
            | Measure::RepresentativeRegimes
            | Measure::RepresentativeRatio
            | Measure::Verdict
    )
}

/// How each row is recomputed on a resample, or why it is not.
fn plans<'a>(rows: &[&'a Expectation], c: &CaseData) -> Vec<Plan<'a>> {
    let s = c.samples;
    let n = s.response.len();
    let h = c.analysis.kde.bandwidth;
    let usable_h = h.is_finite() && h > 0.0;
    let column = |v: &str| -> Option<usize> {
        if v == "e" {
            s.e.as_ref().map(|_| usize::MAX)
        } else {
            s.names.iter().position(|x| x == v)
        }
    };
    rows.iter()
        .map(|e| {
            if n < 2 {
                return Plan::Not(format!("{n} sample(s): nothing to resample"));
            }
            if counts_peaks(&e.measure) && !usable_h {
                return Plan::Not(
                    "the pdf has no usable bandwidth to count a resample's peaks".into(),
                );
            }
            match &e.measure {
                Measure::ExtremesRatio => Plan::Not(EXTREMES_WHY.into()),
                Measure::Verdict => match e.band.equals.as_deref().map(Verdict::parse) {
                    Some(Some(w)) => Plan::Verdict(w),
                    Some(None) => Plan::Not("`equals` is not a verdict".into()),
                    None => Plan::Not("no verdict to compare with".into()),
                },
                Measure::Spearman(v) | Measure::AbsSpearman(v) | Measure::Influence(v) => {
                    match column(v) {
                        Some(j) => Plan::Number(e, Some(j)),
                        None => Plan::Not(format!("no column {v:?}")),
                    }
                }
                _ => Plan::Number(e, None),
            }
        })
        .collect()
}

/// What every resample of a case shares: the samples and settings, whether peaks are
/// counted, the dip test's null (simulated once, and only if a resample asks), the full
/// run's converged bands of each row that needs them, and the value groups of the
/// response and of each column a rank correlation needs (a resample's sorted values and
/// ranks then follow by counting, bit for bit those of sorting it, `super::super::
/// resample`; None where a value is not finite: sorted then).
struct Case<'a> {
    s: &'a crate::analysis::Samples,
    st: &'a crate::analysis::AnalysisSettings,
    h: f64,
    needs_peaks: bool,
    dip_null: OnceLock<modes::DipNull>,
    bands: Vec<Option<Vec<[f64; 3]>>>,
    y_groups: Option<Groups>,
    col_groups: Vec<Option<Groups>>,
    /// The full sample's motion rule (`motion_groups`), reused by every resample.
    motion_separated: Option<bool>,
}

impl<'a> Case<'a> {
    fn new(rows: &[&Expectation], plans: &[Plan], c: &'a CaseData) -> Case<'a> {
        let s = c.samples;
        let st = c.settings;
        let needs_peaks = rows
            .iter()
            .zip(plans)
            .any(|(e, p)| !matches!(p, Plan::Not(_)) && counts_peaks(&e.measure));
        let bands = rows
            .iter()
            .map(|e| match &e.measure {
                Measure::Converged { statistics, .. } => {
                    Some(converged_bands(&s.response, statistics, st))
                }
                _ => None,
            })
            .collect();
        let col_groups = plans
            .iter()
            .map(|p| match p {
                Plan::Number(_, Some(j)) => Groups::new(column(s, *j)),
                _ => None,
            })
            .collect();
        Case {
            s,
            st,
            h: c.analysis.kde.bandwidth,
            needs_peaks,
            dip_null: OnceLock::new(),
            bands,
            y_groups: Groups::new(&s.response),
            col_groups,
            motion_separated: c.analysis.motion.as_ref().map(|g| g.separated),
        }
    }

    /// The dip test's p-value of a resample `y` (against resampled uniform samples).
    fn dip_p(&self, y: &[f64]) -> f64 {
        let n = self.s.response.len();
        self.dip_null
            .get_or_init(|| modes::DipNull::resampled(n, self.st.dip_simulations, self.st.seed))
            .p_value(modes::dip(y))
    }

    /// Resample b: n rows drawn with replacement (`stream(seed, "expect-resample", b)`),
    /// their response and regimes, and their KDE's peaks when a row counts them.
    fn draw(&self, b: u64) -> Drawn<'a> {
        let s = self.s;
        let n = s.response.len();
        let mut rng = stream(self.st.seed, "expect-resample", b);
        let pick: Vec<usize> = (0..n)
            .map(|_| ((open01(&mut rng) * n as f64) as usize).min(n - 1))
            .collect();
        let y: Vec<f64> = pick.iter().map(|&i| s.response[i]).collect();
        let regimes: Option<Vec<&str>> = s
            .regimes
            .as_ref()
            .map(|r| pick.iter().map(|&i| r[i].as_str()).collect());
        // the KDE sorts its values: given them sorted (by counting), it sorts nothing
        let mut counts = Vec::new();
        let reflect = s.regimes.is_some();
        let peaks = if self.needs_peaks {
            match &self.y_groups {
                Some(g) => {
                    let mut sorted_y = Vec::new();
                    g.sorted(&pick, &mut counts, &mut sorted_y);
                    resample_modes(self.st, self.h, reflect, &sorted_y)
                }
                None => resample_modes(self.st, self.h, reflect, &y),
            }
        } else {
            None
        };
        Drawn {
            b,
            pick,
            y,
            regimes,
            peaks,
            counts,
        }
    }
}

/// Column j of the samples (`usize::MAX`: e, or the response without e).
fn column(s: &crate::analysis::Samples, j: usize) -> &[f64] {
    if j == usize::MAX {
        s.e.as_ref().map_or(&s.response, |e| e)
    } else {
        &s.inputs[j]
    }
}

/// One resample of a case: which rows it drew, their response and regimes, their peaks.
struct Drawn<'a> {
    b: u64,
    pick: Vec<usize>,
    y: Vec<f64>,
    regimes: Option<Vec<&'a str>>,
    peaks: Option<modes::ModeAnalysis>,
    counts: Vec<u32>,
}

impl Drawn<'_> {
    /// The share of the resample in regime `r`.
    fn fraction(&self, r: &str) -> f64 {
        let n = self.y.len();
        self.regimes.as_ref().map_or(0.0, |g| {
            g.iter().filter(|x| **x == r).count() as f64 / n as f64
        })
    }

    /// The resample's own representatives (positions in the resample).
    fn reps(&self) -> Vec<usize> {
        self.peaks
            .as_ref()
            .map(|m| representatives(&self.y, m))
            .unwrap_or_default()
            .into_iter()
            .map(|(_, _, i)| i)
            .collect()
    }

    /// The verdict's rules on the resample.
    fn verdict(&self, case: &Case) -> Verdict {
        let count = self.peaks.as_ref().map_or(0, |m| m.count);
        resample_verdict(
            &case.st.verdict,
            &self.y,
            self.regimes.as_deref(),
            case.motion_separated,
            count,
            &|y| case.dip_p(y),
        )
    }

    /// A row's measure on the resample (`j`: the column of a rank correlation, `band`:
    /// the full run's converged bands, `groups`: the column's value groups).
    fn value(
        &mut self,
        case: &Case,
        e: &Expectation,
        j: Option<usize>,
        band: Option<&[[f64; 3]]>,
        groups: Option<&Groups>,
    ) -> Option<f64> {
        match &e.measure {
            Measure::Modes => self.peaks.as_ref().map(|m| m.count as f64),
            // one peak: no valley, no value (outside any band), as in the measure on the
            // whole sample
            Measure::ValleyRatio => self.peaks.as_ref().and_then(|m| m.valley_ratio),
            Measure::DominantRegime => Some(
                crate::dynamics::Regime::NAMES
                    .iter()
                    .map(|r| self.fraction(r))
                    .fold(0.0, f64::max),
            ),
            Measure::RegimeFraction(r) => Some(self.fraction(r)),
            Measure::RegimesPresent(v) => Some(
                v.iter()
                    .map(|r| self.fraction(r))
                    .fold(f64::INFINITY, f64::min),
            ),
            Measure::RegimeWbarRatio { high, low } => self.regimes.as_ref().and_then(|g| {
                Some(regime_median(&self.y, g, high)? / regime_median(&self.y, g, low)?)
            }),
            Measure::RepresentativeRegimes => {
                let mut r: Vec<&str> = self
                    .reps()
                    .iter()
                    .map(|i| self.regimes.as_ref().map_or("", |g| g[*i]))
                    .collect();
                r.sort_unstable();
                r.dedup();
                Some(r.len() as f64)
            }
            Measure::RepresentativeRatio => {
                let w: Vec<f64> = self.reps().iter().map(|i| self.y[*i]).collect();
                representative_ratio(&w)
            }
            Measure::Spearman(_) | Measure::AbsSpearman(_) | Measure::Influence(_) => {
                Some(self.correlation(case, &e.measure, j.unwrap_or(0), groups))
            }
            Measure::Converged { at, statistics, .. } => {
                Some(self.converged(case, *at, statistics, band.unwrap_or(&[])))
            }
            Measure::ExtremesRatio | Measure::Verdict => None,
        }
    }

    /// Spearman's ρ of column j with the response on the resample (its magnitude, or the
    /// influence, as the measure asks); the ranks by counting when both have value groups
    /// (the same as `spearman`'s).
    fn correlation(&mut self, case: &Case, m: &Measure, j: usize, gx: Option<&Groups>) -> f64 {
        let x: Vec<f64> = self.pick.iter().map(|&i| column(case.s, j)[i]).collect();
        let rho = match (gx, &case.y_groups) {
            (Some(gx), Some(gy)) => {
                let (mut rx, mut ry) = (Vec::new(), Vec::new());
                gx.ranks(&self.pick, &mut self.counts, &mut rx);
                gy.ranks(&self.pick, &mut self.counts, &mut ry);
                sensitivity::pearson(&rx, &ry)
            }
            _ => sensitivity::spearman(&x, &self.y),
        };
        match m {
            Measure::Spearman(_) => rho,
            Measure::AbsSpearman(_) => rho.abs(),
            _ => {
                let s1 = sensitivity::s1_given_data(&x, &self.y, None);
                rho.abs().max(if s1.is_finite() { s1 } else { 0.0 })
            }
        }
    }

    /// The convergence measure on a stratified resample (`stream(seed,
    /// "expect-resample-strata", b)`: its first `at` rows from the first `at` samples, the
    /// others from the others): the resampled prefix's statistics against the resample's
    /// own, in half-widths of the full run's bands `full`.
    fn converged(
        &mut self,
        case: &Case,
        at: usize,
        statistics: &[super::Statistic],
        full: &[[f64; 3]],
    ) -> f64 {
        let response = &case.s.response;
        let n = response.len();
        let at = at.min(n);
        let mut rng = stream(case.st.seed, "expect-resample-strata", self.b);
        let mut idraw = |lo: usize, hi: usize| {
            let m = hi - lo;
            lo + ((open01(&mut rng) * m as f64) as usize).min(m - 1)
        };
        let picks: Vec<usize> = (0..n)
            .map(|i| if i < at { idraw(0, at) } else { idraw(at, n) })
            .collect();
        let (all, pre) = match &case.y_groups {
            // the two sorted vectors by counting
            Some(g) => {
                let (mut all, mut pre) = (Vec::new(), Vec::new());
                g.sorted(&picks, &mut self.counts, &mut all);
                g.sorted(&picks[..at], &mut self.counts, &mut pre);
                (all, pre)
            }
            None => {
                let mut all: Vec<f64> = picks.iter().map(|&i| response[i]).collect();
                let mut pre = all[..at].to_vec();
                pre.sort_by(f64::total_cmp);
                all.sort_by(f64::total_cmp);
                (all, pre)
            }
        };
        statistics
            .iter()
            .zip(full)
            .fold(0.0f64, |worst, (k, [r, lo, hi])| {
                let rb = statistic(&all, *k);
                let v = statistic(&pre, *k);
                worst.max(band_distance(v, rb, rb - (r - lo), rb + (hi - r)))
            })
    }
}
