//! Which tables hold a dataset's rows, and how: partitioned per dataset or
//! plain (sql/01_schema.sql and the migrations).

/// The LIST-partitioned tables, one partition per dataset.
pub const PARTITIONED: &[&str] = &["point_patch", "trajectory", "voxel", "trajectory_voxel", "mat_point", "wall_voxel"];
/// The tables loaded by ingest (the rest are derived by processing).
pub const RAW: &[&str] = &["point_patch", "trajectory", "voxel", "trajectory_voxel"];
/// Derived partitioned tables, rebuilt by processing.
pub const DERIVED_PARTITIONED: &[&str] = &["mat_point", "wall_voxel"];
/// Plain tables holding rows of many datasets.
pub const PLAIN: &[&str] = &["mat_sheet", "door", "space", "node", "edge", "stair_end", "storey", "stage_voxel"];

/// The partition of `table` for dataset `id` (trusted: built from constants).
pub fn partition(table: &str, id: i32) -> String {
    debug_assert!(PARTITIONED.contains(&table));
    format!("indoor.{table}_p{id}")
}
