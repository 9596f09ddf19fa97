//! IndoorGML and GeoJSON export of a small hand-built navigation model:
//! two rooms (one with a column hole) and a corridor joined by three doors
//! (one too narrow for a wheelchair, one with unmeasured size and direction),
//! a stair with bottom/top nodes up to a two-part hall, and both graphs.
//!
//! The IndoorGML is validated with `xmllint` against the offline schemas
//! (`../shared/schemas`, or `$INDOORLOAD_SCHEMAS`), and against a copy with
//! the strict GML 3.2.1 rule (gml:id required on every GML object), then
//! parsed back and checked against the model.

use crate::common;
use crate::gml_checks;

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use indoorload::indoorgml::{CellGeometry, GmlError, GmlOptions, write_geojson, write_indoorgml};
use indoorload::model::*;

const NS_GML: &str = "http://www.opengis.net/gml/3.2";
const NS_XLINK: &str = "http://www.w3.org/1999/xlink";
const NS_CORE: &str = "http://www.opengis.net/indoorgml/1.0/core";
const NS_NAVI: &str = "http://www.opengis.net/indoorgml/1.0/navigation";

/// Projected (RD New-like) offsets, so full-precision coordinates are exercised.
const X0: f64 = 85_000.0;
const Y0: f64 = 446_000.0;

fn xy(x: f64, y: f64) -> [f64; 2] {
    [X0 + x, Y0 + y]
}

fn xyz(x: f64, y: f64, z: f64) -> [f64; 3] {
    [X0 + x, Y0 + y, z]
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
    vec![xy(x0, y0), xy(x1, y0), xy(x1, y1), xy(x0, y1)]
}

fn space(id: i64, kind: SpaceKind, floor_z: f64, polygons: Vec<Polygon2>) -> Space {
    let area = polygons.iter().map(polygon_area).sum();
    Space { id, kind, floor_z, height_m: 3.0, area_m2: area, polygons, transit: false }
}

fn ring_area(r: &[[f64; 2]]) -> f64 {
    let o = r[0];
    let n = r.len();
    (0..n)
        .map(|i| {
            let (a, b) = (r[i], r[(i + 1) % n]);
            (a[0] - o[0]) * (b[1] - o[1]) - (b[0] - o[0]) * (a[1] - o[1])
        })
        .sum::<f64>()
        / 2.0
}

fn polygon_area(p: &Polygon2) -> f64 {
    ring_area(&p.exterior).abs() - p.holes.iter().map(|h| ring_area(h).abs()).sum::<f64>()
}

fn node(id: i64, graph: GraphKind, kind: NodeKind, space_id: Option<i64>, door_id: Option<i64>, pos: [f64; 3]) -> Node {
    Node { id, graph, kind, space_id, door_id, pos }
}

/// Straight edge between two nodes of `nodes` (cost = length), or along `via`.
fn edge(nodes: &[Node], id: i64, s: i64, t: i64, wheelchair: bool, via: &[[f64; 3]]) -> Edge {
    let pos = |i: i64| nodes.iter().find(|n| n.id == i).unwrap().pos;
    let mut line = vec![pos(s)];
    line.extend_from_slice(via);
    line.push(pos(t));
    let cost = polyline_length(&line);
    let graph = nodes.iter().find(|n| n.id == s).unwrap().graph;
    Edge { id, graph, source: s, target: t, cost, reverse_cost: cost, wheelchair, line }
}

/// The test building (see the file doc).
fn model() -> NavModel {
    use GraphKind::{Connectivity as C, Navigation as N};
    use NodeKind as K;
    let spaces = vec![
        space(1, SpaceKind::Room, 0.0, vec![Polygon2 { exterior: rect(0.0, 0.0, 4.0, 4.0), holes: vec![] }]),
        space(
            2,
            SpaceKind::Room,
            0.0,
            vec![Polygon2 {
                exterior: rect(4.3, 0.0, 10.0, 4.0),
                // a column, clockwise
                holes: vec![vec![xy(7.0, 1.5), xy(7.0, 2.5), xy(8.0, 2.5), xy(8.0, 1.5)]],
            }],
        ),
        space(3, SpaceKind::Corridor, 0.0, vec![Polygon2 { exterior: rect(0.0, 4.3, 10.0, 6.3), holes: vec![] }]),
        // the stair opens onto the corridor without a door (they touch at x = 10)
        space(4, SpaceKind::Stair, 0.0, vec![Polygon2 { exterior: rect(10.0, 4.3, 13.0, 6.3), holes: vec![] }]),
        space(
            5,
            SpaceKind::Hall,
            3.0,
            vec![
                // above the stair's top step (2D: touching it at y = 6.3)
                Polygon2 { exterior: rect(10.3, 6.3, 16.0, 9.0), holes: vec![] },
                Polygon2 { exterior: rect(16.3, 6.6, 17.0, 7.3), holes: vec![] },
            ],
        ),
    ];
    let door = |id, c, w: Option<f64>, h: Option<f64>, method: &str, a, b, n| Door {
        id,
        center: c,
        width_m: w,
        height_m: h,
        method: method.into(),
        space_a: Some(a),
        space_b: Some(b),
        normal: n,
    };
    let doors = vec![
        door(1, xyz(2.0, 4.15, 0.0), Some(0.9), Some(2.05), "above", 1, 3, Some([0.0, 1.0])),
        door(2, xyz(7.5, 4.15, 0.0), Some(0.7), Some(2.0), "around", 2, 3, Some([0.0, -1.0])),
        door(3, xyz(4.15, 2.0, 0.0), None, None, "fallback", 1, 2, None),
    ];
    let nodes = vec![
        node(1, C, K::Space, Some(1), None, xyz(2.0, 2.0, 0.0)),
        node(2, C, K::Space, Some(2), None, xyz(6.0, 1.0, 0.0)),
        node(3, C, K::Space, Some(3), None, xyz(5.0, 5.3, 0.0)),
        node(4, C, K::Door, None, Some(1), xyz(2.0, 4.15, 0.0)),
        node(5, C, K::Door, None, Some(2), xyz(7.5, 4.15, 0.0)),
        node(6, C, K::Door, None, Some(3), xyz(4.15, 2.0, 0.0)),
        node(7, C, K::Stair, Some(4), None, xyz(10.5, 5.3, 0.0)),
        node(8, C, K::Stair, Some(4), None, xyz(12.8, 5.3, 3.0)),
        node(9, C, K::Space, Some(5), None, xyz(13.0, 7.5, 3.0)),
        node(21, N, K::Space, Some(1), None, xyz(2.0, 2.0, 0.0)),
        node(22, N, K::Space, Some(2), None, xyz(6.0, 1.0, 0.0)),
        node(23, N, K::Door, None, Some(1), xyz(2.0, 4.15, 0.0)),
        node(24, N, K::Door, None, Some(2), xyz(7.5, 4.15, 0.0)),
        node(25, N, K::Door, None, Some(3), xyz(4.15, 2.0, 0.0)),
        node(26, N, K::Subspace, Some(3), None, xyz(2.0, 5.3, 0.0)),
        node(27, N, K::Subspace, Some(3), None, xyz(7.5, 5.3, 0.0)),
        node(28, N, K::Subspace, Some(3), None, xyz(9.8, 5.3, 0.0)),
        node(29, N, K::Stair, Some(4), None, xyz(10.5, 5.3, 0.0)),
        node(30, N, K::Stair, Some(4), None, xyz(12.8, 5.3, 3.0)),
        node(31, N, K::Space, Some(5), None, xyz(13.0, 7.5, 3.0)),
    ];
    let e = |id, s, t, wc| edge(&nodes, id, s, t, wc, &[]);
    let edges = vec![
        e(1, 1, 4, true),
        e(2, 4, 3, true),
        e(3, 2, 5, false),
        e(4, 5, 3, false),
        e(5, 1, 6, true),
        e(6, 6, 2, true),
        e(7, 3, 7, true),
        e(8, 7, 8, false),
        e(9, 8, 9, true),
        e(21, 21, 23, true),
        edge(&nodes, 22, 23, 26, true, &[xyz(2.0, 4.8, 0.0)]),
        e(23, 26, 27, true),
        e(24, 27, 24, false),
        e(25, 24, 22, false),
        e(26, 21, 25, true),
        e(27, 25, 22, true),
        e(28, 27, 28, true),
        e(29, 28, 29, true),
        e(30, 29, 30, false),
        e(31, 30, 31, true),
    ];
    NavModel { dataset: "two rooms & a stair <test>".into(), srid: 28992, spaces, doors, nodes, edges }
}

