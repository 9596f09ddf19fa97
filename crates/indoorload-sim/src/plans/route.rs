//! The operator's walk through a generated plan: every space reached by a
//! walked door is toured, in depth-first order from the start space, and
//! consecutive targets are joined by the cheapest path on a 5 cm grid of
//! what a person can stand on (away from walls, leaves, furniture and the
//! doors not walked), then straightened where the straight line keeps as
//! much clearance.

use super::layout::{Kind, Plan, Rect};
use super::walls::Wall;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Grid resolution.
const RES: f64 = 0.05;
/// The least clearance a walker needs (half a shoulder width and some).
const BODY: f64 = 0.3;
/// Clearance beyond which a path is not pulled further from obstacles.
const COMFORT: f64 = 0.5;
/// Tour targets in rooms and halls stay this far from the walls.
const TOUR_MARGIN: f64 = 0.9;
/// A leaf's thickness on the grid (its 4 cm, and the grid's own slack).
const LEAF: f64 = 0.06;

struct Grid {
    x0: f64,
    y0: f64,
    nx: usize,
    ny: usize,
    /// Distance to the nearest obstacle (0 on one).
    clear: Vec<f32>,
}

impl Grid {
    fn cell(&self, p: [f64; 2]) -> Option<usize> {
        let (i, j) = (((p[0] - self.x0) / RES).floor(), ((p[1] - self.y0) / RES).floor());
        (i >= 0.0 && j >= 0.0 && (i as usize) < self.nx && (j as usize) < self.ny).then(|| j as usize * self.nx + i as usize)
    }
    fn centre(&self, c: usize) -> [f64; 2] {
        [self.x0 + ((c % self.nx) as f64 + 0.5) * RES, self.y0 + ((c / self.nx) as f64 + 0.5) * RES]
    }
    fn neighbours(&self, c: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let (i, j) = ((c % self.nx) as i64, (c / self.nx) as i64);
        [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (1, -1), (-1, 1), (1, 1)].into_iter().filter_map(move |(di, dj)| {
            let (a, b) = (i + di, j + dj);
            (a >= 0 && b >= 0 && (a as usize) < self.nx && (b as usize) < self.ny).then(|| (b as usize * self.nx + a as usize, if di != 0 && dj != 0 { RES * 2f64.sqrt() } else { RES }))
        })
    }
    /// Clearance at `p` (0 off the grid).
    fn at(&self, p: [f64; 2]) -> f64 {
        self.cell(p).map_or(0.0, |c| self.clear[c] as f64)
    }
}

