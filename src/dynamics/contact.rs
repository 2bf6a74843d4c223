//! The contact law at the annular support, lane by lane: penetration, normal force and
//! the stick/slip (or regularised) friction force with its state (docs/MODEL.md §2.3–2.5;
//! the formulation is the kernel's module documentation, Contact and Friction). The
//! reference form with branches ([`contact_force`], one lane) and the branch-free form
//! ([`contact_lanes`], vector lanes) give the same bits; [`ContactLaw`] picks one per lane
//! type.

use super::params::{FrictionModel, Params};
#[cfg(target_arch = "x86_64")]
use super::simd::{F64x2, F64x4, F64x8};
use super::simd::{Mask, Simd, X2};

/// Contact/friction state carried between steps, lane by lane: the state — FREE (out of
/// contact at the last evaluation), STICK, or SLIDE (neither) — as two masks; while
/// sliding its direction `dir` (±1, 0 = not yet known) and whether the slide is
/// `established` (not after a breakaway until |v_t| ≥ v_stick, while the slide is
/// starting from rest); while sticking the anchor, the contact-point position (ax, ay)
/// where sticking began. Fields that the state does not use keep stale values that no
/// later step reads. (Masks, not a number per state: the kernel tests them every step,
/// and a mask is tested for free.)
#[derive(Debug, Clone, Copy)]
pub(super) struct StateLanes<V: Simd> {
    pub(super) free: V::M,
    pub(super) stick: V::M,
    pub(super) dir: V,
    pub(super) established: V::M,
    pub(super) ax: V,
    pub(super) ay: V,
}

/// The states' numbers in a history row ([`super::history::HistoryRow::state`]).
pub(super) const FREE: u8 = 0;
pub(super) const SLIDE: u8 = 1;
pub(super) const STICK: u8 = 2;

impl<V: Simd> StateLanes<V> {
    /// Every lane free (before the first contact).
    pub(super) fn free() -> Self {
        let zero = V::splat(0.0);
        StateLanes {
            free: V::M::splat(true),
            stick: V::M::splat(false),
            dir: zero,
            established: V::M::splat(false),
            ax: zero,
            ay: zero,
        }
    }

    /// The lanes that were out of contact at the last evaluation.
    #[inline(always)]
    pub(super) fn is_free(&self) -> V::M {
        self.free
    }

    /// The lanes sticking.
    #[inline(always)]
    pub(super) fn is_stick(&self) -> V::M {
        self.stick
    }

    /// Lane i's state as a history row gives it (FREE 0, SLIDE 1, STICK 2).
    pub(super) fn code_lane(&self, i: usize) -> u8 {
        if self.free.lane(i) {
            FREE
        } else if self.stick.lane(i) {
            STICK
        } else {
            SLIDE
        }
    }

    /// The lanes of `dead` set free (a failed sample parked at rest).
    #[inline(always)]
    pub(super) fn park(&mut self, dead: V::M) {
        self.free = self.free | dead;
        self.stick = self.stick & !dead;
    }
}

/// Result of one force evaluation at the contact, lane by lane.
#[derive(Debug, Clone, Copy)]
pub(super) struct ForceLanes<V: Simd> {
    pub(super) fx: V,
    pub(super) fy: V,
    pub(super) f_n: V,
    pub(super) f_t: V,
    /// Penetration δ (m), 0 when free (NaN when the position is not finite).
    pub(super) delta: V,
    /// Unit normal (0 when free); the tangent is t = (−n_y, n_x).
    pub(super) nx: V,
    pub(super) ny: V,
}

/// The support and friction constants of each lane's sample, copied out of [`Params`]
/// so that the loop reads them from one small block. −μ_d and −K_t are stored negated
/// (negation is exact), as the formulas use them.
#[derive(Debug, Clone, Copy)]
pub(super) struct ContactLanes<V: Simd> {
    pub(super) x0: V,
    pub(super) y0: V,
    /// Radial clearance c = g/2 (m).
    pub(super) c: V,
    pub(super) kc: V,
    pub(super) cc: V,
    pub(super) neg_mu_d: V,
    pub(super) mu_s: V,
    pub(super) neg_k_t: V,
    pub(super) c_t: V,
    pub(super) v_stick: V,
    pub(super) v_reg: V,
    /// A penetration beyond the whole diametral gap means the integration has failed.
    pub(super) delta_max: V,
}

