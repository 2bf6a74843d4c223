//! Beam model of the rig: the spec types ([`BeamSpec`], [`Segment`], [`Body`], [`DrivePoint`],
//! [`Normalisation`]), the results ([`BeamMode`], [`BeamError`]), validation, and the public
//! entry points [`solve`] and [`BeamSpec::n_dofs`].
//!
//! Euler–Bernoulli beam finite-element model of the wear-test rig.
//!
//!
//! The rig is a cantilever tube (possibly made of several segments with different
//! cross-sections, joined rigidly or by rotational springs) carrying lumped bodies — in
//! particular the vibration generator at its free end — and touching a support at one point.
//! This module builds the finite-element stiffness and mass matrices of that structure, solves
//! the symmetric generalized eigenproblem
//!
//! ```text
//!     K φ = ω² M φ
//! ```
//!
//! and returns the lowest modes, normalised as requested, with their modal mass and stiffness
//! and their values at the contact and drive points.
//!
//! # Conventions and units
//!
//! SI throughout: lengths in m, masses in kg, forces in N, moduli in Pa, densities in kg/m³,
//! rotary inertias in kg·m², rotational stiffnesses in N·m/rad, angles in rad, ω in rad/s.
//!
//! * `x` is the axial coordinate, measured from the root (`x = 0`) outwards.
//! * `w(x)` is the transverse (bending) displacement, `θ(x) = dw/dx` the cross-section
//!   rotation (small angles).
//! * Every node carries the two degrees of freedom (DOFs) `w` and `θ`. The root translation is
//!   always fixed; the root rotation is either fixed (clamped root) or restrained by a
//!   rotational spring to ground.
//!
//!
//! The discretisation, element matrices and assembly are in `mesh` (see there for the element
//! matrices, lumped bodies, springs and DOF numbering); the eigen-solve, normalisation and
//! modal quantities are in `solve`.
//!
//! Indices of segments and bodies in messages are 0-based (as in the input lists); mode
//! numbers are 1-based (mode 1 is the fundamental).

pub mod fit;
mod mesh;
mod solve;

pub use solve::{solve, solve_at};

use mesh::Mesh;
use serde::{Deserialize, Serialize};

/// Tolerance (m) under which two positions along the beam are considered identical.
pub const POS_TOL: f64 = 1e-12;
/// Maximum number of elements per segment.
const MAX_ELEMENTS: usize = 10_000;
/// Maximum total number of DOFs handled by the dense eigen-solver.
pub const MAX_DOFS: usize = 4_000;
/// Minimum segment length (m).
const MIN_SEGMENT_LENGTH: f64 = 1e-9;

fn default_elements() -> usize {
    8
}

/// Description of the beam model of the rig.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamSpec {
    /// Rotational stiffness of the root spring (N·m/rad). None = fully clamped root. Root
    /// translation is always fixed.
    #[serde(default)]
    pub root_k_rot: Option<f64>,
    /// Segments from the root (x = 0) outwards, contiguous.
    pub segments: Vec<Segment>,
    /// Lumped masses / rigid bodies.
    #[serde(default)]
    pub bodies: Vec<Body>,
    /// Point of the support contact (distance from root, m).
    pub contact_at: f64,
    /// Where the drive force acts.
    pub drive_at: DrivePoint,
}

/// A uniform tube segment of the beam.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// Length of the segment (m).
    pub length: f64,
    /// Outer diameter (m).
    pub d_outer: f64,
    /// Inner diameter (m); 0 for a solid bar (default).
    #[serde(default)]
    pub d_inner: f64,
    /// Young's modulus (Pa).
    pub e: f64,
    /// Density of the tube material (kg/m³).
    pub rho: f64,
    /// Extra mass per unit length (kg/m), e.g. fluid added mass; default 0.
    #[serde(default)]
    pub added_mass_per_length: f64,
    /// Number of elements (default 8).
    #[serde(default = "default_elements")]
    pub elements: usize,
    /// Rotational spring joining this segment's start to the previous segment's end
    /// (N·m/rad); None = rigid joint. Must be None for the first segment (the root has
    /// `root_k_rot`).
    #[serde(default)]
    pub joint_k_rot: Option<f64>,
}

