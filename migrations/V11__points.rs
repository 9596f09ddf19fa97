//! V11: the view `indoor.point` over the patches, `indoor.point_format`, `indoor.points_near` (sql/33_points.sql).
pub fn migration() -> String {
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/sql/33_points.sql")).to_string()
}
