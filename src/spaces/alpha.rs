//! α-shape floor polygon of a space's voxel centres (thesis §2.3.1, §4.3.3, §5.2.5).
//!
//! # Algorithm
//! 1. Delaunay-triangulate the voxel centres (spade), in a local frame (the
//!    first point is the origin) so large projected coordinates lose no precision.
//! 2. Keep the triangles whose circumradius is below α (Edelsbrunner, Kirkpatrick
//!    & Seidel 1983, as in thesis §2.3.1); trace the boundary of the kept set
//!    into rings (region on the left), split rings at repeated vertices so every
//!    ring is simple, and group them into parts (edge-connected components).
//! 3. Choose α automatically unless fixed ([`AlphaParams::fixed`](super::AlphaParams::fixed)): the
//!    smallest α on the ladder `alpha.min_voxels · alpha.step^k` (in voxel
//!    sizes, up to `alpha.max_voxels`) at which no hole smaller than
//!    `min_hole_area` is left and there are no more significant parts than at
//!    the top of the ladder. The dropouts inside a space measure the noise;
//!    the α that closes them closes the notches of the same size on its edge,
//!    and nothing larger is bridged.
//! 4. Drop parts smaller than `min_component_area`, fill holes smaller than
//!    `min_hole_area`, simplify every ring with Douglas-Peucker (Douglas &
//!    Peucker 1973, thesis §2.3.2; the tolerance is halved until the polygon is
//!    valid), then offset outwards by half a voxel with mitred corners: voxel
//!    centres lie half a voxel inside the footprint of their voxels, so this
//!    restores the footprint's outer edge (exactly for axis-parallel walls;
//!    within (√2−1)/2 voxel on diagonal ones).
//!
//! Areas are compared on the estimated *footprint* (after the offset `d`):
//! `A + P·d + 4d²` for a part, `A − P·d + 4d²` for a hole (exact for rectangles).
//!
//! # Examples
//! ```
//! use indoorload::spaces::{alpha::alpha_shape, SpaceParams};
//! use geo::Area;
//! let h = 0.07;
//! // 4 m x 2 m of voxels at a large projected offset
//! let pts: Vec<[f64; 2]> = (0..57)
//!     .flat_map(|i| (0..28).map(move |j| [85000.0 + (i as f64 + 0.5) * h, 446000.0 + (j as f64 + 0.5) * h]))
//!     .collect();
//! let s = alpha_shape(&pts, h, &SpaceParams::default()).unwrap();
//! assert_eq!(s.polygon.0.len(), 1);
//! assert!((s.polygon.unsigned_area() - 57.0 * 28.0 * h * h).abs() < 0.01);
//! ```

use std::collections::HashMap;

use geo::algorithm::buffer::{BufferStyle, LineJoin};
use geo::orient::Direction;
use geo::{Buffer, Coord, LineString, MultiPolygon, Orient, Polygon, Simplify, Translate, Validation};
use spade::{DelaunayTriangulation, Point2, Triangulation};

use super::SpaceParams;
use crate::geom::{UnionFind, point_in_ring};

/// Mitre limit of the half-voxel offset: corners with an interior angle of at
/// least this many radians stay sharp (right angles and the 45° steps of a
/// voxel boundary), sharper spikes are bevelled.
const MITRE_MIN_ANGLE: f64 = std::f64::consts::FRAC_PI_8;

/// How many times the Douglas-Peucker tolerance is halved to get a valid polygon.
const SIMPLIFY_RETRIES: usize = 6;

/// The floor polygon of one space.
#[derive(Debug, Clone, PartialEq)]
pub struct AlphaShape {
    /// The polygon(s) in world coordinates: exteriors counter-clockwise, holes
    /// clockwise, simplified and offset to the voxel footprint.
    pub polygon: MultiPolygon<f64>,
    /// The α used, in metres (circumradius limit).
    pub alpha: f64,
    /// True when α was chosen automatically, false when fixed by [`AlphaParams::fixed`](super::AlphaParams::fixed).
    pub automatic: bool,
    /// How many α values were evaluated.
    pub levels_tried: usize,
}

