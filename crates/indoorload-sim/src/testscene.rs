//! Synthetic indoor scenes with known walls, for tests and benchmarks of the MAT.
//! A test fixture, not part of the release library: the unit tests,
//! integration tests, examples and doctests of `indoorload` use it.
//!
//! A [`Scene`] is constructive solid geometry of axis-aligned boxes: solid
//! boxes (walls, floor slabs) minus empty boxes (rooms, door openings). A
//! hand-held scanner walking through the *scanned* empty boxes sees every face
//! of them that has material behind it; [`Scene::scan`] samples those faces at
//! a given density, adds Gaussian noise along the face normal (σ = 1.5 cm for
//! a ZEB-REVO-class scanner, `/work/shared/FINDINGS.md`) and punches random
//! circular holes (occlusion by furniture and people). Every sample keeps the
//! solid box and face it lies on, so the metrics below know the truth.
//!
//! # Metrics
//! For a wall solid with normal axis `a` (x or y) and in-plane axis `b`, the
//! **mid-plane cells** are the squares of the dataset grid (edge = voxel size,
//! aligned with the grid) in the `(b, z)` plane covering the wall.
//!
//! - A cell is **scanned from both sides** when at least one sample of each of
//!   the wall's two large faces projects into it.
//! - **Coverage** = the fraction of cells scanned from both sides (over all
//!   walls) that contain a wall-sheet voxel: a voxel with the same `(b, z)`
//!   index whose centre lies, along `a`, inside the wall dilated by half a voxel.
//! - **Precision** = the fraction of wall-sheet voxels whose centre lies inside
//!   some wall solid dilated by half a voxel on every side (and not inside an
//!   empty box shrunk by half a voxel, e.g. a door opening).
//!
//! These definitions use axis-aligned walls; the generators only build those.

use indoorload_geom::{Grid, VoxelKey};
use std::collections::{HashMap, HashSet};

/// An axis-aligned box `[min, max]` in local metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Minimum corner.
    pub min: [f64; 3],
    /// Maximum corner.
    pub max: [f64; 3],
}

impl Aabb {
    /// A box from two corners (any order per axis).
    pub fn new(a: [f64; 3], b: [f64; 3]) -> Self {
        Self {
            min: [a[0].min(b[0]), a[1].min(b[1]), a[2].min(b[2])],
            max: [a[0].max(b[0]), a[1].max(b[1]), a[2].max(b[2])],
        }
    }

    /// Whether `p` lies inside the box grown by `pad` on every side (negative shrinks).
    pub fn contains(&self, p: [f64; 3], pad: f64) -> bool {
        (0..3).all(|i| p[i] >= self.min[i] - pad && p[i] <= self.max[i] + pad)
    }

    /// Whether the two boxes, each grown by `pad`, overlap.
    pub fn intersects(&self, o: &Aabb, pad: f64) -> bool {
        (0..3).all(|i| self.min[i] - pad <= o.max[i] && o.min[i] - pad <= self.max[i])
    }

    /// Edge lengths.
    pub fn size(&self) -> [f64; 3] {
        [self.max[0] - self.min[0], self.max[1] - self.min[1], self.max[2] - self.min[2]]
    }
}

/// What a solid box is, for the metrics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolidKind {
    /// A vertical wall whose thin horizontal direction is `normal_axis` (0 = x, 1 = y).
    Wall {
        /// Axis of the wall's normal.
        normal_axis: usize,
    },
    /// A horizontal floor/ceiling slab.
    Slab,
}

/// A solid box (material).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solid {
    /// The box.
    pub aabb: Aabb,
    /// Wall or slab.
    pub kind: SolidKind,
}

impl Solid {
    /// Wall thickness (extent along its normal axis), or `None` for a slab.
    pub fn thickness(&self) -> Option<f64> {
        match self.kind {
            SolidKind::Wall { normal_axis } => Some(self.aabb.size()[normal_axis]),
            SolidKind::Slab => None,
        }
    }
}

/// An empty box (room, corridor, door opening).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Empty {
    /// The box.
    pub aabb: Aabb,
    /// Whether the scanner walked through it (its faces are sampled).
    pub scanned: bool,
}

