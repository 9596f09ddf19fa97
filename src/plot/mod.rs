//! Floor-plan rendering of one storey: the `indoorload plot` command.
//!
//! [`render`] draws a [`PlotScene`] (walkable voxels, wall-sheet voxels,
//! space polygons, doors, graph nodes and edges of one storey; the caller
//! filters by storey) as a north-up, equal-aspect floor plan, to SVG or PNG:
//!
//! | layer (bottom to top) | drawn as |
//! |---|---|
//! | walkable voxels | squares, coloured by space id (stable qualitative [`palette`]); grey without a space |
//! | wall-sheet voxels (§4.1) | dark grey squares |
//! | spaces (§4.3.3) | outlines of their α-shape polygons |
//! | connectivity edges (§4.3.2) | thin purple lines |
//! | navigation edges (§4.4) | blue lines; dashed when not wheelchair-accessible |
//! | doors (§4.2.2) | red bar across the opening, width label in cm (`90 cm`, `? cm` unmeasured) |
//! | nodes | door red, stair orange, space dark blue, subspace white with black outline; connectivity nodes smaller |
//! | legend, scale bar, north arrow, title | outside / on top of the map |
//!
//! The SVG is built as text; the PNG is the same display list rasterised
//! with `tiny-skia` (anti-aliased paths, crisp voxel squares) with a built-in
//! 5×7 bitmap font for the labels, so no system font is needed.
//!
//! # Examples
//! ```
//! use indoorload::plot::{render, PlotFormat, PlotOptions, PlotScene};
//! let scene = PlotScene {
//!     title: "one room".into(),
//!     voxel_size: 0.1,
//!     walkable: (0..20).flat_map(|i| (0..10).map(move |j| ([i as f64 * 0.1, j as f64 * 0.1], Some(1)))).collect(),
//!     ..Default::default()
//! };
//! let svg = render(&scene, &PlotOptions::default(), PlotFormat::Svg).unwrap();
//! assert!(String::from_utf8(svg).unwrap().starts_with("<?xml"));
//! let png = render(&scene, &PlotOptions { width: 400, height: 300, ..Default::default() }, PlotFormat::Png).unwrap();
//! assert_eq!(&png[1..4], b"PNG");
//! ```

mod draw;
mod font;
mod layout;
mod raster;
mod sample;
mod svg;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::model::{Door, Edge, NavModel, Node, Space};

pub use draw::palette;
pub use layout::{Layout, nice_length};
pub use sample::sample_scene;

/// Everything drawn on one plan, in world coordinates of the dataset's CRS
/// (metres). Only x and y are used.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlotScene {
    /// Title above the map (dataset, storey).
    pub title: String,
    /// Edge length of a voxel (m); voxels are drawn as squares of this size.
    pub voxel_size: f64,
    /// Walkable voxels: centre and the space they belong to.
    pub walkable: Vec<([f64; 2], Option<i64>)>,
    /// Centres of voxels of wall sheets.
    pub wall_voxels: Vec<[f64; 2]>,
    /// Spaces of the storey (their floor polygons are outlined).
    pub spaces: Vec<Space>,
    /// Doors of the storey.
    pub doors: Vec<Door>,
    /// Nodes of either graph.
    pub nodes: Vec<Node>,
    /// Edges of either graph.
    pub edges: Vec<Edge>,
}

impl PlotScene {
    /// The spaces, doors, nodes and edges of `model` on one storey: rows
    /// whose floor-level z lies in `z` (all rows when `None`). An edge is kept
    /// when either end is kept, so a stair leaving the storey shows. Voxels
    /// are not part of the model: fill `walkable` and `wall_voxels` from the
    /// `indoor.voxel` table.
    pub fn from_model(model: &NavModel, z: Option<std::ops::Range<f64>>, voxel_size: f64) -> Self {
        let keep = |v: f64| z.as_ref().is_none_or(|r| r.contains(&v));
        let nodes: Vec<Node> = model.nodes.iter().filter(|n| keep(n.pos[2])).cloned().collect();
        let ids: std::collections::HashSet<i64> = nodes.iter().map(|n| n.id).collect();
        let title = match &z {
            Some(r) => format!("{}, z {}", model.dataset, z_range_label(r)),
            None => model.dataset.clone(),
        };
        PlotScene {
            title,
            voxel_size,
            walkable: Vec::new(),
            wall_voxels: Vec::new(),
            spaces: model.spaces.iter().filter(|s| keep(s.floor_z)).cloned().collect(),
            doors: model.doors.iter().filter(|d| keep(d.center[2])).cloned().collect(),
            edges: model.edges.iter().filter(|e| ids.contains(&e.source) || ids.contains(&e.target)).cloned().collect(),
            nodes,
        }
    }
}

