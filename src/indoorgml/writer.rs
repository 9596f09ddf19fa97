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

use super::door_cell::{door_footprint, door_normal};
use super::ids;
use super::layers::{CellRef, DualSpace, Layer, LayerKind, edge_line, transition_weight};
use super::options::{CellGeometry, GmlOptions};
use super::solid::{Face3, extrude, normalise_polygon, up_face};
use super::xml::XmlWriter;
use super::GmlError;
use crate::model::{Door, NavModel, Polygon2, Space, SpaceKind};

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
///         polygons: vec![Polygon2 { exterior: vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]], holes: vec![] }] }],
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
pub fn write_indoorgml(model: &NavModel, opts: &GmlOptions, out: impl Write) -> Result<(), GmlError> {
    opts.validate()?;
    let plan = Plan::new(model, opts)?;
    let mut w = XmlWriter::new(BufWriter::new(out))?;
    plan.write(&mut w)?;
    w.finish()?;
    Ok(())
}

/// A cell ready to write.
struct CellPlan {
    cell: CellRef,
    element: &'static str,
    name: String,
    description: String,
    codes: [&'static str; 3],
    /// Normalised floor polygons (empty: no geometry).
    parts: Vec<Polygon2>,
    z0: f64,
    z1: f64,
}

/// Everything to write, checked.
struct Plan<'a> {
    model: &'a NavModel,
    opts: &'a GmlOptions,
    srs: String,
    cells: Vec<CellPlan>,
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

fn finite(what: &'static str, id: i64, field: &'static str, vals: &[f64]) -> Result<(), GmlError> {
    match vals.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(GmlError::NonFinite { what, id, field, value }),
        None => Ok(()),
    }
}

fn positive(what: &'static str, id: i64, field: &'static str, value: f64) -> Result<(), GmlError> {
    if value > 0.0 { Ok(()) } else { Err(GmlError::NonPositive { what, id, field, value }) }
}

