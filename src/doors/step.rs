//! Step 3, second part: passages under a ceiling step (beyond the thesis).
//! A doorway's head may be the edge of the lower ceiling of the space it
//! leads from (a corridor's ceiling ending where a taller room begins, the
//! opening's head its face). That face is seen from one side only, so it
//! has no medial sheet of a wall (the sheet of its block is the bisector of
//! its corner, §4.2.1), and the walk need not be narrowest there: the
//! narrow-stretch fallback ([`super::fallback_crossings`]) measures the
//! passage somewhere else. Here the passage is where the ceiling over the
//! walk rises by `fallback.step_rise` within a short stretch and stays
//! risen: [`super::measure()`] then asks that the opening lies in a wall,
//! as for a fallback door open to the ceiling.

use super::crossings::runs;
use super::model::{Crossing, DoorFound, Method, StepFace};
use super::params::DoorParams;
use super::probe::{ceiling_at, walk_floor_k};
use super::measure::WALL_SHEET_RADIUS;
use super::walk::{CROSSING_DIR_REACH, path_len, subsample, walk_dir};
use super::wall_line::line_of_columns;
use crate::geom::hdist;
use crate::grid::Grid;
use crate::model::Sample;
use crate::walkable::{Occupancy, SeedParams};

/// Walk before and after a sample over which the ceiling must rise by
/// `fallback.step_rise`, m: a step's face is vertical, so the rise happens
/// within a few voxels (the ceiling probe's 3 × 3 columns span 0.21 m of
/// 7 cm voxels).
const FACE_REACH: f64 = 0.2;

/// Time gap that splits the runs of samples at a step, s: a few samples
/// missed inside one face (the walk's noise) keep it one passage.
const STEP_RUN_GAP: f64 = 0.2;

/// Longest stretch of walk flagged at one step, m: a face is passed within
/// [`FACE_REACH`] either side of it; a longer run is a ceiling sloping or
/// stepping again and again (a stair's underside), not one head.
const MAX_STEP_RUN: f64 = 0.6;

/// Half the width of the face line's strip, in voxels: a vertical face
/// seen at a slant fills up to two voxels across.
const FACE_BAND: f64 = 1.0;

/// The line of a ceiling step's face near `at`: the columns within
/// [`WALL_SHEET_RADIUS`] holding voxels between the lower ceiling and the
/// higher (`low`, `high` above floor layer `fk`), less a voxel at each end.
fn face_line(grid: &Grid, occ: &Occupancy, at: [f64; 2], fk: i32, low: f64, high: f64) -> Option<([f64; 2], [f64; 2])> {
    let (klo, khi) = (fk + grid.voxels(low) + 1, fk + grid.voxels(high) - 1);
    let c = grid.key([at[0], at[1], 0.0]);
    let n = grid.voxels(WALL_SHEET_RADIUS);
    let mut cols = Vec::new();
    for di in -n..=n {
        for dj in -n..=n {
            let w = grid.center((c.0 + di, c.1 + dj, 0));
            let count = (klo..=khi).filter(|&k| occ.occupied((c.0 + di, c.1 + dj, k))).count();
            if count > 0 && hdist(w, [at[0], at[1], 0.0]) <= WALL_SHEET_RADIUS {
                cols.push(([w[0], w[1]], count as f64));
            }
        }
    }
    line_of_columns(&cols, at, FACE_BAND, grid.size)
}

/// The ceiling over the walk `reach` metres (xy) before (`step` −1) or after
/// (+1) subsample `i`, on the floor `fk`: the first subsample that far.
fn ceiling_along(grid: &Grid, occ: &Occupancy, sub: &[Sample], i: usize, step: isize, reach: f64, fk: i32) -> Option<f64> {
    let mut at = i as isize;
    loop {
        at += step;
        if at < 0 || at as usize >= sub.len() {
            return None;
        }
        let q = sub[at as usize].p;
        if hdist(q, sub[i].p) >= reach {
            return ceiling_at(grid, occ, [q[0], q[1]], fk);
        }
    }
}

