//! Counting the kernel's floating-point operations: [`Tally`] is a [`Simd`] type of W
//! lanes that does each operation as `f64` does in every lane (so a run on it gives each
//! sample's scalar reference results bit for bit) and counts it once, by kind. The kernel is generic over its lane type,
//! so a run of the real time loop on [`Tally`] counts exactly the operations each vector
//! lane kernel issues per lane group — the branch-free contact law of the vectors
//! ([`super::contact::contact_lanes`]), not the scalar reference's branches: one counted
//! operation is one vector instruction of the SSE2, AVX2 or AVX-512 kernels (before the
//! compiler's own loads, stores, register moves and mask conversions, which are not
//! floating-point work). Where the kernel skips work that no lane of a group needs (the
//! divergence bookkeeping, a face or a support that no lane reaches in the kernel of
//! several supports and faces), the count depends on the group: [`Tally`] has as many
//! lanes as the vector kernel it stands for, and counts once per operation on all of them.
//!
//! What it is for (issue 33): a lower bound on the time per step on any processor. The
//! multiplications and fused multiply-adds all run on the processor's multiply pipes
//! (two on AMD Zen 2–5 and on Intel cores since Haswell, for 256- and 512-bit vectors
//! alike where the units are full width); [`floor_ns`] divides their number per step by
//! the rate at which the machine retires fused multiply-adds on one thread (measured by
//! [`super::ceiling`]'s loop of independent chains), which no arrangement of the same
//! operations can beat. Additions, comparisons, selects, square roots, divisions and the
//! memory traffic come on top of it.

use super::contact::ContactLaw;
use super::kernel::{NoHistory, Options, lanes, unit_phi_c};
use super::params::Params;
use super::simd::{Mask, Simd};
use serde::Serialize;
use std::cell::Cell;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// Operations per time step per sample, by kind (a mean over the steps counted).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Ops {
    /// Fused multiply-adds a·b + c.
    pub fma: f64,
    /// Multiplications.
    pub mul: f64,
    /// Additions and subtractions.
    pub add: f64,
    /// Divisions.
    pub div: f64,
    /// Square roots.
    pub sqrt: f64,
    /// Comparisons (and finiteness tests), each giving a mask.
    pub compare: f64,
    /// Selects and keeps (a blend or an AND with a mask).
    pub select: f64,
    /// Maxima (`max`, `pos`, `greater`).
    pub max: f64,
    /// Sign operations (|x|, −x).
    pub sign: f64,
    /// Operations on masks (∧, ∨, ¬).
    pub mask: f64,
}

impl Ops {
    /// The multiplications and fused multiply-adds: the work of the multiply pipes.
    pub fn multiply_pipe(&self) -> f64 {
        self.fma + self.mul
    }

    /// The mean of `all`, kind by kind (zero when empty).
    pub fn mean(all: &[Ops]) -> Ops {
        let n = all.len().max(1) as f64;
        let sum = |f: fn(&Ops) -> f64| all.iter().map(f).sum::<f64>() / n;
        Ops {
            fma: sum(|o| o.fma),
            mul: sum(|o| o.mul),
            add: sum(|o| o.add),
            div: sum(|o| o.div),
            sqrt: sum(|o| o.sqrt),
            compare: sum(|o| o.compare),
            select: sum(|o| o.select),
            max: sum(|o| o.max),
            sign: sum(|o| o.sign),
            mask: sum(|o| o.mask),
        }
    }

    /// Every floating-point and mask operation.
    pub fn total(&self) -> f64 {
        self.fma
            + self.mul
            + self.add
            + self.div
            + self.sqrt
            + self.compare
            + self.select
            + self.max
            + self.sign
            + self.mask
    }
}

/// Counters by kind, in the order of [`Ops`]'s fields.
const KINDS: usize = 10;
const FMA: usize = 0;
const MUL: usize = 1;
const ADD: usize = 2;
const DIV: usize = 3;
const SQRT: usize = 4;
const CMP: usize = 5;
const SEL: usize = 6;
const MAX: usize = 7;
const SIGN: usize = 8;
const MASK: usize = 9;

