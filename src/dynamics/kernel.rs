//! The time-domain kernel: one sample of the tube–support impact–friction dynamics.
//!
//! # Equations (docs/MODEL.md §2.1–2.2 and, for the integrator, §3.1; paper eq. 3)
//! For each mode n and direction d ∈ {x, y}:
//! `m_n q̈ + a_n q̇ + k_n q = φd_n F_drive,d(t) + φc_n F_contact,d(t)`.
//! The contact point moves as `u = Σ φc_n q_n`, the drive point as `Σ φd_n q_n`.
//!
//! # Integrator
//! Explicit central difference in velocity-Verlet form (Newmark β = 0, γ = ½), second
//! order in dt for smooth forces:
//! ```text
//!   v½   = vₖ + ½ dt aₖ
//!   qₖ₊₁ = qₖ + dt v½
//!   v*   = v½ + ½ dt aₖ            (velocity predictor, O(dt²) accurate)
//!   aₖ₊₁ = a(qₖ₊₁, v*, tₖ₊₁)       (modal damping, contact damping and friction use v*)
//!   vₖ₊₁ = v½ + ½ dt aₖ₊₁
//! ```
//! Forces that depend on velocity are evaluated with the predictor v*, which keeps the
//! scheme explicit and second order (the error of v* enters multiplied by ½ dt).
//! Stability: ω_max dt ≤ 2 (sqrt(1+4ζ²) − 2ζ), see [`super::Params::stability_limit`].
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

use super::contact::{At, ContactLanes, ContactLaw, FREE, STICK, StateLanes};
use super::drive::{Drive, OscLanes};
pub use super::history::{HistoryRow, HistorySink, NoHistory, VecHistory};
use super::params::Params;
#[cfg(target_arch = "x86_64")]
use super::simd::{F64x2, F64x4};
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

/// Kernel options.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Keep the energy balance (costs a few flops per step).
    pub energy: bool,
    /// Initial modal displacements and velocities, `[x modes | y modes]` (default: rest).
    pub initial: Option<(Vec<f64>, Vec<f64>)>,
}

/// Everything a run returns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    /// The sample's outputs over the averaging window.
    pub outputs: Outputs,
    /// The energy balance, when [`Options::energy`] was set.
    pub energy: Option<EnergyBalance>,
}

/// dt at or above this share of the stability limit is blamed for a divergence.
pub const DT_BLAME_SHARE: f64 = 0.8;
/// A drive force amplitude above this share of K_c·g (what the support pushes back with at
/// a penetration of one diametral gap) is named as the likely cause of a divergence with a
/// stable time step. The paper's rig drives with about 0.2 % of it.
pub const DRIVE_SUSPECT_SHARE: f64 = 0.05;

/// Why a sample diverged, in words, from the evidence: the penetration `delta` (m) reached
/// against the gap; then, if dt ≥ [`DT_BLAME_SHARE`] × the stability limit, the time step;
/// otherwise the time step is cleared, and the drive force amplitude
/// α (2π f)² r (m1 + m2) is compared with K_c·g: above [`DRIVE_SUSPECT_SHARE`] of it, the
/// drive's values are named (a radius in mm, a mass in g); below, the support and the
/// modal basis are.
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
    let d = &p.drive;
    let w = 2.0 * std::f64::consts::PI * d.f_hz;
    let drive = (d.alpha * w * w * d.r * (d.m1.abs() + d.m2.abs())).abs();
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
        format!(
            "{head}: the drive force amplitude α·(2πf)²·r·(m1 + m2) = {drive:.2e} N is {far} what this support takes (K_c·g = {support:.2e} N); is `drive.r` ({} m) or a mass (`drive.m1` {} kg, `drive.m2` {} kg) in the wrong unit (mm for m, g for kg), or `support.kc` too small?",
            d.r, d.m1, d.m2
        )
    } else {
        format!(
            "{head}, nor is the drive (force amplitude {drive:.2e} N against K_c·g = {support:.2e} N); check the support (`support.kc`, `support.cc`, the gap) and the modal basis for a value in the wrong unit"
        )
    }
}

/// Simulate one sample.
pub fn simulate<H: HistorySink>(p: &Params, opts: &Options, hist: &mut H) -> Result<Run, SimError> {
    let ps = [p];
    let mut out = match (opts.energy, unit_phi_c(&ps)) {
        (true, _) => lanes::<f64, H, true, false>(&ps, opts, hist),
        (false, true) => lanes::<f64, H, false, true>(&ps, opts, hist),
        (false, false) => lanes::<f64, H, false, false>(&ps, opts, hist),
    };
    out.pop()
        .unwrap_or_else(|| unreachable!("one sample in, one result out"))
}