/// Passages under a ceiling step: runs of the walk where the ceiling rises
/// (or falls) by `fallback.step_rise` over [`FACE_REACH`] before and after,
/// and is still that much apart `fallback.lintel_probe` before and after
/// (a beam or a lintel across the walk has the same ceiling on both sides).
pub fn step_crossings(grid: &Grid, occ: &Occupancy, samples: &[Sample], p: &DoorParams, seed: &SeedParams) -> Vec<Crossing> {
    let idx = subsample(grid, samples);
    let sub: Vec<Sample> = idx.iter().map(|&i| samples[i]).collect();
    let floors: Vec<Option<i32>> = idx.iter().map(|&i| walk_floor_k(grid, occ, samples, i, seed)).collect();
    // The ceilings (before, after) `reach` metres of walk either side.
    let ceilings = |i: usize, reach: f64| -> Option<(f64, f64)> {
        let fk = floors[i]?;
        Some((ceiling_along(grid, occ, &sub, i, -1, reach, fk)?, ceiling_along(grid, occ, &sub, i, 1, reach, fk)?))
    };
    let near: Vec<Option<(f64, f64)>> = (0..sub.len()).map(|i| ceilings(i, FACE_REACH)).collect();
    let flagged: Vec<bool> = (0..sub.len())
        .map(|i| {
            near[i].zip(ceilings(i, p.fallback.lintel_probe)).is_some_and(|((a, b), (fa, fb))| {
                let (rise, far) = (b - a, fb - fa);
                rise.abs() >= p.fallback.step_rise && far.abs() >= p.fallback.step_rise && rise.signum() == far.signum()
            })
        })
        .collect();
    let mut out = Vec::new();
    for (a, b) in runs(&sub, &flagged, STEP_RUN_GAP) {
        let len = path_len(&sub, a, b);
        let mid = (a + b) / 2;
        let s = sub[mid];
        tracing::trace!("ceiling step at {:?}: {len:.2} m of walk", s.p);
        let (Some(fk), Some((a_h, b_h))) = (floors[mid], near[mid]) else {
            continue;
        };
        if len > MAX_STEP_RUN {
            continue;
        }
        let dir = walk_dir(samples, idx[mid], CROSSING_DIR_REACH);
        // The lower ceiling is behind the walk where it rises, ahead where it falls.
        let to_low = if b_h > a_h { [-dir[0], -dir[1]] } else { dir };
        let face = face_line(grid, occ, [s.p[0], s.p[1]], fk, a_h.min(b_h), a_h.max(b_h)).map(|(u, point)| {
            let n = [-u[1], u[0]];
            let low_side = if n[0] * to_low[0] + n[1] * to_low[1] >= 0.0 { n } else { [-n[0], -n[1]] };
            StepFace { dir: u, point, low_side }
        });
        tracing::trace!("ceiling step at {:?}: face {face:?}", s.p);
        out.push(Crossing {
            seq: (idx[a], idx[b]),
            at: [s.p[0], s.p[1]],
            scanner_z: s.p[2],
            dir,
            method: Method::Fallback,
            needs_lintel: false,
            floor_k: Some(fk),
            face,
        });
    }
    out
}

/// The doors found under ceiling steps (`steps`) added to those found
/// otherwise (`found`) where none of those lies within `merge_distance`:
/// beside a door found by its wall sheets or its narrowing, a step's face
/// (a lintel's far side where the ceiling beyond is higher) would only
/// measure it again, against the ceiling's edge instead of its lintel.
pub fn with_step_doors(mut found: Vec<DoorFound>, steps: Vec<DoorFound>, p: &DoorParams) -> Vec<DoorFound> {
    let new: Vec<DoorFound> = steps.into_iter().filter(|s| found.iter().all(|d| hdist(d.center, s.center) >= p.merge_distance)).collect();
    found.extend(new);
    found
}