/// A lumped mass / rigid body attached to the beam.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Attachment position along the beam (m from root); must be within [0, total length].
    pub at: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Rotary inertia about its own centre of mass, about the bending axis (kg·m²), default 0.
    #[serde(default)]
    pub inertia: f64,
    /// Axial offset of its centre of mass from the attachment point (m), default 0.
    #[serde(default)]
    pub offset: f64,
    /// If Some(k): the body has its own rotation DOF joined to the beam rotation at `at` by a
    /// rotational spring k (N·m/rad) (the generator link K2 of the rig); it shares the beam's
    /// transverse displacement at `at`. None = rigidly attached to the beam node.
    #[serde(default)]
    pub k_rot: Option<f64>,
}

/// Where the drive force acts.
///
/// Externally tagged, snake_case. YAML: `drive_at: {position: 0.551}` or
/// `drive_at: {body: 0}`; JSON: `{"position": 0.551}`.
///
/// `Deserialize` is written by hand so that the single-key map form is accepted by every
/// self-describing format, including `serde_yaml` 0.9 used directly (whose derived enums only
/// accept the tag form `!position 0.551`, which is also accepted).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DrivePoint {
    /// At this distance from the root (m).
    Position(f64),
    /// At the centre of mass of `bodies[i]`.
    Body(usize),
}

impl<'de> Deserialize<'de> for DrivePoint {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use serde::de::{self, EnumAccess, IgnoredAny, MapAccess, Visitor};

        /// Derived twin, used for the tagged (`!position 0.551`) form.
        #[derive(Deserialize)]
        #[serde(rename_all = "snake_case")]
        enum Tagged {
            Position(f64),
            Body(usize),
        }

        #[derive(Deserialize)]
        #[serde(field_identifier, rename_all = "snake_case")]
        enum Key {
            Position,
            Body,
        }

        struct DriveVisitor;

        impl<'de> Visitor<'de> for DriveVisitor {
            type Value = DrivePoint;

            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "a map with exactly one key: `position` (m from root) or `body` (index)",
                )
            }

            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<DrivePoint, A::Error> {
                let point = match map.next_key::<Key>()? {
                    Some(Key::Position) => DrivePoint::Position(map.next_value()?),
                    Some(Key::Body) => DrivePoint::Body(map.next_value()?),
                    None => return Err(de::Error::invalid_length(0, &self)),
                };
                if map.next_key::<IgnoredAny>()?.is_some() {
                    return Err(de::Error::invalid_length(2, &self));
                }
                Ok(point)
            }

            fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<DrivePoint, A::Error> {
                Ok(
                    match Tagged::deserialize(de::value::EnumAccessDeserializer::new(data))? {
                        Tagged::Position(p) => DrivePoint::Position(p),
                        Tagged::Body(i) => DrivePoint::Body(i),
                    },
                )
            }
        }

        deserializer.deserialize_any(DriveVisitor)
    }
}

/// Normalisation of the mode shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Normalisation {
    /// Each mode is scaled so that `phi_contact = 1`: the modal mass is then the mass
    /// "referred to the contact point". Fails if the contact point is (nearly) at a node of a
    /// mode.
    Contact,
    /// Mass-normalised, `φᵀ M φ = 1 kg`, sign chosen so that `phi_contact >= 0`.
    UnitMass,
    /// Maximum |translation| over the beam nodes = 1, sign chosen so that `phi_contact >= 0`.
    MaxAbs,
}

/// One mode of the beam model.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamMode {
    /// Natural angular frequency (rad/s).
    pub omega: f64,
    /// Natural frequency (Hz).
    pub f_hz: f64,
    /// Modal mass `φᵀ M φ` after normalisation (kg).
    pub m_kg: f64,
    /// Modal stiffness `ω² m` (N/m).
    pub k_n_per_m: f64,
    /// Transverse displacement of the normalised mode at the contact point.
    pub phi_contact: f64,
    /// Transverse displacement of the normalised mode at the drive point (for a body: at its
    /// centre of mass, `w(at) + offset · ψ`).
    pub phi_drive: f64,
    /// Positions of the beam nodes (m from root), ascending, root included.
    pub node_x: Vec<f64>,
    /// Shape (transverse displacement) at every node, after normalisation, for plotting.
    pub node_w: Vec<f64>,
}