/// Why no α-shape could be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AlphaError {
    /// Fewer than three distinct points (no triangle possible).
    #[error("an α-shape needs at least 3 distinct points, got {got}")]
    TooFewPoints {
        /// Distinct points given.
        got: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("voxel centre {index} is not finite: ({x}, {y})")]
    NonFinitePoint {
        /// Index in the input slice.
        index: usize,
        /// x as given.
        x: f64,
        /// y as given.
        y: f64,
    },
    /// The voxel size is not a positive finite number.
    #[error("voxel size {voxel_size} must be positive and finite")]
    BadVoxelSize {
        /// As given.
        voxel_size: f64,
    },
    /// spade refused the points.
    #[error("Delaunay triangulation failed: {reason}")]
    Triangulation {
        /// spade's message.
        reason: String,
    },
    /// Every part is smaller than `min_component_area` (or all points are collinear).
    #[error(
        "no part of the α-shape (α = {alpha} m) reaches spaces.min_component_area = {min_area} m²; \
         lower it or check the space's voxels"
    )]
    Empty {
        /// The α tried last, metres.
        alpha: f64,
        /// `SpaceParams::min_component_area`.
        min_area: f64,
    },
}

/// α-shape of a space's floor voxel centres, simplified and offset to the voxel
/// footprint, with α chosen per space unless [`AlphaParams::fixed`](super::AlphaParams::fixed) fixes it.
///
/// # Parameters
/// - `points`: floor voxel centres (x, y) in world coordinates.
/// - `voxel_size`: voxel edge in metres.
/// - `params`: α ladder, hole and part thresholds, simplification, offset.
///
/// # Returns
/// The polygon and the α used; see the [module docs](self) for the algorithm.
pub fn alpha_shape(points: &[[f64; 2]], voxel_size: f64, params: &SpaceParams) -> Result<AlphaShape, AlphaError> {
    if !(voxel_size.is_finite() && voxel_size > 0.0) {
        return Err(AlphaError::BadVoxelSize { voxel_size });
    }
    let tri = Triangles::new(points)?;
    let offset = params.boundary_offset_voxels * voxel_size;
    let judge = Judge { offset, min_hole: params.min_hole_area, min_part: params.min_component_area };

    let (alpha, shape, automatic, levels_tried) = match params.alpha.fixed {
        Some(a) => (a, tri.shape(a), false, 1),
        None => {
            let ladder = alpha_ladder(params, voxel_size);
            let top_alpha = *ladder.last().expect("ladder has at least one step");
            let top = tri.shape(top_alpha);
            let top_parts = judge.significant_parts(&top);
            let mut chosen = None;
            let mut tried = 1;
            for &a in &ladder[..ladder.len() - 1] {
                tried += 1;
                let s = tri.shape(a);
                if judge.small_holes(&s) == 0 && judge.significant_parts(&s) <= top_parts {
                    chosen = Some((a, s));
                    break;
                }
            }
            let (a, s) = chosen.unwrap_or((top_alpha, top));
            (a, s, true, tried)
        }
    };

    let polys = judge.polygons(&shape);
    if polys.is_empty() {
        return Err(AlphaError::Empty { alpha, min_area: params.min_component_area });
    }
    let simplified: Vec<Polygon<f64>> =
        polys.into_iter().map(|p| simplify_valid(p, params.simplify_tolerance)).collect();
    let mp = MultiPolygon(simplified);
    let grown = if offset > 0.0 {
        mp.buffer_with_style(BufferStyle::new(offset).line_join(LineJoin::Miter(MITRE_MIN_ANGLE)))
    } else {
        mp
    };
    let polygon = grown.translate(tri.origin[0], tri.origin[1]).orient(Direction::Default);
    Ok(AlphaShape { polygon, alpha, automatic, levels_tried })
}

/// Relative tolerance of the α ladder's top: a step within this share of
/// `alpha.max_voxels` differs from it only by rounding and is not added.
const LADDER_TOP_TOLERANCE: f64 = 1e-9;

