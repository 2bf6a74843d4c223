//! Fully resolved inputs of one simulation, SI units (β in radians here).

pub use super::random_force::{Psd, RandomKey, RandomSpec};
use super::regime::Regimes;
use crate::rig::ModalBasis;
use serde::{Deserialize, Serialize};

/// Friction law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrictionModel {
    /// Coulomb with stick and slip (Antunes et al. 1990; Code_Aster / Cast3M style).
    StickSlip,
    /// Regularised Coulomb: F_t = −μ F_n v_t / max(|v_t|, v_reg).
    Regularized,
}

impl FrictionModel {
    /// The law's name as written in studies (its serde name).
    pub const fn as_str(self) -> &'static str {
        match self {
            FrictionModel::StickSlip => "stick_slip",
            FrictionModel::Regularized => "regularized",
        }
    }
}

/// The geometry of a support as the tube's centre line sees it (docs/MODEL.md §2.3):
/// where contact starts and along which normal it pushes. The clearance c = g/2 is the
/// radius (ring) or the distance from the support centre to each face (flat bars, lands)
/// that the tube's centre line can reach without touching.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// An annular hole: contact when |r| > c, normal r/|r|.
    #[default]
    Ring,
    /// Two parallel flat bars: the faces' outward normals are (cos θ, sin θ) and its
    /// opposite, θ = `angle_rad`; contact on face k when r·n_k > c. No contact along the
    /// bars' length.
    FlatBars {
        /// Direction θ of the bars' normal in the (x, y) frame (rad).
        angle_rad: f64,
    },
    /// A broached hole of `n` equal flat lands (3 trefoil, 4 quatrefoil; n ≥ 3): land k's
    /// outward normal at θ + 2πk/n, θ = `angle_rad`; contact on land k when r·n_k > c (the
    /// inscribed circle of the tube's centre line has radius c). Near a corner two lands
    /// at once.
    Lands {
        /// Number of lands N.
        n: usize,
        /// Direction θ of land 0's normal (rad).
        angle_rad: f64,
    },
}

impl Shape {
    /// The faces' outward unit normals (n_x, n_y); none for a ring.
    pub fn normals(&self) -> Vec<(f64, f64)> {
        let at = |a: f64| (a.cos(), a.sin());
        match *self {
            Shape::Ring => Vec::new(),
            Shape::FlatBars { angle_rad } => {
                // the second bar's normal is the first's negated (exactly)
                let (nx, ny) = at(angle_rad);
                vec![(nx, ny), (-nx, -ny)]
            }
            Shape::Lands { n, angle_rad } => (0..n)
                .map(|k| at(angle_rad + std::f64::consts::TAU * k as f64 / n as f64))
                .collect(),
        }
    }

    /// Number of faces (0 for a ring).
    pub fn faces(&self) -> usize {
        match *self {
            Shape::Ring => 0,
            Shape::FlatBars { .. } => 2,
            Shape::Lands { n, .. } => n,
        }
    }

    /// The shape's name as a study writes it (`ring`, `flat_bars`, `lands`).
    pub fn key(&self) -> &'static str {
        match self {
            Shape::Ring => "ring",
            Shape::FlatBars { .. } => "flat_bars",
            Shape::Lands { .. } => "lands",
        }
    }

    /// Largest stiffness one direction of the support point can see from normal springs
    /// `kn` and tangential springs `kt` on the faces touched at once (N/m, or N·s/m for
    /// dampers): a ring or flat bars touch along one normal at a time, max(kn, kt); lands
    /// touch two faces at a corner, whose normals make the angle 2π/N:
    /// Σ_i (kn n_i n_iᵀ + kt t_i t_iᵀ) = 2 min·I + (max − min) Σ_i e_i e_iᵀ, whose largest
    /// eigenvalue is 2 min + (max − min)(1 + |cos 2π/N|) (e_i the normals or tangents of
    /// the larger spring).
    pub fn directional(&self, kn: f64, kt: f64) -> f64 {
        let (lo, hi) = (kn.min(kt), kn.max(kt));
        match *self {
            Shape::Ring | Shape::FlatBars { .. } => hi,
            Shape::Lands { n, .. } => {
                let c = (std::f64::consts::TAU / n.max(1) as f64).cos().abs();
                2.0 * lo + (hi - lo) * (1.0 + c)
            }
        }
    }
}

