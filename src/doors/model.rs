//! The types passed between the steps of door detection: how a door was
//! found ([`Method`]), a passage of the walk through a doorway
//! ([`Crossing`], steps 2–3) and a measured doorway ([`DoorFound`],
//! steps 4–5).

use crate::model::DoorLine;

/// How a door was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Under a wall sheet.
    Above,
    /// Between wall sheets.
    Around,
    /// Both.
    Both,
    /// Narrow passage without wall sheets.
    Fallback,
}

impl Method {
    /// The contract's name.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Above => "above",
            Method::Around => "around",
            Method::Both => "both",
            Method::Fallback => "fallback",
        }
    }

    /// From the SQL candidates' name.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "above" => Method::Above,
            "around" => Method::Around,
            "both" => Method::Both,
            "fallback" => Method::Fallback,
            _ => return None,
        })
    }

    /// The method of a door found by both `self` and `o`: the fallback
    /// yields to a wall-sheet test, two different sheet tests make [`Method::Both`].
    pub(super) fn join(self, o: Method) -> Method {
        use Method::*;
        match (self, o) {
            (a, b) if a == b => a,
            (Fallback, x) | (x, Fallback) => x,
            _ => Both,
        }
    }
}

/// One passage of the walk through a doorway.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// First and last sample index.
    pub seq: (usize, usize),
    /// Where the walk passed (world xy of the run's middle sample).
    pub at: [f64; 2],
    /// Scanner height there.
    pub scanner_z: f64,
    /// Unit walking direction.
    pub dir: [f64; 2],
    /// How it was found.
    pub method: Method,
    /// Fallback only: the narrow stretch stands out from the walk's passage
    /// only weakly (by less than `fallback.widening`, or inside a corridor
    /// narrower than `fallback.max_width` all along), so only a lintel makes
    /// it a door (a partition's door across a narrow corridor has one; the
    /// corridor between two openings in its side walls does not).
    pub needs_lintel: bool,
    /// Fallback only: the floor voxel height under the walk there
    /// ([`super::probe::walk_floor_k`]: from the walk either side where the
    /// scan saw no floor under it), for [`super::measure()`] where it finds
    /// no floor under `at`; `None`: none within reach.
    pub floor_k: Option<i32>,
    /// Ceiling step only ([`super::step_crossings`]): the step's face, the
    /// door's head.
    pub face: Option<StepFace>,
}

/// The face of a ceiling step over the walk: the door line where no wall
/// sheet gives one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepFace {
    /// Unit direction along the face.
    pub dir: [f64; 2],
    /// A point on it (world xy).
    pub point: [f64; 2],
    /// Unit normal towards the lower ceiling: the side the head's wall, and
    /// the jambs under it, lie on.
    pub low_side: [f64; 2],
}

/// A measured doorway.
#[derive(Debug, Clone, PartialEq)]
pub struct DoorFound {
    /// Centre of the opening at floor level (world).
    pub center: [f64; 3],
    /// Unit normal of the wall (across the opening).
    pub normal: [f64; 2],
    /// Clear width, m.
    pub width: f64,
    /// Clear height, m.
    pub height: f64,
    /// How it was found.
    pub method: Method,
    /// Passages merged into it.
    pub crossings: usize,
    /// Found by the fallback and open up to the ceiling (no lintel), so
    /// nothing but the walk's narrowing says it is a door ([`merge`](super::merge())).
    pub open_fallback: bool,
}

impl DoorFound {
    /// The door as the line the leak cutting tests the walk against.
    pub fn line(&self) -> DoorLine {
        DoorLine::across([self.center[0], self.center[1]], self.normal, self.width)
    }
}
