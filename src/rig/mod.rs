//! Modal basis of the rig: tabulated modes, beam finite elements, or the hybrid of both.
//!
//! The same N bending modes exist in x and in y (axisymmetric tube), so a basis of N modes
//! gives 2N modal coordinates. Each mode n obeys (paper eq. 3, docs/MODEL.md §2.1; the basis itself: §5)
//!
//! ```text
//!   m_n q̈ + a_n q̇ + k_n q = φd_n F_drive + φc_n F_contact,   a_n = 2 ξ_n sqrt(k_n m_n)
//! ```
//!
//! with φc_n, φd_n the shape at the contact and drive points. Units: Hz, kg, N/m.

pub mod beam;
pub mod hybrid;

use nalgebra::{DMatrix, SymmetricEigen};
use serde::Serialize;

/// One bending mode (per direction).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mode {
    /// Natural frequency f_n (Hz).
    pub f_hz: f64,
    /// Modal mass m_n (kg).
    pub m_kg: f64,
    /// Modal stiffness k_n (N/m).
    pub k_n_per_m: f64,
    /// Modal damping ratio ξ_n (fraction).
    pub xi: f64,
    /// Shape at the contact point, φc_n (dimensionless).
    pub phi_contact: f64,
    /// Shape at the drive point, φd_n (dimensionless).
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
    /// The modes, one per bending mode (the same in x and in y).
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

    /// Highest angular frequency ω (rad/s) of one direction with an extra spring `k_extra`
    /// (N/m) and damper `c_extra` (N·s/m) at the contact point, and the damping ratio ζ of
    /// that mode. ω² is the largest eigenvalue λ of the symmetric matrix
    /// A = M^-1/2 (K + k φc φcᵀ) M^-1/2 with unit eigenvector y; the damping ratio is
    /// ζ = yᵀ M^-1/2 (C + c φc φcᵀ) M^-1/2 y / (2ω), C = diag(a_n) (exact when the damping
    /// does not couple that mode to the others, a Rayleigh-quotient estimate otherwise).
    pub fn omega_zeta_max(&self, k_extra: f64, c_extra: f64) -> (f64, f64) {
        let phi: Vec<f64> = self.modes.iter().map(|m| m.phi_contact).collect();
        self.omega_zeta_max_springs(&[(&phi, k_extra, c_extra)])
    }

    /// [`ModalBasis::omega_zeta_max`] with a spring and a damper at each of several points:
    /// `springs[s]` = (the shape of each mode there, k_s in N/m, c_s in N·s/m); A and C
    /// gain Σ_s k_s φ_s φ_sᵀ and Σ_s c_s φ_s φ_sᵀ (one point: the same numbers as with the
    /// contact point's shapes).
    pub fn omega_zeta_max_springs(&self, springs: &[(&[f64], f64, f64)]) -> (f64, f64) {
        let n = self.modes.len();
        let mut a = DMatrix::<f64>::zeros(n, n);
        let mut c = DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                let mi = &self.modes[i];
                let mj = &self.modes[j];
                let s = (mi.m_kg * mj.m_kg).sqrt();
                let (mut kv, mut cv) = (0.0, 0.0);
                for (phi, k_extra, c_extra) in springs {
                    let phi2 = phi[i] * phi[j];
                    kv += k_extra * phi2;
                    cv += c_extra * phi2;
                }
                if i == j {
                    kv += mi.k_n_per_m;
                    cv += mi.damping();
                }
                a[(i, j)] = kv / s;
                c[(i, j)] = cv / s;
            }
        }
        let eig = SymmetricEigen::new(a);
        let Some((imax, lmax)) = eig
            .eigenvalues
            .iter()
            .enumerate()
            .max_by(|x, y| x.1.total_cmp(y.1))
        else {
            return (0.0, 0.0);
        };
        let w = lmax.max(0.0).sqrt();
        let y = eig.eigenvectors.column(imax);
        let zeta = if w > 0.0 {
            (y.transpose() * &c * y)[(0, 0)] / (2.0 * w)
        } else {
            0.0
        };
        (w, zeta)
    }
}
