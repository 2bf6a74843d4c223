//! Numbers in words: the one formatting of a value in the sentences and tables the
//! analysis and the report write (never NaN or inf: a value that is not finite is a
//! dash), and the tests' results in words.

use super::twosample::TestResult;

/// A value for a table cell or a sentence, the report's policy (docs/MODEL.md §9.12,
/// "Numbers across a limit"): four significant digits (one decimal from 100 up, so
/// 418.1 and 1234.5), trailing zeros trimmed (64.63, 3.142, 0.5), scientific notation
/// outside 1e-3 to 1e5, a dash when it is not finite, never "-0".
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
        // 4 significant digits: 2 decimals in [10, 100), … 6 in [0.001, 0.01)
        let d = if a == 0.0 {
            0
        } else {
            (3 - a.log10().floor() as i32).clamp(0, 6) as usize
        };
        let t = format!("{x:.d$}");
        let t = if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t
        };
        // a value that rounds to zero is 0, never "-0"
        if t == "-0" { "0".into() } else { t }
    }
}

/// A quantity the study wrote, converted to display units, without the conversion's
/// float noise (0.01899772 kg is "18.99772" g, not "18.997719999999997"): up to 10
/// significant digits, trailing zeros trimmed; a dash when it is not finite.
pub fn as_written(x: f64) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let s = format!("{x:.9e}");
    let v: f64 = s.parse().unwrap_or(x);
    let a = v.abs();
    if !(1e-6..1e12).contains(&a) {
        return format!("{v:e}");
    }
    let d = (9 - a.log10().floor() as i32).clamp(0, 15) as usize;
    let t = format!("{v:.d$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

/// A p-value in words ("0.034", "3.2e-9", "below 1e-300"; "above 0.9999" for a p-value
/// below 1 that four digits would round to 1, which is written only when it is 1).
pub fn p_text(p: f64) -> String {
    if p <= 0.0 {
        "below 1e-300".into()
    } else if p < 1.0 && num(p) == "1" {
        "above 0.9999".into()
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

/// A random drive's force in words, per direction: its rms and its band or table
/// (`F_x 2 N rms flat over 5–80 Hz, F_y 1 N rms over a 3-point PSD table 5–80 Hz`), the
/// coherence when x and y have one, and the lines.
pub fn random_drive(s: &crate::dynamics::params::RandomSpec) -> String {
    use crate::dynamics::params::Psd;
    let dir = |name: &str, p: &Option<Psd>| match p {
        None => format!("no {name}"),
        Some(p) => {
            let (lo, hi) = p.range();
            let how = match p {
                Psd::Band { .. } => "flat over".to_string(),
                Psd::Table(t) => format!("over a {}-point PSD table spanning", t.len()),
            };
            format!(
                "{name} {} N rms {how} {}–{} Hz",
                num(p.variance().sqrt()),
                num(lo),
                num(hi)
            )
        }
    };
    let coh = if s.is_coherent() {
        format!(
            ", coherence γ = {} (γ² at every frequency)",
            num(s.coherence)
        )
    } else if s.x.is_some() && s.y.is_some() {
        ", x and y independent".to_string()
    } else {
        String::new()
    };
    format!(
        "{}, {}{coh}; {} lines per direction",
        dir("F_x", &s.x),
        dir("F_y", &s.y),
        s.lines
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
        // issue 30 point 6: four significant digits, never a p-value rounded to 1
        assert_eq!(num(64.6282), "64.63");
        assert_eq!(num(418.14), "418.1");
        assert_eq!(num(4.56789), "4.568");
        assert_eq!(num(0.012345), "0.01235");
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(99.996), "100");
        assert_eq!(num(-0.00001), "-1.000e-5");
        assert_eq!(p_text(0.99996), "above 0.9999");
        assert_eq!(p_text(1.0), "1");
        assert_eq!(as_written(0.01899772 * 1e3), "18.99772");
        assert_eq!(as_written(0.030 * 1e3), "30");
        assert_eq!(as_written(2.5e-4 * 1e3), "0.25");
        assert_eq!(as_written(-1.0), "-1");
    }
}
