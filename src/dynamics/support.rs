//! One support of every lane of the multi-support loop ([`super::multi`]): its contact
//! constants, geometry (a ring, or flat faces), the stick state and this step's force on
//! each face, and its statistics and energy (docs/MODEL.md §2.3a–b).

use super::contact::{
    At, ContactLanes, ContactLaw, ForceLanes, StateLanes, Touch, face_lanes, face_law,
};
use super::kernel::SupportEnergy;
use super::params::{ContactParams, FrictionModel, FrictionParams, Params, Shape};
use super::simd::{Mask, Simd};
use super::stats::{AccLanes, StepStats};

/// One support of every lane: its constants, geometry, stick states, this step's force on
/// each face and the statistics.
pub(super) struct SupportLanes<V: Simd> {
    pub(super) k: ContactLanes<V>,
    pub(super) model: FrictionModel,
    /// The faces' outward normals; empty for a ring.
    pub(super) normals: Vec<(V, V)>,
    /// Flat bars: the two faces are evaluated as one, the bar on the side of the support
    /// centre the tube is on (the two are never touched at once: between them the tube is
    /// free, and a step that crosses from one side to the other starts the other bar's
    /// contact FREE, as its own state would be) — the same operations as the two faces'
    /// laws for the bar that can be touched, half the work.
    pub(super) bars: bool,
    /// Flat bars: the lanes whose state belongs to the second bar (normal −n₀).
    pub(super) side: V::M,
    /// A trefoil or a quatrefoil: two slots, each lane's two faces of largest r·n (see
    /// [`SupportLanes::evaluate_ranked`]); `face` and `slot_n`: each slot's face index
    /// and normal, lane by lane.
    pub(super) ranked: bool,
    face: [V; 2],
    slot_n: [(V, V); 2],
    /// One stick state per face (one for a ring).
    pub(super) states: Vec<StateLanes<V>>,
    /// This step's force on each face (one for a ring).
    pub(super) slots: Vec<ForceLanes<V>>,
    /// Per slot: whether it is parked in every lane (free, no force), as a law that no
    /// lane reached left it; such a slot's law, statistics and parking are skipped.
    pub(super) parked: Vec<bool>,
    /// A ring: c²(1 − 2⁻⁴⁸) rounded, below which |r|² proves every lane free (see
    /// [`SupportLanes::evaluate`]).
    pub(super) c2_lo: V,
    /// The support's force on the tube, summed over its faces.
    pub(super) fx: V,
    pub(super) fy: V,
    pub(super) acc: AccLanes<V>,
    /// Dissipated by friction and by the contact damper (J), per lane (energy balance).
    pub(super) energy: Vec<SupportEnergy>,
    pub(super) prev_power: Vec<[f64; 2]>,
}

/// The per-lane constants of one support from each lane's sample.
///
/// `faces_each`: a trefoil's or quatrefoil's faces each in a slot of its own, as any
/// other number of lands (the form the ranked slots are checked against).
pub(super) fn support_lanes<V: Simd>(
    ps: &[&Params],
    pick: impl Fn(&Params) -> (&ContactParams, &FrictionParams),
    faces_each: bool,
) -> SupportLanes<V> {
    // (ContactLanes reads `contact` and `friction` of a Params: one built per lane)
    let views: Vec<Params> = ps
        .iter()
        .map(|p| {
            let (c, f) = pick(p);
            Params {
                contact: c.clone(),
                friction: f.clone(),
                others: Vec::new(),
                ..(*p).clone()
            }
        })
        .collect();
    let refs: Vec<&Params> = views.iter().collect();
    let k = ContactLanes::<V>::new(&refs);
    let shape = views[0].contact.shape;
    let normals: Vec<(V, V)> = (0..shape.faces())
        .map(|j| {
            let n = |i: usize| views[i].contact.shape.normals()[j];
            (V::from_fn(|i| n(i).0), V::from_fn(|i| n(i).1))
        })
        .collect();
    let bars = matches!(shape, Shape::FlatBars { .. });
    let ranked = !faces_each && matches!(shape, Shape::Lands { n, .. } if (3..=4).contains(&n));
    let slots = if bars {
        1
    } else if ranked {
        2
    } else {
        normals.len().max(1)
    };
    // (no face is −1: the first evaluation fills both slots, FREE)
    let none = V::splat(-1.0);
    SupportLanes {
        k,
        model: views[0].friction.model,
        normals,
        bars,
        side: V::M::splat(false),
        ranked,
        face: [none; 2],
        slot_n: [(none, none); 2],
        states: vec![StateLanes::free(); slots],
        slots: vec![ForceLanes::zero(); slots],
        parked: vec![true; slots],
        c2_lo: k.c * k.c * V::splat(1.0 - 2f64.powi(-48)),
        fx: V::splat(0.0),
        fy: V::splat(0.0),
        // (a group shares its time grid: the window of the first lane is every lane's)
        acc: AccLanes::new({
            let (n, i0) = ps[0].time.steps();
            (n - i0) as u64
        }),
        energy: vec![SupportEnergy::default(); V::W],
        prev_power: vec![[0.0; 2]; V::W],
    }
}

