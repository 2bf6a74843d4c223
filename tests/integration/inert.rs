//! Reports that stay inert when shared (issue 28, findings 5, 7 and 16): a template is a
//! regular file inside the study's folder (no link out, no FIFO, bounded); `report DIR`
//! uses only the template the study names, and a study's own template is said to be one
//! on its page; Markdown shows no image and links only by an allow-list; every page
//! carries wearwork's Content-Security-Policy first in its head; `report --pdf` prints
//! with the network off, and a local HTTP server counting requests sees none (while the
//! same page without the policy and the flags would have been fetched from it).

use crate::support::{
    Scratch, StudyVariant, bad_input, bad_input_limited, chromium, fixture, fixture_path, ok, read,
    wearwork,
};
use std::io::{Read, Write};
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// The policy every page carries, as written in its `<meta>`.
const POLICY: &str = "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; style-src 'unsafe-inline'; base-uri 'none'; form-action 'none'\">";

/// What every page of wearwork starts with: its own head start, the policy first in it.
const PAGE_START: &str = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";

/// A study folder under `root` with `s.yaml` (tests/fixtures/report/custom.yaml, its
/// description replaced by `description` when given) naming `custom_templates`, whose
/// `report.html` is `template` (None: the folder is made, the file left to the test).
fn study_in(root: &Path, description: Option<&str>, template: Option<&str>) -> PathBuf {
    let dir = root.join("study");
    std::fs::create_dir_all(dir.join("custom_templates")).unwrap();
    let mut study = StudyVariant::of(fixture_path("report/custom.yaml"));
    if let Some(d) = description {
        study = study.map(|mut text| {
            let start = text.find("description: |\n").unwrap();
            let end = text.find("rig:\n").unwrap();
            let block: String = d.lines().map(|l| format!("  {l}\n")).collect();
            text.replace_range(start..end, &format!("description: |\n{block}"));
            text
        });
    }
    study.write_to(dir.join("s.yaml"));
    if let Some(t) = template {
        std::fs::write(dir.join("custom_templates/report.html"), t).unwrap();
    }
    dir.join("s.yaml")
}

/// `run STUDY --samples 8 --threads 2 --out OUT`.
fn run_args<'a>(study: &'a str, out: &'a str) -> [&'a str; 8] {
    [
        "run",
        study,
        "--samples",
        "8",
        "--threads",
        "2",
        "--out",
        out,
    ]
}

/// Finding 5: the template file itself is canonicalised: a `report.html` that is a link
/// out of the study's folder (to /etc/passwd, to a file beside the folder), a FIFO, a
/// folder, a file over 1 MiB are refused by `check` and `run` (exit 2, naming the file
/// and where it points; nothing written); a link to a file inside the folder is followed;
/// and a run folder's copy swapped for a link out is refused by `report DIR`.
#[cfg(unix)]
#[test]
fn a_template_file_must_be_a_regular_file_inside_the_study_folder() {
    let s = Scratch::new("inert-template-file");
    let outside = s.join("outside.html");
    std::fs::write(&outside, "<h1>SECRET-OUTSIDE {{ name }}</h1>").unwrap();
    let study = study_in(s.path(), None, None);
    let st = study.to_str().unwrap();
    let file = study.parent().unwrap().join("custom_templates/report.html");
    let out = s.at("out");
    let refused = |what: &str, needle: &[&str]| {
        for args in [vec!["check", st], run_args(st, &out).to_vec()] {
            let o = bad_input_limited(&args);
            assert!(
                o.stderr.contains("report.templates"),
                "{what}: {}",
                o.stderr
            );
            assert!(
                o.stderr.contains(&file.display().to_string()),
                "{what}: {}",
                o.stderr
            );
            for n in needle {
                assert!(o.stderr.contains(n), "{what}: no `{n}` in {}", o.stderr);
            }
            assert!(
                !Path::new(&out).exists(),
                "{what}: the refused run wrote {out}"
            );
        }
    };
    for target in [Path::new("/etc/passwd"), outside.as_path()] {
        std::os::unix::fs::symlink(target, &file).unwrap();
        let shown = target.canonicalize().unwrap().display().to_string();
        refused(
            "a link out",
            &["leads to", &shown, "outside the study's folder"],
        );
        std::fs::remove_file(&file).unwrap();
    }
    let fifo = Command::new("mkfifo").arg(&file).status().unwrap();
    assert!(fifo.success());
    refused("a FIFO", &["FIFO", "not a regular file"]);
    std::fs::remove_file(&file).unwrap();
    std::fs::create_dir(&file).unwrap();
    refused("a folder", &["a folder, not a regular file"]);
    std::fs::remove_dir(&file).unwrap();
    std::fs::write(&file, "x".repeat((1 << 20) + 1)).unwrap();
    refused("a large file", &["more than 1 MiB"]);
    // a link to a file inside the study's folder is a template like any other
    let inside = study.parent().unwrap().join("shared.html");
    std::fs::write(&inside, "<h1>INSIDE {{ name }}</h1>").unwrap();
    std::fs::remove_file(&file).unwrap();
    std::os::unix::fs::symlink(&inside, &file).unwrap();
    let html = {
        ok(&run_args(st, &out));
        read(s.join("out/index.html"))
    };
    assert!(html.contains("<h1>INSIDE report_custom</h1>"), "{html}");
    // the run folder's copy is read the same way by `report DIR`
    let copy = s.join("out/templates/report.html");
    assert!(
        !copy.is_symlink(),
        "the run folder keeps a copy, not the link"
    );
    std::fs::remove_file(&copy).unwrap();
    std::os::unix::fs::symlink(&outside, &copy).unwrap();
    let o = bad_input(&["report", &out]);
    assert!(o.stderr.contains("templates/report.html"), "{}", o.stderr);
    assert!(o.stderr.contains("outside the run folder"), "{}", o.stderr);
    assert_eq!(
        read(s.join("out/index.html")),
        html,
        "a refused report wrote the page"
    );
}

