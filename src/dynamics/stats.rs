//! Statistics of one sample over the averaging window, and its motion regime.
//!
//! W̄ = (1/T) ∫ F_n |v_t| dt (paper eq. 4; W, reported in mW at the edges). The integrals
//! are sums over the time steps of the window (rectangle rule on the step grid, T = steps·dt).
//! Impact statistics follow what vibro-impact codes report (Code_Aster POST_DYNA_MODA_T):
//! impacts per second, % of time in contact, mean/RMS/max F_n over contact time.
//!
//! # Batch-means standard error of W̄ (docs/MODEL.md §4.1a)
//! The window's N steps are split by step count into B = [`WEAR_BATCHES`] batches
//! (n_b = ⌊N/B⌋ steps each, the last taking the remainder); the running wear sum is
//! snapshot at each batch's last step (one compare of the step count per step), so that
//! W̄_b = (S_b − S_{b−1}) / n_b (W; S_b the sum Σ F_n |v_t| at the end of batch b, S_0 = 0)
//! is each batch's mean wear work rate. Then, the method of batch means (Law & Kelton,
//! *Simulation Modeling and Analysis*, 3rd ed. 2000, §9.5.3; Flegal & Jones, Ann. Statist.
//! 38, 2010): SE = sd(W̄_b)/√B, sd with B − 1, and the relative SE = SE / W̄ (1; reported
//! in % of W̄). It estimates the standard error of the window's W̄ as an estimate of the
//! sample's stationary mean; a large one says the window holds too few independent
//! stretches of the motion (too short, or a slow drift in it). W̄ = 0 (no contact: every
//! batch 0) gives 0; a window of fewer than B steps has no batches and gives 0.

use super::params::Params;
use super::regime::Regime;
#[cfg(test)]
use super::regime::Regimes;
pub use super::regime::{Motion, classify};
use super::simd::Simd;
use serde::Serialize;

/// Batches of the averaging window for the batch-means standard error of W̄ (module
/// documentation).
pub const WEAR_BATCHES: usize = 10;

/// The window's step count at the last step of each batch: b·⌊N/B⌋ for b = 1 … B − 1,
/// then N (the last batch takes the remainder); None when N < B (no batches).
fn batch_ends(window: u64) -> Option<[u64; WEAR_BATCHES]> {
    let b = WEAR_BATCHES as u64;
    let size = window / b;
    (size > 0).then(|| {
        std::array::from_fn(|k| {
            if k + 1 < WEAR_BATCHES {
                (k as u64 + 1) * size
            } else {
                window
            }
        })
    })
}

/// The relative batch-means standard error SE / W̄ (1) from the wear sums `snaps` at the
/// ends `ends` of the batches (module documentation), W̄ = `wbar` (W); 0 without
/// batches, and 0 for W̄ = 0 when every batch is 0.
fn batch_se_rel(ends: Option<&[u64; WEAR_BATCHES]>, snaps: &[f64; WEAR_BATCHES], wbar: f64) -> f64 {
    let Some(ends) = ends else {
        return 0.0;
    };
    let b = WEAR_BATCHES as f64;
    let mut means = [0.0; WEAR_BATCHES];
    let (mut s0, mut e0) = (0.0, 0u64);
    for (k, m) in means.iter_mut().enumerate() {
        *m = (snaps[k] - s0) / (ends[k] - e0) as f64;
        (s0, e0) = (snaps[k], ends[k]);
    }
    let mean = means.iter().sum::<f64>() / b;
    let var = means.iter().map(|m| (m - mean) * (m - mean)).sum::<f64>() / (b - 1.0);
    let se = (var / b).sqrt();
    if wbar == 0.0 && means.iter().all(|m| *m == 0.0) {
        0.0
    } else {
        se / wbar
    }
}

