//! The IndoorGML 1.0 (1.0.3 schemas) document writer.
//!
//! Layout of the document (element order as in `indoorgmlcore.xsd` and
//! `indoorgmlnavi.xsd`):
//!
//! ```text
//! core:IndoorFeatures            gml:name = dataset, gml:boundedBy = 3D envelope
//!   core:PrimalSpaceFeatures
//!     navi:GeneralSpace          rooms, halls          ┐ cellSpaceGeometry (Solid or Polygon),
//!     navi:TransitionSpace       corridors, stairs,    │ core:duality → connectivity State,
//!                                slopes                │ navi:class / function / usage
//!     navi:ConnectionSpace       doors (thin box)      ┘
//!   core:MultiLayeredGraph
//!     core:SpaceLayer SL_con     connectivity NRG      State: duality, connects, Point
//!     core:SpaceLayer SL_nav     navigation graph      Transition: weight, connects, LineString
//!     core:SpaceLayer SL_wch     wheelchair NRG
//!     core:interEdges            InterLayerConnections nav→con, nav→wch
//! ```
//!
//! The whole model is checked and prepared before the first byte is written,
//! so an error never leaves half a document behind; the XML is then streamed.

use std::io::{BufWriter, Write};

use std::collections::{BTreeMap, BTreeSet, HashSet};

use super::door_cell::{door_footprint, door_normal, door_reach_footprint};
use super::ids;
use super::layers::{CellRef, DualSpace, Layer, LayerKind, edge_line, transition_weight};
use super::options::{CellGeometry, CoordEncoding, GmlOptions};
use super::partition::{Footprint, PartitionParams, partition, shared_boundaries};
use super::solid::{Face3, Floor, extrude_on, floor_face, normalise_polygon, simplify_polygon};
use super::transition_lines::{CellExtent, LineParams, LineReport, check_transitions};
use super::xml::XmlWriter;
use super::GmlError;
use super::error::unique_ids;
use crate::model::{Door, Edge, GraphKind, NavModel, Node, NodeKind, Polygon2, Space, SpaceKind};

const NS_CORE: &str = "http://www.opengis.net/indoorgml/1.0/core";
const NS_NAVI: &str = "http://www.opengis.net/indoorgml/1.0/navigation";
const NS_GML: &str = "http://www.opengis.net/gml/3.2";
const NS_XLINK: &str = "http://www.w3.org/1999/xlink";
const NS_XSI: &str = "http://www.w3.org/2001/XMLSchema-instance";
const SCHEMA_LOCATION: &str = "http://www.opengis.net/indoorgml/1.0/core \
    http://schemas.opengis.net/indoorgml/1.0/indoorgmlcore.xsd \
    http://www.opengis.net/indoorgml/1.0/navigation \
    http://schemas.opengis.net/indoorgml/1.0/indoorgmlnavi.xsd";

/// Code spaces of the navi class/function/usage codes: this crate's own
/// vocabulary (the model's kinds), since a scan gives no room function.
const CODESPACE_CLASS: &str = "urn:x-indoorload:codes:class";
const CODESPACE_FUNCTION: &str = "urn:x-indoorload:codes:function";
const CODESPACE_USAGE: &str = "urn:x-indoorload:codes:usage";

/// `core:class` of every SpaceLayer: all three describe physical space.
const LAYER_CLASS: &str = "TOPOGRAPHIC";

/// `srsDimension` of every geometry: all coordinates are x y z.
const SRS_DIMENSION: &str = "3";

/// A GML composite of several parts: its element and the element wrapping each part.
struct Composite {
    element: &'static str,
    member: &'static str,
}

/// The parts of a cell's solid (several floor polygons).
const COMPOSITE_SOLID: Composite = Composite { element: "gml:CompositeSolid", member: "gml:solidMember" };
/// The parts of a cell's floor surface or a boundary's wall faces.
const COMPOSITE_SURFACE: Composite = Composite { element: "gml:CompositeSurface", member: "gml:surfaceMember" };

/// The attributes of a GML geometry: `gml:id = id`, then `srs` (the
/// `srsName`/`srsDimension` pair on an outermost geometry, none on a part).
fn with_id<'a>(id: &'a str, srs: &[(&'a str, &'a str)]) -> Vec<(&'a str, &'a str)> {
    let mut attrs = vec![("gml:id", id)];
    attrs.extend_from_slice(srs);
    attrs
}

/// Write `model` as one IndoorGML 1.0 document to `out`.
///
/// # Parameters
/// * `model`: the spaces, doors and both graphs of one dataset.
/// * `opts`: geometry kind, CRS name, door-cell sizes, coordinate rounding.
/// * `out`: any writer; it is buffered internally.
///
/// # Errors
/// Invalid options, a model that cannot be written (duplicate ids, an edge
/// to a missing node, non-finite coordinates, a ring with < 3 points, a
/// non-positive height when solids are asked for), or an I/O error. All but
/// I/O errors are found before anything is written.
///
/// # Examples
/// ```
/// use indoorload::indoorgml::{write_indoorgml, GmlOptions};
/// use indoorload::model::*;
/// let model = NavModel {
///     dataset: "one room".into(),
///     srid: 28992,
///     spaces: vec![Space { id: 1, kind: SpaceKind::Room, floor_z: 0.0, height_m: 2.8, area_m2: 12.0,
///         polygons: vec![Polygon2 { exterior: vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]], holes: vec![] }], transit: false }],
///     nodes: vec![Node { id: 1, graph: GraphKind::Connectivity, kind: NodeKind::Space,
///         space_id: Some(1), door_id: None, pos: [2.0, 1.5, 0.0] }],
///     ..Default::default()
/// };
/// let mut gml = Vec::new();
/// write_indoorgml(&model, &GmlOptions::default(), &mut gml).unwrap();
/// let gml = String::from_utf8(gml).unwrap();
/// assert!(gml.contains(r#"<navi:GeneralSpace gml:id="CS_1">"#));
/// assert!(gml.contains(r##"<core:duality xlink:href="#ST_con_1"/>"##));
/// ```
pub fn write_indoorgml(model: &NavModel, opts: &GmlOptions, out: impl Write) -> Result<GmlReport, GmlError> {
    opts.validate()?;
    let steep = steep_ramp_edges(model, opts.max_ramp_gradient);
    let limited;
    let model = if steep.is_empty() {
        model
    } else {
        let mut m = model.clone();
        for e in &mut m.edges {
            if steep.contains(&(e.graph, e.id)) {
                e.wheelchair = false;
            }
        }
        limited = m;
        &limited
    };
    let mut cells = plan_cells(model, opts)?;
    let cuts = partition_cells(&mut cells, opts);
    let footprints: BTreeMap<CellRef, CellExtent> =
        cells.iter().map(|c| (c.cell, CellExtent { parts: c.parts.clone(), z0: c.z0, z1: c.z1 })).collect();
    let checked = check_transitions(
        model,
        &footprints,
        &LineParams { tol: opts.min_vertex_distance_m, max_outside: opts.max_outside_m },
    );
    let no_geometry: HashSet<(GraphKind, i64)> =
        checked.report.unrepaired.iter().map(|(g, id, _)| (*g, *id)).collect();
    let clean = NavModel { edges: checked.edges, ..model.clone() };
    let plan = Plan::new(&clean, opts, cells, no_geometry)?;
    let mut w = XmlWriter::new(BufWriter::new(out))?;
    plan.write(&mut w)?;
    w.finish()?;
    let count = |k: BoundaryKind| plan.boundaries.iter().filter(|b| b.kind == k).count();
    Ok(GmlReport {
        cuts,
        connection_boundaries: count(BoundaryKind::Connection),
        transfer_boundaries: count(BoundaryKind::Transfer),
        other_boundaries: count(BoundaryKind::Plain),
        lines: checked.report,
    })
}

