//! V2: the extraction steps that are joins (sql/02_extraction.sql): door
//! candidates, door-voxel marking, cluster merging, door spaces, connectivity.
pub fn migration() -> String {
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/sql/02_extraction.sql")).to_string()
}
