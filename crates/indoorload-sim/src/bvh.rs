//! A bounding-volume hierarchy over triangles for nearest-hit ray casting.
//!
//! # Algorithm
//! Top-down build with a binned surface-area heuristic (12 bins per axis,
//! Wald 2007, *On fast construction of SAH-based bounding volume
//! hierarchies*), leaves of at most 4 triangles, flattened depth-first so the
//! left child follows its parent. Traversal keeps a small stack and visits the
//! nearer child first; triangles are tested with Möller–Trumbore (1997),
//! two-sided.

use super::geom::{V3, v3};

/// One triangle with its precomputed edges and what it belongs to.
#[derive(Debug, Clone, Copy)]
pub struct Tri {
    /// First vertex.
    pub p0: V3,
    /// `p1 - p0`.
    pub e1: V3,
    /// `p2 - p0`.
    pub e2: V3,
    /// Surface kind code (see [`super::Surface`]).
    pub surface: u8,
    /// Index of the scene element it was built from.
    pub elem: u32,
}

impl Tri {
    /// A triangle from three vertices.
    pub fn new(a: V3, b: V3, c: V3, surface: u8, elem: u32) -> Self {
        Tri { p0: a, e1: b - a, e2: c - a, surface, elem }
    }
    /// Unit normal (orientation arbitrary).
    pub fn normal(&self) -> V3 {
        self.e1.cross(self.e2).unit()
    }
    fn lo(&self) -> V3 {
        self.p0.min(self.p0 + self.e1).min(self.p0 + self.e2)
    }
    fn hi(&self) -> V3 {
        self.p0.max(self.p0 + self.e1).max(self.p0 + self.e2)
    }
    /// Ray parameter of the hit in `(tmin, tmax)`, if any.
    #[inline]
    pub fn intersect(&self, o: V3, d: V3, tmin: f64, tmax: f64) -> Option<f64> {
        let p = d.cross(self.e2);
        let det = self.e1.dot(p);
        if det.abs() < 1e-14 {
            return None;
        }
        let inv = 1.0 / det;
        let s = o - self.p0;
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(self.e1);
        let v = d.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        let t = self.e2.dot(q) * inv;
        if t > tmin && t < tmax { Some(t) } else { None }
    }
}

#[derive(Debug, Clone, Copy)]
struct Node {
    lo: V3,
    hi: V3,
    /// Leaf: first triangle; inner: index of the right child (left = self + 1).
    index: u32,
    /// Leaf: triangle count (> 0); inner: 0.
    count: u32,
}

/// The hierarchy; owns its triangles (reordered).
#[derive(Debug, Clone, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Triangles in leaf order.
    pub tris: Vec<Tri>,
}

/// A hit: ray parameter and triangle index.
#[derive(Debug, Clone, Copy)]
pub struct Hit {
    /// Distance along the (unit) ray.
    pub t: f64,
    /// Index into [`Bvh::tris`].
    pub tri: u32,
}

const BINS: usize = 12;
const LEAF: usize = 4;

fn area(lo: V3, hi: V3) -> f64 {
    let d = hi - lo;
    if d.x < 0.0 {
        return 0.0;
    }
    2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
}

impl Bvh {
    /// Build over `tris`.
    pub fn build(tris: Vec<Tri>) -> Self {
        let n = tris.len();
        let mut bvh = Bvh { nodes: Vec::with_capacity(2 * n / LEAF + 2), tris };
        if n == 0 {
            return bvh;
        }
        let boxes: Vec<(V3, V3, V3)> = bvh
            .tris
            .iter()
            .map(|t| {
                let (lo, hi) = (t.lo(), t.hi());
                (lo, hi, (lo + hi) * 0.5)
            })
            .collect();
        let mut order: Vec<u32> = (0..n as u32).collect();
        bvh.split(&boxes, &mut order[..], 0);
        bvh.tris = order.iter().map(|&i| bvh.tris[i as usize]).collect();
        bvh
    }

