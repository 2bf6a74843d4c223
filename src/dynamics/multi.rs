//! The time loop for any rig: up to [`MAX_SUPPORTS`] supports along the tube, each a ring,
//! two flat bars or a broached hole of N lands (docs/MODEL.md §2.3; the kernel's module
//! documentation for the integrator, the contact and the friction laws, which are the
//! same here).
//!
//! # Equations
//! For each mode n and direction d ∈ {x, y}, with supports s = 1…S at shape values φ_s,n:
//! `m_n q̈ + a_n q̇ + k_n q = φd_n F_drive,d(t) + Σ_s φ_s,n F_s,d(t)`; support s sees the
//! tube's centre line at u_s = Σ_n φ_s,n q_n. The step is the kernel's (exact modal flow
//! between kicks of the modal forces); the half kick's share of support s's velocity is
//! Σ_r g_sr F_r + g_sd F_drive with g_sr = ½ Σ_n φ_s,n 2β_n φ_r,n.
//!
//! # Faces
//! A ring is one contact law ([`super::contact::ContactLaw`], the one-support kernel's).
//! Flat bars and lands are N flat faces of fixed outward normals n_k at distance c = g/2
//! from the support centre ([`super::contact::face_lanes`]); each face has its own
//! normal force, friction force along its tangent and stick state (one anchor per face);
//! the support's force on the tube is the sum over its faces. Its statistics: in contact
//! when any face is; W̄ = (1/T) ∫ Σ_k F_n,k |v_t,k| dt; the normal force Σ_k F_n,k;
//! sticking when every touched face sticks; the sliding and impact speeds those of the
//! face with the largest normal force.
//!
//! Each lane gives, bit for bit, what the one-lane (scalar) form of this loop gives for
//! that sample alone; with one ring support it is the one-support kernel's loop
//! ([`super::kernel::lanes`]) operation for operation (a test holds them to the same bits).

// (the loops over supports index several arrays at once, and stop at the supports in use)
#![allow(clippy::needless_range_loop)]

use super::contact::{At, ContactLaw};
use super::drive::{Drive, OscLanes, Overtones};
use super::history::{HistoryRow, HistorySink};
use super::kernel::{
    EnergyBalance, ModeState, Options, Run, SimError, divergence_cause, initial_state,
};
use super::measured_force::ReplayLanes;
use super::params::{FrictionModel, Params, Shape};
use super::propagator::{flow, half_kick};
use super::random_force::RandomLanes;
use super::simd::{Mask, Simd};
use super::stats::SupportOutputs;
use super::support::{SupportLanes, support_lanes};

/// Supports one sample can have.
pub const MAX_SUPPORTS: usize = 4;
const _: () = assert!(super::history::OTHER_SUPPORTS == MAX_SUPPORTS - 1);

/// Per-mode constants (the one-support kernel's `ModeLanes`), with the kick coefficient
/// 2β φ_s and the shape φ_s at each support s.
#[derive(Debug, Clone, Copy)]
struct ModeM<V: Simd, const NS: usize> {
    a11: V,
    a12: V,
    a21: V,
    a22: V,
    kick_d: V,
    phi_d: V,
    m: V,
    k: V,
    c: V,
    kick: [V; NS],
    phi: [V; NS],
}

/// Position Σ φ_s q and Σ φ_s v⁻ at each support, x and y.
#[derive(Debug, Clone, Copy)]
struct SumsM<V: Simd, const NS: usize> {
    ux: [V; NS],
    uy: [V; NS],
    sx: [V; NS],
    sy: [V; NS],
}

