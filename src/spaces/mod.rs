//! Spaces: clusters, α-shape floor polygons, space nodes and the connectivity graph (thesis §4.3).
//!
//! The geometry half of the stage (this module's algorithm files take slices
//! and return values; no I/O):
//!
//! | file | algorithm | thesis |
//! |---|---|---|
//! | [`alpha`] | α-shape of a space's floor voxel centres, automatic α, Douglas-Peucker, half-voxel offset | §2.3, §4.3.3, §5.2.5 |
//! | [`faces`] | each edge along a wall moved onto the wall's face seen in the points | beyond §4.3.3, §7.4 |
//! | [`pole`](mod@pole) | pole of inaccessibility: the space node (never the centroid) | §4.3.2, Figure 4.13 |
//! | [`partition`](mod@partition) | adjacent spaces made non-overlapping and meeting at their doors | §4.3.3, §7.4 |
//!
//! # Example
//! ```
//! use indoorload::spaces::{alpha::alpha_shape, pole::pole, SpaceParams};
//! // a 3 m x 2 m room of 0.1 m voxels (centres at 0.05, 0.15, ...)
//! let h = 0.1;
//! let pts: Vec<[f64; 2]> = (0..30)
//!     .flat_map(|i| (0..20).map(move |j| [(i as f64 + 0.5) * h, (j as f64 + 0.5) * h]))
//!     .collect();
//! let params = SpaceParams::default();
//! let shape = alpha_shape(&pts, h, &params).unwrap();
//! use geo::Area;
//! assert!((shape.polygon.unsigned_area() - 6.0).abs() < 0.01);
//! let pole = pole(&shape.polygon, 0.01).unwrap();
//! // every point of the segment x in [1, 2], y = 1 is 1 m from the walls
//! assert!((pole.point[1] - 1.0).abs() < 0.02 && (pole.distance - 1.0).abs() < 0.02);
//! ```

use serde::{Deserialize, Serialize};

pub(crate) use crate::params::check_nonneg;
use crate::params::{LegacyKeys, ParamError, check_count, check_range};

pub mod alpha;
pub mod classify;
pub mod faces;
pub mod footprint;
pub mod partition;
pub mod pole;

pub use alpha::{AlphaError, AlphaShape, alpha_shape};
pub use partition::{partition, partition_by_level, partition_with};
pub use pole::{Pole, pole, pole_of_inaccessibility};

/// How far past its marked frame (`doors.frame.depth`) a door looks for the
/// walkable voxels of its two spaces (`indoor.assign_door_spaces`), m: the
/// frame's own voxels carry no cluster, so the reach must pass it.
pub const DOOR_SPACE_REACH_PAST_FRAME: f64 = 0.4;

/// How far past its marked frame a door looks for a side's space when
/// nothing walkable lies within [`DOOR_SPACE_REACH_PAST_FRAME`] on that side
/// (`indoor.assign_door_spaces`'s `far_reach`), m: a doorway as deep as a
/// short passage (the real apartment's room 10: 0.75 m) whose floor no
/// station saw, and the floor beyond it.
pub const DOOR_SPACE_FAR_REACH_PAST_FRAME: f64 = 1.2;

/// Floor polygon of one space: [`alpha_shape`] of its floor-voxel centres with
/// α chosen automatically from the voxel size (unless fixed), holes above
/// `min_hole_area` kept, Douglas-Peucker simplified and offset to the voxel
/// footprint.
///
/// # Parameters
/// - `cells`: floor voxel centres `[x, y]` (world coordinates) of one space.
/// - `voxel_size`: voxel edge, metres.
/// - `params`: see [`SpaceParams`].
///
/// # Returns
/// Exteriors counter-clockwise, holes clockwise; [`alpha_shape`] also returns
/// the α used.
pub fn floor_polygon(
    cells: &[[f64; 2]],
    voxel_size: f64,
    params: &SpaceParams,
) -> Result<geo::MultiPolygon<f64>, AlphaError> {
    alpha_shape(cells, voxel_size, params).map(|s| s.polygon)
}

