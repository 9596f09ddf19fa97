//! Passages only where the walk went: cutting the leaks between spaces
//! (beyond the thesis; its §6.2 and §7.4 list rooms that merged).
//!
//! # Why
//! Region growing from the trajectory with the doors as barriers (§4.3.1)
//! joins two rooms whenever *any* gap connects their floors: a glass pane
//! that reaches the floor (no returns, the floor runs on under it), an open
//! doorway that was never walked, a gap behind a cabinet, or the part of a
//! walked opening that the door barrier did not cover (an opening up to the
//! ceiling, a leaf flat against the wall). The thesis's own premise says
//! what such a gap is: a door is an opening the trajectory passes through,
//! so a gap that no walk went through separates spaces.
//!
//! # Method
//! 1. [`walk_regions`]: the trajectory is cut into *runs* at every door it
//!    crosses (a sample standing on a door voxel); each run lies in one
//!    cluster. Runs of one cluster that come within `leak_join` metres of
//!    each other over that cluster's own floor (the straight line between
//!    the two samples never leaves it) are one *walked region*: the walker
//!    was in one room. A correct room or corridor has one walked region; a
//!    cluster with two is two rooms joined by a gap, or one room entered
//!    twice along different paths.
//! 2. [`cut_leaks`]: between two walked regions of one cluster, the
//!    narrowest unwalked cross-section (a minimum vertex cut on the
//!    cluster's floor voxels, by augmenting paths; voxels within
//!    `leak_walk_radius` of the walk cannot be cut) is the gap. If it is at
//!    most `leak_max_gap` metres wide, it is a wall gap: its voxels leave the
//!    cluster, which falls apart into the rooms. If it is wider, the two
//!    regions are one open space entered twice, and they are joined.
//!    Repeated until no cluster holds two walked regions.
//!
//!    Two regions that the walk goes between through a door (one run ends
//!    at a door and the next, on its other side, is in the same cluster:
//!    [`WalkRegions::door_steps`]) are two spaces for certain, and the gap
//!    is cut whatever is over it: that is a glass pane beside a door, a leaf
//!    flat against the wall, the part of a full-height opening the door
//!    barrier did not cover. Between regions with no door step (one space
//!    entered twice, or two rooms each entered from elsewhere), a cut counts
//!    only where it lies in a wall line: most of its voxels have a wall sheet
//!    over them (`leak_min_wall_share`; the lintel over a glass pane or an
//!    unwalked doorway). A narrow stretch of open floor walked twice (a stair
//!    landing, a hall's waist) has none and stays whole.
//!
//! Before that, clusters of one main surface that the walk steps between
//! without crossing a door (over at most `leak_join` of unknown ground) are
//! joined: the walker went through no doorway.
//!
//! Parts of a cluster that no walked region reaches after the cuts (the
//! floor seen through a gap) leave the cluster too: a space is visited.

use std::collections::{HashMap, HashSet, VecDeque};

use crate::grid::{Grid, VoxelKey};
use crate::geom::{UnionFind, sq_dist2d as dist2};
use crate::model::Sample;

use super::{FloorGraph, Surface, Walkable, WalkableParams};

/// What the leak cutting did, and what still looks like a leak afterwards:
/// written to `indoor.dataset.stats` as `leaks`.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LeakReport {
    /// Walked regions found over all clusters before cutting.
    pub regions: usize,
    /// Gaps cut (each a minimum cut of at most `leak_max_gap`).
    pub cuts: usize,
    /// Voxels removed from their cluster by the cuts.
    pub cut_voxels: usize,
    /// Voxels removed because no walked region reaches them any more.
    pub unvisited_voxels: usize,
    /// Pairs of regions found to be one open space (cut wider than `leak_max_gap`).
    pub joined: usize,
    /// Unwalked doorways cut under their lintels ([`super::lintels`]).
    #[serde(default)]
    pub lintel_cuts: usize,
    /// Voxels those cuts removed: the floor under the lintels and the unvisited floor beyond them.
    #[serde(default)]
    pub lintel_voxels: usize,
    /// Doors whose two sides ended in one space: the rooms leak around
    /// them (set after the spaces are built; a warning is logged).
    pub suspect_doors: usize,
    /// Their ids in `indoor.door`.
    pub suspect_door_ids: Vec<i32>,
}

