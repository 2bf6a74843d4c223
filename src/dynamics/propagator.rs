//! The exact propagator of a damped mode over one time step, and the stability limit of
//! the kernel's integrator (exact modal flow + force kicks).
//!
//! # The free flow of one mode (SI: kg, N/m, N·s/m, s → dimensionless and s, 1/s)
//! `m q̈ + c q̇ + k q = 0`, i.e. `q̈ + 2σ q̇ + ω₀² q = 0` with σ = c/(2m), ω₀² = k/m.
//! With D = σ² − ω₀² and the two functions
//! ```text
//!   S(t) = e^{−σt} sin(ω_d t)/ω_d,  C(t) = e^{−σt} cos(ω_d t)     (D < 0, ω_d = √−D)
//!   S(t) = e^{−σt} sinh(μ t)/μ,     C(t) = e^{−σt} cosh(μ t)      (D > 0, μ = √D)
//!   S(t) = t e^{−σt},               C(t) = e^{−σt}                (D = 0)
//! ```
//! (S(0) = 0, S'(0) = 1, S' = C − σS, C' + σS' = −ω₀² S), the solution from (q₀, v₀) is
//! ```text
//!   q(t) = (C + σS) q₀ + S v₀
//!   v(t) = −ω₀² S q₀ + (C − σS) v₀
//! ```
//! which is the 2×2 transition matrix [`Flow`] for t = dt (any textbook on linear
//! vibrations, e.g. Géradin & Rixen, Mechanical Vibrations, §2.2; the same for every
//! damping: under-, critically and over-damped, and a free mass k = c = 0 drifts).
//! Exact for the linear part: no stability limit and no phase or amplitude error from
//! the modes themselves.
//!
//! # The integrator (Strang splitting: kick – exact flow – kick)
//! The modal forces f_n = φd_n F_drive + φc_n F_contact are applied as two half impulses
//! at the ends of the step, the modes move freely in between (the impulse method of
//! Deuflhard 1979 / Grubmüller et al. 1991 with the exact damped flow, Hairer, Lubich &
//! Wanner, Geometric Numerical Integration, §VIII.4 and §XIII.1); second order in dt:
//! ```text
//!   v⁺    = vₖ + β fₖ
//!   (qₖ₊₁, v⁻) = Flow(dt) (qₖ, v⁺)
//!   fₖ₊₁  = f(qₖ₊₁, w*, tₖ₊₁),  w* = Σ φc (v⁻ + β fₖ)   (velocity predictor)
//!   vₖ₊₁  = v⁻ + β fₖ₊₁
//! ```
//! with the half kick β = dt/(2m) (1 + O(ω² dt²)) of [`half_kick`], chosen so that a
//! constant force gives the exact static deflection.
//! The modal damping is inside the exact flow; contact damping and friction see the
//! predicted contact-point velocity w*, O(dt²) from vₖ₊₁ (as the velocity-Verlet scheme
//! it replaces). The contact springs K_c, K_t act through the kicks, so the scheme is
//! only conditionally stable for them: [`stability_limit`].

use crate::rig::ModalBasis;

/// The transition matrix of one damped mode over dt: q' = a11 q + a12 v, v' = a21 q +
/// a22 v (a12 in s, a21 in 1/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flow {
    /// ∂q'/∂q = C + σS.
    pub a11: f64,
    /// ∂q'/∂v = S (s).
    pub a12: f64,
    /// ∂v'/∂q = −ω₀² S (1/s).
    pub a21: f64,
    /// ∂v'/∂v = C − σS.
    pub a22: f64,
}

/// sin(x)/x, and sinh(x)/x for `hyperbolic`, exact to rounding for every x ≥ 0.
fn sinc(x: f64, hyperbolic: bool) -> f64 {
    if x < 1e-4 {
        // Taylor: 1 ∓ x²/6 + x⁴/120 (the next term is below 1e-23)
        let x2 = x * x;
        let s = if hyperbolic { 1.0 } else { -1.0 };
        1.0 + s * x2 / 6.0 + x2 * x2 / 120.0
    } else if hyperbolic {
        x.sinh() / x
    } else {
        x.sin() / x
    }
}

