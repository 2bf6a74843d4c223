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

/// The document being checked (after the optional declaration) and what the
/// scan has seen so far: the open elements, innermost last, and whether the
/// root element has closed. Byte positions in messages count from the start
/// of the whole input (`offset` is the length of what was skipped before `s`).
struct Scan<'a> {
    s: &'a str,
    b: &'a [u8],
    offset: usize,
    stack: Vec<&'a str>,
    root_done: bool,
}

impl<'a> Scan<'a> {
    /// Byte `i` of `s` as a position in the whole input.
    fn at(&self, i: usize) -> usize {
        self.offset + i
    }

    /// The end of the run of XML name characters starting at `j`.
    fn name_end(&self, mut j: usize) -> usize {
        while j < self.b.len() && is_name_char(self.b[j]) {
            j += 1;
        }
        j
    }

    /// The first non-whitespace byte at or after `j`.
    fn skip_ws(&self, mut j: usize) -> usize {
        while j < self.b.len() && self.b[j].is_ascii_whitespace() {
            j += 1;
        }
        j
    }

    /// Markup starting at `s[i] == '<'`: a comment, CDATA, a processing
    /// instruction, a closing tag or an opening / self-closing tag. Returns the
    /// index just past it.
    fn markup(&mut self, i: usize) -> Result<usize, String> {
        let rest = &self.s[i..];
        if let Some(body) = rest.strip_prefix("<!--") {
            let end = body
                .find("-->")
                .ok_or_else(|| format!("unterminated comment at byte {}", self.at(i)))?;
            return Ok(i + 4 + end + 3);
        }
        if self.root_done {
            return Err(format!(
                "content after the root element at byte {}",
                self.at(i)
            ));
        }
        if rest.starts_with("<![CDATA[") {
            if self.stack.is_empty() {
                return Err(format!("CDATA outside the root at byte {}", self.at(i)));
            }
            let end = rest
                .find("]]>")
                .ok_or_else(|| format!("unterminated CDATA at byte {}", self.at(i)))?;
            return Ok(i + end + 3);
        }
        if rest.starts_with("<?") {
            let end = rest.find("?>").ok_or_else(|| {
                format!("unterminated processing instruction at byte {}", self.at(i))
            })?;
            return Ok(i + end + 2);
        }
        if rest.starts_with("<!") {
            return Err(format!("unexpected '<!' (DOCTYPE?) at byte {}", self.at(i)));
        }
        if rest.starts_with("</") {
            return self.closing_tag(i);
        }
        self.opening_tag(i)
    }

    /// A closing tag `</name>` starting at `i`: it must match the innermost
    /// open element. Returns the index just past the `>`.
    fn closing_tag(&mut self, i: usize) -> Result<usize, String> {
        let start = i + 2;
        let end = self.name_end(start);
        let name = &self.s[start..end];
        let j = self.skip_ws(end);
        if j >= self.b.len() || self.b[j] != b'>' {
            return Err(format!("malformed closing tag at byte {}", self.at(i)));
        }
        match self.stack.pop() {
            Some(open) if open == name => {}
            Some(open) => {
                return Err(format!("</{name}> at byte {} closes <{open}>", self.at(i)));
            }
            None => return Err(format!("stray </{name}> at byte {}", self.at(i))),
        }
        if self.stack.is_empty() {
            self.root_done = true;
        }
        Ok(j + 1)
    }

    /// An opening or self-closing tag starting at `i`: its name, then its
    /// attributes (unique per element) up to `>` or `/>`. Returns the index
    /// just past the tag.
    fn opening_tag(&mut self, i: usize) -> Result<usize, String> {
        let s = self.s;
        let b = self.b;
        let start = i + 1;
        if start >= b.len() || !is_name_start(b[start]) {
            return Err(format!("bad tag name at byte {}", self.at(i)));
        }
        let mut j = self.name_end(start);
        let name = &s[start..j];
        let mut attrs: Vec<&str> = Vec::new();
        loop {
            let ws_start = j;
            j = self.skip_ws(j);
            if j >= b.len() {
                return Err(format!("unterminated tag <{name}> at byte {}", self.at(i)));
            }
            if b[j] == b'>' {
                self.stack.push(name);
                return Ok(j + 1);
            }
            if b[j] == b'/' {
                if b.get(j + 1) != Some(&b'>') {
                    return Err(format!("bad '/' in <{name}> at byte {}", self.at(j)));
                }
                if self.stack.is_empty() {
                    self.root_done = true;
                }
                return Ok(j + 2);
            }
            if j == ws_start {
                return Err(format!(
                    "missing space before attribute in <{name}> at byte {}",
                    self.at(j)
                ));
            }
            j = self.attribute(name, j, &mut attrs)?;
        }
    }