/// Errors of the beam model.
#[derive(thiserror::Error, Debug)]
pub enum BeamError {
    /// The spec has no segment.
    #[error("the beam has no segments")]
    NoSegments,
    /// A segment has an invalid parameter.
    #[error("segment {index}: {reason}")]
    InvalidSegment {
        /// 0-based segment index.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// The root spring is invalid.
    #[error("root_k_rot ({value} N·m/rad) must be positive and finite")]
    InvalidRootSpring {
        /// Given value.
        value: f64,
    },
    /// A body has an invalid parameter.
    #[error("bodies[{index}]: {reason}")]
    InvalidBody {
        /// 0-based body index.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// A body is attached outside the beam.
    #[error("bodies[{index}].at = {at} m is outside the beam (length {length} m)")]
    BodyOutside {
        /// 0-based body index.
        index: usize,
        /// Given position (m).
        at: f64,
        /// Total beam length (m).
        length: f64,
    },
    /// The contact point is outside the beam or at the root.
    #[error(
        "contact_at = {at} m is outside the beam: it must be > 0 (the root is fixed) and <= the beam length ({length} m)"
    )]
    ContactOutside {
        /// Given position (m).
        at: f64,
        /// Total beam length (m).
        length: f64,
    },
    /// A point where a mode shape is asked for (a support's `at`) is outside the beam or
    /// at the root.
    #[error(
        "{what} at {at} m is outside the beam: it must be > 0 (the root is fixed) and <= the beam length ({length} m)"
    )]
    PositionOutsideBeam {
        /// What stands there.
        what: &'static str,
        /// Given position (m).
        at: f64,
        /// Total beam length (m).
        length: f64,
    },
    /// The drive position is outside the beam.
    #[error("drive_at: position {at} m is outside the beam (length {length} m)")]
    DriveOutside {
        /// Given position (m).
        at: f64,
        /// Total beam length (m).
        length: f64,
    },
    /// The drive body does not exist.
    #[error("drive_at: body {index} does not exist (there are {n_bodies} bodies)")]
    DriveBodyMissing {
        /// Requested body index.
        index: usize,
        /// Number of bodies in the spec.
        n_bodies: usize,
    },
    /// The number of requested modes is invalid.
    #[error(
        "n_modes = {requested} must be between 1 and the number of degrees of freedom of the model ({n_dofs})"
    )]
    InvalidModeCount {
        /// Requested number of modes.
        requested: usize,
        /// Number of DOFs of the model.
        n_dofs: usize,
    },
    /// The model is too large for the dense eigen-solver.
    #[error(
        "the model has {n_dofs} degrees of freedom; the dense eigen-solver is limited to {max} (reduce the number of elements)"
    )]
    TooManyDofs {
        /// Number of DOFs of the model.
        n_dofs: usize,
        /// Limit.
        max: usize,
    },
    /// A matrix contains infinite or NaN values (overflow from extreme inputs).
    #[error("the {0} matrix contains non-finite values (check the magnitudes of the inputs)")]
    NonFinite(&'static str),
    /// The Cholesky factorisation of the mass matrix failed.
    #[error("mass matrix is not positive definite")]
    MassNotPositiveDefinite,
    /// The eigen-solver failed.
    #[error("eigen-solution failed: {0}")]
    EigenFailed(String),
    /// Contact normalisation impossible for a mode.
    #[error(
        "mode {mode} has phi_contact ≈ 0: the contact point is at a node of this mode; choose another normalisation"
    )]
    ContactAtNode {
        /// 1-based mode number.
        mode: usize,
    },
    /// MaxAbs normalisation impossible for a mode (no beam translation).
    #[error(
        "mode {mode} has no transverse displacement on the beam nodes; choose another normalisation"
    )]
    ZeroTranslation {
        /// 1-based mode number.
        mode: usize,
    },
}

