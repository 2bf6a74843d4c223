//! A (valid) study's modal basis and the kernel parameters it gives: the one place where
//! the study's values become the simulation's.

use super::schema::{
    Basis, Component, DEFAULT_K_T, DriveForm, Eccentric, Friction, HybridBasis, NormalisationSpec,
    ShapeKind, Study, Support,
};
use crate::dynamics::params::{
    Component as KComponent, ContactParams, DriveParams, EccentricParams, FrictionParams,
    HarmonicParams, MeasuredParams, OtherSupport, Overtone as KOvertone, Params, Shape, TimeParams,
};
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
            let (modes, at) = crate::rig::beam::solve_at(
                &b.model,
                b.n_modes,
                norm.for_beam(),
                &drive_point(study),
            )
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
                        phi_drive: at.first().map_or(m.phi_drive, |at| at[i]),
                    })
                    .collect(),
            })
        }
        Basis::Hybrid(h) => {
            let points = drive_point(study);
            if points.is_empty() {
                return Ok(ModalBasis {
                    modes: hybrid_of(h, norm)?.into_iter().map(|h| h.mode).collect(),
                });
            }
            let (modes, at) =
                crate::rig::hybrid::solve_at(&h.model, &measured_of(h), norm.for_beam(), &points)
                    .map_err(|e| ("rig.basis.hybrid.model".to_string(), e.to_string()))?;
            Ok(ModalBasis {
                modes: modes
                    .into_iter()
                    .enumerate()
                    .map(|(i, h)| Mode {
                        phi_drive: at[0][i],
                        ..h.mode
                    })
                    .collect(),
            })
        }
    }
}

