//! The walk between stations on the plan grid ([`super::floor::PlanGrid`]).
//!
//! # Method
//! A cell with [`StationParams::obstacle_points`] obstacle points is something
//! standing on the floor. Cells nearer than the walker's half width
//! ([`StationParams::body_radius`]) to one are blocked; the others cost, per
//! metre, 1 over seen floor and [`StationParams::unseen_cost`] over floor no
//! point fell on (sparse far from a station, so a cost, not a wall), plus up
//! to [`StationParams::comfort_cost`] near obstacles (the walk keeps to the
//! middle of doors and corridors). The walk between two stations is the
//! cheapest 8-connected path (A*), simplified to within one cell.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::floor::PlanGrid;
use super::params::StationParams;

/// Cost per metre of each cell (infinite: blocked).
#[derive(Debug, Clone)]
pub struct CostMap {
    /// The grid's geometry (counts unused here).
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// Cell edge, m.
    pub cell: f64,
    /// Lower-left corner.
    pub origin: [f64; 2],
    /// Cost per metre.
    pub cost: Vec<f32>,
    /// Whether a cell is floor seen by some station.
    pub seen: Vec<bool>,
}

/// Distance (cells) from each cell to the nearest marked cell, by a two-pass
/// 8-neighbour chamfer (1, √2): within a few per cent of Euclidean.
pub fn distance_to(marked: &[bool], nx: usize, ny: usize) -> Vec<f32> {
    let inf = f32::INFINITY;
    let mut d: Vec<f32> = marked.iter().map(|&m| if m { 0.0 } else { inf }).collect();
    let diag = std::f32::consts::SQRT_2;
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            let mut v = d[k];
            if i > 0 {
                v = v.min(d[k - 1] + 1.0);
            }
            if j > 0 {
                v = v.min(d[k - nx] + 1.0);
                if i > 0 {
                    v = v.min(d[k - nx - 1] + diag);
                }
                if i + 1 < nx {
                    v = v.min(d[k - nx + 1] + diag);
                }
            }
            d[k] = v;
        }
    }
    for j in (0..ny).rev() {
        for i in (0..nx).rev() {
            let k = j * nx + i;
            let mut v = d[k];
            if i + 1 < nx {
                v = v.min(d[k + 1] + 1.0);
            }
            if j + 1 < ny {
                v = v.min(d[k + nx] + 1.0);
                if i + 1 < nx {
                    v = v.min(d[k + nx + 1] + diag);
                }
                if i > 0 {
                    v = v.min(d[k + nx - 1] + diag);
                }
            }
            d[k] = v;
        }
    }
    d
}

/// Sum of `v` over cell `k` and its 8 neighbours.
fn block_sum(v: &[u32], nx: usize, ny: usize, k: usize) -> u32 {
    let (i, j) = (k % nx, k / nx);
    let mut s = 0;
    for b in j.saturating_sub(1)..=(j + 1).min(ny - 1) {
        for a in i.saturating_sub(1)..=(i + 1).min(nx - 1) {
            s += v[b * nx + a];
        }
    }
    s
}

impl CostMap {
    /// The cost of walking each cell of `g`; near the `stations` (x, y) only
    /// tall obstacles count ([`StationParams::tripod_radius`]).
    pub fn new(g: &PlanGrid, stations: &[[f64; 2]], prm: &StationParams) -> Self {
        let r2 = prm.tripod_radius * prm.tripod_radius;
        // Near a station only the tall points count (the tripod is low).
        let count: Vec<u32> = (0..g.nx * g.ny)
            .map(|k| {
                let c = g.center(k);
                let near = stations.iter().any(|s| (s[0] - c[0]).powi(2) + (s[1] - c[1]).powi(2) <= r2);
                u32::from(if near { g.tall[k] } else { g.obstacle[k] })
            })
            .collect();
        let marked: Vec<bool> = (0..g.nx * g.ny)
            .map(|k| {
                count[k] > 0
                    && block_sum(&count, g.nx, g.ny, k) >= prm.obstacle_points
                    && f64::from(g.through[k]) <= prm.see_through * f64::from(g.obstacle[k])
            })
            .collect();
        let dist = distance_to(&marked, g.nx, g.ny);
        let cost = (0..g.nx * g.ny)
            .map(|k| {
                let d = f64::from(dist[k]) * g.cell;
                if d < prm.body_radius {
                    return f32::INFINITY;
                }
                let base = if g.floor[k] > 0 { 1.0 } else { prm.unseen_cost };
                let near = ((prm.comfort - d) / (prm.comfort - prm.body_radius).max(1e-9)).clamp(0.0, 1.0);
                (base + prm.comfort_cost * near) as f32
            })
            .collect();
        Self { nx: g.nx, ny: g.ny, cell: g.cell, origin: g.origin, cost, seen: g.floor.iter().map(|&c| c > 0).collect() }
    }