/// Finding 16: `report DIR` of a study that names no template ignores a
/// `templates/report.html` put into its folder (with a script): the page is the standard
/// report, byte for byte the one `run` wrote.
#[test]
fn report_dir_uses_only_the_template_the_study_names() {
    let s = Scratch::new("inert-planted-template");
    let out = s.at("out");
    let study = fixture("report/study.yaml");
    ok(&run_args(&study, &out));
    let first = read(s.join("out/index.html"));
    std::fs::create_dir_all(s.join("out/templates")).unwrap();
    std::fs::write(
        s.join("out/templates/report.html"),
        "<h1>PLANTED {{ name }}</h1><script>alert(1)</script>",
    )
    .unwrap();
    ok(&["report", &out]);
    let again = read(s.join("out/index.html"));
    assert!(
        !again.contains("PLANTED") && !again.contains("<script"),
        "{again}"
    );
    assert_eq!(first, again);
    // `merge` neither uses nor copies one planted in a shard's folder
    let mut shards = Vec::new();
    for i in 0..2 {
        let d = s.at(&format!("shard{i}"));
        let k = format!("{i}/2");
        ok(&["run", &study, "--samples", "8", "--shard", &k, "--out", &d]);
        shards.push(d);
    }
    std::fs::create_dir_all(s.join("shard0/templates")).unwrap();
    std::fs::copy(
        s.join("out/templates/report.html"),
        s.join("shard0/templates/report.html"),
    )
    .unwrap();
    let merged = s.at("merged");
    ok(&["merge", &shards[0], &shards[1], "--out", &merged]);
    let page = read(s.join("merged/index.html"));
    assert!(
        !page.contains("PLANTED") && !page.contains("<script"),
        "{page}"
    );
    assert!(!s.join("merged/templates").exists());
}