/// Kernel outputs for one sample (SI).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outputs {
    /// Mean wear work rate W̄ (W).
    pub wbar_w: f64,
    /// Fraction of the window in contact.
    pub contact_fraction: f64,
    /// Impacts (starts of contact) per second of the window.
    pub impacts_per_second: f64,
    /// Impacts per drive cycle (impacts per second / f).
    pub impacts_per_cycle: f64,
    /// Mean normal force over contact time (N).
    pub fn_mean_n: f64,
    /// RMS normal force over contact time (N).
    pub fn_rms_n: f64,
    /// Largest normal force in the window (N).
    pub fn_max_n: f64,
    /// Mean normal force over all time (N).
    pub fn_mean_all_n: f64,
    /// Mean duration of one contact (s).
    pub impact_duration_s: f64,
    /// Fraction of contact time spent sticking.
    pub stick_fraction: f64,
    /// Mean |v_t| over sliding contact time (m/s).
    pub sliding_speed_m_s: f64,
    /// Mean normal approach speed at the start of contacts (m/s).
    pub impact_speed_m_s: f64,
    /// Net turns of the tube around the support centre per drive cycle, signed
    /// (counter-clockwise in x, y positive): the angle swept by r = u − (x₀, y₀) over the
    /// window / (2π f T). ±1: the tube goes once round the support every cycle (whirling);
    /// near 0: it moves to and fro.
    pub orbit_turns_per_cycle: f64,
    /// The motion regime ([`classify`] with the study's `regimes:` thresholds).
    pub regime: Regime,
    /// The batch-means standard error of W̄ over the window relative to W̄ (1; the module
    /// documentation: B = [`WEAR_BATCHES`] batches, SE = sd(W̄_b)/√B, over W̄; 0 when W̄ = 0).
    pub wbar_batch_se_rel: f64,
    /// The same outputs at each support besides the wear specimen ([`Params::others`], in
    /// its order); empty for a one-support rig.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub others: Vec<SupportOutputs>,
}

/// The outputs at one support besides the wear specimen.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SupportOutputs {
    /// The support's name.
    pub name: String,
    /// Its outputs, as [`Outputs`] gives them for the wear specimen (`others` empty).
    pub outputs: Outputs,
}

/// Running sums over the averaging window.
pub struct Accumulator {
    steps: u64,
    contact_steps: u64,
    stick_steps: u64,
    slide_steps: u64,
    impacts: u64,
    wear: f64,
    fn_sum: f64,
    fn_sq: f64,
    fn_max: f64,
    slide_speed: f64,
    impact_speed: f64,
    /// the angle swept by r around the support centre: the first and the latest r, and
    /// the net number of times r crossed the negative x axis counter-clockwise
    first: Option<(f64, f64)>,
    prev: (f64, f64),
    windings: i64,
    /// the window's step count at the end of each batch (None: fewer steps than batches),
    /// the next of them (u64::MAX once all are taken), the wear sum at each, how many taken
    ends: Option<[u64; WEAR_BATCHES]>,
    next: u64,
    snaps: [f64; WEAR_BATCHES],
    taken: usize,
}

impl Accumulator {
    /// Empty sums, before the first step of the window of `p`.
    pub fn new(p: &Params) -> Self {
        let (n, i0) = p.time.steps();
        Accumulator::with_window((n - i0) as u64)
    }

    /// Empty sums for a window of `window` steps.
    pub(crate) fn with_window(window: u64) -> Self {
        let ends = batch_ends(window);
        Accumulator {
            ends,
            next: ends.map_or(u64::MAX, |e| e[0]),
            snaps: [0.0; WEAR_BATCHES],
            taken: 0,
            steps: 0,
            contact_steps: 0,
            stick_steps: 0,
            slide_steps: 0,
            impacts: 0,
            wear: 0.0,
            fn_sum: 0.0,
            fn_sq: 0.0,
            fn_max: 0.0,
            slide_speed: 0.0,
            impact_speed: 0.0,
            first: None,
            prev: (0.0, 0.0),
            windings: 0,
        }
    }