/// The automatic α values in metres, ascending: `alpha.min_voxels · alpha.step^k`
/// voxels, ending exactly at `alpha.max_voxels`.
pub fn alpha_ladder(params: &SpaceParams, voxel_size: f64) -> Vec<f64> {
    let top = params.alpha.max_voxels * voxel_size;
    let mut out = Vec::new();
    let mut a = params.alpha.min_voxels * voxel_size;
    // LADDER_TOP_TOLERANCE: do not add a step that only differs from `top` by rounding
    while a < top * (1.0 - LADDER_TOP_TOLERANCE) && params.alpha.step > 1.0 {
        out.push(a);
        a *= params.alpha.step;
    }
    out.push(top);
    out
}

/// Raw α-shape of points (no simplification, no offset, no thresholds): one
/// polygon per simple exterior ring with the holes inside it, in the input's
/// coordinates. For inspection and tests.
pub fn raw_alpha_shape(points: &[[f64; 2]], alpha: f64) -> Result<MultiPolygon<f64>, AlphaError> {
    let tri = Triangles::new(points)?;
    let judge = Judge { offset: 0.0, min_hole: 0.0, min_part: 0.0 };
    let shape = tri.shape(alpha);
    Ok(MultiPolygon(judge.polygons(&shape)).translate(tri.origin[0], tri.origin[1]))
}

/// Douglas-Peucker on every ring; the tolerance is halved until the polygon is
/// valid (DP does not preserve topology), down to no simplification.
fn simplify_valid(p: Polygon<f64>, tolerance: f64) -> Polygon<f64> {
    // DP keeps a closed ring's first vertex and may cut any other corner by up
    // to the tolerance; starting each ring at its vertex farthest from the
    // ring's centre puts the anchor on a true corner
    let p = Polygon::new(start_at_extreme(p.exterior()), p.interiors().iter().map(start_at_extreme).collect());
    let mut tol = tolerance;
    for _ in 0..SIMPLIFY_RETRIES {
        if tol <= 0.0 {
            break;
        }
        let s = p.simplify(tol);
        if s.exterior().0.len() >= 4 && s.is_valid() {
            return s;
        }
        tol *= 0.5;
    }
    p
}

/// The closed ring rotated to start (and end) at its vertex farthest from the
/// mean of its vertices.
fn start_at_extreme(ring: &LineString<f64>) -> LineString<f64> {
    let pts = &ring.0;
    if pts.len() < 4 {
        return ring.clone();
    }
    let open = &pts[..pts.len() - 1];
    let n = open.len() as f64;
    let (mx, my) = open.iter().fold((0.0, 0.0), |(x, y), c| (x + c.x / n, y + c.y / n));
    let far = open
        .iter()
        .enumerate()
        .max_by(|a, b| {
            let da = (a.1.x - mx).powi(2) + (a.1.y - my).powi(2);
            let db = (b.1.x - mx).powi(2) + (b.1.y - my).powi(2);
            da.total_cmp(&db)
        })
        .map_or(0, |(i, _)| i);
    let mut out: Vec<Coord<f64>> = open[far..].iter().chain(&open[..far]).copied().collect();
    out.push(out[0]);
    LineString(out)
}

/// The Delaunay triangulation of the centres with per-face circumradius and area.
struct Triangles {
    dt: DelaunayTriangulation<Point2<f64>>,
    origin: [f64; 2],
    /// Circumradius by face index (outer face: infinity).
    radius: Vec<f64>,
    /// Area by face index.
    area: Vec<f64>,
}

/// One traced boundary ring of a kept set.
struct Ring {
    pts: Vec<[f64; 2]>,
    /// Signed (shoelace) area: > 0 exterior, < 0 hole.
    area: f64,
    perimeter: f64,
    /// Union-find root of its part.
    part: usize,
}

/// The α-shape at one α: its rings and the area of each part.
struct Shape {
    rings: Vec<Ring>,
    part_area: HashMap<usize, f64>,
}

