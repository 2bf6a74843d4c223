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

#[cfg(test)]
mod tests {
    use super::*;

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
