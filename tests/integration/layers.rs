//! One-way layers (issue 14): a module of `src/` may only name modules below it.
//!
//! The order, lowest first, is [`LAYERS`]; a file's layer is its top-level module
//! (`src/<m>.rs` or `src/<m>/…`); `lib.rs` and `main.rs` are the crate roots, above every
//! layer. A top-level module that is in no layer fails the test: a new module has to be
//! given its place in the order first. The store (`runner/store/`) is part of the runner's
//! layer, the lowest part of it (it names nothing else of the runner's; checked below).
//!
//! What counts as a reference: a path starting at `crate::` (including every item of a
//! `use crate::{a, b::c}` group) or climbing with `super::` out of the file's top-level
//! module (`super::super::x` from `src/m/f.rs` names `x`), in code. Comments (doc comments
//! and their [`crate::x`] links included) and string or character literals do not count:
//! they change no dependency. Upward doc links in the lower layers were rewritten so that
//! the documentation does not point up either. `$crate::` (macros) and `pub(crate)` are
//! not paths to a module.

use std::path::Path;

/// The layers, lowest first: a module may import only modules to its left. (`store` is
/// listed for a top-level store module; this crate keeps it inside `runner`.)
const LAYERS: [&str; 11] = [
    "units", "rng", "sampling", "rig", "dynamics", "analysis", "study", "runner", "store",
    "report", "app",
];

/// The layer of a top-level module name.
fn layer(top: &str) -> usize {
    LAYERS
        .iter()
        .position(|m| *m == top)
        .unwrap_or(LAYERS.len() - 1)
}

