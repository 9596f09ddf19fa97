//! The hand-made `example` dataset (tests/fixtures/example.sql) in a scratch database,
//! shared by the SQL API, QGIS and GDAL tests.
#![allow(dead_code)]

use crate::common::{ScratchDb, root, run};
use std::process::Command;

/// Id of the example dataset.
pub const EXAMPLE_ID: i32 = 7;
/// Its layer schema.
pub const EXAMPLE_SCHEMA: &str = "ds_example";

/// A scratch database migrated by the binary (as any command does) holding `example`.
pub fn example_db(tag: &str) -> ScratchDb {
    let db = ScratchDb::new(tag);
    let out = run(&db.url, &["datasets", "list"]);
    assert!(out.status.success(), "migrating: {}", String::from_utf8_lossy(&out.stderr));
    psql_file(&db, &root().join("tests/fixtures/example.sql"));
    db
}

/// Run a SQL file on `db`, stopping at the first error.
pub fn psql_file(db: &ScratchDb, path: &std::path::Path) {
    let out = Command::new("psql").args([&db.url, "-qX", "-v", "ON_ERROR_STOP=1", "-f"]).arg(path).output().expect("psql runs");
    assert!(out.status.success(), "psql -f {}: {}", path.display(), String::from_utf8_lossy(&out.stderr));
}

/// Run SQL on `db` expecting an error; return the error text.
pub fn psql_error(db: &ScratchDb, sql: &str) -> String {
    let out = Command::new("psql").args([&db.url, "-qAtX", "-v", "ON_ERROR_STOP=1", "-c", sql]).output().expect("psql runs");
    assert!(!out.status.success(), "should fail: {sql}");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Layers of the example with (feature count, QGIS WKB type, QGIS renderer of the default style).
pub const EXAMPLE_LAYERS: &[(&str, usize, &str, &str)] = &[
    ("spaces", 7, "MultiPolygonZ", "categorizedSymbol"),
    ("doors", 3, "PointZ", "singleSymbol"),
    ("stair_nodes", 4, "PointZ", "singleSymbol"),
    ("nodes", 24, "PointZ", "categorizedSymbol"),
    ("edges", 24, "LineStringZ", "RuleRenderer"),
    ("connectivity_nodes", 11, "PointZ", "categorizedSymbol"),
    ("connectivity_edges", 11, "LineStringZ", "RuleRenderer"),
    ("navigation_nodes", 13, "PointZ", "categorizedSymbol"),
    ("navigation_edges", 13, "LineStringZ", "RuleRenderer"),
    ("wall_voxels", 60, "PointZ", "singleSymbol"),
    ("walkable_voxels", 160, "PointZ", "categorizedSymbol"),
];

/// Publish the example's layers and styles through the library function.
pub fn publish_with_library(db: &ScratchDb) {
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
    rt.block_on(async {
        let client = indoorload::db::connect(&db.url).await.expect("connect");
        indoorload::db::layers::publish_layers(&client, EXAMPLE_ID).await.expect("publish_layers");
    });
}