    /// The cell of a point, if inside.
    pub fn index(&self, x: f64, y: f64) -> Option<usize> {
        super::floor::cell_index(self.origin, self.cell, self.nx, self.ny, x, y)
    }

    /// Centre of cell `k`.
    pub fn center(&self, k: usize) -> [f64; 2] {
        [self.origin[0] + ((k % self.nx) as f64 + 0.5) * self.cell, self.origin[1] + ((k / self.nx) as f64 + 0.5) * self.cell]
    }

    /// The walkable cell nearest `p` within `reach` m (a station set up close to a wall or furniture).
    pub fn nearest_open(&self, p: [f64; 2], reach: f64) -> Option<usize> {
        let k0 = self.index(p[0], p[1])?;
        if self.cost[k0].is_finite() {
            return Some(k0);
        }
        let r = (reach / self.cell).ceil() as i64;
        let (i0, j0) = ((k0 % self.nx) as i64, (k0 / self.nx) as i64);
        let mut best: Option<(i64, usize)> = None;
        for dj in -r..=r {
            for di in -r..=r {
                let (i, j) = (i0 + di, j0 + dj);
                if i < 0 || j < 0 || i >= self.nx as i64 || j >= self.ny as i64 || di * di + dj * dj > r * r {
                    continue;
                }
                let k = j as usize * self.nx + i as usize;
                if self.cost[k].is_finite() && best.is_none_or(|(d, _)| di * di + dj * dj < d) {
                    best = Some((di * di + dj * dj, k));
                }
            }
        }
        best.map(|(_, k)| k)
    }

    fn neighbours(&self, k: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let (i, j) = ((k % self.nx) as i64, (k / self.nx) as i64);
        const STEPS: [(i64, i64); 8] = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)];
        STEPS.iter().filter_map(move |&(di, dj)| {
            let (a, b) = (i + di, j + dj);
            if a < 0 || b < 0 || a >= self.nx as i64 || b >= self.ny as i64 {
                return None;
            }
            let n = b as usize * self.nx + a as usize;
            let len = if di != 0 && dj != 0 { std::f64::consts::SQRT_2 } else { 1.0 } * self.cell;
            let c = 0.5 * (f64::from(self.cost[k]) + f64::from(self.cost[n])) * len;
            c.is_finite().then_some((n, c))
        })
    }

    /// Cheapest path from cell `a` to cell `b` (A*, heuristic: straight-line metres).
    pub fn path(&self, a: usize, b: usize) -> Option<(Vec<usize>, f64)> {
        let goal = self.center(b);
        let h = |k: usize| {
            let c = self.center(k);
            ((c[0] - goal[0]).powi(2) + (c[1] - goal[1]).powi(2)).sqrt()
        };
        let mut g = vec![f64::INFINITY; self.cost.len()];
        let mut from = vec![usize::MAX; self.cost.len()];
        let mut open = BinaryHeap::new();
        g[a] = 0.0;
        open.push(Open { f: h(a), k: a });
        while let Some(Open { k, .. }) = open.pop() {
            if k == b {
                let mut p = vec![b];
                while *p.last().expect("non-empty") != a {
                    p.push(from[*p.last().expect("non-empty")]);
                }
                p.reverse();
                return Some((p, g[b]));
            }
            for (n, c) in self.neighbours(k) {
                let ng = g[k] + c;
                if ng < g[n] - 1e-12 {
                    g[n] = ng;
                    from[n] = k;
                    open.push(Open { f: ng + h(n), k: n });
                }
            }
        }
        None
    }

    /// Cost of the cheapest path from `a` to every cell (Dijkstra), for the tour.
    pub fn costs_from(&self, a: usize) -> Vec<f64> {
        let mut g = vec![f64::INFINITY; self.cost.len()];
        let mut open = BinaryHeap::new();
        g[a] = 0.0;
        open.push(Open { f: 0.0, k: a });
        while let Some(Open { f, k }) = open.pop() {
            if f > g[k] {
                continue;
            }
            for (n, c) in self.neighbours(k) {
                if g[k] + c < g[n] {
                    g[n] = g[k] + c;
                    open.push(Open { f: g[n], k: n });
                }
            }
        }
        g
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Open {
    f: f64,
    k: usize,
}
impl Eq for Open {}
impl Ord for Open {
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.partial_cmp(&self.f).unwrap_or(Ordering::Equal).then(o.k.cmp(&self.k))
    }
}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// Douglas–Peucker simplification of a polyline to within `tol` m (geo's).
pub fn simplify(pts: &[[f64; 2]], tol: f64) -> Vec<[f64; 2]> {
    use geo::Simplify;
    let line: geo::LineString<f64> = pts.iter().map(|p| (p[0], p[1])).collect();
    line.simplify(tol).coords().map(|c| [c.x, c.y]).collect()
}