thread_local! {
    static COUNTS: Cell<[u64; KINDS]> = const { Cell::new([0; KINDS]) };
}

#[inline(always)]
fn tick(kind: usize) {
    COUNTS.with(|c| {
        let mut n = c.get();
        n[kind] += 1;
        c.set(n);
    });
}

/// This thread's counts so far, and zero again.
fn take() -> [u64; KINDS] {
    COUNTS.with(|c| c.replace([0; KINDS]))
}

/// W lanes of f64 whose every operation is counted once ([`Ops`]), as one vector
/// instruction does it for every lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tally<const W: usize>([f64; W]);

/// A [`Tally`] comparison's result; its ∧, ∨, ¬ are counted.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TallyMask<const W: usize>([bool; W]);

impl<const W: usize> TallyMask<W> {
    fn zip(self, o: Self, f: impl Fn(bool, bool) -> bool) -> Self {
        tick(MASK);
        TallyMask(std::array::from_fn(|i| f(self.0[i], o.0[i])))
    }
}

impl<const W: usize> BitAnd for TallyMask<W> {
    type Output = Self;
    fn bitand(self, o: Self) -> Self {
        self.zip(o, |a, b| a & b)
    }
}
impl<const W: usize> BitOr for TallyMask<W> {
    type Output = Self;
    fn bitor(self, o: Self) -> Self {
        self.zip(o, |a, b| a | b)
    }
}
impl<const W: usize> Not for TallyMask<W> {
    type Output = Self;
    fn not(self) -> Self {
        tick(MASK);
        TallyMask(self.0.map(|a| !a))
    }
}

impl<const W: usize> Mask for TallyMask<W> {
    const LANES: usize = W;
    fn splat(b: bool) -> Self {
        TallyMask([b; W])
    }
    fn any(self) -> bool {
        self.0.contains(&true)
    }
    fn lane(self, i: usize) -> bool {
        self.0[i]
    }
}

impl<const W: usize> Tally<W> {
    /// f lane by lane, counted as one operation of `kind`.
    fn map(self, kind: usize, f: impl Fn(f64) -> f64) -> Self {
        tick(kind);
        Tally(self.0.map(f))
    }
    fn zip(self, o: Self, kind: usize, f: impl Fn(f64, f64) -> f64) -> Self {
        tick(kind);
        Tally(std::array::from_fn(|i| f(self.0[i], o.0[i])))
    }
    fn test(self, o: Self, f: impl Fn(f64, f64) -> bool) -> TallyMask<W> {
        tick(CMP);
        TallyMask(std::array::from_fn(|i| f(self.0[i], o.0[i])))
    }
}

macro_rules! counted {
    ($tr:ident, $f:ident, $kind:expr, $op:tt) => {
        impl<const W: usize> $tr for Tally<W> {
            type Output = Tally<W>;
            fn $f(self, o: Self) -> Self {
                self.zip(o, $kind, |a, b| a $op b)
            }
        }
    };
}
counted!(Add, add, ADD, +);
counted!(Sub, sub, ADD, -);
counted!(Mul, mul, MUL, *);
counted!(Div, div, DIV, /);

impl<const W: usize> Neg for Tally<W> {
    type Output = Tally<W>;
    fn neg(self) -> Self {
        self.map(SIGN, |a| -a)
    }
}

