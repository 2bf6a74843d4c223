//! Statistics of a case's samples: pdf of W̄, modes, dispersion, regimes and verdict,
//! sensitivity, convergence. Pure functions: arrays in, results out.

pub mod batch_se;
pub mod compare;
pub mod convergence;
pub mod digits;
pub mod expect;
pub mod limits_text;
pub mod modes;
pub mod nullable;
pub mod pdf;
pub mod planning;
pub mod realisation;
pub mod resample;
pub mod sensitivity;
pub mod spectrum;
pub mod stats;
pub mod step;
pub mod twosample;
pub mod verdict;
pub mod whirl;
pub mod words;

use crate::dynamics::Regime;
use pdf::Bandwidth;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use verdict::VerdictRules;

/// Study settings of the analysis (`analysis:` in a study file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisSettings {
    /// KDE bandwidth: `isj` (Botev's improved Sheather–Jones, resolves multimodal pdfs),
    /// `silverman`, `scott`, or `{fixed: VALUE}` (mW).
    #[serde(default = "default_bandwidth")]
    pub bandwidth: Bandwidth,
    /// Points of the KDE grid.
    #[serde(default = "default_grid")]
    pub grid_points: usize,
    /// Histogram bins (default: Freedman–Diaconis).
    #[serde(default)]
    pub histogram_bins: Option<usize>,
    /// A KDE peak counts as a mode when its prominence is at least this fraction of the
    /// highest density.
    #[serde(default = "default_prominence")]
    pub prominence: f64,
    /// Uniform samples simulated for the p-value of Hartigan's dip test.
    #[serde(default = "default_dip")]
    pub dip_simulations: usize,
    /// Bootstrap resamples for confidence intervals and convergence bands.
    #[serde(default = "default_bootstrap")]
    pub bootstrap: usize,
    /// Seed of the analysis' own randomness (bootstrap, dip p-value).
    #[serde(default)]
    pub seed: u64,
    /// Rules of the suitable / unsuitable verdict (`analysis.verdict`).
    #[serde(default)]
    pub verdict: VerdictRules,
    /// The largest batch-means standard error of a sample's W̄ over its averaging window,
    /// in % of W̄ (`analysis.batch_se_max_pct`, > 0; docs/MODEL.md §4.1a): a sample above
    /// it is flagged in the report (its window may be too short for its W̄). Here, not
    /// under `time:` (the window) nor `regimes:` (the motion): it judges the samples'
    /// statistics, changes no sample (the saved samples stay valid when it changes), and
    /// is read where the other statistics' settings are.
    #[serde(default = "default_batch_se_max_pct")]
    pub batch_se_max_pct: f64,
}

fn default_batch_se_max_pct() -> f64 {
    5.0
}

fn default_bandwidth() -> Bandwidth {
    Bandwidth::Isj
}
fn default_grid() -> usize {
    512
}
fn default_prominence() -> f64 {
    0.05
}
fn default_dip() -> usize {
    1000
}
fn default_bootstrap() -> usize {
    500
}

impl Default for AnalysisSettings {
    fn default() -> Self {
        AnalysisSettings {
            bandwidth: default_bandwidth(),
            grid_points: default_grid(),
            histogram_bins: None,
            prominence: default_prominence(),
            dip_simulations: default_dip(),
            bootstrap: default_bootstrap(),
            seed: 0,
            verdict: VerdictRules::default(),
            batch_se_max_pct: default_batch_se_max_pct(),
        }
    }
}

/// The samples of one case, as the analysis sees them (successful samples, index order).
#[derive(Debug, Clone, Default)]
pub struct Samples {
    /// Sample index in the run of each row.
    pub index: Vec<u64>,
    /// Random-variable names (as the study writes them) and their columns (each in its
    /// display unit: lengths in mm, angles in °, …).
    pub names: Vec<String>,
    /// One column per variable (`inputs[j][i]`: variable j of row i), in `names` order.
    pub inputs: Vec<Vec<f64>>,
    /// Eccentricity e (mm), when the model has one.
    pub e: Option<Vec<f64>>,
    /// The response: W̄ in mW (or an analytic model's output).
    pub response: Vec<f64>,
    /// Motion regime per sample, when the model has one.
    pub regimes: Option<Vec<String>>,
    /// Each sample's motion features (empty: not known, e.g. a model without motion;
    /// the verdict's motion rule `motion_groups` reads them).
    pub motion: verdict::MotionColumns,
    /// Samples of the case that failed to simulate (not in the columns above).
    pub failed: usize,
    /// The first failed sample's error message, if any.
    pub first_error: Option<String>,
    /// A random drive's force realisations per parameter set R (each row a run when R ≥
    /// 2, the verdict's reasons then count runs); 0 or 1: each row is a sample.
    pub runs_per_set: usize,
}

