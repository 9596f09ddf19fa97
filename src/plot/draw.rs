//! The scene as a display list in canvas pixels, shared by the SVG and PNG back ends.

use std::collections::HashMap;

use super::layout::{BOTTOM_H, Layout};
use super::{PlotOptions, PlotScene};
use crate::model::{GraphKind, NodeKind};

/// An sRGB colour with alpha.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Rgba(pub u8, pub u8, pub u8, pub u8);

impl Rgba {
    const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Rgba(r, g, b, 255)
    }

    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

pub(crate) const BLACK: Rgba = Rgba::rgb(0, 0, 0);
pub(crate) const WHITE: Rgba = Rgba::rgb(255, 255, 255);
const WALL: Rgba = Rgba::rgb(77, 77, 77);
const NO_SPACE: Rgba = Rgba::rgb(205, 205, 205);
const OUTLINE: Rgba = Rgba::rgb(40, 40, 40);
/// Doors and door nodes.
pub(crate) const DOOR: Rgba = Rgba::rgb(220, 20, 30);
const STAIR: Rgba = Rgba::rgb(255, 140, 0);
const SPACE_NODE: Rgba = Rgba::rgb(25, 55, 120);
const NAV_EDGE: Rgba = Rgba::rgb(30, 90, 200);
const CON_EDGE: Rgba = Rgba::rgb(130, 50, 150);

/// Qualitative palette of walkable voxels, indexed by space id modulo its
/// length (so a space keeps its colour across plots and storeys). Light
/// tones, so that edges and nodes stay readable on top; none is red,
/// orange or white (the door, stair and subspace colours).
pub const PALETTE: [[u8; 3]; 12] = [
    [166, 206, 240],
    [178, 223, 138],
    [253, 226, 150],
    [202, 178, 214],
    [141, 211, 199],
    [244, 202, 228],
    [217, 217, 140],
    [190, 186, 218],
    [204, 235, 197],
    [255, 237, 111],
    [179, 205, 227],
    [222, 203, 180],
];

/// The colour of space `id` (`None`: walkable but in no space), as RGB.
pub fn palette(id: Option<i64>) -> [u8; 3] {
    match id {
        Some(id) => PALETTE[id.rem_euclid(PALETTE.len() as i64) as usize],
        None => [NO_SPACE.0, NO_SPACE.1, NO_SPACE.2],
    }
}

fn space_colour(id: Option<i64>) -> Rgba {
    let [r, g, b] = palette(id);
    Rgba::rgb(r, g, b)
}

/// Paint of one item.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Style {
    pub fill: Option<Rgba>,
    pub stroke: Option<Rgba>,
    pub width: f64,
    pub dash: Option<[f64; 2]>,
}

impl Style {
    fn fill(c: Rgba) -> Self {
        Style { fill: Some(c), stroke: None, width: 0.0, dash: None }
    }
    fn stroke(c: Rgba, width: f64) -> Self {
        Style { fill: None, stroke: Some(c), width, dash: None }
    }
    fn both(fill: Rgba, stroke: Rgba, width: f64) -> Self {
        Style { fill: Some(fill), stroke: Some(stroke), width, dash: None }
    }
}

/// Horizontal text alignment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Anchor {
    Start,
    Middle,
    End,
}

/// Geometry of an item, in canvas pixels.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Shape {
    /// Axis-aligned rectangles x, y, w, h (voxel runs; drawn without anti-aliasing).
    Rects(Vec<[f64; 4]>),
    /// Rings (closed) or polylines (open).
    Path { parts: Vec<Vec<[f64; 2]>>, closed: bool },
    /// A circle.
    Circle { c: [f64; 2], r: f64 },
    /// A label; `pos` is the baseline point; `halo` draws a white outline first.
    Text { pos: [f64; 2], text: String, size: f64, anchor: Anchor, halo: bool },
}

/// One drawn element: an SVG element with `class`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Item {
    pub class: String,
    pub shape: Shape,
    pub style: Style,
}

/// A layer: an SVG `<g id=…>`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Group {
    pub id: &'static str,
    pub items: Vec<Item>,
    /// Extra attributes of the `<g>` (the scale bar's length).
    pub attrs: Vec<(&'static str, String)>,
}