/// Constructive geometry of a building: solids minus empties.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    /// Material.
    pub solids: Vec<Solid>,
    /// Air, carved out of the solids.
    pub empties: Vec<Empty>,
}

/// How the synthetic scanner samples the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanParams {
    /// Mean sample density on visible faces (points/m²).
    pub density: f64,
    /// Each face's density is scaled by a uniform factor in `[1 - j, 1 + j]`
    /// (near surfaces are sampled more densely than far ones).
    pub density_jitter: f64,
    /// Standard deviation of the noise along the face normal (m).
    pub sigma: f64,
    /// Expected number of occlusion holes per m² of face.
    pub holes_per_m2: f64,
    /// Hole radius range (m).
    pub hole_radius: (f64, f64),
    /// Random seed.
    pub seed: u64,
}

impl Default for ScanParams {
    fn default() -> Self {
        Self {
            density: 2000.0,
            density_jitter: 0.3,
            sigma: 0.015,
            holes_per_m2: 0.15,
            hole_radius: (0.05, 0.25),
            seed: 1,
        }
    }
}

/// Where a sample came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SurfaceLabel {
    /// Index into [`Scene::solids`] of the material behind the sample.
    pub solid: u32,
    /// Axis of the face normal.
    pub axis: u8,
    /// Whether the face is the solid-box face at its maximum along `axis`
    /// (the face was seen from the positive side).
    pub max_side: bool,
}

/// A synthetic scan: points and their ground-truth labels.
#[derive(Debug, Clone, Default)]
pub struct ScanSample {
    /// Noisy points, local metres.
    pub points: Vec<[f64; 3]>,
    /// One label per point.
    pub labels: Vec<SurfaceLabel>,
}

/// Coverage and precision of wall-sheet voxels against a scene (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallMetrics {
    /// Mid-plane cells scanned from both sides.
    pub both_side_cells: usize,
    /// Of those, cells with a wall-sheet voxel.
    pub covered_cells: usize,
    /// Wall-sheet voxels.
    pub voxels: usize,
    /// Of those, voxels inside a wall.
    pub voxels_in_wall: usize,
}

impl WallMetrics {
    /// `covered_cells / both_side_cells` (0 when there is nothing to cover).
    pub fn coverage(&self) -> f64 {
        if self.both_side_cells == 0 { 0.0 } else { self.covered_cells as f64 / self.both_side_cells as f64 }
    }

    /// `voxels_in_wall / voxels` (1 when there are no voxels).
    pub fn precision(&self) -> f64 {
        if self.voxels == 0 { 1.0 } else { self.voxels_in_wall as f64 / self.voxels as f64 }
    }
}

/// `coverage 0.790 (1580 of 2000 both-sides cells), precision 0.990 (990 of 1000 wall voxels)`.
impl std::fmt::Display for WallMetrics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "coverage {:.3} ({} of {} both-sides cells), precision {:.3} ({} of {} wall voxels)",
            self.coverage(),
            self.covered_cells,
            self.both_side_cells,
            self.precision(),
            self.voxels_in_wall,
            self.voxels
        )
    }
}

/// The scenes' random source ([`indoorload_geom::SplitMix64`]).
pub type Rng = indoorload_geom::SplitMix64;

/// The scenes' generator for `seed`.
pub fn seeded(seed: u64) -> Rng {
    Rng::from_state(seed ^ 0x9E37_79B9_7F4A_7C15)
}

/// Offset behind a face used to test whether there is material there (m).
const PROBE: f64 = 1e-4;

impl Scene {
    /// Add a solid box.
    pub fn solid(&mut self, min: [f64; 3], max: [f64; 3], kind: SolidKind) -> usize {
        self.solids.push(Solid { aabb: Aabb::new(min, max), kind });
        self.solids.len() - 1
    }

    /// Add an empty box.
    pub fn empty(&mut self, min: [f64; 3], max: [f64; 3], scanned: bool) -> usize {
        self.empties.push(Empty { aabb: Aabb::new(min, max), scanned });
        self.empties.len() - 1
    }