impl Samples {
    /// What a row is, in words: a sample, or a run (R ≥ 2 realisations per set).
    pub fn rows(&self) -> verdict::Rows {
        verdict::Rows::per_set(self.runs_per_set as u64)
    }
}

/// Sensitivity of the response to one variable. A value that is not a finite number is
/// written null in summary.json and read back as NaN ([`nullable`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariableSensitivity {
    /// Variable name (`e` for the derived eccentricity).
    pub variable: String,
    /// Spearman's rank correlation ρ of the response with the variable.
    #[serde(deserialize_with = "nullable::f64")]
    pub spearman: f64,
    /// 95 % percentile-bootstrap interval.
    #[serde(deserialize_with = "nullable::pair")]
    pub spearman_ci: (f64, f64),
    /// Partial rank correlation (NaN, i.e. null, for the derived e).
    #[serde(deserialize_with = "nullable::f64")]
    pub prcc: f64,
    /// First-order Sobol index from the given sample (binning estimator).
    #[serde(deserialize_with = "nullable::f64")]
    pub s1: f64,
    /// From a Saltelli design, when the run has one.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "nullable::some"
    )]
    pub s1_saltelli: Option<f64>,
    /// 95 % percentile-bootstrap interval of the Saltelli S1.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "nullable::some_pair"
    )]
    pub s1_ci: Option<(f64, f64)>,
    /// Jansen total-effect index ST, from a Saltelli design.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "nullable::some"
    )]
    pub st: Option<f64>,
    /// 95 % percentile-bootstrap interval of ST.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "nullable::some_pair"
    )]
    pub st_ci: Option<(f64, f64)>,
}

/// The fraction of a case's samples in each motion regime, by regime (listed, and
/// written, in alphabetical order of the names: [`Regime`]'s order).
pub type RegimeShares = BTreeMap<Regime, f64>;

/// Everything the analysis says about a case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseAnalysis {
    /// The verdict ([`verdict::decide`]).
    pub verdict: verdict::Verdict,
    /// Each verdict rule's value, threshold and outcome.
    pub reasons: Vec<verdict::RuleOutcome>,
    /// The verdict's rule parameters: values, defaults, source (not in summary.json).
    pub rule_settings: Vec<verdict::RuleSetting>,
    /// The motion rule's evidence per feature (None without motion features; not in
    /// summary.json).
    pub motion: Option<verdict::MotionGroups>,
    /// Number of modes of the KDE.
    pub modes: usize,
    /// The retained modes of the KDE, ascending W̄.
    pub peaks: Vec<modes::Peak>,
    /// Deepest valley between consecutive modes / lower peak density (None with < 2 modes).
    pub valley_ratio: Option<f64>,
    /// Sarle's bimodality coefficient (> 5/9 suggests bimodality); the verdict's rule
    /// `peaks_unconfirmed` reads it with the dip test.
    pub bimodality_coefficient: f64,
    /// Hartigan's dip statistic D.
    pub dip: f64,
    /// Simulated p-value of the dip against the uniform null.
    pub dip_p_value: f64,
    /// max / min of the response (∞ if min ≤ 0).
    pub extremes_ratio: f64,
    /// Spread of the response: moments and quantiles.
    pub dispersion: verdict::Dispersion,
    /// Fraction of samples in each motion regime (empty for a model without regimes).
    pub regimes: RegimeShares,
    /// The samples whose motion the report shows (A, B, C, …).
    pub representatives: Vec<verdict::Representative>,
    /// Sensitivity to each random variable (and to e when it varies).
    pub sensitivity: Vec<VariableSensitivity>,
    /// Statistics of the first n samples with bootstrap bands, n = 8, 16, 32, … and M.
    pub convergence: Vec<convergence::ConvergencePoint>,
    /// Histogram of the response.
    pub histogram: pdf::Histogram,
    /// Gaussian kernel density estimate of the response.
    pub kde: pdf::Kde,
    /// The bumps of the KDE below the prominence threshold, not counted as peaks
    /// ([`pdf::shoulders`]; not in summary.json).
    pub shoulders: Vec<pdf::Shoulder>,
}

