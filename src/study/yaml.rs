//! All YAML parsing lives here (serde_yaml is archived upstream; a swap stays one file).
//!
//! Two passes over the same text:
//! 1. serde_yaml + serde_path_to_error deserialise the typed study, giving the key path,
//!    line and column of any type error;
//! 2. yaml-rust2's event parser builds a [`Locations`] index (key path → line, column)
//!    so that errors found later, by physical validation, can point at the file too.

use super::error::Diagnostic;
use super::schema::Scalar;
use serde::de::DeserializeOwned;
use std::collections::HashMap;
use yaml_rust2::parser::{Event, Parser};

/// A position in the study text (1-based line and column).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Loc {
    /// Line, 1-based.
    pub line: usize,
    /// Column, 1-based.
    pub col: usize,
}

/// Key path → position of the value (and of its key, for mapping entries).
/// Paths are written as serde_path_to_error writes them: `cases[0].random.mu.uniform.min`.
#[derive(Debug, Clone, Default)]
pub struct Locations {
    values: HashMap<String, Loc>,
    keys: HashMap<String, Loc>,
}

impl Locations {
    /// Whether the file writes the key at `path` (e.g. `drive`).
    pub fn has_key(&self, path: &str) -> bool {
        self.keys.contains_key(path)
    }

    /// Position of the value at `path`, or of the nearest ancestor that has one.
    pub fn find(&self, path: &str) -> Option<Loc> {
        let mut p = path.to_string();
        loop {
            if let Some(l) = self.values.get(&p) {
                return Some(*l);
            }
            // strip the last segment: ".key" or "[i]"
            let cut = p.rfind(['.', '[']).unwrap_or(0);
            if cut == 0 {
                return self.values.get("").copied();
            }
            p.truncate(cut);
        }
    }

    /// Position of the key of a mapping entry (`drive:` for `drive`), else of its value.
    pub fn find_key(&self, path: &str) -> Option<Loc> {
        self.keys.get(path).copied().or_else(|| self.find(path))
    }

    /// The deepest path whose key or value starts on `line`.
    fn path_on_line(&self, line: usize) -> Option<String> {
        self.keys
            .iter()
            .chain(self.values.iter())
            .filter(|(_, l)| l.line == line)
            .max_by(|a, b| a.0.len().cmp(&b.0.len()).then(b.0.cmp(a.0)))
            .map(|(p, _)| p.clone())
    }

    /// The key written last before `at` (a syntax error on a line without a key is shown
    /// after it).
    fn last_key_before(&self, at: Loc) -> Option<String> {
        self.keys
            .iter()
            .filter(|(_, l)| (l.line, l.col) <= (at.line, at.col))
            .max_by(|a, b| (a.1.line, a.1.col, a.0.len()).cmp(&(b.1.line, b.1.col, b.0.len())))
            .map(|(p, _)| p.clone())
    }

    /// Position of the first key of the file (top-level problems are shown there).
    pub(crate) fn first_key(&self) -> Option<Loc> {
        self.keys.values().min_by_key(|l| (l.line, l.col)).copied()
    }

    /// Whether the exact path appears in the file.
    pub fn contains(&self, path: &str) -> bool {
        self.values.contains_key(path)
    }
}

enum Frame {
    Map {
        path: String,
        pending_key: Option<String>,
        seen: Vec<String>,
    },
    Seq {
        path: String,
        index: usize,
    },
}

