//! Small geometry and numeric helpers shared by the stages: distances,
//! medians, the point-in-ring test, a 2D point index, a union–find and a
//! SplitMix64 random source (the plane primitives and SplitMix64 come from crate
//! `indoorload-geom`, shared with the simulator). Pure functions on plain arrays; no stage-specific meaning.
//!
//! # Examples
//! ```
//! use indoorload::geom::{dist2d, hdist, median, point_in_ring};
//! assert_eq!(dist2d([0.0, 0.0], [3.0, 4.0]), 5.0);
//! assert_eq!(hdist([0.0, 0.0, 9.0], [3.0, 4.0, -1.0]), 5.0);
//! assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
//! assert!(point_in_ring([0.5, 0.5], &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]));
//! ```

mod point_index;
mod union_find;

/// Plane primitives shared with the simulator (crate `indoorload-geom`).
pub use indoorload_geom::{nearest_on_segment, orient, point_in_ring, signed_area2, sq_dist2d, sq_dist_point_segment};
/// The SplitMix64 random source (crate `indoorload-geom`).
pub use indoorload_geom::{SplitMix64, mix};
pub use point_index::PointIndex;
pub use union_find::UnionFind;

/// Euclidean distance in the plane.
#[inline]
pub fn dist2d(a: [f64; 2], b: [f64; 2]) -> f64 {
    sq_dist2d(a, b).sqrt()
}

/// Euclidean distance in space.
#[inline]
pub fn dist3d(a: [f64; 3], b: [f64; 3]) -> f64 {
    sq_dist3d(a, b).sqrt()
}

/// Squared Euclidean distance in space (for comparisons).
#[inline]
pub fn sq_dist3d(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

/// Horizontal (xy) distance between two points in space.
#[inline]
pub fn hdist(a: [f64; 3], b: [f64; 3]) -> f64 {
    dist2d([a[0], a[1]], [b[0], b[1]])
}

/// Weighted principal axis in xy (unit) and the weighted mean of `pts`
/// (point, weight; total weight > 0).
pub fn principal_axis(pts: &[([f64; 2], f64)]) -> ([f64; 2], [f64; 2]) {
    let w: f64 = pts.iter().map(|p| p.1).sum();
    let m = pts.iter().fold([0.0, 0.0], |a, (p, k)| [a[0] + k * p[0], a[1] + k * p[1]]).map(|v| v / w);
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for (p, k) in pts {
        let (dx, dy) = (p[0] - m[0], p[1] - m[1]);
        sxx += k * dx * dx;
        sxy += k * dx * dy;
        syy += k * dy * dy;
    }
    let theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    ([theta.cos(), theta.sin()], m)
}

/// Median of `v` (reordered): the element at index `len / 2` of the slice
/// sorted in [`f64::total_cmp`] order (the upper of the two middle elements
/// for an even length, no averaging); `None` for an empty slice, so each
/// caller states its own empty-case value.
pub fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let m = v.len() / 2;
    let (_, x, _) = v.select_nth_unstable_by(m, f64::total_cmp);
    Some(*x)
}

/// Even–odd test over several rings at once (a polygon's exterior and its
/// holes, or any set of rings): inside when inside an odd number of them.
pub fn point_in_rings<'a>(p: [f64; 2], rings: impl IntoIterator<Item = &'a [[f64; 2]]>) -> bool {
    rings.into_iter().fold(false, |inside, ring| inside ^ point_in_ring(p, ring))
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn point_in_rings_counts_holes() {
        let outer = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];
        let hole = [[1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0]];
        let rings = || [&outer[..], &hole[..]];
        assert!(point_in_rings([0.5, 0.5], rings()));
        assert!(!point_in_rings([2.0, 2.0], rings()));
        assert!(!point_in_rings([5.0, 2.0], rings()));
        assert!(!point_in_rings([0.5, 0.5], std::iter::empty()));
    }

    #[test]
    fn distances() {
        assert_eq!(dist2d([1.0, 1.0], [4.0, 5.0]), 5.0);
        assert_eq!(sq_dist2d([1.0, 1.0], [4.0, 5.0]), 25.0);
        assert_eq!(dist3d([0.0, 0.0, 0.0], [2.0, 3.0, 6.0]), 7.0);
        assert_eq!(sq_dist3d([0.0, 0.0, 0.0], [2.0, 3.0, 6.0]), 49.0);
        assert_eq!(hdist([1.0, 1.0, 5.0], [4.0, 5.0, 0.0]), 5.0);
    }

    #[test]
    fn median_of_odd_even_and_empty() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), Some(3.0));
        assert_eq!(median(&mut []), None);
        assert_eq!(median(&mut [f64::NAN, 1.0, 2.0]), Some(2.0));
    }

}
