//! Static scans from stations: a terrestrial scanner on a tripod (Leica
//! RTC360 or BLK360, Faro Focus) set up at each waypoint of the walk.
//!
//! # Model
//! At every waypoint of the scene's walk (one per spot: [`SAME_SPOT`]) a station stands where the walker's
//! scanner passes it (its height above the floor is the walk's scanner
//! height). The head turns once round its vertical axis: columns `az_step`
//! apart, each a vertical fan from `el_min` up to the zenith in `el_step`
//! steps (the tripod hides what lies below `el_min`). Every ray is measured
//! as the hand-held scanner measures ([`Scanner::measure`]: range noise,
//! grazing and far dropout, intensity), at the time the walker passes the
//! station, so people stand where the walk meets them. Stations carry no
//! drift: registration places them exactly (but for the `misregistration`
//! artefact, which registers the second half of them 3 cm off).
//!
//! Each station's points are given in its own frame, turned by a yaw that
//! differs per station, with the pose that places them: what an E57 file
//! holds, one scan per station.

use rayon::prelude::*;

use super::Prepared;
use super::geom::{V3, v3};
use super::rng::mix;
use super::scan::{MISREGISTRATION, Scanner};

/// The angular grid of a station scan.
#[derive(Debug, Clone, Copy)]
pub struct StationGrid {
    /// Degrees between columns (full turn).
    pub az_step: f64,
    /// Degrees between rays of a column.
    pub el_step: f64,
    /// Lowest elevation in degrees (below it the tripod hides the floor).
    pub el_min: f64,
}

impl Default for StationGrid {
    /// 0.5° × 0.5° from 60° below the horizon to the zenith (RTC360's
    /// field of view at a coarse setting).
    fn default() -> Self {
        StationGrid { az_step: 0.5, el_step: 0.5, el_min: -60.0 }
    }
}

/// One station: where it stands and what it saw.
#[derive(Debug, Clone)]
pub struct StationScan {
    /// Station name (`s1`, `s2`, …).
    pub name: String,
    /// Scanner origin, scene coordinates (scene `origin` added).
    pub origin: [f64; 3],
    /// Heading of the scanner frame's x axis, radians from the scene's x axis.
    pub yaw: f64,
    /// Points in the scanner's frame (rotate by `yaw`, add `origin`).
    pub points: Vec<[f64; 3]>,
}

impl StationScan {
    /// The rotation of the scanner frame as a unit quaternion `(w, x, y, z)`.
    pub fn quaternion(&self) -> [f64; 4] {
        let h = self.yaw / 2.0;
        [h.cos(), 0.0, 0.0, h.sin()]
    }
}

/// A waypoint closer than this to an earlier station gets none of its own
/// (a walk that comes back the same way passes its stations again; no
/// surveyor sets the tripod up twice on one spot).
pub const SAME_SPOT: f64 = 1.0;

/// Where the stations stand (scene-local) and when the walker passes them:
/// the pose of the walk nearest each waypoint, in the walk's order, one per
/// spot ([`SAME_SPOT`]).
pub fn station_poses(prep: &Prepared) -> Vec<(V3, f64)> {
    let mut out: Vec<(V3, f64)> = Vec::new();
    for w in &prep.scene.walk.waypoints {
        let d = |p: &super::Pose| (p.pos.x - w[0]).powi(2) + (p.pos.y - w[1]).powi(2);
        let Some(p) = prep.poses.iter().min_by(|a, b| d(a).total_cmp(&d(b))) else { continue };
        let o = v3(p.pos.x, p.pos.y, p.floor + prep.scene.walk.scanner_height);
        if out.iter().all(|(q, _)| (*q - o).norm() >= SAME_SPOT) {
            out.push((o, p.t));
        }
    }
    out
}

/// The unit direction of ray (`column`, `row`) in the scanner frame.
fn direction(grid: &StationGrid, column: usize, row: usize) -> V3 {
    let az = (column as f64 * grid.az_step).to_radians();
    let el = (grid.el_min + row as f64 * grid.el_step).to_radians();
    let (se, ce) = el.sin_cos();
    let (sa, ca) = az.sin_cos();
    v3(ce * ca, ce * sa, se)
}

/// Columns and rows of the grid.
fn extent(grid: &StationGrid) -> (usize, usize) {
    let cols = (360.0 / grid.az_step).round().max(1.0) as usize;
    let rows = ((90.0 - grid.el_min) / grid.el_step).floor().max(0.0) as usize + 1;
    (cols, rows)
}

/// Rays one station casts.
pub fn rays_per_station(grid: &StationGrid) -> usize {
    let (c, r) = extent(grid);
    c * r
}

