//! Walked regions (step 1 of [`super`]): the trajectory cut into runs at
//! the doors, and the runs of one cluster that meet over its floor joined.

use std::collections::{HashMap, HashSet};

use crate::model::DoorLine;
use crate::geom::{UnionFind, sq_dist2d as dist2};
use crate::grid::{Grid, VoxelKey};
use crate::model::Sample;
use crate::walkable::{FloorGraph, WalkableParams};

/// Positions along a step of the walk are looked at every half voxel (this
/// many per voxel), and a run is thinned to one position per half voxel:
/// finer than the grid, so no column is skipped.
pub(super) const SAMPLES_PER_VOXEL: f64 = 2.0;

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
                if last_pos.is_none_or(|q| dist2(q, xy) > (grid.size / SAMPLES_PER_VOXEL).powi(2)) {
                    runs[r].1.push(xy);
                    last_pos = Some(xy);
                }
            }
            _ => {
                runs.push((c, vec![xy]));
                let r = runs.len() - 1;
                if let Some(b) = before_door.take() {
                    let exit = *runs[b].1.last().expect("a run has a position");
                    if runs[b].0 == c && door_lines.iter().any(|d| d.crossed_by(exit, xy, p.leak.walk_radius)) {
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
    let cell = p.leak.join.max(grid.size);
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
                        if o == r || uf.find(o) == uf.find(r) || dist2(*q, w) > p.leak.join * p.leak.join {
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
pub(super) enum Footing {
    /// On (or over) a door voxel: a passage.
    Door,
    /// On this walkable voxel.
    Floor(VoxelKey),
    /// Over no walkable voxel in the seed band (a strip the growth did not reach).
    Unknown,
}

/// The floor under a sample (the highest walkable voxel `seed.min`..`seed.max`
/// below it), or the door it stands in.
pub(super) fn sample_floor(grid: &Grid, graph: &FloorGraph, doors: &HashSet<VoxelKey>, s: &Sample, p: &WalkableParams) -> Footing {
    let (dmin, dmax) = (grid.voxels(p.seed.min), grid.voxels(p.seed.max));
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
pub(super) fn on_door(doors: &HashSet<VoxelKey>, k: VoxelKey, dmin: i32, dmax: i32) -> bool {
    (k.2 - dmax..=k.2 - dmin).any(|kk| doors.contains(&(k.0, k.1, kk)))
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
    let n = ((dist2(a, b).sqrt() / (grid.size / SAMPLES_PER_VOXEL)).ceil() as usize).max(1);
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
