//! V13: `public.qgis_projects`, where QGIS keeps projects stored in PostgreSQL (sql/13_qgis_projects.sql).
pub fn migration() -> String {
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/sql/13_qgis_projects.sql")).to_string()
}
