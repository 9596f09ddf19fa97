//! The scene description: a building in TOML (`scenes/*.toml`), documented
//! field by field in `docs/scenes.md`.
//!
//! All lengths are metres, all angles degrees, all coordinates in the scene's
//! local frame; the optional `origin` is added to every output coordinate
//! (cloud, trajectory, truth) so that scenes can sit at projected coordinates
//! such as `[85000.0, 446000.0, 0.0]` (EPSG:28992).
//!
//! Parsing is strict (`deny_unknown_fields`): a misspelt key is an error, not a
//! silently ignored default. [`SceneFile::validate`] then checks every element
//! and names the offending one, e.g. `scenes/x.toml: wall[3]: thickness must be > 0`.

use serde::Deserialize;

mod validate;

use super::SimError;
use super::geom::P2;

pub(crate) use validate::invalid;

/// A whole scene file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Free-text name.
    #[serde(default)]
    pub name: Option<String>,
    /// SRID written to truth.json (0 = local engineering CRS).
    #[serde(default)]
    pub srid: i32,
    /// Added to every output coordinate.
    #[serde(default)]
    pub origin: [f64; 3],
    /// Scanner model; every field has a ZEB-REVO-like default.
    #[serde(default)]
    pub scanner: ScannerSpec,
    /// Storeys, bottom to top.
    #[serde(rename = "storey")]
    pub storeys: Vec<StoreySpec>,
    /// Walls (2D centre-line segments with thickness and height).
    #[serde(default, rename = "wall")]
    pub walls: Vec<WallSpec>,
    /// Spaces (rooms, corridors, halls, stairs, slopes): the ground truth cells.
    #[serde(default, rename = "space")]
    pub spaces: Vec<SpaceSpec>,
    /// Staircases.
    #[serde(default, rename = "stair")]
    pub stairs: Vec<StairSpec>,
    /// Ramps.
    #[serde(default, rename = "ramp")]
    pub ramps: Vec<RampSpec>,
    /// Raised floors (solid prisms with a walkable top).
    #[serde(default, rename = "platform")]
    pub platforms: Vec<PlatformSpec>,
    /// Furniture.
    #[serde(default, rename = "furniture")]
    pub furniture: Vec<FurnitureSpec>,
    /// Hanging lamps.
    #[serde(default, rename = "lamp")]
    pub lamps: Vec<LampSpec>,
    /// People moving during the scan.
    #[serde(default, rename = "person")]
    pub people: Vec<PersonSpec>,
    /// The operator's walk.
    pub walk: WalkSpec,
}

/// The hand-held rotating-head scanner (thesis §5.1.2, GeoSLAM ZEB-REVO).
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScannerSpec {
    /// Points per second (ZEB-REVO: 43,200).
    pub points_per_second: u32,
    /// Maximum range in metres (30).
    pub range: f64,
    /// Minimum range in metres (0.3).
    pub min_range: f64,
    /// Gaussian range noise σ in metres (0.015).
    pub noise: f64,
    /// Largest slow (SLAM-like) drift in metres over the scan (0.03).
    pub drift: f64,
    /// Head rotation rate in Hz (0.5).
    pub head_rate: f64,
    /// Scan lines per second of the 2D line scanner (40).
    pub line_rate: f64,
    /// Field of view of one scan line in degrees (270).
    pub fov: f64,
    /// GPS time of the first pose, GPS week seconds (302400 = Wednesday 12:00).
    pub start_time: f64,
    /// Trajectory poses per second (100).
    pub pose_rate: f64,
    /// Amplitude of the operator's sway in metres (0.02).
    pub sway: f64,
}

impl Default for ScannerSpec {
    fn default() -> Self {
        ScannerSpec {
            points_per_second: 43_200,
            range: 30.0,
            min_range: 0.3,
            noise: 0.015,
            drift: 0.03,
            head_rate: 0.5,
            line_rate: 40.0,
            fov: 270.0,
            start_time: 302_400.0,
            pose_rate: 100.0,
            sway: 0.02,
        }
    }
}

