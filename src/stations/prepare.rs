//! A scan made from stations turned into what the ordinary ingest reads: one
//! LAS file of every station's points with times inside its stand (point
//! source id = station number), and the planned walk as a trajectory file,
//! both in a temporary folder removed when the [`Prepared`] is dropped.

use std::io::Write;
use std::path::{Path, PathBuf};

use las::{Builder, Point, Transform, Vector};

use super::floor::{self, PlanGrid};
use super::params::StationParams;
use super::registration::{self, Survey};
use super::timeline::{self, Timeline};
use super::walk::{self, CostMap};
use super::{Station, StationError, StationSource};

/// How far from its origin a station's walk may start, m (a scanner set up
/// closer to a wall or furniture than the walker's half width).
pub const START_REACH: f64 = 1.0;

/// What the walk planner did, for the user and the dataset's stats.
#[derive(Debug, Clone, serde::Serialize)]
pub struct WalkReport {
    /// Stations in their input order.
    pub stations: Vec<StationSummary>,
    /// The order they were walked in (indices into `stations`).
    pub order: Vec<usize>,
    /// The legs of the walk, in order.
    pub legs: Vec<LegSummary>,
    /// Plan grid cell, m.
    pub cell: f64,
}

/// One station.
#[derive(Debug, Clone, serde::Serialize)]
pub struct StationSummary {
    /// Name.
    pub name: String,
    /// Scanner origin.
    pub origin: [f64; 3],
    /// Floor height found under it.
    pub floor_z: f64,
    /// Points.
    pub n_points: u64,
    /// Share of its occupied cells another station occupies too.
    pub overlap: f64,
}

/// One leg of the walk.
#[derive(Debug, Clone, serde::Serialize)]
pub struct LegSummary {
    /// From station (name).
    pub from: String,
    /// To station.
    pub to: String,
    /// Length, m.
    pub length_m: f64,
    /// Of which over floor no station saw, m.
    pub unseen_m: f64,
}

/// The files the ordinary ingest reads, in a folder removed on drop.
#[derive(Debug)]
pub struct Prepared {
    /// The LAS file of all stations' points with times.
    pub cloud: PathBuf,
    /// The planned walk (`time,x,y,z`).
    pub trajectory: PathBuf,
    /// What was planned.
    pub report: WalkReport,
    /// The stand of each station (start, end), s.
    pub stands: Vec<(f64, f64)>,
    dir: PathBuf,
}

impl Drop for Prepared {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn io(path: &Path, what: &str, e: impl std::fmt::Display) -> StationError {
    StationError::Io { path: path.to_path_buf(), what: format!("{what}: {e}") }
}

/// Read the stations, check them, plan the walk, and write the ingest's
/// inputs into a new folder under `workdir`.
pub fn prepare(source: &StationSource, prm: &StationParams, workdir: &Path) -> Result<Prepared, StationError> {
    prm.validate()?;
    let stations = source.open()?;
    let surveys = registration::survey(&stations, prm)?;
    let floors = stations.iter().zip(&surveys).map(|(s, sv)| floor::station_floor(s, sv, prm)).collect::<Result<Vec<_>, _>>()?;
    let grid = floor::plan_grid(&stations, &surveys, &floors, prm)?;
    let (order, legs, leg_summaries) = plan_walk(&stations, &grid, prm)?;
    let origins: Vec<[f64; 3]> = stations.iter().map(|s| s.origin).collect();
    let tl = timeline::build(&order, &origins, &legs, prm);
    let dir = workdir.join(format!("indoorload-stations-{}-{}", std::process::id(), unique()));
    std::fs::create_dir_all(&dir).map_err(|e| io(&dir, "cannot create", e))?;
    let prepared = Prepared {
        cloud: dir.join("stations.las"),
        trajectory: dir.join("walk.csv"),
        report: WalkReport {
            stations: stations
                .iter()
                .zip(&surveys)
                .zip(&floors)
                .map(|((s, sv), &f)| StationSummary { name: s.name.clone(), origin: s.origin, floor_z: f, n_points: sv.n_points, overlap: sv.shared_cells as f64 / sv.cells.max(1) as f64 })
                .collect(),
            order,
            legs: leg_summaries,
            cell: grid.cell,
        },
        stands: tl.stands.clone(),
        dir,
    };
    write_cloud(&prepared.cloud, &stations, &surveys, &floors, &tl, prm)?;
    write_walk(&prepared.trajectory, &tl)?;
    Ok(prepared)
}

fn unique() -> u128 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_nanos()).unwrap_or(0)
}

type Plan = (Vec<usize>, Vec<Vec<[f64; 2]>>, Vec<LegSummary>);