impl Group {
    fn new(id: &'static str) -> Self {
        Group { id, items: Vec::new(), attrs: Vec::new() }
    }
    fn push(&mut self, class: impl Into<String>, shape: Shape, style: Style) {
        self.items.push(Item { class: class.into(), shape, style });
    }
}

/// Everything to draw, bottom first.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DisplayList {
    pub groups: Vec<Group>,
    pub title: String,
}

/// Node style and class by graph and kind.
fn node_style(graph: GraphKind, kind: NodeKind) -> (Style, f64) {
    let r = match graph {
        GraphKind::Navigation => 4.5,
        GraphKind::Connectivity => 3.0,
    };
    let s = match kind {
        NodeKind::Door => Style::both(DOOR, BLACK, 0.6),
        NodeKind::Stair => Style::both(STAIR, BLACK, 0.6),
        NodeKind::Space => Style::both(SPACE_NODE, WHITE, 0.8),
        NodeKind::Subspace => Style::both(WHITE, BLACK, 1.2),
    };
    (s, r)
}

/// Door width label in whole centimetres (`90 cm`), or `? cm` when not measured.
pub(crate) fn door_label(width: Option<f64>) -> String {
    match width {
        Some(w) if w.is_finite() => format!("{:.0} cm", w * 100.0),
        _ => "? cm".to_string(),
    }
}

