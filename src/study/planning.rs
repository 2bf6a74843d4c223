//! Test-planning inputs of a study: the measured result of a test run (per case), a wear
//! forecast (wear coefficient and planned duration), and sweeps over excitation settings
//! (suitability maps).
//!
//! ```yaml
//! wear:
//!   k: {fixed: 2.0e-15}        # wear coefficient k (Pa⁻¹ = m³/J), a value or a distribution
//!   duration_h: 300            # planned test duration (hours)
//! sweeps:
//!   - name: beta_f
//!     case: case2               # the case whose Monte-Carlo study runs at every point
//!     samples: 100              # per grid point (default: the case's)
//!     grid:                     # a list of values per swept variable
//!       beta: [-10, 10, 30, 50] # a random variable: its range is moved to centre on the value
//!       f: [14.9, 15.4, 15.9]
//!       drive.m1: [5.0e-3]      # anything else: the value is set
//! cases:
//!   - name: case1
//!     measured: {wbar_mw: 180.0, uncertainty_mw: 20.0, note: "test T-12, 300 h"}
//! ```
//!
//! A sweep becomes ordinary cases, one per grid point, named `<sweep>-<k>` (k = 0, 1, …
//! in grid order, the last variable fastest), each the base case with the point's values:
//! so `run`, `--case`, `--resume`, `--shard` and `merge` work on sweeps unchanged, and a
//! grid point is a unit of work a cluster job can take (`--case beta_f-7`).

pub use super::schema::sweep::{MAX_POINTS, Point, Sweep};
pub use super::schema::{Measured, Wear};

use super::error::Diagnostic;
use super::schema::{Case, Scalar, Study};
use crate::sampling::Distribution;
use serde::{Deserialize, Serialize};

/// Most cases of a study: the cases written and every sweep's grid points (each case is a
/// folder of its own, checked and previewed by `check` one after the other).
pub const MAX_CASES: usize = 20_000;

/// A distribution moved by `delta` (in the variable's unit), its shape kept.
pub fn shifted(d: &Distribution, delta: f64) -> Distribution {
    use crate::sampling::{Bounds, DiscreteSpec, NormalSpec, TriangularSpec, TruncatedNormalSpec};
    match d {
        Distribution::Uniform(b) => Distribution::Uniform(Bounds {
            min: b.min + delta,
            max: b.max + delta,
        }),
        Distribution::Normal(n) => Distribution::Normal(NormalSpec {
            mean: n.mean + delta,
            sd: n.sd,
        }),
        Distribution::TruncatedNormal(t) => Distribution::TruncatedNormal(TruncatedNormalSpec {
            mean: t.mean + delta,
            sd: t.sd,
            min: t.min + delta,
            max: t.max + delta,
        }),
        // a lognormal has no additive shift that keeps its family: scale it instead
        Distribution::Lognormal(l) => {
            let c = d.nominal();
            let target = c + delta;
            let mut l = l.clone();
            if c > 0.0 && target > 0.0 {
                l.mu += (target / c).ln();
            }
            Distribution::Lognormal(l)
        }
        Distribution::Triangular(t) => Distribution::Triangular(TriangularSpec {
            min: t.min + delta,
            mode: t.mode + delta,
            max: t.max + delta,
        }),
        Distribution::Discrete(v) => Distribution::Discrete(DiscreteSpec {
            values: v.values.iter().map(|x| x + delta).collect(),
        }),
        Distribution::Fixed(x) => Distribution::Fixed(x + delta),
    }
}

