//! Modal model updating: fit some parameters of a beam model ([`BeamSpec`]) to a measured
//! modal table (frequencies f_n and, optionally, modal masses m_n), as the paper did for its
//! finite-element model ("the numerical parameters are adjusted on modal test", Delaune et
//! al. 2000, §3.2).
//!
//! # The problem
//!
//! The unknowns p_j (j = 1..k) are numbers of the beam spec named by a path
//! ([`get`]/[`set`]: `bodies.0.mass`, `root_k_rot`, `contact_at`, ...), each with bounds
//! [lo_j, hi_j]. For the model's lowest N modes, in ascending order and matched to the
//! table's N rows in order, the residuals are relative errors
//!
//! ```text
//!     r_f,n = w_f (f_n(p) / f̂_n − 1),      r_m,n = w_m (m_n(p) / m̂_n − 1)
//! ```
//!
//! (f̂, m̂ the measured values; r_m only for rows with a measured mass) and the fit minimises
//! the cost C(p) = ½ Σ r². The modal mass m_n = φ_nᵀ M φ_n (kg) depends on how the shape φ_n
//! is scaled ([`Normalisation`]): φ_contact = 1, max |w| over the beam = 1, or unit mass
//! (where every m_n = 1 kg and a mass row only makes sense if the table says 1 kg). The
//! frequencies do not depend on it, so a fit is made for each normalisation separately and
//! the one the beam reproduces best is the likelier reading of the table.
//!
//! # The optimiser
//!
//! Levenberg–Marquardt (K. Levenberg 1944, D. W. Marquardt 1963; Nocedal & Wright,
//! *Numerical Optimization*, 2nd ed., §10.3) with Marquardt's diagonal scaling,
//! `(JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr`, λ divided by 3 after a successful step and multiplied by
//! 4 after a failed one. It works in unbounded coordinates z_j: s_j = 1 / (1 + e^{−z_j}) ∈
//! (0, 1) and p_j = lo_j (hi_j / lo_j)^{s_j} when lo_j > 0 (a log scale: the unknowns span
//! decades, and relative steps are what matter), p_j = lo_j + s_j (hi_j − lo_j) otherwise. So
//! every trial point is inside the bounds; an unknown whose best value lies on a bound ends
//! with s_j near 0 or 1 and is flagged ([`AT_BOUND`]). The Jacobian is by central
//! differences in z (step [`FD_STEP`]); a trial point where the beam cannot be solved (e.g.
//! the contact on a node of a mode, under φ_contact = 1) counts as an infinite cost.
//!
//! LM finds a local minimum. To look for the global one, it is started from the model's own
//! values (clamped into the bounds) and from `starts − 1` points of a Halton sequence in
//! s-space (bases 2, 3, 5, ...: deterministic, evenly spread); the lowest final cost wins
//! (the first start in that order on a tie), and the number of starts that reached it (to
//! 1e-6 of its cost) says how sure that is.

use super::{BeamError, BeamSpec, Normalisation, solve};
use serde::Serialize;

/// Central-difference step in the unbounded coordinate z.
pub const FD_STEP: f64 = 1e-4;
/// An unknown whose bounded coordinate s is within this of 0 or 1 is reported at its bound.
pub const AT_BOUND: f64 = 5e-3;
/// An unknown whose sensitivity (see [`Fitted::sensitivity`]) is below this is reported as
/// not determined by the table: moving it by a tenth of its range changes the relative errors
/// by less than 1 %.
pub const UNDETERMINED: f64 = 1e-2;
/// A start whose final cost is within this relative amount of the best counts as reaching it.
const SAME_COST: f64 = 1e-6;
/// |z| never exceeds this (s within 3e-7 of a bound).
const Z_MAX: f64 = 15.0;

/// One measured row of the table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Target {
    /// Measured natural frequency (Hz).
    pub f_hz: f64,
    /// Measured modal mass (kg) in the normalisation being compared, if measured.
    pub m_kg: Option<f64>,
}

/// One unknown of the fit: a number of the beam spec and its bounds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unknown {
    /// Path of the number in the beam spec (see [`get`]).
    pub path: String,
    /// Lower bound (in the unit of the number).
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// Weights of the frequency and the mass residuals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Weights {
    /// Weight of every relative frequency error.
    pub f: f64,
    /// Weight of every relative modal-mass error.
    pub m: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Weights { f: 1.0, m: 1.0 }
    }
}

/// How hard the optimiser tries.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Options {
    /// Number of starts (the model's values, then Halton points); at least 1.
    pub starts: usize,
    /// Levenberg–Marquardt iterations per start.
    pub max_iterations: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            starts: 16,
            max_iterations: 200,
        }
    }
}

