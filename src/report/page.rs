//! The start of every HTML page wearwork writes (report, comparison, calibration), and the
//! page of a study's own template.
//!
//! Every page begins with wearwork's own bytes, before anything of a template's: the
//! doctype, `<html>`, `<head>`, the charset and the [`CONTENT_SECURITY_POLICY`] as a
//! `<meta>` (browsers apply a policy `<meta>` only in the head and only to what follows
//! it, so it comes first), and DNS prefetching turned off. A template's output follows
//! ([`standard`]). A study's own template ([`own`]) gets the head closed and the body
//! opened by wearwork too, with a notice that the page is not the standard one as the
//! body's first element: whatever the template writes — no `<head>`, a second `<head>` or
//! `<html>` (parse errors a browser ignores), a comment left open — cannot move the
//! policy out of the head or the notice out of the body. A second policy in a template
//! could only tighten this one (browsers enforce every policy), but templates may not
//! hold `http-equiv` at all (see [`crate::study::template::forbidden`]), which is checked
//! on the rendered output.

use super::ReportError;

/// The policy of every page: nothing is loaded (no script, no remote or local file, no
/// frame, font, connection or form target) but inline styles and `data:` images.
/// `default-src 'none'; img-src data:; style-src 'unsafe-inline'` as issue 28 asks, and
/// `base-uri 'none'; form-action 'none'`, which `default-src` does not cover: a `<base>`
/// would send every relative link (`samples.csv`) elsewhere, a form could post the page's
/// values.
pub const CONTENT_SECURITY_POLICY: &str = "default-src 'none'; img-src data:; style-src 'unsafe-inline'; base-uri 'none'; form-action 'none'";

/// The page's start, up to inside its `<head>`.
pub fn start() -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta http-equiv=\"Content-Security-Policy\" content=\"{CONTENT_SECURITY_POLICY}\">\n<meta http-equiv=\"x-dns-prefetch-control\" content=\"off\">\n"
    )
}

/// A page of one of wearwork's own templates: [`start`], then the template's output (which
/// goes on with the rest of the head).
pub fn standard(body: &str) -> String {
    let mut page = start();
    page.push_str(body);
    page
}

/// The page of a study's own template `named` (as the study names it, e.g.
/// `my_templates/report.html`; its text hashes to `sha256`): [`start`], the head closed,
/// the body opened with the notice that this is not the standard report, then the
/// template's output. Refused when the output holds an element or attribute that the
/// policy cannot make inert (a template can write one from values).
pub fn own(named: &str, sha256: &str, body: &str) -> Result<String, ReportError> {
    if let Some(f) = crate::study::template::forbidden(body) {
        return Err(ReportError::Template(format!(
            "the study's own report template {named}: its output, line {} column {}: `{}`: a report may not hold {}",
            f.line, f.column, f.what, f.why
        )));
    }
    let mut page = start();
    page.push_str(
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n</head>\n<body>\n",
    );
    page.push_str(&notice(named, sha256));
    page.push_str(body);
    Ok(page)
}

/// The notice at the top of a study's own template's page (its inline styles marked
/// important, so that a template's stylesheet does not hide it by display, visibility,
/// size or position).
pub fn notice(named: &str, sha256: &str) -> String {
    format!(
        "<p id=\"wearwork-own-template\" role=\"note\" style=\"{NOTICE_STYLE}\">Not the standard wearwork report: this page was rendered with the study's own template <code>{}</code> (kept in the run folder as <code>templates/report.html</code>, SHA-256 <code>{}</code>). What the page shows, and how, is that template's; the files beside it are wearwork's. Scripts and outside resources stay blocked.</p>\n",
        escape(named),
        escape(sha256)
    )
}

const NOTICE_STYLE: &str = "display:block !important; visibility:visible !important; opacity:1 !important; position:static !important; transform:none !important; filter:none !important; clip-path:none !important; width:auto !important; height:auto !important; max-height:none !important; overflow:visible !important; margin:0 0 1rem !important; padding:.6rem .9rem !important; border:2px solid #b58a00 !important; background:#fdf8e8 !important; color:#1d1d1f !important; font:600 16px/1.4 sans-serif !important; text-indent:0 !important; letter-spacing:normal !important; z-index:2147483647 !important";

/// Text for HTML (element content or a quoted attribute).
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_policy_comes_first_in_the_head() {
        let p = standard("<title>x</title></head><body>y</body></html>");
        let head = p.find("<head>").unwrap();
        let csp = p.find("Content-Security-Policy").unwrap();
        assert!(head < csp && csp < p.find("<title>").unwrap());
        assert!(p.starts_with("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset"));
    }

    #[test]
    fn an_own_template_gets_the_notice_and_no_forbidden_element() {
        let p = own("t/report.html", "abc", "<h1>x</h1>").unwrap();
        let body = p.find("<body>").unwrap();
        assert!(p.find("Content-Security-Policy").unwrap() < body);
        assert!(p[body..].starts_with("<body>\n<p id=\"wearwork-own-template\""));
        assert!(p.contains("<code>t/report.html</code>") && p.contains("<code>abc</code>"));
        let e = own(
            "t/report.html",
            "abc",
            "<p>\n<meta http-equiv=refresh content=0>",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("line 2 column 7") && e.contains("http-equiv"),
            "{e}"
        );
        assert!(notice("<b>&", "x").contains("<code>&lt;b&gt;&amp;</code>"));
    }

    #[test]
    fn wearworks_own_templates_hold_nothing_forbidden() {
        for t in [
            super::super::REPORT_TEMPLATE,
            super::super::compare::COMPARE_TEMPLATE,
            super::super::STYLESHEET,
        ] {
            assert_eq!(crate::study::template::forbidden(t), None);
            assert!(!t.contains("<!DOCTYPE") && !t.contains("<head>"));
        }
    }

    /// One stylesheet: the report's and the comparison's pages include it, and neither
    /// copies its rules.
    #[test]
    fn the_pages_share_one_stylesheet() {
        let first = super::super::STYLESHEET.lines().next().unwrap();
        for t in [
            super::super::REPORT_TEMPLATE,
            super::super::compare::COMPARE_TEMPLATE,
        ] {
            assert!(t.contains("{% include \"style.css\" %}"));
            assert!(!t.contains(first), "a copy of the stylesheet");
        }
    }
}
