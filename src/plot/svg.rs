//! SVG back end: the display list as SVG 1.1 text, one element per item.

use std::fmt::Write;

use super::PlotOptions;
use super::draw::{Anchor, DisplayList, Shape, Style};
use super::layout::TITLE_H;

/// Escape text and attribute values.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// A coordinate with two decimals, without a trailing `.00`.
fn n(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".to_string() } else { s.to_string() }
}

fn paint(style: &Style) -> String {
    let mut a = String::new();
    match style.fill {
        Some(c) => {
            let _ = write!(a, r#" fill="{}""#, c.hex());
            if c.3 != 255 {
                let _ = write!(a, r#" fill-opacity="{}""#, n(c.3 as f64 / 255.0));
            }
        }
        None => a.push_str(r#" fill="none""#),
    }
    if let Some(c) = style.stroke {
        let _ = write!(a, r#" stroke="{}" stroke-width="{}" stroke-linejoin="round" stroke-linecap="round""#, c.hex(), n(style.width));
        if let Some([on, off]) = style.dash {
            let _ = write!(a, r#" stroke-dasharray="{} {}""#, n(on), n(off));
        }
    }
    a
}

fn path_d(parts: &[Vec<[f64; 2]>], closed: bool) -> String {
    let mut d = String::new();
    for part in parts {
        for (k, p) in part.iter().enumerate() {
            let _ = write!(d, "{}{} {}", if k == 0 { "M" } else { "L" }, n(p[0]), n(p[1]));
        }
        if closed {
            d.push('Z');
        }
    }
    d
}

/// The display list as an SVG document.
pub(crate) fn to_svg(list: &DisplayList, opts: &PlotOptions) -> String {
    let (w, h) = (opts.width, opts.height);
    let mut s = String::with_capacity(1 << 16);
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, Helvetica, Arial, sans-serif">"#
    );
    let _ = writeln!(s, "<title>{}</title>", esc(&list.title));
    let _ = writeln!(s, r##"<rect id="background" x="0" y="0" width="{w}" height="{h}" fill="#ffffff"/>"##);
    if !list.title.is_empty() {
        let _ = writeln!(
            s,
            r#"<text id="title" x="{}" y="{}" font-size="16" font-weight="bold">{}</text>"#,
            n(opts.margin_px.max(0.0)),
            n(opts.margin_px.max(0.0) + TITLE_H - 12.0),
            esc(&list.title)
        );
    }
    for g in &list.groups {
        let _ = write!(s, r#"<g id="{}""#, g.id);
        for (k, v) in &g.attrs {
            let _ = write!(s, r#" {k}="{}""#, esc(v));
        }
        if matches!(g.id, "walkable" | "walls") {
            s.push_str(r#" shape-rendering="crispEdges""#);
        }
        s.push_str(">\n");
        for it in &g.items {
            let class = esc(&it.class);
            match &it.shape {
                Shape::Rects(rects) => {
                    if let [r] = rects.as_slice() {
                        let _ = writeln!(
                            s,
                            r#"<rect class="{class}" x="{}" y="{}" width="{}" height="{}"{}/>"#,
                            n(r[0]),
                            n(r[1]),
                            n(r[2]),
                            n(r[3]),
                            paint(&it.style)
                        );
                    } else {
                        let mut d = String::with_capacity(rects.len() * 28);
                        for r in rects {
                            let _ = write!(d, "M{} {}h{}v{}h-{}Z", n(r[0]), n(r[1]), n(r[2]), n(r[3]), n(r[2]));
                        }
                        let _ = writeln!(s, r#"<path class="{class}" d="{d}"{}/>"#, paint(&it.style));
                    }
                }
                Shape::Path { parts, closed } => {
                    let rule = if *closed { r#" fill-rule="evenodd""# } else { "" };
                    let _ = writeln!(s, r#"<path class="{class}" d="{}"{rule}{}/>"#, path_d(parts, *closed), paint(&it.style));
                }
                Shape::Circle { c, r } => {
                    let _ = writeln!(
                        s,
                        r#"<circle class="{class}" cx="{}" cy="{}" r="{}"{}/>"#,
                        n(c[0]),
                        n(c[1]),
                        n(*r),
                        paint(&it.style)
                    );
                }
                Shape::Text { pos, text, size, anchor, halo } => {
                    let anchor = match anchor {
                        Anchor::Start => "start",
                        Anchor::Middle => "middle",
                        Anchor::End => "end",
                    };
                    let halo = if *halo { r##" stroke="#ffffff" stroke-width="3" paint-order="stroke""## } else { "" };
                    let fill = it.style.fill.map_or("#000000".to_string(), |c| c.hex());
                    let _ = writeln!(
                        s,
                        r#"<text class="{class}" x="{}" y="{}" font-size="{}" text-anchor="{anchor}" fill="{fill}"{halo}>{}</text>"#,
                        n(pos[0]),
                        n(pos[1]),
                        n(*size),
                        esc(text)
                    );
                }
            }
        }
        s.push_str("</g>\n");
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn numbers_and_escapes() {
        assert_eq!(n(1.0), "1");
        assert_eq!(n(1.254), "1.25");
        assert_eq!(n(-0.001), "0");
        assert_eq!(esc("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