/// Edges on a slope (an end node in a slope space) whose own rise over run
/// exceeds `limit`: closed to wheelchairs in the export.
fn steep_ramp_edges(model: &NavModel, limit: f64) -> HashSet<(GraphKind, i64)> {
    let slopes: BTreeSet<i64> = model.spaces.iter().filter(|s| s.kind == SpaceKind::Slope).map(|s| s.id).collect();
    if slopes.is_empty() {
        return HashSet::new();
    }
    let nodes: BTreeMap<i64, &Node> = model.nodes.iter().map(|n| (n.id, n)).collect();
    let mut out = HashSet::new();
    for e in model.edges.iter().filter(|e| e.wheelchair) {
        let (Some(a), Some(b)) = (nodes.get(&e.source), nodes.get(&e.target)) else { continue };
        let on_slope = [a, b].iter().any(|n| n.door_id.is_none() && n.space_id.is_some_and(|s| slopes.contains(&s)));
        let line = edge_line(e, &model.nodes.iter().map(|n| (n.id, n.pos)).collect());
        let run: f64 = line.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum();
        let rise = (b.pos[2] - a.pos[2]).abs();
        if on_slope && run > 0.0 && rise / run > limit {
            out.insert((e.graph, e.id));
        }
    }
    out
}

/// What [`write_indoorgml`] repaired or left out, for the export's log.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GmlReport {
    /// Cells cut back so the cells form a partition: `(cell, cut by, overlap m²)`.
    pub cuts: Vec<(CellRef, CellRef, f64)>,
    /// `navi:ConnectionBoundary` surfaces written (a door meets a space).
    pub connection_boundaries: usize,
    /// `navi:TransferBoundary` surfaces written (two spaces joined by a
    /// connectivity edge meet without a door).
    pub transfer_boundaries: usize,
    /// Plain `core:CellSpaceBoundary` surfaces (cells that touch but are not
    /// joined in the graph).
    pub other_boundaries: usize,
    /// Refused, rerouted and geometry-less Transitions.
    pub lines: LineReport,
}

impl GmlReport {
    /// One line for the export's log.
    pub fn summary(&self) -> String {
        format!(
            "{} cell cut(s) for a partition; {} ConnectionBoundary, {} TransferBoundary, {} other boundaries; {}",
            self.cuts.len(),
            self.connection_boundaries,
            self.transfer_boundaries,
            self.other_boundaries,
            self.lines.summary()
        )
    }
}

/// Class of a cell boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum BoundaryKind {
    /// A door cell meets a space.
    Connection,
    /// Two spaces joined by a connectivity edge meet without a door.
    Transfer,
    /// Two cells touch but are not joined in the graph.
    Plain,
}

/// A boundary ready to write.
struct BoundaryPlan {
    id: String,
    kind: BoundaryKind,
    a: CellRef,
    b: CellRef,
    line: Vec<[f64; 2]>,
    /// Bottom of the surface at each vertex of `line`: the higher of the
    /// two cells' floors there.
    bottom: Vec<f64>,
    z0: f64,
    z1: f64,
    /// The dual connectivity Transition (edge id).
    dual: Option<i64>,
}

/// A cell ready to write.
struct CellPlan {
    cell: CellRef,
    element: &'static str,
    name: String,
    description: String,
    codes: [&'static str; 3],
    /// Normalised floor polygons (empty: no geometry); after
    /// [`partition_cells`], the cell's share of the partition.
    parts: Vec<Polygon2>,
    /// Doors: the nominal box (see [`super::door_cell`]).
    nominal: Vec<Polygon2>,
    /// Doors: the least opening area kept.
    min_area: f64,
    /// Cut order of spaces (0: stairs and slopes, see [`super::partition`]).
    rank: u8,
    /// The floor: level, or a ramp's slope.
    floor: Floor,
    /// Lowest point of the floor (the partition compares z ranges).
    z0: f64,
    /// The level ceiling.
    z1: f64,
    /// `core:externalReference` attributes (name URI, value), see [`ACCESS_SCHEME`].
    attributes: Vec<(String, String)>,
}

/// Everything to write, checked.
struct Plan<'a> {
    model: &'a NavModel,
    opts: &'a GmlOptions,
    srs: String,
    cells: Vec<CellPlan>,
    boundaries: Vec<BoundaryPlan>,
    /// Cell → ids of the boundaries that bound it.
    cell_boundaries: BTreeMap<CellRef, Vec<String>>,
    /// Connectivity edge id → its dual boundary's id.
    transition_boundary: BTreeMap<i64, String>,
    /// Edges written without geometry (their line leaves their cells).
    no_geometry: HashSet<(GraphKind, i64)>,
    dual: DualSpace<'a>,
    bounds: Bounds,
}