/// A height range for people: `-0.54..2.55 m`, `from 2.70 m`, `below 2.70 m`
/// (2 decimals; open ends are infinite).
pub fn z_range_label(r: &std::ops::Range<f64>) -> String {
    match (r.start.is_finite(), r.end.is_finite()) {
        (true, true) => format!("{:.2}..{:.2} m", r.start, r.end),
        (true, false) => format!("from {:.2} m", r.start),
        (false, true) => format!("below {:.2} m", r.end),
        (false, false) => "all heights".to_string(),
    }
}

/// Canvas and content options of [`render`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlotOptions {
    /// Canvas width in pixels (PNG) or user units (SVG). Default 1600.
    pub width: u32,
    /// Canvas height in pixels. Default 1000.
    pub height: u32,
    /// Free border around everything, in pixels. Default 16.
    pub margin_px: f64,
    /// Draw the legend panel at the right (200 px wide). Default true.
    pub legend: bool,
    /// Draw connectivity-graph nodes and edges. Default true.
    pub connectivity: bool,
    /// Draw navigation-graph nodes and edges. Default true.
    pub navigation: bool,
    /// Label doors with their width. Default true.
    pub door_labels: bool,
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self {
            width: 1600,
            height: 1000,
            margin_px: 16.0,
            legend: true,
            connectivity: true,
            navigation: true,
            door_labels: true,
        }
    }
}

/// Output format of [`render`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotFormat {
    /// SVG 1.1 text.
    Svg,
    /// 8-bit RGBA PNG of `width` × `height` pixels.
    Png,
}

impl PlotFormat {
    /// The format named by a file extension (`.svg`, `.png`, any case).
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "svg" => Some(PlotFormat::Svg),
            "png" => Some(PlotFormat::Png),
            _ => None,
        }
    }
}

/// Why a plan could not be drawn.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// Nothing in the scene has a position.
    #[error("nothing to draw: the scene has no voxels, spaces, doors, nodes or edges (wrong --storey?)")]
    EmptyScene,
    /// The canvas leaves no room for the map.
    #[error("canvas {width}x{height} px is too small for a map with margins and legend (try at least 300x200)")]
    CanvasTooSmall {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// Voxels were given with a voxel size that is not a positive number.
    #[error("voxel_size = {0} must be positive when voxels are drawn")]
    BadVoxelSize(f64),
    /// A coordinate is NaN or infinite.
    #[error("{what} #{index}: coordinate {value} is not finite")]
    NonFinite {
        /// `walkable voxel`, `wall voxel`, `space`, `door`, `node` or `edge`.
        what: &'static str,
        /// Index (voxels) or id (model rows).
        index: i64,
        /// The value found.
        value: f64,
    },
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Png(String),
}

