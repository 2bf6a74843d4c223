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
//!     realisations: 1    # R force realisations per parameter set (N × R runs)
//!     repeat_sets: 16    # R = 1: the first K sets run once more (the variance share)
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

/// Most force realisations per parameter set (`drive.random.realisations`).
pub const MAX_REALISATIONS: u64 = 64;

/// Parameter sets run once more when R = 1 and `repeat_sets` is not given (at most N).
pub const DEFAULT_REPEAT_SETS: u64 = 16;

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
    /// Force realisations R per parameter set (default 1): a case runs
    /// `sampling.samples` × R simulations, run s being set s / R with realisation s % R.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub realisations: Option<u64>,
    /// With R = 1: the first K parameter sets run once more with realisation 1 (kept in
    /// `repeats.csv`) to estimate the realisation's share of W̄'s variance (default
    /// min([`DEFAULT_REPEAT_SETS`], N); 0: no estimate).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub repeat_sets: Option<u64>,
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

    /// Force realisations per parameter set R (1 when not given).
    pub fn realisations(&self) -> u64 {
        self.realisations.unwrap_or(1)
    }

    /// With R = 1, the parameter sets run again with realisation 1 out of `n` sets:
    /// `repeat_sets`, or min(16, n); 0 with R > 1, with `repeat_sets: 0` or with fewer
    /// than 2 sets.
    pub fn repeat_sets(&self, n: u64) -> u64 {
        if self.realisations() > 1 {
            return 0;
        }
        let k = self
            .repeat_sets
            .unwrap_or(DEFAULT_REPEAT_SETS.min(n))
            .min(n);
        if k < 2 { 0 } else { k }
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
