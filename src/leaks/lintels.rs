//! Unwalked doorways: a lintel that no walk passed under separates spaces
//! (beyond the thesis; its §6.2 and §7.4 list rooms that merged).
//!
//! # Why
//! [`super::cut_leaks`] cuts between two *walked* regions of one
//! cluster. A doorway that the walk never went through, into a space the
//! walk never entered, has no walked region beyond it: the floor growth runs
//! through the opening, the floor seen beyond it joins the cluster, and the
//! space's footprint then fills the unvisited room. A door in a thin
//! partition has no wall sheet either (the MAT finds none in a wall a voxel
//! or two thick), so nothing from the sheets marks it. What every such
//! doorway has is its lintel: over the floor of the opening the first thing
//! above head height is a solid block well below the ceiling on either side.
//!
//! # Method
//! 1. [`ceiling`]: a cluster's ceiling is the median height, over its floor
//!    voxels, of the first occupied voxel at least `headroom` above the floor
//!    (up to `lintel.reach`).
//! 2. [`under_lintel`]: a column is under a lintel when that first occupied
//!    voxel lies at least `lintel.drop` below the ceiling, and there are
//!    more solid layers up to there (a lintel is solid to the ceiling; a lamp
//!    or a cable is not).
//! 3. [`heads`]: floor voxels under a lintel, within three voxels of each other,
//!    are one head. A head is a doorway's when its long axis is
//!    `lintel.min_span`..`leak.max_gap` and its short axis at most
//!    `lintel.max_depth` (a beam across a room is longer, a lowered ceiling
//!    wider), and no walk passed under it (none of its voxels within
//!    `leak.walk_radius` of the walk: a walked doorway is a door).
//! 4. [`cut_unwalked_doorways`]: the floor within one voxel of such a head
//!    is cut out of its cluster. If parts of the cluster that no walk reaches
//!    fall off, they leave it (the floor seen through the doorway), and the
//!    columns of the opening become barriers for the footprints; otherwise
//!    nothing changes.
//!
//! The occupancy here is every voxel, the ones held by a moving object too
//! ([`crate::walkable::dynamic_voxels`]): nobody walks 2–3 m up, and a lintel seen only
//! while the walker passed the doorway's far end looks like one.

use std::collections::{HashMap, HashSet, VecDeque};

use crate::geom::principal_axis;
use crate::grid::{Grid, VoxelKey};
use crate::model::Sample;

use crate::walkable::{FloorGraph, WalkableParams};

/// What [`cut_unwalked_doorways`] did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LintelCuts {
    /// Unwalked doorways cut.
    pub doorways: usize,
    /// Voxels that left their cluster: the cut floor and the unvisited parts beyond it.
    pub voxels: usize,
}

/// Heights (in layers above a floor voxel) of the lintel tests, from the parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Heights {
    /// First layer looked at: the headroom.
    low: i32,
    /// Last layer looked at.
    high: i32,
    /// How far below the ceiling a lintel's underside is at least.
    drop: i32,
}

impl Heights {
    fn new(grid: &Grid, p: &WalkableParams) -> Self {
        Self { low: grid.voxels(p.headroom).max(1), high: grid.voxels(p.lintel.reach).max(1), drop: grid.voxels(p.lintel.drop).max(1) }
    }
}

/// The first solid layer above floor voxel `v`, `h.low..=h.high` layers up.
fn first_above(solid: &dyn Fn(VoxelKey) -> bool, v: VoxelKey, h: &Heights) -> Option<i32> {
    (h.low..=h.high).find(|&d| solid((v.0, v.1, v.2 + d)))
}

/// A cluster's ceiling (layers above its floor voxels): the median of
/// [`first_above`] over the voxels that have one; `None` when none has.
fn ceiling(solid: &dyn Fn(VoxelKey) -> bool, voxels: &[VoxelKey], h: &Heights) -> Option<i32> {
    let mut heads: Vec<i32> = voxels.iter().filter_map(|&v| first_above(solid, v, h)).collect();
    if heads.is_empty() {
        return None;
    }
    heads.sort_unstable();
    Some(heads[heads.len() / 2])
}

/// Is the column over floor height `k` at (i, j) under a lintel, for a ceiling `ceil` layers up?
fn under_lintel(solid: &dyn Fn(VoxelKey) -> bool, (i, j, k): VoxelKey, ceil: i32, h: &Heights) -> bool {
    let Some(first) = first_above(solid, (i, j, k), h) else { return false };
    if first > ceil - h.drop {
        return false;
    }
    (first..=ceil - h.drop).filter(|&d| solid((i, j, k + d))).count() >= MIN_LINTEL_LAYERS
}

