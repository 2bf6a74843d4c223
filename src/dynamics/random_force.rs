//! A stationary Gaussian random force of a given one-sided power spectral density, for a
//! shaker's random drive (issue 32; docs/MODEL.md §2.2a): the spectral representation of
//! Shinozuka & Deodatis (1991, "Simulation of stochastic processes by spectral
//! representation", Appl. Mech. Rev. 44(4)), with a jittered frequency per line.
//!
//! # Equations
//! The band [f_lo, f_hi] of the PSD S(f) (N²/Hz) is cut into K bins of equal ratio,
//! e_k = f_lo (f_hi/f_lo)^(k/K); line k has a frequency drawn uniformly in its bin, a
//! phase drawn uniformly in [0, 2π), and the amplitude of the bin's power:
//! ```text
//!   F(t) = Σ_k a_k cos(2π f_k t + φ_k),   f_k = e_k + u_k (e_{k+1} − e_k),
//!   a_k  = √(2 S(f_k) (e_{k+1} − e_k)) / G(f_k),   G(f) = sinc²(f h) / sinc²(f dt)
//! ```
//! Each realisation's power is Σ a_k² G(f_k)² / 2 = Σ S(f_k) Δe_k, whose mean over
//! the draws of u_k is ∫ S df exactly (for a flat band every draw gives it); the mean of
//! any response power Σ S(f_k)|H(f_k)|² Δe_k is ∫ S |H|² df, for any K. The process is
//! Gaussian as K grows (a sum of independent phases); a lightly damped mode sees few lines
//! in its half-power band when K is small, and its response then varies from one
//! realisation to the next more than a Gaussian process's would over the same window.
//!
//! # Time grid
//! The lines are summed on a coarse grid t_j = j h, h = M dt (M = the largest whole
//! number with h ≤ 1/(8 f_hi), at least 1) and the force is interpolated linearly in
//! between, one fused multiply-add per step and direction. Linear interpolation passes a
//! line of frequency f with gain sinc²(f h) (sinc x = sin πx / πx: the transform of the
//! hat function) plus images at multiples of 1/h ± f below 0.2 % in amplitude
//! (sinc²(7/8) at f h = 1/8); on the fine grid the kernel sees, the gain is exactly the
//! triangle filter's G(f) = sinc²(f h) / sinc²(f dt) (1 at M = 1, where no interpolation
//! happens); the amplitudes above divide G out. A study's frequencies are at most
//! 1/(8 dt) (checked), so that M ≥ 1 always meets h ≤ 1/(8 f_hi). Each line's phase
//! advances on the coarse grid by a rotation recurrence, recomputed exactly every 1024
//! coarse steps (as [`super::drive::Oscillator`]). Memory per sample: 7 numbers per line
//! and direction (frequency, phase, amplitude, the rotation and its step), whatever the
//! duration.
//!
//! A realisation is a pure function of (`seed`, `stream`) (the caller's key: the study's
//! seed, and the case and sample), through [`crate::rng::stream`]; every lane kernel does
//! the same operations lane by lane, so each lane is, bit for bit, its sample alone.

use super::simd::Simd;
use serde::Serialize;

/// A one-sided power spectral density of force (N²/Hz).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Psd {
    /// Flat between `lo_hz` and `hi_hz` with total rms `rms_n` (N): S = rms² / (hi − lo).
    Band {
        /// Lower band edge (Hz, above 0).
        lo_hz: f64,
        /// Upper band edge (Hz, above `lo_hz`).
        hi_hz: f64,
        /// RMS of the force over the band (N).
        rms_n: f64,
    },
    /// A table of (f (Hz), S (N²/Hz)), f increasing and S above 0, interpolated log-log
    /// (a straight line between two points on log axes); 0 outside the table.
    Table(Vec<(f64, f64)>),
}

impl Psd {
    /// The frequencies it spans (Hz).
    pub fn range(&self) -> (f64, f64) {
        match self {
            Psd::Band { lo_hz, hi_hz, .. } => (*lo_hz, *hi_hz),
            Psd::Table(t) => (
                t.first().map_or(0.0, |p| p.0),
                t.last().map_or(0.0, |p| p.0),
            ),
        }
    }