impl<V: ContactLaw> SupportLanes<V> {
    /// Whether every face was out of contact at the last evaluation, lane by lane.
    #[inline(always)]
    pub(super) fn is_free(&self) -> V::M {
        let mut free = self.states[0].is_free();
        for s in &self.states[1..] {
            free = free & s.is_free();
        }
        free
    }

    /// The forces at contact-point position and velocity `at`; returns the lanes whose
    /// penetration exceeds max(g, 1e-6 m) on some face or whose position is not finite,
    /// with the penetration to report.
    #[inline(always)]
    pub(super) fn evaluate(&mut self, at: At<V>) -> (V::M, V) {
        let zero = V::splat(0.0);
        if self.normals.is_empty() {
            // |r|² < c²(1 − 2⁻⁴⁸) (computed: below c²(1 − 2⁻⁴⁹)) gives √|r|² < c(1 − 2⁻⁵⁰),
            // rounded to at most c: the law's ρ > c is false in every lane, and it would
            // park the state and give no force (a NaN fails `<` and takes the law)
            let (rx, ry) = (at.ux - self.k.x0, at.uy - self.k.y0);
            if !(!rx.mul_add(rx, ry * ry).lt(self.c2_lo)).any() {
                self.park_all(0);
                (self.fx, self.fy) = (zero, zero);
                return (V::M::splat(false), zero);
            }
            let f = V::contact(&self.k, self.model, &mut self.states[0], at);
            self.slots[0] = f;
            self.parked[0] = false;
            (self.fx, self.fy) = (f.fx, f.fy);
            return (!f.delta.le(self.k.delta_max), f.delta);
        }
        if self.bars {
            let (nx0, ny0) = self.normals[0];
            let p0 = (at.ux - self.k.x0).mul_add(nx0, (at.uy - self.k.y0) * ny0);
            let neg = p0.lt(zero);
            let switch = (neg & !self.side) | (!neg & self.side);
            let st = &mut self.states[0];
            st.park(switch);
            self.side = neg;
            // n = ±n₀ (negation is exact: r·(−n₀) is −(r·n₀) to the bit)
            // (the law's r·n > c is false in every lane when |r·n₀| ≤ c; NaN fails `<=`)
            if !(!p0.abs().le(self.k.c)).any() {
                self.park_all(0);
                (self.fx, self.fy) = (zero, zero);
                return (V::M::splat(false), zero);
            }
            let n = (V::select(neg, -nx0, nx0), V::select(neg, -ny0, ny0));
            let f = face_lanes(&self.k, self.model, st, at, n);
            self.slots[0] = f;
            self.parked[0] = false;
            (self.fx, self.fy) = (f.fx, f.fy);
            return (!f.delta.le(self.k.delta_max), f.delta);
        }
        if self.ranked {
            return self.evaluate_ranked(at);
        }
        // a face that no lane reaches at this step (most of them, most steps) is set free
        // with no force: what its law gives out of contact, without the law's arithmetic
        let mut failed = V::M::splat(false);
        let mut worst = zero;
        let (mut fx, mut fy) = (zero, zero);
        // (indices, not zips: a zip's constructor is not always inlined into the kernels
        // compiled for a wider instruction set)
        let nf = self
            .normals
            .len()
            .min(self.states.len())
            .min(self.slots.len());
        for j in 0..nf {
            let (nx, ny) = self.normals[j];
            let p = (at.ux - self.k.x0).mul_add(nx, (at.uy - self.k.y0) * ny);
            // (NaN fails `<=`: a position that is not finite takes the full law)
            if !(!p.le(self.k.c)).any() {
                self.park_all(j);
                continue;
            }
            self.parked[j] = false;
            let (st, slot) = (&mut self.states[j], &mut self.slots[j]);
            let f = face_lanes(&self.k, self.model, st, at, (nx, ny));
            let bad = !f.delta.le(self.k.delta_max);
            worst = V::select(bad & !failed, f.delta, worst);
            failed = failed | bad;
            fx = fx + f.fx;
            fy = fy + f.fy;
            *slot = f;
        }
        (self.fx, self.fy) = (fx, fy);
        (failed, worst)
    }