/// One storey: a floor slab, a height to the ceiling.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoreySpec {
    /// Identifier used by the other elements.
    pub id: String,
    /// z of the walking surface (top of the floor slab).
    pub floor_z: f64,
    /// Floor to ceiling (bottom of the slab above, or of the roof).
    pub height: f64,
    /// Thickness of this storey's floor slab (0.25).
    #[serde(default = "d_slab")]
    pub slab: f64,
    /// Thickness of the roof above the top storey (0.3); ignored on other storeys.
    #[serde(default = "d_roof")]
    pub roof: f64,
    /// Outline of the floor slab (normally the outer faces of the exterior walls).
    pub footprint: Vec<P2>,
    /// Holes in the floor slab (stairwells).
    #[serde(default)]
    pub holes: Vec<Vec<P2>>,
}
fn d_slab() -> f64 {
    0.25
}
fn d_roof() -> f64 {
    0.3
}

/// A straight wall: centre line from `from` to `to`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Optional name (used in messages).
    #[serde(default)]
    pub id: Option<String>,
    /// Storey id.
    pub storey: String,
    /// Start of the centre line.
    pub from: P2,
    /// End of the centre line.
    pub to: P2,
    /// Thickness (> 0).
    pub thickness: f64,
    /// Height above the wall base (default: the storey height minus `base`).
    #[serde(default)]
    pub height: Option<f64>,
    /// Bottom of the wall above the storey floor (0).
    #[serde(default)]
    pub base: f64,
    /// Extend both ends by half the thickness so corners close (true).
    #[serde(default = "d_true")]
    pub caps: bool,
    /// Openings in this wall.
    #[serde(default, rename = "opening")]
    pub openings: Vec<OpeningSpec>,
}
fn d_true() -> bool {
    true
}

/// Kind of an opening.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OpeningKind {
    /// A doorway with wall above it.
    Lintel,
    /// A doorway up to the ceiling (no wall above).
    Full,
    /// A closed door (a leaf fills the opening).
    Closed,
    /// A glass pane: the laser passes through it and returns nothing from it.
    Glass,
}

impl OpeningKind {
    /// The truth.json spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            OpeningKind::Lintel => "lintel",
            OpeningKind::Full => "full",
            OpeningKind::Closed => "closed",
            OpeningKind::Glass => "glass",
        }
    }
    /// Whether a person can walk through it.
    pub fn passable(self) -> bool {
        matches!(self, OpeningKind::Lintel | OpeningKind::Full)
    }
}

/// An opening in a wall.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OpeningSpec {
    /// Door id in truth.json (default `d<n>`, numbered over the file).
    #[serde(default)]
    pub id: Option<String>,
    /// Distance of the opening's centre from the wall's `from` point, along the centre line.
    pub at: f64,
    /// Clear width.
    pub width: f64,
    /// Clear height above the sill (required except for `full`, which runs to the top of the wall).
    #[serde(default)]
    pub height: Option<f64>,
    /// Height of the bottom of the opening above the wall base (0). For doors this is the
    /// threshold (the floor level of the doorway); for glass the bottom of the pane.
    #[serde(default)]
    pub sill: f64,
    /// lintel, full, closed or glass.
    pub kind: OpeningKind,
    /// A door leaf (optional for lintel/full; closed doors get a closed leaf).
    #[serde(default)]
    pub leaf: Option<LeafSpec>,
    /// The two spaces it joins (default: found on either side of the wall).
    #[serde(default)]
    pub spaces: Option<Vec<String>>,
}

/// Which end of the opening a leaf hangs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Hinge {
    /// The end nearer the wall's `from`.
    #[default]
    Start,
    /// The end nearer the wall's `to`.
    End,
}

/// Which side of the wall (looking from `from` to `to`) a leaf swings into.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// Left of the wall direction.
    #[default]
    Left,
    /// Right of the wall direction.
    Right,
}

/// A door leaf: 0° = closed in the opening, 90° = perpendicular to the wall,
/// 180° = open flat against the wall face, hiding the wall behind it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LeafSpec {
    /// Opening angle in degrees, 0..=180 (90).
    #[serde(default = "d_angle")]
    pub angle: f64,
    /// start or end (start).
    #[serde(default)]
    pub hinge: Hinge,
    /// left or right (left).
    #[serde(default)]
    pub side: Side,
    /// Leaf thickness (0.04).
    #[serde(default = "d_leaf")]
    pub thickness: f64,
    /// A double door: the opening holds two leaves of half its width, this
    /// one on `hinge` and a second on the other end, swinging to the same
    /// side and opened by this angle (0 = that leaf shut). None: one leaf.
    #[serde(default)]
    pub pair: Option<f64>,
}
fn d_angle() -> f64 {
    90.0
}
fn d_leaf() -> f64 {
    0.04
}