// ---------------------------------------------------------------- helpers

fn schemas_dir() -> PathBuf {
    let dir = std::env::var_os("INDOORLOAD_SCHEMAS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/schemas"));
    assert!(
        dir.join("schemas.opengis.net/indoorgml/1.0/indoorgmlnavi.xsd").is_file(),
        "IndoorGML schemas not found in {} (set INDOORLOAD_SCHEMAS to the shared/schemas folder)",
        dir.display()
    );
    dir
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
            // the shared copy is read-only; the copy must be rewritable next run
            let mut perm = std::fs::metadata(&target).unwrap().permissions();
            #[allow(clippy::permissions_set_readonly_false)]
            perm.set_readonly(false);
            std::fs::set_permissions(&target, perm).unwrap();
        }
    }
}

/// A copy of the schemas where gml:id is required (schemas README, "GML
/// 3.2.1 vs 3.2.2 and gml:id"), under the target directory.
fn strict_schemas_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("schemas-strict");
        copy_dir(&schemas_dir(), &dir);
        let base = dir.join("schemas.opengis.net/gml/3.2.1/gmlBase.xsd");
        let text = std::fs::read_to_string(&base).unwrap();
        let optional = r#"<attribute ref="gml:id"/>"#;
        let required = r#"<attribute ref="gml:id" use="required"/>"#;
        assert!(text.contains(optional) || text.contains(required), "gmlBase.xsd has no gml:id attribute to make strict");
        std::fs::write(&base, text.replace(optional, required)).unwrap();
        dir
    })
}

/// True when `xmllint` can be run; otherwise prints why the schema checks are skipped.
fn have_xmllint() -> bool {
    match Command::new("xmllint").arg("--version").output() {
        Ok(_) => true,
        Err(e) => {
            common::skip("indoorgml schema validation", &format!("cannot run xmllint ({e}); install libxml2-utils (apt-get install -y libxml2-utils)"));
            false
        }
    }
}

fn xmllint(schemas: &Path, file: &Path) {
    let xsd = schemas.join("schemas.opengis.net/indoorgml/1.0/indoorgmlnavi.xsd");
    let out = Command::new("xmllint")
        .arg("--nonet")
        .arg("--noout")
        .arg("--schema")
        .arg(&xsd)
        .arg(file)
        .output()
        .unwrap_or_else(|e| panic!("cannot run xmllint: {e}"));
    assert!(
        out.status.success(),
        "{} does not validate against {}:\n{}",
        file.display(),
        xsd.display(),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn gml(model: &NavModel, opts: &GmlOptions) -> String {
    let mut out = Vec::new();
    write_indoorgml(model, opts, &mut out).unwrap();
    String::from_utf8(out).unwrap()
}

fn save(name: &str, text: &str) -> PathBuf {
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn gml_id<'a>(n: roxmltree::Node<'a, '_>) -> Option<&'a str> {
    n.attribute((NS_GML, "id"))
}

fn href<'a>(n: roxmltree::Node<'a, '_>) -> &'a str {
    n.attribute((NS_XLINK, "href")).expect("xlink:href").strip_prefix('#').expect("local href")
}

fn is(n: &roxmltree::Node, ns: &str, name: &str) -> bool {
    n.is_element() && n.tag_name().namespace() == Some(ns) && n.tag_name().name() == name
}

fn children<'a, 'i>(n: roxmltree::Node<'a, 'i>, ns: &'a str, name: &'a str) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> {
    n.children().filter(move |c| is(c, ns, name))
}

fn child<'a, 'i>(n: roxmltree::Node<'a, 'i>, ns: &'a str, name: &'a str) -> Option<roxmltree::Node<'a, 'i>> {
    children(n, ns, name).next()
}

fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace().map(|t| t.parse().unwrap()).collect()
}

/// State ids per SpaceLayer id.
fn layer_states<'a>(doc: &'a roxmltree::Document) -> BTreeMap<&'a str, Vec<roxmltree::Node<'a, 'a>>> {
    let mut out = BTreeMap::new();
    for layer in doc.descendants().filter(|n| is(n, NS_CORE, "SpaceLayer")) {
        let states = layer.descendants().filter(|n| is(n, NS_CORE, "State")).collect();
        out.insert(gml_id(layer).unwrap(), states);
    }
    out
}

fn layer_transitions<'a>(doc: &'a roxmltree::Document) -> BTreeMap<&'a str, Vec<roxmltree::Node<'a, 'a>>> {
    let mut out = BTreeMap::new();
    for layer in doc.descendants().filter(|n| is(n, NS_CORE, "SpaceLayer")) {
        let ts = layer.descendants().filter(|n| is(n, NS_CORE, "Transition")).collect();
        out.insert(gml_id(layer).unwrap(), ts);
    }
    out
}

/// The model id at the end of a gml:id such as `TR_wch_31`.
fn tail_id(id: &str) -> i64 {
    id.rsplit('_').next().unwrap().parse().unwrap()
}

// ---------------------------------------------------------------- tests

