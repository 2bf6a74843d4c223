//! A force history measured on a rig, replayed at the drive point (issue 32;
//! docs/MODEL.md §2.2b).
//!
//! # Equations
//! The record is rows (t_i, F_x,i, F_y,i), t strictly increasing; the replay starts at
//! the record's first time: the simulation's t = 0 is t_0. At a step time t_k = k dt the
//! force is the linear interpolation of the record at τ = t_k (once), or at
//! τ = t_k mod P (`repeat`, period P), times the scale s:
//! ```text
//!   F(t_k) = s (F_i + (F_{i+1} − F_i) (τ − τ_i) / (τ_{i+1} − τ_i)),  τ_i = t_i − t_0 ≤ τ < τ_{i+1}
//! ```
//! Repeated, the segment after the last row runs to the first row at τ = P; the default
//! period is the record's span plus its last interval, P = τ_{n−1} + (τ_{n−1} − τ_{n−2})
//! (a record sampled at a uniform Δt whose last row is not a repeat of the first: n Δt).
//! Once, τ never passes the last row (the study is refused when the record is shorter
//! than the run). Units: s, N.
//!
//! The record is the same for every sample of a case (one table shared by its lanes);
//! only the scale is per lane. Every lane kernel interpolates once per step, in scalar,
//! and multiplies by each lane's scale: each lane is, bit for bit, its sample alone.
//! The cursor moves forward one row at a time (back to row 0 at a wrap): O(1) per step,
//! no allocation in the loop.

use super::simd::Simd;
use std::sync::Arc;

/// A force record: times (s, from the first row's) and forces (N).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// τ_i = t_i − t_0 (s), strictly increasing from 0.
    tau: Vec<f64>,
    /// F_x,i (N).
    fx: Vec<f64>,
    /// F_y,i (N).
    fy: Vec<f64>,
}

impl Table {
    /// The record of rows (t (s), F_x (N), F_y (N)); None unless there are at least two
    /// rows, every number finite and t strictly increasing.
    pub fn new(rows: &[(f64, f64, f64)]) -> Option<Self> {
        let ok = rows.len() >= 2
            && rows
                .iter()
                .all(|r| r.0.is_finite() && r.1.is_finite() && r.2.is_finite())
            && rows.windows(2).all(|w| w[1].0 > w[0].0);
        if !ok {
            return None;
        }
        let t0 = rows[0].0;
        Some(Table {
            tau: rows.iter().map(|r| r.0 - t0).collect(),
            fx: rows.iter().map(|r| r.1).collect(),
            fy: rows.iter().map(|r| r.2).collect(),
        })
    }

    /// Rows.
    pub fn len(&self) -> usize {
        self.tau.len()
    }

    /// Whether the record has no row (never: [`Table::new`] needs two).
    pub fn is_empty(&self) -> bool {
        self.tau.is_empty()
    }

    /// The record's span t_{n−1} − t_0 (s).
    pub fn span(&self) -> f64 {
        self.tau[self.tau.len() - 1]
    }

    /// The default replay period: the span plus the last interval (s).
    pub fn default_period(&self) -> f64 {
        let n = self.tau.len();
        self.span() + (self.tau[n - 1] - self.tau[n - 2])
    }

    /// The largest |F| = √(F_x² + F_y²) of the record (N).
    pub fn peak(&self) -> f64 {
        self.fx
            .iter()
            .zip(&self.fy)
            .map(|(x, y)| x.hypot(*y))
            .fold(0.0, f64::max)
    }

    /// The record's mean frequency (Hz): the crossings of its mean per second over two
    /// (over n mean intervals of the n rows),
    /// of the direction with the larger rms (a harmonic force's frequency; what the
    /// per-cycle outputs, e.g. impacts per cycle, count cycles of). None without a
    /// crossing.
    pub fn mean_frequency(&self) -> Option<f64> {
        let rms = |f: &[f64]| {
            let m = f.iter().sum::<f64>() / f.len() as f64;
            (f.iter().map(|x| (x - m) * (x - m)).sum::<f64>(), m)
        };
        let ((vx, mx), (vy, my)) = (rms(&self.fx), rms(&self.fy));
        let (f, m) = if vx >= vy {
            (&self.fx, mx)
        } else {
            (&self.fy, my)
        };
        let crossings = f
            .windows(2)
            .filter(|w| (w[0] - m).signum() != (w[1] - m).signum() && w[1] != m)
            .count();
        // over n mean intervals (n rows: a periodic record's period when uniform)
        let n = self.tau.len() as f64;
        (crossings > 0).then(|| crossings as f64 / (2.0 * self.span() * n / (n - 1.0)))
    }

