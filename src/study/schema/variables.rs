//! The names of a study's values: the random variables' short names and the dotted paths
//! they stand for.

/// Random-variable short names and the study value each one sets (unit as in the study).
pub const VARIABLES: &[(&str, &str, &str)] = &[
    ("f", "drive.f_hz", "Hz"),
    ("beta", "drive.beta_deg", "°"),
    ("mu", "friction.mu", "-"),
    ("x", "support.x", "m"),
    ("y", "support.y", "m"),
    ("g", "support.gap", "m"),
    ("m1", "drive.m1", "kg"),
    ("m2", "drive.m2", "kg"),
];

/// The study path a random-variable name stands for (short name or dotted path).
pub fn variable_path(name: &str) -> String {
    VARIABLES
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, p, _)| p.to_string())
        .unwrap_or_else(|| normalise_path(name))
}

/// `a.b[2].c` and `a.b.2.c` both become `a.b[2].c`.
pub fn normalise_path(p: &str) -> String {
    let mut out = String::new();
    for seg in p.split('.') {
        if !seg.is_empty() && seg.bytes().all(|b| b.is_ascii_digit()) {
            out.push_str(&format!("[{seg}]"));
        } else {
            if !out.is_empty() {
                out.push('.');
            }
            out.push_str(seg);
        }
    }
    out
}

/// The one spelling of a study value's path, whatever way it names it: digits as indices
/// (`a.2.b` → `a[2].b`), a support of `supports:` by its index (`supports.guide.gap` →
/// `supports[0].gap`), and the one-support form of a `supports:` study as its wear
/// specimen's (`support.gap` → `supports[i].gap`, as [`crate::study`]'s tree sets it).
/// Two names set the same value exactly when their canonical paths are equal; a case's
/// own short name is first turned into its path ([`super::Case::path_of`]).
pub fn canonical_path(study: &super::Study, path: &str) -> String {
    let p = normalise_path(path);
    if study.supports.is_empty() {
        return p;
    }
    if study.support.is_none()
        && let Some(rest) = p.strip_prefix("support.")
    {
        let i = study.specimen_index().unwrap_or(0);
        return format!("supports[{i}].{rest}");
    }
    if let Some(rest) = p.strip_prefix("supports.") {
        let (head, tail) = match rest.find(['.', '[']) {
            Some(k) => (&rest[..k], &rest[k..]),
            None => (rest, ""),
        };
        if let Some(i) = study.supports.iter().position(|s| s.name == head) {
            return format!("supports[{i}]{tail}");
        }
    }
    p
}
