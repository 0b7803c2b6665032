//! A small, strict, non-validating XML reader: what OpenSim model files are made of.
//!
//! It reads elements and their attributes, text (with the five predefined entities and
//! character references decoded), CDATA sections, comments, the XML declaration and other
//! processing instructions, and refuses anything else: a DTD (`<!DOCTYPE`, and with it every
//! entity but the predefined ones), mismatched or unclosed tags, a second root, text outside the
//! root, an attribute without a quoted value or given twice, a `<` in an attribute value, an
//! unknown reference. Errors give the line and column.
//!
//! (The project first used roxmltree here. Its code alone measured 34 KiB of the optimized wasm,
//! more than the reader's whole budget of 30 KiB; this reader is a few KiB. hillsim's
//! `tests/osim.rs` checks that both read the two model files of `tests/data/osim/` into the same
//! tree, and holds this reader's own tests.)
//!
//! The document is read in one pass, without recursion, into a flat list of elements in
//! document order; each keeps its name, its attributes, the text directly inside it
//! (concatenated), its parent and its children.

/// A parsed document: its elements in document order, the root first.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Document<'a> {
    elements: Vec<ElementData<'a>>,
}

#[derive(Clone, Debug, Default, PartialEq)]
struct ElementData<'a> {
    /// (names are the document's own text: never decoded)
    name: &'a str,
    attributes: Vec<(&'a str, String)>,
    /// The text directly inside the element (not in its children), entities decoded.
    text: String,
    parent: Option<usize>,
    children: Vec<usize>,
}

/// An element of a [`Document`].
#[derive(Clone, Copy, Debug)]
pub struct Element<'a> {
    document: &'a Document<'a>,
    index: usize,
}

impl<'a> Element<'a> {
    fn data(&self) -> &'a ElementData<'a> {
        &self.document.elements[self.index]
    }

    /// Its tag name (with a prefix, if it has one).
    pub fn name(&self) -> &'a str {
        self.data().name
    }

    /// The value of attribute `name`.
    pub fn attribute(&self, name: &str) -> Option<&'a str> {
        self.data().attributes.iter().find(|(n, _)| *n == name).map(|(_, v)| v.as_str())
    }

    /// The text directly inside it (its children's left out), entities decoded.
    pub fn text(&self) -> &'a str {
        &self.data().text
    }

    /// Its child elements, in document order.
    pub fn children(&self) -> impl Iterator<Item = Element<'a>> + 'a {
        let document = self.document;
        self.data().children.iter().map(move |&index| Element { document, index })
    }

    /// Its first child element named `name`.
    pub fn child(&self, name: &str) -> Option<Element<'a>> {
        self.children().find(|c| c.name() == name)
    }

    /// Its parent element.
    pub fn parent(&self) -> Option<Element<'a>> {
        self.data().parent.map(|index| Element { document: self.document, index })
    }
}

impl<'a> Document<'a> {
    /// The root element.
    pub fn root(&self) -> Element<'_> {
        Element { document: self, index: 0 }
    }

    /// Every element, in document order.
    pub fn elements(&self) -> impl Iterator<Item = Element<'_>> + '_ {
        (0..self.elements.len()).map(move |index| Element { document: self, index })
    }

    /// Parse `text`; at most `max_elements` elements.
    pub fn parse(text: &'a str, max_elements: usize) -> Result<Document<'a>, String> {
        let mut parser = Parser { text, bytes: text.as_bytes(), pos: 0 };
        parser.document(max_elements).map_err(|(at, message)| {
            // (line and column for the message, counted only when there is one)
            let before = &text.as_bytes()[..at.min(text.len())];
            let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
            let column = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
            format!("{message} at line {line}, column {column}")
        })
    }
}

/// `digits` (one or more, in `radix`: 10 or 16; none for 0) as a number, if it fits a u32. (Read
/// by hand: the wasm carries no integer parser.)
pub(crate) fn digits(digits: &[u8], radix: u32) -> Option<u32> {
    let code = digits.iter().try_fold(0u32, |code, &d| code.checked_mul(radix)?.checked_add((d as char).to_digit(radix.max(2))?));
    code.filter(|_| !digits.is_empty())
}

