//! Voxels of moving objects (thesis §5.2.1): a person walking through a room
//! leaves voxels that a later pass of the scanner does not see again.
//!
//! # Method
//! The thesis compares two passes of a room: "it is checked whether all
//! voxels generated from the first round are also generated again in the
//! second round". Here a voxel is a *candidate* when all its points were
//! taken within `dynamic.span` seconds. It held a moving object when
//! another pass could have seen it again: from a position of the walk
//! (taken every `dynamic.step` metres) more than `dynamic.gap` seconds
//! before its first point or after its last, within `dynamic.range`
//! metres, the line to it is clear of static voxels (the occupied voxels
//! that are not candidates; [`clear_line`]).
//!
//! Before this, any pass within range counted: a pass behind a wall, on
//! another storey, or one that meets the voxel only across its own surface.
//! A floor or a wall seen once, briefly (the far end of a corridor seen
//! through a doorway, a wall at a grazing angle), was then taken for a
//! person and left out of the occupancy. The unwalked end of a corridor
//! lost its walkable floor that way. A ray to a floor or wall voxel at a
//! grazing angle runs through the surface's neighbouring voxels, which are
//! static, so such a pass does not count. A person's voxels have air and
//! other candidates around them, which do not block.
//!
//! Measured on the random buildings of `../shared/bench/simscan.py`
//! (seeds 3, 7, 8, 9, 10 and 13, whose clouds carry the simulator's colour
//! for people; `scripts/dynamic-check.py`):
//! - people's voxels taken as moving: 882 of 884 before, 882 after;
//! - static voxels taken as moving: 189,548 before, 99,662 after.
//!
//! Also requiring that the first static voxel *behind* the candidate was
//! seen before and after that pass (so the laser went through the place)
//! halved those again (46,607), but it left a gap between a ramp's polygon
//! and the floor at its top on `two_storey` (a connectivity edge then had no
//! line inside its cells), so it is not used; see docs/method.md, "Moving objects".

use std::collections::{HashMap, HashSet};
use std::hash::BuildHasherDefault;

use rayon::prelude::*;

use super::WalkableParams;
use crate::geom::{dist3d, sq_dist3d};
use crate::grid::{Grid, VoxelKey};
use crate::keyhash::KeyHasher;
use crate::model::Sample;
use crate::voxel::VoxelStat;

/// The walk's positions (time, local coordinates) per coarse xy cell.
type PassCells = HashMap<(i64, i64), Vec<(f64, [f64; 3])>>;

/// The static voxels (not candidates) a line of sight may not cross.
pub type Statics = HashSet<VoxelKey, BuildHasherDefault<KeyHasher>>;

/// Smallest coarse xy cell the walk's positions are binned in, m: the cell
/// is `dynamic.range`, but never finer than half a metre (a tiny range
/// would otherwise make a cell per position).
const MIN_PASS_CELL: f64 = 0.5;

/// Voxels that held a moving object (module docs): seen for at most
/// `dynamic.span` seconds, while from another pass, more than `dynamic.gap`
/// seconds away and within `dynamic.range`, the scanner had a clear line of
/// sight to them ([`clear_line`]). Voxels without times are never dynamic;
/// none is when the test is off (`dynamic.enabled`).
pub fn dynamic_voxels(grid: &Grid, voxels: &[(VoxelKey, VoxelStat)], samples: &[Sample], p: &WalkableParams) -> HashSet<VoxelKey> {
    if !p.dynamic.enabled {
        return HashSet::new();
    }
    let candidate = |st: &VoxelStat| st.t_first.is_finite() && st.t_last.is_finite() && st.t_last - st.t_first <= p.dynamic.span;
    let statics: Statics = voxels.iter().filter(|(_, st)| !candidate(st)).map(|(k, _)| *k).collect();
    // The walk's positions (local coordinates) every dynamic.step metres, per coarse xy cell.
    let cell = p.dynamic.range.max(MIN_PASS_CELL);
    let cell_of = |l: [f64; 3]| ((l[0] / cell).floor() as i64, (l[1] / cell).floor() as i64);
    let mut cells: PassCells = HashMap::new();
    for s in walk_positions(samples, p.dynamic.step) {
        let l = grid.to_local(s.p);
        cells.entry(cell_of(l)).or_default().push((s.t, l));
    }
    let range2 = p.dynamic.range * p.dynamic.range;
    let seen_again = |k: &VoxelKey, st: &VoxelStat| {
        let c = grid.to_local(grid.center(*k));
        let (ci, cj) = cell_of(c);
        (-1..=1).flat_map(|di| (-1..=1).map(move |dj| (ci + di, cj + dj))).any(|q| {
            cells.get(&q).is_some_and(|ps| {
                ps.iter().any(|&(t, l)| {
                    (t < st.t_first - p.dynamic.gap || t > st.t_last + p.dynamic.gap)
                        && sq_dist3d(l, c) <= range2
                        && clear_line(grid, &statics, l, *k)
                })
            })
        })
    };
    voxels.par_iter().filter(|(k, st)| candidate(st) && seen_again(k, st)).map(|(k, _)| *k).collect()
}

