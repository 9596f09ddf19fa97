//! The navigation model in memory: one struct per contract table row
//! (`indoor.space`, `indoor.door`, `indoor.node`, `indoor.edge`).
//!
//! The database reader fills a [`NavModel`]; the IndoorGML and GeoJSON
//! exporters, the router and the plotter read it. A [`Door`] is also what
//! the extraction stages after `doors` read back of `indoor.door`, and
//! [`DoorLine`] its line on the plan. Coordinates are world
//! coordinates in the dataset's CRS; heights are floor level (contract).

use serde::{Deserialize, Serialize};

/// One trajectory sample: time (seconds, same clock as the points' GPS time) and position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time in seconds.
    pub t: f64,
    /// Scanner position (world coordinates).
    pub p: [f64; 3],
}

/// Kind of an indoor cell (contract `indoor.space.kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpaceKind {
    /// A room: a GeneralSpace.
    Room,
    /// A corridor: a TransitionSpace joined to two or more spaces.
    Corridor,
    /// A large open room (subspaced like a corridor, still a GeneralSpace).
    Hall,
    /// A staircase: a TransitionSpace.
    Stair,
    /// A ramp: a TransitionSpace.
    Slope,
}

impl SpaceKind {
    /// The contract spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            SpaceKind::Room => "room",
            SpaceKind::Corridor => "corridor",
            SpaceKind::Hall => "hall",
            SpaceKind::Stair => "stair",
            SpaceKind::Slope => "slope",
        }
    }

    /// Parse the contract spelling.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "room" => SpaceKind::Room,
            "corridor" => SpaceKind::Corridor,
            "hall" => SpaceKind::Hall,
            "stair" => SpaceKind::Stair,
            "slope" => SpaceKind::Slope,
            _ => return None,
        })
    }

    /// IndoorGML navigation class: corridors, stairs and slopes are
    /// `TransitionSpace`, rooms and halls `GeneralSpace` (thesis §4.3.2).
    pub fn class(self) -> &'static str {
        match self {
            SpaceKind::Corridor | SpaceKind::Stair | SpaceKind::Slope => "TransitionSpace",
            SpaceKind::Room | SpaceKind::Hall => "GeneralSpace",
        }
    }
}

/// One cell (`indoor.space`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Space {
    /// `indoor.space.id`.
    pub id: i64,
    /// Room, corridor, hall, stair or slope.
    pub kind: SpaceKind,
    /// z of the walking surface (for stairs and slopes: of the bottom).
    pub floor_z: f64,
    /// Floor to ceiling in metres.
    pub height_m: f64,
    /// Area of the floor polygon in m².
    pub area_m2: f64,
    /// Floor polygon(s), exterior rings counter-clockwise, holes kept; 2D, at `floor_z`.
    pub polygons: Vec<Polygon2>,
    /// A landing or a stair's vestibule: a room or hall whose class is
    /// `TransitionSpace` although its kind's is not (`indoor.space.class`,
    /// set by `indoor.mark_transition_spaces`).
    #[serde(default)]
    pub transit: bool,
}

impl Space {
    /// IndoorGML navigation class (`indoor.space.class`): its kind's, or
    /// `TransitionSpace` for a landing or vestibule.
    pub fn class(&self) -> &'static str {
        if self.transit { "TransitionSpace" } else { self.kind.class() }
    }
}

/// A polygon with holes as plain coordinate rings (not closed: first != last).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Polygon2 {
    /// Exterior ring, counter-clockwise.
    pub exterior: Vec<[f64; 2]>,
    /// Holes, clockwise.
    pub holes: Vec<Vec<[f64; 2]>>,
}

/// One doorway that the scanner walked through (`indoor.door`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Door {
    /// `indoor.door.id`.
    pub id: i64,
    /// Centre of the opening at floor level.
    pub center: [f64; 3],
    /// Clear width in metres, when measured.
    pub width_m: Option<f64>,
    /// Clear height in metres, when measured.
    pub height_m: Option<f64>,
    /// 'above', 'around', 'both' or 'fallback'.
    pub method: String,
    /// First space the door joins.
    pub space_a: Option<i64>,
    /// Second space the door joins.
    pub space_b: Option<i64>,
    /// Unit vector across the opening in the horizontal plane (the walking
    /// direction through it), when known.
    pub normal: Option<[f64; 2]>,
}

impl Door {
    /// The door as a line on the plan; an unknown normal is `[0, 0]` and an
    /// unmeasured width 0 (a line no walk crosses).
    pub fn line(&self) -> DoorLine {
        DoorLine::across([self.center[0], self.center[1]], self.normal.unwrap_or([0.0, 0.0]), self.width_m.unwrap_or(0.0))
    }
}