    /// Index of the solid containing `p` when `p` is material (inside a solid,
    /// not inside an empty box), walls before slabs.
    pub fn material_at(&self, p: [f64; 3]) -> Option<usize> {
        if self.empties.iter().any(|e| e.aabb.contains(p, 0.0)) {
            return None;
        }
        let mut found = None;
        for (i, s) in self.solids.iter().enumerate() {
            if s.aabb.contains(p, 0.0) {
                match s.kind {
                    SolidKind::Wall { .. } => return Some(i),
                    SolidKind::Slab => found = found.or(Some(i)),
                }
            }
        }
        found
    }

    /// Whether `p` lies inside some wall grown by `pad` and not inside an empty
    /// box shrunk by `pad`.
    pub fn in_wall(&self, p: [f64; 3], pad: f64) -> bool {
        self.solids.iter().any(|s| matches!(s.kind, SolidKind::Wall { .. }) && s.aabb.contains(p, pad))
            && !self.empties.iter().any(|e| e.aabb.contains(p, -pad))
    }

    /// Sample every visible face of every scanned empty box (see the module docs).
    pub fn scan(&self, params: &ScanParams) -> ScanSample {
        let mut rng = seeded(params.seed);
        let mut out = ScanSample::default();
        for e in self.empties.iter().filter(|e| e.scanned) {
            for axis in 0..3 {
                for max_face in [false, true] {
                    self.sample_face(&e.aabb, axis, max_face, params, &mut rng, &mut out);
                }
            }
        }
        out
    }

