//! Subspaced navigation graph of one space (thesis §4.4.1, Algorithms 4.3-4.5,
//! §6.3.4, §7.4).
//!
//! # Algorithm
//! Spaces with two or more doors:
//! 1. [Medial axis](super::medial) of the polygon, pruned.
//! 2. Each door is projected onto the nearest point of the axis whose straight
//!    connection to the door stays inside the polygon (falling back to the
//!    nearest axis vertex that can be seen); the axis segment is split there
//!    (Algorithm 4.3).
//! 3. Axis branches that lead to no projection are trimmed (repeatedly
//!    removing leaves that are not projections); junction nodes are the axis
//!    vertices where three or more remaining branches meet.
//! 4. The axis is cut at projections and junctions and walked end to end
//!    between them (Algorithms 4.4, 4.5): one edge per chain, its line the
//!    axis itself. Each door node is joined to its projection by a straight line.
//! 5. Nodes closer than `merge_distance` along an axis edge are merged
//!    (§6.3.4, Figure 6.16: "unnecessary nodes close together"); the removed
//!    piece of axis is spliced into the merged node's other edges so every line
//!    still follows the axis. Door nodes are never merged. Door edges are
//!    straightened when the straight line stays inside.
//! 6. With `door_to_door`, every pair of doors that can see each other gets a
//!    straight edge (Liu & Zlatanova 2011; thesis §6.3.4, §7.4), so routes
//!    across a wide hall are not forced onto its centre line.
//!
//! Spaces with one door or none get one [`SubNodeKind::Space`] node at the
//! pole of inaccessibility, joined to each door by a straight line when it
//! stays inside, else along the medial axis.
//!
//! Door nodes sit at the door's point, moved 1 mm into the polygon when the
//! point lies outside it or on its boundary (so the line is inside). Axis lines
//! are simplified (Douglas-Peucker, `line_simplify`) only where the simplified
//! line stays inside. Every edge line is checked with geo's `Contains`; an
//! edge that would leave the polygon (with [`navigate_space_in`]: the sight
//! area) is not emitted.

use std::collections::{BinaryHeap, HashMap};

use geo::{Contains, Coord, LineString, MultiPolygon, Orient, Point, Simplify, Translate, orient::Direction};

use super::medial::{MedialAxis, dist, medial_axis_local, origin};
use super::{SubEdge, SubNode, SubNodeKind, SubspaceGraph, SubspaceParams};
use crate::spaces::pole::{pole, segment_dist2};

/// The subspaced navigation graph of one space; see the [module docs](self).
///
/// # Parameters
/// - `polygon`: the space's floor polygon (world coordinates).
/// - `doors`: `(door id, [x, y])` of the doors of this space.
/// - `params`: see [`SubspaceParams`].
///
/// # Returns
/// Nodes (doors first, in input order) and edges with their lines, in world
/// coordinates. An empty polygon gives the door nodes and no edges.
pub fn navigate_space(polygon: &MultiPolygon<f64>, doors: &[(i64, [f64; 2])], params: &SubspaceParams) -> SubspaceGraph {
    navigate_space_in(polygon, polygon, doors, params)
}

