//! Cutting the leaks (step 2 of [`super`]): between two walked regions of a
//! cluster, the narrowest unwalked cross-section is cut when it is a wall
//! gap; else the two regions are one open space.

use std::collections::{HashMap, HashSet};

use super::join::join_walked_across;
use super::min_cut::min_vertex_cut;
use super::parts::{components, walked_parts};
use super::regions::{Region, walk_regions};
use super::LeakReport;
use crate::model::DoorLine;
use crate::clusters::renumber_by_size;
use crate::grid::{Grid, VoxelKey};
use crate::model::Sample;
use crate::walkable::{FloorGraph, Walkable, WalkableParams};

/// Lowest a wall sheet over a cut voxel is looked for, m above its floor
/// (set by hand: over the floor's own clutter, skirtings and low furniture).
const WALL_SHEET_LOW: f64 = 0.3;

/// Highest a wall sheet over a cut voxel is looked for, m above its floor
/// (set by hand: a storey's height, the lintel or head of a gap lies below).
const WALL_SHEET_HIGH: f64 = 3.5;

/// Cut the leaks (see the module docs): returns the new labels (voxel →
/// cluster, renumbered 1.. by size, largest first; clusters no walk went
/// through dropped), the voxels cut, and what was done.
pub fn cut_leaks(
    grid: &Grid,
    walk: &Walkable,
    labels: &HashMap<VoxelKey, i32>,
    doors: &HashSet<VoxelKey>,
    door_lines: &[DoorLine],
    wall: &HashSet<VoxelKey>,
    samples: &[Sample],
    p: &WalkableParams,
) -> (HashMap<VoxelKey, i32>, HashSet<VoxelKey>, LeakReport) {
    let graph = FloorGraph::new(grid, walk, p);
    let mut cut_set: HashSet<VoxelKey> = HashSet::new();
    let mut labels = join_walked_across(grid, &graph, walk, labels, doors, samples, p);
    let mut report = LeakReport::default();
    let max_cut = (p.leak.max_gap / grid.size).floor() as usize;
    let radius = (p.leak.walk_radius / grid.size).ceil() as i32;
    let regions = walk_regions(grid, &graph, &labels, doors, door_lines, samples, p);
    report.regions = regions.by_cluster.values().map(Vec::len).sum();
    // Clusters a walk went through; the others are not spaces (floor seen through a gap, behind furniture).
    let mut visited: HashSet<i32> = regions.by_cluster.keys().copied().collect();
    let mut next_label = labels.values().copied().max().unwrap_or(0) + 1;
    // Work list: (cluster, its walked regions).
    let mut work: Vec<(i32, Vec<Region>)> = regions.by_cluster.iter().filter(|(_, r)| r.len() > 1).map(|(c, r)| (*c, r.clone())).collect();
    work.sort_by_key(|(c, _)| *c);
    while let Some((c, mut regs)) = work.pop() {
        let members: Vec<VoxelKey> = {
            let mut m: Vec<VoxelKey> = labels.iter().filter(|(_, l)| **l == c).map(|(k, _)| *k).collect();
            m.sort_unstable();
            m
        };
        let index: HashMap<VoxelKey, usize> = members.iter().enumerate().map(|(n, k)| (*k, n)).collect();
        // Each region's walked voxels (within the radius of its positions, in this cluster).
        let walked: Vec<Vec<usize>> = regs.iter().map(|r| walked_voxels(grid, &graph, &index, &r.pts, radius)).collect();
        let mut protected = vec![false; members.len()];
        for w in &walked {
            for &v in w {
                protected[v] = true;
            }
        }
        // Regions by size, largest first; the first against each of the others.
        let mut order: Vec<usize> = (0..regs.len()).filter(|&r| !walked[r].is_empty()).collect();
        order.sort_by_key(|&r| std::cmp::Reverse(walked[r].len()));
        if order.len() < 2 {
            continue;
        }
        // Against the first, the largest region it meets across a door, else the next largest.
        let a = order[0];
        let across = |r: usize| regions.across_door(&regs[a], &regs[r]);
        let b = order[1..].iter().copied().find(|&r| across(r)).unwrap_or(order[1]);
        let door_step = across(b);
        let nbrs = |v: usize| -> Vec<usize> { graph.neighbours(members[v]).into_iter().filter_map(|w| index.get(&w).copied()).collect() };
        let cut = min_vertex_cut(members.len(), &nbrs, &walked[a], &walked[b], &protected, max_cut)
            .filter(|cut| {
                let share = in_wall_line(grid, wall, cut.iter().map(|&v| members[v]), p);
                tracing::debug!("leak cut of {} voxels at {:?}: {share:.2} under a wall sheet", cut.len(), cut.first().map(|&v| grid.center(members[v])));
                door_step || share >= p.leak.min_wall_share
            });
        match cut {
            Some(cut) => {
                report.cuts += 1;
                report.cut_voxels += cut.len();
                let cut: HashSet<usize> = cut.into_iter().collect();
                for &v in &cut {
                    labels.remove(&members[v]);
                    cut_set.insert(members[v]);
                }
                // The cluster falls apart into its walked parts, each with the regions it holds.
                let comps = components(members.len(), &nbrs, &cut);
                let n_comps = comps.iter().filter(|&&x| x != usize::MAX).max().map_or(0, |m| m + 1);
                let walked_comps: Vec<Vec<usize>> =
                    walked.iter().map(|w| w.iter().filter(|v| !cut.contains(v)).map(|&v| comps[v]).collect()).collect();
                let (part_of_comp, part_of_region) = walked_parts(n_comps, &walked_comps, a, b);
                let mut by_part: HashMap<usize, Vec<usize>> = HashMap::new();
                for (r, part) in part_of_region.iter().enumerate() {
                    if let Some(part) = part {
                        by_part.entry(*part).or_default().push(r);
                    }
                }
                let mut part_label: HashMap<usize, i32> = HashMap::new();
                let mut parts: Vec<usize> = part_of_comp.iter().flatten().copied().collect();
                parts.sort_unstable();
                parts.dedup();
                for (n, part) in parts.into_iter().enumerate() {
                    let l = if n == 0 { c } else { next_label };
                    if n > 0 {
                        next_label += 1;
                    }
                    visited.insert(l);
                    part_label.insert(part, l);
                    let rs: Vec<Region> = by_part.get(&part).into_iter().flatten().map(|&r| std::mem::take(&mut regs[r])).collect();
                    if rs.len() > 1 {
                        work.push((l, rs));
                    }
                }
                let comp_label: Vec<Option<i32>> = part_of_comp.iter().map(|p| p.and_then(|p| part_label.get(&p).copied())).collect();
                tracing::debug!("leak cut splits cluster {c} into {n_comps} parts, labels {comp_label:?}");
                for (v, &comp) in comps.iter().enumerate() {
                    if comp == usize::MAX {
                        continue;
                    }
                    match comp_label[comp] {
                        Some(l) => {
                            labels.insert(members[v], l);
                        }
                        None => {
                            labels.remove(&members[v]);
                            report.unvisited_voxels += 1;
                        }
                    }
                }
            }
            None => {
                // One open space entered twice: join the two regions and go on.
                report.joined += 1;
                let mut merged = std::mem::take(&mut regs[a]);
                let other = std::mem::take(&mut regs[b]);
                merged.pts.extend(other.pts);
                merged.runs.extend(other.runs);
                let rest: Vec<Region> =
                    regs.into_iter().enumerate().filter(|(r, _)| *r != a && *r != b).map(|(_, x)| x).collect();
                let mut next = vec![merged];
                next.extend(rest);
                if next.len() > 1 {
                    work.push((c, next));
                }
            }
        }
    }
    let before = labels.len();
    labels.retain(|_, l| visited.contains(l));
    report.unvisited_voxels += before - labels.len();
    (renumber_by_size(labels), cut_set, report)
}

