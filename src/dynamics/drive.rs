//! The drive force of one sample on the time grid (docs/MODEL.md §2.6–2.7).
//!
//! **Eccentric-mass generator** (paper eqs. 5–6, with the correction factor α of §3.2).
//! In the generator frame (u, v), rotated by β from (x, y):
//! ```text
//!   F_u = α (2π f)² r (m1 + m2) cos(2π f t)
//!   F_v = α (2π f)² r (m1 − m2) sin(2π f t)
//!   F_x = F_u cos β − F_v sin β,   F_y = F_u sin β + F_v cos β
//! ```
//! Units: kg, m, Hz, rad → N. The force is a fixed 2×2 matrix applied to the phase
//! (cos ωt, sin ωt): F_x = (A_u cos β) cos ωt − (A_v sin β) sin ωt,
//! F_y = (A_u sin β) cos ωt + (A_v cos β) sin ωt with A_u, A_v the amplitudes of F_u, F_v;
//! its four entries are computed once, and each component is one product and one fused
//! multiply-add per step.
//!
//! **Prescribed harmonic force** (a shaker): F_x = A_x cos(ωt + φ_x), F_y likewise, is the
//! same matrix with A cos(ωt + φ) = (A cos φ) cos ωt − (A sin φ) sin ωt: entries
//! A_x cos φ_x, −A_x sin φ_x, A_y cos φ_y, −A_y sin φ_y, so a one-harmonic drive runs the
//! generator's operations exactly. Each further harmonic of order h adds its own
//! rotation (cos, sin)(h ω t) and its own matrix, summed after the fundamental in the
//! study's order; a drive without them does no more than the generator does.

use super::params::{Component, DriveParams};
use super::simd::Simd;

/// F_x = xc cos θ + xs sin θ, F_y = yc cos θ + ys sin θ at the phase θ = ω t (N).
#[derive(Debug, Clone, Copy)]
struct Matrix {
    omega: f64,
    xc: f64,
    xs: f64,
    yc: f64,
    ys: f64,
}

impl Matrix {
    /// The matrix of A_x cos(ωt + φ_x), A_y cos(ωt + φ_y).
    fn harmonic(omega: f64, fx: &Component, fy: &Component) -> Self {
        let (sx, cx) = quadrant_sin_cos(fx.phase_rad);
        let (sy, cy) = quadrant_sin_cos(fy.phase_rad);
        Matrix {
            omega,
            xc: fx.amplitude_n * cx,
            xs: -(fx.amplitude_n * sx),
            yc: fy.amplitude_n * cy,
            ys: -(fy.amplitude_n * sy),
        }
    }

    #[inline]
    fn at(&self, c: f64, s: f64) -> (f64, f64) {
        (
            self.xc.mul_add(c, self.xs * s),
            self.yc.mul_add(c, self.ys * s),
        )
    }
}

/// (sin φ, cos φ), exact at the whole quadrants: a phase that is the nearest double to
/// k·π/2 (what 0°, ±90°, ±180°, ±270° become in radians) gives sine and cosine in
/// {−1, 0, 1} (libm's cos(π/2) is 6.1e-17, a force of 1e-16 N along an axis the study
/// wrote none in); any other phase libm's.
fn quadrant_sin_cos(phi: f64) -> (f64, f64) {
    let k = (phi / std::f64::consts::FRAC_PI_2).round();
    if k.abs() <= 4.0 && k * std::f64::consts::FRAC_PI_2 == phi {
        return match (k as i64).rem_euclid(4) {
            0 => (0.0, 1.0),
            1 => (1.0, 0.0),
            2 => (0.0, -1.0),
            _ => (-1.0, 0.0),
        };
    }
    phi.sin_cos()
}

/// The drive of one sample, ready to give its force at any time: the fundamental's
/// matrix and those of the further harmonics (none for the generator).
#[derive(Debug, Clone)]
pub struct Drive {
    base: Matrix,
    overtones: Vec<Matrix>,
    /// A measured history's replay (its force is this, the matrices zero).
    replay: Option<super::measured_force::Replay>,
}