/// A found door as a line on the floor plan (world xy, like the trajectory): the walker passed
/// through it when his path crosses the line within its width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoorLine {
    /// Centre of the opening, xy.
    pub center: [f64; 2],
    /// Unit normal of the wall (the walking direction through it).
    pub normal: [f64; 2],
    /// Half the opening's width, m.
    pub half_width: f64,
}

impl DoorLine {
    /// Does the segment a→b cross the line within the opening (plus `margin` m each side)?
    pub fn crossed_by(&self, a: [f64; 2], b: [f64; 2], margin: f64) -> bool {
        let side = |q: [f64; 2]| (q[0] - self.center[0]) * self.normal[0] + (q[1] - self.center[1]) * self.normal[1];
        let (sa, sb) = (side(a), side(b));
        if sa * sb > 0.0 || sa == sb {
            return false;
        }
        let f = sa / (sa - sb);
        let x = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
        let along = (x[0] - self.center[0]) * -self.normal[1] + (x[1] - self.center[1]) * self.normal[0];
        along.abs() <= self.half_width + margin
    }
}

/// One walked region of a cluster: the trajectory positions (world xy) of
/// its runs, and the runs' numbers in walk order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Region {
    /// Positions, thinned to one per half voxel of walk.
    pub pts: Vec<[f64; 2]>,
    /// The runs it is made of (indices in walk order).
    pub runs: Vec<usize>,
}

/// The walked regions of every cluster, and the *door steps*: pairs of runs
/// (earlier, later) of one cluster that follow each other across a door (the
/// walk from the last position of one to the first of the next crosses a
/// [`DoorLine`]; walking along a door's voxels without going through is
/// none). Two
/// regions joined by a door step are two spaces for certain (the walker went
/// through a door from one into the other), so the gap between them is cut
/// whether or not a wall sheet was found over it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WalkRegions {
    /// Cluster id → its regions.
    pub by_cluster: HashMap<i32, Vec<Region>>,
    /// Runs of one cluster on the two sides of a door.
    pub door_steps: HashSet<(usize, usize)>,
}

impl WalkRegions {
    /// Do regions `a` and `b` follow each other across a door?
    pub fn across_door(&self, a: &Region, b: &Region) -> bool {
        a.runs.iter().any(|&x| b.runs.iter().any(|&y| self.door_steps.contains(&(x.min(y), x.max(y)))))
    }
}

