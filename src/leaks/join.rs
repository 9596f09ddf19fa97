//! Clusters the walk steps between without crossing a door are one space
//! (done before the leak cuts, [`super`]).

use std::collections::{HashMap, HashSet};

use super::regions::{Footing, on_door, sample_floor, SAMPLES_PER_VOXEL};
use crate::geom::{UnionFind, sq_dist2d as dist2};
use crate::grid::{Grid, VoxelKey};
use crate::model::Sample;
use crate::walkable::{FloorGraph, Surface, Walkable, WalkableParams};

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
/// `leak.join` metres of unknown ground between them, and the straight line
/// between the two samples passes no door voxel (a door the samples
/// straddled is still a door).
pub(super) fn join_walked_across(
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
            let near = dist2([s0.p[0], s0.p[1]], [s.p[0], s.p[1]]) <= p.leak.join * p.leak.join;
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
    let (dmin, dmax) = (grid.voxels(p.seed.min), grid.voxels(p.seed.max));
    let n = ((dist2([a.p[0], a.p[1]], [b.p[0], b.p[1]]).sqrt() / (grid.size / SAMPLES_PER_VOXEL)).ceil() as usize).max(1);
    (0..=n).any(|t| {
        let f = t as f64 / n as f64;
        let q = [a.p[0] + f * (b.p[0] - a.p[0]), a.p[1] + f * (b.p[1] - a.p[1]), a.p[2] + f * (b.p[2] - a.p[2])];
        on_door(doors, grid.key(q), dmin, dmax)
    })
}

#[cfg(test)]
mod test {
    use super::*;
    use super::super::fixtures::walk_along;
    use crate::walkable::fixtures::grid;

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
}
