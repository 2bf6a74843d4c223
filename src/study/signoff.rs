//! The `signoff:` block: the study as a controlled document — its document number, title,
//! revision and purpose, the roles that sign it (in the order they sign) and its revision
//! history. The report opens with a title page built from it (`report::signoff`), and
//! `wearwork sign DIR --role ROLE --name NAME` records a signature of one of its roles
//! (`runner::signoff`, the command `app::sign`). Without the block the report has no title page and a folder cannot be
//! signed.
//!
//! ```yaml
//! signoff:
//!   document: WW-RIG7-2026-014
//!   title: Suitability of the rig-7 settings for the 300-h wear campaign
//!   revision: B
//!   purpose: Decide whether the drive settings of cases c1 and c2 may be used.
//!   paper: a4                       # or letter: the printed page size
//!   roles:                          # in the order they sign
//!     - {role: prepared, label: Prepared by, function: Test engineer}
//!     - {role: checked, label: Checked by, name: A. Martin, function: Dynamics specialist}
//!     - {role: approved, label: Approved by, function: Head of laboratory}
//!   history:                        # oldest first; the last entry is this revision
//!     - {revision: A, date: 2026-11-02, description: First issue}
//!     - {revision: B, date: 2026-12-01, description: Gap range widened after the survey}
//! ```

pub use super::schema::signoff::{Paper, RevisionEntry, Role, Signoff};

use super::error::Diagnostic;
use super::schema::Study;

/// Whether two names are one person's, or could be taken for one person's: equal after
/// NFKC, removing invisible characters, case folding and collapsing white space
/// (`J. Smith` and ` j.  smith`), or with the same confusable skeleton (`Bob Smith` and
/// `Воb Smith` with Cyrillic letters): [`super::names::compare_names`].
pub fn same_person(a: &str, b: &str) -> bool {
    super::names::same_or_confusable(a, b)
}

/// A role key: a short identifier typed on the command line.
fn valid_key(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 40
        && s.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// `YYYY-MM-DD` with a month 1–12 and a day 1–31.
fn valid_date(s: &str) -> bool {
    let b = s.as_bytes();
    if b.len() != 10 || b[4] != b'-' || b[7] != b'-' {
        return false;
    }
    let num = |r: std::ops::Range<usize>| s[r].parse::<u32>().ok();
    let digits = s
        .char_indices()
        .all(|(i, c)| i == 4 || i == 7 || c.is_ascii_digit());
    digits
        && matches!(num(5..7), Some(1..=12))
        && matches!(num(8..10), Some(1..=31))
        && num(0..4).is_some()
}

/// One line of printable text: not empty (unless `may_be_empty`), no control character,
/// no invisible or direction-changing character ([`super::names::hidden_message`]), at
/// most `max` characters.
fn text(out: &mut Vec<Diagnostic>, path: &str, s: &str, may_be_empty: bool, max: usize) {
    let what = if s.trim().is_empty() && !may_be_empty {
        Some("is empty".to_string())
    } else if s.chars().any(char::is_control) {
        Some("contains a line break or another control character".to_string())
    } else if let Some(m) = super::names::hidden_message(s) {
        Some(m)
    } else if s.chars().count() > max {
        Some(format!("is {} characters long", s.chars().count()))
    } else {
        None
    };
    if let Some(w) = what {
        out.push(
            Diagnostic::new(path, &w)
                .expected(&format!("some text on one line, at most {max} characters")),
        );
    }
}

/// Checks of the `signoff:` block: printable texts, at least one role, role keys that
/// can be typed and are distinct, at most one role per named person (a person does not
/// sign two roles), dates `YYYY-MM-DD`, distinct revisions, and a history whose last
/// entry is the revision signed.
pub fn validate(s: &Study) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let Some(b) = &s.signoff else {
        return out;
    };
    text(&mut out, "signoff.document", &b.document, false, 80);
    text(&mut out, "signoff.title", &b.title, true, 200);
    text(&mut out, "signoff.revision", &b.revision, false, 20);
    if let Some(m) = super::names::hidden_message(&b.purpose) {
        out.push(
            Diagnostic::new("signoff.purpose", &m)
                .expected("text without invisible or direction-changing characters"),
        );
    }
    if b.purpose.chars().count() > 2000 {
        out.push(
            Diagnostic::new(
                "signoff.purpose",
                &format!("is {} characters long", b.purpose.chars().count()),
            )
            .expected("at most 2000 characters"),
        );
    }
    if b.roles.is_empty() {
        out.push(
            Diagnostic::new("signoff.roles", "declares no role")
                .expected("the roles that sign, in order, e.g. [{role: prepared}, {role: checked}, {role: approved}]"),
        );
    }
    roles(&mut out, b);
    history(&mut out, b);
    out
}

