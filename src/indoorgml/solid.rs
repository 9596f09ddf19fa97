//! Extrusion of a floor polygon (with holes) into the closed, outward-oriented
//! boundary of a prism: the `gml:Shell` of a cell's `gml:Solid`.
//!
//! # Algorithm
//! The thesis models every space as a 2D α-shape polygon at floor level and
//! notes that "the 2D model can be extruded to a 3D model, using height
//! information from the point cloud" (Flikweert 2019, §4.3.3). The prism of a
//! polygon `P` between `z0 < z1` is bounded by
//! 1. the floor `P × {z0}`, facing down (its rings reversed),
//! 2. the ceiling `P × {z1}`, facing up,
//! 3. one vertical quad `a0 b0 b1 a1` per ring edge `a → b`.
//!
//! With the exterior counter-clockwise and holes clockwise, the quad's normal
//! `(b − a) × ẑ` points to the right of `a → b`, which is away from the
//! polygon's interior for both kinds of ring, so every face points out of the
//! solid. Each edge of the shell is then used by exactly two faces in opposite
//! directions (the GML / ISO 19107 condition for a closed, consistently
//! oriented shell). Rings are first cleaned of repeated consecutive points
//! and re-oriented, so input orientation does not matter.
//!
//! A ramp's floor is not level: its cell follows the slope ([`Floor::Ramp`],
//! issue 14). The floor is then `P` lifted onto the plane through the ramp's
//! lowest and highest end, rising along the line between them; the ceiling
//! stays level (the storey's). Each wall quad `a0 b0 b1 a1` still lies in the
//! vertical plane through `a b`, so every face stays planar and the shell
//! closed; only the floor corners move.

use crate::model::Polygon2;

/// A planar polygon in 3D: the exterior ring and the holes, each open
/// (first point != last; the writer closes them).
#[derive(Debug, Clone, PartialEq)]
pub struct Face3 {
    /// Exterior ring; seen from the side its normal points to, counter-clockwise.
    pub exterior: Vec<[f64; 3]>,
    /// Inner rings, opposite to the exterior.
    pub holes: Vec<Vec<[f64; 3]>>,
}

/// A ring of a polygon that has fewer than 3 distinct corners.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DegenerateRing {
    /// 0 = exterior, k = the k-th hole (1-based).
    pub ring: usize,
    /// Distinct consecutive points left after cleaning.
    pub distinct: usize,
}

pub use crate::geom::signed_area2;

/// Drop repeated consecutive points and a closing point equal to the first.
pub fn clean_ring(ring: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(ring.len());
    for &p in ring {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    while out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    out
}

/// Minimum distinct corners of a ring.
const MIN_RING_POINTS: usize = 3;

/// Clean every ring and orient the exterior counter-clockwise, holes
/// clockwise (the orientation of `crate::model::Polygon2` and RFC 7946).
///
/// # Returns
/// The normalised polygon, or the first ring with fewer than 3 distinct points.
pub fn normalise_polygon(p: &Polygon2) -> Result<Polygon2, DegenerateRing> {
    let orient = |ring: &[[f64; 2]], ccw: bool, index: usize| {
        let mut r = clean_ring(ring);
        if r.len() < MIN_RING_POINTS {
            return Err(DegenerateRing { ring: index, distinct: r.len() });
        }
        if (signed_area2(&r) > 0.0) != ccw {
            r.reverse();
        }
        Ok(r)
    };
    Ok(Polygon2 {
        exterior: orient(&p.exterior, true, 0)?,
        holes: p
            .holes
            .iter()
            .enumerate()
            .map(|(k, h)| orient(h, false, k + 1))
            .collect::<Result<_, _>>()?,
    })
}

/// Distance from `p` to the infinite line through `a` and `b` (to `a` when
/// `a == b`).
fn line_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let len = ab[0].hypot(ab[1]);
    let ap = [p[0] - a[0], p[1] - a[1]];
    if len == 0.0 {
        return ap[0].hypot(ap[1]);
    }
    (ab[0] * ap[1] - ab[1] * ap[0]).abs() / len
}

