//! The floor under each station, and the plan grid of what was seen on the
//! floor and what stands on it (second pass over the points).

use super::params::StationParams;
use super::registration::Survey;
use super::{Station, StationError};

/// A ray stops this many cells short of the point it hit.
pub const RAY_END_CELLS: f64 = 2.0;

/// Least points in the floor's height bin for it to be a floor.
pub const MIN_FLOOR_POINTS: u32 = 20;

/// The floor height under a station from its survey's height bins: the
/// lowest bin holding at least `floor_share` of the fullest one (a table top
/// or a bed may hold more points than the floor, but lies above it).
pub fn station_floor(s: &Station, sv: &Survey, prm: &StationParams) -> Result<f64, StationError> {
    let max = sv.floor_bins.iter().copied().max().unwrap_or(0);
    let lo = s.origin[2] - prm.floor_max_drop;
    let top = ((prm.floor_max_drop - prm.floor_min_drop) / prm.floor_bin) as usize;
    let need = ((f64::from(max) * prm.floor_share).ceil() as u32).max(MIN_FLOOR_POINTS);
    sv.floor_bins
        .iter()
        .take(top.min(sv.floor_bins.len()))
        .position(|&c| c >= need)
        .map(|b| lo + (b as f64 + 0.5) * prm.floor_bin)
        .ok_or(StationError::NoFloor {
            station: s.name.clone(),
            x: s.origin[0],
            y: s.origin[1],
            z: s.origin[2],
            min_drop: prm.floor_min_drop,
            max_drop: prm.floor_max_drop,
            radius: prm.floor_radius,
        })
}

/// A plan grid over the stations' bounds.
#[derive(Debug, Clone)]
pub struct PlanGrid {
    /// Lower-left corner (x, y).
    pub origin: [f64; 2],
    /// Cell edge, m.
    pub cell: f64,
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// Floor points per cell.
    pub floor: Vec<u16>,
    /// Obstacle points per cell.
    pub obstacle: Vec<u16>,
    /// Of those, points above [`StationParams::tripod_height`].
    pub tall: Vec<u16>,
    /// Rays from a station to its points that pass through the cell at obstacle height.
    pub through: Vec<u16>,
}

/// The row-major cell of `(x, y)` in a grid of `nx` × `ny` cells of `cell` m
/// from `origin`, if inside (the plan grid and the walk's cost map share it).
pub fn cell_index(origin: [f64; 2], cell: f64, nx: usize, ny: usize, x: f64, y: f64) -> Option<usize> {
    let i = ((x - origin[0]) / cell).floor();
    let j = ((y - origin[1]) / cell).floor();
    (i >= 0.0 && j >= 0.0 && (i as usize) < nx && (j as usize) < ny).then(|| j as usize * nx + i as usize)
}

impl PlanGrid {
    /// An empty grid over `min`..`max`, with cells of `cell` m or coarser (at most `max_cells`).
    pub fn new(min: [f64; 2], max: [f64; 2], cell: f64, max_cells: usize) -> Self {
        let mut c = cell;
        let dims = |c: f64| (((max[0] - min[0]) / c).ceil() as usize + 1, ((max[1] - min[1]) / c).ceil() as usize + 1);
        while dims(c).0 * dims(c).1 > max_cells {
            c *= 1.25;
        }
        if c > cell {
            tracing::warn!("stations: the plan grid uses {c:.3} m cells (not {cell} m) to stay within {max_cells} cells");
        }
        let (nx, ny) = dims(c);
        Self { origin: min, cell: c, nx, ny, floor: vec![0; nx * ny], obstacle: vec![0; nx * ny], tall: vec![0; nx * ny], through: vec![0; nx * ny] }
    }

    /// The cell of a point, if inside.
    pub fn index(&self, x: f64, y: f64) -> Option<usize> {
        cell_index(self.origin, self.cell, self.nx, self.ny, x, y)
    }

    /// Centre of cell `k`.
    pub fn center(&self, k: usize) -> [f64; 2] {
        [self.origin[0] + (k % self.nx) as f64 * self.cell + 0.5 * self.cell, self.origin[1] + (k / self.nx) as f64 * self.cell + 0.5 * self.cell]
    }

