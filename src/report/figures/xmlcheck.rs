//! A small XML well-formedness checker for the figures' SVG (test support: the
//! library's unit tests and the report's integration test use it; it is not part of
//! the documented API).

fn is_name_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_' || b == b':'
}

fn is_name_char(b: u8) -> bool {
    b.is_ascii_alphanumeric() || matches!(b, b'_' | b':' | b'-' | b'.')
}

/// Check an entity reference starting at `s[i] == '&'`; returns its length.
fn entity_len(s: &str, i: usize) -> Result<usize, String> {
    let rest = &s[i..];
    let end = rest
        .find(';')
        .filter(|&e| e <= 12)
        .ok_or_else(|| format!("bare '&' at byte {i}"))?;
    let name = &rest[1..end];
    let valid = matches!(name, "lt" | "gt" | "amp" | "quot" | "apos")
        || name
            .strip_prefix("#x")
            .is_some_and(|h| !h.is_empty() && h.chars().all(|c| c.is_ascii_hexdigit()))
        || name
            .strip_prefix('#')
            .is_some_and(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()));
    if valid {
        Ok(end + 1)
    } else {
        Err(format!("unknown entity '&{name};' at byte {i}"))
    }
}

/// Words (runs of ASCII letters) in `s`.
fn words(s: &str) -> impl Iterator<Item = &str> {
    s.split(|c: char| !c.is_ascii_alphabetic())
        .filter(|w| !w.is_empty())
}

