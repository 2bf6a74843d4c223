//! The time-domain kernel: one sample of the tube–support impact–friction dynamics.
//!
//! # Equations (MODEL.md §2, paper eq. 3)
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
//! # Contact (MODEL.md §2)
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

use super::drive::{Drive, Oscillator};
use super::params::Params;
use super::stats::{Accumulator, Outputs};
use crate::study::schema::FrictionModel;
use serde::Serialize;

/// A sample that cannot be completed.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize)]
pub enum SimError {
    #[error("simulation diverged at t = {t:.6} s: {what}")]
    Diverged { t: f64, what: String },
}

/// One decimated history row (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HistoryRow {
    pub t: f64,
    /// Contact point displacement (m).
    pub ux: f64,
    pub uy: f64,
    /// Normal force (N).
    pub f_n: f64,
    /// Tangential force along t (N, signed).
    pub f_t: f64,
    /// Tangential velocity (m/s, signed).
    pub v_t: f64,
    /// 0 free, 1 sliding, 2 sticking.
    pub state: u8,
}

/// Where history rows go. [`NoHistory`] costs nothing.
pub trait HistorySink {
    /// Record every `every` steps from `from` seconds (None: record nothing).
    fn plan(&self) -> Option<(f64, usize)>;
    fn record(&mut self, row: HistoryRow);
}

pub struct NoHistory;
impl HistorySink for NoHistory {
    fn plan(&self) -> Option<(f64, usize)> {
        None
    }
    fn record(&mut self, _row: HistoryRow) {}
}

/// History kept in memory, preallocated so that the loop does not allocate.
pub struct VecHistory {
    pub from: f64,
    pub to: f64,
    pub every: usize,
    pub rows: Vec<HistoryRow>,
}

impl VecHistory {
    /// Record between `from` and `to` seconds, at most `max_rows` rows.
    pub fn new(p: &Params, from: f64, to: f64, max_rows: usize) -> Self {
        let span_steps = ((to - from).max(0.0) / p.time.dt).ceil() as usize + 1;
        let every = span_steps.div_ceil(max_rows.max(1)).max(1);
        VecHistory {
            from,
            to,
            every,
            rows: Vec::with_capacity(span_steps / every + 2),
        }
    }
}

impl HistorySink for VecHistory {
    fn plan(&self) -> Option<(f64, usize)> {
        Some((self.from, self.every))
    }
    fn record(&mut self, row: HistoryRow) {
        if row.t <= self.to + 1e-12 && self.rows.len() < self.rows.capacity() {
            self.rows.push(row);
        }
    }
}

/// Energy bookkeeping over the whole run (J), for the energy-balance check.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct EnergyBalance {
    pub drive_work: f64,
    pub modal_damping: f64,
    pub friction: f64,
    pub contact_damping: f64,
    pub stored_initial: f64,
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

/// Contact/friction state carried between steps.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Contact {
    Free,
    /// Sliding in direction `dir` (±1, 0 = not yet known). `established` is false after a
    /// breakaway until |v_t| ≥ v_stick (the slide is starting from rest).
    Slide {
        dir: f64,
        established: bool,
    },
    /// Sticking, anchored at contact-point position (ax, ay).
    Stick {
        ax: f64,
        ay: f64,
    },
}

/// Result of one force evaluation at the contact.
#[derive(Debug, Clone, Copy, Default)]
struct ContactForce {
    fx: f64,
    fy: f64,
    f_n: f64,
    f_t: f64,
    /// Penetration δ (m), 0 when free.
    delta: f64,
    /// Unit normal and tangent.
    nx: f64,
    ny: f64,
}

/// The support and friction constants of one sample, copied out of [`Params`] so that the
/// loop reads them from one small block.
#[derive(Debug, Clone, Copy)]
struct ContactK {
    x0: f64,
    y0: f64,
    /// Radial clearance c = g/2 (m).
    c: f64,
    kc: f64,
    cc: f64,
    model: FrictionModel,
    mu_d: f64,
    mu_s: f64,
    k_t: f64,
    c_t: f64,
    v_stick: f64,
    v_reg: f64,
}

