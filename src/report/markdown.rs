//! Narrative text of a study (Markdown) rendered so that the report stays inert: raw HTML
//! in the text is shown as text, never passed through; images are never shown (a report
//! loads nothing: an image becomes the words `[image not shown: ALT]`); a link is kept
//! only when its address is on an allow-list ([`link_allowed`]: `http:`, `https:`,
//! `mailto:`, a `#fragment`, a relative path that stays inside the run folder), and any
//! other becomes its text followed by its address in parentheses, as text.

use pulldown_cmark::{CowStr, Event, LinkType, Options, Parser, Tag, TagEnd, html};

/// Markdown → HTML: raw HTML blocks and inline HTML escaped, images dropped (their alt
/// text shown, marked as an image not shown), links by [`link_allowed`].
pub fn to_html(text: &str) -> String {
    let events: Vec<Event> =
        Parser::new_ext(text, Options::ENABLE_TABLES | Options::ENABLE_STRIKETHROUGH).collect();
    let mut out_events: Vec<Event> = Vec::with_capacity(events.len());
    // for each open link: whether it is kept, its address, and its text so far
    let mut links: Vec<(bool, String, String)> = Vec::new();
    // for each open image: where its words start in the output
    let mut images: Vec<usize> = Vec::new();
    for ev in events {
        match ev {
            Event::Html(s) | Event::InlineHtml(s) => push_text(&mut out_events, &mut links, s),
            Event::Start(Tag::Image { .. }) => {
                images.push(out_events.len());
                push_text(&mut out_events, &mut links, "[image not shown: ".into());
            }
            Event::End(TagEnd::Image) => match images.pop() {
                // no alt text
                Some(at) if at + 1 == out_events.len() => {
                    out_events[at] = Event::Text("[image not shown]".into())
                }
                _ => push_text(&mut out_events, &mut links, "]".into()),
            },
            Event::Start(Tag::Link {
                link_type,
                dest_url,
                title,
                id,
            }) => {
                // an e-mail autolink (`<a@b.org>`) is written as mailto: by the renderer
                let kept = link_type == LinkType::Email || link_allowed(&dest_url);
                links.push((kept, dest_url.to_string(), String::new()));
                if kept {
                    out_events.push(Event::Start(Tag::Link {
                        link_type,
                        dest_url,
                        title,
                        id,
                    }));
                }
            }
            Event::End(TagEnd::Link) => {
                let Some((kept, url, label)) = links.pop() else {
                    continue;
                };
                if kept {
                    out_events.push(Event::End(TagEnd::Link));
                } else if label.trim() != url {
                    push_text(&mut out_events, &mut links, format!(" ({url})").into());
                }
            }
            Event::Text(s) => push_text(&mut out_events, &mut links, s),
            Event::Code(s) => {
                if let Some(l) = links.last_mut() {
                    l.2.push_str(&s);
                }
                out_events.push(Event::Code(s));
            }
            other => out_events.push(other),
        }
    }
    let mut out = String::new();
    html::push_html(&mut out, out_events.into_iter());
    out
}

/// Text into the output (and into the label of the link it is in).
fn push_text<'a>(out: &mut Vec<Event<'a>>, links: &mut [(bool, String, String)], s: CowStr<'a>) {
    if let Some(l) = links.last_mut() {
        l.2.push_str(&s);
    }
    out.push(Event::Text(s));
}