/// One segment's numbers (segment `index`): sizes, material, added mass, elements, its
/// joint spring.
fn check_segment(index: usize, s: &Segment) -> Result<(), BeamError> {
    let bad = |reason: String| BeamError::InvalidSegment { index, reason };
    if !(s.length.is_finite() && s.length >= MIN_SEGMENT_LENGTH) {
        return Err(bad(format!(
            "length ({} m) must be positive and finite (at least {MIN_SEGMENT_LENGTH} m)",
            s.length
        )));
    }
    if !positive_finite(s.d_outer) {
        return Err(bad(format!(
            "d_outer ({} m) must be positive and finite",
            s.d_outer
        )));
    }
    if !(s.d_inner.is_finite() && s.d_inner >= 0.0) {
        return Err(bad(format!(
            "d_inner ({} m) must be >= 0 and finite",
            s.d_inner
        )));
    }
    if s.d_inner >= s.d_outer {
        return Err(bad(format!(
            "d_inner ({} m) must be smaller than d_outer ({} m)",
            s.d_inner, s.d_outer
        )));
    }
    if !positive_finite(s.e) {
        return Err(bad(format!("e ({} Pa) must be positive and finite", s.e)));
    }
    if !positive_finite(s.rho) {
        return Err(bad(format!(
            "rho ({} kg/m³) must be positive and finite",
            s.rho
        )));
    }
    if !(s.added_mass_per_length.is_finite() && s.added_mass_per_length >= 0.0) {
        return Err(bad(format!(
            "added_mass_per_length ({} kg/m) must be >= 0 and finite",
            s.added_mass_per_length
        )));
    }
    if s.elements == 0 || s.elements > MAX_ELEMENTS {
        return Err(bad(format!(
            "elements ({}) must be between 1 and {MAX_ELEMENTS}",
            s.elements
        )));
    }
    if index == 0 && s.joint_k_rot.is_some() {
        return Err(bad(
            "joint_k_rot must not be set on the first segment (use root_k_rot for the root spring)"
                .to_string(),
        ));
    }
    if let Err(k) = check_spring(s.joint_k_rot) {
        return Err(bad(format!(
            "joint_k_rot ({k} N·m/rad) must be positive and finite"
        )));
    }
    Ok(())
}

/// One body's numbers (body `index`, already inside the beam): mass, inertia, offset, its
/// own spring.
fn check_body(index: usize, b: &Body) -> Result<(), BeamError> {
    let bad = |reason: String| BeamError::InvalidBody { index, reason };
    if !positive_finite(b.mass) {
        return Err(bad(format!(
            "mass ({} kg) must be positive and finite",
            b.mass
        )));
    }
    if !(b.inertia.is_finite() && b.inertia >= 0.0) {
        return Err(bad(format!(
            "inertia ({} kg·m²) must be >= 0 and finite",
            b.inertia
        )));
    }
    if !b.offset.is_finite() {
        return Err(bad(format!("offset ({} m) must be finite", b.offset)));
    }
    if let Err(k) = check_spring(b.k_rot) {
        return Err(bad(format!(
            "k_rot ({k} N·m/rad) must be positive and finite"
        )));
    }
    if b.k_rot.is_some() && b.inertia + b.mass * b.offset * b.offset <= 0.0 {
        return Err(bad(
            "a body with its own rotation (k_rot) needs inertia > 0 or offset != 0, \
             otherwise its rotation has no mass"
                .to_string(),
        ));
    }
    Ok(())
}

