//! Simulation kernel: integrator, contact, friction, drive, wear statistics.

pub(crate) mod contact;
pub mod drive;
pub mod features;
pub mod history;
pub mod kernel;
mod lane_kernel;
pub mod params;
pub mod propagator;
pub mod regime;
pub(crate) mod simd;
pub mod stats;

pub use features::{Feature, MotionFeatures, RegimeSetting};
pub use kernel::{
    BATCH, EnergyBalance, HistoryRow, HistorySink, LaneHistories, LaneKernel, NoHistory, Options,
    Run, SimError, VecHistory, simulate, simulate_batch, simulate_batch_history,
    simulate_batch_history_on, simulate_batch_on,
};
pub use params::{FrictionModel, Params};
pub use regime::{Regime, Regimes};
pub use stats::Outputs;