/// Scale bar label: `5 m`, `0.5 m`, `200 m`.
pub(crate) fn length_label(m: f64) -> String {
    let s = format!("{m:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("{s} m")
}

/// Voxels merged into runs along x: per colour, rectangles in pixels.
///
/// Voxel centres lie on a grid of pitch `size` through `base` (any one
/// voxel centre); rounding puts each back on it, so runs tile without gaps.
fn voxel_runs(
    voxels: impl Iterator<Item = ([f64; 2], Option<i64>)>,
    base: [f64; 2],
    size: f64,
    layout: &Layout,
) -> Vec<(Option<i64>, Vec<[f64; 4]>)> {
    let mut cells: Vec<(Option<i64>, i64, i64)> = voxels
        .map(|(p, id)| (id, -((p[1] - base[1]) / size).round() as i64, ((p[0] - base[0]) / size).round() as i64))
        .collect();
    // by colour, then top row first, then left to right
    cells.sort_unstable();
    cells.dedup();
    let mut by_colour: Vec<(Option<i64>, Vec<[f64; 4]>)> = Vec::new();
    let s = layout.px_per_m * size;
    let mut k = 0;
    while k < cells.len() {
        let (id, j, i0) = cells[k];
        let mut i1 = i0;
        while k + 1 < cells.len() && cells[k + 1] == (id, j, i1 + 1) {
            k += 1;
            i1 += 1;
        }
        k += 1;
        // top-left corner of cell (i0, j); j counts downwards
        let p = layout.to_px([base[0] + (i0 as f64 - 0.5) * size, base[1] - (j as f64 - 0.5) * size]);
        let rect = [p[0], p[1], (i1 - i0 + 1) as f64 * s, s];
        match by_colour.last_mut() {
            Some((last, rects)) if *last == id => rects.push(rect),
            _ => by_colour.push((id, vec![rect])),
        }
    }
    by_colour
}

/// Build the display list of `scene` laid out by `layout`.
pub(crate) fn display_list(scene: &PlotScene, opts: &PlotOptions, layout: &Layout) -> DisplayList {
    let mut groups = Vec::new();
    let px = |p: [f64; 3]| layout.to_px([p[0], p[1]]);

    let mut walkable = Group::new("walkable");
    let mut walls = Group::new("walls");
    let base = scene.walkable.first().map(|v| v.0).or(scene.wall_voxels.first().copied());
    if let Some(b) = base {
        let size = scene.voxel_size;
        for (id, rects) in voxel_runs(scene.walkable.iter().copied(), b, size, layout) {
            walkable.push(
                format!("walkable space-{}", id.map_or("none".to_string(), |i| i.to_string())),
                Shape::Rects(rects),
                Style::fill(space_colour(id)),
            );
        }
        for (_, rects) in voxel_runs(scene.wall_voxels.iter().map(|p| (*p, None)), b, size, layout) {
            walls.push("wall", Shape::Rects(rects), Style::fill(WALL));
        }
    }
    groups.push(walkable);
    groups.push(walls);

    let mut spaces = Group::new("spaces");
    let mut sorted: Vec<_> = scene.spaces.iter().collect();
    sorted.sort_by_key(|s| s.id);
    for s in &sorted {
        let parts: Vec<Vec<[f64; 2]>> = s
            .polygons
            .iter()
            .flat_map(|p| std::iter::once(&p.exterior).chain(&p.holes))
            .filter(|r| r.len() >= 2)
            .map(|r| r.iter().map(|q| layout.to_px(*q)).collect())
            .collect();
        if !parts.is_empty() {
            spaces.push(format!("space {}", s.kind.as_str()), Shape::Path { parts, closed: true }, Style::stroke(OUTLINE, 1.2));
        }
    }
    groups.push(spaces);

    let node_pos: HashMap<i64, [f64; 3]> = scene.nodes.iter().map(|n| (n.id, n.pos)).collect();
    let edge_group = |graph: GraphKind, id: &'static str| {
        let mut g = Group::new(id);
        let mut edges: Vec<_> = scene.edges.iter().filter(|e| e.graph == graph).collect();
        edges.sort_by_key(|e| e.id);
        for e in edges {
            let line: Vec<[f64; 3]> = if e.line.len() >= 2 {
                e.line.clone()
            } else {
                match (node_pos.get(&e.source), node_pos.get(&e.target)) {
                    (Some(a), Some(b)) => vec![*a, *b],
                    _ => continue,
                }
            };
            let pts: Vec<[f64; 2]> = line.iter().map(|p| px(*p)).collect();
            let (colour, width, dash) = match graph {
                GraphKind::Navigation => (NAV_EDGE, 2.2, [7.0, 4.0]),
                GraphKind::Connectivity => (CON_EDGE, 0.9, [3.0, 2.5]),
            };
            let mut style = Style::stroke(colour, width);
            let mut class = format!("edge {}", graph.as_str());
            if !e.wheelchair {
                style.dash = Some(dash);
                class.push_str(" no-wheelchair");
            }
            g.push(class, Shape::Path { parts: vec![pts], closed: false }, style);
        }
        g
    };
    if opts.connectivity {
        groups.push(edge_group(GraphKind::Connectivity, "connectivity-edges"));
    }
    if opts.navigation {
        groups.push(edge_group(GraphKind::Navigation, "navigation-edges"));
    }

    // doors: a bar across the opening (along the wall), or a square when the direction is unknown
    let mut doors = Group::new("doors");
    let mut labels = Group::new("labels");
    let mut sorted: Vec<_> = scene.doors.iter().collect();
    sorted.sort_by_key(|d| d.id);
    for d in sorted {
        let c = px(d.center);
        let half = (d.width_m.filter(|w| w.is_finite() && *w > 0.0).unwrap_or(0.0) * layout.px_per_m / 2.0).max(4.0);
        let shape = match d.normal.filter(|n| n[0].is_finite() && n[1].is_finite() && (n[0] != 0.0 || n[1] != 0.0)) {
            Some(n) => {
                let l = (n[0] * n[0] + n[1] * n[1]).sqrt();
                // along the wall = normal turned by 90°; canvas y is flipped
                let t = [-n[1] / l, n[0] / l];
                let (dx, dy) = (t[0] * half, -t[1] * half);
                Shape::Path { parts: vec![vec![[c[0] - dx, c[1] - dy], [c[0] + dx, c[1] + dy]]], closed: false }
            }
            None => Shape::Path {
                parts: vec![vec![[c[0] - 4.0, c[1] - 4.0], [c[0] + 4.0, c[1] - 4.0], [c[0] + 4.0, c[1] + 4.0], [c[0] - 4.0, c[1] + 4.0]]],
                closed: true,
            },
        };
        let style = match shape {
            Shape::Path { closed: true, .. } => Style::fill(DOOR),
            _ => Style::stroke(DOOR, 4.0),
        };
        doors.push("door", shape, style);
        if opts.door_labels {
            labels.push(
                "door-label",
                Shape::Text { pos: [c[0] + 7.0, c[1] - 7.0], text: door_label(d.width_m), size: 11.0, anchor: Anchor::Start, halo: true },
                Style::fill(DOOR),
            );
        }
    }
    groups.push(doors);

    let mut nodes = Group::new("nodes");
    let mut sorted: Vec<_> = scene
        .nodes
        .iter()
        .filter(|n| match n.graph {
            GraphKind::Navigation => opts.navigation,
            GraphKind::Connectivity => opts.connectivity,
        })
        .collect();
    // connectivity (small) on top of navigation (large) so both stay visible
    sorted.sort_by_key(|n| (n.graph == GraphKind::Connectivity, n.id));
    for n in sorted {
        let (style, r) = node_style(n.graph, n.kind);
        nodes.push(format!("node {} {}", n.kind.as_str(), n.graph.as_str()), Shape::Circle { c: px(n.pos), r }, style);
    }
    groups.push(nodes);
    groups.push(labels);

    groups.push(scale_bar(layout, opts));
    groups.push(voxel_note(scene, layout, opts));
    groups.push(north_arrow(layout));
    if opts.legend {
        groups.push(legend(scene, opts, layout));
    }
    DisplayList { groups, title: scene.title.clone() }
}

