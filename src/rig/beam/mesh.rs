//! Discretisation of a beam spec: the mesh (nodes, elements, DOF numbering), the element
//! matrices and the assembly of the global stiffness and mass matrices.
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

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

use super::{BeamSpec, DrivePoint, POS_TOL};

/// A regular mesh node closer than this fraction of the element length to a required point
/// (contact, drive, body) is replaced by that point, to avoid very short, ill-conditioned
/// elements.
const SNAP_FRACTION: f64 = 0.25;

/// A beam node with its DOF indices (None = fixed DOF).
#[derive(Debug, Clone)]
pub(super) struct Node {
    pub(super) x: f64,
    pub(super) w: Option<usize>,
    /// Rotation seen by the element ending at this node.
    pub(super) rot_left: Option<usize>,
    /// Rotation seen by the element starting at this node (differs from `rot_left` only at a
    /// flexible joint).
    pub(super) rot_right: Option<usize>,
}

/// Mesh and DOF numbering of a validated spec.
#[derive(Debug)]
pub(super) struct Mesh {
    pub(super) nodes: Vec<Node>,
    /// (segment index, start node, end node).
    pub(super) elements: Vec<(usize, usize, usize)>,
    /// Own rotation DOF of each body (Some only for bodies with `k_rot`).
    pub(super) body_rot: Vec<Option<usize>>,
    /// Node of each body.
    pub(super) body_node: Vec<usize>,
    pub(super) contact_node: usize,
    /// Node of the drive point when it is given as a position.
    pub(super) drive_node: Option<usize>,
    /// Flexible joints: (left rotation, right rotation, stiffness N·m/rad).
    pub(super) joints: Vec<(Option<usize>, Option<usize>, f64)>,
    pub(super) n_dofs: usize,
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
    pub(super) fn build(spec: &BeamSpec) -> Mesh {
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
        let (xs, boundary_node, elements) = node_positions(spec, &bounds, required);
        let mut next = 0usize;
        let (nodes, joints) = number_dofs(spec, &xs, &boundary_node, &mut next);
        let body_rot: Vec<Option<usize>> = spec
            .bodies
            .iter()
            .map(|b| {
                b.k_rot.map(|_| {
                    next += 1;
                    next - 1
                })
            })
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
    pub(super) fn value(v: &DVector<f64>, dof: Option<usize>) -> f64 {
        dof.map_or(0.0, |i| v[i])
    }

    /// Transverse displacement at `x` (m from the root) of the shape `phi`: the element's
    /// own Hermite cubic interpolation (module doc) of its end values (w₁, θ₁, w₂, θ₂),
    /// ξ = (x − x₁)/l: w = (1 − 3ξ² + 2ξ³) w₁ + l (ξ − 2ξ² + ξ³) θ₁ + (3ξ² − 2ξ³) w₂
    /// + l (ξ³ − ξ²) θ₂, the node's value at a node. None outside the beam.
    pub(super) fn shape_at(&self, phi: &DVector<f64>, x: f64) -> Option<f64> {
        if let Some(nd) = self.nodes.iter().find(|nd| (nd.x - x).abs() <= POS_TOL) {
            return Some(Self::value(phi, nd.w));
        }
        let &(_, na, nb) = self
            .elements
            .iter()
            .find(|&&(_, a, b)| self.nodes[a].x < x && x < self.nodes[b].x)?;
        let (a, b) = (&self.nodes[na], &self.nodes[nb]);
        let l = b.x - a.x;
        let xi = (x - a.x) / l;
        let (x2, x3) = (xi * xi, xi * xi * xi);
        Some(
            (1.0 - 3.0 * x2 + 2.0 * x3) * Self::value(phi, a.w)
                + l * (xi - 2.0 * x2 + x3) * Self::value(phi, a.rot_right)
                + (3.0 * x2 - 2.0 * x3) * Self::value(phi, b.w)
                + l * (x3 - x2) * Self::value(phi, b.rot_left),
        )
    }

    /// The rotation DOF the body `i` moves with.
    fn body_rotation(&self, i: usize) -> Option<usize> {
        self.body_rot[i].or(self.nodes[self.body_node[i]].rot_right)
    }

    /// Transverse displacement of the drive point in the shape `phi`.
    pub(super) fn drive(&self, spec: &BeamSpec, phi: &DVector<f64>) -> f64 {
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
    pub(super) fn assemble(&self, spec: &BeamSpec) -> (DMatrix<f64>, DMatrix<f64>) {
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

/// Node positions along the beam: each segment's `elements` equal elements, with the
/// `required` points inside it (contact, drive, bodies) as nodes (a regular node closer
/// than [`SNAP_FRACTION`] of an element dropped for them). Returns the positions, the
/// node at each segment boundary, and each element as (segment, first node, second node).
#[allow(clippy::type_complexity)]
fn node_positions(
    spec: &BeamSpec,
    bounds: &[f64],
    mut required: Vec<Vec<f64>>,
) -> (Vec<f64>, Vec<usize>, Vec<(usize, usize, usize)>) {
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
    (xs, boundary_node, elements)
}

/// The degrees of freedom of the nodes at `xs` (numbered from `next` on): deflection and
/// rotation, a second rotation on each side of a flexible joint, none at a clamped root.
/// Returns the nodes and the joints (left rotation, right rotation, stiffness).
#[allow(clippy::type_complexity)]
fn number_dofs(
    spec: &BeamSpec,
    xs: &[f64],
    boundary_node: &[usize],
    next: &mut usize,
) -> (Vec<Node>, Vec<(Option<usize>, Option<usize>, f64)>) {
    let n_seg = spec.segments.len();
    let mut new_dof = || {
        *next += 1;
        *next - 1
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
    (nodes, joints)
}

#[cfg(test)]
mod tests {
    use crate::rig::beam::test_fixtures::*;
    use crate::rig::beam::*;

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
}
