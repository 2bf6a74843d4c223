//! The time-domain kernel: one sample of the tube–support impact–friction dynamics.
//!
//! # Equations (docs/MODEL.md §2.1–2.2 and, for the integrator, §3.1; paper eq. 3)
//! For each mode n and direction d ∈ {x, y}:
//! `m_n q̈ + a_n q̇ + k_n q = φd_n F_drive,d(t) + φc_n F_contact,d(t)`.
//! The contact point moves as `u = Σ φc_n q_n`, the drive point as `Σ φd_n q_n`.
//!
//! # Integrator
//! Exact flow of each damped mode over dt (its 2×2 transition matrix) between two half
//! kicks of the modal forces, second order in dt (Strang splitting; equations, sources
//! and units in [`super::propagator`]):
//! ```text
//!   v⁺     = vₖ + β fₖ,          f = φd F_drive + φc F_contact
//!   qₖ₊₁   = a11 qₖ + a12 v⁺,   v⁻ = a21 qₖ + a22 v⁺      (exact free flow)
//!   fₖ₊₁   = f(qₖ₊₁, w*, tₖ₊₁),  w* = Σ φc v⁻ + Σ φc β (φd F_drive,k + φc F_contact,k)
//!   vₖ₊₁   = v⁻ + β fₖ₊₁
//! ```
//! β ≈ dt/(2m) is the half kick that makes the static deflection under a constant force
//! exact ([`super::propagator::half_kick`]).
//! Modal damping is exact inside the flow; contact damping and friction use the predicted
//! contact-point velocity w*. The loop keeps v⁻ per mode and fuses the closing half kick
//! of a step with the opening one of the next (one kick of dt/m); the contact point's
//! velocity Σ φc v is Σ φc v⁻ plus the kick's share Σ β φc² F_contact + Σ β φc φd F_drive,
//! computed once per lane instead of per mode. Per coordinate and step, each a·b + c one
//! fused multiply-add (rounded once, in every lane kernel as in the scalar reference;
//! [`super::simd`], docs/MODEL.md §3.7): 2 operations for the kick, 4 for the flow, 2 for
//! the contact point's sums (8; 12 before the fused operations, 16 for the velocity-Verlet
//! form this replaced).
//! The modes are unconditionally stable; the contact springs act through the kicks:
//! stability limit [`super::Params::stability_limit`].
//!
//! # Contact (docs/MODEL.md §2.3; friction §2.4–2.5)
//! r = u − (x₀, y₀), ρ = |r|; contact when ρ > c = g/2; δ = ρ − c, n = r/ρ,
//! t = (−n_y, n_x); F_n = max(0, K_c δ + C_c δ̇). Force on the tube: −F_n n + F_t t.
//!
//! # Friction
//! * stick/slip (Antunes et al. 1990, paper ref. [11]; as Code_Aster's `CHOC` and Cast3M):
//!   sliding, F_t = −μ_d F_n sign(v_t); the contact sticks when v_t reverses within a step
//!   or |v_t| < v_stick (after a breakaway only once |v_t| has reached v_stick, so that the
//!   slide can start); sticking,
//!   F_t = −K_t (s − s₀) − C_t v_t with s − s₀ = (u − u₀)·t, u₀ the contact point position
//!   where sticking began; slip resumes when |F_t| > μ_s F_n, in the direction of the
//!   load. Every new impact starts sliding (anchor and state reset between contacts).
//! * regularised Coulomb: F_t = −μ_d F_n v_t / max(|v_t|, v_reg).
//!
//! The tube's surface velocity relative to the support is the translational velocity of
//! its centre line (torsion of the tube is not modelled).
//!
//! # Outputs (averaging window t > t_avg)
//! W̄ = (1/T) ∫ F_n |v_t| dt (paper eq. 4, W), contact statistics, motion regime.

use super::contact::{At, ContactLanes, ContactLaw, ForceLanes, StateLanes};
use super::drive::{Drive, OscLanes, Overtones};
pub use super::history::{HistoryRow, HistorySink, LaneHistories, NoHistory, VecHistory};
use super::measured_force::ReplayLanes;
use super::params::{DriveParams, Params};
use super::propagator::{flow, half_kick};
use super::random_force::RandomLanes;
use super::simd::{Mask, Simd};
use super::stats::{AccLanes, Outputs, StepStats};
use serde::Serialize;

