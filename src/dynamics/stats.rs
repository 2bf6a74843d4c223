//! Statistics of one sample over the averaging window, and its motion regime.
//!
//! W̄ = (1/T) ∫ F_n |v_t| dt (paper eq. 4; W, reported in mW at the edges). The integrals
//! are sums over the time steps of the window (rectangle rule on the step grid, T = steps·dt).
//! Impact statistics follow what vibro-impact codes report (Code_Aster POST_DYNA_MODA_T):
//! impacts per second, % of time in contact, mean/RMS/max F_n over contact time.

use super::params::Params;
use crate::study::schema::Regimes;
use serde::{Deserialize, Serialize};

/// The type of motion (the paper's "type of motion", §3.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    NoContact,
    Impacting,
    ImpactSliding,
    Rubbing,
    Sticking,
}

impl Regime {
    pub fn as_str(self) -> &'static str {
        match self {
            Regime::NoContact => "no_contact",
            Regime::Impacting => "impacting",
            Regime::ImpactSliding => "impact_sliding",
            Regime::Rubbing => "rubbing",
            Regime::Sticking => "sticking",
        }
    }
}

/// Kernel outputs for one sample (SI).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outputs {
    /// Mean wear work rate W̄ (W).
    pub wbar_w: f64,
    /// Fraction of the window in contact.
    pub contact_fraction: f64,
    pub impacts_per_second: f64,
    pub impacts_per_cycle: f64,
    /// Mean normal force over contact time (N).
    pub fn_mean_n: f64,
    /// RMS normal force over contact time (N).
    pub fn_rms_n: f64,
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
    pub regime: Regime,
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
}

impl Accumulator {
    pub fn new(_p: &Params) -> Self {
        Accumulator {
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
            return;
        }
        self.contact_steps += 1;
        if was_free {
            self.impacts += 1;
            self.impact_speed += v_n.abs();
        }
        self.wear += f_n * v_t.abs();
        self.fn_sum += f_n;
        self.fn_sq += f_n * f_n;
        self.fn_max = self.fn_max.max(f_n);
        if sticking {
            self.stick_steps += 1;
        } else {
            self.slide_steps += 1;
            self.slide_speed += v_t.abs();
        }
    }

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
        let regime = classify(
            &p.regimes,
            contact_fraction,
            stick_fraction,
            sliding_speed,
            impact_speed,
        );
        Outputs {
            wbar_w: if t > 0.0 { self.wear * dt / t } else { 0.0 },
            contact_fraction,
            impacts_per_second,
            impacts_per_cycle: impacts_per_second / p.drive.f_hz,
            fn_mean_n: per(self.fn_sum, self.contact_steps),
            fn_rms_n: per(self.fn_sq, self.contact_steps).sqrt(),
            fn_max_n: self.fn_max,
            fn_mean_all_n: per(self.fn_sum, self.steps),
            impact_duration_s: per(self.contact_steps as f64 * dt, self.impacts),
            stick_fraction,
            sliding_speed_m_s: sliding_speed,
            impact_speed_m_s: impact_speed,
            regime,
        }
    }
}

/// Motion regime from the study's thresholds, in this order: no contact; sticking
/// (stick fraction of contact time ≥ `sticking_above`); rubbing (contact fraction ≥
/// `rubbing_above`: continuous sliding contact, the tube whirling on the support);
/// impacting (sliding speed / impact speed < `impacting_below`); else impact-sliding.
pub fn classify(
    r: &Regimes,
    contact: f64,
    stick: f64,
    slide_speed: f64,
    impact_speed: f64,
) -> Regime {
    if contact < r.no_contact_below {
        Regime::NoContact
    } else if stick >= r.sticking_above {
        Regime::Sticking
    } else if contact >= r.rubbing_above {
        Regime::Rubbing
    } else if impact_speed > 0.0 && slide_speed / impact_speed < r.impacting_below {
        Regime::Impacting
    } else {
        Regime::ImpactSliding
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regimes_by_threshold() {
        let r = Regimes::default();
        assert_eq!(classify(&r, 0.0, 0.0, 0.0, 0.0), Regime::NoContact);
        assert_eq!(classify(&r, 0.3, 0.8, 0.0, 0.1), Regime::Sticking);
        assert_eq!(classify(&r, 0.95, 0.1, 0.05, 0.0), Regime::Rubbing);
        assert_eq!(classify(&r, 0.2, 0.1, 0.001, 0.1), Regime::Impacting);
        assert_eq!(classify(&r, 0.2, 0.1, 0.05, 0.1), Regime::ImpactSliding);
    }
}