/// The regime names, in the order the report lists them ([`Regime::NAMES`]).
pub const REGIMES: [&str; 5] = Regime::NAMES;

/// Saltelli runs of a case: f(A), f(B) and f(AB_i) per variable.
pub struct SaltelliRuns {
    /// f(A): response of the A rows, one per base point.
    pub ya: Vec<f64>,
    /// f(B): response of the B rows, one per base point.
    pub yb: Vec<f64>,
    /// f(AB_i): one vector per variable i, one value per base point.
    pub yab: Vec<Vec<f64>>,
}

/// How [`reflect_at_zero`] sums the kernels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum KernelSums {
    /// Each (value, grid point) pair's exponentials, in the data's order: the case's own
    /// KDE.
    Direct,
    /// [`pdf::gauss_sums`] (the kernel truncated at 10 h, each tie counted at once; about
    /// 1e-12 relative from the direct sum): for resamples.
    Recurrence,
}

/// A KDE of a non-negative response (W̄ ≥ 0) whose grid starts below 0: reflected at 0
/// (f̂(x) + f̂(−x) on a grid from 0 to the old end, same number of points), so that the
/// curve neither extends below 0 nor loses the mass the kernel puts there; the sums taken
/// as `sums` says. A KDE whose grid starts at or above 0 (every usual case) is left as it
/// is, bit for bit.
fn reflect_at_zero(kde: &mut pdf::Kde, data: &[f64], sums: KernelSums) {
    let h = kde.bandwidth;
    let (Some(&lo), Some(&hi)) = (kde.grid.first(), kde.grid.last()) else {
        return;
    };
    if lo >= 0.0 || hi <= 0.0 || !(h.is_finite() && h > 0.0) {
        return;
    }
    if data.iter().any(|x| x.is_finite() && *x < 0.0) {
        return;
    }
    let mut xs: Vec<f64> = data.iter().copied().filter(|x| x.is_finite()).collect();
    let m = kde.grid.len().max(2);
    let step = hi / (m - 1) as f64;
    let norm = 1.0 / (xs.len() as f64 * h * (2.0 * std::f64::consts::PI).sqrt());
    kde.grid = (0..m)
        .map(|i| if i == m - 1 { hi } else { step * i as f64 })
        .collect();
    kde.density = match sums {
        KernelSums::Direct => kde
            .grid
            .iter()
            .map(|&g| {
                xs.iter()
                    .map(|&x| {
                        let (a, b) = ((g - x) / h, (g + x) / h);
                        (-0.5 * a * a).exp() + (-0.5 * b * b).exp()
                    })
                    .sum::<f64>()
                    * norm
            })
            .collect(),
        KernelSums::Recurrence => {
            xs.sort_unstable_by(f64::total_cmp);
            let mut density = vec![0.0; m];
            // f̂(g) + f̂(−g): the values and their mirror images (ascending: −x descending)
            pdf::gauss_sums(&xs, 0.0, step, h, &mut density);
            let mirror: Vec<f64> = xs.iter().rev().map(|x| -x).collect();
            pdf::gauss_sums(&mirror, 0.0, step, h, &mut density);
            density.into_iter().map(|v| v * norm).collect()
        }
    };
    kde.method.reflected = true;
}