/// The per-mode constants of the samples `ps`, time step `dt`.
fn mode_lanes<V: Simd, const NS: usize>(ps: &[&Params], dt: f64) -> Vec<ModeM<V, NS>> {
    let ns = 1 + ps[0].others.len();
    (0..ps[0].basis.modes.len())
        .map(|j| {
            let lane = |f: &dyn Fn(&Params, &crate::rig::Mode) -> f64| {
                V::from_fn(|i| f(ps[i], &ps[i].basis.modes[j]))
            };
            let fl = |m: &crate::rig::Mode| flow(m.m_kg, m.damping(), m.k_n_per_m, dt);
            let beta = |m: &crate::rig::Mode| half_kick(m.m_kg, m.damping(), m.k_n_per_m, dt);
            // φ of support s (0: the wear specimen, the modes' phi_contact)
            let phi = move |p: &Params, m: &crate::rig::Mode, s: usize| {
                if s == 0 {
                    m.phi_contact
                } else {
                    p.others[s - 1].phi[j]
                }
            };
            let mut kick = [V::splat(0.0); NS];
            let mut phis = [V::splat(0.0); NS];
            for s in 0..ns {
                kick[s] = lane(&|p, m| 2.0 * beta(m) * phi(p, m, s));
                phis[s] = lane(&|p, m| phi(p, m, s));
            }
            ModeM {
                a11: lane(&|_, m| fl(m).a11),
                a12: lane(&|_, m| fl(m).a12),
                a21: lane(&|_, m| fl(m).a21),
                a22: lane(&|_, m| fl(m).a22),
                kick_d: lane(&|_, m| 2.0 * beta(m) * m.phi_drive),
                phi_d: lane(&|_, m| m.phi_drive),
                m: lane(&|_, m| m.m_kg),
                k: lane(&|_, m| m.k_n_per_m),
                c: lane(&|_, m| m.damping()),
                kick,
                phi: phis,
            }
        })
        .collect()
}

/// One step of every mode in one direction (y with `Y`) for `NS` supports: the kick of
/// the drive force `fd` and the supports' forces `fc`, the exact flow, and each support's
/// sums (the one-support kernel's `pass_dir`, the kick's support terms in support order):
/// ```text
///   v⁺ = 2βφ_S F_S + (… + (2βφ_1 F_1 + (2βφd F_drive + v⁻)))
///   q  ← a12 v⁺ + (a11 q),   v⁻ ← a22 v⁺ + (a21 q)
///   u_s ← φ_s q + u_s,       s_s ← φ_s v⁻ + s_s
/// ```
#[inline(always)]
fn pass_dir<V: Simd, const Y: bool, const NS: usize>(
    modes: &[ModeM<V, NS>],
    st: &mut [ModeState<V>],
    fd: V,
    fc: &[V; NS],
) -> ([V; NS], [V; NS]) {
    let zero = V::splat(0.0);
    let (mut u, mut sum) = ([zero; NS], [zero; NS]);
    let n = modes.len().min(st.len());
    for j in 0..n {
        let (m, s) = (&modes[j], &mut st[j]);
        let (q, r) = if Y {
            (&mut s.qy, &mut s.ry)
        } else {
            (&mut s.qx, &mut s.rx)
        };
        let mut v = m.kick_d.mul_add(fd, *r);
        for k in 0..NS {
            v = m.kick[k].mul_add(fc[k], v);
        }
        let q1 = m.a12.mul_add(v, m.a11 * *q);
        *r = m.a22.mul_add(v, m.a21 * *q);
        *q = q1;
        for k in 0..NS {
            u[k] = m.phi[k].mul_add(q1, u[k]);
            sum[k] = m.phi[k].mul_add(*r, sum[k]);
        }
    }
    (u, sum)
}

/// [`pass_dir`] in x then y.
#[inline(always)]
fn pass<V: Simd, const NS: usize>(
    modes: &[ModeM<V, NS>],
    st: &mut [ModeState<V>],
    (fdx, fdy): (V, V),
    (fcx, fcy): (&[V; NS], &[V; NS]),
) -> SumsM<V, NS> {
    let (ux, sx) = pass_dir::<V, false, NS>(modes, st, fdx, fcx);
    let (uy, sy) = pass_dir::<V, true, NS>(modes, st, fdy, fcy);
    SumsM { ux, uy, sx, sy }
}

/// Support s's velocity from its Σ φ_s v⁻ (`sum`), the drive force and every support's
/// force: sum + g_sd F_drive + Σ_r g_sr F_r (fused, in support order).
#[inline(always)]
fn velocity<V: Simd, const NS: usize>(
    ns: usize,
    g: &[V; NS],
    gd: V,
    sum: V,
    fd: V,
    fc: &[V; NS],
) -> V {
    let mut w = gd.mul_add(fd, sum);
    for r in 0..ns {
        w = g[r].mul_add(fc[r], w);
    }
    w
}