use crate::geom::dist2d as dist;

/// Snap a ring to a tolerance: merge consecutive corners closer than `tol`
/// and drop every corner that lies within `tol` of the line through its two
/// neighbours (collinear corners and zero-area spikes), until no such corner
/// is left.
///
/// # Algorithm
/// Validators of GML solids snap coordinates at a tolerance (val3dity's
/// default `snap_tol` is 1 mm) and then see an edge shorter than it as a
/// repeated point and a corner on a straight edge as a non-manifold or
/// degenerate face. Both passes only remove corners, so the result's
/// boundary stays within `tol` of the input's. The pair of passes is
/// repeated until nothing changes (a removal can make a neighbour
/// collinear).
///
/// # Returns
/// The open ring; fewer than 3 corners when the ring collapses at `tol`.
pub fn simplify_ring(ring: &[[f64; 2]], tol: f64) -> Vec<[f64; 2]> {
    let mut r = clean_ring(ring);
    loop {
        let before = r.len();
        // 1. merge consecutive corners closer than tol (keep the first)
        let mut out: Vec<[f64; 2]> = Vec::with_capacity(r.len());
        for &p in &r {
            if out.last().is_none_or(|q| dist(*q, p) >= tol) {
                out.push(p);
            }
        }
        while out.len() > 1 && dist(out[0], out[out.len() - 1]) < tol {
            out.pop();
        }
        // 2. drop corners within tol of the line through their neighbours
        let mut i = 0;
        while out.len() >= MIN_RING_POINTS && i < out.len() {
            let n = out.len();
            let (a, p, b) = (out[(i + n - 1) % n], out[i], out[(i + 1) % n]);
            if line_distance(p, a, b) < tol || dist(a, b) < tol {
                out.remove(i);
                i = i.saturating_sub(1);
            } else {
                i += 1;
            }
        }
        r = out;
        if r.len() == before || r.len() < MIN_RING_POINTS {
            return r;
        }
    }
}

/// [`simplify_ring`] on every ring of a normalised polygon, orientation kept.
///
/// # Returns
/// `None` when the exterior collapses (fewer than 3 corners left, or an
/// area below `tol²`); holes that collapse are dropped.
pub fn simplify_polygon(p: &Polygon2, tol: f64) -> Option<Polygon2> {
    let keep = |r: Vec<[f64; 2]>| (r.len() >= MIN_RING_POINTS && signed_area2(&r).abs() / 2.0 >= tol * tol).then_some(r);
    let exterior = keep(simplify_ring(&p.exterior, tol))?;
    let holes = p.holes.iter().filter_map(|h| keep(simplify_ring(h, tol))).collect();
    Some(Polygon2 { exterior, holes })
}