/// The walked regions of each cluster (see the module docs, step 1).
pub fn walk_regions(
    grid: &Grid,
    graph: &FloorGraph,
    labels: &HashMap<VoxelKey, i32>,
    doors: &HashSet<VoxelKey>,
    door_lines: &[DoorLine],
    samples: &[Sample],
    p: &WalkableParams,
) -> WalkRegions {
    // 1. Runs: consecutive samples over one cluster, cut at door voxels.
    let mut runs: Vec<(i32, Vec<[f64; 2]>)> = Vec::new();
    let mut door_steps: HashSet<(usize, usize)> = HashSet::new();
    let mut open: Option<usize> = None;
    // The run before the last door crossed, while no other run has begun.
    let mut before_door: Option<usize> = None;
    let mut last_pos: Option<[f64; 2]> = None;
    for s in samples {
        let floor = match sample_floor(grid, graph, doors, s, p) {
            Footing::Door => {
                if open.is_some() {
                    before_door = open;
                }
                open = None;
                continue;
            }
            Footing::Unknown => None,
            Footing::Floor(f) => Some(f),
        };
        let Some(c) = floor.and_then(|f| labels.get(&f).copied()) else { continue };
        let xy = [s.p[0], s.p[1]];
        match open {
            Some(r) if runs[r].0 == c => {
                // Thin the run to one position per half voxel of walk.
                if last_pos.is_none_or(|q| dist2(q, xy) > (grid.size / 2.0).powi(2)) {
                    runs[r].1.push(xy);
                    last_pos = Some(xy);
                }
            }
            _ => {
                runs.push((c, vec![xy]));
                let r = runs.len() - 1;
                if let Some(b) = before_door.take() {
                    let exit = *runs[b].1.last().expect("a run has a position");
                    if runs[b].0 == c && door_lines.iter().any(|d| d.crossed_by(exit, xy, p.leak_walk_radius)) {
                        door_steps.insert((b, r));
                    }
                }
                open = Some(r);
                last_pos = Some(xy);
            }
        }
    }
    // 2. Runs of one cluster that meet over its floor are one region.
    let mut uf = UnionFind::new(runs.len());
    let cell = p.leak_join.max(grid.size);
    let mut hash: HashMap<(i32, i64, i64), Vec<(usize, [f64; 2])>> = HashMap::new();
    for (r, (c, pts)) in runs.iter().enumerate() {
        for q in pts {
            hash.entry((*c, (q[0] / cell).floor() as i64, (q[1] / cell).floor() as i64)).or_default().push((r, *q));
        }
    }
    let k_of_cluster = cluster_levels(labels);
    for (r, (c, pts)) in runs.iter().enumerate() {
        for q in pts {
            let (ci, cj) = ((q[0] / cell).floor() as i64, (q[1] / cell).floor() as i64);
            for di in -1..=1 {
                for dj in -1..=1 {
                    let Some(list) = hash.get(&(*c, ci + di, cj + dj)) else { continue };
                    for &(o, w) in list {
                        if o == r || uf.find(o) == uf.find(r) || dist2(*q, w) > p.leak_join * p.leak_join {
                            continue;
                        }
                        if segment_over_cluster(grid, graph, labels, *c, &k_of_cluster, *q, w) {
                            uf.union(o, r);
                        }
                    }
                }
            }
        }
    }
    let mut groups: HashMap<usize, (i32, Region)> = HashMap::new();
    for (r, (c, pts)) in runs.into_iter().enumerate() {
        let g = groups.entry(uf.find(r)).or_insert_with(|| (c, Region::default()));
        g.1.pts.extend(pts);
        g.1.runs.push(r);
    }
    let mut by_cluster: HashMap<i32, Vec<Region>> = HashMap::new();
    let mut keys: Vec<usize> = groups.keys().copied().collect();
    keys.sort_unstable();
    for g in keys {
        let (c, region) = groups.remove(&g).expect("key");
        by_cluster.entry(c).or_default().push(region);
    }
    WalkRegions { by_cluster, door_steps }
}

/// Where a trajectory sample stands ([`sample_floor`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Footing {
    /// On (or over) a door voxel: a passage.
    Door,
    /// On this walkable voxel.
    Floor(VoxelKey),
    /// Over no walkable voxel in the seed band (a strip the growth did not reach).
    Unknown,
}

/// The floor under a sample (the highest walkable voxel `seed_min`..`seed_max`
/// below it), or the door it stands in.
fn sample_floor(grid: &Grid, graph: &FloorGraph, doors: &HashSet<VoxelKey>, s: &Sample, p: &WalkableParams) -> Footing {
    let (dmin, dmax) = (grid.voxels(p.seed_min), grid.voxels(p.seed_max));
    let k = grid.key(s.p);
    if on_door(doors, k, dmin, dmax) {
        return Footing::Door;
    }
    match graph.floor_in_column(k.0, k.1, k.2 - dmax, k.2 - dmin) {
        Some(f) => Footing::Floor(f),
        None => Footing::Unknown,
    }
}

/// Is there a door voxel in the seed band under voxel `k` (its floor, if it is one, lies in that band)?
fn on_door(doors: &HashSet<VoxelKey>, k: VoxelKey, dmin: i32, dmax: i32) -> bool {
    (k.2 - dmax..=k.2 - dmin).any(|kk| doors.contains(&(k.0, k.1, kk)))
}

/// The main surface of each cluster (most of its voxels): a small part of
/// another surface merged into it ([`crate::clusters::clusters`]) does not change it.
fn cluster_surfaces(walk: &Walkable, labels: &HashMap<VoxelKey, i32>) -> HashMap<i32, Surface> {
    let mut count: HashMap<(i32, Surface), usize> = HashMap::new();
    for (k, &c) in labels {
        *count.entry((c, walk[k])).or_default() += 1;
    }
    let mut best: HashMap<i32, (usize, Surface)> = HashMap::new();
    let mut keys: Vec<((i32, Surface), usize)> = count.into_iter().collect();
    keys.sort_by_key(|((c, s), n)| (*c, *n, s.as_str()));
    for ((c, s), n) in keys {
        best.insert(c, (n, s));
    }
    best.into_iter().map(|(c, (_, s))| (c, s)).collect()
}