    /// S(f) (N²/Hz); 0 outside the range.
    pub fn density(&self, f: f64) -> f64 {
        let (lo, hi) = self.range();
        if !(f >= lo && f <= hi) {
            return 0.0;
        }
        match self {
            Psd::Band { rms_n, .. } => rms_n * rms_n / (hi - lo),
            Psd::Table(t) if t.len() < 2 => 0.0,
            Psd::Table(t) => {
                let i = t.partition_point(|p| p.0 <= f).clamp(1, t.len() - 1);
                let ((f1, s1), (f2, s2)) = (t[i - 1], t[i]);
                let b = (s2 / s1).ln() / (f2 / f1).ln();
                s1 * (f / f1).powf(b)
            }
        }
    }

    /// ∫ S df over [a, b] (N²), exact for both forms (a power law per table segment).
    pub fn band_variance(&self, a: f64, b: f64) -> f64 {
        let (lo, hi) = self.range();
        let (a, b) = (a.max(lo), b.min(hi));
        if b.partial_cmp(&a) != Some(std::cmp::Ordering::Greater) {
            return 0.0;
        }
        match self {
            Psd::Band { .. } => self.density(0.5 * (a + b)) * (b - a),
            Psd::Table(t) => t
                .windows(2)
                .map(|w| {
                    let ((f1, s1), (f2, s2)) = (w[0], w[1]);
                    let (x1, x2) = (f1.max(a), f2.min(b));
                    if x2.partial_cmp(&x1) != Some(std::cmp::Ordering::Greater) {
                        return 0.0;
                    }
                    let e = (s2 / s1).ln() / (f2 / f1).ln() + 1.0;
                    // ∫ s1 (f/f1)^(e−1) df = s1 f1 [(f/f1)^e]/e, or s1 f1 ln(f/f1) at e = 0
                    if e.abs() < 1e-12 {
                        s1 * f1 * (x2 / x1).ln()
                    } else {
                        s1 * f1 / e * ((x2 / f1).powf(e) - (x1 / f1).powf(e))
                    }
                })
                .sum(),
        }
    }

    /// ∫ f² S df over the whole range (N²·Hz²), exact for both forms: for a band
    /// S (hi³ − lo³)/3; per table segment, with S = s1 (f/f1)^b,
    /// ∫ f² S df = s1 f1³ [(f/f1)^(b+3)]/(b+3) (s1 f1³ ln(f2/f1) at b = −3).
    pub fn moment2(&self) -> f64 {
        match self {
            Psd::Band { lo_hz, hi_hz, .. } => {
                let (lo, hi) = (*lo_hz, *hi_hz);
                if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
                    return 0.0;
                }
                self.density(0.5 * (lo + hi)) * (hi.powi(3) - lo.powi(3)) / 3.0
            }
            Psd::Table(t) => t
                .windows(2)
                .map(|w| {
                    let ((f1, s1), (f2, s2)) = (w[0], w[1]);
                    let e = (s2 / s1).ln() / (f2 / f1).ln() + 3.0;
                    if e.abs() < 1e-12 {
                        s1 * f1.powi(3) * (f2 / f1).ln()
                    } else {
                        s1 * f1.powi(3) / e * ((f2 / f1).powf(e) - 1.0)
                    }
                })
                .sum(),
        }
    }

    /// ∫ S df over the whole range (N²): the force's variance.
    pub fn variance(&self) -> f64 {
        let (lo, hi) = self.range();
        self.band_variance(lo, hi)
    }
}

/// A random drive: the PSD of each direction (None: no force along it), the coherence
/// γ of x and y (0: independent), and the number of lines per direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RandomSpec {
    /// PSD of F_x.
    pub x: Option<Psd>,
    /// PSD of F_y.
    pub y: Option<Psd>,
    /// Lines K per direction.
    pub lines: usize,
    /// Coherence γ ∈ [0, 1] of F_x and F_y (the magnitude-squared coherence is γ² at every
    /// frequency); used only when both directions are given over the same range.
    pub coherence: f64,
}

