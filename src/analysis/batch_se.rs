//! The batch-means standard error of each sample's W̄ against the study's limit
//! (`analysis.batch_se_max_pct`; docs/MODEL.md §4.1a): the kernel splits each sample's
//! averaging window into 10 batches of equal step count and gives SE = sd(W̄_b)/√10
//! relative to W̄ (`dynamics::Outputs::wbar_batch_se_rel`; samples.csv `wbar_se_pct`, in
//! % of W̄). A sample whose relative SE exceeds the limit is flagged: its window may be
//! too short for its W̄ (Law & Kelton 2000 §9.5.3; Flegal & Jones 2010).

use super::limits_text::{Kind, across, share_limit};
use serde::{Deserialize, Serialize};

/// A case's samples against the limit on the relative standard error of W̄.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchSe {
    /// Successful samples with a standard error (all of them, for a file that has the
    /// column).
    pub samples: u64,
    /// Samples whose relative standard error exceeds the limit.
    pub flagged: u64,
    /// The limit (% of W̄).
    pub threshold_pct: f64,
    /// The largest relative standard error over the samples (% of W̄).
    pub max_pct: f64,
    /// The index of the sample that has it (the first such, in index order).
    pub max_index: u64,
}

/// The check of the samples' relative standard errors `se` ((index, % of W̄), index
/// order) against `threshold_pct`; None without any sample (or without the column, a
/// file written before it).
pub fn check(se: &[(u64, f64)], threshold_pct: f64) -> Option<BatchSe> {
    let (&(i0, v0), rest) = se.split_first()?;
    let (max_index, max_pct) = rest.iter().fold(
        (i0, v0),
        |(i, m), &(j, v)| if v > m { (j, v) } else { (i, m) },
    );
    Some(BatchSe {
        samples: se.len() as u64,
        flagged: se.iter().filter(|(_, v)| *v > threshold_pct).count() as u64,
        threshold_pct,
        max_pct,
        max_index,
    })
}

impl BatchSe {
    /// The largest relative standard error with the digits that show its side of the
    /// limit ("5.01 %", "< 0.01 %"); a value that is not finite as words.
    pub fn max_text(&self) -> String {
        across(
            self.max_pct / 100.0,
            self.threshold_pct / 100.0,
            Kind::Share,
        )
    }

    /// The limit as written ("5 %").
    pub fn threshold_text(&self) -> String {
        share_limit(self.threshold_pct / 100.0)
    }

    /// The check in a plain sentence (never NaN or inf in words), each row a sample.
    pub fn sentence(&self) -> String {
        self.sentence_of(super::verdict::Rows::SAMPLES)
    }

    /// [`Self::sentence`] with the rows in `rows`' words: samples, or the runs of a
    /// random drive of several force realisations per parameter set.
    pub fn sentence_of(&self, rows: super::verdict::Rows) -> String {
        let (n, k) = (self.samples, self.flagged);
        let of = |k: u64| rows.word(usize::try_from(k).unwrap_or(usize::MAX));
        let row = rows.word(1);
        if k == 0 {
            format!(
                "Batch-means standard error of W̄ over the averaging window (10 batches): \
                 none of the {n} {} exceeds {} of its W̄; the largest is {} ({row} {}).",
                of(n),
                self.threshold_text(),
                self.max_text(),
                self.max_index
            )
        } else {
            format!(
                "Batch-means standard error of W̄ over the averaging window (10 batches): \
                 {k} of the {n} {} exceed {} of their W̄ (the largest: {}, {row} {}); the \
                 averaging window may be too short for those {}' W̄ — a longer \
                 `time.t_end` (a longer window after `time.t_avg`) would settle it.",
                of(n),
                self.threshold_text(),
                self.max_text(),
                self.max_index,
                of(2)
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Counted above the limit only (a value at it is not flagged); the largest and its
    /// sample; the sentence in either case, with the digits across the limit.
    #[test]
    fn flags_the_samples_above_the_limit() {
        assert_eq!(check(&[], 5.0), None);
        let c = check(&[(0, 1.0), (3, 5.004), (7, 5.0), (9, 0.2)], 5.0).unwrap();
        assert_eq!((c.samples, c.flagged, c.max_index), (4, 1, 3));
        assert_eq!(c.max_pct, 5.004);
        let s = c.sentence();
        assert!(s.contains("1 of the 4 samples exceed 5 %"), "{s}");
        assert!(s.contains("5.004 %"), "{s}");
        assert!(s.contains("may be too short"), "{s}");
        let c = check(&[(0, 1.0), (2, 0.0)], 5.0).unwrap();
        let s = c.sentence();
        assert!(s.contains("none of the 2 samples exceeds 5 %"), "{s}");
        assert!(s.contains("the largest is 1 %"), "{s}");
        let c = check(&[(0, 0.0)], 5.0).unwrap();
        assert!(
            c.sentence().contains("the largest is 0 %"),
            "{}",
            c.sentence()
        );
    }

    /// With several force realisations per parameter set the rows are runs: the sentence
    /// counts runs and names the largest's run; one realisation per set counts samples.
    #[test]
    fn counts_runs_with_several_realisations_per_set() {
        use crate::analysis::verdict::Rows;
        let c = check(&[(0, 1.0), (3, 6.0), (5, 0.2)], 5.0).unwrap();
        let s = c.sentence_of(Rows::per_set(2));
        assert!(s.contains("1 of the 3 runs exceed 5 %"), "{s}");
        assert!(s.contains("the largest: 6 %, run 3"), "{s}");
        assert!(s.contains("for those runs' W̄"), "{s}");
        assert!(!s.contains("sample"), "{s}");
        assert_eq!(c.sentence_of(Rows::per_set(1)), c.sentence());
        assert_eq!(c.sentence_of(Rows::per_set(0)), c.sentence());
        let one = check(&[(4, 1.0)], 5.0)
            .unwrap()
            .sentence_of(Rows::per_set(3));
        assert!(one.contains("none of the 1 run exceeds 5 %"), "{one}");
        assert!(one.contains("(run 4)"), "{one}");
    }
}
