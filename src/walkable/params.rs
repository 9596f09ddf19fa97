//! Parameters of the walkable-space stage ([`super`]), with their defaults
//! and range checks.

use serde::{Deserialize, Serialize};

use crate::params::{ParamError, check_nonneg, check_range};

/// Parameters of the walkable-space stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WalkableParams {
    /// Nearest the floor may be below the scanner, m (hand-held: 1.2–1.5 m).
    /// Default 0.6 (set by hand, below any scanner height).
    pub seed_min: f64,
    /// Farthest the floor may be below the scanner, m.
    /// Default 2.0 (above any scanner height).
    pub seed_max: f64,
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
    /// Stair or slope ends of several passes closer than this are one end, m
    /// ([`stair_ends()`](crate::graph::stair_ends()); a flight is at least 0.9 m wide, passes up and down
    /// it end within a stride of each other).
    /// Default 1.0.
    pub stair_end_merge: f64,
    /// How far beyond a stair or slope end, in m of horizontal walk, its
    /// approach point lies on the floor ([`stair_ends()`](crate::graph::stair_ends()); about one stride).
    /// Default 0.5.
    pub stair_approach: f64,
    /// Floor height under a stair end with no floor voxel found, m below the
    /// scanner ([`stair_ends()`](crate::graph::stair_ends()); a hand-held scanner is carried 1.2–1.5 m up).
    /// Default 1.3.
    pub stair_floor_fallback: f64,
    /// Longest time a voxel of a moving object is seen, s (§5.2.1).
    /// Default 3.0 (§5.2.1).
    pub dynamic_span: f64,
    /// Time gap that makes two passes of the scanner "different", s (§5.2.1).
    /// Default 10.0 (§5.2.1).
    pub dynamic_gap: f64,
    /// Distance within which a pass of the scanner sees a voxel, m.
    /// Default 6.0 (set by hand: well inside the scanner's 30 m range, §5.1.2).
    pub dynamic_range: f64,
    /// Spacing of the walk's positions from which the line of sight to a
    /// possibly moving object is tested, m ([`dynamic`](super::dynamic)).
    /// Default 0.25 (a quarter stride: nearby positions see the same things).
    pub dynamic_step: f64,
    /// Smallest cluster kept as its own space, m².
    /// Default 0.6 (set by hand: under the smallest toilet).
    pub min_cluster_area: f64,
    /// Half-width of the walked band that a leak cut may not cross, m (the
    /// walker's path; [`leaks`](crate::leaks)).
    /// Default 0.2 (a walker's half width).
    pub leak_walk_radius: f64,
    /// Runs of the walk in one cluster closer than this over its floor are
    /// one walked region, m ([`leaks`](crate::leaks)).
    /// Default 0.6 (a stride).
    pub leak_join: f64,
    /// Widest unwalked gap between two walked regions that is cut as a wall
    /// gap, m: the widest glass pane or unwalked doorway (doors here are
    /// 0.8–1.6 m, [`crate::doors::DoorParams::max_width`]); a wider cross-section is one open
    /// space entered twice ([`leaks`](crate::leaks)).
    /// Default 1.8 (`doors.max_width`).
    pub leak_max_gap: f64,
    /// Share of a leak cut's voxels that must lie under a wall sheet (a
    /// lintel or head over the gap) for the cut to be made ([`leaks`](crate::leaks)).
    /// Default 0.5 (set by hand).
    pub leak_min_wall_share: f64,
    /// How far in xy from a cut voxel that wall sheet may be, m (half the
    /// thickest wall: the sheet is the wall's middle, the cut may run along a face).
    /// Default 0.25 (half a 50 cm wall).
    pub leak_wall_reach: f64,
    /// Highest a ceiling or lintel is looked for above a floor, m
    /// ([`lintels`](crate::leaks::lintels); above it a column has no ceiling).
    /// Default 4.0 (a storey of the scenes and of office buildings is 2.6–3.6 m).
    pub lintel_reach: f64,
    /// How far at least a lintel's underside lies below its space's ceiling,
    /// m ([`lintels`](crate::leaks::lintels)). Default 0.3 (doors here are 2.0–2.2 m high under
    /// ceilings of 2.6 m and more; a ceiling's own noise is one or two voxels).
    pub lintel_drop: f64,
    /// Shortest head over an unwalked doorway, m ([`lintels`](crate::leaks::lintels); a lamp or a
    /// sprinkler is shorter). Default 0.5 (the narrowest door, `doors.min_width`).
    pub lintel_min_span: f64,
    /// Deepest head over an unwalked doorway across the opening, m
    /// ([`lintels`](crate::leaks::lintels); a lowered ceiling is deeper). Default 0.6 (a thick wall with its frames).
    pub lintel_max_depth: f64,
}

impl Default for WalkableParams {
    fn default() -> Self {
        Self {
            seed_min: 0.6,
            seed_max: 2.0,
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
            stair_end_merge: 1.0,
            stair_approach: 0.5,
            stair_floor_fallback: 1.3,
            dynamic_span: 3.0,
            dynamic_gap: 10.0,
            dynamic_range: 6.0,
            dynamic_step: 0.25,
            min_cluster_area: 0.6,
            leak_walk_radius: 0.2,
            leak_join: 0.6,
            leak_max_gap: 1.8,
            leak_min_wall_share: 0.5,
            leak_wall_reach: 0.25,
            lintel_reach: 4.0,
            lintel_drop: 0.3,
            lintel_min_span: 0.5,
            lintel_max_depth: 0.6,
        }
    }
}

impl WalkableParams {
    /// Check ranges and cross-field rules.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("walkable.seed_min", self.seed_min, 0.0, 5.0)?;
        check_range("walkable.seed_max", self.seed_max, self.seed_min, 10.0)?;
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
        check_nonneg("walkable.stair_end_merge", self.stair_end_merge, 10.0)?;
        check_nonneg("walkable.stair_approach", self.stair_approach, 10.0)?;
        check_range("walkable.stair_floor_fallback", self.stair_floor_fallback, 0.0, 10.0)?;
        check_range("walkable.dynamic_span", self.dynamic_span, 0.0, 1e6)?;
        check_range("walkable.dynamic_gap", self.dynamic_gap, 0.0, 1e6)?;
        check_range("walkable.dynamic_range", self.dynamic_range, 0.0, 100.0)?;
        check_range("walkable.dynamic_step", self.dynamic_step, 0.01, 10.0)?;
        check_range("walkable.min_cluster_area", self.min_cluster_area, 0.0, 1e6)?;
        check_range("walkable.leak_walk_radius", self.leak_walk_radius, 0.0, 2.0)?;
        check_range("walkable.leak_join", self.leak_join, 0.0, 10.0)?;
        check_range("walkable.leak_max_gap", self.leak_max_gap, 0.0, 20.0)?;
        check_range("walkable.leak_min_wall_share", self.leak_min_wall_share, 0.0, 1.0)?;
        check_range("walkable.leak_wall_reach", self.leak_wall_reach, 0.0, 2.0)?;
        check_range("walkable.lintel_reach", self.lintel_reach, self.headroom, 20.0)?;
        check_range("walkable.lintel_drop", self.lintel_drop, 0.0, 5.0)?;
        check_range("walkable.lintel_min_span", self.lintel_min_span, 0.0, self.leak_max_gap)?;
        check_range("walkable.lintel_max_depth", self.lintel_max_depth, 0.0, 5.0)?;
        Ok(())
    }
}
