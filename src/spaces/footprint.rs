//! Footprints that reach the walls: the floor under furniture and along the
//! walls added to each space (beyond the thesis, whose α-shape covers only
//! where the floor was seen, §4.3.3, §7.4).
//!
//! # Method
//! A space's walkable voxels stop short of its walls: furniture hides the
//! floor under it, and the floor next to a wall is often not "free above"
//! (skirting, radiators, the wall's own noise). Its footprint is grown from
//! those voxels, all spaces of one floor level at once (breadth first, so
//! each cell goes to the nearest space), over columns that are *inside* (some
//! point was seen between just under the floor and `inside_high` above it: the
//! floor, a table, a cabinet, the ceiling) and not a *wall* (at least `wall_fill` of the
//! voxels from `wall_low` to `wall_high` above the floor occupied: a wall or a
//! full-height cabinet, which stop the growth), for at most `fill_distance`.
//! Barrier columns (door frames, cut leaks) and other spaces' columns are
//! never taken, and stairs and ramps keep their own cells; the growth of a
//! level never enters the columns of a stair or ramp that reaches it (the
//! floor under a stair's upper flight belongs to the stairwell). Walls' interiors
//! and the outside have no points, so they stop the growth too.

use std::collections::{HashMap, HashSet, VecDeque};

use crate::grid::VoxelKey;

/// What one space brings to [`fill_footprints`].
#[derive(Debug, Clone)]
pub struct SpaceCells {
    /// Space id.
    pub id: i64,
    /// Its walkable voxels.
    pub cells: Vec<VoxelKey>,
    /// A stair or ramp: keeps its own cells, takes none.
    pub keep: bool,
}

/// Heights of the wall test, in voxels above the floor layer, and the limits of the growth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FillRule {
    /// Lowest layer of the wall test above the floor.
    pub wall_low: i32,
    /// Highest layer of the wall test (and of the inside test) above the floor.
    pub wall_high: i32,
    /// Share of the layers `wall_low..=wall_high` that makes a column a wall.
    pub wall_fill: f64,
    /// Highest layer above the floor of the inside test.
    pub inside_high: i32,
    /// Farthest a cell may be from the space's own voxels, in steps (voxels).
    pub max_steps: u32,
    /// Floors within this many layers are one level and compete for cells.
    pub level_gap: i32,
}

/// The grown footprint of every space that is not `keep`: space id → its
/// columns (its own and the added ones), each once.
pub fn fill_footprints(
    occupied: &HashSet<VoxelKey>,
    spaces: &[SpaceCells],
    barriers: &HashSet<VoxelKey>,
    rule: &FillRule,
) -> HashMap<i64, Vec<(i32, i32)>> {
    // Floor layer of each space: the median height of its voxels.
    let floor_k: HashMap<i64, i32> = spaces
        .iter()
        .filter(|s| !s.cells.is_empty())
        .map(|s| {
            let mut ks: Vec<i32> = s.cells.iter().map(|c| c.2).collect();
            ks.sort_unstable();
            (s.id, ks[ks.len() / 2])
        })
        .collect();
    // Levels: floors chained within level_gap layers.
    let mut by_k: Vec<(i32, i64)> = spaces.iter().filter(|s| !s.keep).filter_map(|s| floor_k.get(&s.id).map(|&k| (k, s.id))).collect();
    by_k.sort_unstable();
    let mut level: HashMap<i64, usize> = HashMap::new();
    let mut n = 0;
    for (w, &(k, id)) in by_k.iter().enumerate() {
        if w > 0 && k - by_k[w - 1].0 > rule.level_gap {
            n += 1;
        }
        level.insert(id, n);
    }
    let mut out: HashMap<i64, Vec<(i32, i32)>> = HashMap::new();
    for l in 0..=n {
        let members: Vec<&SpaceCells> = spaces.iter().filter(|s| level.get(&s.id) == Some(&l)).collect();
        let Some(&(klo, khi)) = members
            .iter()
            .map(|s| floor_k[&s.id])
            .fold(None, |acc: Option<(i32, i32)>, k| Some(acc.map_or((k, k), |(a, b)| (a.min(k), b.max(k)))))
            .as_ref()
        else {
            continue;
        };
        // Columns nobody of this level may take: stairs and ramps within the storey, barriers at this level.
        let band = (klo - rule.level_gap, khi + rule.wall_high);
        let mut taken: HashMap<(i32, i32), i64> = HashMap::new();
        for s in spaces.iter().filter(|s| s.keep) {
            for c in s.cells.iter().filter(|c| c.2 >= band.0 && c.2 <= band.1) {
                taken.insert((c.0, c.1), s.id);
            }
        }
        for b in barriers.iter().filter(|b| b.2 >= klo - rule.level_gap && b.2 <= khi + rule.level_gap) {
            taken.insert((b.0, b.1), -1);
        }
        // A stair or ramp that reaches this level blocks the growth under all of it: the floor
        // under its upper flight is the stairwell's, not the landing's (its own voxels there lie
        // above the band). A space's own walkable voxels there stay its own.
        let blocked: HashSet<(i32, i32)> = spaces
            .iter()
            .filter(|s| s.keep && reaches_level(s, klo - rule.level_gap, khi + rule.level_gap))
            .flat_map(|s| s.cells.iter().map(|c| (c.0, c.1)))
            .collect();
        // Breadth first from every space of the level at once.
        let mut queue: VecDeque<((i32, i32), i64, i32, u32)> = VecDeque::new();
        for s in &members {
            let kf = floor_k[&s.id];
            for c in &s.cells {
                if let std::collections::hash_map::Entry::Vacant(e) = taken.entry((c.0, c.1)) {
                    e.insert(s.id);
                    queue.push_back(((c.0, c.1), s.id, kf, 0));
                }
            }
        }
        while let Some(((i, j), id, kf, d)) = queue.pop_front() {
            if d >= rule.max_steps {
                continue;
            }
            for (di, dj) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let c = (i + di, j + dj);
                if taken.contains_key(&c) || blocked.contains(&c) || !fillable(occupied, c, kf, rule) {
                    continue;
                }
                taken.insert(c, id);
                queue.push_back((c, id, kf, d + 1));
            }
        }
        for s in &members {
            out.insert(s.id, Vec::new());
        }
        let mut cells: Vec<((i32, i32), i64)> = taken.into_iter().filter(|(_, id)| level.get(id) == Some(&l)).collect();
        cells.sort_unstable();
        for (c, id) in cells {
            out.get_mut(&id).expect("member").push(c);
        }
    }
    out
}

