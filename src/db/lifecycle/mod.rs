//! Lifecycle: the schema (migrations, then the functions and views of `sql/`)
//! and datasets created, replaced and dropped.

/// Datasets: loading under a name, publishing, replacing, dropping, orphans.
pub mod dataset;
/// The functions and views of `sql/`, installed after the migrations.
pub mod install;
mod migrations;
mod names;

/// The migrations and opening a database ([`migrations`]).
pub use migrations::{LOCK_NS, migrate, migrate_until, open};
/// The dataset name rule ([`names`]).
pub use names::{check_name, name_from_stem};