/// Draw `scene` as a floor plan.
///
/// # Parameters
/// * `scene`: one storey's voxels, spaces, doors, nodes, edges (world coordinates).
/// * `opts`: canvas size and which layers to draw.
/// * `format`: SVG text or PNG bytes.
///
/// # Returns
/// The encoded file: UTF-8 SVG or PNG.
///
/// # Errors
/// [`PlotError::EmptyScene`], [`PlotError::CanvasTooSmall`],
/// [`PlotError::BadVoxelSize`], [`PlotError::NonFinite`], [`PlotError::Png`].
pub fn render(scene: &PlotScene, opts: &PlotOptions, format: PlotFormat) -> Result<Vec<u8>, PlotError> {
    let layout = Layout::new(scene, opts)?;
    let list = draw::display_list(scene, opts, &layout);
    match format {
        PlotFormat::Svg => Ok(svg::to_svg(&list, opts).into_bytes()),
        PlotFormat::Png => raster::to_png(&list, opts),
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::model::{GraphKind, NodeKind};

    fn svg_doc(scene: &PlotScene, opts: &PlotOptions) -> String {
        String::from_utf8(render(scene, opts, PlotFormat::Svg).unwrap()).unwrap()
    }

    /// Elements whose class list holds every one of `tokens`.
    fn with_class<'a, 'i>(doc: &'a roxmltree::Document<'i>, tokens: &[&str]) -> Vec<roxmltree::Node<'a, 'i>> {
        doc.descendants()
            .filter(|n| n.attribute("class").is_some_and(|c| tokens.iter().all(|t| c.split(' ').any(|x| x == *t))))
            .collect()
    }

    fn f(n: roxmltree::Node, a: &str) -> f64 {
        n.attribute(a).unwrap_or_else(|| panic!("no {a}")).parse().unwrap()
    }

    #[test]
    fn svg_is_xml_with_one_element_per_door_node_and_edge() {
        let scene = sample_scene(0.1);
        let opts = PlotOptions::default();
        let text = svg_doc(&scene, &opts);
        let doc = roxmltree::Document::parse(&text).expect("SVG is well-formed XML");
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "svg");
        assert_eq!(root.tag_name().namespace(), Some("http://www.w3.org/2000/svg"));
        assert_eq!(root.attribute("width"), Some("1600"));
        assert_eq!(root.attribute("height"), Some("1000"));

        let count = |t: &[&str]| with_class(&doc, t).len();
        let nodes = |g: GraphKind, k: NodeKind| scene.nodes.iter().filter(|n| n.graph == g && n.kind == k).count();
        let edges = |g: GraphKind, wc: Option<bool>| {
            scene.edges.iter().filter(|e| e.graph == g && wc.is_none_or(|w| e.wheelchair == w)).count()
        };
        // door openings (class "door", in the doors layer) vs door nodes ("node door ...")
        let openings = with_class(&doc, &["door"]).into_iter().filter(|n| !n.attribute("class").unwrap().contains("node")).collect::<Vec<_>>();
        assert_eq!(openings.len(), scene.doors.len());
        assert!(openings.iter().all(|n| n.parent().unwrap().attribute("id") == Some("doors")));
        assert_eq!(count(&["door-label"]), scene.doors.len());
        let group = |id: &str| doc.descendants().find(|n| n.attribute("id") == Some(id)).unwrap().children().filter(|n| n.is_element()).count();
        assert_eq!(group("spaces"), scene.spaces.len());
        assert_eq!(group("doors"), scene.doors.len());
        assert_eq!(group("nodes"), scene.nodes.len());
        assert_eq!(count(&["node"]), scene.nodes.len());
        for g in [GraphKind::Navigation, GraphKind::Connectivity] {
            for k in [NodeKind::Door, NodeKind::Stair, NodeKind::Space, NodeKind::Subspace] {
                assert_eq!(count(&["node", k.as_str(), g.as_str()]), nodes(g, k), "{g:?} {k:?}");
            }
            assert_eq!(count(&["edge", g.as_str()]), edges(g, None));
            assert_eq!(count(&["edge", g.as_str(), "no-wheelchair"]), edges(g, Some(false)));
        }
        // styling: doors red, stair nodes orange, subspace white with black outline,
        // inaccessible edges dashed and the others not, connectivity thinner
        for n in &openings {
            assert!(n.attribute("stroke") == Some("#dc141e") || n.attribute("fill") == Some("#dc141e"));
        }
        for n in with_class(&doc, &["node", "stair"]) {
            assert_eq!(n.attribute("fill"), Some("#ff8c00"));
        }
        for n in with_class(&doc, &["node", "subspace"]) {
            assert_eq!((n.attribute("fill"), n.attribute("stroke")), (Some("#ffffff"), Some("#000000")));
        }
        for n in with_class(&doc, &["edge"]) {
            let dashed = n.attribute("stroke-dasharray").is_some();
            assert_eq!(dashed, n.attribute("class").unwrap().contains("no-wheelchair"));
        }
        let width = |g: &str| f(with_class(&doc, &["edge", g])[0], "stroke-width");
        assert!(width("connectivity") < width("navigation"));
        // door labels: measured widths and the unmeasured one
        let mut labels: Vec<&str> = with_class(&doc, &["door-label"]).iter().map(|n| n.text().unwrap()).collect();
        labels.sort();
        assert_eq!(labels, vec!["120 cm", "70 cm", "90 cm", "? cm"]);
        // one walkable path per space colour (plus the door openings without space), walls present
        assert_eq!(count(&["walkable"]), scene.spaces.len() + 1);
        assert_eq!(count(&["wall"]), 1);
        // legend lists what is drawn
        let legend: Vec<&str> = with_class(&doc, &["legend-label"]).iter().map(|n| n.text().unwrap()).collect();
        for l in ["door (width)", "stair node", "subspace node", "navigation edge", "not wheelchair", "connectivity edge", "wall sheet"] {
            assert!(legend.contains(&l), "legend lacks {l}: {legend:?}");
        }
        // the title is escaped text
        let mut s = scene.clone();
        s.title = "a <b> & c".into();
        let text = svg_doc(&s, &opts);
        let doc = roxmltree::Document::parse(&text).unwrap();
        assert_eq!(doc.descendants().find(|n| n.attribute("id") == Some("title")).unwrap().text(), Some("a <b> & c"));
    }

    #[test]
    fn scale_bar_is_a_round_length_at_the_map_scale_and_north_is_up() {
        let scene = sample_scene(0.1);
        for (w, h) in [(1600, 1000), (700, 500), (3000, 900)] {
            let opts = PlotOptions { width: w, height: h, ..Default::default() };
            let text = svg_doc(&scene, &opts);
            let doc = roxmltree::Document::parse(&text).unwrap();
            // pixel scale measured on the drawing: navigation door nodes 23 (x = 2.0, y = 4.15)
            // and 25 (x = 4.15, y = 2.0), in sample order
            let doors = with_class(&doc, &["node", "door", "navigation"]);
            let (a, b) = (doors[0], doors[2]);
            let px_per_m = (f(b, "cx") - f(a, "cx")) / 2.15;
            assert!(((f(b, "cy") - f(a, "cy")) / 2.15 - px_per_m).abs() < 0.01, "equal aspect, y down = south");
            assert!(px_per_m > 0.0);

            let g = doc.descendants().find(|n| n.attribute("id") == Some("scale-bar")).unwrap();
            let len_m = f(g, "data-length-m");
            let mantissa = len_m / 10f64.powf(len_m.log10().floor());
            assert!([1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-9), "{len_m} is not round");
            // the frame's drawn width
            let frame = with_class(&doc, &["scale-bar"])[0];
            let xs: Vec<f64> = frame.attribute("d").unwrap().split(['M', 'L', 'Z']).filter(|t| !t.is_empty()).map(|t| t.split(' ').next().unwrap().parse().unwrap()).collect();
            let bar_px = xs.iter().cloned().fold(f64::MIN, f64::max) - xs.iter().cloned().fold(f64::MAX, f64::min);
            assert!((bar_px - len_m * px_per_m).abs() < 0.05, "bar {bar_px} px for {len_m} m at {px_per_m} px/m");
            let layout = Layout::new(&scene, &opts).unwrap();
            let map_w = layout.map_px[2] - layout.map_px[0];
            assert!(bar_px <= 0.25 * map_w + 1e-6 && bar_px > 0.25 * map_w / 2.5 - 1e-6, "bar {bar_px} of map {map_w}");
            let label = with_class(&doc, &["scale-bar-label"])[0].text().unwrap();
            assert_eq!(label, format!("{len_m} m"));
        }
    }

    #[test]
    fn png_has_the_requested_size_red_doors_orange_stairs_and_space_colours() {
        let scene = sample_scene(0.1);
        let opts = PlotOptions { width: 900, height: 560, ..Default::default() };
        let png_bytes = render(&scene, &opts, PlotFormat::Png).unwrap();
        let dec = png::Decoder::new(std::io::Cursor::new(&png_bytes));
        let mut reader = dec.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (900, 560));
        assert_eq!(info.color_type, png::ColorType::Rgba);
        let px = |x: i64, y: i64| {
            let k = ((y as usize) * 900 + x as usize) * 4;
            [buf[k], buf[k + 1], buf[k + 2]]
        };
        let near = |p: [f64; 2], r: i64, test: &dyn Fn([u8; 3]) -> bool| {
            let (cx, cy) = (p[0].round() as i64, p[1].round() as i64);
            (-r..=r).any(|dy| (-r..=r).any(|dx| test(px(cx + dx, cy + dy))))
        };
        let red = |c: [u8; 3]| c[0] > 180 && c[1] < 70 && c[2] < 70;
        let orange = |c: [u8; 3]| c[0] > 220 && (110..170).contains(&c[1]) && c[2] < 60;
        let layout = Layout::new(&scene, &opts).unwrap();
        for d in &scene.doors {
            let p = layout.to_px([d.center[0], d.center[1]]);
            assert!(near(p, 3, &red), "no red pixel near door {} at {p:?}", d.id);
        }
        for n in scene.nodes.iter().filter(|n| n.kind == NodeKind::Stair) {
            assert!(near(layout.to_px([n.pos[0], n.pos[1]]), 2, &orange), "stair node {}", n.id);
        }
        // away from doors there is no red: room 1's south-west quarter is its palette colour
        let p = layout.to_px([sample::X0 + 1.0, sample::Y0 + 1.0]);
        assert!(!near(p, 6, &red));
        assert_eq!(px(p[0] as i64, p[1] as i64), palette(Some(1)));
        let p = layout.to_px([sample::X0 + 8.5, sample::Y0 + 3.0]);
        assert_eq!(px(p[0] as i64, p[1] as i64), palette(Some(2)));
        // wall voxels between room 1 and the corridor, away from door 1
        let p = layout.to_px([sample::X0 + 0.8, sample::Y0 + 4.15]);
        assert_eq!(px(p[0] as i64, p[1] as i64), [77, 77, 77]);
    }

    #[test]
    fn from_model_keeps_one_storey_and_the_edges_leaving_it() {
        let s = sample_scene(0.2);
        let mut model = NavModel { dataset: "d".into(), srid: 28992, spaces: s.spaces.clone(), doors: s.doors.clone(), nodes: s.nodes.clone(), edges: s.edges.clone() };
        // lift the stair top to the next storey
        model.nodes.iter_mut().filter(|n| n.id == 31).for_each(|n| n.pos[2] = 3.0);
        let g = PlotScene::from_model(&model, Some(-0.5..2.5), 0.05);
        assert_eq!(g.nodes.len(), model.nodes.len() - 1);
        assert_eq!(g.edges.len(), model.edges.len(), "the stair edge 30->31 stays");
        assert_eq!(g.spaces.len(), 4);
        let up = PlotScene::from_model(&model, Some(2.5..5.5), 0.05);
        assert_eq!(up.nodes.len(), 1);
        assert_eq!(up.edges.iter().map(|e| e.id).collect::<Vec<_>>(), vec![31]);
        assert!(up.spaces.is_empty());
        assert!(render(&up, &PlotOptions::default(), PlotFormat::Svg).is_ok());
    }

    #[test]
    fn errors_name_the_problem() {
        let opts = PlotOptions::default();
        assert!(matches!(render(&PlotScene::default(), &opts, PlotFormat::Svg), Err(PlotError::EmptyScene)));
        let mut s = sample_scene(0.2);
        s.nodes[3].pos[0] = f64::NAN;
        assert!(matches!(render(&s, &opts, PlotFormat::Png), Err(PlotError::NonFinite { what: "node", index: 4, .. })));
        let mut s = sample_scene(0.2);
        s.voxel_size = 0.0;
        assert!(matches!(render(&s, &opts, PlotFormat::Svg), Err(PlotError::BadVoxelSize(_))));
        let small = PlotOptions { width: 120, height: 60, ..Default::default() };
        assert!(matches!(render(&sample_scene(0.2), &small, PlotFormat::Png), Err(PlotError::CanvasTooSmall { .. })));
        assert_eq!(PlotFormat::from_path(Path::new("a/b.PNG")), Some(PlotFormat::Png));
        assert_eq!(PlotFormat::from_path(Path::new("plan.svg")), Some(PlotFormat::Svg));
        assert_eq!(PlotFormat::from_path(Path::new("plan.pdf")), None);
    }

    #[test]
    fn heights_and_titles_are_formatted_for_people() {
        assert_eq!(z_range_label(&(-0.535..2.545000000000004)), "-0.54..2.55 m");
        assert_eq!(z_range_label(&(2.7..f64::INFINITY)), "from 2.70 m");
        assert_eq!(z_range_label(&(f64::NEG_INFINITY..2.7)), "below 2.70 m");
        assert_eq!(draw::door_label(Some(0.906)), "91 cm");
        assert_eq!(draw::door_label(None), "? cm");
        let scene = PlotScene::from_model(&NavModel { dataset: "demo".into(), ..Default::default() }, Some(-0.535..2.545000000000004), 0.07);
        assert_eq!(scene.title, "demo, z -0.54..2.55 m");
    }

    #[test]
    fn same_scene_same_bytes_and_layers_can_be_hidden() {
        let scene = sample_scene(0.2);
        let opts = PlotOptions::default();
        assert_eq!(render(&scene, &opts, PlotFormat::Svg).unwrap(), render(&scene, &opts, PlotFormat::Svg).unwrap());
        let opts = PlotOptions { connectivity: false, legend: false, door_labels: false, ..Default::default() };
        let text = svg_doc(&scene, &opts);
        let doc = roxmltree::Document::parse(&text).unwrap();
        assert!(with_class(&doc, &["connectivity"]).is_empty());
        assert!(with_class(&doc, &["door-label"]).is_empty());
        assert!(with_class(&doc, &["legend-label"]).is_empty());
        assert_eq!(with_class(&doc, &["edge", "navigation"]).len(), scene.edges.iter().filter(|e| e.graph == GraphKind::Navigation).count());
    }
}
