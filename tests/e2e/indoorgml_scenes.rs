//! Issue 14 on the built-in scenes (tiny, office, two_storey) and simscan
//! seed 4 (a dog-leg stairwell) through a real
//! PostGIS: `simulate` → `ingest` (full extraction) → `export --format
//! indoorgml`, then the document's meaning is read back (tests/gml_checks):
//! no two cells overlap, no surface has an edge < 1 mm or collinear corners,
//! every door cell has a ConnectionBoundary, boundaries and Transitions are
//! dual both ways, no self-loop, zero-length or out-of-cell Transition, and
//! the document validates against the OGC schemas.

use crate::common;
use crate::gml_checks;

use common::*;
use std::process::Command;

/// The solids checked exactly by PostGIS SFCGAL ([`gml_checks::sfcgal_sql`]):
/// each a valid, closed solid with a positive volume, and one per cell at
/// least.
fn assert_exact_solids(db: &ScratchDb, name: &str, text: &str, cells: usize) {
    let rows = db.script(&gml_checks::sfcgal_sql(text));
    let row = rows.last().expect("the SFCGAL check's row");
    let (solids, defects) = row.split_once('|').unwrap();
    let solids: usize = solids.parse().unwrap();
    println!("{name}: SFCGAL {solids} solids");
    assert!(solids >= cells, "{name}: {solids} solids for {cells} cells");
    assert_eq!(defects, "", "{name}: SFCGAL defects");
}

/// Export the built-in scene `name` ingested in `db` as dataset `name` and
/// check the document, also exporting with `--gml-options FILE` when
/// `options` is given (that second document is left in `OPTIONS_DOC`);
/// returns the defects and the document.
fn scene_with(name: &str, db: &ScratchDb, options: Option<&str>) -> (gml_checks::Defects, String) {
    let dir = temp_dir(&format!("gml_{name}"));
    let gml = dir.join("model.gml");
    let (_, log) = ok_output(&run(&db.url, &["export", "--dataset", name, "--format", "indoorgml", "-o", gml.to_str().unwrap()]));
    let summary = log.lines().find(|l| l.starts_with("indoorgml: ")).expect("the export's repair summary").to_string();
    println!("{name}: {summary}");
    let xsd = indoorgml_xsd();
    match Command::new("xmllint").args(["--nonet", "--noout", "--schema"]).arg(&xsd).arg(&gml).output() {
        Ok(v) => assert!(v.status.success(), "{}: {}", gml.display(), String::from_utf8_lossy(&v.stderr)),
        Err(e) => skip(&format!("indoorgml_scenes {name} (xmllint part)"), &format!("cannot run xmllint ({e}); apt-get install -y libxml2-utils")),
    }
    let text = std::fs::read_to_string(&gml).unwrap();
    let d = gml_checks::check(&text);
    println!("{name}: {}", d.summary());
    d.assert_clean();
    assert_exact_solids(db, name, &text, d.cells);
    assert!(d.doors > 0 && d.connection_boundaries >= d.doors, "{name}: {}", d.summary());
    // what the exporter could not repair it says, and it is none here
    assert!(summary.contains(" 0 written without geometry"), "{name}: {summary}");
    if let Some(opts) = options {
        let file = dir.join("gml-options.toml");
        std::fs::write(&file, opts).unwrap();
        let gml2 = dir.join("model-options.gml");
        ok_output(&run(
            &db.url,
            &["export", "--dataset", name, "--format", "indoorgml", "-o", gml2.to_str().unwrap(), "--gml-options", file.to_str().unwrap()],
        ));
        let v = Command::new("xmllint").args(["--nonet", "--noout", "--schema"]).arg(&xsd).arg(&gml2).output();
        if let Ok(v) = v {
            assert!(v.status.success(), "{}: {}", gml2.display(), String::from_utf8_lossy(&v.stderr));
        }
        let text2 = std::fs::read_to_string(&gml2).unwrap();
        gml_checks::check(&text2).assert_clean();
        OPTIONS_DOC.with(|c| *c.borrow_mut() = text2);
    }
    (d, text)
}

thread_local! {
    static OPTIONS_DOC: std::cell::RefCell<String> = const { std::cell::RefCell::new(String::new()) };
}

