//! The verdict's stability check: the cheap deciding rules recomputed on bootstrap
//! resamples of the case's samples ([`super::decide`] states what is recomputed and why),
//! and the verdict of one resample ([`resample_verdict`], what the scorecard's resamples
//! count).

use super::{
    DecideInput, Decision, ModeCounter, Rule, SETTLE_FACTOR, Verdict, VerdictRules,
    peaks_confirmed, rule,
};
use crate::analysis::limits_text::{Kind, across};
use crate::dynamics::Regime;

/// The stability check of a definite verdict `v` on the samples of `input`: the share of
/// `input.bootstrap` resamples (with replacement, stream `verdict-bootstrap`/b of the
/// analysis seed, collected in order then counted) that the cheap rules give another
/// verdict. More than `rules.max_flip_share`: the verdict becomes inconclusive, the
/// reason (first) states the share and suggests [`SETTLE_FACTOR`] × the sample count;
/// otherwise a passing `stability` reason is added last.
pub(super) fn check(
    rules: &VerdictRules,
    input: &DecideInput,
    count_modes: &ModeCounter,
    mut v: Decision,
) -> Decision {
    let n = input.response.len();
    let full_suitable = v.verdict == Verdict::Suitable;
    // each sample's regime as a small number, so that a resample counts its regimes in
    // an array, not a map of names (the same counts)
    let regime_ids = input.regimes.map(regime_ids);
    // the response's value groups, once: a resample's sorted values by counting
    let groups = crate::analysis::resample::Groups::new(input.response);
    use rayon::prelude::*;
    // each resample on its own stream, on the thread pool, collected in order
    let words: Vec<bool> = (0..input.bootstrap as u64)
        .into_par_iter()
        .map(|b| {
            let mut rng = crate::rng::stream(input.seed, "verdict-bootstrap", b);
            let pick: Vec<usize> = (0..n)
                .map(|_| ((crate::rng::open01(&mut rng) * n as f64) as usize).min(n - 1))
                .collect();
            !resample_unsuitable(
                rules,
                input,
                regime_ids.as_ref(),
                groups.as_ref(),
                &pick,
                count_modes,
            )
        })
        .collect();
    let flips = words.iter().filter(|s| **s != full_suitable).count();
    let share = flips as f64 / words.len() as f64;
    let other = if full_suitable {
        "say unsuitable"
    } else {
        "are not unsuitable by the same rules"
    };
    if share > rules.max_flip_share {
        v.reasons.insert(
            0,
            rule(
                Rule::Stability,
                share,
                rules.max_flip_share,
                false,
                format!(
                    "the verdict is not stable: the {n} samples say {}, but {} of {} bootstrap resamples of them {other} (more than {}); at least {} samples ({SETTLE_FACTOR} × {n}, which halves the sampling noise) should settle it",
                    v.verdict,
                    across(share, rules.max_flip_share, Kind::Share),
                    words.len(),
                    crate::analysis::limits_text::share_limit(rules.max_flip_share),
                    SETTLE_FACTOR * n
                ),
            ),
        );
        v.verdict = Verdict::Inconclusive;
    } else {
        v.reasons.push(rule(
            Rule::Stability,
            share,
            rules.max_flip_share,
            true,
            format!(
                "the verdict holds in {} of {} bootstrap resamples",
                across(1.0 - share, 1.0 - rules.max_flip_share, Kind::Share),
                words.len()
            ),
        ));
    }
    v
}

/// The verdict of a bootstrap resample by the rules [`super::decide`] applies, without
/// the stability check of its own (a bootstrap inside the bootstrap): no verdict when
/// every resampled regime is `no_contact` or every W̄ is 0; inconclusive with fewer than
/// `rules.min_samples` values, or when more peaks than allowed are the only rule that
/// fails and neither the resample's dip test (`dip_p`, against the null of resampled
/// uniform samples) nor its bimodality coefficient confirms them; otherwise unsuitable
/// when max/min, the motion rule (`motion_separated`: the full sample's `motion_groups`
/// outcome, reused; None: samples without motion features, whose dominant regime's share
/// decides) or the (confirmed) peaks fail, suitable when they pass. `y`: the resampled W̄; `regimes`: their regimes (None: a model without
/// regimes, which has no verdict); `modes`: the resample's peak count (a KDE with the
/// full sample's bandwidth, [`crate::analysis::resample_modes`]); `dip_p` is called only
/// when the peaks decide.
pub fn resample_verdict(
    rules: &VerdictRules,
    y: &[f64],
    regimes: Option<&[&str]>,
    motion_separated: Option<bool>,
    modes: usize,
    dip_p: &dyn Fn(&[f64]) -> f64,
) -> Verdict {
    let Some(r) = regimes else {
        return Verdict::NoVerdict;
    };
    let no_contact = Regime::NoContact.as_str();
    if y.is_empty() || (!r.is_empty() && r.iter().all(|g| *g == no_contact)) || all_zero(y) {
        return Verdict::NoVerdict;
    }
    if y.len() < rules.min_samples {
        return Verdict::Inconclusive;
    }
    if spread_fails(rules, y) {
        return Verdict::Unsuitable;
    }
    let mut counts: std::collections::BTreeMap<&str, usize> = Default::default();
    for g in r {
        *counts.entry(g).or_default() += 1;
    }
    let dom = counts.values().copied().max().unwrap_or(0) as f64 / r.len().max(1) as f64;
    if motion_separated.unwrap_or(dom < rules.min_dominant_regime) {
        return Verdict::Unsuitable;
    }
    if modes > rules.max_modes {
        return if peaks_confirmed(dip_p(y), crate::analysis::modes::bimodality_coefficient(y)) {
            Verdict::Unsuitable
        } else {
            Verdict::Inconclusive
        };
    }
    Verdict::Suitable
}