/// What can go wrong in a fit.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// A path does not name a number of the beam spec.
    #[error("`{path}`: {reason}")]
    BadPath {
        /// The path as given.
        path: String,
        /// Why it is not a fittable number.
        reason: String,
    },
    /// The bounds are not an interval.
    #[error("`{path}`: the bounds [{min}, {max}] must be finite with min < max")]
    BadBounds {
        /// Path of the unknown.
        path: String,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// Nothing to fit to.
    #[error("no measured mode to fit to")]
    NoTargets,
    /// The beam model cannot be solved at the given values.
    #[error("the beam model cannot be solved: {0}")]
    Beam(#[from] BeamError),
    /// No start could be solved.
    #[error("the beam model could not be solved at any start point of the fit")]
    NoStart,
}

/// The beam's n-th mode against the n-th measured row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeRow {
    /// 1-based mode number.
    pub mode: usize,
    /// Measured frequency (Hz).
    pub f_measured: f64,
    /// Model frequency (Hz).
    pub f_model: f64,
    /// Relative frequency error f_model / f_measured − 1.
    pub f_error: f64,
    /// Measured modal mass (kg), if any.
    pub m_measured: Option<f64>,
    /// Model modal mass (kg) in the normalisation of the comparison.
    pub m_model: f64,
    /// Relative mass error m_model / m_measured − 1, if measured.
    pub m_error: Option<f64>,
    /// Model shape at the contact point in that normalisation.
    pub phi_contact: f64,
    /// Model shape at the drive point in that normalisation.
    pub phi_drive: f64,
}

/// A beam model compared with the table under one normalisation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// The normalisation of the model's modal masses.
    pub normalisation: Normalisation,
    /// One row per measured mode.
    pub rows: Vec<ModeRow>,
    /// RMS of all relative errors (frequencies and masses together, unweighted).
    pub rms: f64,
    /// RMS of the relative frequency errors.
    pub rms_f: f64,
    /// RMS of the relative mass errors (0 when no mass is measured).
    pub rms_m: f64,
    /// The weighted cost ½ Σ r².
    pub cost: f64,
}

/// Which bound an unknown ended on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    /// The lower bound.
    Min,
    /// The upper bound.
    Max,
}

/// The fitted value of one unknown.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fitted {
    /// Path of the number in the beam spec.
    pub path: String,
    /// The model's own value before the fit.
    pub start: f64,
    /// The fitted value.
    pub value: f64,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// Whether the value ended on a bound (the table asks for more than the bounds allow).
    pub at_bound: Option<Bound>,
    /// How much the table says about this unknown at the fit: the norm of the change of the
    /// (weighted) relative errors when it moves by a tenth of its range (of its log range
    /// when min > 0), from a secant over ±5 % of the range (one-sided at a bound). None if
    /// the model cannot be solved there.
    pub sensitivity: Option<f64>,
    /// The sensitivity is below [`UNDETERMINED`]: the table does not fix this unknown (its
    /// fitted value is arbitrary; choose it by other means).
    pub undetermined: bool,
}

/// The best fit under one normalisation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitResult {
    /// The normalisation fitted.
    pub normalisation: Normalisation,
    /// The fitted unknowns.
    pub unknowns: Vec<Fitted>,
    /// The fitted model against the table.
    pub evaluation: Evaluation,
    /// Starts made (including those that could not be solved).
    pub starts: usize,
    /// Starts that reached the best cost (to 1e-6 relative).
    pub starts_at_best: usize,
    /// 0-based index of the start that gave the best fit (0 = the model's own values).
    pub best_start: usize,
    /// Beam solves made in all.
    pub solves: usize,
}

/// Splits `bodies.0.mass` into ("bodies", Some(0), "mass"); `root_k_rot` into
/// ("root_k_rot", None, "").
fn parse(path: &str) -> Result<(&str, Option<usize>, &str), FitError> {
    let bad = |reason: &str| FitError::BadPath {
        path: path.to_string(),
        reason: reason.to_string(),
    };
    let parts: Vec<&str> = path.split('.').collect();
    match parts.as_slice() {
        [k] => Ok((k, None, "")),
        [list, i, field] => {
            let i: usize = i
                .parse()
                .map_err(|_| bad("the middle part must be a list index (`bodies.0.mass`)"))?;
            Ok((list, Some(i), field))
        }
        _ => Err(bad(
            "expected `root_k_rot`, `contact_at`, `bodies.<i>.<field>` or `segments.<i>.<field>`",
        )),
    }
}