fn scale_bar(layout: &Layout, opts: &PlotOptions) -> Group {
    let mut g = Group::new("scale-bar");
    let len_px = layout.scale_bar_m * layout.px_per_m;
    let x0 = layout.map_px[0];
    let y = opts.height as f64 - opts.margin_px.max(0.0) - BOTTOM_H + 14.0;
    g.attrs.push(("data-length-m", format!("{}", layout.scale_bar_m)));
    g.attrs.push(("data-length-px", format!("{len_px:.3}")));
    // two halves, black and white, in a black frame
    let h = 6.0;
    g.push("scale-bar-half", Shape::Rects(vec![[x0, y, len_px / 2.0, h]]), Style::fill(BLACK));
    g.push("scale-bar-half", Shape::Rects(vec![[x0 + len_px / 2.0, y, len_px / 2.0, h]]), Style::fill(WHITE));
    g.push(
        "scale-bar",
        Shape::Path { parts: vec![vec![[x0, y], [x0 + len_px, y], [x0 + len_px, y + h], [x0, y + h]]], closed: true },
        Style::stroke(BLACK, 1.0),
    );
    g.push(
        "scale-bar-label",
        Shape::Text { pos: [x0 + len_px + 8.0, y + h + 1.0], text: length_label(layout.scale_bar_m), size: 12.0, anchor: Anchor::Start, halo: false },
        Style::fill(BLACK),
    );
    g
}

/// `voxel 0.05 m` at the right end of the band below the map.
fn voxel_note(scene: &PlotScene, layout: &Layout, opts: &PlotOptions) -> Group {
    let mut g = Group::new("notes");
    if scene.voxel_size > 0.0 && !(scene.walkable.is_empty() && scene.wall_voxels.is_empty()) {
        let y = opts.height as f64 - opts.margin_px.max(0.0) - BOTTOM_H + 21.0;
        g.push(
            "voxel-note",
            Shape::Text { pos: [layout.map_px[2], y], text: format!("voxel {}", length_label(scene.voxel_size)), size: 12.0, anchor: Anchor::End, halo: false },
            Style::fill(BLACK),
        );
    }
    g
}

fn north_arrow(layout: &Layout) -> Group {
    let mut g = Group::new("north-arrow");
    let x = layout.map_px[2] - 14.0;
    let y = layout.map_px[1] + 4.0;
    g.push(
        "north-arrow",
        Shape::Path { parts: vec![vec![[x, y], [x + 7.0, y + 22.0], [x, y + 17.0], [x - 7.0, y + 22.0]]], closed: true },
        Style::both(BLACK, BLACK, 1.0),
    );
    g.push(
        "north-label",
        Shape::Text { pos: [x, y + 36.0], text: "N".into(), size: 12.0, anchor: Anchor::Middle, halo: true },
        Style::fill(BLACK),
    );
    g
}

/// Draws a legend symbol centred at height y.
type Symbol = Box<dyn Fn(f64) -> (Shape, Style)>;

