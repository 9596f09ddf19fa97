//! 2D medial axis of a floor polygon (thesis §2.4.1, §4.4.1), pruned of noise branches.
//!
//! # Algorithm
//! 1. Densify every ring so no boundary segment is longer than `densify_step`
//!    (in a local frame: the first exterior vertex is the origin).
//! 2. Constrained Delaunay triangulation (spade) of the boundary vertices with
//!    the boundary segments as constraints; keep the triangles inside the
//!    polygon (centroid test).
//! 3. Chordal axis (Prasad 1997): every inside triangle has 0, 1 or 2
//!    boundary edges. A *sleeve* (one boundary edge) joins the midpoints of its
//!    two inner edges; a *junction* triangle (none) joins its centre
//!    (circumcentre when acute, else centroid) to the midpoints of its three
//!    edges; a *terminal* (two) ends the axis at its inner edge's midpoint. On
//!    a densified boundary the inner edges are chords across the space, so
//!    their midpoints lie on the centre line; every axis segment lies inside
//!    one triangle, hence inside the polygon.
//! 4. Prune: repeatedly remove, all at once, every leaf branch (leaf to the
//!    first vertex of degree ≥ 3) whose reach (straight distance from leaf to
//!    junction; the chordal axis zig-zags) minus `√2 · r` is below
//!    `prune_length`, where `r` is the clearance (distance to the boundary) at
//!    its junction. A right-angled corner makes a branch of length ≈ `√2 · r`
//!    whatever the width, so corners go however wide the space is; a real side
//!    corridor of length `L` is kept when `L − 0.41 r ≥ prune_length`. A
//!    component that is a single path is never pruned further.
//!
//! # Examples
//! ```
//! use indoorload::subspace::medial::medial_axis;
//! use geo::{polygon, MultiPolygon};
//! let corridor = MultiPolygon(vec![polygon![(x: 0., y: 0.), (x: 10., y: 0.), (x: 10., y: 2.), (x: 0., y: 2.)]]);
//! let ax = medial_axis(&corridor, 0.1, 0.5);
//! // one centre line along y = 1 after the corner branches are pruned
//! assert!(ax.vertices.iter().all(|p| (p[1] - 1.0).abs() < 0.05));
//! assert!(ax.length() > 7.5);
//! ```

use std::collections::HashMap;

use geo::{Contains, Coord, LineString, MultiLineString, MultiPolygon, Orient, Point, Translate, orient::Direction};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use crate::spaces::pole::signed_distance;

/// A medial axis as a graph of straight segments.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MedialAxis {
    /// Vertex positions.
    pub vertices: Vec<[f64; 2]>,
    /// Distance from each vertex to the polygon's boundary (the medial ball radius).
    pub clearance: Vec<f64>,
    /// Segments as vertex index pairs.
    pub edges: Vec<[usize; 2]>,
}

impl MedialAxis {
    /// Total length in metres.
    pub fn length(&self) -> f64 {
        self.edges.iter().map(|&[a, b]| dist(self.vertices[a], self.vertices[b])).sum()
    }

    /// The segments as a `MultiLineString` (one two-point line per edge).
    pub fn lines(&self) -> MultiLineString<f64> {
        MultiLineString(
            self.edges
                .iter()
                .map(|&[a, b]| LineString::from(vec![(self.vertices[a][0], self.vertices[a][1]), (self.vertices[b][0], self.vertices[b][1])]))
                .collect(),
        )
    }

    /// Vertex degrees.
    pub fn degrees(&self) -> Vec<usize> {
        let mut d = vec![0; self.vertices.len()];
        for &[a, b] in &self.edges {
            d[a] += 1;
            d[b] += 1;
        }
        d
    }

    fn translate(mut self, dx: f64, dy: f64) -> Self {
        for v in &mut self.vertices {
            v[0] += dx;
            v[1] += dy;
        }
        self
    }
}

/// Pruned medial axis of `polygon` in world coordinates; see the [module docs](self).
///
/// # Parameters
/// - `densify_step`: largest boundary segment in metres before triangulating.
/// - `prune_length`: branches protruding less than this (metres, beyond the
///   `√2 · r` of a corner) are removed.
///
/// # Returns
/// The axis; empty when the polygon is empty or cannot be triangulated.
pub fn medial_axis(polygon: &MultiPolygon<f64>, densify_step: f64, prune_length: f64) -> MedialAxis {
    let Some(o) = origin(polygon) else { return MedialAxis::default() };
    let local = polygon.translate(-o[0], -o[1]).orient(Direction::Default);
    medial_axis_local(&local, densify_step, prune_length).translate(o[0], o[1])
}

/// The first exterior vertex, used as the local origin.
pub(crate) fn origin(polygon: &MultiPolygon<f64>) -> Option<[f64; 2]> {
    polygon.0.first().and_then(|p| p.exterior().0.first()).map(|c| [c.x, c.y])
}