/// One support's contact (docs/MODEL.md §2.3 "Support and impact").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactParams {
    /// Impact stiffness K_c (N/m).
    pub kc: f64,
    /// Contact damping C_c (N·s/m).
    pub cc: f64,
    /// Diametral gap g (m).
    pub gap: f64,
    /// Support centre offset (m).
    pub x0: f64,
    /// Support centre offset along y (m).
    pub y0: f64,
    /// The support's geometry.
    pub shape: Shape,
}

impl ContactParams {
    /// Radial clearance c = g / 2 (m).
    pub fn clearance(&self) -> f64 {
        0.5 * self.gap
    }
}

/// Friction law and its parameters, defaults already applied.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrictionParams {
    /// Which friction law.
    pub model: FrictionModel,
    /// Sliding coefficient μ_d.
    pub mu_d: f64,
    /// Static coefficient μ_s.
    pub mu_s: f64,
    /// Stick stiffness K_t (N/m).
    pub k_t: f64,
    /// Stick damping C_t (N·s/m).
    pub c_t: f64,
    /// Stick speed threshold (m/s).
    pub v_stick: f64,
    /// Regularisation speed (m/s).
    pub v_reg: f64,
}

/// The drive of one sample (docs/MODEL.md §2.6–2.7): the paper's eccentric-mass
/// generator or a prescribed harmonic force (a shaker). Serialised without a tag
/// (`untagged`), so that an eccentric drive is written exactly as before the harmonic
/// one existed (the same `params.json` bytes); further kinds (a random force, a
/// measured history) are further variants.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum DriveParams {
    /// Eccentric-mass generator, paper eqs. (5)–(6).
    Eccentric(EccentricParams),
    /// A prescribed force F_d = Σ_h A_d,h cos(h ω t + φ_d,h) per direction d.
    Harmonic(HarmonicParams),
    /// A measured force history replayed (docs/MODEL.md §2.2b).
    Measured(Box<MeasuredParams>),
    /// A stationary Gaussian random force of given PSDs (docs/MODEL.md §2.2a).
    Random(RandomParams),
}

/// A measured force history replayed at the drive point ([`super::measured_force`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeasuredParams {
    /// The CSV file as the study names it (relative to the study file).
    pub file: String,
    /// SHA-256 of the file's bytes (hex).
    pub sha256: String,
    /// Rows of the record.
    pub rows: usize,
    /// Replayed periodically.
    pub repeat: bool,
    /// The replay period P (s) (repeated), else the record's span.
    pub period_s: f64,
    /// The factor s on the force.
    pub scale: f64,
    /// The record's mean frequency (Hz; [`super::measured_force::Table::mean_frequency`]),
    /// what per-cycle outputs count cycles of; NaN without a crossing of its mean.
    pub mean_hz: f64,
    /// The record's largest |F| (N), unscaled.
    pub peak_n: f64,
    /// The record's span (s).
    pub span_s: f64,
    /// The record, read from the file when the case was resolved (not in params.json:
    /// the file and its SHA-256 are).
    #[serde(skip)]
    pub table: Option<std::sync::Arc<super::measured_force::Table>>,
}

impl MeasuredParams {
    /// The replay the kernels run (None before the record is read).
    pub fn replay(&self) -> Option<super::measured_force::Replay> {
        Some(super::measured_force::Replay {
            table: self.table.clone()?,
            repeat: self.repeat,
            period: self.period_s,
            scale: self.scale,
        })
    }
}

/// A random drive: the PSDs, coherence and lines ([`RandomSpec`]), and the key of the
/// sample's realisation ([`RandomKey`]: set by the study layer for the case and by the
/// runner for the sample).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RandomParams {
    /// The force's spectra.
    pub spec: RandomSpec,
    /// The realisation's key.
    pub key: RandomKey,
}

impl RandomParams {
    /// The bound used where a force amplitude is needed (N): 4 × the rms of |F|,
    /// √(σ_x² + σ_y²) (a Gaussian exceeds 4 σ 0.006 % of the time).
    pub fn force_bound_n(&self) -> f64 {
        4.0 * (self.variance(0) + self.variance(1)).sqrt()
    }