/// [`navigate_space`] with every line of sight (door to axis, door to door,
/// straightened and simplified lines) tested against `sight` instead of the
/// polygon: the polygon plus free floor that is kept out of the cell, such as
/// the frames of its own doors ([`super::graph`]). The medial axis and the
/// pole are still the polygon's.
pub fn navigate_space_in(polygon: &MultiPolygon<f64>, sight: &MultiPolygon<f64>, doors: &[(i64, [f64; 2])], params: &SubspaceParams) -> SubspaceGraph {
    let Some(o) = origin(polygon) else {
        return SubspaceGraph {
            nodes: doors.iter().map(|&(id, p)| SubNode { pos: p, kind: SubNodeKind::Door(id) }).collect(),
            edges: Vec::new(),
        };
    };
    let poly = polygon.translate(-o[0], -o[1]).orient(Direction::Default);
    let sight = sight.translate(-o[0], -o[1]).orient(Direction::Default);
    let local_doors: Vec<(i64, [f64; 2])> =
        doors.iter().map(|&(id, p)| (id, snap_inside(&sight, [p[0] - o[0], p[1] - o[1]]))).collect();
    let axis = medial_axis_local(&poly, params.densify_step, params.prune_length);
    let mut g = if local_doors.len() <= 1 {
        single_node(&poly, &sight, &local_doors, &axis)
    } else {
        subspaced(&sight, &local_doors, axis, params)
    };
    if params.door_to_door {
        let n = local_doors.len();
        for i in 0..n {
            for j in i + 1..n {
                let line = vec![local_doors[i].1, local_doors[j].1];
                if dist(line[0], line[1]) > 1e-9 && inside(&sight, &line) {
                    g.edges.push(SubEdge { a: i, b: j, line });
                }
            }
        }
    }
    for e in &mut g.edges {
        if e.line.len() > 2 && params.line_simplify > 0.0 {
            let ls = to_ls(&e.line);
            let s: Vec<[f64; 2]> = ls.simplify(params.line_simplify).0.iter().map(|c| [c.x, c.y]).collect();
            if inside(&sight, &s) {
                e.line = s;
            }
        }
    }
    g.edges.retain(|e| e.line.len() >= 2 && inside(&sight, &e.line));
    for n in &mut g.nodes {
        n.pos = [n.pos[0] + o[0], n.pos[1] + o[1]];
    }
    for e in &mut g.edges {
        for p in &mut e.line {
            *p = [p[0] + o[0], p[1] + o[1]];
        }
    }
    g
}

/// Precision of the pole search for a space's single node, m: a centimetre,
/// well below a voxel (the node only has to lie deep inside the space).
const SPACE_NODE_POLE_PRECISION: f64 = 0.01;

/// How far a point projected onto the polygon's boundary is pushed inward
/// along the edge's normal, m, tried in turn until it lies inside: 1 mm,
/// then 1 cm and 5 cm where a narrow or jagged outline needs more.
const INSIDE_NUDGES: [f64; 3] = [1e-3, 1e-2, 5e-2];

/// Nearest axis edges tried when a point is attached to the axis: the
/// nearest ones almost always see it, and the bound keeps a large space's
/// attachment cheap.
const ATTACH_CANDIDATES: usize = 64;

/// One space node at the pole, joined to each door.
/// Lines of sight are tested against `sight`.
fn single_node(poly: &MultiPolygon<f64>, sight: &MultiPolygon<f64>, doors: &[(i64, [f64; 2])], axis: &MedialAxis) -> SubspaceGraph {
    let mut nodes: Vec<SubNode> = doors.iter().map(|&(id, p)| SubNode { pos: p, kind: SubNodeKind::Door(id) }).collect();
    let Some(pl) = pole(poly, SPACE_NODE_POLE_PRECISION) else { return SubspaceGraph { nodes, edges: vec![] } };
    nodes.push(SubNode { pos: pl.point, kind: SubNodeKind::Space });
    let s = nodes.len() - 1;
    let mut edges = Vec::new();
    for (i, &(_, d)) in doors.iter().enumerate() {
        let straight = vec![d, pl.point];
        if inside(sight, &straight) {
            edges.push(SubEdge { a: i, b: s, line: straight });
        } else if let Some(line) = along_axis(sight, axis, d, pl.point) {
            edges.push(SubEdge { a: i, b: s, line });
        }
    }
    SubspaceGraph { nodes, edges }
}

/// Path `from → axis → … → axis → to` along the medial axis (shortest).
fn along_axis(poly: &MultiPolygon<f64>, axis: &MedialAxis, from: [f64; 2], to: [f64; 2]) -> Option<Vec<[f64; 2]>> {
    let mut ag = AxisGraph::new(axis);
    let a = ag.attach(poly, from)?;
    let b = ag.attach(poly, to)?;
    let path = ag.shortest_path(a, b)?;
    let mut line = vec![from];
    line.extend(path.iter().map(|&v| ag.pts[v]));
    line.push(to);
    line.dedup_by(|p, q| dist(*p, *q) < 1e-12);
    Some(line)
}

