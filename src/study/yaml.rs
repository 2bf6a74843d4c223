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
    pub line: usize,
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
}

/// Build the location index and find duplicate keys.
fn scan(text: &str) -> Scan {
    let mut loc = Locations::default();
    let mut duplicates = Vec::new();
    let mut has_content = false;
    let mut syntax = None;
    let mut stack: Vec<Frame> = Vec::new();
    let mut parser = Parser::new_from_str(text);
    // Where the next value goes: computed from the top frame.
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
    loop {
        let (ev, mark) = match parser.next_token() {
            Ok(x) => x,
            Err(e) => {
                let m = e.marker();
                let section = match stack.last() {
                    Some(Frame::Map { path, .. }) | Some(Frame::Seq { path, .. }) => path.clone(),
                    None => String::new(),
                };
                syntax = Some((
                    Loc {
                        line: m.line(),
                        col: m.col() + 1,
                    },
                    section,
                ));
                break;
            }
        };
        let here = Loc {
            line: mark.line(),
            col: mark.col() + 1,
        };
        match ev {
            Event::StreamEnd => break,
            Event::Scalar(value, ..) => {
                has_content = true;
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
            Event::Alias(_) => {
                if let Some(p) = next_path(&mut stack) {
                    loc.values.entry(p).or_insert(here);
                }
            }
            Event::MappingStart(..) | Event::SequenceStart(..) => {
                has_content = true;
                let is_map = matches!(ev, Event::MappingStart(..));
                // A complex key (mapping as key) is not used in studies: index it as "?".
                let p = match stack.last_mut() {
                    Some(Frame::Map { pending_key, .. }) if pending_key.is_none() => {
                        *pending_key = Some("?".into());
                        None
                    }
                    _ => next_path(&mut stack),
                };
                let p = p.unwrap_or_else(|| "?".into());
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
            }
            _ => {}
        }
    }
    Scan {
        locations: loc,
        duplicates,
        syntax,
        has_content,
    }
}

/// Parse `text` into `T`. `Err` carries one diagnostic with path, line and column.
pub fn parse<T: DeserializeOwned>(text: &str) -> Result<(T, Locations), Diagnostic> {
    let expected = "a YAML mapping with keys name, rig, support, friction, drive, time, cases";
    let sc = scan(text);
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
            let mut message = inner.to_string();
            // serde_yaml appends " at line L column C" and prefixes "path: ", both printed
            // separately here.
            if let Some(i) = message.find(" at line ") {
                message.truncate(i);
            }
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
            if let Some((l, section)) = sc.syntax {
                // not YAML: the tracked path means nothing; name the key on that line, or
                // else the section the error is in
                let l = loc.unwrap_or(l);
                path = sc.locations.path_on_line(l.line).unwrap_or(section);
                loc = Some(l);
            } else if message.starts_with("missing field") {
                // point at the section's own key, not its first entry
                loc = sc.locations.find_key(&path).or(loc);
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
            let mut d = Diagnostic::new(&path, &message);
            if let Some(l) = loc.or_else(|| sc.locations.find(&path)) {
                d = d.at(l);
            }
            Err(d)
        }
    }
}

/// Parse one scalar given on the command line (`--set NAME=VALUE`), with YAML's rules
/// for numbers, booleans and text.
pub fn parse_scalar(text: &str) -> Result<Scalar, String> {
    serde_yaml::from_str::<Scalar>(text).map_err(|e| format!("`{text}` is not a scalar value: {e}"))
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
