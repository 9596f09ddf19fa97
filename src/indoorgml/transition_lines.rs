//! Transitions a consumer can trust: no self-loops, no zero-length edges,
//! and a line that stays inside the cells it joins.
//!
//! # Algorithm
//! For every edge of both graphs, before it is written:
//! 1. An edge from a node to itself (a self-loop) and an edge whose line is
//!    shorter than the vertex tolerance (two States at one place) are
//!    **refused**: they are left out of the document and listed in the
//!    [`LineReport`]. Neither carries a route: a self-loop goes nowhere, and
//!    a zero-length Transition has no direction (OGC 14-005r5 §7.2: a
//!    Transition is the adjacency of two distinct States).
//! 2. The cells an edge joins are the cells of its two nodes (the door cell
//!    of a door node, else the space cell of its space) and the spaces both
//!    nodes open onto (a door opens onto its two spaces, a stair end onto
//!    the floor spaces its connectivity edges reach; any node onto its
//!    own space and every cell whose prism it stands in or within
//!    `max_outside` of: an edge from door to door crosses the room between
//!    them, and a stair's end node stands on the floor it leads to), and the
//!    cells, spaces or doors, either node stands in or within `max_outside`
//!    of (the line starts and ends there: a corridor's axis node may stand
//!    in the door cell cut out of the corridor).
//!    Where the 2D line
//!    runs outside the union of their (partitioned) footprints for more
//!    than `max_outside`, it is **rerouted**: the shortest path between its
//!    two ends inside that union, over the union's corners (the visibility
//!    graph; a shortest path in a polygonal domain bends only at its
//!    corners, de Berg et al. 2008, *Computational Geometry*, §15.1), with
//!    heights interpolated along the path. Its weight becomes the new
//!    length.
//! 3. When no such path exists (the ends lie in separate pieces, or a node
//!    is outside its cells) the Transition is kept for its topology but
//!    written **without geometry**, and listed as unrepaired.

use std::collections::{BTreeMap, BTreeSet, BinaryHeap, HashMap};

use geo::{BooleanOps, Euclidean, Length};

use super::layers::CellRef;
use crate::geom::orient;
use crate::model::{Edge, GraphKind, NavModel, Node, NodeKind, Polygon2};

/// Parameters of [`check_transitions`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineParams {
    /// Lines shorter than this are zero-length (m).
    pub tol: f64,
    /// Longest stretch of a line allowed outside its cells (m).
    pub max_outside: f64,
}

/// Why an edge was left out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refusal {
    /// Source and target are the same node.
    SelfLoop,
    /// The line is shorter than the vertex tolerance.
    ZeroLength,
}

/// What [`check_transitions`] did, per edge `(graph, edge id)`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LineReport {
    /// Edges left out of the document, and why.
    pub refused: Vec<(GraphKind, i64, Refusal)>,
    /// Edges whose line was rerouted inside their cells: (graph, id,
    /// metres outside before).
    pub rerouted: Vec<(GraphKind, i64, f64)>,
    /// Edges written without geometry: their line leaves their cells and no
    /// path inside them was found (graph, id, metres outside).
    pub unrepaired: Vec<(GraphKind, i64, f64)>,
}

impl LineReport {
    /// One line for the export's log.
    pub fn summary(&self) -> String {
        let count = |r: Refusal| self.refused.iter().filter(|x| x.2 == r).count();
        format!(
            "{} self-loop(s) and {} zero-length edge(s) left out, {} line(s) rerouted inside their cells, {} written without geometry (no path inside their cells)",
            count(Refusal::SelfLoop),
            count(Refusal::ZeroLength),
            self.rerouted.len(),
            self.unrepaired.len()
        )
    }
}

/// The checked edges.
#[derive(Debug, Clone, Default)]
pub struct CheckedEdges {
    /// Every edge not refused, with its final line (≥ 2 points; empty when
    /// written without geometry).
    pub edges: Vec<Edge>,
    /// What was done.
    pub report: LineReport,
}

fn len3(line: &[[f64; 3]]) -> f64 {
    line.windows(2).map(|w| (0..3).map(|i| (w[1][i] - w[0][i]).powi(2)).sum::<f64>().sqrt()).sum()
}

