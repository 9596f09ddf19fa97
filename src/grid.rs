//! The fixed voxel grid of a dataset (thesis §2.2.1).
//!
//! Every voxelised layer of one dataset (cloud, trajectory, wall sheets) uses
//! the same grid: an origin (the floor of the cloud's minimum corner, rounded
//! down to whole voxels) and one cubic voxel size. Voxel `(i, j, k)` covers
//! `origin + [i, i+1) * size` along x, and likewise for y (j) and z (k).
//!
//! The grid lives in crate `indoorload-geom`, which the simulator shares.
//!
//! # Examples
//! ```
//! use indoorload::grid::Grid;
//! let g = Grid::new([10.0, 20.0, 0.0], 0.07);
//! assert_eq!(g.key([10.08, 20.0, 0.2]), (1, 0, 2));
//! ```

/// A fixed cubic voxel grid, and integer voxel coordinates `(i, j, k)` on it.
pub use indoorload_geom::{Grid, VoxelKey};