/// [`simplify_polygon`] that never grows the polygon, for the pieces of a
/// cut that must stay out of the cell that cut them
/// ([`super::partition::partition`]).
///
/// # Algorithm
/// A corner closer than `tol` to a neighbour, or within `tol` of the line
/// through its two neighbours, is dropped only where it is convex (a left
/// turn: in a normalised polygon the interior lies left of every ring), so
/// the triangle it leaves is cut off the polygon, never added to it; repeated
/// until no such corner is left. A reflex corner within `tol` of its
/// neighbours' line, which [`simplify_polygon`] would drop (pushing the edge
/// up to `tol` into the neighbour), is dropped only when the sliver it adds
/// is smaller than `tol²`; otherwise it is moved into the polygon until it
/// lies `tol` off the line (a notch a 1 mm snap sees, never a bulge).
///
/// # Returns
/// `None` when the exterior collapses; holes that collapse are dropped.
pub fn simplify_polygon_inward(p: &Polygon2, tol: f64) -> Option<Polygon2> {
    let ring = |ring: &[[f64; 2]]| {
        let mut r = clean_ring(ring);
        let mut pushes = 0;
        while r.len() >= MIN_RING_POINTS {
            let n = r.len();
            let drop = (0..n).find(|&i| {
                let (a, p, b) = (r[(i + n - 1) % n], r[i], r[(i + 1) % n]);
                let near = dist(a, p) < tol || dist(p, b) < tol || line_distance(p, a, b) < tol;
                near && crate::geom::orient(a, p, b) >= 0.0
            });
            if let Some(i) = drop {
                r.remove(i);
                continue;
            }
            // A reflex corner within tol of its neighbours' line: dropped when the sliver it adds is
            // below tol² (the overlap the partition ignores), else pushed into the polygon to tol off
            // the line (shrinking it), so no corner is left that a 1 mm snap would see as collinear.
            let reflex = (0..n).find(|&i| {
                let (a, p, b) = (r[(i + n - 1) % n], r[i], r[(i + 1) % n]);
                dist(a, b) >= tol && line_distance(p, a, b) < tol
            });
            let Some(i) = reflex else { break };
            let (a, p, b) = (r[(i + n - 1) % n], r[i], r[(i + 1) % n]);
            if crate::geom::orient(a, p, b).abs() / 2.0 < tol * tol || pushes >= n {
                r.remove(i);
            } else {
                // the unit normal of a → b to its left, the polygon's interior side
                let l = dist(a, b);
                let nrm = [-(b[1] - a[1]) / l, (b[0] - a[0]) / l];
                let deepen = tol * (1.0 + 1e-6) - line_distance(p, a, b);
                r[i] = [p[0] + nrm[0] * deepen, p[1] + nrm[1] * deepen];
                pushes += 1;
            }
        }
        r
    };
    let keep = |r: Vec<[f64; 2]>| (r.len() >= MIN_RING_POINTS && signed_area2(&r).abs() / 2.0 >= tol * tol).then_some(r);
    let exterior = keep(ring(&p.exterior))?;
    let holes = p.holes.iter().filter_map(|h| keep(ring(h))).collect();
    Some(Polygon2 { exterior, holes })
}

/// The floor surface of a cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Floor {
    /// Level at this height.
    Level(f64),
    /// A ramp: the plane through `origin` rising `rise` (m per m, as a
    /// vector: the gradient) in the plane.
    Ramp {
        /// A point of the plane (the ramp's lowest end).
        origin: [f64; 3],
        /// ∂z/∂x, ∂z/∂y.
        rise: [f64; 2],
    },
}