    /// A trefoil or a quatrefoil (N = 3, 4 lands): the forces of each lane's two faces of
    /// largest r·n, one slot each (slot 0 the larger, the first face of equals).
    ///
    /// With N ≤ 4 no third face can be touched: the tube touches face k when r·n_k > c
    /// with c > 0, and three faces of a trefoil cannot all have r·n_k > 0 (Σ_k n_k = 0),
    /// nor can two opposite faces of a quatrefoil (n_{k+2} = −n_k). So the faces out of
    /// the two slots are free, as their own laws would leave them; a face that changes
    /// slot takes its stick state along, and a face that enters the slots starts FREE,
    /// which its state was. Each slot's law is the face's ([`face_law`] with r·n computed
    /// as [`face_lanes`] does), so every force is the one the face's own slot would give:
    /// one or two laws per step instead of one per face some lane touches. What may differ
    /// from a slot per face: sums over two touched lands (W̄'s, the history's F_n) in the
    /// other order; at an exact tie of normal forces (F_n = 0 on a touched land) the
    /// history row's land is the nearer one, not the lower index; a divergence at two
    /// lands at once reports the nearer one's penetration.
    #[inline(always)]
    fn evaluate_ranked(&mut self, at: At<V>) -> (V::M, V) {
        let zero = V::splat(0.0);
        let (rx, ry) = (at.ux - self.k.x0, at.uy - self.k.y0);
        let proj = |(nx, ny): (V, V)| rx.mul_add(nx, ry * ny);
        // the two largest of r·n_j, in face order (a NaN compares false: faces 0 and 1)
        let (p0, p1) = (proj(self.normals[0]), proj(self.normals[1]));
        let up = p1.gt(p0);
        let (i0, i1) = (V::splat(0.0), V::splat(1.0));
        let (mut pa, mut ia) = (V::select(up, p1, p0), V::select(up, i1, i0));
        let (mut pb, mut ib) = (V::select(up, p0, p1), V::select(up, i0, i1));
        for j in 2..self.normals.len() {
            let p = proj(self.normals[j]);
            let (over_a, over_b) = (p.gt(pa), p.gt(pb));
            let fj = V::splat(j as f64);
            pb = V::select(over_a, pa, V::select(over_b, p, pb));
            ib = V::select(over_a, ia, V::select(over_b, fj, ib));
            pa = V::select(over_a, p, pa);
            ia = V::select(over_a, fj, ia);
        }
        if (ia.ne(self.face[0]) | ib.ne(self.face[1])).any() {
            self.reslot([ia, ib]);
        }
        let mut failed = V::M::splat(false);
        let mut worst = zero;
        let (mut fx, mut fy) = (zero, zero);
        for (j, p) in [pa, pb].into_iter().enumerate() {
            // (NaN fails `<=`: a position that is not finite takes the law)
            if !(!p.le(self.k.c)).any() {
                self.park_all(j);
                continue;
            }
            self.parked[j] = false;
            let (nx, ny) = self.slot_n[j];
            let touch = Touch {
                touching: p.gt(self.k.c),
                delta: p - self.k.c,
                nx,
                ny,
                gauge: p,
            };
            let f = face_law(&self.k, self.model, &mut self.states[j], at, touch);
            let bad = !f.delta.le(self.k.delta_max);
            worst = V::select(bad & !failed, f.delta, worst);
            failed = failed | bad;
            fx = fx + f.fx;
            fy = fy + f.fy;
            self.slots[j] = f;
        }
        (self.fx, self.fy) = (fx, fy);
        (failed, worst)
    }