impl Drive {
    /// The drive of the parameters `p`: for the generator its amplitudes, ω = 2π f, cos β,
    /// sin β; for a harmonic force each harmonic's matrix (ω_h = h ω).
    pub fn new(p: &DriveParams) -> Self {
        let tau = 2.0 * std::f64::consts::PI;
        match p {
            DriveParams::Eccentric(p) => {
                let (au, av) = p.amplitudes();
                let (sb, cb) = p.beta_rad.sin_cos();
                Drive {
                    base: Matrix {
                        omega: tau * p.f_hz,
                        xc: au * cb,
                        xs: -(av * sb),
                        yc: au * sb,
                        ys: av * cb,
                    },
                    overtones: Vec::new(),
                    replay: None,
                }
            }
            // a random force is the kernels' [`super::random_force::RandomLanes`], a
            // measured history their [`super::measured_force::ReplayLanes`]: the rotation
            // here is the zero matrix
            DriveParams::Random(_) | DriveParams::Measured(_) => Drive {
                base: Matrix {
                    omega: 0.0,
                    xc: 0.0,
                    xs: 0.0,
                    yc: 0.0,
                    ys: 0.0,
                },
                overtones: Vec::new(),
                replay: p.measured().and_then(|m| m.replay()),
            },
            DriveParams::Harmonic(h) => {
                let omega = tau * h.f_hz;
                Drive {
                    base: Matrix::harmonic(omega, &h.fx, &h.fy),
                    overtones: h
                        .harmonics
                        .iter()
                        .map(|o| Matrix::harmonic(o.order as f64 * omega, &o.fx, &o.fy))
                        .collect(),
                    replay: None,
                }
            }
        }
    }

    /// Drive force (F_x, F_y) at time t (N), in closed form.
    #[inline]
    pub fn force(&self, t: f64) -> (f64, f64) {
        if let Some(r) = &self.replay {
            return r.force(t);
        }
        let (s, c) = (self.base.omega * t).sin_cos();
        let (mut fx, mut fy) = self.base.at(c, s);
        for o in &self.overtones {
            let (s, c) = (o.omega * t).sin_cos();
            let (x, y) = o.at(c, s);
            fx += x;
            fy += y;
        }
        (fx, fy)
    }
}

/// One rotation (cos, sin)(ω t_k) on the grid t_k = k dt, side by side for [`Simd::W`]
/// samples: advanced by (cos, sin)_{k+1} = R(ω dt) (cos, sin)_k (one product and one
/// fused multiply-add per component), recomputed exactly from t_k every 1024 steps, so
/// rounding drift stays at the 1e-13 level and the result depends only on k.
#[derive(Debug, Clone, Copy)]
struct Phase<V: Simd> {
    omega: V,
    xc: V,
    xs: V,
    yc: V,
    ys: V,
    cos: V,
    sin: V,
    cos_step: V,
    sin_step: V,
}

impl<V: Simd> Phase<V> {
    fn new(m: impl Fn(usize) -> Matrix, dt: f64) -> Self {
        let ms: Vec<Matrix> = (0..V::W).map(m).collect();
        let f = |g: &dyn Fn(&Matrix) -> f64| V::from_fn(|i| g(&ms[i]));
        let step = |i: usize| (ms[i].omega * dt).sin_cos();
        Phase {
            omega: f(&|m| m.omega),
            xc: f(&|m| m.xc),
            xs: f(&|m| m.xs),
            yc: f(&|m| m.yc),
            ys: f(&|m| m.ys),
            cos: V::splat(1.0),
            sin: V::splat(0.0),
            cos_step: V::from_fn(|i| step(i).1),
            sin_step: V::from_fn(|i| step(i).0),
        }
    }

