//! The README and docs/ stay true (issue 29, point 8): the README fits on a screen and
//! lists every dependency with its reason; every relative link of README.md, ARCHITECTURE.md
//! and docs/*.md points to a file that exists (and to a heading of it, for `#anchor`
//! links); the screenshot is small; and the `check` outputs the README and docs/CLI.md
//! quote are what the binary prints today.

use crate::support::{ROOT, Scratch, ok, read};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The most lines the README may have (issue 29: "at most 300").
const README_MAX_LINES: usize = 300;

/// The Markdown files whose links are checked.
fn markdown_files() -> Vec<PathBuf> {
    let mut files = vec![
        Path::new(ROOT).join("README.md"),
        Path::new(ROOT).join("ARCHITECTURE.md"),
    ];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    files
}

/// GitHub's anchor of a heading: lower case, letters, digits, `-` and `_` kept, spaces
/// turned into `-`, everything else dropped.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a Markdown text's headings (outside fenced blocks).
fn anchors(text: &str) -> BTreeSet<String> {
    let mut fenced = false;
    let mut out = BTreeSet::new();
    for line in text.lines() {
        if line.starts_with("```") {
            fenced = !fenced;
        } else if !fenced && line.starts_with('#') {
            out.insert(anchor(line.trim_start_matches('#')));
        }
    }
    out
}

/// The targets of the inline links `[text](target)` of a Markdown text, outside code.
fn links(text: &str) -> Vec<String> {
    let mut fenced = false;
    let mut out = Vec::new();
    for line in text.lines() {
        if line.starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        // code spans hold examples, not links
        let prose: String = line.split('`').step_by(2).collect::<Vec<_>>().join(" ");
        let mut rest = prose.as_str();
        while let Some(i) = rest.find("](") {
            let tail = &rest[i + 2..];
            let Some(j) = tail.find(')') else { break };
            out.push(tail[..j].to_string());
            rest = &tail[j..];
        }
    }
    out
}

#[test]
fn the_readme_fits_on_a_screen_and_keeps_its_two_commands() {
    let readme = read(Path::new(ROOT).join("README.md"));
    let n = readme.lines().count();
    assert!(
        n <= README_MAX_LINES,
        "README.md has {n} lines, more than {README_MAX_LINES}: move reference text to docs/"
    );
    for want in [
        "cargo run --release",
        "cargo test --release",
        "cargo install --path .",
        "## What the model does not cover today",
        "docs/images/report.png",
    ] {
        assert!(readme.contains(want), "README.md lost `{want}`");
    }
}

/// Every dependency of Cargo.toml (normal, per target, dev) has its row in the README's
/// dependency table, and the table names no crate Cargo.toml does not have.
#[test]
fn the_readme_lists_every_dependency_with_its_reason() {
    let cargo = read(Path::new(ROOT).join("Cargo.toml"));
    let mut deps = BTreeSet::new();
    let mut in_deps = false;
    for line in cargo.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            in_deps = line.ends_with("dependencies]");
        } else if in_deps
            && !line.starts_with('#')
            && let Some((name, _)) = line.split_once('=')
        {
            deps.insert(name.trim().to_string());
        }
    }
    assert!(
        deps.contains("clap") && deps.contains("miniz_oxide"),
        "{deps:?}"
    );
    let readme = read(Path::new(ROOT).join("README.md"));
    let table = readme
        .split("## Dependencies")
        .nth(1)
        .expect("no `## Dependencies` section in README.md");
    let mut listed = BTreeSet::new();
    for row in table.lines().filter(|l| l.starts_with("| ")) {
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        let (names, why) = (cells[1], cells[2]);
        if names == "crate" {
            continue;
        }
        assert!(
            why.split_whitespace().count() >= 3,
            "no reason for `{names}`"
        );
        for name in names.split(',') {
            let name = name.split_whitespace().next().unwrap();
            listed.insert(name.to_string());
        }
    }
    let missing: Vec<&String> = deps.difference(&listed).collect();
    let extra: Vec<&String> = listed.difference(&deps).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "README's dependency table: missing {missing:?}, not in Cargo.toml {extra:?}"
    );
}

