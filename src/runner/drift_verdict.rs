//! One verdict per case over the whole planned test of a drift study: the stages'
//! verdicts (each holds from its start to its end, the gaps it runs with) joined where
//! they agree, "suitable for the first 300 h, then inconclusive" — what the title page,
//! the verdict boxes and `run`'s summary say, not only stage 0's verdict.

use super::drift::DriftSummary;
use crate::analysis::verdict::Verdict;

/// The verdict over the planned duration: runs of equal stage verdicts, in order, each
/// with the test hour it holds until.
#[derive(Debug, Clone, PartialEq)]
pub struct DriftVerdict {
    /// Planned test duration (h).
    pub duration_h: f64,
    /// (until this test hour, the verdict), consecutive stages with one verdict joined.
    pub stages: Vec<(f64, Verdict)>,
}

impl DriftVerdict {
    /// The verdict over the test of a case's drift summary (None without a stage).
    pub fn of(d: &DriftSummary) -> Option<DriftVerdict> {
        let mut stages: Vec<(f64, Verdict)> = Vec::new();
        for s in &d.stage {
            match stages.last_mut() {
                Some((until, v)) if *v == s.verdict => *until = s.end_h,
                _ => stages.push((s.end_h, s.verdict)),
            }
        }
        (!stages.is_empty()).then_some(DriftVerdict {
            duration_h: d.duration_h,
            stages,
        })
    }

    /// One verdict for the whole test: the stages' when they agree; else unsuitable when
    /// a stage is, inconclusive otherwise (the test cannot be signed for its whole
    /// duration).
    pub fn overall(&self) -> Verdict {
        let first = self.stages[0].1;
        if self.stages.len() == 1 {
            first
        } else if self.stages.iter().any(|(_, v)| *v == Verdict::Unsuitable) {
            Verdict::Unsuitable
        } else {
            Verdict::Inconclusive
        }
    }

    /// The verdict over the test in words: "suitable for the whole planned 500 h";
    /// "suitable for the first 300 h, then inconclusive"; "suitable for the first 200 h,
    /// inconclusive to 400 h, then unsuitable".
    pub fn sentence(&self) -> String {
        let n = self.stages.len();
        if n == 1 {
            return format!(
                "{} for the whole planned {} h",
                self.stages[0].1.words(),
                hours(self.duration_h)
            );
        }
        let mut parts = vec![format!(
            "{} for the first {} h",
            self.stages[0].1.words(),
            hours(self.stages[0].0)
        )];
        for (until, v) in &self.stages[1..n - 1] {
            parts.push(format!("{} to {} h", v.words(), hours(*until)));
        }
        parts.push(format!("then {}", self.stages[n - 1].1.words()));
        parts.join(", ")
    }
}

/// Test hours: whole hours without decimals, else three significant digits.
fn hours(h: f64) -> String {
    if (h.is_finite() && h.fract() == 0.0 && h.abs() < 1e9) || h.abs() >= 100.0 {
        format!("{h:.0}")
    } else if h.abs() >= 10.0 {
        format!("{h:.1}")
    } else {
        format!("{h:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drift(verdicts: &[Verdict], stage_h: f64) -> DriftSummary {
        let stage = verdicts
            .iter()
            .enumerate()
            .map(|(i, v)| super::super::drift::DriftStage {
                stage: i as u32,
                start_h: i as f64 * stage_h,
                end_h: (i + 1) as f64 * stage_h,
                samples: 10,
                failed: 0,
                gap_q05_mm: 0.9,
                gap_q50_mm: 0.9,
                gap_q95_mm: 0.9,
                growth_q05_mm: 0.0,
                growth_q50_mm: 0.0,
                growth_q95_mm: 0.0,
                wbar_q05_mw: None,
                wbar_q50_mw: None,
                wbar_q95_mw: None,
                regimes: Default::default(),
                changed_regime: 0.0,
                verdict: *v,
            })
            .collect();
        DriftSummary {
            duration_h: verdicts.len() as f64 * stage_h,
            stages: verdicts.len() as u32,
            stage_h,
            k: "1e-15".into(),
            scar: String::new(),
            stage,
            end_gap_q05_mm: 0.9,
            end_gap_q50_mm: 0.9,
            end_gap_q95_mm: 0.9,
            samples_with_failures: 0,
        }
    }

    #[test]
    fn one_verdict_over_the_whole_test() {
        use Verdict::*;
        let d = DriftVerdict::of(&drift(&[Suitable; 5], 100.0)).unwrap();
        assert_eq!(d.sentence(), "suitable for the whole planned 500 h");
        assert_eq!(d.overall(), Suitable);
        let d = DriftVerdict::of(&drift(
            &[Suitable, Suitable, Suitable, Inconclusive, Inconclusive],
            100.0,
        ))
        .unwrap();
        assert_eq!(d.stages, vec![(300.0, Suitable), (500.0, Inconclusive)]);
        assert_eq!(
            d.sentence(),
            "suitable for the first 300 h, then inconclusive"
        );
        assert_eq!(d.overall(), Inconclusive);
        let d = DriftVerdict::of(&drift(&[Suitable, Inconclusive, Unsuitable], 125.5)).unwrap();
        assert_eq!(
            d.sentence(),
            "suitable for the first 126 h, inconclusive to 251 h, then unsuitable"
        );
        assert_eq!(d.overall(), Unsuitable);
        assert_eq!(DriftVerdict::of(&drift(&[], 100.0)), None);
    }
}
