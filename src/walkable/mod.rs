//! Walkable voxels grown from the trajectory (thesis §2.2.2 after Staats
//! 2017; dynamic objects §5.2.1).
//!
//! # Method
//! 1. [`classify_trajectory`]: each trajectory sample is on a `floor`, a
//!    `stair` or a `slope`, from the angle of the walk over a short window
//!    (stairs are steep, ramps gentle, floors flat).
//! 2. [`dynamic_voxels`]: a voxel seen only during one short time window,
//!    while another pass of the scanner had a clear line of sight to it,
//!    held a moving object (a person) and is ignored ([`dynamic`]).
//! 3. [`grow`]: the top surface voxels under the trajectory are seeds; the
//!    walkable floor grows over neighbouring top voxels (4- or
//!    8-connectivity in xy, at most `max_step` up or down), each voxel taking
//!    the surface of the seed it was reached from. A top voxel is an occupied
//!    voxel with `clearance` metres free above it, so walls, furniture sides
//!    and risers stop the growth while floors under tables still count.
//!    A voxel reached from a slope seed stays slope only on the walked
//!    incline ([`ramps`]); off it the growth goes on as floor.
//! 4. [`FloorGraph`]: the walkable voxels joined to their neighbours, the
//!    graph the later stages (clusters, leaks) walk on.
//!
//! 4-connectivity is the default, not the thesis's 8: a thin wall that is
//! not aligned with the grid leaves diagonal gaps through which an
//! 8-connected growth leaks into the next room.


pub mod dynamic;
mod floor_graph;
mod growth;
mod occupancy;
mod leak_params;
mod params;
mod stair_end_params;
pub mod ramps;
mod seeds;
mod surface;

#[cfg(test)]
pub(crate) mod fixtures;

/// Moving objects: voxels held by a person passing by (§5.2.1).
pub use dynamic::dynamic_voxels;
/// The walkable floor as a graph of neighbouring voxels.
pub use floor_graph::FloorGraph;
/// The walkable floor grown from the seeds, voxel → surface.
pub use growth::{Walkable, grow};
/// Occupied voxels, top voxels, ceilings seen from below.
pub use occupancy::{Occupancy, seen_from_below, top_in_column};
/// Parameters of the walkable-space stage.
pub use params::{DynamicParams, LeakParams, LintelParams, SeedParams, StairEndParams, WalkableParams};
/// The floor under each trajectory sample.
pub use seeds::seeds;
/// What a walker stands on, and the surface of each trajectory sample.
pub use surface::{Surface, classify_trajectory};