/// The time loop for `V::W` samples side by side with the supports of `ps[0]` (every
/// sample: the same number of supports, shapes and face counts, friction laws); as the
/// one-support kernel's [`super::kernel::lanes`] otherwise (options, history, energy).
#[inline(always)]
pub(super) fn lanes<V: ContactLaw, H: HistorySink, const ENERGY: bool>(
    ps: &[&Params],
    opts: &Options,
    hist: &mut H,
) -> Vec<Result<Run, SimError>> {
    match 1 + ps[0].others.len() {
        1 => lanes_ns::<V, H, ENERGY, 1>(ps, opts, hist),
        2 => lanes_ns::<V, H, ENERGY, 2>(ps, opts, hist),
        3 => lanes_ns::<V, H, ENERGY, 3>(ps, opts, hist),
        4 => lanes_ns::<V, H, ENERGY, 4>(ps, opts, hist),
        n => panic!("{n} supports: at most {MAX_SUPPORTS}"),
    }
}

/// [`lanes`] for `NS` supports (the arrays of the loop sized to them).
#[inline(always)]
fn lanes_ns<V: ContactLaw, H: HistorySink, const ENERGY: bool, const NS: usize>(
    ps: &[&Params],
    opts: &Options,
    hist: &mut H,
) -> Vec<Result<Run, SimError>> {
    assert_eq!(ps.len(), V::W, "one Params per lane");
    assert!(V::W <= 16, "at most 16 lanes");
    let p0 = ps[0];
    assert_eq!(1 + p0.others.len(), NS, "one group's supports");
    let ns = NS;
    let n = p0.basis.modes.len();
    let dt = p0.time.dt;
    let (n_steps, i_avg) = p0.time.steps();
    let zero = V::splat(0.0);

    // everything is allocated here, before the time loop
    let modes: Vec<ModeM<V, NS>> = mode_lanes(ps, dt);
    let mut sup: Vec<SupportLanes<V>> = (0..ns)
        .map(|s| {
            if s == 0 {
                support_lanes(ps, |p| (&p.contact, &p.friction), opts.faces_each)
            } else {
                support_lanes(
                    ps,
                    |p| (&p.others[s - 1].contact, &p.others[s - 1].friction),
                    opts.faces_each,
                )
            }
        })
        .collect();
    let (g, gd) = kick_shares(&modes, ns);
    let mut st = initial_state::<V>(n, opts);
    let mut drive = OscLanes::<V>::new(|i| Drive::new(&ps[i].drive), dt);
    // a generator's or a one-harmonic force's drive has none: not touched in the loop
    let mut extra = Overtones::<V>::new(|i| Drive::new(&ps[i].drive), dt);
    // a measured history's replay (none for the other drives: not touched in the loop)
    let mut replay = ReplayLanes::<V>::new(|i| ps[i].drive.measured().and_then(|m| m.replay()), dt);
    // a random force replaces the (zero) rotation; None for any other drive
    let mut rnd = RandomLanes::<V>::of(ps, dt);
    let mut balance = vec![EnergyBalance::default(); V::W];
    let mut prev_power = vec![[0.0f64; 2]; V::W];
    let mut error: Vec<Option<SimError>> = vec![None; V::W];
    let mut dead = zero.ne(zero);
    let hist_plans = lane_plans::<V, H>(hist, dt);
    let any_hist = hist_plans.iter().any(Option::is_some);
    let (mut fcx, mut fcy) = ([zero; NS], [zero; NS]);
    let mut was_free = vec![V::M::splat(true); ns];

    // forces at t = 0 with the initial velocity (v₀ is in `r` so far), then
    // v⁻ := v₀ − ½ kick₀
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
    for (s, sp) in sup.iter_mut().enumerate() {
        sp.evaluate(start_point(&modes, &st, s));
        (fcx[s], fcy[s]) = (sp.fx, sp.fy);
    }
    if ENERGY {
        stored_initial(&sup, &modes, &st, &mut balance);
    }
    half_kick_back(&modes, &mut st, ns, (fdx, fdy), (&fcx, &fcy));
    let mut sums = pass(&modes, &mut st, (fdx, fdy), (&fcx, &fcy));
    let (mut wx, mut wy) = ([zero; NS], [zero; NS]);
    for s in 0..ns {
        wx[s] = velocity(ns, &g[s], gd[s], sums.sx[s], fdx, &fcx);
        wy[s] = velocity(ns, &g[s], gd[s], sums.sy[s], fdy, &fcy);
    }

    let mut alive = V::W;
    for step in 0..n_steps {
        let t1 = (step + 1) as f64 * dt;
        let last = step + 1 == n_steps;
        // every support at q_{k+1} with its predicted velocity; the drive at t_{k+1}
        let (failed, worst) = evaluate_all(&mut sup, &sums, (&wx, &wy), dead, &mut was_free);
        for s in 0..ns {
            (fcx[s], fcy[s]) = (sup[s].fx, sup[s].fy);
        }
        if failed.any() {
            for i in (0..V::W).filter(|&i| failed.lane(i)) {
                error[i] = Some(diverged(ps[i], t1, worst.1[i], worst.0.lane(i)));
                alive -= 1;
            }
            dead = dead | failed;
            if alive == 0 {
                break;
            }
        }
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
            park_dead(dead, &mut st, &mut sup, (&mut fcx, &mut fcy), &mut sums);
        }
        let before = sums;
        if ENERGY {
            energy_modes(
                &modes,
                &st,
                ns,
                (fdx, fdy),
                (&fcx, &fcy),
                &mut balance,
                &mut prev_power,
                dt,
                &dead,
            );
        }
        sums = pass(&modes, &mut st, (fdx, fdy), (&fcx, &fcy));
        for s in 0..ns {
            wx[s] = velocity(ns, &g[s], gd[s], sums.sx[s], fdx, &fcx);
            wy[s] = velocity(ns, &g[s], gd[s], sums.sy[s], fdy, &fcy);
        }
        let window = step + 1 > i_avg;
        if window || any_hist || ENERGY {
            for s in 0..ns {
                let vf = (
                    velocity(ns, &g[s], gd[s], before.sx[s], fdx, &fcx),
                    velocity(ns, &g[s], gd[s], before.sy[s], fdy, &fcy),
                );
                let u = (before.ux[s], before.uy[s]);
                if window {
                    sup[s].stats(was_free[s], vf, u);
                }
                if s == 0 && any_hist {
                    record(
                        &sup[0],
                        &hist_plans,
                        hist,
                        (step, t1),
                        vf,
                        &before,
                        &dead,
                        (fdx, fdy),
                    );
                }
                if ENERGY {
                    support_energy(&mut sup[s], dt, vf, dead, last.then_some(&mut balance));
                }
            }
        }
    }
    error
        .into_iter()
        .enumerate()
        .map(|(i, e)| match e {
            Some(e) => Err(e),
            None => Ok(run_of(ps[i], i, &sup, ENERGY.then_some(balance[i]))),
        })
        .collect()
}

