//! GDAL reads the published layers like tables: ogr2ogr copies views of the example
//! dataset into a GeoPackage and ogrinfo finds the right counts, geometry types and CRS.
//! Without ogr2ogr the test fails under `CI=true`; elsewhere it prints `SKIPPED gdal: <reason>` and returns (`common::skip`).

use crate::common;
use crate::support;
use common::*;
use support::*;

use std::process::Command;

fn tool_missing(tool: &str) -> Option<String> {
    match Command::new(tool).arg("--version").output() {
        Ok(o) if o.status.success() => None,
        Ok(o) => Some(format!("{tool} --version failed: {}", String::from_utf8_lossy(&o.stderr).trim())),
        Err(e) => Some(format!("{tool} is not installed ({e}); Debian: apt-get install gdal-bin")),
    }
}

#[test]
fn ogr2ogr_exports_the_layers_to_geopackage() {
    if let Some(reason) = tool_missing("ogr2ogr").or_else(|| tool_missing("ogrinfo")) {
        return common::skip("gdal", &reason);
    }
    let db = example_db("gdal");
    publish_with_library(&db);
    let dir = temp_dir("gdal");
    let gpkg = dir.join("example.gpkg");
    let pg = format!("PG:dbname={} host=127.0.0.1 user=postgres", db.name);
    let layers = ["edges", "doors", "spaces", "walkable_voxels", "navigation_edges"];
    let mut args: Vec<String> = vec!["-f".into(), "GPKG".into(), gpkg.to_str().unwrap().into(), pg];
    args.extend(layers.iter().map(|l| format!("{EXAMPLE_SCHEMA}.{l}")));
    let out = Command::new("ogr2ogr").args(&args).output().expect("ogr2ogr runs");
    assert!(out.status.success(), "ogr2ogr: {}", String::from_utf8_lossy(&out.stderr));
    for layer in layers {
        let (_, count, wkb, _) = EXAMPLE_LAYERS.iter().find(|l| l.0 == layer).unwrap();
        // ogr2ogr keeps the qualified name as the GeoPackage layer name.
        let name = format!("{EXAMPLE_SCHEMA}.{layer}");
        let out = Command::new("ogrinfo").args(["-so", gpkg.to_str().unwrap(), &name]).output().expect("ogrinfo runs");
        let info = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "ogrinfo {name}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(info.contains(&format!("Feature Count: {count}\n")), "{layer}: expected {count} features:\n{info}");
        let geometry = match *wkb {
            "PointZ" => "3D Point",
            "LineStringZ" => "3D Line String",
            _ => "3D Multi Polygon",
        };
        assert!(info.contains(&format!("Geometry: {geometry}\n")), "{layer}: expected {geometry}:\n{info}");
        assert!(info.contains("ID[\"EPSG\",28992]]"), "{layer}: CRS EPSG:28992 expected:\n{info}");
        // The attributes came along.
        let attr = match layer {
            "doors" => "width_m: Real",
            "spaces" => "kind: String",
            "walkable_voxels" => "space_id: Integer",
            _ => "wheelchair: Integer(Boolean)",
        };
        assert!(info.contains(attr), "{layer}: attribute {attr} missing:\n{info}");
        assert!(info.contains("\nid: Integer"), "{layer}: key id missing:\n{info}");
    }
    // Values survive: the narrow door is 0.7 m wide in the GeoPackage too.
    let out = Command::new("ogrinfo")
        .args(["-q", gpkg.to_str().unwrap(), "-sql", &format!("SELECT id FROM \"{EXAMPLE_SCHEMA}.doors\" WHERE width_m < 0.8")])
        .output()
        .expect("ogrinfo runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("id (Integer) = 2"), "{text}");
    assert_eq!(text.matches("OGRFeature").count(), 1, "{text}");
}

/// `indoorload export --format gpkg`: every layer of the stored QGIS project, per
/// storey, read back with ogrinfo: the counts SQL gives with the project's filter,
/// the geometry types, the CRS, and one default style per layer in `layer_styles`
/// (with the door-width labels). Fails when GDAL is missing (a test that cannot run fails).
#[test]
fn export_gpkg_writes_every_layer_per_storey_with_styles() {
    if let Some(reason) = tool_missing("ogr2ogr").or_else(|| tool_missing("ogrinfo")) {
        panic!("GDAL is needed: {reason}");
    }
    let db = example_db("gpkg");
    publish_with_library(&db);
    let dir = temp_dir("gpkg");
    let gpkg = dir.join("example.gpkg");
    let out = run(&db.url, &["export", "--dataset", "example", "--format", "gpkg", "-o", gpkg.to_str().unwrap()]);
    assert!(out.status.success(), "export: {}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("20 layers (2 storeys)"), "{}", String::from_utf8_lossy(&out.stdout));
    let listing = Command::new("ogrinfo").args(["-q", gpkg.to_str().unwrap()]).output().expect("ogrinfo runs");
    let listing = String::from_utf8_lossy(&listing.stdout).into_owned();
    let mut total = 0;
    for storey in [0, 1] {
        for l in indoorload::project::LAYERS {
            let name = indoorload::project::gpkg::layer_name(l, storey);
            assert!(listing.lines().any(|x| x.ends_with(&format!(": {name}")) || x.contains(&format!(": {name} ("))), "{name} missing:\n{listing}");
            let want: usize = db
                .scalar(&format!("SELECT count(*) FROM {EXAMPLE_SCHEMA}.{} WHERE {}", l.view, indoorload::project::filter(l, storey)))
                .parse()
                .unwrap();
            let info = Command::new("ogrinfo").args(["-so", gpkg.to_str().unwrap(), &name]).output().expect("ogrinfo runs");
            let info = String::from_utf8_lossy(&info.stdout);
            assert!(info.contains(&format!("Feature Count: {want}\n")), "{name}: expected {want} features:\n{info}");
            let geometry = match l.wkb {
                "PointZ" => "3D Point",
                "LineStringZ" => "3D Line String",
                _ => "3D Multi Polygon",
            };
            assert!(info.contains(&format!("Geometry: {geometry}\n")), "{name}: expected {geometry}:\n{info}");
            assert!(info.contains("ID[\"EPSG\",28992]]"), "{name}: CRS EPSG:28992 expected:\n{info}");
            assert!(info.contains("storey: Integer"), "{name}: storey attribute missing:\n{info}");
            total += want;
        }
    }
    assert!(total > 250, "{total} features in all");
    // The upper storey's edges include the top of the stair and of the ramp (storey 0 -> 1).
    let q = Command::new("ogrinfo")
        .args(["-q", gpkg.to_str().unwrap(), "-sql", "SELECT id FROM storey1_navigation_edges WHERE storey_to > storey ORDER BY id"])
        .output()
        .expect("ogrinfo runs");
    let text = String::from_utf8_lossy(&q.stdout);
    assert!(text.contains("id (Integer) = 7") && text.contains("id (Integer) = 10"), "{text}");
    // One default style per layer, as QGIS looks them up in a GeoPackage.
    let q = Command::new("ogrinfo")
        .args(["-q", gpkg.to_str().unwrap(), "-sql", "SELECT count(*) AS n FROM layer_styles WHERE f_table_schema = '' AND useAsDefault AND f_geometry_column = 'geom'"])
        .output()
        .expect("ogrinfo runs");
    assert!(String::from_utf8_lossy(&q.stdout).contains("n (Integer) = 20"), "{}", String::from_utf8_lossy(&q.stdout));
    let q = Command::new("ogrinfo")
        .args(["-q", gpkg.to_str().unwrap(), "-sql", "SELECT styleQML FROM layer_styles WHERE f_table_name = 'storey0_doors'"])
        .output()
        .expect("ogrinfo runs");
    let qml = String::from_utf8_lossy(&q.stdout);
    assert!(qml.contains("renderer-v2") && qml.contains("labelsEnabled=\"1\"") && qml.contains(" cm"), "{qml}");
}
