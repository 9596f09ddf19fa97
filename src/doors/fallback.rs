//! Step 3: fallback passages without wall sheets (beyond the thesis; its
//! scan lost 7 of 23 doors without wall sheets on both faces, §6.1–6.2).
//! A doorway is also a short narrow stretch of the walk: at 1 m above the
//! floor the free width across the walk drops below `fallback.max_width`
//! over at most `fallback.max_run` metres, with wider space before and
//! after, the walk goes straight through, and both sides are walls up to
//! 2.2 m. [`super::measure()`] then asks for a top over the opening.

use super::crossings::runs;
use super::model::{Crossing, Method};
use super::params::DoorParams;
use super::probe::{free_run, walk_floor_k};
use super::walk::{CROSSING_DIR_REACH, norm2, path_len, subsample, walk_dir};
use crate::geom::hdist;
use crate::grid::Grid;
use crate::model::Sample;
use crate::walkable::{Occupancy, SeedParams};

/// Fewest trajectory samples the fallback looks at: a walk direction needs
/// a sample before and after the one it is taken at.
const MIN_SAMPLES: usize = 3;

/// Height above the floor where the free width across the walk is taken,
/// m: over furniture's low parts and skirting, under most lintels, where a
/// door frame's jambs are the narrowest thing beside the walk.
const WIDTH_HEIGHT: f64 = 1.0;

/// Half the walk, m, over which the direction across which the fallback
/// measures widths is taken: shorter than [`CROSSING_DIR_REACH`], so it
/// follows the walk through a short doorway.
const FALLBACK_DIR_REACH: f64 = 0.3;

/// Share of `min_width` a narrow stretch's width at [`WIDTH_HEIGHT`] may
/// fall to: the width across the walk's direction is measured in steps of
/// voxels and across a slightly slanted walk, so a door of `min_width` may
/// show a little narrower here; [`super::measure()`] checks `min_width`
/// itself between the jambs.
const MIN_WIDTH_SHARE: f64 = 0.8;

/// A narrow sample lies within this share of `fallback.lintel_widening` of
/// the narrowest width over `fallback.max_run` around it: otherwise the
/// corridor next to a doorway would be part of the doorway's stretch.
const NARROWEST_SLACK: f64 = 0.5;

/// Walk before and after a narrow stretch over which the passage must
/// widen, m: a door frame is at most a wall deep, so a metre of walk on
/// either side reaches the space in front of it and behind it.
const WIDER_REACH: f64 = 1.0;

/// Time gap that splits the runs of narrow subsamples, s: a few samples
/// not narrow inside one doorway (the walk's noise) keep it one run.
const FALLBACK_RUN_GAP: f64 = 0.2;

/// Heights above the floor where both sides of a fallback passage must be
/// walls, m: 1.0 m (where the width is taken), 1.6 m, and 2.2 m, over a door
/// leaf (which ends near 2.05 m) and over furniture.
const WALL_PROBES: [f64; 3] = [1.0, 1.6, 2.2];

/// Offsets along the walk, m, over which the nearest side is taken at the
/// higher [`WALL_PROBES`]: a thick wall's (or lintel's) points lie on its
/// faces, its inside is empty, so a single line across it may see through.
const WALL_THICKNESS_ALONG: [f64; 5] = [-0.2, -0.1, 0.0, 0.1, 0.2];

/// How much farther a side may be higher up than at 1 m and still be the
/// same wall, m: a few voxels of a wall's unevenness and its scan's noise.
const WALL_SIDE_TOLERANCE: f64 = 0.2;

/// Angle between the walk's direction over the `reach` metres before
/// sample `i` and over the `reach` metres after it, radians.
fn turn_angle(samples: &[Sample], i: usize, reach: f64) -> f64 {
    let p = samples[i].p;
    let mut a = i;
    while a > 0 && hdist(samples[a].p, p) < reach {
        a -= 1;
    }
    let mut b = i;
    while b + 1 < samples.len() && hdist(samples[b].p, p) < reach {
        b += 1;
    }
    let d0 = norm2([p[0] - samples[a].p[0], p[1] - samples[a].p[1]]);
    let d1 = norm2([samples[b].p[0] - p[0], samples[b].p[1] - p[1]]);
    (d0[0] * d1[0] + d0[1] * d1[1]).clamp(-1.0, 1.0).acos()
}

/// Free width across the walk at height `k`: (left, right) distances.
fn across(grid: &Grid, occ: &Occupancy, at: [f64; 2], dir: [f64; 2], k: i32, max: f64) -> (f64, f64) {
    let left = [-dir[1], dir[0]];
    let right = [dir[1], -dir[0]];
    (free_run(grid, occ, at, left, k, max), free_run(grid, occ, at, right, k, max))
}