    /// The force's variance along x (0) or y (1) (N²), 0 for an absent direction.
    pub fn variance(&self, dir: usize) -> f64 {
        let p = if dir == 0 { &self.spec.x } else { &self.spec.y };
        p.as_ref().map_or(0.0, |p| p.variance())
    }

    /// The rms of the force along x (0) or y (1) (N).
    pub fn rms_n(&self, dir: usize) -> f64 {
        self.variance(dir).sqrt()
    }

    /// The force's mean zero up-crossing rate (Rice): √(∫ f² S df / ∫ S df) of the
    /// direction with the more power (Hz), the frequency a random drive's "per cycle"
    /// outputs count with; NaN without power.
    pub fn crossing_hz(&self) -> f64 {
        let p = if self.variance(0) >= self.variance(1) {
            &self.spec.x
        } else {
            &self.spec.y
        };
        let Some(p) = p else { return f64::NAN };
        // both moments in closed form (a power law per table segment)
        let (m0, m2) = (p.variance(), p.moment2());
        if m0 > 0.0 { (m2 / m0).sqrt() } else { f64::NAN }
    }
}

/// Eccentric-mass generator, paper eqs. (5)–(6).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EccentricParams {
    /// First eccentric mass (kg).
    pub m1: f64,
    /// Second eccentric mass (kg).
    pub m2: f64,
    /// Gyration radius r (m).
    pub r: f64,
    /// Correction factor α.
    pub alpha: f64,
    /// Generator angle β (rad).
    pub beta_rad: f64,
    /// Excitation frequency f (Hz).
    pub f_hz: f64,
}

impl EccentricParams {
    /// Force amplitudes along u and v (N): α (2π f)² r (m1 ± m2).
    pub fn amplitudes(&self) -> (f64, f64) {
        let w = 2.0 * std::f64::consts::PI * self.f_hz;
        let base = self.alpha * w * w * self.r;
        (base * (self.m1 + self.m2), base * (self.m1 - self.m2))
    }
}

/// One direction's harmonic force A cos(h ω t + φ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Component {
    /// Amplitude A (N), ≥ 0.
    pub amplitude_n: f64,
    /// Phase φ (rad).
    pub phase_rad: f64,
}

/// A harmonic of order h ≥ 2 of a harmonic drive: frequency h f.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Overtone {
    /// The order h (the frequency is h f).
    pub order: u32,
    /// Force along x.
    pub fx: Component,
    /// Force along y.
    pub fy: Component,
}

/// A prescribed harmonic force at the drive point (a shaker), docs/MODEL.md §2.7:
/// F_x = A_x cos(ω t + φ_x) + Σ_h A_x,h cos(h ω t + φ_x,h), F_y likewise, ω = 2π f.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HarmonicParams {
    /// Fundamental frequency f (Hz).
    pub f_hz: f64,
    /// Force along x at f.
    pub fx: Component,
    /// Force along y at f.
    pub fy: Component,
    /// Further harmonics (order ≥ 2), in the study's order.
    pub harmonics: Vec<Overtone>,
}

impl DriveParams {
    /// The generator's parameters, if the drive is the generator.
    pub fn eccentric(&self) -> Option<&EccentricParams> {
        match self {
            DriveParams::Eccentric(e) => Some(e),
            _ => None,
        }
    }

    /// The measured history, if the drive replays one.
    pub fn measured(&self) -> Option<&MeasuredParams> {
        match self {
            DriveParams::Measured(m) => Some(m),
            _ => None,
        }
    }

    /// What must be equal for two samples to run side by side in one group of lanes: the
    /// kind of drive and, for a replay, the record (its SHA-256), once or repeated, and
    /// the period (a random force's grid is [`DriveParams::random_structure`]).
    pub fn lanes_key(&self) -> (u8, Option<(&str, bool, u64)>) {
        match self {
            DriveParams::Eccentric(_) => (0, None),
            DriveParams::Harmonic(_) => (1, None),
            DriveParams::Measured(m) => (2, Some((&m.sha256, m.repeat, m.period_s.to_bits()))),
            DriveParams::Random(_) => (3, None),
        }
    }