/// Parameters of the space geometry stage (thesis §2.3, §4.3.3, §5.2.5).
///
/// The thesis gives α = 10 and a Douglas-Peucker tolerance of 3 without units
/// (§5.2.5, §5.2.6). They cannot be metres: a circumradius of 10 m would give
/// the convex hull of a whole storey, and a 3 m tolerance would erase a 2 m
/// wide corridor, while the thesis reports that tolerance 4 (not 3) is what
/// removes the medial-axis branch in an L-turn. Its voxel octree works in
/// voxel units (§5.2.1, 7 cm voxels), so we read them as voxels: α ≈ 0.7 m,
/// tolerance ≈ 0.21 m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpaceParams {
    /// The α of each space's α-shape (`[spaces.alpha]`).
    pub alpha: AlphaParams,
    /// Holes (columns, furniture footprints) smaller than this many m² are
    /// filled, and α is raised while they exist. A 3 × 3 voxel dropout is
    /// 0.044 m²; 0.1 m² (a 0.32 m square column) is the smallest obstacle a
    /// 7 cm grid with dropouts can tell from missing voxels.
    pub min_hole_area: f64,
    /// Parts smaller than this many m² are dropped (noise specks, floor seen
    /// through an opening): smaller than a wheelchair footprint (0.7 × 1.2 m),
    /// so nobody can use it as a place.
    pub min_component_area: f64,
    /// Douglas-Peucker tolerance in metres applied to the α-shape (thesis
    /// §2.3.2, §5.2.6: filtering value 3 read as 3 voxels = 0.21 m; it keeps
    /// the L-turn and removes noise).
    pub simplify_tolerance: f64,
    /// Outward offset of the polygon in voxels. Voxel centres lie half a voxel
    /// inside the footprint of the voxels, so the α-shape of the centres is the
    /// footprint eroded by half a voxel; offsetting by 0.5 restores the
    /// footprint's outer edge (exact for axis-parallel walls).
    pub boundary_offset_voxels: f64,
    /// How the doors meet and count for their spaces (`[spaces.door]`).
    pub door: DoorSpaceParams,
    /// Farthest the footprint grows beyond a space's walkable voxels (under
    /// furniture, along the walls), m ([`footprint`]; a cabinet or desk is up
    /// to 0.9 m deep).
    pub fill_distance: f64,
    /// The wall test of a column (`[spaces.wall]`).
    pub wall: WallTestParams,
    /// Raised columns: sills and furniture tops with no floor seen under them (`[spaces.raised]`).
    pub raised: RaisedParams,
    /// Footprints pushed out to the walls they face (`[spaces.snap]`).
    pub snap: SnapParams,
    /// Outline edges moved onto the wall faces (`[spaces.face]`).
    pub face: FaceParams,
    /// Highest point above the floor that makes a column *inside*, m: the
    /// floor, furniture or the ceiling seen over a column says it is in the
    /// room even where the floor itself was hidden or too sparse to be
    /// walkable (storey heights are 2.4–3.5 m; outside the building, or in a
    /// wall's hollow core, nothing is seen that low).
    pub inside_high: f64,
    /// Floors closer in height than this are one level, m: their spaces
    /// share walls and are made non-overlapping together (a floor is level
    /// to a voxel; a raised stage is 0.3 m up).
    pub level_gap: f64,
    /// What makes a floor space a corridor (`[spaces.corridor]`).
    pub corridor: CorridorParams,
    /// A floor space larger than this is a hall, m² ([`classify::kind_of`];
    /// the largest room of an office floor, 80 m²).
    pub hall_min_area: f64,
    /// A room of at most this floor area that a stair end leads to is the
    /// stair's vestibule, an IndoorGML TransitionSpace, m²
    /// (`indoor.mark_transition_spaces`; a stair lobby of 2.5 × 4 m).
    pub vestibule_max_area: f64,
    /// The clear height of each space (`[spaces.ceiling]`).
    pub ceiling: CeilingParams,
}

impl Default for SpaceParams {
    fn default() -> Self {
        Self {
            alpha: AlphaParams::default(),
            min_hole_area: 0.1,
            min_component_area: 0.5,
            simplify_tolerance: 0.21,
            boundary_offset_voxels: 0.5,
            door: DoorSpaceParams::default(),
            fill_distance: 1.0,
            wall: WallTestParams::default(),
            raised: RaisedParams::default(),
            snap: SnapParams::default(),
            face: FaceParams::default(),
            inside_high: 3.5,
            level_gap: 0.6,
            corridor: CorridorParams::default(),
            hall_min_area: 80.0,
            vestibule_max_area: 10.0,
            ceiling: CeilingParams::default(),
        }
    }
}