    /// The tube's position relative to the support centre at this step (m). The angle
    /// swept from the first position r₀ to the latest r is
    /// atan2(r) − atan2(r₀) + 2π n, n the net number of counter-clockwise crossings of the
    /// negative x axis (where atan2 jumps by 2π), each step taken as the chord between
    /// two positions less than π apart (at the paper's step the tube turns 3e-3 rad).
    /// The chord from p (p_y ≥ 0) to r (r_y < 0) crosses the negative x axis when
    /// p × r > 0, and from p_y < 0 to r_y ≥ 0 when p × r < 0: two comparisons per step,
    /// no division and no atan2 in the loop. Exact up to the rounding of the two atan2
    /// (previously the sum of the per-step angles atan2(p × r, p · r) by the series
    /// z − z³/3, whose truncation error z⁵/5 near the support centre, z up to 0.1, added
    /// up to 4e-5 rad over a 16-s paper sample: 4e-8 in turns per cycle).
    #[inline]
    pub fn orbit(&mut self, rx: f64, ry: f64) {
        if self.first.is_none() {
            self.first = Some((rx, ry));
        } else {
            let (px, py) = self.prev;
            if (py >= 0.0) != (ry >= 0.0) {
                let cross = px.mul_add(ry, -(py * rx));
                if py >= 0.0 && cross > 0.0 {
                    self.windings += 1;
                } else if py < 0.0 && cross < 0.0 {
                    self.windings -= 1;
                }
            }
        }
        self.prev = (rx, ry);
    }

    /// The angle swept by r around the support centre so far (rad).
    pub fn angle(&self) -> f64 {
        // atan2 of (x, y ≥ 0) is in [0, π], of (x, y < 0) in (−π, 0): −0 counts as +0
        let at = |(x, y): (f64, f64)| (y + 0.0).atan2(x);
        match self.first {
            Some(r0) => at(self.prev) - at(r0) + 2.0 * std::f64::consts::PI * self.windings as f64,
            None => 0.0,
        }
    }

    /// One step: contact flag, whether the previous step was free (a new impact),
    /// sticking flag, F_n (N), tangential and normal velocity (m/s).
    #[inline]
    pub fn add(
        &mut self,
        in_contact: bool,
        was_free: bool,
        sticking: bool,
        f_n: f64,
        v_t: f64,
        v_n: f64,
    ) {
        self.steps += 1;
        if !in_contact {
            self.batch();
            return;
        }
        self.contact_steps += 1;
        if was_free {
            self.impacts += 1;
            self.impact_speed += v_n.abs();
        }
        self.wear = f_n.mul_add(v_t.abs(), self.wear);
        self.fn_sum += f_n;
        self.fn_sq = f_n.mul_add(f_n, self.fn_sq);
        self.fn_max = self.fn_max.max(f_n);
        if sticking {
            self.stick_steps += 1;
        } else {
            self.slide_steps += 1;
            self.slide_speed += v_t.abs();
        }
        self.batch();
    }

    /// At a batch's last step, the wear sum's snapshot.
    #[inline]
    fn batch(&mut self) {
        if self.steps == self.next {
            self.snaps[self.taken] = self.wear;
            self.taken += 1;
            self.next = self
                .ends
                .and_then(|e| e.get(self.taken).copied())
                .unwrap_or(u64::MAX);
        }
    }

