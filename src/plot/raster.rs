//! PNG back end: the display list rasterised with `tiny-skia`.

use tiny_skia::{FillRule, LineCap, LineJoin, Paint, PathBuilder, Pixmap, Rect, Stroke, StrokeDash, Transform};

use super::draw::{Anchor, DisplayList, Rgba, Shape, Style, WHITE};
use super::font;
use super::layout::TITLE_H;
use super::{PlotError, PlotOptions};

fn paint(c: Rgba, anti_alias: bool) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(c.0, c.1, c.2, c.3);
    p.anti_alias = anti_alias;
    p
}

fn stroke_of(style: &Style) -> Stroke {
    Stroke {
        width: style.width as f32,
        line_cap: LineCap::Round,
        line_join: LineJoin::Round,
        dash: style.dash.and_then(|[on, off]| StrokeDash::new(vec![on as f32, off as f32], 0.0)),
        ..Stroke::default()
    }
}

fn path(parts: &[Vec<[f64; 2]>], closed: bool) -> Option<tiny_skia::Path> {
    let mut pb = PathBuilder::new();
    for part in parts {
        for (k, p) in part.iter().enumerate() {
            if k == 0 {
                pb.move_to(p[0] as f32, p[1] as f32);
            } else {
                pb.line_to(p[0] as f32, p[1] as f32);
            }
        }
        if closed {
            pb.close();
        }
    }
    pb.finish()
}

/// Draw `text` with the bitmap font; `pos` is the baseline point.
fn text(pm: &mut Pixmap, pos: [f64; 2], s: &str, size: f64, anchor: Anchor, colour: Rgba, halo: bool) {
    let scale = font::scale_for(size);
    let w = font::text_width(s, scale) as f64;
    let x0 = match anchor {
        Anchor::Start => pos[0],
        Anchor::Middle => pos[0] - w / 2.0,
        Anchor::End => pos[0] - w,
    }
    .round();
    let y0 = (pos[1] - (font::HEIGHT * scale) as f64).round();
    let sc = scale as f32;
    if halo {
        let p = paint(WHITE, false);
        for (cx, cy) in font::pixels(s) {
            let (x, y) = (x0 as f32 + cx as f32 * sc, y0 as f32 + cy as f32 * sc);
            if let Some(r) = Rect::from_xywh(x - 1.5, y - 1.5, sc + 3.0, sc + 3.0) {
                pm.fill_rect(r, &p, Transform::identity(), None);
            }
        }
    }
    let p = paint(colour, false);
    for (cx, cy) in font::pixels(s) {
        let (x, y) = (x0 as f32 + cx as f32 * sc, y0 as f32 + cy as f32 * sc);
        if let Some(r) = Rect::from_xywh(x, y, sc, sc) {
            pm.fill_rect(r, &p, Transform::identity(), None);
        }
    }
}

/// The display list as PNG bytes of `opts.width` × `opts.height` pixels.
pub(crate) fn to_png(list: &DisplayList, opts: &PlotOptions) -> Result<Vec<u8>, PlotError> {
    let mut pm = Pixmap::new(opts.width, opts.height)
        .ok_or(PlotError::CanvasTooSmall { width: opts.width, height: opts.height })?;
    pm.fill(tiny_skia::Color::WHITE);
    let id = Transform::identity();
    if !list.title.is_empty() {
        let m = opts.margin_px.max(0.0);
        text(&mut pm, [m, m + TITLE_H - 12.0], &list.title, 16.0, Anchor::Start, Rgba(0, 0, 0, 255), false);
    }
    for g in &list.groups {
        for it in &g.items {
            let st = &it.style;
            match &it.shape {
                Shape::Rects(rects) => {
                    if let Some(c) = st.fill {
                        // voxel squares: no anti-aliasing, so runs tile without seams
                        let p = paint(c, false);
                        for r in rects {
                            if let Some(r) = Rect::from_xywh(r[0] as f32, r[1] as f32, r[2] as f32, r[3] as f32) {
                                pm.fill_rect(r, &p, id, None);
                            }
                        }
                    }
                }
                Shape::Path { parts, closed } => {
                    if let Some(pa) = path(parts, *closed) {
                        if let (Some(c), true) = (st.fill, *closed) {
                            pm.fill_path(&pa, &paint(c, true), FillRule::EvenOdd, id, None);
                        }
                        if let Some(c) = st.stroke {
                            pm.stroke_path(&pa, &paint(c, true), &stroke_of(st), id, None);
                        }
                    }
                }
                Shape::Circle { c, r } => {
                    if let Some(pa) = PathBuilder::from_circle(c[0] as f32, c[1] as f32, *r as f32) {
                        if let Some(f) = st.fill {
                            pm.fill_path(&pa, &paint(f, true), FillRule::Winding, id, None);
                        }
                        if let Some(s) = st.stroke {
                            pm.stroke_path(&pa, &paint(s, true), &stroke_of(st), id, None);
                        }
                    }
                }
                Shape::Text { pos, text: s, size, anchor, halo } => {
                    text(&mut pm, *pos, s, *size, *anchor, st.fill.unwrap_or(Rgba(0, 0, 0, 255)), *halo);
                }
            }
        }
    }
    pm.encode_png().map_err(|e| PlotError::Png(e.to_string()))
}