impl SpaceParams {
    /// Range and cross-field checks.
    pub fn validate(&self) -> Result<(), ParamError> {
        if let Some(a) = self.alpha.fixed {
            check_range("spaces.alpha.fixed", a, 0.0, 100.0)?;
        }
        check_range("spaces.alpha.min_voxels", self.alpha.min_voxels, 0.0, 100.0)?;
        if self.alpha.min_voxels <= std::f64::consts::FRAC_1_SQRT_2 {
            return Err(ParamError::new(
                "spaces.alpha.min_voxels",
                self.alpha.min_voxels,
                "must exceed 1/sqrt(2) = 0.707, the circumradius of a grid square, or a full grid is not covered",
            ));
        }
        check_range("spaces.alpha.max_voxels", self.alpha.max_voxels, 0.0, 100.0)?;
        if self.alpha.max_voxels < self.alpha.min_voxels {
            return Err(ParamError::new(
                "spaces.alpha.max_voxels",
                self.alpha.max_voxels,
                "must be at least spaces.alpha.min_voxels",
            ));
        }
        check_range("spaces.alpha.step", self.alpha.step, 1.0, 10.0)?;
        check_nonneg("spaces.min_hole_area", self.min_hole_area, 1e6)?;
        check_nonneg("spaces.min_component_area", self.min_component_area, 1e6)?;
        check_nonneg("spaces.simplify_tolerance", self.simplify_tolerance, 10.0)?;
        check_nonneg("spaces.boundary_offset_voxels", self.boundary_offset_voxels, 5.0)?;
        check_range("spaces.door.width", self.door.width, 0.0, 20.0)?;
        check_nonneg("spaces.door.max_gap", self.door.max_gap, 10.0)?;
        check_nonneg("spaces.fill_distance", self.fill_distance, 10.0)?;
        check_nonneg("spaces.snap.reach", self.snap.reach, 10.0)?;
        check_nonneg("spaces.snap.gap", self.snap.gap, 2.0)?;
        check_nonneg("spaces.snap.unseen_share", self.snap.unseen_share, 1.0)?;
        check_count("spaces.snap.passes", self.snap.passes as usize, 0, 100)?;
        check_nonneg("spaces.face.reach", self.face.reach, 1.0)?;
        check_nonneg("spaces.face.inside", self.face.inside, 1.0)?;
        check_nonneg("spaces.face.min_length", self.face.min_length, 10.0)?;
        check_range("spaces.face.min_cover", self.face.min_cover, 0.0, 1.0)?;
        check_nonneg("spaces.wall.low", self.wall.low, 5.0)?;
        check_range("spaces.wall.high", self.wall.high, self.wall.low, 5.0)?;
        check_range("spaces.wall.fill", self.wall.fill, 0.0, 1.0)?;
        check_range("spaces.inside_high", self.inside_high, self.wall.high, 20.0)?;
        check_nonneg("spaces.raised.low", self.raised.low, 5.0)?;
        check_range("spaces.raised.high", self.raised.high, self.raised.low, self.inside_high)?;
        check_nonneg("spaces.level_gap", self.level_gap, 10.0)?;
        check_range("spaces.corridor.min_elongation", self.corridor.min_elongation, 0.0, 1000.0)?;
        check_count("spaces.corridor.min_doors", self.corridor.min_doors, 0, 1000)?;
        check_nonneg("spaces.hall_min_area", self.hall_min_area, 1e6)?;
        check_nonneg("spaces.vestibule_max_area", self.vestibule_max_area, 1e6)?;
        check_nonneg("spaces.door.reach", self.door.reach, 10.0)?;
        check_nonneg("spaces.door.height_tolerance", self.door.height_tolerance, 10.0)?;
        check_range("spaces.ceiling.min", self.ceiling.min, 0.0, 20.0)?;
        check_range("spaces.ceiling.max", self.ceiling.max, self.ceiling.min, 50.0)?;
        check_count("spaces.ceiling.sample_every", self.ceiling.sample_every, 1, 1000)
    }