#[test]
fn tiny_scene_exports_a_clean_partition_and_graph() {
    // shared with the other tests that only read the ingested tiny scene
    scene_with("tiny", ingested_once("tiny"), Some("coordinates = \"pos\"\nsrs_name = \"urn:ogc:def:crs,crs:EPSG::28992,crs:EPSG::5709\"\n"));
    let text = OPTIONS_DOC.with(|c| c.borrow().clone());
    assert!(!text.contains("gml:posList") && text.contains("<gml:pos>"), "--gml-options coordinates = pos");
    assert!(text.contains(r#"srsName="urn:ogc:def:crs,crs:EPSG::28992,crs:EPSG::5709""#));
    // a bad option file is refused with the key named
    let db = ScratchDb::new("gml_badopt");
    let bad = temp_dir("gml_badopt").join("bad.toml");
    std::fs::write(&bad, "coordinate = \"pos\"\n").unwrap();
    let out = run(&db.url, &["export", "--dataset", "x", "--format", "indoorgml", "-o", "/dev/null", "--gml-options", bad.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("unknown field") && err.contains("coordinate"), "{err}");
}

#[test]
fn office_scene_exports_a_clean_partition_and_graph() {
    // the office's database is shared with pipeline::office_floor_scores (both only read it)
    scene_with("office", ingested_once("office"), None);
}

#[test]
fn two_storey_scene_exports_a_clean_partition_and_graph() {
    // the demo is the two_storey scene (its database is a copy of the demo's)
    let (d, text) = scene_with("demo", &demo_copy("gml_demo").0, None);
    assert!(d.transfer_boundaries > 0, "the stairs meet their floors without doors: {}", d.summary());
    // the ramp's cell follows its slope (0.3 m up onto the stage): its floor face rises
    let doc = roxmltree::Document::parse(&text).unwrap();
    let ramp = doc
        .descendants()
        .find(|n| n.has_tag_name((gml_checks::NS_GML, "description")) && n.text().is_some_and(|t| t.starts_with("kind=slope")))
        .and_then(|n| n.parent())
        .expect("a slope cell");
    let floor_z: Vec<f64> = ramp
        .descendants()
        .filter(|n| n.has_tag_name((gml_checks::NS_GML, "LinearRing")) && n.attribute((gml_checks::NS_GML, "id")).is_some_and(|i| i.ends_with("_F0_R0")))
        .flat_map(gml_checks::points)
        .map(|p| p[2])
        .collect();
    let rise = floor_z.iter().cloned().fold(f64::MIN, f64::max) - floor_z.iter().cloned().fold(f64::MAX, f64::min);
    assert!(rise > 0.2 && rise < 0.5, "the ramp's floor rises {rise} m ({} corners)", floor_z.len());
}

/// Simscan seed 4 (`../shared/bench/simscan.py --scene R --seed 4`), a
/// building the pipeline was not tuned on: two storeys joined by a dog-leg
/// stair in a stairwell, with a landing between its flights and a vestibule
/// at each end. The export is a clean partition (its cut pieces once grew
/// back into the stair by 6 cm²), the landing and the vestibules are
/// TransitionSpaces, and the stair is walked flight by flight.
#[test]
fn a_dog_leg_stairwell_exports_landing_and_vestibules_as_transition_spaces() {
    let dir = simscan_once(4);
    let cloud = simscan_cloud(&dir);
    let db = ScratchDb::new("gml_simscan4");
    ok(&run(&db.url, &["-q", "ingest", cloud.to_str().unwrap(), "--trajectory", dir.join("trajectory.txt").to_str().unwrap(), "--dataset", "r4"]));
    let gml = temp_dir("gml_simscan4").join("r4.gml");
    let (_, log) = ok_output(&run(&db.url, &["export", "--dataset", "r4", "--format", "indoorgml", "-o", gml.to_str().unwrap()]));
    // every Transition has its line: the stair ends' lines run onto the floors they lead to, and
    // the corridor's axis lines through the door cells their nodes stand in (5 had none before)
    assert!(log.contains(" 0 written without geometry"), "{log}");
    let v = Command::new("xmllint").args(["--nonet", "--noout", "--schema"]).arg(indoorgml_xsd()).arg(&gml).output().expect("xmllint runs");
    assert!(v.status.success(), "{}", String::from_utf8_lossy(&v.stderr));
    let text = std::fs::read_to_string(&gml).unwrap();
    let d = gml_checks::check(&text);
    println!("r4: {}", d.summary());
    d.assert_clean();
    assert_exact_solids(&db, "r4", &text, d.cells);
    // The landing (stair ends only) and the two vestibules (a stair end and a door each) are TransitionSpaces.
    let transit = db.query(
        "SELECT s.id || ':' || CASE WHEN EXISTS (SELECT 1 FROM indoor.door d WHERE d.dataset_id = s.dataset_id AND s.id IN (d.space_a, d.space_b))
                                    THEN 'vestibule' ELSE 'landing' END
         FROM indoor.space s WHERE s.kind IN ('room', 'hall') AND s.class = 'TransitionSpace' ORDER BY s.id",
    );
    assert_eq!(transit.iter().filter(|t| t.ends_with(":landing")).count(), 1, "{transit:?}");
    assert_eq!(transit.iter().filter(|t| t.ends_with(":vestibule")).count(), 2, "{transit:?}");
    assert!(text.contains(">landing</navi:class>") && text.contains(">vestibule</navi:class>"));
    // Walked flight by flight: no navigation edge from the stair's lowest end to its highest, none that climbs
    // more than a storey's flight (1.8 m), and no self-loop in either graph.
    let steepest = db.scalar(
        "SELECT max(abs(ST_Z(a.geom) - ST_Z(b.geom))) FROM indoor.edge e
           JOIN indoor.node a ON a.dataset_id = e.dataset_id AND a.id = e.source AND a.kind = 'stair'
           JOIN indoor.node b ON b.dataset_id = e.dataset_id AND b.id = e.target AND b.kind = 'stair'
         WHERE e.graph = 'navigation'",
    );
    let rise: f64 = steepest.parse().unwrap_or_else(|_| panic!("no flight edge: {steepest}"));
    assert!(rise > 1.0 && rise < 1.8, "largest rise of a flight edge {rise} m: a shortcut over both flights?");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.edge WHERE source = target"), "0");
}