fn to_geo(p: &Polygon2) -> geo::Polygon<f64> {
    let ring = |r: &[[f64; 2]]| geo::LineString::from(r.iter().map(|q| (q[0], q[1])).collect::<Vec<_>>());
    geo::Polygon::new(ring(&p.exterior), p.holes.iter().map(|h| ring(h)).collect())
}

/// A cell's partitioned footprint and height range.
#[derive(Debug, Clone, PartialEq)]
pub struct CellExtent {
    /// Footprint polygons (may be empty: no geometry).
    pub parts: Vec<Polygon2>,
    /// Bottom of the cell.
    pub z0: f64,
    /// Top of the cell.
    pub z1: f64,
}

/// Distance (m) from `q` to a footprint: 0 inside, else to its nearest edge.
fn footprint_distance(parts: &[Polygon2], q: [f64; 2]) -> f64 {
    let mut best = f64::INFINITY;
    for p in parts {
        let rings: Vec<Vec<[f64; 2]>> = std::iter::once(p.exterior.clone()).chain(p.holes.iter().cloned()).collect();
        if inside(&rings, q) {
            return 0.0;
        }
        for r in &rings {
            for i in 0..r.len() {
                best = best.min(super::door_cell::point_segment_distance(q, r[i], r[(i + 1) % r.len()]));
            }
        }
    }
    best
}

/// The cell of a node: its door's cell, else its space's (if it has parts).
fn cell_of(n: &Node, cells: &BTreeMap<CellRef, CellExtent>) -> Option<CellRef> {
    let has = |c: CellRef| cells.get(&c).is_some_and(|p| !p.parts.is_empty()).then_some(c);
    n.door_id.and_then(|d| has(CellRef::Door(d))).or_else(|| n.space_id.and_then(|s| has(CellRef::Space(s))))
}

/// The spaces the model says a node leads to: a door's two spaces, a stair
/// end's floor spaces (the spaces its connectivity edges reach; a
/// navigation stair node stands where its connectivity twin does).
#[derive(Debug, Default)]
struct LeadsTo {
    doors: HashMap<i64, BTreeSet<i64>>,
    /// (stair space, position bits) → floor spaces.
    stair_ends: HashMap<(i64, [u64; 3]), BTreeSet<i64>>,
}

impl LeadsTo {
    fn new(model: &NavModel) -> Self {
        let doors = model.doors.iter().map(|d| (d.id, d.space_a.into_iter().chain(d.space_b).collect())).collect();
        let nodes: HashMap<i64, &Node> = model.nodes.iter().map(|n| (n.id, n)).collect();
        let mut stair_ends: HashMap<(i64, [u64; 3]), BTreeSet<i64>> = HashMap::new();
        for e in model.edges.iter().filter(|e| e.graph == GraphKind::Connectivity) {
            let (Some(a), Some(b)) = (nodes.get(&e.source), nodes.get(&e.target)) else { continue };
            for (end, other) in [(a, b), (b, a)] {
                if let (NodeKind::Stair, Some(stair), Some(floor)) = (end.kind, end.space_id, other.space_id)
                    && floor != stair
                    && other.door_id.is_none()
                {
                    stair_ends.entry((stair, end.pos.map(f64::to_bits))).or_default().insert(floor);
                }
            }
        }
        LeadsTo { doors, stair_ends }
    }

    fn of(&self, n: &Node) -> BTreeSet<i64> {
        let door = n.door_id.and_then(|d| self.doors.get(&d));
        let stair = match (n.kind, n.space_id) {
            (NodeKind::Stair, Some(s)) => self.stair_ends.get(&(s, n.pos.map(f64::to_bits))),
            _ => None,
        };
        door.into_iter().chain(stair).flatten().copied().collect()
    }
}

/// The cells a node opens onto (see the module doc).
fn opens_onto(n: &Node, leads: &LeadsTo, cells: &BTreeMap<CellRef, CellExtent>, near: f64) -> BTreeSet<CellRef> {
    let mut out: BTreeSet<CellRef> = leads.of(n).into_iter().map(CellRef::Space).collect();
    out.extend(n.space_id.map(CellRef::Space));
    out.extend(stands_in(n, cells, near));
    out
}

