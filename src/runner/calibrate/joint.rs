//! The joint design of `wearwork calibrate`: the unknowns of `calibration.joint` drawn
//! together, each point run at every seed, scored, and the best point chosen.
//!
//! * **Points.** A seeded Sobol design (`crate::sampling::Plan`, `joint.seed`) of
//!   `joint.points` points over the unknowns: coordinate u ∈ (0, 1) gives
//!   `min + u (max − min)` for a continuous unknown (rounded to 4 significant digits, so
//!   that every point is a short `--set`), and value ⌊u k⌋ of a discrete one's k values.
//!   A point's values depend only on the block (seed, points, unknowns): never on threads,
//!   shards or which run computed it.
//! * **Runs.** Point `i` lives in `OUT/joint/NNNN/` (NNNN = i, 4 digits): one ordinary,
//!   resumable run folder per seed, `seed-S/` (the study with the point's values and
//!   `sampling.seed = S`, every case, the same seeds at every point: common random
//!   numbers), and, once every seed is finished, `point.json` (the point's values and its
//!   scorecards). A point whose `point.json` matches (the study apart from its
//!   `calibration:` block, the values, samples and seeds) is reused without running; an
//!   unfinished one resumes in its run folders.
//! * **Shards.** `calibrate --shard I/N` computes the points with i mod N = I (in the same
//!   `OUT/joint/`) and writes nothing else; `calibrate` without `--shard` computes the
//!   points still missing, and writes the page.
//! * **Score and choice**: [`super::choice`].

use super::variant::{CalibrateOptions, SaveRun, json_text, run_variant};
use crate::analysis::expect::Scorecard;
use crate::runner::RunError;
use crate::runner::store::{sha256_hex, write_atomic};
use crate::sampling::{Design, Plan};
use crate::study::LoadedStudy;
use crate::study::calibration::Joint;
use crate::study::schema::Scalar;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// One planned point: its index and the value of each unknown.
#[derive(Debug, Clone)]
pub struct PlannedPoint {
    /// Index in the design, from 0.
    pub index: usize,
    /// One value per unknown, in the block's order.
    pub values: Vec<Scalar>,
}

impl PlannedPoint {
    /// The point's overrides, `path=value`, in the block's order.
    pub fn set_args(&self, j: &Joint) -> Vec<String> {
        j.unknowns
            .iter()
            .zip(&self.values)
            .map(|(u, v)| format!("{}={v}", u.path))
            .collect()
    }
}

/// `x` rounded to 4 significant digits (a point's values are short `--set`s).
fn round4(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.3e}").parse().unwrap_or(x)
}

/// The points of the joint design (a pure function of the block).
pub fn plan(j: &Joint) -> Result<Vec<PlannedPoint>, RunError> {
    let dims = j.unknowns.len();
    let p = Plan::new(Design::Sobol, j.seed, dims, j.points)
        .map_err(|m| RunError::Unusable(format!("calibration.joint: {m}")))?;
    let mut u = vec![0.0; dims];
    let mut out = Vec::new();
    for i in 0..j.points {
        p.point(i, &mut u);
        let values = j
            .unknowns
            .iter()
            .zip(&u)
            .map(|(k, &x)| match (&k.values, k.range()) {
                (Some(vs), _) => {
                    let n = vs.len();
                    vs[((x * n as f64) as usize).min(n.saturating_sub(1))].clone()
                }
                (None, Some((a, b))) => Scalar::Number(round4(a + x * (b - a)).clamp(a, b)),
                (None, None) => Scalar::Number(f64::NAN),
            })
            .collect();
        out.push(PlannedPoint {
            index: i as usize,
            values,
        });
    }
    Ok(out)
}

/// `OUT/joint/`: every point's folder.
pub fn joint_dir(opts: &CalibrateOptions) -> PathBuf {
    opts.out.join("joint")
}

/// A point's folder name (`0007`).
pub fn point_dir(index: usize) -> String {
    format!("{index:04}")
}

