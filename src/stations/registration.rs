//! One pass over every station's points (the survey): bounds, the height
//! histogram under each origin (for [`super::floor`]), and the occupancy that
//! tells whether the stations share one frame.
//!
//! # Checks
//! - Two stations at one origin with different clouds: scans each in its own
//!   scanner's frame (the PCL tutorial's room scans are such a pair).
//! - A station's origin outside its own points' bounds: cloud and origin are
//!   in different frames.
//! - A station whose occupied cells ([`StationParams::overlap_cell`]) another
//!   station occupies for less than [`StationParams::min_overlap`] of them:
//!   not registered with the others, or another place.

use std::collections::{HashMap, HashSet};

use super::params::StationParams;
use super::{Station, StationError};

/// What the survey found for one station.
#[derive(Debug, Clone)]
pub struct Survey {
    /// Points.
    pub n_points: u64,
    /// Bounds of its points.
    pub min: [f64; 3],
    /// Bounds of its points.
    pub max: [f64; 3],
    /// Points per height bin below the origin (bin 0 lowest: `origin.z - floor_max_drop`).
    pub floor_bins: Vec<u32>,
    /// Occupied cells another station also occupies, and all it occupies.
    pub shared_cells: usize,
    /// Cells it occupies.
    pub cells: usize,
}

type Cell = (i32, i32, i32);

fn cell_of(p: [f64; 3], size: f64) -> Cell {
    ((p[0] / size).floor() as i32, (p[1] / size).floor() as i32, (p[2] / size).floor() as i32)
}

/// Read every station once; check they share one frame.
pub fn survey(stations: &[Station], prm: &StationParams) -> Result<Vec<Survey>, StationError> {
    check_origins(stations, prm)?;
    let n_bins = ((prm.floor_max_drop - prm.floor_min_drop) / prm.floor_bin).ceil() as usize;
    // Cell → (first station that occupied it, whether another did too).
    let mut owner: HashMap<Cell, (u32, bool)> = HashMap::new();
    let mut out = Vec::with_capacity(stations.len());
    for (si, s) in stations.iter().enumerate() {
        if crate::interrupt::cancelled() {
            return Err(StationError::Interrupted);
        }
        let mut sv = Survey { n_points: 0, min: [f64::INFINITY; 3], max: [f64::NEG_INFINITY; 3], floor_bins: vec![0; n_bins], shared_cells: 0, cells: 0 };
        let mut mine: HashSet<Cell> = HashSet::new();
        let o = s.origin;
        let lo = o[2] - prm.floor_max_drop;
        let r2 = prm.floor_radius * prm.floor_radius;
        sv.n_points = s.visit(&mut |b| {
            for &p in b {
                for a in 0..3 {
                    sv.min[a] = sv.min[a].min(p[a]);
                    sv.max[a] = sv.max[a].max(p[a]);
                }
                let d2 = (p[0] - o[0]).powi(2) + (p[1] - o[1]).powi(2);
                if d2 <= r2 && p[2] >= lo {
                    let bin = ((p[2] - lo) / prm.floor_bin) as usize;
                    if bin < n_bins {
                        sv.floor_bins[bin] += 1;
                    }
                }
                mine.insert(cell_of(p, prm.overlap_cell));
            }
            Ok(())
        })?;
        if sv.n_points == 0 {
            return Err(StationError::Empty { station: s.name.clone() });
        }
        let margin = prm.overlap_cell;
        if (0..3).any(|a| o[a] < sv.min[a] - margin - 1.0 || o[a] > sv.max[a] + margin + 1.0) {
            return Err(StationError::OriginOutside { station: s.name.clone(), x: o[0], y: o[1], z: o[2], min: sv.min, max: sv.max });
        }
        sv.cells = mine.len();
        for c in mine {
            match owner.get_mut(&c) {
                Some((first, shared)) => {
                    sv.shared_cells += 1;
                    if !*shared {
                        *shared = true;
                        out.get_mut(*first as usize).map(|f: &mut Survey| f.shared_cells += 1);
                    }
                }
                None => {
                    owner.insert(c, (si as u32, false));
                }
            }
        }
        out.push(sv);
    }
    if stations.len() > 1 {
        for (s, sv) in stations.iter().zip(&out) {
            let share = sv.shared_cells as f64 / sv.cells.max(1) as f64;
            if share < prm.min_overlap {
                return Err(StationError::NoOverlap {
                    station: s.name.clone(),
                    shared: 100.0 * share,
                    cells: sv.cells,
                    cell: prm.overlap_cell,
                    min: 100.0 * prm.min_overlap,
                });
            }
        }
    }
    Ok(out)
}