impl<V: Simd> ContactLanes<V> {
    pub(super) fn new(ps: &[&Params]) -> Self {
        let f = |g: &dyn Fn(&Params) -> f64| V::from_fn(|i| g(ps[i]));
        ContactLanes {
            x0: f(&|p| p.contact.x0),
            y0: f(&|p| p.contact.y0),
            c: f(&|p| p.contact.clearance()),
            kc: f(&|p| p.contact.kc),
            cc: f(&|p| p.contact.cc),
            neg_mu_d: f(&|p| -p.friction.mu_d),
            mu_s: f(&|p| p.friction.mu_s),
            neg_k_t: f(&|p| -p.friction.k_t),
            c_t: f(&|p| p.friction.c_t),
            v_stick: f(&|p| p.friction.v_stick),
            v_reg: f(&|p| p.friction.v_reg),
            delta_max: f(&|p| p.contact.gap.max(1e-6)),
        }
    }
}

/// The contact law for a lane type: for vector lanes the branch-free [`contact_lanes`];
/// for one lane ([`f64`]) the reference formulation of the module documentation, with its
/// branches ([`contact_force`]). The tests hold the first to the second bit for bit (a
/// batch against each sample alone).
pub(super) trait ContactLaw: Simd {
    #[inline(always)]
    fn contact(
        k: &ContactLanes<Self>,
        model: FrictionModel,
        st: &mut StateLanes<Self>,
        at: At<Self>,
    ) -> ForceLanes<Self> {
        contact_lanes(k, model, st, at)
    }
}

impl ContactLaw for f64 {
    #[inline(always)]
    fn contact(
        k: &ContactLanes<f64>,
        model: FrictionModel,
        st: &mut StateLanes<f64>,
        at: At<f64>,
    ) -> ForceLanes<f64> {
        contact_force(k, model, st, at)
    }
}

#[cfg(target_arch = "x86_64")]
impl ContactLaw for F64x2 {}
#[cfg(target_arch = "x86_64")]
impl ContactLaw for F64x4 {}
#[cfg(target_arch = "x86_64")]
impl ContactLaw for F64x8 {}
/// Two interleaved groups: the contact law of each group on its own, one after the
/// other. Nothing crosses between the groups, so each lane is the same operations as on
/// one group; the law holds some twenty values per group at once, and one group's worth,
/// not two, is what the sixteen AVX2 registers can hold (the processor still overlaps
/// the two groups' independent chains).
impl<V: ContactLaw> ContactLaw for X2<V> {
    #[inline(always)]
    fn contact(
        k: &ContactLanes<Self>,
        model: FrictionModel,
        st: &mut StateLanes<Self>,
        at: At<Self>,
    ) -> ForceLanes<Self> {
        let (k0, k1) = k.halves();
        let (mut s0, mut s1) = st.halves();
        let (a0, a1) = (
            At {
                ux: at.ux.0,
                uy: at.uy.0,
                wx: at.wx.0,
                wy: at.wy.0,
            },
            At {
                ux: at.ux.1,
                uy: at.uy.1,
                wx: at.wx.1,
                wy: at.wy.1,
            },
        );
        let f0 = V::contact(&k0, model, &mut s0, a0);
        let f1 = V::contact(&k1, model, &mut s1, a1);
        *st = StateLanes::join(s0, s1);
        ForceLanes {
            fx: X2(f0.fx, f1.fx),
            fy: X2(f0.fy, f1.fy),
            f_n: X2(f0.f_n, f1.f_n),
            f_t: X2(f0.f_t, f1.f_t),
            delta: X2(f0.delta, f1.delta),
            nx: X2(f0.nx, f1.nx),
            ny: X2(f0.ny, f1.ny),
        }
    }
}

impl<V: Simd> ContactLanes<X2<V>> {
    /// The constants of each group.
    #[inline(always)]
    fn halves(&self) -> (ContactLanes<V>, ContactLanes<V>) {
        let h = |f: fn(&X2<V>) -> V| ContactLanes {
            x0: f(&self.x0),
            y0: f(&self.y0),
            c: f(&self.c),
            kc: f(&self.kc),
            cc: f(&self.cc),
            neg_mu_d: f(&self.neg_mu_d),
            mu_s: f(&self.mu_s),
            neg_k_t: f(&self.neg_k_t),
            c_t: f(&self.c_t),
            v_stick: f(&self.v_stick),
            v_reg: f(&self.v_reg),
            delta_max: f(&self.delta_max),
        };
        (h(|x| x.0), h(|x| x.1))
    }
}

