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

use super::drive::Drive;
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

/// Per-mode constants, precomputed outside the loop.
#[derive(Debug, Clone, Copy)]
struct ModeK {
    inv_m: f64,
    c: f64,
    k: f64,
    phi_c: f64,
    phi_d: f64,
    m: f64,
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
    let modes: Vec<ModeK> = p
        .basis
        .modes
        .iter()
        .map(|m| ModeK {
            inv_m: 1.0 / m.m_kg,
            c: m.damping(),
            k: m.k_n_per_m,
            phi_c: m.phi_contact,
            phi_d: m.phi_drive,
            m: m.m_kg,
        })
        .collect();
    let n = modes.len();
    // state: [x modes | y modes]; everything is allocated here, before the time loop
    let mut q = vec![0.0f64; 2 * n];
    let mut v = vec![0.0f64; 2 * n];
    let mut a = vec![0.0f64; 2 * n];
    if let Some((q0, v0)) = &opts.initial {
        for (dst, src) in q.iter_mut().zip(q0) {
            *dst = *src;
        }
        for (dst, src) in v.iter_mut().zip(v0) {
            *dst = *src;
        }
    }

    let dt = p.time.dt;
    let h2 = 0.5 * dt;
    let (n_steps, i_avg) = p.time.steps();
    let mut drive = Drive::new(&p.drive).oscillator(dt);
    let c = p.contact.clearance();
    // a penetration beyond the whole diametral gap means the integration has failed
    let delta_max = p.contact.gap.max(1e-6);
    let mut state = Contact::Free;
    let mut acc = Accumulator::new(p);
    let hist_plan = hist.plan();
    let hist_from = hist_plan.map(|(f, _)| (f / dt).round() as usize);
    let hist_every = hist_plan.map(|(_, e)| e).unwrap_or(usize::MAX);

    let mut energy = EnergyBalance::default();
    let mut prev_power = [0.0f64; 4];

    // Forces at t = 0.
    let (fdx, fdy) = drive.force();
    let (mut u0x, mut u0y, mut w0x, mut w0y) = (0.0, 0.0, 0.0, 0.0);
    for (j, m) in modes.iter().enumerate() {
        u0x += m.phi_c * q[j];
        u0y += m.phi_c * q[n + j];
        w0x += m.phi_c * v[j];
        w0y += m.phi_c * v[n + j];
    }
    let cf0 = contact_force(p, c, &mut state, [u0x, u0y], [w0x, w0y]);
    accel(&modes, &q, &v, fdx, fdy, cf0.fx, cf0.fy, &mut a);
    if opts.energy {
        energy.stored_initial = stored_energy(&modes, &q, &v, p.contact.kc, cf0.delta);
    }

    let (qx, qy) = q.split_at_mut(n);
    let (vx, vy) = v.split_at_mut(n);
    let (ax, ay) = a.split_at_mut(n);
    for step in 0..n_steps {
        let t1 = (step + 1) as f64 * dt;
        // v½, q_{k+1}; contact point displacement and predicted velocity v* = v½ + ½ dt a_k
        let (mut ux, mut uy, mut wx, mut wy) = (0.0, 0.0, 0.0, 0.0);
        for j in 0..n {
            let pc = modes[j].phi_c;
            vx[j] += h2 * ax[j];
            vy[j] += h2 * ay[j];
            qx[j] += dt * vx[j];
            qy[j] += dt * vy[j];
            ux += pc * qx[j];
            uy += pc * qy[j];
            wx += pc * (vx[j] + h2 * ax[j]);
            wy += pc * (vy[j] + h2 * ay[j]);
        }
        let was_free = matches!(state, Contact::Free);
        let cf = contact_force(p, c, &mut state, [ux, uy], [wx, wy]);
        // (NaN fails every comparison, so `delta <= delta_max` is false for it)
        let sane = cf.delta <= delta_max && ux.is_finite() && uy.is_finite();
        if !sane {
            return Err(SimError::Diverged {
                t: t1,
                what: format!(
                    "penetration {:.3e} m exceeds the diametral gap {:.3e} m (or is not finite); \
                     the time step is probably too large for this contact stiffness",
                    cf.delta, p.contact.gap
                ),
            });
        }
        drive.advance();
        let (fdx, fdy) = drive.force();
        // a_{k+1} (damping with the predicted velocity), then v_{k+1}
        let (mut vfx, mut vfy) = (0.0, 0.0);
        for j in 0..n {
            let m = &modes[j];
            let px = vx[j] + h2 * ax[j];
            let py = vy[j] + h2 * ay[j];
            ax[j] = (m.phi_d * fdx + m.phi_c * cf.fx - m.c * px - m.k * qx[j]) * m.inv_m;
            ay[j] = (m.phi_d * fdy + m.phi_c * cf.fy - m.c * py - m.k * qy[j]) * m.inv_m;
            vx[j] += h2 * ax[j];
            vy[j] += h2 * ay[j];
            vfx += m.phi_c * vx[j];
            vfy += m.phi_c * vy[j];
        }
        let in_contact = cf.delta > 0.0;
        let (tx, ty) = (-cf.ny, cf.nx);
        let v_t = vfx * tx + vfy * ty;
        let v_n = vfx * cf.nx + vfy * cf.ny;

        if step + 1 > i_avg {
            let sticking = matches!(state, Contact::Stick { .. });
            acc.add(in_contact, was_free, sticking, cf.f_n, v_t, v_n);
            acc.orbit(ux - p.contact.x0, uy - p.contact.y0);
        }
        if let Some(from) = hist_from
            && step + 1 >= from
            && (step + 1 - from) % hist_every == 0
        {
            hist.record(HistoryRow {
                t: t1,
                ux,
                uy,
                f_n: cf.f_n,
                f_t: cf.f_t,
                v_t,
                state: match state {
                    Contact::Free => 0,
                    Contact::Slide { .. } => 1,
                    Contact::Stick { .. } => 2,
                },
            });
        }
        if opts.energy {
            // powers at t_{k+1}: drive input, modal damping, friction, contact damping
            let (mut dx, mut dy, mut pd) = (0.0, 0.0, 0.0);
            for j in 0..n {
                let m = &modes[j];
                dx += m.phi_d * vx[j];
                dy += m.phi_d * vy[j];
                pd += m.c * (vx[j] * vx[j] + vy[j] * vy[j]);
            }
            let power = [
                fdx * dx + fdy * dy,
                pd,
                -cf.f_t * v_t,
                (cf.f_n - p.contact.kc * cf.delta) * v_n,
            ];
            energy.drive_work += h2 * (prev_power[0] + power[0]);
            energy.modal_damping += h2 * (prev_power[1] + power[1]);
            energy.friction += h2 * (prev_power[2] + power[2]);
            energy.contact_damping += h2 * (prev_power[3] + power[3]);
            prev_power = power;
            if step + 1 == n_steps {
                let mut e = 0.5 * p.contact.kc * cf.delta * cf.delta;
                for j in 0..n {
                    let m = &modes[j];
                    e += 0.5 * m.m * (vx[j] * vx[j] + vy[j] * vy[j]);
                    e += 0.5 * m.k * (qx[j] * qx[j] + qy[j] * qy[j]);
                }
                energy.stored_final = e;
            }
        }
    }
    Ok(Run {
        outputs: acc.finish(p),
        energy: opts.energy.then_some(energy),
    })
}