#[test]
fn indoorgml_validates_against_the_schemas_and_the_strict_gml_id_rule() {
    if !have_xmllint() {
        return;
    }
    let m = model();
    for (geom, name) in [(CellGeometry::Solid, "solid"), (CellGeometry::Surface, "surface"), (CellGeometry::None, "none")] {
        let opts = GmlOptions { cell_geometry: geom, ..Default::default() };
        let file = save(&format!("indoorgml-{name}.gml"), &gml(&m, &opts));
        xmllint(&schemas_dir(), &file);
        xmllint(strict_schemas_dir(), &file);
    }
}

#[test]
fn strict_schema_copy_rejects_a_missing_gml_id() {
    if !have_xmllint() {
        return;
    }
    // guards the strict check itself: without this the test above could pass
    // against a copy that is not strict
    let text = gml(&model(), &GmlOptions::default()).replacen(r#"<gml:Shell gml:id="CS_1_G_SH">"#, "<gml:Shell>", 1);
    let file = save("indoorgml-missing-id.gml", &text);
    xmllint(&schemas_dir(), &file);
    let xsd = strict_schemas_dir().join("schemas.opengis.net/indoorgml/1.0/indoorgmlnavi.xsd");
    let status = Command::new("xmllint").args(["--nonet", "--noout", "--schema"]).arg(xsd).arg(&file).output().unwrap();
    assert!(!status.status.success(), "strict schemas accepted a Shell without gml:id");
}

#[test]
fn element_counts_srid_and_wheelchair_marks() {
    let m = model();
    let text = gml(&m, &GmlOptions::default());
    let doc = roxmltree::Document::parse(&text).unwrap();
    let count = |ns, name| doc.descendants().filter(|n| is(n, ns, name)).count();
    // 5 spaces + 3 door cells
    let cells = count(NS_NAVI, "GeneralSpace") + count(NS_NAVI, "TransitionSpace") + count(NS_NAVI, "ConnectionSpace");
    assert_eq!(cells, 8);
    assert_eq!(count(NS_NAVI, "ConnectionSpace"), 3, "one door cell per door");
    assert_eq!(count(NS_CORE, "cellSpaceMember"), 8);
    // States: 9 connectivity + 11 navigation + 10 wheelchair (nav node 24 has no accessible edge)
    assert_eq!(count(NS_CORE, "State"), 9 + 11 + 10);
    // Transitions: 9 + 11 + 8 (edges 24, 25, 30 are not wheelchair-accessible)
    assert_eq!(count(NS_CORE, "Transition"), 9 + 11 + 8);
    // InterLayerConnections: every navigation node to connectivity, every wheelchair node to navigation
    assert_eq!(count(NS_CORE, "InterLayerConnection"), 11 + 10);
    assert_eq!(count(NS_CORE, "SpaceLayer"), 3);

    // door cells carry their measured size (or "unknown") and join the right spaces
    for d in doc.descendants().filter(|n| is(n, NS_NAVI, "ConnectionSpace")) {
        let id = tail_id(gml_id(d).unwrap());
        let door = m.doors.iter().find(|x| x.id == id).unwrap();
        let desc = child(d, NS_GML, "description").unwrap().text().unwrap();
        let w = door.width_m.map_or("unknown".to_string(), |w| w.to_string());
        assert!(desc.contains(&format!("width_m={w}")), "{desc}");
        assert!(desc.contains(&format!("space_a={}", door.space_a.unwrap())), "{desc}");
        assert_eq!(child(d, NS_NAVI, "class").unwrap().text(), Some("door"));
        assert!(d.descendants().any(|n| is(&n, NS_GML, "Solid")), "door {id} has a solid");
    }

    // every geometry names the model's SRID, every coordinate tuple is 3D
    let mut geoms = 0;
    for g in doc.descendants().filter(|n| n.is_element() && n.attribute("srsName").is_some()) {
        assert_eq!(g.attribute("srsName"), Some("urn:ogc:def:crs:EPSG::28992"), "{}", g.tag_name().name());
        assert_eq!(g.attribute("srsDimension"), Some("3"));
        geoms += 1;
    }
    // envelope + 9 solids (one composite of 2) + 30 State points + 28 Transition lines
    // + 7 boundary surfaces (6 door–room, 1 stair–corridor)
    assert_eq!(geoms, 1 + 8 + 30 + 28 + 7);
    for pl in doc.descendants().filter(|n| is(n, NS_GML, "posList")) {
        let v = numbers(pl.text().unwrap());
        assert_eq!(v.len() % 3, 0);
        for c in v.chunks(3) {
            assert!(c[0] > 85_000.0 - 1.0 && c[1] > 446_000.0 - 1.0, "projected coordinates kept: {c:?}");
        }
    }

    // wheelchair-inaccessible transitions are marked in the navigation layer and
    // left out of the wheelchair layer
    let trans = layer_transitions(&doc);
    for t in &trans["SL_nav"] {
        let id = tail_id(gml_id(*t).unwrap());
        let e = m.edges.iter().find(|e| e.id == id).unwrap();
        let desc = child(*t, NS_GML, "description").unwrap().text().unwrap();
        assert!(desc.contains(&format!("wheelchair={}", e.wheelchair)), "{desc}");
    }
    let marked: BTreeSet<i64> = trans["SL_nav"]
        .iter()
        .filter(|t| child(**t, NS_GML, "description").unwrap().text().unwrap().contains("wheelchair=false"))
        .map(|t| tail_id(gml_id(*t).unwrap()))
        .collect();
    assert_eq!(marked, BTreeSet::from([24, 25, 30]));
}

#[test]
fn ids_are_unique_hrefs_resolve_and_dualities_are_mutual() {
    let m = model();
    let text = gml(&m, &GmlOptions::default());
    let doc = roxmltree::Document::parse(&text).unwrap();
    let mut ids: HashMap<&str, roxmltree::Node> = HashMap::new();
    for n in doc.descendants().filter(|n| n.is_element()) {
        if let Some(id) = gml_id(n) {
            assert!(ids.insert(id, n).is_none(), "duplicate gml:id {id}");
            assert!(id.starts_with(|c: char| c.is_ascii_alphabetic()), "{id} is not an xs:ID");
        } else if n.tag_name().namespace() == Some(NS_GML) {
            let name = n.tag_name().name();
            let object = name.starts_with(|c: char| c.is_ascii_uppercase()) && !matches!(name, "Envelope");
            assert!(!object, "GML object {name} without gml:id");
        }
    }
    let mut hrefs = 0;
    for n in doc.descendants().filter(|n| n.attribute((NS_XLINK, "href")).is_some()) {
        assert!(ids.contains_key(href(n)), "{} -> #{} does not resolve", n.tag_name().name(), href(n));
        hrefs += 1;
    }
    assert!(hrefs > 100, "only {hrefs} hrefs");

    // dualities: cell -> State -> the same cell, and back
    let cells: Vec<_> = doc.descendants().filter(|n| n.is_element() && n.parent().is_some_and(|p| is(&p, NS_CORE, "cellSpaceMember"))).collect();
    assert_eq!(cells.len(), m.spaces.len() + m.doors.len());
    let mut duals = BTreeMap::new();
    for c in &cells {
        let state = href(child(*c, NS_CORE, "duality").expect("every cell of this model has a dual State"));
        let back = child(ids[state], NS_CORE, "duality").expect("dual State points back");
        assert_eq!(href(back), gml_id(*c).unwrap());
        duals.insert(gml_id(*c).unwrap(), state);
    }
    for s in doc.descendants().filter(|n| is(n, NS_CORE, "State")) {
        if let Some(d) = child(s, NS_CORE, "duality") {
            assert_eq!(href(child(ids[href(d)], NS_CORE, "duality").unwrap()), gml_id(s).unwrap());
        }
    }
    // the known pairs: kind space/door first, the lower stair node for the stair
    let expect = [
        ("CS_1", "ST_con_1"),
        ("CS_2", "ST_con_2"),
        ("CS_3", "ST_con_3"),
        ("CS_4", "ST_con_7"),
        ("CS_5", "ST_con_9"),
        ("CD_1", "ST_con_4"),
        ("CD_2", "ST_con_5"),
        ("CD_3", "ST_con_6"),
    ];
    assert_eq!(duals, expect.into_iter().collect());

    // States and Transitions reference each other within their layer
    for t in doc.descendants().filter(|n| is(n, NS_CORE, "Transition")) {
        let tid = gml_id(t).unwrap();
        let ends: Vec<&str> = children(t, NS_CORE, "connects").map(href).collect();
        assert_eq!(ends.len(), 2);
        for s in ends {
            assert_eq!(s.split('_').nth(1), tid.split('_').nth(1), "{tid} connects {s} of another layer");
            assert!(children(ids[s], NS_CORE, "connects").any(|c| href(c) == tid), "{s} does not list {tid}");
        }
    }
}

#[test]
fn cells_states_and_transitions_per_layer_match_the_model() {
    let m = model();
    let text = gml(&m, &GmlOptions::default());
    let doc = roxmltree::Document::parse(&text).unwrap();
    let count = |name| doc.descendants().filter(|n| is(n, NS_NAVI, name)).count();
    let of = |k: &[SpaceKind]| m.spaces.iter().filter(|s| k.contains(&s.kind)).count();
    assert_eq!(count("GeneralSpace"), of(&[SpaceKind::Room, SpaceKind::Hall]));
    assert_eq!(count("TransitionSpace"), of(&[SpaceKind::Corridor, SpaceKind::Stair, SpaceKind::Slope]));
    assert_eq!(count("ConnectionSpace"), m.doors.len());

    let nodes = |g| m.nodes.iter().filter(|n| n.graph == g).map(|n| n.id).collect::<BTreeSet<_>>();
    let edges = |g| m.edges.iter().filter(|e| e.graph == g).map(|e| e.id).collect::<BTreeSet<_>>();
    let wheel_edges: BTreeSet<i64> =
        m.edges.iter().filter(|e| e.graph == GraphKind::Navigation && e.wheelchair).map(|e| e.id).collect();
    let wheel_nodes: BTreeSet<i64> = m
        .edges
        .iter()
        .filter(|e| wheel_edges.contains(&e.id))
        .flat_map(|e| [e.source, e.target])
        .collect();
    let states = layer_states(&doc);
    let trans = layer_transitions(&doc);
    let ids = |v: &Vec<roxmltree::Node>| v.iter().map(|n| tail_id(gml_id(*n).unwrap())).collect::<BTreeSet<_>>();
    assert_eq!(states.keys().copied().collect::<Vec<_>>(), vec!["SL_con", "SL_nav", "SL_wch"]);
    assert_eq!(ids(&states["SL_con"]), nodes(GraphKind::Connectivity));
    assert_eq!(ids(&states["SL_nav"]), nodes(GraphKind::Navigation));
    assert_eq!(ids(&states["SL_wch"]), wheel_nodes);
    assert_eq!(ids(&trans["SL_con"]), edges(GraphKind::Connectivity));
    assert_eq!(ids(&trans["SL_nav"]), edges(GraphKind::Navigation));
    assert_eq!(ids(&trans["SL_wch"]), wheel_edges);

    // geometry and weight carry the model's numbers exactly
    for s in doc.descendants().filter(|n| is(n, NS_CORE, "State")) {
        let node = m.nodes.iter().find(|n| n.id == tail_id(gml_id(s).unwrap())).unwrap();
        let pos = s.descendants().find(|n| is(n, NS_GML, "pos")).unwrap();
        assert_eq!(numbers(pos.text().unwrap()), node.pos.to_vec());
        let point = s.descendants().find(|n| is(n, NS_GML, "Point")).unwrap();
        assert_eq!(point.attribute("srsName"), Some("urn:ogc:def:crs:EPSG::28992"));
        assert_eq!(point.attribute("srsDimension"), Some("3"));
    }
    for t in doc.descendants().filter(|n| is(n, NS_CORE, "Transition")) {
        let e = m.edges.iter().find(|e| e.id == tail_id(gml_id(t).unwrap())).unwrap();
        let weight: f64 = child(t, NS_CORE, "weight").unwrap().text().unwrap().parse().unwrap();
        assert_eq!(weight, e.cost);
        let list = numbers(t.descendants().find(|n| is(n, NS_GML, "posList")).unwrap().text().unwrap());
        assert_eq!(list, e.line.concat());
        let ends: Vec<i64> = children(t, NS_CORE, "connects").map(|c| tail_id(href(c))).collect();
        assert_eq!(ends, vec![e.source, e.target]);
    }
}

#[test]
fn wheelchair_layer_lacks_exactly_the_closed_edges_and_links_back() {
    let m = model();
    let text = gml(&m, &GmlOptions::default());
    let doc = roxmltree::Document::parse(&text).unwrap();
    let trans = layer_transitions(&doc);
    let nav: BTreeSet<i64> = trans["SL_nav"].iter().map(|t| tail_id(gml_id(*t).unwrap())).collect();
    let wch: BTreeSet<i64> = trans["SL_wch"].iter().map(|t| tail_id(gml_id(*t).unwrap())).collect();
    let missing: BTreeSet<i64> = nav.difference(&wch).copied().collect();
    // edges 24, 25: through the 0.7 m door 2; edge 30: the stair
    assert_eq!(missing, BTreeSet::from([24, 25, 30]));
    let states = layer_states(&doc);
    let wnodes: BTreeSet<i64> = states["SL_wch"].iter().map(|s| tail_id(gml_id(*s).unwrap())).collect();
    // only the navigation node of door 2 is left without an edge
    let nnodes: BTreeSet<i64> = states["SL_nav"].iter().map(|s| tail_id(gml_id(*s).unwrap())).collect();
    assert_eq!(nnodes.difference(&wnodes).copied().collect::<Vec<_>>(), vec![24]);

    // inter-layer connections: (first state, second state, relation)
    let links: BTreeSet<(String, String, String)> = doc
        .descendants()
        .filter(|n| is(n, NS_CORE, "InterLayerConnection"))
        .map(|l| {
            let ends: Vec<&str> = children(l, NS_CORE, "interConnects").map(href).collect();
            let layers: Vec<&str> = children(l, NS_CORE, "ConnectedLayers").map(href).collect();
            assert_eq!(layers.len(), 2);
            for (s, layer) in ends.iter().zip(&layers) {
                assert_eq!(s.split('_').nth(1), layer.split('_').nth(1), "{s} is not in {layer}");
            }
            let topo = child(l, NS_CORE, "typeOfTopoExpression").unwrap().text().unwrap();
            (ends[0].to_string(), ends[1].to_string(), topo.to_string())
        })
        .collect();
    let l = |a: &str, b: &str, t: &str| (a.to_string(), b.to_string(), t.to_string());
    let mut expect: BTreeSet<_> = [
        l("ST_nav_21", "ST_con_1", "EQUALS"),
        l("ST_nav_22", "ST_con_2", "EQUALS"),
        l("ST_nav_23", "ST_con_4", "EQUALS"),
        l("ST_nav_24", "ST_con_5", "EQUALS"),
        l("ST_nav_25", "ST_con_6", "EQUALS"),
        l("ST_nav_26", "ST_con_3", "WITHIN"),
        l("ST_nav_27", "ST_con_3", "WITHIN"),
        l("ST_nav_28", "ST_con_3", "WITHIN"),
        l("ST_nav_29", "ST_con_7", "EQUALS"),
        l("ST_nav_30", "ST_con_8", "EQUALS"),
        l("ST_nav_31", "ST_con_9", "EQUALS"),
    ]
    .into_iter()
    .collect();
    for n in &wnodes {
        expect.insert(l(&format!("ST_nav_{n}"), &format!("ST_wch_{n}"), "EQUALS"));
    }
    assert_eq!(links, expect);
}

#[test]
fn output_is_byte_identical_across_runs_and_input_order() {
    let m = model();
    let opts = GmlOptions::default();
    let a = gml(&m, &opts);
    assert_eq!(a, gml(&m, &opts));
    let mut r = m.clone();
    r.spaces.reverse();
    r.doors.reverse();
    r.nodes.reverse();
    r.edges.reverse();
    assert_eq!(a, gml(&r, &opts), "database row order changed the document");
    let geo = |m: &NavModel| {
        let mut v = Vec::new();
        write_geojson(m, &mut v).unwrap();
        v
    };
    assert_eq!(geo(&m), geo(&r));
}

/// Signed volume of closed rings (divergence theorem), relative to `o`.
fn volume(rings: &[Vec<[f64; 3]>], o: [f64; 3]) -> f64 {
    let mut v = 0.0;
    for r in rings {
        let p: Vec<[f64; 3]> = r.iter().map(|q| [q[0] - o[0], q[1] - o[1], q[2] - o[2]]).collect();
        for i in 1..p.len() - 2 {
            let (a, b, c) = (p[0], p[i], p[i + 1]);
            v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
        }
    }
    v / 6.0
}

/// Volume of every cell's solids, by cell id, and the number of solids;
/// asserts that each shell is closed and consistently oriented (every
/// directed edge once, with its opposite once).
fn closed_solid_volumes(text: &str) -> (BTreeMap<String, f64>, usize) {
    let doc = roxmltree::Document::parse(text).unwrap();
    let mut volumes: BTreeMap<String, f64> = BTreeMap::new();
    let mut solids = 0;
    for solid in doc.descendants().filter(|n| is(n, NS_GML, "Solid")) {
        solids += 1;
        let id = gml_id(solid).unwrap();
        let mut rings = Vec::new();
        let mut directed: HashMap<(String, String), u32> = HashMap::new();
        for ring in solid.descendants().filter(|n| is(n, NS_GML, "LinearRing")) {
            let v = numbers(ring.descendants().find(|n| is(n, NS_GML, "posList")).unwrap().text().unwrap());
            let pts: Vec<[f64; 3]> = v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
            assert!(pts.len() >= 4 && pts[0] == pts[pts.len() - 1], "{id}: ring not closed");
            for w in pts.windows(2) {
                let key = |p: [f64; 3]| format!("{:?}", p);
                *directed.entry((key(w[0]), key(w[1]))).or_default() += 1;
            }
            rings.push(pts);
        }
        for ((a, b), n) in &directed {
            assert_eq!(*n, 1, "{id}: edge {a}->{b} used {n} times in one direction");
            assert_eq!(directed.get(&(b.clone(), a.clone())), Some(&1), "{id}: edge {a}->{b} has no opposite");
        }
        let cell = id.split("_G").next().unwrap().to_string();
        *volumes.entry(cell).or_default() += volume(&rings, rings[0][0]);
    }
    (volumes, solids)
}

#[test]
fn solids_are_closed_and_outward_with_the_model_volumes() {
    let m = model();
    let (volumes, solids) = closed_solid_volumes(&gml(&m, &GmlOptions::default()));
    assert_eq!(solids, 5 + 1 + 3, "one solid per space part and per door");
    let defaults = GmlOptions::default();
    for s in &m.spaces {
        let v = volumes[&format!("CS_{}", s.id)];
        assert!((v - s.area_m2 * s.height_m).abs() < 1e-6, "space {}: volume {v}, want {}", s.id, s.area_m2 * s.height_m);
    }
    for d in &m.doors {
        let want = d.width_m.unwrap_or(defaults.door_width_m) * defaults.door_depth_m * d.height_m.unwrap_or(defaults.door_height_m);
        let v = volumes[&format!("CD_{}", d.id)];
        assert!((v - want).abs() < 1e-6, "door {}: volume {v}, want {want}", d.id);
    }
}

#[test]
fn model_errors_are_named_and_nothing_is_written() {
    let mut m = model();
    m.edges.push(Edge { id: 99, graph: GraphKind::Navigation, source: 21, target: 4, cost: 1.0, reverse_cost: 1.0, wheelchair: true, line: vec![] });
    let mut out = Vec::new();
    let err = write_indoorgml(&m, &GmlOptions::default(), &mut out).unwrap_err();
    assert!(matches!(err, GmlError::DanglingEdge { edge_id: 99, node_id: 4, .. }), "{err}");
    assert!(out.is_empty());

    let mut m = model();
    m.spaces[1].polygons[0].holes[0].truncate(2);
    let err = write_indoorgml(&m, &GmlOptions::default(), &mut out).unwrap_err();
    assert!(matches!(err, GmlError::DegenerateRing { space_id: 2, polygon: 0, ring: 1, distinct: 2 }), "{err}");
    let err = write_geojson(&m, &mut out).unwrap_err();
    assert!(matches!(err, GmlError::DegenerateRing { space_id: 2, .. }), "{err}");

    let mut m = model();
    m.nodes[3].pos[2] = f64::NAN;
    let err = write_geojson(&m, &mut out).unwrap_err();
    assert!(matches!(err, GmlError::NonFinite { what: "node", id: 4, .. }), "{err}");
    assert!(out.is_empty());
}

#[test]
fn geojson_has_every_row_with_its_geometry_and_columns() {
    let m = model();
    let mut out = Vec::new();
    write_geojson(&m, &mut out).unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["type"], "FeatureCollection");
    assert_eq!(v["crs"]["properties"]["name"], "urn:ogc:def:crs:EPSG::28992");
    let features = v["features"].as_array().unwrap();
    let layer = |l: &str| features.iter().filter(|f| f["properties"]["layer"] == l).collect::<Vec<_>>();
    assert_eq!(layer("space").len(), m.spaces.len());
    assert_eq!(layer("door").len(), m.doors.len());
    assert_eq!(layer("node").len(), m.nodes.len());
    assert_eq!(layer("edge").len(), m.edges.len());
    assert_eq!(features.len(), m.spaces.len() + m.doors.len() + m.nodes.len() + m.edges.len());
    let ids: BTreeSet<&str> = features.iter().map(|f| f["id"].as_str().unwrap()).collect();
    assert_eq!(ids.len(), features.len(), "feature ids unique");

    let coords = |f: &serde_json::Value| -> Vec<Vec<f64>> {
        fn flat(v: &serde_json::Value, out: &mut Vec<Vec<f64>>) {
            let a = v.as_array().unwrap();
            if a[0].is_number() {
                out.push(a.iter().map(|x| x.as_f64().unwrap()).collect());
            } else {
                a.iter().for_each(|x| flat(x, out));
            }
        }
        let mut out = Vec::new();
        flat(&f["geometry"]["coordinates"], &mut out);
        out
    };
    for f in layer("space") {
        let s = m.spaces.iter().find(|s| serde_json::json!(s.id) == f["properties"]["id"]).unwrap();
        assert_eq!(f["properties"]["kind"], s.kind.as_str());
        assert_eq!(f["properties"]["class"], s.kind.class());
        assert_eq!(f["properties"]["area_m2"].as_f64().unwrap(), s.area_m2);
        let ty = if s.polygons.len() == 1 { "Polygon" } else { "MultiPolygon" };
        assert_eq!(f["geometry"]["type"], ty);
        // closed rings of the model's points at floor_z, in the model's (already right-hand) order
        let mut want = Vec::new();
        for p in &s.polygons {
            for r in std::iter::once(&p.exterior).chain(&p.holes) {
                for q in r.iter().chain(r.first()) {
                    want.push(vec![q[0], q[1], s.floor_z]);
                }
            }
        }
        assert_eq!(coords(f), want);
    }
    for f in layer("door") {
        let d = m.doors.iter().find(|d| serde_json::json!(d.id) == f["properties"]["id"]).unwrap();
        assert_eq!(f["geometry"]["type"], "Point");
        assert_eq!(coords(f), vec![d.center.to_vec()]);
        assert_eq!(f["properties"]["width_m"].as_f64(), d.width_m);
        assert_eq!(f["properties"]["space_a"].as_i64(), d.space_a);
        assert_eq!(f["properties"]["method"], d.method.as_str());
    }
    for f in layer("node") {
        let n = m.nodes.iter().find(|n| serde_json::json!(n.id) == f["properties"]["id"]).unwrap();
        assert_eq!(f["geometry"]["type"], "Point");
        assert_eq!(coords(f), vec![n.pos.to_vec()]);
        assert_eq!(f["properties"]["graph"], n.graph.as_str());
        assert_eq!(f["properties"]["kind"], n.kind.as_str());
        assert_eq!(f["properties"]["space_id"].as_i64(), n.space_id);
        assert_eq!(f["properties"]["door_id"].as_i64(), n.door_id);
    }
    for f in layer("edge") {
        let e = m.edges.iter().find(|e| serde_json::json!(e.id) == f["properties"]["id"]).unwrap();
        assert_eq!(f["geometry"]["type"], "LineString");
        assert_eq!(coords(f), e.line.iter().map(|p| p.to_vec()).collect::<Vec<_>>());
        assert_eq!(f["properties"]["source"], e.source);
        assert_eq!(f["properties"]["target"], e.target);
        assert_eq!(f["properties"]["cost"].as_f64().unwrap(), e.cost);
        assert_eq!(f["properties"]["wheelchair"], e.wheelchair);
    }
}