impl<V: Simd> StateLanes<X2<V>> {
    /// The state of each group.
    #[inline(always)]
    fn halves(&self) -> (StateLanes<V>, StateLanes<V>) {
        let s = self;
        (
            StateLanes {
                free: s.free.0,
                stick: s.stick.0,
                dir: s.dir.0,
                established: s.established.0,
                ax: s.ax.0,
                ay: s.ay.0,
            },
            StateLanes {
                free: s.free.1,
                stick: s.stick.1,
                dir: s.dir.1,
                established: s.established.1,
                ax: s.ax.1,
                ay: s.ay.1,
            },
        )
    }

    /// The state of two groups side by side.
    #[inline(always)]
    fn join(a: StateLanes<V>, b: StateLanes<V>) -> Self {
        StateLanes {
            free: X2(a.free, b.free),
            stick: X2(a.stick, b.stick),
            dir: X2(a.dir, b.dir),
            established: X2(a.established, b.established),
            ax: X2(a.ax, b.ax),
            ay: X2(a.ay, b.ay),
        }
    }
}

/// Contact-point position u and velocity w (m, m/s), lane by lane.
#[derive(Debug, Clone, Copy)]
pub(super) struct At<V> {
    pub(super) ux: V,
    pub(super) uy: V,
    pub(super) wx: V,
    pub(super) wy: V,
}

/// Contact and friction force of one sample at contact-point position u and velocity w;
/// updates the stick/slip state. The reference formulation (module documentation,
/// Contact and Friction).
#[inline(always)]
pub(super) fn contact_force(
    k: &ContactLanes<f64>,
    model: FrictionModel,
    st: &mut StateLanes<f64>,
    at: At<f64>,
) -> ForceLanes<f64> {
    let At { ux, uy, wx, wy } = at;
    let rx = ux - k.x0;
    let ry = uy - k.y0;
    let rho = rx.mul_add(rx, ry * ry).sqrt();
    // (NaN: not touching; the NaN penetration below reports the divergence)
    let touching = rho > k.c;
    if !touching {
        st.free = true;
        st.stick = false;
        return ForceLanes {
            fx: 0.0,
            fy: 0.0,
            f_n: 0.0,
            f_t: 0.0,
            delta: if rho.is_finite() { 0.0 } else { f64::NAN },
            nx: 0.0,
            ny: 0.0,
        };
    }
    let delta = rho - k.c;
    // one division for the two components of n = r/ρ
    let inv_rho = 1.0 / rho;
    let (nx, ny) = (rx * inv_rho, ry * inv_rho);
    // t = (−n_y, n_x): v_t = w · t = w_y n_x − w_x n_y
    let d_dot = wx.mul_add(nx, wy * ny);
    let v_t = wy.mul_add(nx, -(wx * ny));
    let f = k.kc.mul_add(delta, k.cc * d_dot);
    let f_n = if f > 0.0 { f } else { 0.0 };
    let f_t = match model {
        FrictionModel::Regularized => {
            // no stick state; the contact is marked sliding so impacts are counted once
            st.free = false;
            st.stick = false;
            k.neg_mu_d * f_n * v_t / v_t.abs().max(k.v_reg)
        }
        FrictionModel::StickSlip => {
            if st.free {
                // every new impact starts sliding in the direction of v_t, established —
                // unless it arrives with |v_t| below the stick threshold, when it adheres
                // at once (as Code_Aster's CHOC: sliding needs |v_t| above the threshold);
                // a full μ F_n against a near-zero v_t would kick the tube backwards
                st.free = false;
                st.stick = false;
                st.dir = sign(v_t);
                st.established = true;
            }
            if !st.stick {
                // sliding
                let dir = if st.dir == 0.0 { sign(v_t) } else { st.dir };
                let established = st.established;
                if v_t * dir < 0.0 || (established && v_t.abs() < k.v_stick) {
                    // v_t reversed within the step, or slowed below v_stick: stick here
                    st.stick = true;
                    st.ax = ux;
                    st.ay = uy;
                } else {
                    st.dir = dir;
                    st.established = established || v_t.abs() >= k.v_stick;
                }
            }
            if st.stick {
                // s = (u − u₀) · t
                let s = (uy - st.ay).mul_add(nx, -((ux - st.ax) * ny));
                let ft = k.neg_k_t.mul_add(s, -(k.c_t * v_t));
                if ft.abs() > k.mu_s * f_n {
                    // breakaway: slide in the direction the load pushes
                    let dir = -sign(ft);
                    st.stick = false;
                    st.dir = dir;
                    st.established = false;
                    k.neg_mu_d * f_n * dir
                } else {
                    ft
                }
            } else {
                k.neg_mu_d * f_n * st.dir
            }
        }
    };
    // −F_n n + F_t t
    ForceLanes {
        fx: (-f_t).mul_add(ny, -(f_n * nx)),
        fy: f_t.mul_add(nx, -(f_n * ny)),
        f_n,
        f_t,
        delta,
        nx,
        ny,
    }
}

