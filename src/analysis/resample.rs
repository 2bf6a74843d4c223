//! Bootstrap resamples without sorting them.
//!
//! A bootstrap resample holds only values of its sample, so once the sample's distinct
//! values are sorted (once, O(n log n)), a resample is described by how many times it holds
//! each of them: its sorted values and its tie-averaged ranks follow from those counts in
//! O(n + k) (k distinct values), where sorting each resample costs O(n log n). With
//! B = 200–1000 resamples of a 100 000-sample run that is most of the statistics' time.
//!
//! Both give exactly what sorting gives, bit for bit: the sorted resample is the same
//! vector as the resample sorted by `f64::total_cmp` (equal values are the same bits, and
//! values are grouped by their bits), and the ranks are the same `(2s + 1 + c)/2` of the
//! integer positions a tie spans as [`super::sensitivity::ranks`] of the resample (ties by
//! `==`, so −0 and +0 are one tie there too). Tests: `sorted_equals_sorting`,
//! `ranks_equal_ranking`.

/// The distinct values of a sample, ascending, and each value's place among them.
#[derive(Debug, Clone)]
pub struct Groups {
    /// `group[i]`: the index in `values` of sample value i.
    group: Vec<u32>,
    /// The distinct values (by bits), ascending by `total_cmp`.
    values: Vec<f64>,
    /// `tie[k]`: the first group equal (`==`) to group k (−0 and +0 are two groups, one tie).
    tie: Vec<u32>,
}

impl Groups {
    /// The groups of `x`; None when a value is not finite (or there are 2³¹ values or more),
    /// for which a caller sorts as before.
    pub fn new(x: &[f64]) -> Option<Groups> {
        if x.len() >= (u32::MAX / 2) as usize || x.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let mut idx: Vec<u32> = (0..x.len() as u32).collect();
        idx.sort_unstable_by(|&a, &b| x[a as usize].total_cmp(&x[b as usize]));
        let mut group = vec![0u32; x.len()];
        let mut values: Vec<f64> = Vec::new();
        let mut tie: Vec<u32> = Vec::new();
        for &i in &idx {
            let v = x[i as usize];
            match values.last() {
                Some(last) if last.to_bits() == v.to_bits() => {}
                Some(last) => {
                    let t = if *last == v {
                        tie[values.len() - 1]
                    } else {
                        values.len() as u32
                    };
                    values.push(v);
                    tie.push(t);
                }
                None => {
                    values.push(v);
                    tie.push(0);
                }
            }
            group[i as usize] = (values.len() - 1) as u32;
        }
        Some(Groups { group, values, tie })
    }

    /// Number of sample values.
    pub fn len(&self) -> usize {
        self.group.len()
    }

    /// Whether the sample is empty.
    pub fn is_empty(&self) -> bool {
        self.group.is_empty()
    }

    /// The values at positions `pick` (each < [`Groups::len`]), ascending: the same vector
    /// as sorting them by `f64::total_cmp`. `counts` is a buffer.
    pub fn sorted(&self, pick: &[usize], counts: &mut Vec<u32>, out: &mut Vec<f64>) {
        self.count(pick, counts);
        out.clear();
        out.resize(pick.len(), 0.0);
        let mut slots = out.iter_mut();
        for (&c, &v) in counts.iter().zip(&self.values) {
            for slot in slots.by_ref().take(c as usize) {
                *slot = v;
            }
        }
    }

    /// The tie-averaged ranks (1 … m) of the values at positions `pick`, in pick order: the
    /// same numbers as [`super::sensitivity::ranks`] of those values. `counts` is a buffer.
    pub fn ranks(&self, pick: &[usize], counts: &mut Vec<u32>, out: &mut Vec<f64>) {
        self.count(pick, counts);
        // counts[k] becomes twice the rank of group k: a tie of c values after s smaller
        // ones spans the positions s..s+c, rank (2s + 1 + c)/2 (an integer over 2, exact;
        // below 2³² for a pick of fewer than 2³¹ values)
        let mut s = 0u64;
        let mut k = 0;
        while k < counts.len() {
            let mut e = k + 1;
            while e < counts.len() && self.tie[e] as usize == k {
                e += 1;
            }
            let c: u64 = counts[k..e].iter().map(|&c| c as u64).sum();
            let twice = u32::try_from(2 * s + 1 + c).unwrap_or(u32::MAX);
            for t in &mut counts[k..e] {
                *t = twice;
            }
            s += c;
            k = e;
        }
        out.clear();
        out.extend(
            pick.iter()
                .map(|&i| counts[self.group[i] as usize] as f64 / 2.0),
        );
    }

    /// `counts[k]`: how many of `pick` are in group k.
    fn count(&self, pick: &[usize], counts: &mut Vec<u32>) {
        counts.clear();
        counts.resize(self.values.len(), 0);
        for &i in pick {
            counts[self.group[i] as usize] += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::sensitivity::ranks;

    /// A sample with ties, ±0 and a wide spread, and resamples of it (a small LCG).
    fn sample() -> Vec<f64> {
        let mut s = 7u64;
        let mut v: Vec<f64> = (0..500)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let u = (s >> 11) as f64 / (1u64 << 53) as f64;
                // a few dozen distinct values among many repeats, and some unique ones
                if u < 0.5 {
                    (u * 40.0).floor() - 5.0
                } else {
                    u * 1e3 - 700.0
                }
            })
            .collect();
        v.extend([0.0, -0.0, 0.0, -0.0, 1e-300, -1e300]);
        v
    }

    fn picks(n: usize, seeds: u64) -> Vec<Vec<usize>> {
        (0..seeds)
            .map(|b| {
                let mut s = b + 11;
                (0..n)
                    .map(|_| {
                        s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
                        ((s >> 33) as usize) % n
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn sorted_equals_sorting() {
        let x = sample();
        let g = Groups::new(&x).unwrap();
        let (mut c, mut out) = (Vec::new(), Vec::new());
        for pick in picks(x.len(), 20) {
            let mut want: Vec<f64> = pick.iter().map(|&i| x[i]).collect();
            want.sort_unstable_by(f64::total_cmp);
            g.sorted(&pick, &mut c, &mut out);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&out), bits(&want));
        }
        // a pick of part of the sample (a stratum)
        g.sorted(&[3, 3, 1], &mut c, &mut out);
        let mut want = vec![x[3], x[3], x[1]];
        want.sort_unstable_by(f64::total_cmp);
        assert_eq!(out, want);
    }

    #[test]
    fn ranks_equal_ranking() {
        let x = sample();
        let g = Groups::new(&x).unwrap();
        let (mut c, mut out) = (Vec::new(), Vec::new());
        for pick in picks(x.len(), 20) {
            let r: Vec<f64> = pick.iter().map(|&i| x[i]).collect();
            g.ranks(&pick, &mut c, &mut out);
            let want = ranks(&r);
            assert_eq!(
                out.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                want.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            );
        }
    }

    #[test]
    fn non_finite_samples_are_left_to_sorting() {
        assert!(Groups::new(&[1.0, f64::NAN]).is_none());
        assert!(Groups::new(&[f64::INFINITY]).is_none());
        let g = Groups::new(&[]).unwrap();
        assert!(g.is_empty());
    }
}
