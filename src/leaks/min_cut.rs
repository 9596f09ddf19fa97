//! A minimum vertex cut between two vertex sets of an undirected graph,
//! some vertices uncuttable (Edmonds–Karp on the split graph), stopped at a
//! size limit. Generic: the graph is `0..n` with a neighbour function.

use std::collections::{HashSet, VecDeque};

/// A minimum vertex cut between the `source` and `sink` vertex sets of a
/// graph, where `protected` vertices cannot be cut: `Some(cut)` when one of at
/// most `limit` vertices exists, else `None`. Augmenting paths (Edmonds–Karp)
/// on the split graph (each vertex an in→out arc of capacity 1, or unbounded
/// when protected), stopped as soon as the flow exceeds `limit`.
///
/// # Examples
/// ```
/// use indoorload::leaks::min_vertex_cut;
/// // a path 0-1-2-3-4: one vertex separates 0 from 4.
/// let nb = |v: usize| -> Vec<usize> { [v.wrapping_sub(1), v + 1].into_iter().filter(|&w| w < 5).collect() };
/// let cut = min_vertex_cut(5, &nb, &[0], &[4], &[true, false, true, false, true], 3).unwrap();
/// assert_eq!(cut.len(), 1);
/// assert!(cut[0] == 1 || cut[0] == 3);
/// ```
pub fn min_vertex_cut(
    n: usize,
    nbrs: &dyn Fn(usize) -> Vec<usize>,
    source: &[usize],
    sink: &[usize],
    protected: &[bool],
    limit: usize,
) -> Option<Vec<usize>> {
    const INF: i32 = i32::MAX / 4;
    let is_sink: HashSet<usize> = sink.iter().copied().collect();
    if source.iter().any(|s| is_sink.contains(s)) {
        return None;
    }
    // Nodes: 2v = v_in, 2v+1 = v_out, 2n = S, 2n+1 = T.
    let (s_node, t_node) = (2 * n, 2 * n + 1);
    let mut g = FlowGraph::new(2 * n + 2);
    for v in 0..n {
        g.add(2 * v, 2 * v + 1, if protected[v] { INF } else { 1 });
        for w in nbrs(v) {
            g.add(2 * v + 1, 2 * w, INF);
        }
    }
    for &s in source {
        g.add(s_node, 2 * s, INF);
    }
    for &t in sink {
        g.add(2 * t + 1, t_node, INF);
    }
    let mut flow = 0usize;
    while g.augment(s_node, t_node) {
        flow += 1;
        if flow > limit {
            return None;
        }
    }
    // The cut: vertices whose in-node is reachable in the residual graph and whose out-node is not.
    let reach = g.reachable(s_node);
    let cut: Vec<usize> = (0..n).filter(|&v| reach[2 * v] && !reach[2 * v + 1]).collect();
    Some(cut)
}

/// A residual graph for unit augmenting paths.
struct FlowGraph {
    head: Vec<usize>,
    to: Vec<usize>,
    cap: Vec<i32>,
    next: Vec<usize>,
}

impl FlowGraph {
    const NONE: usize = usize::MAX;

    fn new(n: usize) -> Self {
        Self { head: vec![Self::NONE; n], to: Vec::new(), cap: Vec::new(), next: Vec::new() }
    }

    fn add(&mut self, a: usize, b: usize, c: i32) {
        for (x, y, cc) in [(a, b, c), (b, a, 0)] {
            self.to.push(y);
            self.cap.push(cc);
            self.next.push(self.head[x]);
            self.head[x] = self.to.len() - 1;
        }
    }

    /// Push one unit along a shortest path with spare capacity; false when none.
    fn augment(&mut self, s: usize, t: usize) -> bool {
        let mut via = vec![Self::NONE; self.head.len()];
        let mut seen = vec![false; self.head.len()];
        seen[s] = true;
        let mut q = VecDeque::from([s]);
        while let Some(x) = q.pop_front() {
            if x == t {
                break;
            }
            let mut e = self.head[x];
            while e != Self::NONE {
                let y = self.to[e];
                if self.cap[e] > 0 && !seen[y] {
                    seen[y] = true;
                    via[y] = e;
                    q.push_back(y);
                }
                e = self.next[e];
            }
        }
        if !seen[t] {
            return false;
        }
        let mut x = t;
        while x != s {
            let e = via[x];
            self.cap[e] -= 1;
            self.cap[e ^ 1] += 1;
            x = self.to[e ^ 1];
        }
        true
    }

