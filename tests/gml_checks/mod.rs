//! Checks of an IndoorGML document's meaning (issue 14), read back from the
//! XML alone: the cells form a partition, every surface is free of
//! degenerate edges and collinear corners, every door has its
//! ConnectionBoundary, boundaries and Transitions are dual both ways, and no
//! Transition is a self-loop, has zero length, or leaves the cells it joins.
//! Cell footprints are read from solids (the floor face `…_F0`).
#![allow(dead_code)]

use std::collections::{BTreeMap, HashMap};

use geo::{Area, BooleanOps, Euclidean, Length};

pub const NS_GML: &str = "http://www.opengis.net/gml/3.2";
pub const NS_XLINK: &str = "http://www.w3.org/1999/xlink";
pub const NS_CORE: &str = "http://www.opengis.net/indoorgml/1.0/core";
pub const NS_NAVI: &str = "http://www.opengis.net/indoorgml/1.0/navigation";

/// Tolerances of the checks (the exporter's defaults).
pub const MIN_EDGE_M: f64 = 0.001;
pub const MAX_OVERLAP_M2: f64 = 1e-6;
pub const MAX_OUTSIDE_M: f64 = 0.07;

/// Everything found wrong, and what was looked at.
#[derive(Debug, Default)]
pub struct Defects {
    pub cells: usize,
    pub doors: usize,
    pub boundaries: usize,
    pub connection_boundaries: usize,
    pub transfer_boundaries: usize,
    pub transitions: usize,
    pub rings: usize,
    /// Cell pairs whose prisms overlap: (a, b, footprint overlap m²).
    pub overlapping: Vec<(String, String, f64)>,
    /// Ring edges shorter than [`MIN_EDGE_M`]: (ring id, length).
    pub short_edges: Vec<(String, f64)>,
    /// Rings with three consecutive corners within [`MIN_EDGE_M`] of a line: (ring id, distance).
    pub collinear: Vec<(String, f64)>,
    pub self_loops: Vec<String>,
    pub zero_length: Vec<String>,
    /// Transitions whose line runs outside the cells of their States: (id, metres).
    pub outside: Vec<(String, f64)>,
    /// Door cells (with geometry) without a ConnectionBoundary.
    pub doors_without_boundary: Vec<String>,
    /// Transition ↔ boundary dualities that do not point back.
    pub bad_duality: Vec<String>,
}

impl Defects {
    /// The counts, for a report line.
    pub fn summary(&self) -> String {
        format!(
            "cells={} doors={} boundaries={} (connection={} transfer={}) transitions={} rings={} overlapping_pairs={} short_edges={} collinear={} self_loops={} zero_length={} out_of_cell={} doors_without_boundary={} bad_duality={}",
            self.cells,
            self.doors,
            self.boundaries,
            self.connection_boundaries,
            self.transfer_boundaries,
            self.transitions,
            self.rings,
            self.overlapping.len(),
            self.short_edges.len(),
            self.collinear.len(),
            self.self_loops.len(),
            self.zero_length.len(),
            self.outside.len(),
            self.doors_without_boundary.len(),
            self.bad_duality.len()
        )
    }

    /// Assert that nothing is wrong.
    pub fn assert_clean(&self) {
        assert!(self.overlapping.is_empty(), "overlapping cells: {:?}", self.overlapping);
        assert!(self.short_edges.is_empty(), "edges < 1 mm: {:?}", self.short_edges);
        assert!(self.collinear.is_empty(), "collinear corners: {:?}", self.collinear);
        assert!(self.self_loops.is_empty(), "self-loops: {:?}", self.self_loops);
        assert!(self.zero_length.is_empty(), "zero-length: {:?}", self.zero_length);
        assert!(self.outside.is_empty(), "lines outside their cells: {:?}", self.outside);
        assert!(self.doors_without_boundary.is_empty(), "doors without ConnectionBoundary: {:?}", self.doors_without_boundary);
        assert!(self.bad_duality.is_empty(), "dualities: {:?}", self.bad_duality);
    }
}

