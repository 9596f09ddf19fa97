//! The walkable floor as a graph: each walkable voxel joined to the
//! walkable voxels of its neighbouring columns within a step in height.

use std::collections::HashMap;

use super::growth::neighbours;
use super::{Surface, Walkable, WalkableParams};
use crate::grid::{Grid, VoxelKey};

/// Largest height difference, in voxels, between neighbouring floor voxels
/// of the graph: a floor is level (one voxel of noise), so a raised stage
/// beside it is another space; stairs and slopes take up to `max_step`.
const FLOOR_STEP: i32 = 1;

/// The walkable floor as a graph: voxels joined to their xy neighbours
/// (4- or 8-connected) that differ by at most one voxel in height on a floor
/// (a floor is level: a raised stage beside it is another space) and by up
/// to a step on stairs and slopes.
#[derive(Debug, Clone)]
pub struct FloorGraph<'a> {
    walk: &'a Walkable,
    by_col: HashMap<(i32, i32), Vec<i32>>,
    step: i32,
    connectivity: u8,
}

impl<'a> FloorGraph<'a> {
    /// Index the walkable voxels by column.
    pub fn new(grid: &Grid, walk: &'a Walkable, p: &WalkableParams) -> Self {
        let mut by_col: HashMap<(i32, i32), Vec<i32>> = HashMap::new();
        for k in walk.keys() {
            by_col.entry((k.0, k.1)).or_default().push(k.2);
        }
        for ks in by_col.values_mut() {
            ks.sort_unstable();
        }
        Self { walk, by_col, step: ((p.max_step / grid.size).round() as i32).max(1), connectivity: p.connectivity }
    }

    /// Heights of the walkable voxels in column (i, j), lowest first.
    pub fn column(&self, i: i32, j: i32) -> &[i32] {
        self.by_col.get(&(i, j)).map_or(&[], Vec::as_slice)
    }

    /// The highest walkable voxel in column (i, j) with height in `lo..=hi`.
    pub fn floor_in_column(&self, i: i32, j: i32, lo: i32, hi: i32) -> Option<VoxelKey> {
        self.column(i, j).iter().rev().find(|&&k| k >= lo && k <= hi).map(|&k| (i, j, k))
    }

    /// Walkable neighbours of walkable voxel `v`.
    pub fn neighbours(&self, v: VoxelKey) -> Vec<VoxelKey> {
        let lim = if self.walk[&v] == Surface::Floor { FLOOR_STEP } else { self.step };
        let mut r = Vec::new();
        for &(di, dj) in neighbours(self.connectivity) {
            for &k in self.column(v.0 + di, v.1 + dj) {
                if (k - v.2).abs() <= lim {
                    r.push((v.0 + di, v.1 + dj, k));
                }
            }
        }
        r
    }
}
