//! The friction law at the support (`friction:`).

use crate::dynamics::FrictionModel;
use serde::{Deserialize, Serialize};

/// The friction law at the support (`friction:`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Friction {
    /// Which law: Coulomb with stick and slip (`stick_slip`) or regularised Coulomb
    /// (`regularized`).
    pub model: FrictionModel,
    /// Sliding (dynamic) friction coefficient μ_d. The paper takes μ_s = μ_d = μ.
    pub mu: f64,
    /// Static coefficient μ_s; defaults to `mu`.
    #[serde(default)]
    pub mu_static: Option<f64>,
    /// Stick tangential stiffness K_t (N/m). Default: see `DEFAULT_K_T`.
    #[serde(default)]
    pub k_t: Option<f64>,
    /// Stick tangential damping C_t (N·s/m). Default: critical damping of the contact
    /// point's effective mass on K_t, 2 sqrt(K_t m_c), m_c = 1 / Σ φc²/m_n.
    #[serde(default)]
    pub c_t: Option<f64>,
    /// Sliding speed below which a sliding contact sticks (m/s).
    #[serde(default = "default_v_stick")]
    pub v_stick: f64,
    /// Regularisation speed of the regularised law (m/s).
    #[serde(default = "default_v_reg")]
    pub v_reg: f64,
}

/// Default stick stiffness K_t (N/m). Code_Aster's SDND104 notes 9e5 N/m as stable at
/// dt = 3e-5 s; 5e5 N/m keeps the stuck oscillator well resolved on the paper's basis.
pub const DEFAULT_K_T: f64 = 5.0e5;

/// Default sliding speed below which a sliding contact sticks (m/s).
pub const DEFAULT_V_STICK: f64 = 1.0e-4;
/// Default regularisation speed of the regularised law (m/s).
pub const DEFAULT_V_REG: f64 = 1.0e-3;

fn default_v_stick() -> f64 {
    DEFAULT_V_STICK
}
fn default_v_reg() -> f64 {
    DEFAULT_V_REG
}