// ------------------------------------------------- issue 14: meaning, not only syntax

fn validate_both(name: &str, text: &str) {
    if have_xmllint() {
        let file = save(name, text);
        xmllint(&schemas_dir(), &file);
        xmllint(strict_schemas_dir(), &file);
    }
}

#[test]
fn cells_are_a_partition_with_connection_boundaries_dual_to_transitions() {
    let m = model();
    let text = gml(&m, &GmlOptions::default());
    let d = gml_checks::check(&text);
    println!("{}", d.summary());
    d.assert_clean();
    // each of the 3 doors meets its 2 rooms; the stair meets the corridor
    // without a door; the hall is above the stair (no shared height)
    assert_eq!(d.connection_boundaries, 6, "{}", d.summary());
    assert_eq!(d.transfer_boundaries, 1, "{}", d.summary());
    assert_eq!(d.boundaries, 7);
    let doc = roxmltree::Document::parse(&text).unwrap();
    // the 6 room–door connectivity Transitions (edges 1–6) and corridor–stair (7) are dual to them
    let dual: BTreeSet<&str> = doc
        .descendants()
        .filter(|n| is(n, NS_CORE, "Transition") && child(*n, NS_CORE, "duality").is_some())
        .map(|n| gml_id(n).unwrap())
        .collect();
    assert_eq!(dual, (1..=7).map(|i| format!("TR_con_{i}")).collect::<BTreeSet<_>>().iter().map(|s| s.as_str()).collect());
    validate_both("indoorgml-partition.gml", &text);
}

