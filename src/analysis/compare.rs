//! One case of two runs side by side (`wearwork compare`): the two-sample tests of W̄,
//! the quantile shifts with bootstrap intervals, the regime shares with their tests, the
//! verdicts, peaks and sensitivity rankings. Pure: the two runs' analysed samples in, a
//! [`CaseComparison`] out; which of its tests count as "moved" at which level is decided
//! over every case at once by the gate ([`gate`]: a Bonferroni family), which also makes
//! compare.json's [`Comparison`].
//!
//! **Pairing.** Two runs with the same design and seed draw the same inputs for the same
//! sample index (common random numbers); then sample i of A and sample i of B differ only
//! by what changed between the runs, and the per-sample difference is far more sensitive
//! than two independent samples. This is checked, not assumed ([`pairing`]): same design,
//! same seed, the same random variables, and every input of every index successful in
//! both runs equal (as saved). Paired runs get the Wilcoxon signed-rank test of the
//! per-sample differences and McNemar's test of each regime; the Kolmogorov–Smirnov test
//! (which ignores the pairing; under common random numbers it is conservative) and the
//! independent quantile shifts are reported for every pair of runs.

mod gate;

pub use gate::{
    COMPARE_FORMAT, ChangeKind, Changed, Compared, Comparison, KeyChange, RunInfo, gate,
};

use super::twosample::{self, Shift, TestResult};
use super::verdict::Verdict;
use super::{CaseAnalysis, Samples};
use serde::Serialize;

/// Bootstrap resamples of the quantile-shift intervals.
pub const SHIFT_RESAMPLES: usize = 1000;

/// Coverage of the quantile-shift intervals.
pub const SHIFT_COVERAGE: f64 = 0.95;

/// What one run of a case is (its identity as saved).
#[derive(Debug, Clone, Copy)]
pub struct Side<'a> {
    /// Its successful samples.
    pub samples: &'a Samples,
    /// Its analysis.
    pub analysis: &'a CaseAnalysis,
    /// The sampling design (`mc`, `sobol`, …).
    pub design: &'a str,
    /// The sampling seed.
    pub seed: u64,
}

/// Whether the two runs of a case share their inputs sample by sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pairing {
    /// True when every shared index has the same inputs in both runs.
    pub paired: bool,
    /// Indices successful in both runs (the pairs, when paired).
    pub shared: usize,
    /// Why (in words).
    pub reason: String,
}

/// The two runs' shares of one motion regime.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegimeChange {
    /// The regime's name.
    pub regime: String,
    /// Its share of A's successful samples.
    pub a: f64,
    /// Its share of B's.
    pub b: f64,
    /// The test of the change (McNemar when paired, else the two-proportion z test).
    pub test: Option<TestResult>,
}

/// A KDE curve (grid in the response's unit, density per unit).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Curve {
    /// Grid.
    pub x: Vec<f64>,
    /// Density.
    pub y: Vec<f64>,
}

/// One case of two runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseComparison {
    /// The case.
    pub case: String,
    /// Successful samples of A and B.
    pub samples: (usize, usize),
    /// Failed samples of A and B.
    pub failed: (usize, usize),
    /// Whether the runs share their inputs.
    pub pairing: Pairing,
    /// Kolmogorov–Smirnov test of A's W̄ against B's (all successful samples).
    pub ks: Option<TestResult>,
    /// Wilcoxon signed-rank test of the paired differences (paired runs only).
    pub paired_test: Option<TestResult>,
    /// Shifts of the 5/50/95 % quantiles and of the mean, independent bootstrap.
    pub shifts: Vec<Shift>,
    /// The same over the shared samples, paired bootstrap (paired runs only).
    pub paired_shifts: Vec<Shift>,
    /// The verdicts of A and B.
    pub verdict: (Verdict, Verdict),
    /// Peaks of the pdf in A and B.
    pub modes: (usize, usize),
    /// The peaks' positions in A and B (the response's unit).
    pub peaks: (Vec<f64>, Vec<f64>),
    /// Every regime present in either run, in the analysis' order.
    pub regimes: Vec<RegimeChange>,
    /// The variables by decreasing |Spearman ρ| in A and B.
    pub ranking: (Vec<String>, Vec<String>),
    /// The KDE of each run (what the overlay figure draws; not in compare.json).
    #[serde(skip)]
    pub kde: (Curve, Curve),
}

/// Whether `a` and `b` share their inputs index by index, and the positions of the shared
/// indices in each ([`Samples`] rows are in index order).
pub fn pairing(a: Side, b: Side) -> (Pairing, Vec<(usize, usize)>) {
    let (sa, sb) = (a.samples, b.samples);
    let mut pos = Vec::new();
    let (mut i, mut j) = (0, 0);
    while i < sa.index.len() && j < sb.index.len() {
        match sa.index[i].cmp(&sb.index[j]) {
            std::cmp::Ordering::Less => i += 1,
            std::cmp::Ordering::Greater => j += 1,
            std::cmp::Ordering::Equal => {
                pos.push((i, j));
                i += 1;
                j += 1;
            }
        }
    }
    let shared = pos.len();
    let no = |reason: String| {
        (
            Pairing {
                paired: false,
                shared,
                reason,
            },
            Vec::new(),
        )
    };
    if a.design != b.design {
        return no(format!(
            "the designs differ ({} and {})",
            a.design, b.design
        ));
    }
    if a.seed != b.seed {
        return no(format!("the seeds differ ({} and {})", a.seed, b.seed));
    }
    if sa.names != sb.names {
        return no(format!(
            "the random variables differ ({} and {})",
            list(&sa.names),
            list(&sb.names)
        ));
    }
    if shared == 0 {
        return no("no sample index is successful in both runs".into());
    }
    for &(i, j) in &pos {
        for (k, name) in sa.names.iter().enumerate() {
            let (x, y) = (sa.inputs[k][i], sb.inputs[k][j]);
            if x != y {
                return no(format!(
                    "the inputs differ: sample {} has {name} = {x} in A and {y} in B",
                    sa.index[i]
                ));
            }
        }
    }
    (
        Pairing {
            paired: true,
            shared,
            reason: format!(
                "same design ({}), seed ({}) and inputs for the {shared} samples successful in both runs",
                a.design, a.seed
            ),
        },
        pos,
    )
}

