//! The `calibration:` block of a study: the values it does not know (rig unknowns), each
//! with the plausible range it may take and why, for `wearwork calibrate`.
//!
//! ```yaml
//! calibration:
//!   samples: 100            # per case and variant
//!   unknowns:
//!     - path: drive.r
//!       what: gyration radius r of the eccentric masses
//!       unit: mm
//!       scale: 1000         # shown value = value × scale
//!       values: [0.010, 0.015, 0.020, 0.030, 0.040]
//!       bounds: 10 to 40 mm
//!       why: the masses turn inside the generator body, 110 mm across
//! ```
//!
//! `wearwork calibrate` runs the study as written (the baseline) and, one unknown at a time,
//! the study with that unknown set to each listed value (everything else as written, the
//! same seed: common random numbers), and shows every expectation against every value.

use super::error::Diagnostic;
use super::schema::{Scalar, Study};
use serde::{Deserialize, Serialize};

/// The `calibration:` block: samples per variant and the unknowns to vary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    /// Samples per case for each variant.
    #[serde(default = "default_samples")]
    pub samples: u64,
    /// The unknowns, each varied alone over its listed values.
    pub unknowns: Vec<Unknown>,
}

fn default_samples() -> u64 {
    100
}

/// One unknown of the rig: the study value it is, the values to try and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Unknown {
    /// Dotted path of the study value (as in a case's `set:`).
    pub path: String,
    /// What it is, in words.
    pub what: String,
    /// Unit of the shown values.
    #[serde(default)]
    pub unit: String,
    /// Shown value = value × scale (e.g. 1000 for m → mm).
    #[serde(default = "one")]
    pub scale: f64,
    /// Values tried (the study's own value is the baseline and need not be listed).
    pub values: Vec<Scalar>,
    /// The plausible range, in words.
    pub bounds: String,
    /// Why that range.
    pub why: String,
    /// Why the study's own value was chosen (written after looking at the calibration).
    #[serde(default)]
    pub choice: String,
}

fn one() -> f64 {
    1.0
}

/// Most variants a calibration may run (each is a full study run).
pub const MAX_VARIANTS: usize = 200;

/// Check the `calibration:` block (sample count, variant count, paths, values, scale);
/// empty when there is no block or nothing is wrong.
pub fn validate(s: &Study) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let Some(c) = &s.calibration else {
        return out;
    };
    if c.samples < 8 || c.samples > 100_000 {
        out.push(
            Diagnostic::new(
                "calibration.samples",
                &format!("{} samples per variant", c.samples),
            )
            .expected("8 to 100000"),
        );
    }
    if c.unknowns.is_empty() {
        out.push(
            Diagnostic::new("calibration.unknowns", "no unknown listed")
                .expected("a list of {path, what, values, bounds, why}"),
        );
    }
    let total: usize = c.unknowns.iter().map(|u| u.values.len()).sum();
    if total > MAX_VARIANTS {
        out.push(
            Diagnostic::new("calibration.unknowns", &format!("{total} variants in all"))
                .expected(&format!("at most {MAX_VARIANTS}")),
        );
    }
    let tree = super::tree::to_tree(s);
    for (i, u) in c.unknowns.iter().enumerate() {
        let p = format!("calibration.unknowns[{i}]");
        let path = super::tree::normalise_path(&u.path);
        let mut bad_path = false;
        for (k, v) in u.values.iter().enumerate() {
            let mut probe = tree.clone();
            if let Err(m) = super::tree::set(&mut probe, &path, v) {
                let (where_, what) = if super::tree::get(&tree, &path).is_none() {
                    if bad_path {
                        continue;
                    }
                    bad_path = true;
                    (
                        format!("{p}.path"),
                        "a dotted path of a value the study sets, e.g. drive.r",
                    )
                } else {
                    (
                        format!("{p}.values[{k}]"),
                        "a value of the kind the study holds there",
                    )
                };
                out.push(Diagnostic::new(&where_, &m).expected(what));
            }
        }
        if u.values.is_empty() {
            out.push(
                Diagnostic::new(&format!("{p}.values"), "no value listed")
                    .expected("a list of values to try"),
            );
        }
        if !(u.scale.is_finite() && u.scale > 0.0) {
            out.push(
                Diagnostic::new(&format!("{p}.scale"), &format!("got {}", u.scale))
                    .expected("a finite number > 0"),
            );
        }
        for (k, v) in u.values.iter().enumerate() {
            if let Scalar::Number(x) = v
                && !x.is_finite()
            {
                out.push(
                    Diagnostic::new(&format!("{p}.values[{k}]"), &format!("got {x}"))
                        .expected("a finite number"),
                );
            }
        }
    }
    out
}
