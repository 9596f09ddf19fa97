//! # indoorload
//!
//! A hand-held laser scan of a building (LAS/LAZ point cloud plus the
//! scanner's trajectory) in, an OGC IndoorGML navigation graph out, with every
//! intermediate layer in PostGIS. The method is Flikweert (2019), *Automatic
//! extraction of a navigation graph intended for IndoorGML from an indoor point
//! cloud*, MSc thesis, TU Delft; section numbers in the docs refer to it.
//!
//! The pipeline, one module per stage:
//!
//! | stage | module | thesis |
//! |---|---|---|
//! | read LAS/LAZ + trajectory, voxelise | [`ingest`], [`voxel`] | §2.2.1 |
//! | normals, shrinking-ball MAT, medial sheets, wall sheets | [`mat`] | §2.4.2, §4.1, §5.2.2 |
//! | walkable voxels, floor/stair/slope | [`walkable`] | §2.2.2, §5.2.1 |
//! | doorways above/around the trajectory | [`doors`] | §4.2.2, §5.2.3 |
//! | clusters of the walkable floor, doors as barriers | [`clusters`] | §4.3.1 |
//! | leaks: gaps and doorways no walk went through | [`leaks`] | |
//! | α-shapes, space nodes | [`spaces`] | §4.3.3 |
//! | stair and slope ends; the connectivity graph (SQL) | [`graph`] | §4.3.2, §4.4.2 |
//! | 2D medial axis, subspacing, navigation graph | [`subspace`] | §4.4 |
//! | storeys, and the storey of every space, door, node, edge | [`storeys`] | §4.3.2 |
//! | IndoorGML and GeoJSON | [`indoorgml`] | §2.1 |
//! | floor-plan SVG/PNG | [`plot`] | |
//! | QGIS project per dataset, stored in the database | [`project`] | |
//!
//! Running them:
//!
//! | what | module |
//! |---|---|
//! | the stage list: names, order, thesis sections, stats keys | [`stage`] |
//! | the registry that runs the stages (`process --from STAGE` starts at STAGE), and each stage's glue: what it reads, which compute it calls, what it stores for the later stages | [`pipeline`] |
//! | PostGIS: connecting, codecs, per-table readers and writers, datasets and migrations | [`db`] |
//! | every parameter, gathered from the stages' own structs | [`config`] |
#![deny(missing_docs)]

/// Walkable components with door voxels as barriers (§4.3.1).
pub mod clusters;
pub mod config;
pub mod db;
pub mod doors;
pub mod error;
pub mod geom;
/// The graph stage's computation: stair and slope ends (§4.3.2, §4.4.2).
pub mod graph;
pub mod grid;
pub mod indoorgml;
pub mod interrupt;
pub mod ingest;
pub mod keyhash;
/// Leaks between spaces: gaps no walk went through, unwalked doorways.
pub mod leaks;
pub mod mat;
pub mod model;
pub mod params;
pub mod pipeline;
pub mod plot;
pub mod progress;
pub mod project;
pub mod route;
pub mod stage;
pub mod stations;
pub mod spaces;
pub mod storeys;
pub mod subspace;
pub mod voxel;
pub mod walkable;
