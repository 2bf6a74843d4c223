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
