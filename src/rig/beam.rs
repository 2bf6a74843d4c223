//! Euler–Bernoulli beam finite-element model of the wear-test rig.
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
//! # Element matrices
//!
//! Each element of length `l` uses the standard Hermite cubic interpolation of `w` (exact for
//! a uniform beam under end loads), giving the classical stiffness and *consistent* mass
//! matrices (e.g. J. S. Przemieniecki, *Theory of Matrix Structural Analysis*, 1968, ch. 5 and
//! 11; R. D. Cook et al., *Concepts and Applications of Finite Element Analysis*, 4th ed.,
//! §2.4 and §11.3), for the element DOFs `(w₁, θ₁, w₂, θ₂)`:
//!
//! ```text
//!            EI  ⎡ 12    6l   -12    6l  ⎤             μ l ⎡ 156    22l    54   -13l  ⎤
//!     K_e = ---- ⎢ 6l   4l²   -6l   2l²  ⎥      M_e = ---- ⎢ 22l    4l²   13l   -3l²  ⎥
//!            l³  ⎢-12   -6l    12   -6l  ⎥            420  ⎢ 54     13l   156   -22l  ⎥
//!                ⎣ 6l   2l²   -6l   4l²  ⎦                 ⎣-13l   -3l²  -22l    4l²  ⎦
//! ```
//!
//! with, for a tube of outer/inner diameters `D`, `d`:
//! `A = π (D² − d²) / 4` (m²), `I = π (D⁴ − d⁴) / 64` (m⁴), `E` Young's modulus (Pa), and the
//! mass per unit length `μ = ρ A + μ_added` (kg/m), where `μ_added` is e.g. a fluid added mass.
//! Rotary inertia of the cross-section and shear deformation are neglected (Euler–Bernoulli).
//!
//! # Lumped bodies
//!
//! A rigid body of mass `m`, rotary inertia `J` about its own centre of mass, whose centre of
//! mass lies at an axial offset `d` from its attachment point, moves with the attachment
//! translation `w` and a rotation `ψ` (the beam rotation at the attachment point, or its own
//! rotation DOF if it is joined by a spring). Its centre of mass translates by `w + d ψ`, so
//! the kinetic energy `T = ½ m (ẇ + d ψ̇)² + ½ J ψ̇²` gives the mass matrix on `(w, ψ)`:
//!
//! ```text
//!     M_b = ⎡ m      m d      ⎤
//!           ⎣ m d    J + m d² ⎦
//! ```
//!
//! # Springs
//!
//! A rotational spring `k` between two rotation DOFs `θa`, `θb` stores `½ k (θa − θb)²`,
//! adding `k [[1, −1], [−1, 1]]` to the stiffness matrix; a spring to ground (root spring)
//! adds `k` on the diagonal.
//!
//! # Mesh and degrees of freedom
//!
//! Each segment is divided into `elements` equal elements. The contact point, the drive
//! position and every body attachment point become nodes: a point within 1e-12 m of a segment
//! boundary uses the boundary node; a point inside a segment is inserted as a node, and a
//! regular node closer than a quarter of the element length to it is dropped (the inserted
//! point takes its place), so that no needlessly short, ill-conditioned element is created.
//! (Two required points very close to each other, or to a segment boundary, still give a short
//! element; that is the geometry asked for.)
//!
//! DOFs: `w` and `θ` at every node except the root, where `w₀ = 0` always and `θ₀` exists
//! only if `root_k_rot` is given (spring to ground). A segment with `joint_k_rot` has its own
//! start rotation, coupled by the spring to the end rotation of the previous segment (both
//! share `w`). A body with `k_rot` has its own rotation DOF `ψ`, coupled by the spring to the
//! beam rotation at its node (the outer segment's rotation at a flexible joint); without
//! `k_rot` it moves with the beam node's `w` and (outer) `θ`.
//!
//! # Eigen solution
//!
//! With the Cholesky factorisation `M = L Lᵀ`, the problem becomes the standard symmetric
//! problem `A y = ω² y` with `A = L⁻¹ K L⁻ᵀ` and `φ = L⁻ᵀ y`; eigenvectors `y` of unit norm give
//! mass-normalised modes `φᵀ M φ = 1 kg`.
//!
//! Indices of segments and bodies in messages are 0-based (as in the input lists); mode
//! numbers are 1-based (mode 1 is the fundamental).