/// Scan from every station ([`station_poses`]) with the scanner's range
/// model; station `k` is turned by yaw `0.7 k` radians.
pub fn scan_stations(prep: &Prepared, scanner: &Scanner, grid: &StationGrid) -> Vec<StationScan> {
    let (cols, rows) = extent(grid);
    let origin = prep.scene.origin;
    let poses = station_poses(prep);
    let n = poses.len();
    poses
        .into_iter()
        .enumerate()
        .map(|(k, (o, t))| {
            let yaw = 0.7 * k as f64;
            let (sy, cy) = yaw.sin_cos();
            let points: Vec<[f64; 3]> = (0..cols * rows)
                .into_par_iter()
                .with_min_len(1024)
                .filter_map(|i| {
                    let local = direction(grid, i / rows, i % rows);
                    let world = v3(cy * local.x - sy * local.y, sy * local.x + cy * local.y, local.z);
                    let stream = mix(((k as u64) << 40) ^ i as u64 ^ 0x57A7_1011);
                    let (p, _, _) = scanner.measure(&prep.world, o, world, t, stream)?;
                    let r = p - o;
                    // back into the scanner frame (inverse yaw)
                    Some([cy * r.x + sy * r.y, -sy * r.x + cy * r.y, r.z])
                })
                .collect();
            // `misregistration`: the second half of the stations registered 3 cm off the first
            let off = if scanner.artefacts.misregistration && 2 * k >= n { MISREGISTRATION / std::f64::consts::SQRT_2 } else { 0.0 };
            StationScan { name: format!("s{}", k + 1), origin: [o.x + origin[0] + off, o.y + origin[1] + off, o.z + origin[2]], yaw, points }
        })
        .collect()
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::{BUILTIN, SimOptions};

    fn tiny() -> Prepared {
        let b = BUILTIN.iter().find(|b| b.0 == "tiny").unwrap();
        Prepared::new(b.2, b.1).unwrap()
    }

    #[test]
    fn one_station_per_waypoint_at_scanner_height() {
        let p = tiny();
        let st = station_poses(&p);
        assert_eq!(st.len(), p.scene.walk.waypoints.len(), "tiny's waypoints are all more than 1 m apart");
        for ((o, _), w) in st.iter().zip(&p.scene.walk.waypoints) {
            assert!((o.x - w[0]).hypot(o.y - w[1]) < 0.3, "{o:?} vs {w:?}");
            assert!(o.z > 1.0 && o.z < 2.0, "{o:?}");
        }
    }

    /// `misregistration` moves the poses of the second half of the stations
    /// 3 cm and nothing else: same points in the scanner frames.
    #[test]
    fn misregistration_moves_the_second_half_of_the_poses() {
        let p = tiny();
        let grid = StationGrid { az_step: 5.0, el_step: 5.0, el_min: -60.0 };
        let a = scan_stations(&p, &p.scanner(&SimOptions::default()).unwrap(), &grid);
        let opts = SimOptions { artefacts: crate::Artefacts { misregistration: true, ..Default::default() }, ..SimOptions::default() };
        let b = scan_stations(&p, &p.scanner(&opts).unwrap(), &grid);
        for (k, (x, y)) in a.iter().zip(&b).enumerate() {
            assert_eq!(x.points, y.points);
            let d = (y.origin[0] - x.origin[0]).hypot(y.origin[1] - x.origin[1]);
            let want = if 2 * k >= a.len() { MISREGISTRATION } else { 0.0 };
            assert!((d - want).abs() < 1e-9 && y.origin[2] == x.origin[2], "{}: {d}", x.name);
        }
    }

    #[test]
    fn grid_covers_the_dome_above_the_tripod() {
        let g = StationGrid { az_step: 10.0, el_step: 10.0, el_min: -60.0 };
        assert_eq!(extent(&g), (36, 16));
        let up = direction(&g, 0, 15);
        assert!((up.z - 1.0).abs() < 1e-9);
        let low = direction(&g, 9, 0);
        assert!((low.z + 60f64.to_radians().sin()).abs() < 1e-9 && low.y > 0.4);
    }

    /// Points put back with the station's pose land on the scene's surfaces:
    /// inside the building's bounds, and the lowest ones on the floor under
    /// the station.
    #[test]
    fn points_placed_by_their_pose_land_in_the_building() {
        let p = tiny();
        let sc = p.scanner(&SimOptions::default()).unwrap();
        let grid = StationGrid { az_step: 2.0, el_step: 2.0, el_min: -60.0 };
        let scans = scan_stations(&p, &sc, &grid);
        let (lo, hi) = p.world.bounds();
        let o = p.scene.origin;
        for s in &scans {
            assert!(s.points.len() > rays_per_station(&grid) / 2, "{} kept {}", s.name, s.points.len());
            let q = s.quaternion();
            assert!(((q[0] * q[0] + q[3] * q[3]) - 1.0).abs() < 1e-12);
            let (sy, cy) = s.yaw.sin_cos();
            let mut zmin = f64::MAX;
            for l in &s.points {
                let w = [cy * l[0] - sy * l[1] + s.origin[0] - o[0], sy * l[0] + cy * l[1] + s.origin[1] - o[1], l[2] + s.origin[2] - o[2]];
                assert!(w[0] > lo.x - 0.1 && w[0] < hi.x + 0.1 && w[1] > lo.y - 0.1 && w[1] < hi.y + 0.1, "{w:?}");
                zmin = zmin.min(w[2]);
            }
            let floor = s.origin[2] - o[2] - p.scene.walk.scanner_height;
            assert!((zmin - floor).abs() < 0.1, "{}: lowest point {zmin} vs floor {floor}", s.name);
        }
    }
}