/// v⁻ := v₀ − ½ kick₀ with the forces at t = 0, so that the first pass's v⁺ = v⁻ + kick₀
/// is v₀ + ½ kick₀.
fn half_kick_back<V: Simd, const NS: usize>(
    modes: &[ModeM<V, NS>],
    st: &mut [ModeState<V>],
    ns: usize,
    (fdx, fdy): (V, V),
    (fcx, fcy): (&[V; NS], &[V; NS]),
) {
    let half = V::splat(0.5);
    for (m, x) in modes.iter().zip(st.iter_mut()) {
        let (mut kx, mut ky) = (m.kick_d * fdx, m.kick_d * fdy);
        for s in 0..ns {
            kx = m.kick[s].mul_add(fcx[s], kx);
            ky = m.kick[s].mul_add(fcy[s], ky);
        }
        x.rx = x.rx - half * kx;
        x.ry = x.ry - half * ky;
    }
}

/// Each lane's history plan: (first step, every how many steps).
fn lane_plans<V: Simd, H: HistorySink>(hist: &H, dt: f64) -> Vec<Option<(usize, usize)>> {
    (0..V::W)
        .map(|i| {
            hist.lane_plan(i)
                .map(|(f, e)| ((f / dt).round() as usize, e.max(1)))
        })
        .collect()
}

