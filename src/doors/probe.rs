//! Voxel probes shared by the fallback ([`super::fallback_crossings`]) and
//! the measure ([`super::measure()`]): the free run along a direction at one
//! voxel layer, the floor layer under a point, and the floor under the walk.

use crate::geom::{hdist, median};
use crate::grid::Grid;
use crate::model::Sample;
use crate::walkable::{Occupancy, SeedParams, top_in_column};

/// Walk, m, before and after a sample over which [`walk_floor_k`] looks for
/// the floor when none was seen under the sample: a doorway's floor is
/// often hidden (by its leaf, its jambs, a grazing view from a station),
/// and a metre of walk either side reaches the floor in front of it and
/// behind it (a door frame is at most a wall deep).
const WALK_FLOOR_REACH: f64 = 1.0;

/// Steps per voxel of [`free_run`]: its run ends within a third of a voxel
/// of the first occupied voxel, and a run slanted across the grid seldom
/// steps over a voxel's corner.
const FREE_RUN_STEPS_PER_VOXEL: f64 = 3.0;

/// Columns searched around the one under the point by [`floor_k`], in
/// voxels each way: the 3 × 3 columns, so a point over a voxel's edge
/// still finds the floor beside it.
const FLOOR_NEIGHBOURS: i32 = 1;

/// Lowest an opening's top (lintel or ceiling) is sought above the floor,
/// m: under any door's lintel, over the low things (a table, a handle, a
/// leaf's lower edge) a column in a doorway may hold.
pub(super) const TOP_FROM: f64 = 1.2;

/// Highest the ceiling over a point is sought above the floor, m: over a
/// hall's ceiling too.
const CEILING_TO: f64 = 6.0;

/// Columns around each ceiling probe point, in voxels each way: the 3 × 3
/// columns, whose median is robust to a lamp or a hole.
const CEILING_NEIGHBOURS: i32 = 1;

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

/// The ceiling's height over world xy `q` above floor layer `fk`: the
/// lowest occupied voxel from [`TOP_FROM`] up to [`CEILING_TO`], the median
/// over the columns within [`CEILING_NEIGHBOURS`] of `q`; `None` when none
/// of them has one.
pub(super) fn ceiling_at(grid: &Grid, occ: &Occupancy, q: [f64; 2], fk: i32) -> Option<f64> {
    let floor_z = grid.center((0, 0, fk))[2];
    let key = grid.key([q[0], q[1], 0.0]);
    let mut hs: Vec<f64> = (-CEILING_NEIGHBOURS..=CEILING_NEIGHBOURS)
        .flat_map(|di| (-CEILING_NEIGHBOURS..=CEILING_NEIGHBOURS).map(move |dj| (key.0 + di, key.1 + dj)))
        .filter_map(|(i, j)| (fk + grid.voxels(TOP_FROM)..=fk + grid.voxels(CEILING_TO)).find(|&k| occ.occupied((i, j, k))))
        .map(|k| grid.z_bottom(k) - floor_z)
        .collect();
    median(&mut hs)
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

/// The floor voxel height (k) under world xy `xy` for a scanner at height
/// `scanner_z`: [`floor_k`] from `seed.min` to `seed.max` below it, where the
/// walkable floor's seeds are looked for. Nearer the scanner than `seed.min`
/// is no floor it was carried over: a point floating in a doorway (a mixed
/// pixel between a frame and the room behind), a table.
pub(super) fn floor_under(grid: &Grid, occ: &Occupancy, xy: [f64; 2], scanner_z: f64, seed: &SeedParams) -> Option<i32> {
    let k_from = grid.key([xy[0], xy[1], scanner_z - seed.min]).2;
    let k_lo = grid.key([xy[0], xy[1], scanner_z - seed.max]).2;
    floor_k(grid, occ, xy, k_from, k_from - k_lo)
}

/// The floor voxel height under trajectory sample `i` ([`floor_k`] from
/// its scanner, `seed.max` m down at most); where no floor was seen under
/// it, the floor of the nearest sample along the walk (within
/// [`WALK_FLOOR_REACH`] before or after) that has one, moved by the
/// scanner's change of height between the two: the walker's floor does
/// not end in a doorway because the scan missed it there.
pub(super) fn walk_floor_k(grid: &Grid, occ: &Occupancy, samples: &[Sample], i: usize, seed: &SeedParams) -> Option<i32> {
    let under = |j: usize| {
        let s = samples[j].p;
        floor_k(grid, occ, [s[0], s[1]], grid.key(s).2 - 1, grid.voxels(seed.max)).map(|k| (k, grid.key(s).2))
    };
    if let Some((k, _)) = under(i) {
        return Some(k);
    }
    let ki = grid.key(samples[i].p).2;
    // Nearest first: step outwards along the walk on both sides at once.
    let (mut lo, mut hi) = (i, i);
    let (mut open_lo, mut open_hi) = (true, true);
    while open_lo || open_hi {
        if open_lo {
            if lo == 0 || hdist(samples[lo - 1].p, samples[i].p) > WALK_FLOOR_REACH {
                open_lo = false;
            } else {
                lo -= 1;
                if let Some((k, kj)) = under(lo) {
                    return Some(k + ki - kj);
                }
            }
        }
        if open_hi {
            if hi + 1 >= samples.len() || hdist(samples[hi + 1].p, samples[i].p) > WALK_FLOOR_REACH {
                open_hi = false;
            } else {
                hi += 1;
                if let Some((k, kj)) = under(hi) {
                    return Some(k + ki - kj);
                }
            }
        }
    }
    None
}
