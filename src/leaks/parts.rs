//! A cluster after a leak cut: its connected components, and the walked
//! parts they form.

use std::collections::{HashMap, HashSet, VecDeque};

use crate::geom::UnionFind;

/// The walked parts of a cluster after a cut: the connected components
/// (`0..n_comps`) that the walk went through, joined where one walked region
/// runs through several of them (the walk went from one to the other without
/// a door: the floor between them was missing, not a wall), but never so that
/// the two regions the cut separated (`a`, `b`) end up in one part.
///
/// `walked_comps[r]` lists the component of each walked voxel of region `r`.
/// Returns each component's part (`None`: no walk went through it) and each
/// region's part (the one holding most of its walked voxels).
pub(super) fn walked_parts(n_comps: usize, walked_comps: &[Vec<usize>], a: usize, b: usize) -> (Vec<Option<usize>>, Vec<Option<usize>>) {
    let mut uf = UnionFind::new(n_comps);
    // Side of each root: 1 holds region a, 2 holds region b, 0 neither.
    let mut side = vec![0u8; n_comps];
    let order = [a, b].into_iter().chain((0..walked_comps.len()).filter(|&r| r != a && r != b));
    for r in order {
        let Some(&first) = walked_comps.get(r).and_then(|w| w.first()) else { continue };
        for &comp in &walked_comps[r] {
            let (x, y) = (uf.find(first), uf.find(comp));
            if x == y || (side[x] | side[y]) == 3 {
                continue;
            }
            let s = side[x] | side[y];
            uf.union(x, y);
            let root = uf.find(x);
            side[root] = s;
        }
        let root = uf.find(first);
        if r == a {
            side[root] |= 1;
        } else if r == b {
            side[root] |= 2;
        }
    }
    let mut touched = vec![false; n_comps];
    for w in walked_comps {
        for &comp in w {
            touched[comp] = true;
        }
    }
    let part_of_comp: Vec<Option<usize>> = (0..n_comps).map(|comp| touched[comp].then(|| uf.find(comp))).collect();
    let part_of_region = walked_comps
        .iter()
        .map(|w| {
            let mut count: HashMap<usize, usize> = HashMap::new();
            for &comp in w {
                *count.entry(uf.find(comp)).or_default() += 1;
            }
            count.into_iter().max_by_key(|&(part, n)| (n, std::cmp::Reverse(part))).map(|(part, _)| part)
        })
        .collect();
    (part_of_comp, part_of_region)
}

/// Connected components of the graph without the `removed` vertices
/// (`usize::MAX` for those).
pub(super) fn components(n: usize, nbrs: &dyn Fn(usize) -> Vec<usize>, removed: &HashSet<usize>) -> Vec<usize> {
    let mut comp = vec![usize::MAX; n];
    let mut next = 0;
    for s in 0..n {
        if comp[s] != usize::MAX || removed.contains(&s) {
            continue;
        }
        comp[s] = next;
        let mut q = VecDeque::from([s]);
        while let Some(v) = q.pop_front() {
            for w in nbrs(v) {
                if comp[w] == usize::MAX && !removed.contains(&w) {
                    comp[w] = next;
                    q.push_back(w);
                }
            }
        }
        next += 1;
    }
    comp
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn a_walked_region_keeps_the_parts_it_runs_through_together_but_never_the_two_cut_apart() {
        // Components 0..5: region 0 (a) walks through 0 and 2 (the floor between them was not seen),
        // region 1 (b) is in 1, region 2 runs from 2 into 1 (would rejoin a and b), region 3 is in 3,
        // nobody walked component 4.
        let walked = vec![vec![0, 0, 2, 2, 2], vec![1, 1], vec![2, 1, 1, 1], vec![3]];
        let (comp, region) = walked_parts(5, &walked, 0, 1);
        assert_eq!(comp[0], comp[2], "one walk, no door between: one part");
        assert_ne!(comp[0], comp[1], "the cut stays a cut");
        assert!(comp[3].is_some() && comp[3] != comp[0] && comp[3] != comp[1]);
        assert_eq!(comp[4], None, "an unwalked component is not a space");
        assert_eq!(region[0], comp[0]);
        assert_eq!(region[1], comp[1]);
        assert_eq!(region[2], comp[1], "a region goes to the part holding most of its walk");
        assert_eq!(region[3], comp[3]);
    }
}
