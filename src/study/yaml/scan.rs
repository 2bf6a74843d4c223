//! The event pass over a study's text (yaml-rust2): the position of every key and value
//! ([`Locations`]), repeated keys, the first syntax error, a second document, nesting too
//! deep and aliases that expand too far, before anything is deserialised.

use crate::study::error::Loc;
use std::collections::HashMap;
use yaml_rust2::parser::{Event, Parser};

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
    pub(super) fn path_on_line(&self, line: usize) -> Option<String> {
        self.keys
            .iter()
            .chain(self.values.iter())
            .filter(|(_, l)| l.line == line)
            .max_by(|a, b| a.0.len().cmp(&b.0.len()).then(b.0.cmp(a.0)))
            .map(|(p, _)| p.clone())
    }

    /// The key written last before `at` (a syntax error on a line without a key is shown
    /// after it).
    pub(super) fn last_key_before(&self, at: Loc) -> Option<String> {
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

pub(super) fn join_key(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

/// What one pass of yaml-rust2's event parser finds.
#[derive(Default)]
pub(super) struct Scan {
    pub(super) locations: Locations,
    /// Repeated keys: (path, position of the repeat).
    pub(super) duplicates: Vec<(String, Loc)>,
    /// The first syntax error, if the text is not YAML, and the section it is in.
    pub(super) syntax: Option<(Loc, String)>,
    /// Whether the text holds any node at all (not only comments).
    pub(super) has_content: bool,
    /// Where a second YAML document starts (`---` after a first document), if any.
    pub(super) second_document: Option<Loc>,
    /// Where the nesting first goes deeper than [`MAX_DEPTH`], and the key path there.
    pub(super) too_deep: Option<(Loc, String)>,
    /// The first alias that takes the expansion beyond [`MAX_ALIASES`] or
    /// [`MAX_EXPANDED_BYTES`] (or names a node it is inside of).
    pub(super) alias_bomb: Option<AliasBomb>,
}

/// Deepest nesting of mappings and lists read (a study needs 7).
pub const MAX_DEPTH: usize = 32;

/// Most alias uses (`*name`) in a study. A study's aliases share a few settings between
/// cases (a thousand cases sharing one `random:` block are a thousand uses); serde_yaml
/// copies the anchored node at every use, so the count bounds that work.
pub const MAX_ALIASES: u64 = 10_000;

/// Largest size of a study with every alias written out (its scalars' bytes plus
/// `NODE_BYTES` per node): as large as a study file may be ([`super::super::limits::MAX_STUDY_BYTES`],
/// 16 MiB). One 100 KB text used 3000 times is 300 MB once deserialised (and 1.8 GB of
/// memory in serde_yaml): refused here, before any deserialising.
pub const MAX_EXPANDED_BYTES: u64 = super::super::limits::MAX_STUDY_BYTES;

/// What one node (a scalar, a list, a mapping) counts in the expanded size besides its
/// text: so that an expansion into many empty nodes is bounded too.
pub(super) const NODE_BYTES: u64 = 8;

/// Why an alias is refused.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum AliasLimit {
    /// The alias use that is one more than [`MAX_ALIASES`].
    Count,
    /// The expanded size reached with it (bytes).
    Size(u64),
    /// It names a node that it is inside of (a structure that never ends).
    Recursive,
}

/// An alias refused by [`scan`]: where, its name, its key path and why.
#[derive(Debug, Clone)]
pub(super) struct AliasBomb {
    pub(super) at: Loc,
    pub(super) name: String,
    pub(super) path: String,
    pub(super) limit: AliasLimit,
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
    /// The document's expanded size so far (bytes, `NODE_BYTES` per node).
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

/// Build the location index and find duplicate keys (and what [`Scan`] says besides).
pub(super) fn scan(text: &str) -> Scan {
    let mut s = Scanner {
        text,
        out: Scan::default(),
        documents: 0,
        expansion: Expansion::default(),
        stack: Vec::new(),
    };
    let mut parser = Parser::new_from_str(text);
    loop {
        match parser.next_token() {
            Ok((ev, mark)) => {
                let here = Loc {
                    line: mark.line(),
                    col: mark.col() + 1,
                };
                if !s.event(ev, here) {
                    break;
                }
            }
            Err(e) => {
                s.error(&e);
                break;
            }
        }
    }
    s.out
}

/// One pass of the event parser: what it found so far and where it is.
struct Scanner<'t> {
    text: &'t str,
    out: Scan,
    documents: usize,
    expansion: Expansion,
    stack: Vec<Frame>,
}

impl Scanner<'_> {
    /// The parser's error: a syntax error, or nesting beyond its recursion limit.
    fn error(&mut self, e: &yaml_rust2::ScanError) {
        let m = e.marker();
        let at = Loc {
            line: m.line(),
            col: m.col() + 1,
        };
        let section = section(&self.stack);
        if e.info().contains("recursion limit") {
            // flow collections nested 255 deep
            self.out.too_deep = Some((at, section));
        } else {
            self.out.syntax = Some((at, section));
        }
    }

    /// One event at `here`; false when the scan stops.
    fn event(&mut self, ev: Event, here: Loc) -> bool {
        match ev {
            Event::StreamEnd => return false,
            Event::DocumentStart => {
                self.documents += 1;
                if self.documents == 2 {
                    self.out.second_document = Some(here);
                }
            }
            Event::Scalar(value, _, anchor, _) => self.scalar(value, anchor, here),
            Event::Alias(id) => return self.alias(id, here),
            Event::MappingStart(anchor, _) => return self.start(true, anchor, here),
            Event::SequenceStart(anchor, _) => return self.start(false, anchor, here),
            Event::MappingEnd | Event::SequenceEnd => {
                self.stack.pop();
                self.expansion.end();
            }
            _ => {}
        }
        true
    }

    /// A scalar: a key when the top frame is a map waiting for one, else a value.
    fn scalar(&mut self, value: String, anchor: usize, here: Loc) {
        self.out.has_content = true;
        self.expansion.scalar(value.len(), anchor);
        if let Some(Frame::Map {
            path,
            pending_key,
            seen,
        }) = self.stack.last_mut()
            && pending_key.is_none()
        {
            let full = join_key(path, &value);
            if seen.contains(&value) {
                self.out.duplicates.push((full.clone(), here));
            } else {
                seen.push(value.clone());
            }
            self.out.locations.keys.entry(full).or_insert(here);
            *pending_key = Some(value);
            return;
        }
        if let Some(p) = next_path(&mut self.stack) {
            self.out.locations.values.entry(p).or_insert(here);
        }
    }

    /// An alias: its node counted again; false when that is refused.
    fn alias(&mut self, id: usize, here: Loc) -> bool {
        let p = node_path(&mut self.stack);
        if let Some(p) = &p {
            self.out.locations.values.entry(p.clone()).or_insert(here);
        }
        match self.expansion.alias(id) {
            Ok(()) => true,
            Err(limit) => {
                let path = p.unwrap_or_else(|| section(&self.stack));
                let name = anchor_name_at(self.text, here);
                self.out.alias_bomb = Some(AliasBomb {
                    at: here,
                    name,
                    path,
                    limit,
                });
                false
            }
        }
    }

    /// A list or a mapping starts; false when it is nested too deeply.
    fn start(&mut self, is_map: bool, anchor: usize, here: Loc) -> bool {
        self.out.has_content = true;
        self.expansion.start(anchor);
        let p = node_path(&mut self.stack).unwrap_or_else(|| "?".into());
        if self.stack.len() >= MAX_DEPTH {
            // the key paths of a deeper nesting would take memory quadratic in it
            self.out.too_deep = Some((here, p));
            return false;
        }
        self.out.locations.values.entry(p.clone()).or_insert(here);
        self.stack.push(if is_map {
            Frame::Map {
                path: p,
                pending_key: None,
                seen: Vec::new(),
            }
        } else {
            Frame::Seq { path: p, index: 0 }
        });
        true
    }
}