/// Clusters of one surface that the walk steps between without crossing a
/// door are one space (the walker went from one to the other through no
/// doorway: a strip of floor not seen as walkable under a table or a lamp
/// split them): their labels joined. The step counts only when the two
/// clusters are of the same main surface (a floor is not joined to a stair
/// whose foot holds a scrap of floor), the walker crossed at most
/// `leak_join` metres of unknown ground between them, and the straight line
/// between the two samples passes no door voxel (a door the samples
/// straddled is still a door).
fn join_walked_across(
    grid: &Grid,
    graph: &FloorGraph,
    walk: &Walkable,
    labels: &HashMap<VoxelKey, i32>,
    doors: &HashSet<VoxelKey>,
    samples: &[Sample],
    p: &WalkableParams,
) -> HashMap<VoxelKey, i32> {
    let mut ids: Vec<i32> = labels.values().copied().collect::<HashSet<_>>().into_iter().collect();
    ids.sort_unstable();
    let pos: HashMap<i32, usize> = ids.iter().enumerate().map(|(n, c)| (*c, n)).collect();
    let surface = cluster_surfaces(walk, labels);
    let mut uf = UnionFind::new(ids.len());
    let mut last: Option<(i32, &Sample)> = None;
    for s in samples {
        let f = match sample_floor(grid, graph, doors, s, p) {
            Footing::Door => {
                last = None;
                continue;
            }
            Footing::Unknown => continue,
            Footing::Floor(f) => f,
        };
        let Some(&c) = labels.get(&f) else { continue };
        if let Some((c0, s0)) = last {
            let near = dist2([s0.p[0], s0.p[1]], [s.p[0], s.p[1]]) <= p.leak_join * p.leak_join;
            if c0 != c && near && surface[&c0] == surface[&c] && !passes_door(grid, doors, s0, s, p) {
                uf.union(pos[&c0], pos[&c]);
            }
        }
        last = Some((c, s));
    }
    labels.iter().map(|(k, c)| (*k, ids[uf.find(pos[c])])).collect()
}

/// Does the straight line between two samples pass over a door voxel?
fn passes_door(grid: &Grid, doors: &HashSet<VoxelKey>, a: &Sample, b: &Sample, p: &WalkableParams) -> bool {
    let (dmin, dmax) = (grid.voxels(p.seed_min), grid.voxels(p.seed_max));
    let n = ((dist2([a.p[0], a.p[1]], [b.p[0], b.p[1]]).sqrt() / (grid.size / 2.0)).ceil() as usize).max(1);
    (0..=n).any(|t| {
        let f = t as f64 / n as f64;
        let q = [a.p[0] + f * (b.p[0] - a.p[0]), a.p[1] + f * (b.p[1] - a.p[1]), a.p[2] + f * (b.p[2] - a.p[2])];
        on_door(doors, grid.key(q), dmin, dmax)
    })
}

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
    let max_cut = (p.leak_max_gap / grid.size).floor() as usize;
    let radius = (p.leak_walk_radius / grid.size).ceil() as i32;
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
                door_step || share >= p.leak_min_wall_share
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
    (crate::clusters::renumber_by_size(labels), cut_set, report)
}

/// Share of the cut voxels with a wall-sheet voxel over them (within
/// `leak_wall_reach` in xy: the sheet runs along the wall's middle, the cut
/// may follow either face; 0.3–3.5 m up): a gap in a wall has the wall's lintel or head over it
/// (a glass pane, an unwalked doorway, the part of an opening beside a door
/// frame); a narrow stretch of open floor (a landing, a hall's waist) has none.
fn in_wall_line(grid: &Grid, wall: &HashSet<VoxelKey>, cut: impl Iterator<Item = VoxelKey>, p: &WalkableParams) -> f64 {
    let (lo, hi) = (grid.voxels(0.3), grid.voxels(3.5));
    let r = grid.voxels(p.leak_wall_reach).max(1);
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

/// Does the straight line between two positions stay over cluster `c`'s floor?
fn segment_over_cluster(
    grid: &Grid,
    graph: &FloorGraph,
    labels: &HashMap<VoxelKey, i32>,
    c: i32,
    levels: &HashMap<i32, (i32, i32)>,
    a: [f64; 2],
    b: [f64; 2],
) -> bool {
    let Some(&(klo, khi)) = levels.get(&c) else { return false };
    let n = ((dist2(a, b).sqrt() / (grid.size / 2.0)).ceil() as usize).max(1);
    (0..=n).all(|s| {
        let f = s as f64 / n as f64;
        let k = grid.key([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), grid.origin[2]]);
        graph.column(k.0, k.1).iter().any(|&kk| kk >= klo && kk <= khi && labels.get(&(k.0, k.1, kk)) == Some(&c))
    })
}