impl RandomSpec {
    /// The highest frequency of either direction (Hz).
    pub fn f_hi(&self) -> f64 {
        [&self.x, &self.y]
            .into_iter()
            .flatten()
            .map(|p| p.range().1)
            .fold(0.0, f64::max)
    }

    /// Whether the y force is [`coherent`] with the x force: γ > 0 and both directions
    /// given over the same range.
    pub fn is_coherent(&self) -> bool {
        match (&self.x, &self.y) {
            (Some(x), Some(y)) => self.coherence > 0.0 && x.range() == y.range(),
            _ => false,
        }
    }

    /// The time grid a realisation on step `dt` has: (M, lines of F_x, lines of F_y);
    /// samples side by side in the lane kernels must have the same.
    pub fn structure(&self, dt: f64) -> (usize, usize, usize) {
        let k = self.lines.max(1);
        let nx = if self.x.is_some() { k } else { 0 };
        let ny = match &self.y {
            None => 0,
            Some(_) if self.is_coherent() && self.coherence.min(1.0) >= 1.0 => k,
            Some(_) if self.is_coherent() => 2 * k,
            Some(_) => k,
        };
        (self.coarse_every(dt), nx, ny)
    }

    /// Fine steps per coarse step, M: the largest with M dt ≤ 1/(8 f_hi), at least 1.
    pub fn coarse_every(&self, dt: f64) -> usize {
        let f = self.f_hi();
        if f > 0.0 {
            ((1.0 / (8.0 * f * dt)).floor() as usize).max(1)
        } else {
            1
        }
    }
}

/// One line of the sum: frequency (Hz), amplitude (N, the interpolation's gain divided
/// out), phase at t = 0 (rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Line {
    /// f_k (Hz).
    pub f_hz: f64,
    /// a_k (N).
    pub amp_n: f64,
    /// φ_k (rad).
    pub phase_rad: f64,
}

/// sinc x = sin(πx)/(πx), 1 at 0.
fn sinc(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else {
        let px = std::f64::consts::PI * x;
        px.sin() / px
    }
}

/// The gain of the linear interpolation between coarse times h = M dt as the kernel sees
/// it, on the fine grid of step dt: the triangle filter's sinc²(f h) / sinc²(f dt) (the
/// squared Dirichlet kernel over M: 1 at M = 1, where the fine force is the sum itself;
/// sinc²(f h) as M grows).
pub fn interpolation_gain(f: f64, h: f64, dt: f64) -> f64 {
    let (a, b) = (sinc(f * h), sinc(f * dt));
    (a * a) / (b * b)
}

/// The K lines of `psd` for coarse step `h` on the fine grid `dt`, drawn from `rng`
/// (module documentation; the gain divided out is [`interpolation_gain`]).
pub fn lines(
    psd: &Psd,
    k: usize,
    (h, dt): (f64, f64),
    rng: &mut rand_chacha::ChaCha20Rng,
) -> Vec<Line> {
    let (lo, hi) = psd.range();
    let k = k.max(1);
    let edge = |i: usize| lo * (hi / lo).powf(i as f64 / k as f64);
    (0..k)
        .map(|i| {
            let (e0, e1) = (edge(i), if i + 1 == k { hi } else { edge(i + 1) });
            let u = crate::rng::open01(rng);
            let phase = std::f64::consts::TAU * crate::rng::open01(rng);
            let f = e0 + u * (e1 - e0);
            Line {
                f_hz: f,
                amp_n: (2.0 * psd.density(f) * (e1 - e0)).sqrt() / interpolation_gain(f, h, dt),
                phase_rad: phase,
            }
        })
        .collect()
}

/// One sample's random force: its lines in x and y on the grid of step `dt`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RandomForce {
    /// Lines of F_x (empty: no force along x).
    pub x: Vec<Line>,
    /// Lines of F_y.
    pub y: Vec<Line>,
    /// Fine steps per coarse step M.
    pub every: usize,
    /// Fine time step (s).
    pub dt: f64,
}