impl Floor {
    /// The plane through the lowest end `lo` and the highest end `hi` of a
    /// ramp, rising along `lo → hi` and level across it; level at `lo`'s
    /// height when the two are closer than `tol` in plan or in height.
    pub fn ramp(lo: [f64; 3], hi: [f64; 3], tol: f64) -> Floor {
        let (dx, dy, dz) = (hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
        let run2 = dx * dx + dy * dy;
        if run2 < tol * tol || dz.abs() < tol {
            return Floor::Level(lo[2]);
        }
        Floor::Ramp { origin: lo, rise: [dz * dx / run2, dz * dy / run2] }
    }

    /// Height of the floor at `p`.
    pub fn z_at(&self, p: [f64; 2]) -> f64 {
        match *self {
            Floor::Level(z) => z,
            Floor::Ramp { origin, rise } => origin[2] + rise[0] * (p[0] - origin[0]) + rise[1] * (p[1] - origin[1]),
        }
    }

    /// Lowest floor height over the corners of `parts` (the floor's lowest
    /// point over them: it is planar); `None` without corners.
    pub fn lowest(&self, parts: &[Polygon2]) -> Option<f64> {
        self.corner_heights(parts).reduce(f64::min)
    }

    /// Highest floor height over the corners of `parts`.
    pub fn highest(&self, parts: &[Polygon2]) -> Option<f64> {
        self.corner_heights(parts).reduce(f64::max)
    }

    /// Floor height at every corner (exteriors and holes) of `parts`.
    fn corner_heights<'a>(&'a self, parts: &'a [Polygon2]) -> impl Iterator<Item = f64> + 'a {
        parts.iter().flat_map(|p| std::iter::once(&p.exterior).chain(&p.holes)).flatten().map(|q| self.z_at(*q))
    }
}

fn lift(ring: &[[f64; 2]], floor: Floor) -> Vec<[f64; 3]> {
    ring.iter().map(|p| [p[0], p[1], floor.z_at(*p)]).collect()
}

fn lift_reversed(ring: &[[f64; 2]], floor: Floor) -> Vec<[f64; 3]> {
    ring.iter().rev().map(|p| [p[0], p[1], floor.z_at(*p)]).collect()
}

/// The polygon at height `z`, facing up (a floor surface seen from above).
pub fn up_face(p: &Polygon2, z: f64) -> Face3 {
    floor_face(p, Floor::Level(z))
}

/// The polygon lifted onto `floor`, facing up.
pub fn floor_face(p: &Polygon2, floor: Floor) -> Face3 {
    Face3 { exterior: lift(&p.exterior, floor), holes: p.holes.iter().map(|h| lift(h, floor)).collect() }
}

/// The faces of the prism of `p` (normalised by [`normalise_polygon`])
/// between `z0` and `z1 > z0`: floor, ceiling, then the walls of the
/// exterior ring and of each hole in ring order. All face outward.
pub fn extrude(p: &Polygon2, z0: f64, z1: f64) -> Vec<Face3> {
    extrude_on(p, Floor::Level(z0), z1)
}

/// The faces of the solid of `p` between `floor` and the level ceiling
/// `z1` (above every floor corner): floor, ceiling, then the walls of the
/// exterior ring and of each hole in ring order. All face outward.
pub fn extrude_on(p: &Polygon2, floor: Floor, z1: f64) -> Vec<Face3> {
    let bottom = Face3 {
        exterior: lift_reversed(&p.exterior, floor),
        holes: p.holes.iter().map(|h| lift_reversed(h, floor)).collect(),
    };
    let mut faces = vec![bottom, up_face(p, z1)];
    for ring in std::iter::once(&p.exterior).chain(&p.holes) {
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            faces.push(Face3 {
                exterior: vec![[a[0], a[1], floor.z_at(a)], [b[0], b[1], floor.z_at(b)], [b[0], b[1], z1], [a[0], a[1], z1]],
                holes: Vec::new(),
            });
        }
    }
    faces
}

#[cfg(test)]
mod test {
    use super::*;
    use std::collections::HashMap;

    fn square_with_hole() -> Polygon2 {
        Polygon2 {
            // clockwise on purpose, with a repeated point and a closing point
            exterior: vec![[0.0, 0.0], [0.0, 4.0], [4.0, 4.0], [4.0, 4.0], [4.0, 0.0], [0.0, 0.0]],
            // counter-clockwise on purpose
            holes: vec![vec![[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]]],
        }
    }

    /// Signed volume by the divergence theorem (fan-triangulated faces).
    fn volume(faces: &[Face3]) -> f64 {
        let mut v = 0.0;
        for f in faces {
            for ring in std::iter::once(&f.exterior).chain(&f.holes) {
                for i in 1..ring.len() - 1 {
                    let (a, b, c) = (ring[0], ring[i], ring[i + 1]);
                    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                        + a[2] * (b[0] * c[1] - b[1] * c[0]);
                }
            }
        }
        v / 6.0
    }