/// Share of the cut voxels with a wall-sheet voxel over them (within
/// `leak.wall_reach` in xy: the sheet runs along the wall's middle, the cut
/// may follow either face; [`WALL_SHEET_LOW`]–[`WALL_SHEET_HIGH`] up): a gap in a wall has the wall's lintel or head over it
/// (a glass pane, an unwalked doorway, the part of an opening beside a door
/// frame); a narrow stretch of open floor (a landing, a hall's waist) has none.
fn in_wall_line(grid: &Grid, wall: &HashSet<VoxelKey>, cut: impl Iterator<Item = VoxelKey>, p: &WalkableParams) -> f64 {
    let (lo, hi) = (grid.voxels(WALL_SHEET_LOW), grid.voxels(WALL_SHEET_HIGH));
    let r = grid.voxels(p.leak.wall_reach).max(1);
    let (mut n, mut hit) = (0usize, 0usize);
    for v in cut {
        n += 1;
        let covered = (-r..=r).any(|di| (-r..=r).any(|dj| (v.2 + lo..=v.2 + hi).any(|k| wall.contains(&(v.0 + di, v.1 + dj, k)))));
        if covered {
            hit += 1;
        }
    }
    if n == 0 { 0.0 } else { hit as f64 / n as f64 }
}

/// Voxels of the cluster (`index`) within `radius` voxels (xy) of the positions.
fn walked_voxels(grid: &Grid, graph: &FloorGraph, index: &HashMap<VoxelKey, usize>, pts: &[[f64; 2]], radius: i32) -> Vec<usize> {
    let mut out = HashSet::new();
    for q in pts {
        let k = grid.key([q[0], q[1], grid.origin[2]]);
        for di in -radius..=radius {
            for dj in -radius..=radius {
                if di * di + dj * dj > radius * radius {
                    continue;
                }
                for kk in graph.column(k.0 + di, k.1 + dj) {
                    if let Some(&v) = index.get(&(k.0 + di, k.1 + dj, *kk)) {
                        out.insert(v);
                    }
                }
            }
        }
    }
    let mut v: Vec<usize> = out.into_iter().collect();
    v.sort_unstable();
    v
}