/// The exact free flow over `dt` of the mode with mass `m` (kg), damping `c` (N·s/m) and
/// stiffness `k` (N/m) (module documentation).
pub fn flow(m: f64, c: f64, k: f64, dt: f64) -> Flow {
    let sigma = c / (2.0 * m);
    let w0sq = k / m;
    let d = sigma * sigma - w0sq;
    let x = d.abs().sqrt() * dt;
    let over = d > 0.0;
    let e = (-sigma * dt).exp();
    let cc = e * if over { x.cosh() } else { x.cos() };
    let s = e * dt * sinc(x, over);
    Flow {
        a11: cc + sigma * s,
        a12: s,
        a21: -w0sq * s,
        a22: cc - sigma * s,
    }
}

/// The half kick β (s/kg) of a mode: a force F held for one step changes the velocity by
/// β F at each end of the step (module documentation, Integrator). β = dt/(2m) is the
/// plain impulse method, whose fixed point under a constant force is the static
/// deflection of a modal stiffness scaled by tan(θ/2)/(θ/2) (θ = ω dt; 4.5 % at θ =
/// 0.72): a tube pressed on its support would rest at the wrong place. Here β is the
/// value for which the step's fixed point under a constant force F is the exact static
/// deflection q = F/k (derived from the fixed point of kick–flow–kick:
/// A (q, v + βF) = (q, v − βF) with k q = F):
/// ```text
///   β = det(I − A) / (2 k a12)   (= (1 − cos θ)/(m ω sin θ) = (dt/2m) tan(θ/2)/(θ/2) undamped)
/// ```
/// which is dt/(2m) (1 + O(θ²)): the scheme stays second order. For θ₀² = (k/m) dt² <
/// 1e-6, where det(I − A) loses digits to cancellation, the series
/// dt/(2m) (1 + θ₀²/12) is used (error below 1e-9 relative); a free mass (k = 0) gets
/// dt/(2m), the limit of the formula. β grows without bound as ω_d dt → π: the stability
/// limit ([`stability_limit`]) uses the same β and finds that.
pub fn half_kick(m: f64, c: f64, k: f64, dt: f64) -> f64 {
    let plain = dt / (2.0 * m);
    let theta2 = k / m * dt * dt;
    if theta2 < 1e-6 {
        return plain * (1.0 + theta2 / 12.0);
    }
    let f = flow(m, c, k, dt);
    let det = (1.0 - f.a11) * (1.0 - f.a22) - f.a12 * f.a21;
    det / (2.0 * k * f.a12)
}

/// Spectral radius of the one-step map of the kernel's integrator, linearised, for the
/// modes of `basis` in one direction with a spring `k` (N/m) and a damper `c` (N·s/m) at
/// the contact point (the damper sees the predicted velocity w*), time step `dt`.
///
/// State z = (q₁…q_n, v⁻₁…v⁻_n, F) with F the contact force of the last evaluation; one
/// step: v⁺ = v⁻ + 2β φc F, (q', v⁻') = Flow (q, v⁺), w* = Σ φc v⁻' + Σ β φc² F,
/// F' = −k Σ φc q' − c w*. The radius is found by repeated squaring,
/// ρ = lim ‖Tᴺ‖^{1/N} with N = 2³⁰ (a Jordan block or an ill-conditioned basis changes
/// the estimate by log(N·cond)/N, below 1e-7).
pub fn spectral_radius(basis: &ModalBasis, k: f64, c: f64, dt: f64) -> f64 {
    spectral_radius_springs(basis, &[Spring::at_contact(basis, k, c)], dt)
}

/// A spring k (N/m) and a damper c (N·s/m) at a point of the tube where mode n's shape
/// is `phi[n]`: one support as the stability limit sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Spring {
    /// The shape of each mode at the point.
    pub phi: Vec<f64>,
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m).
    pub c: f64,
}

impl Spring {
    /// At the contact point (the modes' `phi_contact`).
    pub fn at_contact(basis: &ModalBasis, k: f64, c: f64) -> Spring {
        Spring {
            phi: basis.modes.iter().map(|m| m.phi_contact).collect(),
            k,
            c,
        }
    }
}

