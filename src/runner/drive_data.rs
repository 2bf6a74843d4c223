//! What a case's drive figure draws (the report only draws it): a random force's target
//! PSD against the Welch PSD of the force generated for one sample, or a harmonic force's
//! orbit (F_x, F_y) over one period, or a measured history as it is replayed (one period,
//! or the record's span when played once). Computed once per case, from the case's
//! nominal parameters (the realisation of sample 0 for a random force).

use crate::analysis::spectrum::welch;
use crate::dynamics::drive::Drive;
use crate::dynamics::params::DriveParams;
use crate::dynamics::random_force::RandomForce;
use crate::study::ResolvedCase;

/// Most fine steps of a random force generated for its figure (about 2 million: 16 MB).
const MAX_POINTS: usize = 1 << 21;

/// A drive's figure data (SI: Hz, N²/Hz, N).
#[derive(Debug, Clone, PartialEq)]
pub enum DriveData {
    /// A random force: at the Welch frequencies `f_hz` (inside the spectra's range), per
    /// direction given ("x", "y") the target PSD and the generated force's estimate.
    Spectrum {
        /// Frequencies (Hz).
        f_hz: Vec<f64>,
        /// (direction, target S, Welch estimate) per direction.
        dirs: Vec<(String, Vec<f64>, Vec<f64>)>,
        /// Seconds of force the estimate is of.
        seconds: f64,
        /// Welch segment length (points) and the fine step (s).
        segment: usize,
    },
    /// A harmonic force over one period of its fundamental: F_x, F_y (N) at 256 times.
    Orbit {
        /// F_x (N).
        fx: Vec<f64>,
        /// F_y (N).
        fy: Vec<f64>,
        /// The fundamental's frequency (Hz).
        f_hz: f64,
    },
    /// A measured force history as the kernel replays it (the record interpolated, times
    /// the nominal scale) at `t_s`: over one period when repeated, else over the record's
    /// span or the run, whichever is shorter.
    History {
        /// Times (s, from the record's start).
        t_s: Vec<f64>,
        /// F_x (N).
        fx: Vec<f64>,
        /// F_y (N).
        fy: Vec<f64>,
        /// The record's rows.
        rows: usize,
        /// Replayed periodically (else once).
        repeat: bool,
        /// The nominal scale on the record.
        scale: f64,
    },
}

/// Evenly spaced points of a measured history's figure (the figure thins them to its
/// pixels).
const HISTORY_POINTS: usize = 4000;

/// The drive figure's data of case `rc`; None for the eccentric generator (its force is
/// the paper's) or a drive that cannot be generated.
pub fn drive_data(rc: &ResolvedCase) -> Option<DriveData> {
    let p = rc.nominal_params();
    match &p.drive {
        DriveParams::Eccentric(_) => None,
        DriveParams::Measured(m) => {
            let r = m.replay()?;
            let span = if m.repeat {
                m.period_s
            } else {
                m.span_s.min(p.time.t_end)
            };
            let n = HISTORY_POINTS;
            if !(span > 0.0 && span.is_finite()) {
                return None;
            }
            let t_s: Vec<f64> = (0..n).map(|i| span * i as f64 / (n - 1) as f64).collect();
            let (fx, fy) = t_s.iter().map(|&t| r.force(t)).unzip();
            Some(DriveData::History {
                t_s,
                fx,
                fy,
                rows: m.rows,
                repeat: m.repeat,
                scale: m.scale,
            })
        }
        DriveParams::Harmonic(h) => {
            let d = Drive::new(&p.drive);
            let n = 256;
            let (fx, fy): (Vec<f64>, Vec<f64>) = (0..=n)
                .map(|i| d.force(i as f64 / (n as f64 * h.f_hz)))
                .unzip();
            Some(DriveData::Orbit {
                fx,
                fy,
                f_hz: h.f_hz,
            })
        }
        DriveParams::Random(r) => {
            let dt = p.time.dt;
            let steps = ((p.time.t_end / dt).round() as usize).min(MAX_POINTS);
            let (lo, hi) = [&r.spec.x, &r.spec.y]
                .into_iter()
                .flatten()
                .map(|q| q.range())
                .fold((f64::INFINITY, 0.0f64), |a, b| (a.0.min(b.0), a.1.max(b.1)));
            // a segment of at least 4 periods of the lowest frequency, at most an eighth
            // of the record (8 segments averaged, 50 % overlap: 15)
            let want = (4.0 / (lo * dt)).ceil() as usize;
            let seg = want.next_power_of_two().max(64).min(prev_pow2(steps / 8));
            let force = RandomForce::of(&r.spec, dt, &r.key);
            let h = force.history(steps);
            let mut f_hz = Vec::new();
            let mut dirs = Vec::new();
            for (k, psd) in [("x", &r.spec.x), ("y", &r.spec.y)] {
                let Some(psd) = psd else { continue };
                let x: Vec<f64> = h.iter().map(|v| if k == "x" { v.0 } else { v.1 }).collect();
                let (fr, s) = welch(&x, 1.0 / dt, seg)?;
                let keep: Vec<usize> = (0..fr.len())
                    .filter(|&i| fr[i] >= lo && fr[i] <= hi)
                    .collect();
                f_hz = keep.iter().map(|&i| fr[i]).collect();
                dirs.push((
                    k.to_string(),
                    keep.iter().map(|&i| psd.density(fr[i])).collect(),
                    keep.iter().map(|&i| s[i]).collect(),
                ));
            }
            Some(DriveData::Spectrum {
                f_hz,
                dirs,
                seconds: steps as f64 * dt,
                segment: seg,
            })
        }
    }
}

/// The largest power of two at most `n` (1 for 0).
fn prev_pow2(n: usize) -> usize {
    if n < 2 {
        1
    } else {
        1 << (usize::BITS - 1 - n.leading_zeros())
    }
}