/// Whether a Markdown link to `url` is kept as a link: an allow-list, on the address as
/// the browser will read it (Markdown's entities and backslash escapes already decoded).
///
/// - `http:`, `https:`, `mailto:` (scheme in any case);
/// - a `#fragment` (a place in the report), a `?query`;
/// - a relative path (`c1/samples.csv`, `./notes.txt`) whose `..` segments (also
///   `%2e%2e`) never climb above the report's folder and whose first segment holds no `:`.
///
/// Refused, whatever follows: any other scheme (`javascript:`, `data:`, `file:`, `smb:`,
/// `ftp:`, …), an absolute path (`/etc/passwd`) or a protocol-relative `//host`, and any
/// address holding white space, a control character, a backslash or `|` (browsers drop
/// tabs and newlines from an address and read `\` as `/`, and `C|` as a drive letter).
pub fn link_allowed(url: &str) -> bool {
    if url.is_empty()
        || url
            .chars()
            .any(|c| c.is_control() || c.is_whitespace() || c == '\\' || c == '|')
    {
        return false;
    }
    if let Some(scheme) = scheme(url) {
        return matches!(
            scheme.to_ascii_lowercase().as_str(),
            "http" | "https" | "mailto"
        );
    }
    if url.starts_with('#') || url.starts_with('?') {
        return true;
    }
    if url.starts_with('/') {
        return false;
    }
    let path = &url[..url.find(['?', '#']).unwrap_or(url.len())];
    if path
        .split('/')
        .next()
        .is_some_and(|first| first.contains(':'))
    {
        return false;
    }
    let mut depth = 0usize;
    for segment in path.split('/') {
        match segment.to_ascii_lowercase().replace("%2e", ".").as_str() {
            ".." => match depth.checked_sub(1) {
                Some(d) => depth = d,
                None => return false,
            },
            "." | "" => {}
            _ => depth += 1,
        }
    }
    true
}