/// navi element and class / function / usage codes of a space kind.
fn space_codes(kind: SpaceKind) -> (&'static str, [&'static str; 3]) {
    let element = match kind.class() {
        "TransitionSpace" => "navi:TransitionSpace",
        _ => "navi:GeneralSpace",
    };
    let codes = match kind {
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

fn opt_num(v: Option<f64>) -> String {
    v.map_or_else(|| "unknown".to_string(), |v| v.to_string())
}

fn opt_id(v: Option<i64>) -> String {
    v.map_or_else(|| "none".to_string(), |v| v.to_string())
}

impl<'a> Plan<'a> {
    fn new(model: &'a NavModel, opts: &'a GmlOptions) -> Result<Self, GmlError> {
        let geometry = opts.cell_geometry != CellGeometry::None;
        let solid = opts.cell_geometry == CellGeometry::Solid;
        let mut bounds = Bounds::default();
        let mut cells = Vec::with_capacity(model.spaces.len() + model.doors.len());

        let mut spaces: Vec<&Space> = model.spaces.iter().collect();
        spaces.sort_by_key(|s| s.id);
        for pair in spaces.windows(2) {
            if pair[0].id == pair[1].id {
                return Err(GmlError::DuplicateId { what: "space", id: pair[0].id });
            }
        }
        for s in spaces {
            finite("space", s.id, "floor_z", &[s.floor_z])?;
            finite("space", s.id, "height_m", &[s.height_m])?;
            let mut parts = Vec::new();
            if geometry {
                if solid && !s.polygons.is_empty() {
                    positive("space", s.id, "height_m", s.height_m)?;
                }
                for (k, p) in s.polygons.iter().enumerate() {
                    for ring in std::iter::once(&p.exterior).chain(&p.holes) {
                        finite("space", s.id, "polygon", &ring.concat())?;
                    }
                    let p = normalise_polygon(p).map_err(|e| GmlError::DegenerateRing {
                        space_id: s.id,
                        polygon: k,
                        ring: e.ring,
                        distinct: e.distinct,
                    })?;
                    parts.push(p);
                }
            }
            let (element, codes) = space_codes(s.kind);
            cells.push(CellPlan {
                cell: CellRef::Space(s.id),
                element,
                name: format!("{} {}", s.kind.as_str(), s.id),
                description: format!(
                    "kind={} class={} floor_z={} height_m={} area_m2={}",
                    s.kind.as_str(),
                    s.kind.class(),
                    s.floor_z,
                    s.height_m,
                    s.area_m2
                ),
                codes,
                parts,
                z0: s.floor_z,
                z1: s.floor_z + s.height_m,
            });
        }

        let mut doors: Vec<&Door> = model.doors.iter().collect();
        doors.sort_by_key(|d| d.id);
        for pair in doors.windows(2) {
            if pair[0].id == pair[1].id {
                return Err(GmlError::DuplicateId { what: "door", id: pair[0].id });
            }
        }
        for d in doors {
            finite("door", d.id, "center", &d.center)?;
            let width = d.width_m.unwrap_or(opts.door_width_m);
            let height = d.height_m.unwrap_or(opts.door_height_m);
            finite("door", d.id, "width_m", &[width])?;
            finite("door", d.id, "height_m", &[height])?;
            let mut parts = Vec::new();
            if geometry {
                positive("door", d.id, "width_m", width)?;
                if solid {
                    positive("door", d.id, "height_m", height)?;
                }
                let n = door_normal(d, &model.spaces);
                parts.push(door_footprint([d.center[0], d.center[1]], n, width, opts.door_depth_m));
            }
            cells.push(CellPlan {
                cell: CellRef::Door(d.id),
                element: "navi:ConnectionSpace",
                name: format!("door {}", d.id),
                description: format!(
                    "kind=door width_m={} height_m={} method={} space_a={} space_b={}",
                    opt_num(d.width_m),
                    opt_num(d.height_m),
                    d.method,
                    opt_id(d.space_a),
                    opt_id(d.space_b)
                ),
                codes: DOOR_CODES,
                parts,
                z0: d.center[2],
                z1: d.center[2] + height,
            });
        }
        for c in &cells {
            for p in &c.parts {
                for q in &p.exterior {
                    bounds.add([q[0], q[1], c.z0]);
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
        Ok(Self { model, opts, srs: opts.srs_name_for(model.srid), cells, dual, bounds })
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
            w.start("gml:Envelope", &[("srsName", &self.srs), ("srsDimension", "3")])?;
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
            let srs: [(&str, &str); 2] = [("srsName", &self.srs), ("srsDimension", "3")];
            match self.opts.cell_geometry {
                CellGeometry::Solid => {
                    w.start("core:Geometry3D", &[])?;
                    if let [p] = c.parts.as_slice() {
                        self.write_solid(w, &gid, p, c.z0, c.z1, &srs)?;
                    } else {
                        w.start("gml:CompositeSolid", &[("gml:id", &gid), srs[0], srs[1]])?;
                        for (k, p) in c.parts.iter().enumerate() {
                            w.start("gml:solidMember", &[])?;
                            self.write_solid(w, &format!("{gid}_P{k}"), p, c.z0, c.z1, &[])?;
                            w.end()?;
                        }
                        w.end()?;
                    }
                }
                CellGeometry::Surface => {
                    w.start("core:Geometry2D", &[])?;
                    if let [p] = c.parts.as_slice() {
                        self.write_polygon(w, &gid, &up_face(p, c.z0), &srs)?;
                    } else {
                        w.start("gml:CompositeSurface", &[("gml:id", &gid), srs[0], srs[1]])?;
                        for (k, p) in c.parts.iter().enumerate() {
                            w.start("gml:surfaceMember", &[])?;
                            self.write_polygon(w, &format!("{gid}_P{k}"), &up_face(p, c.z0), &[])?;
                            w.end()?;
                        }
                        w.end()?;
                    }
                }
                CellGeometry::None => unreachable!("no parts are prepared without geometry"),
            }
            w.end()?;
            w.end()?;
        }
        if let Some(node) = self.dual.cell_state.get(&c.cell) {
            w.empty("core:duality", &[("xlink:href", &ids::href(&ids::state(LayerKind::Connectivity, *node)))])?;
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
        z0: f64,
        z1: f64,
        srs: &[(&str, &str)],
    ) -> Result<(), GmlError> {
        let mut attrs = vec![("gml:id", id)];
        attrs.extend_from_slice(srs);
        w.start("gml:Solid", &attrs)?;
        w.start("gml:exterior", &[])?;
        w.start("gml:Shell", &[("gml:id", &format!("{id}_SH"))])?;
        for (f, face) in extrude(p, z0, z1).iter().enumerate() {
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
        let mut attrs = vec![("gml:id", id)];
        attrs.extend_from_slice(srs);
        w.start("gml:Polygon", &attrs)?;
        for (r, ring) in std::iter::once(&face.exterior).chain(&face.holes).enumerate() {
            w.start(if r == 0 { "gml:exterior" } else { "gml:interior" }, &[])?;
            w.start("gml:LinearRing", &[("gml:id", &format!("{id}_R{r}"))])?;
            w.text("gml:posList", &[], &self.coords(ring, true))?;
            w.end()?;
            w.end()?;
        }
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
            if k == LayerKind::Connectivity
                && let Some(cell) = self.dual.state_cell.get(&n.id)
            {
                w.empty("core:duality", &[("xlink:href", &ids::href(&ids::cell(*cell)))])?;
            }
            for e in layer.incident.get(&n.id).into_iter().flatten() {
                w.empty("core:connects", &[("xlink:href", &ids::href(&ids::transition(k, *e)))])?;
            }
            w.start("core:geometry", &[])?;
            w.start("gml:Point", &[("gml:id", &format!("{sid}_G")), ("srsName", &self.srs), ("srsDimension", "3")])?;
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
                if let Some(weight) = transition_weight(e) {
                    w.text("core:weight", &[], &weight.to_string())?;
                }
                for node in [e.source, e.target] {
                    w.empty("core:connects", &[("xlink:href", &ids::href(&ids::state(k, node)))])?;
                }
                let line = edge_line(e, &self.dual.node_pos);
                if line.len() >= 2 {
                    w.start("core:geometry", &[])?;
                    w.start(
                        "gml:LineString",
                        &[("gml:id", &format!("{tid}_G")), ("srsName", &self.srs), ("srsDimension", "3")],
                    )?;
                    w.text("gml:posList", &[], &self.coords(&line, false))?;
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
