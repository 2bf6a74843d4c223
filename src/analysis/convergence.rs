//! Convergence of the statistics of W̄ with the number of samples: mean, 5/50/95 %
//! quantiles and extremes ratio of the first n samples (index order, so the curve is
//! reproducible), n = 8, 16, 32, … and M, each with a 90 % percentile-bootstrap band.

use super::nullable;
use super::resample::Groups;
use super::stats::{mean, quantile, quantile_pair};
use crate::rng::stream;
use rand_chacha::rand_core::Rng;
use serde::{Deserialize, Serialize};

/// A statistic and its bootstrap band (5 % and 95 % quantiles of the bootstrap values).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Banded {
    /// The statistic over the first n samples.
    #[serde(deserialize_with = "nullable::f64")]
    pub value: f64,
    /// Lower end of the band (5 % quantile of the bootstrap values).
    #[serde(deserialize_with = "nullable::f64")]
    pub lo: f64,
    /// Upper end of the band (95 % quantile of the bootstrap values).
    #[serde(deserialize_with = "nullable::f64")]
    pub hi: f64,
}

/// The statistics of W̄ over the first `n` samples (index order), each with its band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergencePoint {
    /// Number of samples the statistics are computed on.
    pub n: usize,
    /// Mean of W̄.
    pub mean: Banded,
    /// 5 % quantile of W̄.
    pub q05: Banded,
    /// Median of W̄.
    pub q50: Banded,
    /// 95 % quantile of W̄.
    pub q95: Banded,
    /// max / min of W̄.
    pub extremes_ratio: Banded,
}

fn stats(v: &mut [f64]) -> [f64; 5] {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let mean = mean(v);
    let ratio = if v[0] > 0.0 {
        v[n - 1] / v[0]
    } else {
        f64::INFINITY
    };
    [
        mean,
        quantile(v, 0.05),
        quantile(v, 0.5),
        quantile(v, 0.95),
        ratio,
    ]
}

/// The prefix sizes used: powers of two from 8 up to `m`, then `m`.
pub fn sizes(m: usize) -> Vec<usize> {
    let mut out = Vec::new();
    let mut n = 8;
    while n < m {
        out.push(n);
        n *= 2;
    }
    if m > 0 {
        out.push(m);
    }
    out
}

/// Convergence table of `data` (finite values, in sample-index order).
pub fn convergence(data: &[f64], n_boot: usize, seed: u64) -> Vec<ConvergencePoint> {
    use rayon::prelude::*;
    let data: Vec<f64> = data.iter().copied().filter(|x| x.is_finite()).collect();
    let sizes = sizes(data.len());
    // size k's resamples come one after the other from `stream(seed,
    // "convergence-bootstrap", k)`, n draws (two 32-bit words each) per resample: resample
    // b starts at word 2·n·b, so every resample of every size is a task of its own on the
    // thread pool, collected in (size, resample) order: the same draws, the same bands,
    // whatever the thread count
    let tasks: Vec<(usize, usize)> = (0..sizes.len())
        .flat_map(|k| (0..n_boot).map(move |b| (k, b)))
        .collect();
    // each prefix's value groups, once: a resample's sorted values then follow by counting
    // (`super::resample`: the vector sorting gives, bit for bit), and `stats`' sort finds
    // them sorted
    let groups: Vec<Option<Groups>> = sizes.par_iter().map(|&n| Groups::new(&data[..n])).collect();
    let reps: Vec<[f64; 5]> = tasks
        .into_par_iter()
        .map_init(
            || (Vec::new(), Vec::new(), Vec::new()),
            |(buf, pick, counts), (k, b)| {
                let n = sizes[k];
                let mut rng = stream(seed, "convergence-bootstrap", k as u64);
                rng.set_word_pos(2 * n as u128 * b as u128);
                pick.clear();
                for _ in 0..n {
                    pick.push((rng.next_u64() % n as u64) as usize);
                }
                match &groups[k] {
                    Some(g) => g.sorted(pick, counts, buf),
                    None => {
                        buf.clear();
                        buf.extend(pick.iter().map(|&i| data[i]));
                    }
                }
                stats(buf)
            },
        )
        .collect();
    sizes
        .iter()
        .enumerate()
        .map(|(k, &n)| point(&data[..n], &reps[k * n_boot..(k + 1) * n_boot]))
        .collect()
}

/// The convergence point of the first n values `prefix` from its bootstrap replicates'
/// statistics.
fn point(prefix: &[f64], reps: &[[f64; 5]]) -> ConvergencePoint {
    let mut prefix = prefix.to_vec();
    let value = stats(&mut prefix);
    let band = |j: usize| {
        let mut b: Vec<f64> = reps.iter().map(|r| r[j]).collect();
        b.sort_by(f64::total_cmp);
        if b.is_empty() {
            Banded {
                value: value[j],
                lo: value[j],
                hi: value[j],
            }
        } else {
            let (lo, hi) = quantile_pair(&b, 0.05, 0.95);
            Banded {
                value: value[j],
                lo,
                hi,
            }
        }
    };
    ConvergencePoint {
        n: prefix.len(),
        mean: band(0),
        q05: band(1),
        q50: band(2),
        q95: band(3),
        extremes_ratio: band(4),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The resamples drawn from their skipped-to word positions on the thread pool are
    /// the ones the sequential stream gives one after the other: the bands equal, bit for
    /// bit, those of a direct sequential computation, for 1 and 3 threads.
    #[test]
    fn parallel_bands_equal_the_sequential_stream() {
        let mut rng = stream(11, "test", 0);
        let data: Vec<f64> = (0..300).map(|_| crate::rng::open01(&mut rng)).collect();
        let (n_boot, seed) = (37, 5);
        let mut want = Vec::new();
        for (k, n) in sizes(data.len()).into_iter().enumerate() {
            let mut rng = stream(seed, "convergence-bootstrap", k as u64);
            let reps: Vec<[f64; 5]> = (0..n_boot)
                .map(|_| {
                    let mut b: Vec<f64> = (0..n)
                        .map(|_| data[(rng.next_u64() % n as u64) as usize])
                        .collect();
                    stats(&mut b)
                })
                .collect();
            want.push(point(&data[..n], &reps));
        }
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            assert_eq!(pool.install(|| convergence(&data, n_boot, seed)), want);
        }
    }

    #[test]
    fn sizes_are_powers_of_two_then_m() {
        assert_eq!(sizes(400), vec![8, 16, 32, 64, 128, 256, 400]);
        assert_eq!(sizes(64), vec![8, 16, 32, 64]);
        assert_eq!(sizes(3), vec![3]);
    }

    /// The band of the mean narrows like 1/sqrt(n) and covers the true mean.
    #[test]
    fn bands_narrow_and_cover() {
        let mut rng = stream(3, "test", 0);
        let data: Vec<f64> = (0..1024).map(|_| crate::rng::open01(&mut rng)).collect();
        let c = convergence(&data, 400, 9);
        let w = |p: &ConvergencePoint| p.mean.hi - p.mean.lo;
        let first = &c[0];
        let last = c.last().unwrap();
        assert_eq!(last.n, 1024);
        // 8 → 1024 samples: width ratio ≈ sqrt(128) ≈ 11.3; allow a factor 2 either way
        let r = w(first) / w(last);
        assert!((5.6..22.6).contains(&r), "width ratio {r}");
        assert!(last.mean.lo < 0.5 && 0.5 < last.mean.hi);
        // the 90 % band of the mean at n = 1024: 2·1.645·sqrt(1/12/1024) ≈ 0.0297
        assert!((w(last) - 0.0297).abs() < 0.006, "width {}", w(last));
    }
}