/// Lowest and highest voxel layer of each cluster.
fn cluster_levels(labels: &HashMap<VoxelKey, i32>) -> HashMap<i32, (i32, i32)> {
    let mut out: HashMap<i32, (i32, i32)> = HashMap::new();
    for (k, &c) in labels {
        let e = out.entry(c).or_insert((k.2, k.2));
        e.0 = e.0.min(k.2);
        e.1 = e.1.max(k.2);
    }
    out
}

/// Connected components of the graph without the `removed` vertices
/// (`usize::MAX` for those).
/// The walked parts of a cluster after a cut: the connected components
/// (`0..n_comps`) that the walk went through, joined where one walked region
/// runs through several of them (the walk went from one to the other without
/// a door: the floor between them was missing, not a wall), but never so that
/// the two regions the cut separated (`a`, `b`) end up in one part.
///
/// `walked_comps[r]` lists the component of each walked voxel of region `r`.
/// Returns each component's part (`None`: no walk went through it) and each
/// region's part (the one holding most of its walked voxels).
fn walked_parts(n_comps: usize, walked_comps: &[Vec<usize>], a: usize, b: usize) -> (Vec<Option<usize>>, Vec<Option<usize>>) {
    let mut uf = UnionFind::new(n_comps);
    // Side of each root: 1 holds region a, 2 holds region b, 0 neither.
    let mut side = vec![0u8; n_comps];
    let order = [a, b].into_iter().chain((0..walked_comps.len()).filter(|&r| r != a && r != b));
    for r in order {
        let Some(&first) = walked_comps.get(r).and_then(|w| w.first()) else { continue };
        for &comp in &walked_comps[r] {
            let (x, y) = (uf.find(first), uf.find(comp));
            if x == y || (side[x] | side[y]) == 3 {
                continue;
            }
            let s = side[x] | side[y];
            uf.union(x, y);
            let root = uf.find(x);
            side[root] = s;
        }
        let root = uf.find(first);
        if r == a {
            side[root] |= 1;
        } else if r == b {
            side[root] |= 2;
        }
    }
    let mut touched = vec![false; n_comps];
    for w in walked_comps {
        for &comp in w {
            touched[comp] = true;
        }
    }
    let part_of_comp: Vec<Option<usize>> = (0..n_comps).map(|comp| touched[comp].then(|| uf.find(comp))).collect();
    let part_of_region = walked_comps
        .iter()
        .map(|w| {
            let mut count: HashMap<usize, usize> = HashMap::new();
            for &comp in w {
                *count.entry(uf.find(comp)).or_default() += 1;
            }
            count.into_iter().max_by_key(|&(part, n)| (n, std::cmp::Reverse(part))).map(|(part, _)| part)
        })
        .collect();
    (part_of_comp, part_of_region)
}

fn components(n: usize, nbrs: &dyn Fn(usize) -> Vec<usize>, removed: &HashSet<usize>) -> Vec<usize> {
    let mut comp = vec![usize::MAX; n];
    let mut next = 0;
    for s in 0..n {
        if comp[s] != usize::MAX || removed.contains(&s) {
            continue;
        }
        comp[s] = next;
        let mut q = VecDeque::from([s]);
        while let Some(v) = q.pop_front() {
            for w in nbrs(v) {
                if comp[w] == usize::MAX && !removed.contains(&w) {
                    comp[w] = next;
                    q.push_back(w);
                }
            }
        }
        next += 1;
    }
    comp
}

