//! The mean normal force of a steady whirl on the support ring, from a radial and
//! tangential force balance on the linear modal structure (first harmonic balance).
//!
//! Derivation (docs/MODEL.md §9.13; SI inside: m, kg, s, N, rad/s).
//!
//! *Drive.* In the generator frame, F_u + i F_v = A cos ωt + i B sin ωt with
//! A = α ω² r (m1 + m2), B = α ω² r (m1 − m2) (paper eqs. 5–6, `dynamics::drive`). As a
//! complex force in the plane, F_x + i F_y = e^{iβ} (F_f e^{iωt} + F_b e^{−iωt}):
//! a forward (counter-clockwise) component F_f = (A + B)/2 = α ω² r m1 and a backward
//! (clockwise) one F_b = (A − B)/2 = α ω² r m2 (N).
//!
//! *Structure.* x and y have the same modes, so z = u_x + i u_y obeys real-coefficient
//! modal equations; a force F e^{iωt} at point b gives z_a = H_ab(ω) F e^{iωt} at point
//! a, with the receptance H_ab(ω) = Σ_n φa_n φb_n / (k_n − m_n ω² + i a_n ω) (m/N), and a
//! force F e^{−iωt} gives conj(H_ab(ω)) F e^{−iωt}.
//!
//! *Whirl.* The tube rolls round the ring in sense s (+1 forward, −1 backward) at the
//! drive frequency: z = ρ n, n = e^{i(sωt + φ)}, ρ = c + F_n/K_c (c = g/2, F_n/K_c the
//! penetration). The ring pushes it inward, −F_n n, and friction opposes the sliding
//! velocity i s ω z: −i s μ F_n n. Keeping the harmonic e^{isωt} (the drive component
//! of the other sense is taken up by a 2ω modulation of F_n, which does not change its
//! mean), with D = 1/H_cc (D_s = D or its conjugate):
//!
//! ```text
//!   ρ D_s + F_n (1 + i s μ) = (H_cd / H_cc)_s F_s e^{i(β − φ)} = R e^{iθ}
//!   real:      F_n = −ρ Re D + R cos θ                       (radial balance)
//!   imaginary: R |sin θ| = ρ Im D + μ F_n                    (tangential balance)
//! ```
//!
//! R = |H_cd/H_cc| F_s is the drive's rotating component referred to the contact (the
//! contact force that moves the contact point as the drive does), −Re D = c/|H_cc| when
//! damping is small (above the first resonance Re D < 0: the orbit is held out by the
//! inertia of the structure), and θ is the angle by which the referred drive leads the
//! contact normal. θ is not free and not a mean over samples: the tangential balance
//! fixes it for each sample (the drive's tangential part supplies the power that
//! friction μ F_n ρ ω and structural damping ρ² ω Im D dissipate). Eliminating θ,
//! (F_n (1 + Re D/K_c) + c Re D)² + (μ F_n + (c + F_n/K_c) Im D)² = R², a quadratic in
//! F_n; its larger root (cos θ > 0, the drive in phase with the orbit) is the whirl.
//!
//! The whole force is in contact only while the tube stays on the ring: the prediction
//! is the mean normal force over all time of a whirl that never leaves the ring.

use crate::dynamics::params::{ContactParams, DriveParams};
use crate::rig::{ModalBasis, Mode};
use nalgebra::Complex;

/// Sense of a whirl round the support (counter-clockwise in x, y is forward).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sense {
    /// Counter-clockwise, with the drive's m1 component (orbit turns per cycle ≈ +1).
    Forward,
    /// Clockwise, with the drive's m2 component (orbit turns per cycle ≈ −1).
    Backward,
}

impl Sense {
    /// The sense of a signed number of orbit turns per drive cycle.
    pub fn of_turns(turns: f64) -> Sense {
        if turns >= 0.0 {
            Sense::Forward
        } else {
            Sense::Backward
        }
    }
}