fn is(n: &roxmltree::Node, ns: &str, name: &str) -> bool {
    n.is_element() && n.tag_name().namespace() == Some(ns) && n.tag_name().name() == name
}

fn gml_id<'a>(n: roxmltree::Node<'a, '_>) -> Option<&'a str> {
    n.attribute((NS_GML, "id"))
}

fn href<'a>(n: roxmltree::Node<'a, '_>) -> &'a str {
    n.attribute((NS_XLINK, "href")).unwrap_or("").trim_start_matches('#')
}

fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace().map(|t| t.parse().unwrap()).collect()
}

/// The 3D points of a LinearRing or LineString (posList or pos), closing point kept.
pub fn points(n: roxmltree::Node) -> Vec<[f64; 3]> {
    let mut v = Vec::new();
    for c in n.children().filter(|c| is(c, NS_GML, "posList") || is(c, NS_GML, "pos")) {
        v.extend(numbers(c.text().unwrap_or("")));
    }
    v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect()
}

fn d3(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Distance from p to the line through a and b (3D).
fn line_dist(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let ap = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
    let c = [ab[1] * ap[2] - ab[2] * ap[1], ab[2] * ap[0] - ab[0] * ap[2], ab[0] * ap[1] - ab[1] * ap[0]];
    let l = d3(a, b);
    if l == 0.0 { d3(p, a) } else { (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt() / l }
}

fn ring2(n: roxmltree::Node) -> geo::LineString<f64> {
    geo::LineString::from(points(n).iter().map(|p| (p[0], p[1])).collect::<Vec<_>>())
}

/// Footprint (floor faces) and z range of every cell, by gml:id.
pub fn footprints(doc: &roxmltree::Document) -> BTreeMap<String, (geo::MultiPolygon<f64>, f64, f64)> {
    let mut out = BTreeMap::new();
    for c in doc.descendants().filter(|n| n.is_element() && n.parent().is_some_and(|p| is(&p, NS_CORE, "cellSpaceMember"))) {
        let id = gml_id(c).unwrap().to_string();
        let mut polys = Vec::new();
        for p in c.descendants().filter(|p| is(p, NS_GML, "Polygon") && gml_id(*p).is_some_and(|i| i.ends_with("_F0"))) {
            let ext = p.descendants().find(|r| is(r, NS_GML, "exterior")).and_then(|e| e.descendants().find(|r| is(r, NS_GML, "LinearRing")));
            let Some(ext) = ext else { continue };
            let holes: Vec<_> = p
                .descendants()
                .filter(|r| is(r, NS_GML, "interior"))
                .filter_map(|e| e.descendants().find(|r| is(r, NS_GML, "LinearRing")))
                .map(ring2)
                .collect();
            polys.push(geo::Polygon::new(ring2(ext), holes));
        }
        let zs: Vec<f64> = c
            .descendants()
            .filter(|r| is(r, NS_GML, "LinearRing"))
            .flat_map(|r| points(r).into_iter().map(|p| p[2]))
            .collect();
        if polys.is_empty() || zs.is_empty() {
            continue;
        }
        let z0 = zs.iter().cloned().fold(f64::MAX, f64::min);
        let z1 = zs.iter().cloned().fold(f64::MIN, f64::max);
        out.insert(id, (geo::MultiPolygon(polys), z0, z1));
    }
    out
}

/// Run every check on an IndoorGML document.
pub fn check(text: &str) -> Defects {
    let doc = roxmltree::Document::parse(text).unwrap();
    let mut d = Defects::default();
    let ids: HashMap<&str, roxmltree::Node> = doc.descendants().filter_map(|n| gml_id(n).map(|i| (i, n))).collect();

    // 1. partition
    let fp = footprints(&doc);
    d.cells = doc.descendants().filter(|n| n.is_element() && n.parent().is_some_and(|p| is(&p, NS_CORE, "cellSpaceMember"))).count();
    let cells: Vec<(&String, &(geo::MultiPolygon<f64>, f64, f64))> = fp.iter().collect();
    for i in 0..cells.len() {
        for j in i + 1..cells.len() {
            let (a, b) = (cells[i].1, cells[j].1);
            if a.1 < b.2 - MIN_EDGE_M && b.1 < a.2 - MIN_EDGE_M {
                let area = a.0.intersection(&b.0).unsigned_area();
                if area > MAX_OVERLAP_M2 {
                    d.overlapping.push((cells[i].0.clone(), cells[j].0.clone(), area));
                }
            }
        }
    }

    // 2. rings of every surface
    for r in doc.descendants().filter(|n| is(n, NS_GML, "LinearRing")) {
        d.rings += 1;
        let id = gml_id(r).unwrap_or("?").to_string();
        let mut p = points(r);
        assert!(p.len() >= 4 && p.first() == p.last(), "{id}: ring not closed");
        p.pop();
        let n = p.len();
        for i in 0..n {
            let l = d3(p[i], p[(i + 1) % n]);
            if l < MIN_EDGE_M * (1.0 - 1e-9) {
                d.short_edges.push((id.clone(), l));
            }
            let off = line_dist(p[i], p[(i + n - 1) % n], p[(i + 1) % n]);
            if off < MIN_EDGE_M * (1.0 - 1e-9) {
                d.collinear.push((id.clone(), off));
            }
        }
    }

    // 3. doors and boundaries
    let boundaries: Vec<roxmltree::Node> = doc.descendants().filter(|n| n.is_element() && n.parent().is_some_and(|p| is(&p, NS_CORE, "cellSpaceBoundaryMember"))).collect();
    d.boundaries = boundaries.len();
    d.connection_boundaries = boundaries.iter().filter(|b| is(b, NS_NAVI, "ConnectionBoundary")).count();
    d.transfer_boundaries = boundaries.iter().filter(|b| is(b, NS_NAVI, "TransferBoundary")).count();
    for c in doc.descendants().filter(|n| is(n, NS_NAVI, "ConnectionSpace") || is(n, NS_NAVI, "AnchorSpace")) {
        d.doors += 1;
        let id = gml_id(c).unwrap();
        if !fp.contains_key(id) {
            continue;
        }
        let has = c
            .children()
            .filter(|x| is(x, NS_CORE, "partialboundedBy"))
            .any(|x| ids.get(href(x)).is_some_and(|b| is(b, NS_NAVI, "ConnectionBoundary")));
        if !has {
            d.doors_without_boundary.push(id.to_string());
        }
    }
    for b in &boundaries {
        if let Some(t) = b.children().find(|x| is(x, NS_CORE, "duality")) {
            let back = ids.get(href(t)).and_then(|t| t.children().find(|x| is(x, NS_CORE, "duality"))).map(href);
            if back != gml_id(*b) {
                d.bad_duality.push(gml_id(*b).unwrap().to_string());
            }
        }
    }

    // 4. transitions
    // a State's cell (its door's, else its space's) and the spaces it opens
    // onto (a door: the two in its cell's description; else its space)
    let desc_field = |id: &str, k: &str| -> Option<String> {
        let desc = ids.get(id)?.children().find(|x| is(x, NS_GML, "description"))?.text()?.to_string();
        desc.split_whitespace().find_map(|kv| kv.strip_prefix(k).map(str::to_string)).filter(|v| v != "none")
    };
    let state_cell = |s: &str| -> Option<String> {
        desc_field(s, "door_id=").map(|d| format!("CD_{d}")).or_else(|| desc_field(s, "space_id=").map(|s| format!("CS_{s}")))
    };
    // ... and every cell whose prism it stands in or within MAX_OUTSIDE_M of
    // (the line may also run in those: it starts or ends there)
    let pos_text = |s: &str| ids.get(s).and_then(|st| st.descendants().find(|x| is(x, NS_GML, "pos"))).and_then(|p| p.text()).map(str::to_string);
    let stands_in = |s: &str| -> std::collections::BTreeSet<String> {
        let mut out = std::collections::BTreeSet::new();
        if let Some(p) = pos_text(s).map(|t| numbers(&t)) {
            let q = geo::Point::new(p[0], p[1]);
            for (id, (mp, z0, z1)) in &fp {
                if p[2] >= z0 - MAX_OUTSIDE_M && p[2] <= *z1 {
                    use geo::{Contains, Distance};
                    if mp.contains(&q) || Euclidean.distance(mp, &q) <= MAX_OUTSIDE_M {
                        out.insert(id.clone());
                    }
                }
            }
        }
        out
    };
    // a stair end leads to the floor spaces its connectivity State's
    // Transitions reach (a navigation stair State stands where that one does)
    let mut stair_floors: HashMap<(String, String), std::collections::BTreeSet<String>> = HashMap::new();
    for t in doc.descendants().filter(|n| is(n, NS_CORE, "Transition") && gml_id(*n).is_some_and(|i| i.starts_with("TR_con_"))) {
        let ends: Vec<&str> = t.children().filter(|x| is(x, NS_CORE, "connects")).map(href).collect();
        for (a, b) in [(ends[0], ends[1]), (ends[1], ends[0])] {
            let (Some(stair), Some(floor)) = (desc_field(a, "space_id="), desc_field(b, "space_id=")) else { continue };
            if desc_field(a, "kind=").as_deref() == Some("stair") && desc_field(b, "kind=").as_deref() == Some("space") && stair != floor {
                stair_floors.entry((stair, pos_text(a).unwrap_or_default())).or_default().insert(format!("CS_{floor}"));
            }
        }
    }
    let opens_onto = |s: &str| -> std::collections::BTreeSet<String> {
        let mut out: std::collections::BTreeSet<String> = match desc_field(s, "door_id=") {
            Some(d) => ["space_a=", "space_b="].iter().filter_map(|k| desc_field(&format!("CD_{d}"), k)).map(|x| format!("CS_{x}")).collect(),
            None => desc_field(s, "space_id=").map(|x| format!("CS_{x}")).into_iter().collect(),
        };
        if desc_field(s, "kind=").as_deref() == Some("stair")
            && let Some(floors) = desc_field(s, "space_id=").and_then(|sp| stair_floors.get(&(sp, pos_text(s).unwrap_or_default())))
        {
            out.extend(floors.iter().cloned());
        }
        out.extend(stands_in(s));
        out
    };
    for t in doc.descendants().filter(|n| is(n, NS_CORE, "Transition")) {
        d.transitions += 1;
        let id = gml_id(t).unwrap().to_string();
        let ends: Vec<&str> = t.children().filter(|x| is(x, NS_CORE, "connects")).map(href).collect();
        if ends[0] == ends[1] {
            d.self_loops.push(id.clone());
        }
        if let Some(b) = t.children().find(|x| is(x, NS_CORE, "duality")) {
            let back = ids.get(href(b)).and_then(|b| b.children().find(|x| is(x, NS_CORE, "duality"))).map(href);
            if back != Some(id.as_str()) {
                d.bad_duality.push(id.clone());
            }
        }
        let Some(ls) = t.descendants().find(|x| is(x, NS_GML, "LineString")) else { continue };
        let line = points(ls);
        let len: f64 = line.windows(2).map(|w| d3(w[0], w[1])).sum();
        if len < MIN_EDGE_M {
            d.zero_length.push(id.clone());
        }
        let mut cs: std::collections::BTreeSet<String> = ends.iter().filter_map(|s| state_cell(s)).collect();
        if cs.is_empty() || cs.iter().any(|c| !fp.contains_key(c)) {
            continue;
        }
        cs.extend(opens_onto(ends[0]).intersection(&opens_onto(ends[1])).filter(|c| fp.contains_key(*c)).cloned());
        cs.extend(stands_in(ends[0]).into_iter().chain(stands_in(ends[1])));
        let mut it = cs.iter();
        let mut region = fp[it.next().unwrap()].0.clone();
        for c in it {
            region = region.union(&fp[c].0);
        }
        let ls2 = geo::LineString::from(line.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>());
        let out: f64 = region.clip(&geo::MultiLineString(vec![ls2]), true).0.iter().map(|l| Euclidean.length(l)).sum();
        if out > MAX_OUTSIDE_M + 1e-6 {
            d.outside.push((id, out));
        }
    }
    d
}

/// Every cell solid of a document as `(cell gml:id, part, POLYHEDRALSURFACE Z
/// WKT)`: one per `gml:Solid` (a CompositeSolid's parts apart), its faces
/// with their holes.
pub fn solid_wkts(doc: &roxmltree::Document) -> Vec<(String, usize, String)> {
    let mut out = Vec::new();
    for c in doc.descendants().filter(|n| n.is_element() && n.parent().is_some_and(|p| is(&p, NS_CORE, "cellSpaceMember"))) {
        let id = gml_id(c).unwrap().to_string();
        for (k, solid) in c.descendants().filter(|n| is(n, NS_GML, "Solid")).enumerate() {
            let ring = |r: roxmltree::Node| {
                let pts: Vec<String> = points(r).iter().map(|p| format!("{} {} {}", p[0], p[1], p[2])).collect();
                format!("({})", pts.join(","))
            };
            let faces: Vec<String> = solid
                .descendants()
                .filter(|n| is(n, NS_GML, "Polygon"))
                .map(|f| {
                    let rings: Vec<String> = f.descendants().filter(|r| is(r, NS_GML, "LinearRing")).map(ring).collect();
                    format!("({})", rings.join(","))
                })
                .collect();
            out.push((id.clone(), k, format!("POLYHEDRALSURFACE Z ({})", faces.join(","))));
        }
    }
    out
}

/// SQL for PostGIS with `postgis_sfcgal` that checks every solid of a
/// document exactly (issue 14): SFCGAL, in exact arithmetic, accepts it as a
/// valid solid (`ST_Volume` validates its shell: closed, connected, no face
/// crossing or touching another but along shared edges), its volume is
/// positive, and its triangulation is closed (`ST_IsClosed`; PostGIS reads
/// only the outer rings of a polyhedral surface, so the triangles). Its one
/// row: `solids|defects`, defects `;`-separated.
///
/// That no two cells share volume is checked on the footprints by
/// [`check`] (every cell is a vertical-walled solid over its footprint, so
/// the shared volume is at most the shared footprint times the shared
/// height); SFCGAL 1.4's `ST_3DIntersection` of two solids that touch
/// returns shells it then refuses as invalid, so it cannot decide it.
pub fn sfcgal_sql(text: &str) -> String {
    let doc = roxmltree::Document::parse(text).unwrap();
    let rows: Vec<String> = solid_wkts(&doc).into_iter().map(|(c, k, w)| format!("('{c}', {k}, ST_MakeSolid('{w}'::geometry))")).collect();
    format!(
        "CREATE EXTENSION IF NOT EXISTS postgis_sfcgal CASCADE;
CREATE TEMP TABLE cell_solid (cell text, part int, g geometry);
INSERT INTO cell_solid VALUES {};
-- what SFCGAL says of one solid: its defect, or NULL
CREATE FUNCTION pg_temp.solid_defect(g geometry) RETURNS text LANGUAGE plpgsql AS $$
BEGIN
  IF ST_Volume(g) <= 0 THEN RETURN 'volume ' || ST_Volume(g); END IF;
  IF NOT ST_IsClosed(ST_Tesselate(g)) THEN RETURN 'open'; END IF;
  RETURN NULL;
EXCEPTION WHEN OTHERS THEN
  RETURN 'invalid: ' || split_part(SQLERRM, ' : SOLID', 1);
END $$;
SELECT count(*) || '|' || coalesce(string_agg(cell || '/' || part || ' ' || d, ';'), '')
FROM (SELECT cell, part, pg_temp.solid_defect(g) AS d FROM cell_solid) s;
",
        rows.join(",\n")
    )
}
