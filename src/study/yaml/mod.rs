//! All YAML parsing lives here (serde_yaml is archived upstream; a swap stays one
//! module).
//!
//! Two passes over the same text:
//! 1. serde_yaml + serde_path_to_error deserialise the typed study, giving the key path,
//!    line and column of any type error;
//! 2. yaml-rust2's event parser (`scan`) builds a [`Locations`] index (key path → line,
//!    column) so that errors found later, by physical validation, can point at the file
//!    too; its other findings are refused before the typed pass. `words`: the parsers'
//!    messages in the words of wearwork's.

mod scan;
mod words;

pub use super::error::Loc;
pub use scan::{Locations, MAX_ALIASES, MAX_DEPTH, MAX_EXPANDED_BYTES};

use super::error::Diagnostic;
use super::schema::Scalar;
use scan::{Scan, join_key, scan};
use serde::de::DeserializeOwned;
use words::{alias_diagnostic, forbidden_char, in_words, split_message, with_context};

/// Parse `text` into `T`. `Err` carries one diagnostic with path, line and column.
pub fn parse<T: DeserializeOwned + 'static>(text: &str) -> Result<(T, Locations), Diagnostic> {
    let sc = scan(text);
    refuse(text, &sc)?;
    if let Some(d) = syntax_error(text, &sc) {
        return Err(d);
    }
    // Externally tagged enums are written as one-key mappings (`basis: {tabulated: ...}`),
    // which serde_yaml 0.9 reads through its singleton-map adapter; the path tracker sits
    // underneath it so that every key on the way is recorded.
    let mut track = serde_path_to_error::Track::new();
    let de = serde_yaml::Deserializer::from_str(text);
    let pd = serde_path_to_error::Deserializer::new(de, &mut track);
    match serde_yaml::with::singleton_map_recursive::deserialize::<T, _>(pd) {
        Ok(v) => Ok((v, sc.locations)),
        Err(inner) => Err(type_error::<T>(text, &sc, track.path().to_string(), &inner)),
    }
}

/// What is refused before the text is typed: a control character, nesting too deep, an
/// alias that expands too far, an empty file, a repeated key, a second document.
fn refuse(text: &str, sc: &Scan) -> Result<(), Diagnostic> {
    let expected = "a YAML mapping with keys name, rig, support, friction, drive, time, cases";
    if let Some((c, at)) = forbidden_char(text) {
        let path = sc.locations.path_on_line(at.line).unwrap_or_default();
        return Err(Diagnostic::new(
            &path,
            &format!(
                "control character U+{:04X} is not allowed in a YAML file",
                c as u32
            ),
        )
        .expected("printable text (tabs, line feeds and carriage returns are allowed)")
        .at(at));
    }
    if let Some((at, path)) = &sc.too_deep {
        // the path ends in a run of "[0]" for nested lists: name where it starts
        let path = path.split("[0][0]").next().unwrap_or(path);
        return Err(
            Diagnostic::new(path, "mappings and lists nested too deeply")
                .expected(&format!(
                    "a study's few levels of sections (at most {MAX_DEPTH} are read)"
                ))
                .at(*at),
        );
    }
    if let Some(b) = &sc.alias_bomb {
        // before anything is deserialised: serde_yaml copies an alias's node at each use
        return Err(alias_diagnostic(b, text.len()));
    }
    if sc.syntax.is_none() && !sc.has_content {
        return Err(Diagnostic::new(
            "",
            "the study file is empty (nothing but blanks or comments)",
        )
        .expected(expected));
    }
    if sc.syntax.is_none()
        && let Some((path, at)) = sc.duplicates.first()
    {
        let key = path.rsplit('.').next().unwrap_or(path);
        let first = sc.locations.find_key(path);
        let mut d = Diagnostic::new(
            path,
            &format!(
                "duplicate key `{key}`{}",
                first
                    .map(|l| format!(" (first given on line {})", l.line))
                    .unwrap_or_default()
            ),
        )
        .expected("each key once per mapping");
        d = d.at(*at);
        return Err(d);
    }
    if sc.syntax.is_none()
        && let Some(at) = sc.second_document
    {
        return Err(Diagnostic::new("", "a second YAML document starts here")
            .expected(
                "one study per file (remove the `---` line and what follows, or split the file)",
            )
            .at(at));
    }
    Ok(())
}

