//! V3: per-dataset QGIS layer views, `indoor.publish_layers` / `indoor.drop_layers` (sql/30_layers.sql).
pub fn migration() -> String {
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/sql/30_layers.sql")).to_string()
}