/// Boundary step used when the given one is not a positive number, m: the
/// default `subspace.densify_step` (about 1.5 voxels of 7 cm).
const FALLBACK_DENSIFY_STEP: f64 = 0.1;

/// [`medial_axis`] on a polygon already in a local frame.
pub(crate) fn medial_axis_local(poly: &MultiPolygon<f64>, densify_step: f64, prune_length: f64) -> MedialAxis {
    let step = if densify_step.is_finite() && densify_step > 0.0 { densify_step } else { FALLBACK_DENSIFY_STEP };
    // 1. densified boundary, duplicate-free, with its segments
    let mut pts: Vec<Point2<f64>> = Vec::new();
    let mut index: HashMap<(u64, u64), usize> = HashMap::new();
    let mut cons: Vec<[usize; 2]> = Vec::new();
    let mut id_of = |p: Coord<f64>, pts: &mut Vec<Point2<f64>>| -> usize {
        *index.entry((p.x.to_bits(), p.y.to_bits())).or_insert_with(|| {
            pts.push(Point2::new(p.x, p.y));
            pts.len() - 1
        })
    };
    for p in &poly.0 {
        for ring in std::iter::once(p.exterior()).chain(p.interiors()) {
            let mut ids = Vec::new();
            for seg in ring.lines() {
                let l = dist([seg.start.x, seg.start.y], [seg.end.x, seg.end.y]);
                let k = (l / step).ceil().max(1.0) as usize;
                for i in 0..k {
                    let t = i as f64 / k as f64;
                    let c = Coord { x: seg.start.x + t * (seg.end.x - seg.start.x), y: seg.start.y + t * (seg.end.y - seg.start.y) };
                    ids.push(id_of(c, &mut pts));
                }
            }
            for i in 0..ids.len() {
                let (a, b) = (ids[i], ids[(i + 1) % ids.len()]);
                if a != b {
                    cons.push([a, b]);
                }
            }
        }
    }
    if pts.len() < 3 {
        return MedialAxis::default();
    }
    // 2. CDT; conflicting constraints (an invalid polygon) are skipped
    let Ok(cdt) = ConstrainedDelaunayTriangulation::<Point2<f64>>::try_bulk_load_cdt(pts, cons, |_| {}) else {
        return MedialAxis::default();
    };
    let mut inside = vec![false; cdt.num_all_faces()];
    for f in cdt.inner_faces() {
        let [a, b, c] = f.positions();
        let g = Point::new((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0);
        inside[f.fix().index()] = poly.contains(&g);
    }

    // 3. chordal axis
    let mut ax = MedialAxis::default();
    let mut mid: HashMap<usize, usize> = HashMap::new();
    let mut midpoint = |(u, [p, q]): (usize, [Point2<f64>; 2]), ax: &mut MedialAxis| -> usize {
        *mid.entry(u).or_insert_with(|| {
            ax.vertices.push([(p.x + q.x) / 2.0, (p.y + q.y) / 2.0]);
            ax.vertices.len() - 1
        })
    };
    for f in cdt.inner_faces() {
        if !inside[f.fix().index()] {
            continue;
        }
        let inner: Vec<_> = f
            .adjacent_edges()
            .into_iter()
            .filter(|e| !cdt.is_constraint_edge(e.as_undirected().fix()))
            .filter(|e| e.rev().face().as_inner().is_some_and(|g| inside[g.fix().index()]))
            .map(|e| (e.as_undirected().fix().index(), e.positions()))
            .collect();
        match inner.len() {
            2 => {
                let a = midpoint(inner[0], &mut ax);
                let b = midpoint(inner[1], &mut ax);
                ax.edges.push([a, b]);
            }
            3 => {
                let [p, q, r] = f.positions();
                let acute = is_acute([p.x, p.y], [q.x, q.y], [r.x, r.y]);
                let c = if acute {
                    let cc = f.circumcenter();
                    [cc.x, cc.y]
                } else {
                    [(p.x + q.x + r.x) / 3.0, (p.y + q.y + r.y) / 3.0]
                };
                ax.vertices.push(c);
                let ci = ax.vertices.len() - 1;
                for e in inner {
                    let m = midpoint(e, &mut ax);
                    ax.edges.push([ci, m]);
                }
            }
            _ => {}
        }
    }
    ax.clearance = ax.vertices.iter().map(|p| signed_distance(poly, Coord { x: p[0], y: p[1] }).max(0.0)).collect();

    // 4. prune
    prune(ax, prune_length)
}

/// Remove leaf branches protruding less than `prune_length` beyond `√2 · r`.
fn prune(ax: MedialAxis, prune_length: f64) -> MedialAxis {
    let n = ax.vertices.len();
    let mut alive_edge = vec![true; ax.edges.len()];
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, &[a, b]) in ax.edges.iter().enumerate() {
        adj[a].push(i);
        adj[b].push(i);
    }
    let degree = |v: usize, alive: &[bool]| adj[v].iter().filter(|&&e| alive[e]).count();
    loop {
        let mut doomed: Vec<usize> = Vec::new();
        for v in 0..n {
            if degree(v, &alive_edge) != 1 {
                continue;
            }
            // walk to the first vertex of degree != 2
            let mut path = Vec::new();
            let mut len = 0.0;
            let (mut prev, mut cur) = (usize::MAX, v);
            loop {
                let next_edge = adj[cur].iter().copied().find(|&e| alive_edge[e] && !path.contains(&e));
                let Some(e) = next_edge else { break };
                let [a, b] = ax.edges[e];
                let nxt = if a == cur { b } else { a };
                path.push(e);
                len += dist(ax.vertices[cur], ax.vertices[nxt]);
                prev = cur;
                cur = nxt;
                if degree(cur, &alive_edge) != 2 {
                    break;
                }
            }
            let _ = (prev, len);
            // protrusion measured straight from the leaf to its junction: the
            // chordal axis zig-zags in corners (its path is up to ~20 % longer)
            let reach = dist(ax.vertices[v], ax.vertices[cur]);
            if degree(cur, &alive_edge) >= 3 && reach - std::f64::consts::SQRT_2 * ax.clearance[cur] < prune_length {
                doomed.extend(path);
            }
        }
        if doomed.is_empty() {
            break;
        }
        for e in doomed {
            alive_edge[e] = false;
        }
    }
    // compact
    let mut map = vec![usize::MAX; n];
    let mut out = MedialAxis::default();
    for (i, &[a, b]) in ax.edges.iter().enumerate() {
        if !alive_edge[i] {
            continue;
        }
        for v in [a, b] {
            if map[v] == usize::MAX {
                map[v] = out.vertices.len();
                out.vertices.push(ax.vertices[v]);
                out.clearance.push(ax.clearance[v]);
            }
        }
        out.edges.push([map[a], map[b]]);
    }
    out
}

