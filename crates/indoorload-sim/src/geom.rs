//! Small vector and 2D polygon helpers used by the simulator.
//!
//! Everything here works in the scene's *local* frame (metres, before the
//! scene `origin` is added), where coordinates stay small and `f64` is exact
//! to well below a micrometre.

use std::ops::{Add, Mul, Neg, Sub};

use indoorload_geom::orient;

/// A 3D vector / point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct V3 {
    /// x
    pub x: f64,
    /// y
    pub y: f64,
    /// z
    pub z: f64,
}

/// Shorthand constructor.
#[inline]
pub const fn v3(x: f64, y: f64, z: f64) -> V3 {
    V3 { x, y, z }
}

impl V3 {
    /// Dot product.
    #[inline]
    pub fn dot(self, o: V3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product.
    #[inline]
    pub fn cross(self, o: V3) -> V3 {
        v3(self.y * o.z - self.z * o.y, self.z * o.x - self.x * o.z, self.x * o.y - self.y * o.x)
    }
    /// Euclidean length.
    #[inline]
    pub fn norm(self) -> f64 {
        self.dot(self).sqrt()
    }
    /// Unit vector (zero stays zero).
    #[inline]
    pub fn unit(self) -> V3 {
        let n = self.norm();
        if n > 0.0 { self * (1.0 / n) } else { self }
    }
    /// Component-wise minimum.
    #[inline]
    pub fn min(self, o: V3) -> V3 {
        v3(self.x.min(o.x), self.y.min(o.y), self.z.min(o.z))
    }
    /// Component-wise maximum.
    #[inline]
    pub fn max(self, o: V3) -> V3 {
        v3(self.x.max(o.x), self.y.max(o.y), self.z.max(o.z))
    }
    /// Component by axis index 0, 1, 2.
    #[inline]
    pub fn axis(self, a: usize) -> f64 {
        match a {
            0 => self.x,
            1 => self.y,
            _ => self.z,
        }
    }
    /// As an array.
    #[inline]
    pub fn arr(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
}

impl Add for V3 {
    type Output = V3;
    #[inline]
    fn add(self, o: V3) -> V3 {
        v3(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl Sub for V3 {
    type Output = V3;
    #[inline]
    fn sub(self, o: V3) -> V3 {
        v3(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl Mul<f64> for V3 {
    type Output = V3;
    #[inline]
    fn mul(self, s: f64) -> V3 {
        v3(self.x * s, self.y * s, self.z * s)
    }
}
impl Neg for V3 {
    type Output = V3;
    #[inline]
    fn neg(self) -> V3 {
        v3(-self.x, -self.y, -self.z)
    }
}

/// A 2D point `[x, y]`.
pub type P2 = [f64; 2];

pub use indoorload_geom::signed_area2;

/// Area of a ring (absolute).
pub fn area(ring: &[P2]) -> f64 {
    signed_area2(ring).abs() * 0.5
}

/// Even-odd point-in-polygon test (points on the boundary may go either way).
pub use indoorload_geom::point_in_ring;

/// Distance from `p` to the segment `a`–`b`.
pub fn dist_point_segment(p: P2, a: P2, b: P2) -> f64 {
    indoorload_geom::sq_dist_point_segment(p, a, b).sqrt()
}

/// Distance from `p` to the boundary of `ring`.
pub fn dist_point_ring(p: P2, ring: &[P2]) -> f64 {
    (0..ring.len()).map(|i| dist_point_segment(p, ring[i], ring[(i + 1) % ring.len()])).fold(f64::INFINITY, f64::min)
}

/// Whether the closed segments `p1`–`p2` and `q1`–`q2` intersect (touching counts).
pub fn segments_intersect(p1: P2, p2: P2, q1: P2, q2: P2) -> bool {
    let d1 = orient(q1, q2, p1);
    let d2 = orient(q1, q2, p2);
    let d3 = orient(p1, p2, q1);
    let d4 = orient(p1, p2, q2);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    let on = |a: P2, b: P2, c: P2, d: f64| {
        d == 0.0 && c[0] >= a[0].min(b[0]) && c[0] <= a[0].max(b[0]) && c[1] >= a[1].min(b[1]) && c[1] <= a[1].max(b[1])
    };
    on(q1, q2, p1, d1) || on(q1, q2, p2, d2) || on(p1, p2, q1, d3) || on(p1, p2, q2, d4)
}

/// Whether a ring is simple: no two non-adjacent edges touch, no zero-length edge.
pub fn ring_is_simple(ring: &[P2]) -> bool {
    let n = ring.len();
    if n < 3 {
        return false;
    }
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        if a == b {
            return false;
        }
        for j in i + 1..n {
            if j == i || (j + 1) % n == i || (i + 1) % n == j {
                continue;
            }
            let (c, d) = (ring[j], ring[(j + 1) % n]);
            if segments_intersect(a, b, c, d) {
                return false;
            }
        }
    }
    true
}

/// The same ring, counter-clockwise.
pub fn ccw(ring: &[P2]) -> Vec<P2> {
    let mut r = ring.to_vec();
    if signed_area2(&r) < 0.0 {
        r.reverse();
    }
    r
}

/// Bounding box of a ring `(min, max)`.
pub fn ring_bounds(ring: &[P2]) -> (P2, P2) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in ring {
        lo = [lo[0].min(p[0]), lo[1].min(p[1])];
        hi = [hi[0].max(p[0]), hi[1].max(p[1])];
    }
    (lo, hi)
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn ring_helpers() {
        let sq = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]];
        assert!((area(&sq) - 2.0).abs() < 1e-12);
        assert!(signed_area2(&sq) > 0.0);
        assert!(point_in_ring([1.0, 0.5], &sq));
        assert!(!point_in_ring([3.0, 0.5], &sq));
        assert!(ring_is_simple(&sq));
        let bow = vec![[0.0, 0.0], [2.0, 1.0], [2.0, 0.0], [0.0, 1.0]];
        assert!(!ring_is_simple(&bow));
        let mut cw = sq.clone();
        cw.reverse();
        assert!(signed_area2(&ccw(&cw)) > 0.0);
        assert!((dist_point_ring([1.0, 0.25], &sq) - 0.25).abs() < 1e-12);
    }

    #[test]
    fn crossing_segments() {
        assert!(segments_intersect([0.0, 0.0], [1.0, 1.0], [0.0, 1.0], [1.0, 0.0]));
        assert!(!segments_intersect([0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]));
        assert!(segments_intersect([0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 1.0]));
    }
}