/// [`spectral_radius`] with a spring and damper at each support of `springs` (state
/// z = (q, v⁻, F₁…F_S); one step: v⁺ = v⁻ + 2β Σ_s φ_s F_s, the exact flow, then
/// F_s' = −k_s Σ φ_s q' − c_s (Σ φ_s v⁻' + Σ_r Σ β φ_s φ_r F_r)).
pub fn spectral_radius_springs(basis: &ModalBasis, springs: &[Spring], dt: f64) -> f64 {
    let (t, dim) = step_matrix(basis, springs, dt);
    // (nalgebra's real Schur eigenvalues were tried: errors of 1e-5 in |λ| near 1 for
    // an undamped mode at small dt, too coarse to tell growth from neutrality)
    radius_by_squaring(t, dim)
}

/// The linearised step map of [`spectral_radius_springs`], row-major, and its dimension.
fn step_matrix(basis: &ModalBasis, springs: &[Spring], dt: f64) -> (Vec<f64>, usize) {
    let n = basis.modes.len();
    let ns = springs.len();
    let dim = 2 * n + ns;
    let flows: Vec<Flow> = basis
        .modes
        .iter()
        .map(|m| flow(m.m_kg, m.damping(), m.k_n_per_m, dt))
        .collect();
    let beta: Vec<f64> = basis
        .modes
        .iter()
        .map(|m| half_kick(m.m_kg, m.damping(), m.k_n_per_m, dt))
        .collect();
    // g[s][r] = Σ β φ_s φ_r: the share of force r's half kick in support s's velocity
    let g: Vec<Vec<f64>> = springs
        .iter()
        .map(|a| {
            springs
                .iter()
                .map(|b| (0..n).map(|i| beta[i] * a.phi[i] * b.phi[i]).sum())
                .collect()
        })
        .collect();
    // column j of T: the step applied to unit vector j
    let mut t = vec![0.0; dim * dim];
    let mut z = vec![0.0; dim];
    let mut out = vec![0.0; dim];
    let (mut u, mut s) = (vec![0.0; ns], vec![0.0; ns]);
    for j in 0..dim {
        z.iter_mut().for_each(|x| *x = 0.0);
        z[j] = 1.0;
        u.iter_mut().for_each(|x| *x = 0.0);
        s.iter_mut().for_each(|x| *x = 0.0);
        for (i, (fl, b)) in flows.iter().zip(&beta).enumerate() {
            let mut vp = z[n + i];
            for (k, sp) in springs.iter().enumerate() {
                vp += 2.0 * b * sp.phi[i] * z[2 * n + k];
            }
            let q = fl.a11 * z[i] + fl.a12 * vp;
            let r = fl.a21 * z[i] + fl.a22 * vp;
            out[i] = q;
            out[n + i] = r;
            for (k, sp) in springs.iter().enumerate() {
                u[k] += sp.phi[i] * q;
                s[k] += sp.phi[i] * r;
            }
        }
        for (k, sp) in springs.iter().enumerate() {
            let kick: f64 = (0..ns).map(|r| g[k][r] * z[2 * n + r]).sum();
            out[2 * n + k] = -sp.k * u[k] - sp.c * (s[k] + kick);
        }
        for i in 0..dim {
            t[i * dim + j] = out[i];
        }
    }
    (t, dim)
}

/// ρ = lim ‖Tᴺ‖^{1/N} with N = 2³⁰, normalising each power to avoid overflow (a Jordan
/// block or an ill-conditioned basis changes the estimate by log(N·cond)/N, below 1e-7).
fn radius_by_squaring(t: Vec<f64>, dim: usize) -> f64 {
    let norm = |a: &[f64]| a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mut log_scale = 0.0;
    let mut p = t;
    let mut sq = vec![0.0; dim * dim];
    const SQUARINGS: i32 = 30;
    for _ in 0..SQUARINGS {
        let s = norm(&p);
        if !(s > 0.0 && s.is_finite()) {
            return if s == 0.0 { 0.0 } else { f64::INFINITY };
        }
        log_scale += s.ln();
        p.iter_mut().for_each(|x| *x /= s);
        for i in 0..dim {
            for j in 0..dim {
                let mut acc = 0.0;
                for l in 0..dim {
                    acc += p[i * dim + l] * p[l * dim + j];
                }
                sq[i * dim + j] = acc;
            }
        }
        std::mem::swap(&mut p, &mut sq);
        log_scale *= 2.0;
    }
    let s = norm(&p);
    if s == 0.0 {
        return 0.0;
    }
    ((log_scale + s.ln()) / 2f64.powi(SQUARINGS)).exp()
}
/// A spectral radius above 1 + this is growth (module documentation of
/// [`spectral_radius`] for the estimate's error).
const GROWTH: f64 = 1e-6;