/// Finding 16: a study's own template (here with a script, no `<head>` and a second
/// `<html>`) renders, but its page says that it is not the standard report, naming the
/// file and its SHA-256, as the body's first element; the policy is in the head before
/// anything of the template's, also after `report DIR`; and in Chromium the template's
/// script does not run (it does when the policy line is taken out: the check can fail).
/// A template that writes `http-equiv` (a refresh would load another address when the
/// page is opened), literally or from values, is refused with exit 2.
#[test]
fn an_own_template_is_named_on_its_page_and_its_script_does_not_run() {
    let s = Scratch::new("inert-own-template");
    let template = "<html data-own=\"1\"><body><h1>OWN {{ name }}</h1>\n<script>document.documentElement.setAttribute('data-ran', 'yes')</script>\n<p onclick=\"x()\">{% for c in cases %}{{ c.name }}: {{ c.verdict }} {% endfor %}</p></body></html>\n";
    let study = study_in(s.path(), None, Some(template));
    let out = s.at("out");
    ok(&run_args(study.to_str().unwrap(), &out));
    let html = read(s.join("out/index.html"));
    let sha = wearwork::runner::store::sha256_hex(template.as_bytes());
    assert!(
        html.starts_with(&format!("{PAGE_START}{POLICY}\n")),
        "{html}"
    );
    let notice = html
        .find("<p id=\"wearwork-own-template\"")
        .expect("no notice");
    assert!(html[..notice].ends_with("</head>\n<body>\n"), "{html}");
    assert!(notice < html.find("<h1>OWN report_custom</h1>").unwrap());
    let words = &html[notice..html[notice..].find("</p>").unwrap() + notice];
    assert!(
        words.contains("Not the standard wearwork report")
            && words.contains("<code>custom_templates/report.html</code>")
            && words.contains(&format!("SHA-256 <code>{sha}</code>")),
        "{words}"
    );
    // `report DIR` renders the same page from the folder's copy, and `merge` of shards
    // keeps the template
    std::fs::remove_file(s.join("out/index.html")).unwrap();
    ok(&["report", &out]);
    assert_eq!(read(s.join("out/index.html")), html);
    let mut shards = Vec::new();
    for i in 0..2 {
        let d = s.at(&format!("shard{i}"));
        let k = format!("{i}/2");
        let st = study.to_str().unwrap();
        ok(&["run", st, "--samples", "8", "--shard", &k, "--out", &d]);
        shards.push(d);
    }
    let merged = s.at("merged");
    ok(&["merge", &shards[0], &shards[1], "--out", &merged]);
    let page = read(s.join("merged/index.html"));
    assert!(
        page.contains(&format!("SHA-256 <code>{sha}</code>")),
        "{page}"
    );
    // the browser: the script does not run with the policy, and runs without it
    if let Some(browser) =
        chromium("an_own_template_is_named_on_its_page_and_its_script_does_not_run")
    {
        let dom = dump_dom(&browser, &s.join("out/index.html"), &s.join("profile-1"));
        assert!(
            dom.contains("data-own=\"1\""),
            "the template was not rendered: {dom}"
        );
        assert!(
            !dom.contains("data-ran=\"yes\""),
            "the template's script ran: {dom}"
        );
        let body = dom.find("<body>").expect("no body") + "<body>".len();
        assert!(
            dom[body..]
                .trim_start()
                .starts_with("<p id=\"wearwork-own-template\""),
            "the notice is not the body's first element: {dom}"
        );
        let control = s.join("control.html");
        std::fs::write(&control, html.replace(POLICY, "")).unwrap();
        let dom = dump_dom(&browser, &control, &s.join("profile-2"));
        assert!(
            dom.contains("data-ran=\"yes\""),
            "the control's script did not run: {dom}"
        );
    }
    // http-equiv, written in the template or produced from values
    for (t, at) in [
        (
            "<p>x</p>\n<meta http-equiv=\"refresh\" content=\"0;url=http://127.0.0.1:9/\">{{ name }}",
            "custom_templates/report.html:2:7",
        ),
        (
            "<p>x</p>\n<meta {{ 'http-' ~ 'equiv' }}=refresh content=\"0;url=http://127.0.0.1:9/\">",
            "its output, line 2 column 7",
        ),
    ] {
        let s2 = Scratch::new("inert-own-template-refresh");
        let study = study_in(s2.path(), None, Some(t));
        let out = s2.at("out");
        let o = bad_input(&run_args(study.to_str().unwrap(), &out));
        assert!(o.stderr.contains(at), "{}", o.stderr);
        assert!(o.stderr.contains("http-equiv"), "{}", o.stderr);
    }
    // and <link>, which opens connections no policy stops
    let s3 = Scratch::new("inert-own-template-link");
    let study = study_in(
        s3.path(),
        None,
        Some("<LINK rel=preconnect href=\"http://127.0.0.1:9/\">{{ name }}"),
    );
    let o = bad_input(&["check", study.to_str().unwrap()]);
    assert!(
        o.stderr.contains("report.html:1:1: `<link`"),
        "{}",
        o.stderr
    );
}

