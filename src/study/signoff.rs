//! The `signoff:` block: the study as a controlled document — its document number, title,
//! revision and purpose, the roles that sign it (in the order they sign) and its revision
//! history. The report opens with a title page built from it (`report::signoff`), and
//! `wearwork sign DIR --role ROLE --name NAME` records a signature of one of its roles
//! (`runner::signoff`, the command `app::sign`) as the block's rules allow
//! ([`role_index`], [`may_sign`]). Without the block the report has no title page and a
//! folder cannot be signed.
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

/// One signature already made, as the signing rules see it.
#[derive(Debug, Clone, Copy)]
pub struct Signed<'a> {
    /// Its role key.
    pub role: &'a str,
    /// Who signed.
    pub name: &'a str,
    /// When (UTC, ISO 8601).
    pub time_utc: &'a str,
}

/// The index of role `key` in the block's order, or why it is not one of its roles.
pub fn role_index(b: &Signoff, key: &str) -> Result<usize, String> {
    b.roles.iter().position(|x| x.role == key).ok_or_else(|| {
        format!(
            "role `{key}` is not one the study's signoff block declares (it declares {})",
            b.roles
                .iter()
                .map(|d| format!("`{}`", d.role))
                .collect::<Vec<_>>()
                .join(", ")
        )
    })
}

/// Whether `name` may sign role `pos` of the block after the signatures `signed` of
/// the same revision: each role once; one person one role (names compared as
/// [`super::names::compare_names`] does, names that only look alike refused too); the
/// roles in the declared order; a role the block names a person for signed by that
/// person. Why not, in words.
pub fn may_sign(b: &Signoff, pos: usize, signed: &[Signed<'_>], name: &str) -> Result<(), String> {
    use super::names::{self, NameMatch};
    let role = &b.roles[pos];
    if let Some(s) = signed.iter().find(|s| s.role == role.role) {
        return Err(format!(
            "role `{}` is already signed (by {}, {}); a role is signed once per revision",
            role.role,
            names::escaped(s.name),
            s.time_utc
        ));
    }
    for s in signed {
        match names::compare_names(s.name, name) {
            NameMatch::Same => {
                return Err(format!(
                    "{} already signed role `{}` of this revision; one person does not sign two roles (independence of {} from {})",
                    names::escaped(s.name),
                    s.role,
                    role.role,
                    s.role
                ));
            }
            NameMatch::Confusable => {
                return Err(format!(
                    "`{name}` can be taken for {}, who signed role `{}` of this revision ({}); one person does not sign two roles, and names that look alike are refused",
                    names::escaped(s.name),
                    s.role,
                    names::confusion_detail(name, s.name)
                ));
            }
            NameMatch::Different => {}
        }
    }
    if let Some(before) = b.roles[..pos]
        .iter()
        .find(|x| !signed.iter().any(|s| s.role == x.role))
    {
        let declared: Vec<&str> = b.roles.iter().map(|x| x.role.as_str()).collect();
        return Err(format!(
            "role `{}` signs after `{}`, which has not signed yet (the roles sign in the order the study declares: {})",
            role.role,
            before.role,
            declared.join(", ")
        ));
    }
    if !role.name.trim().is_empty() {
        match names::compare_names(&role.name, name) {
            NameMatch::Same => {}
            NameMatch::Confusable => {
                return Err(format!(
                    "the study names {} for role `{}`; `{name}` looks like it but is another text ({}): sign with the name as the study writes it",
                    role.name,
                    role.role,
                    names::confusion_detail(name, &role.name)
                ));
            }
            NameMatch::Different => {
                return Err(format!(
                    "the study names {} for role `{}`, not {name} (to delegate, name the new signer in a new revision of the study)",
                    role.name, role.role
                ));
            }
        }
    }
    Ok(())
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

    fn block() -> Signoff {
        let role = |r: &str, name: &str| Role {
            role: r.into(),
            label: String::new(),
            name: name.into(),
            function: String::new(),
        };
        Signoff {
            document: "WW-1".into(),
            title: "t".into(),
            revision: "A".into(),
            purpose: "p".into(),
            paper: Paper::A4,
            roles: vec![
                role("prepared", ""),
                role("checked", ""),
                role("approved", "C. Approver"),
            ],
            history: Vec::new(),
        }
    }

    /// The signing rules of the block: roles declared, once each, in order, one person
    /// one role (look-alike names too), the named person for a named role.
    #[test]
    fn who_may_sign_which_role() {
        let b = block();
        assert_eq!(role_index(&b, "checked"), Ok(1));
        let e = role_index(&b, "qa").unwrap_err();
        assert!(
            e.contains("declares `prepared`, `checked`, `approved`"),
            "{e}"
        );
        let first = Signed {
            role: "prepared",
            name: "A. Author",
            time_utc: "2026-12-15T05:30:00Z",
        };
        assert!(may_sign(&b, 0, &[], "A. Author").is_ok());
        let e = may_sign(&b, 0, &[first], "B. Other").unwrap_err();
        assert!(e.contains("already signed"), "{e}");
        let e = may_sign(&b, 1, &[first], " a.  author").unwrap_err();
        assert!(e.contains("one person does not sign two roles"), "{e}");
        let e = may_sign(&b, 1, &[first], "А. Author").unwrap_err();
        assert!(e.contains("can be taken for"), "{e}");
        assert!(may_sign(&b, 1, &[first], "B. Checker").is_ok());
        let e = may_sign(&b, 2, &[first], "C. Approver").unwrap_err();
        assert!(e.contains("signs after `checked`"), "{e}");
        let second = Signed {
            role: "checked",
            name: "B. Checker",
            time_utc: "2026-12-15T06:00:00Z",
        };
        let e = may_sign(&b, 2, &[first, second], "D. Delegate").unwrap_err();
        assert!(e.contains("the study names C. Approver"), "{e}");
        assert!(may_sign(&b, 2, &[first, second], "C. Approver").is_ok());
    }
}