impl Triangles {
    fn new(points: &[[f64; 2]]) -> Result<Self, AlphaError> {
        for (index, p) in points.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(AlphaError::NonFinitePoint { index, x: p[0], y: p[1] });
            }
        }
        let origin = points.first().copied().unwrap_or([0.0, 0.0]);
        let local: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p[0] - origin[0], p[1] - origin[1])).collect();
        let dt = DelaunayTriangulation::<Point2<f64>>::bulk_load(local)
            .map_err(|e| AlphaError::Triangulation { reason: format!("{e:?}") })?;
        if dt.num_inner_faces() == 0 {
            return Err(AlphaError::TooFewPoints { got: dt.num_vertices() });
        }
        let n = dt.num_all_faces();
        let mut radius = vec![f64::INFINITY; n];
        let mut area = vec![0.0; n];
        for f in dt.inner_faces() {
            let [a, b, c] = f.positions();
            let i = f.fix().index();
            area[i] = f.area();
            radius[i] = circumradius([a.x, a.y], [b.x, b.y], [c.x, c.y]);
        }
        Ok(Self { dt, origin, radius, area })
    }

    /// Rings and parts of the set of triangles with circumradius < `alpha`.
    fn shape(&self, alpha: f64) -> Shape {
        let n = self.dt.num_all_faces();
        let kept: Vec<bool> = self.radius.iter().map(|&r| r < alpha).collect();
        let mut uf = UnionFind::new(n);
        for f in self.dt.inner_faces() {
            let i = f.fix().index();
            if !kept[i] {
                continue;
            }
            for e in f.adjacent_edges() {
                if let Some(g) = e.rev().face().as_inner() {
                    let j = g.fix().index();
                    if kept[j] {
                        uf.union(i, j);
                    }
                }
            }
        }
        let mut part_area: HashMap<usize, f64> = HashMap::new();
        for f in self.dt.inner_faces() {
            let i = f.fix().index();
            if kept[i] {
                *part_area.entry(uf.find(i)).or_insert(0.0) += self.area[i];
            }
        }

        let is_kept_inner = |face: spade::handles::FaceHandle<'_, spade::handles::PossiblyOuterTag, _, _, _, _>| {
            face.as_inner().is_some_and(|g| kept[g.fix().index()])
        };
        let mut used = vec![false; self.dt.num_directed_edges()];
        let mut rings = Vec::new();
        for f in self.dt.inner_faces() {
            let fi = f.fix().index();
            if !kept[fi] {
                continue;
            }
            for e0 in f.adjacent_edges() {
                if used[e0.fix().index()] || is_kept_inner(e0.rev().face()) {
                    continue;
                }
                // Trace the boundary with the kept region on the left: from the
                // end of the current edge, turn clockwise through the fan of kept
                // triangles until an edge whose other side is not kept.
                let mut ids: Vec<usize> = Vec::new();
                let mut cur = e0;
                let mut guard = 0usize;
                loop {
                    used[cur.fix().index()] = true;
                    ids.push(cur.from().fix().index());
                    let mut h = cur.next();
                    while is_kept_inner(h.rev().face()) {
                        h = h.rev().next();
                    }
                    cur = h;
                    guard += 1;
                    if cur.fix() == e0.fix() || guard > used.len() {
                        break;
                    }
                }
                let part = uf.find(fi);
                for simple in split_at_repeats(&ids) {
                    let pts: Vec<[f64; 2]> = simple
                        .iter()
                        .map(|&v| {
                            let p = self.dt.vertex(spade::handles::FixedVertexHandle::from_index(v)).position();
                            [p.x, p.y]
                        })
                        .collect();
                    if pts.len() < 3 {
                        continue;
                    }
                    let (area, perimeter) = ring_area_perimeter(&pts);
                    rings.push(Ring { pts, area, perimeter, part });
                }
            }
        }
        Shape { rings, part_area }
    }
}

/// Footprint-area bookkeeping of a [`Shape`].
struct Judge {
    offset: f64,
    min_hole: f64,
    min_part: f64,
}

