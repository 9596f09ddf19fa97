//! The fixed voxel grid of a dataset (thesis §2.2.1).
//!
//! Every voxelised layer of one dataset (cloud, trajectory, wall sheets) uses
//! the same grid: an origin (the floor of the cloud's minimum corner, rounded
//! down to whole voxels) and one cubic voxel size. Voxel `(i, j, k)` covers
//! `origin + [i, i+1) * size` along x, and likewise for y (j) and z (k).

use serde::{Deserialize, Serialize};

/// Integer voxel coordinates `(i, j, k)` on a [`Grid`].
pub type VoxelKey = (i32, i32, i32);

/// A fixed cubic voxel grid.
///
/// # Examples
/// ```
/// use indoorload_geom::Grid;
/// let g = Grid::new([10.0, 20.0, 0.0], 0.07);
/// let k = g.key([10.08, 20.0, 0.2]);
/// assert_eq!(k, (1, 0, 2));
/// let c = g.center(k);
/// assert!((c[0] - 10.105).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// World coordinates of the corner of voxel (0, 0, 0).
    pub origin: [f64; 3],
    /// Edge length of a voxel in metres (thesis: 0.07 m after Staats 2017).
    pub size: f64,
}

impl Grid {
    /// A grid with the given origin and voxel size.
    pub fn new(origin: [f64; 3], size: f64) -> Self {
        Self { origin, size }
    }

    /// A grid whose origin is `min` snapped down to a multiple of `size`, so
    /// that the same cloud always gets the same grid.
    pub fn snapped(min: [f64; 3], size: f64) -> Self {
        let o = min.map(|v| (v / size).floor() * size);
        Self { origin: o, size }
    }

    /// The voxel containing world point `p`.
    #[inline]
    pub fn key(&self, p: [f64; 3]) -> VoxelKey {
        (
            ((p[0] - self.origin[0]) / self.size).floor() as i32,
            ((p[1] - self.origin[1]) / self.size).floor() as i32,
            ((p[2] - self.origin[2]) / self.size).floor() as i32,
        )
    }

    /// The voxel containing a point given in local coordinates (relative to the origin).
    #[inline]
    pub fn key_local(&self, p: [f64; 3]) -> VoxelKey {
        (
            (p[0] / self.size).floor() as i32,
            (p[1] / self.size).floor() as i32,
            (p[2] / self.size).floor() as i32,
        )
    }

    /// World coordinates of the centre of voxel `k`.
    #[inline]
    pub fn center(&self, k: VoxelKey) -> [f64; 3] {
        [
            self.origin[0] + (k.0 as f64 + 0.5) * self.size,
            self.origin[1] + (k.1 as f64 + 0.5) * self.size,
            self.origin[2] + (k.2 as f64 + 0.5) * self.size,
        ]
    }

    /// World z of the bottom face of layer `k`.
    #[inline]
    pub fn z_bottom(&self, k: i32) -> f64 {
        self.origin[2] + k as f64 * self.size
    }

    /// World z of the top face of layer `k` (the walking surface of a floor voxel).
    #[inline]
    pub fn z_top(&self, k: i32) -> f64 {
        self.origin[2] + (k as f64 + 1.0) * self.size
    }

    /// A length in metres expressed in whole voxels, rounded up.
    #[inline]
    pub fn voxels(&self, metres: f64) -> i32 {
        (metres / self.size).ceil() as i32
    }

    /// World point -> local point (relative to the origin).
    #[inline]
    pub fn to_local(&self, p: [f64; 3]) -> [f64; 3] {
        [p[0] - self.origin[0], p[1] - self.origin[1], p[2] - self.origin[2]]
    }

    /// Local point -> world point.
    #[inline]
    pub fn to_world(&self, p: [f64; 3]) -> [f64; 3] {
        [p[0] + self.origin[0], p[1] + self.origin[1], p[2] + self.origin[2]]
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn snapped_origin_is_a_multiple_and_keys_are_nonnegative() {
        let g = Grid::snapped([85000.123, 446000.456, -1.3], 0.07);
        for v in g.origin.iter() {
            let r = (v / 0.07).round() * 0.07 - v;
            assert!(r.abs() < 1e-6, "{v}");
        }
        let k = g.key([85000.123, 446000.456, -1.3]);
        assert!(k.0 >= 0 && k.1 >= 0 && k.2 >= 0, "{k:?}");
    }

    #[test]
    fn center_lies_in_its_voxel() {
        let g = Grid::new([1.0, 2.0, 3.0], 0.07);
        for k in [(0, 0, 0), (-3, 7, 11), (100, -100, 5)] {
            assert_eq!(g.key(g.center(k)), k);
        }
    }
}