#[cfg(test)]
mod test {
    use super::*;
    use super::super::fixtures::{door_line, labels_without, two_rooms, walk_along};
    use crate::walkable::fixtures::grid;
    use crate::walkable::Surface;

    #[test]
    fn an_unwalked_gap_between_two_walked_rooms_is_cut_and_the_door_stays_the_only_passage() {
        let (walk, doors) = two_rooms();
        let labels = labels_without(&walk, &doors);
        // Loop in room A, through the door, loop in room B (never near the gap).
        let traj = walk_along(&[[1.0, 1.0], [2.0, 4.0], [1.0, 2.0], [1.5, 1.45], [4.5, 1.45], [5.0, 4.0], [4.0, 2.5]]);
        let p = WalkableParams::default();
        let wall: HashSet<VoxelKey> = (0..50).flat_map(|j| (27..29).map(move |k| (30, j, k))).collect();
        let (out, _, report) = cut_leaks(&grid(), &walk, &labels, &doors, &[door_line()], &wall, &traj, &p);
        assert_eq!(report.regions, 2);
        assert_eq!(report.cuts, 1);
        assert!(report.cut_voxels >= 10 && report.cut_voxels <= 12, "{report:?}");
        assert_ne!(out[&(5, 5, 0)], out[&(55, 5, 0)], "the rooms are apart");
        // The cut closes the gap (any of the equally short cuts around it, within half a metre), nowhere else.
        let cut: Vec<&VoxelKey> = labels.keys().filter(|k| !out.contains_key(*k)).collect();
        assert!(cut.iter().all(|k| (25..=35).contains(&k.0) && (25..45).contains(&k.1)), "{cut:?}");
    }

    #[test]
    fn a_room_entered_twice_along_paths_that_never_meet_stays_one_space() {
        // One open 6 × 5 m room, no wall; two walks 3 m apart that never meet.
        let mut walk = Walkable::new();
        for i in 0..61 {
            for j in 0..50 {
                walk.insert((i, j, 0), Surface::Floor);
            }
        }
        let labels: HashMap<VoxelKey, i32> = walk.keys().map(|k| (*k, 1)).collect();
        let mut traj = walk_along(&[[1.0, 1.0], [1.0, 4.0]]);
        // The walker leaves through a door elsewhere (a door voxel under a far sample) and comes back along another path.
        traj.push(Sample { t: 100.0, p: [20.0, 20.0, 1.3] });
        traj.extend(walk_along(&[[4.5, 1.0], [4.5, 4.0]]).into_iter().map(|s| Sample { t: s.t + 200.0, ..s }));
        let far_door: HashSet<VoxelKey> = [(200, 200, 0)].into_iter().collect();
        let (out, _, report) = cut_leaks(&grid(), &walk, &labels, &far_door, &[], &HashSet::new(), &traj, &WalkableParams::default());
        assert_eq!(report.regions, 2);
        assert_eq!((report.cuts, report.joined), (0, 1));
        assert_eq!(out.len(), walk.len());
        assert_eq!(out.values().collect::<HashSet<_>>().len(), 1);
    }

    #[test]
    fn the_walked_band_is_never_cut() {
        // A 1 m wide corridor (narrower than leak.max_gap) walked end to end in one run: nothing to cut.
        let mut walk = Walkable::new();
        for i in 0..100 {
            for j in 0..10 {
                walk.insert((i, j, 0), Surface::Floor);
            }
        }
        let labels: HashMap<VoxelKey, i32> = walk.keys().map(|k| (*k, 1)).collect();
        let traj = walk_along(&[[0.5, 0.5], [9.5, 0.5]]);
        let (out, _, report) = cut_leaks(&grid(), &walk, &labels, &HashSet::new(), &[], &HashSet::new(), &traj, &WalkableParams::default());
        assert_eq!(report.regions, 1);
        assert_eq!(report.cuts, 0);
        assert_eq!(out.len(), walk.len());
    }