impl Judge {
    /// Estimated footprint area of each part after the offset.
    fn part_footprints(&self, s: &Shape) -> HashMap<usize, f64> {
        let d = self.offset;
        let mut perim: HashMap<usize, f64> = HashMap::new();
        for r in s.rings.iter().filter(|r| r.area > 0.0) {
            *perim.entry(r.part).or_insert(0.0) += r.perimeter;
        }
        s.part_area
            .iter()
            .map(|(&k, &a)| (k, a + perim.get(&k).copied().unwrap_or(0.0) * d + 4.0 * d * d))
            .collect()
    }

    fn hole_footprint(&self, r: &Ring) -> f64 {
        let d = self.offset;
        (-r.area - r.perimeter * d + 4.0 * d * d).max(0.0)
    }

    fn significant_parts(&self, s: &Shape) -> usize {
        self.part_footprints(s).values().filter(|&&a| a >= self.min_part).count()
    }

    fn small_holes(&self, s: &Shape) -> usize {
        let parts = self.part_footprints(s);
        s.rings
            .iter()
            .filter(|r| r.area < 0.0 && parts.get(&r.part).copied().unwrap_or(0.0) >= self.min_part)
            .filter(|r| self.hole_footprint(r) < self.min_hole)
            .count()
    }

    /// Polygons of the significant parts, holes below the threshold filled.
    fn polygons(&self, s: &Shape) -> Vec<Polygon<f64>> {
        let parts = self.part_footprints(s);
        let keep_part = |p: usize| parts.get(&p).copied().unwrap_or(0.0) >= self.min_part;
        let mut exteriors: Vec<(usize, &Ring)> = Vec::new();
        let mut holes: Vec<&Ring> = Vec::new();
        for r in &s.rings {
            if !keep_part(r.part) {
                continue;
            }
            if r.area > 0.0 {
                exteriors.push((r.part, r));
            } else if r.area < 0.0 && self.hole_footprint(r) >= self.min_hole {
                holes.push(r);
            }
        }
        let mut interiors: Vec<Vec<LineString<f64>>> = vec![Vec::new(); exteriors.len()];
        for h in holes {
            let candidates: Vec<usize> =
                exteriors.iter().enumerate().filter(|(_, (p, _))| *p == h.part).map(|(i, _)| i).collect();
            let target = if candidates.len() == 1 {
                Some(candidates[0])
            } else {
                // several exteriors in one part (pinched): the one containing the hole
                let probe = hole_probe(&h.pts);
                candidates.into_iter().find(|&i| point_in_ring(probe, &exteriors[i].1.pts))
            };
            if let Some(i) = target {
                interiors[i].push(to_linestring(&h.pts));
            }
        }
        exteriors
            .iter()
            .zip(interiors)
            .map(|((_, r), holes)| Polygon::new(to_linestring(&r.pts), holes))
            .collect()
    }
}

/// How far into a hole its probe point lies, as a share of the hole
/// ring's first edge (the probe is that edge's midpoint pushed along its
/// right normal): a thousandth, inside any hole the ring encloses.
const HOLE_PROBE_OFFSET: f64 = 1e-3;

/// A point inside the region a clockwise hole ring encloses: the midpoint of
/// its first edge, pushed a little to the right (into the hole).
fn hole_probe(pts: &[[f64; 2]]) -> [f64; 2] {
    let (a, b) = (pts[0], pts[1]);
    let m = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    // right normal of a clockwise ring points into the hole
    [m[0] + dy * HOLE_PROBE_OFFSET, m[1] - dx * HOLE_PROBE_OFFSET]
}

fn to_linestring(pts: &[[f64; 2]]) -> LineString<f64> {
    let mut c: Vec<Coord<f64>> = pts.iter().map(|p| Coord { x: p[0], y: p[1] }).collect();
    c.push(c[0]);
    LineString(c)
}

