//! Parameters of the walk planned between stations (`[stations]` in params.toml).

use serde::{Deserialize, Serialize};

use crate::params::{ParamError, check_count, check_range};

/// Parameters of station scans: registration check, floor, walk, timeline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StationParams {
    /// Cell of the registration check's occupancy grid, m.
    /// Default 0.1 (registered scans of one wall fall in the same 10 cm cells).
    pub overlap_cell: f64,
    /// Least share of a station's occupied cells that another station also
    /// occupies, for it to count as registered with them.
    /// Default 0.05 (neighbouring stations of a building share a fifth to a
    /// half of their cells; a scan of another place shares almost none).
    pub min_overlap: f64,
    /// Two stations closer than this are at one origin, m.
    /// Default 0.01 (a scanner is not set up twice within a centimetre).
    pub same_origin: f64,
    /// Radius around a station searched for its floor, m. Default 3.0.
    pub floor_radius: f64,
    /// Least drop from the scanner's origin to the floor, m.
    /// Default 0.3 (a scanner on a tripod stands 1.0–2.0 m high; low setups too).
    pub floor_min_drop: f64,
    /// Largest drop from the scanner's origin to the floor, m. Default 2.5.
    pub floor_max_drop: f64,
    /// Height bin of the floor search, m. Default 0.02.
    pub floor_bin: f64,
    /// Share of the fullest bin that a lower bin needs to be the floor.
    /// Default 0.3 (the floor is the lowest level surface, a table top below the
    /// scanner can hold more points than the floor far away).
    pub floor_share: f64,
    /// Plan grid cell of the walk, m. Default 0.05.
    pub cell: f64,
    /// A point within this height of its station's floor is seen floor, m.
    /// Default 0.06 (range noise of a static scanner at grazing angles).
    pub floor_band: f64,
    /// Lowest height above the floor of an obstacle, m.
    /// Default 0.3 (thresholds, rugs, skirting and the range noise of a floor
    /// seen at grazing angles are stepped over; walls and furniture reach higher).
    pub obstacle_min: f64,
    /// Highest height above the floor of an obstacle, m.
    /// Default 1.9 (door heads, 2.0 m and up, are walked under).
    pub obstacle_max: f64,
    /// Points in a cell and its 8 neighbours for the cell (holding one) to be
    /// an obstacle. Default 3 (a lone mixed pixel or two in a door opening do
    /// not close it; a wall seen sparsely, a point every other cell, still stands).
    pub obstacle_points: u32,
    /// A cell that rays pass through, at obstacle height, more than this many
    /// times as often as they end in it, is free: what a station saw there
    /// was not there for the others (mixed pixels floating between a door
    /// frame and the room behind it, a person walking by). Default 4.
    pub see_through: f64,
    /// Around a station's origin, what stands lower than `tripod_height` is
    /// a tripod and its operator, m: no obstacle for the walk, and left out
    /// of the cloud (a traverse's tripods are seen by the other stations too).
    /// Default 0.7 (a tripod's legs spread 0.5–0.6 m).
    pub tripod_radius: f64,
    /// Height above the floor an obstacle near a station must reach, m. Default 1.2.
    pub tripod_height: f64,
    /// Half the walker's width: nearer than this to an obstacle is blocked, m.
    /// Default 0.15 (a person's legs and hips; a 0.7 m door leaves a 0.4 m
    /// lane, furniture 0.4 m apart can be passed).
    pub body_radius: f64,
    /// Distance from obstacles the walk prefers, m. Default 0.45.
    pub comfort: f64,
    /// Extra cost per metre at an obstacle's edge, falling to 0 at `comfort`.
    /// Default 2.0.
    pub comfort_cost: f64,
    /// Cost per metre over floor no point was seen on, against 1 over seen
    /// floor. Default 3.0 (seen floor is sparse far from a station: a cost, not a wall).
    pub unseen_cost: f64,
    /// Walk the stations as the shortest tour instead of in their order.
    pub tour: bool,
    /// Time the scanner stands at a station, s. Default 60.
    pub stand_seconds: f64,
    /// Walking speed between stations, m/s. Default 1.0.
    pub walk_speed: f64,
    /// Trajectory samples per second. Default 10.
    pub sample_rate: f64,
    /// Largest plan grid, cells (a larger area gets coarser cells). Default 16 M.
    pub max_cells: usize,
}

impl Default for StationParams {
    fn default() -> Self {
        Self {
            overlap_cell: 0.1,
            min_overlap: 0.05,
            same_origin: 0.01,
            floor_radius: 3.0,
            floor_min_drop: 0.3,
            floor_max_drop: 2.5,
            floor_bin: 0.02,
            floor_share: 0.3,
            cell: 0.05,
            floor_band: 0.06,
            obstacle_min: 0.3,
            obstacle_max: 1.9,
            obstacle_points: 3,
            see_through: 4.0,
            tripod_radius: 0.7,
            tripod_height: 1.2,
            body_radius: 0.15,
            comfort: 0.45,
            comfort_cost: 2.0,
            unseen_cost: 3.0,
            tour: false,
            stand_seconds: 60.0,
            walk_speed: 1.0,
            sample_rate: 10.0,
            max_cells: 16_000_000,
        }
    }
}

impl StationParams {
    /// Cross-field checks.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("stations.overlap_cell", self.overlap_cell, 0.0, 5.0)?;
        check_range("stations.min_overlap", self.min_overlap, 0.0, 1.0)?;
        check_range("stations.same_origin", self.same_origin, 0.0, 1.0)?;
        check_range("stations.floor_radius", self.floor_radius, 0.0, 50.0)?;
        check_range("stations.floor_min_drop", self.floor_min_drop, -0.001, 10.0)?;
        check_range("stations.floor_max_drop", self.floor_max_drop, self.floor_min_drop, 10.0)?;
        check_range("stations.floor_bin", self.floor_bin, 0.0, 0.5)?;
        check_range("stations.floor_share", self.floor_share, 0.0, 1.0)?;
        check_range("stations.cell", self.cell, 0.0, 1.0)?;
        check_range("stations.floor_band", self.floor_band, 0.0, 0.5)?;
        check_range("stations.obstacle_min", self.obstacle_min, self.floor_band - 1e-9, 5.0)?;
        check_range("stations.obstacle_max", self.obstacle_max, self.obstacle_min, 5.0)?;
        check_count("stations.obstacle_points", self.obstacle_points as usize, 1, 1000)?;
        check_range("stations.see_through", self.see_through, 0.0, 1e6)?;
        check_range("stations.tripod_radius", self.tripod_radius, -0.001, 5.0)?;
        check_range("stations.tripod_height", self.tripod_height, self.obstacle_min, self.obstacle_max)?;
        check_range("stations.body_radius", self.body_radius, 0.0, 1.0)?;
        check_range("stations.comfort", self.comfort, self.body_radius - 1e-9, 5.0)?;
        check_range("stations.comfort_cost", self.comfort_cost, -0.001, 100.0)?;
        check_range("stations.unseen_cost", self.unseen_cost, 0.999, 1000.0)?;
        check_range("stations.stand_seconds", self.stand_seconds, 0.0, 86_400.0)?;
        check_range("stations.walk_speed", self.walk_speed, 0.0, 10.0)?;
        check_range("stations.sample_rate", self.sample_rate, 0.0, 1000.0)?;
        check_count("stations.max_cells", self.max_cells, 10_000, 1_000_000_000)?;
        Ok(())
    }
}