/// The multi-door case (`poly`: the polygon lines of sight are tested against).
fn subspaced(poly: &MultiPolygon<f64>, doors: &[(i64, [f64; 2])], axis: MedialAxis, params: &SubspaceParams) -> SubspaceGraph {
    let mut nodes: Vec<SubNode> = doors.iter().map(|&(id, p)| SubNode { pos: p, kind: SubNodeKind::Door(id) }).collect();
    let mut edges: Vec<SubEdge> = Vec::new();
    let mut ag = AxisGraph::new(&axis);
    // 2. projections
    let mut proj: Vec<Option<usize>> = Vec::new();
    for &(_, d) in doors {
        proj.push(ag.attach(poly, d));
    }
    let mut is_key = vec![false; ag.pts.len()];
    for v in proj.iter().flatten() {
        is_key[*v] = true;
    }
    // 3. trim dead branches
    ag.trim(&is_key);
    for v in 0..ag.pts.len() {
        if ag.degree(v) >= 3 {
            is_key[v] = true;
        }
    }
    // key vertex -> node index; a projection on the door itself is the door node
    let mut node_of: HashMap<usize, usize> = HashMap::new();
    for (i, p) in proj.iter().enumerate() {
        if let Some(v) = *p {
            if dist(ag.pts[v], doors[i].1) < 1e-6 && !node_of.contains_key(&v) {
                node_of.insert(v, i);
            }
        }
    }
    for v in 0..ag.pts.len() {
        if is_key[v] && !node_of.contains_key(&v) {
            nodes.push(SubNode { pos: ag.pts[v], kind: SubNodeKind::Junction });
            node_of.insert(v, nodes.len() - 1);
        }
    }
    for (i, p) in proj.iter().enumerate() {
        if let Some(v) = *p {
            let n = node_of[&v];
            if n != i {
                edges.push(SubEdge { a: i, b: n, line: vec![doors[i].1, ag.pts[v]] });
            }
        }
    }
    // 4. chains between key vertices
    let mut used = vec![false; ag.edges.len()];
    let mut keys: Vec<usize> = (0..ag.pts.len()).filter(|&v| is_key[v]).collect();
    keys.sort_unstable();
    for &k in &keys {
        for &e in &ag.adj[k].clone() {
            if !ag.alive[e] || used[e] {
                continue;
            }
            let mut line = vec![ag.pts[k]];
            let (mut cur, mut edge) = (k, e);
            loop {
                used[edge] = true;
                let nxt = ag.other(edge, cur);
                line.push(ag.pts[nxt]);
                cur = nxt;
                if is_key[cur] {
                    break;
                }
                let Some(ne) = ag.adj[cur].iter().copied().find(|&x| ag.alive[x] && !used[x]) else { break };
                edge = ne;
            }
            if is_key[cur] && cur != k {
                edges.push(SubEdge { a: node_of[&k], b: node_of[&cur], line });
            }
        }
    }
    // 5. merge close non-door nodes
    merge_close(&mut nodes, &mut edges, params.merge_distance);
    for e in &mut edges {
        let door_edge = matches!(nodes[e.a].kind, SubNodeKind::Door(_)) || matches!(nodes[e.b].kind, SubNodeKind::Door(_));
        if door_edge && e.line.len() > 2 {
            let straight = vec![e.line[0], *e.line.last().expect("non-empty")];
            if inside(poly, &straight) {
                e.line = straight;
            }
        }
    }
    compact(nodes, edges)
}

/// Contract axis edges shorter than `d` between two non-door nodes.
fn merge_close(nodes: &mut [SubNode], edges: &mut Vec<SubEdge>, d: f64) {
    let is_door = |n: &SubNode| matches!(n.kind, SubNodeKind::Door(_));
    loop {
        let cand = edges
            .iter()
            .enumerate()
            .filter(|(_, e)| e.a != e.b && !is_door(&nodes[e.a]) && !is_door(&nodes[e.b]))
            .map(|(i, e)| (i, line_length(&e.line)))
            .filter(|&(_, l)| l < d)
            .min_by(|x, y| x.1.total_cmp(&y.1));
        let Some((ci, _)) = cand else { break };
        let c = edges.remove(ci);
        let deg = |v: usize, edges: &[SubEdge]| edges.iter().filter(|e| e.a == v || e.b == v).count();
        // keep the node with more branches (ties: the first)
        let (keep, gone, path) = if deg(c.b, edges) > deg(c.a, edges) {
            (c.b, c.a, c.line.iter().rev().copied().collect::<Vec<_>>())
        } else {
            (c.a, c.b, c.line.clone())
        };
        // `path` runs keep -> gone
        for e in edges.iter_mut() {
            if e.a == gone {
                let mut l = path.clone();
                l.extend_from_slice(&e.line[1..]);
                e.line = l;
                e.a = keep;
            }
            if e.b == gone {
                let mut l = e.line.clone();
                l.extend(path.iter().rev().skip(1));
                e.line = l;
                e.b = keep;
            }
        }
        edges.retain(|e| e.a != e.b);
        nodes[gone].kind = SubNodeKind::Space; // marked; removed by `compact` (no edges)
        nodes[gone].pos = [f64::NAN, f64::NAN];
    }
}