/// Finding 7, Markdown: a description's images are never shown (each becomes
/// `[image not shown: ALT]`) and its links are kept only by the allow-list; every other
/// address is text. Every `src=` and `href=` of the whole page is then one wearwork
/// allows.
#[test]
fn markdown_shows_no_image_and_links_by_an_allow_list() {
    let s = Scratch::new("inert-markdown");
    let description = "Images: ![remote](http://127.0.0.1:9/x.png) ![local](file:///etc/hosts) ![relative](rig.png) ![data](data:image/png;base64,AAAA)\n\nKept: [web](https://example.org/a) [mail](mailto:lab@example.org) [samples](c1/samples.csv) [top](#study)\n\nText: [disk](file:///etc/passwd) [share](smb://server/share) [up](../../etc/passwd) [root](/etc/passwd) [host](//example.org/x) [js](JaVaScRiPt:alert(1)) [ent](&#106;avascript:alert(1)) [ws](<java\tscript:alert(1)>) [bs](\\\\server\\share) <file:///etc/shadow>";
    let study = study_in(s.path(), Some(description), None);
    // the standard template (the study's own is not the point here)
    StudyVariant::of(&study)
        .edit_all("report: {templates: custom_templates}\n", "")
        .write_to(&study);
    let out = s.at("out");
    ok(&run_args(study.to_str().unwrap(), &out));
    let html = read(s.join("out/index.html")).replace("&#x2f;", "/");
    assert!(!html.contains("<img"), "an image in the page");
    for alt in ["remote", "local", "relative", "data"] {
        assert!(html.contains(&format!("[image not shown: {alt}]")), "{alt}");
    }
    for href in [
        "https://example.org/a",
        "mailto:lab@example.org",
        "c1/samples.csv",
        "#study",
    ] {
        assert!(
            html.contains(&format!("href=\"{href}\"")),
            "{href} is not a link"
        );
    }
    for text in [
        "disk (file:///etc/passwd)",
        "share (smb://server/share)",
        "up (../../etc/passwd)",
        "root (/etc/passwd)",
        "host (//example.org/x)",
        "js (JaVaScRiPt:alert(1))",
        "ent (javascript:alert(1))",
        "file:///etc/shadow",
    ] {
        assert!(html.contains(text), "`{text}` is not shown as text");
    }
    // every address of the page is on the allow-list
    for attr in ["href=\"", "src=\""] {
        for (i, _) in html.match_indices(attr) {
            let v = &html[i + attr.len()..];
            let v = &v[..v.find('"').unwrap()];
            assert!(
                wearwork::report::markdown::link_allowed(v),
                "{attr}{v}\" in the page"
            );
            assert!(!v.starts_with("http") || attr == "href=\"", "{attr}{v}");
        }
    }
}

/// Finding 7: every HTML page wearwork writes — a run's report (standard and `report
/// DIR`), a comparison, a calibration page and the reports of its points — starts with
/// wearwork's head, the policy first in it.
#[test]
fn every_page_starts_with_the_policy() {
    let s = Scratch::new("inert-every-page");
    let out = s.at("run");
    ok(&run_args(&fixture("report/study.yaml"), &out));
    let cmp = s.at("compare");
    ok(&["compare", &out, &out, "--out", &cmp]);
    let cal_study = s.join("calibrate.yaml");
    StudyVariant::of(fixture_path("calibrate_g.yaml"))
        .edit_all("points: 32", "points: 2")
        .edit_all("values: [0.5, 1.0, 4.0]", "values: [1.0]")
        .write_to(&cal_study);
    let cal = s.at("calibrate");
    let o = wearwork(&[
        "calibrate",
        cal_study.to_str().unwrap(),
        "--out",
        &cal,
        "--threads",
        "2",
    ]);
    assert!(o.code.is_some_and(|c| c <= 1), "{}", o.describe());
    let mut pages = vec![
        s.join("run/index.html"),
        s.join("compare/index.html"),
        s.join("calibrate/index.html"),
        s.join("calibrate/joint/0000/seed-1/index.html"),
    ];
    ok(&["report", &out]);
    pages.push(s.join("run/index.html"));
    for p in pages {
        let html = read(&p);
        assert!(
            html.starts_with(&format!("{PAGE_START}{POLICY}\n")),
            "{} does not start with the policy: {}",
            p.display(),
            &html[..html.len().min(400)]
        );
        assert_eq!(html.matches("<head>").count(), 1, "{}", p.display());
    }
}

