//! V4: QGIS `public.layer_styles` and `indoor.publish_styles` default styles (sql/31_styles.sql).
pub fn migration() -> String {
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/sql/31_styles.sql")).to_string()
}
