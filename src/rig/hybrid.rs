//! The hybrid modal basis: the beam model's shapes with measured frequencies and damping,
//! and per mode a measured modal mass or, where none was measured, the beam model's.
//!
//! # The numbers of a hybrid mode (docs/MODEL.md §5.4)
//!
//! Mode n of the beam model (`super::beam::solve`, ascending in frequency, shapes scaled
//! by the study's normalisation) is matched to the n-th measured mode (the measured list
//! is in ascending order too, one entry per kept mode). Then, in SI units:
//!
//! ```text
//!   f_n = measured f (Hz),   ω_n = 2π f_n (rad/s),   ξ_n = measured ξ (fraction)
//!   φc_n, φd_n = the beam's shape at the contact and drive points (dimensionless)
//!   m_n = measured m (kg) when given,  else  m_n = φ_nᵀ M φ_n  (the beam's modal mass, kg)
//!   k_n = m_n ω_n²  (N/m)
//! ```
//!
//! Why the beam's mass goes with the measured frequency. The beam gives a shape φ_n and,
//! under the declared normalisation, its mass m_n = φ_nᵀ M φ_n and stiffness
//! φ_nᵀ K φ_n = m_n ω_beam². Keeping φ_n and m_n and putting the measured ω_n in
//! k_n = m_n ω_n² is the same mode with its modal stiffness scaled by (ω_n / ω_beam)²:
//! the measurement corrects the stiffness (the root springs, joints and clamping a beam
//! model is least sure of), the model keeps the mass distribution (geometry, densities,
//! bodies). Shape and mass come from one computation, so they are in the same
//! normalisation whatever it is: the motion depends on them only through φc_n²/m_n,
//! φc_n φd_n/m_n (invariant when φ is scaled by s and m_n, k_n by s²) and ω_n, ξ_n.
//! A measured mass, by contrast, must be in the normalisation declared for it to go with
//! the beam's shape. This is the consistent reading only while the beam mode is the
//! measured mode: far apart frequencies (a mode missed or added by the model) make the
//! mass and shape another mode's, hence the plausibility warning of a beam frequency
//! more than [`F_MISMATCH`] from the measured one (the study's plausibility rules).
//!
//! Sources: Delaune, de Langre & Phalippou (2000) §3.2 (beam shapes, measured modal
//! data); Ewins, *Modal Testing* (2nd ed. 2000) §2.3 (modal mass and stiffness depend on
//! the normalisation, their ratio ω² does not).

use super::Mode;
use super::beam::{BeamError, BeamMode, BeamSpec, Normalisation};
use serde::Serialize;

/// Relative difference |f_beam − f_measured| / f_measured above which a mode whose mass
/// comes from the beam model is warned about (10 %).
pub const F_MISMATCH: f64 = 0.10;

/// One measured mode as the hybrid basis takes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// Measured natural frequency (Hz).
    pub f_hz: f64,
    /// Measured modal mass (kg) in the declared normalisation; None: the beam model's.
    pub m_kg: Option<f64>,
    /// Measured damping ratio (fraction); None: 0.
    pub xi: Option<f64>,
}

/// Where a number of the modal basis comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// Measured on the rig (a hybrid basis' `measured:`).
    Measured,
    /// Computed: by the beam model, or from other numbers of the mode (k = m (2π f)²).
    Computed,
    /// Written in a tabulated basis, as given.
    Tabulated,
}

impl Source {
    /// The word a table prints (`measured`, `computed`, `tabulated`).
    pub fn as_str(self) -> &'static str {
        match self {
            Source::Measured => "measured",
            Source::Computed => "computed",
            Source::Tabulated => "tabulated",
        }
    }
}

/// Where each number of one mode comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Sources {
    /// Of f_n.
    pub f_hz: Source,
    /// Of m_n.
    pub m_kg: Source,
    /// Of k_n.
    pub k_n_per_m: Source,
    /// Of ξ_n.
    pub xi: Source,
    /// Of φc_n.
    pub phi_contact: Source,
    /// Of φd_n.
    pub phi_drive: Source,
}

impl Sources {
    /// Every number computed (a beam basis).
    pub const COMPUTED: Sources = Sources {
        f_hz: Source::Computed,
        m_kg: Source::Computed,
        k_n_per_m: Source::Computed,
        xi: Source::Computed,
        phi_contact: Source::Computed,
        phi_drive: Source::Computed,
    };

