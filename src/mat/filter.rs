//! The wall-sheet filter (thesis §4.1, §5.2.2 Table 5.2, §6.1).
//!
//! # Algorithm
//! 1. *Per-point n_z* (§6.1): a ball can be a wall point only if its
//!    generating normal is near horizontal, |n_z| < `point_max_nz`. This
//!    splits off the floor or stair part of a sheet that grew from a wall
//!    into a slab; the remaining balls are the sheet's **wall part**.
//! 2. *Sheet tests* (Table 5.2), on the statistics of the wall part: median
//!    radius in [`min_median_radius`, `max_median_radius`), median θ >
//!    `min_median_theta`, std of the radius < `max_std_radius`, |median n_z|
//!    < `max_median_nz`, and area ≥ `min_area`.
//! 3. The balls of the wall part of a wall sheet are retained (`wall = true`).
//!
//! Deciding on the wall part rather than on the whole sheet is a deviation
//! from the thesis, which filters whole sheets on their median n_z and then
//! loses walls whose sheet is mostly floor (§6.1, Fig. 6.4b). With
//! `point_max_nz = 1` step 1 keeps every ball and the filter is exactly
//! Table 5.2 on whole sheets.
//!
//! The thesis' count threshold (> 1000 balls) depends on the scan density
//! (§5.2.2, §7.2, §7.4); it is replaced here by the sheet's area.
//!
//! [`min_median_radius`]: FilterParams::min_median_radius
//! [`max_median_radius`]: FilterParams::max_median_radius
//! [`min_median_theta`]: FilterParams::min_median_theta
//! [`max_std_radius`]: FilterParams::max_std_radius
//! [`max_median_nz`]: FilterParams::max_median_nz
//! [`min_area`]: FilterParams::min_area
//! [`point_max_nz`]: FilterParams::point_max_nz

use super::sheets::{Sheet, SheetStats, members, sheet_stats};
use super::shrink::MedialBall;
use crate::params::{ParamError, check_range};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Parameters of the wall-sheet filter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FilterParams {
    /// Smallest wall-part area (m²). Replaces Table 5.2's "> 1000 points",
    /// which the thesis itself calls "highly dependent on the density"
    /// (§5.2.2): the area of the sheet's footprint (see
    /// [`super::sheets`]) does not change with scan density or thinning.
    /// 0.25 m² is a 0.5 m × 0.5 m patch: the wall elements door detection
    /// needs, a lintel above a door (0.9 m × ≥ 0.3 m) or a pier beside one,
    /// pass; scattered sheets in clutter (cupboards, radiators, people) are
    /// smaller. Measured on `testscene::test_building` (which has no clutter,
    /// so only the cost shows): coverage 0.802 at 0.1 m², 0.794 at 0.25 and
    /// 0.5 m²; the 21 sheets rejected by area alone are all < 0.25 m².
    pub min_area: f64,
    /// Median radius must be below this (m). Table 5.2: 0.4 m.
    pub max_median_radius: f64,
    /// Median radius must be at least this (m). Not in the thesis: rejects
    /// door leaves (≈ 4 cm thick, r ≈ 2 cm) and furniture panels, which are
    /// scanned from both sides too; the thinnest partitions (7 cm) have
    /// r = 3.5 cm.
    pub min_median_radius: f64,
    /// Median separation angle must exceed this (rad). Table 5.2: 0.8π.
    pub min_median_theta: f64,
    /// Standard deviation of the radius must be below this (m). Table 5.2: 0.04 m.
    pub max_std_radius: f64,
    /// |median n_z| must be below this. Table 5.2 / Fig. 5.8: anywhere in
    /// 0.2–0.9 works, 0.5 used.
    pub max_median_nz: f64,
    /// Per-ball |n_z| limit of the wall part (§6.1); 0.5 as for sheets
    /// (walls within 30° of vertical).
    pub point_max_nz: f64,
}

impl Default for FilterParams {
    fn default() -> Self {
        Self {
            min_area: 0.25,
            max_median_radius: 0.4,
            min_median_radius: 0.03,
            min_median_theta: 0.8 * PI,
            max_std_radius: 0.04,
            max_median_nz: 0.5,
            point_max_nz: 0.5,
        }
    }
}

impl FilterParams {
    /// Check the values.
    pub fn validate(&self) -> Result<(), ParamError> {
        // A wall's sheet is at most a storey high and a building long.
        check_range("mat.filter.min_area", self.min_area, 0.0, 10_000.0)?;
        check_range("mat.filter.max_median_radius", self.max_median_radius, 0.0, 100.0)?;
        if !(self.min_median_radius >= 0.0 && self.min_median_radius < self.max_median_radius) {
            return Err(ParamError::new(
                "mat.filter.min_median_radius",
                self.min_median_radius,
                "must be >= 0 and below mat.filter.max_median_radius",
            ));
        }
        if !(self.min_median_theta >= 0.0 && self.min_median_theta < PI) {
            return Err(ParamError::new("mat.filter.min_median_theta", self.min_median_theta, "must be in [0, π) radians"));
        }
        check_range("mat.filter.max_std_radius", self.max_std_radius, 0.0, 100.0)?;
        check_range("mat.filter.max_median_nz", self.max_median_nz, 0.0, 1.0)?;
        check_range("mat.filter.point_max_nz", self.point_max_nz, 0.0, 1.0)
    }
}

/// Whether a ball passes the per-point n_z test.
#[inline]
pub fn point_passes(b: &MedialBall, params: &FilterParams) -> bool {
    b.nz().abs() < params.point_max_nz || params.point_max_nz >= 1.0
}