fn is_acute(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    let dot = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| (q[0] - p[0]) * (r[0] - p[0]) + (q[1] - p[1]) * (r[1] - p[1]);
    dot(a, b, c) > 0.0 && dot(b, c, a) > 0.0 && dot(c, a, b) > 0.0
}

pub(crate) use crate::geom::dist2d as dist;

#[cfg(test)]
mod test {
    use super::*;
    use geo::{Polygon, polygon};

    #[test]
    fn corridor_axis_is_its_centre_line() {
        let c = MultiPolygon(vec![polygon![(x: 0., y: 0.), (x: 10., y: 0.), (x: 10., y: 2.), (x: 0., y: 2.)]]);
        let ax = medial_axis(&c, 0.1, 0.5);
        assert!(!ax.edges.is_empty());
        for p in &ax.vertices {
            assert!((p[1] - 1.0).abs() < 0.05, "{p:?} off the centre line");
        }
        // no junctions left, from about x = 1 to x = 9
        assert!(ax.degrees().iter().all(|&d| d <= 2));
        assert!(ax.length() > 7.5 && ax.length() < 10.0, "{}", ax.length());
        assert!(c.contains(&ax.lines()));
    }

    #[test]
    fn t_junction_keeps_the_side_branch_and_one_junction() {
        // 2 m corridor along x, a 2 m side corridor going up 4 m from x = 4..6
        let t = MultiPolygon(vec![polygon![(x: 0., y: 0.), (x: 10., y: 0.), (x: 10., y: 2.), (x: 6., y: 2.), (x: 6., y: 6.), (x: 4., y: 6.), (x: 4., y: 2.), (x: 0., y: 2.)]]);
        let ax = medial_axis(&t, 0.1, 0.5);
        let junctions: Vec<usize> = ax.degrees().iter().enumerate().filter(|(_, d)| **d >= 3).map(|(i, _)| i).collect();
        assert_eq!(junctions.len(), 1, "{junctions:?}");
        let j = ax.vertices[junctions[0]];
        assert!((j[0] - 5.0).abs() < 0.2 && (j[1] - 1.0).abs() < 0.3, "{j:?}");
        assert!(ax.vertices.iter().any(|p| p[1] > 4.5 && (p[0] - 5.0).abs() < 0.05));
    }

    #[test]
    fn hall_with_a_column_has_a_loop_around_it() {
        let ext = LineString::from(vec![(0., 0.), (8., 0.), (8., 6.), (0., 6.), (0., 0.)]);
        let hole = LineString::from(vec![(3., 2.), (3., 4.), (5., 4.), (5., 2.), (3., 2.)]);
        let h = MultiPolygon(vec![Polygon::new(ext, vec![hole])]);
        let ax = medial_axis(&h, 0.1, 0.5);
        // the four corner branches are pruned: no leaves remain, only loops
        assert!(ax.degrees().iter().all(|&d| d >= 2), "{:?}", ax.degrees());
        // a graph with a cycle: edges >= vertices in the component
        assert!(ax.edges.len() >= ax.vertices.len(), "{} edges, {} vertices", ax.edges.len(), ax.vertices.len());
        assert!(h.contains(&ax.lines()));
    }
}