/// Mutable reference to the number of `spec` named by `path`:
/// `root_k_rot`, `contact_at`, `drive_at` (a position drive),
/// `bodies.<i>.{at, mass, inertia, offset, k_rot}`,
/// `segments.<i>.{length, d_outer, d_inner, e, rho, added_mass_per_length, joint_k_rot}`.
/// A spring that is not set (rigid) cannot be fitted: set it first.
fn slot<'a>(spec: &'a mut BeamSpec, path: &str) -> Result<&'a mut f64, FitError> {
    let bad = |reason: String| FitError::BadPath {
        path: path.to_string(),
        reason,
    };
    let unset =
        || bad("this spring is not set (a rigid joint); give it a value to fit it".to_string());
    let (head, index, field) = parse(path)?;
    match (head, index) {
        ("root_k_rot", None) => spec.root_k_rot.as_mut().ok_or_else(unset),
        ("contact_at", None) => Ok(&mut spec.contact_at),
        ("drive_at", None) => match &mut spec.drive_at {
            super::DrivePoint::Position(p) => Ok(p),
            super::DrivePoint::Body(_) => Err(bad(
                "the drive is at a body; fit the body's `at` or `offset` instead".to_string(),
            )),
        },
        ("bodies", Some(i)) => {
            let n = spec.bodies.len();
            let b = spec
                .bodies
                .get_mut(i)
                .ok_or_else(|| bad(format!("there are {n} bodies")))?;
            match field {
                "at" => Ok(&mut b.at),
                "mass" => Ok(&mut b.mass),
                "inertia" => Ok(&mut b.inertia),
                "offset" => Ok(&mut b.offset),
                "k_rot" => b.k_rot.as_mut().ok_or_else(unset),
                _ => Err(bad(
                    "a body's fittable numbers are at, mass, inertia, offset, k_rot".to_string(),
                )),
            }
        }
        ("segments", Some(i)) => {
            let n = spec.segments.len();
            let s = spec
                .segments
                .get_mut(i)
                .ok_or_else(|| bad(format!("there are {n} segments")))?;
            match field {
                "length" => Ok(&mut s.length),
                "d_outer" => Ok(&mut s.d_outer),
                "d_inner" => Ok(&mut s.d_inner),
                "e" => Ok(&mut s.e),
                "rho" => Ok(&mut s.rho),
                "added_mass_per_length" => Ok(&mut s.added_mass_per_length),
                "joint_k_rot" => s.joint_k_rot.as_mut().ok_or_else(unset),
                _ => Err(bad("a segment's fittable numbers are length, d_outer, d_inner, e, rho, added_mass_per_length, joint_k_rot".to_string())),
            }
        }
        _ => Err(bad(
            "expected `root_k_rot`, `contact_at`, `drive_at`, `bodies.<i>.<field>` or `segments.<i>.<field>`"
                .to_string(),
        )),
    }
}

/// The number of `spec` named by `path` (see [`slot`] for the paths).
pub fn get(spec: &BeamSpec, path: &str) -> Result<f64, FitError> {
    let mut s = spec.clone();
    slot(&mut s, path).map(|v| *v)
}

/// Sets the number of `spec` named by `path` to `value`.
pub fn set(spec: &mut BeamSpec, path: &str, value: f64) -> Result<(), FitError> {
    *slot(spec, path)? = value;
    Ok(())
}

/// Checks the unknowns against `spec`: every path resolves, the bounds are an interval, and
/// the model is valid at each bound (so that the fit never leaves the model's domain).
/// Errors name the unknown's index.
pub fn check_unknowns(spec: &BeamSpec, unknowns: &[Unknown]) -> Result<(), (usize, FitError)> {
    for (i, u) in unknowns.iter().enumerate() {
        get(spec, &u.path).map_err(|e| (i, e))?;
        if !(u.min.is_finite() && u.max.is_finite() && u.min < u.max) {
            return Err((
                i,
                FitError::BadBounds {
                    path: u.path.clone(),
                    min: u.min,
                    max: u.max,
                },
            ));
        }
        for v in [u.min, u.max] {
            let mut s = spec.clone();
            set(&mut s, &u.path, v).map_err(|e| (i, e))?;
            s.validate().map_err(|e| {
                (
                    i,
                    FitError::BadPath {
                        path: u.path.clone(),
                        reason: format!("the model is not valid at the bound {v}: {e}"),
                    },
                )
            })?;
        }
    }
    Ok(())
}