    /// The random drive's parameters, if the drive is random.
    pub fn random(&self) -> Option<&RandomParams> {
        match self {
            DriveParams::Random(r) => Some(r),
            _ => None,
        }
    }

    /// The random drive's realisation for sample `index` (its key's `sample`); nothing
    /// for another drive.
    pub fn set_sample(&mut self, index: u64) {
        if let DriveParams::Random(r) = self {
            r.key.sample = index;
        }
    }

    /// The random drive's realisation `realisation` of parameter set `set` (its key's
    /// `sample` and `realisation`); nothing for another drive. `set_run(i, 0)` is
    /// `set_sample(i)`.
    pub fn set_run(&mut self, set: u64, realisation: u64) {
        if let DriveParams::Random(r) = self {
            r.key.sample = set;
            r.key.realisation = realisation;
        }
    }

    /// The random drive's time grid on step `dt` ([`RandomSpec::structure`]), None for
    /// another drive: samples side by side must have the same.
    pub fn random_structure(&self, dt: f64) -> Option<(usize, usize, usize)> {
        self.random().map(|r| r.spec.structure(dt))
    }

    /// The generator's parameters to change, if the drive is the generator.
    pub fn eccentric_mut(&mut self) -> Option<&mut EccentricParams> {
        match self {
            DriveParams::Eccentric(e) => Some(e),
            _ => None,
        }
    }

    /// The drive frequency f (Hz): the generator's, the harmonic force's fundamental,
    /// a random force's mean zero up-crossing rate ([`RandomParams::crossing_hz`]), or a
    /// measured history's mean frequency (NaN when it has none).
    pub fn f_hz(&self) -> f64 {
        match self {
            DriveParams::Eccentric(e) => e.f_hz,
            DriveParams::Harmonic(h) => h.f_hz,
            DriveParams::Measured(m) => m.mean_hz,
            DriveParams::Random(r) => r.crossing_hz(),
        }
    }

    /// An upper bound of the drive force's magnitude |F_d(t)| over time (N): for the
    /// generator α (2π f)² r (|m1| + |m2|) (the two rotating forces in phase), for a
    /// harmonic force √((Σ_h A_x,h)² + (Σ_h A_y,h)²) (every harmonic at its peak at once),
    /// for a random force 4 × its rms ([`RandomParams::force_bound_n`]: not a bound, a
    /// level exceeded 0.006 % of the time).
    pub fn force_bound_n(&self) -> f64 {
        match self {
            DriveParams::Random(r) => r.force_bound_n(),
            DriveParams::Eccentric(d) => {
                let w = 2.0 * std::f64::consts::PI * d.f_hz;
                (d.alpha * w * w * d.r * (d.m1.abs() + d.m2.abs())).abs()
            }
            DriveParams::Harmonic(h) => {
                let ax = h.fx.amplitude_n.abs()
                    + h.harmonics
                        .iter()
                        .map(|o| o.fx.amplitude_n.abs())
                        .sum::<f64>();
                let ay = h.fy.amplitude_n.abs()
                    + h.harmonics
                        .iter()
                        .map(|o| o.fy.amplitude_n.abs())
                        .sum::<f64>();
                ax.hypot(ay)
            }
            DriveParams::Measured(m) => (m.scale * m.peak_n).abs(),
        }
    }

    /// The highest frequency the drive has (Hz): f, or the highest harmonic's h f.
    pub fn highest_hz(&self) -> f64 {
        match self {
            DriveParams::Random(r) => r.spec.f_hi(),
            DriveParams::Eccentric(e) => e.f_hz,
            DriveParams::Harmonic(h) => {
                let top = h
                    .harmonics
                    .iter()
                    .map(|o| o.order)
                    .max()
                    .unwrap_or(1)
                    .max(1);
                h.f_hz * top as f64
            }
            DriveParams::Measured(m) => m.mean_hz,
        }
    }

    /// What drives the tube, in words (`the eccentric-mass generator`, `the harmonic
    /// force`).
    pub fn what(&self) -> &'static str {
        match self {
            DriveParams::Eccentric(_) => "the eccentric-mass generator",
            DriveParams::Harmonic(_) => "the prescribed harmonic force",
            DriveParams::Measured(_) => "the measured force history",
            DriveParams::Random(_) => "the random force",
        }
    }
}

