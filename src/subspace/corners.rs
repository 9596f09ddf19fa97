//! Nodes at the inner corners of a space (beyond the thesis): the shortest
//! walk between a door on one leg of an L-shaped corridor and a door on the
//! other bends round the inner corner, a body's width from it, while the
//! medial axis turns in the middle of the corner square. Routes along the
//! axis there were 1.3–1.7 times the walk; a node a person's clearance off
//! each inner corner, joined to every node it sees, lets a route cut the
//! corner as a person does (the visibility graph of Liu and Zlatanova that
//! the thesis recommends in §7.4, kept to the corners that matter).
//!
//! # Algorithm
//! 1. Each outer ring of the space's polygon is simplified (Douglas-Peucker,
//!    `corner.simplify`), so the voxel staircase of a wall is one edge.
//! 2. A corner where the ring turns away from the space (a reflex corner) by
//!    at least `corner.min_turn_deg`, between two edges of at least
//!    `corner.min_edge`, gets a node `corner.clearance` from both edges,
//!    on the bisector, when that point lies in the space's sight area, not in a
//!    stair's or ramp's footprint (where a space's outline overlaps one, the
//!    floor there is the flight's: the export gives it to the flight's cell),
//!    and no node is nearer than `corner.clearance`.
//! 3. Each such node is joined by a straight edge to every node of the graph
//!    (and every other corner node) it sees inside the sight area.

use geo::{Contains, MultiPolygon, Simplify};

use super::{SubEdge, SubNode, SubNodeKind, SubspaceGraph};
use crate::geom::dist2d;
use serde::{Deserialize, Serialize};

/// Inner-corner nodes (`[subspace.corner]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CornerParams {
    /// Add inner-corner nodes at all.
    pub enabled: bool,
    /// Distance of a corner node from both walls of its corner, m: about a
    /// person's half width and a hand (0.4), so a route round it is one a
    /// walker takes and stays well inside the space.
    pub clearance: f64,
    /// Least turn of the ring at a corner, degrees (30): less is a bend of
    /// one wall, which a route along the axis already follows.
    pub min_turn_deg: f64,
    /// Least length of both edges at a corner after simplifying, m (0.5): a
    /// door recess or a wall bump is not a corner routes go round.
    pub min_edge: f64,
    /// Douglas-Peucker tolerance of the ring before looking for corners, m
    /// (0.15: two voxels of 7 cm, the staircase of an oblique wall).
    pub simplify: f64,
    /// Most corner nodes in one space (40): each is tested against every
    /// node, so a ragged polygon cannot make the stage quadratic in it.
    pub max_nodes: usize,
}

impl Default for CornerParams {
    fn default() -> Self {
        Self { enabled: true, clearance: 0.4, min_turn_deg: 30.0, min_edge: 0.5, simplify: 0.15, max_nodes: 40 }
    }
}

/// Unit vector of `b - a`.
fn unit(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let l = dist2d(a, b);
    [(b[0] - a[0]) / l, (b[1] - a[1]) / l]
}

/// The corner points of a counter-clockwise ring that get a node: each
/// reflex corner turning by at least `min_turn` radians between edges of at
/// least `min_edge`, moved `clearance` off both its edges into the space.
pub fn reflex_points(ring: &[[f64; 2]], p: &CornerParams) -> Vec<[f64; 2]> {
    let n = ring.len();
    let min_turn = p.min_turn_deg.to_radians();
    let mut out = Vec::new();
    for i in 0..n {
        let (a, v, b) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
        if dist2d(a, v) < p.min_edge || dist2d(v, b) < p.min_edge {
            continue;
        }
        let (d1, d2) = (unit(a, v), unit(v, b));
        let cross = d1[0] * d2[1] - d1[1] * d2[0];
        let turn = (d1[0] * d2[0] + d1[1] * d2[1]).clamp(-1.0, 1.0).acos();
        // a right turn of a counter-clockwise ring turns away from the space
        if cross >= 0.0 || turn < min_turn {
            continue;
        }
        // left normals of both edges point into the space; the point at
        // `clearance` from both edge lines lies along their sum
        let (n1, n2) = ([-d1[1], d1[0]], [-d2[1], d2[0]]);
        let k = p.clearance / (1.0 + n1[0] * n2[0] + n1[1] * n2[1]).max(0.25);
        out.push([v[0] + k * (n1[0] + n2[0]), v[1] + k * (n1[1] + n2[1])]);
    }
    out
}

/// The ring's points counter-clockwise, without the closing repeat.
fn ccw_points(ring: &geo::LineString<f64>) -> Vec<[f64; 2]> {
    let mut pts: Vec<[f64; 2]> = ring.0.iter().map(|c| [c.x, c.y]).collect();
    if pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    let area2: f64 = (0..pts.len()).map(|i| {
        let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
        a[0] * b[1] - b[0] * a[1]
    }).sum();
    if area2 < 0.0 {
        pts.reverse();
    }
    pts
}

fn sees(sight: &MultiPolygon<f64>, a: [f64; 2], b: [f64; 2]) -> bool {
    sight.contains(&geo::LineString::from(vec![(a[0], a[1]), (b[0], b[1])]))
}