/// Compares the beam model `spec` with the table under `norm`.
pub fn evaluate(
    spec: &BeamSpec,
    targets: &[Target],
    norm: Normalisation,
    weights: Weights,
) -> Result<Evaluation, FitError> {
    if targets.is_empty() {
        return Err(FitError::NoTargets);
    }
    let modes = solve(spec, targets.len(), norm)?;
    let rows: Vec<ModeRow> = modes
        .iter()
        .zip(targets)
        .enumerate()
        .map(|(i, (m, t))| ModeRow {
            mode: i + 1,
            f_measured: t.f_hz,
            f_model: m.f_hz,
            f_error: m.f_hz / t.f_hz - 1.0,
            m_measured: t.m_kg,
            m_model: m.m_kg,
            m_error: t.m_kg.map(|x| m.m_kg / x - 1.0),
            phi_contact: m.phi_contact,
            phi_drive: m.phi_drive,
        })
        .collect();
    let ef: Vec<f64> = rows.iter().map(|r| r.f_error).collect();
    let em: Vec<f64> = rows.iter().filter_map(|r| r.m_error).collect();
    let ms = |v: &[f64]| v.iter().map(|e| e * e).sum::<f64>();
    let rms_of = |v: &[f64]| {
        if v.is_empty() {
            0.0
        } else {
            (ms(v) / v.len() as f64).sqrt()
        }
    };
    let all: Vec<f64> = ef.iter().chain(&em).copied().collect();
    let cost = 0.5 * (weights.f * weights.f * ms(&ef) + weights.m * weights.m * ms(&em));
    Ok(Evaluation {
        normalisation: norm,
        rms: rms_of(&all),
        rms_f: rms_of(&ef),
        rms_m: rms_of(&em),
        cost,
        rows,
    })
}

/// The bounded map of one unknown: z ↦ p (see the module documentation).
#[derive(Debug, Clone, Copy)]
struct Map {
    lo: f64,
    hi: f64,
    log: bool,
}

impl Map {
    fn new(u: &Unknown) -> Map {
        Map {
            lo: u.min,
            hi: u.max,
            log: u.min > 0.0,
        }
    }
    fn s_of_z(z: f64) -> f64 {
        1.0 / (1.0 + (-z).exp())
    }
    fn p_of_s(&self, s: f64) -> f64 {
        if self.log {
            (self.lo.ln() + s * (self.hi.ln() - self.lo.ln())).exp()
        } else {
            self.lo + s * (self.hi - self.lo)
        }
    }
    fn s_of_p(&self, p: f64) -> f64 {
        let s = if self.log {
            (p.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
        } else {
            (p - self.lo) / (self.hi - self.lo)
        };
        s.clamp(0.0, 1.0)
    }
    fn z_of_s(s: f64) -> f64 {
        let s = s.clamp(1e-6, 1.0 - 1e-6);
        (s / (1.0 - s)).ln().clamp(-Z_MAX, Z_MAX)
    }
    fn p(&self, z: f64) -> f64 {
        self.p_of_s(Self::s_of_z(z))
    }
}

/// The residual function of one fit, counting its solves.
struct Problem<'a> {
    spec: &'a BeamSpec,
    unknowns: &'a [Unknown],
    maps: Vec<Map>,
    targets: &'a [Target],
    norm: Normalisation,
    weights: Weights,
    solves: usize,
}