/// The modes of a resample `r` of a case's response: the KDE with the full sample's
/// bandwidth `h` (no new bandwidth selection: ISJ is the costly part, and on a resample,
/// whose repeated values look like fine structure, it selects smaller bandwidths and so
/// spurious peaks), reflected at 0 as the case's own KDE when `reflect` (a wear-rate
/// model), and its peaks by the study's prominence. None when `h` is not a usable
/// bandwidth. The verdict's stability check and the scorecard's resamples both count a
/// resample's peaks so.
pub fn resample_modes(
    st: &AnalysisSettings,
    h: f64,
    reflect: bool,
    r: &[f64],
) -> Option<modes::ModeAnalysis> {
    if !(h.is_finite() && h > 0.0) {
        return None;
    }
    let mut k = pdf::kde_fixed_fast(r, h, st.grid_points);
    if reflect {
        reflect_at_zero(&mut k, r, KernelSums::Recurrence);
    }
    Some(modes::kde_modes(&k, st.prominence))
}

/// Analyse one case.
pub fn analyse(
    st: &AnalysisSettings,
    s: &Samples,
    saltelli: Option<&SaltelliRuns>,
) -> CaseAnalysis {
    let y = &s.response;
    let mut kde = pdf::kde(y, st.bandwidth, st.grid_points);
    if s.regimes.is_some() {
        reflect_at_zero(&mut kde, y, KernelSums::Direct);
    }
    let histogram = pdf::histogram(y, st.histogram_bins);
    let m = modes::kde_modes(&kde, st.prominence);
    let disp = verdict::dispersion(y);
    let regimes = regime_shares(s);
    let dip = modes::dip(y);
    let bimodality_coefficient = modes::bimodality_coefficient(y);
    let (v, dip_p_value, motion) = decide_case(st, s, &kde, &m, &regimes, &disp, dip);
    CaseAnalysis {
        verdict: v.verdict,
        reasons: v.reasons,
        rule_settings: v.settings,
        motion,
        modes: m.count,
        peaks: m.peaks.clone(),
        valley_ratio: m.valley_ratio,
        bimodality_coefficient,
        dip,
        dip_p_value,
        extremes_ratio: disp.extremes_ratio,
        dispersion: disp,
        regimes,
        representatives: representatives_of(s, &m),
        sensitivity: sensitivity_of(st, s, saltelli),
        convergence: convergence::convergence(y, st.bootstrap, st.seed),
        histogram,
        shoulders: pdf::shoulders(&kde, st.prominence),
        kde,
    }
}

/// The fraction of a case's samples in each regime (every regime, 0 for those none is
/// in; empty for a model without regimes).
fn regime_shares(s: &Samples) -> RegimeShares {
    let Some(r) = &s.regimes else {
        return RegimeShares::new();
    };
    Regime::ALL
        .into_iter()
        .map(|g| {
            let k = r.iter().filter(|x| *x == g.as_str()).count();
            let f = if r.is_empty() {
                0.0
            } else {
                k as f64 / r.len() as f64
            };
            (g, f)
        })
        .collect()
}