/// A parse error: where (a byte offset) and what.
type Failure = (usize, &'static str);

struct Parser<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Parser<'a> {
    fn starts_with(&self, s: &str) -> bool {
        self.bytes[self.pos..].starts_with(s.as_bytes())
    }

    fn skip_spaces(&mut self) {
        while self.pos < self.bytes.len() && matches!(self.bytes[self.pos], b' ' | b'\t' | b'\r' | b'\n') {
            self.pos += 1;
        }
    }

    /// Expect `token` here and move past it.
    fn expect(&mut self, token: &str, what: &'static str) -> Result<(), Failure> {
        if !self.starts_with(token) {
            return Err((self.pos, what));
        }
        self.pos += token.len();
        Ok(())
    }

    /// Move past the next `end`, or fail with `what` (something unclosed); the offset of `end`.
    fn skip_past(&mut self, end: &str, what: &'static str) -> Result<usize, Failure> {
        let start = self.pos;
        let offset = self.text[start..].find(end).ok_or((start, what))?;
        self.pos = start + offset + end.len();
        Ok(start + offset)
    }

    /// A name: a letter, `_`, `:` or any non-ASCII character first, then also digits, `-`, `.`.
    fn name(&mut self) -> Result<&'a str, Failure> {
        let start = self.pos;
        let is_start = |b: u8| b.is_ascii_alphabetic() || b == b'_' || b == b':' || b >= 0x80;
        if self.pos >= self.bytes.len() || !is_start(self.bytes[self.pos]) {
            return Err((start, "a name was expected"));
        }
        while self.pos < self.bytes.len() && (is_start(self.bytes[self.pos]) || self.bytes[self.pos].is_ascii_digit() || matches!(self.bytes[self.pos], b'-' | b'.')) {
            self.pos += 1;
        }
        // (a name ends at an ASCII byte, so the slice ends on a character boundary)
        Ok(&self.text[start..self.pos])
    }

    /// `raw` (from byte `at`) with its entity and character references decoded, onto `out`;
    /// line ends as XML reads them (CR LF and a lone CR as LF) and, in an attribute's value,
    /// tabs and line ends as spaces (references are not normalized).
    fn decode(raw: &str, at: usize, out: &mut String, attribute: bool) -> Result<(), Failure> {
        let literal = |text: &str, out: &mut String| {
            // (byte by byte: every byte replaced is ASCII, so each cut is a character boundary)
            let bytes = text.as_bytes();
            let (mut from, mut i) = (0, 0);
            while i < bytes.len() {
                let b = bytes[i];
                if b == b'\r' || attribute && (b == b'\t' || b == b'\n') {
                    out.push_str(&text[from..i]);
                    out.push(if attribute { ' ' } else { '\n' });
                    if b == b'\r' && bytes.get(i + 1) == Some(&b'\n') {
                        i += 1;
                    }
                    from = i + 1;
                }
                i += 1;
            }
            out.push_str(&text[from..]);
        };
        let mut rest = raw;
        while let Some(amp) = rest.find('&') {
            literal(&rest[..amp], out);
            let here = at + (raw.len() - rest.len()) + amp;
            let after = &rest[amp + 1..];
            let semicolon = after.find(';').filter(|&s| s <= 10).ok_or((here, "an '&' that starts no reference (write &amp;)"))?;
            let reference = &after.as_bytes()[..semicolon];
            let named = [("lt", '<'), ("gt", '>'), ("amp", '&'), ("apos", '\''), ("quot", '"')];
            let decoded = match named.iter().find(|(n, _)| n.as_bytes() == reference) {
                Some(&(_, c)) => Some(c),
                // a character reference, &#65; or &#x41; (digits read by hand: no integer parser)
                None => {
                    let (radix, digits) = match reference {
                        [b'#', b'x', digits @ ..] => (16, digits),
                        [b'#', digits @ ..] => (10, digits),
                        _ => (0, &[][..]),
                    };
                    self::digits(digits, radix).and_then(char::from_u32).filter(|&c| c != '\0')
                }
            };
            out.push(decoded.ok_or((here, "an unknown reference (only &lt; &gt; &amp; &apos; &quot; and character references are read)"))?);
            rest = &after[semicolon + 1..];
        }
        literal(rest, out);
        Ok(())
    }

    /// The attributes of a start tag and whether it closes itself (`/>`).
    fn attributes(&mut self, tag: usize) -> Result<(Vec<(&'a str, String)>, bool), Failure> {
        let mut attributes: Vec<(&'a str, String)> = Vec::new();
        loop {
            let before = self.pos;
            self.skip_spaces();
            if self.starts_with("/>") || self.starts_with(">") {
                let closed = self.starts_with("/>");
                self.pos += if closed { 2 } else { 1 };
                return Ok((attributes, closed));
            }
            if self.pos >= self.bytes.len() {
                return Err((tag, "a tag is not closed"));
            }
            if before == self.pos {
                return Err((self.pos, "a space was expected before an attribute"));
            }
            let at = self.pos;
            let name = self.name()?;
            self.skip_spaces();
            self.expect("=", "'=' was expected after an attribute's name")?;
            self.skip_spaces();
            let quote = match self.bytes.get(self.pos) {
                Some(b'"') => "\"",
                Some(b'\'') => "'",
                _ => return Err((self.pos, "an attribute's value must be quoted")),
            };
            self.pos += 1;
            let from = self.pos;
            let end = self.skip_past(quote, "an attribute's value is not closed")?;
            let raw = &self.text[from..end];
            if raw.contains('<') {
                return Err((from, "a '<' in an attribute's value"));
            }
            let mut value = String::new();
            Self::decode(raw, from, &mut value, true)?;
            if attributes.iter().any(|(n, _)| *n == name) {
                return Err((at, "an attribute is given twice"));
            }
            attributes.push((name, value));
        }
    }

    fn document(&mut self, max_elements: usize) -> Result<Document<'a>, Failure> {
        let mut elements: Vec<ElementData<'a>> = Vec::new();
        // the open elements, innermost last
        let mut open: Vec<usize> = Vec::new();
        let mut root_closed = false;
        if self.starts_with("\u{feff}") {
            self.pos += 3;
        }
        while self.pos < self.bytes.len() {
            // text up to the next tag
            let start = self.pos;
            let next = self.text[start..].find('<').map_or(self.bytes.len(), |offset| start + offset);
            if next > start {
                let raw = &self.text[start..next];
                match open.last() {
                    Some(&current) => Self::decode(raw, start, &mut elements[current].text, false)?,
                    None => {
                        let first = raw.bytes().position(|b| !matches!(b, b' ' | b'\t' | b'\r' | b'\n'));
                        if let Some(first) = first {
                            return Err((start + first, "text outside the root element"));
                        }
                    }
                }
                self.pos = next;
                continue;
            }
            // a tag: '<' at pos
            let at = self.pos;
            if self.starts_with("<?") {
                self.skip_past("?>", "a processing instruction is not closed")?;
            } else if self.starts_with("<!--") {
                self.skip_past("-->", "a comment is not closed")?;
            } else if self.starts_with("<![CDATA[") {
                let &current = open.last().ok_or((at, "a CDATA section outside the root element"))?;
                self.pos += "<![CDATA[".len();
                let from = self.pos;
                let end = self.skip_past("]]>", "a CDATA section is not closed")?;
                elements[current].text.push_str(&self.text[from..end]);
            } else if self.starts_with("<!DOCTYPE") {
                return Err((at, "a DTD (<!DOCTYPE ...>) is not read"));
            } else if self.starts_with("<!") {
                return Err((at, "unexpected markup '<!'"));
            } else if self.starts_with("</") {
                self.pos += 2;
                let name = self.name()?;
                self.skip_spaces();
                self.expect(">", "'>' was expected")?;
                let current = open.pop().ok_or((at, "a closing tag closes nothing"))?;
                if elements[current].name != name {
                    return Err((at, "a closing tag does not match the element it closes"));
                }
                root_closed = open.is_empty();
            } else {
                if root_closed {
                    return Err((at, "a second root element"));
                }
                if elements.len() >= max_elements {
                    return Err((at, "too many elements"));
                }
                self.pos += 1;
                let name = self.name()?;
                let (attributes, closed) = self.attributes(at)?;
                let index = elements.len();
                let parent = open.last().copied();
                elements.push(ElementData { name, attributes, text: String::new(), parent, children: Vec::new() });
                if let Some(parent) = parent {
                    elements[parent].children.push(index);
                }
                if closed {
                    root_closed = open.is_empty();
                } else {
                    open.push(index);
                }
            }
        }
        if !open.is_empty() {
            return Err((self.pos, "an element is not closed"));
        }
        if elements.is_empty() {
            return Err((self.pos, "no root element"));
        }
        Ok(Document { elements })
    }
}