impl Problem<'_> {
    fn spec_at(&self, z: &[f64]) -> BeamSpec {
        let mut s = self.spec.clone();
        for ((u, m), &zj) in self.unknowns.iter().zip(&self.maps).zip(z) {
            // paths were checked by `check_unknowns`
            let _ = set(&mut s, &u.path, m.p(zj));
        }
        s
    }

    /// Weighted residuals at z, or None where the beam cannot be solved.
    fn residuals(&mut self, z: &[f64]) -> Option<Vec<f64>> {
        self.solves += 1;
        let s = self.spec_at(z);
        let modes = solve(&s, self.targets.len(), self.norm).ok()?;
        let mut r = Vec::with_capacity(2 * self.targets.len());
        for (m, t) in modes.iter().zip(self.targets) {
            r.push(self.weights.f * (m.f_hz / t.f_hz - 1.0));
            if let Some(mm) = t.m_kg {
                r.push(self.weights.m * (m.m_kg / mm - 1.0));
            }
        }
        r.iter().all(|v| v.is_finite()).then_some(r)
    }

    /// Central-difference Jacobian at z (one-sided where a side cannot be solved).
    fn jacobian(&mut self, z: &[f64], r0: &[f64]) -> Vec<Vec<f64>> {
        let k = z.len();
        let mut cols = Vec::with_capacity(k);
        for j in 0..k {
            let mut zp = z.to_vec();
            let mut zm = z.to_vec();
            zp[j] += FD_STEP;
            zm[j] -= FD_STEP;
            let rp = self.residuals(&zp);
            let rm = self.residuals(&zm);
            let col: Vec<f64> = match (rp, rm) {
                (Some(p), Some(m)) => p
                    .iter()
                    .zip(&m)
                    .map(|(a, b)| (a - b) / (2.0 * FD_STEP))
                    .collect(),
                (Some(p), None) => p.iter().zip(r0).map(|(a, b)| (a - b) / FD_STEP).collect(),
                (None, Some(m)) => r0.iter().zip(&m).map(|(a, b)| (a - b) / FD_STEP).collect(),
                (None, None) => vec![0.0; r0.len()],
            };
            cols.push(col);
        }
        cols
    }

    /// Levenberg–Marquardt from z0; returns the final z and cost, or None if z0 cannot be
    /// solved.
    fn minimise(&mut self, z0: Vec<f64>, max_iterations: usize) -> Option<(Vec<f64>, f64)> {
        let cost = |r: &[f64]| 0.5 * r.iter().map(|v| v * v).sum::<f64>();
        let mut z = z0;
        let mut r = self.residuals(&z)?;
        let mut c = cost(&r);
        let mut lambda = 1e-3;
        let k = z.len();
        for _ in 0..max_iterations {
            let jc = self.jacobian(&z, &r);
            // normal equations: A = JᵀJ, g = Jᵀr
            let mut a = vec![vec![0.0; k]; k];
            let mut g = vec![0.0; k];
            for i in 0..k {
                g[i] = jc[i].iter().zip(&r).map(|(x, y)| x * y).sum();
                for j in 0..k {
                    a[i][j] = jc[i].iter().zip(&jc[j]).map(|(x, y)| x * y).sum();
                }
            }
            let dmax = (0..k).map(|i| a[i][i]).fold(0.0, f64::max);
            if dmax <= 0.0 || g.iter().map(|v| v.abs()).fold(0.0, f64::max) < 1e-14 {
                break;
            }
            let mut improved = false;
            for _ in 0..30 {
                let mut m = a.clone();
                for (i, row) in m.iter_mut().enumerate() {
                    row[i] += lambda * (a[i][i] + 1e-9 * dmax);
                }
                let Some(delta) = solve_spd(m, g.iter().map(|v| -v).collect()) else {
                    lambda *= 4.0;
                    continue;
                };
                let zt: Vec<f64> = z
                    .iter()
                    .zip(&delta)
                    .map(|(a, d)| (a + d).clamp(-Z_MAX, Z_MAX))
                    .collect();
                match self.residuals(&zt) {
                    Some(rt) if cost(&rt) < c => {
                        let ct = cost(&rt);
                        let step: f64 = delta.iter().map(|d| d * d).sum::<f64>().sqrt();
                        let small = c - ct <= 1e-12 * c.max(1e-300) || step < 1e-9;
                        z = zt;
                        r = rt;
                        c = ct;
                        lambda = (lambda / 3.0).max(1e-12);
                        improved = !small;
                        break;
                    }
                    _ => lambda *= 4.0,
                }
                if lambda > 1e12 {
                    break;
                }
            }
            if !improved {
                break;
            }
        }
        Some((z, c))
    }
}

/// Solves the symmetric positive definite system A x = b by Cholesky (None if not SPD).
fn solve_spd(a: Vec<Vec<f64>>, b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    let m = nalgebra::DMatrix::from_fn(n, n, |i, j| a[i][j]);
    if m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let x = nalgebra::Cholesky::new(m)?.solve(&nalgebra::DVector::from_vec(b));
    x.iter()
        .all(|v| v.is_finite())
        .then(|| x.iter().copied().collect())
}

/// The j-th coordinate (0-based) of the i-th point (1-based) of the Halton sequence.
fn halton(i: usize, j: usize) -> f64 {
    const PRIMES: [usize; 16] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53];
    let b = PRIMES[j % PRIMES.len()];
    let (mut f, mut x, mut n) = (1.0, 0.0, i);
    while n > 0 {
        f /= b as f64;
        x += f * (n % b) as f64;
        n /= b;
    }
    x
}