    /// Sample one face of an empty box: `axis` is the face normal, `max_face`
    /// picks the face at `aabb.max[axis]` (material behind it lies at larger
    /// coordinates).
    fn sample_face(
        &self,
        b: &Aabb,
        axis: usize,
        max_face: bool,
        params: &ScanParams,
        rng: &mut Rng,
        out: &mut ScanSample,
    ) {
        let (u, v) = match axis {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        let w = if max_face { b.max[axis] } else { b.min[axis] };
        let behind = if max_face { PROBE } else { -PROBE };
        let s = b.size();
        let area = s[u] * s[v];
        if area <= 0.0 {
            return;
        }
        // The face grown slightly, to find the boxes that can matter for it.
        let mut face = *b;
        face.min[axis] = w + behind.min(0.0) * 2.0;
        face.max[axis] = w + behind.max(0.0) * 2.0;
        let near = Scene {
            solids: self.solids.iter().filter(|x| x.aabb.intersects(&face, PROBE)).copied().collect(),
            empties: self.empties.iter().filter(|x| x.aabb.intersects(&face, PROBE)).copied().collect(),
        };
        if near.solids.is_empty() {
            return;
        }
        let index: Vec<usize> = self
            .solids
            .iter()
            .enumerate()
            .filter(|(_, x)| x.aabb.intersects(&face, PROBE))
            .map(|(i, _)| i)
            .collect();
        let n_holes = (params.holes_per_m2 * area + rng.uniform()).floor() as usize;
        let holes: Vec<(f64, f64, f64)> = (0..n_holes)
            .map(|_| {
                (
                    rng.range(b.min[u], b.max[u]),
                    rng.range(b.min[v], b.max[v]),
                    rng.range(params.hole_radius.0, params.hole_radius.1),
                )
            })
            .collect();
        let factor = 1.0 + params.density_jitter * (2.0 * rng.uniform() - 1.0);
        let n = (params.density * factor * area + rng.uniform()).floor() as usize;
        let sign = if max_face { 1.0 } else { -1.0 };
        for _ in 0..n {
            let a = rng.range(b.min[u], b.max[u]);
            let c = rng.range(b.min[v], b.max[v]);
            if holes.iter().any(|&(hu, hv, r)| (a - hu).powi(2) + (c - hv).powi(2) < r * r) {
                continue;
            }
            let mut p = [0.0; 3];
            p[u] = a;
            p[v] = c;
            p[axis] = w + behind;
            let Some(local) = near.material_at(p) else { continue };
            let solid = index[local];
            p[axis] = w + sign * params.sigma * rng.normal();
            out.points.push(p);
            // The sample lies on the solid's face at its minimum along `axis`
            // when the material is at larger coordinates, and vice versa.
            out.labels.push(SurfaceLabel { solid: solid as u32, axis: axis as u8, max_side: !max_face });
        }
    }

    /// Coverage and precision of `voxels` (keys on `grid`, local coordinates)
    /// against this scene's walls, given the scan that produced them.
    pub fn wall_metrics(&self, scan: &ScanSample, voxels: &[VoxelKey], grid: &Grid) -> WallMetrics {
        let h = grid.size / 2.0;
        let centre = |k: VoxelKey| {
            [(k.0 as f64 + 0.5) * grid.size, (k.1 as f64 + 0.5) * grid.size, (k.2 as f64 + 0.5) * grid.size]
        };
        // Cells per (wall, side) hit by samples.
        let mut hit: HashMap<(u32, (i32, i32)), u8> = HashMap::new();
        for (p, l) in scan.points.iter().zip(&scan.labels) {
            let SolidKind::Wall { normal_axis } = self.solids[l.solid as usize].kind else { continue };
            if l.axis as usize != normal_axis {
                continue;
            }
            let b = 1 - normal_axis;
            let cell = ((p[b] / grid.size).floor() as i32, (p[2] / grid.size).floor() as i32);
            *hit.entry((l.solid, cell)).or_insert(0) |= if l.max_side { 2 } else { 1 };
        }
        let set: HashSet<VoxelKey> = voxels.iter().copied().collect();
        let mut m = WallMetrics { both_side_cells: 0, covered_cells: 0, voxels: set.len(), voxels_in_wall: 0 };
        for (&(solid, (cb, cz)), &sides) in &hit {
            if sides != 3 {
                continue;
            }
            m.both_side_cells += 1;
            let s = &self.solids[solid as usize];
            let SolidKind::Wall { normal_axis } = s.kind else { continue };
            let lo = ((s.aabb.min[normal_axis] - h) / grid.size).floor() as i32;
            let hi = ((s.aabb.max[normal_axis] + h) / grid.size).floor() as i32;
            let covered = (lo..=hi).any(|ia| {
                let k = if normal_axis == 0 { (ia, cb, cz) } else { (cb, ia, cz) };
                let c = centre(k);
                c[normal_axis] >= s.aabb.min[normal_axis] - h
                    && c[normal_axis] <= s.aabb.max[normal_axis] + h
                    && set.contains(&k)
            });
            if covered {
                m.covered_cells += 1;
            }
        }
        m.voxels_in_wall = set.iter().filter(|&&k| self.in_wall(centre(k), h)).count();
        m
    }

    /// The solids of kind wall whose both large faces lie on a scanned empty box.
    pub fn both_sided_walls(&self) -> Vec<usize> {
        (0..self.solids.len()).filter(|&i| self.wall_sides_scanned(i) == (true, true)).collect()
    }

    /// For wall `i`: whether its min and max faces (along the normal) border a scanned empty box.
    pub fn wall_sides_scanned(&self, i: usize) -> (bool, bool) {
        let s = &self.solids[i];
        let SolidKind::Wall { normal_axis: a } = s.kind else { return (false, false) };
        let mid = [
            (s.aabb.min[0] + s.aabb.max[0]) / 2.0,
            (s.aabb.min[1] + s.aabb.max[1]) / 2.0,
            (s.aabb.min[2] + s.aabb.max[2]) / 2.0,
        ];
        let probe = |w: f64| {
            let mut p = mid;
            p[a] = w;
            self.empties.iter().any(|e| e.scanned && e.aabb.contains(p, 0.0))
        };
        (probe(s.aabb.min[a] - 0.01), probe(s.aabb.max[a] + 0.01))
    }
}

/// Geometry of one storey of [`office`] buildings.
#[derive(Debug, Clone, PartialEq)]
pub struct OfficeLayout {
    /// Number of storeys.
    pub storeys: usize,
    /// Rooms on each side of the corridor, per storey.
    pub rooms_per_side: usize,
    /// Room width along the corridor (m).
    pub room_width: f64,
    /// Room depth (m).
    pub room_depth: f64,
    /// Corridor width (m).
    pub corridor_width: f64,
    /// Clear height of a storey (m).
    pub height: f64,
    /// Floor slab thickness (m).
    pub slab: f64,
    /// Exterior wall thickness (m).
    pub exterior: f64,
    /// Corridor wall thickness (m).
    pub corridor_wall: f64,
    /// Thicknesses of the walls between rooms, used in turn (m).
    pub partitions: Vec<f64>,
    /// Every n-th room is locked (not scanned); 0 = none.
    pub locked_every: usize,
    /// Door width and height (m).
    pub door: (f64, f64),
}

impl Default for OfficeLayout {
    fn default() -> Self {
        Self {
            storeys: 2,
            rooms_per_side: 4,
            room_width: 3.2,
            room_depth: 4.0,
            corridor_width: 1.8,
            height: 2.6,
            slab: 0.3,
            exterior: 0.3,
            corridor_wall: 0.2,
            partitions: vec![0.10, 0.15, 0.20, 0.30, 0.08],
            locked_every: 7,
            door: (0.9, 2.05),
        }
    }
}

/// An office building: storeys of a corridor along x with rooms on both sides,
/// a door from every room to the corridor, partitions of varying thickness
/// between the rooms, slabs between storeys, one-sided exterior walls and a
/// few locked (unscanned) rooms whose walls are seen from one side only.
pub fn office(l: &OfficeLayout) -> Scene {
    let mut s = Scene::default();
    let n = l.rooms_per_side;
    // x extent: rooms separated by partitions.
    let mut xs = Vec::with_capacity(n);
    let mut x = 0.0;
    for r in 0..n {
        xs.push((x, x + l.room_width));
        x += l.room_width;
        if r + 1 < n {
            x += l.partitions[r % l.partitions.len()];
        }
    }
    let x_end = x;
    let y_south = (0.0, l.room_depth);
    let y_cor = (l.room_depth + l.corridor_wall, l.room_depth + l.corridor_wall + l.corridor_width);
    let y_north = (y_cor.1 + l.corridor_wall, y_cor.1 + l.corridor_wall + l.room_depth);
    let (ex, sl) = (l.exterior, l.slab);
    let mut room_no = 0;
    for st in 0..l.storeys {
        let z0 = st as f64 * (l.height + sl);
        let z1 = z0 + l.height;
        // Slab below this storey (ground slab for the first) and roof above the last.
        s.solid([-ex, -ex, z0 - sl], [x_end + ex, y_north.1 + ex, z0], SolidKind::Slab);
        if st + 1 == l.storeys {
            s.solid([-ex, -ex, z1], [x_end + ex, y_north.1 + ex, z1 + sl], SolidKind::Slab);
        }
        // Exterior walls.
        s.solid([-ex, -ex, z0], [0.0, y_north.1 + ex, z1], SolidKind::Wall { normal_axis: 0 });
        s.solid([x_end, -ex, z0], [x_end + ex, y_north.1 + ex, z1], SolidKind::Wall { normal_axis: 0 });
        s.solid([0.0, -ex, z0], [x_end, 0.0, z1], SolidKind::Wall { normal_axis: 1 });
        s.solid([0.0, y_north.1, z0], [x_end, y_north.1 + ex, z1], SolidKind::Wall { normal_axis: 1 });
        // Corridor walls.
        s.solid([0.0, y_south.1, z0], [x_end, y_cor.0, z1], SolidKind::Wall { normal_axis: 1 });
        s.solid([0.0, y_cor.1, z0], [x_end, y_north.0, z1], SolidKind::Wall { normal_axis: 1 });
        // Corridor.
        s.empty([0.0, y_cor.0, z0], [x_end, y_cor.1, z1], true);
        for (r, &(xa, xb)) in xs.iter().enumerate() {
            if r + 1 < n {
                let (ya, yb) = (y_south.0, y_north.1);
                s.solid([xb, ya, z0], [xs[r + 1].0, yb, z1], SolidKind::Wall { normal_axis: 0 });
            }
            for (ya, yb, door_y) in [(y_south.0, y_south.1, (y_south.1, y_cor.0)), (y_north.0, y_north.1, (y_cor.1, y_north.0))] {
                room_no += 1;
                let locked = l.locked_every > 0 && room_no % l.locked_every == 0;
                s.empty([xa, ya, z0], [xb, yb, z1], !locked);
                if !locked {
                    let dc = (xa + xb) / 2.0 + 0.25 * (xb - xa) * if r % 2 == 0 { 1.0 } else { -1.0 };
                    s.empty([dc - l.door.0 / 2.0, door_y.0, z0], [dc + l.door.0 / 2.0, door_y.1, z0 + l.door.1], true);
                }
            }
        }
    }
    s
}

/// The scene of the MAT correctness tests: one storey of five rooms in a row
/// separated by walls of 0.08, 0.10, 0.20 and 0.30 m (doors in the 0.10 and
/// 0.20 m walls), a second storey over the first two rooms (a 0.25 m slab
/// scanned from below and above, and a 0.10 m wall standing on it, whose
/// sheet meets the slab's), an unscanned room behind a 0.15 m wall
/// (scanned from one side only), and 0.25 m one-sided exterior walls.
///
/// Returns the scene and the indices of the named solids.
pub fn test_building() -> (Scene, TestSolids) {
    let mut s = Scene::default();
    let (h, slab, ex, depth) = (2.5, 0.25, 0.25, 2.5);
    let wall = |s: &mut Scene, x0: f64, x1: f64, z0: f64, z1: f64| {
        s.solid([x0, 0.0, z0], [x1, depth, z1], SolidKind::Wall { normal_axis: 0 })
    };
    // Storey 1: rooms along x.
    let rooms = [(0.0, 2.2), (2.28, 4.48), (4.58, 6.78), (6.98, 9.18), (9.48, 11.68)];
    let x_end1 = 11.68 + 0.15 + 2.0; // the locked room behind a 0.15 m wall
    for &(a, b) in &rooms {
        s.empty([a, 0.0, 0.0], [b, depth, h], true);
    }
    let w08 = wall(&mut s, 2.2, 2.28, 0.0, h);
    let w10 = wall(&mut s, 4.48, 4.58, 0.0, h);
    let w20 = wall(&mut s, 6.78, 6.98, 0.0, h);
    let w30 = wall(&mut s, 9.18, 9.48, 0.0, h);
    let one_sided = wall(&mut s, 11.68, 11.83, 0.0, h);
    s.empty([11.83, 0.0, 0.0], [x_end1, depth, h], false);
    // Doors in the 0.10 and 0.20 m walls.
    s.empty([4.48, 0.8, 0.0], [4.58, 1.7, 2.05], true);
    s.empty([6.78, 1.0, 0.0], [6.98, 1.9, 2.05], true);
    // Exterior walls and slabs of storey 1.
    s.solid([-ex, -ex, 0.0], [0.0, depth + ex, h], SolidKind::Wall { normal_axis: 0 });
    s.solid([x_end1, -ex, 0.0], [x_end1 + ex, depth + ex, h], SolidKind::Wall { normal_axis: 0 });
    s.solid([0.0, -ex, 0.0], [x_end1, 0.0, h], SolidKind::Wall { normal_axis: 1 });
    s.solid([0.0, depth, 0.0], [x_end1, depth + ex, h], SolidKind::Wall { normal_axis: 1 });
    s.solid([-ex, -ex, -slab], [x_end1 + ex, depth + ex, 0.0], SolidKind::Slab);
    let mid_slab = s.solid([-ex, -ex, h], [x_end1 + ex, depth + ex, h + slab], SolidKind::Slab);
    // Storey 2 over the first two rooms, a 0.10 m wall between them.
    let (z0, z1) = (h + slab, 2.0 * h + slab);
    let x_end2 = 4.48;
    s.empty([0.0, 0.0, z0], [2.2, depth, z1], true);
    s.empty([2.3, 0.0, z0], [x_end2, depth, z1], true);
    let upper = wall(&mut s, 2.2, 2.3, z0, z1);
    s.solid([-ex, -ex, z0], [0.0, depth + ex, z1], SolidKind::Wall { normal_axis: 0 });
    s.solid([x_end2, -ex, z0], [x_end2 + ex, depth + ex, z1], SolidKind::Wall { normal_axis: 0 });
    s.solid([0.0, -ex, z0], [x_end2, 0.0, z1], SolidKind::Wall { normal_axis: 1 });
    s.solid([0.0, depth, z0], [x_end2, depth + ex, z1], SolidKind::Wall { normal_axis: 1 });
    s.solid([-ex, -ex, z1], [x_end2 + ex, depth + ex, z1 + slab], SolidKind::Slab);
    (s, TestSolids { w08, w10, w20, w30, one_sided, mid_slab, upper })
}

/// Indices into [`Scene::solids`] of the solids [`test_building`] names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TestSolids {
    /// 0.08 m partition.
    pub w08: usize,
    /// 0.10 m wall with a door.
    pub w10: usize,
    /// 0.20 m wall with a door.
    pub w20: usize,
    /// 0.30 m wall.
    pub w30: usize,
    /// 0.15 m wall in front of the locked room (scanned from one side).
    pub one_sided: usize,
    /// The 0.25 m slab between the storeys.
    pub mid_slab: usize,
    /// The 0.10 m wall of storey 2, standing on the slab.
    pub upper: usize,
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn wall_metrics_print_both_ratios_with_their_counts() {
        let m = WallMetrics { both_side_cells: 2000, covered_cells: 1580, voxels: 1000, voxels_in_wall: 990 };
        assert_eq!(m.to_string(), "coverage 0.790 (1580 of 2000 both-sides cells), precision 0.990 (990 of 1000 wall voxels)");
    }

