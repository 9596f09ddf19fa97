//! GDAL reads the published layers like tables: ogr2ogr copies views of the example
//! dataset into a GeoPackage and ogrinfo finds the right counts, geometry types and CRS.
//! Without ogr2ogr the test fails under `CI=true`; elsewhere it prints `SKIPPED gdal: <reason>` and returns (`common::skip`).

mod common;
mod support;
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
