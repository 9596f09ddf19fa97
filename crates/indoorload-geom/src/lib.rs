//! # indoorload-geom
//!
//! The small geometry that both `indoorload` and its scan simulator
//! (`indoorload-sim`) need: the fixed voxel grid of a dataset (thesis
//! §2.2.1), plane primitives on `[f64; 2]` points, and the SplitMix64 random
//! source. `indoorload` re-exports everything here from `indoorload::geom`
//! and `indoorload::grid`, so its own paths stay as they are.
//!
//! # Examples
//! ```
//! use indoorload_geom::{Grid, SplitMix64, orient, point_in_ring};
//! assert_eq!(Grid::new([0.0; 3], 0.5).key([1.2, 0.1, -0.2]), (2, 0, -1));
//! assert_eq!(orient([0.0, 0.0], [2.0, 0.0], [1.0, 3.0]), 6.0);
//! assert!(point_in_ring([0.5, 0.5], &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]));
//! assert!((0.0..1.0).contains(&SplitMix64::from_state(7).uniform()));
//! ```
#![deny(missing_docs)]

mod grid;
mod plane;
mod rng;

/// The fixed cubic voxel grid of a dataset and its integer voxel keys.
pub use grid::{Grid, VoxelKey};
/// Plane primitives: distances, orientation, segment and ring tests.
pub use plane::{nearest_on_segment, orient, point_in_ring, signed_area2, sq_dist2d, sq_dist_point_segment};
/// The SplitMix64 random source and its finaliser.
pub use rng::{SplitMix64, mix};
