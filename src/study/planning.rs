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
                // the case's variable of that value, by any of its names
                let key = s.canonical_in(base, name);
                if let Some(slot) = c
                    .random
                    .0
                    .iter_mut()
                    .find(|(k, _)| k == name || s.canonical_in(base, k) == key)
                {
                    // the uncertain range, kept around the point
                    let delta = v - slot.1.nominal();
                    slot.1 = shifted(&slot.1, delta);
                } else {
                    let path = base.path_of(name);
                    c.set
                        .0
                        .retain(|(k, _)| k != name && *k != path && s.canonical_in(base, k) != key);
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
            let key = s.canonical_in(base, name);
            let random = base
                .random
                .iter()
                .any(|(k, _)| k == name || s.canonical_in(base, k) == key);
            if !random {
                let path = base.path_of(name);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::schema::OrderedMap;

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