/// The stability limit (s) of the kernel's integrator for the modes of `basis` with a
/// spring `k` and a damper `c` at the contact point: the smallest dt at which the
/// linearised step map grows ([`spectral_radius`] > 1 + 1e-6). Scanned upwards from
/// 1 % of 2/ω_max (ω_max the highest frequency of the stiffened basis) in steps of 5 %,
/// then bisected to 1e-6 relative; an impulse method can have narrow windows of
/// instability (kicks in resonance with a fast mode), and the scan finds the first one
/// wider than its step, then the windows just below ω_d dt = jπ of each mode (at most
/// 300 probes). Stable up to 1000 × 2/ω_max: that value is returned.
pub fn stability_limit(basis: &ModalBasis, k: f64, c: f64) -> f64 {
    stability_limit_springs(basis, &[Spring::at_contact(basis, k, c)])
}

/// [`stability_limit`] with a spring and a damper at each support of `springs`
/// ([`spectral_radius_springs`]).
pub fn stability_limit_springs(basis: &ModalBasis, springs: &[Spring]) -> f64 {
    // the same case is checked several times per command (validation, summary): the
    // limits found are kept, keyed by every input's bits (the value does not depend on
    // whether it came from the cache)
    let key: Vec<u64> = basis
        .modes
        .iter()
        .flat_map(|m| [m.m_kg, m.k_n_per_m, m.xi])
        .chain(
            springs
                .iter()
                .flat_map(|s| s.phi.iter().copied().chain([s.k, s.c])),
        )
        .map(f64::to_bits)
        .collect();
    static CACHE: std::sync::Mutex<Vec<(Vec<u64>, f64)>> = std::sync::Mutex::new(Vec::new());
    if let Ok(cache) = CACHE.lock()
        && let Some((_, v)) = cache.iter().find(|(k, _)| *k == key)
    {
        return *v;
    }
    let limit = find_limit(basis, springs);
    if let Ok(mut cache) = CACHE.lock() {
        if cache.len() >= 256 {
            cache.remove(0);
        }
        cache.push((key, limit));
    }
    limit
}

/// [`stability_limit`], computed.
fn find_limit(basis: &ModalBasis, springs: &[Spring]) -> f64 {
    let at: Vec<(&[f64], f64, f64)> = springs.iter().map(|s| (&s.phi[..], s.k, s.c)).collect();
    let (w, _) = basis.omega_zeta_max_springs(&at);
    let base = 2.0 / w;
    if !(base.is_finite() && base > 0.0) {
        return base;
    }
    let stable = |dt: f64| spectral_radius_springs(basis, springs, dt) <= 1.0 + GROWTH;
    let mut lo = 0.01 * base;
    let mut limit = None;
    if !stable(lo) {
        // not expected for a basis that can be built; bisect towards 0
        let mut hi = lo;
        while !stable(lo) && lo > 1e-12 * base {
            hi = lo;
            lo *= 0.5;
        }
        return bisect(lo, hi, stable);
    }
    while limit.is_none() {
        let hi = lo * SCAN;
        if hi > 1000.0 * base {
            limit = Some(hi);
        } else if !stable(hi) {
            limit = Some(bisect(lo, hi, stable));
        }
        lo = hi;
    }
    let mut limit = limit.unwrap_or(lo);
    // the resonance windows of the kicks with a free mode lie just below ω_d dt = jπ,
    // narrower than the scan's step: probed at jπ (1 − 10⁻ᵉ), e = 1…6, below the limit
    let mut probes = 0;
    'modes: for m in &basis.modes {
        let sigma = m.damping() / (2.0 * m.m_kg);
        let wd2 = m.k_n_per_m / m.m_kg - sigma * sigma;
        if wd2 <= 0.0 {
            continue;
        }
        let period = std::f64::consts::PI / wd2.sqrt();
        let mut j = 1.0;
        while j * period * 0.9 < limit {
            for e in 1..=6 {
                let dt = j * period * (1.0 - 10f64.powi(-e));
                probes += 1;
                if probes > MAX_PROBES {
                    break 'modes;
                }
                if dt < limit && !stable(dt) {
                    // the window's lower edge: step down until stable, then bisect
                    let mut below = dt;
                    let mut above = dt;
                    while !stable(below) && below > 0.01 * base {
                        above = below;
                        below /= SCAN;
                    }
                    limit = bisect(below, above, stable).min(limit);
                }
            }
            j += 1.0;
        }
    }
    limit
}

