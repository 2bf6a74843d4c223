//! Test planning of a case from its predicted W̄ (`measured:` of a case and `wear:` of a
//! study; the blocks and their validation are the study's): where a measured test result
//! falls in the predicted distribution, and the wear forecast V = k · W̄ · t of a planned
//! test with its histogram and KDE. Computed once per case by the runner (its summary's
//! `measured` and `wear_forecast`, the report's figures), formatted by the report.

use super::nullable;
use super::pdf::{self, Histogram, Kde};
use super::stats::{mean, quantile};
use crate::sampling::Distribution;
use crate::units::{H, MM3};
use serde::{Deserialize, Serialize};

/// The test planning of one case, computed once ([`plan`]): what summary.json keeps of it
/// and what the report draws.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CasePlanning {
    /// Where the measured test result falls (a case with `measured:`).
    pub measured: Option<MeasuredPosition>,
    /// The wear forecast with its per-sample volumes, histogram and KDE (a study with
    /// `wear:`).
    pub wear: Option<WearPlan>,
}

/// A wear forecast and what its figure draws.
#[derive(Debug, Clone, PartialEq)]
pub struct WearPlan {
    /// The forecast, with one volume per sample (`volumes_mm3`).
    pub forecast: WearForecast,
    /// Whether k is drawn per sample (a distribution) rather than fixed.
    pub k_drawn: bool,
    /// Histogram of the volumes (mm³).
    pub histogram: Histogram,
    /// KDE of the volumes (mm³; Silverman's bandwidth, 256 points).
    pub kde: Kde,
}

/// A study's `wear:` block as the forecast reads it.
#[derive(Debug, Clone, Copy)]
pub struct WearInput<'a> {
    /// The wear coefficient k (Pa⁻¹).
    pub k: &'a Distribution,
    /// The planned test duration (h).
    pub duration_h: f64,
}

/// A case's `measured:` block as the planning reads it.
#[derive(Debug, Clone, Copy)]
pub struct MeasuredInput<'a> {
    /// The measured W̄ (mW).
    pub wbar_mw: f64,
    /// Its uncertainty (± mW).
    pub uncertainty_mw: Option<f64>,
    /// The note.
    pub note: &'a str,
}

/// The planning of a case whose successful samples predict `wbar_mw` (mW, the samples'
/// `index`, analysis seed `seed`): the measured result's position and the wear forecast
/// (V per sample, their histogram and KDE), each where the study asks for it.
pub fn plan(
    measured: Option<MeasuredInput>,
    wear: Option<WearInput>,
    wbar_mw: &[f64],
    index: &[u64],
    seed: u64,
) -> CasePlanning {
    let measured =
        measured.and_then(|m| measured_position(m.wbar_mw, m.uncertainty_mw, m.note, wbar_mw));
    let wear = wear.map(|w| {
        // the forecast works in SI: W̄ from mW to W
        let wbar_w: Vec<f64> = wbar_mw.iter().map(|x| crate::units::MW.to_si(*x)).collect();
        let forecast = wear_forecast(w.k, w.duration_h, &wbar_w, index, seed);
        WearPlan {
            histogram: pdf::histogram(&forecast.volumes_mm3, None),
            kde: pdf::kde(&forecast.volumes_mm3, pdf::Bandwidth::Silverman, 256),
            k_drawn: !matches!(w.k, Distribution::Fixed(_)),
            forecast,
        }
    });
    CasePlanning { measured, wear }
}

/// Where a measured W̄ falls in the predicted samples (`measured` of a case in
/// summary.json).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeasuredPosition {
    /// Measured mean wear work rate W̄ (mW).
    pub wbar_mw: f64,
    /// Its uncertainty (± mW), if given.
    pub uncertainty_mw: Option<f64>,
    /// Free text of the measurement.
    pub note: String,
    /// Percentile of the measured value in the predicted W̄ (mid-rank: % of samples
    /// below, plus half of those equal).
    pub percentile: f64,
    /// Percentiles of measured ∓ uncertainty (when given).
    pub percentile_range: Option<(f64, f64)>,
    /// Inside [min, max] of the predicted samples.
    pub inside_range: bool,
    /// Inside the central 90 % (5–95 % quantiles).
    pub inside_90: bool,
    /// Smallest predicted W̄ (mW).
    pub predicted_min_mw: f64,
    /// Largest predicted W̄ (mW).
    pub predicted_max_mw: f64,
}

