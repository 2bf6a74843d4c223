//! summary.json's keys of a random drive's realisations (issue 32).

use super::super::{Entry, entry};

/// The keys of a random drive's runs per set and its variance share (issue 32 point 3;
/// [`crate::analysis::realisation::Share`]).
pub(super) fn realisation_keys() -> Vec<Entry> {
    let v = |k: &str, u: &str, m: &str| entry(format!("cases[].{k}"), u, m);
    vec![
        v(
            "realisations",
            "1",
            "force realisations per parameter set R (a random drive's `drive.random.realisations`, written when R ≥ 2): `samples` counts runs, parameter sets × R",
        ),
        v(
            "realisation_share",
            "",
            "a random drive's share of the variance of W̄ that comes from the force's realisation, against the parameters' (a whole run with R ≥ 2 realisations per set, or with repeated sets)",
        ),
        v(
            "realisation_share.method",
            "",
            "how it was estimated: anova (the analysis of variance over sets of R ≥ 2 runs) or repeats (one realisation per set, the first sets run once more: repeats.csv)",
        ),
        v(
            "realisation_share.sets",
            "1",
            "anova: parameter sets whose runs all succeeded; repeats: the successful rows",
        ),
        v(
            "realisation_share.realisations",
            "1",
            "anova: realisations per set R; repeats: 2 (a set's run and its repeat)",
        ),
        v(
            "realisation_share.repeats",
            "1",
            "repeats: sets repeated with both runs successful (anova: 0)",
        ),
        v(
            "realisation_share.var_real",
            "mW²",
            "σ²_real, the variance of W̄ from the force's realisation",
        ),
        v(
            "realisation_share.var_param",
            "mW²",
            "σ²_param, the variance of W̄ from the parameters (repeats: the rows' variance less σ²_real, at least 0)",
        ),
        v(
            "realisation_share.share",
            "1",
            "σ²_real / (σ²_real + σ²_param), in [0, 1] (null: W̄ has no spread)",
        ),
        v(
            "realisation_share.interval",
            "1",
            "its 95 % bootstrap interval [low, high] (null: no finite replicate)",
        ),
        v(
            "realisation_share.interval[]",
            "1",
            "the interval's low and high end",
        ),
    ]
}