/// Accelerations from scratch (used once, at t = 0).
#[allow(clippy::too_many_arguments)]
fn accel(
    modes: &[ModeK],
    q: &[f64],
    v: &[f64],
    fdx: f64,
    fdy: f64,
    fcx: f64,
    fcy: f64,
    a: &mut [f64],
) {
    let n = modes.len();
    for (j, m) in modes.iter().enumerate() {
        a[j] = (m.phi_d * fdx + m.phi_c * fcx - m.c * v[j] - m.k * q[j]) * m.inv_m;
        a[n + j] = (m.phi_d * fdy + m.phi_c * fcy - m.c * v[n + j] - m.k * q[n + j]) * m.inv_m;
    }
}

/// Kinetic + modal strain + contact spring energy (J).
fn stored_energy(modes: &[ModeK], q: &[f64], v: &[f64], kc: f64, delta: f64) -> f64 {
    let n = modes.len();
    let mut e = 0.5 * kc * delta * delta;
    for (j, m) in modes.iter().enumerate() {
        for i in [j, n + j] {
            e += 0.5 * m.m * v[i] * v[i] + 0.5 * m.k * q[i] * q[i];
        }
    }
    e
}

/// Contact and friction force at contact-point position `u` and velocity `w`; updates
/// the stick/slip state.
#[inline]
fn contact_force(
    p: &Params,
    c: f64,
    state: &mut Contact,
    u: [f64; 2],
    w: [f64; 2],
) -> ContactForce {
    let rx = u[0] - p.contact.x0;
    let ry = u[1] - p.contact.y0;
    let rho = (rx * rx + ry * ry).sqrt();
    let touching = rho > c;
    if !touching {
        *state = Contact::Free;
        return ContactForce {
            delta: if rho.is_finite() { 0.0 } else { f64::NAN },
            ..Default::default()
        };
    }
    let delta = rho - c;
    let (nx, ny) = (rx / rho, ry / rho);
    let (tx, ty) = (-ny, nx);
    let d_dot = w[0] * nx + w[1] * ny;
    let v_t = w[0] * tx + w[1] * ty;
    let f_n = (p.contact.kc * delta + p.contact.cc * d_dot).max(0.0);
    let fr = &p.friction;
    let f_t = match fr.model {
        FrictionModel::Regularized => {
            // no stick state; the contact is marked sliding so impacts are counted once
            *state = Contact::Slide {
                dir: sign(v_t),
                established: true,
            };
            -fr.mu_d * f_n * v_t / v_t.abs().max(fr.v_reg)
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
                if v_t * dir < 0.0 || (established && v_t.abs() < fr.v_stick) {
                    *state = Contact::Stick { ax: u[0], ay: u[1] };
                } else {
                    *state = Contact::Slide {
                        dir,
                        established: established || v_t.abs() >= fr.v_stick,
                    };
                }
            }
            match *state {
                Contact::Stick { ax, ay } => {
                    let s = (u[0] - ax) * tx + (u[1] - ay) * ty;
                    let ft = -fr.k_t * s - fr.c_t * v_t;
                    if ft.abs() > fr.mu_s * f_n {
                        // breakaway: slide in the direction the load pushes
                        let dir = -sign(ft);
                        *state = Contact::Slide {
                            dir,
                            established: false,
                        };
                        -fr.mu_d * f_n * dir
                    } else {
                        ft
                    }
                }
                Contact::Slide { dir, .. } => -fr.mu_d * f_n * dir,
                Contact::Free => 0.0,
            }
        }
    };
    ContactForce {
        fx: -f_n * nx + f_t * tx,
        fy: -f_n * ny + f_t * ty,
        f_n,
        f_t,
        delta,
        nx,
        ny,
    }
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
