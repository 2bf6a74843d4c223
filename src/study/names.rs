//! Names and texts that cannot impersonate: the checks behind "one person signs one role"
//! (`signoff.roles[].name`, `wearwork sign --name`, `--comment`).
//!
//! * [`hidden_characters`]: characters that change how a text reads without being seen —
//!   every Unicode format character (general category Cf: the bidirectional overrides and
//!   isolates such as U+202E RIGHT-TO-LEFT OVERRIDE, the zero-width space, joiners and
//!   marks, the soft hyphen, tags) and the invisible fillers and variation selectors that
//!   are default-ignorable without being Cf. A name or comment that holds one is refused,
//!   with the character's code point, name and position ([`hidden_message`]).
//! * [`unsafe_message`]: the same for a name or a comment, which is one line: a control
//!   character (category Cc: a line break, a tab, ESC, BEL, …) is refused too, so that a
//!   record cannot hold a terminal's escape sequence; [`escaped`] shows such characters
//!   as `\u{1b}` wherever a record's text is printed.
//! * [`compare_names`]: whether two names are one person's ([`NameMatch::Same`]: equal
//!   after NFKC, removing the hidden characters, case folding and collapsing white space)
//!   or look like one person's ([`NameMatch::Confusable`]: their UTS #39 confusable
//!   skeletons agree after the same folding, e.g. `Bob Smith` and `Воb Smith` with a
//!   Cyrillic В and о, or `B0b Smith`); different otherwise. The skeletons are taken
//!   without combining marks (after NFD, the nonspacing and enclosing marks, categories
//!   Mn and Me, are removed), so `Bob Smi\u{307}th`, `Bob Smith\u{323}`, `Bob
//!   Sm\u{131}\u{307}th` (a dotless ı under a dot) and `Bob Smith\u{e47}` (a Thai mark on
//!   a Latin name) are taken for `Bob Smith`; so are `José` and `Jose`.
//!
//! The tables are the `unicode-properties` (general category), `unicode-normalization`
//! (NFKC) and `unicode-security` (confusable skeleton, script sets) crates'.

use unicode_normalization::UnicodeNormalization;
use unicode_properties::{GeneralCategory, UnicodeGeneralCategory};
use unicode_security::MixedScript;

/// Invisible characters that are not of category Cf but are default-ignorable (they
/// show as nothing), with their names: the Hangul fillers, the combining grapheme joiner,
/// the Mongolian free variation selectors and the variation selectors.
const INVISIBLE: &[(u32, u32, &str)] = &[
    (0x034F, 0x034F, "COMBINING GRAPHEME JOINER"),
    (0x115F, 0x115F, "HANGUL CHOSEONG FILLER"),
    (0x1160, 0x1160, "HANGUL JUNGSEONG FILLER"),
    (0x17B4, 0x17B5, "KHMER VOWEL INHERENT"),
    (0x180B, 0x180D, "MONGOLIAN FREE VARIATION SELECTOR"),
    (0x180F, 0x180F, "MONGOLIAN FREE VARIATION SELECTOR FOUR"),
    (0x3164, 0x3164, "HANGUL FILLER"),
    (0xFE00, 0xFE0F, "VARIATION SELECTOR"),
    (0xFFA0, 0xFFA0, "HALFWIDTH HANGUL FILLER"),
    (0xE0100, 0xE01EF, "VARIATION SELECTOR"),
];

/// The names of the format characters (Cf) a person may meet; the others are described
/// by their category.
const FORMAT_NAMES: &[(u32, &str)] = &[
    (0x00AD, "SOFT HYPHEN"),
    (0x061C, "ARABIC LETTER MARK"),
    (0x180E, "MONGOLIAN VOWEL SEPARATOR"),
    (0x200B, "ZERO WIDTH SPACE"),
    (0x200C, "ZERO WIDTH NON-JOINER"),
    (0x200D, "ZERO WIDTH JOINER"),
    (0x200E, "LEFT-TO-RIGHT MARK"),
    (0x200F, "RIGHT-TO-LEFT MARK"),
    (0x202A, "LEFT-TO-RIGHT EMBEDDING"),
    (0x202B, "RIGHT-TO-LEFT EMBEDDING"),
    (0x202C, "POP DIRECTIONAL FORMATTING"),
    (0x202D, "LEFT-TO-RIGHT OVERRIDE"),
    (0x202E, "RIGHT-TO-LEFT OVERRIDE"),
    (0x2060, "WORD JOINER"),
    (0x2061, "FUNCTION APPLICATION"),
    (0x2062, "INVISIBLE TIMES"),
    (0x2063, "INVISIBLE SEPARATOR"),
    (0x2064, "INVISIBLE PLUS"),
    (0x2066, "LEFT-TO-RIGHT ISOLATE"),
    (0x2067, "RIGHT-TO-LEFT ISOLATE"),
    (0x2068, "FIRST STRONG ISOLATE"),
    (0x2069, "POP DIRECTIONAL ISOLATE"),
    (0x206A, "INHIBIT SYMMETRIC SWAPPING"),
    (0x206B, "ACTIVATE SYMMETRIC SWAPPING"),
    (0x206C, "INHIBIT ARABIC FORM SHAPING"),
    (0x206D, "ACTIVATE ARABIC FORM SHAPING"),
    (0x206E, "NATIONAL DIGIT SHAPES"),
    (0x206F, "NOMINAL DIGIT SHAPES"),
    (0xFEFF, "ZERO WIDTH NO-BREAK SPACE"),
    (0xFFF9, "INTERLINEAR ANNOTATION ANCHOR"),
    (0xFFFA, "INTERLINEAR ANNOTATION SEPARATOR"),
    (0xFFFB, "INTERLINEAR ANNOTATION TERMINATOR"),
    (0xE0001, "LANGUAGE TAG"),
    (0xE007F, "CANCEL TAG"),
];

