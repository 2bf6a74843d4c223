//! `wearwork bench`'s rig rows (issue 31): the cost per time step of the supports the
//! kernel can simulate — flat bars, a trefoil, a quatrefoil, two supports — and of a
//! random drive (issue 32) against the study's own one-ring rig, on the same samples,
//! side by side in one run.
//!
//! Each variant is the study's first case's samples (a batch's worth, shortened as the
//! kernel rows are) with only the support changed: the shape (the same gap, so the tube
//! reaches the faces as it reaches the ring), or a second ring support (`guide`, shape
//! values 0.6 of the wear specimen's, the same stiffness): with the same gap it is never
//! reached (the wear specimen's ring stops the tube first), with 0.6 of the gap both are
//! touched (about 70 % of the time each on the paper study's case 1). The
//! variants are timed in turn, `repeat` rounds, and each keeps its best round, so a
//! drift of the machine's speed during the run affects them alike.

use crate::dynamics::{self, LaneKernel, OtherSupport, Params, Shape};
use serde::Serialize;
use std::time::Instant;

/// One rig variant's cost.
#[derive(Debug, Clone, Serialize)]
pub struct RigTime {
    /// The variant, e.g. `flat bars` or `two supports (ring + ring)`.
    pub what: String,
    /// Best wall time per time step per sample, side by side on the study's lane kernel
    /// (ns).
    pub ns_per_step: f64,
    /// That time over the one-ring rig's (the first row's).
    pub ratio: f64,
    /// The limit issue 31 (32 for the random drive) sets for the ratio (none for the
    /// reference row).
    pub limit: Option<f64>,
    /// Mean contact fraction of the samples at the wear specimen: how often the faces
    /// were reached.
    pub contact_fraction: f64,
    /// The same at the second support, where there is one.
    pub guide_contact_fraction: Option<f64>,
    /// Multiplications and fused multiply-adds per step per sample of the variant's
    /// samples in one group of the kernel's lanes, counted on the kernel's code
    /// ([`crate::runner::bench_floor::kernel_ops`]; None when one failed within the steps
    /// counted): what its floor is made of.
    pub multiply_ops: Option<f64>,
    /// Every floating-point and mask operation per step per sample, counted alike.
    pub all_ops: Option<f64>,
}

/// The variants of `group` (the study's samples) and their limits.
fn variants(group: &[Params]) -> Vec<(String, Option<f64>, Vec<Params>)> {
    let with = |f: &dyn Fn(&mut Params)| -> Vec<Params> {
        group
            .iter()
            .map(|p| {
                let mut q = p.clone();
                f(&mut q);
                q
            })
            .collect()
    };
    let shape = |s: Shape| move |p: &mut Params| p.contact.shape = s;
    // a second ring, `guide`, at shape values 0.6 of the wear specimen's, with `gap` times
    // its gap
    let guide = |gap: f64| {
        move |p: &mut Params| {
            let mut contact = p.contact.clone();
            contact.gap *= gap;
            p.others.push(OtherSupport {
                name: "guide".into(),
                phi: p.basis.modes.iter().map(|m| 0.6 * m.phi_contact).collect(),
                contact,
                friction: p.friction.clone(),
            })
        }
    };
    vec![
        ("one ring (the study's rig)".into(), None, group.to_vec()),
        (
            "flat bars".into(),
            Some(1.3),
            with(&shape(Shape::FlatBars { angle_rad: 0.0 })),
        ),
        (
            "trefoil (3 lands)".into(),
            Some(1.3),
            with(&shape(Shape::Lands {
                n: 3,
                angle_rad: 0.0,
            })),
        ),
        (
            "quatrefoil (4 lands)".into(),
            Some(1.3),
            with(&shape(Shape::Lands {
                n: 4,
                angle_rad: 0.0,
            })),
        ),
        (
            "two supports, the guide never reached".into(),
            Some(1.6),
            with(&guide(1.0)),
        ),
        (
            "two supports, both touched".into(),
            Some(1.6),
            with(&guide(0.6)),
        ),
        (
            "random drive (flat f/2–2f, 128 lines), one ring".into(),
            Some(1.25),
            random_drive(group),
        ),
        (
            "harmonic drive (one harmonic at f), one ring".into(),
            Some(1.03),
            harmonic_drive(group),
        ),
    ]
}