/// Every relative link of `files` whose file or heading does not exist, one line each.
fn broken_links(files: &[PathBuf]) -> Vec<String> {
    let mut broken = Vec::new();
    for file in files {
        let text = read(file);
        for target in links(&text) {
            // a web address, or not a path at all (`γ^[7](t)` in an equation)
            let path_like = target.contains(['/', '.', '#']);
            if target.contains("://") || target.starts_with("mailto:") || !path_like {
                continue;
            }
            let (path, fragment) = match target.split_once('#') {
                Some((p, f)) => (p, Some(f)),
                None => (target.as_str(), None),
            };
            let dest = if path.is_empty() {
                file.clone()
            } else {
                file.parent().unwrap().join(path)
            };
            if !dest.exists() {
                broken.push(format!("{}: {target} (no such file)", file.display()));
            } else if let Some(f) = fragment {
                let md = dest.extension().is_some_and(|e| e == "md");
                if md && !anchors(&read(&dest)).contains(f) {
                    broken.push(format!("{}: {target} (no such heading)", file.display()));
                }
            }
        }
    }
    broken
}

#[test]
fn every_relative_link_of_the_docs_resolves() {
    let broken = broken_links(&markdown_files());
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

#[test]
fn the_screenshot_is_a_small_png() {
    let png = std::fs::read(Path::new(ROOT).join("docs/images/report.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "not a PNG");
    assert!(
        png.len() < 200_000,
        "{} bytes: crop or shrink it",
        png.len()
    );
}

/// The indented lines of the `text` block that follows `marker` in `doc`.
fn quoted_block<'a>(doc: &'a str, marker: &str) -> &'a str {
    let at = doc.find(marker).unwrap_or_else(|| panic!("no `{marker}`"));
    let start = at + doc[at..].find("```text\n").expect("no ```text block") + "```text\n".len();
    let end = start + doc[start..].find("```").unwrap();
    &doc[start..end]
}

/// What the README and docs/CLI.md quote of `check` is what `check` prints: the study
/// `init` writes (README) and the embedded paper study (docs/CLI.md).
#[test]
fn the_quoted_check_outputs_are_the_binarys() {
    let t = Scratch::new("docs-check");
    let study = t.at("study.yaml");
    ok(&["init", "--out", &study]);
    let printed = ok(&["check", &study]).stdout;
    let readme = read(Path::new(ROOT).join("README.md"));
    let quoted = quoted_block(&readme, "`check` of the study `init` writes prints");
    assert_eq!(printed.replace(&study, "study.yaml"), quoted);
    let cli = read(Path::new(ROOT).join("docs/CLI.md"));
    let quoted = quoted_block(&cli, "For the paper study:");
    assert_eq!(ok(&["check"]).stdout, quoted);
}

#[test]
fn the_link_checker_finds_a_broken_link() {
    assert_eq!(
        anchor("`--set`: changing a study from the command line"),
        "--set-changing-a-study-from-the-command-line"
    );
    assert_eq!(
        anchor("Choosing a step for a study: `check --dt-check`"),
        "choosing-a-step-for-a-study-check---dt-check"
    );
    assert_eq!(
        links("see [a](docs/A.md#x) and `[b](c)` and [d](http://e)"),
        ["docs/A.md#x", "http://e"]
    );
    // a link to a file that is not there, and to a heading that is not there, are found
    let t = Scratch::new("docs-links");
    let a = t.join("a.md");
    std::fs::write(
        &a,
        "# Top\n[x](b.md) [y](#top) [z](#nowhere) [w](a.md#top)\n",
    )
    .unwrap();
    let broken = broken_links(std::slice::from_ref(&a));
    let at = a.display();
    assert_eq!(
        broken,
        [
            format!("{at}: b.md (no such file)"),
            format!("{at}: #nowhere (no such heading)")
        ]
    );
    assert!(anchors("# T\n```\n# not a heading\n```\n## Exit codes\n").contains("exit-codes"));
}
