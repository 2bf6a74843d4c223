//! Sweeps over excitation settings (`sweeps:`): one Monte-Carlo study per grid point
//! ([`crate::study::planning`] makes the grid points' cases).

use super::values::OrderedMap;
use serde::{Deserialize, Serialize};

/// A sweep over excitation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// Folder-safe name; grid points are the cases `<name>-<k>`.
    pub name: String,
    /// The case that runs at every grid point.
    pub case: String,
    /// Samples per grid point (default: the case's).
    #[serde(default)]
    pub samples: Option<u64>,
    /// Values per swept variable, in order.
    pub grid: OrderedMap<Vec<f64>>,
}

/// Most grid points of one sweep.
pub const MAX_POINTS: usize = 10_000;

/// One grid point of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Point {
    /// Name of the sweep the point belongs to.
    pub sweep: String,
    /// The generated case's name.
    pub case: String,
    /// (variable, value) in the grid's order.
    pub at: Vec<(String, f64)>,
}

impl Sweep {
    /// The number of grid points (the product of the axes' lengths), or None when it does
    /// not fit in a `u64` (16 axes of 16 values are 2^64 points: a wrapped product would
    /// read 0). Checked, so that a grid too large is refused as too large.
    pub fn count(&self) -> Option<u64> {
        self.grid
            .iter()
            .try_fold(1u64, |n, (_, v)| n.checked_mul(v.len() as u64))
    }

    /// The grid points, the last variable fastest (none when the grid is empty or has more
    /// than [`MAX_POINTS`]: validation refuses it).
    pub fn points(&self) -> Vec<Point> {
        match self.count() {
            Some(total) if !self.grid.is_empty() && total <= MAX_POINTS as u64 => {
                (0..total as usize).filter_map(|k| self.point(k)).collect()
            }
            _ => Vec::new(),
        }
    }

    /// Grid point `k` (None outside the grid, or for a grid validation refuses).
    pub fn point(&self, k: usize) -> Option<Point> {
        let total = self.count()?;
        if self.grid.is_empty() || total > MAX_POINTS as u64 || k as u64 >= total {
            return None;
        }
        let mut rest = k;
        let mut at = vec![(String::new(), 0.0); self.grid.len()];
        for (d, (name, vals)) in self.grid.0.iter().enumerate().rev() {
            at[d] = (name.clone(), vals[rest % vals.len()]);
            rest /= vals.len();
        }
        Some(Point {
            sweep: self.name.clone(),
            case: format!("{}-{k}", self.name),
            at,
        })
    }
}