    /// Count the cells the ray from `origin` to `p` passes at obstacle height
    /// (over a floor at `floor_z`), stopping [`RAY_END_CELLS`] cells short
    /// of `p` (the surface it hit, and its noise, are not passed through).
    pub fn trace(&mut self, origin: [f64; 3], p: [f64; 3], floor_z: f64, prm: &StationParams) {
        let (dx, dy) = (p[0] - origin[0], p[1] - origin[1]);
        let len = (dx * dx + dy * dy).sqrt();
        let stop = len - RAY_END_CELLS * self.cell;
        if stop <= 0.0 {
            return;
        }
        let step = 0.5 * self.cell;
        let mut last = usize::MAX;
        let mut d = step;
        while d < stop {
            let f = d / len;
            let h = origin[2] + f * (p[2] - origin[2]) - floor_z;
            if (prm.obstacle_min..=prm.obstacle_max).contains(&h) {
                if let Some(k) = self.index(origin[0] + f * dx, origin[1] + f * dy) {
                    if k != last {
                        self.through[k] = self.through[k].saturating_add(1);
                        last = k;
                    }
                }
            }
            d += step;
        }
    }

    /// Count a point of a station whose floor is at `floor_z`.
    pub fn add(&mut self, p: [f64; 3], floor_z: f64, prm: &StationParams) {
        let Some(k) = self.index(p[0], p[1]) else { return };
        let h = p[2] - floor_z;
        if h.abs() <= prm.floor_band {
            self.floor[k] = self.floor[k].saturating_add(1);
        } else if (prm.obstacle_min..=prm.obstacle_max).contains(&h) {
            self.obstacle[k] = self.obstacle[k].saturating_add(1);
            if h >= prm.tripod_height {
                self.tall[k] = self.tall[k].saturating_add(1);
            }
        }
    }
}

/// Second pass: the plan grid of every station's points over its own floor.
pub fn plan_grid(stations: &[Station], surveys: &[Survey], floors: &[f64], prm: &StationParams) -> Result<PlanGrid, StationError> {
    let mut min = [f64::INFINITY; 2];
    let mut max = [f64::NEG_INFINITY; 2];
    for sv in surveys {
        for a in 0..2 {
            min[a] = min[a].min(sv.min[a]);
            max[a] = max[a].max(sv.max[a]);
        }
    }
    let mut g = PlanGrid::new(min, max, prm.cell, prm.max_cells);
    for (s, &f) in stations.iter().zip(floors) {
        tracing::debug!("stations: {} at ({:.2}, {:.2}, {:.2}), floor z {f:.3}", s.name, s.origin[0], s.origin[1], s.origin[2]);
        if crate::interrupt::cancelled() {
            return Err(StationError::Interrupted);
        }
        s.visit(&mut |b| {
            for &p in b {
                g.add(p, f, prm);
                g.trace(s.origin, p, f, prm);
            }
            Ok(())
        })?;
    }
    Ok(g)
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::stations::sources::Scan;

    #[test]
    fn the_floor_is_the_lowest_full_bin_not_the_fuller_table_top() {
        let prm = StationParams::default();
        let mut bins = vec![0u32; 110];
        // Origin at z 1.7: bin b spans 1.7 - 2.5 + 0.02 b. Floor at z 0 → bin 40; table at 0.75 → bin 77.
        bins[40] = 300;
        bins[77] = 900;
        let s = Station { name: "1".into(), origin: [0.0, 0.0, 1.7], scan: Scan::Memory(vec![]) };
        let sv = Survey { n_points: 1, min: [0.0; 3], max: [0.0; 3], floor_bins: bins, shared_cells: 0, cells: 0 };
        let f = station_floor(&s, &sv, &prm).unwrap();
        assert!((f - 0.01).abs() < 1e-9, "{f}");
    }

    #[test]
    fn points_on_the_floor_and_standing_on_it_are_told_apart() {
        let prm = StationParams::default();
        let mut g = PlanGrid::new([0.0, 0.0], [1.0, 1.0], 0.05, 1_000_000);
        g.add([0.52, 0.52, 0.03], 0.0, &prm);
        g.add([0.52, 0.52, 1.0], 0.0, &prm);
        g.add([0.52, 0.52, 2.2], 0.0, &prm);
        let k = g.index(0.52, 0.52).unwrap();
        assert_eq!((g.floor[k], g.obstacle[k]), (1, 1), "the point at 2.2 m is a door head, walked under");
    }
}