    #[test]
    fn a_gap_beside_a_walked_door_is_cut_even_without_a_wall_sheet_over_it() {
        // The two rooms of `two_rooms`, no wall sheet found anywhere (a glass
        // pane whose head was not seen); the walk goes through the door, so
        // the rooms on its two sides are two spaces whatever is over the gap.
        let (walk, doors) = two_rooms();
        let labels = labels_without(&walk, &doors);
        let traj = walk_along(&[[1.0, 1.0], [2.0, 4.0], [1.0, 2.0], [1.5, 1.45], [4.5, 1.45], [5.0, 4.0], [4.0, 2.5]]);
        let (out, _, report) = cut_leaks(&grid(), &walk, &labels, &doors, &[door_line()], &HashSet::new(), &traj, &WalkableParams::default());
        assert_eq!((report.regions, report.cuts, report.joined), (2, 1, 0), "{report:?}");
        assert_ne!(out[&(5, 5, 0)], out[&(55, 5, 0)], "the rooms are apart");
    }

    #[test]
    fn two_regions_walked_without_a_door_between_them_need_a_wall_sheet_to_be_cut() {
        // The rooms of `two_rooms` joined by the gap only (the door's voxels
        // are barriers), but the walker never goes through that door: from
        // room A through a door far away into another space (cluster 2), and
        // back into room B. Nothing says A and B are two rooms but the wall:
        // without a wall sheet over the gap it is open floor, with one it is cut.
        let (mut walk, doors) = two_rooms();
        let mut labels = labels_without(&walk, &doors);
        for i in 100..110 {
            for j in 0..10 {
                walk.insert((i, j, 0), Surface::Floor);
                labels.insert((i, j, 0), 2);
            }
        }
        let mut far_doors = doors.clone();
        far_doors.insert((100, 20, 0));
        let mut traj = walk_along(&[[1.0, 1.0], [2.0, 4.0]]);
        let mut t = 100.0;
        for p in [[10.0, 2.0], [10.5, 0.5], [10.0, 2.0]] {
            traj.push(Sample { t, p: [p[0], p[1], 1.3] });
            t += 1.0;
        }
        traj.extend(walk_along(&[[5.0, 1.0], [5.0, 4.0]]).into_iter().map(|s| Sample { t: s.t + 200.0, ..s }));
        let p = WalkableParams::default();
        let (out, _, report) = cut_leaks(&grid(), &walk, &labels, &far_doors, &[door_line()], &HashSet::new(), &traj, &p);
        assert_eq!((report.regions, report.cuts, report.joined), (3, 0, 1), "{report:?}");
        assert_eq!(out[&(5, 5, 0)], out[&(55, 5, 0)], "one open space");
        let wall: HashSet<VoxelKey> = (0..50).flat_map(|j| (27..29).map(move |k| (30, j, k))).collect();
        let (out, _, report) = cut_leaks(&grid(), &walk, &labels, &far_doors, &[door_line()], &wall, &traj, &p);
        assert_eq!((report.regions, report.cuts, report.joined), (3, 1, 0), "{report:?}");
        assert_ne!(out[&(5, 5, 0)], out[&(55, 5, 0)], "a gap in a wall line");
    }

    #[test]
    fn walking_along_a_door_without_going_through_it_is_no_door_step() {
        // A 1.2 m corridor; a door in its side wall at y = 1.2 whose frame
        // voxels reach 0.3 m into it (x 4.0–5.2). The walker goes along the
        // corridor over those voxels and never through the door: the corridor
        // is one space, though its two runs are 1.2 m apart.
        let mut walk = Walkable::new();
        for i in 0..100 {
            for j in 0..12 {
                walk.insert((i, j, 0), Surface::Floor);
            }
        }
        let doors: HashSet<VoxelKey> = (40..52).flat_map(|i| (9..12).map(move |j| (i, j, 0))).collect();
        let labels = labels_without(&walk, &doors);
        let traj = walk_along(&[[0.5, 1.0], [9.5, 1.0]]);
        let line = DoorLine::across([4.6, 1.2], [0.0, 1.0], 1.2);
        let (out, _, report) = cut_leaks(&grid(), &walk, &labels, &doors, &[line], &HashSet::new(), &traj, &WalkableParams::default());
        assert_eq!((report.regions, report.cuts), (2, 0), "{report:?}");
        assert_eq!(out.values().collect::<HashSet<_>>().len(), 1);
        // Through the line within the opening (and its margin) is a crossing; beside it, or along it, is not.
        assert!(line.crossed_by([4.6, 1.0], [4.6, 1.5], 0.2));
        assert!(line.crossed_by([5.3, 1.0], [5.3, 1.5], 0.2));
        assert!(!line.crossed_by([6.0, 1.0], [6.0, 1.5], 0.2));
        assert!(!line.crossed_by([4.0, 1.0], [5.2, 1.0], 0.2));
    }
}