    /// (F_x, F_y) at τ (s from the first row; 0 ≤ τ < `period` when `repeat`, else
    /// clamped to the last row), from row `*cursor` on (moved to τ's row; back to 0 when
    /// τ is before it).
    #[inline]
    pub fn at(&self, tau: f64, period: f64, repeat: bool, cursor: &mut usize) -> (f64, f64) {
        let n = self.tau.len();
        if tau < self.tau[*cursor] {
            *cursor = 0;
        }
        while *cursor + 1 < n && self.tau[*cursor + 1] <= tau {
            *cursor += 1;
        }
        let i = *cursor;
        let (j, tau_j) = if i + 1 < n {
            (i + 1, self.tau[i + 1])
        } else if repeat {
            (0, period)
        } else {
            return (self.fx[i], self.fy[i]);
        };
        let w = (tau - self.tau[i]) / (tau_j - self.tau[i]);
        (
            (self.fx[j] - self.fx[i]).mul_add(w, self.fx[i]),
            (self.fy[j] - self.fy[i]).mul_add(w, self.fy[i]),
        )
    }
}

/// One sample's replay: the record, its period, once or repeated, and the scale.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// The record (shared by the samples of a case).
    pub table: Arc<Table>,
    /// Replayed periodically.
    pub repeat: bool,
    /// The period P (s) when repeated.
    pub period: f64,
    /// The factor s on the force.
    pub scale: f64,
}

impl Replay {
    /// τ of time t (s): t once, t mod P repeated.
    #[inline]
    fn tau(&self, t: f64) -> f64 {
        if !self.repeat {
            return t;
        }
        let tau = t - (t / self.period).floor() * self.period;
        if tau >= self.period {
            tau - self.period
        } else {
            tau.max(0.0)
        }
    }

    /// The unscaled force at time t (s) with a cursor.
    #[inline]
    fn unscaled(&self, t: f64, cursor: &mut usize) -> (f64, f64) {
        self.table.at(self.tau(t), self.period, self.repeat, cursor)
    }

    /// The force (F_x, F_y) at time t (N), from the start of the record (a search from
    /// row 0; the kernels move a cursor instead, to the same numbers).
    pub fn force(&self, t: f64) -> (f64, f64) {
        let (x, y) = self.unscaled(t, &mut 0);
        (self.scale * x, self.scale * y)
    }
}

/// The replays of [`Simd::W`] samples of one case side by side: one record, one period,
/// a scale per lane. Allocated before the time loop (an `Arc` of the record).
#[derive(Debug, Clone)]
pub(crate) struct ReplayLanes<V: Simd> {
    replay: Replay,
    scale: V,
    dt: f64,
    k: u64,
    cursor: usize,
    /// The unscaled force at t_k.
    f: (f64, f64),
}

impl<V: Simd> ReplayLanes<V> {
    /// The replays `replay(i)` (lane i) on the grid of step `dt`, at t = 0; None when the
    /// lanes' drive is not a replay. Every lane must replay the same record the same way
    /// (the batches' grouping sees to it: [`super::params::DriveParams::lanes_key`]).
    pub fn new(replay: impl Fn(usize) -> Option<Replay>, dt: f64) -> Option<Self> {
        let first = replay(0)?;
        for i in 1..V::W {
            let r = replay(i).expect("every lane of a group has the same kind of drive");
            assert!(
                Arc::ptr_eq(&r.table, &first.table) || r.table == first.table,
                "one record per group"
            );
            assert!(r.repeat == first.repeat && r.period.to_bits() == first.period.to_bits());
        }
        let scale = V::from_fn(|i| replay(i).map_or(0.0, |r| r.scale));
        // (before the time loop: the lanes' replays are built once more here)
        let mut cursor = 0;
        let f = first.unscaled(0.0, &mut cursor);
        Some(ReplayLanes {
            replay: first,
            scale,
            dt,
            k: 0,
            cursor,
            f,
        })
    }

    /// Move to the next grid time.
    #[inline(always)]
    pub fn advance(&mut self) {
        self.k += 1;
        let t = self.k as f64 * self.dt;
        self.f = self.replay.unscaled(t, &mut self.cursor);
    }