/// Drop merged-away nodes (NaN position) and renumber.
fn compact(nodes: Vec<SubNode>, edges: Vec<SubEdge>) -> SubspaceGraph {
    let mut map = vec![usize::MAX; nodes.len()];
    let mut out = Vec::new();
    for (i, n) in nodes.into_iter().enumerate() {
        if !n.pos[0].is_nan() {
            map[i] = out.len();
            out.push(n);
        }
    }
    let edges = edges
        .into_iter()
        .filter(|e| map[e.a] != usize::MAX && map[e.b] != usize::MAX)
        .map(|e| SubEdge { a: map[e.a], b: map[e.b], line: e.line })
        .collect();
    SubspaceGraph { nodes: out, edges }
}

/// A mutable copy of the axis for splitting and trimming.
struct AxisGraph {
    pts: Vec<[f64; 2]>,
    edges: Vec<[usize; 2]>,
    alive: Vec<bool>,
    adj: Vec<Vec<usize>>,
}

impl AxisGraph {
    fn new(ax: &MedialAxis) -> Self {
        let mut adj = vec![Vec::new(); ax.vertices.len()];
        for (i, &[a, b]) in ax.edges.iter().enumerate() {
            adj[a].push(i);
            adj[b].push(i);
        }
        Self { pts: ax.vertices.clone(), edges: ax.edges.clone(), alive: vec![true; ax.edges.len()], adj }
    }

    fn other(&self, e: usize, v: usize) -> usize {
        let [a, b] = self.edges[e];
        if a == v { b } else { a }
    }

    fn degree(&self, v: usize) -> usize {
        self.adj[v].iter().filter(|&&e| self.alive[e]).count()
    }

    fn add_edge(&mut self, a: usize, b: usize) {
        self.edges.push([a, b]);
        self.alive.push(true);
        let i = self.edges.len() - 1;
        self.adj[a].push(i);
        self.adj[b].push(i);
    }

