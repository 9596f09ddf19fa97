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

/// A corridor along x (0..4 m) with 1.1 m of free width (y 1.0..2.1) under
/// a `corridor_ceiling` m ceiling, ending at x = 4.0 in a room (x 4..8, y
/// 0..4) 3.1 m high; from the corridor's ceiling up, the room's wall over
/// the opening is the face of the step. `narrow`: the corridor's side walls
/// (else a hall 4 m wide under the lower ceiling). `beam`: a beam across the
/// corridor at x 2.0..2.2 down to 2.2 m. `recess`: the corridor's side
/// walls end this far before the step, with no wall in the step's line
/// beside the opening (the real apartment's living room). Floor at z = 0, 5 cm voxels.
pub(super) fn corridor_into_taller_room(corridor_ceiling: f64, narrow: bool, beam: bool, recess: f64) -> HashSet<VoxelKey> {
    let n = |m: f64| (m / 0.05).floor() as i32;
    let mut s = HashSet::new();
    for i in 0..n(8.0) {
        let x = (i as f64 + 0.5) * 0.05;
        for j in 0..n(4.0) {
            let y = (j as f64 + 0.5) * 0.05;
            s.insert((i, j, 0));
            let in_corridor = x < 4.0;
            s.insert((i, j, n(if in_corridor { corridor_ceiling } else { 3.1 })));
            // The room's far walls.
            if i == n(8.0) - 1 || j == 0 || j == n(4.0) - 1 {
                for k in 1..n(3.1) {
                    s.insert((i, j, k));
                }
            }
            // The corridor's side walls' faces.
            let side = narrow && x < 4.0 - recess && (j == n(1.0) - 1 || j == n(2.1));
            if side {
                for k in 1..n(corridor_ceiling) {
                    s.insert((i, j, k));
                }
            }
            // The room's wall in the opening's line beside it, and the step's face over it.
            if i == n(4.0) {
                let beside = narrow && recess == 0.0 && !(1.0..2.1).contains(&y);
                let from = if beside { 1 } else { n(corridor_ceiling) };
                for k in from..n(3.1) {
                    s.insert((i, j, k));
                }
            }
            if beam && in_corridor && (2.0..2.2).contains(&x) {
                for k in n(2.2)..n(corridor_ceiling) {
                    s.insert((i, j, k));
                }
            }
        }
    }
    s
}

/// A walk along y = 1.55 from x = 0.5 to 7.0, the scanner at 1.35 m, 1 cm and 0.01 s a sample.
pub(super) fn walk_into_room() -> Vec<Sample> {
    (0..650).map(|i| Sample { t: i as f64 * 0.01, p: [0.5 + i as f64 * 0.01, 1.55, 1.35] }).collect()
}
