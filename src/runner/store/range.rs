//! The physical range of a saved sample's outputs (`samples.csv`, the rig's columns in
//! [`super::csv::OUTPUTS`] order), checked when a row is read back: a value outside it is
//! damage, never a sample (exit code 2, at its line and column).
//!
//! * W̄ (`wbar_mw`) at most [`MAX_WBAR_MW`] (its sign, at least 0, is checked beside the
//!   parse);
//! * the fractions (`contact_fraction`, `stick_fraction`) in [0, 1];
//! * the counts per second and per cycle (`impacts_per_second`, `impacts_per_cycle`) at
//!   least 0.
//!
//! The kernel gives nothing else (the fractions are ratios of step counts, the counts
//! counts), so a row a run writes always reads back.

/// The largest W̄ a sample may have (mW): 10¹² mW is a gigawatt of wear work rate, some
/// 10¹⁴ times a wear rig's (tens of mW). A larger saved value is damage.
pub const MAX_WBAR_MW: f64 = 1e12;

/// The first output of `outputs` (the rig's, in `OUTPUTS` order) outside its physical
/// range: its index in `outputs` and what is wrong. None when all are inside. `names`:
/// the output columns' names in the order of `outputs` (`csv::OUTPUTS`).
pub fn out_of_range(names: &[&str], outputs: &[f64]) -> Option<(usize, String)> {
    let at = |name: &str| names.iter().position(|n| *n == name);
    // a name not among `names` is not checked (a support's columns have three of them)
    if let Some(w) = at("wbar_mw")
        && let Some(&x) = outputs.get(w)
        && x > MAX_WBAR_MW
    {
        return Some((
            w,
            format!(
                "wbar_mw `{}` (W̄, mW) is beyond {} mW (the largest a sample may have: a gigawatt of wear work rate)",
                crate::study::error::number(x),
                crate::study::error::number(MAX_WBAR_MW)
            ),
        ));
    }
    for name in ["contact_fraction", "stick_fraction"] {
        let Some(k) = at(name) else { continue };
        if let Some(&x) = outputs.get(k)
            && !(0.0..=1.0).contains(&x)
        {
            return Some((
                k,
                format!(
                    "{name} `{}` is not a fraction in [0, 1]",
                    crate::study::error::number(x)
                ),
            ));
        }
    }
    for name in ["impacts_per_second", "impacts_per_cycle"] {
        let Some(k) = at(name) else { continue };
        if let Some(&x) = outputs.get(k)
            && x < 0.0
        {
            return Some((
                k,
                format!(
                    "{name} `{}` is negative (a count is at least 0)",
                    crate::study::error::number(x)
                ),
            ));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_outside_their_physical_range_are_named() {
        let mut o = vec![
            1.0, 0.5, 10.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.2, 0.0, 0.0, 0.0,
        ];
        assert_eq!(out_of_range(&crate::runner::store::csv::OUTPUTS, &o), None);
        o[0] = 1.7976931348623157e308;
        let (k, m) = out_of_range(&crate::runner::store::csv::OUTPUTS, &o).unwrap();
        assert_eq!(k, 0);
        assert!(m.contains("beyond 1e12 mW"), "{m}");
        o[0] = 1.0;
        o[1] = -1.0;
        assert!(
            out_of_range(&crate::runner::store::csv::OUTPUTS, &o)
                .unwrap()
                .1
                .contains("contact_fraction `-1` is not a fraction")
        );
        o[1] = 2.0;
        assert_eq!(
            out_of_range(&crate::runner::store::csv::OUTPUTS, &o)
                .unwrap()
                .0,
            1
        );
        o[1] = 0.5;
        o[9] = 1.5;
        assert_eq!(
            out_of_range(&crate::runner::store::csv::OUTPUTS, &o)
                .unwrap()
                .0,
            9
        );
        o[9] = 0.5;
        o[3] = -3.0;
        assert!(
            out_of_range(&crate::runner::store::csv::OUTPUTS, &o)
                .unwrap()
                .1
                .contains("impacts_per_cycle `-3` is negative")
        );
    }
}