/// A sample that cannot be completed.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize)]
pub enum SimError {
    /// The contact penetration exceeded max(g, 1e-6 m) or a displacement is not finite;
    /// `what` names the likely cause from the evidence ([`divergence_cause`]).
    #[error("simulation diverged at t = {t:.6} s: {what}")]
    Diverged {
        /// Time at which the divergence was detected (s).
        t: f64,
        /// What was found, in words.
        what: String,
    },
}

/// Energy bookkeeping over the whole run (J), for the energy-balance check.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct EnergyBalance {
    /// Work done by the drive on the tube (J).
    pub drive_work: f64,
    /// Energy dissipated by the modal dampers (J).
    pub modal_damping: f64,
    /// Energy dissipated by friction, including the stick spring's (J).
    pub friction: f64,
    /// Energy dissipated by the contact damper C_c (J).
    pub contact_damping: f64,
    /// Stored energy Σ (½ m_n |v_n|² + ½ k_n |q_n|²) + ½ K_c δ² at the start (J).
    pub stored_initial: f64,
    /// Stored energy at the end (J).
    pub stored_final: f64,
}

impl EnergyBalance {
    /// (drive − losses − Δstored) / drive.
    pub fn relative_residual(&self) -> f64 {
        let lhs = self.drive_work;
        let rhs = self.modal_damping
            + self.friction
            + self.contact_damping
            + (self.stored_final - self.stored_initial);
        (lhs - rhs) / lhs.abs().max(f64::MIN_POSITIVE)
    }
}

/// What one support dissipated over the whole run (J), for the energy balance per support.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct SupportEnergy {
    /// Dissipated by friction at this support, the stick spring's included (J).
    pub friction: f64,
    /// Dissipated by this support's contact damper C_c (J).
    pub contact_damping: f64,
}

/// Kernel options.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Keep the energy balance (costs a few flops per step).
    pub energy: bool,
    /// Initial modal displacements and velocities, `[x modes | y modes]` (default: rest).
    pub initial: Option<(Vec<f64>, Vec<f64>)>,
    /// Every land of a trefoil or quatrefoil in a slot of its own, as for any other
    /// number of lands, instead of each sample's two nearest lands in two slots: the
    /// independent form the runs are checked against (the same forces; slower).
    pub faces_each: bool,
}

/// Everything a run returns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    /// The sample's outputs over the averaging window.
    pub outputs: Outputs,
    /// The energy balance, when [`Options::energy`] was set.
    pub energy: Option<EnergyBalance>,
    /// Each support's share of the dissipation (the wear specimen first, then
    /// [`Params::others`]), when [`Options::energy`] was set and the rig has other
    /// supports or faces (empty otherwise: the one support's is in `energy`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub support_energy: Vec<SupportEnergy>,
}

/// dt at or above this share of the stability limit is blamed for a divergence.
pub const DT_BLAME_SHARE: f64 = 0.8;
/// A drive force amplitude above this share of K_c·g (what the support pushes back with at
/// a penetration of one diametral gap) is named as the likely cause of a divergence with a
/// stable time step. The paper's rig drives with about 0.2 % of it.
pub const DRIVE_SUSPECT_SHARE: f64 = 0.05;