    /// A tabulated mode: every number as given, k computed when not given.
    pub fn tabulated(k_given: bool) -> Sources {
        Sources {
            f_hz: Source::Tabulated,
            m_kg: Source::Tabulated,
            k_n_per_m: if k_given {
                Source::Tabulated
            } else {
                Source::Computed
            },
            xi: Source::Tabulated,
            phi_contact: Source::Tabulated,
            phi_drive: Source::Tabulated,
        }
    }

    /// A hybrid mode: f and ξ measured, m measured when given, k and the shapes computed.
    pub fn hybrid(m_measured: bool) -> Sources {
        Sources {
            f_hz: Source::Measured,
            m_kg: if m_measured {
                Source::Measured
            } else {
                Source::Computed
            },
            k_n_per_m: Source::Computed,
            xi: Source::Measured,
            phi_contact: Source::Computed,
            phi_drive: Source::Computed,
        }
    }

    /// The numbers and their sources in the table's order (f, m, k, ξ, φ contact, φ drive).
    pub fn pairs(&self) -> [(&'static str, Source); 6] {
        [
            ("f", self.f_hz),
            ("m", self.m_kg),
            ("k", self.k_n_per_m),
            ("ξ", self.xi),
            ("φc", self.phi_contact),
            ("φd", self.phi_drive),
        ]
    }

    /// One line for a table: the numbers grouped by source, e.g. `measured f ξ; computed m
    /// k φc φd` (`computed` alone when every number is).
    pub fn describe(&self) -> String {
        let pairs = self.pairs();
        let groups: Vec<String> = [Source::Measured, Source::Tabulated, Source::Computed]
            .into_iter()
            .filter_map(|s| {
                let names: Vec<&str> = pairs
                    .iter()
                    .filter(|(_, x)| *x == s)
                    .map(|(n, _)| *n)
                    .collect();
                match names.len() {
                    0 => None,
                    6 => Some(s.as_str().to_string()),
                    _ => Some(format!("{} {}", s.as_str(), names.join(" "))),
                }
            })
            .collect();
        groups.join("; ")
    }
}

/// One mode of a hybrid basis: the mode the kernel takes, where its numbers come from and
/// the beam model's own frequency for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HybridMode {
    /// The mode (measured f and ξ, measured or beam mass, beam shapes).
    pub mode: Mode,
    /// Where each number comes from.
    pub sources: Sources,
    /// The beam model's natural frequency of the matched mode (Hz).
    pub beam_f_hz: f64,
}

impl HybridMode {
    /// Relative difference of the beam's frequency from the measured one,
    /// (f_beam − f_measured) / f_measured.
    pub fn f_mismatch(&self) -> f64 {
        (self.beam_f_hz - self.mode.f_hz) / self.mode.f_hz
    }

    /// The mass (and shape) come from the beam model and its frequency is more than
    /// [`F_MISMATCH`] from the measured one.
    pub fn beam_mass_off_frequency(&self) -> bool {
        self.sources.m_kg == Source::Computed && self.f_mismatch().abs() > F_MISMATCH
    }
}

/// The hybrid modes of beam modes `beam` (ascending) matched in order to `measured`
/// (module doc): `measured.len()` modes, or fewer when the beam gives fewer.
pub fn combine(beam: &[BeamMode], measured: &[Measured]) -> Vec<HybridMode> {
    beam.iter()
        .zip(measured)
        .map(|(b, meas)| {
            let w = 2.0 * std::f64::consts::PI * meas.f_hz;
            let mass = meas.m_kg.unwrap_or(b.m_kg);
            HybridMode {
                mode: Mode {
                    f_hz: meas.f_hz,
                    m_kg: mass,
                    k_n_per_m: mass * w * w,
                    xi: meas.xi.unwrap_or(0.0),
                    phi_contact: b.phi_contact,
                    phi_drive: b.phi_drive,
                },
                sources: Sources::hybrid(meas.m_kg.is_some()),
                beam_f_hz: b.f_hz,
            }
        })
        .collect()
}