// ---------------------------------------------------------------------------------------
// the network test

/// A local HTTP server on a loopback port that counts what reaches it: every connection
/// (a preconnect sends no request) with its request line, answered `200` and closed.
struct Counter {
    port: u16,
    seen: Arc<Mutex<Vec<String>>>,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Counter {
    fn start() -> Counter {
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        listener.set_nonblocking(true).unwrap();
        let port = listener.local_addr().unwrap().port();
        let seen = Arc::new(Mutex::new(Vec::new()));
        let stop = Arc::new(AtomicBool::new(false));
        let (seen2, stop2) = (seen.clone(), stop.clone());
        let thread = std::thread::spawn(move || {
            while !stop2.load(Ordering::SeqCst) {
                match listener.accept() {
                    Ok((mut conn, _)) => {
                        let _ = conn.set_nonblocking(false);
                        let _ = conn.set_read_timeout(Some(Duration::from_millis(500)));
                        let mut buf = [0u8; 2048];
                        let n = conn.read(&mut buf).unwrap_or(0);
                        let text = String::from_utf8_lossy(&buf[..n]);
                        let line = text.lines().next().unwrap_or("").to_string();
                        seen2.lock().unwrap().push(if line.is_empty() {
                            "a connection without a request".to_string()
                        } else {
                            line
                        });
                        let _ = conn.write_all(
                            b"HTTP/1.1 200 OK\r\nContent-Length: 0\r\nConnection: close\r\n\r\n",
                        );
                    }
                    Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                        std::thread::sleep(Duration::from_millis(5))
                    }
                    Err(_) => break,
                }
            }
        });
        Counter {
            port,
            seen,
            stop,
            thread: Some(thread),
        }
    }

    /// What reached the server since the last call (after a moment for late requests).
    fn take(&self) -> Vec<String> {
        std::thread::sleep(Duration::from_millis(700));
        std::mem::take(&mut *self.seen.lock().unwrap())
    }
}