/// The predicted mean normal force of a whirl and its terms (N unless said).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhirlForce {
    /// The sense of the whirl.
    pub sense: Sense,
    /// Drive angular frequency ω = 2π f (rad/s).
    pub omega: f64,
    /// |H_cc(ω)|, contact → contact (m/N).
    pub h_cc: f64,
    /// |H_cd(ω)|, drive → contact (m/N).
    pub h_cd: f64,
    /// The drive's rotating component in the whirl's sense, F_f = α ω² r m1 or
    /// F_b = α ω² r m2.
    pub drive_component_n: f64,
    /// R = |H_cd/H_cc| F_s: the rotating drive referred to the contact.
    pub referred_drive_n: f64,
    /// −ρ Re(1/H_cc): the force that holds the orbit at radius ρ against the structure
    /// (c/|H_cc| when damping is small).
    pub structure_n: f64,
    /// R cos θ: the drive's radial part.
    pub drive_n: f64,
    /// cos θ (θ: the angle by which the referred drive leads the contact normal).
    pub cos_theta: f64,
    /// The predicted mean normal force F̄n = structure_n + drive_n.
    pub total_n: f64,
}

/// The receptance H_ab(ω) = Σ_n φa_n φb_n / (k_n − m_n ω² + i a_n ω) (m/N) of the
/// modal basis between the points whose shapes `a` and `b` pick.
pub fn receptance(
    basis: &ModalBasis,
    omega: f64,
    a: impl Fn(&Mode) -> f64,
    b: impl Fn(&Mode) -> f64,
) -> Complex<f64> {
    basis
        .modes
        .iter()
        .map(|m| {
            let den = Complex::new(m.k_n_per_m - m.m_kg * omega * omega, m.damping() * omega);
            Complex::new(a(m) * b(m), 0.0) / den
        })
        .sum()
}

/// The drive's force turning in sense `sense` at ω (N): the generator's α ω² r m1
/// (forward) or α ω² r m2 (backward); a harmonic force's F_x + i F_y =
/// ½ (X + iY) e^{iωt} + ½ (X̄ + iȲ) e^{−iωt} (X = A_x e^{iφ_x}, Y = A_y e^{iφ_y}), so
/// |X + iY|/2 forward and |X̄ + iȲ|/2 backward. None for a force with further harmonics
/// (the balance is of the first harmonic), a random force (no steady whirl) or a measured
/// history.
fn rotating_force(drive: &DriveParams, omega: f64, sense: Sense) -> Option<f64> {
    match drive {
        DriveParams::Eccentric(drive) => Some(
            drive.alpha
                * omega
                * omega
                * drive.r
                * match sense {
                    Sense::Forward => drive.m1,
                    Sense::Backward => drive.m2,
                },
        ),
        DriveParams::Harmonic(h) if h.harmonics.is_empty() => {
            let x = Complex::<f64>::from_polar(h.fx.amplitude_n, h.fx.phase_rad);
            let y = Complex::<f64>::from_polar(h.fy.amplitude_n, h.fy.phase_rad);
            let i = Complex::<f64>::new(0.0, 1.0);
            Some(match sense {
                Sense::Forward => 0.5 * (x + i * y).norm(),
                Sense::Backward => 0.5 * (x.conj() + i * y.conj()).norm(),
            })
        }
        DriveParams::Harmonic(_) | DriveParams::Random(_) | DriveParams::Measured(_) => None,
    }
}

/// The mean normal force of a steady whirl in sense `sense` on the support of `contact`
/// (clearance c = gap/2, stiffness K_c), driven by `drive` through `basis`, with friction
/// coefficient `mu` (module doc). None when no such whirl exists: the rotating drive is
/// too weak to make up friction and damping (no real root) or the root is not a
/// compressive force.
pub fn predicted_whirl_normal_force(
    basis: &ModalBasis,
    drive: &DriveParams,
    contact: &ContactParams,
    mu: f64,
    sense: Sense,
) -> Option<WhirlForce> {
    let omega = 2.0 * std::f64::consts::PI * drive.f_hz();
    let h_cc = receptance(basis, omega, |m| m.phi_contact, |m| m.phi_contact);
    let h_cd = receptance(basis, omega, |m| m.phi_contact, |m| m.phi_drive);
    let d = h_cc.inv();
    let f_s = rotating_force(drive, omega, sense)?;
    let r = (h_cd / h_cc).norm() * f_s;
    let c = 0.5 * contact.gap;
    let kc = contact.kc;
    // (b F − a)² + (s0 + s1 F)² = R², with ρ = c + F/K_c
    let b = 1.0 + d.re / kc;
    let a = -c * d.re;
    let (s0, s1) = (c * d.im, mu + d.im / kc);
    let qa = b * b + s1 * s1;
    let qb = a * b - s0 * s1;
    let qc = a * a + s0 * s0 - r * r;
    let disc = qb * qb - qa * qc;
    if !(disc >= 0.0 && qa > 0.0) {
        return None;
    }
    let f = (qb + disc.sqrt()) / qa;
    if !(f.is_finite() && f > 0.0) {
        return None;
    }
    let rho = c + f / kc;
    let structure = -rho * d.re;
    let drive_n = f - structure;
    Some(WhirlForce {
        sense,
        omega,
        h_cc: h_cc.norm(),
        h_cd: h_cd.norm(),
        drive_component_n: f_s,
        referred_drive_n: r,
        structure_n: structure,
        drive_n,
        cos_theta: if r > 0.0 { drive_n / r } else { 0.0 },
        total_n: f,
    })
}