    /// The footprint rule ([`footprint::FillRule`]) on a grid of `voxel` metres.
    pub fn fill_rule(&self, voxel: f64) -> footprint::FillRule {
        let v = |m: f64| (m / voxel).round() as i32;
        footprint::FillRule {
            wall_low: v(self.wall.low),
            wall_high: v(self.wall.high),
            wall_fill: self.wall.fill,
            inside_high: v(self.inside_high),
            raised_low: v(self.raised.low),
            raised_high: v(self.raised.high),
            max_steps: (self.fill_distance / voxel).round() as u32,
            level_gap: v(self.level_gap).max(1),
            snap_steps: (self.snap.reach / voxel).round() as u32,
            snap_gap: (self.snap.gap / voxel).round() as u32,
            snap_unseen_share: self.snap.unseen_share,
            snap_passes: self.snap.passes,
        }
    }

    /// The wall-face rule ([`faces::FaceRule`]); `bin` is the thinned
    /// cloud's cell. The wall points are those of the wall test's heights
    /// (`wall.low` to `wall.high`: over desks, under door heads).
    pub fn face_rule(&self, bin: f64) -> faces::FaceRule {
        faces::FaceRule {
            reach: self.face.reach,
            inside: self.face.inside,
            min_length: self.face.min_length,
            min_cover: self.face.min_cover,
            low: self.wall.low,
            high: self.wall.high,
            bin,
        }
    }
}

impl LegacyKeys for SpaceParams {
    /// `pole_precision` was validated but never used (the space node's pole
    /// is searched to half a voxel, a subspace's to 1 cm); params stored
    /// before it was removed still carry it, and it is read and ignored.
    const IGNORED: &'static [&'static str] = &["pole_precision"];
    const MOVED: &'static [(&'static str, &'static str)] = &[
        ("door_width", "door.width"),
        ("door_max_gap", "door.max_gap"),
        ("door_reach", "door.reach"),
        ("door_height_tolerance", "door.height_tolerance"),
        ("wall_low", "wall.low"),
        ("wall_high", "wall.high"),
        ("wall_fill", "wall.fill"),
        ("corridor_min_elongation", "corridor.min_elongation"),
        ("corridor_min_doors", "corridor.min_doors"),
        ("alpha", "alpha.fixed"),
        ("alpha_min_voxels", "alpha.min_voxels"),
        ("alpha_max_voxels", "alpha.max_voxels"),
        ("alpha_step", "alpha.step"),
        ("snap_reach", "snap.reach"),
        ("snap_gap", "snap.gap"),
        ("snap_passes", "snap.passes"),
        ("face_reach", "face.reach"),
        ("face_inside", "face.inside"),
        ("face_min_length", "face.min_length"),
        ("face_min_cover", "face.min_cover"),
        ("ceiling_min", "ceiling.min"),
        ("ceiling_max", "ceiling.max"),
        ("ceiling_sample_every", "ceiling.sample_every"),
    ];
}

/// The α of each space's α-shape ([`alpha`](mod@alpha), `[spaces.alpha]`; thesis §2.3, §5.2.5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AlphaParams {
    /// Fixed α in metres (circumradius limit). `None` (the default) chooses α
    /// per space: the smallest value on a geometric ladder from
    /// `min_voxels` to `max_voxels` that leaves no hole smaller
    /// than `min_hole_area` and no more significant parts than at the top of
    /// the ladder (the thesis could not find one α for all spaces, §7.1, §7.4).
    pub fixed: Option<f64>,
    /// Bottom of the automatic α ladder, in voxels. A full voxel grid has
    /// Delaunay triangles of circumradius 1/√2 ≈ 0.707 voxel, so anything
    /// above that covers a gap-free footprint; 0.75 leaves margin for rounding.
    pub min_voxels: f64,
    /// Top of the automatic α ladder, in voxels. The thesis' α = 5 (§5.2.5,
    /// Figure 5.20: "very sharp around corners") bridges gaps up to 2α = 0.7 m,
    /// less than a door's width, so two parts of a floor a doorway apart are
    /// never glued; its α = 10 (chosen for one corridor) bridges 1.4 m.
    pub max_voxels: f64,
    /// Ratio between consecutive α values of the ladder (10 steps from 0.75 to 5).
    pub step: f64,
}

impl Default for AlphaParams {
    fn default() -> Self {
        Self {
            fixed: None,
            min_voxels: 0.75,
            max_voxels: 5.0,
            step: 1.25,
        }
    }
}

