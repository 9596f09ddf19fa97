//! Walkable voxels grown from the trajectory (thesis §2.2.2 after Staats
//! 2017; dynamic objects §5.2.1; clusters §4.3.1).
//!
//! # Method
//! 1. [`classify_trajectory`]: each trajectory sample is on a `floor`, a
//!    `stair` or a `slope`, from the angle of the walk over a short window
//!    (stairs are steep, ramps gentle, floors flat).
//! 2. [`dynamic_voxels`]: a voxel seen only during one short time window,
//!    while another pass of the scanner had a clear line of sight to it,
//!    held a moving object (a person) and is ignored ([`dynamic`]).
//! 3. [`grow`]: the top surface voxels under the trajectory are seeds; the
//!    walkable floor grows over neighbouring top voxels (4- or
//!    8-connectivity in xy, at most `max_step` up or down), each voxel taking
//!    the surface of the seed it was reached from. A top voxel is an occupied
//!    voxel with `clearance` metres free above it, so walls, furniture sides
//!    and risers stop the growth while floors under tables still count.
//!    A voxel reached from a slope seed stays slope only on the walked
//!    incline ([`ramps`]); off it the growth goes on as floor.
//! 4. [`clusters`]: connected parts of the walkable floor with door voxels
//!    as barriers and one surface each; parts smaller than
//!    `min_cluster_area` join the neighbour they share most boundary with.
//!
//! 4-connectivity is the default, not the thesis's 8: a thin wall that is
//! not aligned with the grid leaves diagonal gaps through which an
//! 8-connected growth leaks into the next room.

use std::collections::{HashMap, HashSet, VecDeque};

use serde::{Deserialize, Serialize};

use crate::geom::hdist;
use crate::grid::{Grid, VoxelKey};
use crate::model::Sample;
use crate::voxel::VoxelStat;

pub mod dynamic;
mod params;
pub mod leaks;
pub mod lintels;
pub mod ramps;
pub mod stair_ends;

pub use dynamic::dynamic_voxels;
/// Parameters of the walkable-space stage.
pub use params::WalkableParams;

pub use stair_ends::{StairEnd, stair_ends};

/// What a walker stands on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Surface {
    /// Level floor.
    Floor,
    /// A flight of steps.
    Stair,
    /// A ramp.
    Slope,
}

impl Surface {
    /// The contract's name.
    pub fn as_str(self) -> &'static str {
        match self {
            Surface::Floor => "floor",
            Surface::Stair => "stair",
            Surface::Slope => "slope",
        }
    }
}


/// The surface under every trajectory sample, from the walk's angle over
/// `angle_window` metres of horizontal walk centred on the sample; stretches
/// of stair/slope shorter than `min_run` become floor, and a walker standing
/// still keeps the surface he was on.
pub fn classify_trajectory(samples: &[Sample], p: &WalkableParams) -> Vec<Surface> {
    let n = samples.len();
    let mut out = vec![Surface::Floor; n];
    if n < 2 {
        return out;
    }
    // Cumulative horizontal distance along the walk.
    let mut s = vec![0.0; n];
    for i in 1..n {
        s[i] = s[i - 1] + hdist(samples[i - 1].p, samples[i].p);
    }
    let half = p.angle_window / 2.0;
    let (tan_stair, tan_slope) = (p.stair_angle_deg.to_radians().tan(), p.slope_angle_deg.to_radians().tan());
    let (mut lo, mut hi) = (0usize, 0usize);
    for i in 0..n {
        while s[i] - s[lo] > half {
            lo += 1;
        }
        while hi + 1 < n && s[hi + 1] - s[i] <= half {
            hi += 1;
        }
        let h = s[hi] - s[lo];
        if h < half {
            out[i] = if i > 0 { out[i - 1] } else { Surface::Floor };
            continue;
        }
        let g = (samples[hi].p[2] - samples[lo].p[2]).abs() / h;
        out[i] = if g > tan_stair {
            Surface::Stair
        } else if g > tan_slope {
            Surface::Slope
        } else {
            Surface::Floor
        };
    }
    // Drop short runs of stair/slope.
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && out[j + 1] == out[i] {
            j += 1;
        }
        if out[i] != Surface::Floor && s[j] - s[i] < p.min_run {
            for o in &mut out[i..=j] {
                *o = Surface::Floor;
            }
        }
        i = j + 1;
    }
    out
}


/// Voxels seen only from below: the scanner was lower than the voxel both
/// when it first and when it last saw it. Such a voxel is a ceiling (or the
/// underside of a table or stair), never a walking surface: without this a
/// floor grows onto the ceiling of the storey below at a stairwell's edge.
/// Voxels without times are never excluded.
pub fn seen_from_below(grid: &Grid, voxels: &[(VoxelKey, VoxelStat)], samples: &[Sample]) -> HashSet<VoxelKey> {
    let z_at = |t: f64| -> Option<f64> {
        if samples.is_empty() || !t.is_finite() {
            return None;
        }
        let i = samples.partition_point(|s| s.t < t).min(samples.len() - 1);
        Some(samples[i].p[2])
    };
    voxels
        .iter()
        .filter(|(k, st)| {
            let z = grid.center(*k)[2];
            matches!((z_at(st.t_first), z_at(st.t_last)), (Some(a), Some(b)) if a < z && b < z)
        })
        .map(|(k, _)| *k)
        .collect()
}

