//! The tests that need no PostGIS, in one binary: the 2D geometry stages, the
//! IndoorGML writer on a hand-built model, the MAT on the synthetic test
//! building, and the skip rule of the test helpers. scripts/test.sh runs them
//! in the fast tier, with `cargo test --lib` and the doctests.

#[path = "../common/mod.rs"]
mod common;
#[path = "../gml_checks/mod.rs"]
mod gml_checks;

mod geometry;
mod indoorgml;
mod mat;
mod skips;
