//! `report --pdf`: the report printed to a PDF by a headless Chromium, found on PATH or
//! given, with a fresh profile and no network ([`OFFLINE`]), in its own process group,
//! stopped after the time allowed.

use super::super::AppError;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The browsers looked for on PATH, in order, when `--browser` is not given.
pub const BROWSERS: [&str; 4] = [
    "chromium",
    "chromium-browser",
    "google-chrome",
    "google-chrome-stable",
];

/// The browser to print with: `given` (which must exist), else the first of [`BROWSERS`]
/// on PATH. Not found is bad input (exit 2), with what was looked for.
pub fn find_browser(given: Option<&Path>) -> Result<PathBuf, AppError> {
    if let Some(p) = given {
        // a bare name is looked up on PATH, a path must exist
        if p.components().count() == 1
            && let Some(found) = on_path(&p.to_string_lossy())
        {
            return Ok(found);
        }
        if p.is_file() {
            return Ok(p.to_path_buf());
        }
        return Err(AppError::Unusable(format!(
            "--browser {}: no such file (give the path of a Chromium or Chrome executable, e.g. /usr/bin/chromium)",
            p.display()
        )));
    }
    BROWSERS.iter().find_map(|b| on_path(b)).ok_or_else(|| {
        AppError::Unusable(format!(
            "report --pdf needs a headless Chromium: none of {} is on PATH (install Chromium, e.g. Debian's `chromium` package, or name it with --browser PATH)",
            BROWSERS.join(", ")
        ))
    })
}

fn on_path(name: &str) -> Option<PathBuf> {
    let paths = std::env::var_os("PATH")?;
    std::env::split_paths(&paths)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

/// The browser's network turned off (docs/STUDY.md "Printing and sharing"): every host
/// name and address maps to nothing (`--host-resolver-rules`, which Chromium applies to IP
/// literals too), and every request goes to a proxy on the loopback discard port, where
/// nothing listens, loopback addresses included (Chromium would otherwise bypass a proxy
/// for them) — either alone keeps a page's requests in; and the browser's own traffic
/// (updates, sync, metrics, safe browsing, domain reliability, pings, QUIC) is off. The
/// page's own Content-Security-Policy refuses every load besides.
/// `tests/integration/inert.rs` prints a page without the policy that refers to a local
/// server in every way a page can load something, and the server sees no connection.
pub const OFFLINE: [&str; 14] = [
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--proxy-server=127.0.0.1:9",
    "--proxy-bypass-list=<-loopback>",
    "--disable-quic",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-domain-reliability",
    "--disable-client-side-phishing-detection",
    "--safebrowsing-disable-auto-update",
    "--disable-default-apps",
    "--metrics-recording-only",
    "--no-pings",
    "--disable-breakpad",
];

/// Print `html` to `pdf` with `browser` within `limit`, the network off ([`OFFLINE`]);
/// the PDF's page count. The file is checked like every single-file output
/// ([`super::super::outfile`]: never inside a run folder, never a link or a device, an existing
/// file only a PDF and only when forced — here never).
pub fn print_pdf(
    browser: &Path,
    html: &str,
    pdf: &Path,
    limit: Duration,
) -> Result<usize, AppError> {
    let target = super::super::outfile::Target {
        flag: "--pdf",
        path: pdf,
        kind: super::super::outfile::Kind::Pdf,
        force: false,
        inputs: &[],
    };
    super::super::outfile::check(&target)?;
    print_pdf_to(browser, html, &target, limit)
}

/// [`print_pdf`] to a target already checked.
pub(super) fn print_pdf_to(
    browser: &Path,
    html: &str,
    target: &super::super::outfile::Target,
    limit: Duration,
) -> Result<usize, AppError> {
    let tmp = tempfile::Builder::new()
        .prefix("wearwork-pdf-")
        .tempdir()
        .map_err(|e| AppError::Browser(format!("cannot create a temporary folder: {e}")))?;
    let page = tmp.path().join("report.html");
    std::fs::write(&page, html).map_err(|source| AppError::WriteFile {
        what: "page to print",
        path: page.clone(),
        source,
    })?;
    // the PDF is written beside the page, then moved: a failed print leaves no half file
    let printed = tmp.path().join("report.pdf");
    let log_path = tmp.path().join("browser.log");
    let log = std::fs::File::create(&log_path).map_err(|source| AppError::WriteFile {
        what: "browser log",
        path: log_path.clone(),
        source,
    })?;
    let log_err = log.try_clone().map_err(|source| AppError::WriteFile {
        what: "browser log",
        path: log_path.clone(),
        source,
    })?;
    let mut cmd = Command::new(browser);
    cmd.args(OFFLINE)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-extensions",
            "--no-pdf-header-footer",
        ])
        .arg(format!(
            "--user-data-dir={}",
            tmp.path().join("profile").display()
        ))
        .arg(format!("--print-to-pdf={}", printed.display()))
        .arg(file_url(&page))
        .stdin(Stdio::null())
        .stdout(Stdio::from(log))
        .stderr(Stdio::from(log_err));
    #[cfg(unix)]
    {
        use std::os::unix::process::CommandExt;
        // its own process group, so that a hung browser is stopped with its helpers
        cmd.process_group(0);
    }
    let mut child = cmd.spawn().map_err(|e| {
        AppError::Browser(format!(
            "cannot start the browser {}: {e}",
            browser.display()
        ))
    })?;
    let start = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break s,
            Ok(None) if start.elapsed() >= limit => {
                stop(&mut child);
                return Err(AppError::Browser(format!(
                    "the browser {} did not finish printing within {:.0} s and was stopped (a longer --timeout may help on a loaded machine)",
                    browser.display(),
                    limit.as_secs_f64()
                )));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => {
                stop(&mut child);
                return Err(AppError::Browser(format!(
                    "cannot wait for the browser {}: {e}",
                    browser.display()
                )));
            }
        }
    };
    #[cfg(unix)]
    {
        // helpers the browser left behind
        // SAFETY: kill(2) on our own child's process group; no memory is touched.
        unsafe {
            libc::kill(-(child.id() as i32), libc::SIGKILL);
        }
    }
    let tail = || {
        let text = std::fs::read_to_string(&log_path).unwrap_or_default();
        let lines: Vec<&str> = text.lines().rev().take(5).collect();
        lines.into_iter().rev().collect::<Vec<_>>().join("\n")
    };
    let bytes = std::fs::read(&printed).unwrap_or_default();
    if !status.success() || !bytes.starts_with(b"%PDF-") {
        return Err(AppError::Browser(format!(
            "the browser {} did not print the report ({status}{}); its last words:\n{}",
            browser.display(),
            if bytes.is_empty() {
                ", no PDF written"
            } else {
                ", not a PDF"
            },
            tail()
        )));
    }
    super::super::outfile::write(target, &bytes)?;
    Ok(count_pages(&bytes))
}

