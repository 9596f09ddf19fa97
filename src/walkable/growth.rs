//! Growing the walkable floor from the seeds (thesis §2.2.2 after Staats
//! 2017): breadth first over neighbouring top voxels, 4- or 8-connected in
//! xy, at most `max_step` up or down, within a height band of the seed.

use std::collections::{HashMap, VecDeque};

use super::{Occupancy, Surface, WalkableParams, ramps};
use crate::grid::{Grid, VoxelKey};

/// The walkable floor: voxel → surface.
pub type Walkable = HashMap<VoxelKey, Surface>;

/// The xy offsets of a column's neighbours for a connectivity of 4 or 8.
pub(super) fn neighbours(connectivity: u8) -> &'static [(i32, i32)] {
    const N4: [(i32, i32); 4] = [(1, 0), (-1, 0), (0, 1), (0, -1)];
    const N8: [(i32, i32); 8] = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)];
    if connectivity == 8 { &N8 } else { &N4 }
}

/// Grow the walkable floor from the seeds (breadth first, so each voxel
/// takes the surface of its nearest seed, except that a slope's surface
/// stays on the walked incline: [`ramps`](super::ramps)). In each neighbouring column the
/// top voxel nearest in height within `max_step` is the next step.
pub fn grow(grid: &Grid, occ: &Occupancy, seeds: &[(VoxelKey, Surface)], p: &WalkableParams) -> Walkable {
    let step = ((p.max_step / grid.size).round() as i32).max(1);
    let band = |s: Surface| match s {
        Surface::Floor => (p.floor_band / grid.size).floor() as i32,
        _ => (p.max_rise / grid.size).floor() as i32,
    };
    let ramps = ramps::walked_ramps(grid, seeds);
    let mut out: Walkable = HashMap::new();
    // The height of the seed each voxel grew from.
    let mut origin: HashMap<VoxelKey, i32> = HashMap::new();
    let mut queue = VecDeque::new();
    for &(v, s) in seeds {
        if let std::collections::hash_map::Entry::Vacant(e) = out.entry(v) {
            e.insert(s);
            origin.insert(v, v.2);
            queue.push_back(v);
        }
    }
    while let Some(v) = queue.pop_front() {
        let (s, o) = (out[&v], origin[&v]);
        for &(di, dj) in neighbours(p.connectivity) {
            let (i, j) = (v.0 + di, v.1 + dj);
            let next = (0..=step)
                .flat_map(|d| if d == 0 { vec![0] } else { vec![d, -d] })
                .map(|d| (i, j, v.2 + d))
                .find(|&n| occ.is_top(n) && (n.2 - o).abs() <= band(s));
            if let Some(n) = next {
                if let std::collections::hash_map::Entry::Vacant(e) = out.entry(n) {
                    // Off the walked incline a slope's growth goes on as level floor.
                    let (s, o) = if s == Surface::Slope && !ramps::on_a_ramp(&ramps, grid, n, p) { (Surface::Floor, n.2) } else { (s, o) };
                    e.insert(s);
                    origin.insert(n, o);
                    queue.push_back(n);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod test {
    use std::collections::HashSet;

    use super::*;
    use crate::walkable::fixtures::{grid, room};

    #[test]
    fn a_diagonal_thin_wall_does_not_leak_with_4_connectivity() {
        let g = grid();
        let p = WalkableParams::default();
        // A one-voxel diagonal wall i == j splits the square.
        let occ = Occupancy::new(room(20, 20, |i, j| i == j), &g, &p);
        let sd = vec![((15, 2, 0), Surface::Floor)];
        let w = grow(&g, &occ, &sd, &p);
        assert!(!w.contains_key(&(2, 15, 0)));
        let p8 = WalkableParams { connectivity: 8, ..p };
        assert!(grow(&g, &occ, &sd, &p8).contains_key(&(2, 15, 0)));
    }

    #[test]
    fn furniture_tops_are_not_walkable_but_the_floor_under_a_table_is() {
        let g = grid();
        let p = WalkableParams::default();
        let mut s = room(20, 20, |_, _| false);
        // A cabinet 5..8 × 5..8 up to 0.8 m; a table top at 0.75 m over 12..16 × 12..16.
        for i in 5..8 {
            for j in 5..8 {
                for k in 1..8 {
                    s.insert((i, j, k));
                }
            }
        }
        for i in 12..16 {
            for j in 12..16 {
                s.insert((i, j, 7));
            }
        }
        let occ = Occupancy::new(s, &g, &p);
        let w = grow(&g, &occ, &[((1, 1, 0), Surface::Floor)], &p);
        assert!(!w.contains_key(&(6, 6, 7)));
        assert!(w.contains_key(&(14, 14, 0)));
        assert!(!w.keys().any(|k| k.2 > 0));
    }

    #[test]
    fn growth_does_not_climb_a_wall_with_gaps() {
        let g = grid();
        let p = WalkableParams::default();
        // A wall at i = 10 whose points have a gap every other voxel, staggered by column: a ladder of top voxels.
        let mut s = room(20, 20, |_, _| false);
        for j in 0..20 {
            for k in 1..26 {
                if (k + j) % 3 != 0 {
                    s.insert((10, j, k));
                }
            }
        }
        for i in 0..20 {
            for j in 0..20 {
                s.insert((i, j, 26));
            }
        }
        let occ = Occupancy::new(s, &g, &p);
        let w = grow(&g, &occ, &[((2, 2, 0), Surface::Floor)], &p);
        assert!(w.contains_key(&(15, 15, 0)) || w.contains_key(&(5, 15, 0)));
        assert!(!w.keys().any(|k| k.2 > 5), "climbed to {:?}", w.keys().map(|k| k.2).max());
        // Nor is the wall itself walkable anywhere, so it separates the two sides.
        assert!(!w.keys().any(|k| k.0 == 10), "{:?}", w.keys().filter(|k| k.0 == 10).collect::<Vec<_>>());
        assert!(!(w.contains_key(&(15, 15, 0)) && w.contains_key(&(5, 15, 0))));
    }

    #[test]
    fn a_floor_does_not_grow_onto_the_ceiling_below_at_a_stairwell() {
        let g = grid();
        let p = WalkableParams::default();
        // Upper floor at k = 30 over i < 10, open stairwell at i >= 10; the ceiling below at k = 27 everywhere.
        let mut s = HashSet::new();
        for i in 0..20 {
            for j in 0..10 {
                s.insert((i, j, 27));
                if i < 10 {
                    s.insert((i, j, 30));
                }
            }
        }
        let occ = Occupancy::new(s, &g, &p);
        let w = grow(&g, &occ, &[((2, 2, 30), Surface::Floor)], &p);
        assert!(w.contains_key(&(9, 5, 30)));
        assert!(!w.keys().any(|k| k.2 == 27), "grew onto the ceiling below");
    }
}