/// Samples simulated together in one call of the lane kernel by [`simulate_batch`] (a
/// multiple of every [`LaneKernel`] width).
pub const BATCH: usize = 4;

/// The lane kernels a batch can run on. Every one gives the same results bit for bit;
/// they differ in speed only.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LaneKernel {
    /// One sample at a time ([`simulate`]).
    Scalar,
    /// Two samples side by side in SSE2 registers (every x86-64 processor).
    Sse2,
    /// Four samples side by side in AVX registers (x86-64 with AVX2, detected at run time).
    Avx2,
}

impl LaneKernel {
    /// The widest kernel this processor runs.
    pub fn best() -> Self {
        [LaneKernel::Avx2, LaneKernel::Sse2]
            .into_iter()
            .find(|k| k.available())
            .unwrap_or(LaneKernel::Scalar)
    }

    /// Whether this processor runs it.
    pub fn available(self) -> bool {
        match self {
            LaneKernel::Scalar => true,
            LaneKernel::Sse2 => cfg!(target_arch = "x86_64"),
            #[cfg(target_arch = "x86_64")]
            LaneKernel::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(not(target_arch = "x86_64"))]
            LaneKernel::Avx2 => false,
        }
    }

    /// Samples per group.
    pub fn width(self) -> usize {
        match self {
            LaneKernel::Scalar => 1,
            LaneKernel::Sse2 => 2,
            LaneKernel::Avx2 => 4,
        }
    }

    /// Name for messages and the benchmark ("scalar", "SSE2 (2 lanes)", "AVX2 (4 lanes)").
    pub fn name(self) -> &'static str {
        match self {
            LaneKernel::Scalar => "scalar",
            LaneKernel::Sse2 => "SSE2 (2 lanes)",
            LaneKernel::Avx2 => "AVX2 (4 lanes)",
        }
    }
}

/// Simulate several samples (no history, no energy balance, initial rest) on the widest
/// lane kernel of this processor ([`LaneKernel::best`]).
pub fn simulate_batch(ps: &[&Params]) -> Vec<Result<Run, SimError>> {
    simulate_batch_on(LaneKernel::best(), ps)
}

/// Simulate several samples on lane kernel `kernel` (or one at a time when this
/// processor does not run it): groups of its width run side by side in one time loop,
/// one sample per vector lane. Each result is bit-for-bit the one [`simulate`] gives for
/// that sample alone: the samples share nothing but the loop, and each sample's
/// floating-point operations are the same IEEE operations, in the same order (see
/// [`super::simd`]). Samples of a group must have the same number of modes, time grid
/// and friction law; a sample that does not fit the group before it starts a new group,
/// and a group short of the width is filled with copies of its last sample whose results
/// are dropped.
pub fn simulate_batch_on(kernel: LaneKernel, ps: &[&Params]) -> Vec<Result<Run, SimError>> {
    let kernel = if kernel.available() {
        kernel
    } else {
        LaneKernel::Scalar
    };
    let w = kernel.width();
    let (opts, h) = (&Options::default(), &mut NoHistory);
    let mut out = Vec::with_capacity(ps.len());
    let mut rest = ps;
    while !rest.is_empty() {
        let first = rest[0];
        let fits = |q: &&Params| {
            q.basis.modes.len() == first.basis.modes.len()
                && q.time.dt.to_bits() == first.time.dt.to_bits()
                && q.time.steps() == first.time.steps()
                && q.friction.model == first.friction.model
        };
        let n = rest.iter().take(w).take_while(|q| fits(q)).count();
        let (this, tail) = rest.split_at(n);
        let g: Vec<&Params> = (0..w).map(|i| this[i.min(n - 1)]).collect();
        let pc1 = unit_phi_c(&g);
        let runs = match kernel {
            LaneKernel::Scalar => vec![simulate(first, opts, h)],
            #[cfg(target_arch = "x86_64")]
            LaneKernel::Sse2 if pc1 => lanes::<F64x2, _, false, true>(&g, opts, h),
            #[cfg(target_arch = "x86_64")]
            LaneKernel::Sse2 => lanes::<F64x2, _, false, false>(&g, opts, h),
            // SAFETY: `available` checked that the processor has AVX2
            #[cfg(target_arch = "x86_64")]
            LaneKernel::Avx2 => unsafe { lanes_avx2(&g, pc1) },
            #[cfg(not(target_arch = "x86_64"))]
            _ => unreachable!("only the scalar kernel is available here"),
        };
        out.extend(runs.into_iter().take(n));
        rest = tail;
    }
    out
}