/// Fits `unknowns` of `spec` to `targets` under `norm` (see the module documentation).
pub fn fit(
    spec: &BeamSpec,
    unknowns: &[Unknown],
    targets: &[Target],
    norm: Normalisation,
    weights: Weights,
    options: Options,
) -> Result<FitResult, FitError> {
    if targets.is_empty() {
        return Err(FitError::NoTargets);
    }
    check_unknowns(spec, unknowns).map_err(|(_, e)| e)?;
    let mut pb = Problem {
        spec,
        unknowns,
        maps: unknowns.iter().map(Map::new).collect(),
        targets,
        norm,
        weights,
        solves: 0,
    };
    let own: Vec<f64> = unknowns
        .iter()
        .map(|u| get(spec, &u.path))
        .collect::<Result<_, _>>()?;
    let starts = options.starts.max(1);
    let mut finals: Vec<Option<(Vec<f64>, f64)>> = Vec::with_capacity(starts);
    for i in 0..starts {
        let s0: Vec<f64> = if i == 0 {
            own.iter()
                .zip(&pb.maps)
                .map(|(&p, m)| m.s_of_p(p))
                .collect()
        } else {
            (0..unknowns.len()).map(|j| halton(i, j)).collect()
        };
        let z0: Vec<f64> = s0.into_iter().map(Map::z_of_s).collect();
        finals.push(pb.minimise(z0, options.max_iterations));
    }
    let (best_start, (zb, cb)) = finals
        .iter()
        .enumerate()
        .filter_map(|(i, f)| f.as_ref().map(|f| (i, f)))
        .min_by(|a, b| a.1.1.total_cmp(&b.1.1).then(a.0.cmp(&b.0)))
        .ok_or(FitError::NoStart)?;
    let starts_at_best = finals
        .iter()
        .flatten()
        .filter(|(_, c)| *c <= cb + SAME_COST * cb.max(1e-30))
        .count();
    let best = pb.spec_at(zb);
    let evaluation = evaluate(&best, targets, norm, weights)?;
    // sensitivities: secants over a tenth of each range (a derivative would see the
    // small jumps of the mesh as the contact or a body moves past a node)
    let sb: Vec<f64> = zb.iter().map(|&z| Map::s_of_z(z)).collect();
    let mut sens = Vec::with_capacity(sb.len());
    for j in 0..sb.len() {
        let at = |pb: &mut Problem, sj: f64| {
            let mut s = sb.clone();
            s[j] = sj;
            let z: Vec<f64> = s.into_iter().map(Map::z_of_s).collect();
            pb.residuals(&z)
        };
        let (lo, hi) = ((sb[j] - 0.05).max(0.0), (sb[j] + 0.05).min(1.0));
        sens.push(match (at(&mut pb, lo), at(&mut pb, hi)) {
            (Some(a), Some(b)) => Some(
                a.iter()
                    .zip(&b)
                    .map(|(x, y)| (y - x) * (y - x))
                    .sum::<f64>()
                    .sqrt()
                    * 0.1
                    / (hi - lo),
            ),
            _ => None,
        });
    }
    let fitted = unknowns
        .iter()
        .zip(&pb.maps)
        .zip(zb)
        .zip(&own)
        .zip(sens)
        .map(|((((u, m), &z), &start), sensitivity)| {
            let s = Map::s_of_z(z);
            let at_bound = if s < AT_BOUND {
                Some(Bound::Min)
            } else if s > 1.0 - AT_BOUND {
                Some(Bound::Max)
            } else {
                None
            };
            Fitted {
                sensitivity,
                undetermined: sensitivity.is_some_and(|x| x < UNDETERMINED),
                path: u.path.clone(),
                start,
                value: m.p(z),
                min: u.min,
                max: u.max,
                at_bound,
            }
        })
        .collect();
    Ok(FitResult {
        normalisation: norm,
        unknowns: fitted,
        evaluation,
        starts,
        starts_at_best,
        best_start,
        solves: pb.solves,
    })
}