/// Support s's position and velocity at the start, Σ φ_s q and Σ φ_s v₀ (a sum of
/// products, not fused: the one-support kernel's start).
#[inline(always)]
fn start_point<V: Simd, const NS: usize>(
    modes: &[ModeM<V, NS>],
    st: &[ModeState<V>],
    s: usize,
) -> At<V> {
    let zero = V::splat(0.0);
    let (mut ux, mut uy, mut wx, mut wy) = (zero, zero, zero, zero);
    for (m, x) in modes.iter().zip(st) {
        ux = ux + m.phi[s] * x.qx;
        uy = uy + m.phi[s] * x.qy;
        wx = wx + m.phi[s] * x.rx;
        wy = wy + m.phi[s] * x.ry;
    }
    At { ux, uy, wx, wy }
}

/// Support `sp`'s friction and contact-damper powers at velocity `vf`, every live lane;
/// at the `last` step its springs' energy added to each lane's stored energy.
fn support_energy<V: ContactLaw>(
    sp: &mut SupportLanes<V>,
    dt: f64,
    vf: (V, V),
    dead: V::M,
    mut last: Option<&mut Vec<EnergyBalance>>,
) {
    for i in (0..V::W).filter(|&i| !dead.lane(i)) {
        let stored = sp.energy_lane(i, dt, (vf.0.lane(i), vf.1.lane(i)));
        if let Some(b) = last.as_mut() {
            b[i].stored_final += stored;
        }
    }
}

/// Every support at the positions of `sums` and velocities (wx, wy): each one's forces
/// (in the support), whether it was free before (`was_free`), and the lanes newly failed
/// (not `dead`) with, per lane, the penetration and the support that failed first.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn evaluate_all<V: ContactLaw, const NS: usize>(
    sup: &mut [SupportLanes<V>],
    sums: &SumsM<V, NS>,
    (wx, wy): (&[V; NS], &[V; NS]),
    dead: V::M,
    was_free: &mut [V::M],
) -> (V::M, (V, [usize; 16])) {
    let mut failed = V::M::splat(false);
    let mut worst = (V::splat(0.0), [0usize; 16]);
    let n = sup.len().min(was_free.len());
    for s in 0..n {
        let sp = &mut sup[s];
        was_free[s] = sp.is_free();
        let at = At {
            ux: sums.ux[s],
            uy: sums.uy[s],
            wx: wx[s],
            wy: wy[s],
        };
        let (bad, delta) = sp.evaluate(at);
        let new = bad & !failed & !dead;
        if new.any() {
            worst.0 = V::select(new, delta, worst.0);
            for i in (0..V::W).filter(|&i| new.lane(i)) {
                worst.1[i] = s;
            }
        }
        failed = failed | new;
    }
    (failed, worst)
}

/// g[s][r] = ½ Σ φ_s 2β φ_r and gd[s] = ½ Σ φ_s 2β φd over the modes: the half kicks'
/// shares of each support's velocity (the one-support kernel's gc, gd).
fn kick_shares<V: Simd, const NS: usize>(
    modes: &[ModeM<V, NS>],
    ns: usize,
) -> ([[V; NS]; NS], [V; NS]) {
    let (zero, half) = (V::splat(0.0), V::splat(0.5));
    let mut g = [[zero; NS]; NS];
    let mut gd = [zero; NS];
    for m in modes {
        for s in 0..ns {
            for r in 0..ns {
                g[s][r] = g[s][r] + half * (m.phi[s] * m.kick[r]);
            }
            gd[s] = gd[s] + half * (m.phi[s] * m.kick_d);
        }
    }
    (g, gd)
}

