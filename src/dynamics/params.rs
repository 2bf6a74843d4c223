//! Fully resolved inputs of one simulation, SI units (β in radians here).

use super::regime::Regimes;
use crate::rig::ModalBasis;
use serde::{Deserialize, Serialize};

/// Friction law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrictionModel {
    /// Coulomb with stick and slip (Antunes et al. 1990; Code_Aster / Cast3M style).
    StickSlip,
    /// Regularised Coulomb: F_t = −μ F_n v_t / max(|v_t|, v_reg).
    Regularized,
}

impl FrictionModel {
    /// The law's name as written in studies (its serde name).
    pub const fn as_str(self) -> &'static str {
        match self {
            FrictionModel::StickSlip => "stick_slip",
            FrictionModel::Regularized => "regularized",
        }
    }
}

/// Annular support (docs/MODEL.md §2.3 "Support and impact").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactParams {
    /// Impact stiffness K_c (N/m).
    pub kc: f64,
    /// Contact damping C_c (N·s/m).
    pub cc: f64,
    /// Diametral gap g (m).
    pub gap: f64,
    /// Support centre offset (m).
    pub x0: f64,
    /// Support centre offset along y (m).
    pub y0: f64,
}

impl ContactParams {
    /// Radial clearance c = g / 2 (m).
    pub fn clearance(&self) -> f64 {
        0.5 * self.gap
    }
}

/// Friction law and its parameters, defaults already applied.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrictionParams {
    /// Which friction law.
    pub model: FrictionModel,
    /// Sliding coefficient μ_d.
    pub mu_d: f64,
    /// Static coefficient μ_s.
    pub mu_s: f64,
    /// Stick stiffness K_t (N/m).
    pub k_t: f64,
    /// Stick damping C_t (N·s/m).
    pub c_t: f64,
    /// Stick speed threshold (m/s).
    pub v_stick: f64,
    /// Regularisation speed (m/s).
    pub v_reg: f64,
}

/// Eccentric-mass generator, paper eqs. (5)–(6).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriveParams {
    /// First eccentric mass (kg).
    pub m1: f64,
    /// Second eccentric mass (kg).
    pub m2: f64,
    /// Gyration radius r (m).
    pub r: f64,
    /// Correction factor α.
    pub alpha: f64,
    /// Generator angle β (rad).
    pub beta_rad: f64,
    /// Excitation frequency f (Hz).
    pub f_hz: f64,
}

impl DriveParams {
    /// Force amplitudes along u and v (N): α (2π f)² r (m1 ± m2).
    pub fn amplitudes(&self) -> (f64, f64) {
        let w = 2.0 * std::f64::consts::PI * self.f_hz;
        let base = self.alpha * w * w * self.r;
        (base * (self.m1 + self.m2), base * (self.m1 - self.m2))
    }
}

/// Time integration of one sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeParams {
    /// Time step (s).
    pub dt: f64,
    /// Simulated duration (s).
    pub t_end: f64,
    /// Start of the averaging window (s).
    pub t_avg: f64,
}

impl TimeParams {
    /// Number of steps, and index of the first step whose end lies in the averaging window.
    pub fn steps(&self) -> (usize, usize) {
        let n = (self.t_end / self.dt).round() as usize;
        let i0 = ((self.t_avg / self.dt).round() as usize).min(n);
        (n, i0)
    }
}

/// Everything one sample needs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Params {
    /// Modal basis of the tube.
    pub basis: ModalBasis,
    /// The annular support.
    pub contact: ContactParams,
    /// Friction law and coefficients.
    pub friction: FrictionParams,
    /// The eccentric-mass generator.
    pub drive: DriveParams,
    /// Time step, duration and averaging window.
    pub time: TimeParams,
    /// Regime classification thresholds.
    pub regimes: Regimes,
}

impl Params {
    /// Stability limit of the kernel's integrator (s), see [`crate::dynamics::kernel`] and
    /// [`crate::dynamics::propagator::stability_limit`]: the modes themselves are
    /// propagated exactly (no limit); the contact springs act through the force kicks, and
    /// the limit is the smallest dt at which the linearised step map of the modal basis
    /// with one spring and one damper at the contact point grows (spectral radius > 1).
    /// One direction sees max(K_c, K_t) with max(C_c, C_t) (normal and tangential springs
    /// act in orthogonal directions, so one direction sees at most the larger). For one
    /// undamped mode this is the root of 2 cos ω dt − (K dt/(m ω)) sin ω dt = −2, near
    /// dt = 2/sqrt(ω² + K/m) (the central-difference limit of the stiffened mode); the
    /// tests `stability_limit_is_sharp` and `stability_limit_includes_the_stick_spring`
    /// run ±5 % around it. The regularised friction law adds a state-dependent damping
    /// μ F_n / v_reg that this static limit cannot include.
    pub fn stability_limit(&self) -> f64 {
        let k_t = match self.friction.model {
            FrictionModel::StickSlip => self.friction.k_t,
            FrictionModel::Regularized => 0.0,
        };
        let c_t = match self.friction.model {
            FrictionModel::StickSlip => self.friction.c_t,
            FrictionModel::Regularized => 0.0,
        };
        // One direction sees the larger spring; take the larger damper with it.
        let k = self.contact.kc.max(k_t);
        let c = self.contact.cc.max(c_t);
        crate::dynamics::propagator::stability_limit(&self.basis, k, c)
    }
}

#[cfg(test)]
mod tests {
    use super::FrictionModel;

    #[test]
    fn friction_names_are_the_serde_names() {
        for m in [FrictionModel::StickSlip, FrictionModel::Regularized] {
            let yaml = serde_yaml::to_string(&m).unwrap();
            assert_eq!(yaml.trim(), m.as_str());
        }
    }
}