/// Axis-aligned 3D bounds of everything written.
#[derive(Default)]
struct Bounds(Option<([f64; 3], [f64; 3])>);

impl Bounds {
    fn add(&mut self, p: [f64; 3]) {
        let (lo, hi) = self.0.get_or_insert((p, p));
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
}

/// `Err(NonFinite)` naming the first value of `vals` that is not finite.
pub(super) fn finite(what: &'static str, id: i64, field: &'static str, vals: &[f64]) -> Result<(), GmlError> {
    match vals.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(GmlError::NonFinite { what, id, field, value }),
        None => Ok(()),
    }
}

/// Space `space_id`'s polygon number `k`, checked (every coordinate finite)
/// and normalised ([`normalise_polygon`]); the GML and GeoJSON writers share it.
pub(super) fn checked_polygon(space_id: i64, k: usize, p: &Polygon2) -> Result<Polygon2, GmlError> {
    for ring in std::iter::once(&p.exterior).chain(&p.holes) {
        finite("space", space_id, "polygon", &ring.concat())?;
    }
    normalise_polygon(p).map_err(|e| GmlError::DegenerateRing { space_id, polygon: k, ring: e.ring, distinct: e.distinct })
}

fn positive(what: &'static str, id: i64, field: &'static str, value: f64) -> Result<(), GmlError> {
    if value > 0.0 { Ok(()) } else { Err(GmlError::NonPositive { what, id, field, value }) }
}

/// navi element and class / function / usage codes of a space: by its kind,
/// and for a landing or vestibule (a room or hall of class
/// TransitionSpace) `landing` when no door leads to it, else `vestibule`.
fn space_codes(s: &Space, doors: &[Door]) -> (&'static str, [&'static str; 3]) {
    let element = match s.class() {
        "TransitionSpace" => "navi:TransitionSpace",
        _ => "navi:GeneralSpace",
    };
    let codes = match s.kind {
        _ if s.transit => {
            let has_door = doors.iter().any(|d| d.space_a == Some(s.id) || d.space_b == Some(s.id));
            [if has_door { "vestibule" } else { "landing" }, "vertical transition", "passage"]
        }
        SpaceKind::Room => ["room", "general", "unknown"],
        SpaceKind::Hall => ["hall", "general", "unknown"],
        SpaceKind::Corridor => ["corridor", "horizontal transition", "passage"],
        SpaceKind::Stair => ["stair", "vertical transition", "passage"],
        SpaceKind::Slope => ["slope", "vertical transition", "passage"],
    };
    (element, codes)
}

/// Codes of a door cell.
const DOOR_CODES: [&str; 3] = ["door", "connection", "passage"];

/// Codes of an exterior door's cell (an AnchorSpace: where the building is
/// entered).
const ANCHOR_CODES: [&str; 3] = ["entrance", "anchor", "passage"];

/// `gml:name` of a State: what it stands for.
fn state_name(n: &Node) -> String {
    match (n.kind, n.space_id, n.door_id) {
        (_, _, Some(d)) => format!("door {d}"),
        (NodeKind::Space, Some(s), _) => format!("space {s}"),
        (NodeKind::Stair, Some(s), _) => format!("stair {s} end {}", n.id),
        (NodeKind::Subspace, Some(s), _) => format!("space {s} subspace {}", n.id),
        (kind, _, _) => format!("{} {}", kind.as_str(), n.id),
    }
}

fn opt_num(v: Option<f64>) -> String {
    v.map_or_else(|| "unknown".to_string(), |v| v.to_string())
}

fn opt_id(v: Option<i64>) -> String {
    v.map_or_else(|| "none".to_string(), |v| v.to_string())
}

/// Scheme of the typed accessibility attributes written as
/// `core:externalReference`s: `informationSystem` is this prefix followed by
/// the attribute name, `externalObject/name` its value (README, "IndoorGML
/// attributes").
pub const ACCESS_SCHEME: &str = "urn:x-indoorload:attribute:";

fn num_text(v: f64) -> String {
    v.to_string()
}

