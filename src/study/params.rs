//! A (valid) study's modal basis and the kernel parameters it gives: the one place where
//! the study's values become the simulation's.

use super::schema::{Basis, DEFAULT_K_T, Study};
use crate::dynamics::params::{ContactParams, DriveParams, FrictionParams, Params, TimeParams};
use crate::rig::{ModalBasis, Mode};

/// Build the modal basis of a (valid) study. Errors: (path, message).
pub fn build_basis(study: &Study) -> Result<ModalBasis, (String, String)> {
    let norm = study.rig.normalisation;
    match &study.rig.basis {
        Basis::Tabulated(t) => Ok(ModalBasis {
            modes: t
                .modes
                .iter()
                .map(|m| {
                    let w = 2.0 * std::f64::consts::PI * m.f_hz;
                    Mode {
                        f_hz: m.f_hz,
                        m_kg: m.m_kg,
                        k_n_per_m: m.k_n_per_m.unwrap_or(m.m_kg * w * w),
                        xi: m.xi,
                        phi_contact: m.phi_contact,
                        phi_drive: m.phi_drive,
                    }
                })
                .collect(),
        }),
        Basis::Beam(b) => {
            let modes = crate::rig::beam::solve(&b.model, b.n_modes, norm.for_beam())
                .map_err(|e| ("rig.basis.beam.model".to_string(), e.to_string()))?;
            Ok(ModalBasis {
                modes: modes
                    .iter()
                    .enumerate()
                    .map(|(i, m)| Mode {
                        f_hz: m.f_hz,
                        m_kg: m.m_kg,
                        k_n_per_m: m.k_n_per_m,
                        xi: b.xi[i.min(b.xi.len() - 1)],
                        phi_contact: m.phi_contact,
                        phi_drive: m.phi_drive,
                    })
                    .collect(),
            })
        }
        Basis::Hybrid(h) => {
            let modes = crate::rig::beam::solve(&h.model, h.measured.len(), norm.for_beam())
                .map_err(|e| ("rig.basis.hybrid.model".to_string(), e.to_string()))?;
            Ok(ModalBasis {
                modes: modes
                    .iter()
                    .zip(&h.measured)
                    .map(|(m, meas)| {
                        let w = 2.0 * std::f64::consts::PI * meas.f_hz;
                        let mass = meas.m_kg.unwrap_or(m.m_kg);
                        Mode {
                            f_hz: meas.f_hz,
                            m_kg: mass,
                            k_n_per_m: mass * w * w,
                            xi: meas.xi.unwrap_or(0.0),
                            phi_contact: m.phi_contact,
                            phi_drive: m.phi_drive,
                        }
                    })
                    .collect(),
            })
        }
    }
}

/// Kernel parameters of a (valid) study and its modal basis; study defaults applied.
pub fn params_from(study: &Study, basis: ModalBasis) -> Params {
    let fr = &study.friction;
    let mc = basis.contact_effective_mass();
    let k_t = fr.k_t.unwrap_or(DEFAULT_K_T);
    Params {
        contact: ContactParams {
            kc: study.support.kc,
            cc: study.support.cc,
            gap: study.support.gap,
            x0: study.support.x,
            y0: study.support.y,
        },
        friction: FrictionParams {
            model: fr.model,
            mu_d: fr.mu,
            mu_s: fr.mu_static.unwrap_or(fr.mu),
            k_t,
            // default: critical damping of the contact effective mass on the stick spring
            c_t: fr.c_t.unwrap_or(2.0 * (k_t * mc).sqrt()),
            v_stick: fr.v_stick,
            v_reg: fr.v_reg,
        },
        drive: DriveParams {
            m1: study.drive.m1,
            m2: study.drive.m2,
            r: study.drive.r,
            alpha: study.drive.alpha,
            beta_rad: study.drive.beta_deg.to_radians(),
            f_hz: study.drive.f_hz,
        },
        time: TimeParams {
            dt: study.time.dt,
            t_end: study.time.t_end,
            t_avg: study.time.t_avg,
        },
        regimes: study.regimes.clone(),
        basis,
    }
}