    fn split(&mut self, boxes: &[(V3, V3, V3)], items: &mut [u32], first: usize) -> usize {
        let me = self.nodes.len();
        let (mut lo, mut hi) = (v3(f64::INFINITY, f64::INFINITY, f64::INFINITY), v3(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY));
        let (mut clo, mut chi) = (lo, hi);
        for &i in items.iter() {
            let b = &boxes[i as usize];
            lo = lo.min(b.0);
            hi = hi.max(b.1);
            clo = clo.min(b.2);
            chi = chi.max(b.2);
        }
        self.nodes.push(Node { lo, hi, index: first as u32, count: items.len() as u32 });
        if items.len() <= LEAF {
            return me;
        }
        // binned SAH
        let mut best = (f64::INFINITY, 0usize, 0.0f64);
        for axis in 0..3 {
            let (a0, a1) = (clo.axis(axis), chi.axis(axis));
            if a1 - a0 < 1e-12 {
                continue;
            }
            let scale = BINS as f64 / (a1 - a0);
            let mut cnt = [0usize; BINS];
            let mut blo = [v3(f64::INFINITY, f64::INFINITY, f64::INFINITY); BINS];
            let mut bhi = [v3(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY); BINS];
            for &i in items.iter() {
                let b = &boxes[i as usize];
                let k = (((b.2.axis(axis) - a0) * scale) as usize).min(BINS - 1);
                cnt[k] += 1;
                blo[k] = blo[k].min(b.0);
                bhi[k] = bhi[k].max(b.1);
            }
            let mut right_area = [0.0; BINS];
            let mut right_cnt = [0usize; BINS];
            let (mut rl, mut rh, mut rc) = (blo[BINS - 1], bhi[BINS - 1], 0usize);
            for k in (1..BINS).rev() {
                rl = rl.min(blo[k]);
                rh = rh.max(bhi[k]);
                rc += cnt[k];
                right_area[k] = area(rl, rh);
                right_cnt[k] = rc;
            }
            let (mut ll, mut lh, mut lc) = (blo[0], bhi[0], 0usize);
            for k in 1..BINS {
                ll = ll.min(blo[k - 1]);
                lh = lh.max(bhi[k - 1]);
                lc += cnt[k - 1];
                if lc == 0 || right_cnt[k] == 0 {
                    continue;
                }
                let cost = area(ll, lh) * lc as f64 + right_area[k] * right_cnt[k] as f64;
                if cost < best.0 {
                    best = (cost, axis, a0 + k as f64 / scale);
                }
            }
        }
        let leaf_cost = area(lo, hi) * items.len() as f64;
        if !best.0.is_finite() {
            // all centroids coincide
            if items.len() <= 16 {
                return me;
            }
            return self.finish_inner(boxes, items, first, me, items.len() / 2);
        }
        if best.0 + area(lo, hi) >= leaf_cost && items.len() <= 16 {
            return me;
        }
        let (axis, pos) = (best.1, best.2);
        let mut m = 0;
        for k in 0..items.len() {
            if boxes[items[k] as usize].2.axis(axis) < pos {
                items.swap(k, m);
                m += 1;
            }
        }
        if m == 0 || m == items.len() {
            m = items.len() / 2;
        }
        self.finish_inner(boxes, items, first, me, m)
    }

    fn finish_inner(&mut self, boxes: &[(V3, V3, V3)], items: &mut [u32], first: usize, me: usize, m: usize) -> usize {
        self.nodes[me].count = 0;
        let (l, r) = items.split_at_mut(m);
        self.split(boxes, l, first);
        let right = self.split(boxes, r, first + m);
        self.nodes[me].index = right as u32;
        me
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.tris.len()
    }