/// The cells (spaces and doors) whose prism a node stands in or within
/// `near` of.
fn stands_in(n: &Node, cells: &BTreeMap<CellRef, CellExtent>, near: f64) -> BTreeSet<CellRef> {
    cells
        .iter()
        .filter(|(_, e)| n.pos[2] >= e.z0 - near && n.pos[2] <= e.z1 && footprint_distance(&e.parts, [n.pos[0], n.pos[1]]) <= near)
        .map(|(c, _)| *c)
        .collect()
}

/// Length (m) of the 2D line outside `region`.
fn outside_length(region: &geo::MultiPolygon<f64>, line: &[[f64; 3]]) -> f64 {
    let ls = geo::LineString::from(line.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>());
    let out = region.clip(&geo::MultiLineString(vec![ls]), true);
    out.0.iter().map(|l| Euclidean.length(l)).sum()
}

/// Check and repair every edge of `model` (see the module doc). `cells`
/// maps each cell to its partitioned footprint; a cell without footprint
/// (no geometry exported) makes its edges unchecked.
pub fn check_transitions(model: &NavModel, cells: &BTreeMap<CellRef, CellExtent>, p: &LineParams) -> CheckedEdges {
    let nodes: HashMap<i64, &Node> = model.nodes.iter().map(|n| (n.id, n)).collect();
    let leads = LeadsTo::new(model);
    let mut out = CheckedEdges::default();
    let mut regions: HashMap<BTreeSet<CellRef>, geo::MultiPolygon<f64>> = HashMap::new();
    for e in &model.edges {
        let (Some(s), Some(t)) = (nodes.get(&e.source), nodes.get(&e.target)) else {
            // a dangling edge: the writer reports it
            out.edges.push(e.clone());
            continue;
        };
        if e.source == e.target {
            out.report.refused.push((e.graph, e.id, Refusal::SelfLoop));
            continue;
        }
        let line = if e.line.len() >= 2 { e.line.clone() } else { vec![s.pos, t.pos] };
        if len3(&line) < p.tol {
            out.report.refused.push((e.graph, e.id, Refusal::ZeroLength));
            continue;
        }
        let mut edge = Edge { line, ..e.clone() };
        let (Some(cs), Some(ct)) = (cell_of(s, cells), cell_of(t, cells)) else {
            out.edges.push(edge);
            continue;
        };
        let mut key: BTreeSet<CellRef> = [cs, ct].into_iter().collect();
        let (adj_s, adj_t) = (opens_onto(s, &leads, cells, p.max_outside), opens_onto(t, &leads, cells, p.max_outside));
        let (near_s, near_t) = (stands_in(s, cells, p.max_outside), stands_in(t, cells, p.max_outside));
        let common = adj_s.intersection(&adj_t).copied();
        key.extend(common.chain(near_s).chain(near_t).filter(|c| cells.get(c).is_some_and(|e| !e.parts.is_empty())));
        let region = regions.entry(key.clone()).or_insert_with(|| {
            let mut parts = key.iter().flat_map(|c| cells[c].parts.iter().map(to_geo));
            let first = geo::MultiPolygon(parts.next().into_iter().collect());
            parts.fold(first, |acc, q| acc.union(&geo::MultiPolygon(vec![q])))
        });
        let outside = outside_length(region, &edge.line);
        if outside <= p.max_outside {
            out.edges.push(edge);
            continue;
        }
        let a = edge.line[0];
        let b = *edge.line.last().expect("two or more points");
        match shortest_inside(region, a, b).filter(|l| outside_length(region, l) <= p.max_outside) {
            Some(l) => {
                let len = len3(&l);
                for c in [&mut edge.cost, &mut edge.reverse_cost] {
                    if *c >= 0.0 {
                        *c = len;
                    }
                }
                edge.line = l;
                out.report.rerouted.push((e.graph, e.id, outside));
            }
            None => {
                edge.line.clear();
                out.report.unrepaired.push((e.graph, e.id, outside));
            }
        }
        out.edges.push(edge);
    }
    out
}

/// Do segments `a b` and `c d` cross at a point interior to both?
fn crosses(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let eps = 1e-12;
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    ((o1 > eps && o2 < -eps) || (o1 < -eps && o2 > eps)) && ((o3 > eps && o4 < -eps) || (o3 < -eps && o4 > eps))
}

fn inside(region: &[Vec<[f64; 2]>], q: [f64; 2]) -> bool {
    crate::geom::point_in_rings(q, region.iter().map(Vec::as_slice))
}