fn positive_finite(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

fn check_spring(k: Option<f64>) -> Result<(), f64> {
    match k {
        Some(k) if !positive_finite(k) => Err(k),
        _ => Ok(()),
    }
}

impl BeamSpec {
    /// Total length of the beam (m): sum of the segment lengths.
    pub fn total_length(&self) -> f64 {
        self.segments.iter().map(|s| s.length).sum()
    }

    /// Checks the spec; see [`BeamError`] for the possible problems.
    pub fn validate(&self) -> Result<(), BeamError> {
        if let Some(k) = self.root_k_rot
            && !positive_finite(k)
        {
            return Err(BeamError::InvalidRootSpring { value: k });
        }
        if self.segments.is_empty() {
            return Err(BeamError::NoSegments);
        }
        for (index, s) in self.segments.iter().enumerate() {
            check_segment(index, s)?;
        }
        let length = self.total_length();
        if !length.is_finite() {
            return Err(BeamError::InvalidSegment {
                index: self.segments.len() - 1,
                reason: "the total beam length overflows".to_string(),
            });
        }
        let inside = |p: f64| p.is_finite() && p >= -POS_TOL && p <= length + POS_TOL;
        for (index, b) in self.bodies.iter().enumerate() {
            if !inside(b.at) {
                return Err(BeamError::BodyOutside {
                    index,
                    at: b.at,
                    length,
                });
            }
            check_body(index, b)?;
        }
        if !(inside(self.contact_at) && self.contact_at > POS_TOL) {
            return Err(BeamError::ContactOutside {
                at: self.contact_at,
                length,
            });
        }
        match self.drive_at {
            DrivePoint::Position(p) => {
                if !inside(p) {
                    return Err(BeamError::DriveOutside { at: p, length });
                }
            }
            DrivePoint::Body(i) => {
                if i >= self.bodies.len() {
                    return Err(BeamError::DriveBodyMissing {
                        index: i,
                        n_bodies: self.bodies.len(),
                    });
                }
            }
        }
        Ok(())
    }

    /// Number of degrees of freedom of the finite-element model (validates the spec first).
    pub fn n_dofs(&self) -> Result<usize, BeamError> {
        self.validate()?;
        Ok(Mesh::build(self).n_dofs)
    }
}

/// Specs and helpers shared by the unit tests of `beam`, `mesh` and `solve`.
#[cfg(test)]
pub(in crate::rig) mod test_fixtures {
    use super::*;
    use std::f64::consts::PI;

    pub(super) const L: f64 = 0.551;
    pub(super) const D_O: f64 = 13.8e-3;
    pub(super) const D_I: f64 = 9.5e-3;

    pub(super) fn steel(length: f64, elements: usize) -> Segment {
        Segment {
            length,
            d_outer: D_O,
            d_inner: D_I,
            e: 2.1e11,
            rho: 7850.0,
            added_mass_per_length: 0.0,
            elements,
            joint_k_rot: None,
        }
    }

    pub(super) fn props(s: &Segment) -> (f64, f64) {
        let a = PI / 4.0 * (s.d_outer.powi(2) - s.d_inner.powi(2));
        let i = PI / 64.0 * (s.d_outer.powi(4) - s.d_inner.powi(4));
        (s.e * i, s.rho * a)
    }

    pub(in crate::rig) fn cantilever(elements: usize) -> BeamSpec {
        BeamSpec {
            root_k_rot: None,
            segments: vec![steel(L, elements)],
            bodies: vec![],
            contact_at: 0.404,
            drive_at: DrivePoint::Position(L),
        }
    }

    pub(super) fn rig() -> BeamSpec {
        BeamSpec {
            root_k_rot: Some(1e4),
            segments: vec![Segment {
                e: 2.14e11,
                rho: 8440.0,
                ..steel(L, 8)
            }],
            bodies: vec![Body {
                at: L,
                mass: 1.51,
                inertia: 1.58e-3,
                offset: 0.0295,
                k_rot: Some(1e3),
            }],
            contact_at: 0.404,
            drive_at: DrivePoint::Body(0),
        }
    }

    pub(super) fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }
}

#[cfg(test)]
mod tests {
    use super::test_fixtures::*;
    use super::*;

