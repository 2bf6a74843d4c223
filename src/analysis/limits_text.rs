//! Numbers compared with a rule's limit, printed with the digits that show on which side
//! of the limit they fall (docs/MODEL.md §9.12, "Numbers across a limit").
//!
//! The policy: a value is printed with its kind's usual decimals ([`Kind::decimals`]),
//! more only where the limit needs them — the fewest decimals (up to 6) at which the
//! printed value is either the value itself (exact) or within a tenth of its distance from
//! the limit, so that it sits visibly on its side and never reads as the limit. A share is
//! never printed as 0 % or 100 % unless it is exactly 0 or 1. A p-value below 0.001 is
//! "p < 0.001", above 0.999 "p > 0.999" (a simulated null of 1000 draws resolves no more).

/// What kind of number a value is, which sets its usual decimals and its unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A share in [0, 1], printed as a percentage ("94.75 %").
    Share,
    /// A dimensionless ratio or level ("4.37").
    Ratio,
    /// A p-value ("p = 0.012", "p < 0.001").
    PValue,
}

impl Kind {
    /// The decimals printed when the limit needs no more (of the percentage for a share).
    pub const fn decimals(self) -> usize {
        match self {
            Kind::Share => 0,
            Kind::Ratio => 2,
            Kind::PValue => 3,
        }
    }
}

/// Most decimals [`across`] prints.
pub const MAX_DECIMALS: usize = 6;

/// `value` (compared with `limit`, both in the value's own scale: a share as a fraction)
/// printed with the digits that show its side of the limit, with its unit (" %" for a
/// share). Not a finite number: "not a number" / "unbounded".
pub fn across(value: f64, limit: f64, kind: Kind) -> String {
    if kind == Kind::PValue {
        return p_value_across(value, limit);
    }
    let (v, l) = match kind {
        Kind::Share => (100.0 * value, 100.0 * limit),
        _ => (value, limit),
    };
    let v = v + 0.0; // never "-0"
    let unit = if kind == Kind::Share { " %" } else { "" };
    if !v.is_finite() {
        return if v.is_nan() {
            "not a number".into()
        } else {
            "unbounded".into()
        };
    }
    if v.abs() >= 1e6 {
        // a huge value (a ratio from damaged samples): four significant digits, never
        // hundreds of digits (analysis::digits)
        return format!("{}{unit}", super::digits::fixed_or_scientific(v, 0));
    }
    format!("{}{unit}", digits(v, l, kind))
}

/// The number of `v` (already in print scale) with the decimals of [`across`].
fn digits(v: f64, l: f64, kind: Kind) -> String {
    let gap = (v - l).abs();
    let bounds: &[f64] = if kind == Kind::Share {
        &[0.0, 100.0]
    } else {
        &[]
    };
    // a share of a hair above 0 (or below 100 %) far from its limit: "< 0.01 %" rather
    // than six zeros (a valley's density of 1e-12 of its peak is an empty valley)
    if kind == Kind::Share && gap >= 0.1 {
        let floor = 10f64.powi(-((kind.decimals() + 2) as i32));
        if v > 0.0 && v < 0.5 * floor {
            return format!("< {floor:.prec$}", prec = kind.decimals() + 2);
        }
        if v < 100.0 && v > 100.0 - 0.5 * floor {
            return format!("> {:.prec$}", 100.0 - floor, prec = kind.decimals() + 2);
        }
    }
    let mut d = kind.decimals();
    loop {
        let s = format!("{v:.d$}");
        let printed: f64 = s.parse().unwrap_or(v);
        let exact = (printed - v).abs() <= 1e-9 * v.abs().max(1.0);
        let half = 0.5 * 10f64.powi(-(d as i32));
        let side_ok =
            !l.is_finite() || gap == 0.0 || ((printed < l) == (v < l) && (printed > l) == (v > l));
        let clear = exact || half <= gap / 10.0 || !l.is_finite() || gap == 0.0;
        let bound_ok = bounds.iter().all(|b| printed != *b || v == *b);
        if (side_ok && clear && bound_ok) || d >= MAX_DECIMALS {
            return s;
        }
        d += 1;
    }
}