/// A door as a line on the floor plan (world xy, like the trajectory): the
/// walker passed through it when his path crosses the line within its width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoorLine {
    /// Centre of the opening, xy.
    pub center: [f64; 2],
    /// Unit normal of the wall (the walking direction through it).
    pub normal: [f64; 2],
    /// Half the opening's width, m.
    pub half_width: f64,
}

impl DoorLine {
    /// The line of an opening `width` m wide centred on `center`, across `normal`.
    pub fn across(center: [f64; 2], normal: [f64; 2], width: f64) -> Self {
        DoorLine { center, normal, half_width: width / 2.0 }
    }

    /// Does the segment a→b cross the line within the opening (plus `margin` m each side)?
    pub fn crossed_by(&self, a: [f64; 2], b: [f64; 2], margin: f64) -> bool {
        let side = |q: [f64; 2]| (q[0] - self.center[0]) * self.normal[0] + (q[1] - self.center[1]) * self.normal[1];
        let (sa, sb) = (side(a), side(b));
        if sa * sb > 0.0 || sa == sb {
            return false;
        }
        let f = sa / (sa - sb);
        let x = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
        let along = (x[0] - self.center[0]) * -self.normal[1] + (x[1] - self.center[1]) * self.normal[0];
        along.abs() <= self.half_width + margin
    }
}

/// Which graph a node or edge belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GraphKind {
    /// The thick-wall connectivity NRG (§4.3.2).
    Connectivity,
    /// The subspaced navigation graph (§4.4).
    Navigation,
}

impl GraphKind {
    /// The contract spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            GraphKind::Connectivity => "connectivity",
            GraphKind::Navigation => "navigation",
        }
    }

    /// Parse the contract spelling.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "connectivity" => Some(GraphKind::Connectivity),
            "navigation" => Some(GraphKind::Navigation),
            _ => None,
        }
    }
}

/// Kind of a graph node (contract `indoor.node.kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NodeKind {
    /// The node of a whole space.
    Space,
    /// The node of a doorway.
    Door,
    /// Top or bottom of a stair or slope.
    Stair,
    /// A node of a subspaced space (on its medial axis).
    Subspace,
}

impl NodeKind {
    /// The contract spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            NodeKind::Space => "space",
            NodeKind::Door => "door",
            NodeKind::Stair => "stair",
            NodeKind::Subspace => "subspace",
        }
    }

    /// Parse the contract spelling.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "space" => NodeKind::Space,
            "door" => NodeKind::Door,
            "stair" => NodeKind::Stair,
            "subspace" => NodeKind::Subspace,
            _ => return None,
        })
    }
}

/// A State of a graph (`indoor.node`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Node {
    /// `indoor.node.id`.
    pub id: i64,
    /// Connectivity or navigation.
    pub graph: GraphKind,
    /// Space, door, stair or subspace.
    pub kind: NodeKind,
    /// The space this node lies in (doors: none).
    pub space_id: Option<i64>,
    /// The door of a door node.
    pub door_id: Option<i64>,
    /// Position at floor level.
    pub pos: [f64; 3],
}

/// A Transition of a graph (`indoor.edge`, pgRouting-shaped).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Edge {
    /// `indoor.edge.id`.
    pub id: i64,
    /// Connectivity or navigation.
    pub graph: GraphKind,
    /// Source node id.
    pub source: i64,
    /// Target node id.
    pub target: i64,
    /// Metres along `line`, source to target.
    pub cost: f64,
    /// Metres along `line`, target to source (negative = closed).
    pub reverse_cost: f64,
    /// False when the edge uses a stair or a door narrower/lower than the access limits.
    pub wheelchair: bool,
    /// The walking route, source first.
    pub line: Vec<[f64; 3]>,
}

/// Everything a dataset's navigation result holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct NavModel {
    /// Dataset name.
    pub dataset: String,
    /// CRS of every coordinate.
    pub srid: i32,
    /// Cells.
    pub spaces: Vec<Space>,
    /// Doorways.
    pub doors: Vec<Door>,
    /// States of both graphs.
    pub nodes: Vec<Node>,
    /// Transitions of both graphs.
    pub edges: Vec<Edge>,
}

/// A space as the extraction stages after `spaces` need it (the navigation
/// graph, [`crate::subspace::graph`]): the spaces stage's output, written to
/// `indoor.space`, or read back from it.
#[derive(Debug, Clone)]
pub struct SpaceOut {
    /// Id (= cluster id).
    pub id: i32,
    /// Kind.
    pub kind: SpaceKind,
    /// Floor height.
    pub floor_z: f64,
    /// Floor polygon (world xy).
    pub polygon: geo::MultiPolygon<f64>,
    /// Interior point (world xy).
    pub node: [f64; 2],
}

/// Length of a polyline in 3D.
pub fn polyline_length(line: &[[f64; 3]]) -> f64 {
    line.windows(2)
        .map(|w| {
            let d = [w[1][0] - w[0][0], w[1][1] - w[0][1], w[1][2] - w[0][2]];
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
        })
        .sum()
}
