//! Eccentric-mass vibration generator (paper eqs. 5–6, with the correction factor α of §3.2).
//!
//! In the generator frame (u, v), rotated by β from (x, y):
//! ```text
//!   F_u = α (2π f)² r (m1 + m2) cos(2π f t)
//!   F_v = α (2π f)² r (m1 − m2) sin(2π f t)
//!   F_x = F_u cos β − F_v sin β,   F_y = F_u sin β + F_v cos β
//! ```
//! Units: kg, m, Hz, rad → N.

use super::params::DriveParams;

#[derive(Debug, Clone, Copy)]
pub struct Drive {
    omega: f64,
    au: f64,
    av: f64,
    cb: f64,
    sb: f64,
}

impl Drive {
    pub fn new(p: &DriveParams) -> Self {
        let (au, av) = p.amplitudes();
        Drive {
            omega: 2.0 * std::f64::consts::PI * p.f_hz,
            au,
            av,
            cb: p.beta_rad.cos(),
            sb: p.beta_rad.sin(),
        }
    }

    /// Drive force (F_x, F_y) at time t (N).
    #[inline]
    pub fn force(&self, t: f64) -> (f64, f64) {
        let (s, c) = (self.omega * t).sin_cos();
        let fu = self.au * c;
        let fv = self.av * s;
        (fu * self.cb - fv * self.sb, fu * self.sb + fv * self.cb)
    }
}

/// The drive sampled on the time grid t_k = k dt, with the phase advanced by a rotation
/// recurrence (cos, sin)_{k+1} = R(ω dt) (cos, sin)_k instead of a trig call per step.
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
            let c = self.cos * self.cos_step - self.sin * self.sin_step;
            let s = self.sin * self.cos_step + self.cos * self.sin_step;
            self.cos = c;
            self.sin = s;
        }
    }

    /// Drive force (F_x, F_y) at the current grid time (N).
    #[inline]
    pub fn force(&self) -> (f64, f64) {
        let d = &self.drive;
        let fu = d.au * self.cos;
        let fv = d.av * self.sin;
        (fu * d.cb - fv * d.sb, fu * d.sb + fv * d.cb)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
