//! The occupied voxels a walker could stand on (thesis §2.2.2): a *top*
//! voxel has `clearance` free above it and a mostly free headroom, and is
//! not a ceiling seen only from below.

use std::collections::HashSet;

use super::WalkableParams;
use crate::grid::{Grid, VoxelKey};
use crate::model::Sample;
use crate::voxel::VoxelStat;

/// Voxels seen only from below: the scanner was lower than the voxel both
/// when it first and when it last saw it. Such a voxel is a ceiling (or the
/// underside of a table or stair), never a walking surface: without this a
/// floor grows onto the ceiling of the storey below at a stairwell's edge.
/// Voxels without times are never excluded.
pub fn seen_from_below(grid: &Grid, voxels: &[(VoxelKey, VoxelStat)], samples: &[Sample]) -> HashSet<VoxelKey> {
    let z_at = |t: f64| -> Option<f64> {
        if samples.is_empty() || !t.is_finite() {
            return None;
        }
        let i = samples.partition_point(|s| s.t < t).min(samples.len() - 1);
        Some(samples[i].p[2])
    };
    voxels
        .iter()
        .filter(|(k, st)| {
            let z = grid.center(*k)[2];
            matches!((z_at(st.t_first), z_at(st.t_last)), (Some(a), Some(b)) if a < z && b < z)
        })
        .map(|(k, _)| *k)
        .collect()
}

/// Occupied voxels that a walker could stand on.
#[derive(Debug, Clone)]
pub struct Occupancy {
    occupied: HashSet<VoxelKey>,
    below: HashSet<VoxelKey>,
    clear: i32,
    headroom: i32,
    max_filled: i32,
}

impl Occupancy {
    /// From the occupied voxels (dynamic ones removed) and the clearance.
    pub fn new(occupied: HashSet<VoxelKey>, grid: &Grid, p: &WalkableParams) -> Self {
        let headroom = grid.voxels(p.headroom).max(1);
        Self { occupied, below: HashSet::new(), clear: grid.voxels(p.clearance).max(1), headroom, max_filled: (p.max_fill * headroom as f64).floor() as i32 }
    }

    /// Voxels that cannot be walking surfaces however free above ([`seen_from_below`]).
    pub fn with_not_floor(mut self, below: HashSet<VoxelKey>) -> Self {
        self.below = below;
        self
    }

    /// Is the voxel occupied?
    pub fn occupied(&self, k: VoxelKey) -> bool {
        self.occupied.contains(&k)
    }

    /// An occupied voxel with `clearance` free above it and a mostly free
    /// headroom (at most `max_fill` of it occupied).
    pub fn is_top(&self, k: VoxelKey) -> bool {
        self.occupied(k)
            && !self.below.contains(&k)
            && (1..=self.clear).all(|d| !self.occupied((k.0, k.1, k.2 + d)))
            && (self.clear + 1..=self.headroom).filter(|d| self.occupied((k.0, k.1, k.2 + d))).count() as i32 <= self.max_filled
    }

    /// The voxels.
    pub fn set(&self) -> &HashSet<VoxelKey> {
        &self.occupied
    }
}

/// The highest top voxel in column (i, j) between heights `k_hi` (incl.) and `k_lo` (incl.).
pub fn top_in_column(occ: &Occupancy, i: i32, j: i32, k_hi: i32, k_lo: i32) -> Option<VoxelKey> {
    (k_lo..=k_hi).rev().map(|k| (i, j, k)).find(|&v| occ.is_top(v))
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::walkable::fixtures::grid;

    #[test]
    fn a_ceiling_seen_from_below_is_not_a_floor() {
        let g = grid();
        let st = |t: f64| VoxelStat { n_points: 5, t_first: t, t_last: t + 1.0 };
        // The scanner walks at z = 1.3 for t < 10 and at z = 4.3 after.
        let traj: Vec<Sample> = (0..200).map(|i| Sample { t: i as f64 * 0.1, p: [1.0, 1.0, if i < 100 { 1.3 } else { 4.3 }] }).collect();
        let voxels = vec![((0, 0, 27), st(2.0)), ((0, 0, 0), st(2.0)), ((0, 0, 30), st(15.0))];
        let b = seen_from_below(&g, &voxels, &traj);
        assert!(b.contains(&(0, 0, 27)));
        assert!(!b.contains(&(0, 0, 0)));
        assert!(!b.contains(&(0, 0, 30)));
    }
}