impl Drop for Counter {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The page opened as a reader would open it: an ordinary headless Chromium, network on,
/// the DOM once loaded.
fn dump_dom(browser: &Path, page: &Path, profile: &Path) -> String {
    let o = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--virtual-time-budget=3000",
            "--dump-dom",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("file://{}", page.display()))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A study's own template that refers to the server in every way a page can load
/// something: images (by address and by host name, srcset, picture), CSS `url()`
/// (stylesheet, style attribute, @import, @font-face), media, object, embed, scripts
/// (a file, fetch, an image made by script), SVG, an image button, a link; and the
/// study's Markdown an image and a link.
fn network_template(port: u16) -> String {
    let u = |p: &str| format!("http://127.0.0.1:{port}/{p}");
    format!(
        "<title>{{{{ title }}}}</title>
<style>
@import url({import});
@font-face {{ font-family: remote; src: url({font}); }}
body {{ background: url({bg}); font-family: remote, sans-serif; }}
</style>
<h1>{{{{ name }}}}</h1>
<img src=\"{img}\" alt=\"\"> <img src=\"http://localhost:{port}/by-name.png\" alt=\"\">
<img srcset=\"{srcset} 1x\" alt=\"\"> <picture><source srcset=\"{picture}\"><img alt=\"\"></picture>
<div style=\"background-image: url({styleattr}); width: 20px; height: 20px\">x</div>
<video poster=\"{poster}\" src=\"{video}\" autoplay muted></video> <audio src=\"{audio}\" autoplay></audio>
<object data=\"{object}\" width=\"20\" height=\"20\"></object> <embed src=\"{embed}\" width=\"20\" height=\"20\">
<script src=\"{script}\"></script>
<script>fetch(\"{fetch}\"); new Image().src = \"{scriptimg}\";</script>
<svg width=\"20\" height=\"20\"><image href=\"{svg}\" width=\"20\" height=\"20\"/></svg>
<input type=\"image\" src=\"{input}\" alt=\"x\"> <a href=\"{link}\">a link</a>
{{{{ description_html | safe }}}}
{{% for c in cases %}}<p>{{{{ c.name }}}}: {{{{ c.verdict }}}}</p>{{{{ c.pdf_svg | safe }}}}{{% endfor %}}
",
        import = u("import.css"),
        font = u("font.woff"),
        bg = u("background.png"),
        img = u("img.png"),
        srcset = u("srcset.png"),
        picture = u("picture.png"),
        styleattr = u("style-attribute.png"),
        poster = u("poster.png"),
        video = u("video.mp4"),
        audio = u("audio.mp3"),
        object = u("object.pdf"),
        embed = u("embed.swf"),
        script = u("script.js"),
        fetch = u("fetch"),
        scriptimg = u("script-image.png"),
        svg = u("svg-image.png"),
        input = u("input.png"),
        link = u("link"),
    )
}

/// Finding 7: `report --pdf` sends no request. A local server counts requests; a study
/// whose own template and Markdown refer to it in every way a page loads something is run
/// and printed with `report --pdf`: the server sees nothing. The page opened in an
/// ordinary Chromium (network on) loads nothing either (the policy). The controls show
/// that the test can fail: the same page without the policy, opened in that browser, is
/// fetched from the server; and printed through `report --pdf`'s browser flags
/// (`app::report::print_pdf`) it is not — with a preconnect link and a frame added, which
/// no policy stops.
#[test]
fn pdf_printing_sends_no_request() {
    let Some(browser) = chromium("pdf_printing_sends_no_request") else {
        return;
    };
    let server = Counter::start();
    let port = server.port;
    let s = Scratch::new("inert-pdf-network");
    let description = format!(
        "A remote image ![rig](http://127.0.0.1:{port}/markdown.png) and a [link](http://127.0.0.1:{port}/markdown-link)."
    );
    let study = study_in(s.path(), Some(&description), Some(&network_template(port)));
    let out = s.at("out");
    ok(&run_args(study.to_str().unwrap(), &out));
    assert_eq!(server.take(), Vec::<String>::new(), "the run itself");
    let pdf = s.at("report.pdf");
    let o = ok(&[
        "report",
        &out,
        "--pdf",
        &pdf,
        "--browser",
        browser.to_str().unwrap(),
    ]);
    assert!(o.stdout.starts_with("pdf: "), "{}", o.describe());
    assert!(std::fs::read(&pdf).unwrap().starts_with(b"%PDF-"));
    assert_eq!(
        server.take(),
        Vec::<String>::new(),
        "report --pdf reached the server"
    );
    // opened by a reader: the policy blocks every load
    let page = s.join("out/index.html");
    let dom = dump_dom(&browser, &page, &s.join("profile-reader"));
    assert!(dom.contains("<h1>report_custom</h1>"), "{dom}");
    assert_eq!(
        server.take(),
        Vec::<String>::new(),
        "the page opened in a browser"
    );
    // control: without the policy, an ordinary browser fetches from the server
    let html = read(&page);
    assert!(html.contains(POLICY));
    let bare = html.replace(POLICY, "");
    let control = s.join("control.html");
    std::fs::write(&control, &bare).unwrap();
    dump_dom(&browser, &control, &s.join("profile-control"));
    let seen = server.take();
    for p in ["/img.png", "/background.png", "/import.css", "/script.js"] {
        assert!(
            seen.iter().any(|l| l.contains(&format!("GET {p} "))),
            "the control did not fetch {p}: {seen:#?}"
        );
    }
    // control: the page without the policy, with what no policy stops, printed through
    // report --pdf's browser: nothing reaches the server
    let worse = bare.replacen(
        "<title>",
        &format!(
            "<link rel=\"preconnect\" href=\"http://127.0.0.1:{port}/preconnect\"><link rel=\"stylesheet\" href=\"http://127.0.0.1:{port}/sheet.css\"><iframe src=\"http://127.0.0.1:{port}/frame\"></iframe><title>"
        ),
        1,
    );
    let printed = s.join("control.pdf");
    wearwork::app::report::print_pdf(&browser, &worse, &printed, Duration::from_secs(60))
        .expect("the control page did not print");
    assert_eq!(
        server.take(),
        Vec::<String>::new(),
        "report --pdf's browser reached the server on a page without the policy"
    );
    // and that page does reach it in an ordinary browser
    let worse_page = s.join("control-worse.html");
    std::fs::write(&worse_page, &worse).unwrap();
    dump_dom(&browser, &worse_page, &s.join("profile-control-2"));
    let seen = server.take();
    assert!(
        seen.iter().any(|l| l.contains("GET /frame ")),
        "the second control did not load its frame: {seen:#?}"
    );
}