/// Whether `c` changes how a text reads without being seen: a format character (Cf) or
/// one of the [`INVISIBLE`] default-ignorable characters.
pub fn is_hidden(c: char) -> bool {
    c.general_category() == GeneralCategory::Format || invisible_name(c).is_some()
}

fn invisible_name(c: char) -> Option<&'static str> {
    let u = c as u32;
    INVISIBLE
        .iter()
        .find(|(a, b, _)| (*a..=*b).contains(&u))
        .map(|(_, _, n)| *n)
}

/// Whether `c` may not be in a one-line text of a record (a name, a comment): a control
/// character (Cc) or a hidden one ([`is_hidden`]).
pub fn is_unsafe(c: char) -> bool {
    c.is_control() || is_hidden(c)
}

/// The names of the control characters (Cc) a person may meet.
const CONTROL_NAMES: &[(u32, &str)] = &[
    (0x00, "NULL"),
    (0x07, "BELL"),
    (0x08, "BACKSPACE"),
    (0x09, "CHARACTER TABULATION"),
    (0x0A, "LINE FEED"),
    (0x0D, "CARRIAGE RETURN"),
    (0x1B, "ESCAPE"),
    (0x7F, "DELETE"),
    (0x85, "NEXT LINE"),
    (0x9B, "CONTROL SEQUENCE INTRODUCER"),
];

/// `s` with every control or hidden character ([`is_unsafe`]) shown as `\u{1b}` and a
/// backslash as `\\`: a record's text as `verify` and the messages print it, so that it
/// can neither drive a terminal (erase a line, hide text) nor look like another text.
pub fn escaped(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if c == '\\' {
            out.push_str("\\\\");
        } else if is_unsafe(c) {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        } else {
            out.push(c);
        }
    }
    out
}

/// Why the one-line text `s` (a name, a comment) is refused, if it holds a control
/// character or a hidden one ([`is_unsafe`]): `contains U+001B ESCAPE at character 10
/// (…)`; a hidden character first is said as [`hidden_message`] says it.
pub fn unsafe_message(s: &str) -> Option<String> {
    let found: Vec<(usize, char)> = s
        .chars()
        .enumerate()
        .filter(|(_, c)| is_unsafe(*c))
        .map(|(i, c)| (i + 1, c))
        .collect();
    let (at, c) = *found.first()?;
    if !c.is_control() {
        return hidden_message(s);
    }
    let more = match found.len() - 1 {
        0 => String::new(),
        1 => " (and 1 more such character)".to_string(),
        n => format!(" (and {n} more such characters)"),
    };
    Some(format!(
        "contains {} at character {at}{more}: a control character (a line break, a tab, a terminal's escape sequence) is refused in a name or a comment, which is one line of plain text",
        describe(c)
    ))
}

/// `U+202E RIGHT-TO-LEFT OVERRIDE`: the code point and the character's name (or its kind
/// when the name is not in the tables above).
pub fn describe(c: char) -> String {
    let u = c as u32;
    let name = FORMAT_NAMES
        .iter()
        .chain(CONTROL_NAMES)
        .find(|(x, _)| *x == u)
        .map(|(_, n)| n.to_string())
        .or_else(|| invisible_name(c).map(str::to_string))
        .or_else(|| {
            // the tag characters spell ASCII: TAG LATIN SMALL LETTER A is U+E0061
            (0xE0020..0xE007F)
                .contains(&u)
                .then(|| format!("TAG for `{}`", char::from((u - 0xE0000) as u8)))
        })
        .unwrap_or_else(|| {
            if c.is_control() {
                "(a control character, Unicode category Cc)".to_string()
            } else if c.general_category() == GeneralCategory::Format {
                "(a format character, Unicode category Cf)".to_string()
            } else {
                "(an invisible character)".to_string()
            }
        });
    format!("U+{u:04X} {name}")
}

