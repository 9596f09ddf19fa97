//! Plane primitives on `[f64; 2]` points: squared distances, orientation,
//! the nearest point of a segment, the shoelace area and the crossing-number
//! point-in-ring test.

/// Squared Euclidean distance in the plane (for comparisons).
#[inline]
pub fn sq_dist2d(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// Twice the signed area of the triangle `a b c`: positive when `c` lies
/// left of `a → b`, negative right of it, zero on its line.
#[inline]
pub fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// The point of the segment `a b` nearest `p` (`a` when the segment has no
/// length).
#[inline]
pub fn nearest_on_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    [a[0] + t * dx, a[1] + t * dy]
}

/// Squared distance from `p` to the segment `a b` (to `a` when the segment
/// has no length).
#[inline]
pub fn sq_dist_point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    sq_dist2d(p, nearest_on_segment(p, a, b))
}

/// Twice the signed area of an open ring (shoelace formula); positive when
/// counter-clockwise.
pub fn signed_area2(ring: &[[f64; 2]]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum()
}

/// Crossing-number (even–odd) point-in-ring test; the ring is given without
/// repeating its first corner. Points on the boundary may go either way.
pub fn point_in_ring(p: [f64; 2], ring: &[[f64; 2]]) -> bool {
    let n = ring.len();
    if n == 0 {
        return false;
    }
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (ring[i], ring[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn orient_is_the_side_and_twice_the_area() {
        assert_eq!(orient([0.0, 0.0], [2.0, 0.0], [1.0, 3.0]), 6.0);
        assert_eq!(orient([0.0, 0.0], [2.0, 0.0], [1.0, -3.0]), -6.0);
        assert_eq!(orient([0.0, 0.0], [2.0, 0.0], [5.0, 0.0]), 0.0);
    }

    #[test]
    fn point_segment_distance_clamps_to_the_ends_and_a_point_segment() {
        let (a, b) = ([0.0, 0.0], [4.0, 0.0]);
        assert_eq!(sq_dist_point_segment([1.0, 2.0], a, b), 4.0);
        assert_eq!(sq_dist_point_segment([7.0, 4.0], a, b), 25.0);
        assert_eq!(sq_dist_point_segment([-3.0, 0.0], a, b), 9.0);
        assert_eq!(sq_dist_point_segment([3.0, 4.0], a, a), 25.0);
    }

    #[test]
    fn ring_inside_outside() {
        // An L: the notch at (1.5, 1.5) is outside.
        let l = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]];
        assert!(point_in_ring([0.5, 0.5], &l));
        assert!(point_in_ring([0.5, 1.5], &l));
        assert!(!point_in_ring([1.5, 1.5], &l));
        assert!(!point_in_ring([3.0, 0.5], &l));
        assert!(!point_in_ring([0.5, 0.5], &[]));
    }
}