/// Whether the statistics of a wall part pass the sheet tests.
pub fn stats_pass(s: &SheetStats, params: &FilterParams) -> bool {
    s.n_points > 0
        && s.area_m2 >= params.min_area
        && s.median_radius < params.max_median_radius
        && s.median_radius >= params.min_median_radius
        && s.median_theta > params.min_median_theta
        && s.std_radius < params.max_std_radius
        && s.median_nz.abs() < params.max_median_nz
}

/// Compute every sheet's statistics, decide which are walls and mark the
/// retained balls (`ball.is_wall`). `balls[i].sheet` must be set
/// ([`super::sheets::grow`]); `n_sheets` is its return value.
pub fn classify(balls: &mut [MedialBall], n_sheets: usize, area_cell: f64, params: &FilterParams) -> Vec<Sheet> {
    let m = members(balls, n_sheets);
    let view: &[MedialBall] = balls;
    let sheets: Vec<(Sheet, Vec<u32>)> = m
        .par_iter()
        .enumerate()
        .map(|(id, all)| {
            let stats = sheet_stats(view, all, area_cell);
            let part: Vec<u32> = all.iter().copied().filter(|&i| point_passes(&view[i as usize], params)).collect();
            let wall_part = sheet_stats(view, &part, area_cell);
            let is_wall = stats_pass(&wall_part, params);
            (Sheet { id: id as u32, stats, wall_part, is_wall }, if is_wall { part } else { Vec::new() })
        })
        .collect();
    for b in balls.iter_mut() {
        b.is_wall = false;
    }
    for (_, part) in &sheets {
        for &i in part {
            balls[i as usize].is_wall = true;
        }
    }
    sheets.into_iter().map(|(s, _)| s).collect()
}

#[cfg(test)]
mod test {
    use super::*;

    fn ball(centre: [f64; 3], radius: f64, theta: f64, normal: [f32; 3], sheet: u32) -> MedialBall {
        MedialBall { centre, radius, point: 0, touching: 0, theta, normal, sheet: Some(sheet), is_wall: false }
    }

    /// An L-shaped sheet: a wall part (x = 0, z in [0, wall_h]) and a floor part
    /// (z = 0, x in [0, floor_w]), balls every 4 cm.
    fn l_sheet(wall_h: f64, floor_w: f64) -> Vec<MedialBall> {
        let mut v = Vec::new();
        let step = 0.04;
        for i in 0..(2.0 / step) as i32 {
            let y = i as f64 * step;
            for j in 0..(wall_h / step) as i32 {
                v.push(ball([0.0, y, j as f64 * step], 0.05, 0.95 * PI, [1.0, 0.0, 0.0], 0));
            }
            for j in 1..(floor_w / step) as i32 {
                v.push(ball([j as f64 * step, y, 0.0], 0.12, PI, [0.0, 0.0, -1.0], 0));
            }
        }
        v
    }

    #[test]
    fn sheet_running_into_a_floor_keeps_only_its_wall_part() {
        // Mostly floor: the thesis' whole-sheet median n_z would reject it.
        let mut balls = l_sheet(1.0, 3.0);
        let sheets = classify(&mut balls, 1, 0.1, &FilterParams::default());
        assert!(sheets[0].stats.median_nz > 0.5, "{:?}", sheets[0].stats);
        assert!(sheets[0].is_wall, "{:?}", sheets[0].wall_part);
        for b in &balls {
            assert_eq!(b.is_wall, b.normal[2] == 0.0, "{b:?}");
        }
        // With the per-point test off, the filter is Table 5.2 on whole sheets.
        let thesis = FilterParams { point_max_nz: 1.0, ..FilterParams::default() };
        let sheets = classify(&mut balls, 1, 0.1, &thesis);
        assert!(!sheets[0].is_wall);
        assert!(balls.iter().all(|b| !b.is_wall));
    }

    #[test]
    fn each_table_5_2_test_can_reject() {
        let good = SheetStats {
            n_points: 500,
            median_radius: 0.1,
            std_radius: 0.01,
            median_theta: 0.95 * PI,
            median_nz: 0.05,
            area_m2: 2.0,
        };
        let p = FilterParams::default();
        assert!(stats_pass(&good, &p));
        let bad = [
            SheetStats { area_m2: 0.2, ..good },
            SheetStats { median_radius: 0.45, ..good },
            SheetStats { median_radius: 0.02, ..good },
            SheetStats { median_theta: 0.75 * PI, ..good },
            SheetStats { std_radius: 0.05, ..good },
            SheetStats { median_nz: 0.6, ..good },
        ];
        for s in bad {
            assert!(!stats_pass(&s, &p), "{s:?}");
        }
    }

    #[test]
    fn small_wall_patch_is_rejected_by_area_not_by_count() {
        // 0.4 m x 0.4 m of balls at 1 cm spacing: 1600 balls (> the thesis'
        // 1000) but only 0.16 m², below min_area.
        let mut balls = Vec::new();
        for i in 0..40 {
            for j in 0..40 {
                balls.push(ball([0.0, i as f64 * 0.01, j as f64 * 0.01], 0.05, PI, [1.0, 0.0, 0.0], 0));
            }
        }
        let sheets = classify(&mut balls, 1, 0.1, &FilterParams::default());
        assert_eq!(sheets[0].stats.n_points, 1600);
        assert!(!sheets[0].is_wall, "{:?}", sheets[0].stats);
    }

    #[test]
    fn inconsistent_limits_are_named() {
        let e = FilterParams { min_median_radius: 0.5, ..FilterParams::default() }.validate().unwrap_err();
        assert_eq!(e.param, "mat.filter.min_median_radius");
    }
}