/// Two stations at one origin are scans each in its own frame.
fn check_origins(stations: &[Station], prm: &StationParams) -> Result<(), StationError> {
    for (i, a) in stations.iter().enumerate() {
        for b in &stations[i + 1..] {
            let d = (0..3).map(|k| (a.origin[k] - b.origin[k]).powi(2)).sum::<f64>().sqrt();
            if d < prm.same_origin {
                return Err(StationError::NotRegistered {
                    a: a.name.clone(),
                    b: b.name.clone(),
                    why: format!(
                        "both stand at ({:.3}, {:.3}, {:.3}): each cloud is in its own scanner's frame. Register them first (e.g. CloudCompare, PDAL filters.icp), or give each station's pose in a stations CSV with qw,qx,qy,qz",
                        a.origin[0], a.origin[1], a.origin[2]
                    ),
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::stations::sources::Scan;

    fn wall_box(offset: [f64; 3]) -> Vec<[f64; 3]> {
        // The floor and four walls of a 4 × 4 m room, sampled every 5 cm.
        let mut v = Vec::new();
        for i in 0..80 {
            for j in 0..50 {
                let (a, h) = (i as f64 * 0.05, j as f64 * 0.05);
                v.extend([[a, 0.0, h], [a, 4.0, h], [0.0, a, h], [4.0, a, h], [a, h, 0.0], [a, h + 2.0, 0.0]]);
            }
        }
        v.into_iter().map(|p| [p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]]).collect()
    }

    fn station(name: &str, origin: [f64; 3], pts: Vec<[f64; 3]>) -> Station {
        Station { name: name.into(), origin, scan: Scan::Memory(pts) }
    }

    #[test]
    fn two_stations_of_one_room_overlap_and_their_floors_are_binned() {
        let s = [station("1", [1.0, 1.0, 1.6], wall_box([0.0; 3])), station("2", [3.0, 3.0, 1.6], wall_box([0.0; 3]))];
        let v = survey(&s, &StationParams::default()).unwrap();
        assert!(v[0].shared_cells as f64 / v[0].cells as f64 > 0.9);
        assert!(v[0].floor_bins.iter().sum::<u32>() > 0);
    }

    #[test]
    fn a_station_of_another_place_does_not_overlap() {
        let s = [station("1", [1.0, 1.0, 1.6], wall_box([0.0; 3])), station("far", [51.0, 1.0, 1.6], wall_box([50.0, 0.0, 0.0]))];
        let e = survey(&s, &StationParams::default()).unwrap_err().to_string();
        assert!(e.contains("station 1 does not overlap"), "{e}");
    }

    #[test]
    fn two_stations_at_one_origin_are_not_registered() {
        let s = [station("a", [0.0; 3], wall_box([-2.0, -2.0, -1.6])), station("b", [0.0; 3], wall_box([-1.0, -3.0, -1.6]))];
        let e = survey(&s, &StationParams::default()).unwrap_err().to_string();
        assert!(e.contains("stations a and b are not registered") && e.contains("own scanner's frame"), "{e}");
    }

    #[test]
    fn an_origin_away_from_its_points_is_refused() {
        let s = [station("x", [20.0, 0.0, 1.6], wall_box([0.0; 3]))];
        let e = survey(&s, &StationParams::default()).unwrap_err().to_string();
        assert!(e.contains("station x: its origin") && e.contains("outside its own points"), "{e}");
    }
}