impl<const W: usize> Simd for Tally<W> {
    const W: usize = W;
    type M = TallyMask<W>;
    fn splat(x: f64) -> Self {
        Tally([x; W])
    }
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Tally(std::array::from_fn(f))
    }
    fn lane(self, i: usize) -> f64 {
        self.0[i]
    }
    fn set_lane(&mut self, i: usize, x: f64) {
        self.0[i] = x;
    }
    fn sqrt(self) -> Self {
        self.map(SQRT, f64::sqrt)
    }
    fn abs(self) -> Self {
        self.map(SIGN, f64::abs)
    }
    fn mul_add(self, a: Self, b: Self) -> Self {
        tick(FMA);
        Tally(std::array::from_fn(|i| self.0[i].mul_add(a.0[i], b.0[i])))
    }
    fn pos(self) -> Self {
        self.map(MAX, Simd::pos)
    }
    fn greater(self, o: Self) -> Self {
        self.zip(o, MAX, Simd::greater)
    }
    fn max(self, o: Self) -> Self {
        self.zip(o, MAX, f64::max)
    }
    fn gt(self, o: Self) -> TallyMask<W> {
        self.test(o, |a, b| a > b)
    }
    fn lt(self, o: Self) -> TallyMask<W> {
        self.test(o, |a, b| a < b)
    }
    fn ge(self, o: Self) -> TallyMask<W> {
        self.test(o, |a, b| a >= b)
    }
    fn le(self, o: Self) -> TallyMask<W> {
        self.test(o, |a, b| a <= b)
    }
    fn eq(self, o: Self) -> TallyMask<W> {
        self.test(o, |a, b| a == b)
    }
    fn ne(self, o: Self) -> TallyMask<W> {
        self.test(o, |a, b| a != b)
    }
    fn is_finite(self) -> TallyMask<W> {
        tick(CMP);
        TallyMask(self.0.map(f64::is_finite))
    }
    fn select(m: TallyMask<W>, a: Self, b: Self) -> Self {
        tick(SEL);
        Tally(std::array::from_fn(
            |i| if m.0[i] { a.0[i] } else { b.0[i] },
        ))
    }
    fn keep(m: TallyMask<W>, a: Self) -> Self {
        tick(SEL);
        Tally(std::array::from_fn(|i| if m.0[i] { a.0[i] } else { 0.0 }))
    }
}

/// The vectors' contact law, branch-free, as every vector kernel runs it.
impl<const W: usize> ContactLaw for Tally<W> {}

/// The operations of the time loop of the samples `ps` side by side on [`Tally`] of W
/// lanes (`ps.len() == W`), and each one's W̄ (W; None when it failed): the kernel the
/// vector lanes run (one support and a ring: the φc = 1 form when every φc is 1;
/// otherwise the kernel of several supports and faces).
fn counted_lanes<const W: usize>(ps: &[&Params]) -> ([u64; KINDS], Vec<Option<f64>>) {
    let opts = &Options::default();
    take();
    let out = if super::multi::needed(ps[0]) {
        super::multi::lanes::<Tally<W>, NoHistory, false>(ps, opts, &mut NoHistory)
    } else if unit_phi_c(ps) {
        lanes::<Tally<W>, NoHistory, false, true>(ps, opts, &mut NoHistory)
    } else {
        lanes::<Tally<W>, NoHistory, false, false>(ps, opts, &mut NoHistory)
    };
    let counts = take();
    let wbar = out
        .into_iter()
        .map(|r| r.ok().map(|r| r.outputs.wbar_w))
        .collect();
    (counts, wbar)
}

/// [`counted_lanes`] for a group of 1, 2, 4, 8 or 16 samples (the lane kernels' widths);
/// None for another size.
fn counted_run(ps: &[&Params]) -> Option<([u64; KINDS], Vec<Option<f64>>)> {
    Some(match ps.len() {
        1 => counted_lanes::<1>(ps),
        2 => counted_lanes::<2>(ps),
        4 => counted_lanes::<4>(ps),
        8 => counted_lanes::<8>(ps),
        16 => counted_lanes::<16>(ps),
        _ => return None,
    })
}