/// Why a sample diverged, in words, from the evidence: the penetration `delta` (m) reached
/// against the gap; then, if dt ≥ [`DT_BLAME_SHARE`] × the stability limit, the time step;
/// otherwise the time step is cleared, and the drive force's size
/// ([`DriveParams::force_bound_n`]: the generator's α (2π f)² r (m1 + m2), a harmonic
/// force's amplitudes at their peaks at once, a random force's 4 × rms) is compared with K_c·g: above
/// [`DRIVE_SUSPECT_SHARE`] of it, the drive's values are named (a radius in mm, a mass in
/// g; a force amplitude); below, the support and the modal basis are.
pub fn divergence_cause(p: &Params, delta: f64) -> String {
    let gap = p.contact.gap;
    let reached = if delta.is_finite() {
        format!("penetration {delta:.3e} m exceeds the diametral gap {gap:.3e} m")
    } else {
        format!("the displacement is no longer a finite number (diametral gap {gap:.3e} m)")
    };
    let (dt, limit) = (p.time.dt, p.stability_limit());
    if !(limit.is_finite() && limit > 0.0) || dt >= DT_BLAME_SHARE * limit {
        let cmp = if limit.is_finite() && limit > 0.0 {
            format!(
                "dt = {dt:.2e} s is {} the stability limit {limit:.2e} s",
                if dt > limit { "above" } else { "close to" }
            )
        } else {
            format!("dt = {dt:.2e} s")
        };
        return format!(
            "{reached}; {cmp}: the time step is probably too large for this contact stiffness (K_c = {:.3e} N/m)",
            p.contact.kc
        );
    }
    let drive = p.drive.force_bound_n();
    let support = p.contact.kc * gap;
    let head = format!(
        "{reached}: the motion grew without bound although dt = {dt:.2e} s is below the stability limit {limit:.2e} s, so the time step is not the cause"
    );
    if drive.is_finite() && support > 0.0 && drive > DRIVE_SUSPECT_SHARE * support {
        let far = if drive > support {
            "far above"
        } else {
            "a large share of"
        };
        match &p.drive {
            DriveParams::Eccentric(d) => format!(
                "{head}: the drive force amplitude α·(2πf)²·r·(m1 + m2) = {drive:.2e} N is {far} what this support takes (K_c·g = {support:.2e} N); is `drive.r` ({} m) or a mass (`drive.m1` {} kg, `drive.m2` {} kg) in the wrong unit (mm for m, g for kg), or `support.kc` too small?",
                d.r, d.m1, d.m2
            ),
            DriveParams::Harmonic(_) => format!(
                "{head}: the prescribed drive force, up to {drive:.2e} N (its amplitudes `drive.harmonic.fx.amplitude_n`, `fy` and the harmonics' at their peaks at once), is {far} what this support takes (K_c·g = {support:.2e} N); is an amplitude in the wrong unit (N expected), or `support.kc` too small?"
            ),
            DriveParams::Measured(m) => format!(
                "{head}: the measured drive force, up to {drive:.2e} N (the history `{}` × `drive.measured.scale` {}), is {far} what this support takes (K_c·g = {support:.2e} N); is the file's force in N (not kN or mN), the scale right, or `support.kc` too small?",
                m.file, m.scale
            ),
            DriveParams::Random(_) => format!(
                "{head}: the random drive force, {drive:.2e} N at 4 × its rms (`drive.random.x`, `y`: `rms_n` or the PSD table's N²/Hz), is {far} what this support takes (K_c·g = {support:.2e} N); is an rms or a PSD in the wrong unit (N and N²/Hz expected), or `support.kc` too small?"
            ),
        }
    } else {
        format!(
            "{head}, nor is the drive (force amplitude {drive:.2e} N against K_c·g = {support:.2e} N); check the support (`support.kc`, `support.cc`, the gap) and the modal basis for a value in the wrong unit"
        )
    }
}

/// Per-mode constants, lane by lane (the same for the x and y directions), precomputed
/// outside the loop: the exact flow over dt ([`super::propagator::flow`]: a11, a22
/// dimensionless, a12 in s, a21 in 1/s), the kick coefficients 2β φd and 2β φc (s/kg, β
/// the half kick of [`super::propagator::half_kick`], ≈ dt/2m),
/// and, for the energy balance, m, k, c and φd.
#[derive(Debug, Clone, Copy)]
struct ModeLanes<V: Simd> {
    a11: V,
    a12: V,
    a21: V,
    a22: V,
    kick_d: V,
    kick_c: V,
    phi_c: V,
    phi_d: V,
    m: V,
    k: V,
    c: V,
}

impl<V: Simd> ModeLanes<V> {
    /// φc x; with `PC1` (every φc is exactly 1, the `contact` normalisation) x itself,
    /// which is the same number (1·x = x exactly in IEEE arithmetic), one multiplication
    /// fewer.
    #[inline(always)]
    fn pc<const PC1: bool>(&self, x: V) -> V {
        if PC1 { x } else { self.phi_c * x }
    }

    /// φc x + acc, fused; with `PC1` x + acc, which is the same number (the fused
    /// 1·x + acc is rounded once, as the sum is).
    #[inline(always)]
    fn pc_add<const PC1: bool>(&self, x: V, acc: V) -> V {
        if PC1 {
            acc + x
        } else {
            self.phi_c.mul_add(x, acc)
        }
    }
}

/// Whether every mode of every sample has φc = 1 exactly.
pub(super) fn unit_phi_c(ps: &[&Params]) -> bool {
    ps.iter()
        .all(|p| p.basis.modes.iter().all(|m| m.phi_contact == 1.0))
}