/// Check every space and door and prepare its cell (before the partition).
fn plan_cells(model: &NavModel, opts: &GmlOptions) -> Result<Vec<CellPlan>, GmlError> {
    let geometry = opts.cell_geometry != CellGeometry::None;
    let solid = opts.cell_geometry == CellGeometry::Solid;
    let tol = opts.min_vertex_distance_m;
    let mut cells = Vec::with_capacity(model.spaces.len() + model.doors.len());

    unique_ids("space", model.spaces.iter().map(|s| s.id))?;
    let mut spaces: Vec<&Space> = model.spaces.iter().collect();
    spaces.sort_by_key(|s| s.id);
    for s in spaces {
        finite("space", s.id, "floor_z", &[s.floor_z])?;
        finite("space", s.id, "height_m", &[s.height_m])?;
        let mut parts = Vec::new();
        if geometry {
            if solid && !s.polygons.is_empty() {
                positive("space", s.id, "height_m", s.height_m)?;
            }
            for (k, p) in s.polygons.iter().enumerate() {
                parts.extend(simplify_polygon(&checked_polygon(s.id, k, p)?, tol));
            }
        }
        let (element, codes) = space_codes(s, &model.doors);
        // a stair or slope cell reaches down to its lowest end node (its
        // floor_z is that of the walkable voxels it was grown from, which may
        // miss the lower flight)
        let vertical = matches!(s.kind, SpaceKind::Stair | SpaceKind::Slope);
        let z0 = if vertical {
            model
                .nodes
                .iter()
                .filter(|n| n.space_id == Some(s.id) && n.door_id.is_none() && n.pos[2].is_finite())
                .map(|n| n.pos[2])
                .fold(s.floor_z, f64::min)
        } else {
            s.floor_z
        };
        // a ramp's cell follows its slope: its floor is the plane through its
        // lowest and highest end, level across (if the ceiling clears it)
        let z1 = s.floor_z + s.height_m;
        let floor = match (s.kind, ends_span(model, s)) {
            (SpaceKind::Slope, Some((lo, hi))) => Some(Floor::ramp(lo, hi, tol))
                .filter(|f| f.highest(&parts).is_some_and(|h| h < z1 - tol))
                .unwrap_or(Floor::Level(z0)),
            _ => Floor::Level(z0),
        };
        let z0 = floor.lowest(&parts).unwrap_or(z0);
        let mut attributes = Vec::new();
        if let Some(g) = gradient(model, s) {
            attributes.push(("gradient".to_string(), num_text(g)));
        }
        if matches!(s.kind, SpaceKind::Stair) {
            attributes.push(("steps".to_string(), "true".to_string()));
        }
        if let Some(w) = space_wheelchair(model, s.id) {
            attributes.push(("wheelchair".to_string(), w.to_string()));
        }
        cells.push(CellPlan {
            cell: CellRef::Space(s.id),
            element,
            name: format!("{} {}", s.kind.as_str(), s.id),
            description: format!(
                "kind={} class={} floor_z={} height_m={} area_m2={}",
                s.kind.as_str(),
                s.class(),
                s.floor_z,
                s.height_m,
                s.area_m2
            ),
            codes,
            parts,
            nominal: Vec::new(),
            min_area: 0.0,
            rank: if vertical { 0 } else { 1 },
            floor,
            z0,
            z1,
            attributes,
        });
    }

    unique_ids("door", model.doors.iter().map(|d| d.id))?;
    let mut doors: Vec<&Door> = model.doors.iter().collect();
    doors.sort_by_key(|d| d.id);
    for d in doors {
        finite("door", d.id, "center", &d.center)?;
        let width = d.width_m.unwrap_or(opts.door_width_m);
        let height = d.height_m.unwrap_or(opts.door_height_m);
        finite("door", d.id, "width_m", &[width])?;
        finite("door", d.id, "height_m", &[height])?;
        let (mut parts, mut nominal) = (Vec::new(), Vec::new());
        if geometry {
            positive("door", d.id, "width_m", width)?;
            if solid {
                positive("door", d.id, "height_m", height)?;
            }
            let n = door_normal(d, &model.spaces);
            nominal.push(door_footprint([d.center[0], d.center[1]], n, width, opts.door_depth_m));
            parts.push(door_reach_footprint(d, n, width, opts.door_depth_m, &model.spaces, opts.door_max_wall_m));
        }
        // an exterior door (one space) is where the building is entered
        let exterior = d.space_a.is_some() != d.space_b.is_some();
        let mut attributes = Vec::new();
        if let Some(w) = d.width_m {
            attributes.push(("clear_width_m".to_string(), num_text(w)));
        }
        if let Some(h) = d.height_m {
            attributes.push(("clear_height_m".to_string(), num_text(h)));
        }
        if let Some(w) = door_wheelchair(model, d.id) {
            attributes.push(("wheelchair".to_string(), w.to_string()));
        }
        cells.push(CellPlan {
            cell: CellRef::Door(d.id),
            element: if exterior { "navi:AnchorSpace" } else { "navi:ConnectionSpace" },
            name: format!("{} {}", if exterior { "entrance" } else { "door" }, d.id),
            description: format!(
                "kind=door width_m={} height_m={} method={} space_a={} space_b={}",
                opt_num(d.width_m),
                opt_num(d.height_m),
                d.method,
                opt_id(d.space_a),
                opt_id(d.space_b)
            ),
            codes: if exterior { ANCHOR_CODES } else { DOOR_CODES },
            parts,
            nominal,
            min_area: width * opts.min_door_depth_m,
            rank: 0,
            floor: Floor::Level(d.center[2]),
            z0: d.center[2],
            z1: d.center[2] + height,
            attributes,
        });
    }
    Ok(cells)
}

/// The lowest and the highest node of a slope or stair in the connectivity
/// graph (its ends); `None` for other kinds or without two nodes.
fn ends_span(model: &NavModel, s: &Space) -> Option<([f64; 3], [f64; 3])> {
    if !matches!(s.kind, SpaceKind::Slope | SpaceKind::Stair) {
        return None;
    }
    let nodes: Vec<&Node> = model
        .nodes
        .iter()
        .filter(|n| n.graph == GraphKind::Connectivity && n.space_id == Some(s.id) && n.door_id.is_none())
        .collect();
    let lo = nodes.iter().min_by(|a, b| a.pos[2].total_cmp(&b.pos[2]))?;
    let hi = nodes.iter().max_by(|a, b| a.pos[2].total_cmp(&b.pos[2]))?;
    (hi.id != lo.id).then_some((lo.pos, hi.pos))
}

/// Rise over run of a slope or stair between its ends ([`ends_span`]).
fn gradient(model: &NavModel, s: &Space) -> Option<f64> {
    let (lo, hi) = ends_span(model, s)?;
    let run = (hi[0] - lo[0]).hypot(hi[1] - lo[1]);
    (run > 0.0).then(|| (hi[2] - lo[2]) / run)
}

/// Wheelchair flag of the connectivity edges of `pick` nodes: true when all
/// are accessible, `None` without edges.
fn edges_wheelchair(model: &NavModel, pick: impl Fn(&Node) -> bool) -> Option<bool> {
    let ids: BTreeSet<i64> = model.nodes.iter().filter(|n| n.graph == GraphKind::Connectivity && pick(n)).map(|n| n.id).collect();
    let flags: Vec<bool> = model
        .edges
        .iter()
        .filter(|e| e.graph == GraphKind::Connectivity && (ids.contains(&e.source) || ids.contains(&e.target)))
        .map(|e| e.wheelchair)
        .collect();
    (!flags.is_empty()).then(|| flags.iter().all(|f| *f))
}

fn door_wheelchair(model: &NavModel, door: i64) -> Option<bool> {
    edges_wheelchair(model, |n| n.door_id == Some(door))
}