/// The scheme of an absolute URL, as the URL standard reads it: an ASCII letter, then
/// letters, digits, `+`, `-`, `.`, up to a `:`.
fn scheme(url: &str) -> Option<&str> {
    let end = url.find(':')?;
    let s = &url[..end];
    let mut chars = s.chars();
    let first = chars.next()?;
    (first.is_ascii_alphabetic()
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.')))
    .then_some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raw_html_is_escaped() {
        let h = to_html("Hello <script>alert(1)</script> **bold**\n\n<div onclick=x>y</div>\n");
        assert!(!h.contains("<script>"), "{h}");
        assert!(!h.contains("<div"), "{h}");
        assert!(h.contains("&lt;script&gt;"));
        assert!(h.contains("<strong>bold</strong>"));
    }

    #[test]
    fn javascript_links_are_dropped() {
        let h = to_html("[x](javascript:alert(1)) [y](https://example.org)");
        assert!(!h.contains("href=\"javascript:"), "{h}");
        assert!(h.contains("<a href=\"https://example.org\">y</a>"), "{h}");
    }

    /// Every address is either a link whose href is exactly on the allow-list, or text.
    #[test]
    fn links_by_an_allow_list() {
        let kept = [
            "http://example.org/a?b=c#d",
            "HTTPS://EXAMPLE.ORG",
            "HtTp://example.org",
            "mailto:lab@example.org",
            "#case-c1",
            "?x=1",
            "c1/samples.csv",
            "./notes.txt",
            "a/../b.txt",
            "a/b/../../c.txt",
            "summary.json#top",
            "javascript%3Aalert(1)",
        ];
        for u in kept {
            assert!(link_allowed(u), "{u} should be kept");
        }
        let refused = [
            "javascript:alert(1)",
            "JAVASCRIPT:alert(1)",
            "JaVaScRiPt:alert(1)",
            "data:text/html,<script>alert(1)</script>",
            "vbscript:msgbox",
            "file:///etc/passwd",
            "FILE:///etc/passwd",
            "file:/etc/passwd",
            "file://server/share",
            "smb://server/share",
            "ftp://example.org",
            "blob:https://example.org/x",
            "filesystem:https://example.org/x",
            "about:blank",
            "chrome://settings",
            "view-source:https://example.org",
            "ms-settings:privacy",
            "tel:+1",
            "//example.org/x",
            "///etc/passwd",
            "/etc/passwd",
            "\\\\server\\share",
            "/\\example.org",
            "http:\\\\example.org",
            "https:/\\example.org",
            "java\tscript:alert(1)",
            "java\nscript:alert(1)",
            "java\rscript:alert(1)",
            "\u{0}javascript:alert(1)",
            "java\u{1}script:alert(1)",
            "\u{7f}javascript:",
            "\u{85}javascript:",
            "\u{a0}javascript:alert(1)",
            "javascript\u{3000}:alert(1)",
            "ｊavascript:alert(1)",
            "1:x",
            "a:b/c",
            "C:/Windows",
            "C|/Windows",
            "../x",
            "../../etc/passwd",
            "a/../../x",
            "%2e%2e/x",
            ".%2E/x",
            "%2E./x",
            "",
        ];
        for u in refused {
            assert!(!link_allowed(u), "{u:?} should be refused");
        }
    }

    /// Markdown's own ways of writing an address (entities, backslash escapes, angle
    /// brackets, reference definitions, autolinks) reach the check decoded.
    #[test]
    fn markdown_spellings_of_an_address_are_checked_decoded() {
        for md in [
            "[x](&#106;avascript:alert(1))",
            "[x](&#x6A;avascript:alert(1))",
            "[x](javascript&colon;alert(1))",
            "[x](&#x66;ile:///etc/passwd)",
            "[x](<javascript:alert(1)>)",
            "[x](<file:///etc/passwd>)",
            "[x](java\\script:alert(1))",
            "[x][r]\n\n[r]: javascript:alert(1)",
            "[x][r]\n\n[r]: <smb://server/share>",
            "<javascript:alert(1)>",
            "<file:///etc/passwd>",
            "<smb://server/share>",
            "[x](//example.org)",
            "[x](\\\\server\\share)",
            "[x](<java\tscript:alert(1)>)",
            "[x](&#9;javascript:alert(1))",
            "[x](&#0;javascript:alert(1))",
            "[x](../../etc/passwd)",
        ] {
            let h = to_html(md);
            assert!(!h.contains("<a "), "{md:?} became a link: {h}");
            assert!(!h.contains("href"), "{md:?}: {h}");
        }
        for (md, href) in [
            ("[x](https://example.org)", "https://example.org"),
            ("<https://example.org>", "https://example.org"),
            ("<lab@example.org>", "mailto:lab@example.org"),
            ("[x][r]\n\n[r]: c1/samples.csv", "c1/samples.csv"),
            ("[x](#case-c1)", "#case-c1"),
        ] {
            let h = to_html(md);
            assert!(h.contains(&format!("href=\"{href}\"")), "{md:?}: {h}");
        }
    }

    #[test]
    fn a_refused_link_is_its_text_and_its_address_as_text() {
        let h = to_html("see [the share](smb://server/share) and <file:///etc/passwd>");
        assert!(
            h.contains("see the share (smb://server/share) and file:///etc/passwd</p>"),
            "{h}"
        );
        let h = to_html("[**bold** `code`](file:///x)");
        assert!(h.contains("<strong>bold</strong>"), "{h}");
        assert!(h.contains("(file:///x)"), "{h}");
        assert!(!h.contains("<a"), "{h}");
    }

    #[test]
    fn images_are_never_shown() {
        for md in [
            "![a rig](http://127.0.0.1:1/x.png)",
            "![a rig](https://example.org/x.png)",
            "![a rig](file:///etc/hosts)",
            "![a rig](rig.png)",
            "![a rig](data:image/png;base64,AAAA)",
            "![a rig][r]\n\n[r]: rig.png",
            "[![a rig](rig.png)](https://example.org)",
        ] {
            let h = to_html(md);
            assert!(!h.contains("<img"), "{md:?}: {h}");
            assert!(!h.contains("src="), "{md:?}: {h}");
            assert!(h.contains("[image not shown: a rig]"), "{md:?}: {h}");
        }
        // the image in a kept link is text inside the link
        let h = to_html("[![a rig](rig.png)](https://example.org)");
        assert!(
            h.contains("<a href=\"https://example.org\">[image not shown: a rig]</a>"),
            "{h}"
        );
        assert!(to_html("![](x.png)").contains("<p>[image not shown]</p>"));
    }
}