/// sign(x): 1, −1, or 0 (also for NaN), lane by lane.
#[inline(always)]
pub(super) fn sign<V: Simd>(x: V) -> V {
    let zero = V::splat(0.0);
    V::select(
        x.gt(zero),
        V::splat(1.0),
        V::select(x.lt(zero), V::splat(-1.0), zero),
    )
}

/// Contact and friction force at contact-point position u and velocity w, lane by lane;
/// updates the stick/slip state: [`contact_force`] for vector lanes.
/// Branch-free: every quantity a branch of the formulation needs is computed and the one
/// the state asks for is selected, which gives each lane exactly the operations of the
/// branching formulation, in the same order.
#[inline(always)]
pub(super) fn contact_lanes<V: Simd>(
    k: &ContactLanes<V>,
    model: FrictionModel,
    st: &mut StateLanes<V>,
    at: At<V>,
) -> ForceLanes<V> {
    let At { ux, uy, .. } = at;
    let rx = ux - k.x0;
    let ry = uy - k.y0;
    let rho = rx.mul_add(rx, ry * ry).sqrt();
    let touching = rho.gt(k.c);
    let delta = rho - k.c;
    // one division for the two components of n = r/ρ
    let inv_rho = V::splat(1.0) / rho;
    let (nx, ny) = (rx * inv_rho, ry * inv_rho);
    face_law(
        k,
        model,
        st,
        at,
        Touch {
            touching,
            delta,
            nx,
            ny,
            gauge: rho,
        },
    )
}

/// Where one face of a support is touched, lane by lane: whether (`touching`), the
/// penetration δ (m; meaningful where touching), the face's outward unit normal n, and
/// the number whose finiteness tells a finite position (ρ for the ring, r·n for a face).
#[derive(Debug, Clone, Copy)]
pub(super) struct Touch<V: Simd> {
    pub(super) touching: V::M,
    pub(super) delta: V,
    pub(super) nx: V,
    pub(super) ny: V,
    pub(super) gauge: V,
}

/// A flat face of normal n (fixed, unit) at distance c from the support centre, lane by
/// lane (docs/MODEL.md §2.3, flat bars and lands): r = u − (x₀, y₀), contact when
/// r·n > c, δ = r·n − c; then the ring's normal and friction law along that normal and
/// the face's tangent t = (−n_y, n_x), with this face's own stick state.
#[inline(always)]
pub(super) fn face_lanes<V: Simd>(
    k: &ContactLanes<V>,
    model: FrictionModel,
    st: &mut StateLanes<V>,
    at: At<V>,
    (nx, ny): (V, V),
) -> ForceLanes<V> {
    let p = (at.ux - k.x0).mul_add(nx, (at.uy - k.y0) * ny);
    face_law(
        k,
        model,
        st,
        at,
        Touch {
            touching: p.gt(k.c),
            delta: p - k.c,
            nx,
            ny,
            gauge: p,
        },
    )
}

