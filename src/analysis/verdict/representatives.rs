//! The samples that stand for a case: the nearest to a quantile of W̄ (one peak) or to
//! each peak of the pdf (several), with their role in words.

use crate::analysis::digits;
use crate::analysis::modes::ModeAnalysis;
use crate::analysis::stats::quantile;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Why a sample stands for its case ([`Representative::role`]): the sample nearest to a
/// quantile of W̄ (one peak), or to a peak of the pdf (several). summary.json writes it
/// in words ("low W̄ (5 % quantile)", "mode 2 (peak at 140.5371)"; [`Role`]'s
/// `Display`), and reads that text back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Role {
    /// Nearest to the quantile p of W̄ (0.05, 0.5, 0.95).
    Quantile(f64),
    /// Nearest to the k-th peak of the pdf (1-based, ascending W̄), at x.
    Peak {
        /// The peak's rank, 1 for the lowest.
        k: usize,
        /// Its position (the response's unit).
        x: f64,
    },
}

impl fmt::Display for Role {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Role::Quantile(0.5) => f.write_str("middle W̄ (median)"),
            Role::Quantile(p) => write!(
                f,
                "{} W̄ ({} % quantile)",
                if p < 0.5 { "low" } else { "high" },
                100.0 * p
            ),
            Role::Peak { k, x } => write!(
                f,
                "mode {k} (peak at {})",
                digits::fixed_or_scientific(x, 4)
            ),
        }
    }
}

impl std::str::FromStr for Role {
    type Err = String;
    /// The words of [`Role`]'s `Display` back (a peak's x as written, to 4 decimals).
    fn from_str(s: &str) -> Result<Role, String> {
        let bad = || format!("not a representative's role: {s:?}");
        if s == "middle W̄ (median)" {
            return Ok(Role::Quantile(0.5));
        }
        if let Some(rest) = s.strip_prefix("mode ") {
            let (k, x) = rest.split_once(" (peak at ").ok_or_else(bad)?;
            let x = x.strip_suffix(')').ok_or_else(bad)?;
            return Ok(Role::Peak {
                k: k.parse().map_err(|_| bad())?,
                x: x.parse().map_err(|_| bad())?,
            });
        }
        let rest = s
            .strip_prefix("low W̄ (")
            .or_else(|| s.strip_prefix("high W̄ ("))
            .ok_or_else(bad)?;
        let pct: f64 = rest
            .strip_suffix(" % quantile)")
            .ok_or_else(bad)?
            .parse()
            .map_err(|_| bad())?;
        Ok(Role::Quantile(pct / 100.0))
    }
}

impl Serialize for Role {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Role {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Role, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// A sample whose motion the report shows (the paper's points A, B, C).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Representative {
    /// Label in ascending W̄ order: "A", "B", "C", …
    pub label: String,
    /// Why this sample.
    pub role: Role,
    /// Sample index in the run.
    pub index: u64,
    /// Its W̄ (the response unit: mW for the rig).
    pub wbar: f64,
    /// Its motion regime name.
    pub regime: String,
    /// Inputs (name, value in the variable's display unit: lengths in mm, …).
    pub inputs: Vec<(String, f64)>,
}

/// Positions (in `wbar`) of the representatives: the samples nearest to the 5 %, 50 % and
/// 95 % quantiles (low, middle, high W̄; quantiles rather than the extremes so that one
/// outlier does not stand for a whole tail), or, when the pdf has several modes, the
/// sample nearest to each peak. Labels A, B, C, … in ascending W̄.
pub fn representatives(wbar: &[f64], modes: &ModeAnalysis) -> Vec<(String, Role, usize)> {
    let finite: Vec<usize> = (0..wbar.len()).filter(|&i| wbar[i].is_finite()).collect();
    if finite.is_empty() {
        return Vec::new();
    }
    let nearest = |target: f64| {
        finite
            .iter()
            .copied()
            .min_by(|&a, &b| {
                (wbar[a] - target)
                    .abs()
                    .total_cmp(&(wbar[b] - target).abs())
                    .then(a.cmp(&b))
            })
            .unwrap_or(0)
    };
    let targets: Vec<(Role, f64)> = if modes.count >= 2 {
        modes
            .peaks
            .iter()
            .enumerate()
            .map(|(k, p)| (Role::Peak { k: k + 1, x: p.x }, p.x))
            .collect()
    } else {
        let mut s: Vec<f64> = finite.iter().map(|&i| wbar[i]).collect();
        s.sort_by(f64::total_cmp);
        [0.05, 0.5, 0.95]
            .into_iter()
            .map(|p| (Role::Quantile(p), quantile(&s, p)))
            .collect()
    };
    targets
        .into_iter()
        .enumerate()
        .map(|(k, (role, t))| {
            (
                ((b'A' + (k % 26) as u8) as char).to_string(),
                role,
                nearest(t),
            )
        })
        .collect()
}