/// The syntax error of a text that is not YAML. A typed parse would stop at the first
/// value of the wrong type before the syntax error (a flow mapping left open reads the
/// next lines as its values), so the text is parsed without a schema first, and its syntax
/// error reported.
fn syntax_error(text: &str, sc: &Scan) -> Option<Diagnostic> {
    let (scan_at, section) = sc.syntax.as_ref()?;
    let e = serde_yaml::from_str::<serde_yaml::Value>(text).err()?;
    let (message, at, context) = split_message(&e.to_string());
    let at = e
        .location()
        .map(|l| Loc {
            line: l.line(),
            col: l.column(),
        })
        .or(at)
        .unwrap_or(*scan_at);
    let path = sc
        .locations
        .path_on_line(at.line)
        .or_else(|| sc.locations.last_key_before(at))
        .unwrap_or_else(|| section.clone());
    Some(Diagnostic::new(&path, &with_context(message, context)).at(at))
}

/// The diagnostic of a type error of the typed parse: the key path serde tracked (a
/// missing or unknown key named as written, at its own key), in words.
fn type_error<T: DeserializeOwned + 'static>(
    text: &str,
    sc: &Scan,
    tracked: String,
    inner: &serde_yaml::Error,
) -> Diagnostic {
    let mut path = tracked;
    if path == "." {
        path.clear();
    }
    // serde_yaml appends " at line L column C" and prefixes "path: ", both printed
    // separately here.
    let (mut message, _, context) = split_message(&inner.to_string());
    if let Some((head, rest)) = message.split_once(": ")
        && !head.contains(' ')
        && path.starts_with(head)
    {
        message = rest.to_string();
    }
    let loc = inner.location().map(|l| Loc {
        line: l.line(),
        col: l.column(),
    });
    let (path, loc) = where_in_file(sc, path, &message, loc);
    let loc = loc.or_else(|| sc.locations.find(&path));
    let (message, expected) = in_words(&message, &path, super::shape::of::<T>(), text, loc);
    let mut d = Diagnostic::new(&path, &with_context(message, context));
    if let Some(e) = expected {
        d = d.expected(&e);
    }
    if let Some(l) = loc {
        d = d.at(l);
    }
    d
}

/// Where a type error is: the path and position serde gave, corrected from the location
/// index (a text libyaml took that is not YAML, a missing key, an unknown key).
fn where_in_file(
    sc: &Scan,
    mut path: String,
    message: &str,
    mut loc: Option<Loc>,
) -> (String, Option<Loc>) {
    let missing = message
        .strip_prefix("missing field `")
        .and_then(|r| r.split('`').next())
        .map(str::to_string);
    if let Some((l, section)) = sc.syntax.clone() {
        // not YAML (but libyaml took it): the tracked path means nothing; name the
        // key on that line, or else the section the error is in
        let l = loc.unwrap_or(l);
        path = sc.locations.path_on_line(l.line).unwrap_or(section);
        loc = Some(l);
    } else if let Some(field) = missing {
        // point at the section's own key (the top level: its first key), and name
        // the key that is missing
        loc = if path.is_empty() {
            sc.locations.first_key()
        } else {
            sc.locations.find_key(&path)
        }
        .or(loc);
        path = join_key(&path, &field);
    } else if let Some(field) = message
        .strip_prefix("unknown field `")
        .and_then(|r| r.split('`').next())
        .and_then(|f| {
            // the key under the tracked section, or the tracked path itself when
            // serde_path_to_error stepped into the key already
            let under = join_key(&path, f);
            let stepped = (path == f || path.ends_with(&format!(".{f}"))).then(|| path.clone());
            [Some(under), stepped]
                .into_iter()
                .flatten()
                .find(|p| sc.locations.has_key(p))
        })
    {
        // an unknown key: named as written, its key's own position (not a value
        // inside it, e.g. `a[0]` for `a: [1, 2]`)
        loc = sc.locations.find_key(&field).or(loc);
        path = field;
    } else if message.starts_with("unknown field")
        && let Some(l) = loc
        && let Some(p) = sc.locations.path_on_line(l.line)
        && (path.is_empty()
            || p.starts_with(&format!("{path}."))
            || p.starts_with(&format!("{path}[")))
    {
        // e.g. an unknown key: name the key itself
        path = p;
    }
    (path, loc)
}

