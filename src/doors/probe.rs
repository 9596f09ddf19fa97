//! Voxel probes shared by the fallback ([`super::fallback_crossings`]) and
//! the measure ([`super::measure()`]): the free run along a direction at one
//! voxel layer, and the floor layer under a point.

use crate::grid::Grid;
use crate::walkable::{Occupancy, top_in_column};

/// Steps per voxel of [`free_run`]: its run ends within a third of a voxel
/// of the first occupied voxel, and a run slanted across the grid seldom
/// steps over a voxel's corner.
const FREE_RUN_STEPS_PER_VOXEL: f64 = 3.0;

/// Columns searched around the one under the point by [`floor_k`], in
/// voxels each way: the 3 × 3 columns, so a point over a voxel's edge
/// still finds the floor beside it.
const FLOOR_NEIGHBOURS: i32 = 1;

/// Distance from `o` along `d` (xy, at voxel height `k`) to the first occupied voxel, up to `max`.
pub(super) fn free_run(grid: &Grid, occ: &Occupancy, o: [f64; 2], d: [f64; 2], k: i32, max: f64) -> f64 {
    let step = grid.size / FREE_RUN_STEPS_PER_VOXEL;
    let mut s = 0.0;
    while s < max {
        let key = grid.key([o[0] + d[0] * s, o[1] + d[1] * s, grid.center((0, 0, k))[2]]);
        if occ.occupied((key.0, key.1, k)) {
            return s;
        }
        s += step;
    }
    max
}

/// The floor voxel height (k) under a world xy, searching `dk` voxels down from `k_from`.
pub(super) fn floor_k(grid: &Grid, occ: &Occupancy, xy: [f64; 2], k_from: i32, dk: i32) -> Option<i32> {
    let c = grid.key([xy[0], xy[1], 0.0]);
    let mut best: Option<i32> = None;
    for di in -FLOOR_NEIGHBOURS..=FLOOR_NEIGHBOURS {
        for dj in -FLOOR_NEIGHBOURS..=FLOOR_NEIGHBOURS {
            if let Some((_, _, k)) = top_in_column(occ, c.0 + di, c.1 + dj, k_from, k_from - dk) {
                best = Some(best.map_or(k, |b: i32| b.max(k)));
            }
        }
    }
    best
}
