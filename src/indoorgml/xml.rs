//! A minimal streaming XML writer: elements are written as they are opened,
//! so a document of any size needs memory only for the open-element stack.

use std::io::{self, Write};

/// Indentation per nesting level.
const INDENT: &str = "  ";

/// Writes indented XML to `out`; element names are static, attribute values
/// and text are escaped.
pub(crate) struct XmlWriter<W: Write> {
    out: W,
    stack: Vec<&'static str>,
}

impl<W: Write> XmlWriter<W> {
    /// Start a document with the XML declaration.
    pub fn new(mut out: W) -> io::Result<Self> {
        out.write_all(b"<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n")?;
        Ok(Self { out, stack: Vec::new() })
    }

    fn indent(&mut self) -> io::Result<()> {
        for _ in 0..self.stack.len() {
            self.out.write_all(INDENT.as_bytes())?;
        }
        Ok(())
    }

    fn tag(&mut self, name: &str, attrs: &[(&str, &str)]) -> io::Result<()> {
        self.indent()?;
        write!(self.out, "<{name}")?;
        for (k, v) in attrs {
            write!(self.out, " {k}=\"")?;
            write_escaped(&mut self.out, v, true)?;
            self.out.write_all(b"\"")?;
        }
        Ok(())
    }

    /// Open `<name attrs>`; close it with [`XmlWriter::end`].
    pub fn start(&mut self, name: &'static str, attrs: &[(&str, &str)]) -> io::Result<()> {
        self.tag(name, attrs)?;
        self.out.write_all(b">\n")?;
        self.stack.push(name);
        Ok(())
    }

    /// Close the innermost open element.
    pub fn end(&mut self) -> io::Result<()> {
        let name = self.stack.pop().expect("XmlWriter::end without an open element");
        self.indent()?;
        writeln!(self.out, "</{name}>")
    }

    /// `<name attrs/>`.
    pub fn empty(&mut self, name: &str, attrs: &[(&str, &str)]) -> io::Result<()> {
        self.tag(name, attrs)?;
        self.out.write_all(b"/>\n")
    }

    /// `<name attrs>text</name>` with `text` escaped.
    pub fn text(&mut self, name: &str, attrs: &[(&str, &str)], text: &str) -> io::Result<()> {
        self.tag(name, attrs)?;
        self.out.write_all(b">")?;
        write_escaped(&mut self.out, text, false)?;
        writeln!(self.out, "</{name}>")
    }

    /// Check every element was closed and hand back the sink.
    pub fn finish(mut self) -> io::Result<W> {
        assert!(self.stack.is_empty(), "XmlWriter::finish with open elements {:?}", self.stack);
        self.out.flush()?;
        Ok(self.out)
    }
}

/// Write `s` with the XML special characters escaped. In attribute values
/// quotes and white-space controls are escaped too (so they survive
/// attribute-value normalisation). Characters XML 1.0 forbids (controls other
/// than tab, newline, carriage return) become U+FFFD.
pub(crate) fn write_escaped<W: Write>(out: &mut W, s: &str, attr: bool) -> io::Result<()> {
    let mut last = 0;
    for (i, c) in s.char_indices() {
        let rep: &str = match c {
            '&' => "&amp;",
            '<' => "&lt;",
            '>' => "&gt;",
            '"' if attr => "&quot;",
            '\n' if attr => "&#10;",
            '\r' => "&#13;",
            '\t' if attr => "&#9;",
            '\t' | '\n' => continue,
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => "\u{FFFD}",
            _ => continue,
        };
        out.write_all(&s.as_bytes()[last..i])?;
        out.write_all(rep.as_bytes())?;
        last = i + c.len_utf8();
    }
    out.write_all(&s.as_bytes()[last..])
}

#[cfg(test)]
mod test {
    use super::*;

    fn esc(s: &str, attr: bool) -> String {
        let mut v = Vec::new();
        write_escaped(&mut v, s, attr).unwrap();
        String::from_utf8(v).unwrap()
    }

    #[test]
    fn escapes_markup_quotes_and_controls() {
        assert_eq!(esc("a<b & c>\"d\"", false), "a&lt;b &amp; c&gt;\"d\"");
        assert_eq!(esc("a\"b\nc\td", true), "a&quot;b&#10;c&#9;d");
        assert_eq!(esc("x\u{1}y", false), "x\u{FFFD}y");
        assert_eq!(esc("kantoor é", true), "kantoor é");
    }

    #[test]
    fn nests_and_closes_elements() {
        let mut w = XmlWriter::new(Vec::new()).unwrap();
        w.start("a", &[("k", "<v>")]).unwrap();
        w.text("b", &[], "1 & 2").unwrap();
        w.empty("c", &[]).unwrap();
        w.end().unwrap();
        let s = String::from_utf8(w.finish().unwrap()).unwrap();
        assert_eq!(
            s,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<a k=\"&lt;v&gt;\">\n  <b>1 &amp; 2</b>\n  <c/>\n</a>\n"
        );
    }
}