/// The source with comments and string / character literals blanked (newlines kept, so
/// that line numbers do not move).
fn code_only(src: &str) -> String {
    let c: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(src.len());
    let blank = |out: &mut String, ch: char| out.push(if ch == '\n' { '\n' } else { ' ' });
    let ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    let mut i = 0;
    while i < c.len() {
        let prev_ident = i > 0 && ident(c[i - 1]);
        if c[i] == '/' && c.get(i + 1) == Some(&'/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
                out.push(' ');
            }
        } else if c[i] == '/' && c.get(i + 1) == Some(&'*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
        } else if c[i] == 'r'
            && !prev_ident
            && (c.get(i + 1) == Some(&'"') || c.get(i + 1) == Some(&'#'))
            && {
                let mut j = i + 1;
                while c.get(j) == Some(&'#') {
                    j += 1;
                }
                c.get(j) == Some(&'"')
            }
        {
            // raw string r#"…"#
            let mut hashes = 0;
            let mut j = i + 1;
            while c[j] == '#' {
                hashes += 1;
                j += 1;
            }
            j += 1;
            while j < c.len() {
                if c[j] == '"' && (1..=hashes).all(|k| c.get(j + k) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            for &ch in &c[i..j.min(c.len())] {
                blank(&mut out, ch);
            }
            i = j;
        } else if c[i] == '"' {
            let mut j = i + 1;
            while j < c.len() && c[j] != '"' {
                j += if c[j] == '\\' { 2 } else { 1 };
            }
            for &ch in &c[i..(j + 1).min(c.len())] {
                blank(&mut out, ch);
            }
            i = j + 1;
        } else if c[i] == '\'' {
            // a character literal ('x', '\n', '\u{7f}'), else a lifetime ('a)
            let end = if c.get(i + 1) == Some(&'\\') {
                (i + 2..c.len()).find(|&j| c[j] == '\'')
            } else if c.get(i + 2) == Some(&'\'') {
                Some(i + 2)
            } else {
                None
            };
            match end {
                Some(e) => {
                    for &ch in &c[i..=e] {
                        blank(&mut out, ch);
                    }
                    i = e + 1;
                }
                None => {
                    out.push('\'');
                    i += 1;
                }
            }
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    Sep, // ::
    Open,
    Close,
    Comma,
    Other(char),
}

/// Tokens of blanked code, each with its line (1-based).
fn tokens(code: &str) -> Vec<(Tok, usize)> {
    let c: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let (mut i, mut line) = (0, 1);
    while i < c.len() {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch.is_alphabetic() || ch == '_' {
            let j = (i..c.len())
                .find(|&j| !(c[j].is_alphanumeric() || c[j] == '_'))
                .unwrap_or(c.len());
            out.push((Tok::Ident(c[i..j].iter().collect()), line));
            i = j;
        } else if ch.is_ascii_digit() {
            let j = (i..c.len())
                .find(|&j| !(c[j].is_alphanumeric() || c[j] == '_' || c[j] == '.'))
                .unwrap_or(c.len());
            out.push((Tok::Other('0'), line));
            i = j;
        } else if ch == ':' && c.get(i + 1) == Some(&':') {
            out.push((Tok::Sep, line));
            i += 2;
        } else {
            out.push((
                match ch {
                    '{' => Tok::Open,
                    '}' => Tok::Close,
                    ',' => Tok::Comma,
                    _ => Tok::Other(ch),
                },
                line,
            ));
            i += 1;
        }
    }
    out
}

/// The module path of a file under `src/` (`dynamics/stats.rs` → [dynamics, stats],
/// `sampling/mod.rs` → [sampling], `lib.rs` → []).
fn module_path(rel: &str) -> Vec<String> {
    let rel = rel.strip_suffix(".rs").unwrap_or(rel);
    let mut parts: Vec<String> = rel.split('/').map(String::from).collect();
    if parts.last().is_some_and(|p| p == "mod") || rel == "lib" || rel == "main" {
        parts.pop();
    }
    parts
}

/// Every top-level module a file names, with the line: `crate::m…`, each item of a
/// `crate::{…}` group, and `super::…` paths resolved against the file's module path and
/// the inline `mod name { … }` blocks around them.
fn references(rel: &str, src: &str) -> Vec<(usize, String)> {
    let toks = tokens(&code_only(src));
    let file_path = module_path(rel);
    let mut out = Vec::new();
    let mut depth = 0usize;
    // inline modules: (name, brace depth inside it)
    let mut mods: Vec<(String, usize)> = Vec::new();
    let is = |k: usize, t: &Tok| toks.get(k).map(|x| &x.0) == Some(t);
    let ident = |k: usize| match toks.get(k) {
        Some((Tok::Ident(s), _)) => Some(s.as_str()),
        _ => None,
    };
    // the top-level module(s) named by the path continuing at token k from the root
    let from_root = |k: usize, line: usize, out: &mut Vec<(usize, String)>| {
        if let Some(m) = ident(k) {
            out.push((line, m.to_string()));
        } else if is(k, &Tok::Open) {
            // a group: the first name of each item at the group's own level
            let (mut d, mut j, mut item_start) = (0usize, k, true);
            while j < toks.len() {
                match &toks[j].0 {
                    Tok::Open => {
                        d += 1;
                        item_start = d == 1;
                    }
                    Tok::Close => {
                        d -= 1;
                        if d == 0 {
                            break;
                        }
                    }
                    Tok::Comma if d == 1 => item_start = true,
                    Tok::Ident(s) if item_start => {
                        if s != "self" {
                            out.push((toks[j].1, s.clone()));
                        }
                        item_start = false;
                    }
                    _ => item_start = false,
                }
                j += 1;
            }
        }
    };
    let mut k = 0;
    while k < toks.len() {
        let (t, line) = (&toks[k].0, toks[k].1);
        let after_sep = k > 0 && is(k - 1, &Tok::Sep);
        let after_dollar = k > 0 && is(k - 1, &Tok::Other('$'));
        match t {
            Tok::Open => depth += 1,
            Tok::Close => {
                if mods.last().is_some_and(|m| m.1 == depth) {
                    mods.pop();
                }
                depth = depth.saturating_sub(1);
            }
            Tok::Ident(s) if s == "mod" => {
                if let (Some(name), true) = (ident(k + 1), is(k + 2, &Tok::Open)) {
                    mods.push((name.to_string(), depth + 1));
                }
            }
            Tok::Ident(s)
                if s == "crate" && !after_sep && !after_dollar && is(k + 1, &Tok::Sep) =>
            {
                from_root(k + 2, line, &mut out);
            }
            Tok::Ident(s) if s == "super" && !after_sep && is(k + 1, &Tok::Sep) => {
                let mut path: Vec<String> = file_path.clone();
                path.extend(mods.iter().map(|m| m.0.clone()));
                let mut j = k;
                while ident(j) == Some("super") && is(j + 1, &Tok::Sep) {
                    path.pop();
                    j += 2;
                }
                match path.first() {
                    Some(top) => out.push((line, top.clone())),
                    None => from_root(j, line, &mut out),
                }
                k = j;
                continue;
            }
            _ => {}
        }
        k += 1;
    }
    out
}

/// Upward references of one file: (line, its layer's module, the module named above it).
fn violations(rel: &str, src: &str) -> Vec<(usize, String, String)> {
    let own = rel.split(['/', '.']).next().unwrap_or("").to_string();
    references(rel, src)
        .into_iter()
        .filter(|(_, m)| layer(m) > layer(&own))
        .map(|(line, m)| (line, own.clone(), m))
        .collect()
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn layers_are_one_way() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    assert!(
        files.len() > 20,
        "{} files under {}",
        files.len(),
        src.display()
    );
    let mut failures = Vec::new();
    for f in &files {
        let rel = f
            .strip_prefix(&src)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let text = std::fs::read_to_string(f).unwrap();
        for (line, lower, upper) in violations(&rel, &text) {
            let file = format!("src/{rel}");
            failures.push(format!("{file}:{line}: {lower} imports {upper}"));
        }
        let top = rel.split(['/', '.']).next().unwrap_or("");
        if !matches!(rel.as_str(), "lib.rs" | "main.rs") && !LAYERS.contains(&top) {
            failures.push(format!(
                "src/{rel}: module `{top}` is in no layer (add it to LAYERS in its place)"
            ));
        }
        // the store is the runner's lowest part: it names no other part of the runner
        if rel.starts_with("runner/store/") {
            for (k, l) in text.lines().enumerate() {
                let code = l.split("//").next().unwrap_or("");
                for part in ["plan", "execute", "summary", "result", "merge", "error"] {
                    if code.contains(&format!("crate::runner::{part}"))
                        || code.contains(&format!("super::super::{part}"))
                    {
                        failures.push(format!(
                            "src/{rel}:{}: the store names runner::{part}",
                            k + 1
                        ));
                    }
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "upward references (layers, lowest first: {}):\n{}",
        LAYERS.join(" → "),
        failures.join("\n")
    );
}

#[test]
fn scanner_finds_groups_and_ignores_comments_and_strings() {
    let src = r#"//! Module doc: [`crate::study`] is not a reference.
use super::params::Params;
use crate::{study::X, rig};
/// [`crate::report::y`] nor is this
// crate::runner
/* crate::runner /* nested */ crate::report */
const S: &str = "crate::study";
const R: &str = r"crate::study";
const C: char = '{';
fn f<'a>(x: &'a str) -> &'a str { x }
pub(crate) fn g() {}
macro_rules! m { () => { $crate::app::h() } }
fn h() { let _ = crate::analysis::REGIMES; }
"#;
    let refs = references("dynamics/kernel.rs", src);
    assert_eq!(
        refs,
        vec![
            (2, "dynamics".to_string()),
            (3, "study".to_string()),
            (3, "rig".to_string()),
            (13, "analysis".to_string()),
        ]
    );
    assert_eq!(
        violations("dynamics/kernel.rs", src),
        vec![
            (3, "dynamics".to_string(), "study".to_string()),
            (13, "dynamics".to_string(), "analysis".to_string()),
        ]
    );
}

#[test]
fn scanner_resolves_super_through_inline_modules() {
    let src = "use super::super::runner::X;
mod tests {
    use super::super::study::Y;
    use super::super::super::report::Z;
    mod inner { use super::super::super::super::{self, store::W, rig}; }
}
use super::study;
";
    let refs = references("analysis/expect.rs", src);
    assert_eq!(
        refs,
        vec![
            (1, "runner".to_string()),
            (3, "analysis".to_string()),
            (4, "report".to_string()),
            (5, "store".to_string()),
            (5, "rig".to_string()),
            (7, "analysis".to_string()),
        ]
    );
    // `sampling/mod.rs` is the module `sampling`; a file outside the list is `app`
    assert_eq!(module_path("sampling/mod.rs"), vec!["sampling".to_string()]);
    assert_eq!(
        violations(
            "sampling/mod.rs",
            "use crate::rng::stream; use crate::study::Design;"
        ),
        vec![(1, "sampling".to_string(), "study".to_string())]
    );
    assert!(violations("app/run.rs", "use crate::report::x; use crate::runner::y;").is_empty());
    assert_eq!(
        violations("report/mod.rs", "use crate::app::x;"),
        vec![(1, "report".to_string(), "app".to_string())]
    );
}

// ---------------------------------------------------------------------------------------
// No circles inside a folder (issue 29): under `src/study` and `src/runner`, no two
// parts of one folder name each other. A folder's parts are its files and its
// sub-folders (a sub-folder is one part, checked again as a folder of its own); its
// `mod.rs` is a part too, but its `pub use` lines are the folder's face, not an import:
// a name a part reaches through them is counted as the part that defines it.

/// The module paths a file names, from the crate root, with their line and whether they
/// sit in a `pub use` statement: `crate::a::b` and `super::…` resolved against the file's
/// module (and the inline `mod name { … }` blocks around them), each item of a `{ … }`
/// group on its own (`a::{b, c::d}` is `a::b` and `a::c::d`), an `x as y` item with its
/// alias. `face`: the file is the folder's `mod.rs`, with these children: its relative
/// paths that start with one of them (or `self::`) count too, and so does every bare
/// name (counted when the folder re-exports it). An item under `#[cfg(test)]` is left
/// out: a part's tests may use the whole folder (they are no part of its structure).
fn module_paths(rel: &str, src: &str, face: Option<&[String]>) -> Vec<ModPath> {
    let toks = tokens(&code_only(src));
    let toks = without_tests(toks);
    let file_path = module_path(rel);
    let is_mod = face.is_some();
    let children = face.unwrap_or(&[]);
    let mut out = Vec::new();
    let mut depth = 0usize;
    let mut mods: Vec<(String, usize)> = Vec::new();
    // the token range of the `pub use … ;` statement being read, if any
    let mut pub_use_until = 0usize;
    let mut k = 0;
    while k < toks.len() {
        let (t, line) = (&toks[k].0, toks[k].1);
        let prev_sep = k > 0 && toks[k - 1].0 == Tok::Sep;
        let prev_dollar = k > 0 && toks[k - 1].0 == Tok::Other('$');
        if let Tok::Ident(s) = t
            && s == "pub"
        {
            // `pub use` or `pub(…) use`
            let mut j = k + 1;
            if toks.get(j).map(|x| &x.0) == Some(&Tok::Other('(')) {
                while j < toks.len() && toks[j].0 != Tok::Other(')') {
                    j += 1;
                }
                j += 1;
            }
            if matches!(toks.get(j), Some((Tok::Ident(u), _)) if u == "use") {
                pub_use_until = (j..toks.len())
                    .find(|&e| toks[e].0 == Tok::Other(';'))
                    .unwrap_or(toks.len());
            }
        }
        let in_pub_use = k < pub_use_until;
        match t {
            Tok::Open => depth += 1,
            Tok::Close => {
                if mods.last().is_some_and(|m| m.1 == depth) {
                    mods.pop();
                }
                depth = depth.saturating_sub(1);
            }
            Tok::Ident(s) if s == "mod" => {
                if let (Some((Tok::Ident(name), _)), Some((Tok::Open, _))) =
                    (toks.get(k + 1), toks.get(k + 2))
                {
                    mods.push((name.clone(), depth + 1));
                }
            }
            Tok::Ident(s)
                if s == "crate"
                    && !prev_sep
                    && !prev_dollar
                    && toks.get(k + 1).map(|x| &x.0) == Some(&Tok::Sep) =>
            {
                let end = read_paths(&toks, k + 2, Vec::new(), line, in_pub_use, &mut out);
                k = end;
                continue;
            }
            Tok::Ident(s) if s == "super" && !prev_sep => {
                let mut path: Vec<String> = file_path.clone();
                path.extend(mods.iter().map(|m| m.0.clone()));
                let mut j = k;
                while matches!(toks.get(j), Some((Tok::Ident(x), _)) if x == "super")
                    && toks.get(j + 1).map(|x| &x.0) == Some(&Tok::Sep)
                {
                    path.pop();
                    j += 2;
                }
                if j > k {
                    let end = read_paths(&toks, j, path, line, in_pub_use, &mut out);
                    k = end;
                    continue;
                }
            }
            Tok::Ident(s)
                if is_mod
                    && mods.is_empty()
                    && !prev_sep
                    && (s == "self" || children.contains(s))
                    && toks.get(k + 1).map(|x| &x.0) == Some(&Tok::Sep) =>
            {
                let start = if s == "self" { k + 2 } else { k };
                let end = read_paths(&toks, start, file_path.clone(), line, in_pub_use, &mut out);
                k = end;
                continue;
            }
            Tok::Ident(s) if is_mod && !in_pub_use && !prev_sep => {
                // a bare name: counted when the folder's face re-exports it
                out.push(ModPath {
                    line,
                    path: Vec::new(),
                    bare: Some(s.clone()),
                    pub_use: false,
                });
            }
            _ => {}
        }
        k += 1;
    }
    out
}

/// The tokens without the items marked `#[cfg(test)]` (up to the end of the item's
/// `{ … }` block, or its `;`).
fn without_tests(toks: Vec<(Tok, usize)>) -> Vec<(Tok, usize)> {
    let id = |k: usize, s: &str| matches!(toks.get(k), Some((Tok::Ident(x), _)) if x == s);
    let ch = |k: usize, c: char| toks.get(k).map(|x| &x.0) == Some(&Tok::Other(c));
    let mut out = Vec::with_capacity(toks.len());
    let mut k = 0;
    while k < toks.len() {
        let attr = ch(k, '#')
            && ch(k + 1, '[')
            && id(k + 2, "cfg")
            && ch(k + 3, '(')
            && id(k + 4, "test")
            && ch(k + 5, ')')
            && ch(k + 6, ']');
        if !attr {
            out.push(toks[k].clone());
            k += 1;
            continue;
        }
        let mut j = k + 7;
        while j < toks.len() && toks[j].0 != Tok::Open && !ch(j, ';') {
            j += 1;
        }
        if j < toks.len() && toks[j].0 == Tok::Open {
            let mut d = 0usize;
            while j < toks.len() {
                match toks[j].0 {
                    Tok::Open => d += 1,
                    Tok::Close => {
                        d -= 1;
                        if d == 0 {
                            break;
                        }
                    }
                    _ => {}
                }
                j += 1;
            }
        }
        k = j + 1;
    }
    out
}

/// A path a file names ([`module_paths`]).
#[derive(Debug, Clone)]
struct ModPath {
    line: usize,
    /// From the crate root (the last segment the name, or its alias).
    path: Vec<String>,
    /// An unqualified name in a `mod.rs` (`path` empty).
    bare: Option<String>,
    /// Inside a `pub use` statement.
    pub_use: bool,
}

/// Read the path (or `{ … }` group of paths) starting at token `k` under `prefix`; push
/// each; returns the token after it.
fn read_paths(
    toks: &[(Tok, usize)],
    mut k: usize,
    mut prefix: Vec<String>,
    line: usize,
    pub_use: bool,
    out: &mut Vec<ModPath>,
) -> usize {
    loop {
        match toks.get(k).map(|x| &x.0) {
            Some(Tok::Ident(s)) if s == "self" && !prefix.is_empty() => {
                // `a::{self, …}`: `a` itself
                out.push(ModPath {
                    line,
                    path: prefix.clone(),
                    bare: None,
                    pub_use,
                });
                return k + 1;
            }
            Some(Tok::Ident(s)) => {
                prefix.push(s.clone());
                k += 1;
                if toks.get(k).map(|x| &x.0) == Some(&Tok::Sep) {
                    k += 1;
                    continue;
                }
                if matches!(toks.get(k), Some((Tok::Ident(a), _)) if a == "as")
                    && let Some((Tok::Ident(alias), _)) = toks.get(k + 1)
                {
                    // the name the path is known by here
                    let mut aliased = prefix.clone();
                    aliased.push(alias.clone());
                    out.push(ModPath {
                        line,
                        path: aliased,
                        bare: None,
                        pub_use,
                    });
                    return k + 2;
                }
                out.push(ModPath {
                    line,
                    path: prefix,
                    bare: None,
                    pub_use,
                });
                return k;
            }
            Some(Tok::Open) => {
                k += 1;
                loop {
                    match toks.get(k).map(|x| &x.0) {
                        Some(Tok::Close) => return k + 1,
                        Some(Tok::Comma) => k += 1,
                        None => return k,
                        _ => {
                            let l = toks[k].1;
                            k = read_paths(toks, k, prefix.clone(), l, pub_use, out);
                        }
                    }
                }
            }
            _ => {
                if !prefix.is_empty() {
                    out.push(ModPath {
                        line,
                        path: prefix,
                        bare: None,
                        pub_use,
                    });
                }
                return k;
            }
        }
    }
}

/// The parts of folder `dir` (its files without `.rs`, its sub-folders, and `mod`).
fn folder_parts(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            let name = p.file_name()?.to_string_lossy().into_owned();
            if p.is_dir() {
                Some(name)
            } else {
                name.strip_suffix(".rs").map(String::from)
            }
        })
        .collect();
    v.sort();
    v
}

/// The edges between the parts of the folder at module path `folder` (`src/<folder>`):
/// (from, to, where) for every file under it.
fn folder_edges(src: &Path, folder: &[String]) -> Vec<(String, String, String)> {
    let dir = src.join(folder.join("/"));
    let parts = folder_parts(&dir);
    let children: Vec<String> = parts.iter().filter(|p| *p != "mod").cloned().collect();
    let read = |p: &Path| std::fs::read_to_string(p).unwrap();
    // the folder's face: a name `mod.rs` re-exports → the part that defines it
    let mut face: std::collections::BTreeMap<String, String> = Default::default();
    let mod_rs = dir.join("mod.rs");
    let rel_of = |p: &Path| {
        p.strip_prefix(src)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/")
    };
    if mod_rs.is_file() {
        for mp in module_paths(&rel_of(&mod_rs), &read(&mod_rs), Some(&children)) {
            if mp.pub_use
                && mp.path.len() > folder.len() + 1
                && mp.path.starts_with(folder)
                && children.contains(&mp.path[folder.len()])
                && let Some(name) = mp.path.last()
            {
                face.insert(name.clone(), mp.path[folder.len()].clone());
            }
        }
    }
    let mut files = Vec::new();
    rust_files(&dir, &mut files);
    let mut edges = Vec::new();
    for f in files {
        let rel = rel_of(&f);
        let inside: Vec<&str> = rel.split('/').skip(folder.len()).collect();
        let part = if inside == ["mod.rs"] {
            "mod".to_string()
        } else {
            inside[0].trim_end_matches(".rs").to_string()
        };
        let face_of = (inside == ["mod.rs"]).then_some(children.as_slice());
        for mp in module_paths(&rel, &read(&f), face_of) {
            let target = match &mp.bare {
                Some(name) => match face.get(name) {
                    Some(p) => p.clone(),
                    None => continue,
                },
                None => {
                    if part == "mod" && mp.pub_use {
                        continue;
                    }
                    if mp.path.len() <= folder.len() || !mp.path.starts_with(folder) {
                        continue;
                    }
                    let next = &mp.path[folder.len()];
                    if children.contains(next) {
                        next.clone()
                    } else if let Some(p) = face.get(next) {
                        p.clone()
                    } else {
                        "mod".to_string()
                    }
                }
            };
            if target != part {
                edges.push((part.clone(), target, format!("src/{rel}:{}", mp.line)));
            }
        }
    }
    edges
}

/// A circle of imports among the edges (from, to, where), as the parts on it (the first
/// again at the end), if there is one.
fn circle(edges: &[(String, String, String)]) -> Option<Vec<String>> {
    let mut next: std::collections::BTreeMap<&str, std::collections::BTreeSet<&str>> =
        Default::default();
    for (a, b, _) in edges {
        next.entry(a.as_str()).or_default().insert(b.as_str());
    }
    // depth-first, each part's path from the start kept: a part met again on it closes a
    // circle
    fn walk<'a>(
        at: &'a str,
        next: &std::collections::BTreeMap<&'a str, std::collections::BTreeSet<&'a str>>,
        path: &mut Vec<&'a str>,
        done: &mut std::collections::BTreeSet<&'a str>,
    ) -> Option<Vec<String>> {
        if let Some(i) = path.iter().position(|p| *p == at) {
            let mut c: Vec<String> = path[i..].iter().map(|s| s.to_string()).collect();
            c.push(at.to_string());
            return Some(c);
        }
        if !done.insert(at) {
            return None;
        }
        path.push(at);
        for n in next.get(at).into_iter().flatten() {
            if let Some(c) = walk(n, next, path, done) {
                return Some(c);
            }
        }
        path.pop();
        None
    }
    let mut done = Default::default();
    for start in next.keys() {
        if let Some(c) = walk(start, &next, &mut Vec::new(), &mut done) {
            return Some(c);
        }
    }
    None
}

#[test]
fn no_two_parts_of_a_folder_import_each_other() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut folders: Vec<Vec<String>> = Vec::new();
    for top in ["study", "runner"] {
        let mut stack = vec![vec![top.to_string()]];
        while let Some(f) = stack.pop() {
            let dir = src.join(f.join("/"));
            for p in folder_parts(&dir) {
                if dir.join(&p).is_dir() {
                    let mut sub = f.clone();
                    sub.push(p);
                    stack.push(sub);
                }
            }
            folders.push(f);
        }
    }
    let mut failures = Vec::new();
    for folder in &folders {
        let edges = folder_edges(&src, folder);
        if let Some(circle) = circle(&edges) {
            failures.push(format!(
                "src/{}: the parts import each other in a circle: {}",
                folder.join("/"),
                circle.join(" → ")
            ));
        }
        let mut seen = std::collections::BTreeSet::new();
        for (a, b, at) in &edges {
            if a < b
                && let Some((_, _, back)) = edges.iter().find(|(x, y, _)| x == b && y == a)
                && seen.insert((a.clone(), b.clone()))
            {
                failures.push(format!(
                    "src/{}: {a} and {b} import each other ({at}; {back})",
                    folder.join("/")
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The folder check sees a circle through a sibling (`super::b`), through the folder's
/// face (`super::Y`, re-exported by `mod.rs` from `c`) and through `crate::` paths, and
/// not through a test module or the face's own `pub use` lines.
#[test]
fn folder_scanner_finds_circles() {
    let root = std::env::temp_dir().join(format!("wearwork-layers-{}", std::process::id()));
    let dir = root.join("study");
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, text: &str| std::fs::write(dir.join(name), text).unwrap();
    write(
        "mod.rs",
        "pub mod a;\npub mod b;\npub mod c;\npub use c::Y;\n",
    );
    write("a.rs", "use super::b::X;\n");
    write(
        "b.rs",
        "pub struct X;\n#[cfg(test)]\nmod tests { use crate::study::c::Z; }\n",
    );
    write("c.rs", "pub struct Y;\npub struct Z;\n");
    let folder = vec!["study".to_string()];
    assert!(circle(&folder_edges(&root, &folder)).is_none());
    // b → a: a pair
    write(
        "b.rs",
        "pub struct X;\nfn f() { let _ = crate::study::a::g; }\n",
    );
    assert_eq!(
        circle(&folder_edges(&root, &folder)),
        Some(vec!["a".into(), "b".into(), "a".into()])
    );
    // b → c (through the face) → a: a longer circle
    write("b.rs", "pub struct X;\nuse super::Y;\n");
    write("c.rs", "pub struct Y;\nuse super::a::W;\n");
    assert_eq!(
        circle(&folder_edges(&root, &folder)),
        Some(vec!["a".into(), "b".into(), "c".into(), "a".into()])
    );
    let _ = std::fs::remove_dir_all(&root);
}
