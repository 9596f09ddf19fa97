//! Table I/O: readers and writers of the tables, one file per family of tables.

/// PostgreSQL binary COPY into a table.
pub mod copy;
/// Writers of the extraction's tables and clearing what a rerun replaces.
pub mod extraction;
/// The QGIS layer schema `ds_<name>` of a dataset.
pub mod layers;
/// The raw points (`indoor.point_patch`).
pub mod points;
/// Reading a dataset back (model, extraction input, earlier stages' rows).
pub mod read;
/// `indoor.storey`: read and written.
pub mod storeys;
/// Which tables hold a dataset's rows, and their partitions' names.
pub mod tables;