/// Vector operations per time step of the time loop of the samples `group` side by side
/// in one group of lanes (1, 2, 4, 8 or 16 of them, one time grid), as a vector kernel of
/// that width runs them — which is the operations per step per sample of the lane
/// kernels, one vector operation stepping every lane: the samples shortened to `steps`
/// and to 3 × `steps` time steps (each one's averaging window the same share of its run),
/// the difference of the two counts over the difference of the steps, which leaves out
/// what is done once (the set-up, the first forces, the results). None for another group
/// size or when a sample fails within the steps.
pub fn per_step(group: &[Params], steps: usize) -> Option<Ops> {
    let at = |n: usize| {
        let qs: Vec<Params> = group
            .iter()
            .map(|p| {
                let mut q = p.clone();
                let t = n as f64 * q.time.dt;
                q.time.t_avg *= t / q.time.t_end;
                q.time.t_end = t;
                q
            })
            .collect();
        let refs: Vec<&Params> = qs.iter().collect();
        let steps = refs.first()?.time.steps().0;
        let (counts, wbar) = counted_run(&refs)?;
        wbar.iter().all(Option::is_some).then_some((steps, counts))
    };
    let (s0, c0) = at(steps.max(1))?;
    let (s1, c1) = at(3 * steps.max(1))?;
    let d = |k: usize| c1[k].saturating_sub(c0[k]) as f64 / s1.saturating_sub(s0).max(1) as f64;
    Some(Ops {
        fma: d(FMA),
        mul: d(MUL),
        add: d(ADD),
        div: d(DIV),
        sqrt: d(SQRT),
        compare: d(CMP),
        select: d(SEL),
        max: d(MAX),
        sign: d(SIGN),
        mask: d(MASK),
    })
}