/// Footprints pushed out to the walls they face ([`footprint::snap_to_walls`], `[spaces.snap]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SnapParams {
    /// Farthest a space's footprint is pushed out to a wall it faces, m
    /// ([`footprint::snap_to_walls`]: only where a wall closes the ray;
    /// 0 turns it off).
    pub reach: f64,
    /// Widest run of columns with no points that a ray of
    /// [`footprint::snap_to_walls`] crosses, m (holes in a sparse scan; a
    /// wall's hollow is behind its seen face, the outside is wider).
    pub gap: f64,
    /// Largest share of empty columns (nothing seen from the floor to
    /// `inside_high`, not even a moving object) among those a ray of
    /// [`footprint::snap_to_walls`] takes (default 0.5): a sparsely seen floor
    /// has holes among columns that saw the floor, furniture or the ceiling; a
    /// ray that is more empty than seen runs through a closed shaft or
    /// cupboard, of which a few points of its top or walls were seen.
    pub unseen_share: f64,
    /// Passes of [`footprint::snap_to_walls`]: each casts its rays from the
    /// columns the last one added, so a strip filled along one wall reaches
    /// the corners beside it (default 3, set by hand: a room's corner needs 2).
    pub passes: u32,
}

impl Default for SnapParams {
    fn default() -> Self {
        Self {
            reach: 2.0,
            gap: 0.3,
            unseen_share: 0.5,
            passes: 3,
        }
    }
}

/// Outline edges moved onto the faces of their walls ([`faces`], `[spaces.face]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FaceParams {
    /// Farthest outside a space's outline edge the points of the wall it
    /// runs along are looked for, m ([`faces`]). Default 0.1: the face lies
    /// in the column beyond the edge (a voxel of 7 cm) plus the points' noise.
    /// 0 turns the step off.
    pub reach: f64,
    /// Farthest inside the edge they are looked for, m ([`faces`]). Default
    /// 0.05: the wall's noise reaches back over the edge.
    pub inside: f64,
    /// Shortest edge moved onto its wall's face, m ([`faces`]). Default 0.3:
    /// an edge shorter than the Douglas-Peucker tolerance and the two
    /// `reach` trims at its ends is a corner's bevel.
    pub min_length: f64,
    /// Share of an edge's length the wall's points must cover for it to
    /// move ([`faces`]). Default 0.5 (set by hand: a wall with a door in it
    /// still moves, an edge across an opening with a jamb beside it does not).
    pub min_cover: f64,
}

impl Default for FaceParams {
    fn default() -> Self {
        Self {
            reach: 0.1,
            inside: 0.05,
            min_length: 0.3,
            min_cover: 0.5,
        }
    }
}

/// The clear height of each space ([`classify::clear_height`], `[spaces.ceiling]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CeilingParams {
    /// Lowest height above the floor at which an occupied voxel is the
    /// ceiling, m ([`classify::clear_height`]).
    /// Default 1.5 (set by hand: under it are furniture and people, over it
    /// lamps, which the median ignores).
    pub min: f64,
    /// Highest height above the floor searched for the ceiling, m
    /// ([`classify::clear_height`]).
    /// Default 8.0 (set by hand, above the highest hall of the test buildings).
    pub max: f64,
    /// Every how many-th floor voxel of a space, in `(i, j, k)` order, is a
    /// column of the clear-height median ([`classify::clear_height`]).
    /// Default 7 (set by hand, for speed: one floor voxel in seven is about
    /// 29 columns a square metre at 7 cm voxels).
    pub sample_every: usize,
}

impl Default for CeilingParams {
    fn default() -> Self {
        Self {
            min: 1.5,
            max: 8.0,
            sample_every: 7,
        }
    }
}

/// How the doors meet their spaces' polygons and count for their kinds (`[spaces.door]`; [`partition()`], [`classify::doors_of`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DoorSpaceParams {
    /// Door width in metres used when a door's width was not measured (a
    /// standard 0.93 m leaf gives about 0.85-0.9 m clear width).
    pub width: f64,
    /// Largest gap in metres between a door line and a space's polygon that
    /// [`partition()`] closes by extending the polygon (the wall thickness plus
    /// the door voxels removed around the opening; interior walls are
    /// 0.1-0.3 m).
    pub max_gap: f64,
    /// A door counts for a space's kind when it is within this distance of
    /// the space's polygon, m ([`classify::doors_of`]; a wall's thickness
    /// plus the door voxels cut away around the opening).
    pub reach: f64,
    /// … and its height within this of the space's floor, m ([`classify::doors_of`];
    /// the storey gap, `storeys.gap`).
    pub height_tolerance: f64,
}

