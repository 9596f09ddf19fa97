//! V12: `indoor.storey` and the storey references of spaces, doors, stair ends, nodes and edges (sql/12_storeys.sql).
pub fn migration() -> String {
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/sql/12_storeys.sql")).to_string()
}