impl ContactK {
    fn new(p: &Params) -> Self {
        ContactK {
            x0: p.contact.x0,
            y0: p.contact.y0,
            c: p.contact.clearance(),
            kc: p.contact.kc,
            cc: p.contact.cc,
            model: p.friction.model,
            mu_d: p.friction.mu_d,
            mu_s: p.friction.mu_s,
            k_t: p.friction.k_t,
            c_t: p.friction.c_t,
            v_stick: p.friction.v_stick,
            v_reg: p.friction.v_reg,
        }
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
    pub outputs: Outputs,
    pub energy: Option<EnergyBalance>,
}

/// Simulate one sample.
pub fn simulate<H: HistorySink>(p: &Params, opts: &Options, hist: &mut H) -> Result<Run, SimError> {
    let mut out = match (opts.energy, unit_phi_c(&[p])) {
        (true, _) => dispatch::<2, H, true, false>(&[p], opts, hist),
        (false, true) => dispatch::<2, H, false, true>(&[p], opts, hist),
        (false, false) => dispatch::<2, H, false, false>(&[p], opts, hist),
    };
    out.pop()
        .unwrap_or_else(|| unreachable!("one sample in, one result out"))
}

/// Samples simulated together in one call of the lane kernel by [`simulate_batch`].
pub const BATCH: usize = 4;

/// Simulate several samples (no history, no energy balance, initial rest), in groups of
/// up to [`BATCH`] that run side by side in one time loop. Each result is bit-for-bit the
/// one [`simulate`] gives for that sample alone: the samples share nothing but the loop,
/// and each sample's floating-point operations are the same, in the same order.
/// Samples of a group must have the same number of modes and the same time grid; a
/// sample that does not fit the group before it starts a new group.
pub fn simulate_batch(ps: &[&Params]) -> Vec<Result<Run, SimError>> {
    let mut out = Vec::with_capacity(ps.len());
    let mut rest = ps;
    while !rest.is_empty() {
        let first = rest[0];
        let fits = |q: &&Params| {
            q.basis.modes.len() == first.basis.modes.len()
                && q.time.dt.to_bits() == first.time.dt.to_bits()
                && q.time.steps() == first.time.steps()
        };
        let n = rest.iter().take(BATCH).take_while(|q| fits(q)).count();
        let (this, tail) = rest.split_at(n);
        let mut run = |g: &[&Params]| out.extend(group(g));
        match n {
            3 => {
                run(&this[..2]);
                run(&this[2..]);
            }
            _ => run(this),
        }
        rest = tail;
    }
    out
}

/// One group of 1, 2 or 4 samples through the lane kernel.
fn group(g: &[&Params]) -> Vec<Result<Run, SimError>> {
    let (opts, h) = (&Options::default(), &mut NoHistory);
    match (g.len(), unit_phi_c(g)) {
        (4, true) => dispatch::<8, _, false, true>(g, opts, h),
        (4, false) => dispatch::<8, _, false, false>(g, opts, h),
        (2, true) => dispatch::<4, _, false, true>(g, opts, h),
        (2, false) => dispatch::<4, _, false, false>(g, opts, h),
        (_, true) => dispatch::<2, _, false, true>(g, opts, h),
        (_, false) => dispatch::<2, _, false, false>(g, opts, h),
    }
}

/// The lane kernel. For 4 samples side by side (8 lanes) on x86-64 processors with AVX2
/// (detected at run time; the default build stays portable, SSE2) it is compiled for
/// AVX2: the same IEEE operations on each lane in 256-bit vectors, without FMA (no
/// contraction of a·b + c), so the results are bit-identical to the portable path. With
/// SSE2 alone 8 lanes spill registers; for 2 and 4 lanes the AVX2 build measured slower
/// than SSE2 (README, Speed), so they stay portable.
fn dispatch<const N: usize, H: HistorySink, const ENERGY: bool, const PC1: bool>(
    ps: &[&Params],
    opts: &Options,
    hist: &mut H,
) -> Vec<Result<Run, SimError>> {
    #[cfg(target_arch = "x86_64")]
    if N >= 8 && std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2 (checked just above)
        return unsafe { lanes_avx2::<N, H, ENERGY, PC1>(ps, opts, hist) };
    }
    lanes_portable::<N, H, ENERGY, PC1>(ps, opts, hist)
}