/// The walkable floor: voxel → surface.
pub type Walkable = HashMap<VoxelKey, Surface>;

/// Occupied voxels that a walker could stand on.
#[derive(Debug, Clone)]
pub struct Occupancy {
    occupied: HashSet<VoxelKey>,
    below: HashSet<VoxelKey>,
    clear: i32,
    headroom: i32,
    max_filled: i32,
}

impl Occupancy {
    /// From the occupied voxels (dynamic ones removed) and the clearance.
    pub fn new(occupied: HashSet<VoxelKey>, grid: &Grid, p: &WalkableParams) -> Self {
        let headroom = grid.voxels(p.headroom).max(1);
        Self { occupied, below: HashSet::new(), clear: grid.voxels(p.clearance).max(1), headroom, max_filled: (p.max_fill * headroom as f64).floor() as i32 }
    }

    /// Voxels that cannot be walking surfaces however free above ([`seen_from_below`]).
    pub fn with_not_floor(mut self, below: HashSet<VoxelKey>) -> Self {
        self.below = below;
        self
    }

    /// Is the voxel occupied?
    pub fn occupied(&self, k: VoxelKey) -> bool {
        self.occupied.contains(&k)
    }

    /// An occupied voxel with `clearance` free above it and a mostly free
    /// headroom (at most `max_fill` of it occupied).
    pub fn is_top(&self, k: VoxelKey) -> bool {
        self.occupied(k)
            && !self.below.contains(&k)
            && (1..=self.clear).all(|d| !self.occupied((k.0, k.1, k.2 + d)))
            && (self.clear + 1..=self.headroom).filter(|d| self.occupied((k.0, k.1, k.2 + d))).count() as i32 <= self.max_filled
    }

    /// The voxels.
    pub fn set(&self) -> &HashSet<VoxelKey> {
        &self.occupied
    }
}

/// The highest top voxel in column (i, j) between heights `k_hi` (incl.) and `k_lo` (incl.).
pub fn top_in_column(occ: &Occupancy, i: i32, j: i32, k_hi: i32, k_lo: i32) -> Option<VoxelKey> {
    (k_lo..=k_hi).rev().map(|k| (i, j, k)).find(|&v| occ.is_top(v))
}

/// Seeds: the floor under each trajectory sample, with the sample's surface.
pub fn seeds(grid: &Grid, occ: &Occupancy, samples: &[Sample], surfaces: &[Surface], p: &WalkableParams) -> Vec<(VoxelKey, Surface)> {
    let (dmin, dmax) = (grid.voxels(p.seed_min), grid.voxels(p.seed_max));
    let mut out = Vec::new();
    let mut last: Option<VoxelKey> = None;
    for (s, &surf) in samples.iter().zip(surfaces) {
        let k = grid.key(s.p);
        if last == Some(k) {
            continue;
        }
        last = Some(k);
        if let Some(v) = top_in_column(occ, k.0, k.1, k.2 - dmin, k.2 - dmax) {
            out.push((v, surf));
        }
    }
    out
}

fn neighbours(connectivity: u8) -> &'static [(i32, i32)] {
    const N4: [(i32, i32); 4] = [(1, 0), (-1, 0), (0, 1), (0, -1)];
    const N8: [(i32, i32); 8] = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)];
    if connectivity == 8 { &N8 } else { &N4 }
}

/// Grow the walkable floor from the seeds (breadth first, so each voxel
/// takes the surface of its nearest seed, except that a slope's surface
/// stays on the walked incline: [`ramps`]). In each neighbouring column the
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

/// The walkable floor as a graph: voxels joined to their xy neighbours
/// (4- or 8-connected) that differ by at most one voxel in height on a floor
/// (a floor is level: a raised stage beside it is another space) and by up
/// to a step on stairs and slopes.
#[derive(Debug, Clone)]
pub struct FloorGraph<'a> {
    walk: &'a Walkable,
    by_col: HashMap<(i32, i32), Vec<i32>>,
    step: i32,
    connectivity: u8,
}

impl<'a> FloorGraph<'a> {
    /// Index the walkable voxels by column.
    pub fn new(grid: &Grid, walk: &'a Walkable, p: &WalkableParams) -> Self {
        let mut by_col: HashMap<(i32, i32), Vec<i32>> = HashMap::new();
        for k in walk.keys() {
            by_col.entry((k.0, k.1)).or_default().push(k.2);
        }
        for ks in by_col.values_mut() {
            ks.sort_unstable();
        }
        Self { walk, by_col, step: ((p.max_step / grid.size).round() as i32).max(1), connectivity: p.connectivity }
    }