/// Are both sides of a passage walls at every height of [`WALL_PROBES`]?
/// The side distances at 1 m must hold (within [`WALL_SIDE_TOLERANCE`]) up to 2.2 m.
fn sides_are_walls(grid: &Grid, occ: &Occupancy, at: [f64; 2], dir: [f64; 2], fk: i32, max: f64) -> bool {
    let (l0, r0) = across(grid, occ, at, dir, fk + grid.voxels(WALL_PROBES[0]), max);
    // Higher up, the nearest side over the wall's thickness: a thick wall's
    // (or lintel's) points lie on its faces, its inside is empty.
    WALL_PROBES[1..].iter().all(|h| {
        let (l, r) = WALL_THICKNESS_ALONG
            .iter()
            .map(|o| across(grid, occ, [at[0] + dir[0] * o, at[1] + dir[1] * o], dir, fk + grid.voxels(*h), max))
            .fold((f64::INFINITY, f64::INFINITY), |(a, b), (l, r)| (a.min(l), b.min(r)));
        l <= l0 + WALL_SIDE_TOLERANCE && r <= r0 + WALL_SIDE_TOLERANCE
    })
}

/// Fallback passages (step 3): short narrow stretches of the walk with a top over them.
pub fn fallback_crossings(grid: &Grid, occ: &Occupancy, samples: &[Sample], p: &DoorParams, seed: &SeedParams) -> Vec<Crossing> {
    if samples.len() < MIN_SAMPLES {
        return Vec::new();
    }
    let probe = p.max_width;
    // Width across the walk at ~1 m above the floor, every few centimetres of walk.
    let idx = subsample(grid, samples);
    let info: Vec<Option<(f64, i32, f64, f64)>> = idx
        .iter()
        .map(|&i| {
            let s = samples[i];
            let fk = walk_floor_k(grid, occ, samples, i, seed)?;
            let k = fk + grid.voxels(WIDTH_HEIGHT);
            let dir = walk_dir(samples, i, FALLBACK_DIR_REACH);
            let (l, r) = across(grid, occ, [s.p[0], s.p[1]], dir, k, probe);
            Some((l + r, fk, l, r))
        })
        .collect();
    let sub: Vec<Sample> = idx.iter().map(|&i| samples[i]).collect();
    let widths: Vec<Option<f64>> = info.iter().map(|x| x.map(|x| x.0)).collect();
    // Narrow: under `fallback.max_width`, and narrower by `fallback.lintel_widening`
    // than somewhere within [`WIDER_REACH`] of walk before and after it, so that a
    // doorway in a corridor that is itself under `fallback.max_width` (a
    // partition's door) stands out from the corridor.
    // It must also be near the narrowest of its own stretch (within
    // [`NARROWEST_SLACK`] × `fallback.lintel_widening` of the narrowest over `fallback.max_run`), or the
    // corridor next to a doorway would be part of the doorway's stretch.
    let max = |v: Vec<f64>| v.into_iter().fold(0.0, f64::max);
    let min = |v: Vec<f64>| v.into_iter().fold(f64::INFINITY, f64::min);
    let narrow: Vec<bool> = (0..sub.len())
        .map(|i| {
            widths[i].is_some_and(|w| {
                let half = p.fallback.max_run / 2.0;
                let narrowest = min(widths_within(&sub, &widths, i, -1, half)).min(min(widths_within(&sub, &widths, i, 1, half)));
                w < p.fallback.max_width
                    && w >= p.min_width * MIN_WIDTH_SHARE
                    && w <= narrowest + p.fallback.lintel_widening * NARROWEST_SLACK
                    && max(widths_within(&sub, &widths, i, -1, WIDER_REACH)) > w + p.fallback.lintel_widening
                    && max(widths_within(&sub, &widths, i, 1, WIDER_REACH)) > w + p.fallback.lintel_widening
            })
        })
        .collect();
    let mut out = Vec::new();
    for (a, b) in runs(&sub, &narrow, FALLBACK_RUN_GAP) {
        let len = path_len(&sub, a, b);
        tracing::trace!("fallback run at {:?}: {len:.2} m", sub[(a + b) / 2].p);
        if len > p.fallback.max_run {
            continue;
        }
        let w_in = (a..=b).filter_map(|i| info[i].map(|x| x.0)).fold(f64::INFINITY, f64::min);
        let l_in = (a..=b).filter_map(|i| info[i].map(|x| x.2)).fold(f64::INFINITY, f64::min);
        let r_in = (a..=b).filter_map(|i| info[i].map(|x| x.3)).fold(f64::INFINITY, f64::min);
        // Wider before and after, within [`WIDER_REACH`] of walk: (in total, on both sides at once).
        let wider = |range: Box<dyn Iterator<Item = usize>>| {
            let mut d = 0.0;
            let mut prev: Option<usize> = None;
            let (mut widest, mut both) = (0.0f64, false);
            for i in range {
                if let Some(q) = prev {
                    d += hdist(sub[q].p, sub[i].p);
                }
                prev = Some(i);
                if d > WIDER_REACH {
                    break;
                }
                if let Some((w, _, l, r)) = info[i] {
                    widest = widest.max(w - w_in);
                    both |= l > l_in + p.fallback.side_widening && r > r_in + p.fallback.side_widening;
                }
            }
            (widest, both)
        };
        let (before, after) = (wider(Box::new((0..a).rev())), wider(Box::new(b + 1..sub.len())));
        let widening = before.0.min(after.0);
        // A doorway opens out on both sides of the walk at least on one side
        // of the wall; a stretch of corridor between two openings in its side
        // walls widens on one side only, before and after.
        if !(widening > p.fallback.lintel_widening && (before.1 || after.1)) {
            tracing::trace!("fallback run at {:?}: not wider before and after", sub[(a + b) / 2].p);
            continue;
        }
        let mid = (a + b) / 2;
        let s = sub[mid];
        let Some((_, fk, ..)) = info[mid] else {
            continue;
        };
        // A doorway is walked straight through; where the walk turns (into
        // a door beside it, round a corner) the width across it shrinks and
        // grows with the turn, not with the walls.
        if turn_angle(samples, idx[mid], p.fallback.turn_reach) > p.fallback.max_turn_deg.to_radians() {
            tracing::trace!("fallback run at {:?}: the walk turns", s.p);
            continue;
        }
        // Both sides are walls, not furniture or a door leaf: still there at
        // 1.0, 1.6 and 2.2 m above the floor (a leaf ends near 2.05 m).
        let dir = walk_dir(samples, idx[mid], FALLBACK_DIR_REACH);
        if !sides_are_walls(grid, occ, [s.p[0], s.p[1]], dir, fk, p.max_width) {
            tracing::trace!("fallback run at {:?}: sides are not walls", s.p);
            continue;
        }
        out.push(Crossing {
            seq: (idx[a], idx[b]),
            at: [s.p[0], s.p[1]],
            scanner_z: s.p[2],
            dir: walk_dir(samples, idx[mid], CROSSING_DIR_REACH),
            method: Method::Fallback,
            needs_lintel: widening < p.fallback.widening || in_narrow_corridor(&sub, &widths, a, b, p),
            floor_k: Some(fk),
            face: None,
        });
    }
    out
}