#[cfg(test)]
mod test {
    use super::*;
    use std::collections::HashSet;

    use crate::doors::fixtures::{corridor_into_taller_room, walk_into_room};
    use crate::doors::measure;
    use crate::walkable::WalkableParams;

    fn doors_of(voxels: HashSet<crate::grid::VoxelKey>) -> (Vec<Crossing>, Vec<crate::doors::DoorFound>) {
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        let occ = Occupancy::new(voxels, &g, &wp);
        let p = DoorParams::default();
        let cs = step_crossings(&g, &occ, &walk_into_room(), &p, &wp.seed);
        let found = cs.iter().filter_map(|c| measure(&g, &occ, &HashSet::new(), c, &p, &wp.seed)).collect();
        (cs, found)
    }

    #[test]
    fn a_corridor_ending_under_a_ceiling_step_has_its_door_there() {
        let (cs, found) = doors_of(corridor_into_taller_room(2.5, true, false, 0.0));
        assert_eq!(cs.len(), 1, "{cs:?}");
        let face = cs[0].face.expect("the step's face");
        assert!(face.dir[0].abs() < 0.05 && (face.point[0] - 4.0).abs() < 0.1, "the face across the corridor at x = 4: {face:?}");
        assert!(face.low_side[0] < -0.95, "the lower ceiling is the corridor's: {face:?}");
        assert_eq!(found.len(), 1, "{found:?}");
        let d = &found[0];
        assert!((d.center[0] - 4.0).abs() < 0.1 && (d.center[1] - 1.55).abs() < 0.08, "{d:?}");
        assert!((d.width - 1.1).abs() < 0.08, "{d:?}");
        assert!((d.height - 2.5).abs() < 0.1, "{d:?}");
        assert!(!d.open_fallback, "the step is its head: {d:?}");
        // The corridor's walls ending 0.5 m before the step, nothing in its
        // line beside the opening: the jambs are the corridor's walls' ends.
        let (cs, found) = doors_of(corridor_into_taller_room(2.5, true, false, 0.5));
        assert_eq!((cs.len(), found.len()), (1, 1), "{cs:?} {found:?}");
        assert!((found[0].width - 1.1).abs() < 0.08 && (found[0].center[0] - 4.0).abs() < 0.1, "{found:?}");
    }

    #[test]
    fn no_door_where_the_ceiling_does_not_step_or_nothing_narrows() {
        // The corridor's ceiling as high as the room's: no step.
        let (cs, _) = doors_of(corridor_into_taller_room(3.1, true, false, 0.0));
        assert!(cs.is_empty(), "{cs:?}");
        // A beam across the corridor: the same ceiling on both sides of it.
        let (cs, _) = doors_of(corridor_into_taller_room(2.5, true, true, 0.0));
        assert_eq!(cs.len(), 1, "only the step at the room: {cs:?}");
        assert!((cs[0].at[0] - 4.0).abs() < 0.3, "{cs:?}");
        // A hall under the lower ceiling opening into the taller room: a step, no jambs.
        let (cs, found) = doors_of(corridor_into_taller_room(2.5, false, false, 0.0));
        assert_eq!(cs.len(), 1, "{cs:?}");
        assert!(found.is_empty(), "{found:?}");
    }

    #[test]
    fn a_step_door_beside_a_door_found_otherwise_is_left_out() {
        let p = DoorParams::default();
        let d = |x: f64, h: f64| crate::doors::DoorFound { center: [x, 0.0, 0.0], normal: [1.0, 0.0], width: 0.9, height: h, method: Method::Fallback, crossings: 1, open_fallback: false };
        let out = with_step_doors(vec![d(0.0, 2.1)], vec![d(0.2, 2.6), d(3.0, 2.5)], &p);
        assert_eq!(out.len(), 2, "{out:?}");
        assert_eq!(out[0].height, 2.1, "the found door as it was measured: {out:?}");
        assert_eq!(out[1].center[0], 3.0, "the step door nothing else found: {out:?}");
    }
}