/// A p-value in words: "p < 0.001", "p > 0.999", else "p = " with the digits of
/// [`across`] against `limit` (the level it is compared with; NaN: none).
pub fn p_value_across(p: f64, limit: f64) -> String {
    if p.is_nan() {
        return "p not computed".into();
    }
    if p < 0.001 && !(limit.is_finite() && limit < 0.001) {
        return "p < 0.001".into();
    }
    if p > 0.999 {
        return "p > 0.999".into();
    }
    format!("p = {}", digits(p, limit, Kind::PValue))
}

/// A p-value in words with no limit to compare it with ([`p_value_across`]).
pub fn p_value(p: f64) -> String {
    p_value_across(p, f64::NAN)
}

/// A limit or a rule parameter's value as written in a rule (shortest exact form: 0.95,
/// 5, 0.0167 to 4 significant digits).
pub fn limit(x: f64) -> String {
    if !x.is_finite() {
        return "unbounded".into();
    }
    if x == x.round() && x.abs() < 1e9 {
        return format!("{x:.0}");
    }
    let mag = x.abs().log10().floor() as i32;
    let d = (3 - mag).clamp(0, 9) as usize;
    let s = format!("{x:.d$}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// A share as a limit ("95 %", "2.5 %").
pub fn share_limit(x: f64) -> String {
    format!("{} %", limit(100.0 * x))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cases: 0.9475 against a 95 % rule is "94.75 %", never "95 %"; 0.9975 is
    /// "99.8 %", not "100 %"; an exact share keeps its usual digits.
    #[test]
    fn a_share_across_a_limit_shows_its_side() {
        // a hair above 0 far from its limit, and a negative zero (review of issue 30)
        assert_eq!(across(1e-12, 0.5, Kind::Share), "< 0.01 %");
        assert_eq!(across(5e-8, 0.5, Kind::Share), "< 0.01 %");
        assert_eq!(across(-0.0, 0.5, Kind::Share), "0 %");
        assert_eq!(across(1.0 - 1e-9, 0.95, Kind::Share), "> 99.99 %");
        assert_eq!(across(0.9475, 0.95, Kind::Share), "94.75 %");
        assert_eq!(across(0.9975, 0.95, Kind::Share), "99.8 %");
        assert_eq!(across(0.96, 0.95, Kind::Share), "96 %");
        assert_eq!(across(1.0, 0.95, Kind::Share), "100 %");
        assert_eq!(across(0.0, 0.05, Kind::Share), "0 %");
        assert_eq!(across(0.0004, 0.05, Kind::Share), "0.04 %");
        assert_eq!(across(0.95, 0.95, Kind::Share), "95 %");
        assert_eq!(across(0.9612, 0.95, Kind::Share), "96.1 %");
        // a ratio just past its limit
        assert_eq!(across(5.003, 5.0, Kind::Ratio), "5.003");
        assert_eq!(across(3.31, 5.0, Kind::Ratio), "3.31");
        assert_eq!(across(f64::INFINITY, 5.0, Kind::Ratio), "unbounded");
    }

    #[test]
    fn p_values_at_their_ends_and_near_a_level() {
        assert_eq!(p_value(0.0), "p < 0.001");
        assert_eq!(p_value(1.0), "p > 0.999");
        assert_eq!(p_value(0.42), "p = 0.420");
        assert_eq!(p_value_across(0.0496, 0.05), "p = 0.0496");
        assert_eq!(p_value_across(0.0123, 0.0167), "p = 0.0123");
        assert_eq!(limit(0.05), "0.05");
        assert_eq!(limit(0.05 / 3.0), "0.01667");
        assert_eq!(limit(5.0), "5");
        assert_eq!(share_limit(0.95), "95 %");
    }
}
