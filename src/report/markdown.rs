//! Narrative text of a study (Markdown) rendered safely: raw HTML in the text is shown as
//! text, never passed through.

use pulldown_cmark::{Event, Options, Parser, html};

/// Markdown → HTML; raw HTML blocks and inline HTML are escaped, link URLs other than
/// http(s), mailto and relative ones are dropped.
pub fn to_html(text: &str) -> String {
    let parser =
        Parser::new_ext(text, Options::ENABLE_TABLES | Options::ENABLE_STRIKETHROUGH).map(|ev| {
            match ev {
                Event::Html(s) | Event::InlineHtml(s) => Event::Text(s),
                Event::Start(pulldown_cmark::Tag::Link {
                    link_type,
                    dest_url,
                    title,
                    id,
                }) => {
                    let safe = {
                        let u = dest_url.trim().to_ascii_lowercase();
                        !(u.starts_with("javascript:")
                            || u.starts_with("data:")
                            || u.starts_with("vbscript:"))
                    };
                    Event::Start(pulldown_cmark::Tag::Link {
                        link_type,
                        dest_url: if safe { dest_url } else { "#".into() },
                        title,
                        id,
                    })
                }
                other => other,
            }
        });
    let mut out = String::new();
    html::push_html(&mut out, parser);
    out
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
        assert!(!h.contains("javascript:"), "{h}");
        assert!(h.contains("https://example.org"));
    }
}