    #[test]
    fn normalise_orients_and_cleans() {
        let p = normalise_polygon(&square_with_hole()).unwrap();
        assert_eq!(p.exterior.len(), 4);
        assert!(signed_area2(&p.exterior) > 0.0);
        assert!(signed_area2(&p.holes[0]) < 0.0);
        assert_eq!(signed_area2(&p.exterior), 32.0);
    }

    #[test]
    fn degenerate_hole_is_reported() {
        let mut p = square_with_hole();
        p.holes.push(vec![[3.0, 3.0], [3.5, 3.0], [3.5, 3.0]]);
        assert_eq!(normalise_polygon(&p), Err(DegenerateRing { ring: 2, distinct: 2 }));
    }

    #[test]
    fn simplify_merges_close_corners_and_drops_collinear_ones() {
        // a 4 × 3 rectangle with a corner doubled 0.4 mm away, a corner on the
        // bottom edge, one 0.2 mm off the right edge, and a zero-area spike
        let ring = vec![
            [0.0, 0.0],
            [0.0004, 0.0],
            [2.0, 0.0],
            [4.0, 0.0],
            [4.0002, 1.5],
            [4.0, 3.0],
            [2.0, 3.0],
            [2.0, 3.5],
            [2.0, 3.0],
            [0.0, 3.0],
        ];
        let r = simplify_ring(&ring, 0.001);
        assert_eq!(r, vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]]);
        // at 1e-9 m only exactly collinear corners and the spike go; the
        // 0.2 mm bend stays
        assert_eq!(simplify_ring(&ring, 1e-9), vec![[0.0, 0.0], [4.0, 0.0], [4.0002, 1.5], [4.0, 3.0], [0.0, 3.0]]);
        // a sliver collapses
        let sliver = Polygon2 { exterior: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.0005]], holes: vec![] };
        assert_eq!(simplify_polygon(&sliver, 0.001), None);
        let p = normalise_polygon(&square_with_hole()).unwrap();
        assert_eq!(simplify_polygon(&p, 0.001), Some(p.clone()), "a clean polygon is unchanged");
    }

    /// Every directed edge used once, with its opposite once: closed and
    /// consistently oriented.
    fn assert_closed(faces: &[Face3]) {
        let mut uses: HashMap<[u64; 6], i32> = HashMap::new();
        for f in faces {
            for ring in std::iter::once(&f.exterior).chain(&f.holes) {
                for i in 0..ring.len() {
                    let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                    let key = |a: [f64; 3], b: [f64; 3]| {
                        [a[0], a[1], a[2], b[0], b[1], b[2]].map(f64::to_bits)
                    };
                    *uses.entry(key(a, b)).or_default() += 1;
                }
            }
        }
        for (k, n) in &uses {
            assert_eq!(*n, 1, "directed edge used twice: {k:?}");
            let rev = [k[3], k[4], k[5], k[0], k[1], k[2]];
            assert_eq!(uses.get(&rev), Some(&1), "edge without its opposite");
        }
    }

    #[test]
    fn prism_is_closed_and_outward() {
        let p = normalise_polygon(&square_with_hole()).unwrap();
        let faces = extrude(&p, 1.0, 3.5);
        // floor + ceiling + 4 outer walls + 4 hole walls
        assert_eq!(faces.len(), 10);
        assert_closed(&faces);
        // (16 - 1) m² × 2.5 m, positive: faces point outward
        assert!((volume(&faces) - 37.5).abs() < 1e-9, "volume {}", volume(&faces));
    }

    #[test]
    fn a_ramp_cell_follows_its_slope_and_stays_closed_and_planar() {
        // ends at (0.5, 2, 0) and (3.5, 2, 0.3): 10 % along x, level along y
        let floor = Floor::ramp([0.5, 2.0, 0.0], [3.5, 2.0, 0.3], 1e-3);
        assert!((floor.z_at([0.5, 0.0]) - 0.0).abs() < 1e-12 && (floor.z_at([3.5, 4.0]) - 0.3).abs() < 1e-12);
        let p = normalise_polygon(&square_with_hole()).unwrap();
        assert!((floor.lowest(std::slice::from_ref(&p)).unwrap() + 0.05).abs() < 1e-12);
        assert!((floor.highest(std::slice::from_ref(&p)).unwrap() - 0.35).abs() < 1e-12);
        let faces = extrude_on(&p, floor, 3.0);
        assert_eq!(faces.len(), 10);
        assert_closed(&faces);
        // every face planar: each corner on the plane of the face's first three
        for f in &faces {
            let r = &f.exterior;
            let (u, v) = ([0, 1, 2].map(|k| r[1][k] - r[0][k]), [0, 1, 2].map(|k| r[2][k] - r[0][k]));
            let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
            for q in r.iter().chain(f.holes.iter().flatten()) {
                let d: f64 = (0..3).map(|k| n[k] * (q[k] - r[0][k])).sum();
                assert!(d.abs() < 1e-9, "corner {q:?} off its face's plane");
            }
        }
        // volume = area × (ceiling - floor at the area's centroid); the hole's centroid is
        // (1.5, 1.5), the square's (2, 2): centroid x = (16·2 - 1.5) / 15
        let cx = (16.0 * 2.0 - 1.5) / 15.0;
        let want = 15.0 * (3.0 - floor.z_at([cx, 0.0]));
        assert!((volume(&faces) - want).abs() < 1e-9, "volume {} want {want}", volume(&faces));
        // ends level with each other, or one above the other: a level floor
        assert_eq!(Floor::ramp([0.0, 0.0, 1.0], [3.0, 0.0, 1.0], 1e-3), Floor::Level(1.0));
        assert_eq!(Floor::ramp([0.0, 0.0, 1.0], [0.0, 0.0, 2.0], 1e-3), Floor::Level(1.0));
    }

    #[test]
    fn an_inward_snap_never_grows_the_polygon() {
        use geo::{Area, BooleanOps};
        let geo_of = |p: &Polygon2| geo::Polygon::new(p.exterior.iter().map(|q| (q[0], q[1])).collect::<Vec<_>>().into(), vec![]);
        let line_off = |r: &[[f64; 2]]| {
            let n = r.len();
            (0..n).map(|i| line_distance(r[i], r[(i + n - 1) % n], r[(i + 1) % n])).fold(f64::INFINITY, f64::min)
        };
        // A 4 m square whose bottom edge has a reflex corner 0.5 mm into the room (left by a cut along a
        // neighbour's slightly slanted wall), and a convex corner 0.5 mm out on its top edge.
        let p = Polygon2 { exterior: vec![[0.0, 0.0], [2.0, 0.0005], [4.0, 0.0], [4.0, 4.0], [2.0, 4.0005], [0.0, 4.0]], holes: vec![] };
        let tol = 0.001;
        let full = simplify_polygon(&p, tol).unwrap();
        let inward = simplify_polygon_inward(&p, tol).unwrap();
        // The usual snap drops both corners: the floor edge moves 0.5 mm out, into the cell below.
        let grown = geo_of(&full).difference(&geo_of(&p)).unsigned_area();
        assert!(grown > 1e-4, "{grown}");
        // The inward snap drops the convex corner, pushes the reflex one to 1 mm in, and stays inside.
        assert_eq!(inward.exterior.len(), 5, "{:?}", inward.exterior);
        assert!(geo_of(&inward).difference(&geo_of(&p)).unsigned_area() < 1e-12);
        assert!(line_off(&inward.exterior) >= tol, "no corner a 1 mm snap sees as collinear: {:?}", inward.exterior);
        // A reflex corner whose sliver is below tol² is simply dropped.
        let q = Polygon2 { exterior: vec![[0.0, 0.0], [0.0005, 1e-7], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]], holes: vec![] };
        assert_eq!(simplify_polygon_inward(&q, tol).unwrap().exterior.len(), 4);
    }
}