/// W̄ = 0 for every value.
pub(super) fn all_zero(y: &[f64]) -> bool {
    y.iter().all(|w| *w == 0.0)
}

/// Whether max/min of the finite values of `y` is beyond `rules.max_extremes_ratio` (or
/// not a number).
fn spread_fails(rules: &VerdictRules, y: &[f64]) -> bool {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for w in y.iter().filter(|w| w.is_finite()) {
        lo = lo.min(*w);
        hi = hi.max(*w);
    }
    let ratio = if lo > 0.0 { hi / lo } else { f64::INFINITY };
    ratio.is_nan() || ratio > rules.max_extremes_ratio
}

/// Each regime name of `r` as its rank among the distinct names, and their number.
fn regime_ids(r: &[String]) -> (Vec<usize>, usize) {
    let mut names: Vec<&str> = r.iter().map(String::as_str).collect();
    names.sort_unstable();
    names.dedup();
    let ids = r
        .iter()
        .map(|g| names.binary_search(&g.as_str()).unwrap_or(0))
        .collect();
    (ids, names.len())
}

/// Whether the cheap rules call the resample `pick` (positions in the sample) unsuitable
/// (more peaks than allowed count only when the dip test or the bimodality coefficient
/// of the resample confirms them).
fn resample_unsuitable(
    rules: &VerdictRules,
    input: &DecideInput,
    regime_ids: Option<&(Vec<usize>, usize)>,
    groups: Option<&crate::analysis::resample::Groups>,
    pick: &[usize],
    count_modes: &ModeCounter,
) -> bool {
    let y: Vec<f64> = pick.iter().map(|&i| input.response[i]).collect();
    if spread_fails(rules, &y) {
        return true;
    }
    if let Some(g) = input.motion {
        // the motion rule's full-sample outcome, reused: its dip tests per feature are
        // not run again per resample (docs/MODEL.md §9.12)
        if g.separated {
            return true;
        }
    } else if let Some((ids, kinds)) = regime_ids {
        let mut counts = vec![0usize; *kinds];
        for &i in pick {
            counts[ids[i]] += 1;
        }
        let dom = counts.iter().copied().max().unwrap_or(0) as f64 / pick.len() as f64;
        if dom < rules.min_dominant_regime {
            return true;
        }
    }
    // the peak count and the dip sort the values (neither depends on their order): given
    // them sorted by counting, they sort nothing; the bimodality coefficient's sums take
    // the resample in draw order, as before
    let sorted = groups.map(|g| {
        let (mut counts, mut out) = (Vec::new(), Vec::new());
        g.sorted(pick, &mut counts, &mut out);
        out
    });
    let ordered = sorted.as_deref().unwrap_or(&y);
    count_modes(ordered) > rules.max_modes
        && peaks_confirmed(
            (input.resample_dip_p)(ordered),
            crate::analysis::modes::bimodality_coefficient(&y),
        )
}

#[cfg(test)]
mod tests {
    use super::super::VerdictRules;
    use super::super::tests::{normal, sliding, two_groups};
    use super::*;
    use crate::analysis::modes;

    #[test]
    fn a_resample_with_unconfirmed_peaks_is_not_unsuitable() {
        let rules = VerdictRules::default();
        let many = |_: &[f64]| 5;
        let y = normal(100, 4);
        let b = two_groups(100, 40.0, 0.5);
        let regimes = sliding(100);
        let null = modes::DipNull::new(100, 200, 1);
        let dip_p = |r: &[f64]| null.p_value(modes::dip(r));
        let pick: Vec<usize> = (0..100).collect();
        for (data, unsuitable) in [(&y, false), (&b, true)] {
            let input = DecideInput {
                response: data,
                regimes: Some(&regimes),
                failed: 0,
                first_error: None,
                runs_per_set: 0,
                gap_range: None,
                bootstrap: 0,
                seed: 0,
                dip_p_value: 1.0,
                bimodality_coefficient: 0.0,
                bandwidth_fallback: None,
                resample_dip_p: &dip_p,
                motion: None,
                modes_at: None,
                prominence: 0.05,
            };
            // sorted by counting or not, the same answer
            let groups = crate::analysis::resample::Groups::new(data);
            assert!(groups.is_some());
            for g in [None, groups.as_ref()] {
                assert_eq!(
                    resample_unsuitable(
                        &rules,
                        &input,
                        Some(&regime_ids(&regimes)),
                        g,
                        &pick,
                        &many
                    ),
                    unsuitable
                );
            }
        }
    }
}
