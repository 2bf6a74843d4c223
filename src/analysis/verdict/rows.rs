//! The words for a case's rows in the verdict's reasons: samples, or runs for a random
//! drive of several force realisations per parameter set (issue 32).

use super::DecideInput;

/// What a case's rows are, in the verdict's and the report's words (issue 32): samples,
/// or, for a random drive of R ≥ 2 force realisations per parameter set, runs (a set and
/// one realisation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rows(usize);

impl Rows {
    /// Each row a sample.
    pub const SAMPLES: Rows = Rows(0);

    pub(super) fn of(input: &DecideInput) -> Self {
        Rows(input.runs_per_set)
    }

    /// The rows of a case of `r` force realisations per parameter set (1 for any drive
    /// but a random one): runs when `r` ≥ 2, else samples.
    pub fn per_set(r: u64) -> Self {
        Rows(usize::try_from(r).unwrap_or(usize::MAX))
    }

    /// Whether the rows are runs (R ≥ 2).
    pub fn are_runs(self) -> bool {
        self.0 >= 2
    }

    /// "sample" or "run", plural unless `n` is 1.
    pub fn word(self, n: usize) -> &'static str {
        match (self.are_runs(), n == 1) {
            (false, true) => "sample",
            (false, false) => "samples",
            (true, true) => "run",
            (true, false) => "runs",
        }
    }

    /// Row `index` by name: "sample 9", or with R runs per set the run with its set and
    /// realisation, "run 9 (parameter set 4, realisation 1)" (R = 2: set ⌊9/R⌋,
    /// realisation 9 mod R).
    pub fn name(self, index: u64) -> String {
        if self.are_runs() {
            let r = self.0 as u64;
            format!(
                "run {index} (parameter set {}, realisation {})",
                index / r,
                index % r
            )
        } else {
            format!("sample {index}")
        }
    }

    /// What to run for `rows` successful rows: "at least K samples", or with R runs per
    /// set "at least ⌈K/R⌉ parameter sets (R runs each)", `sampling.samples` counting sets.
    pub fn at_least(self, rows: usize) -> String {
        if self.are_runs() {
            format!(
                "at least {} parameter sets ({} runs each)",
                rows.div_ceil(self.0),
                self.0
            )
        } else {
            format!("at least {rows} samples")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row's name: a sample's index, or a run's with its set and realisation.
    #[test]
    fn rows_are_named_with_their_set_and_realisation() {
        assert_eq!(Rows::SAMPLES.name(9), "sample 9");
        assert_eq!(Rows::per_set(1).name(9), "sample 9");
        assert_eq!(
            Rows::per_set(2).name(9),
            "run 9 (parameter set 4, realisation 1)"
        );
        assert_eq!(
            Rows::per_set(4).name(8),
            "run 8 (parameter set 2, realisation 0)"
        );
    }
}