/// A space is accessible when an accessible edge reaches it; a stair or
/// slope when its own (in-space) edges are accessible.
fn space_wheelchair(model: &NavModel, space: i64) -> Option<bool> {
    let ids: BTreeSet<i64> = model
        .nodes
        .iter()
        .filter(|n| n.graph == GraphKind::Connectivity && n.space_id == Some(space) && n.door_id.is_none())
        .map(|n| n.id)
        .collect();
    let inner: Vec<bool> = model
        .edges
        .iter()
        .filter(|e| e.graph == GraphKind::Connectivity && ids.contains(&e.source) && ids.contains(&e.target) && e.source != e.target)
        .map(|e| e.wheelchair)
        .collect();
    if !inner.is_empty() {
        return Some(inner.iter().all(|f| *f));
    }
    let touching: Vec<bool> = model
        .edges
        .iter()
        .filter(|e| e.graph == GraphKind::Connectivity && (ids.contains(&e.source) || ids.contains(&e.target)))
        .map(|e| e.wheelchair)
        .collect();
    (!touching.is_empty()).then(|| touching.iter().any(|f| *f))
}

/// Cut the cells into a partition ([`super::partition`]); no-op without
/// geometry.
fn partition_cells(cells: &mut [CellPlan], opts: &GmlOptions) -> Vec<(CellRef, CellRef, f64)> {
    if opts.cell_geometry == CellGeometry::None {
        return Vec::new();
    }
    let mut fps: Vec<Footprint> = cells
        .iter()
        .map(|c| Footprint {
            cell: c.cell,
            parts: c.parts.clone(),
            z0: c.z0,
            z1: c.z1,
            nominal: c.nominal.clone(),
            min_area: c.min_area,
            rank: c.rank,
        })
        .collect();
    let cuts = partition(&mut fps, &partition_params(opts));
    for (c, f) in cells.iter_mut().zip(fps) {
        c.parts = f.parts;
    }
    cuts
}

fn partition_params(opts: &GmlOptions) -> PartitionParams {
    PartitionParams {
        tol: opts.min_vertex_distance_m,
        min_overlap_m2: opts.min_overlap_m2,
        max_angle_rad: opts.boundary_max_angle_rad,
    }
}

/// The cell of a node for boundary duality: its door's, else its space's.
fn node_cell(n: &Node) -> Option<CellRef> {
    n.door_id.map(CellRef::Door).or(n.space_id.map(CellRef::Space))
}

fn boundary_tag(c: CellRef) -> String {
    match c {
        CellRef::Space(id) => format!("S{id}"),
        CellRef::Door(id) => format!("D{id}"),
    }
}

/// Boundaries between the partitioned cells, classified, with their dual
/// connectivity Transitions (the longest boundary of a cell pair is dual to
/// the lowest-id connectivity edge joining the pair).
fn plan_boundaries(model: &NavModel, cells: &[CellPlan], opts: &GmlOptions) -> Vec<BoundaryPlan> {
    if opts.cell_geometry == CellGeometry::None {
        return Vec::new();
    }
    let fps: Vec<Footprint> = cells
        .iter()
        .map(|c| Footprint { cell: c.cell, parts: c.parts.clone(), z0: c.z0, z1: c.z1, nominal: vec![], min_area: 0.0, rank: c.rank })
        .collect();
    let solid = opts.cell_geometry == CellGeometry::Solid;
    let tol = opts.min_vertex_distance_m;
    let by_id: BTreeMap<i64, &Node> = model.nodes.iter().map(|n| (n.id, n)).collect();
    // cell pair → connectivity edges joining it, by id
    let mut joined: BTreeMap<(CellRef, CellRef), Vec<i64>> = BTreeMap::new();
    let mut con: Vec<&Edge> = model.edges.iter().filter(|e| e.graph == GraphKind::Connectivity).collect();
    con.sort_by_key(|e| e.id);
    for e in con {
        let (Some(a), Some(b)) = (by_id.get(&e.source).and_then(|n| node_cell(n)), by_id.get(&e.target).and_then(|n| node_cell(n))) else {
            continue;
        };
        if a != b {
            joined.entry((a.min(b), a.max(b))).or_default().push(e.id);
        }
    }
    let floors: BTreeMap<CellRef, Floor> = cells.iter().map(|c| (c.cell, c.floor)).collect();
    let mut out: Vec<BoundaryPlan> = Vec::new();
    let mut k: BTreeMap<(CellRef, CellRef), usize> = BTreeMap::new();
    for sb in shared_boundaries(&fps, &partition_params(opts)) {
        // the surface stands on the higher of the two floors at each vertex
        let bottom: Vec<f64> =
            sb.line.iter().map(|q| floors[&sb.a].z_at(*q).max(floors[&sb.b].z_at(*q))).collect();
        if solid && sb.z1 - bottom.iter().cloned().fold(sb.z0, f64::max) < tol {
            continue;
        }
        let pair = (sb.a.min(sb.b), sb.a.max(sb.b));
        let door = matches!(sb.a, CellRef::Door(_)) || matches!(sb.b, CellRef::Door(_));
        let kind = if door {
            BoundaryKind::Connection
        } else if joined.contains_key(&pair) {
            BoundaryKind::Transfer
        } else {
            BoundaryKind::Plain
        };
        let n = k.entry(pair).or_default();
        let id = format!("CB_{}_{}_{}", boundary_tag(sb.a), boundary_tag(sb.b), n);
        *n += 1;
        out.push(BoundaryPlan { id, kind, a: sb.a, b: sb.b, line: sb.line, bottom, z0: sb.z0, z1: sb.z1, dual: None });
    }
    // duality: the longest boundary of each joined pair ↔ its first edge
    let length = |l: &[[f64; 2]]| l.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum::<f64>();
    for (pair, edges) in &joined {
        let best = out
            .iter_mut()
            .filter(|b| (b.a.min(b.b), b.a.max(b.b)) == *pair && b.kind != BoundaryKind::Plain)
            .max_by(|x, y| length(&x.line).total_cmp(&length(&y.line)));
        if let Some(b) = best {
            b.dual = edges.first().copied();
        }
    }
    out
}

