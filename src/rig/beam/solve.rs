//! The eigen-solve of the beam model: reduction of `K φ = ω² M φ` to a standard symmetric
//! problem, the modes in ascending order, their normalisation and modal quantities.
//!
//! # Eigen solution
//!
//! With the Cholesky factorisation `M = L Lᵀ`, the problem becomes the standard symmetric
//! problem `A y = ω² y` with `A = L⁻¹ K L⁻ᵀ` and `φ = L⁻ᵀ y`; eigenvectors `y` of unit norm give
//! mass-normalised modes `φᵀ M φ = 1 kg`.
//!
//! [`solve`] is a pure function of its arguments (the same bits every time); a study is
//! validated once and reuses its beam's modes where its cases leave the rig alone, so
//! nothing here remembers earlier solves.

use std::f64::consts::PI;

use nalgebra::{Cholesky, SymmetricEigen};

use super::mesh::Mesh;
use super::{BeamError, BeamMode, BeamSpec, MAX_DOFS, Normalisation};

/// Relative threshold under which `phi_contact` is considered zero.
const CONTACT_ZERO_REL: f64 = 1e-9;

/// Solves the beam eigenproblem `K φ = ω² M φ` and returns the lowest `n_modes` modes,
/// ascending in frequency, normalised according to `norm`.
pub fn solve(
    spec: &BeamSpec,
    n_modes: usize,
    norm: Normalisation,
) -> Result<Vec<BeamMode>, BeamError> {
    solve_at(spec, n_modes, norm, &[]).map(|(modes, _)| modes)
}

/// Err [`BeamError::PositionOutsideBeam`] for the first of `points` (m from the clamp)
/// that is not on the beam (0, length].
fn points_on_beam(spec: &BeamSpec, points: &[f64]) -> Result<(), BeamError> {
    let length = spec.total_length();
    match points
        .iter()
        .find(|&&x| !(x.is_finite() && x > 0.0 && x <= length + super::POS_TOL))
    {
        Some(&x) => Err(BeamError::PositionOutsideBeam {
            what: "a support",
            at: x,
            length,
        }),
        None => Ok(()),
    }
}

/// [`solve`], and each mode's shape at each of `points` (m from the root), in the same
/// normalisation: `at[k][n]` is mode n's transverse displacement at `points[k]`, the
/// elements' Hermite interpolation (the modes are those of [`solve`], bit for bit: the
/// points add no node). Err [`BeamError::PositionOutsideBeam`] for a point off the beam.
pub fn solve_at(
    spec: &BeamSpec,
    n_modes: usize,
    norm: Normalisation,
    points: &[f64],
) -> Result<(Vec<BeamMode>, Vec<Vec<f64>>), BeamError> {
    spec.validate()?;
    points_on_beam(spec, points)?;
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
    let mut at = vec![Vec::with_capacity(n_modes); points.len()];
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
        for (k, &x) in points.iter().enumerate() {
            at[k].push(mesh.shape_at(&phi, x).unwrap_or(0.0));
        }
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
    Ok((modes, at))
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use crate::rig::beam::test_fixtures::*;
    use crate::rig::beam::*;

    /// Bits of every number of a solve, to compare two solves exactly.
    fn bits(modes: &[BeamMode]) -> Vec<u64> {
        modes
            .iter()
            .flat_map(|m| {
                [
                    m.omega,
                    m.f_hz,
                    m.m_kg,
                    m.k_n_per_m,
                    m.phi_contact,
                    m.phi_drive,
                ]
                .into_iter()
                .chain(m.node_x.iter().copied())
                .chain(m.node_w.iter().copied())
            })
            .map(f64::to_bits)
            .collect()
    }

    /// The shape at any point: at the contact point it is `phi_contact`, at a node the
    /// node's value, between nodes the Euler–Bernoulli cantilever's closed-form shape
    /// (w ∝ cosh βx − cos βx − σ (sinh βx − sin βx), βL = 1.8751, σ = 0.7341) within
    /// 1e-4 of the tip's on a coarse mesh; the modes are those of `solve` bit for bit; a
    /// point off the beam is refused.
    #[test]
    fn the_shape_at_any_point_is_the_elements_interpolation() {
        let spec = cantilever(12);
        let plain = solve(&spec, 2, Normalisation::MaxAbs).unwrap();
        let x_mid = 0.5 * (0.551 / 12.0) * 7.0; // inside an element
        let points = [spec.contact_at, plain[0].node_x[5], x_mid, L];
        let (modes, at) = solve_at(&spec, 2, Normalisation::MaxAbs, &points).unwrap();
        assert_eq!(bits(&plain), bits(&modes));
        for n in 0..2 {
            assert_eq!(at[0][n], modes[n].phi_contact);
            assert_eq!(at[1][n], modes[n].node_w[5]);
        }
        let (bl, sigma) = (1.875_104_068_711_961, 0.734_095_514_288_825);
        let w = |x: f64| {
            let b = bl * x / L;
            b.cosh() - b.cos() - sigma * (b.sinh() - b.sin())
        };
        let exact = w(x_mid) / w(L);
        assert!(
            (at[2][0] / at[3][0] - exact).abs() < 1e-4,
            "{} vs {exact}",
            at[2][0] / at[3][0]
        );
        for bad in [0.0, -0.1, L + 1e-3, f64::NAN] {
            assert!(matches!(
                solve_at(&spec, 2, Normalisation::MaxAbs, &[bad]),
                Err(BeamError::PositionOutsideBeam { .. })
            ));
        }
    }

    /// A solve is a pure function of its arguments: the same bits every time, another
    /// beam for any change of an argument, however small.
    #[test]
    fn a_beam_solved_again_is_the_same_solve() {
        let spec = cantilever(24);
        let first = solve(&spec, 4, Normalisation::MaxAbs).unwrap();
        let again = solve(&spec, 4, Normalisation::MaxAbs).unwrap();
        assert_eq!(bits(&first), bits(&again));
        let mut other = spec.clone();
        other.segments[0].length = f64::from_bits(other.segments[0].length.to_bits() + 1);
        let moved = solve(&other, 4, Normalisation::MaxAbs).unwrap();
        assert_ne!(bits(&moved), bits(&first));
        assert_eq!(solve(&spec, 3, Normalisation::MaxAbs).unwrap().len(), 3);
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
