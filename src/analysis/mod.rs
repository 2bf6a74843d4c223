//! Statistics of a case's samples: pdf of W̄, modes, dispersion, regimes and verdict,
//! sensitivity, convergence. Pure functions: arrays in, results out.

pub mod convergence;
pub mod expect;
pub mod modes;
pub mod pdf;
pub mod sensitivity;
pub mod verdict;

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
        }
    }
}

/// The samples of one case, as the analysis sees them (successful samples, index order).
#[derive(Debug, Clone, Default)]
pub struct Samples {
    /// Sample index in the run of each row.
    pub index: Vec<u64>,
    /// Random-variable names and their columns (own units).
    pub names: Vec<String>,
    /// One column per variable (`inputs[j][i]`: variable j of row i), in `names` order.
    pub inputs: Vec<Vec<f64>>,
    /// Eccentricity e (m), when the model has one.
    pub e: Option<Vec<f64>>,
    /// The response: W̄ in mW (or an analytic model's output).
    pub response: Vec<f64>,
    /// Motion regime per sample, when the model has one.
    pub regimes: Option<Vec<String>>,
}

/// Sensitivity of the response to one variable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariableSensitivity {
    /// Variable name (`e` for the derived eccentricity).
    pub variable: String,
    /// Spearman's rank correlation ρ of the response with the variable.
    pub spearman: f64,
    /// 95 % percentile-bootstrap interval.
    pub spearman_ci: (f64, f64),
    /// Partial rank correlation (NaN, i.e. null, for the derived e).
    pub prcc: f64,
    /// First-order Sobol index from the given sample (binning estimator).
    pub s1: f64,
    /// From a Saltelli design, when the run has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s1_saltelli: Option<f64>,
    /// 95 % percentile-bootstrap interval of the Saltelli S1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s1_ci: Option<(f64, f64)>,
    /// Jansen total-effect index ST, from a Saltelli design.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub st: Option<f64>,
    /// 95 % percentile-bootstrap interval of ST.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub st_ci: Option<(f64, f64)>,
}

/// Everything the analysis says about a case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseAnalysis {
    /// "suitable" / "unsuitable".
    pub verdict: String,
    /// Each verdict rule's value, threshold and outcome.
    pub reasons: Vec<verdict::RuleOutcome>,
    /// Number of modes of the KDE.
    pub modes: usize,
    /// The retained modes of the KDE, ascending W̄.
    pub peaks: Vec<modes::Peak>,
    /// Deepest valley between consecutive modes / lower peak density (None with < 2 modes).
    pub valley_ratio: Option<f64>,
    /// Sarle's bimodality coefficient (> 5/9 suggests bimodality); reported, not used by the verdict.
    pub bimodality_coefficient: f64,
    /// Hartigan's dip statistic D.
    pub dip: f64,
    /// Simulated p-value of the dip against the uniform null.
    pub dip_p_value: f64,
    /// max / min of the response (∞ if min ≤ 0).
    pub extremes_ratio: f64,
    /// Spread of the response: moments and quantiles.
    pub dispersion: verdict::Dispersion,
    /// Fraction of samples in each motion regime, by regime name.
    pub regimes: BTreeMap<String, f64>,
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

/// Analyse one case.
pub fn analyse(
    st: &AnalysisSettings,
    s: &Samples,
    saltelli: Option<&SaltelliRuns>,
) -> CaseAnalysis {
    let y = &s.response;
    let kde = pdf::kde(y, st.bandwidth, st.grid_points);
    let histogram = pdf::histogram(y, st.histogram_bins);
    let m = modes::kde_modes(&kde, st.prominence);
    let disp = verdict::dispersion(y);
    let mut regimes = BTreeMap::new();
    if let Some(r) = &s.regimes {
        for name in REGIMES {
            let k = r.iter().filter(|x| *x == name).count();
            regimes.insert(
                name.to_string(),
                if r.is_empty() {
                    0.0
                } else {
                    k as f64 / r.len() as f64
                },
            );
        }
    }
    let regime_list: Vec<(String, f64)> = REGIMES
        .iter()
        .filter_map(|n| regimes.get(*n).map(|f| (n.to_string(), *f)))
        .collect();
    let v = verdict::verdict(&st.verdict, m.count, &regime_list, disp.extremes_ratio);
    let reps = verdict::representatives(y, &m)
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
        .collect();
    // sensitivity: every random variable, then e
    let prcc = sensitivity::prcc(&s.inputs, y);
    let salt = saltelli
        .map(|r| sensitivity::saltelli_indices(&r.ya, &r.yb, &r.yab, st.bootstrap, 0.95, st.seed));
    let mut sens = Vec::new();
    for (j, (name, x)) in s.names.iter().zip(&s.inputs).enumerate() {
        let si = salt.as_ref().and_then(|v| v.get(j));
        sens.push(VariableSensitivity {
            variable: name.clone(),
            spearman: sensitivity::spearman(x, y),
            spearman_ci: sensitivity::spearman_ci(
                x,
                y,
                st.bootstrap,
                0.95,
                st.seed.wrapping_add(j as u64),
            ),
            prcc: prcc.get(j).copied().unwrap_or(f64::NAN),
            s1: sensitivity::s1_given_data(x, y, None),
            s1_saltelli: si.map(|i| i.s1),
            s1_ci: si.map(|i| i.s1_ci),
            st: si.map(|i| i.st),
            st_ci: si.map(|i| i.st_ci),
        });
    }
    if let Some(e) = &s.e {
        let varies = e.iter().any(|v| (v - e[0]).abs() > 0.0);
        if varies {
            sens.push(VariableSensitivity {
                variable: "e".into(),
                spearman: sensitivity::spearman(e, y),
                spearman_ci: sensitivity::spearman_ci(
                    e,
                    y,
                    st.bootstrap,
                    0.95,
                    st.seed.wrapping_add(1000),
                ),
                prcc: f64::NAN,
                s1: sensitivity::s1_given_data(e, y, None),
                s1_saltelli: None,
                s1_ci: None,
                st: None,
                st_ci: None,
            });
        }
    }
    CaseAnalysis {
        verdict: v.verdict,
        reasons: v.reasons,
        modes: m.count,
        peaks: m.peaks.clone(),
        valley_ratio: m.valley_ratio,
        bimodality_coefficient: modes::bimodality_coefficient(y),
        dip: modes::dip(y),
        dip_p_value: modes::dip_p_value(y, st.dip_simulations, st.seed),
        extremes_ratio: disp.extremes_ratio,
        dispersion: disp,
        regimes,
        representatives: reps,
        sensitivity: sens,
        convergence: convergence::convergence(y, st.bootstrap, st.seed),
        histogram,
        kde,
    }
}