    fn reachable(&self, s: usize) -> Vec<bool> {
        let mut seen = vec![false; self.head.len()];
        seen[s] = true;
        let mut q = VecDeque::from([s]);
        while let Some(x) = q.pop_front() {
            let mut e = self.head[x];
            while e != Self::NONE {
                let y = self.to[e];
                if self.cap[e] > 0 && !seen[y] {
                    seen[y] = true;
                    q.push_back(y);
                }
                e = self.next[e];
            }
        }
        seen
    }
}



#[cfg(test)]
mod test {
    use super::*;

    /// A `w` × `h` 4-connected grid, vertex `x + w y`.
    fn grid_nbrs(w: usize, h: usize) -> impl Fn(usize) -> Vec<usize> {
        move |v: usize| {
            let (x, y) = (v % w, v / w);
            let mut out = Vec::new();
            if x > 0 {
                out.push(v - 1);
            }
            if x + 1 < w {
                out.push(v + 1);
            }
            if y > 0 {
                out.push(v - w);
            }
            if y + 1 < h {
                out.push(v + w);
            }
            out
        }
    }

    #[test]
    fn a_path_is_cut_at_one_unprotected_vertex() {
        let nb = |v: usize| -> Vec<usize> { [v.wrapping_sub(1), v + 1].into_iter().filter(|&w| w < 5).collect() };
        let cut = min_vertex_cut(5, &nb, &[0], &[4], &[true, false, true, false, true], 3).unwrap();
        assert_eq!(cut.len(), 1);
        assert!(cut[0] == 1 || cut[0] == 3, "{cut:?}");
        // Everything protected but the ends: nothing can be cut.
        assert_eq!(min_vertex_cut(5, &nb, &[0], &[4], &[true; 5], 3), None);
    }

    #[test]
    fn a_grid_is_cut_across_its_narrow_side_and_the_limit_is_kept() {
        // 6 wide, 3 high: the left column against the right one; the
        // narrowest cut is a column of 3.
        let nb = grid_nbrs(6, 3);
        let source: Vec<usize> = (0..3).map(|y| 6 * y).collect();
        let sink: Vec<usize> = (0..3).map(|y| 5 + 6 * y).collect();
        let mut protected = vec![false; 18];
        for &v in source.iter().chain(&sink) {
            protected[v] = true;
        }
        let cut = min_vertex_cut(18, &nb, &source, &sink, &protected, 3).unwrap();
        assert_eq!(cut.len(), 3, "{cut:?}");
        // The cut separates: no path from source to sink avoids it.
        let removed: HashSet<usize> = cut.iter().copied().collect();
        let mut seen: HashSet<usize> = source.iter().copied().collect();
        let mut q: VecDeque<usize> = source.iter().copied().collect();
        while let Some(v) = q.pop_front() {
            for w in nb(v) {
                if !removed.contains(&w) && seen.insert(w) {
                    q.push_back(w);
                }
            }
        }
        assert!(sink.iter().all(|t| !seen.contains(t)));
        // A limit below the cut's size finds none.
        assert_eq!(min_vertex_cut(18, &nb, &source, &sink, &protected, 2), None);
    }

    #[test]
    fn overlapping_sets_or_disconnected_ones_are_handled() {
        let nb = grid_nbrs(3, 1);
        // A vertex in both sets cannot be separated from itself.
        assert_eq!(min_vertex_cut(3, &nb, &[0, 1], &[1, 2], &[false; 3], 5), None);
        // No edges at all: the empty cut separates.
        let none = |_: usize| -> Vec<usize> { Vec::new() };
        assert_eq!(min_vertex_cut(3, &none, &[0], &[2], &[false; 3], 5), Some(Vec::new()));
    }
}