    #[inline(always)]
    fn advance(&mut self, k: u64, dt: f64) {
        if k.is_multiple_of(1024) {
            for i in 0..V::W {
                let (s, c) = (self.omega.lane(i) * (k as f64 * dt)).sin_cos();
                self.cos.set_lane(i, c);
                self.sin.set_lane(i, s);
            }
        } else {
            let c = self.cos.mul_add(self.cos_step, -(self.sin * self.sin_step));
            let s = self.sin.mul_add(self.cos_step, self.cos * self.sin_step);
            self.cos = c;
            self.sin = s;
        }
    }

    #[inline(always)]
    fn force(&self) -> (V, V) {
        (
            self.xc.mul_add(self.cos, self.xs * self.sin),
            self.yc.mul_add(self.cos, self.ys * self.sin),
        )
    }
}

/// A further harmonic's rotation, and the lanes that have it (a lane without it keeps its
/// force as it is, bit for bit).
#[derive(Clone, Copy)]
struct OvertoneLanes<V: Simd> {
    phase: Phase<V>,
    on: V::M,
}

/// The drives of [`Simd::W`] samples on one time grid, side by side (lane i: sample i),
/// for the lane kernels: the same operations lane by lane, so each lane is bit for bit
/// its sample's drive alone (`V = f64`: the scalar reference). This is the fundamental's
/// rotation (a generator's or a one-harmonic force's whole drive); the further harmonics
/// are [`Overtones`], which the kernels hold beside it and touch only when a lane has
/// some — so that this stays the small `Copy` value the generator's always was, and a
/// drive without further harmonics runs the generator's loop.
#[derive(Debug, Clone, Copy)]
pub(crate) struct OscLanes<V: Simd> {
    base: Phase<V>,
    dt: f64,
    k: u64,
}

impl<V: Simd> OscLanes<V> {
    /// The fundamentals of the drives `drive(i)` (lane i) on the grid of step `dt`.
    pub fn new(drive: impl Fn(usize) -> Drive, dt: f64) -> Self {
        OscLanes {
            base: Phase::new(|i| drive(i).base, dt),
            dt,
            k: 0,
        }
    }

    /// Move to the next grid time.
    #[inline(always)]
    pub fn advance(&mut self) {
        self.k += 1;
        self.base.advance(self.k, self.dt);
    }

    /// The fundamental's force (F_x, F_y) of every lane at the current grid time (N).
    #[inline(always)]
    pub fn force(&self) -> (V, V) {
        self.base.force()
    }
}

/// The further harmonics of [`Simd::W`] drives side by side, each its own rotation, added
/// after the fundamental in the study's order (none for a generator or a one-harmonic
/// force: [`Overtones::is_empty`], and the kernels skip it). Allocated before the time
/// loop.
#[derive(Clone)]
pub(crate) struct Overtones<V: Simd> {
    list: Vec<OvertoneLanes<V>>,
    dt: f64,
    k: u64,
}

impl<V: Simd> Overtones<V> {
    /// The further harmonics of the drives `drive(i)` (lane i) on the grid of step `dt`.
    pub fn new(drive: impl Fn(usize) -> Drive, dt: f64) -> Self {
        let d: Vec<Drive> = (0..V::W).map(drive).collect();
        let most = d.iter().map(|d| d.overtones.len()).max().unwrap_or(0);
        // a lane with fewer harmonics has a zero matrix there, and is masked off
        let zero = Matrix {
            omega: 0.0,
            xc: 0.0,
            xs: 0.0,
            yc: 0.0,
            ys: 0.0,
        };
        let list = (0..most)
            .map(|h| OvertoneLanes {
                phase: Phase::new(|i| d[i].overtones.get(h).copied().unwrap_or(zero), dt),
                on: V::from_fn(|i| if h < d[i].overtones.len() { 1.0 } else { 0.0 })
                    .ne(V::splat(0.0)),
            })
            .collect();
        Overtones { list, dt, k: 0 }
    }