#[test]
fn rooms_reaching_into_the_door_are_cut_back_and_doors_fill_thick_walls() {
    let mut m = model();
    // room 1 reaches 0.1 m into the wall under door 1; the corridor's wall
    // face is 0.5 m from room 2 at door 2 (a thicker wall than the 0.3 m box)
    m.spaces[0].polygons[0].exterior = rect(0.0, 0.0, 4.0, 4.1);
    m.spaces[2].polygons[0].exterior = rect(0.0, 4.3, 10.0, 6.3);
    m.spaces[1].polygons[0].exterior = rect(4.3, 0.0, 10.0, 3.8);
    let text = gml(&m, &GmlOptions::default());
    let d = gml_checks::check(&text);
    println!("{}", d.summary());
    d.assert_clean();
    assert_eq!(d.connection_boundaries, 6, "{}", d.summary());
    let doc = roxmltree::Document::parse(&text).unwrap();
    let fp = gml_checks::footprints(&doc);
    use geo::{Area, BoundingRect};
    // door 2 spans the whole 0.5 m gap: 0.7 m × 0.5 m
    let (d2, _, _) = &fp["CD_2"];
    assert!((d2.unsigned_area() - 0.7 * 0.5).abs() < 1e-6, "{}", d2.unsigned_area());
    let r = d2.bounding_rect().unwrap();
    assert!((r.min().y - (Y0 + 3.8)).abs() < 1e-6 && (r.max().y - (Y0 + 4.3)).abs() < 1e-6, "{r:?}");
    // door 1 keeps only the 0.2 m left of the wall gap
    let (d1, _, _) = &fp["CD_1"];
    assert!((d1.unsigned_area() - 0.9 * 0.2).abs() < 1e-6, "{}", d1.unsigned_area());
    validate_both("indoorgml-thick-walls.gml", &text);
}