/// Stop a browser that hangs, with its process group.
fn stop(child: &mut std::process::Child) {
    #[cfg(unix)]
    // SAFETY: kill(2) on our own child's process group; no memory is touched.
    unsafe {
        libc::kill(-(child.id() as i32), libc::SIGKILL);
    }
    let _ = child.kill();
    let _ = child.wait();
}

/// `file://` URL of an absolute path, with the characters a URL cannot hold escaped.
fn file_url(p: &Path) -> String {
    let abs = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let mut s = String::from("file://");
    for b in abs.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/-_.~".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    s
}

/// The pages of a PDF: its `/Type /Page` objects (not `/Pages`), as Chromium writes them.
pub fn count_pages(pdf: &[u8]) -> usize {
    let needle = b"/Type /Page";
    pdf.windows(needle.len() + 1)
        .filter(|w| &w[..needle.len()] == needle && w[needle.len()] != b's')
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pages_are_counted_without_the_page_tree() {
        let pdf = b"%PDF-1.4\n1 0 obj <</Type /Pages /Kids [2 0 R 3 0 R]>>\n2 0 obj <</Type /Page\n/Parent 1 0 R>>\n3 0 obj <</Type /Page /Parent 1 0 R>>";
        assert_eq!(count_pages(pdf), 2);
    }

    #[test]
    fn file_urls_escape_what_a_url_cannot_hold() {
        assert_eq!(
            file_url(Path::new("/tmp/a b/r#1.html")),
            "file:///tmp/a%20b/r%231.html"
        );
    }

    #[test]
    fn a_missing_browser_is_named() {
        let e = find_browser(Some(Path::new("/nonexistent/chromium"))).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(
            e.to_string()
                .contains("--browser /nonexistent/chromium: no such file"),
            "{e}"
        );
    }
}