    /// The ranked slots moved to faces `to` (per lane): each slot's normal, and its state
    /// the one its face had in either slot, or FREE for a face that was in neither.
    #[inline(always)]
    fn reslot(&mut self, to: [V; 2]) {
        let old = [self.states[0], self.states[1]];
        let m_pick = |m: V::M, a: V::M, b: V::M| (m & a) | (!m & b);
        for (j, f) in to.into_iter().enumerate() {
            let (in0, in1) = (f.eq(self.face[0]), f.eq(self.face[1]));
            let (a, b) = (&old[0], &old[1]);
            let mut st = StateLanes {
                free: m_pick(in0, a.free, b.free),
                stick: m_pick(in0, a.stick, b.stick),
                dir: V::select(in0, a.dir, b.dir),
                established: m_pick(in0, a.established, b.established),
                ax: V::select(in0, a.ax, b.ax),
                ay: V::select(in0, a.ay, b.ay),
            };
            st.park(!(in0 | in1));
            self.states[j] = st;
            let mut n = self.normals[0];
            for (k, &nk) in self.normals.iter().enumerate().skip(1) {
                let here = f.eq(V::splat(k as f64));
                n = (V::select(here, nk.0, n.0), V::select(here, nk.1, n.1));
            }
            self.slot_n[j] = n;
            // (a slot that had no force in any lane may now hold a touched face's state)
            self.parked[j] = false;
        }
        self.face = to;
    }

    /// Slot j parked in every lane, free with no force: what its law gives where no lane
    /// touches (its other state fields are not read while free); nothing to do when it
    /// is parked already.
    #[inline(always)]
    fn park_all(&mut self, j: usize) {
        if !self.parked[j] {
            self.states[j].park(V::M::splat(true));
            self.slots[j] = ForceLanes::zero();
            self.parked[j] = true;
        }
    }

    /// Lane i's state code for a history row: the ring's, or the most loaded face's.
    pub(super) fn code_lane(&self, i: usize) -> u8 {
        let j = self.loaded_lane(i);
        self.states[j].code_lane(i)
    }

    /// The slot with the largest normal force in lane i (the first of equals: with
    /// ranked lands the nearer land, with a slot per face the lower face index).
    pub(super) fn loaded_lane(&self, i: usize) -> usize {
        let mut j = 0;
        for (k, s) in self.slots.iter().enumerate() {
            if s.f_n.lane(i) > self.slots[j].f_n.lane(i) {
                j = k;
            }
        }
        j
    }

    /// Lanes of `dead` parked: free, no force.
    pub(super) fn park(&mut self, dead: V::M) {
        let zero = V::splat(0.0);
        for (st, f) in self.states.iter_mut().zip(self.slots.iter_mut()) {
            st.park(dead);
            for x in [
                &mut f.fx,
                &mut f.fy,
                &mut f.f_n,
                &mut f.f_t,
                &mut f.delta,
                &mut f.nx,
                &mut f.ny,
            ] {
                *x = V::select(dead, zero, *x);
            }
        }
        self.fx = V::select(dead, zero, self.fx);
        self.fy = V::select(dead, zero, self.fy);
    }

