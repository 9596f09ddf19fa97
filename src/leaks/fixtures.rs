//! Scenes shared by the unit tests of the leak stage.

use std::collections::{HashMap, HashSet};

use crate::model::DoorLine;
use crate::grid::VoxelKey;
use crate::model::Sample;
use crate::walkable::{Surface, Walkable};

/// Two 3 m rooms side by side (i < 30 and i > 30), a wall at i = 30 with
/// a walked door at j in 10..19 and an unwalked 1 m gap (glass) at j in 30..40,
/// floor continuous under both; the door's voxels are barriers.
pub(super) fn two_rooms() -> (Walkable, HashSet<VoxelKey>) {
    let mut walk = Walkable::new();
    for i in 0..61 {
        for j in 0..50 {
            if i == 30 && !(10..19).contains(&j) && !(30..40).contains(&j) {
                continue;
            }
            walk.insert((i, j, 0), Surface::Floor);
        }
    }
    let doors: HashSet<VoxelKey> = (28..33).flat_map(|i| (9..20).map(move |j| (i, j, 0))).collect();
    (walk, doors)
}

/// The door of `two_rooms` as a line: x = 3.05, y from 0.95 to 1.95.
pub(super) fn door_line() -> DoorLine {
    DoorLine::across([3.05, 1.45], [1.0, 0.0], 1.0)
}

/// A walk along `pts` (x, y) at 1.3 m, a sample every 2 cm.
pub(super) fn walk_along(pts: &[[f64; 2]]) -> Vec<Sample> {
    let mut out = Vec::new();
    for w in pts.windows(2) {
        let n = ((w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) / 0.02).ceil() as usize;
        for s in 0..n {
            let f = s as f64 / n as f64;
            let t = out.len() as f64 * 0.02;
            out.push(Sample { t, p: [w[0][0] + f * (w[1][0] - w[0][0]), w[0][1] + f * (w[1][1] - w[0][1]), 1.3] });
        }
    }
    out
}

/// Every walkable voxel but the doors' in cluster 1.
pub(super) fn labels_without(walk: &Walkable, doors: &HashSet<VoxelKey>) -> HashMap<VoxelKey, i32> {
    walk.keys().filter(|k| !doors.contains(k)).map(|k| (*k, 1)).collect()
}