use std::f64::consts::PI;

use nalgebra::{Cholesky, DMatrix, DVector, SymmetricEigen};
use serde::{Deserialize, Serialize};

/// Tolerance (m) under which two positions along the beam are considered identical.
const POS_TOL: f64 = 1e-12;
/// Maximum number of elements per segment.
const MAX_ELEMENTS: usize = 10_000;
/// Maximum total number of DOFs handled by the dense eigen-solver.
pub const MAX_DOFS: usize = 4_000;
/// Minimum segment length (m).
const MIN_SEGMENT_LENGTH: f64 = 1e-9;
/// A regular mesh node closer than this fraction of the element length to a required point
/// (contact, drive, body) is replaced by that point, to avoid very short, ill-conditioned
/// elements.
const SNAP_FRACTION: f64 = 0.25;
/// Relative threshold under which `phi_contact` is considered zero.
const CONTACT_ZERO_REL: f64 = 1e-9;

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
            let bad = |reason: String| BeamError::InvalidBody { index, reason };
            if !inside(b.at) {
                return Err(BeamError::BodyOutside {
                    index,
                    at: b.at,
                    length,
                });
            }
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

/// A beam node with its DOF indices (None = fixed DOF).
#[derive(Debug, Clone)]
struct Node {
    x: f64,
    w: Option<usize>,
    /// Rotation seen by the element ending at this node.
    rot_left: Option<usize>,
    /// Rotation seen by the element starting at this node (differs from `rot_left` only at a
    /// flexible joint).
    rot_right: Option<usize>,
}

/// Mesh and DOF numbering of a validated spec.
#[derive(Debug)]
struct Mesh {
    nodes: Vec<Node>,
    /// (segment index, start node, end node).
    elements: Vec<(usize, usize, usize)>,
    /// Own rotation DOF of each body (Some only for bodies with `k_rot`).
    body_rot: Vec<Option<usize>>,
    /// Node of each body.
    body_node: Vec<usize>,
    contact_node: usize,
    /// Node of the drive point when it is given as a position.
    drive_node: Option<usize>,
    /// Flexible joints: (left rotation, right rotation, stiffness N·m/rad).
    joints: Vec<(Option<usize>, Option<usize>, f64)>,
    n_dofs: usize,
}

/// Where a point falls with respect to the segment boundaries.
enum Location {
    /// At boundary `i` (boundary 0 is the root, boundary `S` the tip).
    Boundary(usize),
    /// Strictly inside segment `s`.
    Inside(usize),
}

fn locate(bounds: &[f64], p: f64) -> Location {
    if let Some(i) = bounds.iter().position(|&b| (p - b).abs() <= POS_TOL) {
        return Location::Boundary(i);
    }
    match bounds.windows(2).position(|w| p > w[0] && p < w[1]) {
        Some(s) => Location::Inside(s),
        // Unreachable for a validated spec; fall back to the nearest end.
        None if p <= 0.0 => Location::Boundary(0),
        None => Location::Boundary(bounds.len() - 1),
    }
}

