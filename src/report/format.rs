//! Numbers in words: the one formatting of a value in the report's tables and sentences
//! ([`crate::analysis::words::num`], which the analysis' own words use too; never NaN or
//! inf: a value that is not finite is a dash).

pub(super) use crate::analysis::words::num as g;

#[cfg(test)]
mod tests {
    use super::g;

    /// Finding 11 of the review of issue 28: "W̄ = -0 mW" is never written.
    #[test]
    fn zero_is_never_negative_in_words() {
        assert_eq!(g(-0.0), "0");
        assert_eq!(g(0.0), "0");
        assert_eq!(g(-1.5), "-1.5");
        assert_eq!(g(-0.00001), "-1.000e-5");
        assert_eq!(g(1.7976931348623157e308), "1.798e308");
    }
}