    #[test]
    fn samples_lie_on_material_faces_with_the_given_noise() {
        let (scene, ids) = test_building();
        let scan = scene.scan(&ScanParams { density: 300.0, ..ScanParams::default() });
        assert!(scan.points.len() > 10_000, "{}", scan.points.len());
        // The 0.10 m wall's min face is x = 4.48: its samples scatter with σ ≈ 1.5 cm.
        let xs: Vec<f64> = scan
            .points
            .iter()
            .zip(&scan.labels)
            .filter(|(_, l)| l.solid as usize == ids.w10 && l.axis == 0 && !l.max_side)
            .map(|(p, _)| p[0] - 4.48)
            .collect();
        assert!(xs.len() > 500);
        let sd = (xs.iter().map(|d| d * d).sum::<f64>() / xs.len() as f64).sqrt();
        assert!((sd - 0.015).abs() < 0.002, "σ = {sd}");
        // No samples inside the door opening of that wall.
        assert!(!scan.points.iter().any(|p| p[1] > 0.85 && p[1] < 1.65 && p[2] > 0.1 && p[2] < 2.0 && (p[0] - 4.53).abs() < 0.2));
        // The locked room is not scanned: nothing beyond its wall except exterior noise.
        assert!(!scan.points.iter().any(|p| p[0] > 11.9 && p[0] < 13.7 && p[2] > 0.1 && p[2] < 2.4));
        assert_eq!(scene.wall_sides_scanned(ids.one_sided), (true, false));
        assert!(scene.both_sided_walls().contains(&ids.w08));
    }

