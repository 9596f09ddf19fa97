//! Stair and slope ends (§4.3.2, §4.4.2): where the walk changes between a
//! floor and a stair or slope, at the floor under that place.
//!
//! # Algorithm
//! 1. Each maximal run of trajectory samples on one stair or slope surface
//!    has two ends, its first and its last sample; the lower one is the
//!    bottom, the higher one the top.
//! 2. An end's height is the top voxel under it within
//!    [`SeedParams::max`](crate::walkable::SeedParams::max) (the floor); without one it is
//!    [`StairEndParams::floor_fallback`](crate::graph::StairEndParams::floor_fallback) under the scanner.
//! 3. Its *approach* is where the walk is [`StairEndParams::approach`](crate::graph::StairEndParams::approach)
//!    metres of horizontal walk beyond the end on the floor side (the graph
//!    enters the floor space there).
//! 4. Ends of several passes with the same role (bottom/top, stair/slope)
//!    closer than [`StairEndParams::merge`](crate::graph::StairEndParams::merge) are one end, at the mean
//!    of their positions.

use crate::walkable::{Occupancy, Surface, WalkableParams, top_in_column};
use crate::geom::{dist3d, hdist};
use crate::grid::Grid;
use crate::model::Sample;

/// Layers under the scanner's own voxel where the search for the floor
/// under an end starts: the scanner's voxel is air, any voxel below it may
/// hold the floor.
const BELOW_SCANNER: i32 = 1;

/// An end of a stair or slope flight.
#[derive(Debug, Clone, PartialEq)]
pub struct StairEnd {
    /// Floor-level position (world).
    pub at: [f64; 3],
    /// Where the walk continues on the floor beside it (world, floor level).
    pub approach: [f64; 3],
    /// Bottom or top.
    pub top: bool,
    /// Stair or slope.
    pub surface: Surface,
    /// Passages merged.
    pub n: usize,
}

/// The ends of every stair or slope run of the walk (the module's algorithm).
///
/// # Parameters
/// - `traj`, `surfaces`: the trajectory and the surface of each sample
///   ([`crate::walkable::classify_trajectory`]); the same length.
/// - `occ`: the occupied voxels, for the floor under each end.
///
/// # Returns
/// The merged ends, in order of their first pass.
pub fn stair_ends(grid: &Grid, occ: &Occupancy, traj: &[Sample], surfaces: &[Surface], p: &WalkableParams) -> Vec<StairEnd> {
    let mut raw = Vec::new();
    let mut i = 0;
    while i < traj.len() {
        if surfaces[i] == Surface::Floor {
            i += 1;
            continue;
        }
        let s = surfaces[i];
        let mut j = i;
        while j + 1 < traj.len() && surfaces[j + 1] == s {
            j += 1;
        }
        // Each end with the point `stair_ends.approach` of walk beyond it on the floor side.
        let (a, b) = ((traj[i].p, beyond(traj, i, false, p.stair_ends.approach)), (traj[j].p, beyond(traj, j, true, p.stair_ends.approach)));
        let (lo, hi) = if a.0[2] <= b.0[2] { (a, b) } else { (b, a) };
        for ((at, q), top) in [(lo, false), (hi, true)] {
            let k = grid.key(at);
            let fk = top_in_column(occ, k.0, k.1, k.2 - BELOW_SCANNER, k.2 - grid.voxels(p.seed.max));
            let z = fk.map(|v| grid.center(v)[2]).unwrap_or(at[2] - p.stair_ends.floor_fallback);
            raw.push(StairEnd { at: [at[0], at[1], z], approach: [q[0], q[1], z], top, surface: s, n: 1 });
        }
        i = j + 1;
    }
    merge(raw, p.stair_ends.merge)
}

/// Ends with the same role within `radius` of the first of their group become one (running mean).
fn merge(raw: Vec<StairEnd>, radius: f64) -> Vec<StairEnd> {
    let mut out: Vec<StairEnd> = Vec::new();
    for e in raw {
        match out.iter_mut().find(|o| o.top == e.top && o.surface == e.surface && dist3d(o.at, e.at) < radius) {
            Some(o) => {
                let n = o.n as f64;
                for a in 0..3 {
                    o.at[a] = (o.at[a] * n + e.at[a]) / (n + 1.0);
                    o.approach[a] = (o.approach[a] * n + e.approach[a]) / (n + 1.0);
                }
                o.n += 1;
            }
            None => out.push(e),
        }
    }
    out
}