/// The normal and friction law at a touched face ([`Touch`]), lane by lane, branch-free;
/// updates the stick/slip state (module documentation of the kernel, Contact and
/// Friction). Out of contact every force is +0 and the state is FREE.
#[inline(always)]
pub(super) fn face_law<V: Simd>(
    k: &ContactLanes<V>,
    model: FrictionModel,
    st: &mut StateLanes<V>,
    at: At<V>,
    touch: Touch<V>,
) -> ForceLanes<V> {
    let At { ux, uy, wx, wy } = at;
    let Touch {
        touching,
        delta,
        nx,
        ny,
        gauge,
    } = touch;
    let pick = V::select;
    let zero = V::splat(0.0);
    // t = (−n_y, n_x): v_t = w · t = w_y n_x − w_x n_y
    let d_dot = wx.mul_add(nx, wy * ny);
    let v_t = wy.mul_add(nx, -(wx * ny));
    let f = k.kc.mul_add(delta, k.cc * d_dot);
    // (`if f > 0 { f } else { 0 }`)
    let f_n = f.pos();
    let f_t = match model {
        FrictionModel::StickSlip => {
            let avt = v_t.abs();
            // every new impact starts sliding in the direction of v_t, established —
            // unless it arrives with |v_t| below the stick threshold, when it adheres at
            // once (as Code_Aster's CHOC: sliding needs |v_t| above the threshold); a
            // full μ F_n against a near-zero v_t would kick the tube backwards
            let free = st.free;
            let sliding = !st.stick;
            let sgn = sign(v_t);
            let dir0 = pick(free, sgn, st.dir);
            let est0 = free | st.established;
            // a slide sticks when v_t reverses within the step or, once established,
            // |v_t| < v_stick; it is anchored at the current contact-point position
            let dir1 = pick(dir0.eq(zero), sgn, dir0);
            let to_stick = (v_t * dir1).lt(zero) | (est0 & avt.lt(k.v_stick));
            let stick_now = sliding & to_stick;
            let ax = pick(stick_now, ux, st.ax);
            let ay = pick(stick_now, uy, st.ay);
            let sticking = st.stick | to_stick;
            // sticking: F_t = −K_t (s − s₀) − C_t v_t; breakaway when |F_t| > μ_s F_n,
            // sliding in the direction the load pushes; sliding: F_t = −μ_d F_n dir. The
            // stick force is computed for both anchors, the old one and one set here, and
            // the one that applies selected: which one is known late in the step, and the
            // force's five operations are then off the step's longest chain (each lane
            // still gets the operations of its own branch)
            let damp = -(k.c_t * v_t);
            let s_old = (uy - st.ay).mul_add(nx, -((ux - st.ax) * ny));
            // (u − u₀ with u₀ = u: the subtraction the anchoring branch does, +0, or NaN
            // for a position that is not finite)
            #[allow(clippy::eq_op)]
            let s_here = (uy - uy).mul_add(nx, -((ux - ux) * ny));
            let ft_stick = pick(
                stick_now,
                k.neg_k_t.mul_add(s_here, damp),
                k.neg_k_t.mul_add(s_old, damp),
            );
            let holds = sticking & !ft_stick.abs().gt(k.mu_s * f_n);
            let dir = pick(sticking, -sign(ft_stick), dir1);
            st.free = !touching;
            st.stick = touching & holds;
            st.dir = dir;
            st.established = !sticking & (est0 | avt.ge(k.v_stick));
            st.ax = ax;
            st.ay = ay;
            pick(holds, ft_stick, k.neg_mu_d * f_n * dir)
        }
        FrictionModel::Regularized => {
            // F_t = −μ_d F_n v_t / max(|v_t|, v_reg); no stick state, the contact is
            // marked sliding so that impacts are counted once
            st.free = !touching;
            st.stick = V::M::splat(false);
            k.neg_mu_d * f_n * v_t / v_t.abs().max(k.v_reg)
        }
    };
    let not_finite = pick(gauge.is_finite(), zero, V::splat(f64::NAN));
    ForceLanes {
        fx: V::keep(touching, (-f_t).mul_add(ny, -(f_n * nx))),
        fy: V::keep(touching, f_t.mul_add(nx, -(f_n * ny))),
        f_n: V::keep(touching, f_n),
        f_t: V::keep(touching, f_t),
        delta: pick(touching, delta, not_finite),
        nx: V::keep(touching, nx),
        ny: V::keep(touching, ny),
    }
}