    /// This step's statistics at the support's velocity (vfx, vfy) and position `u`.
    #[inline(always)]
    pub(super) fn stats(&mut self, was_free: V::M, (vfx, vfy): (V, V), (ux, uy): (V, V)) {
        let zero = V::splat(0.0);
        let (rx, ry) = (ux - self.k.x0, uy - self.k.y0);
        if !self.parked.contains(&false) {
            // every face free in every lane: no wear, no contact, force or stick sums
            self.acc.add_free(rx, ry);
            return;
        }
        if self.normals.is_empty() {
            let cf = &self.slots[0];
            let v_t = vfy.mul_add(cf.nx, -(vfx * cf.ny));
            let v_n = vfx.mul_add(cf.nx, vfy * cf.ny);
            self.acc.add(StepStats {
                in_contact: cf.delta.gt(zero),
                was_free,
                sticking: self.states[0].is_stick(),
                f_n: cf.f_n,
                v_t,
                v_n,
                rx,
                ry,
            });
            return;
        }
        let mut in_contact = V::M::splat(false);
        let mut all_stick = V::M::splat(true);
        let (mut f_n, mut best, mut v_t_best, mut v_n_best) = (zero, zero, zero, zero);
        let nf = self.slots.len().min(self.states.len());
        for j in 0..nf {
            if self.parked[j] {
                // (free with no force in every lane: each sum below would be unchanged)
                continue;
            }
            let (cf, st) = (&self.slots[j], &self.states[j]);
            let touching = cf.delta.gt(zero);
            let v_t = vfy.mul_add(cf.nx, -(vfx * cf.ny));
            let v_n = vfx.mul_add(cf.nx, vfy * cf.ny);
            self.acc.add_wear(touching, cf.f_n, v_t);
            in_contact = in_contact | touching;
            all_stick = all_stick & (!touching | st.is_stick());
            f_n = f_n + V::keep(touching, cf.f_n);
            let more = cf.f_n.gt(best);
            best = V::select(more, cf.f_n, best);
            v_t_best = V::select(more, v_t, v_t_best);
            v_n_best = V::select(more, v_n, v_n_best);
        }
        self.acc.add_rest(StepStats {
            in_contact,
            was_free,
            sticking: all_stick,
            f_n,
            v_t: v_t_best,
            v_n: v_n_best,
            rx,
            ry,
        });
    }

    /// Lane i's friction and contact-damper powers at this step, at velocity (vx, vy),
    /// added by the trapezoidal rule; returns ½ K_c Σ δ² (J).
    pub(super) fn energy_lane(&mut self, i: usize, dt: f64, (vx, vy): (f64, f64)) -> f64 {
        let kc = self.k.kc.lane(i);
        let (mut fric, mut damp, mut stored) = (0.0, 0.0, 0.0);
        for cf in &self.slots {
            let (nx, ny) = (cf.nx.lane(i), cf.ny.lane(i));
            let v_t = vy.mul_add(nx, -(vx * ny));
            let v_n = vx.mul_add(nx, vy * ny);
            let d = cf.delta.lane(i);
            fric += -cf.f_t.lane(i) * v_t;
            damp += (cf.f_n.lane(i) - kc * d) * v_n;
            stored += 0.5 * kc * d * d;
        }
        let pp = self.prev_power[i];
        let e = &mut self.energy[i];
        e.friction += 0.5 * dt * (pp[0] + fric);
        e.contact_damping += 0.5 * dt * (pp[1] + damp);
        self.prev_power[i] = [fric, damp];
        stored
    }
}

impl<V: Simd> ForceLanes<V> {
    /// No force, out of contact.
    #[inline(always)]
    pub(super) fn zero() -> Self {
        let z = V::splat(0.0);
        ForceLanes {
            fx: z,
            fy: z,
            f_n: z,
            f_t: z,
            delta: z,
            nx: z,
            ny: z,
        }
    }
}