#[inline(never)]
fn lanes_portable<const N: usize, H: HistorySink, const ENERGY: bool, const PC1: bool>(
    ps: &[&Params],
    opts: &Options,
    hist: &mut H,
) -> Vec<Result<Run, SimError>> {
    lanes::<N, H, ENERGY, PC1>(ps, opts, hist)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
fn lanes_avx2<const N: usize, H: HistorySink, const ENERGY: bool, const PC1: bool>(
    ps: &[&Params],
    opts: &Options,
    hist: &mut H,
) -> Vec<Result<Run, SimError>> {
    lanes::<N, H, ENERGY, PC1>(ps, opts, hist)
}

/// `N` lanes: lane 2s is the x direction of sample s, lane 2s + 1 its y direction. The
/// operators act lane by lane (the compiler turns them into packed SIMD instructions);
/// no operation mixes lanes.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
struct L<const N: usize>([f64; N]);

impl<const N: usize> L<N> {
    const ZERO: Self = L([0.0; N]);
}

impl<const N: usize> std::ops::Add for L<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        L(std::array::from_fn(|i| self.0[i] + o.0[i]))
    }
}

impl<const N: usize> std::ops::Sub for L<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        L(std::array::from_fn(|i| self.0[i] - o.0[i]))
    }
}

impl<const N: usize> std::ops::Mul for L<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        L(std::array::from_fn(|i| self.0[i] * o.0[i]))
    }
}

impl<const N: usize> std::ops::Mul<L<N>> for f64 {
    type Output = L<N>;
    #[inline(always)]
    fn mul(self, o: L<N>) -> L<N> {
        L(std::array::from_fn(|i| self * o.0[i]))
    }
}

/// Per-mode constants, lane by lane, precomputed outside the loop.
#[derive(Debug, Clone, Copy)]
struct ModeLanes<const N: usize> {
    inv_m: L<N>,
    c: L<N>,
    k: L<N>,
    phi_c: L<N>,
    phi_d: L<N>,
    m: L<N>,
}

impl<const N: usize> ModeLanes<N> {
    /// φc x; with `PC1` (every φc is exactly 1, the `contact` normalisation) x itself,
    /// which is the same number (1·x = x exactly in IEEE arithmetic), one multiplication
    /// fewer.
    #[inline(always)]
    fn pc<const PC1: bool>(&self, x: L<N>) -> L<N> {
        if PC1 { x } else { self.phi_c * x }
    }
}

/// Whether every mode of every sample has φc = 1 exactly.
fn unit_phi_c(ps: &[&Params]) -> bool {
    ps.iter()
        .all(|p| p.basis.modes.iter().all(|m| m.phi_contact == 1.0))
}

/// Per-mode state: q, v, and the predicted velocity v* = v½ + ½ dt a that the next
/// acceleration's modal damping uses.
#[derive(Debug, Clone, Copy)]
struct ModeState<const N: usize> {
    q: L<N>,
    v: L<N>,
    p: L<N>,
}

/// Scalar state of one sample in the lane kernel.
struct Sample<'a> {
    p: &'a Params,
    ck: ContactK,
    /// A penetration beyond the whole diametral gap means the integration has failed.
    delta_max: f64,
    state: Contact,
    acc: Accumulator,
    drive: Oscillator,
    energy: EnergyBalance,
    prev_power: [f64; 4],
    error: Option<SimError>,
    cf: ContactForce,
    was_free: bool,
}

