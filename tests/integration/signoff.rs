//! Sign-off as a controlled document: the title page of a study with a `signoff:` block,
//! `sign` and `verify` (the manifest, the signing rules, hand edits caught), the print
//! stylesheet, and `report --pdf` through headless Chromium (page count, first-page text,
//! every page's identity, no page ending with a heading; a missing or hanging browser).

use crate::support::{
    Out, Scratch, StudyVariant, bad_input, chromium, fixture, ok, read, read_json, small, wearwork,
    wearwork_limited,
};
use std::fs;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The fixture study with a `signoff:` block (document WW-TEST-2026-001, revision B;
/// roles prepared, checked, approved — approved named `C. Approver`).
pub(crate) fn study() -> String {
    fixture("signoff/study.yaml")
}

/// A complete run of `study` into `out` (8 samples: a few seconds).
pub(crate) fn run(study: &str, out: &Path) {
    ok(&[
        "run",
        study,
        "--samples",
        "8",
        "--threads",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
}

pub(crate) fn sign(dir: &Path, role: &str, name: &str) -> Out {
    wearwork(&[
        "sign",
        dir.to_str().unwrap(),
        "--role",
        role,
        "--name",
        name,
    ])
}

pub(crate) fn verify(dir: &Path) -> Out {
    wearwork(&["verify", dir.to_str().unwrap()])
}

/// A refused signature: exit 2, the reason on stderr, and signoff.json and index.html
/// unchanged.
fn refused(dir: &Path, role: &str, name: &str, reason: &str) {
    let before = (
        fs::read(dir.join("signoff.json")).ok(),
        fs::read(dir.join("index.html")).unwrap(),
    );
    let o = bad_input(&[
        "sign",
        dir.to_str().unwrap(),
        "--role",
        role,
        "--name",
        name,
    ]);
    assert!(
        o.stderr.contains(reason),
        "expected `{reason}`: {}",
        o.describe()
    );
    let after = (
        fs::read(dir.join("signoff.json")).ok(),
        fs::read(dir.join("index.html")).unwrap(),
    );
    assert!(before == after, "a refused signature wrote the folder");
}

/// Change one byte of `file`: the first digit after the header line becomes another.
fn change_one_byte(file: &Path) {
    let mut b = fs::read(file).unwrap();
    let start = b.iter().position(|&c| c == b'\n').unwrap() + 1;
    let i = start + b[start..].iter().position(u8::is_ascii_digit).unwrap();
    b[i] = if b[i] == b'7' { b'8' } else { b'7' };
    fs::write(file, b).unwrap();
}

/// The acceptance path: sign → verify (0) → one byte of samples.csv changed →
/// verify (1, naming the file) → sign refused (2, naming the file).
#[test]
fn sign_verify_then_a_changed_byte_is_named_and_refused() {
    let s = Scratch::new("signoff-path");
    let dir = s.join("run");
    run(&study(), &dir);
    let o = ok(&[
        "sign",
        dir.to_str().unwrap(),
        "--role",
        "prepared",
        "--name",
        "A. Preparer",
        "--comment",
        "settings as planned",
    ]);
    assert!(
        o.stdout.starts_with(
            "signed: WW-TEST-2026-001 revision B, Prepared by (prepared) by A. Preparer at "
        ),
        "{}",
        o.stdout
    );
    let o = verify(&dir);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert!(o.stdout.contains("ok       c1/samples.csv"), "{}", o.stdout);
    assert!(o.stdout.contains("VERIFIED: "), "{}", o.stdout);
    // the record: format, covered files, ISO 8601 UTC time, the manifest of the inputs
    let rec = read_json(dir.join("signoff.json"));
    assert_eq!(rec["format"], 2);
    assert!(rec["covered"].as_str().unwrap().contains("index.html"));
    let sig = &rec["signatures"][0];
    let t = sig["time_utc"].as_str().unwrap();
    assert!(
        t.len() == 20 && &t[4..5] == "-" && &t[10..11] == "T" && t.ends_with('Z'),
        "{t}"
    );
    let manifest = sig["manifest"].as_object().unwrap();
    for f in [
        "study.yaml",
        "study-original.yaml",
        "summary.json",
        "provenance.json",
        "c1/samples.csv",
        "c1/run.json",
    ] {
        assert!(manifest.contains_key(f), "{f} not in the manifest");
    }
    for f in ["index.html", "signoff.json", ".wearwork.lock"] {
        assert!(!manifest.contains_key(f), "{f} in the manifest");
    }
    // one byte of the samples
    change_one_byte(&dir.join("c1/samples.csv"));
    let o = verify(&dir);
    assert_eq!(o.code, Some(1), "{}", o.describe());
    assert!(o.stdout.contains("CHANGED  c1/samples.csv"), "{}", o.stdout);
    assert!(o.stdout.contains("ok       summary.json"), "{}", o.stdout);
    assert!(
        o.stdout.contains("NOT VERIFIED: 1 difference"),
        "{}",
        o.stdout
    );
    refused(&dir, "checked", "B. Checker", "changed: c1/samples.csv");
}

/// The rules of signing: a declared role, in order, once, one person one role, the person
/// the block names; and the approval table filled as they sign.
#[test]
fn signing_rules_and_the_approval_table() {
    let s = Scratch::new("signoff-rules");
    let dir = s.join("run");
    run(&study(), &dir);
    let html = read(dir.join("index.html"));
    // unsigned: the title page, every role with an empty signature field for ink
    assert!(html.contains("id=\"title-page\""));
    assert!(html.contains("<b>WW-TEST-2026-001</b> · revision B"));
    assert!(html.contains("Suitability of the small rig&#x27;s drive settings"));
    assert!(html.contains("id=\"title-verdicts\""));
    assert!(html.contains(
        "<li class=\"inconclusive\"><b>c1</b>: <span class=\"word\">inconclusive</span>"
    ));
    for role in ["prepared", "checked", "approved"] {
        let row = format!("<tr class=\"unsigned\" id=\"approval-{role}\">");
        assert!(html.contains(&row), "{row}");
    }
    assert!(
        html.contains("<td class=\"sig\"></td>"),
        "an unsigned field holds text"
    );
    assert!(html.contains("Unsigned: none of the 3 roles"));
    assert!(html.contains(
        "<td class=\"l\">A</td><td class=\"l\">2026-11-02</td><td class=\"l\">First issue</td>"
    ));
    let o = verify(&dir);
    assert_eq!(
        o.code,
        Some(1),
        "an unsigned folder verified: {}",
        o.describe()
    );
    assert!(o.stdout.contains("nothing was signed"));

    refused(
        &dir,
        "reviewed",
        "A. Preparer",
        "role `reviewed` is not one the study's signoff block declares (it declares `prepared`, `checked`, `approved`)",
    );
    refused(
        &dir,
        "checked",
        "B. Checker",
        "role `checked` signs after `prepared`, which has not signed yet",
    );
    assert_eq!(sign(&dir, "prepared", "A. Preparer").code, Some(0));
    refused(
        &dir,
        "prepared",
        "D. Other",
        "role `prepared` is already signed (by A. Preparer",
    );
    refused(
        &dir,
        "checked",
        "  a.  PREPARER ",
        "A. Preparer already signed role `prepared` of this revision; one person does not sign two roles",
    );
    assert_eq!(sign(&dir, "checked", "B. Checker").code, Some(0));
    refused(
        &dir,
        "approved",
        "D. Other",
        "the study names C. Approver for role `approved`, not D. Other",
    );
    let o = ok(&[
        "sign",
        dir.to_str().unwrap(),
        "--role",
        "approved",
        "--name",
        "C. Approver",
        "--comment",
        "go <ahead>",
    ]);
    assert!(o.stdout.contains("(3 of 3 roles signed)"), "{}", o.stdout);
    let html = read(dir.join("index.html"));
    for (role, name) in [
        ("prepared", "A. Preparer"),
        ("checked", "B. Checker"),
        ("approved", "C. Approver"),
    ] {
        let row = format!("<tr class=\"signed\" id=\"approval-{role}\">");
        let at = html.find(&row).unwrap_or_else(|| panic!("{row}"));
        let tr = &html[at..at + html[at..].find("</tr>").unwrap()];
        assert!(tr.contains(name), "{tr}");
        assert!(tr.contains("manifest <code>"), "{tr}");
    }
    assert!(
        html.contains("“go &lt;ahead&gt;”"),
        "the comment is shown, escaped"
    );
    assert!(html.contains("Signed by every role (3 of 3)"));
    // each signature chains to the one before (the first to the record's header), holds
    // the hash of the report rendered with it, and the seal closes the record
    let rec = read_json(dir.join("signoff.json"));
    let sigs = rec["signatures"].as_array().unwrap();
    assert_eq!(sigs.len(), 3);
    for s in sigs {
        assert_eq!(s["previous_sha256"].as_str().unwrap().len(), 64);
        assert_eq!(s["report"]["sha256"].as_str().unwrap().len(), 64);
    }
    assert_eq!(
        sigs[2]["report"]["sha256"].as_str().unwrap(),
        wearwork::runner::store::sha256_hex(&fs::read(dir.join("index.html")).unwrap())
    );
    assert_eq!(rec["seal"]["signatures"], 3);
    let o = verify(&dir);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert!(
        o.stdout
            .contains("index.html is the report rendered again from the folder and signoff.json")
    );
    // `report DIR` on a signed folder keeps the signatures (the same bytes)
    let before = fs::read(dir.join("index.html")).unwrap();
    ok(&["report", dir.to_str().unwrap()]);
    assert!(
        before == fs::read(dir.join("index.html")).unwrap(),
        "report changed a signed report"
    );
    assert_eq!(verify(&dir).code, Some(0));
}

/// What `verify` catches besides the samples: a hand-edited report, a missing file, an
/// extra file, a signature edited in signoff.json.
#[test]
fn verify_catches_hand_edits_missing_and_extra_files() {
    let s = Scratch::new("signoff-edits");
    let dir = s.join("run");
    run(&study(), &dir);
    assert_eq!(sign(&dir, "prepared", "A. Preparer").code, Some(0));
    let copy = |name: &str| {
        let d = s.join(name);
        fs::create_dir_all(d.join("c1")).unwrap();
        for e in walk(&dir) {
            let rel = e.strip_prefix(&dir).unwrap();
            fs::create_dir_all(d.join(rel).parent().unwrap()).unwrap();
            fs::copy(&e, d.join(rel)).unwrap();
        }
        d
    };
    // the report edited by hand
    let d = copy("edited-report");
    let html = read(d.join("index.html")).replace("INCONCLUSIVE", "SUITABLE");
    fs::write(
        d.join("index.html"),
        html.replace("inconclusive", "suitable"),
    )
    .unwrap();
    let o = verify(&d);
    assert_eq!(o.code, Some(1), "{}", o.describe());
    assert!(
        o.stdout
            .contains("CHANGED  index.html: not the report rendered with signature 1"),
        "{}",
        o.stdout
    );
    assert!(
        o.stdout
            .contains("CHANGED  index.html: not the report rendered again"),
        "{}",
        o.stdout
    );
    // a file removed, a file added
    let d = copy("missing-extra");
    fs::remove_file(d.join("provenance.json")).unwrap();
    fs::write(d.join("c1").join("notes.txt"), "x").unwrap();
    let o = verify(&d);
    assert_eq!(o.code, Some(1), "{}", o.describe());
    assert!(
        o.stdout.contains("MISSING  provenance.json"),
        "{}",
        o.stdout
    );
    assert!(o.stdout.contains("EXTRA    c1/notes.txt"), "{}", o.stdout);
    refused(
        &d,
        "checked",
        "B. Checker",
        "missing: provenance.json; extra: c1/notes.txt",
    );
    // the signer's name edited in the record: the seal and the report rendered again
    // differ
    let d = copy("edited-record");
    let rec = read(d.join("signoff.json")).replace("A. Preparer", "Z. Someone");
    fs::write(d.join("signoff.json"), rec).unwrap();
    let o = verify(&d);
    assert_eq!(o.code, Some(1), "{}", o.describe());
    assert!(
        o.stdout
            .contains("BROKEN   signoff.json: the seal does not hold the hash of signature 1"),
        "{}",
        o.stdout
    );
    assert!(
        o.stdout
            .contains("CHANGED  index.html: not the report rendered again"),
        "{}",
        o.stdout
    );
    // the folder itself still verifies
    assert_eq!(verify(&dir).code, Some(0));
}

/// Every file under `dir`.
fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

/// A study without a `signoff:` block: no title page (the print identity is the study's
/// name), and signing is refused; a shard folder cannot be signed.
#[test]
fn without_a_block_no_title_page_and_no_signature() {
    let s = Scratch::new("signoff-none");
    let dir = s.join("run");
    run(&small(), &dir);
    let html = read(dir.join("index.html"));
    assert!(
        !html.contains("id=\"title-page\""),
        "a title page without a block"
    );
    assert!(html.contains("<div class=\"running-head\" aria-hidden=\"true\">small · study "));
    let o = bad_input(&[
        "sign",
        dir.to_str().unwrap(),
        "--role",
        "prepared",
        "--name",
        "A",
    ]);
    assert!(
        o.stderr.contains("has no `signoff:` block"),
        "{}",
        o.describe()
    );
    assert!(!dir.join("signoff.json").exists());
    // one shard of a run
    let shard = s.join("shard");
    ok(&[
        "run",
        &study(),
        "--samples",
        "8",
        "--threads",
        "1",
        "--shard",
        "0/2",
        "--out",
        shard.to_str().unwrap(),
    ]);
    let o = bad_input(&[
        "sign",
        shard.to_str().unwrap(),
        "--role",
        "prepared",
        "--name",
        "A",
    ]);
    assert!(
        o.stderr.contains("holds one shard of a run"),
        "{}",
        o.describe()
    );
}

/// The print stylesheet of the rendered report: A4 (or the block's letter) pages with the
/// identity and page numbers in the margin boxes and a running head, headings kept with
/// what follows, figures and tables not split, and each `.keep` box a heading with the
/// figure or table after it.
#[test]
fn print_stylesheet_keeps_headings_with_their_content() {
    let s = Scratch::new("signoff-print");
    let dir = s.join("run");
    run(&study(), &dir);
    let html = read(dir.join("index.html"));
    let css = &html[html.find("<style>").unwrap()..html.find("</style>").unwrap()];
    for rule in [
        "size: A4;",
        "@bottom-left { content: \"WW-TEST-2026-001 rev B · study ",
        "@bottom-right { content: \"page \" counter(page) \" of \" counter(pages);",
        "h1, h2, h3, h4 { break-after: avoid; page-break-after: avoid; }",
        ".keep, figure, table, tr, .badge, ul.verdicts li, section.title-page table { break-inside: avoid;",
        "section.title-page { break-after: page;",
        ".running-head { display: block; position: fixed;",
        "box-decoration-break: clone;",
    ] {
        assert!(css.contains(rule), "the print stylesheet lacks `{rule}`");
    }
    // every .keep box opens with a heading and holds a figure, a table or a list
    let mut boxes = 0;
    for (at, _) in html.match_indices("<div class=\"keep\">") {
        boxes += 1;
        let inner = html[at + 18..].trim_start();
        assert!(
            inner.starts_with("<h"),
            "a .keep box without a heading first: {}",
            &inner[..80]
        );
        let end = inner.find("</div>\n").unwrap_or(inner.len());
        let body = &inner[..end];
        assert!(
            ["<figure", "<table", "<ul", "<p"]
                .iter()
                .any(|t| body.contains(t)),
            "a .keep box with nothing after its heading: {}",
            &body[..body.len().min(200)]
        );
    }
    // title page (3) + per case: distribution, A/B/C motions, convergence
    assert!(boxes >= 5, "{boxes} .keep boxes");
    // a letter-size block: the page size follows
    let letter = StudyVariant::of(study())
        .edit_all("  revision: B\n", "  revision: B\n  paper: letter\n")
        .write(&s, "letter.yaml");
    let dir2 = s.join("run-letter");
    run(&letter, &dir2);
    assert!(read(dir2.join("index.html")).contains("size: letter;"));
}

// ---------------------------------------------------------------------------------------
// the PDF

/// A PDF as Chromium (Skia) writes it, read just enough to get each page's text: the
/// objects, the page tree in order, each page's content stream (FlateDecode), its fonts'
/// ToUnicode CMaps (bfchar and bfrange), and the glyph codes of its Tj/TJ strings
/// (two-byte codes of Type0 fonts). Returns the pages' texts and media boxes.
mod pdf {
    use std::collections::HashMap;

    pub struct Page {
        pub text: String,
        pub media_box: Vec<f64>,
    }

    fn find(h: &[u8], n: &[u8], from: usize) -> Option<usize> {
        h.get(from..)?
            .windows(n.len())
            .position(|w| w == n)
            .map(|i| i + from)
    }

    /// `N 0 obj … endobj` by object number.
    fn objects(d: &[u8]) -> HashMap<u32, &[u8]> {
        let mut out = HashMap::new();
        let mut i = 0;
        while let Some(j) = find(d, b" 0 obj", i) {
            let mut k = j;
            while k > 0 && d[k - 1].is_ascii_digit() {
                k -= 1;
            }
            let end = find(d, b"endobj", j).expect("an object without endobj");
            if let Ok(n) = std::str::from_utf8(&d[k..j]).unwrap_or("").parse() {
                out.insert(n, &d[j + 6..end]);
            }
            i = end;
        }
        out
    }

    /// The object number after `key` (`/Contents 6 0 R`).
    fn reference(o: &[u8], key: &[u8]) -> Option<u32> {
        let i = find(o, key, 0)? + key.len();
        let s = std::str::from_utf8(&o[i..]).ok()?;
        s.split_whitespace().next()?.parse().ok()
    }

    /// The decoded stream of an object.
    fn stream(o: &[u8]) -> Vec<u8> {
        let s = find(o, b"stream", 0).expect("no stream");
        let mut a = s + 6;
        while o[a] == b'\r' || o[a] == b'\n' {
            a += 1;
        }
        let e = find(o, b"endstream", a).expect("no endstream");
        let raw = &o[a..e];
        if find(&o[..s], b"/FlateDecode", 0).is_some() {
            miniz_oxide::inflate::decompress_to_vec_zlib(raw)
                .or_else(|_| miniz_oxide::inflate::decompress_to_vec_zlib(raw.trim_ascii_end()))
                .expect("a stream that does not inflate")
        } else {
            raw.to_vec()
        }
    }

    /// Hex strings `<…>` of a text.
    fn hexes(t: &str) -> Vec<u32> {
        let mut out = Vec::new();
        let mut rest = t;
        while let Some(i) = rest.find('<') {
            let j = rest[i..].find('>').unwrap() + i;
            out.push(u32::from_str_radix(&rest[i + 1..j], 16).unwrap_or(0));
            rest = &rest[j + 1..];
        }
        out
    }

    fn cmap(o: &[u8]) -> HashMap<u32, String> {
        let t = String::from_utf8_lossy(&stream(o)).into_owned();
        let mut m = HashMap::new();
        let utf16 = |h: &str| {
            let units: Vec<u16> = (0..h.len() / 4)
                .map(|k| u16::from_str_radix(&h[4 * k..4 * k + 4], 16).unwrap())
                .collect();
            String::from_utf16_lossy(&units)
        };
        for block in t.split("beginbfchar").skip(1) {
            let block = block.split("endbfchar").next().unwrap();
            let parts: Vec<&str> = block
                .split(['<', '>'])
                .filter(|s| !s.trim().is_empty())
                .collect();
            for pair in parts.chunks(2) {
                if let [a, b] = pair {
                    m.insert(u32::from_str_radix(a, 16).unwrap(), utf16(b));
                }
            }
        }
        for block in t.split("beginbfrange").skip(1) {
            let block = block.split("endbfrange").next().unwrap();
            for line in block.lines() {
                let h = hexes(line);
                if let [a, b, c] = h[..] {
                    for (k, g) in (a..=b).enumerate() {
                        m.insert(g, char::from_u32(c + k as u32).unwrap_or('?').to_string());
                    }
                }
            }
        }
        m
    }

    fn kids(objs: &HashMap<u32, &[u8]>, n: u32, out: &mut Vec<u32>) {
        let o = objs[&n];
        if find(o, b"/Type /Pages", 0).is_some() {
            let i = find(o, b"/Kids [", 0).unwrap() + 7;
            let j = find(o, b"]", i).unwrap();
            let list = String::from_utf8_lossy(&o[i..j]).into_owned();
            let nums: Vec<u32> = list
                .split_whitespace()
                .filter_map(|w| w.parse().ok())
                .collect();
            for k in nums.chunks(2) {
                kids(objs, k[0], out);
            }
        } else {
            out.push(n);
        }
    }

    pub fn pages(d: &[u8]) -> Vec<Page> {
        let objs = objects(d);
        let root = reference(d, b"/Root ").expect("no /Root");
        let tree = reference(objs[&root], b"/Pages ").expect("no /Pages");
        let mut list = Vec::new();
        kids(&objs, tree, &mut list);
        list.iter()
            .map(|&p| {
                let o = objs[&p];
                let mb = {
                    let i = find(o, b"/MediaBox [", 0).unwrap() + 11;
                    let j = find(o, b"]", i).unwrap();
                    String::from_utf8_lossy(&o[i..j])
                        .split_whitespace()
                        .map(|x| x.parse().unwrap())
                        .collect()
                };
                // the fonts of the page: /F4 4 0 R …
                let mut fonts: HashMap<String, HashMap<u32, String>> = HashMap::new();
                if let Some(i) = find(o, b"/Font <<", 0) {
                    let j = find(o, b">>", i).unwrap();
                    let spec = String::from_utf8_lossy(&o[i + 8..j]).into_owned();
                    let w: Vec<&str> = spec.split_whitespace().collect();
                    for c in w.chunks(4) {
                        if let [name, num, _, _] = c {
                            let f = objs[&num.parse::<u32>().unwrap()];
                            let map = reference(f, b"/ToUnicode ")
                                .map(|t| cmap(objs[&t]))
                                .unwrap_or_default();
                            fonts.insert(name.trim_start_matches('/').to_string(), map);
                        }
                    }
                }
                let content =
                    String::from_utf8_lossy(&stream(objs[&reference(o, b"/Contents ").unwrap()]))
                        .into_owned();
                let mut text = String::new();
                let mut font = String::new();
                let tokens: Vec<&str> = content.split_inclusive(['\n']).collect();
                for line in tokens {
                    let l = line.trim();
                    if l.ends_with(" Tf") {
                        font = l
                            .split_whitespace()
                            .next()
                            .unwrap()
                            .trim_start_matches('/')
                            .to_string();
                    } else if l.ends_with("Tj") || l.ends_with("TJ") {
                        let map = fonts.get(&font);
                        let mut rest = l;
                        while let Some(i) = rest.find('<') {
                            let j = rest[i..].find('>').unwrap() + i;
                            let h = &rest[i + 1..j];
                            for k in 0..h.len() / 4 {
                                let g = u32::from_str_radix(&h[4 * k..4 * k + 4], 16).unwrap();
                                text.push_str(
                                    map.and_then(|m| m.get(&g))
                                        .map(String::as_str)
                                        .unwrap_or("?"),
                                );
                            }
                            rest = &rest[j + 1..];
                        }
                        text.push(' ');
                    }
                }
                Page {
                    text,
                    media_box: mb,
                }
            })
            .collect()
    }
}

/// Text without any white space (the PDF places glyphs one by one).
fn squeeze(s: &str) -> String {
    s.chars().filter(|c| !c.is_whitespace()).collect()
}

/// The headings of the page as their text reads (tags stripped, entities decoded).
fn headings(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for level in ["<h1", "<h2", "<h3", "<h4"] {
        for (at, _) in html.match_indices(level) {
            let open = at + html[at..].find('>').unwrap() + 1;
            let close = open + html[open..].find("</h").unwrap();
            let mut text = String::new();
            let mut in_tag = false;
            for c in html[open..close].chars() {
                match c {
                    '<' => in_tag = true,
                    '>' => in_tag = false,
                    c if !in_tag => text.push(c),
                    _ => {}
                }
            }
            let text = text
                .replace("&amp;", "&")
                .replace("&#x27;", "'")
                .replace("&quot;", "\"")
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&#x2f;", "/");
            out.push(squeeze(&text));
        }
    }
    out
}

/// `report --pdf`: a PDF whose page count is the one printed, whose first page is the
/// title page (document, revision, approval table), every page of which carries the
/// document's identity and its page number, and none of whose pages ends with a heading;
/// `--paper letter` prints on US Letter.
#[test]
fn pdf_title_page_identity_on_every_page_and_headings_kept() {
    let Some(browser) = chromium("pdf_title_page_identity_on_every_page_and_headings_kept") else {
        return;
    };
    let s = Scratch::new("signoff-pdf");
    let dir = s.join("run");
    run(&study(), &dir);
    assert_eq!(sign(&dir, "prepared", "A. Preparer").code, Some(0));
    let before: Vec<(PathBuf, Vec<u8>)> = walk(&dir)
        .into_iter()
        .map(|p| {
            let b = fs::read(&p).unwrap();
            (p, b)
        })
        .collect();
    let file = s.join("report.pdf");
    let o = wearwork_limited(
        &[
            "report",
            dir.to_str().unwrap(),
            "--pdf",
            file.to_str().unwrap(),
            "--browser",
            browser.to_str().unwrap(),
        ],
        Duration::from_secs(120),
    );
    assert_eq!(o.code, Some(0), "{}", o.describe());
    // the run folder is not written by --pdf (the signed folder still verifies)
    for (p, b) in &before {
        assert!(fs::read(p).unwrap() == *b, "--pdf changed {}", p.display());
    }
    let bytes = fs::read(&file).unwrap();
    let pages = pdf::pages(&bytes);
    let n = pages.len();
    assert!(
        o.stdout.contains(&format!("({n} pages)")),
        "{} vs {n} pages",
        o.stdout
    );
    assert!(n >= 4, "{n} pages");
    // A4 in points
    let mb = &pages[0].media_box;
    assert!(
        (mb[2] - 595.0).abs() < 1.5 && (mb[3] - 842.0).abs() < 1.5,
        "{mb:?}"
    );
    // the first page is the title page
    let first = squeeze(&pages[0].text);
    for t in [
        "WW-TEST-2026-001",
        "revisionB",
        "Suitabilityofthesmallrig'sdrivesettings",
        "Verdicts",
        "c1:INCONCLUSIVE",
        "Approval",
        "PreparedbyA.Preparer",
        "Checkedby",
        "ApprovedbyC.Approver",
        "Revisionhistory",
        "Firstissue",
    ] {
        assert!(first.contains(t), "page 1 lacks `{t}`: {first}");
    }
    let html = read(dir.join("index.html"));
    let heads = headings(&html);
    let identity = squeeze("WW-TEST-2026-001 rev B · study ");
    for (k, p) in pages.iter().enumerate() {
        let t = squeeze(&p.text);
        let number = format!("page{}of{n}", k + 1);
        assert!(t.contains(&number), "page {} lacks `{number}`", k + 1);
        // the margin box and the running head: twice on every page
        assert!(
            t.matches(&identity).count() >= 2,
            "page {} lacks its identity twice: {t}",
            k + 1
        );
        // the page's own text, without its margin and running head
        let mut body = t.replace(&number, "");
        while let Some(i) = body.find(&identity) {
            let end = i + identity.len() + 12.min(body.len() - i - identity.len());
            body.replace_range(i..end, "");
        }
        for h in &heads {
            assert!(
                h.is_empty() || !body.ends_with(h.as_str()),
                "page {} ends with the heading `{h}`",
                k + 1
            );
        }
    }
    // US Letter on request
    let letter = s.join("letter.pdf");
    let o = wearwork_limited(
        &[
            "report",
            dir.to_str().unwrap(),
            "--pdf",
            letter.to_str().unwrap(),
            "--browser",
            browser.to_str().unwrap(),
            "--paper",
            "letter",
        ],
        Duration::from_secs(120),
    );
    assert_eq!(o.code, Some(0), "{}", o.describe());
    let mb = pdf::pages(&fs::read(&letter).unwrap())[0].media_box.clone();
    assert!(
        (mb[2] - 612.0).abs() < 1.5 && (mb[3] - 792.0).abs() < 1.5,
        "{mb:?}"
    );
}

/// A browser that is not there is named (exit 2); one that hangs is stopped after
/// `--timeout` (exit 1, within a bounded time); one that prints nothing is an error.
#[test]
fn pdf_without_a_working_browser_is_a_clear_error() {
    let s = Scratch::new("signoff-pdf-errors");
    let dir = s.join("run");
    run(&small(), &dir);
    let file = s.join("r.pdf");
    let d = dir.to_str().unwrap();
    let f = file.to_str().unwrap();
    let o = bad_input(&[
        "report",
        d,
        "--pdf",
        f,
        "--browser",
        "/nonexistent/chromium",
    ]);
    assert!(
        o.stderr
            .contains("--browser /nonexistent/chromium: no such file"),
        "{}",
        o.describe()
    );
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let script = |name: &str, body: &str| {
            let p = s.join(name);
            fs::write(&p, format!("#!/bin/sh\n{body}\n")).unwrap();
            fs::set_permissions(&p, fs::Permissions::from_mode(0o755)).unwrap();
            p
        };
        let hang = script("hang.sh", "sleep 30");
        let t0 = Instant::now();
        let o = wearwork_limited(
            &[
                "report",
                d,
                "--pdf",
                f,
                "--browser",
                hang.to_str().unwrap(),
                "--timeout",
                "1",
            ],
            Duration::from_secs(20),
        );
        assert_eq!(o.code, Some(1), "{}", o.describe());
        assert!(
            o.stderr
                .contains("did not finish printing within 1 s and was stopped"),
            "{}",
            o.describe()
        );
        assert!(t0.elapsed() < Duration::from_secs(15), "{:?}", t0.elapsed());
        let silent = script("silent.sh", "echo no printer here >&2; exit 0");
        let o = wearwork(&[
            "report",
            d,
            "--pdf",
            f,
            "--browser",
            silent.to_str().unwrap(),
        ]);
        assert_eq!(o.code, Some(1), "{}", o.describe());
        assert!(
            o.stderr.contains("did not print the report") && o.stderr.contains("no printer here"),
            "{}",
            o.describe()
        );
        assert!(!file.exists(), "a failed print left {}", file.display());
    }
}