/// Whether the segment from `from` (local coordinates, m) to the centre of
/// voxel `to` crosses no static voxel on the way (the voxel `from` lies in
/// and `to` itself do not count). The voxels are visited from `to`
/// outwards: what hides a voxel is most often its own surface around it,
/// found in the first steps.
pub fn clear_line(grid: &Grid, statics: &Statics, from: [f64; 3], to: VoxelKey) -> bool {
    let e = from.map(|v| v / grid.size);
    let end = (e[0].floor() as i32, e[1].floor() as i32, e[2].floor() as i32);
    let steps = (end.0 - to.0).abs() + (end.1 - to.1).abs() + (end.2 - to.2).abs();
    let toward = [e[0] - (to.0 as f64 + 0.5), e[1] - (to.1 as f64 + 0.5), e[2] - (to.2 as f64 + 0.5)];
    ray(to, toward).take(steps as usize).take_while(|&q| q != end).all(|q| !statics.contains(&q))
}

/// The voxels a ray from the centre of `start` along `d` (voxel units)
/// enters, in order, `start` itself left out (a 3D digital differential
/// analyser: one face-neighbour step at a time).
pub fn ray(start: VoxelKey, d: [f64; 3]) -> impl Iterator<Item = VoxelKey> {
    let mut c = [start.0, start.1, start.2];
    let mut step = [0i32; 3];
    let mut t_max = [f64::INFINITY; 3];
    let mut t_delta = [f64::INFINITY; 3];
    for a in 0..3 {
        if d[a] != 0.0 {
            step[a] = if d[a] > 0.0 { 1 } else { -1 };
            t_delta[a] = 1.0 / d[a].abs();
            t_max[a] = 0.5 * t_delta[a];
        }
    }
    let moving = d.iter().any(|&v| v != 0.0);
    std::iter::from_fn(move || {
        if !moving {
            return None;
        }
        let a = if t_max[0] <= t_max[1] && t_max[0] <= t_max[2] {
            0
        } else if t_max[1] <= t_max[2] {
            1
        } else {
            2
        };
        c[a] += step[a];
        t_max[a] += t_delta[a];
        Some((c[0], c[1], c[2]))
    })
}

/// The samples of the walk at least `step` metres apart (the first one
/// always): nearby positions see the same things, and a walker standing
/// still adds nothing.
fn walk_positions(samples: &[Sample], step: f64) -> Vec<Sample> {
    let mut out: Vec<Sample> = Vec::new();
    for s in samples {
        if out.last().is_none_or(|l| dist3d(l.p, s.p) >= step) {
            out.push(*s);
        }
    }
    out
}

#[cfg(test)]
mod test {
    use super::*;

    fn grid() -> Grid {
        Grid::new([0.0; 3], 0.1)
    }

    fn st(a: f64, b: f64) -> VoxelStat {
        VoxelStat { n_points: 5, t_first: a, t_last: b }
    }

    fn statics(keys: impl IntoIterator<Item = VoxelKey>) -> Statics {
        keys.into_iter().collect()
    }

    /// A walk along x at 1.3 m from t = 0 to t = 100 s, 10 samples a second.
    fn walk(x0: f64, x1: f64, y: f64) -> Vec<Sample> {
        (0..1000).map(|i| Sample { t: i as f64 * 0.1, p: [x0 + (x1 - x0) * i as f64 / 1000.0, y, 1.3] }).collect()
    }

    /// A wall across y = `j` voxels, seen from t = 0 to t = 100.
    fn wall_at(j: i32) -> Vec<(VoxelKey, VoxelStat)> {
        (-40..80).flat_map(|i| (0..30).map(move |k| ((i, j, k), st(0.0, 100.0)))).collect()
    }

    #[test]
    fn a_ray_steps_through_face_neighbours_toward_its_end() {
        // From (0.5, 0.5) along (3, 1): x = 1 at t = 1/6, the corner (2, 1) at t = 1/2 (x first), x = 3 at t = 5/6.
        let r: Vec<VoxelKey> = ray((0, 0, 0), [3.0, 1.0, 0.0]).take(4).collect();
        assert_eq!(r, vec![(1, 0, 0), (2, 0, 0), (2, 1, 0), (3, 1, 0)]);
        assert_eq!(ray((0, 0, 0), [0.0; 3]).count(), 0);
        let back: Vec<VoxelKey> = ray((5, 5, 5), [0.0, 0.0, -2.0]).take(2).collect();
        assert_eq!(back, vec![(5, 5, 4), (5, 5, 3)]);
    }