fn join_key(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

/// What one pass of yaml-rust2's event parser finds.
struct Scan {
    locations: Locations,
    /// Repeated keys: (path, position of the repeat).
    duplicates: Vec<(String, Loc)>,
    /// The first syntax error, if the text is not YAML, and the section it is in.
    syntax: Option<(Loc, String)>,
    /// Whether the text holds any node at all (not only comments).
    has_content: bool,
    /// Where a second YAML document starts (`---` after a first document), if any.
    second_document: Option<Loc>,
    /// Where the nesting first goes deeper than [`MAX_DEPTH`], and the key path there.
    too_deep: Option<(Loc, String)>,
    /// The first alias that takes the expansion beyond [`MAX_ALIASES`] or
    /// [`MAX_EXPANDED_BYTES`] (or names a node it is inside of).
    alias_bomb: Option<AliasBomb>,
}

/// Deepest nesting of mappings and lists read (a study needs 7).
pub const MAX_DEPTH: usize = 32;

/// Most alias uses (`*name`) in a study. A study's aliases share a few settings between
/// cases (a thousand cases sharing one `random:` block are a thousand uses); serde_yaml
/// copies the anchored node at every use, so the count bounds that work.
pub const MAX_ALIASES: u64 = 10_000;

/// Largest size of a study with every alias written out (its scalars' bytes plus
/// [`NODE_BYTES`] per node): as large as a study file may be ([`super::MAX_STUDY_BYTES`],
/// 16 MiB). One 100 KB text used 3000 times is 300 MB once deserialised (and 1.8 GB of
/// memory in serde_yaml): refused here, before any deserialising.
pub const MAX_EXPANDED_BYTES: u64 = super::MAX_STUDY_BYTES;

/// What one node (a scalar, a list, a mapping) counts in the expanded size besides its
/// text: so that an expansion into many empty nodes is bounded too.
const NODE_BYTES: u64 = 8;

/// Why an alias is refused.
#[derive(Debug, Clone, PartialEq)]
enum AliasLimit {
    /// The alias use that is one more than [`MAX_ALIASES`].
    Count,
    /// The expanded size reached with it (bytes).
    Size(u64),
    /// It names a node that it is inside of (a structure that never ends).
    Recursive,
}

/// An alias refused by [`scan`]: where, its name, its key path and why.
#[derive(Debug, Clone)]
struct AliasBomb {
    at: Loc,
    name: String,
    path: String,
    limit: AliasLimit,
}

/// The anchor name written at `at` in `text` (`*name` or `&name`), without its sigil.
fn anchor_name_at(text: &str, at: Loc) -> String {
    let Some(line) = text.lines().nth(at.line.saturating_sub(1)) else {
        return String::new();
    };
    line.chars()
        .skip(at.col.saturating_sub(1))
        .skip_while(|c| *c == '*' || *c == '&')
        .take_while(|c| !c.is_whitespace() && !matches!(c, ',' | '[' | ']' | '{' | '}'))
        .collect()
}

/// How the aliases of one document expand: the size of the document so far with each
/// alias replaced by its node, the size of each anchored node, the uses counted.
#[derive(Default)]
struct Expansion {
    /// The document's expanded size so far (bytes, [`NODE_BYTES`] per node).
    size: u64,
    /// Alias uses so far.
    aliases: u64,
    /// Expanded size of each finished anchored node, by anchor id.
    anchored: HashMap<usize, u64>,
    /// Anchored nodes still open: (anchor id, `size` when they started).
    open: Vec<(usize, u64)>,
}

impl Expansion {
    /// A scalar of `len` bytes, anchored when `anchor` ≠ 0.
    fn scalar(&mut self, len: usize, anchor: usize) {
        let n = len as u64 + NODE_BYTES;
        self.size = self.size.saturating_add(n);
        if anchor != 0 {
            self.anchored.insert(anchor, n);
        }
    }

    /// A list or mapping starts (anchored when `anchor` ≠ 0).
    fn start(&mut self, anchor: usize) {
        self.size = self.size.saturating_add(NODE_BYTES);
        // every collection is pushed, so that its end pops its own entry
        self.open.push((anchor, self.size - NODE_BYTES));
    }

    /// A list or mapping ends.
    fn end(&mut self) {
        if let Some((anchor, from)) = self.open.pop()
            && anchor != 0
        {
            self.anchored.insert(anchor, self.size - from);
        }
    }

    /// An alias of anchor `id`: its node counted again, or why it is refused.
    fn alias(&mut self, id: usize) -> Result<(), AliasLimit> {
        self.aliases += 1;
        if self.aliases > MAX_ALIASES {
            return Err(AliasLimit::Count);
        }
        let Some(&n) = self.anchored.get(&id) else {
            // an anchor the parser knows but that has not ended: the alias is inside it
            return Err(AliasLimit::Recursive);
        };
        self.size = self.size.saturating_add(n);
        if self.size > MAX_EXPANDED_BYTES {
            return Err(AliasLimit::Size(self.size));
        }
        Ok(())
    }
}

/// Where the next value goes: computed from the top frame.
fn next_path(stack: &mut [Frame]) -> Option<String> {
    match stack.last_mut() {
        None => Some(String::new()),
        Some(Frame::Map {
            path, pending_key, ..
        }) => pending_key.take().map(|k| join_key(path, &k)),
        Some(Frame::Seq { path, index }) => {
            let p = format!("{path}[{index}]");
            *index += 1;
            Some(p)
        }
    }
}

/// The path of a list, a mapping or an alias starting here: [`next_path`], or None when it
/// is a mapping's key (a complex key, not used in studies: its value is indexed as "?").
fn node_path(stack: &mut [Frame]) -> Option<String> {
    match stack.last_mut() {
        Some(Frame::Map { pending_key, .. }) if pending_key.is_none() => {
            *pending_key = Some("?".into());
            None
        }
        _ => next_path(stack),
    }
}

/// The key path of the innermost open list or mapping ("" at the top).
fn section(stack: &[Frame]) -> String {
    match stack.last() {
        Some(Frame::Map { path, .. }) | Some(Frame::Seq { path, .. }) => path.clone(),
        None => String::new(),
    }
}

/// Build the location index and find duplicate keys.
fn scan(text: &str) -> Scan {
    let mut loc = Locations::default();
    let mut duplicates = Vec::new();
    let mut has_content = false;
    let mut syntax = None;
    let mut documents = 0usize;
    let mut too_deep = None;
    let mut second_document = None;
    let mut alias_bomb = None;
    let mut expansion = Expansion::default();
    let mut stack: Vec<Frame> = Vec::new();
    let mut parser = Parser::new_from_str(text);
    loop {
        let (ev, mark) = match parser.next_token() {
            Ok(x) => x,
            Err(e) => {
                let m = e.marker();
                let section = section(&stack);
                let at = Loc {
                    line: m.line(),
                    col: m.col() + 1,
                };
                if e.info().contains("recursion limit") {
                    // flow collections nested 255 deep
                    too_deep = Some((at, section));
                } else {
                    syntax = Some((at, section));
                }
                break;
            }
        };
        let here = Loc {
            line: mark.line(),
            col: mark.col() + 1,
        };
        match ev {
            Event::StreamEnd => break,
            Event::DocumentStart => {
                documents += 1;
                if documents == 2 {
                    second_document = Some(here);
                }
            }
            Event::Scalar(value, _, anchor, _) => {
                has_content = true;
                expansion.scalar(value.len(), anchor);
                // A scalar is a key when the top frame is a map waiting for one.
                if let Some(Frame::Map {
                    path,
                    pending_key,
                    seen,
                }) = stack.last_mut()
                    && pending_key.is_none()
                {
                    let full = join_key(path, &value);
                    if seen.contains(&value) {
                        duplicates.push((full.clone(), here));
                    } else {
                        seen.push(value.clone());
                    }
                    loc.keys.entry(full).or_insert(here);
                    *pending_key = Some(value);
                    continue;
                }
                if let Some(p) = next_path(&mut stack) {
                    loc.values.entry(p).or_insert(here);
                }
            }
            Event::Alias(id) => {
                let p = node_path(&mut stack);
                if let Some(p) = &p {
                    loc.values.entry(p.clone()).or_insert(here);
                }
                if let Err(limit) = expansion.alias(id) {
                    let path = p.unwrap_or_else(|| section(&stack));
                    let name = anchor_name_at(text, here);
                    alias_bomb = Some(AliasBomb {
                        at: here,
                        name,
                        path,
                        limit,
                    });
                    break;
                }
            }
            Event::MappingStart(anchor, _) | Event::SequenceStart(anchor, _) => {
                has_content = true;
                expansion.start(anchor);
                let is_map = matches!(ev, Event::MappingStart(..));
                let p = node_path(&mut stack).unwrap_or_else(|| "?".into());
                if stack.len() >= MAX_DEPTH {
                    // the key paths of a deeper nesting would take memory quadratic in it
                    too_deep = Some((here, p));
                    break;
                }
                loc.values.entry(p.clone()).or_insert(here);
                stack.push(if is_map {
                    Frame::Map {
                        path: p,
                        pending_key: None,
                        seen: Vec::new(),
                    }
                } else {
                    Frame::Seq { path: p, index: 0 }
                });
            }
            Event::MappingEnd | Event::SequenceEnd => {
                stack.pop();
                expansion.end();
            }
            _ => {}
        }
    }
    Scan {
        locations: loc,
        duplicates,
        syntax,
        has_content,
        second_document,
        too_deep,
        alias_bomb,
    }
}

/// The diagnostic of an alias refused by [`scan`].
fn alias_diagnostic(b: &AliasBomb, text_len: usize) -> Diagnostic {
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
fn forbidden_char(text: &str) -> Option<(char, Loc)> {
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
fn split_message(message: &str) -> (String, Option<Loc>, Option<String>) {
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
/// the numbers serde quotes in it written by [`super::number`] (`1e308`, not 309 digits).
fn with_context(message: String, context: Option<String>) -> String {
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
            super::number(x),
            &message[start + len..]
        ),
        Err(_) => message.to_string(),
    }
}

/// The rig sections of a study whose model is an analytic test function, which does not
/// read them: a study of such a model may leave them out, and these stand in (valid values,
/// so that validation passes; none of them changes an analytic sample). A study of the rig
/// must write every one of them: [`missing_rig_section`] says which it lacks.
const UNUSED_RIG_SECTIONS: &str = "
rig:
  normalisation: contact
  basis:
    tabulated:
      modes:
        - {f_hz: 11.1, m_kg: 0.83, xi: 0.0037, phi_contact: 1.0, phi_drive: 1.7}
support: {kc: 2.4e6, gap: 0.925e-3}
friction: {model: stick_slip, mu: 0.2}
drive: {m1: 8.0e-3, m2: 16.0e-3, r: 0.02, alpha: 0.7, beta_deg: 45.0, f_hz: 15.9}
time: {dt: 3.0e-5, t_end: 2.0, t_avg: 1.0}
";

/// The rig sections' keys, in the schema's order.
pub(crate) const RIG_SECTIONS: [&str; 5] = ["rig", "support", "friction", "drive", "time"];

/// [`UNUSED_RIG_SECTIONS`], parsed once.
pub(crate) fn unused_rig_sections() -> &'static super::schema::RigSections {
    static S: std::sync::OnceLock<super::schema::RigSections> = std::sync::OnceLock::new();
    S.get_or_init(|| {
        serde_yaml::with::singleton_map_recursive::deserialize(serde_yaml::Deserializer::from_str(
            UNUSED_RIG_SECTIONS,
        ))
        .unwrap_or_else(|e| unreachable!("the placeholder rig sections are a valid study: {e}"))
    })
}

/// The first rig section a study of the rig leaves out, as the diagnostic serde gives a
/// missing field (the section's name, at the file's first key); None when it has them all.
pub(crate) fn missing_rig_section(locations: &Locations) -> Option<Diagnostic> {
    let key = RIG_SECTIONS
        .iter()
        .find(|k| !locations.keys.contains_key(**k))?;
    let d = Diagnostic::new(key, &format!("missing field `{key}`"));
    Some(match locations.first_key() {
        Some(l) => d.at(l),
        None => d,
    })
}

/// Parse `text` into `T`. `Err` carries one diagnostic with path, line and column.
pub fn parse<T: DeserializeOwned + 'static>(text: &str) -> Result<(T, Locations), Diagnostic> {
    let expected = "a YAML mapping with keys name, rig, support, friction, drive, time, cases";
    let sc = scan(text);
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
    if let Some((scan_at, section)) = &sc.syntax {
        // Not YAML. A typed parse would stop at the first value of the wrong type before
        // the syntax error (a flow mapping left open reads the next lines as its values),
        // so the text is parsed without a schema first, and its syntax error reported.
        if let Err(e) = serde_yaml::from_str::<serde_yaml::Value>(text) {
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
            return Err(Diagnostic::new(&path, &with_context(message, context)).at(at));
        }
    }
    // Externally tagged enums are written as one-key mappings (`basis: {tabulated: ...}`),
    // which serde_yaml 0.9 reads through its singleton-map adapter; the path tracker sits
    // underneath it so that every key on the way is recorded.
    let mut track = serde_path_to_error::Track::new();
    let de = serde_yaml::Deserializer::from_str(text);
    let pd = serde_path_to_error::Deserializer::new(de, &mut track);
    match serde_yaml::with::singleton_map_recursive::deserialize::<T, _>(pd) {
        Ok(v) => Ok((v, sc.locations)),
        Err(inner) => {
            let mut path = track.path().to_string();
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
            let mut loc = inner.location().map(|l| Loc {
                line: l.line(),
                col: l.column(),
            });
            let missing = message
                .strip_prefix("missing field `")
                .and_then(|r| r.split('`').next())
                .map(str::to_string);
            if let Some((l, section)) = sc.syntax {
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
                    let stepped =
                        (path == f || path.ends_with(&format!(".{f}"))).then(|| path.clone());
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
            let loc = loc.or_else(|| sc.locations.find(&path));
            let (message, expected) = in_words(&message, &path, super::shape::of::<T>(), text, loc);
            let mut d = Diagnostic::new(&path, &with_context(message, context));
            if let Some(e) = expected {
                d = d.expected(&e);
            }
            if let Some(l) = loc {
                d = d.at(l);
            }
            Err(d)
        }
    }
}

/// serde's type errors with what was expected in words, from the schema's shape: "invalid
/// type: sequence, expected struct Tabulated" becomes ("invalid type: sequence", "a mapping
/// with the keys `modes` (required)"); an enum's variant written alone where it needs its
/// settings, or two variants where one is chosen, are said so. Any other message is kept.
fn in_words(
    message: &str,
    path: &str,
    shape: &super::shape::Shape,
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