/// Whether some voxel of `s` lies between layers `lo` and `hi`.
fn reaches_level(s: &SpaceCells, lo: i32, hi: i32) -> bool {
    s.cells.iter().any(|c| c.2 >= lo && c.2 <= hi)
}

/// Inside (something seen from just under the floor up to `inside_high`) and
/// not a wall (less than `wall_fill` of `wall_low..=wall_high` occupied).
fn fillable(occupied: &HashSet<VoxelKey>, (i, j): (i32, i32), kf: i32, rule: &FillRule) -> bool {
    let inside = (kf - 2..=kf + rule.inside_high).any(|k| occupied.contains(&(i, j, k)));
    if !inside {
        return false;
    }
    let layers = (rule.wall_high - rule.wall_low + 1).max(1);
    let filled = (kf + rule.wall_low..=kf + rule.wall_high).filter(|&k| occupied.contains(&(i, j, k))).count();
    (filled as f64) < rule.wall_fill * layers as f64
}

#[cfg(test)]
mod test {
    use super::*;

    fn rule() -> FillRule {
        FillRule { wall_low: 7, wall_high: 26, wall_fill: 0.5, inside_high: 50, max_steps: 14, level_gap: 10 }
    }

    /// A 20 × 10 room (floor at k = 0, walls at i = -1, 20 and j = -1, 10 up to k = 40),
    /// a cabinet 0.8 high at i in 15..20, j in 0..3 (top at k = 11).
    fn room() -> HashSet<VoxelKey> {
        let mut s = HashSet::new();
        for i in -1..=20 {
            for j in -1..=10 {
                s.insert((i, j, 0));
                if i == -1 || i == 20 || j == -1 || j == 10 {
                    for k in 1..40 {
                        s.insert((i, j, k));
                    }
                }
                if (15..20).contains(&i) && (0..3).contains(&j) {
                    s.insert((i, j, 11));
                }
            }
        }
        s
    }