/// The spec with the fitted values of `result` put in.
pub fn apply(spec: &BeamSpec, result: &FitResult) -> Result<BeamSpec, FitError> {
    let mut s = spec.clone();
    for u in &result.unknowns {
        set(&mut s, &u.path, u.value)?;
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rig::beam::{Body, DrivePoint, Segment};

    /// The paper's rig read as in studies/delaune2000.yaml, 12 elements (fast).
    fn rig() -> BeamSpec {
        BeamSpec {
            root_k_rot: Some(1e4),
            segments: vec![Segment {
                length: 0.551,
                d_outer: 13.8e-3,
                d_inner: 9.5e-3,
                e: 2.14e11,
                rho: 8440.0,
                added_mass_per_length: 0.0,
                elements: 12,
                joint_k_rot: None,
            }],
            bodies: vec![Body {
                at: 0.551,
                mass: 1.51,
                inertia: 1.58e-3,
                offset: 0.0295,
                k_rot: Some(1e3),
            }],
            contact_at: 0.404,
            drive_at: DrivePoint::Body(0),
        }
    }

    fn u(path: &str, min: f64, max: f64) -> Unknown {
        Unknown {
            path: path.into(),
            min,
            max,
        }
    }

    /// The modal table of `spec` itself under `norm`.
    fn own_table(spec: &BeamSpec, n: usize, norm: Normalisation) -> Vec<Target> {
        solve(spec, n, norm)
            .unwrap()
            .iter()
            .map(|m| Target {
                f_hz: m.f_hz,
                m_kg: Some(m.m_kg),
            })
            .collect()
    }

    /// The fit recovers known parameters from their own modal table: the table is made by
    /// a beam with known generator mass, inertia, K2, K1 (and support position, under
    /// φ_contact = 1, where the masses depend on it), the fit starts from the paper's
    /// values. Tolerance: 1 % on every parameter, RMS relative error below 1e-5.
    #[test]
    fn recovers_known_parameters_from_their_own_table() {
        let mut truth = rig();
        truth.bodies[0].mass = 0.8;
        truth.bodies[0].inertia = 1.1e-3;
        truth.bodies[0].k_rot = Some(2.2e3);
        truth.root_k_rot = Some(5.0e3);
        truth.contact_at = 0.35;
        for (norm, with_contact) in [
            (Normalisation::Contact, true),
            (Normalisation::MaxAbs, false),
        ] {
            let table = own_table(&truth, 6, norm);
            let mut unknowns = vec![
                u("bodies.0.mass", 0.3, 3.0),
                u("bodies.0.inertia", 1e-4, 1e-2),
                u("bodies.0.k_rot", 1e2, 1e4),
                u("root_k_rot", 2e3, 1e5),
            ];
            let mut start = rig();
            if with_contact {
                unknowns.push(u("contact_at", 0.25, 0.54));
            } else {
                // under max |φ| = 1 the support position changes neither f nor m
                start.contact_at = truth.contact_at;
            }
            let options = Options {
                starts: 4,
                max_iterations: 200,
            };
            let r = fit(&start, &unknowns, &table, norm, Weights::default(), options).unwrap();
            eprintln!(
                "{norm:?}: rms {:.2e}, best start {}, {} solves",
                r.evaluation.rms, r.best_start, r.solves
            );
            assert!(r.evaluation.rms < 1e-5, "rms {}", r.evaluation.rms);
            for f in &r.unknowns {
                let want = get(&truth, &f.path).unwrap();
                eprintln!(
                    "  {} = {:.6e} (truth {want:.6e}, start {:.4e})",
                    f.path, f.value, f.start
                );
                assert!(
                    ((f.value - want) / want).abs() < 0.01,
                    "{}: {} vs {want}",
                    f.path,
                    f.value
                );
                assert_eq!(f.at_bound, None);
                assert!(!f.undetermined, "{}", f.path);
            }
        }
    }

    /// The per-normalisation comparison against an independent computation from the
    /// unit-mass shapes: m_contact = 1/φc², m_max_abs = 1/max|w|² (φ scaled by 1/φc or
    /// 1/max|w| scales φᵀMφ = 1 by its square); errors and RMS recomputed by hand.
    #[test]
    fn per_normalisation_table_matches_the_unit_mass_shapes() {
        let spec = rig();
        let table: Vec<Target> = [(11.1, 0.83), (96.0, 0.45), (239.0, 0.25)]
            .iter()
            .map(|&(f, m)| Target {
                f_hz: f,
                m_kg: Some(m),
            })
            .collect();
        let unit = solve(&spec, 3, Normalisation::UnitMass).unwrap();
        for norm in [Normalisation::Contact, Normalisation::MaxAbs] {
            let e = evaluate(&spec, &table, norm, Weights { f: 1.0, m: 2.0 }).unwrap();
            let mut sq = Vec::new();
            let mut cost = 0.0;
            for ((row, t), um) in e.rows.iter().zip(&table).zip(&unit) {
                let scale = match norm {
                    Normalisation::Contact => um.phi_contact,
                    _ => um.node_w.iter().fold(0.0f64, |a, w| a.max(w.abs())),
                };
                let m = 1.0 / (scale * scale);
                assert!(
                    (row.m_model - m).abs() < 1e-9 * m,
                    "{norm:?}: {} vs {m}",
                    row.m_model
                );
                assert!((row.f_model - um.f_hz).abs() < 1e-9 * um.f_hz);
                let ef = um.f_hz / t.f_hz - 1.0;
                let em = m / t.m_kg.unwrap() - 1.0;
                assert!((row.f_error - ef).abs() < 1e-9);
                assert!((row.m_error.unwrap() - em).abs() < 1e-8);
                sq.push(ef * ef);
                sq.push(em * em);
                cost += 0.5 * (ef * ef + 4.0 * em * em);
            }
            let rms = (sq.iter().sum::<f64>() / sq.len() as f64).sqrt();
            assert!((e.rms - rms).abs() < 1e-9 * rms);
            assert!((e.cost - cost).abs() < 1e-9 * cost);
        }
        // a row without a measured mass counts its frequency only
        let t = [Target {
            f_hz: 11.1,
            m_kg: None,
        }];
        let e = evaluate(&spec, &t, Normalisation::Contact, Weights::default()).unwrap();
        assert_eq!(e.rows[0].m_error, None);
        assert!((e.rms - e.rows[0].f_error.abs()).abs() < 1e-12);
        assert_eq!(e.rms_m, 0.0);
    }

    /// An unknown the table cannot see is reported as such: under max |φ| = 1 neither the
    /// frequencies nor the masses depend on where the support is.
    #[test]
    fn support_position_is_undetermined_under_max_abs() {
        let spec = rig();
        let table = own_table(&spec, 4, Normalisation::MaxAbs);
        let unknowns = [u("bodies.0.mass", 0.3, 3.0), u("contact_at", 0.25, 0.54)];
        let options = Options {
            starts: 2,
            max_iterations: 50,
        };
        let r = fit(
            &spec,
            &unknowns,
            &table,
            Normalisation::MaxAbs,
            Weights::default(),
            options,
        )
        .unwrap();
        assert!(!r.unknowns[0].undetermined);
        assert!(r.unknowns[1].undetermined, "{:?}", r.unknowns[1]);
        assert!((r.unknowns[0].value / 1.51 - 1.0).abs() < 1e-3);
    }

    #[test]
    fn paths_and_bounds_are_checked() {
        let spec = rig();
        assert_eq!(get(&spec, "bodies.0.mass").unwrap(), 1.51);
        assert_eq!(get(&spec, "root_k_rot").unwrap(), 1e4);
        let mut s = spec.clone();
        set(&mut s, "segments.0.added_mass_per_length", 0.1).unwrap();
        assert_eq!(s.segments[0].added_mass_per_length, 0.1);
        for (path, frag) in [
            ("bodies.1.mass", "there are 1 bodies"),
            ("bodies.0.colour", "fittable numbers"),
            ("bodies.x.mass", "list index"),
            ("segments.0.joint_k_rot", "not set"),
            ("drive_at", "drive is at a body"),
            ("a.b", "expected"),
        ] {
            let e = get(&spec, path).unwrap_err().to_string();
            assert!(e.contains(frag), "{path}: {e}");
        }
        let e = check_unknowns(
            &spec,
            &[u("bodies.0.mass", 0.3, 3.0), u("bodies.0.mass", 2.0, 1.0)],
        )
        .unwrap_err();
        assert_eq!(e.0, 1);
        assert!(matches!(e.1, FitError::BadBounds { .. }));
        let e = check_unknowns(&spec, &[u("bodies.0.mass", 0.0, 3.0)]).unwrap_err();
        assert!(
            e.1.to_string().contains("not valid at the bound 0"),
            "{}",
            e.1
        );
        let e = check_unknowns(&spec, &[u("contact_at", 0.3, 0.7)]).unwrap_err();
        assert!(e.1.to_string().contains("bound 0.7"), "{}", e.1);
        assert!(matches!(
            fit(
                &spec,
                &[],
                &[],
                Normalisation::Contact,
                Weights::default(),
                Options::default()
            ),
            Err(FitError::NoTargets)
        ));
    }

    #[test]
    fn bounded_map_and_linear_algebra() {
        for m in [
            Map::new(&u("x", 0.5, 8.0)),
            Map::new(&u("x", 0.0, 0.3)),
            Map::new(&u("x", -1.0, 1.0)),
        ] {
            for p in [m.lo + 0.1 * (m.hi - m.lo), 0.5 * (m.lo + m.hi), m.hi - 1e-3] {
                let z = Map::z_of_s(m.s_of_p(p));
                assert!(
                    (m.p(z) - p).abs() < 1e-9 * (m.hi - m.lo),
                    "{p} -> {}",
                    m.p(z)
                );
            }
            assert!(m.p(-Z_MAX) >= m.lo && m.p(Z_MAX) <= m.hi);
        }
        // log scale: the middle of s is the geometric mean
        let m = Map::new(&u("x", 0.5, 8.0));
        assert!((m.p_of_s(0.5) - 2.0).abs() < 1e-12);
        // A x = b, A SPD
        let a = vec![
            vec![4.0, 1.0, 0.5],
            vec![1.0, 3.0, 0.2],
            vec![0.5, 0.2, 2.0],
        ];
        let x = [1.0, -2.0, 0.5];
        let b: Vec<f64> = a
            .iter()
            .map(|r| r.iter().zip(&x).map(|(p, q)| p * q).sum())
            .collect();
        let got = solve_spd(a, b).unwrap();
        for (g, w) in got.iter().zip(&x) {
            assert!((g - w).abs() < 1e-12);
        }
        assert!(solve_spd(vec![vec![1.0, 2.0], vec![2.0, 1.0]], vec![1.0, 1.0]).is_none());
        // Halton: base 2 and 3 radical inverses
        assert_eq!(halton(1, 0), 0.5);
        assert_eq!(halton(3, 0), 0.75);
        assert!((halton(2, 1) - 2.0 / 3.0).abs() < 1e-15);
    }
}
