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
//! The document is planned first ([`super::plan`]: which cells, boundaries,
//! States, Transitions and layers, with their ids); the whole model is
//! checked and prepared there before the first byte is written, so an error
//! never leaves half a document behind. This file only serialises the plan,
//! streaming the XML.

use std::io::{BufWriter, Write};

use super::GmlError;
use super::ids;
use super::layers::{Layer, LayerKind, edge_line, transition_weight};
use super::options::{CellGeometry, CoordEncoding, GmlOptions};
use super::plan::{BoundaryKind, BoundaryPlan, CellPlan, GmlReport, Plan, opt_id, prepare};
use super::solid::{Face3, Floor, extrude_on, floor_face};
use super::xml::XmlWriter;
use crate::model::{NavModel, Node, NodeKind, Polygon2};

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
pub(in crate::indoorgml) const CODESPACE_CLASS: &str = "urn:x-indoorload:codes:class";
pub(in crate::indoorgml) const CODESPACE_FUNCTION: &str = "urn:x-indoorload:codes:function";
pub(in crate::indoorgml) const CODESPACE_USAGE: &str = "urn:x-indoorload:codes:usage";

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
    let prepared = prepare(model, opts)?;
    let plan = Plan::new(&prepared.model, opts, prepared.cells, prepared.no_geometry)?;
    let mut w = XmlWriter::new(BufWriter::new(out))?;
    plan.write(&mut w)?;
    w.finish()?;
    Ok(plan.report(prepared.cuts, prepared.lines))
}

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

/// Scheme of the typed accessibility attributes written as
/// `core:externalReference`s: `informationSystem` is this prefix followed by
/// the attribute name, `externalObject/name` its value (docs/indoorgml.md,
/// "Names and attributes").
pub const ACCESS_SCHEME: &str = "urn:x-indoorload:attribute:";

impl Plan<'_> {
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