    #[test]
    fn the_floor_under_a_cabinet_and_along_the_walls_joins_the_room() {
        let occ = room();
        // Walkable: everything but the cabinet and a one-voxel band along the walls.
        let cells: Vec<VoxelKey> =
            (1..19).flat_map(|i| (1..9).map(move |j| (i, j, 0))).filter(|c| !((15..20).contains(&c.0) && c.1 < 3)).collect();
        let out = fill_footprints(&occ, &[SpaceCells { id: 1, cells, keep: false }], &HashSet::new(), &rule());
        let got: HashSet<(i32, i32)> = out[&1].iter().copied().collect();
        // The whole 20 × 10 interior, not the walls, not beyond them.
        assert_eq!(got.len(), 200);
        assert!(got.contains(&(17, 1)) && got.contains(&(0, 0)) && got.contains(&(19, 9)));
        assert!(!got.iter().any(|c| c.0 < 0 || c.0 > 19 || c.1 < 0 || c.1 > 9));
    }

    #[test]
    fn two_rooms_share_a_gap_and_barriers_and_stairs_are_not_taken() {
        // Two rooms i in 0..10 and 11..21, a wall at i = 10 with a floor-level gap at j in 4..6 (glass).
        let mut occ = HashSet::new();
        for i in 0..21 {
            for j in 0..10 {
                occ.insert((i, j, 0));
                if i == 10 && !(4..6).contains(&j) {
                    for k in 1..40 {
                        occ.insert((i, j, k));
                    }
                }
            }
        }
        let a: Vec<VoxelKey> = (0..8).flat_map(|i| (0..10).map(move |j| (i, j, 0))).collect();
        let b: Vec<VoxelKey> = (13..21).flat_map(|i| (0..10).map(move |j| (i, j, 0))).collect();
        // A barrier voxel in the gap, and a stair in the corner of room b.
        let barriers: HashSet<VoxelKey> = [(10, 4, 0)].into_iter().collect();
        let stair: Vec<VoxelKey> = vec![(12, 9, 3)];
        let out = fill_footprints(
            &occ,
            &[SpaceCells { id: 1, cells: a, keep: false }, SpaceCells { id: 2, cells: b, keep: false }, SpaceCells { id: 3, cells: stair, keep: true }],
            &barriers,
            &rule(),
        );
        let (ga, gb): (HashSet<_>, HashSet<_>) = (out[&1].iter().copied().collect(), out[&2].iter().copied().collect());
        assert!(ga.is_disjoint(&gb));
        assert!(ga.contains(&(9, 0)) && gb.contains(&(11, 0)));
        assert!(!ga.contains(&(10, 4)) && !gb.contains(&(10, 4)), "the barrier stays free");
        assert!(!gb.contains(&(12, 9)), "the stair keeps its cell");
        assert!(!out.contains_key(&3));
        // The wall itself belongs to nobody.
        assert!(!ga.contains(&(10, 0)) && !gb.contains(&(10, 0)));
    }

    #[test]
    fn the_floor_under_a_stairs_upper_flight_stays_the_stairwells() {
        // A landing i in 0..10, j in 0..8 (floor k = 0) and a dog-leg stair beyond it: the first flight
        // (j in 0..4) climbs from k = 1 at i = 10 to k = 19 at i = 19, the second (j in 4..8) from k = 21
        // at i = 19 back to k = 39 at i = 10. The floor (k = 0) runs on under the whole stairwell.
        let mut occ = HashSet::new();
        for i in 0..20 {
            for j in 0..8 {
                occ.insert((i, j, 0));
            }
        }
        let mut stair = Vec::new();
        for i in 10..20 {
            for j in 0..4 {
                stair.push((i, j, 1 + 2 * (i - 10)));
            }
            for j in 4..8 {
                stair.push((i, j, 21 + 2 * (19 - i)));
            }
        }
        occ.extend(stair.iter().copied());
        // Another storey's stair, far above the landing's columns (k 100..120), blocks nothing here.
        let high: Vec<VoxelKey> = (0..4).map(|i| (i, 4, 100 + 5 * i)).collect();
        occ.extend(high.iter().copied());
        let landing: Vec<VoxelKey> = (0..8).flat_map(|i| (0..8).map(move |j| (i, j, 0))).collect();
        let out = fill_footprints(
            &occ,
            &[
                SpaceCells { id: 1, cells: landing, keep: false },
                SpaceCells { id: 2, cells: stair, keep: true },
                SpaceCells { id: 3, cells: high, keep: true },
            ],
            &HashSet::new(),
            &rule(),
        );
        let got: HashSet<(i32, i32)> = out[&1].iter().copied().collect();
        assert!(got.contains(&(9, 4)) && got.contains(&(0, 4)), "the landing's own floor, and up to the stair's foot");
        assert!(!got.iter().any(|c| c.0 >= 10), "not under either flight: {:?}", got.iter().filter(|c| c.0 >= 10).collect::<Vec<_>>());
    }
}
