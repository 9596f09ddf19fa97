//! Parameters of the walkable-space stage ([`super`]), with their defaults
//! and range checks.

use serde::{Deserialize, Serialize};

use crate::params::{LegacyKeys, ParamError, check_nonneg, check_range};

pub use super::leak_params::{LeakParams, LintelParams};
pub use super::stair_end_params::StairEndParams;

/// Parameters of the walkable-space stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WalkableParams {
    /// How far below the scanner the floor is looked for (`[walkable.seed]`).
    pub seed: SeedParams,
    /// Largest height step between neighbouring walkable voxels, m (a stair riser is ≤ 0.2 m).
    /// Default 0.22 (a riser of up to 0.2 m and a voxel's noise).
    pub max_step: f64,
    /// Free height above a voxel for it to be a walking surface, m.
    /// Default 0.14 (two voxels of 7 cm).
    pub clearance: f64,
    /// Height above a walking surface that must be mostly free, m (a person).
    /// Default 1.8 (a person).
    pub headroom: f64,
    /// Largest share of occupied voxels in that headroom: a floor has a
    /// table top or a lamp above it, a gap in a wall's points has the rest
    /// of the wall.
    /// Default 0.35 (set by hand).
    pub max_fill: f64,
    /// Farthest a walkable stair or slope voxel may lie above or below the
    /// seed it grew from, m: gaps in a wall's points behind furniture make
    /// "top" voxels up the wall, and without this band the growth climbs them.
    /// Default 0.5 (set by hand).
    pub max_rise: f64,
    /// The same band for floors, m: a floor is level, and a looser band lets
    /// the growth step from a floor down onto the ceiling of the storey below
    /// at a stairwell's edge (and along it under the walls above).
    /// Default 0.10 (a voxel and a half).
    pub floor_band: f64,
    /// xy connectivity of the growth: 4 or 8.
    /// Default 4, not the thesis's 8 (see the module docs).
    pub connectivity: u8,
    /// Walk angle above which the walker is on a stair, degrees.
    /// Default 18 (a stair's pitch is 30–40°; ramps stay under 10°).
    pub stair_angle_deg: f64,
    /// Walk angle above which the walker is on a slope, degrees (a 1:12 ramp is 4.8°).
    /// Default 2.5 (half a 1:12 ramp's angle).
    pub slope_angle_deg: f64,
    /// Horizontal walk over which the angle is measured, m.
    /// Default 0.8 (about three treads).
    pub angle_window: f64,
    /// How far a voxel grown from a slope seed may lie off the walked
    /// incline and still be the ramp, m beyond half a voxel ([`ramps`](super::ramps)).
    /// Default 0.035 (half a 7 cm voxel: the top voxel of a surface that
    /// lies on a voxel boundary, and the floor's 1–2 cm of noise).
    pub ramp_tolerance: f64,
    /// Shortest stretch of stair or slope kept, m of walk (shorter ones are noise).
    /// Default 0.6 (set by hand).
    pub min_run: f64,
    /// Where the navigation graph leaves a floor for a stair or slope (`[walkable.stair_ends]`).
    pub stair_ends: StairEndParams,
    /// Dynamic objects (`[walkable.dynamic]`, §5.2.1).
    pub dynamic: DynamicParams,
    /// Smallest cluster kept as its own space, m².
    /// Default 0.6 (set by hand: under the smallest toilet).
    pub min_cluster_area: f64,
    /// Leak cuts between walked regions (`[walkable.leak]`, the `leaks` stage).
    pub leak: LeakParams,
    /// Lintels over unwalked doorways (`[walkable.lintel]`, the `leaks` stage).
    pub lintel: LintelParams,
}

impl Default for WalkableParams {
    fn default() -> Self {
        Self {
            seed: SeedParams::default(),
            max_step: 0.22,
            clearance: 0.14,
            max_rise: 0.5,
            floor_band: 0.10,
            headroom: 1.8,
            max_fill: 0.35,
            connectivity: 4,
            stair_angle_deg: 18.0,
            slope_angle_deg: 2.5,
            angle_window: 0.8,
            ramp_tolerance: 0.035,
            min_run: 0.6,
            stair_ends: StairEndParams::default(),
            dynamic: DynamicParams::default(),
            min_cluster_area: 0.6,
            leak: LeakParams::default(),
            lintel: LintelParams::default(),
        }
    }
}