/// The least time per step per sample (ns) that `multiply_ops` multiplications and fused
/// multiply-adds per step per sample take on a lane kernel of `lanes` samples per vector
/// when the machine retires `fma_per_ns` vector fused multiply-adds per nanosecond on one
/// thread: each vector operation does one step of `lanes` samples.
pub fn floor_ns(multiply_ops: f64, fma_per_ns: f64, lanes: usize) -> f64 {
    multiply_ops / (fma_per_ns * lanes.max(1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's case 1 at its nominal point with its first two modes (φc ≠ 1).
    fn nominal() -> Params {
        let mut p = super::super::stats::tests::paper_like();
        let w = 2.0 * std::f64::consts::PI * 96.0;
        let mut second = p.basis.modes[0];
        second.f_hz = 96.0;
        second.m_kg = 0.45;
        second.k_n_per_m = 0.45 * w * w;
        second.xi = 0.0142;
        second.phi_contact = 0.99269;
        second.phi_drive = -0.07989;
        p.basis.modes[0].phi_contact = 0.45525;
        p.basis.modes.push(second);
        p
    }

    /// The instrument: each operation of the lane type is counted once, under its kind,
    /// however many lanes (an expression with a known count of each kind).
    #[test]
    fn each_operation_is_counted_once_under_its_kind() {
        fn expression<V: Simd>() -> f64 {
            let (x, y, z) = (V::splat(2.0), V::splat(3.0), V::splat(-1.0));
            let a = x.mul_add(y, z); // fma
            let b = (x * y) / z; // mul, div
            let c = (a + b) - x; // 2 add
            let d = (-c).abs().sqrt(); // 2 sign, sqrt
            let m = (x.gt(y) & !y.lt(z)) | x.eq(x); // 3 compare, 3 mask
            let e = V::select(m, d, V::keep(z.is_finite(), c)); // 2 select, 1 compare
            let f = e.pos().greater(x).max(y); // 3 max
            f.lane(0)
        }
        // by kind: fma, mul, add, div, sqrt, compare, select, max, sign, mask
        let want = [1, 1, 2, 1, 1, 4, 2, 3, 2, 3];
        take();
        assert_eq!(expression::<Tally<1>>(), expression::<f64>());
        assert_eq!(take(), want);
        assert_eq!(expression::<Tally<8>>(), expression::<f64>());
        assert_eq!(take(), want);
    }

    /// A run on the counting type is the scalar reference's run bit for bit (it does the
    /// same operations), and every kind the kernel uses is counted.
    #[test]
    fn a_counted_run_is_the_reference_run() {
        let mut p = nominal();
        p.time.t_end = 0.05;
        p.time.t_avg = 0.02;
        let (counts, wbar) = counted_run(&[&p]).unwrap();
        let reference = crate::dynamics::simulate(&p, &Options::default(), &mut NoHistory)
            .unwrap()
            .outputs
            .wbar_w;
        assert_eq!(wbar[0].map(f64::to_bits), Some(reference.to_bits()));
        // four lanes: each lane its own sample's reference run, and the same count (the
        // ring's kernel is branch-free: one vector operation for every lane)
        let mut q = p.clone();
        q.friction.mu_d *= 0.8;
        let (counts4, wbar4) = counted_run(&[&p, &q, &p, &q]).unwrap();
        let other = crate::dynamics::simulate(&q, &Options::default(), &mut NoHistory)
            .unwrap()
            .outputs
            .wbar_w;
        assert_eq!(wbar4[1].map(f64::to_bits), Some(other.to_bits()));
        assert_eq!(wbar4[2].map(f64::to_bits), Some(reference.to_bits()));
        assert_eq!(counts4, counts);
        assert!(counted_run(&[&p, &q, &p]).is_none());
        for k in [FMA, MUL, ADD, DIV, SQRT, CMP, SEL, MAX, SIGN, MASK] {
            assert!(counts[k] > 0, "kind {k}: {counts:?}");
        }
    }

    /// Each mode adds, per step and per direction, what the kernel's documentation counts
    /// (module `kernel`, Integrator; `pass_dir`): the kick, two fused operations; the exact
    /// flow, two products and two fused operations; the contact point's two sums, two
    /// fused operations (two additions when every φc is 1). So a second mode adds 4
    /// multiplications and 12 fused operations per step (8 and 4 additions with φc = 1),
    /// exactly, and nothing else.
    #[test]
    fn a_mode_costs_what_the_integrator_counts() {
        let mut one = nominal();
        one.basis.modes.truncate(1);
        let mut two = nominal();
        two.basis.modes.truncate(2);
        let a = per_step(std::slice::from_ref(&one), 200).unwrap();
        let b = per_step(std::slice::from_ref(&two), 200).unwrap();
        let d = |x: f64, y: f64| y - x;
        assert_eq!(d(a.mul, b.mul), 4.0, "{a:?} {b:?}");
        assert_eq!(d(a.fma, b.fma), 12.0, "{a:?} {b:?}");
        for (x, y) in [
            (a.add, b.add),
            (a.div, b.div),
            (a.sqrt, b.sqrt),
            (a.compare, b.compare),
            (a.select, b.select),
            (a.max, b.max),
            (a.sign, b.sign),
            (a.mask, b.mask),
        ] {
            assert_eq!(x, y, "{a:?} {b:?}");
        }
        // φc = 1 (the `contact` normalisation): the sums are additions
        let unit = |mut p: Params| {
            for m in &mut p.basis.modes {
                m.phi_contact = 1.0;
            }
            p
        };
        let a = per_step(&[unit(one)], 200).unwrap();
        let b = per_step(&[unit(two)], 200).unwrap();
        assert_eq!((d(a.mul, b.mul), d(a.fma, b.fma)), (4.0, 8.0));
        assert_eq!(d(a.add, b.add), 4.0);
        // one ring: one square root and one division per step
        assert_eq!((a.sqrt, a.div), (1.0, 1.0), "{a:?}");
    }

    /// The floor: operations over the rate times the lanes.
    #[test]
    fn the_floor_is_operations_over_rate_and_lanes() {
        assert_eq!(floor_ns(120.0, 6.0, 4), 5.0);
        assert_eq!(floor_ns(120.0, 6.0, 8), 2.5);
    }
}