/// The lane kernel with four samples in the lanes of 256-bit AVX vectors.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
fn lanes_avx2(ps: &[&Params], pc1: bool) -> Vec<Result<Run, SimError>> {
    let (opts, h) = (&Options::default(), &mut NoHistory);
    if pc1 {
        lanes::<F64x4, NoHistory, false, true>(ps, opts, h)
    } else {
        lanes::<F64x4, NoHistory, false, false>(ps, opts, h)
    }
}

/// Per-mode constants, lane by lane (the same for the x and y directions), precomputed
/// outside the loop.
#[derive(Debug, Clone, Copy)]
struct ModeLanes<V: Simd> {
    inv_m: V,
    c: V,
    k: V,
    phi_c: V,
    phi_d: V,
    m: V,
}

impl<V: Simd> ModeLanes<V> {
    /// φc x; with `PC1` (every φc is exactly 1, the `contact` normalisation) x itself,
    /// which is the same number (1·x = x exactly in IEEE arithmetic), one multiplication
    /// fewer.
    #[inline(always)]
    fn pc<const PC1: bool>(&self, x: V) -> V {
        if PC1 { x } else { self.phi_c * x }
    }
}

/// Whether every mode of every sample has φc = 1 exactly.
fn unit_phi_c(ps: &[&Params]) -> bool {
    ps.iter()
        .all(|p| p.basis.modes.iter().all(|m| m.phi_contact == 1.0))
}

/// Per-mode state in the x and y directions: q, v, and the predicted velocity
/// v* = v½ + ½ dt a that the next acceleration's modal damping uses.
#[derive(Debug, Clone, Copy)]
struct ModeState<V: Simd> {
    qx: V,
    qy: V,
    vx: V,
    vy: V,
    px: V,
    py: V,
}

