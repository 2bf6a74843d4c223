//! Names and texts that cannot impersonate: the checks behind "one person signs one role"
//! (`signoff.roles[].name`, `wearwork sign --name`, `--comment`).
//!
//! * [`hidden_characters`]: characters that change how a text reads without being seen —
//!   every Unicode format character (general category Cf: the bidirectional overrides and
//!   isolates such as U+202E RIGHT-TO-LEFT OVERRIDE, the zero-width space, joiners and
//!   marks, the soft hyphen, tags) and the invisible fillers and variation selectors that
//!   are default-ignorable without being Cf. A name or comment that holds one is refused,
//!   with the character's code point, name and position ([`hidden_message`]).
//! * [`compare_names`]: whether two names are one person's ([`NameMatch::Same`]: equal
//!   after NFKC, removing the hidden characters, case folding and collapsing white space)
//!   or look like one person's ([`NameMatch::Confusable`]: their UTS #39 confusable
//!   skeletons agree after the same folding, e.g. `Bob Smith` and `Воb Smith` with a
//!   Cyrillic В and о, or `B0b Smith`); different otherwise.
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

/// `U+202E RIGHT-TO-LEFT OVERRIDE`: the code point and the character's name (or its kind
/// when the name is not in the tables above).
pub fn describe(c: char) -> String {
    let u = c as u32;
    let name = FORMAT_NAMES
        .iter()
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
            if c.general_category() == GeneralCategory::Format {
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

/// NFKC, hidden characters removed, white space collapsed to single spaces and trimmed.
fn base(s: &str) -> String {
    let n: String = s.nfkc().filter(|c| !is_hidden(*c)).collect();
    n.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A name as compared: [`base`] in lower case (`J. Smith` and ` j.  SMITH ` fold alike).
pub fn fold(s: &str) -> String {
    base(s).to_lowercase()
}

/// The UTS #39 confusable skeletons of a name, lower-cased: of the name as written (the
/// skeleton maps `I` and `1` to `l`, `0` to `O`, Cyrillic `В` to `B`) and of its lower
/// case.
fn skeletons(s: &str) -> [String; 2] {
    let sk = |t: &str| fold(&unicode_security::skeleton(t).collect::<String>());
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
}