/// Per-mode state in the x and y directions: q and v⁻, the velocity at the end of the
/// last free flow, before the closing half kick (module documentation, Integrator).
#[derive(Debug, Clone, Copy)]
pub(super) struct ModeState<V: Simd> {
    pub(super) qx: V,
    pub(super) qy: V,
    pub(super) rx: V,
    pub(super) ry: V,
}

/// The modes' state at the start: rest, or `opts.initial` in lane 0 (v₀ in the v⁻ slot
/// until the first kick).
pub(super) fn initial_state<V: Simd>(n: usize, opts: &Options) -> Vec<ModeState<V>> {
    let zero = V::splat(0.0);
    let mut st = vec![
        ModeState {
            qx: zero,
            qy: zero,
            rx: zero,
            ry: zero,
        };
        n
    ];
    if let Some((q0, v0)) = &opts.initial {
        for (j, m) in st.iter_mut().enumerate() {
            m.qx.set_lane(0, q0.get(j).copied().unwrap_or(0.0));
            m.qy.set_lane(0, q0.get(n + j).copied().unwrap_or(0.0));
            m.rx.set_lane(0, v0.get(j).copied().unwrap_or(0.0));
            m.ry.set_lane(0, v0.get(n + j).copied().unwrap_or(0.0));
        }
    }
    st
}

/// The contact point after a pass over the modes: position Σ φc q and Σ φc v⁻.
#[derive(Debug, Clone, Copy)]
struct Sums<V> {
    ux: V,
    uy: V,
    sx: V,
    sy: V,
}

/// One step of every mode (the kick of the forces (fdx, fdy), (fcx, fcy), then the exact
/// flow), the x direction over every mode, then the y direction ([`pass_dir`]); returns
/// the contact point's sums.
#[inline(always)]
fn pass<V: Simd, const PC1: bool>(
    modes: &[ModeLanes<V>],
    st: &mut [ModeState<V>],
    (fdx, fdy): (V, V),
    (fcx, fcy): (V, V),
) -> Sums<V> {
    let (ux, sx) = pass_dir::<V, PC1, false>(modes, st, fdx, fcx);
    let (uy, sy) = pass_dir::<V, PC1, true>(modes, st, fdy, fcy);
    Sums { ux, uy, sx, sy }
}

/// One step of every mode in one direction (y with `Y`), each line one fused
/// multiply-add after the first product:
/// ```text
///   v⁺ = 2βφc F_contact + (2βφd F_drive + v⁻)
///   q  ← a12 v⁺ + (a11 q),   v⁻ ← a22 v⁺ + (a21 q)
///   u  ← φc q + u,           s  ← φc v⁻ + s
/// ```
/// (the contact force, the last to be known, enters through the outer fused operation);
/// returns (u, s) = (Σ φc q, Σ φc v⁻). One direction at a time, the loop holds two
/// sums and two forces per lane group, not four of each: with two interleaved groups of
/// AVX2 lanes that is what fits in the sixteen vector registers.
#[inline(always)]
fn pass_dir<V: Simd, const PC1: bool, const Y: bool>(
    modes: &[ModeLanes<V>],
    st: &mut [ModeState<V>],
    fd: V,
    fc: V,
) -> (V, V) {
    let zero = V::splat(0.0);
    let (mut u, mut sum) = (zero, zero);
    // (indices, not a zip of the two slices: the zip's constructor was not always inlined
    // into the kernels compiled for a wider instruction set)
    let n = modes.len().min(st.len());
    for j in 0..n {
        let (m, s) = (&modes[j], &mut st[j]);
        let (q, r) = if Y {
            (&mut s.qy, &mut s.ry)
        } else {
            (&mut s.qx, &mut s.rx)
        };
        let v = m.kick_c.mul_add(fc, m.kick_d.mul_add(fd, *r));
        let q1 = m.a12.mul_add(v, m.a11 * *q);
        *r = m.a22.mul_add(v, m.a21 * *q);
        *q = q1;
        u = m.pc_add::<PC1>(q1, u);
        sum = m.pc_add::<PC1>(*r, sum);
    }
    (u, sum)
}