/// Does the walk's passage stay under `fallback.max_width` over more than
/// `fallback.max_run` around samples `a..=b` (a narrow corridor)?
fn in_narrow_corridor(sub: &[Sample], widths: &[Option<f64>], a: usize, b: usize, p: &DoorParams) -> bool {
    let narrow = |i: usize| widths[i].is_some_and(|w| w < p.fallback.max_width);
    let (mut lo, mut hi) = (a, b);
    while lo > 0 && narrow(lo - 1) {
        lo -= 1;
    }
    while hi + 1 < sub.len() && narrow(hi + 1) {
        hi += 1;
    }
    path_len(sub, lo, hi) > p.fallback.max_run
}

/// The widths over the walk up to `reach` metres from sample `i`,
/// backwards (`step` −1) or forwards (+1), nearest first.
fn widths_within(sub: &[Sample], widths: &[Option<f64>], i: usize, step: isize, reach: f64) -> Vec<f64> {
    let (mut out, mut d, mut at) = (Vec::new(), 0.0, i);
    loop {
        let next = at as isize + step;
        if next < 0 || next as usize >= sub.len() {
            return out;
        }
        d += hdist(sub[at].p, sub[next as usize].p);
        at = next as usize;
        if d > reach {
            return out;
        }
        out.extend(widths[at]);
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use std::collections::HashSet;

    use crate::doors::fixtures::{partition_in_narrow_corridor, scene, walk};
    use crate::doors::measure;
    use crate::walkable::WalkableParams;

    #[test]
    fn a_walked_door_is_found_by_the_fallback_and_measured() {
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        let occ = Occupancy::new(scene(&g, true), &g, &wp);
        let p = DoorParams::default();
        let cs = fallback_crossings(&g, &occ, &walk(), &p, &wp.seed);
        assert_eq!(cs.len(), 1, "{cs:?}");
        let d = measure(&g, &occ, &HashSet::new(), &cs[0], &p, &wp.seed).unwrap();
        assert!((d.center[0] - 2.1).abs() < 0.2, "{d:?}");
        assert!((d.center[1] - 2.95).abs() < 0.08, "{d:?}");
        assert!((d.width - 0.9).abs() < 0.08, "{d:?}");
        assert!((d.height - 2.1).abs() < 0.1, "{d:?}");
        assert!(d.center[2].abs() < 0.05);
    }

    #[test]
    fn a_door_whose_floor_the_scan_missed_is_found_on_the_walks_floor() {
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        // No floor seen from 0.45 m before the wall to 0.45 m behind it (a leaf, a grazing view).
        let hidden = |k: &crate::grid::VoxelKey| k.2 == 0 && (31..53).contains(&k.0);
        let voxels: HashSet<crate::grid::VoxelKey> = scene(&g, true).into_iter().filter(|k| !hidden(k)).collect();
        let occ = Occupancy::new(voxels, &g, &wp);
        let at_door = crate::doors::probe::floor_under(&g, &occ, [2.1, 2.95], 1.35, &wp.seed);
        assert_eq!(at_door, None, "the doorway's floor is hidden");
        let p = DoorParams::default();
        let cs = fallback_crossings(&g, &occ, &walk(), &p, &wp.seed);
        assert_eq!(cs.len(), 1, "{cs:?}");
        assert_eq!(cs[0].floor_k, Some(0));
        let d = measure(&g, &occ, &HashSet::new(), &cs[0], &p, &wp.seed).unwrap();
        assert!((d.center[0] - 2.1).abs() < 0.2 && (d.center[1] - 2.95).abs() < 0.08, "{d:?}");
        assert!((d.width - 0.9).abs() < 0.08 && (d.height - 2.1).abs() < 0.1, "{d:?}");
        assert!(d.center[2].abs() < 0.05, "on the walk's floor: {d:?}");
    }

    #[test]
    fn a_corridor_is_not_a_door() {
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        // A 1.2 m corridor 6 m long with a ceiling.
        let mut s = HashSet::new();
        for i in 0..120 {
            for j in 0..40 {
                s.insert((i, j, 0));
                s.insert((i, j, 52));
                if j < 4 || j >= 28 {
                    for k in 1..52 {
                        s.insert((i, j, k));
                    }
                }
            }
        }
        let occ = Occupancy::new(s, &g, &wp);
        let w: Vec<Sample> = (0..500).map(|i| Sample { t: i as f64 * 0.01, p: [0.5 + i as f64 * 0.01, 0.8, 1.35] }).collect();
        assert!(fallback_crossings(&g, &occ, &w, &DoorParams::default(), &wp.seed).is_empty());
    }

    #[test]
    fn a_partition_door_in_a_corridor_narrower_than_the_fallback_width_is_found_and_needs_its_lintel() {
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        let p = DoorParams::default();
        assert!(1.25 < p.fallback.max_width && 1.25 - 0.85 < p.fallback.widening, "the case this test is about");
        let w: Vec<Sample> = (0..700).map(|i| Sample { t: i as f64 * 0.01, p: [0.5 + i as f64 * 0.01, 0.72, 1.35] }).collect();
        let occ = Occupancy::new(partition_in_narrow_corridor(true), &g, &wp);
        let cs = fallback_crossings(&g, &occ, &w, &p, &wp.seed);
        assert_eq!(cs.len(), 1, "{cs:?}");
        assert!((cs[0].at[0] - 4.0).abs() < 0.3 && cs[0].needs_lintel, "{cs:?}");
        let d = measure(&g, &occ, &HashSet::new(), &cs[0], &p, &wp.seed).expect("a door with a lintel");
        assert!((d.width - 0.85).abs() < 0.08 && (d.height - 2.05).abs() < 0.1, "{d:?}");
        // Open up to the ceiling, the same stretch is the corridor between two openings as often: no door.
        let occ = Occupancy::new(partition_in_narrow_corridor(false), &g, &wp);
        let cs = fallback_crossings(&g, &occ, &w, &p, &wp.seed);
        assert!(cs.iter().all(|c| measure(&g, &occ, &HashSet::new(), c, &p, &wp.seed).is_none()), "{cs:?}");
    }

    #[test]
    fn a_gap_between_two_cabinets_is_not_a_door() {
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        // A room 4 × 6 m, ceiling 2.6 m; two 1.8 m high cabinets 0.3 m deep leave a 0.9 m gap at y 2.5..3.4.
        let mut s = HashSet::new();
        for i in 0..80 {
            for j in 0..120 {
                s.insert((i, j, 0));
                s.insert((i, j, 52));
                let y = (j as f64 + 0.5) * 0.05;
                if (40..46).contains(&i) && !(2.5..3.4).contains(&y) && (1.0..5.0).contains(&y) {
                    for k in 1..36 {
                        s.insert((i, j, k));
                    }
                }
            }
        }
        let occ = Occupancy::new(s, &g, &wp);
        assert!(fallback_crossings(&g, &occ, &walk(), &DoorParams::default(), &wp.seed).is_empty());
    }
}
