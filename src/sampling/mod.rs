//! Designs (MC, Sobol, LHS) giving points in the open unit cube, and distributions that
//! turn them into values.
//!
//! Every design is a pure function of (seed, sample index[, sample count]): a sample's
//! inputs never depend on which thread, shard or run computed it.

pub mod design;
pub mod distributions;

// The seeded streams live in `crate::rng`; re-exported at their old paths.
use crate::rng::{open01, stream};
pub use design::Design;
pub use distributions::{
    Bounds, DiscreteSpec, Distribution, LognormalSpec, NormalSpec, TriangularSpec,
    TruncatedNormalSpec,
};
use rand_chacha::rand_core::Rng;

/// Largest Sobol point count per seed (sobol_burley's limit).
pub const SOBOL_MAX_POINTS: u64 = 1 << 16;
/// Largest Sobol dimension count (sobol_burley's limit).
pub const SOBOL_MAX_DIMS: usize = sobol_burley::NUM_DIMENSIONS as usize;

/// sobol_burley's f32 in [0, 1) (which can be exactly 0) moved into the open interval.
/// Its values are multiples of 2^-23 (23 mantissa bits of a float in [1, 2), minus 1), so
/// adding half a grid step, 2^-24, keeps every value strictly inside (0, 1) and inside its
/// own dyadic interval [j/2^k, (j+1)/2^k) for every k ≤ 23: stratification is kept.
pub fn sobol_open(u: f32) -> f64 {
    u as f64 + 1.0 / (1u64 << 24) as f64
}

/// A design over `dims` dimensions and `n` samples.
#[derive(Debug)]
pub struct Plan {
    design: Design,
    seed: u64,
    dims: usize,
    n: u64,
    /// LHS: for each dimension, the stratum of each sample.
    strata: Vec<Vec<u32>>,
}

impl Plan {
    /// Whether a design can be made (user-facing message if not).
    pub fn check(design: Design, dims: usize, n: u64) -> Result<(), String> {
        if n == 0 {
            return Err("zero samples requested".into());
        }
        match design {
            Design::Sobol if n > SOBOL_MAX_POINTS => Err(format!(
                "{n} Sobol points requested; sobol_burley gives at most 2^16 = {SOBOL_MAX_POINTS} per seed"
            )),
            Design::Sobol if dims > SOBOL_MAX_DIMS => Err(format!(
                "{dims} random variables; the Sobol design has at most {SOBOL_MAX_DIMS} dimensions"
            )),
            Design::Lhs if n > u32::MAX as u64 => Err(format!("{n} LHS points is too many")),
            Design::Saltelli if n > SOBOL_MAX_POINTS => Err(format!(
                "{n} Saltelli base points requested; its Sobol points are limited to 2^16 = {SOBOL_MAX_POINTS} per seed"
            )),
            Design::Saltelli if 2 * dims > SOBOL_MAX_DIMS => Err(format!(
                "{dims} random variables; the Saltelli design needs 2 × {dims} Sobol dimensions, at most {SOBOL_MAX_DIMS}"
            )),
            _ => Ok(()),
        }
    }

    /// Errors are user-facing (too many Sobol points or dimensions).
    pub fn new(design: Design, seed: u64, dims: usize, n: u64) -> Result<Plan, String> {
        Plan::check(design, dims, n)?;
        let mut strata = Vec::new();
        match design {
            Design::Sobol | Design::Saltelli => {}
            Design::Lhs => {
                // Fisher–Yates permutation of the strata, one per dimension
                for d in 0..dims {
                    let mut rng = stream(seed, "lhs-permutation", d as u64);
                    let mut perm: Vec<u32> = (0..n as u32).collect();
                    for i in (1..perm.len()).rev() {
                        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
                        perm.swap(i, j);
                    }
                    strata.push(perm);
                }
            }
            Design::Mc => {}
        }
        Ok(Plan {
            design,
            seed,
            dims,
            n,
            strata,
        })
    }

    /// Rows of the run: n, or n·(d + 2) for a Saltelli design.
    pub fn samples(&self) -> u64 {
        match self.design {
            Design::Saltelli => self.n * (self.dims as u64 + 2),
            _ => self.n,
        }
    }

