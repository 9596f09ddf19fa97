//! From spaces made of rectangles to what the scene file needs: the wall
//! pieces between two spaces (or a space and the outside), each space's
//! outline and the building's footprint.
//!
//! Every rectangle edge is cut at every corner coordinate of the plan, so
//! two rectangles meet along whole elementary segments; a segment whose two
//! sides belong to different spaces (or to one space and the outside) is
//! wall, and collinear neighbours with the same two sides merge into one
//! piece.

use super::layout::{Plan, Rect};

/// Coordinates closer than this are one.
const EPS: f64 = 1e-6;

/// A straight run of wall with `inside` on its left (looking from `from` to
/// `to`) and `outside` on its right (`None`: the outside of the building).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    pub from: [f64; 2],
    pub to: [f64; 2],
    pub inside: usize,
    pub outside: Option<usize>,
}

impl Piece {
    pub fn length(&self) -> f64 {
        (self.to[0] - self.from[0]).hypot(self.to[1] - self.from[1])
    }
    /// Whether it separates spaces `a` and `b` (either way round).
    pub fn between(&self, a: usize, b: usize) -> bool {
        (self.inside == a && self.outside == Some(b)) || (self.inside == b && self.outside == Some(a))
    }
}

/// The space whose rectangle holds `p`, if any.
fn space_at(plan: &Plan, p: [f64; 2]) -> Option<usize> {
    plan.spaces.iter().position(|s| s.rects.iter().any(|r| r.holds(p, 0.0)))
}

fn sorted_unique(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() < EPS);
    v
}

/// The counter-clockwise edges of `r` (interior on the left).
fn edges(r: &Rect) -> [([f64; 2], [f64; 2]); 4] {
    [([r.x0, r.y0], [r.x1, r.y0]), ([r.x1, r.y0], [r.x1, r.y1]), ([r.x1, r.y1], [r.x0, r.y1]), ([r.x0, r.y1], [r.x0, r.y0])]
}

/// Every elementary boundary segment, seen from the space on its left:
/// `(from, to, inside, outside)`. A segment between two spaces appears twice,
/// once from each side.
fn segments(plan: &Plan) -> Vec<Piece> {
    let rects = plan.spaces.iter().flat_map(|s| s.rects.iter());
    let xs = sorted_unique(rects.clone().flat_map(|r| [r.x0, r.x1]).collect());
    let ys = sorted_unique(rects.flat_map(|r| [r.y0, r.y1]).collect());
    let mut out = Vec::new();
    for (si, s) in plan.spaces.iter().enumerate() {
        for r in &s.rects {
            for (a, b) in edges(r) {
                let horizontal = (a[1] - b[1]).abs() < EPS;
                let (lo, hi) = if horizontal { (a[0].min(b[0]), a[0].max(b[0])) } else { (a[1].min(b[1]), a[1].max(b[1])) };
                let cuts: Vec<f64> = if horizontal { &xs } else { &ys }.iter().copied().filter(|c| *c > lo + EPS && *c < hi - EPS).collect();
                let mut stops = vec![lo];
                stops.extend(cuts);
                stops.push(hi);
                let forward = if horizontal { b[0] > a[0] } else { b[1] > a[1] };
                for w in stops.windows(2) {
                    let (p, q) = if horizontal { ([w[0], a[1]], [w[1], a[1]]) } else { ([a[0], w[0]], [a[0], w[1]]) };
                    let (from, to) = if forward { (p, q) } else { (q, p) };
                    // the right-hand normal points out of the rectangle
                    let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
                    let len = dx.hypot(dy);
                    let mid = [(from[0] + to[0]) / 2.0 + dy / len * 1e-3, (from[1] + to[1]) / 2.0 - dx / len * 1e-3];
                    let outside = space_at(plan, mid);
                    if outside != Some(si) {
                        out.push(Piece { from, to, inside: si, outside });
                    }
                }
            }
        }
    }
    out
}

fn same(a: [f64; 2], b: [f64; 2]) -> bool {
    (a[0] - b[0]).abs() < EPS && (a[1] - b[1]).abs() < EPS
}

/// Merge segments that continue one another with the same two sides.
fn merge(mut segs: Vec<Piece>) -> Vec<Piece> {
    let mut out: Vec<Piece> = Vec::new();
    while let Some(mut p) = segs.pop() {
        loop {
            let dir = |s: &Piece| [s.to[0] - s.from[0], s.to[1] - s.from[1]];
            let parallel = |s: &Piece| {
                let (d, e) = (dir(&p), dir(s));
                (d[0] * e[1] - d[1] * e[0]).abs() < EPS && d[0] * e[0] + d[1] * e[1] > 0.0
            };
            if let Some(i) = segs.iter().position(|s| s.inside == p.inside && s.outside == p.outside && parallel(s) && same(s.from, p.to)) {
                p.to = segs.swap_remove(i).to;
            } else if let Some(i) = segs.iter().position(|s| s.inside == p.inside && s.outside == p.outside && parallel(s) && same(s.to, p.from)) {
                p.from = segs.swap_remove(i).from;
            } else {
                break;
            }
        }
        out.push(p);
    }
    out.sort_by(|a, b| (a.from[0], a.from[1], a.to[0], a.to[1]).partial_cmp(&(b.from[0], b.from[1], b.to[0], b.to[1])).unwrap());
    out
}

/// The wall pieces: between two spaces once (seen from the lower index), and
/// between a space and the outside.
pub fn pieces(plan: &Plan) -> Vec<Piece> {
    merge(segments(plan).into_iter().filter(|s| s.outside.is_none_or(|o| s.inside < o)).collect())
}

