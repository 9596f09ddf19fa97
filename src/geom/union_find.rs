//! Disjoint sets over `0..n` with path halving; the root of a set is its
//! smallest member, so labels do not depend on the order of the unions.

/// Union–find over `0..n` (at most `u32::MAX` elements).
///
/// # Examples
/// ```
/// use indoorload::geom::UnionFind;
/// let mut uf = UnionFind::new(4);
/// uf.union(3, 1);
/// uf.union(1, 2);
/// assert_eq!(uf.find(3), 1);
/// assert_eq!(uf.size(2), 3);
/// assert_eq!(uf.find(0), 0);
/// ```
#[derive(Debug, Clone)]
pub struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    /// `n` singletons.
    pub fn new(n: usize) -> Self {
        assert!(n <= u32::MAX as usize, "UnionFind over {n} elements");
        Self { parent: (0..n as u32).collect(), size: vec![1; n] }
    }

    /// The root (smallest member) of `x`'s set.
    #[inline]
    pub fn find(&mut self, x: usize) -> usize {
        let mut x = x as u32;
        while self.parent[x as usize] != x {
            let g = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = g;
            x = g;
        }
        x as usize
    }

    /// Join the sets of `a` and `b`.
    pub fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            self.parent[hi] = lo as u32;
            self.size[lo] += self.size[hi];
        }
    }

    /// Members of `x`'s set.
    pub fn size(&mut self, x: usize) -> usize {
        let r = self.find(x);
        self.size[r] as usize
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn chains_and_sizes() {
        let mut uf = UnionFind::new(6);
        uf.union(5, 4);
        uf.union(4, 2);
        uf.union(0, 1);
        assert_eq!(uf.find(5), 2);
        assert_eq!(uf.size(4), 3);
        assert_eq!(uf.find(1), 0);
        assert_eq!(uf.size(3), 1);
        uf.union(1, 5);
        assert_eq!(uf.find(2), 0);
        assert_eq!(uf.size(0), 5);
    }
}