    /// The sample's outputs from the sums: averages over the window and the regime.
    pub fn finish(&self, p: &Params) -> Outputs {
        let dt = p.time.dt;
        let t = self.steps as f64 * dt;
        let per = |x: f64, n: u64| if n > 0 { x / n as f64 } else { 0.0 };
        let contact_fraction = per(self.contact_steps as f64, self.steps);
        let impacts_per_second = if t > 0.0 {
            self.impacts as f64 / t
        } else {
            0.0
        };
        let stick_fraction = per(self.stick_steps as f64, self.contact_steps);
        let sliding_speed = per(self.slide_speed, self.slide_steps);
        let impact_speed = per(self.impact_speed, self.impacts);
        let cycles = p.drive.f_hz() * t;
        let orbit_turns_per_cycle = if cycles > 0.0 {
            self.angle() / (2.0 * std::f64::consts::PI * cycles)
        } else {
            0.0
        };
        let regime = classify(
            &p.regimes,
            &Motion {
                contact: contact_fraction,
                stick: stick_fraction,
                slide_speed: sliding_speed,
                impact_speed,
                turns_per_cycle: orbit_turns_per_cycle,
            },
        );
        let wbar_w = if t > 0.0 { self.wear * dt / t } else { 0.0 };
        // (the batches are complete only when the window is: a diverged sample has no outputs)
        let ends = self.ends.as_ref().filter(|_| self.taken == WEAR_BATCHES);
        Outputs {
            wbar_w,
            wbar_batch_se_rel: batch_se_rel(ends, &self.snaps, wbar_w),
            contact_fraction,
            impacts_per_second,
            impacts_per_cycle: impacts_per_second / p.drive.f_hz(),
            fn_mean_n: per(self.fn_sum, self.contact_steps),
            fn_rms_n: per(self.fn_sq, self.contact_steps).sqrt(),
            fn_max_n: self.fn_max,
            fn_mean_all_n: per(self.fn_sum, self.steps),
            impact_duration_s: per(self.contact_steps as f64 * dt, self.impacts),
            stick_fraction,
            sliding_speed_m_s: sliding_speed,
            impact_speed_m_s: impact_speed,
            orbit_turns_per_cycle,
            regime,
            others: Vec::new(),
        }
    }
}

/// One step's contribution to the statistics, lane by lane: the arguments of
/// [`Accumulator::add`] and [`Accumulator::orbit`].
#[derive(Clone, Copy)]
pub(crate) struct StepStats<V: Simd> {
    pub in_contact: V::M,
    pub was_free: V::M,
    pub sticking: V::M,
    /// Normal force (N), tangential and normal velocity (m/s).
    pub f_n: V,
    pub v_t: V,
    pub v_n: V,
    /// Position relative to the support centre (m).
    pub rx: V,
    pub ry: V,
}

/// The running sums of [`Accumulator`] for [`Simd::W`] samples side by side (lane i:
/// sample i), for the lane kernel. Every lane does the same floating-point operations in
/// the same order as [`Accumulator::add`] and [`Accumulator::orbit`] do for that sample
/// alone, so [`AccLanes::lane`] gives that accumulator bit for bit. A step that does not
/// count for a lane adds +0 to its sums (the addend selected, never the sum: a select of
/// a sum kept in memory may be compiled to a masked store, which is slow on AMD
/// processors): a sum that starts at +0 is never −0 (in round-to-nearest x + y is −0
/// only when both are), and s + (+0) = s for every other s, NaN and ±∞ included; a
/// fused s ← a·b + s gets a = b = +0. The running maximum is kept with
/// [`Simd::greater`], which is `f64::max` because the maximum is never NaN (it starts at
/// 0, and a NaN force leaves it as it is), and a step out of contact offers it +0. Counts
/// are kept as f64 (exact below 2⁵³ steps); the sliding steps are counted at the end, as
/// the contact steps less the sticking ones (exact integers).
pub(crate) struct AccLanes<V: Simd> {
    steps: u64,
    contact_steps: V,
    stick_steps: V,
    impacts: V,
    wear: V,
    fn_sum: V,
    fn_sq: V,
    fn_max: V,
    slide_speed: V,
    impact_speed: V,
    started: bool,
    first_x: V,
    first_y: V,
    prev_x: V,
    prev_y: V,
    windings: V,
    /// as in [`Accumulator`]: the batches' ends, the next, the wear sums at them, how many
    ends: Option<[u64; WEAR_BATCHES]>,
    next: u64,
    snaps: [V; WEAR_BATCHES],
    taken: usize,
}