/// The samples of `group` with their generator replaced by a prescribed one-harmonic
/// force (issue 32's row: a harmonic drive costs what the generator does): at each
/// sample's drive frequency f, along x the generator's larger amplitude α (2π f)² r
/// (m1 + m2), along y its smaller one a quarter period later (an elliptical force
/// turning as the generator's does, in the support's frame rather than the generator's
/// at angle β). Samples whose drive is not the generator are left as they are.
fn harmonic_drive(group: &[Params]) -> Vec<Params> {
    use crate::dynamics::params::{Component, DriveParams, HarmonicParams};
    group
        .iter()
        .map(|p| {
            let mut q = p.clone();
            if let Some(e) = p.drive.eccentric() {
                let (a, b) = e.amplitudes();
                q.drive = DriveParams::Harmonic(HarmonicParams {
                    f_hz: e.f_hz,
                    fx: Component {
                        amplitude_n: a.abs(),
                        phase_rad: 0.0,
                    },
                    fy: Component {
                        amplitude_n: b.abs(),
                        phase_rad: -std::f64::consts::FRAC_PI_2,
                    },
                    harmonics: Vec::new(),
                });
            }
            q
        })
        .collect()
}

/// The samples of `group` with their drive replaced by a random force (issue 32's bench
/// row): flat from f/2 to 2f around the first sample's drive frequency (one band for
/// all, as a shaker's: samples of one time grid run side by side; a band per sample's f
/// would give each its own coarse grid and run it alone in a group of copies), in x and
/// y, each direction's rms the generator's larger amplitude over √2 (the same power as
/// its rotating force), 128 lines, each sample its own realisation (its index in the
/// group).
fn random_drive(group: &[Params]) -> Vec<Params> {
    use crate::dynamics::params::{DriveParams, Psd, RandomKey, RandomParams, RandomSpec};
    let f = group.first().map_or(f64::NAN, |p| p.drive.f_hz());
    group
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let mut q = p.clone();
            let rms = p.drive.force_bound_n() / std::f64::consts::SQRT_2;
            let band = Psd::Band {
                lo_hz: 0.5 * f,
                hi_hz: 2.0 * f,
                rms_n: rms,
            };
            q.drive = DriveParams::Random(RandomParams {
                spec: RandomSpec {
                    x: Some(band.clone()),
                    y: Some(band),
                    lines: 128,
                    coherence: 0.0,
                },
                key: RandomKey {
                    seed: 32,
                    sample: i as u64,
                    ..RandomKey::default()
                },
            });
            q
        })
        .collect()
}