impl WalkableParams {
    /// Check ranges and cross-field rules.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("walkable.seed.min", self.seed.min, 0.0, 5.0)?;
        check_range("walkable.seed.max", self.seed.max, self.seed.min, 10.0)?;
        check_range("walkable.max_step", self.max_step, 0.0, 1.0)?;
        check_range("walkable.clearance", self.clearance, 0.0, 3.0)?;
        check_range("walkable.max_rise", self.max_rise, 0.0, 10.0)?;
        check_range("walkable.floor_band", self.floor_band, 0.0, 10.0)?;
        check_range("walkable.headroom", self.headroom, self.clearance, 5.0)?;
        check_range("walkable.max_fill", self.max_fill, 0.0, 1.0)?;
        if self.connectivity != 4 && self.connectivity != 8 {
            return Err(ParamError::new("walkable.connectivity", self.connectivity, "must be 4 or 8"));
        }
        check_range("walkable.slope_angle_deg", self.slope_angle_deg, 0.0, 45.0)?;
        check_range("walkable.stair_angle_deg", self.stair_angle_deg, self.slope_angle_deg, 60.0)?;
        check_range("walkable.angle_window", self.angle_window, 0.05, 10.0)?;
        check_nonneg("walkable.ramp_tolerance", self.ramp_tolerance, 1.0)?;
        check_range("walkable.min_run", self.min_run, 0.0, 100.0)?;
        check_nonneg("walkable.stair_ends.merge", self.stair_ends.merge, 10.0)?;
        check_nonneg("walkable.stair_ends.approach", self.stair_ends.approach, 10.0)?;
        check_range("walkable.stair_ends.floor_fallback", self.stair_ends.floor_fallback, 0.0, 10.0)?;
        check_range("walkable.dynamic.span", self.dynamic.span, 0.0, 1e6)?;
        check_range("walkable.dynamic.gap", self.dynamic.gap, 0.0, 1e6)?;
        check_range("walkable.dynamic.range", self.dynamic.range, 0.0, 100.0)?;
        check_range("walkable.dynamic.step", self.dynamic.step, 0.01, 10.0)?;
        check_range("walkable.min_cluster_area", self.min_cluster_area, 0.0, 1e6)?;
        check_range("walkable.leak.walk_radius", self.leak.walk_radius, 0.0, 2.0)?;
        check_range("walkable.leak.join", self.leak.join, 0.0, 10.0)?;
        check_range("walkable.leak.max_gap", self.leak.max_gap, 0.0, 20.0)?;
        check_range("walkable.leak.min_wall_share", self.leak.min_wall_share, 0.0, 1.0)?;
        check_range("walkable.leak.wall_reach", self.leak.wall_reach, 0.0, 2.0)?;
        check_range("walkable.lintel.reach", self.lintel.reach, self.headroom, 20.0)?;
        check_range("walkable.lintel.drop", self.lintel.drop, 0.0, 5.0)?;
        check_range("walkable.lintel.min_span", self.lintel.min_span, 0.0, self.leak.max_gap)?;
        check_range("walkable.lintel.max_depth", self.lintel.max_depth, 0.0, 5.0)?;
        Ok(())
    }
}

impl LegacyKeys for WalkableParams {
    const MOVED: &'static [(&'static str, &'static str)] = &[
        ("seed_min", "seed.min"),
        ("seed_max", "seed.max"),
        ("stair_end_merge", "stair_ends.merge"),
        ("stair_approach", "stair_ends.approach"),
        ("stair_floor_fallback", "stair_ends.floor_fallback"),
        ("dynamic_span", "dynamic.span"),
        ("dynamic_gap", "dynamic.gap"),
        ("dynamic_range", "dynamic.range"),
        ("dynamic_step", "dynamic.step"),
        ("leak_walk_radius", "leak.walk_radius"),
        ("leak_join", "leak.join"),
        ("leak_max_gap", "leak.max_gap"),
        ("leak_min_wall_share", "leak.min_wall_share"),
        ("leak_wall_reach", "leak.wall_reach"),
        ("lintel_reach", "lintel.reach"),
        ("lintel_drop", "lintel.drop"),
        ("lintel_min_span", "lintel.min_span"),
        ("lintel_max_depth", "lintel.max_depth"),
    ];
}

/// Dynamic objects ([`dynamic`](super::dynamic), `[walkable.dynamic]`, thesis §5.2.1): voxels seen only briefly by passes that saw them empty are a moving object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DynamicParams {
    /// Longest time a voxel of a moving object is seen, s (§5.2.1).
    /// Default 3.0 (§5.2.1).
    pub span: f64,
    /// Time gap that makes two passes of the scanner "different", s (§5.2.1).
    /// Default 10.0 (§5.2.1).
    pub gap: f64,
    /// Distance within which a pass of the scanner sees a voxel, m.
    /// Default 6.0 (set by hand: well inside the scanner's 30 m range, §5.1.2).
    pub range: f64,
    /// Spacing of the walk's positions from which the line of sight to a
    /// possibly moving object is tested, m ([`dynamic`](super::dynamic)).
    /// Default 0.25 (a quarter stride: nearby positions see the same things).
    pub step: f64,
    /// Whether the test runs. Default true. A scan made from stations
    /// turns it off ([`crate::stations`]): a station sees each place from
    /// one position, sparsely far from it, so another station that returned
    /// no point from a voxel one station saw did not see it empty (measured on
    /// the real apartment of 16 stations: with the test, 839 of its 7,662
    /// floor voxels were taken for moving objects; without, 5 of its 6 rooms
    /// are spaces instead of 3, IoU 0.677 instead of 0.528).
    pub enabled: bool,
}

impl Default for DynamicParams {
    fn default() -> Self {
        Self {
            span: 3.0,
            gap: 10.0,
            range: 6.0,
            step: 0.25,
            enabled: true,
        }
    }
}

/// How far below the scanner the floor seeds are looked for (`[walkable.seed]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SeedParams {
    /// Nearest the floor may be below the scanner, m (hand-held: 1.2–1.5 m).
    /// Default 0.6 (set by hand, below any scanner height).
    pub min: f64,
    /// Farthest the floor may be below the scanner, m.
    /// Default 2.0 (above any scanner height).
    pub max: f64,
}

impl Default for SeedParams {
    fn default() -> Self {
        Self {
            min: 0.6,
            max: 2.0,
        }
    }
}
