//! Connected parts of the walkable floor with door voxels as barriers, one
//! surface each (thesis §4.3.1); parts smaller than `min_cluster_area` join
//! the neighbour they share most boundary with.

use std::collections::{HashMap, HashSet, VecDeque};

use super::renumber_by_size;
use crate::walkable::{FloorGraph, Walkable, WalkableParams};
use crate::grid::{Grid, VoxelKey};

/// Connected parts of the walkable floor, door voxels excluded, one surface
/// each; small parts merged into the neighbour they touch most. Returns
/// voxel → cluster id (1-based, ordered by size, largest first).
pub fn clusters(grid: &Grid, walk: &Walkable, doors: &HashSet<VoxelKey>, p: &WalkableParams) -> HashMap<VoxelKey, i32> {
    let graph = FloorGraph::new(grid, walk, p);
    let nb = |v: VoxelKey| graph.neighbours(v);
    let mut label: HashMap<VoxelKey, i32> = HashMap::new();
    let mut sizes: Vec<usize> = vec![0];
    let mut keys: Vec<&VoxelKey> = walk.keys().collect();
    keys.sort_unstable();
    for &start in &keys {
        if doors.contains(start) || label.contains_key(start) {
            continue;
        }
        let id = sizes.len() as i32;
        let surf = walk[start];
        let mut q = VecDeque::from([*start]);
        label.insert(*start, id);
        let mut n = 0;
        while let Some(v) = q.pop_front() {
            n += 1;
            for w in nb(v) {
                if !doors.contains(&w) && walk[&w] == surf && !label.contains_key(&w) {
                    label.insert(w, id);
                    q.push_back(w);
                }
            }
        }
        sizes.push(n);
    }
    // Small parts join the neighbour (same surface or not, never across a door) they touch most.
    let min_vox = (p.min_cluster_area / (grid.size * grid.size)).ceil() as usize;
    let mut order: Vec<i32> = (1..sizes.len() as i32).collect();
    order.sort_by_key(|&c| sizes[c as usize]);
    let mut members: HashMap<i32, Vec<VoxelKey>> = HashMap::new();
    for (k, &c) in &label {
        members.entry(c).or_default().push(*k);
    }
    for c in order {
        if sizes[c as usize] >= min_vox {
            continue;
        }
        let Some(vs) = members.get(&c).cloned() else { continue };
        let mut touch: HashMap<i32, usize> = HashMap::new();
        for &v in &vs {
            for w in nb(v) {
                if let Some(&o) = label.get(&w) {
                    if o != c {
                        *touch.entry(o).or_default() += 1;
                    }
                }
            }
        }
        let target = touch.into_iter().max_by_key(|&(o, n)| (n, -o)).map(|(o, _)| o);
        for v in &vs {
            match target {
                Some(t) => {
                    label.insert(*v, t);
                }
                None => {
                    label.remove(v);
                }
            }
        }
        if let Some(t) = target {
            sizes[t as usize] += vs.len();
            members.entry(t).or_default().extend(vs);
        }
        sizes[c as usize] = 0;
        members.remove(&c);
    }
    renumber_by_size(label)
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::walkable::fixtures::{grid, room, walk_line};
    use crate::walkable::{Occupancy, classify_trajectory, grow, seeds};

    #[test]
    fn growth_stops_at_walls_and_clusters_split_at_doors() {
        let g = grid();
        let p = WalkableParams::default();
        // Two rooms 0..40 × 0..20 split by a wall at i = 20 with a door j in 8..12.
        let occ = Occupancy::new(room(41, 21, |i, j| i == 20 && !(8..12).contains(&j)), &g, &p);
        let traj = walk_line([0.5, 1.0, 1.3], [3.5, 1.0, 1.3], 50);
        let surf = classify_trajectory(&traj, &p);
        let sd = seeds(&g, &occ, &traj, &surf, &p);
        assert!(!sd.is_empty());
        let w = grow(&g, &occ, &sd, &p);
        // Both rooms are reached through the door; the wall is not walkable.
        assert!(w.contains_key(&(30, 15, 0)));
        assert!(!w.keys().any(|k| k.0 == 20 && !(8..12).contains(&k.1)));
        let doors: HashSet<VoxelKey> = (8..12).map(|j| (20, j, 0)).collect();
        let c = clusters(&g, &w, &doors, &p);
        assert_ne!(c[&(5, 5, 0)], c[&(30, 5, 0)]);
        assert!(!c.contains_key(&(20, 9, 0)));
        // Without the door barrier they are one.
        let c1 = clusters(&g, &w, &HashSet::new(), &p);
        assert_eq!(c1[&(5, 5, 0)], c1[&(30, 5, 0)]);
    }
}
