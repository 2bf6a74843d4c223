//! A random drive (`drive.random`): a stationary Gaussian force per direction given by its
//! one-sided PSD, a flat band or a table (docs/STUDY.md, "`drive`"; docs/MODEL.md §2.2a):
//!
//! ```yaml
//! drive:
//!   random:
//!     x: {band_hz: [5, 80], rms_n: 2.0}            # flat between 5 and 80 Hz, 2 N rms
//!     y: {psd: [[5, 0.02], [20, 0.02], [80, 0.002]]}  # N²/Hz, log-log interpolated
//!     coherence: 0.0     # γ: x–y coherence γ² at every frequency (0: independent)
//!     lines: 128         # cosines per direction (Shinozuka's spectral representation)
//! ```
//! A direction left out has no force. Which keys a direction has, and their values, are
//! checked in [`crate::study::validate_drive`].

use crate::dynamics::params::{Psd, RandomSpec};
use serde::{Deserialize, Serialize};

/// Lines per direction when `lines` is not given: enough for a Gaussian force over a band
/// of a few octaves, at a cost of about 4 operations per line per coarse step.
pub const DEFAULT_LINES: u32 = 128;

/// Most lines per direction a random drive may have.
pub const MAX_LINES: u32 = 4096;

/// `drive.random`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Random {
    /// The force along x; absent: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x: Option<Direction>,
    /// The force along y; absent: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y: Option<Direction>,
    /// Coherence γ of x and y, in [0, 1] (default 0: independent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coherence: Option<f64>,
    /// Lines per direction (default [`DEFAULT_LINES`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lines: Option<u32>,
}

/// One direction's PSD: a flat band (`band_hz`, `rms_n`) or a table (`psd`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Direction {
    /// The flat band's edges [lo, hi] (Hz).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub band_hz: Option<Vec<f64>>,
    /// The flat band's rms (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rms_n: Option<f64>,
    /// The table [[f (Hz), S (N²/Hz)], …], f increasing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub psd: Option<Vec<Vec<f64>>>,
}

impl Direction {
    /// The PSD in the kernel's terms (a malformed direction, which validation refuses,
    /// gives the band or table of what it has, NaN for what it lacks).
    pub fn psd(&self) -> Psd {
        match (&self.psd, &self.band_hz) {
            (Some(t), _) => Psd::Table(
                t.iter()
                    .map(|p| {
                        (
                            p.first().copied().unwrap_or(f64::NAN),
                            p.get(1).copied().unwrap_or(f64::NAN),
                        )
                    })
                    .collect(),
            ),
            (None, b) => {
                let b = b.as_deref().unwrap_or(&[]);
                Psd::Band {
                    lo_hz: b.first().copied().unwrap_or(f64::NAN),
                    hi_hz: b.get(1).copied().unwrap_or(f64::NAN),
                    rms_n: self.rms_n.unwrap_or(f64::NAN),
                }
            }
        }
    }
}

impl Random {
    /// The drive's spectra in the kernel's terms.
    pub fn spec(&self) -> RandomSpec {
        RandomSpec {
            x: self.x.as_ref().map(Direction::psd),
            y: self.y.as_ref().map(Direction::psd),
            lines: self.lines.unwrap_or(DEFAULT_LINES) as usize,
            coherence: self.coherence.unwrap_or(0.0),
        }
    }

    /// The force's mean zero up-crossing rate (Hz),
    /// [`crate::dynamics::params::RandomParams::crossing_hz`].
    pub fn crossing_hz(&self) -> f64 {
        crate::dynamics::params::RandomParams {
            spec: self.spec(),
            key: Default::default(),
        }
        .crossing_hz()
    }
}