/// Chain directed segments into one closed ring, in order.
fn chain(segs: Vec<Piece>) -> Vec<Piece> {
    let mut rest = segs;
    let Some(first) = rest.pop() else { return Vec::new() };
    let mut out = vec![first];
    while !same(out.last().unwrap().to, out[0].from) {
        let end = out.last().unwrap().to;
        let Some(i) = rest.iter().position(|s| same(s.from, end)) else { break };
        out.push(rest.swap_remove(i));
    }
    out
}

/// The corners of a chained ring, without collinear ones.
fn corners(ring: &[Piece]) -> Vec<[f64; 2]> {
    let n = ring.len();
    (0..n)
        .filter(|&i| {
            let (a, b) = (&ring[(i + n - 1) % n], &ring[i]);
            let (d, e) = ([a.to[0] - a.from[0], a.to[1] - a.from[1]], [b.to[0] - b.from[0], b.to[1] - b.from[1]]);
            (d[0] * e[1] - d[1] * e[0]).abs() > EPS
        })
        .map(|i| ring[i].from)
        .collect()
}

/// The boundary of space `s`, counter-clockwise, in elementary segments
/// (each knows what lies beyond it).
pub fn boundary(plan: &Plan, s: usize) -> Vec<Piece> {
    chain(segments(plan).into_iter().filter(|p| p.inside == s).collect())
}

/// The counter-clockwise outline of space `s` (on the wall centre lines).
#[cfg(test)]
pub fn outline(plan: &Plan, s: usize) -> Vec<[f64; 2]> {
    corners(&boundary(plan, s))
}

/// The counter-clockwise outline of the whole building (on the centre
/// lines of its exterior walls).
pub fn building_outline(plan: &Plan) -> Vec<[f64; 2]> {
    corners(&chain(segments(plan).into_iter().filter(|p| p.outside.is_none()).collect()))
}

/// A ring of axis-parallel segments, each moved inwards (to its left) by
/// its own distance: perpendicular neighbours meet at the crossing of their
/// moved lines, collinear ones with different distances step at their joint.
pub fn inset(ring: &[Piece], by: impl Fn(&Piece) -> f64) -> Vec<[f64; 2]> {
    let n = ring.len();
    let unit = |p: &Piece| {
        let l = p.length();
        [(p.to[0] - p.from[0]) / l, (p.to[1] - p.from[1]) / l]
    };
    let mut out: Vec<[f64; 2]> = Vec::new();
    for i in 0..n {
        let (a, b) = (&ring[(i + n - 1) % n], &ring[i]);
        let (da, db) = (unit(a), unit(b));
        let (oa, ob) = (by(a), by(b));
        let (na, nb) = ([-da[1], da[0]], [-db[1], db[0]]);
        let j = b.from;
        if (da[0] * db[1] - da[1] * db[0]).abs() > EPS {
            // perpendicular: the joint moved along both normals
            out.push([j[0] + oa * na[0] + ob * nb[0], j[1] + oa * na[1] + ob * nb[1]]);
        } else if (oa - ob).abs() > EPS {
            out.push([j[0] + oa * na[0], j[1] + oa * na[1]]);
            out.push([j[0] + ob * nb[0], j[1] + ob * nb[1]]);
        }
    }
    out
}

/// A counter-clockwise rectilinear ring moved outwards by `d`.
pub fn grow(ring: &[[f64; 2]], d: f64) -> Vec<[f64; 2]> {
    let n = ring.len();
    let normal = |a: [f64; 2], b: [f64; 2]| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l = dx.hypot(dy);
        [dy / l, -dx / l]
    };
    (0..n)
        .map(|i| {
            let (a, b, c) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
            let (m, k) = (normal(a, b), normal(b, c));
            [b[0] + d * (m[0] + k[0]), b[1] + d * (m[1] + k[1])]
        })
        .collect()
}

#[cfg(test)]
mod test {
    use super::super::layout::{Kind, Plan, Rect};
    use super::*;

    fn l_corridor_and_a_room() -> Plan {
        let mut p = Plan { name: "t".into(), spaces: vec![], doors: vec![], things: vec![], low_walls: vec![], height: 2.7, points_per_second: 12_000, start: 0 };
        p.add_space("c".into(), Kind::Corridor, vec![Rect::new(0.0, 0.0, 6.0, 2.0), Rect::new(6.0, 0.0, 8.0, 2.0), Rect::new(6.0, 2.0, 8.0, 7.0)]);
        p.add_space("r".into(), Kind::Room, vec![Rect::new(0.0, 2.0, 6.0, 5.0)]);
        p
    }

    #[test]
    fn an_l_corridor_is_one_ring_and_its_room_shares_two_walls_with_it() {
        let p = l_corridor_and_a_room();
        let c = outline(&p, 0);
        assert_eq!(c.len(), 6, "{c:?}");
        let shared: Vec<_> = pieces(&p).into_iter().filter(|q| q.between(0, 1)).collect();
        assert_eq!(shared.len(), 2, "{shared:?}");
        let total: f64 = shared.iter().map(|q| q.length()).sum();
        assert!((total - 9.0).abs() < 1e-9, "{total}");
        // the building: the room's corner notch at (0..6, 5..7) is outside
        let b = building_outline(&p);
        assert_eq!(b.len(), 6, "{b:?}");
        let g = grow(&b, 0.15);
        assert!(g.iter().any(|q| (q[0] + 0.15).abs() < 1e-9 && (q[1] + 0.15).abs() < 1e-9), "{g:?}");
    }

    #[test]
    fn exterior_pieces_close_around_the_building() {
        let p = l_corridor_and_a_room();
        let ext: f64 = pieces(&p).iter().filter(|q| q.outside.is_none()).map(|q| q.length()).sum();
        // perimeter of the union: 8 + 7 + 2 + 2 + 6 + 5
        assert!((ext - 30.0).abs() < 1e-9, "{ext}");
    }
}