fn legend(scene: &PlotScene, opts: &PlotOptions, layout: &Layout) -> Group {
    let mut g = Group::new("legend");
    let x = layout.map_px[2] + 14.0;
    let mut y = layout.map_px[1] + 6.0;
    let text = |g: &mut Group, y: f64, t: &str| {
        g.push(
            "legend-label",
            Shape::Text { pos: [x + 30.0, y + 4.0], text: t.into(), size: 12.0, anchor: Anchor::Start, halo: false },
            Style::fill(BLACK),
        );
    };
    let mut rows: Vec<(&str, Symbol)> = Vec::new();
    let has_node = |k: NodeKind| scene.nodes.iter().any(|n| n.kind == k);
    let has_edge = |gk: GraphKind, wc: Option<bool>| {
        scene.edges.iter().any(|e| e.graph == gk && wc.is_none_or(|w| e.wheelchair == w))
    };
    if !scene.walkable.is_empty() {
        rows.push(("walkable (by space)", Box::new(move |y| (Shape::Rects(vec![[x + 6.0, y - 6.0, 12.0, 12.0]]), Style::fill(space_colour(Some(0)))))));
    }
    if !scene.wall_voxels.is_empty() {
        rows.push(("wall sheet", Box::new(move |y| (Shape::Rects(vec![[x + 6.0, y - 6.0, 12.0, 12.0]]), Style::fill(WALL)))));
    }
    if !scene.spaces.is_empty() {
        rows.push((
            "space outline",
            Box::new(move |y| {
                (
                    Shape::Path { parts: vec![vec![[x + 5.0, y - 6.0], [x + 19.0, y - 6.0], [x + 19.0, y + 6.0], [x + 5.0, y + 6.0]]], closed: true },
                    Style::stroke(OUTLINE, 1.2),
                )
            }),
        ));
    }
    if !scene.doors.is_empty() {
        rows.push(("door (width)", Box::new(move |y| (Shape::Path { parts: vec![vec![[x + 12.0, y - 7.0], [x + 12.0, y + 7.0]]], closed: false }, Style::stroke(DOOR, 4.0)))));
    }
    let node_row = |k: NodeKind| -> Symbol {
        Box::new(move |y| {
            let (s, _) = node_style(GraphKind::Navigation, k);
            (Shape::Circle { c: [x + 12.0, y], r: 4.5 }, s)
        })
    };
    for (k, label) in [
        (NodeKind::Door, "door node"),
        (NodeKind::Stair, "stair node"),
        (NodeKind::Space, "space node"),
        (NodeKind::Subspace, "subspace node"),
    ] {
        if has_node(k) {
            rows.push((label, node_row(k)));
        }
    }
    let edge_row = |c: Rgba, w: f64, dash: Option<[f64; 2]>| -> Symbol {
        Box::new(move |y| {
            let mut s = Style::stroke(c, w);
            s.dash = dash;
            (Shape::Path { parts: vec![vec![[x + 1.0, y], [x + 23.0, y]]], closed: false }, s)
        })
    };
    if opts.navigation && has_edge(GraphKind::Navigation, Some(true)) {
        rows.push(("navigation edge", edge_row(NAV_EDGE, 2.2, None)));
    }
    if opts.navigation && has_edge(GraphKind::Navigation, Some(false)) {
        rows.push(("not wheelchair", edge_row(NAV_EDGE, 2.2, Some([7.0, 4.0]))));
    }
    if opts.connectivity && has_edge(GraphKind::Connectivity, None) {
        rows.push(("connectivity edge", edge_row(CON_EDGE, 0.9, None)));
    }
    for (label, sym) in rows {
        y += 18.0;
        let (shape, style) = sym(y);
        g.push("legend-symbol", shape, style);
        text(&mut g, y, label);
    }
    // the spaces' colours
    let mut spaces: Vec<_> = scene.spaces.iter().collect();
    spaces.sort_by_key(|s| s.id);
    let bottom = layout.map_px[3];
    if !spaces.is_empty() && !scene.walkable.is_empty() {
        y += 26.0;
        g.push(
            "legend-label",
            Shape::Text { pos: [x + 6.0, y + 4.0], text: "spaces".into(), size: 12.0, anchor: Anchor::Start, halo: false },
            Style::fill(BLACK),
        );
        for (k, s) in spaces.iter().enumerate() {
            if y + 36.0 > bottom {
                let more = spaces.len() - k;
                text(&mut g, y + 18.0, &format!("+{more} more"));
                break;
            }
            y += 18.0;
            g.push("legend-symbol", Shape::Rects(vec![[x + 6.0, y - 6.0, 12.0, 12.0]]), Style::fill(space_colour(Some(s.id))));
            text(&mut g, y, &format!("{} {}", s.id, s.kind.as_str()));
        }
    }
    g
}