impl Mesh {
    /// Builds the mesh of a spec that passed [`BeamSpec::validate`].
    fn build(spec: &BeamSpec) -> Mesh {
        let n_seg = spec.segments.len();
        let mut bounds = Vec::with_capacity(n_seg + 1);
        let mut acc = 0.0;
        bounds.push(0.0);
        for s in &spec.segments {
            acc += s.length;
            bounds.push(acc);
        }

        // Required points (contact, drive position, bodies) strictly inside each segment.
        let mut required: Vec<Vec<f64>> = vec![Vec::new(); n_seg];
        let mut points = vec![spec.contact_at];
        if let DrivePoint::Position(p) = spec.drive_at {
            points.push(p);
        }
        points.extend(spec.bodies.iter().map(|b| b.at));
        for &p in &points {
            if let Location::Inside(s) = locate(&bounds, p) {
                required[s].push(p);
            }
        }

        let mut xs = vec![0.0];
        let mut boundary_node = vec![0usize];
        let mut elements = Vec::new();
        for (s, seg) in spec.segments.iter().enumerate() {
            let (a, b) = (bounds[s], bounds[s + 1]);
            let n = seg.elements;
            let h = seg.length / n as f64;
            let req = &mut required[s];
            req.sort_by(f64::total_cmp);
            req.dedup_by(|later, kept| (*later - *kept).abs() <= POS_TOL);
            let mut interior: Vec<f64> = (1..n)
                .map(|k| a + seg.length * k as f64 / n as f64)
                .filter(|x| req.iter().all(|r| (x - r).abs() >= SNAP_FRACTION * h))
                .collect();
            interior.extend(req.iter().copied());
            interior.sort_by(f64::total_cmp);
            for x in interior.into_iter().chain(std::iter::once(b)) {
                let start = xs.len() - 1;
                xs.push(x);
                elements.push((s, start, start + 1));
            }
            boundary_node.push(xs.len() - 1);
        }

        // DOF numbering.
        let mut next = 0usize;
        let mut new_dof = || {
            next += 1;
            next - 1
        };
        let mut nodes: Vec<Node> = Vec::with_capacity(xs.len());
        let mut joints = Vec::new();
        for (j, &x) in xs.iter().enumerate() {
            if j == 0 {
                let rot = spec.root_k_rot.map(|_| new_dof());
                nodes.push(Node {
                    x,
                    w: None,
                    rot_left: rot,
                    rot_right: rot,
                });
                continue;
            }
            let w = Some(new_dof());
            let rot_left = Some(new_dof());
            // Flexible joint at the start of segment s (1 <= s < n_seg)?
            let joint = boundary_node[1..n_seg]
                .iter()
                .position(|&bn| bn == j)
                .map(|i| i + 1)
                .and_then(|s| spec.segments[s].joint_k_rot);
            let rot_right = match joint {
                Some(kr) => {
                    let right = Some(new_dof());
                    joints.push((rot_left, right, kr));
                    right
                }
                None => rot_left,
            };
            nodes.push(Node {
                x,
                w,
                rot_left,
                rot_right,
            });
        }
        let body_rot: Vec<Option<usize>> = spec
            .bodies
            .iter()
            .map(|b| b.k_rot.map(|_| new_dof()))
            .collect();
        let n_dofs = next;

        let node_at = |p: f64| -> usize {
            match locate(&bounds, p) {
                Location::Boundary(i) => boundary_node[i],
                Location::Inside(_) => xs
                    .iter()
                    .enumerate()
                    .min_by(|(_, a), (_, b)| (*a - p).abs().total_cmp(&(*b - p).abs()))
                    .map_or(0, |(i, _)| i),
            }
        };
        let body_node = spec.bodies.iter().map(|b| node_at(b.at)).collect();
        let contact_node = node_at(spec.contact_at);
        let drive_node = match spec.drive_at {
            DrivePoint::Position(p) => Some(node_at(p)),
            DrivePoint::Body(_) => None,
        };
        Mesh {
            nodes,
            elements,
            body_rot,
            body_node,
            contact_node,
            drive_node,
            joints,
            n_dofs,
        }
    }

    /// Value of an optional DOF in a vector (fixed DOF = 0).
    fn value(v: &DVector<f64>, dof: Option<usize>) -> f64 {
        dof.map_or(0.0, |i| v[i])
    }

    /// The rotation DOF the body `i` moves with.
    fn body_rotation(&self, i: usize) -> Option<usize> {
        self.body_rot[i].or(self.nodes[self.body_node[i]].rot_right)
    }

    /// Transverse displacement of the drive point in the shape `phi`.
    fn drive(&self, spec: &BeamSpec, phi: &DVector<f64>) -> f64 {
        match spec.drive_at {
            DrivePoint::Position(_) => {
                Self::value(phi, self.drive_node.and_then(|j| self.nodes[j].w))
            }
            DrivePoint::Body(i) => {
                let b = &spec.bodies[i];
                Self::value(phi, self.nodes[self.body_node[i]].w)
                    + b.offset * Self::value(phi, self.body_rotation(i))
            }
        }
    }