/// Add the inner-corner nodes of `poly` and their edges to `g` (see the
/// module docs); lines of sight are tested against `sight`, and no corner
/// node stands in `flights` (the footprints of the stairs and ramps).
pub fn add_corner_nodes(g: &mut SubspaceGraph, poly: &MultiPolygon<f64>, sight: &MultiPolygon<f64>, flights: &MultiPolygon<f64>, p: &CornerParams) {
    if !p.enabled || g.nodes.is_empty() {
        return;
    }
    let mut corners: Vec<[f64; 2]> = Vec::new();
    for part in &poly.0 {
        let ring = ccw_points(&part.exterior().simplify(p.simplify));
        for q in reflex_points(&ring, p) {
            let clear = |x: [f64; 2]| dist2d(x, q) >= p.clearance;
            let at = geo::Point::new(q[0], q[1]);
            if corners.len() < p.max_nodes && sight.contains(&at) && !flights.contains(&at) && g.nodes.iter().all(|n| clear(n.pos)) && corners.iter().all(|c| clear(*c)) {
                corners.push(q);
            }
        }
    }
    for q in corners {
        let k = g.nodes.len();
        let seen: Vec<usize> = (0..k).filter(|&i| sees(sight, q, g.nodes[i].pos)).collect();
        if seen.is_empty() {
            continue;
        }
        g.nodes.push(SubNode { pos: q, kind: SubNodeKind::Junction });
        for i in seen {
            g.edges.push(SubEdge { a: i, b: k, line: vec![g.nodes[i].pos, q] });
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use geo::polygon;

    /// An L-shaped corridor 2 m wide: a leg along x (0..10, 0..2) and a leg up along y (8..10, 0..10).
    fn l_corridor() -> MultiPolygon<f64> {
        MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: 10.0, y: 0.0), (x: 10.0, y: 10.0), (x: 8.0, y: 10.0), (x: 8.0, y: 2.0), (x: 0.0, y: 2.0)]])
    }

    #[test]
    fn the_inner_corner_of_an_l_gets_one_point_clear_of_both_walls() {
        let ring = ccw_points(&l_corridor().0[0].exterior().clone());
        let pts = reflex_points(&ring, &CornerParams::default());
        assert_eq!(pts.len(), 1, "{pts:?}");
        assert!((pts[0][0] - 8.4).abs() < 1e-9 && (pts[0][1] - 1.6).abs() < 1e-9, "{pts:?}");
        // a clockwise ring gives the same corner
        let mut cw = ring.clone();
        cw.reverse();
        let line = geo::LineString::from(cw.iter().map(|q| (q[0], q[1])).collect::<Vec<_>>());
        assert_eq!(reflex_points(&ccw_points(&line), &CornerParams::default()), pts);
    }

    #[test]
    fn a_door_on_each_leg_is_joined_round_the_corner_not_through_its_middle() {
        let poly = l_corridor();
        // two door nodes near the corner, one on each leg, and the axis corner node
        let mut g = SubspaceGraph {
            nodes: vec![
                SubNode { pos: [6.5, 1.7], kind: SubNodeKind::Door(1) },
                SubNode { pos: [8.3, 3.5], kind: SubNodeKind::Door(2) },
                SubNode { pos: [9.0, 1.0], kind: SubNodeKind::Junction },
            ],
            edges: vec![],
        };
        g.edges = vec![SubEdge { a: 0, b: 2, line: vec![[6.5, 1.7], [9.0, 1.0]] }, SubEdge { a: 2, b: 1, line: vec![[9.0, 1.0], [8.3, 3.5]] }];
        let along_axis: f64 = g.edges.iter().map(|e| e.length()).sum();
        let mut in_flight = g.clone();
        add_corner_nodes(&mut in_flight, &poly, &poly, &MultiPolygon(vec![geo::Rect::new((8.0, 1.0), (9.0, 2.0)).to_polygon()]), &CornerParams::default());
        assert_eq!(in_flight.nodes.len(), 3, "no corner node where a stair's footprint covers the corner");
        add_corner_nodes(&mut g, &poly, &poly, &MultiPolygon(vec![]), &CornerParams::default());
        assert_eq!(g.nodes.len(), 4);
        let c = 3;
        let via: f64 = g.edges.iter().filter(|e| e.b == c && (e.a == 0 || e.a == 1)).map(|e| e.length()).sum();
        assert_eq!(g.edges.iter().filter(|e| e.b == c).count(), 3, "the corner node sees all three nodes");
        assert!(via < along_axis * 0.8, "round the corner {via:.2} m, along the axis {along_axis:.2} m");
        // off: nothing added
        let mut h = SubspaceGraph { nodes: g.nodes[..3].to_vec(), edges: vec![] };
        add_corner_nodes(&mut h, &poly, &poly, &MultiPolygon(vec![]), &CornerParams { enabled: false, ..CornerParams::default() });
        assert_eq!(h.nodes.len(), 3);
    }

    #[test]
    fn a_rectangle_and_a_shallow_bend_have_no_corner_nodes() {
        let rect: Vec<[f64; 2]> = vec![[0.0, 0.0], [5.0, 0.0], [5.0, 3.0], [0.0, 3.0]];
        assert!(reflex_points(&rect, &CornerParams::default()).is_empty());
        // a 10° bend of one wall
        let t = 10f64.to_radians();
        let bent = vec![[0.0, 0.0], [5.0, 0.0], [5.0 + 5.0 * t.cos(), -5.0 * t.sin()], [10.0, 3.0], [0.0, 3.0]];
        assert!(reflex_points(&bent, &CornerParams::default()).is_empty());
    }
}