/// The order to walk the stations in: as given, or the shortest open tour
/// from the first station (nearest neighbour, then 2-opt) over the path
/// costs `cost[i][j]`.
pub fn tour(cost: &[Vec<f64>]) -> Vec<usize> {
    let n = cost.len();
    let mut order = vec![0usize];
    let mut left: Vec<usize> = (1..n).collect();
    while !left.is_empty() {
        let last = *order.last().expect("non-empty");
        let (pos, _) = left.iter().enumerate().min_by(|a, b| cost[last][*a.1].total_cmp(&cost[last][*b.1])).expect("non-empty");
        order.push(left.remove(pos));
    }
    let len = |o: &[usize]| o.windows(2).map(|w| cost[w[0]][w[1]]).sum::<f64>();
    let mut improved = true;
    while improved {
        improved = false;
        for i in 1..n.saturating_sub(1) {
            for j in i + 1..n {
                let mut cand = order.clone();
                cand[i..=j].reverse();
                if len(&cand) + 1e-9 < len(&order) {
                    order = cand;
                    improved = true;
                }
            }
        }
    }
    order
}

#[cfg(test)]
mod test {
    use super::*;

    /// Two 2 × 2 m rooms side by side, with a wall between them and a door in it.
    fn two_rooms(door: bool) -> (PlanGrid, StationParams) {
        let prm = StationParams::default();
        let mut g = PlanGrid::new([0.0, 0.0], [4.0, 2.0], 0.05, 1_000_000);
        for k in 0..g.floor.len() {
            let c = g.center(k);
            let wall = (c[0] - 2.0).abs() < 0.06 && !(door && (c[1] - 1.0).abs() < 0.4);
            let outer = c[0] < 0.06 || c[0] > 3.94 || c[1] < 0.06 || c[1] > 1.94;
            if wall || outer {
                g.obstacle[k] = 5;
            } else if c[0] < 1.0 {
                g.floor[k] = 1;
            }
        }
        (g, prm)
    }

    #[test]
    fn the_walk_goes_through_the_door_and_not_through_the_wall() {
        let (g, prm) = two_rooms(true);
        let m = CostMap::new(&g, &[], &prm);
        let (a, b) = (m.index(1.0, 0.5).unwrap(), m.index(3.0, 0.5).unwrap());
        let (p, cost) = m.path(a, b).unwrap();
        let crossing = p.iter().map(|&k| m.center(k)).find(|c| (c[0] - 2.0).abs() < 0.03).unwrap();
        assert!((crossing[1] - 1.0).abs() < 0.2, "crosses the wall at the door's middle: {crossing:?}");
        assert!(cost > 2.0, "{cost}");
    }

    #[test]
    fn unseen_floor_costs_more_but_is_walked_when_it_must() {
        let (g, prm) = two_rooms(true);
        let m = CostMap::new(&g, &[], &prm);
        let seen = m.cost[m.index(0.5, 1.0).unwrap()];
        let unseen = m.cost[m.index(3.0, 1.0).unwrap()];
        assert_eq!((seen, unseen), (1.0, 3.0));
    }

    #[test]
    fn with_the_door_shut_there_is_no_path() {
        let (g, prm) = two_rooms(false);
        let m = CostMap::new(&g, &[], &prm);
        assert!(m.path(m.index(1.0, 0.5).unwrap(), m.index(3.0, 0.5).unwrap()).is_none());
    }

    #[test]
    fn the_tour_visits_near_stations_in_a_row() {
        // Stations on a line at 0, 3, 1, 2: the tour from the first is 0 1 2 3 in space.
        let x = [0.0, 3.0, 1.0, 2.0];
        let cost: Vec<Vec<f64>> = x.iter().map(|a: &f64| x.iter().map(|b| (a - b).abs()).collect()).collect();
        assert_eq!(tour(&cost), vec![0, 2, 3, 1]);
    }
}
