//! Straight shortcuts between the nodes of one space's graph (Liu and
//! Zlatanova's visibility idea, thesis §7.4).
//!
//! # Algorithm
//! All-pairs shortest paths over the graph's edges (Floyd–Warshall, so only
//! for graphs of at most [`ShortcutParams::max_nodes`](super::ShortcutParams::max_nodes) nodes); a
//! straight segment between two nodes that stays inside the space's polygon
//! and is shorter than [`ShortcutParams::gain`](super::ShortcutParams::gain) times the way along
//! the graph becomes an edge of its own, so a walk across a room is not
//! forced round the medial axis.

use geo::{Contains, MultiPolygon};

use super::{SubEdge, SubspaceGraph, SubspaceParams};
use crate::geom::dist2d;

/// Lengths of the shortest paths between every two nodes of `g` (infinite
/// where there is none).
pub fn all_pairs(g: &SubspaceGraph) -> Vec<Vec<f64>> {
    let n = g.nodes.len();
    let mut d = vec![vec![f64::INFINITY; n]; n];
    for (i, row) in d.iter_mut().enumerate() {
        row[i] = 0.0;
    }
    for e in &g.edges {
        let len = e.length();
        if len < d[e.a][e.b] {
            d[e.a][e.b] = len;
            d[e.b][e.a] = len;
        }
    }
    for k in 0..n {
        for i in 0..n {
            for j in 0..n {
                if d[i][k] + d[k][j] < d[i][j] {
                    d[i][j] = d[i][k] + d[k][j];
                }
            }
        }
    }
    d
}

/// The shortcut edges of `g` inside `poly` (see the module docs); none for
/// fewer than 3 or more than `shortcut.max_nodes` nodes.
pub fn shortcuts(g: &SubspaceGraph, poly: &MultiPolygon<f64>, p: &SubspaceParams) -> Vec<SubEdge> {
    let n = g.nodes.len();
    if n < 3 || n > p.shortcut.max_nodes {
        return Vec::new();
    }
    let d = all_pairs(g);
    let mut out = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (g.nodes[i].pos, g.nodes[j].pos);
            let straight = dist2d(a, b);
            if straight < 1e-6 || !(straight < p.shortcut.gain * d[i][j]) {
                continue;
            }
            let seg = geo::LineString::from(vec![(a[0], a[1]), (b[0], b[1])]);
            if poly.contains(&seg) {
                out.push(SubEdge { a: i, b: j, line: vec![a, b] });
            }
        }
    }
    out
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::subspace::{SubNode, SubNodeKind};
    use geo::polygon;

    fn node(x: f64, y: f64) -> SubNode {
        SubNode { pos: [x, y], kind: SubNodeKind::Junction }
    }

    fn edge(g: &SubspaceGraph, a: usize, b: usize) -> SubEdge {
        SubEdge { a, b, line: vec![g.nodes[a].pos, g.nodes[b].pos] }
    }

    /// Three nodes on two legs of a right angle in a 4 × 4 room: 0 (0.5, 0.5), 1 (3.5, 0.5), 2 (3.5, 3.5).
    fn corner() -> (SubspaceGraph, MultiPolygon<f64>) {
        let mut g = SubspaceGraph { nodes: vec![node(0.5, 0.5), node(3.5, 0.5), node(3.5, 3.5)], edges: vec![] };
        g.edges = vec![edge(&g, 0, 1), edge(&g, 1, 2)];
        let room = MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: 4.0, y: 0.0), (x: 4.0, y: 4.0), (x: 0.0, y: 4.0)]]);
        (g, room)
    }

    #[test]
    fn floyd_warshall_distances() {
        let (g, _) = corner();
        let d = all_pairs(&g);
        assert_eq!(d[0][2], 6.0);
        assert_eq!(d[2][0], 6.0);
        assert_eq!(d[1][1], 0.0);
        let lone = SubspaceGraph { nodes: vec![node(0.0, 0.0), node(1.0, 0.0)], edges: vec![] };
        assert!(all_pairs(&lone)[0][1].is_infinite());
    }

    #[test]
    fn the_diagonal_across_the_room_is_a_shortcut() {
        let (g, room) = corner();
        let s = shortcuts(&g, &room, &SubspaceParams::default());
        assert_eq!(s.len(), 1);
        assert_eq!((s[0].a, s[0].b), (0, 2));
        assert_eq!(s[0].line, vec![[0.5, 0.5], [3.5, 3.5]]);
    }

    #[test]
    fn no_shortcut_through_a_wall_or_when_not_shorter_enough() {
        let (g, _) = corner();
        // An L-shaped space without the top-left quarter... the diagonal leaves it.
        let l = MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: 4.0, y: 0.0), (x: 4.0, y: 4.0), (x: 3.0, y: 4.0), (x: 3.0, y: 1.0), (x: 0.0, y: 1.0)]]);
        assert!(shortcuts(&g, &l, &SubspaceParams::default()).is_empty());
        let (g, room) = corner();
        // 3√2 = 4.24 is not shorter than 0.7 × 6 = 4.2.
        assert!(shortcuts(&g, &room, &SubspaceParams { shortcut: crate::subspace::ShortcutParams { gain: 0.7, ..Default::default() }, ..SubspaceParams::default() }).is_empty());
        assert!(shortcuts(&g, &room, &SubspaceParams { shortcut: crate::subspace::ShortcutParams { max_nodes: 2, ..Default::default() }, ..SubspaceParams::default() }).is_empty());
    }
}
