//! The parsers' messages in wearwork's words: an alias refused, a control character, the
//! position and context serde_yaml writes into its messages, numbers as a person writes
//! them, serde's type errors with what was expected from the schema's shape.

use super::scan::{AliasBomb, AliasLimit, MAX_ALIASES, MAX_EXPANDED_BYTES};
use crate::study::error::Loc;
use crate::study::error::{Diagnostic, number};
use crate::study::shape;

/// The diagnostic of an alias refused by [`super::scan`].
pub(super) fn alias_diagnostic(b: &AliasBomb, text_len: usize) -> Diagnostic {
    let mib = |n: u64| format!("{:.1} MiB", n as f64 / (1u64 << 20) as f64);
    let name = if b.name.is_empty() {
        "an alias".to_string()
    } else {
        format!("alias `*{}`", b.name)
    };
    let expected = format!(
        "aliases that expand the study to at most {} (its text with every alias written out), at most {MAX_ALIASES} alias uses, none inside the node it names",
        mib(MAX_EXPANDED_BYTES)
    );
    let message = match &b.limit {
        AliasLimit::Count => format!(
            "{name} is alias use number {}: more than the {MAX_ALIASES} alias uses a study may have",
            MAX_ALIASES + 1
        ),
        AliasLimit::Size(n) => format!(
            "{name} expands the study to {} or more (from a file of {:.1} KiB), beyond the limit of {}",
            mib(*n),
            text_len as f64 / 1024.0,
            mib(MAX_EXPANDED_BYTES)
        ),
        AliasLimit::Recursive => {
            format!("{name} is inside the node it names: the structure would never end")
        }
    };
    Diagnostic::new(&b.path, &message)
        .expected(&expected)
        .at(b.at)
}

/// The first character YAML does not allow in a file (YAML 1.2 `c-printable`): C0 controls
/// other than tab, line feed and carriage return, DEL, C1 controls other than NEL, U+FFFE
/// and U+FFFF. NUL is refused before, as a sign of a binary file. Returns its position.
pub(super) fn forbidden_char(text: &str) -> Option<(char, Loc)> {
    let mut line = 1;
    let mut col = 1;
    for c in text.chars() {
        let bad = match c {
            '\t' | '\n' | '\r' | '\u{85}' => false,
            '\u{0}'..='\u{1f}' | '\u{7f}'..='\u{9f}' | '\u{fffe}' | '\u{ffff}' => true,
            _ => false,
        };
        if bad {
            return Some((c, Loc { line, col }));
        }
        if c == '\n' {
            line += 1;
            col = 1;
        } else {
            col += 1;
        }
    }
    None
}

/// serde_yaml's message, split into what was found, where, and the construct it was in:
/// "did not find expected ',' or '}' at line 9 column 11, while parsing a flow mapping at
/// line 8 column 11" → ("did not find expected ',' or '}'", 9:11, Some("while parsing a
/// flow mapping that starts at line 8, column 11")).
pub(super) fn split_message(message: &str) -> (String, Option<Loc>, Option<String>) {
    let Some(i) = message.find(" at line ") else {
        return (message.to_string(), None, None);
    };
    let head = message[..i].to_string();
    let rest = &message[i + " at line ".len()..];
    let numbers = |s: &str| -> Option<Loc> {
        let (l, c) = s.split_once(" column ")?;
        let c: String = c.chars().take_while(|c| c.is_ascii_digit()).collect();
        Some(Loc {
            line: l.trim().parse().ok()?,
            col: c.parse().ok()?,
        })
    };
    let at = numbers(rest);
    let context = rest.split_once(", while ").map(|(_, ctx)| {
        match ctx
            .split_once(" at line ")
            .and_then(|(what, w)| Some((what, numbers(w)?)))
        {
            Some((what, l)) => format!(
                "while {what} that starts at line {}, column {}",
                l.line, l.col
            ),
            None => format!("while {ctx}"),
        }
    });
    (head, at, context)
}

/// "found a tab …" and "while scanning a plain scalar that starts at …" as one message,
/// the numbers serde quotes in it written by [`number`] (`1e308`, not 309 digits).
pub(super) fn with_context(message: String, context: Option<String>) -> String {
    let message = numbers_in_words(&message);
    match context {
        Some(c) => format!("{message}, {c}"),
        None => message,
    }
}

/// serde's "floating point `1000000000000.0`" as "floating point `1e12`".
fn numbers_in_words(message: &str) -> String {
    const HEAD: &str = "floating point `";
    let Some(i) = message.find(HEAD) else {
        return message.to_string();
    };
    let start = i + HEAD.len();
    let Some(len) = message[start..].find('`') else {
        return message.to_string();
    };
    match message[start..start + len].parse::<f64>() {
        Ok(x) => format!(
            "{}{}{}",
            &message[..start],
            number(x),
            &message[start + len..]
        ),
        Err(_) => message.to_string(),
    }
}

/// serde's type errors with what was expected in words, from the schema's shape: "invalid
/// type: sequence, expected struct Tabulated" becomes ("invalid type: sequence", "a mapping
/// with the keys `modes` (required)"); an enum's variant written alone where it needs its
/// settings, or two variants where one is chosen, are said so. Any other message is kept.
pub(super) fn in_words(
    message: &str,
    path: &str,
    shape: &shape::Shape,
    text: &str,
    loc: Option<Loc>,
) -> (String, Option<String>) {
    let keep = || (message.to_string(), None);
    let Some(expected) = shape.describe(path) else {
        return keep();
    };
    if let Some(kind) = message
        .strip_prefix("invalid type: unit variant, expected ")
        .and_then(|k| k.strip_suffix(" variant"))
    {
        let word = loc.and_then(|l| word_at(text, l));
        let what = match word {
            Some(w) => format!("`{w}` is written alone"),
            None => "a variant is written alone".to_string(),
        };
        let needs = match kind {
            "newtype" | "struct" | "tuple" => "its settings",
            _ => "what it needs",
        };
        return (format!("{what}, without {needs}"), Some(expected));
    }
    if message.starts_with("invalid value: map, expected map with a single key") {
        return (
            "a mapping with several keys where one variant is chosen".to_string(),
            Some(format!("{expected}: exactly one of them")),
        );
    }
    if (message.starts_with("invalid type: ") || message.starts_with("invalid value: "))
        && let Some((head, _)) = message.rsplit_once(", expected ")
    {
        // serde's names of what was found, in the words the rest of the messages use
        let head = match head.split_once(": ") {
            Some((what, "sequence")) => format!("{what}: a list (sequence)"),
            Some((what, "map")) => format!("{what}: a mapping"),
            _ => head.to_string(),
        };
        return (head, Some(expected));
    }
    keep()
}

/// The word (letters, digits, `_`) that starts at `at` in `text`.
fn word_at(text: &str, at: Loc) -> Option<String> {
    let line = text.lines().nth(at.line.checked_sub(1)?)?;
    let word: String = line
        .chars()
        .skip(at.col.checked_sub(1)?)
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    (!word.is_empty()).then_some(word)
}