/// Largest relative deviation |simulated / predicted − 1| of one sample at which the
/// prediction is taken to hold: the first-harmonic balance leaves out the 2ω modulation
/// of F_n, the support offset and the losses of contact; over 1600 simulated samples of
/// the paper's case 2 (r = 20–60 mm) rubbing samples deviated by at most 3.3 %
/// (docs/MODEL.md §9.13).
pub const TOLERANCE: f64 = 0.05;

/// The simulated mean normal force of a case's whirling (rubbing) samples beside the
/// prediction (N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhirlCheck {
    /// Samples compared.
    pub samples: usize,
    /// Simulated mean normal force over all time: median, smallest, largest.
    pub simulated: (f64, f64, f64),
    /// Predicted mean normal force: median, smallest, largest.
    pub predicted: (f64, f64, f64),
    /// Largest |simulated / predicted − 1| over the samples.
    pub max_deviation: f64,
    /// Whether every sample is within [`TOLERANCE`].
    pub holds: bool,
}

/// (median, min, max) of `x` (the median the one type-7 quantile, [`super::stats`]).
fn median_range(x: &[f64]) -> (f64, f64, f64) {
    let mut v = x.to_vec();
    v.sort_by(f64::total_cmp);
    (super::stats::quantile(&v, 0.5), v[0], v[v.len() - 1])
}

