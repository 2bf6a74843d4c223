//! The history of one sample: decimated rows of the contact point's motion and forces,
//! and where they go ([`HistorySink`]: nothing, or memory preallocated so that the time
//! loop does not allocate).

use super::params::Params;
use serde::Serialize;

/// One decimated history row (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HistoryRow {
    /// Time (s).
    pub t: f64,
    /// Contact point displacement (m).
    pub ux: f64,
    /// Contact point displacement along y (m).
    pub uy: f64,
    /// Normal force (N).
    pub f_n: f64,
    /// Tangential force along t (N, signed).
    pub f_t: f64,
    /// Tangential velocity (m/s, signed).
    pub v_t: f64,
    /// 0 free, 1 sliding, 2 sticking.
    pub state: u8,
    /// The drive force (F_x, F_y) the kernel applied at this time (N).
    pub fd: (f64, f64),
    /// The tube's displacement (x, y) at each support besides the wear specimen, in
    /// [`Params::others`] order (m); (0, 0) past the last one.
    pub others: [(f64, f64); OTHER_SUPPORTS],
}

/// Supports besides the wear specimen a history row has room for (the kernel's limit
/// less one).
pub const OTHER_SUPPORTS: usize = 3;

/// Where history rows go. [`NoHistory`] costs nothing. A sink records the first sample
/// of a batch (lane 0) unless it says otherwise ([`LaneHistories`]: one per lane).
pub trait HistorySink {
    /// Record every `every` steps from `from` seconds (None: record nothing).
    fn plan(&self) -> Option<(f64, usize)>;
    /// Store one row.
    fn record(&mut self, row: HistoryRow);
    /// The plan for lane `lane` of a batch: [`HistorySink::plan`] for lane 0, nothing for
    /// the others.
    fn lane_plan(&self, lane: usize) -> Option<(f64, usize)> {
        if lane == 0 { self.plan() } else { None }
    }
    /// Store one row of lane `lane` (called only for a lane with a plan).
    fn record_lane(&mut self, lane: usize, row: HistoryRow) {
        if lane == 0 {
            self.record(row)
        }
    }
}

/// A [`HistorySink`] that records nothing.
pub struct NoHistory;
impl HistorySink for NoHistory {
    fn plan(&self) -> Option<(f64, usize)> {
        None
    }
    fn record(&mut self, _row: HistoryRow) {}
}

/// History kept in memory, preallocated so that the loop does not allocate.
pub struct VecHistory {
    /// Start of the recorded span (s).
    pub from: f64,
    /// End of the recorded span (s).
    pub to: f64,
    /// A row is recorded every `every` steps.
    pub every: usize,
    /// The recorded rows, in time order.
    pub rows: Vec<HistoryRow>,
}

impl VecHistory {
    /// Record between `from` and `to` seconds, at most `max_rows` rows.
    pub fn new(p: &Params, from: f64, to: f64, max_rows: usize) -> Self {
        let span_steps = ((to - from).max(0.0) / p.time.dt).ceil() as usize + 1;
        let every = span_steps.div_ceil(max_rows.max(1)).max(1);
        VecHistory {
            from,
            to,
            every,
            rows: Vec::with_capacity(span_steps / every + 2),
        }
    }
}

impl HistorySink for VecHistory {
    fn plan(&self) -> Option<(f64, usize)> {
        Some((self.from, self.every))
    }
    fn record(&mut self, row: HistoryRow) {
        if row.t <= self.to + 1e-12 && self.rows.len() < self.rows.capacity() {
            self.rows.push(row);
        }
    }
}

/// One history per sample of a batch: lane i records into the i-th (lanes beyond the
/// slice, a group's padding, record nothing).
pub struct LaneHistories<'a>(pub &'a mut [VecHistory]);

impl HistorySink for LaneHistories<'_> {
    fn plan(&self) -> Option<(f64, usize)> {
        self.lane_plan(0)
    }
    fn record(&mut self, row: HistoryRow) {
        self.record_lane(0, row)
    }
    fn lane_plan(&self, lane: usize) -> Option<(f64, usize)> {
        self.0.get(lane).and_then(|h| h.plan())
    }
    fn record_lane(&mut self, lane: usize, row: HistoryRow) {
        if let Some(h) = self.0.get_mut(lane) {
            h.record(row)
        }
    }
}