impl<'a> Plan<'a> {
    fn new(
        model: &'a NavModel,
        opts: &'a GmlOptions,
        cells: Vec<CellPlan>,
        no_geometry: HashSet<(GraphKind, i64)>,
    ) -> Result<Self, GmlError> {
        let solid = opts.cell_geometry == CellGeometry::Solid;
        let mut bounds = Bounds::default();
        for c in &cells {
            for p in &c.parts {
                for q in &p.exterior {
                    bounds.add([q[0], q[1], c.floor.z_at(*q)]);
                    if solid {
                        bounds.add([q[0], q[1], c.z1]);
                    }
                }
            }
        }
        for n in &model.nodes {
            finite("node", n.id, "pos", &n.pos)?;
            bounds.add(n.pos);
        }
        for e in &model.edges {
            finite("edge", e.id, "line", &e.line.concat())?;
            e.line.iter().for_each(|p| bounds.add(*p));
        }
        let dual = DualSpace::new(model)?;
        let boundaries = plan_boundaries(model, &cells, opts);
        let mut cell_boundaries: BTreeMap<CellRef, Vec<String>> = BTreeMap::new();
        let mut transition_boundary = BTreeMap::new();
        for b in &boundaries {
            cell_boundaries.entry(b.a).or_default().push(b.id.clone());
            cell_boundaries.entry(b.b).or_default().push(b.id.clone());
            if let Some(e) = b.dual {
                transition_boundary.insert(e, b.id.clone());
            }
        }
        Ok(Self {
            model,
            opts,
            srs: opts.srs_name_for(model.srid),
            cells,
            boundaries,
            cell_boundaries,
            transition_boundary,
            no_geometry,
            dual,
            bounds,
        })
    }

    /// Coordinates as text, rounded when asked.
    fn num(&self, v: f64) -> String {
        match self.opts.coord_decimals {
            Some(d) => format!("{v:.*}", d as usize),
            None => v.to_string(),
        }
    }

    fn coords(&self, pts: &[[f64; 3]], close: bool) -> String {
        let mut s = String::with_capacity(pts.len() * 3 * 12);
        let first = if close { pts.first() } else { None };
        for p in pts.iter().chain(first) {
            for v in p {
                if !s.is_empty() {
                    s.push(' ');
                }
                s.push_str(&self.num(*v));
            }
        }
        s
    }

    /// `srsName` and `srsDimension` of an outermost geometry.
    fn srs_attrs(&self) -> [(&str, &str); 2] {
        [("srsName", &self.srs), ("srsDimension", SRS_DIMENSION)]
    }

    /// `parts` as one geometry `id` when there is one, else as a
    /// `composite` `id` of members `{id}_P{k}`; `write_part` writes one part
    /// with its id and attributes (the srs only on the outermost geometry).
    fn write_parts<W: Write, T>(
        &self,
        w: &mut XmlWriter<W>,
        id: &str,
        parts: &[T],
        composite: &Composite,
        write_part: impl Fn(&mut XmlWriter<W>, &str, &T, &[(&str, &str)]) -> Result<(), GmlError>,
    ) -> Result<(), GmlError> {
        let srs = self.srs_attrs();
        if let [p] = parts {
            return write_part(w, id, p, &srs);
        }
        w.start(composite.element, &with_id(id, &srs))?;
        for (k, p) in parts.iter().enumerate() {
            w.start(composite.member, &[])?;
            write_part(w, &format!("{id}_P{k}"), p, &[])?;
            w.end()?;
        }
        Ok(w.end()?)
    }

    fn write<W: Write>(&self, w: &mut XmlWriter<W>) -> Result<(), GmlError> {
        w.start(
            "core:IndoorFeatures",
            &[
                ("xmlns:core", NS_CORE),
                ("xmlns:navi", NS_NAVI),
                ("xmlns:gml", NS_GML),
                ("xmlns:xlink", NS_XLINK),
                ("xmlns:xsi", NS_XSI),
                ("gml:id", "IF"),
                ("xsi:schemaLocation", SCHEMA_LOCATION),
            ],
        )?;
        w.text(
            "gml:description",
            &[],
            &format!(
                "Navigation model of dataset '{}' (thick-wall connectivity NRG, subspaced navigation graph, \
                 wheelchair NRG), written by indoorload {}",
                self.model.dataset,
                env!("CARGO_PKG_VERSION")
            ),
        )?;
        w.text("gml:name", &[], &self.model.dataset)?;
        if let Some((lo, hi)) = self.bounds.0 {
            w.start("gml:boundedBy", &[])?;
            w.start("gml:Envelope", &self.srs_attrs())?;
            w.text("gml:lowerCorner", &[], &self.coords(&[lo], false))?;
            w.text("gml:upperCorner", &[], &self.coords(&[hi], false))?;
            w.end()?;
            w.end()?;
        }
        w.start("core:primalSpaceFeatures", &[])?;
        w.start("core:PrimalSpaceFeatures", &[("gml:id", "PSF")])?;
        for c in &self.cells {
            self.write_cell(w, c)?;
        }
        for b in &self.boundaries {
            self.write_boundary(w, b)?;
        }
        w.end()?;
        w.end()?;
        self.write_graph(w)?;
        w.end()?;
        Ok(())
    }

    fn write_cell<W: Write>(&self, w: &mut XmlWriter<W>, c: &CellPlan) -> Result<(), GmlError> {
        let id = ids::cell(c.cell);
        w.start("core:cellSpaceMember", &[])?;
        w.start(c.element, &[("gml:id", &id)])?;
        w.text("gml:description", &[], &c.description)?;
        w.text("gml:name", &[], &c.name)?;
        if !c.parts.is_empty() {
            w.start("core:cellSpaceGeometry", &[])?;
            let gid = ids::cell_geometry(c.cell);
            match self.opts.cell_geometry {
                CellGeometry::Solid => {
                    w.start("core:Geometry3D", &[])?;
                    self.write_parts(w, &gid, &c.parts, &COMPOSITE_SOLID, |w, id, p, srs| self.write_solid(w, id, p, c.floor, c.z1, srs))?;
                }
                CellGeometry::Surface => {
                    w.start("core:Geometry2D", &[])?;
                    self.write_parts(w, &gid, &c.parts, &COMPOSITE_SURFACE, |w, id, p, srs| self.write_polygon(w, id, &floor_face(p, c.floor), srs))?;
                }
                CellGeometry::None => unreachable!("no parts are prepared without geometry"),
            }
            w.end()?;
            w.end()?;
        }
        if let Some(node) = self.dual.cell_state.get(&c.cell) {
            w.empty("core:duality", &[("xlink:href", &ids::href(&ids::state(LayerKind::Connectivity, *node)))])?;
        }
        for (name, value) in &c.attributes {
            w.start("core:externalReference", &[])?;
            w.text("core:informationSystem", &[], &format!("{ACCESS_SCHEME}{name}"))?;
            w.start("core:externalObject", &[])?;
            w.text("core:name", &[], value)?;
            w.end()?;
            w.end()?;
        }
        for b in self.cell_boundaries.get(&c.cell).into_iter().flatten() {
            w.empty("core:partialboundedBy", &[("xlink:href", &ids::href(b))])?;
        }
        w.text("navi:class", &[("codeSpace", CODESPACE_CLASS)], c.codes[0])?;
        w.text("navi:function", &[("codeSpace", CODESPACE_FUNCTION)], c.codes[1])?;
        w.text("navi:usage", &[("codeSpace", CODESPACE_USAGE)], c.codes[2])?;
        w.end()?;
        w.end()?;
        Ok(())
    }

