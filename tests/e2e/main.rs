//! Every test against a real PostGIS, end to end through the built binary, in
//! one binary (one link instead of one per file). Scenes are simulated once
//! per run and shared (`common::simulated`). scripts/test.sh runs it after
//! the fast tier (tests/offline).

#[path = "../common/mod.rs"]
mod common;
#[path = "../gml_checks/mod.rs"]
mod gml_checks;
#[path = "../support/mod.rs"]
mod support;

mod broken_pipe;
mod dataset_local;
mod early_checks;
mod gdal;
mod indoorgml_scenes;
mod ingest;
mod interrupt;
mod leaks;
mod names;
mod pipeline;
mod plans;
mod points;
mod publish;
mod qgis;
mod server_faults;
mod sql_api;
mod sql_defaults;
mod stations;
mod tls;
mod upgrade;