/// A minimum vertex cut between the `source` and `sink` vertex sets of a
/// graph, where `protected` vertices cannot be cut: `Some(cut)` when one of at
/// most `limit` vertices exists, else `None`. Augmenting paths (Edmonds–Karp)
/// on the split graph (each vertex an in→out arc of capacity 1, or unbounded
/// when protected), stopped as soon as the flow exceeds `limit`.
///
/// # Examples
/// ```
/// use indoorload::walkable::leaks::min_vertex_cut;
/// // a path 0-1-2-3-4: one vertex separates 0 from 4.
/// let nb = |v: usize| -> Vec<usize> { [v.wrapping_sub(1), v + 1].into_iter().filter(|&w| w < 5).collect() };
/// let cut = min_vertex_cut(5, &nb, &[0], &[4], &[true, false, true, false, true], 3).unwrap();
/// assert_eq!(cut.len(), 1);
/// assert!(cut[0] == 1 || cut[0] == 3);
/// ```
pub fn min_vertex_cut(
    n: usize,
    nbrs: &dyn Fn(usize) -> Vec<usize>,
    source: &[usize],
    sink: &[usize],
    protected: &[bool],
    limit: usize,
) -> Option<Vec<usize>> {
    const INF: i32 = i32::MAX / 4;
    let is_sink: HashSet<usize> = sink.iter().copied().collect();
    if source.iter().any(|s| is_sink.contains(s)) {
        return None;
    }
    // Nodes: 2v = v_in, 2v+1 = v_out, 2n = S, 2n+1 = T.
    let (s_node, t_node) = (2 * n, 2 * n + 1);
    let mut g = FlowGraph::new(2 * n + 2);
    for v in 0..n {
        g.add(2 * v, 2 * v + 1, if protected[v] { INF } else { 1 });
        for w in nbrs(v) {
            g.add(2 * v + 1, 2 * w, INF);
        }
    }
    for &s in source {
        g.add(s_node, 2 * s, INF);
    }
    for &t in sink {
        g.add(2 * t + 1, t_node, INF);
    }
    let mut flow = 0usize;
    while g.augment(s_node, t_node) {
        flow += 1;
        if flow > limit {
            return None;
        }
    }
    // The cut: vertices whose in-node is reachable in the residual graph and whose out-node is not.
    let reach = g.reachable(s_node);
    let cut: Vec<usize> = (0..n).filter(|&v| reach[2 * v] && !reach[2 * v + 1]).collect();
    Some(cut)
}

/// A residual graph for unit augmenting paths.
struct FlowGraph {
    head: Vec<usize>,
    to: Vec<usize>,
    cap: Vec<i32>,
    next: Vec<usize>,
}

impl FlowGraph {
    const NONE: usize = usize::MAX;

    fn new(n: usize) -> Self {
        Self { head: vec![Self::NONE; n], to: Vec::new(), cap: Vec::new(), next: Vec::new() }
    }

    fn add(&mut self, a: usize, b: usize, c: i32) {
        for (x, y, cc) in [(a, b, c), (b, a, 0)] {
            self.to.push(y);
            self.cap.push(cc);
            self.next.push(self.head[x]);
            self.head[x] = self.to.len() - 1;
        }
    }

    /// Push one unit along a shortest path with spare capacity; false when none.
    fn augment(&mut self, s: usize, t: usize) -> bool {
        let mut via = vec![Self::NONE; self.head.len()];
        let mut seen = vec![false; self.head.len()];
        seen[s] = true;
        let mut q = VecDeque::from([s]);
        while let Some(x) = q.pop_front() {
            if x == t {
                break;
            }
            let mut e = self.head[x];
            while e != Self::NONE {
                let y = self.to[e];
                if self.cap[e] > 0 && !seen[y] {
                    seen[y] = true;
                    via[y] = e;
                    q.push_back(y);
                }
                e = self.next[e];
            }
        }
        if !seen[t] {
            return false;
        }
        let mut x = t;
        while x != s {
            let e = via[x];
            self.cap[e] -= 1;
            self.cap[e ^ 1] += 1;
            x = self.to[e ^ 1];
        }
        true
    }

    fn reachable(&self, s: usize) -> Vec<bool> {
        let mut seen = vec![false; self.head.len()];
        seen[s] = true;
        let mut q = VecDeque::from([s]);
        while let Some(x) = q.pop_front() {
            let mut e = self.head[x];
            while e != Self::NONE {
                let y = self.to[e];
                if self.cap[e] > 0 && !seen[y] {
                    seen[y] = true;
                    q.push_back(y);
                }
                e = self.next[e];
            }
        }
        seen
    }
}



#[cfg(test)]
mod test {
    use super::*;