    #[test]
    fn validation_errors() {
        let mut s = cantilever(8);
        s.segments[0].d_inner = 0.02;
        let e = solve(&s, 1, Normalisation::Contact).unwrap_err();
        assert!(
            matches!(e, BeamError::InvalidSegment { index: 0, .. }),
            "{e}"
        );
        eprintln!("{e}");

        let mut s = cantilever(8);
        s.contact_at = 0.7;
        let e = s.validate().unwrap_err();
        assert!(matches!(e, BeamError::ContactOutside { .. }), "{e}");
        eprintln!("{e}");

        let mut s = cantilever(8);
        s.contact_at = 0.0;
        assert!(matches!(
            s.validate(),
            Err(BeamError::ContactOutside { .. })
        ));

        let mut s = rig();
        s.bodies[0].at = 0.7;
        let e = s.validate().unwrap_err();
        assert!(matches!(e, BeamError::BodyOutside { index: 0, .. }), "{e}");
        eprintln!("{e}");

        let mut s = rig();
        s.drive_at = DrivePoint::Body(3);
        assert!(matches!(
            s.validate(),
            Err(BeamError::DriveBodyMissing { index: 3, .. })
        ));

        let mut s = cantilever(8);
        s.segments[0].joint_k_rot = Some(1.0);
        assert!(matches!(
            s.validate(),
            Err(BeamError::InvalidSegment { index: 0, .. })
        ));

        let mut s = cantilever(8);
        s.segments[0].elements = 0;
        assert!(s.validate().is_err());

        let mut s = cantilever(8);
        s.segments[0].e = f64::NAN;
        assert!(s.validate().is_err());

        let mut s = rig();
        s.bodies[0].inertia = 0.0;
        s.bodies[0].offset = 0.0;
        assert!(matches!(
            s.validate(),
            Err(BeamError::InvalidBody { index: 0, .. })
        ));

        let s = cantilever(8);
        let n = s.n_dofs().unwrap();
        assert!(matches!(
            solve(&s, n + 1, Normalisation::UnitMass),
            Err(BeamError::InvalidModeCount { .. })
        ));
        assert!(matches!(
            solve(&s, 0, Normalisation::UnitMass),
            Err(BeamError::InvalidModeCount { .. })
        ));
        assert_eq!(solve(&s, n, Normalisation::UnitMass).unwrap().len(), n);
    }

    #[test]
    fn yaml_round_trip() {
        let yaml = "
root_k_rot: 1.0e4
segments:
  - {length: 0.551, d_outer: 0.0138, d_inner: 0.0095, e: 2.14e11, rho: 8440}
bodies:
  - {at: 0.551, mass: 1.51, inertia: 1.58e-3, offset: 0.0295, k_rot: 1.0e3}
contact_at: 0.404
drive_at: {body: 0}
";
        let spec: BeamSpec = serde_yaml::from_str(yaml).unwrap();
        assert_eq!(spec.segments[0].elements, 8);
        assert_eq!(spec.drive_at, DrivePoint::Body(0));
        let s2: BeamSpec =
            serde_yaml::from_str(&yaml.replace("{body: 0}", "{position: 0.551}")).unwrap();
        assert_eq!(s2.drive_at, DrivePoint::Position(0.551));
        assert!(
            serde_yaml::from_str::<BeamSpec>(&yaml.replace("rho: 8440", "rho: 8440, x: 1"))
                .is_err()
        );
        let n: Normalisation = serde_yaml::from_str("unit_mass").unwrap();
        assert_eq!(n, Normalisation::UnitMass);
        assert!(serde_yaml::from_str::<BeamSpec>(&yaml.replace("{body: 0}", "{bod: 0}")).is_err());
        assert!(
            serde_yaml::from_str::<BeamSpec>(
                &yaml.replace("{body: 0}", "{body: 0, position: 0.1}")
            )
            .is_err()
        );
        let text = serde_yaml::to_string(&spec).unwrap();
        let back: BeamSpec = serde_yaml::from_str(&text).unwrap();
        assert_eq!(back.bodies[0].k_rot, Some(1e3));
        assert_eq!(back.drive_at, DrivePoint::Body(0));
        let json = serde_json::to_string(&s2).unwrap();
        assert!(json.contains(r#""drive_at":{"position":0.551}"#), "{json}");
        let back: BeamSpec = serde_json::from_str(&json).unwrap();
        assert_eq!(back.drive_at, DrivePoint::Position(0.551));
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let back: BeamSpec = serde_json::from_value(v).unwrap();
        assert_eq!(back.drive_at, DrivePoint::Position(0.551));
    }
}