/// The verdict on a case ([`verdict::decide`]) with the dip test's p-value of its
/// response (`dip`: its dip statistic): the dip test's null simulated once for the sample
/// and every resample, a resample's mode count by the KDE with the full sample's
/// bandwidth (no new selection).
fn decide_case(
    st: &AnalysisSettings,
    s: &Samples,
    kde: &pdf::Kde,
    m: &modes::ModeAnalysis,
    regimes: &RegimeShares,
    disp: &verdict::Dispersion,
    dip: f64,
) -> (verdict::Decision, f64, Option<verdict::MotionGroups>) {
    let y = &s.response;
    let h = kde.bandwidth;
    let reflect = s.regimes.is_some();
    let count_modes = |r: &[f64]| resample_modes(st, h, reflect, r).map_or(m.count, |x| x.count);
    let gap_range = s.names.iter().position(|n| n == "g").map(|j| {
        let c = &s.inputs[j];
        let lo = c.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = c.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    });
    let n_finite = y.iter().filter(|v| v.is_finite()).count();
    let dip_null = modes::DipNull::new(n_finite, st.dip_simulations, st.seed);
    let dip_p_value = dip_null.p_value(dip);
    // a resample's dip against resamples of uniform samples (their repeated values raise
    // the dip), simulated on the thread pool up front when the sample's own peaks are
    // more than allowed (its resamples' peaks will then decide), else only if a resample
    // asks (the first one simulates it on its own thread, which must not wait on the
    // pool it is a task of; the same null bit for bit either way)
    let resample_null = std::sync::OnceLock::new();
    if st.bootstrap > 0 && n_finite > 0 && m.count > st.verdict.max_modes {
        let _ = resample_null.set(modes::DipNull::resampled_parallel(
            n_finite,
            st.dip_simulations,
            st.seed,
        ));
    }
    let resample_dip_p = |r: &[f64]| {
        resample_null
            .get_or_init(|| match n_finite {
                0 => modes::DipNull::new(0, 0, st.seed),
                n => modes::DipNull::resampled(n, st.dip_simulations, st.seed),
            })
            .p_value(modes::dip(r))
    };
    // the motion rule: each feature's dip against the same simulated null as W̄'s (a
    // feature with another count of finite values gets its own, simulated once)
    let motion = (!s.motion.is_empty() && s.regimes.is_some()).then(|| {
        let others = std::sync::Mutex::new(BTreeMap::<usize, modes::DipNull>::new());
        let dip_p = |v: &[f64]| {
            if v.len() == n_finite {
                return dip_null.p_value(modes::dip(v));
            }
            let mut o = others.lock().unwrap_or_else(|e| e.into_inner());
            o.entry(v.len())
                .or_insert_with(|| modes::DipNull::new(v.len(), st.dip_simulations, st.seed))
                .p_value(modes::dip(v))
        };
        verdict::motion_groups(
            &s.motion,
            st.verdict.motion_dip_alpha,
            1.0 - st.verdict.min_dominant_regime,
            &dip_p,
        )
    });
    let modes_at = |p: f64| modes::kde_modes(kde, p).count;
    let mut v = verdict::decide(
        &st.verdict,
        m.count,
        regimes,
        disp.extremes_ratio,
        &verdict::DecideInput {
            response: y,
            regimes: s.regimes.as_deref(),
            failed: s.failed,
            first_error: s.first_error.as_deref(),
            runs_per_set: s.runs_per_set,
            gap_range,
            bootstrap: st.bootstrap,
            seed: st.seed,
            dip_p_value,
            bimodality_coefficient: modes::bimodality_coefficient(y),
            bandwidth_fallback: kde.method.fallback,
            resample_dip_p: &resample_dip_p,
            motion: motion.as_ref(),
            modes_at: Some(&modes_at),
            prominence: st.prominence,
        },
        &count_modes,
    );
    v.settings = verdict::rule_settings(&st.verdict, st.prominence, motion.is_some());
    (v, dip_p_value, motion)
}

/// The samples whose motion the report shows ([`verdict::representatives`]), with their
/// index, W̄, regime and inputs.
fn representatives_of(s: &Samples, m: &modes::ModeAnalysis) -> Vec<verdict::Representative> {
    let y = &s.response;
    verdict::representatives(y, m)
        .into_iter()
        .map(|(label, role, i)| verdict::Representative {
            label,
            role,
            index: s.index.get(i).copied().unwrap_or(0),
            wbar: y[i],
            regime: s
                .regimes
                .as_ref()
                .and_then(|r| r.get(i).cloned())
                .unwrap_or_default(),
            inputs: s
                .names
                .iter()
                .zip(&s.inputs)
                .map(|(n, c)| (n.clone(), c[i]))
                .collect(),
        })
        .collect()
}