    /// The force `(fx, fy)` with this replay's added, at the current grid time (N).
    #[inline(always)]
    pub fn add(&self, (fx, fy): (V, V)) -> (V, V) {
        (
            self.scale.mul_add(V::splat(self.f.0), fx),
            self.scale.mul_add(V::splat(self.f.1), fy),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> Table {
        Table::new(&[
            (1.0, 0.0, 2.0),
            (1.5, 4.0, 2.0),
            (2.0, -4.0, 0.0),
            (3.0, 0.0, -2.0),
        ])
        .unwrap()
    }

    /// Linear interpolation between the rows, the last segment back to row 0 when
    /// repeated, the last row held once, against values worked by hand.
    #[test]
    fn interpolates_between_rows() {
        let t = table();
        assert_eq!(t.span(), 2.0);
        assert_eq!(t.default_period(), 3.0);
        let r = |repeat| Replay {
            table: Arc::new(t.clone()),
            repeat,
            period: 3.0,
            scale: 0.5,
        };
        let rep = r(true);
        assert_eq!(rep.force(0.0), (0.0, 1.0));
        assert_eq!(rep.force(0.25), (1.0, 1.0));
        assert_eq!(rep.force(0.75), (0.0, 0.5));
        assert_eq!(rep.force(1.5), (-1.0, -0.5));
        // after the last row (τ = 2): to row 0 at τ = 3
        assert_eq!(rep.force(2.5), (0.0, 0.0));
        // a period later, the same
        assert_eq!(rep.force(3.25), (1.0, 1.0));
        assert_eq!(rep.force(6.75), rep.force(0.75));
        let once = r(false);
        assert_eq!(once.force(2.5), (0.0, -1.0));
    }

    /// The refusals: one row, a time not after the one before, a number not finite.
    #[test]
    fn refuses_what_cannot_be_replayed() {
        assert!(Table::new(&[(0.0, 1.0, 1.0)]).is_none());
        assert!(Table::new(&[(0.0, 1.0, 1.0), (0.0, 1.0, 1.0)]).is_none());
        assert!(Table::new(&[(0.0, 1.0, 1.0), (1.0, f64::NAN, 1.0)]).is_none());
    }

    /// The lanes' cursor gives, step by step and across wraps, the search from row 0's
    /// numbers bit for bit, each lane with its scale.
    #[test]
    fn lanes_follow_the_closed_form() {
        let rows: Vec<(f64, f64, f64)> = (0..40)
            .map(|i| {
                let t = i as f64 * 0.013;
                (t, (7.0 * t).sin(), (3.0 * t).cos())
            })
            .collect();
        let t = Arc::new(Table::new(&rows).unwrap());
        let reps: Vec<Replay> = [1.0, -0.5]
            .iter()
            .map(|&s| Replay {
                table: t.clone(),
                repeat: true,
                period: t.default_period(),
                scale: s,
            })
            .collect();
        let dt = 1e-3;
        let mut lanes =
            ReplayLanes::<crate::dynamics::simd::X2<f64>>::new(|i| Some(reps[i].clone()), dt)
                .unwrap();
        for k in 0..3000u64 {
            let zero = crate::dynamics::simd::X2::<f64>::splat(0.0);
            let (x, y) = lanes.add((zero, zero));
            for (i, r) in reps.iter().enumerate() {
                let (ex, ey) = r.force(k as f64 * dt);
                assert_eq!(
                    x.lane(i).to_bits(),
                    (ex + 0.0).to_bits(),
                    "step {k} lane {i}"
                );
                assert_eq!(
                    y.lane(i).to_bits(),
                    (ey + 0.0).to_bits(),
                    "step {k} lane {i}"
                );
            }
            lanes.advance();
        }
    }

    /// A sampled cosine's mean frequency is its frequency (to the crossings' count).
    #[test]
    fn mean_frequency_of_a_cosine() {
        let rows: Vec<(f64, f64, f64)> = (0..10_000)
            .map(|i| {
                let t = i as f64 * 1e-4;
                (t, 0.1, 3.0 * (std::f64::consts::TAU * 25.0 * t + 0.3).cos())
            })
            .collect();
        let f = Table::new(&rows).unwrap().mean_frequency().unwrap();
        assert!((f - 25.0).abs() < 25.0 * 0.01, "{f}");
    }
}