/// A tiny XML well-formedness check for the SVG strings of this module (and
/// for other tests to reuse):
///
/// * after optional leading whitespace and an optional `<?xml …?>`
///   declaration, the document is a single `<svg>` root element, with only
///   whitespace or comments after it;
/// * tags open and close in order (`</x>` matches the innermost open `<x>`),
///   `<x/>` is self-closing, names are XML names, comments / CDATA /
///   processing instructions are skipped;
/// * attributes are `name="value"` or `name='value'`, unique per element,
///   without `<` in the value;
/// * `&` only starts a known entity (`&lt;` `&gt;` `&amp;` `&quot;` `&apos;`
///   `&#N;` `&#xH;`);
/// * no attribute value contains a word `NaN`, `inf` or `infinity` (any
///   case), and no text contains the words `NaN` or `inf` — what Rust prints
///   for non-finite numbers.
pub fn is_well_formed(svg: &str) -> Result<(), String> {
    let mut s = svg.trim_start();
    if s.starts_with("<?xml") {
        let end = s.find("?>").ok_or("unterminated XML declaration")?;
        s = s[end + 2..].trim_start();
    }
    let offset = svg.len() - s.len();
    let b = s.as_bytes();
    let at = |i: usize| offset + i;
    if !s.starts_with("<svg")
        || !b
            .get(4)
            .is_none_or(|&c| c.is_ascii_whitespace() || c == b'>' || c == b'/')
    {
        return Err("the root element is not <svg>".to_string());
    }
    let mut stack: Vec<&str> = Vec::new();
    let mut root_done = false;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'<' => {
                let rest = &s[i..];
                if let Some(body) = rest.strip_prefix("<!--") {
                    let end = body
                        .find("-->")
                        .ok_or_else(|| format!("unterminated comment at byte {}", at(i)))?;
                    i += 4 + end + 3;
                    continue;
                }
                if root_done {
                    return Err(format!("content after the root element at byte {}", at(i)));
                }
                if rest.starts_with("<![CDATA[") {
                    if stack.is_empty() {
                        return Err(format!("CDATA outside the root at byte {}", at(i)));
                    }
                    let end = rest
                        .find("]]>")
                        .ok_or_else(|| format!("unterminated CDATA at byte {}", at(i)))?;
                    i += end + 3;
                    continue;
                }
                if rest.starts_with("<?") {
                    let end = rest.find("?>").ok_or_else(|| {
                        format!("unterminated processing instruction at byte {}", at(i))
                    })?;
                    i += end + 2;
                    continue;
                }
                if rest.starts_with("<!") {
                    return Err(format!("unexpected '<!' (DOCTYPE?) at byte {}", at(i)));
                }
                if rest.starts_with("</") {
                    let mut j = i + 2;
                    let start = j;
                    while j < b.len() && is_name_char(b[j]) {
                        j += 1;
                    }
                    let name = &s[start..j];
                    while j < b.len() && b[j].is_ascii_whitespace() {
                        j += 1;
                    }
                    if j >= b.len() || b[j] != b'>' {
                        return Err(format!("malformed closing tag at byte {}", at(i)));
                    }
                    match stack.pop() {
                        Some(open) if open == name => {}
                        Some(open) => {
                            return Err(format!("</{name}> at byte {} closes <{open}>", at(i)));
                        }
                        None => return Err(format!("stray </{name}> at byte {}", at(i))),
                    }
                    if stack.is_empty() {
                        root_done = true;
                    }
                    i = j + 1;
                    continue;
                }
                // opening or self-closing tag
                let mut j = i + 1;
                if j >= b.len() || !is_name_start(b[j]) {
                    return Err(format!("bad tag name at byte {}", at(i)));
                }
                let start = j;
                while j < b.len() && is_name_char(b[j]) {
                    j += 1;
                }
                let name = &s[start..j];
                let mut attrs: Vec<&str> = Vec::new();
                loop {
                    let ws_start = j;
                    while j < b.len() && b[j].is_ascii_whitespace() {
                        j += 1;
                    }
                    if j >= b.len() {
                        return Err(format!("unterminated tag <{name}> at byte {}", at(i)));
                    }
                    if b[j] == b'>' {
                        stack.push(name);
                        j += 1;
                        break;
                    }
                    if b[j] == b'/' {
                        if b.get(j + 1) != Some(&b'>') {
                            return Err(format!("bad '/' in <{name}> at byte {}", at(j)));
                        }
                        if stack.is_empty() {
                            root_done = true;
                        }
                        j += 2;
                        break;
                    }
                    if j == ws_start {
                        return Err(format!(
                            "missing space before attribute in <{name}> at byte {}",
                            at(j)
                        ));
                    }
                    if !is_name_start(b[j]) {
                        return Err(format!("bad attribute name in <{name}> at byte {}", at(j)));
                    }
                    let a0 = j;
                    while j < b.len() && is_name_char(b[j]) {
                        j += 1;
                    }
                    let attr = &s[a0..j];
                    if attrs.contains(&attr) {
                        return Err(format!(
                            "duplicate attribute '{attr}' in <{name}> at byte {}",
                            at(a0)
                        ));
                    }
                    attrs.push(attr);
                    while j < b.len() && b[j].is_ascii_whitespace() {
                        j += 1;
                    }
                    if b.get(j) != Some(&b'=') {
                        return Err(format!(
                            "attribute '{attr}' in <{name}> has no value (byte {})",
                            at(j)
                        ));
                    }
                    j += 1;
                    while j < b.len() && b[j].is_ascii_whitespace() {
                        j += 1;
                    }
                    let q = match b.get(j) {
                        Some(&q) if q == b'"' || q == b'\'' => q,
                        _ => {
                            return Err(format!(
                                "attribute '{attr}' in <{name}> is not quoted (byte {})",
                                at(j)
                            ));
                        }
                    };
                    let v0 = j + 1;
                    let len = s[v0..].find(q as char).ok_or_else(|| {
                        format!("unterminated value of '{attr}' at byte {}", at(j))
                    })?;
                    let value = &s[v0..v0 + len];
                    if value.contains('<') {
                        return Err(format!("'<' in the value of '{attr}' at byte {}", at(v0)));
                    }
                    let mut k = 0;
                    while let Some(p) = value[k..].find('&') {
                        k += p;
                        k += entity_len(value, k).map_err(|e| format!("in '{attr}': {e}"))?;
                    }
                    if let Some(w) = words(value).find(|w| {
                        let w = w.to_ascii_lowercase();
                        w == "nan" || w == "inf" || w == "infinity"
                    }) {
                        return Err(format!(
                            "'{w}' in the value of '{attr}' in <{name}> at byte {}",
                            at(v0)
                        ));
                    }
                    j = v0 + len + 1;
                }
                i = j;
            }
            b'&' => {
                if stack.is_empty() {
                    return Err(format!("text outside the root at byte {}", at(i)));
                }
                i += entity_len(s, i).map_err(|e| format!("{e} (offset {offset})"))?;
            }
            c => {
                if stack.is_empty() && !c.is_ascii_whitespace() {
                    return Err(format!("text outside the root at byte {}", at(i)));
                }
                // scan a run of text up to the next markup character
                let end = s[i..].find(['<', '&']).map_or(s.len(), |e| i + e);
                let text = &s[i..end];
                if let Some(w) = words(text).find(|w| *w == "NaN" || *w == "inf") {
                    return Err(format!("'{w}' in text at byte {}", at(i)));
                }
                i = end;
            }
        }
    }
    if let Some(open) = stack.last() {
        return Err(format!("<{open}> is never closed"));
    }
    if !root_done {
        return Err("the root element is never closed".to_string());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn well_formed_checker() {
        let good = [
            "<svg xmlns=\"http://www.w3.org/2000/svg\"><g id='a'><rect x=\"1\"/></g></svg>",
            "  <?xml version=\"1.0\"?>\n<svg>\n<text x=\"1\">a &lt; b &amp; c &#215; &#x3bc;</text>\n</svg>\n",
            "<svg/>",
            "<svg><!-- a comment with <tags> --><style><![CDATA[ a > b & c ]]></style></svg><!-- tail -->",
            "<svg aria-label=\"information infinite\"><text>influence</text></svg>",
        ];
        for g in good {
            assert_eq!(is_well_formed(g), Ok(()), "{g}");
        }
        let bad = [
            ("", "root"),
            ("<div></div>", "root"),
            ("<svgx></svgx>", "root"),
            ("<svg><g></svg>", "closes"),
            ("<svg><rect></svg>", "closes"),
            ("<svg><g></g>", "never closed"),
            ("<svg></svg></g>", "after the root"),
            ("<svg></svg><svg></svg>", "after the root"),
            ("<svg a=1></svg>", "not quoted"),
            ("<svg a=\"1></svg>", "unterminated"),
            ("<svg a=\"1\" a=\"2\"></svg>", "duplicate"),
            ("<svg a=\"1\"b=\"2\"></svg>", "missing space"),
            ("<svg a></svg>", "no value"),
            ("<svg x=\"NaN\"></svg>", "NaN"),
            ("<svg><rect width=\"inf\"/></svg>", "inf"),
            ("<svg><polyline points=\"1,2 -inf,3\"/></svg>", "inf"),
            ("<svg><text>NaN</text></svg>", "NaN"),
            ("<svg><text>a & b</text></svg>", "&"),
            ("<svg><text>&nbsp;</text></svg>", "entity"),
            ("<svg><1a/></svg>", "tag name"),
            ("<svg><rect / ></svg>", "'/'"),
            ("<svg", "unterminated"),
            ("<svg><!-- open </svg>", "comment"),
            ("text<svg></svg>", "root"),
        ];
        for (b, why) in bad {
            match is_well_formed(b) {
                Ok(()) => panic!("accepted {b:?}"),
                Err(e) => assert!(e.contains(why), "{b:?}: {e} (expected '{why}')"),
            }
        }
    }
}