/// The sensitivity of the response to every random variable, then to e when it varies:
/// Spearman's ρ with the intervals of one joint bootstrap of the rows, PRCC, the
/// given-data S1, and the Saltelli indices of a Saltelli design.
fn sensitivity_of(
    st: &AnalysisSettings,
    s: &Samples,
    saltelli: Option<&SaltelliRuns>,
) -> Vec<VariableSensitivity> {
    let y = &s.response;
    let prcc = sensitivity::prcc(&s.inputs, y);
    let salt = saltelli
        .map(|r| sensitivity::saltelli_indices(&r.ya, &r.yb, &r.yab, st.bootstrap, 0.95, st.seed));
    // the Spearman intervals of every variable (and e when it varies) from one joint
    // bootstrap of the rows, on the thread pool
    let e_varies =
        s.e.as_ref()
            .is_some_and(|e| e.iter().any(|v| (v - e[0]).abs() > 0.0));
    let mut columns: Vec<&[f64]> = s.inputs.iter().map(Vec::as_slice).collect();
    if let (true, Some(e)) = (e_varies, &s.e) {
        columns.push(e);
    }
    let cis = sensitivity::spearman_cis(&columns, y, st.bootstrap, 0.95, st.seed);
    // one task per variable on the thread pool, in order
    use rayon::prelude::*;
    let mut sens: Vec<VariableSensitivity> = s
        .names
        .par_iter()
        .zip(s.inputs.par_iter())
        .enumerate()
        .map(|(j, (name, x))| {
            let si = salt.as_ref().and_then(|v| v.get(j));
            VariableSensitivity {
                variable: name.clone(),
                spearman: sensitivity::spearman(x, y),
                spearman_ci: cis[j],
                prcc: prcc.get(j).copied().unwrap_or(f64::NAN),
                s1: sensitivity::s1_given_data(x, y, None),
                s1_saltelli: si.map(|i| i.s1),
                s1_ci: si.map(|i| i.s1_ci),
                st: si.map(|i| i.st),
                st_ci: si.map(|i| i.st_ci),
            }
        })
        .collect();
    if let Some(e) = &s.e
        && e_varies
    {
        sens.push(VariableSensitivity {
            variable: "e".into(),
            spearman: sensitivity::spearman(e, y),
            spearman_ci: cis[s.inputs.len()],
            prcc: f64::NAN,
            s1: sensitivity::s1_given_data(e, y, None),
            s1_saltelli: None,
            s1_ci: None,
            st: None,
            st_ci: None,
        });
    }
    sens
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{open01, stream};

    /// A wear-rate-like sample: two groups of W̄ near 0 (so that the KDE is reflected at
    /// 0), two inputs, regimes.
    fn samples(n: usize) -> Samples {
        let mut rng = stream(31, "test-analyse", 0);
        let (mut a, mut b, mut y, mut g) = (vec![], vec![], vec![], vec![]);
        for i in 0..n {
            let u = open01(&mut rng);
            let v = open01(&mut rng);
            a.push(u);
            b.push(v);
            y.push(if u < 0.4 { 0.2 * v } else { 3.0 + v });
            g.push(if i % 7 == 0 { "impacting" } else { "rubbing" }.to_string());
        }
        Samples {
            index: (0..n as u64).collect(),
            names: vec!["a".into(), "b".into()],
            inputs: vec![a, b],
            e: None,
            response: y,
            regimes: Some(g),
            failed: 0,
            first_error: None,
            motion: Vec::new(),
            runs_per_set: 0,
        }
    }

    /// The whole analysis of a case is the same, field for field, on 1 and 3 threads
    /// (every bootstrap, dip simulation and convergence band on its own stream).
    #[test]
    fn analysis_is_independent_of_the_thread_count() {
        let s = samples(300);
        let st = AnalysisSettings {
            bootstrap: 60,
            dip_simulations: 80,
            ..Default::default()
        };
        let on = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| analyse(&st, &s, None))
        };
        let one = on(1);
        assert!(one.kde.method.reflected);
        assert_eq!(one, on(3));
    }

    /// A resample's reflected KDE by the recurrence is the direct one within 1e-11 of its
    /// peak, and counts the same modes.
    #[test]
    fn fast_reflection_matches_the_direct_sum() {
        let s = samples(400);
        let h = 0.15;
        let mut exact = pdf::kde(&s.response, Bandwidth::Fixed(h), 256);
        reflect_at_zero(&mut exact, &s.response, KernelSums::Direct);
        let mut fast = pdf::kde_fixed_fast(&s.response, h, 256);
        reflect_at_zero(&mut fast, &s.response, KernelSums::Recurrence);
        assert!(exact.method.reflected);
        assert_eq!(exact.grid, fast.grid);
        assert_eq!(exact.method, fast.method);
        let peak = exact.density.iter().copied().fold(0.0, f64::max);
        for (p, q) in exact.density.iter().zip(&fast.density) {
            assert!((p - q).abs() <= 1e-11 * peak, "{p} vs {q}");
        }
        assert_eq!(
            modes::kde_modes(&exact, 0.05).count,
            modes::kde_modes(&fast, 0.05).count
        );
    }
}