    /// Whether there are no triangles.
    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }

    /// Bounds of everything `(lo, hi)`.
    pub fn bounds(&self) -> Option<(V3, V3)> {
        self.nodes.first().map(|n| (n.lo, n.hi))
    }

    /// Nearest hit of the ray `o + t d` with `tmin < t < tmax`; `d` need not be unit.
    #[inline]
    pub fn intersect(&self, o: V3, d: V3, tmin: f64, tmax: f64) -> Option<Hit> {
        if self.nodes.is_empty() {
            return None;
        }
        let inv = v3(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
        let mut best: Option<Hit> = None;
        let mut tmax = tmax;
        let mut stack = [0u32; 64];
        let mut sp = 0usize;
        let mut node = 0usize;
        loop {
            let n = &self.nodes[node];
            if n.count > 0 {
                let f = n.index as usize;
                for i in f..f + n.count as usize {
                    if let Some(t) = self.tris[i].intersect(o, d, tmin, tmax) {
                        tmax = t;
                        best = Some(Hit { t, tri: i as u32 });
                    }
                }
            } else {
                let (l, r) = (node + 1, n.index as usize);
                let tl = slab(&self.nodes[l], o, inv, tmin, tmax);
                let tr = slab(&self.nodes[r], o, inv, tmin, tmax);
                match (tl, tr) {
                    (Some(a), Some(b)) => {
                        let (near, far) = if a <= b { (l, r) } else { (r, l) };
                        stack[sp] = far as u32;
                        sp += 1;
                        node = near;
                        continue;
                    }
                    (Some(_), None) => {
                        node = l;
                        continue;
                    }
                    (None, Some(_)) => {
                        node = r;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            if sp == 0 {
                break;
            }
            sp -= 1;
            node = stack[sp] as usize;
        }
        best
    }
}

#[inline]
fn slab(n: &Node, o: V3, inv: V3, tmin: f64, tmax: f64) -> Option<f64> {
    let tx1 = (n.lo.x - o.x) * inv.x;
    let tx2 = (n.hi.x - o.x) * inv.x;
    let ty1 = (n.lo.y - o.y) * inv.y;
    let ty2 = (n.hi.y - o.y) * inv.y;
    let tz1 = (n.lo.z - o.z) * inv.z;
    let tz2 = (n.hi.z - o.z) * inv.z;
    let t0 = tx1.min(tx2).max(ty1.min(ty2)).max(tz1.min(tz2)).max(tmin);
    let t1 = tx1.max(tx2).min(ty1.max(ty2)).min(tz1.max(tz2)).min(tmax);
    // NaN (0 * inf on a slab face) compares false and falls through as a hit: conservative
    if t0 <= t1 * (1.0 + 4.0 * f64::EPSILON) + 1e-12 { Some(t0) } else { None }
}

#[cfg(test)]
mod test {
    use super::super::rng::stream;
    use super::*;

    #[test]
    fn bvh_agrees_with_brute_force() {
        let mut r = stream(3, 0);
        let mut tris = Vec::new();
        for k in 0..500 {
            let c = v3(r.uniform() * 20.0, r.uniform() * 20.0, r.uniform() * 5.0);
            let a = c + v3(r.uniform() - 0.5, r.uniform() - 0.5, r.uniform() - 0.5);
            let b = c + v3(r.uniform() - 0.5, r.uniform() - 0.5, r.uniform() - 0.5);
            tris.push(Tri::new(c, a, b, 0, k));
        }
        let bvh = Bvh::build(tris.clone());
        for _ in 0..2000 {
            let o = v3(r.uniform() * 20.0, r.uniform() * 20.0, r.uniform() * 5.0);
            let d = v3(r.normal(), r.normal(), r.normal()).unit();
            let brute = tris.iter().filter_map(|t| t.intersect(o, d, 1e-9, 100.0).map(|tt| (tt, t.elem))).min_by(|a, b| a.0.total_cmp(&b.0));
            let got = bvh.intersect(o, d, 1e-9, 100.0).map(|h| (h.t, bvh.tris[h.tri as usize].elem));
            match (brute, got) {
                (None, None) => {}
                (Some(a), Some(b)) => assert!((a.0 - b.0).abs() < 1e-9 && a.1 == b.1, "{a:?} {b:?}"),
                (a, b) => panic!("{a:?} vs {b:?}"),
            }
        }
    }

    #[test]
    fn axis_aligned_rays_hit_axis_aligned_faces() {
        // a unit square in the plane x = 2, hit by a ray along +x whose y/z components are exactly 0
        let t1 = Tri::new(v3(2.0, 0.0, 0.0), v3(2.0, 1.0, 0.0), v3(2.0, 1.0, 1.0), 0, 0);
        let t2 = Tri::new(v3(2.0, 0.0, 0.0), v3(2.0, 1.0, 1.0), v3(2.0, 0.0, 1.0), 0, 0);
        let bvh = Bvh::build(vec![t1, t2]);
        let h = bvh.intersect(v3(0.0, 0.5, 0.25), v3(1.0, 0.0, 0.0), 0.0, 10.0).unwrap();
        assert!((h.t - 2.0).abs() < 1e-12);
    }
}