/// Most corners a region may have for the visibility graph (O(n³) work).
const MAX_VISIBILITY_CORNERS: usize = 1500;

/// The shortest 2D path from `a` to `b` inside `region` over its corners,
/// with z interpolated by length from `a`'s to `b`'s; `None` if there is
/// none.
fn shortest_inside(region: &geo::MultiPolygon<f64>, a: [f64; 3], b: [f64; 3]) -> Option<Vec<[f64; 3]>> {
    let rings: Vec<Vec<[f64; 2]>> = region
        .0
        .iter()
        .flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors()))
        .map(|r| {
            let mut v: Vec<[f64; 2]> = r.coords().map(|c| [c.x, c.y]).collect();
            v.pop();
            v
        })
        .collect();
    let mut pts: Vec<[f64; 2]> = vec![[a[0], a[1]], [b[0], b[1]]];
    pts.extend(rings.iter().flatten().copied());
    if pts.len() > MAX_VISIBILITY_CORNERS {
        return None;
    }
    let edges: Vec<([f64; 2], [f64; 2])> = rings.iter().flat_map(|r| (0..r.len()).map(move |i| (r[i], r[(i + 1) % r.len()]))).collect();
    let visible = |u: [f64; 2], v: [f64; 2]| {
        if edges.iter().any(|&(c, d)| crosses(u, v, c, d)) {
            return false;
        }
        let m = [(u[0] + v[0]) / 2.0, (u[1] + v[1]) / 2.0];
        inside(&rings, m) || edges.iter().any(|&(c, d)| orient(c, d, m).abs() < 1e-12 && super::door_cell::point_segment_distance(m, c, d) < 1e-9)
    };
    let d2 = |u: [f64; 2], v: [f64; 2]| (u[0] - v[0]).hypot(u[1] - v[1]);
    // Dijkstra from 0 to 1 on the visibility graph, edges found lazily
    let n = pts.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut prev = vec![usize::MAX; n];
    let mut done = vec![false; n];
    let mut heap = BinaryHeap::new();
    dist[0] = 0.0;
    heap.push(std::cmp::Reverse((ordered(0.0), 0usize)));
    while let Some(std::cmp::Reverse((_, u))) = heap.pop() {
        if done[u] {
            continue;
        }
        done[u] = true;
        if u == 1 {
            break;
        }
        for v in 0..n {
            if done[v] || v == u {
                continue;
            }
            let nd = dist[u] + d2(pts[u], pts[v]);
            if nd < dist[v] && visible(pts[u], pts[v]) {
                dist[v] = nd;
                prev[v] = u;
                heap.push(std::cmp::Reverse((ordered(nd), v)));
            }
        }
    }
    if !dist[1].is_finite() {
        return None;
    }
    let mut path = vec![1usize];
    while let Some(&last) = path.last() {
        if last == 0 {
            break;
        }
        path.push(prev[last]);
    }
    path.reverse();
    let total = dist[1];
    let mut run = 0.0;
    let mut out = Vec::with_capacity(path.len());
    for (k, &i) in path.iter().enumerate() {
        if k > 0 {
            run += d2(pts[path[k - 1]], pts[i]);
        }
        let f = if total > 0.0 { run / total } else { 0.0 };
        out.push([pts[i][0], pts[i][1], a[2] + f * (b[2] - a[2])]);
    }
    Some(out)
}

