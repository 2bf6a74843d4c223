//! Simulation kernel: integrator, contact, friction, drive, wear statistics.

pub mod ceiling;
pub(crate) mod contact;
pub mod dispatch;
pub mod drive;
pub mod features;
pub mod history;
pub mod kernel;
pub mod measured_force;
pub(crate) mod multi;
pub mod params;
pub mod propagator;
pub mod random_force;
pub mod regime;
pub(crate) mod simd;
pub mod stats;
mod support;
pub mod tally;

pub use dispatch::{
    BATCH, Isa, LaneKernel, has_fma, simulate, simulate_batch, simulate_batch_history,
    simulate_batch_history_on, simulate_batch_on,
};
pub use features::{Feature, MotionFeatures, RegimeSetting};
pub use kernel::{
    EnergyBalance, HistoryRow, HistorySink, LaneHistories, NoHistory, Options, Run, SimError,
    SupportEnergy, VecHistory,
};
pub use params::{FrictionModel, OtherSupport, Params, Shape};
pub use regime::{Regime, Regimes};
pub use stats::{Outputs, SupportOutputs};
