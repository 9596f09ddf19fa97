//! Synthetic scenes and walks with known doors, shared by the steps' unit tests.

use std::collections::HashSet;

use crate::grid::{Grid, VoxelKey};
use crate::model::Sample;

/// A wall at x ∈ [2.0, 2.2) from y = 0 to 6 (floor to 2.6 m) with a 0.9 m door at y ∈ [2.5, 3.4) up to 2.1 m; floor at z = 0.
pub(super) fn scene(g: &Grid, with_lintel: bool) -> HashSet<VoxelKey> {
    scene_with_door(g, with_lintel, (2.5, 3.4))
}

/// [`scene`] with its door at `door` (y from, to).
pub(super) fn scene_with_door(g: &Grid, with_lintel: bool, door: (f64, f64)) -> HashSet<VoxelKey> {
    let (d0, d1) = door;
    let mut s = HashSet::new();
    let n = |m: f64| (m / g.size).floor() as i32;
    for i in 0..n(4.0) {
        for j in 0..n(6.0) {
            s.insert((i, j, 0));
            s.insert((i, j, n(2.6)));
        }
    }
    for j in 0..n(6.0) {
        let y = (j as f64 + 0.5) * g.size;
        let in_door = (d0..d1).contains(&y);
        for k in 1..n(2.6) {
            let z = (k as f64 + 0.5) * g.size;
            if in_door && (z < 2.1 || !with_lintel) {
                continue;
            }
            // Only the faces of the wall are scanned; the reveals of the opening too.
            for i in [n(2.0), n(2.2) - 1] {
                s.insert((i, j, k));
            }
            let soffit = in_door && z >= 2.1 && z < 2.1 + g.size;
            if soffit || y < d0 + g.size || (y > d1 - g.size && y < d1 + g.size) {
                for i in n(2.0)..n(2.2) {
                    s.insert((i, j, k));
                }
            }
        }
    }
    s
}

/// A walk at y = 2.95 along +x from x = 0.2 through the door of [`scene`],
/// 9 mm and 0.01 s a sample, the scanner at 1.35 m.
pub(super) fn walk() -> Vec<Sample> {
    (0..400).map(|i| Sample { t: i as f64 * 0.01, p: [0.2 + i as f64 * 0.009, 2.95, 1.35] }).collect()
}

/// A corridor 8 m long with 1.25 m of free width (y 0.1..1.35) under a
/// 2.6 m ceiling, crossed at x = 4.0 by a 5 cm partition with a 0.85 m
/// door (y 0.3..1.15), up to 2.05 m or (no lintel) to the ceiling.
pub(super) fn partition_in_narrow_corridor(with_lintel: bool) -> HashSet<VoxelKey> {
    let mut s = HashSet::new();
    for i in 0..160 {
        for j in 0..30 {
            s.insert((i, j, 0));
            s.insert((i, j, 52));
            let y = (j as f64 + 0.5) * 0.05;
            let side_wall = !(0.1..1.35).contains(&y);
            let partition = i == 80 && !((0.3..1.15).contains(&y));
            for k in 1..52 {
                let z = (k as f64 + 0.5) * 0.05;
                let lintel = with_lintel && i == 80 && z >= 2.05;
                if side_wall || partition || lintel {
                    s.insert((i, j, k));
                }
            }
        }
    }
    s
}