/// The cases of every sweep's grid points (appended to the study's cases at load time).
pub fn sweep_cases(s: &Study) -> Vec<Case> {
    let mut out = Vec::new();
    // a sweep that would take the study beyond MAX_CASES is not expanded, nor any after
    // it (validation refuses the study): the points are never all made
    let mut total = s.cases.len() as u64;
    for sw in &s.sweeps {
        match sw.count().and_then(|n| total.checked_add(n)) {
            Some(t) if t <= MAX_CASES as u64 => total = t,
            _ => break,
        }
        let Some(base) = s.cases.iter().find(|c| c.name == sw.case) else {
            continue;
        };
        for p in sw.points() {
            let mut c = base.clone();
            c.name = p.case.clone();
            let at: Vec<String> = p.at.iter().map(|(k, v)| format!("{k} = {v}")).collect();
            c.description = format!(
                "Sweep `{}`, grid point {}: case `{}` at {}.",
                sw.name,
                p.case,
                sw.case,
                at.join(", ")
            );
            for (name, v) in &p.at {
                if let Some(slot) = c.random.0.iter_mut().find(|(k, _)| k == name) {
                    // the uncertain range, kept around the point
                    let delta = v - slot.1.nominal();
                    slot.1 = shifted(&slot.1, delta);
                } else {
                    let path = super::schema::variable_path(name);
                    c.set.0.retain(|(k, _)| k != name && *k != path);
                    c.set.0.push((path, Scalar::Number(*v)));
                }
            }
            if let Some(n) = sw.samples {
                c.set.0.retain(|(k, _)| k != "sampling.samples");
                c.set
                    .0
                    .push(("sampling.samples".into(), Scalar::Number(n as f64)));
            }
            out.push(c);
        }
    }
    out
}

/// The grid point a generated case stands for.
pub fn point_of(s: &Study, case: &str) -> Option<Point> {
    // `<sweep>-<k>`: the point is computed, not searched for among every sweep's points
    // (that made a report of a study with many grid points quadratic in their number)
    s.sweeps.iter().find_map(|sw| {
        let k = case.strip_prefix(sw.name.as_str())?.strip_prefix('-')?;
        if k.is_empty()
            || !k.bytes().all(|b| b.is_ascii_digit())
            || (k.len() > 1 && k.starts_with('0'))
        {
            return None;
        }
        sw.point(k.parse().ok()?)
    })
}

/// The counts of the sweeps, checked before anything else: each sweep's grid points (the
/// product of its axes' lengths, with checked arithmetic: 16 axes of 16 values are 2^64
/// points, which a wrapping product counted as 0) at most [`MAX_POINTS`], and the study's
/// cases (written and grid points) at most [`MAX_CASES`]. Each problem is at its key
/// (`sweeps[i].grid`, `cases`).
pub fn validate_counts(s: &Study, written_cases: usize) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let written = written_cases.min(s.cases.len());
    if written > MAX_CASES {
        out.push(
            Diagnostic::new("cases", &format!("{written} cases are written")).expected(&format!(
                "at most {MAX_CASES} cases (written and sweep grid points together)"
            )),
        );
    }
    // the study's cases so far: the written ones, then each sweep's grid points
    let mut cases = Some(written as u64);
    for (i, sw) in s.sweeps.iter().enumerate() {
        let grid = format!("sweeps[{i}].grid");
        let before = cases;
        cases = cases.and_then(|c| c.checked_add(sw.count()?));
        let sizes: Vec<String> = sw.grid.iter().map(|(_, v)| v.len().to_string()).collect();
        let too_many = match sw.count() {
            Some(n) if n <= MAX_POINTS as u64 => None,
            Some(n) => Some(n.to_string()),
            // beyond u64: the exact product while u128 holds it, else its magnitude
            None => Some(
                sw.grid
                    .iter()
                    .try_fold(1u128, |n, (_, v)| n.checked_mul(v.len() as u128))
                    .map(|n| n.to_string())
                    .unwrap_or_else(|| {
                        let log10: f64 =
                            sw.grid.iter().map(|(_, v)| (v.len() as f64).log10()).sum();
                        format!("about 10^{}", log10.floor())
                    }),
            ),
        };
        if let Some(n) = too_many {
            out.push(
                Diagnostic::new(&grid, &format!("{} = {n} grid points", sizes.join(" × ")))
                    .expected(&format!(
                        "at most {MAX_POINTS} grid points per sweep (each is a case of its own)"
                    )),
            );
        } else if before.is_some_and(|b| b <= MAX_CASES as u64)
            && cases.is_none_or(|c| c > MAX_CASES as u64)
        {
            out.push(
                Diagnostic::new(
                    &grid,
                    &format!(
                        "with this sweep's {} grid points the study has {} cases ({written} written and the grid points of sweeps 0 to {i})",
                        sw.count().unwrap_or(0),
                        cases.map_or("more than 2^64".to_string(), |c| c.to_string()),
                    ),
                )
                .expected(&format!(
                    "at most {MAX_CASES} cases in a study (written and sweep grid points together)"
                )),
            );
        }
    }
    out
}