/// The roles that sign: keys, each once, their words, one person per role.
fn roles(out: &mut Vec<Diagnostic>, b: &Signoff) {
    for (i, r) in b.roles.iter().enumerate() {
        let p = format!("signoff.roles[{i}]");
        if !valid_key(&r.role) {
            out.push(
                Diagnostic::new(
                    &format!("{p}.role"),
                    &format!("`{}` is not a role key", r.role),
                )
                .expected(
                    "a letter, then letters, digits, `_` or `-` (at most 40), e.g. `prepared`",
                ),
            );
        }
        if let Some(j) = b.roles[..i].iter().position(|o| o.role == r.role) {
            out.push(
                Diagnostic::new(
                    &format!("{p}.role"),
                    &format!(
                        "role `{}` is declared twice (also signoff.roles[{j}])",
                        r.role
                    ),
                )
                .expected("each role once"),
            );
        }
        text(out, &format!("{p}.label"), &r.label, true, 80);
        text(out, &format!("{p}.name"), &r.name, true, 120);
        text(out, &format!("{p}.function"), &r.function, true, 120);
        if !r.name.trim().is_empty()
            && let Some(j) = b.roles[..i]
                .iter()
                .position(|o| same_person(&o.name, &r.name))
        {
            out.push(
                Diagnostic::new(
                    &format!("{p}.name"),
                    &format!(
                        "`{}` is also named for role `{}` (signoff.roles[{j}]): one person does not sign two roles of a document",
                        r.name, b.roles[j].role
                    ),
                )
                .expected("another person for each role"),
            );
        }
    }
}

/// The revision history: revisions once with a date and a description, ending with this
/// revision.
fn history(out: &mut Vec<Diagnostic>, b: &Signoff) {
    for (i, h) in b.history.iter().enumerate() {
        let p = format!("signoff.history[{i}]");
        text(out, &format!("{p}.revision"), &h.revision, false, 20);
        text(out, &format!("{p}.description"), &h.description, false, 500);
        if !valid_date(&h.date) {
            out.push(
                Diagnostic::new(&format!("{p}.date"), &format!("`{}` is not a date", h.date))
                    .expected("YYYY-MM-DD, e.g. 2026-12-01"),
            );
        }
        if let Some(j) = b.history[..i].iter().position(|o| o.revision == h.revision) {
            out.push(
                Diagnostic::new(
                    &format!("{p}.revision"),
                    &format!(
                        "revision `{}` is listed twice (also signoff.history[{j}])",
                        h.revision
                    ),
                )
                .expected("each revision once, oldest first"),
            );
        }
    }
    if let Some(last) = b.history.last()
        && last.revision != b.revision
    {
        out.push(
            Diagnostic::new(
                &format!("signoff.history[{}].revision", b.history.len() - 1),
                &format!(
                    "the last revision of the history is `{}`, but the document is revision `{}`",
                    last.revision, b.revision
                ),
            )
            .expected(&format!(
                "the history ending with revision `{}` (what it changes)",
                b.revision
            )),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_and_keys() {
        assert!(valid_date("2026-12-01"));
        for bad in [
            "2026-13-01",
            "2026-12-32",
            "26-12-01",
            "2026/12/01",
            "2026-1a-01",
        ] {
            assert!(!valid_date(bad), "{bad}");
        }
        assert!(valid_key("prepared") && valid_key("qa-2"));
        for bad in ["", "2nd", "pre pared", "é"] {
            assert!(!valid_key(bad), "{bad}");
        }
        assert!(same_person("J. Smith", " j.  SMITH "));
        assert!(same_person("Bob Smith", "Bob\u{200b} Smith"));
        assert!(same_person("Bob Smith", "Воb Smith"));
        assert!(!same_person("J. Smith", "J. Smyth"));
    }
}