    /// Project `p` onto the nearest visible point of the axis, splitting the
    /// segment there; returns the axis vertex.
    fn attach(&mut self, poly: &MultiPolygon<f64>, p: [f64; 2]) -> Option<usize> {
        let c = Coord { x: p[0], y: p[1] };
        let mut cands: Vec<(f64, usize)> = (0..self.edges.len())
            .filter(|&e| self.alive[e])
            .map(|e| {
                let [a, b] = self.edges[e];
                let (pa, pb) = (self.pts[a], self.pts[b]);
                (segment_dist2(c, Coord { x: pa[0], y: pa[1] }, Coord { x: pb[0], y: pb[1] }), e)
            })
            .collect();
        cands.sort_by(|x, y| x.0.total_cmp(&y.0));
        for &(_, e) in cands.iter().take(ATTACH_CANDIDATES) {
            let [a, b] = self.edges[e];
            let (pa, pb) = (self.pts[a], self.pts[b]);
            let (dx, dy) = (pb[0] - pa[0], pb[1] - pa[1]);
            let l2 = dx * dx + dy * dy;
            let t = if l2 > 0.0 { (((p[0] - pa[0]) * dx + (p[1] - pa[1]) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
            let q = [pa[0] + t * dx, pa[1] + t * dy];
            if dist(p, q) > 1e-9 && !inside(poly, &[p, q]) {
                continue;
            }
            return Some(if dist(q, pa) < 1e-9 {
                a
            } else if dist(q, pb) < 1e-9 {
                b
            } else {
                self.pts.push(q);
                self.adj.push(Vec::new());
                let w = self.pts.len() - 1;
                self.alive[e] = false;
                self.add_edge(a, w);
                self.add_edge(w, b);
                w
            });
        }
        None
    }

    /// Repeatedly remove leaves that are not keys.
    fn trim(&mut self, is_key: &[bool]) {
        let mut stack: Vec<usize> = (0..self.pts.len()).filter(|&v| self.degree(v) == 1 && !is_key[v]).collect();
        while let Some(v) = stack.pop() {
            if self.degree(v) != 1 || is_key[v] {
                continue;
            }
            let e = self.adj[v].iter().copied().find(|&e| self.alive[e]).expect("degree 1");
            self.alive[e] = false;
            let u = self.other(e, v);
            if self.degree(u) == 1 && !is_key[u] {
                stack.push(u);
            }
        }
    }

    /// Dijkstra along alive edges; vertex sequence from `a` to `b`.
    fn shortest_path(&self, a: usize, b: usize) -> Option<Vec<usize>> {
        #[derive(PartialEq)]
        struct S(f64, usize);
        impl Eq for S {}
        impl PartialOrd for S {
            fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
                Some(self.cmp(o))
            }
        }
        impl Ord for S {
            fn cmp(&self, o: &Self) -> std::cmp::Ordering {
                o.0.total_cmp(&self.0)
            }
        }
        let n = self.pts.len();
        let mut best = vec![f64::INFINITY; n];
        let mut prev = vec![usize::MAX; n];
        let mut heap = BinaryHeap::new();
        best[a] = 0.0;
        heap.push(S(0.0, a));
        while let Some(S(d, v)) = heap.pop() {
            if v == b {
                break;
            }
            if d > best[v] {
                continue;
            }
            for &e in &self.adj[v] {
                if !self.alive[e] {
                    continue;
                }
                let u = self.other(e, v);
                let nd = d + dist(self.pts[v], self.pts[u]);
                if nd < best[u] {
                    best[u] = nd;
                    prev[u] = v;
                    heap.push(S(nd, u));
                }
            }
        }
        if !best[b].is_finite() {
            return None;
        }
        let mut path = vec![b];
        let mut v = b;
        while v != a {
            v = prev[v];
            path.push(v);
        }
        path.reverse();
        Some(path)
    }
}

/// Whether the polyline lies inside the polygon (boundary contact allowed, as
/// geo's `Contains`: no point outside, some point in the interior).
pub(crate) fn inside(poly: &MultiPolygon<f64>, line: &[[f64; 2]]) -> bool {
    poly.contains(&to_ls(line))
}

fn to_ls(line: &[[f64; 2]]) -> LineString<f64> {
    LineString::from(line.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>())
}

fn line_length(line: &[[f64; 2]]) -> f64 {
    line.windows(2).map(|w| dist(w[0], w[1])).sum()
}

/// `p` if strictly inside, else its nearest boundary point moved 1 mm (then
/// 1 cm) inwards along the boundary segment's inner normal (rings oriented
/// exterior counter-clockwise, holes clockwise: the interior is on the left).
fn snap_inside(poly: &MultiPolygon<f64>, p: [f64; 2]) -> [f64; 2] {
    if poly.contains(&Point::new(p[0], p[1])) {
        return p;
    }
    let c = Coord { x: p[0], y: p[1] };
    let mut best: Option<(f64, Coord<f64>, Coord<f64>)> = None;
    for pg in &poly.0 {
        for ring in std::iter::once(pg.exterior()).chain(pg.interiors()) {
            for s in ring.lines() {
                let d2 = segment_dist2(c, s.start, s.end);
                if best.is_none_or(|b| d2 < b.0) {
                    best = Some((d2, s.start, s.end));
                }
            }
        }
    }
    let Some((_, a, b)) = best else { return p };
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let l = (dx * dx + dy * dy).sqrt();
    if l == 0.0 {
        return p;
    }
    let t = (((p[0] - a.x) * dx + (p[1] - a.y) * dy) / (l * l)).clamp(0.0, 1.0);
    let q = [a.x + t * dx, a.y + t * dy];
    let nrm = [-dy / l, dx / l];
    for eps in INSIDE_NUDGES {
        let r = [q[0] + eps * nrm[0], q[1] + eps * nrm[1]];
        if poly.contains(&Point::new(r[0], r[1])) {
            return r;
        }
    }
    p
}