    /// Assembles the stiffness (N/m, N/rad, N·m/rad) and mass (kg, kg·m, kg·m²) matrices.
    fn assemble(&self, spec: &BeamSpec) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.n_dofs;
        let mut k = DMatrix::<f64>::zeros(n, n);
        let mut m = DMatrix::<f64>::zeros(n, n);

        let add = |mat: &mut DMatrix<f64>, dofs: &[Option<usize>], local: &[&[f64]]| {
            for (a, da) in dofs.iter().enumerate() {
                let Some(i) = *da else { continue };
                for (b, db) in dofs.iter().enumerate() {
                    let Some(j) = *db else { continue };
                    mat[(i, j)] += local[a][b];
                }
            }
        };

        for &(s, na, nb) in &self.elements {
            let seg = &spec.segments[s];
            let l = self.nodes[nb].x - self.nodes[na].x;
            let (d_o, d_i) = (seg.d_outer, seg.d_inner);
            let area = PI / 4.0 * (d_o * d_o - d_i * d_i);
            let inertia = PI / 64.0 * (d_o.powi(4) - d_i.powi(4));
            let ei = seg.e * inertia;
            let mu = seg.rho * area + seg.added_mass_per_length;
            let dofs = [
                self.nodes[na].w,
                self.nodes[na].rot_right,
                self.nodes[nb].w,
                self.nodes[nb].rot_left,
            ];
            let c = ei / (l * l * l);
            let l2 = l * l;
            let ke: [&[f64]; 4] = [
                &[12.0 * c, 6.0 * l * c, -12.0 * c, 6.0 * l * c],
                &[6.0 * l * c, 4.0 * l2 * c, -6.0 * l * c, 2.0 * l2 * c],
                &[-12.0 * c, -6.0 * l * c, 12.0 * c, -6.0 * l * c],
                &[6.0 * l * c, 2.0 * l2 * c, -6.0 * l * c, 4.0 * l2 * c],
            ];
            add(&mut k, &dofs, &ke);
            let q = mu * l / 420.0;
            let me: [&[f64]; 4] = [
                &[156.0 * q, 22.0 * l * q, 54.0 * q, -13.0 * l * q],
                &[22.0 * l * q, 4.0 * l2 * q, 13.0 * l * q, -3.0 * l2 * q],
                &[54.0 * q, 13.0 * l * q, 156.0 * q, -22.0 * l * q],
                &[-13.0 * l * q, -3.0 * l2 * q, -22.0 * l * q, 4.0 * l2 * q],
            ];
            add(&mut m, &dofs, &me);
        }

        let spring = |mat: &mut DMatrix<f64>, a: Option<usize>, b: Option<usize>, kr: f64| {
            add(mat, &[a, b], &[&[kr, -kr], &[-kr, kr]]);
        };
        // Root spring to ground (θ0 exists only when root_k_rot is Some).
        if let Some(kr) = spec.root_k_rot {
            spring(&mut k, self.nodes[0].rot_right, None, kr);
        }
        // Flexible joints.
        for &(left, right, kr) in &self.joints {
            spring(&mut k, left, right, kr);
        }
        // Bodies.
        for (i, b) in spec.bodies.iter().enumerate() {
            let node = &self.nodes[self.body_node[i]];
            if let (Some(kr), Some(own)) = (b.k_rot, self.body_rot[i]) {
                spring(&mut k, node.rot_right, Some(own), kr);
            }
            let md = b.mass * b.offset;
            let mb: [&[f64]; 2] = [
                &[b.mass, md],
                &[md, b.inertia + b.mass * b.offset * b.offset],
            ];
            add(&mut m, &[node.w, self.body_rotation(i)], &mb);
        }
        (k, m)
    }
}

