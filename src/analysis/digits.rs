//! Numbers in the verdict's reasons: the fixed decimals they have always had for values
//! a person reads at a glance, and scientific notation with four significant digits for
//! the others, so that a huge value (a ratio of 10³⁰⁰ from damaged samples) is never
//! written out in hundreds of digits.

/// `x` with `decimals` decimals when its magnitude is below 10⁶ (and, with decimals,
/// not below their resolution), else as `1.235e+300`-style scientific notation with four
/// significant digits; −0 as 0; NaN and infinities as Rust writes them.
pub fn fixed_or_scientific(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let x = x + 0.0;
    let a = x.abs();
    let resolution = 10f64.powi(-(decimals as i32));
    if a == 0.0 || (a < 1e6 && a >= resolution) {
        let t = format!("{x:.decimals$}");
        return if t
            .trim_start_matches('-')
            .bytes()
            .all(|b| b == b'0' || b == b'.')
        {
            t.trim_start_matches('-').to_string()
        } else {
            t
        };
    }
    format!("{x:.3e}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_at_a_glance_scientific_beyond() {
        assert_eq!(fixed_or_scientific(3.456, 1), "3.5");
        assert_eq!(fixed_or_scientific(123.45, 1), "123.5");
        assert_eq!(fixed_or_scientific(0.5, 4), "0.5000");
        assert_eq!(fixed_or_scientific(-0.0, 1), "0.0");
        assert_eq!(fixed_or_scientific(2.001934685e300, 1), "2.002e300");
        assert_eq!(fixed_or_scientific(1.2e-7, 4), "1.200e-7");
        assert!(fixed_or_scientific(1.7976931348623157e308, 1).len() < 12);
    }
}