fn list(names: &[String]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

/// The variables by decreasing |Spearman ρ| (ties and NaN last, in the study's order).
pub fn ranking(a: &CaseAnalysis) -> Vec<String> {
    let mut v: Vec<(&str, f64)> = a
        .sensitivity
        .iter()
        .map(|s| {
            (
                s.variable.as_str(),
                if s.spearman.is_finite() {
                    s.spearman.abs()
                } else {
                    -1.0
                },
            )
        })
        .collect();
    v.sort_by(|x, y| y.1.total_cmp(&x.1));
    v.into_iter().map(|(n, _)| n.to_string()).collect()
}

/// Compare one case of two runs; `seed` keys the bootstrap of the intervals.
pub fn compare_case(case: &str, a: Side, b: Side, seed: u64) -> CaseComparison {
    let (sa, sb) = (a.samples, b.samples);
    let (pairing, pos) = pairing(a, b);
    let ks = twosample::ks_2samp(&sa.response, &sb.response);
    let shifts = twosample::quantile_shifts(
        &sa.response,
        &sb.response,
        false,
        SHIFT_RESAMPLES,
        SHIFT_COVERAGE,
        seed,
    );
    let (mut paired_test, mut paired_shifts) = (None, Vec::new());
    if pairing.paired {
        let ya: Vec<f64> = pos.iter().map(|&(i, _)| sa.response[i]).collect();
        let yb: Vec<f64> = pos.iter().map(|&(_, j)| sb.response[j]).collect();
        let d: Vec<f64> = ya.iter().zip(&yb).map(|(x, y)| y - x).collect();
        paired_test = twosample::wilcoxon_signed_rank(&d);
        paired_shifts =
            twosample::quantile_shifts(&ya, &yb, true, SHIFT_RESAMPLES, SHIFT_COVERAGE, seed);
    }
    let regimes = match (&sa.regimes, &sb.regimes) {
        (Some(ra), Some(rb)) => super::REGIMES
            .iter()
            .filter(|g| ra.iter().chain(rb).any(|r| r == *g))
            .map(|g| {
                let xa = ra.iter().filter(|r| r == g).count();
                let xb = rb.iter().filter(|r| r == g).count();
                let test = if pairing.paired {
                    let (mut yes_no, mut no_yes) = (0u64, 0u64);
                    for &(i, j) in &pos {
                        match (&ra[i] == g, &rb[j] == g) {
                            (true, false) => yes_no += 1,
                            (false, true) => no_yes += 1,
                            _ => {}
                        }
                    }
                    Some(twosample::mcnemar(yes_no, no_yes, pos.len()))
                } else {
                    twosample::two_proportions(xa, ra.len(), xb, rb.len())
                };
                let share = |x: usize, n: usize| if n == 0 { 0.0 } else { x as f64 / n as f64 };
                RegimeChange {
                    regime: g.to_string(),
                    a: share(xa, ra.len()),
                    b: share(xb, rb.len()),
                    test,
                }
            })
            .collect(),
        _ => Vec::new(),
    };
    let curve = |c: &CaseAnalysis| Curve {
        x: c.kde.grid.clone(),
        y: c.kde.density.clone(),
    };
    CaseComparison {
        case: case.to_string(),
        samples: (sa.response.len(), sb.response.len()),
        failed: (sa.failed, sb.failed),
        pairing,
        ks,
        paired_test,
        shifts,
        paired_shifts,
        verdict: (a.analysis.verdict, b.analysis.verdict),
        modes: (a.analysis.modes, b.analysis.modes),
        peaks: (
            a.analysis.peaks.iter().map(|p| p.x).collect(),
            b.analysis.peaks.iter().map(|p| p.x).collect(),
        ),
        regimes,
        ranking: (ranking(a.analysis), ranking(b.analysis)),
        kde: (curve(a.analysis), curve(b.analysis)),
    }
}

impl CaseComparison {
    /// Every test of the case that counts in the family of `compare` (W̄ and regimes), with
    /// what it tests in words.
    pub fn tests(&self) -> Vec<(String, &TestResult)> {
        let mut v = Vec::new();
        if let Some(t) = &self.ks {
            v.push(("the distribution of W̄".to_string(), t));
        }
        if let Some(t) = &self.paired_test {
            v.push(("W̄ sample by sample".to_string(), t));
        }
        for r in &self.regimes {
            if let Some(t) = &r.test {
                v.push((format!("the share of {}", r.regime.replace('_', " ")), t));
            }
        }
        v
    }
}