/// The energy balance's sums over the modes before a pass with the forces (fdx, fdy),
/// (fcx, fcy) (the velocity v = v⁻ + ½ kick at the step's time): the drive point's
/// velocity Σ φd v (x, y) added to `pw`, the modal damping power Σ c |v|² per lane added
/// to `pdamp`, and, when `fin` is given (the last step), the stored energy per lane
/// (½ K_c δ² + Σ ½ m |v|² + ½ k |q|²) written there.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn energy_sums<V: Simd>(
    modes: &[ModeLanes<V>],
    st: &[ModeState<V>],
    (fdx, fdy): (V, V),
    (fcx, fcy): (V, V),
    pw: &mut (V, V),
    pdamp: &mut [f64],
    fin: Option<(&mut [f64], &ContactLanes<V>, V)>,
) {
    let half = V::splat(0.5);
    let mut fin = fin;
    if let Some((e, ck, delta)) = fin.as_mut() {
        for (i, e) in e.iter_mut().enumerate().take(V::W) {
            let d = delta.lane(i);
            *e = 0.5 * ck.kc.lane(i) * d * d;
        }
    }
    for (m, s) in modes.iter().zip(st) {
        let kx = m.kick_c.mul_add(fcx, m.kick_d * fdx);
        let ky = m.kick_c.mul_add(fcy, m.kick_d * fdy);
        let v1x = half.mul_add(kx, s.rx);
        let v1y = half.mul_add(ky, s.ry);
        pw.0 = pw.0 + m.phi_d * v1x;
        pw.1 = pw.1 + m.phi_d * v1y;
        for i in 0..V::W {
            let (vx, vy) = (v1x.lane(i), v1y.lane(i));
            pdamp[i] += m.c.lane(i) * (vx * vx + vy * vy);
            if let Some((e, _, _)) = fin.as_mut() {
                let (qx, qy) = (s.qx.lane(i), s.qy.lane(i));
                e[i] += 0.5 * m.m.lane(i) * (vx * vx + vy * vy);
                e[i] += 0.5 * m.k.lane(i) * (qx * qx + qy * qy);
            }
        }
    }
}

/// The per-mode constants of the samples `ps` (lane i: `ps[i]`), time step `dt`.
fn mode_lanes<V: Simd>(ps: &[&Params], dt: f64) -> Vec<ModeLanes<V>> {
    (0..ps[0].basis.modes.len())
        .map(|j| {
            let lane =
                |f: &dyn Fn(&crate::rig::Mode) -> f64| V::from_fn(|i| f(&ps[i].basis.modes[j]));
            let fl = |m: &crate::rig::Mode| flow(m.m_kg, m.damping(), m.k_n_per_m, dt);
            let beta = |m: &crate::rig::Mode| half_kick(m.m_kg, m.damping(), m.k_n_per_m, dt);
            ModeLanes {
                a11: lane(&|m| fl(m).a11),
                a12: lane(&|m| fl(m).a12),
                a21: lane(&|m| fl(m).a21),
                a22: lane(&|m| fl(m).a22),
                kick_d: lane(&|m| 2.0 * beta(m) * m.phi_drive),
                kick_c: lane(&|m| 2.0 * beta(m) * m.phi_contact),
                phi_c: lane(&|m| m.phi_contact),
                phi_d: lane(&|m| m.phi_drive),
                m: lane(&|m| m.m_kg),
                k: lane(&|m| m.k_n_per_m),
                c: lane(&|m| m.damping()),
            }
        })
        .collect()
}

/// The energy balance of every lane, carried through the time loop (`ENERGY`): the
/// powers of the last step (for the trapezoidal rule) and the sums of the current one.
struct EnergyLanes<V> {
    balance: Vec<EnergyBalance>,
    prev_power: Vec<[f64; 4]>,
    /// Σ φd v (x, y) of this step
    pw: (V, V),
    /// Σ c |v|² of this step, per lane
    pdamp: [f64; 16],
    /// the stored energy at the last step, per lane
    fin: [f64; 16],
}

impl<V: Simd> EnergyLanes<V> {
    /// Lane i's powers at this step (drive input, modal damping, friction, contact
    /// damping) added by the trapezoidal rule with step `dt`; the stored energy kept at
    /// the `last` step.
    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        i: usize,
        dt: f64,
        last: bool,
        fd: (V, V),
        cf: &ForceLanes<V>,
        kc: f64,
        v: (f64, f64),
    ) {
        let (vt, vn) = v;
        let delta = cf.delta.lane(i);
        let power = [
            fd.0.lane(i) * self.pw.0.lane(i) + fd.1.lane(i) * self.pw.1.lane(i),
            self.pdamp[i],
            -cf.f_t.lane(i) * vt,
            (cf.f_n.lane(i) - kc * delta) * vn,
        ];
        let h2 = 0.5 * dt;
        let pp = self.prev_power[i];
        let e = &mut self.balance[i];
        e.drive_work += h2 * (pp[0] + power[0]);
        e.modal_damping += h2 * (pp[1] + power[1]);
        e.friction += h2 * (pp[2] + power[2]);
        e.contact_damping += h2 * (pp[3] + power[3]);
        self.prev_power[i] = power;
        if last {
            e.stored_final = self.fin[i];
        }
    }
}