/// Solid layers a lintel shows at least under `lintel.drop` below the
/// ceiling: a lamp or a cable is one voxel; a lintel is solid to the
/// ceiling, though its edge columns are seen in parts only.
const MIN_LINTEL_LAYERS: usize = 2;

/// Columns of one head lie at most this many voxels apart: the scan leaves
/// holes in a lintel seen at a grazing angle from a doorway's far side.
const HEAD_LINK: i32 = 3;

/// How far (voxels, Chebyshev, xy) around a head the floor is cut: the
/// head's own columns and one beyond, so the cut closes the opening
/// between the jambs.
const CUT_REACH: i32 = 1;

/// How far (voxels, Chebyshev, xy) around a head the opening's columns
/// under the lintel become barriers: one beyond the cut, the strips along
/// the jambs that hold no walkable voxel.
const BARRIER_REACH: i32 = 2;

/// Layers up or down from a head voxel's height that [`near`] covers: the
/// floor under an opening is level within a voxel of noise.
const LAYER_SLACK: i32 = 1;

/// Groups of voxels within [`HEAD_LINK`] voxels (Chebyshev, xy) of each other.
fn heads(voxels: &[VoxelKey]) -> Vec<Vec<VoxelKey>> {
    let by_col: HashMap<(i32, i32), VoxelKey> = voxels.iter().map(|v| ((v.0, v.1), *v)).collect();
    let mut seen: HashSet<(i32, i32)> = HashSet::new();
    let mut cols: Vec<(i32, i32)> = by_col.keys().copied().collect();
    cols.sort_unstable();
    let mut out = Vec::new();
    for start in cols {
        if !seen.insert(start) {
            continue;
        }
        let mut group = vec![by_col[&start]];
        let mut q = VecDeque::from([start]);
        while let Some((i, j)) = q.pop_front() {
            for di in -HEAD_LINK..=HEAD_LINK {
                for dj in -HEAD_LINK..=HEAD_LINK {
                    let c = (i + di, j + dj);
                    if by_col.contains_key(&c) && seen.insert(c) {
                        group.push(by_col[&c]);
                        q.push_back(c);
                    }
                }
            }
        }
        group.sort_unstable();
        out.push(group);
    }
    out
}

/// Long and short extent (m) of a group of columns along its principal axes (one voxel added to each).
fn extents(grid: &Grid, group: &[VoxelKey]) -> (f64, f64) {
    let cols: Vec<([f64; 2], f64)> = group.iter().map(|v| ([v.0 as f64, v.1 as f64], 1.0)).collect();
    let ([c, s], _) = principal_axis(&cols);
    let span = |f: &dyn Fn(f64, f64) -> f64| {
        let (lo, hi) = group.iter().map(|v| f(v.0 as f64, v.1 as f64)).fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
        (hi - lo + 1.0) * grid.size
    };
    (span(&|x, y| x * c + y * s), span(&|x, y| -x * s + y * c))
}

/// Floor voxels within `leak.walk_radius` (xy) of a trajectory sample standing
/// `seed.min`..`seed.max` above them: where the walk went.
struct Walked {
    by_col: HashMap<(i32, i32), Vec<i32>>,
    radius: i32,
    band: (i32, i32),
}

impl Walked {
    fn new(grid: &Grid, samples: &[Sample], p: &WalkableParams) -> Self {
        let mut by_col: HashMap<(i32, i32), Vec<i32>> = HashMap::new();
        for s in samples {
            let k = grid.key(s.p);
            by_col.entry((k.0, k.1)).or_default().push(k.2);
        }
        Self { by_col, radius: grid.voxels(p.leak.walk_radius), band: (grid.voxels(p.seed.min), grid.voxels(p.seed.max)) }
    }

    fn contains(&self, v: VoxelKey) -> bool {
        let r = self.radius;
        (-r..=r).any(|di| {
            (-r..=r).any(|dj| {
                di * di + dj * dj <= r * r
                    && self.by_col.get(&(v.0 + di, v.1 + dj)).is_some_and(|ks| ks.iter().any(|&k| (self.band.0..=self.band.1).contains(&(k - v.2))))
            })
        })
    }
}