fn percentile_of(sorted: &[f64], x: f64) -> f64 {
    let below = sorted.partition_point(|v| *v < x);
    let upto = sorted.partition_point(|v| *v <= x);
    100.0 * (below as f64 + 0.5 * (upto - below) as f64) / sorted.len() as f64
}

/// The measured result of a test run (`wbar_mw` ± `uncertainty_mw`, with its `note`)
/// against the predicted W̄ samples `predicted_mw` (mW); None without a finite one.
pub fn measured_position(
    wbar_mw: f64,
    uncertainty_mw: Option<f64>,
    note: &str,
    predicted_mw: &[f64],
) -> Option<MeasuredPosition> {
    let mut v: Vec<f64> = predicted_mw
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let q = |p: f64| quantile(&v, p);
    let (lo, hi) = (v[0], v[v.len() - 1]);
    Some(MeasuredPosition {
        wbar_mw,
        uncertainty_mw,
        note: note.to_string(),
        percentile: percentile_of(&v, wbar_mw),
        percentile_range: uncertainty_mw.map(|u| {
            (
                percentile_of(&v, wbar_mw - u),
                percentile_of(&v, wbar_mw + u),
            )
        }),
        inside_range: (lo..=hi).contains(&wbar_mw),
        inside_90: (q(0.05)..=q(0.95)).contains(&wbar_mw),
        predicted_min_mw: lo,
        predicted_max_mw: hi,
    })
}

/// The predicted volume loss of a planned test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WearForecast {
    /// Planned test duration (hours).
    pub duration_h: f64,
    /// The wear coefficient as given (text).
    pub k: String,
    /// Volume loss V = k W̄ t (mm³): 5, 50, 95 % quantiles and mean over the samples.
    #[serde(deserialize_with = "nullable::f64")]
    pub v05_mm3: f64,
    /// Median volume loss (mm³).
    #[serde(deserialize_with = "nullable::f64")]
    pub v50_mm3: f64,
    /// 95 % quantile of the volume loss (mm³).
    #[serde(deserialize_with = "nullable::f64")]
    pub v95_mm3: f64,
    /// Mean volume loss (mm³).
    #[serde(deserialize_with = "nullable::f64")]
    pub mean_mm3: f64,
    /// One V per sample (mm³), in sample order, for the figure (not in summary.json).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub volumes_mm3: Vec<f64>,
}

/// The wear coefficient k of sample `index` (Pa⁻¹): a fixed k as given, a distributed
/// one drawn from stream `wear-k` of the seed at the sample's index (what the forecast
/// and the wear drift both use, so they agree).
pub fn wear_k(k: &Distribution, seed: u64, index: u64) -> f64 {
    if matches!(k, Distribution::Fixed(_)) {
        k.nominal()
    } else {
        let mut r = crate::rng::stream(seed, "wear-k", index);
        k.quantile(crate::rng::open01(&mut r))
    }
}