/// Checks of the planning inputs (sweeps before their cases are generated).
pub fn validate(s: &Study, written_cases: usize) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let file_cases = &s.cases[..written_cases.min(s.cases.len())];
    for (i, c) in file_cases.iter().enumerate() {
        if let Some(m) = &c.measured {
            let p = format!("cases[{i}].measured");
            if !(m.wbar_mw.is_finite() && m.wbar_mw >= 0.0) {
                out.push(
                    Diagnostic::new(&format!("{p}.wbar_mw"), &format!("got {}", m.wbar_mw))
                        .expected("the measured W̄ in mW, a finite number ≥ 0"),
                );
            }
            if let Some(u) = m.uncertainty_mw
                && !(u.is_finite() && u >= 0.0)
            {
                out.push(
                    Diagnostic::new(&format!("{p}.uncertainty_mw"), &format!("got {u}"))
                        .expected("± mW, a finite number ≥ 0"),
                );
            }
        }
    }
    if let Some(w) = &s.wear {
        if !(w.duration_h.is_finite() && w.duration_h > 0.0 && w.duration_h <= 1.0e5) {
            out.push(
                Diagnostic::new("wear.duration_h", &format!("got {}", w.duration_h))
                    .expected("the planned test duration in hours, > 0 and at most 1e5"),
            );
        }
        let bad = [1e-6, 0.01, 0.5, 0.99, 1.0 - 1e-6]
            .iter()
            .map(|u| w.k.quantile(*u))
            .find(|k| !(k.is_finite() && *k > 0.0 && *k < 1e-6));
        if let Some(k) = bad {
            out.push(
                Diagnostic::new("wear.k", &format!("takes the value {k}"))
                    .expected("a wear coefficient in Pa⁻¹ (m³/J), every value > 0 and below 1e-6 (typical 1e-16 to 1e-13)"),
            );
        }
    }
    let names: Vec<&str> = file_cases.iter().map(|c| c.name.as_str()).collect();
    for (i, sw) in s.sweeps.iter().enumerate() {
        let p = format!("sweeps[{i}]");
        if !super::names::valid_name(&sw.name) {
            out.push(
                Diagnostic::new(&format!("{p}.name"), &format!("bad name {:?}", sw.name))
                    .expected("letters, digits, `-`, `_`"),
            );
        }
        let Some(base) = file_cases.iter().find(|c| c.name == sw.case) else {
            out.push(
                Diagnostic::new(&format!("{p}.case"), &format!("no case {:?}", sw.case))
                    .expected(&format!("one of: {}", names.join(", "))),
            );
            continue;
        };
        if sw.grid.is_empty() {
            out.push(
                Diagnostic::new(&format!("{p}.grid"), "no swept variable")
                    .expected("e.g. {beta: [-10, 10, 30], f: [14.9, 15.4]}"),
            );
        }
        if let Some(n) = sw.samples
            && n == 0
        {
            out.push(
                Diagnostic::new(&format!("{p}.samples"), "0 samples per point")
                    .expected("at least 1"),
            );
        }
        let tree = super::tree::to_tree(s);
        for (name, vals) in sw.grid.iter() {
            let gp = format!("{p}.grid.{name}");
            if vals.is_empty() {
                out.push(Diagnostic::new(&gp, "no value").expected("a list of values"));
            }
            for (k, v) in vals.iter().enumerate() {
                if !v.is_finite() {
                    out.push(
                        Diagnostic::new(&format!("{gp}[{k}]"), &format!("got {v}"))
                            .expected("a finite number"),
                    );
                }
            }
            let random = base.random.iter().any(|(k, _)| k == name);
            if !random {
                let path = super::tree::normalise_path(&super::schema::variable_path(name));
                if let Err(m) = super::tree::is_number_slot(&tree, &path) {
                    out.push(
                        Diagnostic::new(&gp, &m).expected(
                            "a random variable of the case (its range is centred on each value) or a numeric study value by name or dotted path",
                        ),
                    );
                }
            }
        }
        for pnt in sw.points() {
            if names.contains(&pnt.case.as_str()) {
                out.push(
                    Diagnostic::new(
                        &format!("{p}.name"),
                        &format!("grid point `{}` has the name of another case", pnt.case),
                    )
                    .expected("a sweep name no case starts with"),
                );
                break;
            }
        }
    }
    out
}