    #[test]
    fn the_line_is_clear_through_air_and_blocked_by_a_static_voxel() {
        let g = grid();
        let empty = Statics::default();
        assert!(clear_line(&g, &empty, [0.05, 0.05, 0.05], (20, 7, 3)));
        assert!(clear_line(&g, &empty, [2.05, 0.75, 0.35], (0, 0, 0)), "backwards along every axis");
        // A wall across x = 1.0 m.
        let wall = statics((-5..20).flat_map(|j| (-5..20).map(move |k| (10, j, k))));
        assert!(!clear_line(&g, &wall, [0.05, 0.05, 0.05], (20, 7, 3)));
        assert!(clear_line(&g, &wall, [0.05, 0.05, 0.05], (9, 7, 3)), "up to the wall");
        assert!(clear_line(&g, &wall, [0.05, 0.05, 0.05], (10, 7, 3)), "the wall voxel itself is seen");
        // The voxel the line starts in does not block.
        assert!(clear_line(&g, &wall, [1.05, 0.05, 0.05], (12, 0, 0)));
    }

    #[test]
    fn a_floor_seen_at_a_grazing_angle_is_hidden_by_its_own_neighbours() {
        let g = grid();
        // A floor layer at k = 0; the scanner 1.3 m up and 4 m away.
        let floor = statics((-10..60).flat_map(|i| (-10..10).map(move |j| (i, j, 0))).filter(|c| *c != (40, 0, 0)));
        assert!(!clear_line(&g, &floor, [0.05, 0.05, 1.3], (40, 0, 0)));
        // Straight below the scanner it is seen.
        assert!(clear_line(&g, &floor, [4.05, 0.05, 1.3], (40, 0, 0)));
    }

    /// A person at (1.05, 2.05, 1.05) seen at t = 50..51, in front of a wall at y = 3 m seen all along.
    fn person_before_wall() -> Vec<(VoxelKey, VoxelStat)> {
        let mut voxels = vec![((10, 20, 10), st(50.0, 51.0))];
        voxels.extend(wall_at(30));
        voxels
    }

    #[test]
    fn a_person_seen_once_among_other_passes_is_dynamic() {
        let g = grid();
        let p = WalkableParams::default();
        let voxels = person_before_wall();
        let d = dynamic_voxels(&g, &voxels, &walk(-2.0, 4.0, 0.05), &p);
        assert!(d.contains(&(10, 20, 10)));
        assert_eq!(d.len(), 1, "the wall is not dynamic");
        // Seen on the only pass: not dynamic.
        let short: Vec<Sample> = (0..20).map(|i| Sample { t: 50.0 + i as f64 * 0.1, p: [1.0, 0.05, 1.3] }).collect();
        assert!(dynamic_voxels(&g, &voxels, &short, &p).is_empty());
    }

    #[test]
    fn with_the_test_off_nothing_is_dynamic() {
        let g = grid();
        let mut p = WalkableParams::default();
        p.dynamic.enabled = false;
        assert!(dynamic_voxels(&g, &person_before_wall(), &walk(-2.0, 4.0, 0.05), &p).is_empty());
    }

    #[test]
    fn a_pass_behind_a_wall_or_beyond_range_does_not_see_the_voxel_again() {
        let g = grid();
        let p = WalkableParams::default();
        // The person and the wall behind it, and a wall at y = 1.0 m between it and the walk.
        let open = person_before_wall();
        let mut voxels = open.clone();
        voxels.extend(wall_at(10));
        assert!(!dynamic_voxels(&g, &voxels, &walk(-2.0, 4.0, 0.05), &p).contains(&(10, 20, 10)));
        // Without the wall between but 8 m away (beyond dynamic.range): not dynamic either.
        assert!(!dynamic_voxels(&g, &open, &walk(-2.0, 4.0, -6.0), &p).contains(&(10, 20, 10)));
        assert!(dynamic_voxels(&g, &open, &walk(-2.0, 4.0, 0.05), &p).contains(&(10, 20, 10)));
    }

    #[test]
    fn positions_are_taken_a_step_apart() {
        let s: Vec<Sample> = (0..100).map(|i| Sample { t: i as f64, p: [i as f64 * 0.1, 0.0, 0.0] }).collect();
        let w = walk_positions(&s, 0.25);
        assert_eq!(w.first().map(|s| s.t), Some(0.0));
        assert!(w.windows(2).all(|p| dist3d(p[0].p, p[1].p) >= 0.25 - 1e-9));
        assert!(w.len() >= 30 && w.len() <= 34, "{} positions over 9.9 m", w.len());
    }
}