/// V = k · W̄ · t per sample of a test of `duration_h` hours with the wear coefficient `k`
/// (Pa⁻¹ = m³/J; the `wear:` block): W̄ in W, t in s → m³, reported in mm³. A
/// distributed k is drawn once per sample, independently of W̄ (stream `wear-k` of the
/// seed, indexed by the sample's index), so the forecast is reproducible.
pub fn wear_forecast(
    k: &Distribution,
    duration_h: f64,
    wbar_w: &[f64],
    index: &[u64],
    seed: u64,
) -> WearForecast {
    let t = H.to_si(duration_h);
    let volumes: Vec<f64> = wbar_w
        .iter()
        .zip(index)
        .map(|(wb, i)| MM3.display(wear_k(k, seed, *i) * wb * t))
        .collect();
    let mut s = volumes.clone();
    s.sort_by(f64::total_cmp);
    let q = |p: f64| quantile(&s, p);
    WearForecast {
        duration_h,
        k: k.describe(),
        v05_mm3: q(0.05),
        v50_mm3: q(0.5),
        v95_mm3: q(0.95),
        mean_mm3: mean(&s),
        volumes_mm3: volumes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_and_range_of_a_measured_value() {
        let w: Vec<f64> = (1..=100).map(|i| i as f64).collect();
        let m = |x: f64, u: Option<f64>| (x, u);
        let position = |(x, u): (f64, Option<f64>), w: &[f64]| measured_position(x, u, "", w);
        let p = position(m(25.5, None), &w).unwrap();
        assert_eq!(p.percentile, 25.0);
        assert!(p.inside_range && p.inside_90);
        // a tie counts half
        let p = position(m(50.0, Some(10.0)), &w).unwrap();
        assert_eq!(p.percentile, 49.5);
        assert_eq!(p.percentile_range, Some((39.5, 59.5)));
        let p = position(m(0.5, None), &w).unwrap();
        assert_eq!(p.percentile, 0.0);
        assert!(!p.inside_range && !p.inside_90);
        let p = position(m(100.0, None), &w).unwrap();
        assert!(p.inside_range && !p.inside_90);
        assert_eq!(p.percentile, 99.5);
        assert!(position(m(1.0, None), &[]).is_none());
    }

    /// Quantiles of V = k W̄ t against a direct computation: fixed k (the W̄ quantiles
    /// scaled), and a uniform k (the exact quantiles of the product of a constant W̄).
    #[test]
    fn forecast_quantiles_against_direct_computation() {
        let wbar: Vec<f64> = (0..1000).map(|i| 0.05 + 0.15 * i as f64 / 999.0).collect();
        let idx: Vec<u64> = (0..1000).collect();
        let f = wear_forecast(&Distribution::Fixed(2e-15), 300.0, &wbar, &idx, 1);
        let scale = 2e-15 * 300.0 * 3600.0 * 1e9;
        let mut s = wbar.clone();
        s.sort_by(f64::total_cmp);
        let q = |p: f64| quantile(&s, p) * scale;
        assert!((f.v05_mm3 - q(0.05)).abs() < 1e-12 * q(0.05));
        assert!((f.v50_mm3 - q(0.5)).abs() < 1e-12 * q(0.5));
        assert!((f.v95_mm3 - q(0.95)).abs() < 1e-12 * q(0.95));
        // 0.1 W for 100 h at k = 1e-15: 0.1 × 360000 × 1e-15 m³ = 3.6e-11 m³ = 0.036 mm³
        let f1 = wear_forecast(&Distribution::Fixed(1e-15), 100.0, &[0.1], &[0], 1);
        assert!((f1.v50_mm3 - 0.036).abs() < 1e-12);
        // uniform k on [1e-15, 3e-15], constant W̄: V quantiles are k's, scaled
        let ku = Distribution::Uniform(crate::sampling::Bounds {
            min: 1e-15,
            max: 3e-15,
        });
        let n = 20000;
        let fu = wear_forecast(
            &ku,
            100.0,
            &vec![0.1; n],
            &(0..n as u64).collect::<Vec<_>>(),
            7,
        );
        let unit = 0.1 * 100.0 * 3600.0 * 1e9;
        // direct computation with the same draws: exact
        let mut direct: Vec<f64> = (0..n as u64)
            .map(|i| {
                let mut r = crate::rng::stream(7, "wear-k", i);
                ku.quantile(crate::rng::open01(&mut r)) * unit
            })
            .collect();
        direct.sort_by(f64::total_cmp);
        for (got, p) in [(fu.v05_mm3, 0.05), (fu.v50_mm3, 0.5), (fu.v95_mm3, 0.95)] {
            let d = quantile(&direct, p);
            assert!((got - d).abs() <= 1e-12 * d, "{p}: {got} vs {d}");
            // and the analytic quantile of k, within 4 standard errors of an empirical
            // quantile (sd of the u-quantile: sqrt(p (1 − p) / n))
            let want = (1e-15 + p * 2e-15) * unit;
            let tol = 4.0 * (p * (1.0 - p) / n as f64).sqrt() * 2e-15 * unit;
            assert!((got - want).abs() < tol, "{p}: {got} vs {want} ± {tol}");
        }
        // reproducible
        assert_eq!(
            fu,
            wear_forecast(
                &ku,
                100.0,
                &vec![0.1; n],
                &(0..n as u64).collect::<Vec<_>>(),
                7
            )
        );
    }
}