/// Distance from `p` to the segment `a`–`b`.
fn seg_dist(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

/// The segments (with half widths) and boxes a walker cannot cross.
struct Obstacles {
    segs: Vec<([f64; 2], [f64; 2], f64)>,
    boxes: Vec<Rect>,
}

fn obstacles(plan: &Plan, walls: &[Wall]) -> Obstacles {
    let mut segs = Vec::new();
    for w in walls {
        let (len, t) = (w.piece.length(), w.thickness);
        let u = w.unit();
        let v = [-u[1], u[0]];
        // the wall, capped at both ends, broken at the doors walked
        let mut ops: Vec<_> = w.openings.iter().filter(|o| !o.closed).map(|o| (o.at - o.width / 2.0, o.at + o.width / 2.0)).collect();
        ops.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut s = -t / 2.0;
        for (a, b) in ops.iter().copied().chain([(len + t / 2.0, len + t / 2.0)]) {
            if a > s {
                segs.push((w.point(s), w.point(a), t / 2.0));
            }
            s = b;
        }
        // open leaves
        for o in w.openings.iter().filter(|o| !o.closed) {
            let Some(l) = o.leaf else { continue };
            let (s0, s1) = (o.at - o.width / 2.0, o.at + o.width / 2.0);
            let sgn = if l.left { 1.0 } else { -1.0 };
            let mut one = |hinge_start: bool, angle: f64, span: (f64, f64)| {
                let du = if hinge_start { 1.0 } else { -1.0 };
                let th = angle.to_radians();
                let h = w.point(if hinge_start { span.0 } else { span.1 });
                let h = [h[0] + sgn * t / 2.0 * v[0], h[1] + sgn * t / 2.0 * v[1]];
                let d = [du * th.cos() * u[0] + sgn * th.sin() * v[0], du * th.cos() * u[1] + sgn * th.sin() * v[1]];
                let len = span.1 - span.0;
                segs.push((h, [h[0] + d[0] * len, h[1] + d[1] * len], LEAF));
            };
            match l.pair {
                None => one(l.hinge_start, l.angle, (s0, s1)),
                Some(other) => {
                    let m = (s0 + s1) / 2.0;
                    one(true, l.angle, (s0, m));
                    one(false, other, (m, s1));
                }
            }
        }
    }
    for lw in &plan.low_walls {
        segs.push((lw.from, lw.to, lw.thickness / 2.0));
    }
    let boxes = plan.things.iter().map(|t| Rect::new(t.centre[0] - t.size[0] / 2.0, t.centre[1] - t.size[1] / 2.0, t.centre[0] + t.size[0] / 2.0, t.centre[1] + t.size[1] / 2.0)).collect();
    Obstacles { segs, boxes }
}

/// The clearance grid: obstacles, and everything outside the spaces, at 0.
fn grid(plan: &Plan, walls: &[Wall]) -> Grid {
    let all: Vec<Rect> = plan.spaces.iter().flat_map(|s| s.rects.iter().copied()).collect();
    let (x0, y0) = (all.iter().map(|r| r.x0).fold(f64::MAX, f64::min) - 0.5, all.iter().map(|r| r.y0).fold(f64::MAX, f64::min) - 0.5);
    let (x1, y1) = (all.iter().map(|r| r.x1).fold(f64::MIN, f64::max) + 0.5, all.iter().map(|r| r.y1).fold(f64::MIN, f64::max) + 0.5);
    let (nx, ny) = (((x1 - x0) / RES).ceil() as usize, ((y1 - y0) / RES).ceil() as usize);
    let mut g = Grid { x0, y0, nx, ny, clear: vec![f32::MAX; nx * ny] };
    let obs = obstacles(plan, walls);
    for c in 0..nx * ny {
        let p = g.centre(c);
        let blocked = !all.iter().any(|r| r.holds(p, -0.2))
            || obs.segs.iter().any(|(a, b, h)| seg_dist(p, *a, *b) <= *h)
            || obs.boxes.iter().any(|r| r.holds(p, -RES / 2.0));
        if blocked {
            g.clear[c] = 0.0;
        }
    }
    // distance transform: Dijkstra from every obstacle cell
    let mut heap: BinaryHeap<Reverse<(u64, usize)>> = (0..nx * ny).filter(|&c| g.clear[c] == 0.0).map(|c| Reverse((0, c))).collect();
    while let Some(Reverse((d, c))) = heap.pop() {
        let d = f64::from_bits(d);
        if d > g.clear[c] as f64 {
            continue;
        }
        let n: Vec<_> = g.neighbours(c).collect();
        for (m, step) in n {
            let e = d + step;
            if e < g.clear[m] as f64 {
                g.clear[m] = e as f32;
                heap.push(Reverse((e.to_bits(), m)));
            }
        }
    }
    g
}

/// The cheapest path from `a` to `b` over cells with room for a body.
fn path(g: &Grid, a: usize, b: usize) -> Option<Vec<usize>> {
    let mut cost = vec![f64::INFINITY; g.clear.len()];
    let mut prev = vec![usize::MAX; g.clear.len()];
    let mut heap = BinaryHeap::new();
    cost[a] = 0.0;
    heap.push(Reverse((0u64, a)));
    while let Some(Reverse((d, c))) = heap.pop() {
        let d = f64::from_bits(d);
        if c == b {
            break;
        }
        if d > cost[c] {
            continue;
        }
        for (m, step) in g.neighbours(c) {
            let cl = g.clear[m] as f64;
            if cl < BODY {
                continue;
            }
            let e = d + step * (1.0 + 0.3 * (COMFORT / cl.min(COMFORT) - 1.0));
            if e < cost[m] {
                cost[m] = e;
                prev[m] = c;
                heap.push(Reverse((e.to_bits(), m)));
            }
        }
    }
    if !cost[b].is_finite() {
        return None;
    }
    let mut out = vec![b];
    while *out.last().unwrap() != a {
        out.push(prev[*out.last().unwrap()]);
    }
    out.reverse();
    Some(out)
}

/// Whether the straight line `p`–`q` keeps at least `need` clearance.
fn clear_line(g: &Grid, p: [f64; 2], q: [f64; 2], need: f64) -> bool {
    let n = ((q[0] - p[0]).hypot(q[1] - p[1]) / (RES / 2.0)).ceil().max(1.0) as usize;
    (0..=n).all(|k| {
        let t = k as f64 / n as f64;
        g.at([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]) >= need
    })
}

/// Straighten a grid path: from each kept point, jump to the farthest later
/// point in plain sight with as much clearance as the path had in between.
fn straighten(g: &Grid, cells: &[usize]) -> Vec<[f64; 2]> {
    let pts: Vec<[f64; 2]> = cells.iter().map(|&c| g.centre(c)).collect();
    let mut out = vec![pts[0]];
    let mut i = 0;
    while i + 1 < pts.len() {
        let mut best = i + 1;
        let mut least = f64::MAX;
        for j in i + 1..pts.len() {
            least = least.min(g.clear[cells[j]] as f64);
            if clear_line(g, pts[i], pts[j], least.min(COMFORT) - RES) {
                best = j;
            }
        }
        out.push(pts[best]);
        i = best;
    }
    out
}

/// The nearest cell to `p` inside `r` with at least `need` clearance (less
/// when none has it).
fn snap(g: &Grid, p: [f64; 2], r: &Rect) -> Option<usize> {
    let mut best: Option<(f64, usize)> = None;
    for need in [COMFORT, BODY + RES] {
        for c in 0..g.clear.len() {
            let q = g.centre(c);
            if g.clear[c] as f64 >= need && r.holds(q, 0.0) {
                let d = (q[0] - p[0]).hypot(q[1] - p[1]);
                if best.is_none_or(|(e, _)| d < e) {
                    best = Some((d, c));
                }
            }
        }
        if best.is_some() {
            break;
        }
    }
    best.map(|b| b.1)
}

/// Where the walk goes in one rectangle of a space: across its inner ring
/// from corner to corner in rooms (a rotating head sees a room whole from
/// there), round it in halls; a corridor is walked on the way between rooms,
/// from end to end only where the walk starts.
fn tour(kind: Kind, r: &Rect, first: bool) -> Vec<[f64; 2]> {
    let m = |len: f64| TOUR_MARGIN.min(len / 2.0);
    let (mx, my) = (m(r.w()), m(r.h()));
    let (a, b) = (r.x0 + mx, r.x1 - mx);
    let (c, d) = (r.y0 + my, r.y1 - my);
    match kind {
        Kind::Corridor if !first => vec![],
        Kind::Corridor if r.w() >= r.h() => vec![[a, (c + d) / 2.0], [b, (c + d) / 2.0]],
        Kind::Corridor => vec![[(a + b) / 2.0, c], [(a + b) / 2.0, d]],
        Kind::Room => vec![[a, c], [b, d]],
        Kind::Hall => vec![[a, c], [b, c], r.centre(), [b, d], [a, d]],
    }
}

/// The spaces in depth-first order over the walked doors from `start`.
fn visit_order(plan: &Plan) -> Vec<usize> {
    let mut seen = vec![false; plan.spaces.len()];
    let mut order = Vec::new();
    let mut stack = vec![plan.start];
    while let Some(s) = stack.pop() {
        if std::mem::replace(&mut seen[s], true) {
            continue;
        }
        order.push(s);
        let mut next: Vec<usize> = plan.doors.iter().filter(|d| d.walked()).filter_map(|d| if d.a == s { Some(d.b) } else if d.b == s { Some(d.a) } else { None }).collect();
        next.reverse();
        stack.extend(next.into_iter().filter(|&n| !seen[n]));
    }
    order
}

/// The walk's waypoints, or what stops it.
pub fn walk(plan: &Plan, walls: &[Wall]) -> Result<Vec<[f64; 2]>, String> {
    let g = grid(plan, walls);
    let mut targets = Vec::new();
    for s in visit_order(plan) {
        let sp = &plan.spaces[s];
        for (i, r) in sp.rects.iter().enumerate() {
            for p in tour(sp.kind, r, s == plan.start && i == 0) {
                let c = snap(&g, p, r).ok_or_else(|| format!("{}: no room to stand in {}", plan.name, sp.id))?;
                targets.push((c, sp.id.clone()));
            }
        }
    }
    targets.push(targets[0].clone());
    let mut out: Vec<[f64; 2]> = vec![g.centre(targets[0].0)];
    for w in targets.windows(2) {
        if w[0].0 == w[1].0 {
            continue;
        }
        let cells = path(&g, w[0].0, w[1].0).ok_or_else(|| format!("{}: no walk from {} to {}", plan.name, w[0].1, w[1].1))?;
        out.extend(straighten(&g, &cells).into_iter().skip(1));
    }
    Ok(out)
}