    fn grid() -> Grid {
        Grid::new([0.0; 3], 0.1)
    }

    #[test]
    fn a_walked_region_keeps_the_parts_it_runs_through_together_but_never_the_two_cut_apart() {
        // Components 0..5: region 0 (a) walks through 0 and 2 (the floor between them was not seen),
        // region 1 (b) is in 1, region 2 runs from 2 into 1 (would rejoin a and b), region 3 is in 3,
        // nobody walked component 4.
        let walked = vec![vec![0, 0, 2, 2, 2], vec![1, 1], vec![2, 1, 1, 1], vec![3]];
        let (comp, region) = walked_parts(5, &walked, 0, 1);
        assert_eq!(comp[0], comp[2], "one walk, no door between: one part");
        assert_ne!(comp[0], comp[1], "the cut stays a cut");
        assert!(comp[3].is_some() && comp[3] != comp[0] && comp[3] != comp[1]);
        assert_eq!(comp[4], None, "an unwalked component is not a space");
        assert_eq!(region[0], comp[0]);
        assert_eq!(region[1], comp[1]);
        assert_eq!(region[2], comp[1], "a region goes to the part holding most of its walk");
        assert_eq!(region[3], comp[3]);
    }

    /// Two 3 m rooms side by side (i < 30 and i > 30), a wall at i = 30 with
    /// a walked door at j in 10..19 and an unwalked 1 m gap (glass) at j in 30..40,
    /// floor continuous under both; the door's voxels are barriers.
    fn two_rooms() -> (Walkable, HashSet<VoxelKey>) {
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
    fn door_line() -> DoorLine {
        DoorLine { center: [3.05, 1.45], normal: [1.0, 0.0], half_width: 0.5 }
    }

    /// A walk along `pts` (x, y) at 1.3 m, a sample every 2 cm.
    fn walk_along(pts: &[[f64; 2]]) -> Vec<Sample> {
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

    fn labels_without(walk: &Walkable, doors: &HashSet<VoxelKey>) -> HashMap<VoxelKey, i32> {
        walk.keys().filter(|k| !doors.contains(k)).map(|k| (*k, 1)).collect()
    }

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
        // A 1 m wide corridor (narrower than leak_max_gap) walked end to end in one run: nothing to cut.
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
    fn a_floor_is_not_joined_to_a_stair_whose_foot_holds_a_scrap_of_floor() {
        // A floor cluster (i < 20) and a stair cluster (i >= 20) whose first
        // column is floor (merged into the stair as a small part); the walk
        // steps from the floor onto the scrap and up the stair.
        let mut walk = Walkable::new();
        let mut labels = HashMap::new();
        for i in 0..40 {
            for j in 0..10 {
                let (surf, c) = match i {
                    0..20 => (Surface::Floor, 1),
                    20 => (Surface::Floor, 2),
                    _ => (Surface::Stair, 2),
                };
                walk.insert((i, j, 0), surf);
                labels.insert((i, j, 0), c);
            }
        }
        let graph = FloorGraph::new(&grid(), &walk, &WalkableParams::default());
        let traj = walk_along(&[[0.5, 0.5], [3.5, 0.5]]);
        let out = join_walked_across(&grid(), &graph, &walk, &labels, &HashSet::new(), &traj, &WalkableParams::default());
        assert_ne!(out[&(5, 5, 0)], out[&(30, 5, 0)], "floor and stair stay apart");
        // Two floor clusters the walk steps between are joined.
        let floors: Walkable = walk.keys().map(|k| (*k, Surface::Floor)).collect();
        let graph = FloorGraph::new(&grid(), &floors, &WalkableParams::default());
        let out = join_walked_across(&grid(), &graph, &floors, &labels, &HashSet::new(), &traj, &WalkableParams::default());
        assert_eq!(out[&(5, 5, 0)], out[&(30, 5, 0)]);
        // ... but not across a door voxel the samples straddle.
        let door: HashSet<VoxelKey> = (0..10).map(|j| (20, j, 0)).collect();
        let out = join_walked_across(&grid(), &graph, &floors, &labels, &door, &traj, &WalkableParams::default());
        assert_ne!(out[&(5, 5, 0)], out[&(30, 5, 0)]);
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
        let line = DoorLine { center: [4.6, 1.2], normal: [0.0, 1.0], half_width: 0.6 };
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