#[test]
fn corners_closer_than_a_millimetre_and_collinear_corners_are_not_written() {
    let mut m = model();
    // room 1 with a corner doubled 0.4 mm away, a corner in the middle of an
    // edge, one 0.1 mm off it and one doubled 1e-8 m away
    m.spaces[0].polygons[0].exterior =
        vec![xy(0.0, 0.0), xy(0.0003, 0.0003), xy(2.0, 0.0), xy(4.0, 0.0), xy(4.0001, 2.0), xy(4.0, 4.0), xy(0.0, 4.0), xy(0.0, 4.0 - 1e-8)];
    let text = gml(&m, &GmlOptions::default());
    let d = gml_checks::check(&text);
    d.assert_clean();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let floor = doc.descendants().find(|n| gml_id(*n) == Some("CS_1_G_F0_R0")).expect("room 1's floor ring");
    assert_eq!(gml_checks::points(floor).len(), 5, "4 corners and the closing point");
    // and the unchecked input would have failed the check
    let mut raw = m.clone();
    raw.spaces.truncate(1);
    let opts = GmlOptions { min_vertex_distance_m: 1e-12, ..Default::default() };
    let d = gml_checks::check(&gml(&raw, &opts));
    assert!(!d.short_edges.is_empty() && !d.collinear.is_empty(), "{}", d.summary());
}