/// The stored energy at the start, per lane: ½ K_c δ² at every face of every support and
/// Σ ½ m |v|² + ½ k |q|² (v₀ still in the v⁻ slot).
fn stored_initial<V: ContactLaw, const NS: usize>(
    sup: &[SupportLanes<V>],
    modes: &[ModeM<V, NS>],
    st: &[ModeState<V>],
    balance: &mut [EnergyBalance],
) {
    for (i, e) in balance.iter_mut().enumerate() {
        let mut stored = 0.0;
        for sp in sup {
            let kc = sp.k.kc.lane(i);
            for cf in &sp.slots {
                let d = cf.delta.lane(i);
                stored += 0.5 * kc * d * d;
            }
        }
        for (m, x) in modes.iter().zip(st) {
            for (q, v) in [(x.qx.lane(i), x.rx.lane(i)), (x.qy.lane(i), x.ry.lane(i))] {
                stored += 0.5 * m.m.lane(i) * v * v + 0.5 * m.k.lane(i) * q * q;
            }
        }
        e.stored_initial = stored;
    }
}

/// The divergence of sample `p` at time `t` found at support `s` with penetration
/// `delta`, in words (the support named when it is not the wear specimen).
fn diverged(p: &Params, t: f64, s: usize, delta: f64) -> SimError {
    let what = divergence_cause(p, delta);
    let what = if s == 0 {
        what
    } else {
        format!("at support `{}`: {what}", p.others[s - 1].name)
    };
    SimError::Diverged { t, what }
}

/// The lanes of `dead` parked at rest: modes, supports, forces and sums.
fn park_dead<V: ContactLaw, const NS: usize>(
    dead: V::M,
    st: &mut [ModeState<V>],
    sup: &mut [SupportLanes<V>],
    (fcx, fcy): (&mut [V; NS], &mut [V; NS]),
    sums: &mut SumsM<V, NS>,
) {
    let zero = V::splat(0.0);
    let park = |x: &mut V| *x = V::select(dead, zero, *x);
    for m in st.iter_mut() {
        for x in [&mut m.qx, &mut m.qy, &mut m.rx, &mut m.ry] {
            park(x);
        }
    }
    for (s, sp) in sup.iter_mut().enumerate() {
        sp.park(dead);
        for x in [
            &mut fcx[s],
            &mut fcy[s],
            &mut sums.ux[s],
            &mut sums.uy[s],
            &mut sums.sx[s],
            &mut sums.sy[s],
        ] {
            park(x);
        }
    }
}

/// Lane i's run: the wear specimen's outputs with the other supports', and the energy
/// balance (with each support's share) when it was kept.
fn run_of<V: ContactLaw>(
    p: &Params,
    i: usize,
    sup: &[SupportLanes<V>],
    balance: Option<EnergyBalance>,
) -> Run {
    let mut outputs = sup[0].acc.lane(i).finish(p);
    outputs.others = sup[1..]
        .iter()
        .zip(&p.others)
        .map(|(sp, o)| SupportOutputs {
            name: o.name.clone(),
            outputs: sp.acc.lane(i).finish(p),
        })
        .collect();
    let (energy, support_energy) = match balance {
        Some(mut e) => {
            for sp in sup {
                e.friction += sp.energy[i].friction;
                e.contact_damping += sp.energy[i].contact_damping;
            }
            (Some(e), sup.iter().map(|sp| sp.energy[i]).collect())
        }
        None => (None, Vec::new()),
    };
    Run {
        outputs,
        energy,
        support_energy,
    }
}

