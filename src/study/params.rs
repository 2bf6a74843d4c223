//! A (valid) study's modal basis and the kernel parameters it gives: the one place where
//! the study's values become the simulation's.

use super::schema::{Basis, DEFAULT_K_T, HybridBasis, NormalisationSpec, Study};
use crate::dynamics::params::{ContactParams, DriveParams, FrictionParams, Params, TimeParams};
use crate::rig::hybrid::{HybridMode, Measured, Sources};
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
        Basis::Hybrid(h) => Ok(ModalBasis {
            modes: hybrid_of(h, norm)?.into_iter().map(|h| h.mode).collect(),
        }),
    }
}

/// The modes of a hybrid basis with their sources and the beam's own frequencies
/// (`crate::rig::hybrid`: measured mode n matched to beam mode n); None for another basis.
/// Errors: (path, message).
pub fn hybrid_modes(study: &Study) -> Option<Result<Vec<HybridMode>, (String, String)>> {
    match &study.rig.basis {
        Basis::Hybrid(h) => Some(hybrid_of(h, study.rig.normalisation)),
        _ => None,
    }
}

fn hybrid_of(
    h: &HybridBasis,
    norm: NormalisationSpec,
) -> Result<Vec<HybridMode>, (String, String)> {
    let measured: Vec<Measured> = h
        .measured
        .iter()
        .map(|m| Measured {
            f_hz: m.f_hz,
            m_kg: m.m_kg,
            xi: m.xi,
        })
        .collect();
    crate::rig::hybrid::solve(&h.model, &measured, norm.for_beam())
        .map_err(|e| ("rig.basis.hybrid.model".to_string(), e.to_string()))
}

/// Where each number of each mode of the study's basis comes from (measured, computed,
/// tabulated), from the study's keys alone (no solve): what the modal tables print.
pub fn modal_sources(study: &Study) -> Vec<Sources> {
    match &study.rig.basis {
        Basis::Tabulated(t) => t
            .modes
            .iter()
            .map(|m| Sources::tabulated(m.k_n_per_m.is_some()))
            .collect(),
        Basis::Beam(b) => vec![Sources::COMPUTED; b.n_modes],
        Basis::Hybrid(h) => h
            .measured
            .iter()
            .map(|m| Sources::hybrid(m.m_kg.is_some()))
            .collect(),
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
            shape: Default::default(),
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
        others: Vec::new(),
    }
}