    fn write_solid<W: Write>(
        &self,
        w: &mut XmlWriter<W>,
        id: &str,
        p: &Polygon2,
        floor: Floor,
        z1: f64,
        srs: &[(&str, &str)],
    ) -> Result<(), GmlError> {
        w.start("gml:Solid", &with_id(id, srs))?;
        w.start("gml:exterior", &[])?;
        w.start("gml:Shell", &[("gml:id", &format!("{id}_SH"))])?;
        for (f, face) in extrude_on(p, floor, z1).iter().enumerate() {
            w.start("gml:surfaceMember", &[])?;
            self.write_polygon(w, &format!("{id}_F{f}"), face, &[])?;
            w.end()?;
        }
        w.end()?;
        w.end()?;
        w.end()?;
        Ok(())
    }

    fn write_polygon<W: Write>(
        &self,
        w: &mut XmlWriter<W>,
        id: &str,
        face: &Face3,
        srs: &[(&str, &str)],
    ) -> Result<(), GmlError> {
        w.start("gml:Polygon", &with_id(id, srs))?;
        for (r, ring) in std::iter::once(&face.exterior).chain(&face.holes).enumerate() {
            w.start(if r == 0 { "gml:exterior" } else { "gml:interior" }, &[])?;
            w.start("gml:LinearRing", &[("gml:id", &format!("{id}_R{r}"))])?;
            self.write_positions(w, ring, true)?;
            w.end()?;
            w.end()?;
        }
        w.end()?;
        Ok(())
    }

    /// A ring or line's coordinates: one `gml:posList`, or one `gml:pos`
    /// per vertex ([`CoordEncoding`]).
    fn write_positions<W: Write>(&self, w: &mut XmlWriter<W>, pts: &[[f64; 3]], close: bool) -> Result<(), GmlError> {
        match self.opts.coordinates {
            CoordEncoding::Poslist => Ok(w.text("gml:posList", &[], &self.coords(pts, close))?),
            CoordEncoding::Pos => {
                let first = if close { pts.first() } else { None };
                for p in pts.iter().chain(first) {
                    w.text("gml:pos", &[], &self.coords(&[*p], false))?;
                }
                Ok(())
            }
        }
    }

    fn write_boundary<W: Write>(&self, w: &mut XmlWriter<W>, b: &BoundaryPlan) -> Result<(), GmlError> {
        let element = match b.kind {
            BoundaryKind::Connection => "navi:ConnectionBoundary",
            BoundaryKind::Transfer => "navi:TransferBoundary",
            BoundaryKind::Plain => "core:CellSpaceBoundary",
        };
        w.start("core:cellSpaceBoundaryMember", &[])?;
        w.start(element, &[("gml:id", &b.id)])?;
        w.text(
            "gml:description",
            &[],
            &format!("between={} and={} z0={} z1={}", ids::cell(b.a), ids::cell(b.b), b.z0, b.z1),
        )?;
        w.text("gml:name", &[], &format!("{} | {}", ids::cell(b.a), ids::cell(b.b)))?;
        if let Some(e) = b.dual {
            w.empty("core:duality", &[("xlink:href", &ids::href(&ids::transition(LayerKind::Connectivity, e)))])?;
        }
        let gid = format!("{}_G", b.id);
        w.start("core:cellSpaceBoundaryGeometry", &[])?;
        match self.opts.cell_geometry {
            CellGeometry::Solid => {
                w.start("core:geometry3D", &[])?;
                let quads: Vec<Face3> = b
                    .line
                    .windows(2)
                    .zip(b.bottom.windows(2))
                    .map(|(s, z)| Face3 {
                        exterior: vec![
                            [s[0][0], s[0][1], z[0]],
                            [s[1][0], s[1][1], z[1]],
                            [s[1][0], s[1][1], b.z1],
                            [s[0][0], s[0][1], b.z1],
                        ],
                        holes: vec![],
                    })
                    .collect();
                self.write_parts(w, &gid, &quads, &COMPOSITE_SURFACE, |w, id, q, srs| self.write_polygon(w, id, q, srs))?;
            }
            _ => {
                w.start("core:geometry2D", &[])?;
                w.start("gml:LineString", &with_id(&gid, &self.srs_attrs()))?;
                let line: Vec<[f64; 3]> = b.line.iter().zip(&b.bottom).map(|(p, z)| [p[0], p[1], *z]).collect();
                self.write_positions(w, &line, false)?;
                w.end()?;
            }
        }
        w.end()?;
        w.end()?;
        w.end()?;
        w.end()?;
        Ok(())
    }

    fn write_graph<W: Write>(&self, w: &mut XmlWriter<W>) -> Result<(), GmlError> {
        let layers: Vec<&Layer> = self.dual.layers.iter().filter(|l| !l.is_empty()).collect();
        if layers.is_empty() {
            return Ok(());
        }
        w.start("core:multiLayeredGraph", &[])?;
        w.start("core:MultiLayeredGraph", &[("gml:id", "MLG")])?;
        w.start("core:spaceLayers", &[("gml:id", "SLS")])?;
        for layer in &layers {
            self.write_layer(w, layer)?;
        }
        w.end()?;
        if !self.dual.links.is_empty() {
            w.start("core:interEdges", &[("gml:id", "IE")])?;
            for l in &self.dual.links {
                w.start("core:interLayerConnectionMember", &[])?;
                w.start("core:InterLayerConnection", &[("gml:id", &ids::inter_link(l.from.0, l.from.1, l.to.0))])?;
                w.text("core:typeOfTopoExpression", &[], l.topo.code())?;
                for (layer, node) in [l.from, l.to] {
                    w.empty("core:interConnects", &[("xlink:href", &ids::href(&ids::state(layer, node)))])?;
                }
                for (layer, _) in [l.from, l.to] {
                    w.empty("core:ConnectedLayers", &[("xlink:href", &ids::href(&ids::layer(layer)))])?;
                }
                w.end()?;
                w.end()?;
            }
            w.end()?;
        }
        w.end()?;
        w.end()?;
        Ok(())
    }