/// Ratio of successive dt of the upward scan.
const SCAN: f64 = 1.05;

/// Resonance probes at most (each is one spectral radius).
const MAX_PROBES: usize = 300;

/// The boundary between stable `lo` and unstable `hi`, to 1e-6 relative (the stable side).
fn bisect(mut lo: f64, mut hi: f64, stable: impl Fn(f64) -> bool) -> f64 {
    while hi - lo > 1e-6 * hi {
        let mid = 0.5 * (lo + hi);
        if stable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rig::Mode;

    fn mode(f_hz: f64, m_kg: f64, xi: f64) -> Mode {
        let w = 2.0 * std::f64::consts::PI * f_hz;
        Mode {
            f_hz,
            m_kg,
            k_n_per_m: m_kg * w * w,
            xi,
            phi_contact: 1.0,
            phi_drive: 1.0,
        }
    }

    /// The flow against the analytic solution at t = dt (under-, over-, critically
    /// damped, undamped, free mass), and its determinant e^{−2σ dt} (Liouville).
    #[test]
    fn flow_is_the_exact_solution() {
        let dt = 3e-5;
        for (m, c, k) in [
            (0.83, 2.0, 4.0e3),
            (0.1, 600.0, 3.6e5),
            (0.5, 2.0 * (0.5f64 * 2.0e3).sqrt(), 2.0e3), // critical
            (0.83, 0.0, 4.0e3),
            (0.83, 0.0, 0.0),
            (0.83, 1.5, 0.0),
        ] {
            let f = flow(m, c, k, dt);
            let sigma = c / (2.0 * m);
            // det = e^{−2σ dt}
            let det = f.a11 * f.a22 - f.a12 * f.a21;
            assert!(
                (det - (-2.0 * sigma * dt).exp()).abs() < 1e-14,
                "det {det} (m {m}, c {c}, k {k})"
            );
            // independent: integrate the ODE with many tiny RK4 steps
            let rk = |q0: f64, v0: f64| {
                let (mut q, mut v) = (q0, v0);
                let n = 2000;
                let h = dt / n as f64;
                let a = |q: f64, v: f64| -(c * v + k * q) / m;
                for _ in 0..n {
                    let (k1q, k1v) = (v, a(q, v));
                    let (k2q, k2v) = (v + 0.5 * h * k1v, a(q + 0.5 * h * k1q, v + 0.5 * h * k1v));
                    let (k3q, k3v) = (v + 0.5 * h * k2v, a(q + 0.5 * h * k2q, v + 0.5 * h * k2v));
                    let (k4q, k4v) = (v + h * k3v, a(q + h * k3q, v + h * k3v));
                    q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
                    v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
                }
                (q, v)
            };
            let (q1, v1) = rk(1.0, 0.0);
            let (q2, v2) = rk(0.0, 1.0);
            for (got, want, tol) in [
                (f.a11, q1, 1e-12),
                (f.a21, v1, 1e-12 * (1.0 + k / m)),
                (f.a12, q2, 1e-12 * dt),
                (f.a22, v2, 1e-12),
            ] {
                assert!(
                    (got - want).abs() <= tol,
                    "{got} vs {want} (m {m}, c {c}, k {k})"
                );
            }
        }
    }

    /// One undamped mode with a contact spring and no damper: the step map's trace is
    /// 2 cos θ − 2β K (sin θ)/ω (θ = ω dt, full kick 2β = tan(θ/2)/(m ω/2)), stable while
    /// it is above −2; the limit from the spectral radius is that root (bisected
    /// independently here), within 1e-5.
    #[test]
    fn stability_limit_is_the_analytic_one_for_one_mode() {
        for (f_hz, kc) in [(300.0, 2.4e6), (11.1, 2.4e6), (2000.0, 1e5)] {
            let m = mode(f_hz, 0.1, 0.0);
            let basis = ModalBasis { modes: vec![m] };
            let w = 2.0 * std::f64::consts::PI * f_hz;
            let trace = |dt: f64| {
                let th = w * dt;
                let kick = 2.0 * (0.5 * th).tan() / (m.m_kg * w);
                2.0 * th.cos() - kick * kc * th.sin() / w
            };
            // first dt where the trace reaches −2, scanning in 0.1 % steps
            let mut hi = 1e-7;
            while trace(hi) > -2.0 {
                hi *= 1.001;
            }
            let mut lo = hi / 1.001;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if trace(mid) > -2.0 {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            let limit = stability_limit(&basis, kc, 0.0);
            assert!(
                ((limit - lo) / lo).abs() < 1e-5,
                "{f_hz} Hz, K {kc}: {limit:e} vs analytic {lo:e}"
            );
        }
    }

    /// The half kick: the undamped closed form (dt/2m) tan(θ/2)/(θ/2), the free mass's
    /// dt/(2m), continuity across the series' threshold, and, with damping, the static
    /// deflection as the fixed point of kick–flow–kick (checked by iterating the step).
    #[test]
    fn half_kick_gives_the_static_deflection() {
        let dt = 3e-5;
        let (m, k) = (0.1, 0.1 * (2.0 * std::f64::consts::PI * 900.0f64).powi(2));
        let th = (k / m).sqrt() * dt;
        let want = dt / (2.0 * m) * (0.5 * th).tan() / (0.5 * th);
        assert!((half_kick(m, 0.0, k, dt) / want - 1.0).abs() < 1e-12);
        assert_eq!(half_kick(m, 0.0, 0.0, dt), dt / (2.0 * m));
        // across θ² = 1e-6
        let k0 = 1e-6 * m / (dt * dt);
        let (a, b) = (
            half_kick(m, 0.0, k0 * 0.999999, dt),
            half_kick(m, 0.0, k0 * 1.000001, dt),
        );
        assert!((a / b - 1.0).abs() < 1e-8, "{a} {b}");
        // damped: iterate the step under a constant force until it rests
        for (c, f_n) in [(30.0, 5.0), (2.0 * (k * m).sqrt() * 1.5, -2.0)] {
            let fl = flow(m, c, k, dt);
            let beta = half_kick(m, c, k, dt);
            let (mut q, mut v) = (0.0, 0.0);
            for _ in 0..2_000_000 {
                let vp = v + beta * f_n;
                let (q1, vm) = (fl.a11 * q + fl.a12 * vp, fl.a21 * q + fl.a22 * vp);
                q = q1;
                v = vm + beta * f_n;
            }
            assert!(
                ((q - f_n / k) / (f_n / k)).abs() < 1e-9,
                "c {c}: {q} vs {}",
                f_n / k
            );
        }
    }

    /// Without a contact spring the exact flow is stable at any step (damped modes decay).
    #[test]
    fn modes_alone_are_unconditionally_stable() {
        let basis = ModalBasis {
            modes: vec![mode(11.1, 0.83, 0.01), mode(960.0, 0.2, 0.02)],
        };
        for dt in [1e-5, 1e-3, 0.1] {
            let r = spectral_radius(&basis, 0.0, 0.0, dt);
            assert!(r <= 1.0 + GROWTH, "dt {dt}: radius {r}");
        }
    }
}
