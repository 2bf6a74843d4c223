//! Modal basis of the rig: tabulated modes, beam finite elements, or the hybrid of both.
//!
//! The same N bending modes exist in x and in y (axisymmetric tube), so a basis of N modes
//! gives 2N modal coordinates. Each mode n obeys (paper eq. 3, MODEL.md §2)
//!
//! ```text
//!   m_n q̈ + a_n q̇ + k_n q = φd_n F_drive + φc_n F_contact,   a_n = 2 ξ_n sqrt(k_n m_n)
//! ```
//!
//! with φc_n, φd_n the shape at the contact and drive points. Units: Hz, kg, N/m.

pub mod beam;

use nalgebra::{DMatrix, SymmetricEigen};
use serde::Serialize;

/// One bending mode (per direction).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mode {
    pub f_hz: f64,
    pub m_kg: f64,
    pub k_n_per_m: f64,
    pub xi: f64,
    pub phi_contact: f64,
    pub phi_drive: f64,
}

impl Mode {
    /// Angular frequency ω_n = sqrt(k_n / m_n) (rad/s).
    pub fn omega(&self) -> f64 {
        (self.k_n_per_m / self.m_kg).sqrt()
    }
    /// Modal damping coefficient a_n = 2 ξ_n sqrt(k_n m_n) (N·s/m).
    pub fn damping(&self) -> f64 {
        2.0 * self.xi * (self.k_n_per_m * self.m_kg).sqrt()
    }
}

/// The modal basis used by the kernel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalBasis {
    pub modes: Vec<Mode>,
}

impl ModalBasis {
    /// Effective mass of the contact point, m_c = 1 / Σ φc_n² / m_n (kg): the mass a force
    /// applied suddenly at the contact point sees.
    pub fn contact_effective_mass(&self) -> f64 {
        let s: f64 = self
            .modes
            .iter()
            .map(|m| m.phi_contact * m.phi_contact / m.m_kg)
            .sum();
        1.0 / s
    }

    /// Largest modal mass (kg) and its stiffness: used for default stick damping.
    pub fn heaviest_mode(&self) -> Option<&Mode> {
        self.modes.iter().max_by(|a, b| a.m_kg.total_cmp(&b.m_kg))
    }

    /// Highest angular frequency (rad/s) of one direction with an extra spring `k_extra`
    /// (N/m) at the contact point: sqrt(λ_max) of M⁻¹ (K + k_extra φc φcᵀ), computed as the
    /// symmetric matrix M^-1/2 (K + k φφᵀ) M^-1/2.
    pub fn omega_max_with_contact_spring(&self, k_extra: f64) -> f64 {
        let n = self.modes.len();
        let mut a = DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                let mi = &self.modes[i];
                let mj = &self.modes[j];
                let mut v = k_extra * mi.phi_contact * mj.phi_contact;
                if i == j {
                    v += mi.k_n_per_m;
                }
                a[(i, j)] = v / (mi.m_kg * mj.m_kg).sqrt();
            }
        }
        let eig = SymmetricEigen::new(a);
        eig.eigenvalues.iter().cloned().fold(0.0, f64::max).sqrt()
    }
}
