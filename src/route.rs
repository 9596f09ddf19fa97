//! Shortest paths on the navigation graph (Dijkstra), accessibility-aware:
//! the wheelchair profile drops edges with `wheelchair = false` (stairs,
//! narrow or low doors), as pgRouting does with a negative cost.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

use crate::model::{Edge, GraphKind, NavModel};

/// A route.
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    /// Node ids from start to end.
    pub nodes: Vec<i64>,
    /// Edge ids in order.
    pub edges: Vec<i64>,
    /// Length, m.
    pub length: f64,
    /// The path's geometry.
    pub line: Vec<[f64; 3]>,
}

/// A path length as a heap key: ordered by `f64::total_cmp`, and equal, ordered and
/// partially ordered the same way.
struct Cost(f64);
impl PartialEq for Cost {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == std::cmp::Ordering::Equal
    }
}
impl Eq for Cost {}
impl PartialOrd for Cost {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cost {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}

/// Shortest path from `from` to `to` over the navigation edges.
pub fn shortest(model: &NavModel, from: i64, to: i64, wheelchair: bool) -> Option<Route> {
    let mut adj: HashMap<i64, Vec<(i64, f64, &Edge, bool)>> = HashMap::new();
    for e in model.edges.iter().filter(|e| e.graph == GraphKind::Navigation && (!wheelchair || e.wheelchair)) {
        if e.cost >= 0.0 {
            adj.entry(e.source).or_default().push((e.target, e.cost, e, true));
        }
        if e.reverse_cost >= 0.0 {
            adj.entry(e.target).or_default().push((e.source, e.reverse_cost, e, false));
        }
    }
    let mut dist: HashMap<i64, f64> = HashMap::from([(from, 0.0)]);
    let mut prev: HashMap<i64, (i64, &Edge, bool)> = HashMap::new();
    let mut heap = BinaryHeap::from([Reverse((Cost(0.0), from))]);
    while let Some(Reverse((Cost(d), n))) = heap.pop() {
        if n == to {
            break;
        }
        if d > dist[&n] {
            continue;
        }
        for &(m, c, e, fwd) in adj.get(&n).into_iter().flatten() {
            let nd = d + c;
            if dist.get(&m).is_none_or(|&x| nd < x) {
                dist.insert(m, nd);
                prev.insert(m, (n, e, fwd));
                heap.push(Reverse((Cost(nd), m)));
            }
        }
    }
    let length = *dist.get(&to)?;
    let (mut nodes, mut edges, mut parts) = (vec![to], Vec::new(), Vec::new());
    let mut cur = to;
    while cur != from {
        let (p, e, fwd) = prev[&cur];
        edges.push(e.id);
        let mut l = e.line.clone();
        if !fwd {
            l.reverse();
        }
        parts.push(l);
        nodes.push(p);
        cur = p;
    }
    nodes.reverse();
    edges.reverse();
    parts.reverse();
    let mut line: Vec<[f64; 3]> = Vec::new();
    for p in parts {
        for q in p {
            if line.last() != Some(&q) {
                line.push(q);
            }
        }
    }
    Some(Route { nodes, edges, length, line })
}

/// Resolve `N` (a node id) or `door:N` (the navigation node of door N).
pub fn resolve(model: &NavModel, s: &str) -> Option<i64> {
    match s.strip_prefix("door:") {
        Some(d) => {
            let d: i64 = d.parse().ok()?;
            model.nodes.iter().find(|n| n.graph == GraphKind::Navigation && n.door_id == Some(d)).map(|n| n.id)
        }
        None => {
            let id: i64 = s.parse().ok()?;
            model.nodes.iter().any(|n| n.graph == GraphKind::Navigation && n.id == id).then_some(id)
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::model::{Node, NodeKind};

    fn model() -> NavModel {
        let node = |id: i64, x: f64| Node { id, graph: GraphKind::Navigation, kind: NodeKind::Subspace, space_id: None, door_id: None, pos: [x, 0.0, 0.0] };
        let edge = |id: i64, a: i64, b: i64, c: f64, w: bool| Edge {
            id,
            graph: GraphKind::Navigation,
            source: a,
            target: b,
            cost: c,
            reverse_cost: c,
            wheelchair: w,
            line: vec![[a as f64, 0.0, 0.0], [b as f64, 0.0, 0.0]],
        };
        NavModel {
            dataset: "t".into(),
            srid: 0,
            spaces: vec![],
            doors: vec![],
            nodes: (1..=4).map(|i| node(i, i as f64)).collect(),
            // 1-2-4 short over a stair (2-4 not accessible); 1-3-4 long.
            edges: vec![edge(1, 1, 2, 1.0, true), edge(2, 2, 4, 1.0, false), edge(3, 1, 3, 2.0, true), edge(4, 4, 3, 2.0, true)],
        }
    }

    #[test]
    fn wheelchair_routes_avoid_stairs_and_are_longer() {
        let m = model();
        let r = shortest(&m, 1, 4, false).unwrap();
        assert_eq!(r.nodes, vec![1, 2, 4]);
        assert_eq!(r.length, 2.0);
        let w = shortest(&m, 1, 4, true).unwrap();
        assert_eq!(w.nodes, vec![1, 3, 4]);
        assert_eq!(w.length, 4.0);
        // The reverse edge 4->3 is walked backwards: the line runs 3 -> 4.
        assert_eq!(w.line.last().unwrap()[0], 4.0);
        assert!(shortest(&m, 1, 99, false).is_none());
    }
}