/// The hidden characters of `s` ([`is_hidden`]) with their positions (1-based, in
/// characters).
pub fn hidden_characters(s: &str) -> Vec<(usize, char)> {
    s.chars()
        .enumerate()
        .filter(|(_, c)| is_hidden(*c))
        .map(|(i, c)| (i + 1, c))
        .collect()
}

/// Why `s` is refused, if it holds hidden characters: `contains U+202E RIGHT-TO-LEFT
/// OVERRIDE at character 1 (and 1 more hidden character): …`.
pub fn hidden_message(s: &str) -> Option<String> {
    let found = hidden_characters(s);
    let (at, c) = *found.first()?;
    let more = match found.len() - 1 {
        0 => String::new(),
        1 => " (and 1 more hidden character)".to_string(),
        n => format!(" (and {n} more hidden characters)"),
    };
    Some(format!(
        "contains {} at character {at}{more}: an invisible or direction-changing character (Unicode format characters such as bidirectional overrides and zero-width characters are refused: they make a text read as another)",
        describe(c)
    ))
}

/// How two names compare ([`compare_names`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NameMatch {
    /// The same name: equal after [`fold`].
    Same,
    /// Different texts that look alike: their confusable skeletons agree.
    Confusable,
    /// Different names.
    Different,
}

/// NFKC, hidden and control characters removed, white space collapsed to single spaces
/// and trimmed.
fn base(s: &str) -> String {
    let n: String = s
        .nfkc()
        .filter(|c| !is_unsafe(*c) || c.is_whitespace())
        .collect();
    n.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A name as compared: [`base`] in lower case (`J. Smith` and ` j.  SMITH ` fold alike).
pub fn fold(s: &str) -> String {
    base(s).to_lowercase()
}

/// `s` after NFD without its nonspacing and enclosing marks (categories Mn and Me: the
/// accents, dots and rings a combining character puts on the letter before it).
fn unmarked(s: &str) -> String {
    s.nfd()
        .filter(|c| {
            !matches!(
                c.general_category(),
                GeneralCategory::NonspacingMark | GeneralCategory::EnclosingMark
            )
        })
        .collect()
}

/// The UTS #39 confusable skeletons of a name without its combining marks
/// ([`unmarked`], before the skeleton and after), lower-cased: of the name as written
/// (the skeleton maps `I` and `1` to `l`, `0` to `O`, Cyrillic `В` to `B`, a dotless `ı`
/// to `i`) and of its lower case.
fn skeletons(s: &str) -> [String; 2] {
    let sk = |t: &str| {
        fold(&unmarked(
            &unicode_security::skeleton(&unmarked(t)).collect::<String>(),
        ))
    };
    [sk(&base(s)), sk(&fold(s))]
}

/// Whether `a` and `b` are one person's name, look like one, or differ.
pub fn compare_names(a: &str, b: &str) -> NameMatch {
    if fold(a) == fold(b) {
        return NameMatch::Same;
    }
    let (sa, sb) = (skeletons(a), skeletons(b));
    if sa.iter().any(|x| sb.contains(x)) {
        NameMatch::Confusable
    } else {
        NameMatch::Different
    }
}

/// Whether two names are one person's or could be taken for one person's (a person
/// does not sign two roles under two spellings of a name).
pub fn same_or_confusable(a: &str, b: &str) -> bool {
    compare_names(a, b) != NameMatch::Different
}

/// How `name` differs from the name it can be taken for, for a message: the first
/// character of `name` that is not the one of `other` (case aside), and whether `name`
/// mixes scripts (`character 1 of `Воb Smith` is U+0412, not `B`; … mixes scripts`).
pub fn confusion_detail(name: &str, other: &str) -> String {
    let (a, b): (Vec<char>, Vec<char>) =
        (base(name).chars().collect(), base(other).chars().collect());
    let differs = |i: usize| {
        let x = a[i].to_lowercase().collect::<String>();
        let y = b.get(i).map(|c| c.to_lowercase().collect::<String>());
        Some(x) != y
    };
    let mut out = match (0..a.len()).find(|&i| differs(i)) {
        Some(i) => {
            let c = a[i];
            let shown = if c.is_ascii() {
                format!("`{c}`")
            } else {
                format!("U+{:04X}", c as u32)
            };
            let want = b
                .get(i)
                .map(|c| format!("`{c}`"))
                .unwrap_or_else(|| "nothing".into());
            format!("character {} of `{name}` is {shown}, not {want}", i + 1)
        }
        None => format!("`{other}` goes on after `{name}`"),
    };
    if !name.is_single_script() {
        out.push_str(&format!(
            "; `{name}` mixes scripts ({})",
            name.resolve_script_set()
        ));
    }
    out
}

/// A folder-safe name: letters, digits, `-`, `_`, `.`, not starting with `.`.
pub fn valid_name(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 100
        && !s.starts_with('.')
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_' || b == b'.')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_and_invisible_characters_are_found_with_their_names() {
        let rlo = "\u{202e}htimS boB";
        assert_eq!(hidden_characters(rlo), [(1, '\u{202e}')]);
        let m = hidden_message(rlo).unwrap();
        assert!(
            m.starts_with("contains U+202E RIGHT-TO-LEFT OVERRIDE at character 1:"),
            "{m}"
        );
        let zw = "Bob\u{200b} Smith\u{200d}";
        let m = hidden_message(zw).unwrap();
        assert!(
            m.starts_with(
                "contains U+200B ZERO WIDTH SPACE at character 4 (and 1 more hidden character)"
            ),
            "{m}"
        );
        assert_eq!(describe('\u{3164}'), "U+3164 HANGUL FILLER");
        assert_eq!(describe('\u{fe0f}'), "U+FE0F VARIATION SELECTOR");
        assert_eq!(describe('\u{e0041}'), "U+E0041 TAG for `A`");
        assert_eq!(
            describe('\u{110bd}'),
            "U+110BD (a format character, Unicode category Cf)"
        );
        for ok in ["Bob Smith", "José Müller-Ørsted", "王小明", "Zoë O'Brien"] {
            assert!(hidden_message(ok).is_none(), "{ok}");
        }
    }

    #[test]
    fn names_are_the_same_confusable_or_different() {
        assert_eq!(compare_names("J. Smith", " j.  SMITH "), NameMatch::Same);
        assert_eq!(
            compare_names("Bob Smith", "Bob\u{200b} Smith"),
            NameMatch::Same
        );
        // NFKC: a fullwidth name is the same name
        assert_eq!(
            compare_names("Bob Smith", "Ｂｏｂ Ｓｍｉｔｈ"),
            NameMatch::Same
        );
        // Cyrillic В and о, a digit zero, a capital I for an l
        for look_alike in ["Воb Smith", "B0b Smith", "BoЬ Smith"] {
            assert_eq!(
                compare_names("Bob Smith", look_alike),
                NameMatch::Confusable,
                "{look_alike}"
            );
            assert!(same_or_confusable(look_alike, "bob smith"));
        }
        assert_eq!(compare_names("J. Smith", "J. Smyth"), NameMatch::Different);
        assert_eq!(
            compare_names("A. Preparer", "B. Checker"),
            NameMatch::Different
        );
        assert_eq!(
            compare_names("Bill Smith", "BiII Smith"),
            NameMatch::Confusable
        );
        let d = confusion_detail("Воb Smith", "Bob Smith");
        assert!(
            d.starts_with("character 1 of `Воb Smith` is U+0412, not `B`"),
            "{d}"
        );
        assert!(d.contains("mixes scripts"), "{d}");
    }

    /// Findings 4 and 5 of the review of issue 28: control characters are refused in a
    /// name and a comment and escaped when printed; names that differ only by combining
    /// marks (or a dotless ı under a dot) are taken for one another.
    #[test]
    fn control_characters_and_combining_marks() {
        let m = unsafe_message("Bob Smith\x1b[2K\rVERIFIED").unwrap();
        assert!(
            m.starts_with("contains U+001B ESCAPE at character 10 (and 1 more such character)"),
            "{m}"
        );
        assert!(unsafe_message("fine, checked").is_none());
        assert!(
            unsafe_message("a\u{202e}b")
                .unwrap()
                .starts_with("contains U+202E RIGHT-TO-LEFT OVERRIDE")
        );
        assert_eq!(
            escaped("Bob\x1b[8m\u{202e}x\\y\n"),
            "Bob\\u{1b}[8m\\u{202e}x\\\\y\\u{a}"
        );
        for look_alike in [
            "Bob Sm\u{131}\u{307}th",
            "Bob Smi\u{307}th",
            "Bob Smith\u{323}",
            "Bob Smith\u{e47}",
            "Bob Sm\u{131}th",
        ] {
            assert_eq!(
                compare_names("Bob Smith", look_alike),
                NameMatch::Confusable,
                "{look_alike:?}"
            );
        }
        assert_eq!(
            compare_names("José Müller", "Jose Muller"),
            NameMatch::Confusable
        );
        assert_eq!(compare_names("José Müller", "José Müller"), NameMatch::Same);
        assert_eq!(
            compare_names("Bob Smith", "Rob Smith"),
            NameMatch::Different
        );
    }
}