    /// For a Saltelli design: which base point and which matrix a row is
    /// (0 = A, 1 = B, 2 + i = AB_i).
    pub fn saltelli_role(&self, row: u64) -> Option<(u64, usize)> {
        match self.design {
            Design::Saltelli => {
                let w = self.dims as u64 + 2;
                Some((row / w, (row % w) as usize))
            }
            _ => None,
        }
    }

    /// The point of sample `index` in (0, 1)^dims, written into `out`.
    pub fn point(&self, index: u64, out: &mut [f64]) {
        debug_assert_eq!(out.len(), self.dims);
        match self.design {
            Design::Mc => {
                let mut rng = stream(self.seed, "mc", index);
                for x in out.iter_mut() {
                    *x = open01(&mut rng);
                }
            }
            Design::Sobol => {
                let seed = (self.seed ^ (self.seed >> 32)) as u32;
                for (d, x) in out.iter_mut().enumerate() {
                    *x = sobol_open(sobol_burley::sample(index as u32, d as u32, seed));
                }
            }
            Design::Saltelli => {
                // A from dimensions 0..d, B from d..2d of the same Sobol point
                let seed = (self.seed ^ (self.seed >> 32)) as u32;
                let (k, role) = self.saltelli_role(index).unwrap_or((0, 0));
                let d = self.dims as u32;
                for (i, x) in out.iter_mut().enumerate() {
                    let i32_ = i as u32;
                    let from_b = role == 1 || role == 2 + i;
                    let dim = if from_b { d + i32_ } else { i32_ };
                    *x = sobol_open(sobol_burley::sample(k as u32, dim, seed));
                }
            }
            Design::Lhs => {
                let mut rng = stream(self.seed, "lhs-jitter", index);
                for (d, x) in out.iter_mut().enumerate() {
                    let k = self.strata[d][index as usize] as f64;
                    *x = (k + open01(&mut rng)) / self.n as f64;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn open_interval_edges() {
        assert!(sobol_open(0.0) > 0.0);
        // the largest value sobol_burley can return: 1 − 2^-23
        assert!(sobol_open(1.0 - f32::EPSILON) < 1.0);
    }

    #[test]
    fn mc_point_depends_only_on_seed_and_index() {
        let a = Plan::new(Design::Mc, 7, 3, 100).unwrap();
        let b = Plan::new(Design::Mc, 7, 3, 5000).unwrap();
        let (mut x, mut y) = ([0.0; 3], [0.0; 3]);
        a.point(42, &mut x);
        b.point(42, &mut y);
        assert_eq!(x, y);
        let c = Plan::new(Design::Mc, 8, 3, 100).unwrap();
        c.point(42, &mut y);
        assert_ne!(x, y);
    }

    /// LHS: in every dimension, exactly one point in each of the n strata.
    #[test]
    fn lhs_one_point_per_stratum() {
        for n in [1u64, 7, 100, 1000] {
            let p = Plan::new(Design::Lhs, 3, 5, n).unwrap();
            let mut count = vec![vec![0u32; n as usize]; 5];
            let mut x = [0.0; 5];
            for i in 0..n {
                p.point(i, &mut x);
                for d in 0..5 {
                    assert!(x[d] > 0.0 && x[d] < 1.0);
                    count[d][(x[d] * n as f64) as usize] += 1;
                }
            }
            assert!(count.iter().all(|c| c.iter().all(|&k| k == 1)), "n = {n}");
        }
    }

    /// Sobol: every prefix of 2^k points has one point in each of the 2^k intervals of
    /// every dimension (k = 0..12, 16 dimensions), all inside (0, 1).
    #[test]
    fn sobol_prefixes_are_stratified() {
        let dims = 16;
        let p = Plan::new(Design::Sobol, 11, dims, 1 << 12).unwrap();
        let pts: Vec<Vec<f64>> = (0..1u64 << 12)
            .map(|i| {
                let mut x = vec![0.0; dims];
                p.point(i, &mut x);
                x
            })
            .collect();
        for k in 0..=12 {
            let m = 1usize << k;
            for d in 0..dims {
                let mut c = vec![0u32; m];
                for x in &pts[..m] {
                    assert!(x[d] > 0.0 && x[d] < 1.0);
                    c[((x[d] * m as f64) as usize).min(m - 1)] += 1;
                }
                assert!(c.iter().all(|&k| k == 1), "2^{k} points, dimension {d}");
            }
        }
    }

    /// Limits of the designs are user errors, not panics.
    #[test]
    fn design_limits() {
        assert!(
            Plan::new(Design::Sobol, 0, 3, SOBOL_MAX_POINTS + 1)
                .unwrap_err()
                .contains("2^16")
        );
        assert!(Plan::new(Design::Sobol, 0, SOBOL_MAX_DIMS + 1, 10).is_err());
        assert!(Plan::new(Design::Mc, 0, 3, 0).unwrap_err().contains("zero"));
        assert!(Plan::new(Design::Sobol, 0, 3, SOBOL_MAX_POINTS).is_ok());
    }

    /// Every distribution: sample mean and variance of 20 000 Latin-hypercube draws vs the
    /// analytic values. Tolerances: mean within 3 % of the standard deviation, variance
    /// within 3 % (LHS makes the error of the mean far below the MC 1/sqrt(N) level; the
    /// limits are set before running, for every distribution alike).
    #[test]
    fn distributions_moments() {
        use super::distributions::*;
        let dists = [
            Distribution::Uniform(Bounds {
                min: 0.15,
                max: 0.30,
            }),
            Distribution::Normal(NormalSpec { mean: 2.0, sd: 0.5 }),
            Distribution::TruncatedNormal(TruncatedNormalSpec {
                mean: 1.0,
                sd: 1.0,
                min: 0.5,
                max: 3.0,
            }),
            Distribution::Lognormal(LognormalSpec {
                mu: -1.0,
                sigma: 0.4,
            }),
            Distribution::Triangular(TriangularSpec {
                min: 1.0,
                mode: 1.5,
                max: 4.0,
            }),
            Distribution::Discrete(DiscreteSpec {
                values: vec![0.85e-3, 0.9e-3, 1.0e-3],
            }),
            Distribution::Fixed(3.5),
        ];
        let n = 20_000u64;
        for (k, dist) in dists.iter().enumerate() {
            let p = Plan::new(Design::Lhs, 100 + k as u64, 1, n).unwrap();
            let mut x = [0.0];
            let v: Vec<f64> = (0..n)
                .map(|i| {
                    p.point(i, &mut x);
                    dist.quantile(x[0])
                })
                .collect();
            let mean = v.iter().sum::<f64>() / n as f64;
            let var = v.iter().map(|y| (y - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            let (m0, v0) = dist.mean_variance();
            let sd = v0.sqrt();
            assert!(
                (mean - m0).abs() <= 0.03 * sd + 1e-12,
                "{dist:?}: mean {mean} vs {m0}"
            );
            assert!(
                (var - v0).abs() <= 0.03 * v0 + 1e-15,
                "{dist:?}: variance {var} vs {v0}"
            );
            if let Distribution::TruncatedNormal(t) = dist {
                assert!(v.iter().all(|y| (t.min..=t.max).contains(y)));
            }
        }
    }

    /// Monte Carlo draws: moments of the uniform within 4 standard errors (N = 20 000).
    #[test]
    fn mc_uniform_moments() {
        let n = 20_000u64;
        let p = Plan::new(Design::Mc, 5, 2, n).unwrap();
        let mut x = [0.0; 2];
        let mut s = [0.0; 2];
        let mut s2 = [0.0; 2];
        for i in 0..n {
            p.point(i, &mut x);
            for d in 0..2 {
                s[d] += x[d];
                s2[d] += x[d] * x[d];
            }
        }
        for d in 0..2 {
            let mean = s[d] / n as f64;
            let var = s2[d] / n as f64 - mean * mean;
            let se_mean = (1.0f64 / 12.0 / n as f64).sqrt();
            assert!((mean - 0.5).abs() < 4.0 * se_mean, "mean {mean}");
            // var of the sample variance of U(0,1): (1/80 - 1/144)/n
            let se_var = ((1.0 / 80.0 - 1.0 / 144.0) / n as f64).sqrt();
            assert!((var - 1.0 / 12.0).abs() < 4.0 * se_var, "variance {var}");
        }
    }
}
