//! V5: analyst SQL API: `indoor.route`, `indoor.doors_narrower_than`, `indoor.reachable_without_stairs`, `indoor.floor_area_per_storey` (sql/32_api.sql).
pub fn migration() -> String {
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/sql/32_api.sql")).to_string()
}