/// The rig rows for `group` on lane kernel `kernel`, best of `repeat` rounds.
pub fn rig_times(group: &[Params], kernel: LaneKernel, repeat: usize) -> Vec<RigTime> {
    let vs = variants(group);
    let steps = group.first().map(|p| p.time.steps().0).unwrap_or(0).max(1);
    let mut best = vec![f64::INFINITY; vs.len()];
    let mut contact = vec![0.0; vs.len()];
    let mut guide = vec![None; vs.len()];
    for _ in 0..repeat.max(1) {
        for (j, (_, _, ps)) in vs.iter().enumerate() {
            let refs: Vec<&Params> = ps.iter().collect();
            let t0 = Instant::now();
            let runs = dynamics::simulate_batch_on(kernel, &refs);
            let wall = t0.elapsed().as_secs_f64();
            best[j] = best[j].min(wall);
            let ok: Vec<&dynamics::Outputs> = runs
                .iter()
                .filter_map(|r| r.as_ref().ok())
                .map(|r| &r.outputs)
                .collect();
            let mean = |xs: Vec<f64>| xs.iter().sum::<f64>() / xs.len().max(1) as f64;
            contact[j] = mean(ok.iter().map(|o| o.contact_fraction).collect());
            let others: Vec<f64> = ok
                .iter()
                .filter_map(|o| o.others.first())
                .map(|s| s.outputs.contact_fraction)
                .collect();
            guide[j] = (!others.is_empty()).then(|| mean(others));
        }
    }
    let per = |w: f64| 1e9 * w / (steps as f64 * group.len().max(1) as f64);
    let reference = per(best[0]);
    vs.into_iter()
        .enumerate()
        .map(|(j, (what, limit, ps))| {
            let ops = crate::runner::bench_floor::kernel_ops(kernel, &ps);
            RigTime {
                what,
                ns_per_step: per(best[j]),
                ratio: per(best[j]) / reference,
                limit,
                contact_fraction: contact[j],
                guide_contact_fraction: guide[j],
                multiply_ops: ops.map(|o| o.multiply_pipe()),
                all_ops: ops.map(|o| o.total()),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{self, DELAUNE2000};

    /// Every variant is the study's samples with only the support changed, and each row
    /// reports its own contact (the faces are reached), its ratio to the first row.
    #[test]
    fn rig_rows_change_only_the_support() {
        let s = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
        let mut p = s.case("case1", &[]).unwrap().nominal_params();
        p.time.t_end = 0.4;
        p.time.t_avg = 0.2;
        let group = vec![p.clone(), p];
        let vs = variants(&group);
        assert_eq!(vs.len(), 8);
        for (j, (what, _, ps)) in vs.iter().enumerate().skip(1) {
            for (a, b) in ps.iter().zip(&group) {
                assert_eq!(a.basis, b.basis, "{what}");
                // the last two rows change the drive only, the others the support only
                if j >= 6 {
                    let drive = match &a.drive {
                        dynamics::params::DriveParams::Random(_) => j == 6,
                        dynamics::params::DriveParams::Harmonic(h) => {
                            let (u, v) = b.drive.eccentric().unwrap().amplitudes();
                            j == 7
                                && h.f_hz == b.drive.f_hz()
                                && h.harmonics.is_empty()
                                && (h.fx.amplitude_n, h.fy.amplitude_n) == (u.abs(), v.abs())
                        }
                        _ => false,
                    };
                    assert!(drive, "{what}: {:?}", a.drive);
                    assert_eq!((&a.contact, &a.others), (&b.contact, &b.others));
                } else {
                    assert_eq!(a.drive, b.drive, "{what}");
                }
                assert_eq!(a.contact.gap, b.contact.gap, "{what}");
            }
        }
        let rows = rig_times(&group, LaneKernel::best_for(dynamics::Isa::Scalar), 1);
        assert_eq!(rows[0].ratio, 1.0);
        assert!(
            rows.iter()
                .all(|r| r.ns_per_step > 0.0 && r.ratio.is_finite())
        );
        assert!(rows[1..].iter().all(|r| r.limit.is_some()));
        assert!(rows.iter().all(|r| r.contact_fraction > 0.0), "{rows:?}");
        // the guide: never reached at the wear specimen's gap, reached at 0.6 of it
        assert_eq!(rows[4].guide_contact_fraction, Some(0.0), "{rows:?}");
        assert!(rows[5].guide_contact_fraction > Some(0.0), "{rows:?}");
        assert!(rows[..4].iter().all(|r| r.guide_contact_fraction.is_none()));
        assert!(rows[6..].iter().all(|r| r.guide_contact_fraction.is_none()));
        // every row's operations counted; the harmonic force's are the generator's (the
        // same rotation recurrences), one ring's sums no more than two supports'
        assert!(rows.iter().all(|r| r.multiply_ops > Some(0.0)), "{rows:?}");
        assert_eq!(rows[7].multiply_ops, rows[0].multiply_ops, "{rows:?}");
        assert!(rows[5].all_ops > rows[0].all_ops, "{rows:?}");
    }
}