/// Kind of a space.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpaceKindSpec {
    /// room
    Room,
    /// corridor
    Corridor,
    /// hall
    Hall,
    /// stair
    Stair,
    /// slope
    Slope,
}

impl SpaceKindSpec {
    /// The truth.json spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            SpaceKindSpec::Room => "room",
            SpaceKindSpec::Corridor => "corridor",
            SpaceKindSpec::Hall => "hall",
            SpaceKindSpec::Stair => "stair",
            SpaceKindSpec::Slope => "slope",
        }
    }
    /// Stair or slope.
    pub fn is_stairy(self) -> bool {
        matches!(self, SpaceKindSpec::Stair | SpaceKindSpec::Slope)
    }
}

/// A space; give either `outline` (on wall centre lines: each edge lying on a
/// wall's centre line is moved inwards by half that wall's thickness) or
/// `polygon` (already the inside faces).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpaceSpec {
    /// Space id in truth.json.
    pub id: String,
    /// room, corridor, hall, stair or slope.
    pub kind: SpaceKindSpec,
    /// Storey id.
    pub storey: String,
    /// Floor level above the storey floor (0; e.g. the top of a platform).
    #[serde(default)]
    pub floor: f64,
    /// Outline on wall centre lines.
    #[serde(default)]
    pub outline: Option<Vec<P2>>,
    /// Outline on the inside faces of the walls.
    #[serde(default)]
    pub polygon: Option<Vec<P2>>,
}

/// A staircase: flights of equal steps, landings between them.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StairSpec {
    /// Stair id in truth.json.
    pub id: String,
    /// Storey at the bottom.
    pub storey: String,
    /// Storey at the top.
    pub to_storey: String,
    /// Clear width of the flights.
    pub width: f64,
    /// Tread depth (0.28).
    #[serde(default = "d_run")]
    pub run: f64,
    /// Flights, bottom to top; the rise is the storey height difference over all steps.
    pub flights: Vec<FlightSpec>,
    /// Landings (polygons), one after each flight but the last, at the level that flight reaches.
    #[serde(default)]
    pub landings: Vec<Vec<P2>>,
    /// The two spaces it joins (default: found beyond the bottom and the top step).
    #[serde(default)]
    pub spaces: Option<Vec<String>>,
}
fn d_run() -> f64 {
    0.28
}

/// One straight flight.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightSpec {
    /// Centre of the foot of the first riser.
    pub start: P2,
    /// Walking direction up the flight, degrees counter-clockwise from +x.
    pub heading: f64,
    /// Number of risers.
    pub steps: u32,
}

/// A ramp: a solid wedge from `from` (bottom) to `to` (top).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RampSpec {
    /// Id in truth.json's `stairs`.
    pub id: String,
    /// Storey.
    pub storey: String,
    /// Centre of the bottom edge.
    pub from: P2,
    /// Centre of the top edge.
    pub to: P2,
    /// Width.
    pub width: f64,
    /// Height gained.
    pub rise: f64,
    /// Level of the bottom above the storey floor (0).
    #[serde(default)]
    pub base: f64,
    /// The two spaces it joins (default: found beyond both ends).
    #[serde(default)]
    pub spaces: Option<Vec<String>>,
}

/// A raised floor: a solid prism from the storey floor up to `height`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformSpec {
    /// Storey.
    pub storey: String,
    /// Outline.
    pub polygon: Vec<P2>,
    /// Top above the storey floor.
    pub height: f64,
}

/// Shape of a piece of furniture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum FurnitureShape {
    /// A solid box (cabinet, bed, sofa).
    #[default]
    Box,
    /// A table: a 4 cm top on four 5 cm legs.
    Table,
}