/// Time integration of one sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeParams {
    /// Time step (s).
    pub dt: f64,
    /// Simulated duration (s).
    pub t_end: f64,
    /// Start of the averaging window (s).
    pub t_avg: f64,
}

impl TimeParams {
    /// Number of steps, and index of the first step whose end lies in the averaging window.
    pub fn steps(&self) -> (usize, usize) {
        let n = (self.t_end / self.dt).round() as usize;
        let i0 = ((self.t_avg / self.dt).round() as usize).min(n);
        (n, i0)
    }
}

/// Everything one sample needs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Params {
    /// Modal basis of the tube.
    pub basis: ModalBasis,
    /// The annular support.
    pub contact: ContactParams,
    /// Friction law and coefficients.
    pub friction: FrictionParams,
    /// The drive: the eccentric-mass generator or a prescribed force.
    pub drive: DriveParams,
    /// Time step, duration and averaging window.
    pub time: TimeParams,
    /// Regime classification thresholds.
    pub regimes: Regimes,
    /// The supports besides the wear specimen (whose contact and friction are
    /// [`Params::contact`] and [`Params::friction`], its shape values the modes'
    /// `phi_contact`), in the study's order; empty for a one-support rig.
    pub others: Vec<OtherSupport>,
}

/// A support besides the wear specimen: its shape value per mode, contact and friction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OtherSupport {
    /// The support's name (`supports[].name`).
    pub name: String,
    /// The shape φ_s,n of each mode of the basis at this support (dimensionless), in the
    /// basis's mode order.
    pub phi: Vec<f64>,
    /// Its contact law.
    pub contact: ContactParams,
    /// Its friction law.
    pub friction: FrictionParams,
}

impl Params {
    /// Stability limit of the kernel's integrator (s), see [`crate::dynamics::kernel`] and
    /// [`crate::dynamics::propagator::stability_limit`]: the modes themselves are
    /// propagated exactly (no limit); the contact springs act through the force kicks, and
    /// the limit is the smallest dt at which the linearised step map of the modal basis
    /// with one spring and one damper at the contact point grows (spectral radius > 1).
    /// One direction sees max(K_c, K_t) with max(C_c, C_t) (normal and tangential springs
    /// act in orthogonal directions, so one direction sees at most the larger). For one
    /// undamped mode this is the root of 2 cos ω dt − (K dt/(m ω)) sin ω dt = −2, near
    /// dt = 2/sqrt(ω² + K/m) (the central-difference limit of the stiffened mode); the
    /// tests `stability_limit_is_sharp` and `stability_limit_includes_the_stick_spring`
    /// run ±5 % around it. The regularised friction law adds a state-dependent damping
    /// μ F_n / v_reg that this static limit cannot include. Several supports: a spring and a
    /// damper at each ([`crate::dynamics::propagator::stability_limit_springs`]).
    pub fn stability_limit(&self) -> f64 {
        use crate::dynamics::propagator::{Spring, stability_limit_springs};
        let spring = |phi: Vec<f64>, c: &ContactParams, f: &FrictionParams| {
            let (k_t, c_t) = match f.model {
                FrictionModel::StickSlip => (f.k_t, f.c_t),
                FrictionModel::Regularized => (0.0, 0.0),
            };
            // one direction sees the larger spring (two faces' at a corner of lands,
            // [`Shape::directional`]); the larger damper with it
            Spring {
                phi,
                k: c.shape.directional(c.kc, k_t),
                c: c.shape.directional(c.cc, c_t),
            }
        };
        let phi_c = self.basis.modes.iter().map(|m| m.phi_contact).collect();
        let mut springs = vec![spring(phi_c, &self.contact, &self.friction)];
        for o in &self.others {
            springs.push(spring(o.phi.clone(), &o.contact, &o.friction));
        }
        stability_limit_springs(&self.basis, &springs)
    }
}

#[cfg(test)]
mod tests {
    use super::FrictionModel;

    #[test]
    fn friction_names_are_the_serde_names() {
        for m in [FrictionModel::StickSlip, FrictionModel::Regularized] {
            let yaml = serde_yaml::to_string(&m).unwrap();
            assert_eq!(yaml.trim(), m.as_str());
        }
    }
}
