//! V10: the raw cloud as pgpointcloud patches, `indoor.point_patch`; existing per-point datasets converted (sql/10_point_patches.sql).
pub fn migration() -> String {
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/sql/10_point_patches.sql")).to_string()
}