/// The order of the stations and the walk between consecutive ones.
fn plan_walk(stations: &[Station], grid: &PlanGrid, prm: &StationParams) -> Result<Plan, StationError> {
    let xy: Vec<[f64; 2]> = stations.iter().map(|s| [s.origin[0], s.origin[1]]).collect();
    let map = CostMap::new(grid, &xy, prm);
    let blocked = map.cost.iter().filter(|c| !c.is_finite()).count();
    let seen = map.seen.iter().filter(|&&s| s).count();
    tracing::debug!("stations: plan grid {} × {} cells of {:.3} m: {seen} seen floor, {blocked} blocked", map.nx, map.ny, map.cell);
    if let Ok(path) = std::env::var("INDOORLOAD_STATIONS_GRID") {
        dump_pgm(&map, Path::new(&path));
        let raw = CostMap { cost: grid.obstacle.iter().map(|&c| if u32::from(c) >= prm.obstacle_points { f32::INFINITY } else { 1.0 }).collect(), ..map.clone() };
        dump_pgm(&raw, Path::new(&format!("{path}.raw.pgm")));
    }
    let cells = stations
        .iter()
        .map(|s| {
            map.nearest_open([s.origin[0], s.origin[1]], START_REACH).ok_or_else(|| StationError::NoPath {
                a: s.name.clone(),
                b: "any other station (it stands where no walker fits)".into(),
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let order: Vec<usize> = if prm.tour && stations.len() > 2 {
        let costs: Vec<Vec<f64>> = cells.iter().map(|&a| {
            let all = map.costs_from(a);
            cells.iter().map(|&b| all[b]).collect()
        }).collect();
        walk::tour(&costs)
    } else {
        (0..stations.len()).collect()
    };
    let mut legs = Vec::new();
    let mut summaries = Vec::new();
    for w in order.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (path, _) = map.path(cells[a], cells[b]).ok_or_else(|| StationError::NoPath { a: stations[a].name.clone(), b: stations[b].name.clone() })?;
        let mut line = vec![[stations[a].origin[0], stations[a].origin[1]]];
        line.extend(path.iter().map(|&k| map.center(k)));
        line.push([stations[b].origin[0], stations[b].origin[1]]);
        let unseen = path.windows(2).filter(|p| !map.seen[p[1]]).count() as f64 * map.cell;
        let line = walk::simplify(&line, map.cell);
        let length: f64 = line.windows(2).map(|p| ((p[1][0] - p[0][0]).powi(2) + (p[1][1] - p[0][1]).powi(2)).sqrt()).sum();
        summaries.push(LegSummary { from: stations[a].name.clone(), to: stations[b].name.clone(), length_m: length, unseen_m: unseen.min(length) });
        legs.push(line);
    }
    Ok((order, legs, summaries))
}

/// The cost map as a PGM picture (debugging: black blocked, dark unseen, light seen).
fn dump_pgm(map: &CostMap, path: &Path) {
    let mut out = format!("P5\n{} {}\n255\n", map.nx, map.ny).into_bytes();
    for j in (0..map.ny).rev() {
        for i in 0..map.nx {
            let k = j * map.nx + i;
            out.push(if !map.cost[k].is_finite() { 0 } else if map.seen[k] { 230 } else { 110 });
        }
    }
    let _ = std::fs::write(path, out);
}

/// The tripods: each station's origin and floor, found by square cells at
/// least [`StationParams::tripod_radius`] wide (a point's tripod stands in its
/// cell or a neighbouring one).
pub struct Tripods {
    cell: f64,
    cells: std::collections::HashMap<(i64, i64), Vec<([f64; 3], f64)>>,
}

impl Tripods {
    /// Smallest cell, m.
    const MIN_CELL: f64 = 1.0;

    /// The tripods of `stations` standing on `floors`.
    pub fn new(stations: &[Station], floors: &[f64], prm: &StationParams) -> Self {
        let cell = prm.tripod_radius.max(Self::MIN_CELL);
        let mut cells: std::collections::HashMap<(i64, i64), Vec<([f64; 3], f64)>> = std::collections::HashMap::new();
        for (s, &f) in stations.iter().zip(floors) {
            cells.entry(Self::key(s.origin, cell)).or_default().push((s.origin, f));
        }
        Tripods { cell, cells }
    }

    fn key(p: [f64; 3], cell: f64) -> (i64, i64) {
        ((p[0] / cell).floor() as i64, (p[1] / cell).floor() as i64)
    }

    /// Is `p` a tripod's (or its operator's): within
    /// [`StationParams::tripod_radius`] of a station, above the floor band
    /// and below [`StationParams::tripod_height`] over its floor? Tripods
    /// stand where stations were set up and, in a traverse, where the next
    /// ones will be, so the other stations see them; they stand in the way
    /// of a station set up in a doorway.
    pub fn holds(&self, p: [f64; 3], prm: &StationParams) -> bool {
        let (ci, cj) = Self::key(p, self.cell);
        (ci - 1..=ci + 1).any(|i| {
            (cj - 1..=cj + 1).any(|j| {
                self.cells.get(&(i, j)).is_some_and(|v| {
                    v.iter().any(|(o, f)| {
                        let h = p[2] - f;
                        h > prm.floor_band && h < prm.tripod_height && (p[0] - o[0]).hypot(p[1] - o[1]) < prm.tripod_radius
                    })
                })
            })
        })
    }
}

/// Every station's points with times inside its stand, as LAS 1.2 format 1;
/// the tripods ([`Tripods::holds`]) are left out.
fn write_cloud(path: &Path, stations: &[Station], surveys: &[Survey], floors: &[f64], tl: &Timeline, prm: &StationParams) -> Result<(), StationError> {
    let mut min = [f64::INFINITY; 3];
    for sv in surveys {
        for a in 0..3 {
            min[a] = min[a].min(sv.min[a]);
        }
    }
    let mut b = Builder::from((1, 2));
    b.point_format = las::point::Format::new(1).map_err(|e| io(path, "LAS format", e))?;
    let t = |a: usize| Transform { scale: 0.001, offset: min[a].floor() };
    b.transforms = Vector { x: t(0), y: t(1), z: t(2) };
    b.generating_software = "indoorload stations".to_string();
    let header = b.into_header().map_err(|e| io(path, "LAS header", e))?;
    let mut w = las::Writer::from_path(path, header).map_err(|e| io(path, "cannot create", e))?;
    let tripods = Tripods::new(stations, floors, prm);
    for (i, (s, sv)) in stations.iter().zip(surveys).enumerate() {
        if crate::interrupt::cancelled() {
            return Err(StationError::Interrupted);
        }
        let stand = tl.stands[i];
        let mut k = 0u64;
        let mut tripod = 0u64;
        s.visit(&mut |batch| {
            for &p in batch {
                if tripods.holds(p, prm) {
                    tripod += 1;
                    k += 1;
                    continue;
                }
                let pt = Point {
                    x: p[0],
                    y: p[1],
                    z: p[2],
                    gps_time: Some(timeline::point_time(stand, k, sv.n_points)),
                    point_source_id: (i + 1).min(usize::from(u16::MAX)) as u16,
                    return_number: 1,
                    number_of_returns: 1,
                    ..Default::default()
                };
                k += 1;
                w.write_point(pt).map_err(|e| io(path, "writing", e))?;
            }
            Ok(())
        })?;
        tracing::debug!("stations: {} left out {tripod} points of tripods", s.name);
    }
    w.close().map_err(|e| io(path, "closing", e))?;
    Ok(())
}

/// The planned walk as `time,x,y,z`.
fn write_walk(path: &Path, tl: &Timeline) -> Result<(), StationError> {
    let f = std::fs::File::create(path).map_err(|e| io(path, "cannot create", e))?;
    let mut w = std::io::BufWriter::new(f);
    let mut out = || -> std::io::Result<()> {
        writeln!(w, "time,x,y,z")?;
        for s in &tl.samples {
            writeln!(w, "{:.3},{:.4},{:.4},{:.4}", s.t, s.p[0], s.p[1], s.p[2])?;
        }
        w.flush()
    };
    out().map_err(|e| io(path, "writing", e))
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::stations::sources::Scan;

    /// Legs 0.55 m round either station, from the floor band up to the
    /// tripod's height, are left out; the floor under them, the wall beyond
    /// the radius and what stands higher are kept.
    #[test]
    fn tripod_legs_round_any_station_are_left_out() {
        let prm = StationParams::default();
        let st = |x: f64| Station { name: format!("{x}"), origin: [x, 0.0, 1.7], scan: Scan::Memory(vec![]) };
        let t = Tripods::new(&[st(0.0), st(3.2)], &[0.0, 0.0], &prm);
        assert!(t.holds([0.55, 0.0, 0.5], &prm), "a leg of the first");
        assert!(t.holds([3.2, -0.55, 0.9], &prm), "a leg of the second, in the next cell");
        assert!(!t.holds([0.55, 0.0, 0.03], &prm), "the floor under it");
        assert!(!t.holds([0.55, 0.0, 1.5], &prm), "above the tripod's height");
        assert!(!t.holds([1.0, 0.0, 0.5], &prm), "beyond the radius");
        assert!(!t.holds([1.6, 0.0, 0.5], &prm), "between the stations");
        // a radius wider than a metre still finds its tripod two metres of cells away
        let wide = StationParams { tripod_radius: 2.5, ..StationParams::default() };
        let t = Tripods::new(&[st(0.0)], &[0.0], &wide);
        assert!(t.holds([2.3, 0.0, 0.5], &wide));
    }
}