#[test]
fn self_loops_and_zero_length_edges_are_refused_and_lines_through_walls_rerouted() {
    use GraphKind::Navigation as N;
    let mut m = model();
    m.nodes.push(node(32, N, NodeKind::Subspace, Some(3), None, xyz(2.0, 5.3, 0.0)));
    m.nodes.push(node(33, N, NodeKind::Subspace, Some(2), None, xyz(9.0, 2.0, 0.0)));
    let nodes = m.nodes.clone();
    m.edges.push(edge(&nodes, 40, 21, 21, true, &[]));
    m.edges.push(edge(&nodes, 41, 26, 32, true, &[]));
    // through the column of room 2
    m.edges.push(edge(&nodes, 42, 22, 33, true, &[]));
    let mut out = Vec::new();
    let report = write_indoorgml(&m, &GmlOptions::default(), &mut out).unwrap();
    use indoorload::indoorgml::transition_lines::Refusal;
    assert_eq!(report.lines.refused, vec![(N, 40, Refusal::SelfLoop), (N, 41, Refusal::ZeroLength)]);
    assert_eq!(report.lines.rerouted.iter().map(|r| (r.0, r.1)).collect::<Vec<_>>(), vec![(N, 42)]);
    assert!(report.lines.unrepaired.is_empty());
    let text = String::from_utf8(out).unwrap();
    let d = gml_checks::check(&text);
    d.assert_clean();
    for gone in ["TR_nav_40", "TR_nav_41", "TR_wch_40", "TR_wch_41"] {
        assert!(!text.contains(&format!("gml:id=\"{gone}\"")), "{gone} written");
    }
    let doc = roxmltree::Document::parse(&text).unwrap();
    let t = doc.descendants().find(|n| gml_id(*n) == Some("TR_nav_42")).unwrap();
    let line = gml_checks::points(t.descendants().find(|n| is(n, NS_GML, "LineString")).unwrap());
    assert!(line.len() >= 3, "bent round the column: {line:?}");
    let len: f64 = line.windows(2).map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt()).sum();
    let weight: f64 = child(t, NS_CORE, "weight").unwrap().text().unwrap().parse().unwrap();
    assert!((weight - len).abs() < 1e-9, "weight {weight} is the rerouted length {len}");
    assert!(len > (3.0_f64.powi(2) + 1.0).sqrt(), "longer than the straight line");
    validate_both("indoorgml-graph-repair.gml", &text);
}

#[test]
fn srs_names_are_ogc_urns_compound_with_a_vertical_crs_or_a_local_engineering_crs() {
    let m = model();
    let srs = |opts: &GmlOptions, m: &NavModel| {
        let text = gml(m, opts);
        let doc = roxmltree::Document::parse(&text).unwrap();
        let names: BTreeSet<String> = doc.descendants().filter_map(|n| n.attribute("srsName").map(str::to_string)).collect();
        (names, text)
    };
    let (names, _) = srs(&GmlOptions::default(), &m);
    assert_eq!(names, ["urn:ogc:def:crs:EPSG::28992".to_string()].into());
    let opts = GmlOptions { vertical_srid: Some(5709), ..Default::default() };
    let (names, text) = srs(&opts, &m);
    assert_eq!(names, ["urn:ogc:def:crs,crs:EPSG::28992,crs:EPSG::5709".to_string()].into());
    validate_both("indoorgml-compound-crs.gml", &text);
    let mut local = m.clone();
    local.srid = 0;
    let (names, _) = srs(&GmlOptions::default(), &local);
    assert_eq!(names, ["urn:x-indoorload:crs:engineering:local:0".to_string()].into());
}