/// Furniture.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FurnitureSpec {
    /// Storey.
    pub storey: String,
    /// Centre of the footprint.
    pub center: P2,
    /// Size along its own x, y and height.
    pub size: [f64; 3],
    /// Rotation about z in degrees (0).
    #[serde(default)]
    pub rotation: f64,
    /// Bottom above the storey floor (0).
    #[serde(default)]
    pub base: f64,
    /// box or table (box).
    #[serde(default)]
    pub shape: FurnitureShape,
}

/// A hanging lamp: a flat box on a cord from the ceiling.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LampSpec {
    /// Storey.
    pub storey: String,
    /// Centre.
    pub center: P2,
    /// Footprint (0.6 × 0.6).
    #[serde(default = "d_lamp")]
    pub size: [f64; 2],
    /// Thickness of the shade (0.1).
    #[serde(default = "d_lamp_t")]
    pub thickness: f64,
    /// Height of the lamp's bottom above the floor.
    pub bottom: f64,
}
fn d_lamp() -> [f64; 2] {
    [0.6, 0.6]
}
fn d_lamp_t() -> f64 {
    0.1
}

/// How a person follows its path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum PersonMode {
    /// Walk to the end and stay there.
    Once,
    /// Walk to the end, jump back to the start, repeat.
    Loop,
    /// Walk to the end and back, repeat.
    #[default]
    Pingpong,
}

/// A person: a box walking along a path during the scan.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PersonSpec {
    /// Storey.
    pub storey: String,
    /// Path (at least two points).
    pub path: Vec<P2>,
    /// Walking speed (1.2 m/s).
    #[serde(default = "d_pspeed")]
    pub speed: f64,
    /// Seconds after the scan starts at which the person starts walking (0).
    #[serde(default)]
    pub start: f64,
    /// once, loop or pingpong (pingpong).
    #[serde(default)]
    pub mode: PersonMode,
    /// Width across, depth along the walking direction, height (0.5, 0.3, 1.8).
    #[serde(default = "d_psize")]
    pub size: [f64; 3],
}
fn d_pspeed() -> f64 {
    1.2
}
fn d_psize() -> [f64; 3] {
    [0.5, 0.3, 1.8]
}

/// The operator's walk. The floor height under each pose is found by casting
/// down onto the walkable surfaces, so stairs and ramps are followed.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkSpec {
    /// Storey of the first waypoint.
    pub storey: String,
    /// Walking speed in m/s (0.9).
    #[serde(default = "d_speed")]
    pub speed: f64,
    /// Scanner height above the floor (1.35).
    #[serde(default = "d_height")]
    pub scanner_height: f64,
    /// Standing still at the start and at the end, seconds (3).
    #[serde(default = "d_pause")]
    pub pause: f64,
    /// Waypoints `[x, y]`.
    pub waypoints: Vec<P2>,
}
fn d_speed() -> f64 {
    0.9
}
fn d_height() -> f64 {
    1.35
}
fn d_pause() -> f64 {
    3.0
}

impl WallSpec {
    /// Name used in messages (0-based, as in the `[[wall]]` array): `wall[3]` or `wall[3] ("north")`.
    pub fn label(&self, i: usize) -> String {
        match &self.id {
            Some(id) => format!("wall[{i}] ({id:?})"),
            None => format!("wall[{i}]"),
        }
    }
    /// Length of the centre line.
    pub fn length(&self) -> f64 {
        ((self.to[0] - self.from[0]).powi(2) + (self.to[1] - self.from[1]).powi(2)).sqrt()
    }
}

impl SceneFile {
    /// Parse TOML text. `file` names the source in messages.
    pub fn parse(text: &str, file: &str) -> Result<Self, SimError> {
        let s: SceneFile = toml::from_str(text).map_err(|e| SimError::Parse { file: file.to_string(), message: e.to_string() })?;
        s.validate(file)?;
        Ok(s)
    }

    /// Index of storey `id`.
    pub fn storey_index(&self, id: &str) -> Option<usize> {
        self.storeys.iter().position(|s| s.id == id)
    }

    /// Height of wall `w` (explicit, or storey height minus base).
    pub fn wall_height(&self, w: &WallSpec) -> f64 {
        let st = &self.storeys[self.storey_index(&w.storey).unwrap_or(0)];
        w.height.unwrap_or(st.height - w.base)
    }
}