impl RandomForce {
    /// The realisation of `spec` keyed by (`seed`, `stream`) on the grid of step `dt`:
    /// the x lines drawn first, then the y lines, from one stream; with a coherence γ > 0
    /// the y force is [`coherent`]'s.
    pub fn new(spec: &RandomSpec, dt: f64, seed: u64, stream: u64) -> Self {
        let every = spec.coarse_every(dt);
        let h = every as f64 * dt;
        let mut rng = crate::rng::stream(seed, "random-drive", stream);
        let mut draw = |p: &Option<Psd>| {
            p.as_ref()
                .map(|p| lines(p, spec.lines, (h, dt), &mut rng))
                .unwrap_or_default()
        };
        let x = draw(&spec.x);
        let mut y = draw(&spec.y);
        if let (Some(px), Some(py)) = (&spec.x, &spec.y)
            && spec.is_coherent()
        {
            y = coherent(spec.coherence, &x, px, py, &y);
        }
        RandomForce { x, y, every, dt }
    }

    /// The realisation of `spec` for a sample's key ([`RandomKey`]).
    pub fn of(spec: &RandomSpec, dt: f64, key: &RandomKey) -> Self {
        let (seed, stream) = key.seed_and_stream();
        Self::new(spec, dt, seed, stream)
    }

    /// The force (F_x, F_y) at the first `n` grid times t = 0, dt, … (N), by the scalar
    /// form of the lane generator.
    pub fn history(&self, n: usize) -> Vec<(f64, f64)> {
        let mut g = RandomLanes::<f64>::new(|_| self);
        (0..n)
            .map(|_| {
                let f = g.force();
                g.advance();
                f
            })
            .collect()
    }
}

/// The y lines of coherence γ with the x lines `x` (docs/MODEL.md §2.2a): the x lines'
/// frequencies and phases with y's amplitudes scaled by γ, then y's own independent lines
/// `own` scaled by √(1 − γ²):
/// ```text
///   F_y = γ Σ_k b_k cos(2π f_k t + φ_k) + √(1 − γ²) Σ_k b'_k cos(2π f'_k t + φ'_k),
///   b_k = a_k √(S_y(f_k) / S_x(f_k))
/// ```
/// (the same bins, as the two ranges are equal). Per bin, the cross-spectrum is
/// γ a_k b_k / 2 and the y power (γ² + 1 − γ²) b_k² / 2, so the coherence
/// |S_xy|² / (S_xx S_yy) is γ² at every frequency, the y PSD is S_y, and for equal PSDs
/// the correlation coefficient of F_x and F_y is γ. γ = 1: the coherent lines only.
pub fn coherent(gamma: f64, x: &[Line], px: &Psd, py: &Psd, own: &[Line]) -> Vec<Line> {
    let g = gamma.min(1.0);
    let rest = (1.0 - g * g).max(0.0).sqrt();
    let mut y: Vec<Line> = x
        .iter()
        .map(|l| {
            let (sx, sy) = (px.density(l.f_hz), py.density(l.f_hz));
            let ratio = if sx > 0.0 { (sy / sx).sqrt() } else { 0.0 };
            Line {
                amp_n: g * l.amp_n * ratio,
                ..*l
            }
        })
        .collect();
    if rest > 0.0 {
        y.extend(own.iter().map(|l| Line {
            amp_n: rest * l.amp_n,
            ..*l
        }));
    }
    y
}

/// What a sample's realisation is keyed by: the study's seed, its case, its sample index
/// and the realisation of that sample (0 until a case runs several per parameter set).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct RandomKey {
    /// The study's `sampling.seed`.
    pub seed: u64,
    /// The case's key ([`case_key`] of its name).
    pub case: u64,
    /// The sample's index in the case's design.
    pub sample: u64,
    /// The realisation of the sample's parameter set (0).
    pub realisation: u64,
}

/// SplitMix64's finaliser of one word.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl RandomKey {
    /// The [`crate::rng::stream`] seed and stream of the realisation: the seed mixed with
    /// the case and the realisation (one SplitMix64 finaliser after each), the stream the
    /// sample index. A pure function of the key: the same lines whatever thread, shard or
    /// lane width computes them.
    pub fn seed_and_stream(&self) -> (u64, u64) {
        let s = mix(mix(self.seed ^ mix(self.case)) ^ self.realisation);
        (s, self.sample)
    }
}