/// The time loop for `V::W` samples side by side (`ps.len() == V::W`), all with the
/// friction law of the first. The modal coordinates are stored structure-of-arrays: per
/// mode and direction one lane per sample, so the linear part of a step is the same
/// operation on every lane, and so are the contact, friction, drive and statistics
/// (written branch-free: every branch of the module documentation's formulation is a
/// select); lane results do not depend on the lane count. History and `opts.initial`
/// apply to sample 0 only (they are used with one lane).
///
/// The loop is the integrator of the module documentation with its two passes over the
/// modes fused: pass 2 of step k (a_{k+1}, v_{k+1}) and pass 1 of step k+1 (v½, q, the
/// contact point's u and v*) are done in one sweep; every quantity is computed with the
/// same operations in the same order as in two separate passes.
#[inline(always)]
fn lanes<V: ContactLaw, H: HistorySink, const ENERGY: bool, const PC1: bool>(
    ps: &[&Params],
    opts: &Options,
    hist: &mut H,
) -> Vec<Result<Run, SimError>> {
    assert_eq!(ps.len(), V::W, "one Params per lane");
    let p0 = ps[0];
    let n = p0.basis.modes.len();
    let dt = p0.time.dt;
    let h2 = 0.5 * dt;
    let (n_steps, i_avg) = p0.time.steps();
    let model = p0.friction.model;
    let zero = V::splat(0.0);

    // everything is allocated here, before the time loop
    let modes: Vec<ModeLanes<V>> = (0..n)
        .map(|j| {
            let lane =
                |f: &dyn Fn(&crate::rig::Mode) -> f64| V::from_fn(|i| f(&ps[i].basis.modes[j]));
            ModeLanes {
                inv_m: lane(&|m| 1.0 / m.m_kg),
                c: lane(&|m| m.damping()),
                k: lane(&|m| m.k_n_per_m),
                phi_c: lane(&|m| m.phi_contact),
                phi_d: lane(&|m| m.phi_drive),
                m: lane(&|m| m.m_kg),
            }
        })
        .collect();
    let mut st: Vec<ModeState<V>> = vec![
        ModeState {
            qx: zero,
            qy: zero,
            vx: zero,
            vy: zero,
            px: zero,
            py: zero,
        };
        n
    ];
    if let Some((q0, v0)) = &opts.initial {
        for (j, m) in st.iter_mut().enumerate() {
            m.qx.set_lane(0, q0.get(j).copied().unwrap_or(0.0));
            m.qy.set_lane(0, q0.get(n + j).copied().unwrap_or(0.0));
            m.vx.set_lane(0, v0.get(j).copied().unwrap_or(0.0));
            m.vy.set_lane(0, v0.get(n + j).copied().unwrap_or(0.0));
        }
    }
    let ck = ContactLanes::<V>::new(ps);
    let mut cs = StateLanes::<V> {
        code: V::splat(FREE),
        dir: zero,
        established: zero,
        ax: zero,
        ay: zero,
    };
    let mut acc = AccLanes::<V>::default();
    let mut drive = OscLanes::<V>::new(|i| Drive::new(&ps[i].drive), dt);
    let mut energy = vec![EnergyBalance::default(); V::W];
    let mut prev_power = vec![[0.0f64; 4]; V::W];
    let mut error: Vec<Option<SimError>> = vec![None; V::W];
    let mut dead = V::splat(0.0).ne(zero);
    let hist_plan = hist.plan();
    let hist_from = hist_plan.map(|(f, _)| (f / dt).round() as usize);
    let hist_every = hist_plan.map(|(_, e)| e).unwrap_or(usize::MAX);

    // Forces and accelerations at t = 0 (modal damping with v₀ itself), then pass 1 of
    // step 0: v½ = v₀ + ½ dt a₀, q₁ = q₀ + dt v½, u₁ = Σ φc q₁, v*₁ = v½ + ½ dt a₀.
    let (mut ux, mut uy, mut wx, mut wy) = (zero, zero, zero, zero);
    for (m, s) in modes.iter().zip(&st) {
        ux = ux + m.pc::<PC1>(s.qx);
        uy = uy + m.pc::<PC1>(s.qy);
        wx = wx + m.pc::<PC1>(s.vx);
        wy = wy + m.pc::<PC1>(s.vy);
    }
    let (mut fdx, mut fdy) = drive.force();
    let mut cf = V::contact(&ck, model, &mut cs, At { ux, uy, wx, wy });
    let (mut fcx, mut fcy) = (cf.fx, cf.fy);
    if ENERGY {
        for (i, e) in energy.iter_mut().enumerate() {
            e.stored_initial = stored_energy(&modes, &st, i, ck.kc.lane(i), cf.delta.lane(i));
        }
    }
    let (mut u1x, mut u1y, mut w1x, mut w1y) = (zero, zero, zero, zero);
    for (m, s) in modes.iter().zip(st.iter_mut()) {
        let ax = (m.phi_d * fdx + m.pc::<PC1>(fcx) - m.c * s.vx - m.k * s.qx) * m.inv_m;
        let ay = (m.phi_d * fdy + m.pc::<PC1>(fcy) - m.c * s.vy - m.k * s.qy) * m.inv_m;
        let (hax, hay) = (V::splat(h2) * ax, V::splat(h2) * ay);
        s.vx = s.vx + hax;
        s.vy = s.vy + hay;
        s.qx = s.qx + V::splat(dt) * s.vx;
        s.qy = s.qy + V::splat(dt) * s.vy;
        u1x = u1x + m.pc::<PC1>(s.qx);
        u1y = u1y + m.pc::<PC1>(s.qy);
        s.px = s.vx + hax;
        s.py = s.vy + hay;
        w1x = w1x + m.pc::<PC1>(s.px);
        w1y = w1y + m.pc::<PC1>(s.py);
    }
    (ux, uy, wx, wy) = (u1x, u1y, w1x, w1y);

    let (vh2, vdt) = (V::splat(h2), V::splat(dt));
    let mut alive = V::W;
    let mut pending: Option<StepStats<V>> = None;
    for step in 0..n_steps {
        let t1 = (step + 1) as f64 * dt;
        let last = step + 1 == n_steps;
        // contact at q_{k+1} with the predicted contact-point velocity v*; drive at t_{k+1}
        let was_free = cs.code.eq(V::splat(FREE));
        cf = V::contact(&ck, model, &mut cs, At { ux, uy, wx, wy });
        if let Some(p) = pending.take() {
            acc.add(p);
        }
        // (NaN fails every comparison, so `delta <= delta_max` is false for it)
        let sane = cf.delta.le(ck.delta_max) & ux.is_finite() & uy.is_finite();
        let failed = !sane & !dead;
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
        if alive < V::W {
            // a failed sample is parked at rest; its results are not used
            let park = |x: &mut V| *x = V::select(dead, zero, *x);
            for m in st.iter_mut() {
                for x in [
                    &mut m.qx, &mut m.qy, &mut m.vx, &mut m.vy, &mut m.px, &mut m.py,
                ] {
                    park(x);
                }
            }
            cs.code = V::select(dead, V::splat(FREE), cs.code);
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
                &mut wx,
                &mut wy,
            ] {
                park(x);
            }
        }
        // pass 2 of step k: a_{k+1} (modal damping with v*), v_{k+1} = v½ + ½ dt a_{k+1},
        // the contact point's velocity Σ φc v_{k+1}; pass 1 of step k+1:
        // v½ = v_{k+1} + ½ dt a_{k+1}, q_{k+2} = q_{k+1} + dt v½, u, v* = v½ + ½ dt a_{k+1}
        let (mut vfx, mut vfy) = (zero, zero);
        let (mut u1x, mut u1y, mut w1x, mut w1y) = (zero, zero, zero, zero);
        // energy: drive power Σ φd v (x, y), modal damping power Σ c |v|², and the stored
        // energy at the last step
        let (mut pwx, mut pwy) = (zero, zero);
        let mut pdamp = [0.0f64; 4];
        let mut e_fin = [0.0f64; 4];
        // K modes at a time, their operations interleaved (each mode's own operations
        // and the order of the sums over modes unchanged): K times the independent work
        // in the processor's scheduling window
        const K: usize = 2;
        let paired = if ENERGY { 0 } else { n / K * K };
        for (mm, ss) in modes[..paired]
            .chunks_exact(K)
            .zip(st[..paired].chunks_exact_mut(K))
        {
            let fx: [V; K] = std::array::from_fn(|t| mm[t].phi_d * fdx + mm[t].pc::<PC1>(fcx));
            let fy: [V; K] = std::array::from_fn(|t| mm[t].phi_d * fdy + mm[t].pc::<PC1>(fcy));
            let ax: [V; K] = std::array::from_fn(|t| {
                (fx[t] - mm[t].c * ss[t].px - mm[t].k * ss[t].qx) * mm[t].inv_m
            });
            let ay: [V; K] = std::array::from_fn(|t| {
                (fy[t] - mm[t].c * ss[t].py - mm[t].k * ss[t].qy) * mm[t].inv_m
            });
            let hx: [V; K] = std::array::from_fn(|t| vh2 * ax[t]);
            let hy: [V; K] = std::array::from_fn(|t| vh2 * ay[t]);
            let v1x: [V; K] = std::array::from_fn(|t| ss[t].vx + hx[t]);
            let v1y: [V; K] = std::array::from_fn(|t| ss[t].vy + hy[t]);
            for t in 0..K {
                vfx = vfx + mm[t].pc::<PC1>(v1x[t]);
                vfy = vfy + mm[t].pc::<PC1>(v1y[t]);
            }
            for t in 0..K {
                ss[t].vx = v1x[t] + hx[t];
                ss[t].vy = v1y[t] + hy[t];
            }
            for s in ss.iter_mut() {
                s.qx = s.qx + vdt * s.vx;
                s.qy = s.qy + vdt * s.vy;
            }
            for t in 0..K {
                u1x = u1x + mm[t].pc::<PC1>(ss[t].qx);
                u1y = u1y + mm[t].pc::<PC1>(ss[t].qy);
            }
            for t in 0..K {
                ss[t].px = ss[t].vx + hx[t];
                ss[t].py = ss[t].vy + hy[t];
            }
            for t in 0..K {
                w1x = w1x + mm[t].pc::<PC1>(ss[t].px);
                w1y = w1y + mm[t].pc::<PC1>(ss[t].py);
            }
        }
        for (j, (m, s)) in modes.iter().zip(st.iter_mut()).enumerate().skip(paired) {
            let ax = (m.phi_d * fdx + m.pc::<PC1>(fcx) - m.c * s.px - m.k * s.qx) * m.inv_m;
            let ay = (m.phi_d * fdy + m.pc::<PC1>(fcy) - m.c * s.py - m.k * s.qy) * m.inv_m;
            let (hax, hay) = (vh2 * ax, vh2 * ay);
            let v1x = s.vx + hax;
            let v1y = s.vy + hay;
            vfx = vfx + m.pc::<PC1>(v1x);
            vfy = vfy + m.pc::<PC1>(v1y);
            if ENERGY {
                pwx = pwx + m.phi_d * v1x;
                pwy = pwy + m.phi_d * v1y;
                for i in 0..V::W {
                    let (vx, vy) = (v1x.lane(i), v1y.lane(i));
                    pdamp[i] += m.c.lane(i) * (vx * vx + vy * vy);
                    if last {
                        let (qx, qy) = (s.qx.lane(i), s.qy.lane(i));
                        if j == 0 {
                            let d = cf.delta.lane(i);
                            e_fin[i] = 0.5 * ck.kc.lane(i) * d * d;
                        }
                        e_fin[i] += 0.5 * m.m.lane(i) * (vx * vx + vy * vy);
                        e_fin[i] += 0.5 * m.k.lane(i) * (qx * qx + qy * qy);
                    }
                }
            }
            s.vx = v1x + hax;
            s.vy = v1y + hay;
            s.qx = s.qx + vdt * s.vx;
            s.qy = s.qy + vdt * s.vy;
            u1x = u1x + m.pc::<PC1>(s.qx);
            u1y = u1y + m.pc::<PC1>(s.qy);
            s.px = s.vx + hax;
            s.py = s.vy + hay;
            w1x = w1x + m.pc::<PC1>(s.px);
            w1y = w1y + m.pc::<PC1>(s.py);
        }
        // the tangential and normal velocity of the contact point at t_{k+1} in the
        // contact frame of this step
        let (tx, ty) = (-cf.ny, cf.nx);
        let v_t = vfx * tx + vfy * ty;
        if step + 1 > i_avg {
            // added to the statistics after the next step's contact force: independent
            // work for the processor while that force's long dependency chain runs
            pending = Some(StepStats {
                in_contact: cf.delta.gt(zero),
                was_free,
                sticking: cs.code.eq(V::splat(STICK)),
                f_n: cf.f_n,
                v_t,
                v_n: vfx * cf.nx + vfy * cf.ny,
                rx: ux - ck.x0,
                ry: uy - ck.y0,
            });
        }
        if let Some(from) = hist_from
            && step + 1 >= from
            && (step + 1 - from) % hist_every == 0
            && !dead.lane(0)
        {
            hist.record(HistoryRow {
                t: t1,
                ux: ux.lane(0),
                uy: uy.lane(0),
                f_n: cf.f_n.lane(0),
                f_t: cf.f_t.lane(0),
                v_t: v_t.lane(0),
                state: cs.code.lane(0) as u8,
            });
        }
        if ENERGY {
            let v_n = vfx * cf.nx + vfy * cf.ny;
            for i in (0..V::W).filter(|&i| !dead.lane(i)) {
                let (vt, vn, delta) = (v_t.lane(i), v_n.lane(i), cf.delta.lane(i));
                // powers at t_{k+1}: drive input, modal damping, friction, contact damping
                let power = [
                    fdx.lane(i) * pwx.lane(i) + fdy.lane(i) * pwy.lane(i),
                    pdamp[i],
                    -cf.f_t.lane(i) * vt,
                    (cf.f_n.lane(i) - ck.kc.lane(i) * delta) * vn,
                ];
                let pp = prev_power[i];
                let e = &mut energy[i];
                e.drive_work += h2 * (pp[0] + power[0]);
                e.modal_damping += h2 * (pp[1] + power[1]);
                e.friction += h2 * (pp[2] + power[2]);
                e.contact_damping += h2 * (pp[3] + power[3]);
                prev_power[i] = power;
                if last {
                    e.stored_final = e_fin[i];
                }
            }
        }
        (ux, uy, wx, wy) = (u1x, u1y, w1x, w1y);
    }
    if let Some(p) = pending.take() {
        acc.add(p);
    }
    error
        .into_iter()
        .enumerate()
        .map(|(i, e)| match e {
            Some(e) => Err(e),
            None => Ok(Run {
                outputs: acc.lane(i).finish(ps[i]),
                energy: ENERGY.then_some(energy[i]),
            }),
        })
        .collect()
}

/// Kinetic + modal strain + contact spring energy of lane `i` (J).
fn stored_energy<V: Simd>(
    modes: &[ModeLanes<V>],
    st: &[ModeState<V>],
    i: usize,
    kc: f64,
    delta: f64,
) -> f64 {
    let mut e = 0.5 * kc * delta * delta;
    for (m, x) in modes.iter().zip(st) {
        for (q, v) in [(x.qx.lane(i), x.vx.lane(i)), (x.qy.lane(i), x.vy.lane(i))] {
            e += 0.5 * m.m.lane(i) * v * v + 0.5 * m.k.lane(i) * q * q;
        }
    }
    e
}
