//! Numbers in words: the one formatting of a value in the sentences and tables the
//! analysis and the report write (never NaN or inf: a value that is not finite is a
//! dash), and the tests' results in words.

use super::twosample::TestResult;

/// A value for a table cell or a sentence: up to four significant decimals, scientific
/// notation outside 1e-3 to 1e5, a dash when it is not finite.
pub fn num(x: f64) -> String {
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

/// A p-value in words ("0.034", "3.2e-9", "below 1e-300").
pub fn p_text(p: f64) -> String {
    if p <= 0.0 {
        "below 1e-300".into()
    } else {
        num(p)
    }
}

/// A test in words: "Kolmogorov–Smirnov D = 0.55, p = 3.1e-6 (exact)".
pub fn test_text(t: &TestResult) -> String {
    let stat = match t.test.as_str() {
        "Kolmogorov–Smirnov" => "D",
        "Wilcoxon signed-rank" => "W⁺",
        "McNemar" => "min(b, c)",
        _ => "z",
    };
    format!(
        "{} {stat} = {}, p = {} ({})",
        t.test,
        num(t.statistic),
        p_text(t.p_value),
        t.method
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_words_never_say_nan() {
        assert_eq!(num(f64::NAN), "–");
        assert_eq!(num(f64::INFINITY), "–");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(2.5), "2.5");
        assert_eq!(num(140.53), "140.5");
        assert_eq!(num(1.5e6), "1.500e6");
        assert_eq!(p_text(0.0), "below 1e-300");
    }
}