/// Compare the simulated mean normal forces `simulated[i]` (over all time, N) with the
/// predictions `predicted[i]` (None: no whirl predicted for that sample). None when no
/// sample has both; a sample without a prediction, or with a value that is not a finite
/// positive force, makes `holds` false (the numbers are those of the samples that have
/// both, so they are always finite).
pub fn check(simulated: &[f64], predicted: &[Option<f64>]) -> Option<WhirlCheck> {
    let good = |x: f64| x.is_finite() && x > 0.0;
    let pairs: Vec<(f64, f64)> = simulated
        .iter()
        .zip(predicted)
        .filter_map(|(&s, p)| p.filter(|&p| good(p) && good(s)).map(|p| (s, p)))
        .collect();
    if pairs.is_empty() {
        return None;
    }
    let complete = pairs.len() == simulated.len() && simulated.len() == predicted.len();
    let max_deviation = pairs
        .iter()
        .map(|(s, p)| (s / p - 1.0).abs())
        .fold(0.0, f64::max);
    let sim: Vec<f64> = pairs.iter().map(|x| x.0).collect();
    let pred: Vec<f64> = pairs.iter().map(|x| x.1).collect();
    Some(WhirlCheck {
        samples: pairs.len(),
        simulated: median_range(&sim),
        predicted: median_range(&pred),
        max_deviation,
        holds: complete && max_deviation <= TOLERANCE,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn one_mode(f_hz: f64, m: f64, xi: f64, phi_d: f64) -> ModalBasis {
        let w = 2.0 * PI * f_hz;
        ModalBasis {
            modes: vec![Mode {
                f_hz,
                m_kg: m,
                k_n_per_m: m * w * w,
                xi,
                phi_contact: 1.0,
                phi_drive: phi_d,
            }],
        }
    }

    fn drive(f_hz: f64, m1: f64, m2: f64) -> DriveParams {
        DriveParams::Eccentric(crate::dynamics::params::EccentricParams {
            m1,
            m2,
            r: 0.03,
            alpha: 0.7,
            beta_rad: 0.0,
            f_hz,
        })
    }

    fn support(gap: f64) -> ContactParams {
        ContactParams {
            kc: 2.4e6,
            cc: 0.0,
            gap,
            x0: 0.0,
            y0: 0.0,
            shape: Default::default(),
        }
    }

    /// One undamped mode (φc = 1), rigid support, no friction: Newton's law of the modal
    /// mass on a circle of radius c, −m ω² c = −k c − F_n + φd F_s, i.e.
    /// F_n = (m ω² − k) c + φd F_s (cos θ = 1), to 1e-12 relative.
    #[test]
    fn one_mode_without_damping_or_friction_is_newtons_law() {
        let basis = one_mode(11.1, 0.83, 0.0, 1.7);
        let d = drive(15.0, 5e-3, 10e-3);
        let mut s = support(0.925e-3);
        s.kc = 1e300;
        let w = 2.0 * PI * 15.0;
        let k = basis.modes[0].k_n_per_m;
        let c = 0.4625e-3;
        for (sense, m_s) in [(Sense::Backward, 10e-3), (Sense::Forward, 5e-3)] {
            let p = predicted_whirl_normal_force(&basis, &d, &s, 0.0, sense).unwrap();
            let want = (0.83 * w * w - k) * c + 1.7 * 0.7 * w * w * 0.03 * m_s;
            assert!((p.total_n - want).abs() < 1e-12 * want, "{p:?} vs {want}");
            assert!((p.cos_theta - 1.0).abs() < 1e-12);
            assert!((p.structure_n - c / p.h_cc).abs() < 1e-12 * p.structure_n);
        }
    }

    /// With friction and damping, the root satisfies both balances (radial and
    /// tangential) and the energy balance: the referred drive's tangential part supplies
    /// μ F_n + ρ Im(1/H_cc).
    #[test]
    fn root_satisfies_both_balances() {
        let basis = one_mode(11.1, 0.83, 0.0037, 1.7);
        let d = drive(15.0, 5e-3, 10e-3);
        let s = support(0.925e-3);
        let mu = 0.25;
        let p = predicted_whirl_normal_force(&basis, &d, &s, mu, Sense::Backward).unwrap();
        let w = 2.0 * PI * 15.0;
        let dd = receptance(&basis, w, |m| m.phi_contact, |m| m.phi_contact).inv();
        let rho = 0.4625e-3 + p.total_n / 2.4e6;
        let sin = (mu * p.total_n + rho * dd.im) / p.referred_drive_n;
        assert!((p.cos_theta.powi(2) + sin * sin - 1.0).abs() < 1e-12);
        assert!((p.total_n - (-rho * dd.re + p.drive_n)).abs() < 1e-12);
        assert!(p.cos_theta > 0.0 && p.cos_theta < 1.0);
    }

    #[test]
    fn check_holds_only_within_tolerance_and_complete() {
        let c = check(&[4.0, 5.0, 6.0], &[Some(4.1), Some(5.0), Some(5.9)]).unwrap();
        assert_eq!(c.samples, 3);
        assert_eq!(c.simulated, (5.0, 4.0, 6.0));
        assert_eq!(c.predicted, (5.0, 4.1, 5.9));
        assert!((c.max_deviation - (1.0 - 4.0 / 4.1)).abs() < 1e-15 && c.holds);
        assert!(!check(&[4.0, 6.0], &[Some(4.0), Some(5.0)]).unwrap().holds);
        let missing = check(&[4.0, 6.0], &[Some(4.0), None]).unwrap();
        assert!(!missing.holds && missing.samples == 1);
        assert!(
            !check(&[f64::NAN, 4.0], &[Some(4.0), Some(4.0)])
                .unwrap()
                .holds
        );
        assert_eq!(check(&[], &[]), None);
        assert_eq!(check(&[4.0], &[None]), None);
    }

    /// A drive too weak to make up friction has no whirl.
    #[test]
    fn too_weak_a_drive_has_no_whirl() {
        let basis = one_mode(11.1, 0.83, 0.0037, 1.7);
        let s = support(0.925e-3);
        // below resonance the structure pulls the orbit in: nothing holds it out
        let d = drive(5.0, 1e-6, 1e-6);
        assert!(predicted_whirl_normal_force(&basis, &d, &s, 0.25, Sense::Backward).is_none());
    }
}