/// Solves the beam eigenproblem `K φ = ω² M φ` and returns the lowest `n_modes` modes,
/// ascending in frequency, normalised according to `norm`.
pub fn solve(
    spec: &BeamSpec,
    n_modes: usize,
    norm: Normalisation,
) -> Result<Vec<BeamMode>, BeamError> {
    spec.validate()?;
    let mesh = Mesh::build(spec);
    let n = mesh.n_dofs;
    if n_modes == 0 || n_modes > n {
        return Err(BeamError::InvalidModeCount {
            requested: n_modes,
            n_dofs: n,
        });
    }
    if n > MAX_DOFS {
        return Err(BeamError::TooManyDofs {
            n_dofs: n,
            max: MAX_DOFS,
        });
    }
    let (k, m) = mesh.assemble(spec);
    if k.iter().any(|v| !v.is_finite()) {
        return Err(BeamError::NonFinite("stiffness"));
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(BeamError::NonFinite("mass"));
    }

    // M = L Lᵀ; A = L⁻¹ K L⁻ᵀ.
    let chol = Cholesky::new(m.clone()).ok_or(BeamError::MassNotPositiveDefinite)?;
    let l = chol.l();
    let x = l
        .solve_lower_triangular(&k)
        .ok_or(BeamError::MassNotPositiveDefinite)?;
    let a = l
        .solve_lower_triangular(&x.transpose())
        .ok_or(BeamError::MassNotPositiveDefinite)?;
    let a = (&a + a.transpose()) * 0.5;
    if a.iter().any(|v| !v.is_finite()) {
        return Err(BeamError::NonFinite("reduced stiffness L⁻¹ K L⁻ᵀ"));
    }
    let eig = SymmetricEigen::try_new(a, f64::EPSILON, 1000 + 100 * n)
        .ok_or_else(|| BeamError::EigenFailed("the QR iteration did not converge".to_string()))?;
    let lambda_max = eig.eigenvalues.amax();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));

    let node_x: Vec<f64> = mesh.nodes.iter().map(|nd| nd.x).collect();
    let mut modes = Vec::with_capacity(n_modes);
    for (mode_idx, &col) in order.iter().take(n_modes).enumerate() {
        let mode = mode_idx + 1;
        let lambda = eig.eigenvalues[col];
        if !lambda.is_finite() || lambda < -1e-9 * lambda_max {
            return Err(BeamError::EigenFailed(format!(
                "mode {mode} has eigenvalue ω² = {lambda} (the model is ill-conditioned)"
            )));
        }
        let omega = lambda.max(0.0).sqrt();
        let y = eig.eigenvectors.column(col).into_owned();
        let mut phi = l
            .tr_solve_lower_triangular(&y)
            .ok_or(BeamError::MassNotPositiveDefinite)?;
        let contact_dof = mesh.nodes[mesh.contact_node].w;
        let phi_c = Mesh::value(&phi, contact_dof);
        let max_w = mesh
            .nodes
            .iter()
            .map(|nd| Mesh::value(&phi, nd.w).abs())
            .fold(0.0, f64::max);
        let sign = if phi_c < 0.0 { -1.0 } else { 1.0 };
        let scale = match norm {
            Normalisation::Contact => {
                if phi_c.abs() <= CONTACT_ZERO_REL * max_w || !phi_c.is_finite() {
                    return Err(BeamError::ContactAtNode { mode });
                }
                1.0 / phi_c
            }
            Normalisation::UnitMass => sign,
            Normalisation::MaxAbs => {
                if max_w <= 0.0 || !max_w.is_finite() {
                    return Err(BeamError::ZeroTranslation { mode });
                }
                sign / max_w
            }
        };
        phi *= scale;
        let m_kg = phi.dot(&(&m * &phi));
        let node_w: Vec<f64> = mesh
            .nodes
            .iter()
            .map(|nd| Mesh::value(&phi, nd.w))
            .collect();
        modes.push(BeamMode {
            omega,
            f_hz: omega / (2.0 * PI),
            m_kg,
            k_n_per_m: omega * omega * m_kg,
            phi_contact: Mesh::value(&phi, contact_dof),
            phi_drive: mesh.drive(spec, &phi),
            node_x: node_x.clone(),
            node_w,
        });
    }
    Ok(modes)
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: f64 = 0.551;
    const D_O: f64 = 13.8e-3;
    const D_I: f64 = 9.5e-3;

    fn steel(length: f64, elements: usize) -> Segment {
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

    fn props(s: &Segment) -> (f64, f64) {
        let a = PI / 4.0 * (s.d_outer.powi(2) - s.d_inner.powi(2));
        let i = PI / 64.0 * (s.d_outer.powi(4) - s.d_inner.powi(4));
        (s.e * i, s.rho * a)
    }

    fn cantilever(elements: usize) -> BeamSpec {
        BeamSpec {
            root_k_rot: None,
            segments: vec![steel(L, elements)],
            bodies: vec![],
            contact_at: 0.404,
            drive_at: DrivePoint::Position(L),
        }
    }

    fn rig() -> BeamSpec {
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

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn uniform_cantilever_matches_closed_form() {
        let spec = cantilever(40);
        let (ei, mu) = props(&spec.segments[0]);
        let modes = solve(&spec, 5, Normalisation::MaxAbs).unwrap();
        for (mode, bl) in modes.iter().zip([1.8751, 4.6941, 7.8548, 10.9955, 14.1372]) {
            let exact = bl * bl * (ei / (mu * L.powi(4))).sqrt();
            eprintln!(
                "cantilever: f = {:.3} Hz, exact {:.3} Hz, rel err {:.2e}",
                mode.f_hz,
                exact / (2.0 * PI),
                rel(mode.omega, exact)
            );
            assert!(rel(mode.omega, exact) < 0.005);
        }
    }

    fn tip_mass_equation(bl: f64, ratio: f64) -> f64 {
        1.0 + bl.cos() * bl.cosh() + ratio * bl * (bl.cos() * bl.sinh() - bl.sin() * bl.cosh())
    }

    fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
        let mut flo = f(lo);
        assert!(flo * f(hi) < 0.0, "root not bracketed");
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            let fm = f(mid);
            if fm * flo <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
                flo = fm;
            }
        }
        0.5 * (lo + hi)
    }

    #[test]
    fn cantilever_with_tip_mass_matches_transcendental_equation() {
        for ratio in [0.5, 5.0] {
            let mut spec = cantilever(40);
            let (ei, mu) = props(&spec.segments[0]);
            spec.bodies.push(Body {
                at: L,
                mass: ratio * mu * L,
                inertia: 0.0,
                offset: 0.0,
                k_rot: None,
            });
            let bl = bisect(|b| tip_mass_equation(b, ratio), 0.1, 1.8751);
            let exact = (bl / L).powi(2) * (ei / mu).sqrt();
            let modes = solve(&spec, 1, Normalisation::Contact).unwrap();
            eprintln!(
                "tip mass ratio {ratio}: βL = {bl:.5}, f = {:.4} Hz, exact {:.4} Hz",
                modes[0].f_hz,
                exact / (2.0 * PI)
            );
            assert!(rel(modes[0].omega, exact) < 0.005);
        }
    }

    #[test]
    fn normalisations_are_consistent() {
        let spec = rig();
        let unit = solve(&spec, 6, Normalisation::UnitMass).unwrap();
        let contact = solve(&spec, 6, Normalisation::Contact).unwrap();
        let maxabs = solve(&spec, 6, Normalisation::MaxAbs).unwrap();
        for ((u, c), x) in unit.iter().zip(&contact).zip(&maxabs) {
            assert!((u.m_kg - 1.0).abs() < 1e-9, "unit mass m = {}", u.m_kg);
            assert!(rel(u.k_n_per_m, u.omega * u.omega) < 1e-9);
            assert!(u.phi_contact >= 0.0);
            assert!((c.phi_contact - 1.0).abs() < 1e-12);
            assert!(rel(c.omega, u.omega) < 1e-12);
            assert!(rel(c.m_kg, 1.0 / (u.phi_contact * u.phi_contact)) < 1e-8);
            assert!(rel(c.k_n_per_m, c.omega * c.omega * c.m_kg) < 1e-12);
            // Drive value scales with the same factor as the contact value.
            assert!(rel(c.phi_drive, u.phi_drive / u.phi_contact) < 1e-8);
            let max = x.node_w.iter().fold(0.0f64, |a, w| a.max(w.abs()));
            assert!((max - 1.0).abs() < 1e-12);
            assert!(x.phi_contact >= 0.0);
        }
    }

    #[test]
    fn rigid_beam_on_root_spring() {
        let k_root = 100.0;
        let tip = 1.0;
        let length = 0.5;
        let spec = BeamSpec {
            root_k_rot: Some(k_root),
            segments: vec![Segment {
                e: 2e14,
                rho: 100.0,
                ..steel(length, 4)
            }],
            bodies: vec![Body {
                at: length,
                mass: tip,
                inertia: 0.0,
                offset: 0.0,
                k_rot: None,
            }],
            contact_at: length,
            drive_at: DrivePoint::Body(0),
        };
        let modes = solve(&spec, 1, Normalisation::Contact).unwrap();
        let exact = (k_root / (tip * length * length)).sqrt();
        eprintln!(
            "root spring: ω = {:.5} rad/s, rigid-beam estimate {:.5} rad/s, m = {:.5} kg",
            modes[0].omega, exact, modes[0].m_kg
        );
        assert!(rel(modes[0].omega, exact) < 0.01);
    }

    #[test]
    fn stiff_body_link_equals_rigid_attachment() {
        let mut stiff = rig();
        stiff.bodies[0].k_rot = Some(1e9);
        let mut rigid = rig();
        rigid.bodies[0].k_rot = None;
        let a = solve(&stiff, 5, Normalisation::Contact).unwrap();
        let b = solve(&rigid, 5, Normalisation::Contact).unwrap();
        for (x, y) in a.iter().zip(&b) {
            eprintln!("stiff link {:.4} Hz, rigid {:.4} Hz", x.f_hz, y.f_hz);
            assert!(rel(x.omega, y.omega) < 0.001);
            assert!(rel(x.phi_drive, y.phi_drive) < 0.01);
        }
    }

    #[test]
    fn stiff_joint_equals_continuous_beam_and_soft_joint_lowers_frequencies() {
        let split = |k: Option<f64>| BeamSpec {
            segments: vec![
                steel(0.3, 20),
                Segment {
                    joint_k_rot: k,
                    ..steel(L - 0.3, 20)
                },
            ],
            ..cantilever(40)
        };
        let whole = solve(&cantilever(40), 4, Normalisation::UnitMass).unwrap();
        let stiff = solve(&split(Some(1e10)), 4, Normalisation::UnitMass).unwrap();
        let rigid = solve(&split(None), 4, Normalisation::UnitMass).unwrap();
        let soft = solve(&split(Some(50.0)), 4, Normalisation::UnitMass).unwrap();
        for i in 0..4 {
            assert!(rel(stiff[i].omega, whole[i].omega) < 0.001);
            assert!(rel(rigid[i].omega, whole[i].omega) < 0.001);
            assert!(soft[i].omega < whole[i].omega);
        }
    }

    #[test]
    fn special_points_are_nodes() {
        let mut spec = rig();
        spec.contact_at = 0.404;
        spec.bodies.push(Body {
            at: 0.2,
            mass: 0.1,
            inertia: 0.0,
            offset: 0.0,
            k_rot: None,
        });
        // Very close to a regular node (0.551 * 3 / 8): must not create a tiny element.
        spec.drive_at = DrivePoint::Position(0.551 * 3.0 / 8.0 + 1e-9);
        let modes = solve(&spec, 3, Normalisation::MaxAbs).unwrap();
        let xs = &modes[0].node_x;
        for p in [0.404, 0.2, 0.551 * 3.0 / 8.0 + 1e-9, L, 0.0] {
            assert!(xs.contains(&p), "{p} is not a node: {xs:?}");
        }
        // The drive point replaced the regular node instead of creating a 1e-9 m element.
        let min_len = xs.windows(2).map(|w| w[1] - w[0]).fold(f64::MAX, f64::min);
        assert!(min_len > 1e-3, "shortest element {min_len} m");
        // 9 regular nodes; 0.404 replaces the node at 6L/8, the drive point and 0.2 (both
        // closer than h/4 to 3L/8) replace the node at 3L/8.
        assert_eq!(xs.len(), 9 - 2 + 3);
        assert_eq!(modes[0].node_w[0], 0.0);
        let j = xs.iter().position(|&x| x == 0.404).unwrap();
        assert_eq!(modes[0].node_w[j], modes[0].phi_contact);
    }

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
    fn contact_at_mode_node_is_reported() {
        // Second mode of a clamped-free beam has a node at ≈ 0.7834 L.
        let mut spec = cantilever(40);
        let modes = solve(&spec, 2, Normalisation::MaxAbs).unwrap();
        let w = &modes[1].node_w;
        let xs = &modes[1].node_x;
        let i = (1..w.len()).find(|&i| w[i - 1] * w[i] < 0.0).unwrap();
        // Linear interpolation is not exact: refine the position by Newton steps (slope from the
        // neighbouring nodes), re-meshing each time since the contact point is a node.
        let mut x = xs[i - 1] - w[i - 1] * (xs[i] - xs[i - 1]) / (w[i] - w[i - 1]);
        for _ in 0..30 {
            spec.contact_at = x;
            let m = solve(&spec, 2, Normalisation::MaxAbs).unwrap();
            let j = m[1].node_x.iter().position(|&p| p == x).unwrap();
            let (wl, wr) = (m[1].node_w[j - 1], m[1].node_w[j + 1]);
            let (xl, xr) = (m[1].node_x[j - 1], m[1].node_x[j + 1]);
            let slope = (wr - wl) / (xr - xl);
            let step = m[1].node_w[j] / slope;
            x -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        spec.contact_at = x;
        let e = solve(&spec, 2, Normalisation::Contact).unwrap_err();
        eprintln!("node of mode 2 at x = {x} m = {:.4} L: {e}", x / L);
        assert!(matches!(e, BeamError::ContactAtNode { mode: 2 }), "{e}");
        assert!((x / L - 0.7834).abs() < 1e-3);
        // Mode 1 has no node there: asking for one mode works.
        assert!(solve(&spec, 1, Normalisation::Contact).is_ok());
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

    #[test]
    fn odd_but_valid_specs_solve() {
        let body = |at: f64, k_rot: Option<f64>| Body {
            at,
            mass: 0.2,
            inertia: 1e-4,
            offset: 0.01,
            k_rot,
        };
        let two_segments = |root: Option<f64>| BeamSpec {
            root_k_rot: root,
            segments: vec![
                steel(0.3, 4),
                Segment {
                    joint_k_rot: Some(500.0),
                    d_inner: 0.0,
                    ..steel(0.25, 3)
                },
            ],
            bodies: vec![
                body(0.0, None),
                body(0.0, Some(1e3)),
                body(0.3, Some(1e3)),
                body(0.3, None),
                body(0.55, None),
            ],
            contact_at: 0.3,
            drive_at: DrivePoint::Position(0.0),
        };
        for root in [None, Some(2e3)] {
            let spec = two_segments(root);
            let n = spec.n_dofs().unwrap();
            // 7 beam nodes besides the root (w, θ) + 1 joint rotation + 2 body rotations
            // + root rotation if sprung.
            assert_eq!(n, 2 * 7 + 1 + 2 + usize::from(root.is_some()));
            let modes = solve(&spec, n, Normalisation::MaxAbs).unwrap();
            assert!(modes.windows(2).all(|w| w[0].omega <= w[1].omega));
            for m in &modes {
                assert!(m.omega.is_finite() && m.omega > 0.0 && m.m_kg > 0.0);
                assert_eq!(m.phi_drive, 0.0);
            }
        }
    }

    #[test]
    fn rig_like_example() {
        let spec = rig();
        let modes = solve(&spec, 6, Normalisation::Contact).unwrap();
        assert_eq!(modes.len(), 6);
        eprintln!("rig-like example (contact normalisation):");
        eprintln!("  mode      f (Hz)       m (kg)    phi_contact    phi_drive");
        for (i, m) in modes.iter().enumerate() {
            eprintln!(
                "  {:>4} {:>11.3} {:>12.5} {:>14.6} {:>12.5}",
                i + 1,
                m.f_hz,
                m.m_kg,
                m.phi_contact,
                m.phi_drive
            );
            assert!(m.f_hz.is_finite() && m.f_hz > 0.0);
            assert!(m.m_kg.is_finite() && m.m_kg > 0.0);
            assert!(m.phi_drive.is_finite());
        }
        assert!(modes.windows(2).all(|w| w[0].omega <= w[1].omega));
    }
}