/// `point.json`: a finished point (written once every seed's run is finished).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointRecord {
    /// Index in the design.
    pub index: usize,
    /// SHA-256 of the study without its `calibration:` block (what the runs read).
    pub study: String,
    /// Samples per case and seed.
    pub samples: u64,
    /// The point's overrides, `path=value`.
    pub set: Vec<String>,
    /// The seeds, in the block's order.
    pub seeds: Vec<u64>,
    /// One scorecard per seed.
    pub scorecards: Vec<Scorecard>,
}

/// SHA-256 of the study as its runs read it: without the `calibration:` block, so that
/// editing the block keeps the finished points whose values did not change.
pub fn study_key(study: &LoadedStudy) -> Result<String, RunError> {
    let mut s = study.study.clone();
    s.calibration = None;
    let j = json_text("the study", &s)?;
    Ok(sha256_hex(j.as_bytes()))
}

/// Run one point at every seed (or reuse its `point.json`), returning its record.
pub fn run_point<E: From<RunError>>(
    study: &LoadedStudy,
    opts: &CalibrateOptions,
    save: SaveRun<'_, E>,
    j: &Joint,
    samples: u64,
    key: &str,
    p: &PlannedPoint,
) -> Result<(PointRecord, bool), E> {
    let dir = joint_dir(opts).join(point_dir(p.index));
    let file = dir.join("point.json");
    let want = PointRecord {
        index: p.index,
        study: key.to_string(),
        samples,
        set: p.set_args(j),
        seeds: j.seeds.clone(),
        scorecards: Vec::new(),
    };
    if let Ok(bytes) = crate::runner::store::read::bytes(&file)
        && let Ok(rec) = serde_json::from_slice::<PointRecord>(&bytes)
        && rec.scorecards.len() == rec.seeds.len()
        && (PointRecord {
            scorecards: Vec::new(),
            ..rec.clone()
        }) == want
    {
        return Ok((rec, true));
    }
    let mut cards = Vec::new();
    for &seed in &j.seeds {
        let mut sets: Vec<(String, Scalar)> = j
            .unknowns
            .iter()
            .zip(&p.values)
            .map(|(u, v)| (u.path.clone(), v.clone()))
            .collect();
        sets.push(("sampling.seed".into(), Scalar::Number(seed as f64)));
        let name = format!("joint/{}/seed-{seed}", point_dir(p.index));
        let v = run_variant(study, opts, save, samples, &name, sets)?;
        cards.push(v.scorecard);
    }
    let rec = PointRecord {
        scorecards: cards,
        ..want
    };
    let text = json_text("a calibration point", &rec)?;
    write_atomic(&file, text.as_bytes()).map_err(RunError::from)?;
    Ok((rec, false))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::calibration::JointUnknown;

    fn unknown(min: Option<f64>, max: Option<f64>, values: Option<Vec<Scalar>>) -> JointUnknown {
        JointUnknown {
            path: "support.cc".into(),
            what: String::new(),
            unit: String::new(),
            scale: 1.0,
            min,
            max,
            values,
            paper: None,
            tolerance: None,
            why: String::new(),
        }
    }

    #[test]
    fn the_design_is_a_pure_function_of_the_block() {
        let j = Joint {
            points: 16,
            seed: 7,
            seeds: vec![1, 2],
            samples: None,
            unknowns: vec![
                unknown(Some(0.02), Some(0.04), None),
                unknown(
                    None,
                    None,
                    Some(vec![Scalar::Text("a".into()), Scalar::Text("b".into())]),
                ),
            ],
        };
        let a = plan(&j).unwrap();
        let b = plan(&j).unwrap();
        assert_eq!(a.len(), 16);
        for (p, q) in a.iter().zip(&b) {
            assert_eq!(p.values, q.values);
            let Scalar::Number(x) = p.values[0] else {
                panic!()
            };
            assert!((0.02..=0.04).contains(&x));
            assert_eq!(x, round4(x));
        }
        // Sobol: both discrete values, half the points each
        let n = a
            .iter()
            .filter(|p| p.values[1] == Scalar::Text("a".into()))
            .count();
        assert_eq!(n, 8);
    }
}