/// Where a prescribed force acts along a beam or hybrid basis's tube: `[drive.at]` for a
/// harmonic drive that gives it, else none (the beam model's `drive_at`, where the
/// generator is). The modes are the same either way ([`crate::rig::beam::solve_at`] adds
/// no node); only φd changes.
fn drive_point(study: &Study) -> Vec<f64> {
    match (study.drive.prescribed(), study.drive.at) {
        (true, Some(at)) => vec![at],
        _ => Vec::new(),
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

fn measured_of(h: &HybridBasis) -> Vec<Measured> {
    h.measured
        .iter()
        .map(|m| Measured {
            f_hz: m.f_hz,
            m_kg: m.m_kg,
            xi: m.xi,
        })
        .collect()
}

fn hybrid_of(
    h: &HybridBasis,
    norm: NormalisationSpec,
) -> Result<Vec<HybridMode>, (String, String)> {
    let measured = measured_of(h);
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

/// The supports of `supports:` besides the wear specimen, in the study's order, as
/// (index in `supports:`, name).
pub fn other_supports(study: &Study) -> Vec<(usize, &str)> {
    let spec = study.specimen_index();
    study
        .supports
        .iter()
        .enumerate()
        .filter(|(i, _)| Some(*i) != spec)
        .map(|(i, s)| (i, s.name.as_str()))
        .collect()
}

/// Each support besides the wear specimen ([`other_supports`]' order): the shape value of
/// each mode of the study's basis there, in the basis's normalisation — a tabulated mode's
/// `phi_at`, a beam's or hybrid's mode evaluated at the support's `at`
/// ([`crate::rig::beam::solve_at`], the same modes as [`build_basis`]). Empty for a
/// one-support rig. Errors: (path, message).
pub fn support_shapes(study: &Study) -> Result<Vec<Vec<f64>>, (String, String)> {
    let others = other_supports(study);
    if others.is_empty() {
        return Ok(Vec::new());
    }
    let norm = study.rig.normalisation.for_beam();
    let points = || -> Result<Vec<f64>, (String, String)> {
        others
            .iter()
            .map(|&(i, name)| {
                study.supports[i].at.ok_or_else(|| {
                    (
                        format!("supports[{i}].at"),
                        format!("support `{name}` needs `at`, its distance from the clamp (m)"),
                    )
                })
            })
            .collect()
    };
    match &study.rig.basis {
        Basis::Tabulated(t) => others
            .iter()
            .map(|&(_, name)| {
                t.modes
                    .iter()
                    .enumerate()
                    .map(|(n, m)| {
                        m.phi_at.get(name).copied().ok_or_else(|| {
                            (
                                format!("rig.basis.tabulated.modes[{n}].phi_at"),
                                format!("mode {} has no shape value for support `{name}`", n + 1),
                            )
                        })
                    })
                    .collect()
            })
            .collect(),
        Basis::Beam(b) => crate::rig::beam::solve_at(&b.model, b.n_modes, norm, &points()?)
            .map(|(_, at)| at)
            .map_err(|e| ("rig.basis.beam.model".to_string(), e.to_string())),
        Basis::Hybrid(h) => {
            let measured = measured_of(h);
            crate::rig::hybrid::solve_at(&h.model, &measured, norm, &points()?)
                .map(|(_, at)| at)
                .map_err(|e| ("rig.basis.hybrid.model".to_string(), e.to_string()))
        }
    }
}

/// A support block's geometry in the kernel's terms (angles in radians inside). A shape
/// whose keys are missing takes 0 (validation refuses it before).
pub fn shape_of(s: &Support) -> Shape {
    let angle_rad = s.angle_deg.unwrap_or(0.0).to_radians();
    match s.shape {
        ShapeKind::Ring => Shape::Ring,
        ShapeKind::FlatBars => Shape::FlatBars { angle_rad },
        ShapeKind::Lands => Shape::Lands {
            n: s.lands.unwrap_or(0) as usize,
            angle_rad,
        },
    }
}

fn contact_of(s: &Support) -> ContactParams {
    ContactParams {
        kc: s.kc,
        cc: s.cc,
        gap: s.gap,
        x0: s.x,
        y0: s.y,
        shape: shape_of(s),
    }
}

/// A friction block in the kernel's terms; `mc` the effective mass of the support's
/// point (the default stick damping's).
fn friction_of(fr: &Friction, mc: f64) -> FrictionParams {
    let k_t = fr.k_t.unwrap_or(DEFAULT_K_T);
    FrictionParams {
        model: fr.model,
        mu_d: fr.mu,
        mu_s: fr.mu_static.unwrap_or(fr.mu),
        k_t,
        // default: critical damping of the contact effective mass on the stick spring
        c_t: fr.c_t.unwrap_or(2.0 * (k_t * mc).sqrt()),
        v_stick: fr.v_stick,
        v_reg: fr.v_reg,
    }
}

/// Effective mass of a point whose shape values are `phi` (kg): 1 / Σ φ_n²/m_n, as
/// [`ModalBasis::contact_effective_mass`] at the contact point.
fn effective_mass(basis: &ModalBasis, phi: &[f64]) -> f64 {
    1.0 / basis
        .modes
        .iter()
        .zip(phi)
        .map(|(m, p)| p * p / m.m_kg)
        .sum::<f64>()
}

/// The drive in the kernel's terms (angles in radians). A section that describes no
/// drive (validation refuses it first) gives a generator of NaN.
pub fn drive_of(study: &Study) -> DriveParams {
    let component = |c: &Component| KComponent {
        amplitude_n: c.amplitude_n,
        phase_rad: c.phase_deg.to_radians(),
    };
    match study.drive.form() {
        // the key's seed and case are the case's ([`crate::study::ResolvedCase::params`]),
        // its sample the runner's
        Ok(DriveForm::Random(r)) => DriveParams::Random(crate::dynamics::params::RandomParams {
            spec: r.spec(),
            key: crate::dynamics::params::RandomKey {
                seed: study.sampling.seed,
                ..Default::default()
            },
        }),
        Ok(DriveForm::Harmonic(h)) => DriveParams::Harmonic(HarmonicParams {
            f_hz: h.f_hz,
            fx: component(&h.fx),
            fy: component(&h.fy),
            harmonics: h
                .harmonics
                .iter()
                .map(|o| KOvertone {
                    order: o.order,
                    fx: component(&o.fx),
                    fy: component(&o.fy),
                })
                .collect(),
        }),
        // the record's numbers come with it ([`super::measured::attach`])
        Ok(DriveForm::Measured(m)) => DriveParams::Measured(Box::new(MeasuredParams {
            file: m.file.clone(),
            sha256: String::new(),
            rows: 0,
            repeat: m.repeat,
            period_s: m.period_s.unwrap_or(f64::NAN),
            scale: m.scale,
            mean_hz: f64::NAN,
            peak_n: f64::NAN,
            span_s: f64::NAN,
            table: None,
        })),
        form => {
            let e = match form {
                Ok(DriveForm::Eccentric(e)) => e,
                _ => Eccentric {
                    m1: f64::NAN,
                    m2: f64::NAN,
                    r: f64::NAN,
                    alpha: f64::NAN,
                    beta_deg: f64::NAN,
                    f_hz: f64::NAN,
                },
            };
            DriveParams::Eccentric(EccentricParams {
                m1: e.m1,
                m2: e.m2,
                r: e.r,
                alpha: e.alpha,
                beta_rad: e.beta_deg.to_radians(),
                f_hz: e.f_hz,
            })
        }
    }
}

/// Kernel parameters of a (valid) study and its modal basis; study defaults applied.
/// The shape values at the other supports are computed here ([`support_shapes`]: for a
/// beam or hybrid basis, one more solve); a valid study's cannot fail (an error leaves
/// them out, which validation reports first).
pub fn params_from(study: &Study, basis: ModalBasis) -> Params {
    let shapes = support_shapes(study).unwrap_or_default();
    params_with(study, basis, &shapes)
}

/// [`params_from`] with the other supports' shape values given ([`support_shapes`]).
pub fn params_with(study: &Study, basis: ModalBasis, shapes: &[Vec<f64>]) -> Params {
    let mc = basis.contact_effective_mass();
    let others = other_supports(study)
        .into_iter()
        .zip(shapes)
        .map(|((i, name), phi)| {
            let s = &study.supports[i];
            OtherSupport {
                name: name.to_string(),
                phi: phi.clone(),
                contact: contact_of(&s.contact()),
                friction: friction_of(
                    s.friction.as_ref().unwrap_or(&study.friction),
                    effective_mass(&basis, phi),
                ),
            }
        })
        .collect();
    Params {
        contact: contact_of(&study.specimen()),
        friction: friction_of(study.specimen_friction(), mc),
        drive: drive_of(study),
        time: TimeParams {
            dt: study.time.dt,
            t_end: study.time.t_end,
            t_avg: study.time.t_avg,
        },
        regimes: study.regimes.clone(),
        basis,
        others,
    }
}