/// Where a measured W̄ falls in the predicted samples.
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

/// The measured result against predicted W̄ samples (mW).
pub fn measured_position(m: &Measured, wbar_mw: &[f64]) -> Option<MeasuredPosition> {
    let mut v: Vec<f64> = wbar_mw.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let q = |p: f64| crate::analysis::pdf::quantile(&v, p);
    let (lo, hi) = (v[0], v[v.len() - 1]);
    Some(MeasuredPosition {
        wbar_mw: m.wbar_mw,
        uncertainty_mw: m.uncertainty_mw,
        note: m.note.clone(),
        percentile: percentile_of(&v, m.wbar_mw),
        percentile_range: m.uncertainty_mw.map(|u| {
            (
                percentile_of(&v, m.wbar_mw - u),
                percentile_of(&v, m.wbar_mw + u),
            )
        }),
        inside_range: (lo..=hi).contains(&m.wbar_mw),
        inside_90: (q(0.05)..=q(0.95)).contains(&m.wbar_mw),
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
    pub v05_mm3: f64,
    /// Median volume loss (mm³).
    pub v50_mm3: f64,
    /// 95 % quantile of the volume loss (mm³).
    pub v95_mm3: f64,
    /// Mean volume loss (mm³).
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

/// V = k · W̄ · t per sample: W̄ in W, t in s, k in m³/J → m³, reported in mm³. A
/// distributed k is drawn once per sample, independently of W̄ (stream `wear-k` of the
/// seed, indexed by the sample's index), so the forecast is reproducible.
pub fn wear_forecast(w: &Wear, wbar_w: &[f64], index: &[u64], seed: u64) -> WearForecast {
    let t = w.duration_h * 3600.0;
    let volumes: Vec<f64> = wbar_w
        .iter()
        .zip(index)
        .map(|(wb, i)| wear_k(&w.k, seed, *i) * wb * t * 1e9)
        .collect();
    let mut s = volumes.clone();
    s.sort_by(f64::total_cmp);
    let q = |p: f64| {
        if s.is_empty() {
            f64::NAN
        } else {
            crate::analysis::pdf::quantile(&s, p)
        }
    };
    WearForecast {
        duration_h: w.duration_h,
        k: w.k.describe(),
        v05_mm3: q(0.05),
        v50_mm3: q(0.5),
        v95_mm3: q(0.95),
        mean_mm3: if s.is_empty() {
            f64::NAN
        } else {
            s.iter().sum::<f64>() / s.len() as f64
        },
        volumes_mm3: volumes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::schema::OrderedMap;

    #[test]
    fn percentile_and_range_of_a_measured_value() {
        let w: Vec<f64> = (1..=100).map(|i| i as f64).collect();
        let m = |x: f64, u: Option<f64>| Measured {
            wbar_mw: x,
            uncertainty_mw: u,
            note: String::new(),
        };
        let p = measured_position(&m(25.5, None), &w).unwrap();
        assert_eq!(p.percentile, 25.0);
        assert!(p.inside_range && p.inside_90);
        // a tie counts half
        let p = measured_position(&m(50.0, Some(10.0)), &w).unwrap();
        assert_eq!(p.percentile, 49.5);
        assert_eq!(p.percentile_range, Some((39.5, 59.5)));
        let p = measured_position(&m(0.5, None), &w).unwrap();
        assert_eq!(p.percentile, 0.0);
        assert!(!p.inside_range && !p.inside_90);
        let p = measured_position(&m(100.0, None), &w).unwrap();
        assert!(p.inside_range && !p.inside_90);
        assert_eq!(p.percentile, 99.5);
        assert!(measured_position(&m(1.0, None), &[]).is_none());
    }

    /// Quantiles of V = k W̄ t against a direct computation: fixed k (the W̄ quantiles
    /// scaled), and a uniform k (the exact quantiles of the product of a constant W̄).
    #[test]
    fn forecast_quantiles_against_direct_computation() {
        let wbar: Vec<f64> = (0..1000).map(|i| 0.05 + 0.15 * i as f64 / 999.0).collect();
        let idx: Vec<u64> = (0..1000).collect();
        let w = Wear {
            k: Distribution::Fixed(2e-15),
            duration_h: 300.0,
        };
        let f = wear_forecast(&w, &wbar, &idx, 1);
        let scale = 2e-15 * 300.0 * 3600.0 * 1e9;
        let mut s = wbar.clone();
        s.sort_by(f64::total_cmp);
        let q = |p: f64| crate::analysis::pdf::quantile(&s, p) * scale;
        assert!((f.v05_mm3 - q(0.05)).abs() < 1e-12 * q(0.05));
        assert!((f.v50_mm3 - q(0.5)).abs() < 1e-12 * q(0.5));
        assert!((f.v95_mm3 - q(0.95)).abs() < 1e-12 * q(0.95));
        // 0.1 W for 100 h at k = 1e-15: 0.1 × 360000 × 1e-15 m³ = 3.6e-11 m³ = 0.036 mm³
        let one = Wear {
            k: Distribution::Fixed(1e-15),
            duration_h: 100.0,
        };
        let f1 = wear_forecast(&one, &[0.1], &[0], 1);
        assert!((f1.v50_mm3 - 0.036).abs() < 1e-12);
        // uniform k on [1e-15, 3e-15], constant W̄: V quantiles are k's, scaled
        let wu = Wear {
            k: Distribution::Uniform(crate::sampling::Bounds {
                min: 1e-15,
                max: 3e-15,
            }),
            duration_h: 100.0,
        };
        let n = 20000;
        let fu = wear_forecast(&wu, &vec![0.1; n], &(0..n as u64).collect::<Vec<_>>(), 7);
        let unit = 0.1 * 100.0 * 3600.0 * 1e9;
        // direct computation with the same draws: exact
        let mut direct: Vec<f64> = (0..n as u64)
            .map(|i| {
                let mut r = crate::rng::stream(7, "wear-k", i);
                wu.k.quantile(crate::rng::open01(&mut r)) * unit
            })
            .collect();
        direct.sort_by(f64::total_cmp);
        for (got, p) in [(fu.v05_mm3, 0.05), (fu.v50_mm3, 0.5), (fu.v95_mm3, 0.95)] {
            let d = crate::analysis::pdf::quantile(&direct, p);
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
            wear_forecast(&wu, &vec![0.1; n], &(0..n as u64).collect::<Vec<_>>(), 7)
        );
    }

    #[test]
    fn grid_points_last_variable_fastest() {
        let sw = Sweep {
            name: "s".into(),
            case: "c".into(),
            samples: None,
            grid: OrderedMap(vec![
                ("beta".into(), vec![0.0, 10.0]),
                ("f".into(), vec![1.0, 2.0, 3.0]),
            ]),
        };
        let p = sw.points();
        assert_eq!(p.len(), 6);
        assert_eq!(p[0].case, "s-0");
        assert_eq!(
            p[1].at,
            vec![("beta".to_string(), 0.0), ("f".to_string(), 2.0)]
        );
        assert_eq!(
            p[3].at,
            vec![("beta".to_string(), 10.0), ("f".to_string(), 1.0)]
        );
    }

    /// The grid's point count is checked, not wrapped: 16 axes of 16 values are 2^64
    /// points (a wrapping product reads 0, which made such a grid "valid, 1 case").
    #[test]
    fn grid_counts_do_not_wrap() {
        let sw = |axes: usize, values: usize| Sweep {
            name: "s".into(),
            case: "c".into(),
            samples: None,
            grid: OrderedMap(
                (0..axes)
                    .map(|i| (format!("v{i}"), vec![1.0; values]))
                    .collect(),
            ),
        };
        assert_eq!(sw(15, 16).count(), Some(1 << 60));
        assert_eq!(sw(16, 16).count(), None);
        assert!(sw(16, 16).points().is_empty());
        assert!(sw(16, 16).point(0).is_none());
        assert_eq!(sw(2, 3).point(8).map(|p| p.case), Some("s-8".to_string()));
        assert!(sw(2, 3).point(9).is_none());
    }

    #[test]
    fn shifted_keeps_the_shape() {
        use crate::sampling::Bounds;
        let d = Distribution::Uniform(Bounds {
            min: 35.0,
            max: 55.0,
        });
        let s = shifted(&d, -45.0);
        assert_eq!(
            s,
            Distribution::Uniform(Bounds {
                min: -10.0,
                max: 10.0
            })
        );
        assert_eq!(s.nominal(), 0.0);
    }
}
