//! Scenes shared by the unit tests of the walkable, clusters and leak stages.

use std::collections::HashSet;

use crate::grid::{Grid, VoxelKey};
use crate::model::Sample;

/// A 10 cm grid at the origin.
pub(crate) fn grid() -> Grid {
    Grid::new([0.0; 3], 0.1)
}

/// A floor slab at k = 0 over [0, nx) × [0, ny) with walls (columns up to k = 25) where `wall(i, j)`.
pub(crate) fn room(nx: i32, ny: i32, wall: impl Fn(i32, i32) -> bool) -> HashSet<VoxelKey> {
    let mut s = HashSet::new();
    for i in 0..nx {
        for j in 0..ny {
            s.insert((i, j, 0));
            if wall(i, j) {
                for k in 1..25 {
                    s.insert((i, j, k));
                }
            }
        }
    }
    s
}

/// `n` samples evenly along the straight line `from` → `to`, 10 ms apart.
pub(crate) fn walk_line(from: [f64; 3], to: [f64; 3], n: usize) -> Vec<Sample> {
    (0..n)
        .map(|i| {
            let f = i as f64 / (n - 1) as f64;
            Sample { t: i as f64 * 0.01, p: [0, 1, 2].map(|a| from[a] + f * (to[a] - from[a])) }
        })
        .collect()
}