    /// Heights of the walkable voxels in column (i, j), lowest first.
    pub fn column(&self, i: i32, j: i32) -> &[i32] {
        self.by_col.get(&(i, j)).map_or(&[], Vec::as_slice)
    }

    /// The highest walkable voxel in column (i, j) with height in `lo..=hi`.
    pub fn floor_in_column(&self, i: i32, j: i32, lo: i32, hi: i32) -> Option<VoxelKey> {
        self.column(i, j).iter().rev().find(|&&k| k >= lo && k <= hi).map(|&k| (i, j, k))
    }

    /// Walkable neighbours of walkable voxel `v`.
    pub fn neighbours(&self, v: VoxelKey) -> Vec<VoxelKey> {
        let lim = if self.walk[&v] == Surface::Floor { 1 } else { self.step };
        let mut r = Vec::new();
        for &(di, dj) in neighbours(self.connectivity) {
            for &k in self.column(v.0 + di, v.1 + dj) {
                if (k - v.2).abs() <= lim {
                    r.push((v.0 + di, v.1 + dj, k));
                }
            }
        }
        r
    }
}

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

/// Cluster labels renumbered 1.. by size (largest first, ties by old label).
pub(crate) fn renumber_by_size(labels: HashMap<VoxelKey, i32>) -> HashMap<VoxelKey, i32> {
    let mut size: HashMap<i32, usize> = HashMap::new();
    for &c in labels.values() {
        *size.entry(c).or_default() += 1;
    }
    let mut live: Vec<i32> = size.keys().copied().collect();
    live.sort_by_key(|&c| (std::cmp::Reverse(size[&c]), c));
    let renum: HashMap<i32, i32> = live.iter().enumerate().map(|(n, &c)| (c, n as i32 + 1)).collect();
    labels.into_iter().map(|(k, c)| (k, renum[&c])).collect()
}

#[cfg(test)]
mod test {
    use super::*;

    fn grid() -> Grid {
        Grid::new([0.0; 3], 0.1)
    }

    /// A floor slab at k = 0 over [0, nx) × [0, ny) with walls (columns up to k = 25) where `wall(i, j)`.
    fn room(nx: i32, ny: i32, wall: impl Fn(i32, i32) -> bool) -> HashSet<VoxelKey> {
        let mut s = HashSet::new();
        for i in 0..nx {
            for j in 0..ny {
                s.insert((i, j, 0));
                if wall(i, j) {
                    for k in 1..25 {
                        s.insert((i, j, k));
                    }
                }
            }
        }
        s
    }

    fn walk_line(from: [f64; 3], to: [f64; 3], n: usize) -> Vec<Sample> {
        (0..n)
            .map(|i| {
                let f = i as f64 / (n - 1) as f64;
                Sample { t: i as f64 * 0.01, p: [0, 1, 2].map(|a| from[a] + f * (to[a] - from[a])) }
            })
            .collect()
    }

    #[test]
    fn stairs_and_ramps_are_told_from_floors() {
        let p = WalkableParams::default();
        // 3 m flat, 3 m of stair (30°), 3 m flat.
        let mut s = walk_line([0.0, 0.0, 1.3], [3.0, 0.0, 1.3], 300);
        s.extend(walk_line([3.0, 0.0, 1.3], [6.0, 0.0, 1.3 + 3.0 * 30f64.to_radians().tan()], 300));
        s.extend(walk_line([6.0, 0.0, 3.03], [9.0, 0.0, 3.03], 300));
        let c = classify_trajectory(&s, &p);
        assert_eq!(c[100], Surface::Floor);
        assert_eq!(c[450], Surface::Stair);
        assert_eq!(c[800], Surface::Floor);
        // A 1:12 ramp is a slope.
        let r = walk_line([0.0, 0.0, 1.3], [6.0, 0.0, 1.8], 600);
        assert_eq!(classify_trajectory(&r, &p)[300], Surface::Slope);
    }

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

    #[test]
    fn a_ceiling_seen_from_below_is_not_a_floor() {
        let g = grid();
        let st = |t: f64| VoxelStat { n_points: 5, t_first: t, t_last: t + 1.0 };
        // The scanner walks at z = 1.3 for t < 10 and at z = 4.3 after.
        let traj: Vec<Sample> = (0..200).map(|i| Sample { t: i as f64 * 0.1, p: [1.0, 1.0, if i < 100 { 1.3 } else { 4.3 }] }).collect();
        let voxels = vec![((0, 0, 27), st(2.0)), ((0, 0, 0), st(2.0)), ((0, 0, 30), st(15.0))];
        let b = seen_from_below(&g, &voxels, &traj);
        assert!(b.contains(&(0, 0, 27)));
        assert!(!b.contains(&(0, 0, 0)));
        assert!(!b.contains(&(0, 0, 30)));
    }
}
