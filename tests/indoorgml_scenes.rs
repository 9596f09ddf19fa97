//! Issue 14 on the built-in scenes (tiny, office, two_storey) through a real
//! PostGIS: `simulate` → `ingest` (full extraction) → `export --format
//! indoorgml`, then the document's meaning is read back (tests/gml_checks):
//! no two cells overlap, no surface has an edge < 1 mm or collinear corners,
//! every door cell has a ConnectionBoundary, boundaries and Transitions are
//! dual both ways, no self-loop, zero-length or out-of-cell Transition, and
//! the document validates against the OGC schemas.

mod common;
mod gml_checks;

use common::*;
use std::process::Command;

fn scene(name: &str) -> gml_checks::Defects {
    scene_with(name, None)
}

/// `scene`, also exporting with `--gml-options FILE` when `options` is
/// given; returns the defects and that second document.
fn scene_with(name: &str, options: Option<&str>) -> gml_checks::Defects {
    let db = ScratchDb::new(&format!("gml_{name}"));
    let dir = simulate_scene(name, &format!("gml_{name}"), true);
    ingest_scene(&db, &dir, name, true);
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
    d
}

thread_local! {
    static OPTIONS_DOC: std::cell::RefCell<String> = const { std::cell::RefCell::new(String::new()) };
}

#[test]
fn tiny_scene_exports_a_clean_partition_and_graph() {
    scene_with("tiny", Some("coordinates = \"pos\"\nsrs_name = \"urn:ogc:def:crs,crs:EPSG::28992,crs:EPSG::5709\"\n"));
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
    scene("office");
}

#[test]
fn two_storey_scene_exports_a_clean_partition_and_graph() {
    let d = scene("two_storey");
    assert!(d.transfer_boundaries > 0, "the stairs meet their floors without doors: {}", d.summary());
}