/// The first rig section a study of the rig leaves out, as the diagnostic serde gives a
/// missing field (the section's name, at the file's first key); None when it has them all.
pub(crate) fn missing_rig_section(locations: &Locations) -> Option<Diagnostic> {
    // `supports:` stands for `support:` (validation refuses both)
    let key = super::schema::RIG_SECTIONS
        .iter()
        .find(|k| !(locations.has_key(k) || (**k == "support" && locations.has_key("supports"))))?;
    let d = Diagnostic::new(key, &format!("missing field `{key}`"));
    Some(match locations.first_key() {
        Some(l) => d.at(l),
        None => d,
    })
}

/// Parse one scalar given on the command line (`--set NAME=VALUE`), with YAML's rules
/// for numbers, booleans and text.
pub fn parse_scalar(text: &str) -> Result<Scalar, String> {
    serde_yaml::from_str::<Scalar>(text).map_err(|e| format!("`{text}` is not a scalar value: {e}"))
}

/// The YAML text of `value` (a study or part of one): enums as single-key mappings, as
/// [`parse`] reads them, and the top-level keys in `drop_keys` left out.
pub fn to_text<T: serde::Serialize>(value: &T, drop_keys: &[&str]) -> Result<String, String> {
    let v =
        serde_yaml::with::singleton_map_recursive::serialize(value, serde_yaml::value::Serializer)
            .map_err(|e| e.to_string())?;
    let v = match v {
        serde_yaml::Value::Mapping(mut m) => {
            for k in drop_keys {
                m.remove(*k);
            }
            serde_yaml::Value::Mapping(m)
        }
        other => other,
    };
    serde_yaml::to_string(&v).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::scan::{AliasLimit, NODE_BYTES};
    use super::*;

    #[test]
    fn index_paths_and_positions() {
        let text = "a: 1\nb:\n  c: [10, 20]\n  d:\n    - e: x\n      f: {g: 2}\n";
        let l = scan(text).locations;
        assert_eq!(l.find("a"), Some(Loc { line: 1, col: 4 }));
        assert_eq!(l.find("b.c[1]"), Some(Loc { line: 3, col: 11 }));
        assert_eq!(l.find("b.d[0].f.g"), Some(Loc { line: 6, col: 14 }));
        // nearest ancestor
        assert_eq!(l.find("b.d[0].zzz"), l.find("b.d[0]"));
    }

    #[test]
    fn syntax_messages_keep_their_context() {
        let (m, at, ctx) = split_message(
            "did not find expected ',' or '}' at line 9 column 11, while parsing a flow mapping at line 8 column 11",
        );
        assert_eq!(m, "did not find expected ',' or '}'");
        assert_eq!(at, Some(Loc { line: 9, col: 11 }));
        assert_eq!(
            ctx.as_deref(),
            Some("while parsing a flow mapping that starts at line 8, column 11")
        );
        let (m, at, ctx) = split_message("recursion limit exceeded");
        assert_eq!(
            (m.as_str(), at, ctx),
            ("recursion limit exceeded", None, None)
        );
    }

    #[test]
    fn control_characters_are_located() {
        assert_eq!(forbidden_char("a: 1\n\tb: 2\r\n"), None);
        assert_eq!(
            forbidden_char("a: 1\nbé: \u{7}"),
            Some(('\u{7}', Loc { line: 2, col: 5 }))
        );
        assert_eq!(forbidden_char("\u{9b}").map(|c| c.0), Some('\u{9b}'));
        // NEL and the byte-order mark are YAML
        assert_eq!(forbidden_char("\u{feff}a: 1\u{85}"), None);
    }

    #[test]
    fn nesting_is_bounded() {
        let deep = |n: usize| format!("a: {}{}\n", "[".repeat(n), "]".repeat(n));
        assert!(scan(&deep(MAX_DEPTH - 1)).too_deep.is_none());
        let (at, path) = scan(&deep(MAX_DEPTH)).too_deep.expect("too deep");
        assert_eq!(at.line, 1);
        assert!(path.starts_with("a[0]"), "{path}");
        // beyond yaml-rust2's own flow limit (255)
        assert!(scan(&deep(100_000)).too_deep.is_some());
        let d = parse::<serde_json::Value>(&deep(100_000)).unwrap_err();
        assert_eq!(d.path, "a");
        assert!(d.message.contains("nested too deeply"), "{d}");
    }

    /// Alias uses are counted and expanded before anything is deserialised: a nested bomb
    /// and one large text used many times are refused at the alias that crosses the
    /// limit, too many uses of a small node at the one past the count, an alias inside
    /// the node it names always; a few aliases pass.
    #[test]
    fn alias_expansion_is_bounded() {
        // a few aliases: fine, and their size is counted once per use
        let ok = "a: &x [1, 2, 3]\nb: *x\nc: *x\n";
        let sc = scan(ok);
        assert!(sc.alias_bomb.is_none());
        let v = parse::<serde_json::Value>(ok).unwrap().0;
        assert_eq!(v["c"], serde_json::json!([1, 2, 3]));
        // one 100 kB text used 3000 times: 300 MB expanded
        let big = "x".repeat(100_000);
        let mut text = format!("t: &big {big}\nl:\n");
        for _ in 0..3000 {
            text.push_str("  - *big\n");
        }
        let b = scan(&text).alias_bomb.expect("refused");
        // the use whose expansion passes 16 MiB: (k + 1) copies of 100 008 bytes
        let per = 100_000 + NODE_BYTES;
        let k = (MAX_EXPANDED_BYTES / per) as usize; // uses before it fit
        assert_eq!(
            b.at,
            Loc {
                line: 3 + k - 1,
                col: 5
            },
            "{b:?}"
        );
        assert_eq!(b.name, "big");
        assert_eq!(b.path, format!("l[{}]", k - 1));
        assert!(matches!(b.limit, AliasLimit::Size(n) if n > MAX_EXPANDED_BYTES));
        let d = parse::<serde_json::Value>(&text).unwrap_err();
        assert!(
            d.message
                .contains("alias `*big` expands the study to 16.0 MiB or more")
                && d.expected
                    .as_deref()
                    .unwrap_or("")
                    .contains("at most 16.0 MiB"),
            "{d}"
        );
        // many uses of a tiny node: the count
        let mut text = String::from("t: &s 1\nl: [");
        for _ in 0..=MAX_ALIASES {
            text.push_str("*s, ");
        }
        text.push_str("]\n");
        let b = scan(&text).alias_bomb.expect("refused");
        assert_eq!(b.limit, AliasLimit::Count);
        assert_eq!(b.path, format!("l[{MAX_ALIASES}]"));
        // an alias inside the node it names
        let b = scan("a: &r [1, *r]\n").alias_bomb.expect("refused");
        assert_eq!((b.limit, b.path.as_str()), (AliasLimit::Recursive, "a[1]"));
        // a nested bomb of empty lists is bounded by the node count too
        let mut text = String::from("a0: &a0 [[], [], [], [], [], [], [], [], [], []]\n");
        for i in 1..12 {
            let prev = format!("*a{}", i - 1);
            text.push_str(&format!("a{i}: &a{i} [{}]\n", vec![prev; 10].join(", ")));
        }
        assert!(matches!(
            scan(&text).alias_bomb.map(|b| b.limit),
            Some(AliasLimit::Size(_))
        ));
    }

    #[test]
    fn a_second_document_is_refused_where_it_starts() {
        let d = parse::<serde_json::Value>("a: 1\n---\nb: 2\n").unwrap_err();
        assert_eq!(d.loc, Some(Loc { line: 2, col: 1 }));
        assert!(d.message.contains("second YAML document"), "{d}");
    }

    #[test]
    fn a_missing_key_is_named_with_its_section() {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct Inner {
            x: f64,
            y: f64,
        }
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct Outer {
            a: f64,
            inner: Inner,
        }
        let d = parse::<Outer>("# comment\na: 1\ninner:\n  x: 2\n").unwrap_err();
        assert_eq!(d.path, "inner.y");
        assert_eq!(d.loc, Some(Loc { line: 3, col: 1 }));
        let d = parse::<Outer>("# comment\n\n  a: 1\n").unwrap_err();
        assert_eq!(d.path, "inner");
        assert_eq!(d.loc, Some(Loc { line: 3, col: 3 }));
    }

    #[test]
    fn scalars() {
        assert_eq!(parse_scalar("1e-3").unwrap(), Scalar::Number(1e-3));
        assert_eq!(parse_scalar("5").unwrap(), Scalar::Number(5.0));
        assert_eq!(
            parse_scalar("regularized").unwrap(),
            Scalar::Text("regularized".into())
        );
        assert_eq!(parse_scalar("true").unwrap(), Scalar::Bool(true));
    }
}