impl<V: Simd> AccLanes<V> {
    /// Empty sums for a window of `window` steps.
    pub fn new(window: u64) -> Self {
        let z = V::splat(0.0);
        let ends = batch_ends(window);
        AccLanes {
            ends,
            next: ends.map_or(u64::MAX, |e| e[0]),
            snaps: [z; WEAR_BATCHES],
            taken: 0,
            steps: 0,
            contact_steps: z,
            stick_steps: z,
            impacts: z,
            wear: z,
            fn_sum: z,
            fn_sq: z,
            fn_max: z,
            slide_speed: z,
            impact_speed: z,
            started: false,
            first_x: z,
            first_y: z,
            prev_x: z,
            prev_y: z,
            windings: z,
        }
    }

    /// One step of the window, every lane: [`Accumulator::add`] followed by
    /// [`Accumulator::orbit`]`(rx, ry)`.
    #[inline(always)]
    pub fn add(&mut self, s: StepStats<V>) {
        let in_contact = s.in_contact;
        self.add_wear(in_contact, s.f_n, s.v_t);
        self.add_rest(s);
    }

    /// One face's share of this step's wear work: F_n |v_t| where `touching` (+0 where not),
    /// fused into the sum (the whole of it for a ring).
    #[inline(always)]
    pub fn add_wear(&mut self, touching: V::M, f_n: V, v_t: V) {
        let keep = V::keep;
        self.wear = keep(touching, f_n).mul_add(keep(touching, v_t.abs()), self.wear);
    }

    /// [`AccLanes::add`] without the wear work (added by [`AccLanes::add_wear`], face by
    /// face): the contact, impact, force, stick and orbit sums of this step.
    #[inline(always)]
    pub fn add_rest(&mut self, s: StepStats<V>) {
        let StepStats {
            in_contact,
            was_free,
            sticking,
            f_n,
            v_t,
            v_n,
            rx,
            ry,
        } = s;
        let one = V::splat(1.0);
        let keep = V::keep;
        self.steps += 1;
        let impact = in_contact & was_free;
        let stick = in_contact & sticking;
        let slide = in_contact & !sticking;
        // the addends of this step, +0 where it does not count
        let f_n = keep(in_contact, f_n);
        let avt = v_t.abs();
        self.contact_steps = self.contact_steps + keep(in_contact, one);
        self.impacts = self.impacts + keep(impact, one);
        self.impact_speed = self.impact_speed + keep(impact, v_n.abs());
        self.fn_sum = self.fn_sum + f_n;
        self.fn_sq = f_n.mul_add(f_n, self.fn_sq);
        self.fn_max = self.fn_max.greater(f_n);
        self.stick_steps = self.stick_steps + keep(stick, one);
        self.slide_speed = self.slide_speed + keep(slide, avt);
        self.orbit(rx, ry);
        self.batch();
    }

    /// At a batch's last step (the one compare this adds per step: taken B times in a
    /// window of N steps, predicted), the wear sum's snapshot; after [`AccLanes::add_wear`]
    /// of the step, as [`Accumulator::add`] takes it.
    #[inline(always)]
    fn batch(&mut self) {
        if self.steps == self.next {
            if let Some(s) = self.snaps.get_mut(self.taken) {
                *s = self.wear;
            }
            self.taken += 1;
            self.next = self
                .ends
                .and_then(|e| e.get(self.taken).copied())
                .unwrap_or(u64::MAX);
        }
    }

    /// [`AccLanes::add_rest`] of a step out of contact in every lane (no wear work
    /// either): the step and the orbit; the contact sums would each add +0 to a sum that
    /// is +0 or positive, which leaves it as it is.
    #[inline(always)]
    pub fn add_free(&mut self, rx: V, ry: V) {
        self.steps += 1;
        self.orbit(rx, ry);
        self.batch();
    }