    /// One attribute `name="value"` (or single-quoted) of element `tag`,
    /// starting at `j`; its name is added to `attrs`, the element's names so
    /// far. The value may hold no `<`, only known entities, and no word
    /// `NaN`, `inf` or `infinity`. Returns the index just past the closing
    /// quote.
    fn attribute(
        &self,
        tag: &str,
        mut j: usize,
        attrs: &mut Vec<&'a str>,
    ) -> Result<usize, String> {
        let s = self.s;
        let b = self.b;
        if !is_name_start(b[j]) {
            return Err(format!(
                "bad attribute name in <{tag}> at byte {}",
                self.at(j)
            ));
        }
        let a0 = j;
        j = self.name_end(j);
        let attr = &s[a0..j];
        if attrs.contains(&attr) {
            return Err(format!(
                "duplicate attribute '{attr}' in <{tag}> at byte {}",
                self.at(a0)
            ));
        }
        attrs.push(attr);
        j = self.skip_ws(j);
        if b.get(j) != Some(&b'=') {
            return Err(format!(
                "attribute '{attr}' in <{tag}> has no value (byte {})",
                self.at(j)
            ));
        }
        j = self.skip_ws(j + 1);
        let q = match b.get(j) {
            Some(&q) if q == b'"' || q == b'\'' => q,
            _ => {
                return Err(format!(
                    "attribute '{attr}' in <{tag}> is not quoted (byte {})",
                    self.at(j)
                ));
            }
        };
        let v0 = j + 1;
        let len = s[v0..]
            .find(q as char)
            .ok_or_else(|| format!("unterminated value of '{attr}' at byte {}", self.at(j)))?;
        let value = &s[v0..v0 + len];
        if value.contains('<') {
            return Err(format!(
                "'<' in the value of '{attr}' at byte {}",
                self.at(v0)
            ));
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
                "'{w}' in the value of '{attr}' in <{tag}> at byte {}",
                self.at(v0)
            ));
        }
        Ok(v0 + len + 1)
    }

    /// A run of text starting at `i` (a byte that is neither `<` nor `&`) up
    /// to the next markup character: only whitespace outside the root, and
    /// no word `NaN` or `inf`. Returns the index where the run ends.
    fn text(&self, i: usize) -> Result<usize, String> {
        let s = self.s;
        if self.stack.is_empty() && !self.b[i].is_ascii_whitespace() {
            return Err(format!("text outside the root at byte {}", self.at(i)));
        }
        let end = s[i..].find(['<', '&']).map_or(s.len(), |e| i + e);
        if let Some(w) = words(&s[i..end]).find(|w| *w == "NaN" || *w == "inf") {
            return Err(format!("'{w}' in text at byte {}", self.at(i)));
        }
        Ok(end)
    }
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
    let b = s.as_bytes();
    if !s.starts_with("<svg")
        || !b
            .get(4)
            .is_none_or(|&c| c.is_ascii_whitespace() || c == b'>' || c == b'/')
    {
        return Err("the root element is not <svg>".to_string());
    }
    let mut scan = Scan {
        s,
        b,
        offset: svg.len() - s.len(),
        stack: Vec::new(),
        root_done: false,
    };
    let mut i = 0;
    while i < b.len() {
        i = match b[i] {
            b'<' => scan.markup(i)?,
            b'&' => {
                if scan.stack.is_empty() {
                    return Err(format!("text outside the root at byte {}", scan.at(i)));
                }
                let offset = scan.offset;
                i + entity_len(s, i).map_err(|e| format!("{e} (offset {offset})"))?
            }
            _ => scan.text(i)?,
        };
    }
    if let Some(open) = scan.stack.last() {
        return Err(format!("<{open}> is never closed"));
    }
    if !scan.root_done {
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