/// Split a closed vertex sequence at repeated vertices into simple cycles.
fn split_at_repeats(ids: &[usize]) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut stack: Vec<usize> = Vec::with_capacity(ids.len());
    let mut pos: HashMap<usize, usize> = HashMap::new();
    for &v in ids {
        if let Some(&i) = pos.get(&v) {
            let cycle: Vec<usize> = stack.drain(i + 1..).collect();
            for u in &cycle {
                pos.remove(u);
            }
            let mut c = vec![v];
            c.extend(cycle);
            out.push(c);
        } else {
            pos.insert(v, stack.len());
            stack.push(v);
        }
    }
    if !stack.is_empty() {
        out.push(stack);
    }
    out
}

/// Shoelace area (signed) and perimeter of a closed ring given without repeat.
pub(crate) fn ring_area_perimeter(pts: &[[f64; 2]]) -> (f64, f64) {
    let n = pts.len();
    let mut a2 = 0.0;
    let mut per = 0.0;
    for i in 0..n {
        let p = pts[i];
        let q = pts[(i + 1) % n];
        a2 += p[0] * q[1] - q[0] * p[1];
        per += ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt();
    }
    (a2 / 2.0, per)
}

/// Circumradius of a triangle, `abc / 4K`; infinite when degenerate.
pub(crate) fn circumradius(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let la = ((b[0] - c[0]).powi(2) + (b[1] - c[1]).powi(2)).sqrt();
    let lb = ((a[0] - c[0]).powi(2) + (a[1] - c[1]).powi(2)).sqrt();
    let lc = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let k2 = ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs();
    if k2 == 0.0 { f64::INFINITY } else { la * lb * lc / (2.0 * k2) }
}

#[cfg(test)]
mod test {
    use super::*;
    use geo::{Area, Contains, Point};

    const H: f64 = 0.07;

    /// Voxel centres of the cells (i, j) for which `keep` holds, in a grid at a large offset.
    fn grid(ni: i32, nj: i32, keep: impl Fn(i32, i32) -> bool) -> Vec<[f64; 2]> {
        let mut v = Vec::new();
        for i in 0..ni {
            for j in 0..nj {
                if keep(i, j) {
                    v.push([85000.0 + (i as f64 + 0.5) * H, 446000.0 + (j as f64 + 0.5) * H]);
                }
            }
        }
        v
    }

    fn w(x: f64, y: f64) -> Point<f64> {
        Point::new(85000.0 + x, 446000.0 + y)
    }

    #[test]
    fn filled_rectangle_is_one_ccw_polygon_of_the_footprint_area() {
        // 6.02 m x 2.94 m footprint
        let pts = grid(86, 42, |_, _| true);
        let s = alpha_shape(&pts, H, &SpaceParams::default()).unwrap();
        assert_eq!(s.polygon.0.len(), 1);
        let p = &s.polygon.0[0];
        assert!(p.interiors().is_empty());
        let truth = 86.0 * 42.0 * H * H;
        assert!((p.unsigned_area() - truth).abs() / truth < 0.02, "{} vs {truth}", p.unsigned_area());
        assert!(p.signed_area() > 0.0, "exterior must be counter-clockwise");
        assert!(s.automatic);
        assert!((s.alpha - 0.75 * H).abs() < 1e-12, "a gap-free grid needs the bottom of the ladder, got {}", s.alpha);
    }

    #[test]
    fn l_shape_keeps_its_concave_corner() {
        // legs 2.1 m wide, outer 8.4 m x 8.4 m
        let pts = grid(120, 120, |i, j| i < 30 || j < 30);
        let s = alpha_shape(&pts, H, &SpaceParams::default()).unwrap();
        assert_eq!(s.polygon.0.len(), 1);
        let truth = (120.0 * 120.0 - 90.0 * 90.0) * H * H;
        let a = s.polygon.unsigned_area();
        assert!((a - truth).abs() / truth < 0.03, "{a} vs {truth}");
        // a point in the notch, near the reflex corner, is outside; one in the corner square inside
        assert!(!s.polygon.contains(&w(2.1 + 0.3, 2.1 + 0.3)));
        assert!(s.polygon.contains(&w(2.1 - 0.2, 2.1 - 0.2)));
        assert!(s.polygon.contains(&w(1.0, 1.0)));
    }