/// The wear specimen's history row of each lane with a plan due at this step, with the
/// tube's displacement at every other support (`at`: each support's position).
#[allow(clippy::too_many_arguments)]
fn record<V: ContactLaw, H: HistorySink, const NS: usize>(
    sp: &SupportLanes<V>,
    plans: &[Option<(usize, usize)>],
    hist: &mut H,
    (step, t1): (usize, f64),
    (vfx, vfy): (V, V),
    at: &SumsM<V, NS>,
    dead: &V::M,
    (fdx, fdy): (V, V),
) {
    let (ux, uy) = (at.ux[0], at.uy[0]);
    for (i, plan) in plans.iter().enumerate() {
        if let Some((from, every)) = *plan
            && step + 1 >= from
            && (step + 1 - from).is_multiple_of(every)
            && !dead.lane(i)
        {
            let j = sp.loaded_lane(i);
            let cf = &sp.slots[j];
            let (nx, ny) = (cf.nx.lane(i), cf.ny.lane(i));
            let f_n: f64 = sp.slots.iter().map(|s| s.f_n.lane(i)).sum();
            hist.record_lane(
                i,
                HistoryRow {
                    t: t1,
                    ux: ux.lane(i),
                    uy: uy.lane(i),
                    f_n,
                    f_t: cf.f_t.lane(i),
                    v_t: vfy.lane(i).mul_add(nx, -(vfx.lane(i) * ny)),
                    state: sp.code_lane(i),
                    fd: (fdx.lane(i), fdy.lane(i)),
                    // (0, 0) past the last support
                    others: std::array::from_fn(|s| {
                        if s + 1 < NS {
                            (at.ux[s + 1].lane(i), at.uy[s + 1].lane(i))
                        } else {
                            (0.0, 0.0)
                        }
                    }),
                },
            );
        }
    }
}

/// The energy balance's modal terms at this step (v = v⁻ + ½ kick at t_{k+1}): the drive
/// power F_drive · Σ φd v and the modal damping power Σ c |v|², added by the trapezoidal
/// rule; the kinetic and strain energy at the last step kept in `stored_final`.
#[allow(clippy::too_many_arguments)]
fn energy_modes<V: Simd, const NS: usize>(
    modes: &[ModeM<V, NS>],
    st: &[ModeState<V>],
    ns: usize,
    (fdx, fdy): (V, V),
    (fcx, fcy): (&[V; NS], &[V; NS]),
    balance: &mut [EnergyBalance],
    prev: &mut [[f64; 2]],
    dt: f64,
    dead: &V::M,
) {
    let half = V::splat(0.5);
    let mut pw = [0.0f64; 16];
    let mut pdamp = [0.0f64; 16];
    let mut stored = [0.0f64; 16];
    for (m, x) in modes.iter().zip(st) {
        let (mut kx, mut ky) = (m.kick_d * fdx, m.kick_d * fdy);
        for s in 0..ns {
            kx = m.kick[s].mul_add(fcx[s], kx);
            ky = m.kick[s].mul_add(fcy[s], ky);
        }
        let vx = half.mul_add(kx, x.rx);
        let vy = half.mul_add(ky, x.ry);
        for i in 0..V::W {
            let (a, b) = (vx.lane(i), vy.lane(i));
            pw[i] += m.phi_d.lane(i) * (fdx.lane(i) * a + fdy.lane(i) * b);
            pdamp[i] += m.c.lane(i) * (a * a + b * b);
            let (qx, qy) = (x.qx.lane(i), x.qy.lane(i));
            stored[i] +=
                0.5 * m.m.lane(i) * (a * a + b * b) + 0.5 * m.k.lane(i) * (qx * qx + qy * qy);
        }
    }
    for i in (0..V::W).filter(|&i| !dead.lane(i)) {
        let e = &mut balance[i];
        e.drive_work += 0.5 * dt * (prev[i][0] + pw[i]);
        e.modal_damping += 0.5 * dt * (prev[i][1] + pdamp[i]);
        prev[i] = [pw[i], pdamp[i]];
        // (overwritten every step; the last step's stays; the supports' springs are
        // added by the caller at the last step)
        e.stored_final = stored[i];
    }
}

/// Whether these samples need this loop (a shape other than the ring, or other supports).
pub(super) fn needed(p: &Params) -> bool {
    !p.others.is_empty() || p.contact.shape != Shape::Ring
}

/// The supports' structure, which every sample of one lane group must share: the number
/// of supports, and each one's shape kind, face count and friction law.
pub(super) fn structure(p: &Params) -> Vec<(&'static str, usize, FrictionModel)> {
    std::iter::once((&p.contact, &p.friction))
        .chain(p.others.iter().map(|o| (&o.contact, &o.friction)))
        .map(|(c, f)| (c.shape.key(), c.shape.faces(), f.model))
        .collect()
}