/// The trajectory point `dist` metres of horizontal walk after (or before) sample `i`
/// (the last sample reached when the walk ends first).
pub fn beyond(traj: &[Sample], i: usize, forward: bool, dist: f64) -> [f64; 3] {
    let mut d = 0.0;
    let mut k = i;
    loop {
        let next = if forward { k + 1 } else { k.wrapping_sub(1) };
        if next >= traj.len() || d >= dist {
            return traj[k].p;
        }
        d += hdist(traj[next].p, traj[k].p);
        k = next;
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::graph::StairEndParams;
    use std::collections::HashSet;

    /// A walk along x at 0.1 m per sample: floor at z = 0 for x < 2, a stair
    /// rising 1 m per metre to z = 2 at x = 4, floor at z = 2 beyond; the
    /// scanner 1.4 m above the surface.
    fn scene() -> (Grid, Occupancy, Vec<Sample>, Vec<Surface>) {
        let grid = Grid::new([0.0; 3], 0.1);
        let surf = |x: f64| if x < 2.0 { 0.0 } else if x < 4.0 { x - 2.0 } else { 2.0 };
        let mut occ = HashSet::new();
        for i in 0..60 {
            let x = i as f64 * 0.1 + 0.05;
            let k = grid.key([x, 0.05, surf(x) + 0.05]);
            for j in -2..=2 {
                occ.insert((k.0, j, k.2));
            }
        }
        let p = WalkableParams::default();
        let occ = Occupancy::new(occ, &grid, &p);
        let traj: Vec<Sample> = (0..60)
            .map(|i| {
                let x = i as f64 * 0.1 + 0.05;
                Sample { t: i as f64, p: [x, 0.05, surf(x) + 1.4] }
            })
            .collect();
        let surfaces = traj.iter().map(|s| if s.p[0] >= 2.0 && s.p[0] < 4.0 { Surface::Stair } else { Surface::Floor }).collect();
        (grid, occ, traj, surfaces)
    }

    #[test]
    fn a_flight_has_a_bottom_and_a_top_on_the_floors() {
        let (grid, occ, traj, surfaces) = scene();
        let ends = stair_ends(&grid, &occ, &traj, &surfaces, &WalkableParams::default());
        assert_eq!(ends.len(), 2, "{ends:?}");
        let (b, t) = (&ends[0], &ends[1]);
        assert!(!b.top && t.top);
        assert_eq!(b.surface, Surface::Stair);
        // The bottom end is the first stair sample (x = 2.05); the floor under it is the
        // stair's first tread voxel, whose centre is 0.05 + 0.05 above z = 0.
        assert!((b.at[0] - 2.05).abs() < 1e-9, "{b:?}");
        assert!(b.at[2] < 0.2, "{b:?}");
        // Approach 0.5 m (five or six samples: the sum of 0.1 m steps) back along the walk, at the end's height.
        let back = b.at[0] - b.approach[0];
        assert!(back > 0.499 && back < 0.601, "{b:?}");
        assert_eq!(b.approach[2], b.at[2]);
        let on = t.approach[0] - t.at[0];
        assert!((t.at[0] - 3.95).abs() < 1e-9 && on > 0.499 && on < 0.601, "{t:?}");
        assert!(t.at[2] > 1.8 && t.at[2] < 2.1, "{t:?}");
    }

    #[test]
    fn passes_up_and_down_merge() {
        let (grid, occ, mut traj, mut surfaces) = scene();
        // Walk back down the same way.
        let back: Vec<Sample> = traj.iter().rev().map(|s| Sample { t: 200.0 - s.t, p: s.p }).collect();
        let back_s: Vec<Surface> = surfaces.iter().rev().copied().collect();
        traj.extend(back);
        surfaces.extend(back_s);
        let ends = stair_ends(&grid, &occ, &traj, &surfaces, &WalkableParams::default());
        assert_eq!(ends.len(), 2, "{ends:?}");
        assert!(ends.iter().all(|e| e.n == 2));
        // Merging off: every pass keeps its ends.
        let p = WalkableParams { stair_ends: StairEndParams { merge: 0.0, ..StairEndParams::default() }, ..WalkableParams::default() };
        assert_eq!(stair_ends(&grid, &occ, &traj, &surfaces, &p).len(), 4);
    }

    #[test]
    fn no_floor_under_an_end_falls_back_below_the_scanner() {
        let (grid, _, traj, surfaces) = scene();
        let empty = Occupancy::new(HashSet::new(), &grid, &WalkableParams::default());
        let ends = stair_ends(&grid, &empty, &traj, &surfaces, &WalkableParams::default());
        assert!((ends[0].at[2] - (traj[20].p[2] - 1.3)).abs() < 1e-9, "{:?}", ends[0]);
    }

    #[test]
    fn beyond_walks_horizontal_distance_and_stops_at_the_ends() {
        let traj: Vec<Sample> = (0..5).map(|i| Sample { t: 0.0, p: [i as f64, 0.0, i as f64 * 10.0] }).collect();
        assert_eq!(beyond(&traj, 1, true, 1.5)[0], 3.0);
        assert_eq!(beyond(&traj, 1, false, 1.5)[0], 0.0);
        assert_eq!(beyond(&traj, 4, true, 0.5)[0], 4.0);
        assert_eq!(beyond(&traj, 2, true, 0.0)[0], 2.0);
    }
}