impl Default for DoorSpaceParams {
    fn default() -> Self {
        Self {
            width: 0.9,
            max_gap: 0.6,
            reach: 0.6,
            height_tolerance: 0.6,
        }
    }
}

/// The wall test of a column ([`footprint`], [`faces`]; `[spaces.wall]`): the share of its voxels filled over the desks and under the door heads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WallTestParams {
    /// Lowest height above the floor of the wall test, m (over desks and
    /// table tops, which are 0.7–0.8 m).
    pub low: f64,
    /// Highest height of the wall test, m (under door heads and lamps).
    pub high: f64,
    /// Share of the voxels from `low` to `high` that makes a
    /// column a wall (a wall or door leaf fills all of them, a chair or a
    /// table none).
    pub fill: f64,
}

impl Default for WallTestParams {
    fn default() -> Self {
        Self {
            low: 0.5,
            high: 1.8,
            fill: 0.5,
        }
    }
}

/// Raised columns ([`footprint`], `[spaces.raised]`): a column whose lowest
/// point seen is a top between `low` and `high` above the floor, with no floor
/// seen under it and two of its four neighbours alike, is a window sill or a
/// cabinet's top. The scanner saw its top
/// and not the floor, so whether it stands in the room or in a window bay
/// beyond the wall line is not known from the column: the growth does not take
/// it, and a ray to a wall does (under a cabinet against a wall), and no ray
/// starts from it (a ray along a sill would take the bay to its end walls).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RaisedParams {
    /// Lowest top of a raised column above the floor, m: over skirting,
    /// thresholds and floor noise (a voxel or two), under the lowest sill or
    /// low cabinet (0.4–0.5 m).
    pub low: f64,
    /// Highest top of a raised column above the floor, m: window sills and
    /// counters are 0.6–1.1 m; a column seen only higher up (a high shelf, the
    /// ceiling) is inside as before.
    pub high: f64,
}

impl Default for RaisedParams {
    fn default() -> Self {
        Self { low: 0.3, high: 1.2 }
    }
}

/// What makes a floor space a corridor ([`classify::kind_of`], `[spaces.corridor]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CorridorParams {
    /// A floor space at least this many times as long as wide (its minimum
    /// rotated rectangle) is a corridor when it also has
    /// `min_doors` doors ([`classify::kind_of`]; §4.3.3 calls a
    /// corridor long, narrow and joining several rooms without a figure; 3
    /// separates 1.5–2 m wide corridors from rooms of the test buildings).
    pub min_elongation: f64,
    /// Doors a long, narrow space needs to be a corridor ([`classify::kind_of`]; a
    /// dead-end alcove with one door is a room).
    pub min_doors: usize,
}

impl Default for CorridorParams {
    fn default() -> Self {
        Self {
            min_elongation: 3.0,
            min_doors: 2,
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn defaults_validate_and_bad_values_are_named() {
        SpaceParams::default().validate().unwrap();
        let p = SpaceParams { alpha: AlphaParams { min_voxels: 0.7, ..Default::default() }, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().param, "spaces.alpha.min_voxels");
        let p = SpaceParams { alpha: AlphaParams { max_voxels: 0.72, min_voxels: 0.8, ..Default::default() }, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().param, "spaces.alpha.max_voxels");
        let p = SpaceParams { alpha: AlphaParams { fixed: Some(-1.0), ..Default::default() }, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().param, "spaces.alpha.fixed");
    }

    #[test]
    fn toml_overrides_and_rejects_unknown_keys() {
        let p: SpaceParams = toml::from_str("min_hole_area = 0.5\n[alpha]\nfixed = 0.3\n").unwrap();
        assert_eq!(p.alpha.fixed, Some(0.3));
        assert_eq!(p.min_hole_area, 0.5);
        assert_eq!(p.simplify_tolerance, SpaceParams::default().simplify_tolerance);
        assert!(toml::from_str::<SpaceParams>("alfa = 0.3\n").is_err());
    }
}
