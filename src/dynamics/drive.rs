//! Eccentric-mass vibration generator (paper eqs. 5–6, with the correction factor α of §3.2).
//!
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

use super::params::DriveParams;
use super::simd::Simd;

/// The eccentric-mass generator of one sample, ready to give its force at any time.
#[derive(Debug, Clone, Copy)]
pub struct Drive {
    omega: f64,
    /// F_x = xc cos ωt + xs sin ωt (N)
    xc: f64,
    xs: f64,
    /// F_y = yc cos ωt + ys sin ωt (N)
    yc: f64,
    ys: f64,
}

impl Drive {
    /// The generator of the drive parameters `p` (amplitudes, ω = 2π f, cos β, sin β).
    pub fn new(p: &DriveParams) -> Self {
        let (au, av) = p.amplitudes();
        let (sb, cb) = p.beta_rad.sin_cos();
        Drive {
            omega: 2.0 * std::f64::consts::PI * p.f_hz,
            xc: au * cb,
            xs: -(av * sb),
            yc: au * sb,
            ys: av * cb,
        }
    }

    /// Drive force (F_x, F_y) at time t (N).
    #[inline]
    pub fn force(&self, t: f64) -> (f64, f64) {
        let (s, c) = (self.omega * t).sin_cos();
        (
            self.xc.mul_add(c, self.xs * s),
            self.yc.mul_add(c, self.ys * s),
        )
    }
}

/// The drive sampled on the time grid t_k = k dt, with the phase advanced by a rotation
/// recurrence (cos, sin)_{k+1} = R(ω dt) (cos, sin)_k instead of a trig call per step
/// (each component one product and one fused multiply-add).
/// Every 1024 steps the phase is recomputed exactly from t_k, so rounding drift stays at
/// the 1e-13 level; the result depends only on k, never on timing.
#[derive(Debug, Clone, Copy)]
pub struct Oscillator {
    drive: Drive,
    dt: f64,
    k: u64,
    cos: f64,
    sin: f64,
    cos_step: f64,
    sin_step: f64,
}

impl Drive {
    /// An oscillator starting at t = 0 on the grid of step `dt`.
    pub fn oscillator(self, dt: f64) -> Oscillator {
        let (sin_step, cos_step) = (self.omega * dt).sin_cos();
        Oscillator {
            drive: self,
            dt,
            k: 0,
            cos: 1.0,
            sin: 0.0,
            cos_step,
            sin_step,
        }
    }
}

impl Oscillator {
    /// Move to the next grid time.
    #[inline]
    pub fn advance(&mut self) {
        self.k += 1;
        if self.k.is_multiple_of(1024) {
            let (s, c) = (self.drive.omega * (self.k as f64 * self.dt)).sin_cos();
            self.cos = c;
            self.sin = s;
        } else {
            let c = self.cos.mul_add(self.cos_step, -(self.sin * self.sin_step));
            let s = self.sin.mul_add(self.cos_step, self.cos * self.sin_step);
            self.cos = c;
            self.sin = s;
        }
    }

    /// Drive force (F_x, F_y) at the current grid time (N).
    #[inline]
    pub fn force(&self) -> (f64, f64) {
        let d = &self.drive;
        (
            d.xc.mul_add(self.cos, d.xs * self.sin),
            d.yc.mul_add(self.cos, d.ys * self.sin),
        )
    }
}

/// [`Oscillator`]s of [`Simd::W`] samples on one time grid, side by side (lane i: sample
/// i), for the lane kernel: the same operations lane by lane, so each lane is bit for bit
/// the oscillator of its sample alone.
#[derive(Debug, Clone, Copy)]
pub(crate) struct OscLanes<V: Simd> {
    omega: V,
    xc: V,
    xs: V,
    yc: V,
    ys: V,
    dt: f64,
    k: u64,
    cos: V,
    sin: V,
    cos_step: V,
    sin_step: V,
}

impl<V: Simd> OscLanes<V> {
    /// The oscillators of `drive(i)` (lane i) on the grid of step `dt`.
    pub fn new(drive: impl Fn(usize) -> Drive, dt: f64) -> Self {
        let o: Vec<Oscillator> = (0..V::W).map(|i| drive(i).oscillator(dt)).collect();
        let f = |g: &dyn Fn(&Oscillator) -> f64| V::from_fn(|i| g(&o[i]));
        OscLanes {
            omega: f(&|o| o.drive.omega),
            xc: f(&|o| o.drive.xc),
            xs: f(&|o| o.drive.xs),
            yc: f(&|o| o.drive.yc),
            ys: f(&|o| o.drive.ys),
            dt,
            k: 0,
            cos: f(&|o| o.cos),
            sin: f(&|o| o.sin),
            cos_step: f(&|o| o.cos_step),
            sin_step: f(&|o| o.sin_step),
        }
    }

    /// [`Oscillator::advance`] for every lane.
    #[inline(always)]
    pub fn advance(&mut self) {
        self.k += 1;
        if self.k.is_multiple_of(1024) {
            for i in 0..V::W {
                let (s, c) = (self.omega.lane(i) * (self.k as f64 * self.dt)).sin_cos();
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

    /// [`Oscillator::force`] for every lane: (F_x, F_y) (N).
    #[inline(always)]
    pub fn force(&self) -> (V, V) {
        (
            self.xc.mul_add(self.cos, self.xs * self.sin),
            self.yc.mul_add(self.cos, self.ys * self.sin),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lanes side by side are, bit for bit, the oscillators alone (across a resync).
    #[test]
    fn lanes_are_the_oscillators_alone() {
        let mk = |f_hz: f64, beta: f64| {
            Drive::new(&DriveParams {
                f_hz,
                beta_rad: beta,
                m1: 5e-3,
                m2: 10e-3,
                r: 0.02,
                alpha: 0.7,
            })
        };
        let ds = [mk(15.4, 0.1), mk(16.2, -0.7), mk(14.9, 1.3)];
        for d in ds {
            let mut lane = OscLanes::<f64>::new(|_| d, 3e-5);
            let mut alone = d.oscillator(3e-5);
            for _ in 0..3000 {
                let (fx, fy) = lane.force();
                let (x, y) = alone.force();
                assert_eq!((x.to_bits(), y.to_bits()), (fx.to_bits(), fy.to_bits()));
                alone.advance();
                lane.advance();
            }
        }
    }

    #[test]
    fn oscillator_matches_direct_evaluation() {
        let p = DriveParams {
            m1: 5e-3,
            m2: 10e-3,
            r: 0.02,
            alpha: 0.7,
            beta_rad: -0.1,
            f_hz: 14.9,
        };
        let d = Drive::new(&p);
        let dt = 3e-5;
        let mut o = d.oscillator(dt);
        let (au, _) = p.amplitudes();
        let mut worst: f64 = 0.0;
        for k in 0..600_000u64 {
            let (fx, fy) = o.force();
            let (ex, ey) = d.force(k as f64 * dt);
            worst = worst.max((fx - ex).abs()).max((fy - ey).abs());
            o.advance();
        }
        assert!(worst < 1e-10 * au.abs(), "worst deviation {worst:e} N");
    }

    #[test]
    fn ellipse_axes_follow_beta() {
        let p = DriveParams {
            m1: 8e-3,
            m2: 16e-3,
            r: 0.02,
            alpha: 0.7,
            beta_rad: 0.3,
            f_hz: 16.0,
        };
        let d = Drive::new(&p);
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
