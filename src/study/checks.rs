//! The checks of one value each (positive, finite, an angle, a ratio, …) that the
//! validations of a study share, and the diagnostics they find.

use super::error::{Diagnostic, number};

/// Largest magnitude of an angle in degrees (one turn, either way).
pub const MAX_ANGLE_DEG: f64 = 360.0;

/// The diagnostics found so far, with the checks of one value each.
pub(crate) struct Check {
    /// The problems, in the order found.
    pub(crate) out: Vec<Diagnostic>,
}

impl Check {
    /// No problem found yet.
    pub(crate) fn new() -> Self {
        Check { out: Vec::new() }
    }

    pub(crate) fn err(&mut self, path: &str, msg: String, expected: &str) {
        self.out
            .push(Diagnostic::new(path, &msg).expected(expected));
    }
    /// finite and > 0
    pub(crate) fn positive(&mut self, path: &str, x: f64) {
        if !(x.is_finite() && x > 0.0) {
            self.err(
                path,
                format!("must be a positive number, got {}", number(x)),
                "a finite number > 0",
            );
        }
    }
    /// finite and ≥ 0
    pub(crate) fn non_negative(&mut self, path: &str, x: f64) {
        if !(x.is_finite() && x >= 0.0) {
            self.err(
                path,
                format!("must be zero or positive, got {}", number(x)),
                "a finite number ≥ 0",
            );
        }
    }
    pub(crate) fn finite(&mut self, path: &str, x: f64) {
        if !x.is_finite() {
            self.err(
                path,
                format!("must be a finite number, got {}", number(x)),
                "a finite number",
            );
        }
    }
    /// an angle in degrees: finite and from −[`MAX_ANGLE_DEG`] to +[`MAX_ANGLE_DEG`] (any
    /// direction once round, either way; 1e300° is a typo, not an angle)
    pub(crate) fn angle(&mut self, path: &str, x: f64) {
        if !(x.is_finite() && x.abs() <= MAX_ANGLE_DEG) {
            self.err(
                path,
                format!(
                    "must be an angle from −{} to {} degrees, got {}",
                    number(MAX_ANGLE_DEG),
                    number(MAX_ANGLE_DEG),
                    number(x)
                ),
                "an angle in degrees, e.g. 45 (at most one turn either way)",
            );
        }
    }
    /// damping ratio in [0, 1)
    pub(crate) fn ratio(&mut self, path: &str, x: f64) {
        if !(x.is_finite() && (0.0..1.0).contains(&x)) {
            self.err(
                path,
                format!("damping ratio must be in [0, 1), got {}", number(x)),
                "a fraction such as 0.015 (1.5 %), at least 0 and below 1",
            );
        }
    }
    pub(crate) fn fraction(&mut self, path: &str, x: f64) {
        if !(x.is_finite() && (0.0..=1.0).contains(&x)) {
            self.err(
                path,
                format!("must be a fraction in [0, 1], got {}", number(x)),
                "a number from 0 to 1",
            );
        }
    }
}