#[test]
fn names_pos_coordinates_anchor_spaces_and_typed_accessibility_attributes() {
    let mut m = model();
    // door 3 made an exterior door of room 1
    m.doors[2].space_b = None;
    let opts = GmlOptions { coordinates: indoorload::indoorgml::CoordEncoding::Pos, ..Default::default() };
    let text = gml(&m, &opts);
    validate_both("indoorgml-pos.gml", &text);
    assert!(!text.contains("gml:posList"));
    let doc = roxmltree::Document::parse(&text).unwrap();
    // same coordinates as the posList document
    let pos_count = doc.descendants().filter(|n| is(n, NS_GML, "pos")).count();
    let list = gml(&m, &GmlOptions::default());
    let ldoc = roxmltree::Document::parse(&list).unwrap();
    let list_count: usize = ldoc.descendants().filter(|n| is(n, NS_GML, "posList")).map(|n| numbers(n.text().unwrap()).len() / 3).sum::<usize>()
        + ldoc.descendants().filter(|n| is(n, NS_GML, "pos")).count();
    assert_eq!(pos_count, list_count);
    gml_checks::check(&text).assert_clean();
    // every State and Transition is named
    for n in doc.descendants().filter(|n| is(n, NS_CORE, "State") || is(n, NS_CORE, "Transition")) {
        let name = child(n, NS_GML, "name").and_then(|c| c.text()).unwrap_or("");
        assert!(!name.is_empty(), "{} has no gml:name", gml_id(n).unwrap());
    }
    let name = |id: &str| child(doc.descendants().find(|n| gml_id(*n) == Some(id)).unwrap(), NS_GML, "name").unwrap().text().unwrap().to_string();
    assert_eq!(name("ST_con_4"), "door 1");
    assert_eq!(name("ST_nav_26"), "space 3 subspace 26");
    assert_eq!(name("TR_con_8"), "connectivity 8: 7 to 8");
    // the exterior door is an AnchorSpace
    let cd3 = doc.descendants().find(|n| gml_id(*n) == Some("CD_3")).unwrap();
    assert!(is(&cd3, NS_NAVI, "AnchorSpace"), "{:?}", cd3.tag_name());
    // typed attributes
    let attrs = |id: &str| -> BTreeMap<String, String> {
        let c = doc.descendants().find(|n| gml_id(*n) == Some(id)).unwrap();
        children(c, NS_CORE, "externalReference")
            .map(|r| {
                let sys = child(r, NS_CORE, "informationSystem").unwrap().text().unwrap();
                let key = sys.strip_prefix(indoorload::indoorgml::ACCESS_SCHEME).expect("the documented scheme").to_string();
                let value = child(child(r, NS_CORE, "externalObject").unwrap(), NS_CORE, "name").unwrap().text().unwrap().to_string();
                (key, value)
            })
            .collect()
    };
    let a = attrs("CD_1");
    assert_eq!((a["clear_width_m"].as_str(), a["clear_height_m"].as_str(), a["wheelchair"].as_str()), ("0.9", "2.05", "true"));
    assert_eq!(attrs("CD_2")["wheelchair"], "false", "0.7 m door: edges 3 and 4 are closed");
    assert!(!attrs("CD_3").contains_key("clear_width_m"), "not measured: not written");
    let stair = attrs("CS_4");
    assert_eq!(stair["steps"], "true");
    assert_eq!(stair["wheelchair"], "false");
    let g: f64 = stair["gradient"].parse().unwrap();
    assert!((g - 3.0 / 2.3).abs() < 1e-9, "{g}");
}

/// The stair of [`model`] made a ramp rising `rise` m over its 2.3 m, open
/// to wheelchairs.
fn ramp_model(rise: f64) -> NavModel {
    let mut m = model();
    m.spaces[3].kind = SpaceKind::Slope;
    for n in m.nodes.iter_mut().filter(|n| n.id == 8 || n.id == 30) {
        n.pos[2] = rise;
    }
    for e in m.edges.iter_mut().filter(|e| e.id == 8 || e.id == 30) {
        e.wheelchair = true;
        e.line.clear();
    }
    m
}

#[test]
fn a_ramp_cell_follows_its_slope() {
    // ends at (10.5, 5.3, 0) and (12.8, 5.3, 0.25): the floor rises 0.25 / 2.3 along x
    let m = ramp_model(0.25);
    let plane = |x: f64| 0.25 * (x - 10.5) / 2.3;
    let text = gml(&m, &GmlOptions::default());
    validate_both("ramp", &text);
    gml_checks::check(&text).assert_clean();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let floor = doc.descendants().find(|n| gml_id(*n) == Some("CS_4_G_F0_R0")).expect("the ramp's floor face");
    let corners = gml_checks::points(floor);
    assert!(corners.len() >= 5);
    for p in &corners {
        assert!((p[2] - plane(p[0] - X0)).abs() < 1e-9, "floor corner {p:?} off the ramp's plane");
    }
    let rise = corners.iter().map(|p| p[2]).fold(f64::MIN, f64::max) - corners.iter().map(|p| p[2]).fold(f64::MAX, f64::min);
    assert!((rise - 0.25 * 3.0 / 2.3).abs() < 1e-9, "the floor rises over the cell's 3 m: {rise}");
    // closed, and its volume is the area times the headroom over the floor at the centroid (x = 11.5)
    let (volumes, _) = closed_solid_volumes(&text);
    let s = &m.spaces[3];
    let want = s.area_m2 * (s.floor_z + s.height_m - plane(11.5));
    assert!((volumes["CS_4"] - want).abs() < 1e-6, "ramp volume {} want {want}", volumes["CS_4"]);
    // its boundary with the corridor (level, at x = 10) stands on the higher floor: the corridor's
    let b = doc.descendants().find(|n| gml_id(*n).is_some_and(|i| i.starts_with("CB_S3_S4_") || i.starts_with("CB_S4_S3_"))).expect("corridor | ramp");
    let zs: Vec<f64> = b.descendants().filter(|n| is(n, NS_GML, "LinearRing")).flat_map(|r| gml_checks::points(r)).map(|p| p[2]).collect();
    assert!(zs.iter().cloned().fold(f64::MAX, f64::min).abs() < 1e-9, "{zs:?}");
    // a stair stays a prism over its whole rise
    let text = gml(&model(), &GmlOptions::default());
    let doc = roxmltree::Document::parse(&text).unwrap();
    let floor = doc.descendants().find(|n| gml_id(*n) == Some("CS_4_G_F0_R0")).unwrap();
    assert!(gml_checks::points(floor).iter().all(|p| p[2] == 0.0));
}

#[test]
fn a_ramp_steeper_than_the_gradient_limit_is_closed_to_wheelchairs() {
    let ramp = ramp_model;
    let wch_30 = |m: &NavModel, opts: &GmlOptions| gml(m, opts).contains(r#"gml:id="TR_wch_30""#);
    let opts = GmlOptions::default();
    assert!((opts.max_ramp_gradient - 1.0 / 12.0).abs() < 1e-15, "default 1:12");
    // 0.15 / 2.3 = 6.5 %: accessible; 0.25 / 2.3 = 10.9 %: not
    assert!(wch_30(&ramp(0.15), &opts));
    assert!(!wch_30(&ramp(0.25), &opts));
    let text = gml(&ramp(0.25), &opts);
    let doc = roxmltree::Document::parse(&text).unwrap();
    let t = doc.descendants().find(|n| gml_id(*n) == Some("TR_nav_30")).unwrap();
    assert!(child(t, NS_GML, "description").unwrap().text().unwrap().contains("wheelchair=false"));
    // a laxer limit keeps it
    assert!(wch_30(&ramp(0.25), &GmlOptions { max_ramp_gradient: 0.125, ..Default::default() }));
}
