//! Numbers in words: the one formatting of a value in the report's tables and sentences
//! (never NaN or inf: a value that is not finite is a dash).

/// A value for a table cell or a sentence: up to four significant decimals, scientific
/// notation outside 1e-3 to 1e5, a dash when it is not finite.
pub(super) fn g(x: f64) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{x:.3e}")
    } else if a >= 100.0 {
        format!("{x:.1}")
    } else {
        let t = format!("{x:.4}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string();
        // a value that rounds to zero is 0, never "-0"
        if t == "-0" { "0".into() } else { t }
    }
}

#[cfg(test)]
mod tests {
    use super::g;

    /// Finding 11 of the review of issue 28: "W̄ = -0 mW" is never written.
    #[test]
    fn zero_is_never_negative_in_words() {
        assert_eq!(g(-0.0), "0");
        assert_eq!(g(0.0), "0");
        assert_eq!(g(-1.5), "-1.5");
        assert_eq!(g(1.7976931348623157e308), "1.798e308");
    }
}