/// A case's key for [`RandomKey::case`]: FNV-1a of its name (the same whatever order the
/// study lists its cases in).
pub fn case_key(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

/// One line of every lane, as the loop carries it.
#[derive(Debug, Clone, Copy)]
struct LineLanes<V: Simd> {
    omega_h: V,
    phase: V,
    amp: V,
    cos: V,
    sin: V,
    cos_step: V,
    sin_step: V,
}

/// One direction's lines of every lane and its two coarse values.
#[derive(Debug, Clone)]
struct DirLanes<V: Simd> {
    lines: Vec<LineLanes<V>>,
    /// F at the coarse times t_j and t_{j+1}.
    f0: V,
    f1: V,
}

impl<V: Simd> DirLanes<V> {
    fn new(ls: &[&[Line]], h: f64) -> Self {
        let n = ls[0].len();
        let lines: Vec<LineLanes<V>> = (0..n)
            .map(|k| {
                let f = |g: &dyn Fn(&Line) -> f64| V::from_fn(|i| g(&ls[i][k]));
                let omega_h = f(&|l| std::f64::consts::TAU * l.f_hz * h);
                let (s, c) = (f(&|l| l.phase_rad.sin()), f(&|l| l.phase_rad.cos()));
                LineLanes {
                    omega_h,
                    phase: f(&|l| l.phase_rad),
                    amp: f(&|l| l.amp_n),
                    cos: c,
                    sin: s,
                    cos_step: f(&|l| (std::f64::consts::TAU * l.f_hz * h).cos()),
                    sin_step: f(&|l| (std::f64::consts::TAU * l.f_hz * h).sin()),
                }
            })
            .collect();
        let zero = V::splat(0.0);
        let mut d = DirLanes {
            lines,
            f0: zero,
            f1: zero,
        };
        d.f1 = d.sum();
        d
    }

    /// Σ a_k cos θ_k, fused, in line order.
    #[inline(always)]
    fn sum(&self) -> V {
        let mut s = V::splat(0.0);
        for l in &self.lines {
            s = l.amp.mul_add(l.cos, s);
        }
        s
    }

    /// Every line to coarse time index `j` (rotation, or exactly every 1024), and the
    /// coarse values moved on: f0 ← f1, f1 ← F(t_j).
    #[inline(always)]
    fn coarse(&mut self, j: u64) {
        self.f0 = self.f1;
        self.lines_to(j);
    }

    /// Every line to coarse time index `j` (rotation, or exactly every 1024) and
    /// f1 ← F(t_j).
    #[inline(always)]
    fn lines_to(&mut self, j: u64) {
        if j.is_multiple_of(1024) {
            exact(&mut self.lines, j);
        } else {
            for l in &mut self.lines {
                let c = l.cos.mul_add(l.cos_step, -(l.sin * l.sin_step));
                let s = l.sin.mul_add(l.cos_step, l.cos * l.sin_step);
                l.cos = c;
                l.sin = s;
            }
        }
        self.f1 = self.sum();
    }
}

/// Every line of every lane at coarse index `j`, exactly (sin and cos of its phase): out
/// of the hot loop (a rare call, its vector values not kept in registers around it).
#[cold]
#[inline(never)]
fn exact<V: Simd>(lines: &mut [LineLanes<V>], j: u64) {
    for l in lines {
        for i in 0..V::W {
            let th = l.omega_h.lane(i).mul_add(j as f64, l.phase.lane(i));
            let (s, c) = th.sin_cos();
            l.cos.set_lane(i, c);
            l.sin.set_lane(i, s);
        }
    }
}

/// [`RandomForce`]s of [`Simd::W`] samples side by side (lane i: sample i), on one grid
/// (every sample the same dt, M and line counts).
#[derive(Debug, Clone)]
pub(crate) struct RandomLanes<V: Simd> {
    x: DirLanes<V>,
    y: DirLanes<V>,
    every: usize,
    inv_every: f64,
    /// Fine step index within the coarse step, and the coarse index of `f0`.
    r: usize,
    j: u64,
    /// f1 is owed ([`Self::advance`] reached a coarse time).
    owed: bool,
}

impl<V: Simd> RandomLanes<V> {
    /// The random forces of the samples `ps` (lane i: `ps[i]`, each its own key's
    /// realisation) on the grid of step `dt`, None when the drive is not random (a batch's
    /// lanes are all random or none: [`super::dispatch`] groups them so, with the same
    /// [`RandomSpec::structure`]). Allocated here, before the time loop.
    pub fn of(ps: &[&super::Params], dt: f64) -> Option<Self> {
        let rs: Vec<&super::params::RandomParams> =
            ps.iter().map(|p| p.drive.random()).collect::<Option<_>>()?;
        let fs: Vec<RandomForce> = rs
            .iter()
            .map(|r| RandomForce::of(&r.spec, dt, &r.key))
            .collect();
        Some(Self::new(|i| &fs[i]))
    }

    /// The generators of `force(i)` (lane i), at t = 0.
    pub fn new<'a>(force: impl Fn(usize) -> &'a RandomForce) -> Self {
        let fs: Vec<&RandomForce> = (0..V::W).map(force).collect();
        let every = fs[0].every;
        let h = every as f64 * fs[0].dt;
        let xs: Vec<&[Line]> = fs.iter().map(|f| &f.x[..]).collect();
        let ys: Vec<&[Line]> = fs.iter().map(|f| &f.y[..]).collect();
        let mut g = RandomLanes {
            x: DirLanes::new(&xs, h),
            y: DirLanes::new(&ys, h),
            every,
            inv_every: 1.0 / every as f64,
            r: 0,
            j: 0,
            owed: false,
        };
        // f1 holds F(t_0); move on so that f0 = F(t_0), f1 = F(t_1)
        g.x.coarse(1);
        g.y.coarse(1);
        g
    }

    /// Move to the next fine grid time, without the lines' update. At a coarse time t_j
    /// (r = 0) the force is f0 =
    /// F(t_j), which the step before held as f1: f0 ← f1, and f1 (F(t_{j+1})) is owed to
    /// [`Self::catch_up`] before the next step. Until then f1 = f0, so that [`Self::force`]
    /// is f0 exactly.
    #[inline(always)]
    fn step(&mut self) {
        self.r += 1;
        if self.r == self.every {
            self.r = 0;
            self.j += 1;
            self.x.f0 = self.x.f1;
            self.y.f0 = self.y.f1;
            self.owed = true;
        }
    }

    /// Move to the next fine grid time and catch up at once ([`Self::step`], then
    /// [`Self::catch_up`]), as the kernels and the generator alone do. (Taking the lines'
    /// update out of the kernels' inner loop, between runs of fine steps, was measured
    /// and undone: no gain on AVX2 or AVX-512, +14 % on the scalar kernel.)
    #[inline(always)]
    pub fn advance(&mut self) {
        self.step();
        self.catch_up();
    }

    /// The lines moved on to the coarse time after the current one and f1 = F(t_{j+1}),
    /// when [`Self::step`] owes it (else nothing).
    #[inline(always)]
    fn catch_up(&mut self) {
        if self.owed {
            self.owed = false;
            self.x.lines_to(self.j + 1);
            self.y.lines_to(self.j + 1);
        }
    }

    /// (F_x, F_y) at the current grid time (N): F(t_j) + (F(t_{j+1}) − F(t_j)) r/M.
    #[inline(always)]
    pub fn force(&self) -> (V, V) {
        let w = V::splat(self.r as f64 * self.inv_every);
        (
            (self.x.f1 - self.x.f0).mul_add(w, self.x.f0),
            (self.y.f1 - self.y.f0).mul_add(w, self.y.f0),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn band() -> Psd {
        Psd::Band {
            lo_hz: 5.0,
            hi_hz: 40.0,
            rms_n: 2.0,
        }
    }

    /// The second spectral moment in closed form against a midpoint rule on 2^16 bins of
    /// equal ratio (the rule's error is below 1e-8 here), for a band and a table with a
    /// rising, a falling and a b = −3 segment.
    #[test]
    fn second_moments_are_the_integrals() {
        let table = Psd::Table(vec![
            (5.0, 1e-3),
            (20.0, 4e-2),
            (40.0, 4e-2 / 8.0),
            (80.0, 1e-4),
        ]);
        for p in [band(), table] {
            let (lo, hi) = p.range();
            let n = 1 << 16;
            let mut m2 = 0.0;
            for i in 0..n {
                let a = lo * (hi / lo).powf(i as f64 / n as f64);
                let b = lo * (hi / lo).powf((i + 1) as f64 / n as f64);
                let f = 0.5 * (a + b);
                m2 += f * f * p.density(f) * (b - a);
            }
            let rel = p.moment2() / m2 - 1.0;
            assert!(rel.abs() < 1e-6, "{p:?}: {rel:e}");
        }
    }

    /// The table's integral is the power law's, segment by segment (against a fine
    /// trapezoidal sum, 1e-6), and the band's is rms².
    #[test]
    fn variances_are_the_integrals() {
        assert!((band().variance() - 4.0).abs() < 1e-12);
        let t = Psd::Table(vec![(2.0, 0.5), (10.0, 0.05), (40.0, 0.05), (80.0, 0.001)]);
        let n = 400_000;
        let (lo, hi) = t.range();
        let dx = (hi - lo) / n as f64;
        let trap: f64 = (0..n)
            .map(|i| {
                let a = lo + i as f64 * dx;
                0.5 * (t.density(a) + t.density(a + dx)) * dx
            })
            .sum();
        assert!(
            (t.variance() - trap).abs() < 1e-6 * trap,
            "{} {trap}",
            t.variance()
        );
        // the log-log interpolation passes through the points
        assert!((t.density(10.0) - 0.05).abs() < 1e-15);
        assert_eq!(t.density(1.0), 0.0);
        assert_eq!(t.density(81.0), 0.0);
    }

    /// Lanes side by side are, bit for bit, each sample alone (across a resync), and a
    /// realisation depends only on its key.
    #[test]
    fn lanes_are_the_samples_alone() {
        let spec = RandomSpec {
            x: Some(band()),
            y: Some(Psd::Table(vec![(3.0, 0.2), (30.0, 0.01)])),
            lines: 16,
            coherence: 0.0,
        };
        let dt = 4e-4;
        let fs: Vec<RandomForce> = (0..2).map(|s| RandomForce::new(&spec, dt, 7, s)).collect();
        assert_eq!(fs[0], RandomForce::new(&spec, dt, 7, 0));
        assert_ne!(fs[0].x, fs[1].x);
        let n = 1024 * fs[0].every + 50;
        let alone: Vec<Vec<(f64, f64)>> = fs.iter().map(|f| f.history(n)).collect();
        let mut two = RandomLanes::<crate::dynamics::simd::X2<f64>>::new(|i| &fs[i]);
        for k in 0..n {
            let (x, y) = two.force();
            for (i, a) in alone.iter().enumerate() {
                assert_eq!(x.lane(i).to_bits(), a[k].0.to_bits(), "step {k} lane {i}");
                assert_eq!(y.lane(i).to_bits(), a[k].1.to_bits(), "step {k} lane {i}");
            }
            two.advance();
        }
    }

    /// At the coarse times the interpolation is the sum of the lines itself (to rounding),
    /// against the sum evaluated directly with cos.
    #[test]
    fn coarse_values_are_the_sum_of_lines() {
        let spec = RandomSpec {
            x: Some(band()),
            y: None,
            lines: 32,
            coherence: 0.0,
        };
        let f = RandomForce::new(&spec, 1e-4, 1, 3);
        let h = f.every as f64 * f.dt;
        let hist = f.history(5000 * f.every + 1);
        for j in [0usize, 1, 7, 1023, 1024, 1025, 4999] {
            let t = j as f64 * h;
            let direct: f64 =
                f.x.iter()
                    .map(|l| l.amp_n * (std::f64::consts::TAU * l.f_hz * t + l.phase_rad).cos())
                    .sum();
            let got = hist[j * f.every].0;
            assert!(
                (got - direct).abs() < 1e-9 * 4.0,
                "t_{j}: {got} vs {direct}"
            );
            assert_eq!(hist[j * f.every].1, 0.0);
        }
    }
}
