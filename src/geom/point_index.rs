//! Points bucketed by 2D cell: the xy boxes the stages measure on the
//! (thinned) points, finer than the voxels (door openings, wall faces).

use std::collections::HashMap;

/// Points indexed by 2D cell.
#[derive(Debug, Clone, Default)]
pub struct PointIndex {
    cell: f64,
    map: HashMap<(i64, i64), Vec<[f64; 3]>>,
}

impl PointIndex {
    /// Index `points` (any frame; queries use the same frame) in square
    /// cells of edge `cell`.
    pub fn new(points: &[[f64; 3]], cell: f64) -> Self {
        let mut map: HashMap<(i64, i64), Vec<[f64; 3]>> = HashMap::new();
        for p in points {
            map.entry((Self::bucket(p[0], cell), Self::bucket(p[1], cell))).or_default().push(*p);
        }
        Self { cell, map }
    }

    fn bucket(v: f64, cell: f64) -> i64 {
        (v / cell).floor() as i64
    }

    /// Points within the xy box centred at `c` with half sizes `r`.
    pub fn around(&self, c: [f64; 2], r: f64) -> impl Iterator<Item = &[f64; 3]> {
        self.in_box([c[0] - r, c[1] - r], [c[0] + r, c[1] + r])
    }

    /// Points of the cells that meet the xy box from `lo` to `hi` (a
    /// superset of the points inside it: callers test what they need).
    pub fn in_box(&self, lo: [f64; 2], hi: [f64; 2]) -> impl Iterator<Item = &[f64; 3]> {
        let (i0, i1) = (Self::bucket(lo[0], self.cell), Self::bucket(hi[0], self.cell));
        let (j0, j1) = (Self::bucket(lo[1], self.cell), Self::bucket(hi[1], self.cell));
        (i0..=i1).flat_map(move |i| (j0..=j1).filter_map(move |j| self.map.get(&(i, j)))).flatten()
    }

    /// Is the index empty?
    pub fn is_empty(&self) -> bool {
        self.map.is_empty()
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn a_box_query_returns_every_point_inside_it() {
        let pts: Vec<[f64; 3]> = (0..100).map(|i| [i as f64 * 0.1, (i % 7) as f64 * 0.3, 0.0]).collect();
        let idx = PointIndex::new(&pts, 0.25);
        let (lo, hi) = ([2.0, 0.2], [5.5, 1.3]);
        let inside = |p: &[f64; 3]| p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1];
        let got = idx.in_box(lo, hi).filter(|p| inside(p)).count();
        assert_eq!(got, pts.iter().filter(|p| inside(p)).count());
        assert!(got > 0);
        assert_eq!(idx.around([0.0, 0.0], 0.05).count(), 1);
    }
}