/// A total order on non-NaN distances for the heap.
fn ordered(v: f64) -> u64 {
    v.to_bits()
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::model::NodeKind;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon2 {
        Polygon2 { exterior: vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]], holes: vec![] }
    }

    fn node(id: i64, space: Option<i64>, door: Option<i64>, pos: [f64; 3]) -> Node {
        Node { id, graph: GraphKind::Navigation, kind: NodeKind::Subspace, space_id: space, door_id: door, pos }
    }

    fn edge(id: i64, s: i64, t: i64) -> Edge {
        Edge { id, graph: GraphKind::Navigation, source: s, target: t, cost: 1.0, reverse_cost: 1.0, wheelchair: true, line: vec![] }
    }

    /// An L-shaped room 1 (a 4 × 4 square without its top-right 2 × 2) and a
    /// separate room 2.
    fn cells() -> BTreeMap<CellRef, CellExtent> {
        let l = Polygon2 { exterior: vec![[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [2.0, 2.0], [2.0, 4.0], [0.0, 4.0]], holes: vec![] };
        let e = |p: Polygon2| CellExtent { parts: vec![p], z0: 0.0, z1: 3.0 };
        [(CellRef::Space(1), e(l)), (CellRef::Space(2), e(rect(10.0, 0.0, 12.0, 2.0)))].into_iter().collect()
    }

    fn params() -> LineParams {
        LineParams { tol: 0.001, max_outside: 0.07 }
    }

    #[test]
    fn self_loops_and_zero_length_edges_are_refused() {
        let m = NavModel {
            nodes: vec![node(1, Some(1), None, [1.0, 1.0, 0.0]), node(2, Some(1), None, [1.0, 1.0005, 0.0]), node(3, Some(1), None, [1.0, 3.0, 0.0])],
            edges: vec![edge(1, 1, 1), edge(2, 1, 2), edge(3, 1, 3)],
            ..Default::default()
        };
        let c = check_transitions(&m, &cells(), &params());
        assert_eq!(c.report.refused, vec![(GraphKind::Navigation, 1, Refusal::SelfLoop), (GraphKind::Navigation, 2, Refusal::ZeroLength)]);
        assert_eq!(c.edges.iter().map(|e| e.id).collect::<Vec<_>>(), vec![3]);
        assert_eq!(c.edges[0].line, vec![[1.0, 1.0, 0.0], [1.0, 3.0, 0.0]], "inside: kept as is");
        assert!(c.report.rerouted.is_empty() && c.report.unrepaired.is_empty());
    }

    #[test]
    fn a_line_through_the_wall_is_rerouted_round_the_inner_corner() {
        // from the bottom-right arm to the top-left arm: straight through the
        // missing quarter, (2.5, 2) to (2, 2.5) outside
        let m = NavModel {
            nodes: vec![node(1, Some(1), None, [3.5, 1.0, 0.0]), node(2, Some(1), None, [1.0, 3.5, 1.0])],
            edges: vec![edge(1, 1, 2)],
            ..Default::default()
        };
        let c = check_transitions(&m, &cells(), &params());
        assert_eq!(c.report.rerouted.len(), 1);
        assert!((c.report.rerouted[0].2 - 0.5 * 2.0_f64.sqrt()).abs() < 1e-6, "{:?}", c.report.rerouted);
        let line = &c.edges[0].line;
        assert_eq!(line.len(), 3, "{line:?}");
        assert_eq!([line[1][0], line[1][1]], [2.0, 2.0], "bends at the inner corner");
        let want = 2.0 * (1.5_f64.powi(2) + 1.0).sqrt();
        let len2: f64 = line.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum();
        assert!((len2 - want).abs() < 1e-9);
        assert_eq!(line[2][2], 1.0, "heights interpolated to the target's");
        assert!((line[1][2] - 0.5).abs() < 1e-9);
        assert!((c.edges[0].cost - len3(line)).abs() < 1e-12, "weight is the new length");
    }

    #[test]
    fn a_door_to_door_edge_may_cross_the_room_between() {
        let mut c = cells();
        c.insert(CellRef::Door(5), CellExtent { parts: vec![rect(4.0, 0.5, 4.3, 1.5)], z0: 0.0, z1: 2.0 });
        c.insert(CellRef::Door(6), CellExtent { parts: vec![rect(0.5, 4.0, 1.5, 4.3)], z0: 0.0, z1: 2.0 });
        let door = |id, a| crate::model::Door { id, center: [0.0; 3], width_m: None, height_m: None, method: "above".into(), space_a: Some(a), space_b: None, normal: None };
        let m = NavModel {
            nodes: vec![node(1, None, Some(5), [4.15, 1.0, 0.0]), node(2, None, Some(6), [1.0, 4.15, 0.0])],
            edges: vec![edge(1, 1, 2)],
            doors: vec![door(5, 1), door(6, 1)],
            ..Default::default()
        };
        let r = check_transitions(&m, &c, &params());
        // through room 1, bent round its inner corner (2, 2)
        assert_eq!(r.report.rerouted.len(), 1, "{:?}", r.report);
        assert!(r.edges[0].line.iter().any(|p| (p[0] - 2.0).abs() < 1e-6 && (p[1] - 2.0).abs() < 1e-6), "{:?}", r.edges[0].line);
        // a node standing within max_outside of a room opens onto it
        let n = node(3, Some(9), None, [4.05, 1.8, 0.0]);
        assert!(opens_onto(&n, &LeadsTo::default(), &c, 0.07).contains(&CellRef::Space(1)));
        assert!(!opens_onto(&n, &LeadsTo::default(), &c, 0.01).contains(&CellRef::Space(1)));
    }

    #[test]
    fn a_line_may_run_in_the_door_cell_its_node_stands_in_and_onto_a_stair_ends_floor() {
        // room 1's axis node at (3.9, 1) stands in door 5's cell, cut out of the room at x = 3.8
        let mut c = cells();
        c.get_mut(&CellRef::Space(1)).unwrap().parts[0].exterior[1] = [3.8, 0.0];
        c.get_mut(&CellRef::Space(1)).unwrap().parts[0].exterior[2] = [3.8, 2.0];
        c.insert(CellRef::Door(5), CellExtent { parts: vec![rect(3.8, 0.5, 4.3, 1.5)], z0: 0.0, z1: 2.0 });
        let m = NavModel {
            nodes: vec![node(1, Some(1), None, [3.9, 1.0, 0.0]), node(2, Some(1), None, [1.0, 1.0, 0.0])],
            edges: vec![edge(1, 1, 2)],
            ..Default::default()
        };
        let r = check_transitions(&m, &c, &params());
        assert!(r.report.rerouted.is_empty() && r.report.unrepaired.is_empty(), "{:?}", r.report);
        assert_eq!(r.edges[0].line.len(), 2, "kept straight");
        // a stair 3 (x 10..12, y 2..4) above room 2, whose end (11, 2.2), 0.2 m from the room,
        // leads to room 2 in the connectivity graph; door 5 in room 2's east wall: the navigation
        // edge from the door to that end runs through room 2
        c.insert(CellRef::Space(3), CellExtent { parts: vec![rect(10.0, 2.0, 12.0, 4.0)], z0: 0.0, z1: 3.0 });
        c.insert(CellRef::Door(5), CellExtent { parts: vec![rect(12.0, 0.5, 12.3, 1.5)], z0: 0.0, z1: 2.0 });
        let door = crate::model::Door { id: 5, center: [12.15, 1.0, 0.0], width_m: None, height_m: None, method: "above".into(), space_a: Some(2), space_b: None, normal: None };
        let stair = |id, graph| Node { id, graph, kind: NodeKind::Stair, space_id: Some(3), door_id: None, pos: [11.0, 2.2, 0.0] };
        let space2 = Node { id: 20, graph: GraphKind::Connectivity, kind: NodeKind::Space, space_id: Some(2), door_id: None, pos: [11.0, 1.0, 0.0] };
        let m = NavModel {
            nodes: vec![stair(10, GraphKind::Connectivity), space2, stair(11, GraphKind::Navigation), node(12, None, Some(5), [12.15, 1.0, 0.0])],
            edges: vec![Edge { graph: GraphKind::Connectivity, ..edge(1, 10, 20) }, edge(2, 12, 11)],
            doors: vec![door],
            ..Default::default()
        };
        let r = check_transitions(&m, &c, &params());
        assert!(r.report.unrepaired.is_empty() && r.report.rerouted.is_empty(), "{:?}", r.report);
        // without the connectivity edge the end leads only to its stair: no path inside the door
        // and the stair
        let m = NavModel { edges: vec![edge(2, 12, 11)], ..m };
        assert_eq!(check_transitions(&m, &c, &params()).report.unrepaired.len(), 1);
    }

    #[test]
    fn no_path_inside_means_no_geometry() {
        let m = NavModel {
            nodes: vec![node(1, Some(1), None, [1.0, 1.0, 0.0]), node(2, Some(2), None, [11.0, 1.0, 0.0])],
            edges: vec![edge(1, 1, 2)],
            ..Default::default()
        };
        let c = check_transitions(&m, &cells(), &params());
        assert_eq!(c.report.unrepaired.len(), 1);
        assert!((c.report.unrepaired[0].2 - 6.0).abs() < 1e-6, "{:?}", c.report);
        assert!(c.edges[0].line.is_empty());
        assert!(c.report.summary().contains("1 written without geometry"));
    }
}