/// The contact point's velocity at t_{k+1}, Σ φc (v⁻ + ½ kick_{k+1}), from Σ φc v⁻
/// (`s`), the forces of t_{k+1} and the kick shares (gc, gd); and its tangential and
/// normal components in the contact frame of that step (t = (−n_y, n_x):
/// v_t = w_y n_x − w_x n_y, as the contact law computes it).
#[inline(always)]
#[allow(clippy::type_complexity)]
fn contact_velocity<V: Simd>(
    (sx, sy): (V, V),
    ((fdx, fdy), (fcx, fcy), (gc, gd)): ((V, V), (V, V), (V, V)),
    cf: &ForceLanes<V>,
) -> (V, V) {
    let vfx = gc.mul_add(fcx, gd.mul_add(fdx, sx));
    let vfy = gc.mul_add(fcy, gd.mul_add(fdy, sy));
    let v_t = vfy.mul_add(cf.nx, -(vfx * cf.ny));
    let v_n = vfx.mul_add(cf.nx, vfy * cf.ny);
    (v_t, v_n)
}

/// The time loop for `V::W` samples side by side (`ps.len() == V::W`), all with the
/// friction law of the first. The modal coordinates are stored structure-of-arrays: per
/// mode and direction one lane per sample, so the linear part of a step is the same
/// operation on every lane, and so are the contact, friction, drive and statistics
/// (written branch-free: every branch of the module documentation's formulation is a
/// select); lane results do not depend on the lane count. `opts.initial` applies to
/// sample 0 only (it is used with one lane); history to the lanes the sink plans for
/// ([`HistorySink::lane_plan`]).
#[inline(always)]
pub(super) fn lanes<V: ContactLaw, H: HistorySink, const ENERGY: bool, const PC1: bool>(
    ps: &[&Params],
    opts: &Options,
    hist: &mut H,
) -> Vec<Result<Run, SimError>> {
    assert_eq!(ps.len(), V::W, "one Params per lane");
    assert!(V::W <= 16, "at most 16 lanes");
    let p0 = ps[0];
    let n = p0.basis.modes.len();
    let dt = p0.time.dt;
    let (n_steps, i_avg) = p0.time.steps();
    let model = p0.friction.model;
    let zero = V::splat(0.0);
    let half = V::splat(0.5);

    // everything is allocated here, before the time loop
    let modes: Vec<ModeLanes<V>> = mode_lanes(ps, dt);
    // the kick's share of the contact point's velocity: Σ φc β φc, Σ φc β φd
    let (mut gc, mut gd) = (zero, zero);
    for m in &modes {
        gc = gc + half * m.pc::<PC1>(m.kick_c);
        gd = gd + half * m.pc::<PC1>(m.kick_d);
    }
    let mut st: Vec<ModeState<V>> = initial_state(n, opts);
    let ck = ContactLanes::<V>::new(ps);
    let mut cs = StateLanes::<V>::free();
    let mut acc = AccLanes::<V>::new((n_steps - i_avg) as u64);
    let mut drive = OscLanes::<V>::new(|i| Drive::new(&ps[i].drive), dt);
    // a generator's or a one-harmonic force's drive has none: not touched in the loop
    let mut extra = Overtones::<V>::new(|i| Drive::new(&ps[i].drive), dt);
    // a measured history's replay (none for the other drives: not touched in the loop)
    let mut replay = ReplayLanes::<V>::new(|i| ps[i].drive.measured().and_then(|m| m.replay()), dt);
    // a random force replaces the (zero) rotation; None for any other drive
    let mut rnd = RandomLanes::<V>::of(ps, dt);
    let mut en = EnergyLanes::<V> {
        balance: vec![EnergyBalance::default(); V::W],
        prev_power: vec![[0.0f64; 4]; V::W],
        pw: (zero, zero),
        pdamp: [0.0; 16],
        fin: [0.0; 16],
    };
    let mut error: Vec<Option<SimError>> = vec![None; V::W];
    let mut dead = V::splat(0.0).ne(zero);
    // each lane's history plan: (first step, every how many steps)
    let hist_plans: Vec<Option<(usize, usize)>> = (0..V::W)
        .map(|i| {
            hist.lane_plan(i)
                .map(|(f, e)| ((f / dt).round() as usize, e.max(1)))
        })
        .collect();
    let any_hist = hist_plans.iter().any(Option::is_some);

    // Forces at t = 0 with the initial velocity itself (v₀ is in `r` so far), then
    // v⁻ := v₀ − ½ kick₀, so that the first pass's v⁺ = v⁻ + kick₀ is v₀ + ½ kick₀.
    let (mut ux, mut uy, mut wx, mut wy) = (zero, zero, zero, zero);
    for (m, s) in modes.iter().zip(&st) {
        ux = ux + m.pc::<PC1>(s.qx);
        uy = uy + m.pc::<PC1>(s.qy);
        wx = wx + m.pc::<PC1>(s.rx);
        wy = wy + m.pc::<PC1>(s.ry);
    }
    let (mut fdx, mut fdy) = drive.force();
    if !extra.is_empty() {
        (fdx, fdy) = extra.add((fdx, fdy));
    }
    if let Some(r) = &replay {
        (fdx, fdy) = r.add((fdx, fdy));
    }
    if let Some(r) = &rnd {
        (fdx, fdy) = r.force();
    }
    let mut cf = V::contact(&ck, model, &mut cs, At { ux, uy, wx, wy });
    let (mut fcx, mut fcy) = (cf.fx, cf.fy);
    if ENERGY {
        for (i, e) in en.balance.iter_mut().enumerate() {
            e.stored_initial = stored_energy(&modes, &st, i, ck.kc.lane(i), cf.delta.lane(i));
        }
    }
    for (m, s) in modes.iter().zip(st.iter_mut()) {
        s.rx = s.rx - half * m.kick_c.mul_add(fcx, m.kick_d * fdx);
        s.ry = s.ry - half * m.kick_c.mul_add(fcy, m.kick_d * fdy);
    }
    let mut sums = pass::<V, PC1>(&modes, &mut st, (fdx, fdy), (fcx, fcy));
    // u at t₁ and the predicted velocity w* = Σ φc v⁻ + the old force's half kick
    (ux, uy) = (sums.ux, sums.uy);
    wx = gc.mul_add(fcx, gd.mul_add(fdx, sums.sx));
    wy = gc.mul_add(fcy, gd.mul_add(fdy, sums.sy));

    let mut alive = V::W;
    for step in 0..n_steps {
        let t1 = (step + 1) as f64 * dt;
        let last = step + 1 == n_steps;
        // contact at q_{k+1} with the predicted contact-point velocity w*; drive at t_{k+1}
        let was_free = cs.is_free();
        cf = V::contact(&ck, model, &mut cs, At { ux, uy, wx, wy });
        // (a position that is not finite gives a NaN or infinite penetration; NaN fails
        // every comparison, so `delta <= delta_max` is false for both)
        let failed = !cf.delta.le(ck.delta_max) & !dead;
        if failed.any() {
            for i in (0..V::W).filter(|&i| failed.lane(i)) {
                error[i] = Some(SimError::Diverged {
                    t: t1,
                    what: divergence_cause(ps[i], cf.delta.lane(i)),
                });
                alive -= 1;
            }
            dead = dead | failed;
            if alive == 0 {
                break;
            }
        }
        (fcx, fcy) = (cf.fx, cf.fy);
        drive.advance();
        (fdx, fdy) = drive.force();
        if !extra.is_empty() {
            extra.advance();
            (fdx, fdy) = extra.add((fdx, fdy));
        }
        if let Some(r) = &mut replay {
            r.advance();
            (fdx, fdy) = r.add((fdx, fdy));
        }
        if let Some(r) = rnd.as_mut() {
            r.advance();
            (fdx, fdy) = r.force();
        }
        if alive < V::W {
            // a failed sample is parked at rest; its results are not used
            let park = |x: &mut V| *x = V::select(dead, zero, *x);
            for m in st.iter_mut() {
                for x in [&mut m.qx, &mut m.qy, &mut m.rx, &mut m.ry] {
                    park(x);
                }
            }
            cs.park(dead);
            for x in [
                &mut cf.fx,
                &mut cf.fy,
                &mut cf.f_n,
                &mut cf.f_t,
                &mut cf.delta,
                &mut cf.nx,
                &mut cf.ny,
                &mut fcx,
                &mut fcy,
                &mut ux,
                &mut uy,
                &mut sums.sx,
                &mut sums.sy,
            ] {
                park(x);
            }
        }
        // the contact point at t_{k+1}: position u and Σ φc v⁻ (the pass below moves on)
        let (ux1, uy1, s1) = (ux, uy, (sums.sx, sums.sy));
        if ENERGY {
            // drive power Σ φd v (x, y), modal damping power Σ c |v|², and the stored
            // energy at the last step, with v = v⁻ + ½ kick at t_{k+1}
            en.pw = (zero, zero);
            en.pdamp = [0.0; 16];
            let fin = last.then_some((&mut en.fin[..], &ck, cf.delta));
            energy_sums(
                &modes,
                &st,
                (fdx, fdy),
                (fcx, fcy),
                &mut en.pw,
                &mut en.pdamp,
                fin,
            );
        }
        // step k+1: kick with the forces at t_{k+1}, exact flow to t_{k+2}
        sums = pass::<V, PC1>(&modes, &mut st, (fdx, fdy), (fcx, fcy));
        (ux, uy) = (sums.ux, sums.uy);
        wx = gc.mul_add(fcx, gd.mul_add(fdx, sums.sx));
        wy = gc.mul_add(fcy, gd.mul_add(fdy, sums.sy));
        // (the statistics are independent of the next step's contact force: the processor
        // overlaps the two)
        // (a function, not a closure: a closure is not always inlined into the kernels
        // compiled for a wider instruction set, and its vector operations are then calls)
        let forces = ((fdx, fdy), (fcx, fcy), (gc, gd));
        if step + 1 > i_avg {
            let (v_t, v_n) = contact_velocity(s1, forces, &cf);
            acc.add(StepStats {
                in_contact: cf.delta.gt(zero),
                was_free,
                sticking: cs.is_stick(),
                f_n: cf.f_n,
                v_t,
                v_n,
                rx: ux1 - ck.x0,
                ry: uy1 - ck.y0,
            });
        }
        if any_hist {
            let (v_t, _) = contact_velocity(s1, forces, &cf);
            for (i, plan) in hist_plans.iter().enumerate() {
                if let Some((from, every)) = *plan
                    && step + 1 >= from
                    && (step + 1 - from) % every == 0
                    && !dead.lane(i)
                {
                    hist.record_lane(
                        i,
                        HistoryRow {
                            t: t1,
                            ux: ux1.lane(i),
                            uy: uy1.lane(i),
                            f_n: cf.f_n.lane(i),
                            f_t: cf.f_t.lane(i),
                            v_t: v_t.lane(i),
                            state: cs.code_lane(i),
                            fd: (fdx.lane(i), fdy.lane(i)),
                            others: [(0.0, 0.0); super::history::OTHER_SUPPORTS],
                        },
                    );
                }
            }
        }
        if ENERGY {
            let (v_t, v_n) = contact_velocity(s1, forces, &cf);
            for i in (0..V::W).filter(|&i| !dead.lane(i)) {
                let v = (v_t.lane(i), v_n.lane(i));
                en.add(i, dt, last, (fdx, fdy), &cf, ck.kc.lane(i), v);
            }
        }
    }
    error
        .into_iter()
        .enumerate()
        .map(|(i, e)| match e {
            Some(e) => Err(e),
            None => Ok(Run {
                outputs: acc.lane(i).finish(ps[i]),
                energy: ENERGY.then_some(en.balance[i]),
                support_energy: Vec::new(),
            }),
        })
        .collect()
}

/// Kinetic + modal strain + contact spring energy of lane `i` (J), at the start (the
/// state's v⁻ slot still holds v₀).
fn stored_energy<V: Simd>(
    modes: &[ModeLanes<V>],
    st: &[ModeState<V>],
    i: usize,
    kc: f64,
    delta: f64,
) -> f64 {
    let mut e = 0.5 * kc * delta * delta;
    for (m, x) in modes.iter().zip(st) {
        for (q, v) in [(x.qx.lane(i), x.rx.lane(i)), (x.qy.lane(i), x.ry.lane(i))] {
            e += 0.5 * m.m.lane(i) * v * v + 0.5 * m.k.lane(i) * q * q;
        }
    }
    e
}
