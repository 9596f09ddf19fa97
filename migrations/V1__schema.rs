//! V1: schema `indoor` with every contract table (sql/01_schema.sql).
pub fn migration() -> String {
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/sql/01_schema.sql")).to_string()
}