/// Solves the beam model for as many modes as are measured and combines them
/// ([`combine`]).
pub fn solve(
    model: &BeamSpec,
    measured: &[Measured],
    norm: Normalisation,
) -> Result<Vec<HybridMode>, BeamError> {
    let beam = super::beam::solve(model, measured.len(), norm)?;
    Ok(combine(&beam, measured))
}

/// [`solve`], and each mode's shape at each of `points` (the beam's: a hybrid mode's
/// shapes are its beam mode's, [`crate::rig::beam::solve_at`]).
pub fn solve_at(
    model: &BeamSpec,
    measured: &[Measured],
    norm: Normalisation,
    points: &[f64],
) -> Result<(Vec<HybridMode>, Vec<Vec<f64>>), BeamError> {
    let (beam, at) = super::beam::solve_at(model, measured.len(), norm, points)?;
    Ok((combine(&beam, measured), at))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rig::beam::test_fixtures::*;

    /// Without a measured mass, the mode's mass and shapes are the beam's, bit for bit;
    /// its frequency and damping the measured ones; its stiffness m (2π f_measured)².
    #[test]
    fn an_unmeasured_mass_is_the_beams_and_the_stiffness_takes_the_measured_frequency() {
        let spec = cantilever(8);
        let beam = crate::rig::beam::solve(&spec, 2, Normalisation::Contact).unwrap();
        let measured = [
            Measured {
                f_hz: 1.1 * beam[0].f_hz,
                m_kg: None,
                xi: Some(0.01),
            },
            Measured {
                f_hz: beam[1].f_hz,
                m_kg: Some(0.5),
                xi: Some(0.02),
            },
        ];
        let h = combine(&beam, &measured);
        assert_eq!(h.len(), 2);
        let (a, b) = (&h[0], &h[1]);
        assert_eq!(a.mode.m_kg.to_bits(), beam[0].m_kg.to_bits());
        assert_eq!(a.mode.phi_contact.to_bits(), beam[0].phi_contact.to_bits());
        assert_eq!(a.mode.phi_drive.to_bits(), beam[0].phi_drive.to_bits());
        assert_eq!(a.mode.f_hz, measured[0].f_hz);
        assert_eq!(a.mode.xi, 0.01);
        let w = 2.0 * std::f64::consts::PI * measured[0].f_hz;
        assert!((a.mode.k_n_per_m / (beam[0].m_kg * w * w) - 1.0).abs() < 1e-15);
        // the stiffness is the beam's scaled by (f_measured / f_beam)² = 1.21
        assert!((a.mode.k_n_per_m / beam[0].k_n_per_m - 1.21).abs() < 1e-9);
        assert_eq!(a.sources.m_kg, Source::Computed);
        assert_eq!(a.sources.f_hz, Source::Measured);
        assert!((a.f_mismatch() + 1.0 - 1.0 / 1.1).abs() < 1e-12);
        assert_eq!(b.mode.m_kg, 0.5);
        assert_eq!(b.sources.m_kg, Source::Measured);
        assert_eq!(a.sources.describe(), "measured f ξ; computed m k φc φd");
        assert_eq!(b.sources.describe(), "measured f m ξ; computed k φc φd");
        assert_eq!(Sources::COMPUTED.describe(), "computed");
        assert_eq!(
            Sources::tabulated(false).describe(),
            "tabulated f m ξ φc φd; computed k"
        );
    }

    /// The warning's test: a beam mass 15 % off its measured frequency is flagged, 5 % is
    /// not, and a measured mass never is.
    #[test]
    fn a_beam_mass_more_than_ten_percent_off_frequency_is_flagged() {
        let spec = cantilever(8);
        let beam = crate::rig::beam::solve(&spec, 1, Normalisation::Contact).unwrap();
        let at = |ratio: f64, m_kg: Option<f64>| {
            combine(
                &beam,
                &[Measured {
                    f_hz: ratio * beam[0].f_hz,
                    m_kg,
                    xi: Some(0.01),
                }],
            )[0]
        };
        assert!(at(1.15, None).beam_mass_off_frequency());
        assert!(at(0.85, None).beam_mass_off_frequency());
        assert!(!at(1.05, None).beam_mass_off_frequency());
        assert!(!at(0.95, None).beam_mass_off_frequency());
        assert!(!at(1.5, Some(1.0)).beam_mass_off_frequency());
    }
}