    #[test]
    fn metrics_of_the_true_mid_planes_are_perfect() {
        let (scene, _) = test_building();
        let scan = scene.scan(&ScanParams { density: 400.0, ..ScanParams::default() });
        let grid = Grid::new([0.0; 3], 0.07);
        let mut keys = HashSet::new();
        for w in scene.both_sided_walls() {
            let b = scene.solids[w].aabb;
            let mid = (b.min[0] + b.max[0]) / 2.0;
            let mut y = b.min[1];
            while y < b.max[1] {
                let mut z = b.min[2];
                while z < b.max[2] {
                    if scene.material_at([mid, y, z]).is_some() {
                        keys.insert(grid.key_local([mid, y, z]));
                    }
                    z += 0.01;
                }
                y += 0.01;
            }
        }
        let keys: Vec<_> = keys.into_iter().collect();
        let m = scene.wall_metrics(&scan, &keys, &grid);
        assert!(m.both_side_cells > 1000);
        assert!(m.coverage() > 0.99, "{m:?}");
        assert_eq!(m.precision(), 1.0);
        // A voxel in the middle of a room is not in a wall.
        let mut bad = keys.clone();
        bad.push(grid.key_local([1.0, 1.0, 1.0]));
        assert!(scene.wall_metrics(&scan, &bad, &grid).voxels_in_wall < bad.len());
    }
}