    /// Whether no lane has a further harmonic.
    #[inline(always)]
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Move to the next grid time.
    #[inline(always)]
    pub fn advance(&mut self) {
        self.k += 1;
        for o in &mut self.list {
            o.phase.advance(self.k, self.dt);
        }
    }

    /// The fundamental's force `(fx, fy)` with each further harmonic's added in order, at
    /// the current grid time (N).
    #[inline(always)]
    pub fn add(&self, (mut fx, mut fy): (V, V)) -> (V, V) {
        for o in &self.list {
            let (x, y) = o.phase.force();
            fx = V::select(o.on, fx + x, fx);
            fy = V::select(o.on, fy + y, fy);
        }
        (fx, fy)
    }
}

/// A drive's lanes: the fundamental and the further harmonics together, for the tests;
/// the kernels hold the two apart.
#[cfg(test)]
#[derive(Clone)]
pub(crate) struct DriveLanes<V: Simd> {
    base: OscLanes<V>,
    extra: Overtones<V>,
}

#[cfg(test)]
impl<V: Simd> DriveLanes<V> {
    /// The drives `drive(i)` (lane i) on the grid of step `dt`.
    pub fn new(drive: impl Fn(usize) -> Drive, dt: f64) -> Self {
        DriveLanes {
            base: OscLanes::new(&drive, dt),
            extra: Overtones::new(&drive, dt),
        }
    }

    /// Move to the next grid time.
    pub fn advance(&mut self) {
        self.base.advance();
        self.extra.advance();
    }