    fn write_layer<W: Write>(&self, w: &mut XmlWriter<W>, layer: &Layer) -> Result<(), GmlError> {
        let k = layer.kind;
        let lid = ids::layer(k);
        w.start("core:spaceLayerMember", &[])?;
        w.start("core:SpaceLayer", &[("gml:id", &lid)])?;
        w.text("core:usage", &[], k.usage())?;
        w.text("core:function", &[], k.function())?;
        w.text("core:class", &[], LAYER_CLASS)?;
        w.start("core:nodes", &[("gml:id", &format!("{lid}_N"))])?;
        for n in &layer.nodes {
            let sid = ids::state(k, n.id);
            w.start("core:stateMember", &[])?;
            w.start("core:State", &[("gml:id", &sid)])?;
            w.text(
                "gml:description",
                &[],
                &format!(
                    "graph={} kind={} space_id={} door_id={}",
                    n.graph.as_str(),
                    n.kind.as_str(),
                    opt_id(n.space_id),
                    opt_id(n.door_id)
                ),
            )?;
            w.text("gml:name", &[], &state_name(n))?;
            if k == LayerKind::Connectivity
                && let Some(cell) = self.dual.state_cell.get(&n.id)
            {
                w.empty("core:duality", &[("xlink:href", &ids::href(&ids::cell(*cell)))])?;
            }
            for e in layer.incident.get(&n.id).into_iter().flatten() {
                w.empty("core:connects", &[("xlink:href", &ids::href(&ids::transition(k, *e)))])?;
            }
            w.start("core:geometry", &[])?;
            w.start("gml:Point", &with_id(&format!("{sid}_G"), &self.srs_attrs()))?;
            w.text("gml:pos", &[], &self.coords(&[n.pos], false))?;
            w.end()?;
            w.end()?;
            w.end()?;
            w.end()?;
        }
        w.end()?;
        if !layer.edges.is_empty() {
            w.start("core:edges", &[("gml:id", &format!("{lid}_E"))])?;
            for e in &layer.edges {
                let tid = ids::transition(k, e.id);
                w.start("core:transitionMember", &[])?;
                w.start("core:Transition", &[("gml:id", &tid)])?;
                w.text(
                    "gml:description",
                    &[],
                    &format!(
                        "graph={} cost={} reverse_cost={} wheelchair={}",
                        e.graph.as_str(),
                        e.cost,
                        e.reverse_cost,
                        e.wheelchair
                    ),
                )?;
                w.text("gml:name", &[], &format!("{} {}: {} to {}", e.graph.as_str(), e.id, e.source, e.target))?;
                if let Some(weight) = transition_weight(e) {
                    w.text("core:weight", &[], &weight.to_string())?;
                }
                for node in [e.source, e.target] {
                    w.empty("core:connects", &[("xlink:href", &ids::href(&ids::state(k, node)))])?;
                }
                if k == LayerKind::Connectivity
                    && let Some(b) = self.transition_boundary.get(&e.id)
                {
                    w.empty("core:duality", &[("xlink:href", &ids::href(b))])?;
                }
                let line = edge_line(e, &self.dual.node_pos);
                if line.len() >= 2 && !self.no_geometry.contains(&(e.graph, e.id)) {
                    w.start("core:geometry", &[])?;
                    w.start("gml:LineString", &with_id(&format!("{tid}_G"), &self.srs_attrs()))?;
                    self.write_positions(w, &line, false)?;
                    w.end()?;
                    w.end()?;
                }
                w.end()?;
                w.end()?;
            }
            w.end()?;
        }
        w.end()?;
        w.end()?;
        Ok(())
    }
}

#[cfg(test)]
mod test {
    use super::*;

    /// Every navi class / function / usage code the writer uses is defined in
    /// its published code list (`docs/codelists/*.xml`, GML dictionaries).
    #[test]
    fn every_code_is_in_the_published_code_lists() {
        let lists = [
            (CODESPACE_CLASS, include_str!("../../docs/codelists/class.xml")),
            (CODESPACE_FUNCTION, include_str!("../../docs/codelists/function.xml")),
            (CODESPACE_USAGE, include_str!("../../docs/codelists/usage.xml")),
        ];
        let space = |kind, transit| Space { id: 1, kind, floor_z: 0.0, height_m: 3.0, area_m2: 4.0, polygons: vec![], transit };
        let door = Door {
            id: 1,
            center: [0.0; 3],
            width_m: None,
            height_m: None,
            method: "above".into(),
            space_a: Some(1),
            space_b: None,
            normal: None,
        };
        let kinds = [SpaceKind::Room, SpaceKind::Hall, SpaceKind::Corridor, SpaceKind::Stair, SpaceKind::Slope];
        let mut used: Vec<[&str; 3]> = kinds.iter().map(|&k| space_codes(&space(k, false), &[]).1).collect();
        used.push(space_codes(&space(SpaceKind::Room, true), &[]).1);
        used.push(space_codes(&space(SpaceKind::Room, true), std::slice::from_ref(&door)).1);
        used.extend([DOOR_CODES, ANCHOR_CODES]);
        assert!(used.iter().any(|c| c[0] == "landing") && used.iter().any(|c| c[0] == "vestibule"));
        for codes in &used {
            for (k, (space, list)) in lists.iter().enumerate() {
                let entry = format!("<gml:identifier codeSpace=\"{space}\">{}</gml:identifier>", codes[k]);
                assert!(list.contains(&entry), "{} is not in docs/codelists ({space})", codes[k]);
            }
        }
    }
}