/// Cut every unwalked doorway (see the module docs) out of `labels` (voxel →
/// cluster): returns the barrier voxels (the cut floor and the opening's
/// other columns at its floor height) and what was done.
pub fn cut_unwalked_doorways(
    grid: &Grid,
    graph: &FloorGraph,
    solid: &dyn Fn(VoxelKey) -> bool,
    labels: &mut HashMap<VoxelKey, i32>,
    samples: &[Sample],
    p: &WalkableParams,
) -> (HashSet<VoxelKey>, LintelCuts) {
    let h = Heights::new(grid, p);
    let walked = Walked::new(grid, samples, p);
    let mut by_cluster: HashMap<i32, Vec<VoxelKey>> = HashMap::new();
    for (v, c) in labels.iter() {
        by_cluster.entry(*c).or_default().push(*v);
    }
    let mut by_cluster: Vec<(i32, Vec<VoxelKey>)> = by_cluster.into_iter().collect();
    by_cluster.sort_unstable_by_key(|(c, _)| *c);
    let mut barrier = HashSet::new();
    let mut done = LintelCuts::default();
    for (c, mut members) in by_cluster {
        members.sort_unstable();
        let Some(ceil) = ceiling(solid, &members, &h) else { continue };
        let lintel: Vec<VoxelKey> = members.iter().copied().filter(|&v| under_lintel(solid, v, ceil, &h)).collect();
        for head in heads(&lintel) {
            let (long, short) = extents(grid, &head);
            if long < p.lintel.min_span || long > p.leak.max_gap || short > p.lintel.max_depth {
                continue;
            }
            let cut: HashSet<VoxelKey> = near(&head, CUT_REACH).filter(|v| labels.get(v) == Some(&c)).collect();
            if cut.iter().any(|&v| walked.contains(v)) {
                continue;
            }
            let unvisited = unwalked_parts(graph, labels, c, &cut, &walked);
            if unvisited.is_empty() {
                continue;
            }
            tracing::debug!(
                "unwalked doorway {:.2} × {:.2} m at {:?}: {} voxels beyond it leave cluster {c}",
                long,
                short,
                grid.center(head[head.len() / 2]),
                unvisited.len()
            );
            done.doorways += 1;
            done.voxels += cut.len() + unvisited.len();
            for v in cut.iter().chain(&unvisited) {
                labels.remove(v);
            }
            barrier.extend(cut);
            // The opening's columns that hold no walkable voxel (a strip along a jamb) bar the footprints too.
            barrier.extend(near(&head, BARRIER_REACH).filter(|&v| under_lintel(solid, v, ceil, &h)));
        }
    }
    (barrier, done)
}

/// The voxels within `r` voxels (Chebyshev, xy) of the group, each at its group voxel's height.
fn near(group: &[VoxelKey], r: i32) -> impl Iterator<Item = VoxelKey> + '_ {
    let mut seen = HashSet::new();
    group
        .iter()
        .flat_map(move |v| (-r..=r).flat_map(move |di| (-r..=r).flat_map(move |dj| (-LAYER_SLACK..=LAYER_SLACK).map(move |dk| (v.0 + di, v.1 + dj, v.2 + dk)))))
        .filter(move |v| seen.insert(*v))
}