/// The time loop for `N / 2` samples side by side (`ps.len() == N / 2`). The modal
/// coordinates are stored structure-of-arrays: per mode, one `[x, y]` lane pair per
/// sample, so the linear part of a step is the same operation on N independent lanes;
/// lane results do not depend on N. The contact, friction, drive and statistics are
/// scalar per sample. History and `opts.initial` apply to sample 0 only (they are used
/// with N = 2).
///
/// The loop is the integrator of the module documentation with its two passes over the
/// modes fused: pass 2 of step k (a_{k+1}, v_{k+1}) and pass 1 of step k+1 (v½, q, the
/// contact point's u and v*) are done in one sweep; every quantity is computed with the
/// same operations in the same order as in two separate passes.
#[inline(always)]
fn lanes<const N: usize, H: HistorySink, const ENERGY: bool, const PC1: bool>(
    ps: &[&Params],
    opts: &Options,
    hist: &mut H,
) -> Vec<Result<Run, SimError>> {
    assert_eq!(2 * ps.len(), N, "one Params per lane pair");
    let p0 = ps[0];
    let n = p0.basis.modes.len();
    let dt = p0.time.dt;
    let h2 = 0.5 * dt;
    let (n_steps, i_avg) = p0.time.steps();

    // everything is allocated here, before the time loop
    let modes: Vec<ModeLanes<N>> = (0..n)
        .map(|j| {
            let lane = |f: &dyn Fn(&crate::rig::Mode) -> f64| {
                L(std::array::from_fn(|i| f(&ps[i / 2].basis.modes[j])))
            };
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
    let mut st: Vec<ModeState<N>> = vec![
        ModeState {
            q: L::ZERO,
            v: L::ZERO,
            p: L::ZERO,
        };
        n
    ];
    if let Some((q0, v0)) = &opts.initial {
        for (j, m) in st.iter_mut().enumerate() {
            m.q.0[0] = q0.get(j).copied().unwrap_or(0.0);
            m.q.0[1] = q0.get(n + j).copied().unwrap_or(0.0);
            m.v.0[0] = v0.get(j).copied().unwrap_or(0.0);
            m.v.0[1] = v0.get(n + j).copied().unwrap_or(0.0);
        }
    }
    let mut smp: Vec<Sample> = ps
        .iter()
        .map(|&p| Sample {
            p,
            ck: ContactK::new(p),
            delta_max: p.contact.gap.max(1e-6),
            state: Contact::Free,
            acc: Accumulator::new(p),
            drive: Drive::new(&p.drive).oscillator(dt),
            energy: EnergyBalance::default(),
            prev_power: [0.0; 4],
            error: None,
            cf: ContactForce::default(),
            was_free: false,
        })
        .collect();
    let hist_plan = hist.plan();
    let hist_from = hist_plan.map(|(f, _)| (f / dt).round() as usize);
    let hist_every = hist_plan.map(|(_, e)| e).unwrap_or(usize::MAX);

    // Forces and accelerations at t = 0 (modal damping with v₀ itself), then pass 1 of
    // step 0: v½ = v₀ + ½ dt a₀, q₁ = q₀ + dt v½, u₁ = Σ φc q₁, v*₁ = v½ + ½ dt a₀.
    let mut fd = L::<N>::ZERO;
    let mut fc = L::<N>::ZERO;
    let (mut u, mut w) = (L::<N>::ZERO, L::<N>::ZERO);
    for (m, s) in modes.iter().zip(&st) {
        u = u + m.pc::<PC1>(s.q);
        w = w + m.pc::<PC1>(s.v);
    }
    for (s, sm) in smp.iter_mut().enumerate() {
        let (fdx, fdy) = sm.drive.force();
        (fd.0[2 * s], fd.0[2 * s + 1]) = (fdx, fdy);
        let mut cf0 = ContactForce::default();
        let (us, ws) = ([u.0[2 * s], u.0[2 * s + 1]], [w.0[2 * s], w.0[2 * s + 1]]);
        contact_force(&sm.ck, &mut sm.state, us, ws, &mut cf0);
        (fc.0[2 * s], fc.0[2 * s + 1]) = (cf0.fx, cf0.fy);
        if ENERGY {
            sm.energy.stored_initial = stored_energy(&modes, &st, s, sm.ck.kc, cf0.delta);
        }
    }
    let (mut u1, mut w1) = (L::<N>::ZERO, L::<N>::ZERO);
    for (m, s) in modes.iter().zip(st.iter_mut()) {
        let a = (m.phi_d * fd + m.pc::<PC1>(fc) - m.c * s.v - m.k * s.q) * m.inv_m;
        let ha = h2 * a;
        s.v = s.v + ha;
        s.q = s.q + dt * s.v;
        u1 = u1 + m.pc::<PC1>(s.q);
        s.p = s.v + ha;
        w1 = w1 + m.pc::<PC1>(s.p);
    }
    let (mut u, mut w) = (u1, w1);

    let mut alive = N / 2;
    for step in 0..n_steps {
        let t1 = (step + 1) as f64 * dt;
        let last = step + 1 == n_steps;
        // contact at q_{k+1} with the predicted contact-point velocity v*; drive at t_{k+1}
        for (s, sm) in smp.iter_mut().enumerate() {
            sm.was_free = matches!(sm.state, Contact::Free);
            let us = [u.0[2 * s], u.0[2 * s + 1]];
            let ws = [w.0[2 * s], w.0[2 * s + 1]];
            contact_force(&sm.ck, &mut sm.state, us, ws, &mut sm.cf);
            let c = &sm.cf;
            // (NaN fails every comparison, so `delta <= delta_max` is false for it)
            let sane = c.delta <= sm.delta_max && us[0].is_finite() && us[1].is_finite();
            if !sane && sm.error.is_none() {
                sm.error = Some(SimError::Diverged {
                    t: t1,
                    what: format!(
                        "penetration {:.3e} m exceeds the diametral gap {:.3e} m (or is not finite); \
                         the time step is probably too large for this contact stiffness",
                        c.delta, sm.p.contact.gap
                    ),
                });
                alive -= 1;
            }
            (fc.0[2 * s], fc.0[2 * s + 1]) = (c.fx, c.fy);
            sm.drive.advance();
            let (fdx, fdy) = sm.drive.force();
            (fd.0[2 * s], fd.0[2 * s + 1]) = (fdx, fdy);
        }
        if alive < N / 2 {
            if alive == 0 {
                break;
            }
            // a failed sample is parked at rest; its results are not used
            for (s, sm) in smp.iter_mut().enumerate() {
                if sm.error.is_some() {
                    for m in st.iter_mut() {
                        for x in [&mut m.q, &mut m.v, &mut m.p] {
                            x.0[2 * s] = 0.0;
                            x.0[2 * s + 1] = 0.0;
                        }
                    }
                    sm.state = Contact::Free;
                    sm.cf = ContactForce::default();
                    for x in [&mut fc, &mut u, &mut w] {
                        x.0[2 * s] = 0.0;
                        x.0[2 * s + 1] = 0.0;
                    }
                }
            }
        }
        // pass 2 of step k: a_{k+1} (modal damping with v*), v_{k+1} = v½ + ½ dt a_{k+1},
        // the contact point's velocity Σ φc v_{k+1}; pass 1 of step k+1:
        // v½ = v_{k+1} + ½ dt a_{k+1}, q_{k+2} = q_{k+1} + dt v½, u, v* = v½ + ½ dt a_{k+1}
        let (mut vf, mut u1, mut w1) = (L::<N>::ZERO, L::<N>::ZERO, L::<N>::ZERO);
        // energy: drive power Σ φd v (x, y lanes), modal damping power Σ c |v|², and the
        // stored energy at the last step
        let mut pw = L::<N>::ZERO;
        let mut pdamp = [0.0f64; N];
        let mut e_fin = [0.0f64; N];
        for (j, (m, s)) in modes.iter().zip(st.iter_mut()).enumerate() {
            let a = (m.phi_d * fd + m.pc::<PC1>(fc) - m.c * s.p - m.k * s.q) * m.inv_m;
            let ha = h2 * a;
            let v1 = s.v + ha;
            vf = vf + m.pc::<PC1>(v1);
            if ENERGY {
                pw = pw + m.phi_d * v1;
                for i in 0..N / 2 {
                    let (vx, vy) = (v1.0[2 * i], v1.0[2 * i + 1]);
                    pdamp[i] += m.c.0[2 * i] * (vx * vx + vy * vy);
                    if last {
                        let (qx, qy) = (s.q.0[2 * i], s.q.0[2 * i + 1]);
                        if j == 0 {
                            let c = &smp[i].cf;
                            e_fin[i] = 0.5 * smp[i].ck.kc * c.delta * c.delta;
                        }
                        e_fin[i] += 0.5 * m.m.0[2 * i] * (vx * vx + vy * vy);
                        e_fin[i] += 0.5 * m.k.0[2 * i] * (qx * qx + qy * qy);
                    }
                }
            }
            s.v = v1 + ha;
            s.q = s.q + dt * s.v;
            u1 = u1 + m.pc::<PC1>(s.q);
            s.p = s.v + ha;
            w1 = w1 + m.pc::<PC1>(s.p);
        }
        for (s, sm) in smp.iter_mut().enumerate() {
            if sm.error.is_some() {
                continue;
            }
            let c = &sm.cf;
            let (ux, uy) = (u.0[2 * s], u.0[2 * s + 1]);
            let (vfx, vfy) = (vf.0[2 * s], vf.0[2 * s + 1]);
            let in_contact = c.delta > 0.0;
            let (tx, ty) = (-c.ny, c.nx);
            let v_t = vfx * tx + vfy * ty;
            let v_n = vfx * c.nx + vfy * c.ny;
            if step + 1 > i_avg {
                let sticking = matches!(sm.state, Contact::Stick { .. });
                sm.acc
                    .add(in_contact, sm.was_free, sticking, c.f_n, v_t, v_n);
                sm.acc.orbit(ux - sm.ck.x0, uy - sm.ck.y0);
            }
            if s == 0
                && let Some(from) = hist_from
                && step + 1 >= from
                && (step + 1 - from) % hist_every == 0
            {
                hist.record(HistoryRow {
                    t: t1,
                    ux,
                    uy,
                    f_n: c.f_n,
                    f_t: c.f_t,
                    v_t,
                    state: match sm.state {
                        Contact::Free => 0,
                        Contact::Slide { .. } => 1,
                        Contact::Stick { .. } => 2,
                    },
                });
            }
            if ENERGY {
                // powers at t_{k+1}: drive input, modal damping, friction, contact damping
                let power = [
                    fd.0[2 * s] * pw.0[2 * s] + fd.0[2 * s + 1] * pw.0[2 * s + 1],
                    pdamp[s],
                    -c.f_t * v_t,
                    (c.f_n - sm.ck.kc * c.delta) * v_n,
                ];
                let pp = sm.prev_power;
                let e = &mut sm.energy;
                e.drive_work += h2 * (pp[0] + power[0]);
                e.modal_damping += h2 * (pp[1] + power[1]);
                e.friction += h2 * (pp[2] + power[2]);
                e.contact_damping += h2 * (pp[3] + power[3]);
                sm.prev_power = power;
                if last {
                    e.stored_final = e_fin[s];
                }
            }
        }
        u = u1;
        w = w1;
    }
    smp.into_iter()
        .map(|sm| match sm.error {
            Some(e) => Err(e),
            None => Ok(Run {
                outputs: sm.acc.finish(sm.p),
                energy: ENERGY.then_some(sm.energy),
            }),
        })
        .collect()
}

/// Kinetic + modal strain + contact spring energy of sample `s` (J).
fn stored_energy<const N: usize>(
    modes: &[ModeLanes<N>],
    st: &[ModeState<N>],
    s: usize,
    kc: f64,
    delta: f64,
) -> f64 {
    let mut e = 0.5 * kc * delta * delta;
    for (m, x) in modes.iter().zip(st) {
        for i in [2 * s, 2 * s + 1] {
            e += 0.5 * m.m.0[i] * x.v.0[i] * x.v.0[i] + 0.5 * m.k.0[i] * x.q.0[i] * x.q.0[i];
        }
    }
    e
}

/// Contact and friction force at contact-point position `u` and velocity `w`; updates
/// the stick/slip state.
#[inline(always)]
fn contact_force(
    k: &ContactK,
    state: &mut Contact,
    u: [f64; 2],
    w: [f64; 2],
    out: &mut ContactForce,
) {
    let rx = u[0] - k.x0;
    let ry = u[1] - k.y0;
    let rho = (rx * rx + ry * ry).sqrt();
    let touching = rho > k.c;
    if !touching {
        *state = Contact::Free;
        out.fx = 0.0;
        out.fy = 0.0;
        out.f_n = 0.0;
        out.f_t = 0.0;
        out.delta = if rho.is_finite() { 0.0 } else { f64::NAN };
        out.nx = 0.0;
        out.ny = 0.0;
        return;
    }
    let delta = rho - k.c;
    let (nx, ny) = (rx / rho, ry / rho);
    let (tx, ty) = (-ny, nx);
    let d_dot = w[0] * nx + w[1] * ny;
    let v_t = w[0] * tx + w[1] * ty;
    let f_n = (k.kc * delta + k.cc * d_dot).max(0.0);
    let f_t = match k.model {
        FrictionModel::Regularized => {
            // no stick state; the contact is marked sliding so impacts are counted once
            *state = Contact::Slide {
                dir: sign(v_t),
                established: true,
            };
            -k.mu_d * f_n * v_t / v_t.abs().max(k.v_reg)
        }
        FrictionModel::StickSlip => {
            if matches!(*state, Contact::Free) {
                // every new impact starts sliding — unless it arrives with |v_t| below the
                // stick threshold, when it adheres at once (as Code_Aster's CHOC: sliding
                // needs |v_t| above the threshold); a full μ F_n against a near-zero v_t
                // would kick the tube backwards for one step
                *state = Contact::Slide {
                    dir: sign(v_t),
                    established: true,
                };
            }
            if let Contact::Slide { dir, established } = *state {
                let dir = if dir == 0.0 { sign(v_t) } else { dir };
                if v_t * dir < 0.0 || (established && v_t.abs() < k.v_stick) {
                    *state = Contact::Stick { ax: u[0], ay: u[1] };
                } else {
                    *state = Contact::Slide {
                        dir,
                        established: established || v_t.abs() >= k.v_stick,
                    };
                }
            }
            match *state {
                Contact::Stick { ax, ay } => {
                    let s = (u[0] - ax) * tx + (u[1] - ay) * ty;
                    let ft = -k.k_t * s - k.c_t * v_t;
                    if ft.abs() > k.mu_s * f_n {
                        // breakaway: slide in the direction the load pushes
                        let dir = -sign(ft);
                        *state = Contact::Slide {
                            dir,
                            established: false,
                        };
                        -k.mu_d * f_n * dir
                    } else {
                        ft
                    }
                }
                Contact::Slide { dir, .. } => -k.mu_d * f_n * dir,
                Contact::Free => 0.0,
            }
        }
    };
    out.fx = -f_n * nx + f_t * tx;
    out.fy = -f_n * ny + f_t * ty;
    out.f_n = f_n;
    out.f_t = f_t;
    out.delta = delta;
    out.nx = nx;
    out.ny = ny;
}

#[inline]
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(case: &str, mu: f64, t_end: f64) -> Params {
        let s = crate::study::load_str(crate::study::DELAUNE2000, "paper").unwrap();
        let mut p = s.case(case, &[]).unwrap().nominal_params();
        p.friction.mu_d = mu;
        p.friction.mu_s = mu;
        p.time.t_end = t_end;
        p.time.t_avg = 0.5 * t_end;
        p
    }

    /// Samples side by side give, bit for bit, what each gives alone, whatever the group
    /// size; a sample that fails in a group fails as it does alone and leaves the others
    /// unchanged; a sample with another basis (here φc ≠ 1) or time grid starts a group.
    #[test]
    fn batch_is_bit_identical_to_single_samples() {
        let mut ps: Vec<Params> = (0..7)
            .map(|i| {
                paper(
                    if i % 2 == 0 { "case1" } else { "case2" },
                    0.16 + 0.02 * i as f64,
                    1.0,
                )
            })
            .collect();
        // a sample that diverges: a contact stiffness far beyond the stability limit
        ps[2].contact.kc = 1e12;
        // another normalisation of the basis (same physics, φc = 2)
        for m in &mut ps[5].basis.modes {
            m.phi_contact *= 2.0;
            m.phi_drive *= 2.0;
            m.m_kg *= 4.0;
            m.k_n_per_m *= 4.0;
        }
        let mut other_grid = paper("case1", 0.2, 1.0);
        other_grid.time.dt = 2e-5;
        ps.push(other_grid);
        let single: Vec<Result<Run, SimError>> = ps
            .iter()
            .map(|p| simulate(p, &Options::default(), &mut NoHistory))
            .collect();
        assert!(single[2].is_err(), "{:?}", single[2]);
        assert!(single.iter().enumerate().all(|(i, r)| i == 2 || r.is_ok()));
        for take in [1, 2, 3, 4, ps.len()] {
            let refs: Vec<&Params> = ps.iter().take(take).collect();
            let batch = simulate_batch(&refs);
            assert_eq!(batch.len(), take);
            for (i, (b, s)) in batch.iter().zip(&single).enumerate() {
                assert_eq!(b, s, "sample {i} in groups of up to {take}");
            }
        }
    }
}