    /// The drive force (F_x, F_y) of every lane at the current grid time (N).
    pub fn force(&self) -> (V, V) {
        self.extra.add(self.base.force())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::params::{EccentricParams, HarmonicParams, Overtone};
    use crate::dynamics::simd::X2;

    fn eccentric(f_hz: f64, beta_rad: f64) -> DriveParams {
        DriveParams::Eccentric(EccentricParams {
            f_hz,
            beta_rad,
            m1: 5e-3,
            m2: 10e-3,
            r: 0.02,
            alpha: 0.7,
        })
    }

    fn c(amplitude_n: f64, phase_deg: f64) -> Component {
        Component {
            amplitude_n,
            phase_rad: phase_deg.to_radians(),
        }
    }

    fn harmonic(f_hz: f64, overtones: &[(u32, f64, f64)]) -> DriveParams {
        DriveParams::Harmonic(HarmonicParams {
            f_hz,
            fx: c(3.0, 20.0),
            fy: c(1.5, -70.0),
            harmonics: overtones
                .iter()
                .map(|&(order, ax, ay)| Overtone {
                    order,
                    fx: c(ax, 10.0 * order as f64),
                    fy: c(ay, -35.0),
                })
                .collect(),
        })
    }

    /// Two lanes side by side are, bit for bit, each drive alone on the scalar path
    /// (across resyncs), also when the lanes have different numbers of harmonics.
    #[test]
    fn lanes_are_the_drives_alone() {
        let ds = [
            eccentric(15.4, 0.1),
            eccentric(16.2, -0.7),
            harmonic(14.9, &[]),
            harmonic(15.1, &[(2, 0.5, 0.2), (5, 0.1, 0.0)]),
            harmonic(9.0, &[(3, 0.3, 0.3)]),
        ];
        for a in &ds {
            for b in &ds {
                let pair = [a, b];
                let mut lanes = DriveLanes::<X2<f64>>::new(|i| Drive::new(pair[i]), 3e-5);
                let mut alone: Vec<DriveLanes<f64>> = pair
                    .iter()
                    .map(|p| DriveLanes::<f64>::new(|_| Drive::new(p), 3e-5))
                    .collect();
                for _ in 0..3000 {
                    let (fx, fy) = lanes.force();
                    for (i, o) in alone.iter_mut().enumerate() {
                        let (x, y) = o.force();
                        assert_eq!(
                            (x.to_bits(), y.to_bits()),
                            (fx.lane(i).to_bits(), fy.lane(i).to_bits())
                        );
                        o.advance();
                    }
                    lanes.advance();
                }
            }
        }
    }

    /// The recurrence on the grid against the closed form, the generator and a force
    /// with harmonics, over 600 000 steps: within 1e-10 of the force's size.
    #[test]
    fn oscillator_matches_direct_evaluation() {
        for p in [
            eccentric(14.9, -0.1),
            harmonic(14.9, &[(2, 0.5, 0.2), (7, 0.1, 0.4)]),
        ] {
            let d = Drive::new(&p);
            let dt = 3e-5;
            let mut o = DriveLanes::<f64>::new(|_| d.clone(), dt);
            let mut worst: f64 = 0.0;
            for k in 0..600_000u64 {
                let (fx, fy) = o.force();
                let (ex, ey) = d.force(k as f64 * dt);
                worst = worst.max((fx - ex).abs()).max((fy - ey).abs());
                o.advance();
            }
            assert!(
                worst < 1e-10 * p.force_bound_n(),
                "worst deviation {worst:e} N"
            );
        }
    }

    /// A harmonic force is A cos(h ω t + φ) per direction and harmonic (closed form at
    /// quarter periods, against the formula written out).
    #[test]
    fn a_harmonic_force_is_its_cosines() {
        let p = harmonic(12.0, &[(3, 0.7, 0.2)]);
        let d = Drive::new(&p);
        let w = 2.0 * std::f64::consts::PI * 12.0;
        for t in [0.0, 0.013, 0.25 / 12.0, 1.7] {
            let (fx, fy) = d.force(t);
            let ex = 3.0 * (w * t + 20f64.to_radians()).cos()
                + 0.7 * (3.0 * w * t + 30f64.to_radians()).cos();
            let ey = 1.5 * (w * t - 70f64.to_radians()).cos()
                + 0.2 * (3.0 * w * t - 35f64.to_radians()).cos();
            assert!(
                (fx - ex).abs() < 1e-12 && (fy - ey).abs() < 1e-12,
                "t = {t}"
            );
        }
    }

    /// The whole quadrants in degrees (as a study writes them) give exact sines and
    /// cosines; the others libm's.
    #[test]
    fn quadrant_phases_are_exact() {
        for (deg, sc) in [
            (0.0, (0.0, 1.0)),
            (90.0, (1.0, 0.0)),
            (-90.0, (-1.0, 0.0)),
            (180.0, (0.0, -1.0)),
            (-180.0, (0.0, -1.0)),
            (270.0, (-1.0, 0.0)),
            (360.0, (0.0, 1.0)),
        ] {
            assert_eq!(quadrant_sin_cos(f64::to_radians(deg)), sc, "{deg}°");
        }
        let x = 30f64.to_radians();
        assert_eq!(quadrant_sin_cos(x), x.sin_cos());
    }

    #[test]
    fn ellipse_axes_follow_beta() {
        let p = EccentricParams {
            m1: 8e-3,
            m2: 16e-3,
            r: 0.02,
            alpha: 0.7,
            beta_rad: 0.3,
            f_hz: 16.0,
        };
        let d = Drive::new(&DriveParams::Eccentric(p));
        let w = 2.0 * std::f64::consts::PI * 16.0;
        let amp_u = 0.7 * w * w * 0.02 * 24e-3;
        let amp_v = 0.7 * w * w * 0.02 * (-8e-3);
        // t = 0: pure F_u along the rotated u axis
        let (fx, fy) = d.force(0.0);
        assert!(
            (fx - amp_u * 0.3f64.cos()).abs() < 1e-12 && (fy - amp_u * 0.3f64.sin()).abs() < 1e-12
        );
        // quarter period: pure F_v along the rotated v axis
        let (fx, fy) = d.force(0.25 / 16.0);
        assert!(
            (fx + amp_v * 0.3f64.sin()).abs() < 1e-9 && (fy - amp_v * 0.3f64.cos()).abs() < 1e-9
        );
    }
}