/// The voxels of cluster `c` that, with `cut` taken out, lie in a part holding no walked voxel.
fn unwalked_parts(graph: &FloorGraph, labels: &HashMap<VoxelKey, i32>, c: i32, cut: &HashSet<VoxelKey>, walked: &Walked) -> Vec<VoxelKey> {
    let mut seen: HashSet<VoxelKey> = cut.clone();
    let mut out = Vec::new();
    let mut starts: Vec<VoxelKey> = cut.iter().flat_map(|&v| graph.neighbours(v)).filter(|w| labels.get(w) == Some(&c)).collect();
    starts.sort_unstable();
    for s in starts {
        if !seen.insert(s) {
            continue;
        }
        let mut part = vec![s];
        let mut reached = walked.contains(s);
        let mut q = VecDeque::from([s]);
        while let Some(v) = q.pop_front() {
            for w in graph.neighbours(v) {
                if labels.get(&w) == Some(&c) && seen.insert(w) {
                    reached = reached || walked.contains(w);
                    part.push(w);
                    q.push_back(w);
                }
            }
        }
        if !reached {
            out.extend(part);
        }
    }
    out.sort_unstable();
    out
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::walkable::{Surface, Walkable};

    fn grid() -> Grid {
        Grid::new([0.0; 3], 0.1)
    }

    /// A corridor 8 m × `width` dm (floor at k = 0, a ceiling slab at k = 30),
    /// with what `extra` adds (solid voxels); the floor is walkable wherever
    /// nothing solid stands on it.
    fn corridor(width: i32, extra: &dyn Fn(i32, i32, i32) -> bool) -> (HashSet<VoxelKey>, Walkable) {
        let mut solid = HashSet::new();
        let mut walk = Walkable::new();
        for i in 0..80 {
            for j in 0..width {
                solid.insert((i, j, 0));
                solid.insert((i, j, 30));
                for k in 1..30 {
                    if extra(i, j, k) {
                        solid.insert((i, j, k));
                    }
                }
                if !extra(i, j, 1) {
                    walk.insert((i, j, 0), Surface::Floor);
                }
            }
        }
        (solid, walk)
    }

    /// A one-voxel partition at i = 40 with a 0.8 m doorway (j 6..14) under a lintel from 2.1 m up.
    fn partition(i: i32, j: i32, k: i32) -> bool {
        i == 40 && (!(6..14).contains(&j) || k >= 21)
    }

    /// A walk along y = 1.0 m from x = 0.2 to `x_end`, at 1.3 m, a sample every 2 cm.
    fn walk_to(x_end: f64) -> Vec<Sample> {
        let n = ((x_end - 0.2) / 0.02).ceil() as usize;
        (0..=n).map(|s| Sample { t: s as f64 * 0.02, p: [0.2 + s as f64 * 0.02, 1.0, 1.3] }).collect()
    }

    fn run(solid: &HashSet<VoxelKey>, walk: &Walkable, samples: &[Sample]) -> (HashMap<VoxelKey, i32>, HashSet<VoxelKey>, LintelCuts) {
        let p = WalkableParams::default();
        let graph = FloorGraph::new(&grid(), walk, &p);
        let mut labels: HashMap<VoxelKey, i32> = walk.keys().map(|k| (*k, 1)).collect();
        let (barrier, done) = cut_unwalked_doorways(&grid(), &graph, &|v| solid.contains(&v), &mut labels, samples, &p);
        (labels, barrier, done)
    }

    #[test]
    fn the_floor_beyond_an_unwalked_doorway_leaves_the_space() {
        let (solid, walk) = corridor(20, &partition);
        let (labels, barrier, done) = run(&solid, &walk, &walk_to(3.0));
        assert_eq!(done.doorways, 1, "{done:?}");
        assert!(labels.contains_key(&(10, 10, 0)) && labels.contains_key(&(38, 10, 0)), "the walked side stays");
        assert!(labels.keys().all(|k| k.0 < 40), "nothing beyond the doorway stays: {:?}", labels.keys().filter(|k| k.0 >= 40).min());
        assert!((6..14).all(|j| barrier.contains(&(40, j, 0))), "the opening is a barrier for the footprints");
        assert_eq!(done.voxels, walk.len() - labels.len());
    }

    #[test]
    fn a_walked_doorway_is_a_door_and_not_cut() {
        let (solid, walk) = corridor(20, &partition);
        let (labels, barrier, done) = run(&solid, &walk, &walk_to(7.5));
        assert_eq!(done, LintelCuts::default());
        assert_eq!(labels.len(), walk.len());
        assert!(barrier.is_empty());
    }

    #[test]
    fn a_beam_across_a_room_or_a_lamp_over_a_passage_is_no_doorway() {
        // A beam from 2.4 m up across a 4 m wide room at i = 40 (longer than any door).
        let (solid, walk) = corridor(40, &|i, _, k| (40..42).contains(&i) && k >= 24);
        let (labels, _, done) = run(&solid, &walk, &walk_to(3.0));
        assert_eq!((done.doorways, labels.len()), (0, walk.len()), "beam");
        // A 0.8 m passage (a partition with a full-height opening) with a lamp hanging to 2.2 m in it.
        let lamp = |i: i32, j: i32, k: i32| (i == 40 && !(6..14).contains(&j)) || (i == 40 && j == 10 && k >= 22);
        let (solid, walk) = corridor(20, &lamp);
        let (labels, _, done) = run(&solid, &walk, &walk_to(3.0));
        assert_eq!((done.doorways, labels.len()), (0, walk.len()), "lamp");
    }

    #[test]
    fn a_head_is_measured_along_its_own_axes() {
        // Ten diagonal steps two voxels wide, at 45°: 1.34 m long plus a voxel, under two voxels across.
        let strip: Vec<VoxelKey> = (0..10).flat_map(|s| [(s, s, 0), (s + 1, s, 0)]).collect();
        let (long, short) = extents(&grid(), &strip);
        assert!((long - 1.45).abs() < 0.1, "{long}");
        assert!(short < 0.25, "{short}");
        assert_eq!(heads(&[(0, 0, 0), (3, 0, 0), (7, 0, 0)]).len(), 2, "three voxels bridge a hole, four do not");
    }
}
