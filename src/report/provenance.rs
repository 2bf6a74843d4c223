//! Where a report comes from: program version, git commit, toolchain, crate versions, date.

use serde::Serialize;

/// Build-time facts (see build.rs).
#[derive(Debug, Clone, Serialize)]
pub struct Build {
    pub program: &'static str,
    pub version: &'static str,
    pub git_commit: &'static str,
    /// "clean", "dirty" or "unknown".
    pub git_state: &'static str,
    pub rustc: &'static str,
    pub crates: &'static str,
}

pub fn build() -> Build {
    Build {
        program: "wearwork",
        version: env!("CARGO_PKG_VERSION"),
        git_commit: env!("WEARWORK_GIT_COMMIT"),
        git_state: env!("WEARWORK_GIT_STATE"),
        rustc: env!("WEARWORK_RUSTC"),
        crates: env!("WEARWORK_CRATES"),
    }
}

/// The current UTC time as `YYYY-MM-DD HH:MM:SS UTC` (civil-from-days, H. Hinnant's
/// algorithm; no time-zone database needed).
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    utc_string(secs)
}

/// Seconds since 1970-01-01 UTC as `YYYY-MM-DD HH:MM:SS UTC`.
pub fn utc_string(secs: i64) -> String {
    let days = secs.div_euclid(86_400);
    let rem = secs.rem_euclid(86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + if m <= 2 { 1 } else { 0 };
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02} UTC",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_dates() {
        assert_eq!(utc_string(0), "1970-01-01 00:00:00 UTC");
        assert_eq!(utc_string(951_782_400), "2000-02-29 00:00:00 UTC");
        assert_eq!(utc_string(1_796_979_600), "2026-12-11 09:00:00 UTC");
    }
}