    /// The orbit's share of a step: the first position of the window, then the crossings
    /// of the negative x axis (see Accumulator::orbit).
    #[inline(always)]
    fn orbit(&mut self, rx: V, ry: V) {
        let one = V::splat(1.0);
        let zero = V::splat(0.0);
        let keep = V::keep;
        if self.started {
            let (px, py) = (self.prev_x, self.prev_y);
            let cross = px.mul_add(ry, -(py * rx));
            let (up, r_up) = (py.ge(zero), ry.ge(zero));
            let ccw = up & !r_up & cross.gt(zero);
            let cw = !up & r_up & cross.lt(zero);
            // (at most one of the two: 1 + 0, 0 + −1 and 0 + 0 are exact)
            let turn = keep(ccw, one) + keep(cw, -one);
            self.windings = self.windings + turn;
        } else {
            self.first_x = rx;
            self.first_y = ry;
            self.started = true;
        }
        self.prev_x = rx;
        self.prev_y = ry;
    }

    /// The accumulator of lane i alone. (Inlined: called with the accumulators' address,
    /// it would make the kernel store every sum to memory before each call in its loop.)
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Accumulator {
        let n = |x: V| x.lane(i) as u64;
        Accumulator {
            steps: self.steps,
            contact_steps: n(self.contact_steps),
            stick_steps: n(self.stick_steps),
            slide_steps: n(self.contact_steps) - n(self.stick_steps),
            impacts: n(self.impacts),
            wear: self.wear.lane(i),
            fn_sum: self.fn_sum.lane(i),
            fn_sq: self.fn_sq.lane(i),
            fn_max: self.fn_max.lane(i),
            slide_speed: self.slide_speed.lane(i),
            impact_speed: self.impact_speed.lane(i),
            first: self
                .started
                .then(|| (self.first_x.lane(i), self.first_y.lane(i))),
            prev: if self.started {
                (self.prev_x.lane(i), self.prev_y.lane(i))
            } else {
                (0.0, 0.0)
            },
            windings: self.windings.lane(i) as i64,
            ends: self.ends,
            next: self.next,
            snaps: std::array::from_fn(|k| self.snaps[k].lane(i)),
            taken: self.taken,
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Parameters like the paper's case 1 at its nominal point (time grid, drive and
    /// regime thresholds of `studies/delaune2000.yaml`; its first mode only): what the
    /// accumulators read of a sample, built here so that the kernel's tests need no study.
    pub(crate) fn paper_like() -> Params {
        use super::super::params::{
            ContactParams, DriveParams, EccentricParams, FrictionParams, TimeParams,
        };
        use crate::dynamics::FrictionModel;
        use crate::rig::{ModalBasis, Mode};
        let w = 2.0 * std::f64::consts::PI * 11.1;
        Params {
            basis: ModalBasis {
                modes: vec![Mode {
                    f_hz: 11.1,
                    m_kg: 0.83,
                    k_n_per_m: 0.83 * w * w,
                    xi: 0.0037,
                    phi_contact: 1.0,
                    phi_drive: 1.3,
                }],
            },
            contact: ContactParams {
                kc: 2.4e6,
                cc: 0.0,
                gap: 0.925e-3,
                x0: 0.0,
                y0: 0.0,
                shape: Default::default(),
            },
            friction: FrictionParams {
                model: FrictionModel::StickSlip,
                mu_d: 0.225,
                mu_s: 0.225,
                k_t: 5.0e5,
                c_t: 2.0 * (5.0e5f64 * 0.83).sqrt(),
                v_stick: 1.0e-4,
                v_reg: 1.0e-3,
            },
            drive: DriveParams::Eccentric(EccentricParams {
                m1: 8.0e-3,
                m2: 16.0e-3,
                r: 0.030,
                alpha: 0.7,
                beta_rad: 45f64.to_radians(),
                f_hz: 15.9,
            }),
            time: TimeParams {
                dt: 3.0e-5,
                t_end: 16.0,
                t_avg: 7.0,
            },
            regimes: Regimes {
                whirl_above: Some(0.98),
                whirl_contact_above: 0.25,
                ..Regimes::default()
            },
            others: Vec::new(),
        }
    }

    /// The lane accumulator gives, bit for bit, the scalar accumulator fed the same steps
    /// (contacts, impacts, sticking, crossings of the negative x axis both ways; NaN, ±∞
    /// and −0 out of contact, which the scalar accumulator skips and the lanes add as +0).
    #[test]
    fn lanes_accumulate_as_the_scalar_accumulator() {
        let p = paper_like();
        let mut acc = Accumulator::with_window(20_000);
        let mut lanes = AccLanes::<f64>::new(20_000);
        let mut x: u64 = 12345;
        let mut rnd = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        for k in 0..20_000 {
            let contact = rnd() < 0.6;
            let free = rnd() < 0.2;
            let stick = rnd() < 0.3;
            let (mut f_n, mut v_t, mut v_n) = (rnd() * 50.0, rnd() - 0.5, rnd() - 0.5);
            if !contact && rnd() < 0.2 {
                // what a step out of contact carries must not count, whatever it is
                (f_n, v_t, v_n) = [
                    (f64::NAN, f64::INFINITY, f64::NAN),
                    (f64::INFINITY, f64::NAN, -f64::INFINITY),
                    (-0.0, -0.0, -0.0),
                ][k % 3];
            }
            let th = 0.002 * k as f64 + 0.3 * (rnd() - 0.5);
            let (rx, ry) = (1e-3 * th.cos(), 1e-3 * th.sin());
            acc.add(contact, free, stick, f_n, v_t, v_n);
            acc.orbit(rx, ry);
            lanes.add(StepStats {
                in_contact: contact,
                was_free: free,
                sticking: stick,
                f_n,
                v_t,
                v_n,
                rx,
                ry,
            });
        }
        let (a, b) = (acc.finish(&p), lanes.lane(0).finish(&p));
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
        assert!(a.orbit_turns_per_cycle != 0.0 && a.contact_fraction > 0.5);
        assert_eq!(a.wbar_w.to_bits(), b.wbar_w.to_bits());
        assert!(a.wbar_batch_se_rel > 0.0, "{}", a.wbar_batch_se_rel);
        assert_eq!(a.wbar_batch_se_rel.to_bits(), b.wbar_batch_se_rel.to_bits());
    }

    /// The swept angle of a sampled circle, against 2π per turn, both senses, and a
    /// to-and-fro motion through one side that sweeps nothing net.
    #[test]
    fn orbit_angle_of_known_paths() {
        let p = paper_like();
        for (turns, sense) in [(3.0, 1.0), (2.0, -1.0)] {
            let mut acc = Accumulator::new(&p);
            let n = 10_000;
            for k in 0..=n {
                let th = sense * 2.0 * std::f64::consts::PI * turns * k as f64 / n as f64;
                acc.orbit(1e-3 * th.cos(), 1e-3 * th.sin());
            }
            let want = sense * 2.0 * std::f64::consts::PI * turns;
            assert!(
                (acc.angle() - want).abs() < 1e-9,
                "{} vs {want}",
                acc.angle()
            );
        }
        let mut acc = Accumulator::new(&p);
        for k in 0..=4000 {
            let th = 1.2 * (k as f64 * 0.01).sin();
            acc.orbit(th.cos(), th.sin());
        }
        assert!(acc.angle().abs() < 1.3, "{}", acc.angle());
        // big steps (atan2 branch) still add up
        let mut acc = Accumulator::new(&p);
        for k in 0..=8 {
            let th = std::f64::consts::PI * k as f64 / 4.0;
            acc.orbit(th.cos(), th.sin());
        }
        assert!((acc.angle() - 2.0 * std::f64::consts::PI).abs() < 1e-12);
    }
}
