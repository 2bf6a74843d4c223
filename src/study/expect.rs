//! The `expect:` block of a study: published results, each as a measure of a case's run
//! and an acceptance band written from the source's words (before any calibration).
//!
//! ```yaml
//! expect:
//!   - id: case1_one_peak
//!     case: case1
//!     published: "the pdf of W̄ is centred: one peak"
//!     source: "§3.5, Fig. 6"
//!     measure: modes
//!     band: {min: 1, max: 1}
//!   - id: case2_mu_decreasing
//!     case: case2
//!     published: "W̄ decreases when μ increases"
//!     measure: {spearman: mu}
//!     band: {max: -0.5}
//! ```
//!
//! An expectation the model cannot meet with plausible parameters keeps its band and says
//! so in `known_failure` (the closest value reached and the likely reason): `wearwork
//! regress` then reports it as a known failure instead of failing the gate, and fails the
//! gate if it ever passes (so the note cannot outlive the fact). The band is never moved.
//! Every row is also measured on bootstrap resamples of its case's samples: its pass
//! probability decides between reproduced (≥ 0.9), fragile and not reproduced (< 0.1), and
//! the gate reads only the confident outcomes ([`crate::analysis::expect::status_of`]).
//!
//! The types of the block ([`Expectation`], [`Measure`], [`Statistic`], [`Band`]) and its
//! evaluation are in [`crate::analysis::expect`]; this module checks a study's block
//! against the study (cases, variables, regimes, bands).

use super::error::Diagnostic;
use super::schema::{Case, Study};
use crate::analysis::expect::Expectation;
use crate::analysis::expect::Measure;

/// The most samples any expectation needs (what `wearwork regress` runs at least).
pub fn samples_needed(s: &Study) -> usize {
    s.expect
        .iter()
        .map(|e| e.measure.needs_samples())
        .max()
        .unwrap_or(0)
}

/// Structural checks: unique ids, known cases, variables, regimes, consistent bands.
pub fn validate(s: &Study) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let mut ids: Vec<&str> = Vec::new();
    for (i, e) in s.expect.iter().enumerate() {
        let p = format!("expect[{i}]");
        if !super::names::valid_name(&e.id) {
            out.push(
                Diagnostic::new(&format!("{p}.id"), &format!("bad id {:?}", e.id))
                    .expected("letters, digits, `_` or `-`"),
            );
        }
        if ids.contains(&e.id.as_str()) {
            out.push(
                Diagnostic::new(&format!("{p}.id"), &format!("duplicate id {:?}", e.id))
                    .expected("a unique id per expectation"),
            );
        }
        ids.push(&e.id);
        let Some(case) = s.cases.iter().find(|c| c.name == e.case) else {
            let names: Vec<&str> = s.cases.iter().map(|c| c.name.as_str()).collect();
            out.push(
                Diagnostic::new(&format!("{p}.case"), &format!("no case {:?}", e.case))
                    .expected(&format!("one of: {}", names.join(", "))),
            );
            continue;
        };
        measure(&mut out, &p, e, case);
        band(&mut out, &p, e);
        if let Some(k) = &e.known_failure
            && k.trim().is_empty()
        {
            out.push(
                Diagnostic::new(&format!("{p}.known_failure"), "is empty")
                    .expected("the closest value reached and the likely reason"),
            );
        }
    }
    out
}

/// An expectation's measure (at `p`): its regimes known, its variable one of the case's,
/// a convergence's sample counts in order.
fn measure(out: &mut Vec<Diagnostic>, p: &str, e: &Expectation, case: &Case) {
    let regime = |out: &mut Vec<Diagnostic>, r: &str| {
        if !crate::analysis::REGIMES.contains(&r) {
            out.push(
                Diagnostic::new(&format!("{p}.measure"), &format!("unknown regime {r:?}"))
                    .expected(&format!("one of: {}", crate::analysis::REGIMES.join(", "))),
            );
        }
    };
    let variable = |out: &mut Vec<Diagnostic>, v: &str| {
        if v != "e" && !case.random.iter().any(|(k, _)| k == v) {
            let vars: Vec<&str> = case.random.iter().map(|(k, _)| k.as_str()).collect();
            out.push(
                Diagnostic::new(
                    &format!("{p}.measure"),
                    &format!("case {:?} has no random variable {v:?}", e.case),
                )
                .expected(&format!("one of: {}, e", vars.join(", "))),
            );
        }
    };
    match &e.measure {
        Measure::RegimeFraction(r) => regime(out, r),
        Measure::RegimesPresent(v) => {
            if v.is_empty() {
                out.push(
                    Diagnostic::new(&format!("{p}.measure"), "no regime listed")
                        .expected("a list of regimes"),
                );
            }
            for r in v {
                regime(out, r);
            }
        }
        Measure::RegimeWbarRatio { high, low } => {
            regime(out, high);
            regime(out, low);
        }
        Measure::Spearman(v) | Measure::AbsSpearman(v) | Measure::Influence(v) => variable(out, v),
        Measure::Converged { at, reference, .. } if *at < 8 || reference <= at => {
            out.push(
                Diagnostic::new(
                    &format!("{p}.measure"),
                    &format!(
                        "converged needs 8 ≤ at < reference, got at = {at}, reference = {reference}"
                    ),
                )
                .expected("e.g. {converged: {at: 400, reference: 1000}}"),
            );
        }
        _ => {}
    }
}

/// An expectation's band (at `p`.band): `equals` for the verdict only, else finite
/// bounds in order.
fn band(out: &mut Vec<Diagnostic>, p: &str, e: &Expectation) {
    let b = &e.band;
    let bp = format!("{p}.band");
    match (&e.measure, &b.equals) {
        (Measure::Verdict, Some(v)) => {
            if v != "suitable" && v != "unsuitable" || b.min.is_some() || b.max.is_some() {
                out.push(
                    Diagnostic::new(&bp, &format!("a verdict band is `equals: suitable` or `equals: unsuitable`, got {b:?}"))
                        .expected("{equals: suitable} or {equals: unsuitable}"),
                );
            }
        }
        (Measure::Verdict, None) => out.push(
            Diagnostic::new(&bp, "a verdict is compared with `equals`")
                .expected("{equals: suitable} or {equals: unsuitable}"),
        ),
        (_, Some(_)) => out.push(
            Diagnostic::new(&bp, "`equals` is only for the verdict").expected("min and/or max"),
        ),
        (_, None) => {
            if b.min.is_none() && b.max.is_none() {
                out.push(Diagnostic::new(&bp, "the band has no bound").expected("min and/or max"));
            }
            for (k, x) in [("min", b.min), ("max", b.max)] {
                if let Some(x) = x
                    && !x.is_finite()
                {
                    out.push(
                        Diagnostic::new(&format!("{bp}.{k}"), &format!("must be finite, got {x}"))
                            .expected("a finite number"),
                    );
                }
            }
            if let (Some(a), Some(c)) = (b.min, b.max)
                && a > c
            {
                out.push(
                    Diagnostic::new(&bp, &format!("min {a} is above max {c}"))
                        .expected("min ≤ max"),
                );
            }
        }
    }
}