    #[test]
    fn one_metre_hole_is_kept_and_single_voxel_dropouts_are_filled() {
        // 6 m x 6 m, a 1.05 m x 1.05 m hole, and scattered single missing voxels
        let pts = grid(86, 86, |i, j| {
            let hole = (40..55).contains(&i) && (40..55).contains(&j);
            let dropout = (i * 7 + j * 13) % 53 == 0 && !(i == 0 || j == 0 || i == 85 || j == 85);
            !hole && !dropout
        });
        let s = alpha_shape(&pts, H, &SpaceParams::default()).unwrap();
        assert_eq!(s.polygon.0.len(), 1);
        let p = &s.polygon.0[0];
        assert_eq!(p.interiors().len(), 1, "only the 1 m hole survives");
        let hole = Polygon::new(p.interiors()[0].clone(), vec![]);
        let ha = hole.unsigned_area();
        let truth = 15.0 * 15.0 * H * H;
        // dropouts along the hole's edge make notches; Douglas-Peucker at
        // 3 voxels may then cut a corner of this 15-voxel hole by up to 3
        // voxels (measured: -12.5 %), so allow 15 %
        assert!((ha - truth).abs() / truth < 0.15, "hole {ha} vs {truth}");
        assert!(s.alpha > 0.75 * H, "dropouts must have raised α");
        assert!(!s.polygon.contains(&w(47.5 * H, 47.5 * H)));
    }

    #[test]
    fn two_blobs_a_metre_apart_stay_two_polygons() {
        // two 2.1 m squares, 1.05 m gap (15 voxels)
        let pts = grid(75, 30, |i, _| i < 30 || i >= 45);
        let s = alpha_shape(&pts, H, &SpaceParams::default()).unwrap();
        assert_eq!(s.polygon.0.len(), 2);
        let truth = 2.0 * 30.0 * 30.0 * H * H;
        assert!((s.polygon.unsigned_area() - truth).abs() / truth < 0.02);
        assert!(!s.polygon.contains(&w(37.5 * H, 15.0 * H)));
    }

    #[test]
    fn a_fixed_alpha_is_used_as_given() {
        let pts = grid(30, 30, |_, _| true);
        let p = SpaceParams { alpha: crate::spaces::AlphaParams { fixed: Some(0.2), ..Default::default() }, ..Default::default() };
        let s = alpha_shape(&pts, H, &p).unwrap();
        assert!(!s.automatic);
        assert_eq!(s.alpha, 0.2);
    }

    #[test]
    fn bad_input_is_named() {
        let e = alpha_shape(&[[0.0, 0.0], [f64::NAN, 1.0], [1.0, 1.0]], H, &SpaceParams::default()).unwrap_err();
        assert!(matches!(e, AlphaError::NonFinitePoint { index: 1, .. }), "{e:?}");
        let e = alpha_shape(&[[0.0, 0.0], [1.0, 1.0]], H, &SpaceParams::default()).unwrap_err();
        assert!(matches!(e, AlphaError::TooFewPoints { got: 2 }), "{e:?}");
        let e = alpha_shape(&[[0.0, 0.0], [1.0, 1.0], [0.0, 1.0]], 0.0, &SpaceParams::default()).unwrap_err();
        assert!(matches!(e, AlphaError::BadVoxelSize { .. }));
        // a speck smaller than min_component_area
        let e = alpha_shape(&grid(3, 3, |_, _| true), H, &SpaceParams::default()).unwrap_err();
        assert!(matches!(e, AlphaError::Empty { .. }), "{e:?}");
    }

    #[test]
    fn pinched_rings_are_split_into_simple_rings() {
        let r = split_at_repeats(&[1, 2, 3, 4, 2, 5, 6]);
        assert_eq!(r, vec![vec![2, 3, 4], vec![1, 2, 5, 6]]);
    }
}
