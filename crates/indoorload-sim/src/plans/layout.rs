//! What a generated plan is made of: spaces as unions of axis-aligned
//! rectangles (on wall centre lines), doors between two spaces, and what
//! stands inside (furniture, columns, low partitions).

/// An axis-aligned rectangle `[x0, x1] × [y0, y1]` (x0 < x1, y0 < y1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    pub fn new(x0: f64, y0: f64, x1: f64, y1: f64) -> Rect {
        Rect { x0: x0.min(x1), y0: y0.min(y1), x1: x0.max(x1), y1: y0.max(y1) }
    }
    pub fn w(&self) -> f64 {
        self.x1 - self.x0
    }
    pub fn h(&self) -> f64 {
        self.y1 - self.y0
    }
    pub fn centre(&self) -> [f64; 2] {
        [(self.x0 + self.x1) / 2.0, (self.y0 + self.y1) / 2.0]
    }
    /// Strictly inside, `eps` away from the edges.
    pub fn holds(&self, p: [f64; 2], eps: f64) -> bool {
        p[0] > self.x0 + eps && p[0] < self.x1 - eps && p[1] > self.y0 + eps && p[1] < self.y1 - eps
    }
}

/// The truth kind of a space.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Room,
    Corridor,
    Hall,
}

impl Kind {
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Room => "room",
            Kind::Corridor => "corridor",
            Kind::Hall => "hall",
        }
    }
}

/// A space: the union of its rectangles, which meet edge to edge.
#[derive(Debug, Clone)]
pub struct Space {
    pub id: String,
    pub kind: Kind,
    pub rects: Vec<Rect>,
}

/// Where along the wall the two spaces share a door sits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Place {
    /// At this fraction (0..1) of the free length of the shared wall.
    Along(f64),
    /// Its jamb `gap` from the corner at the wall piece's start (or end).
    Corner { at_start: bool, gap: f64 },
}

/// How a door stands during the scan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Leaves {
    /// No leaf (a bare doorway).
    None,
    /// One leaf opened by `angle` degrees into `into` (a space index), hung on the
    /// end of the opening nearer the piece's start when `hinge_start`.
    One { angle: f64, into: usize, hinge_start: bool },
    /// Two leaves of half the width, opened by `angle` and `other` degrees.
    Double { angle: f64, other: f64, into: usize },
    /// Shut (a closed door; the walk does not pass it).
    Shut,
}

/// A door between spaces `a` and `b`.
#[derive(Debug, Clone)]
pub struct Door {
    pub a: usize,
    pub b: usize,
    pub width: f64,
    pub height: f64,
    pub place: Place,
    pub leaves: Leaves,
}

impl Door {
    /// Whether the operator walks through it.
    pub fn walked(&self) -> bool {
        self.leaves != Leaves::Shut
    }
}

/// Something standing on the floor: a box (cabinet, column) or a table.
#[derive(Debug, Clone, Copy)]
pub struct Thing {
    pub centre: [f64; 2],
    pub size: [f64; 3],
    pub table: bool,
}

/// A free-standing partition lower than the ceiling.
#[derive(Debug, Clone, Copy)]
pub struct LowWall {
    pub from: [f64; 2],
    pub to: [f64; 2],
    pub thickness: f64,
    pub height: f64,
}

/// A whole one-storey plan.
#[derive(Debug, Clone)]
pub struct Plan {
    /// `plan:<family>:<seed>`.
    pub name: String,
    /// The spaces (truth cells).
    pub spaces: Vec<Space>,
    /// The doors.
    pub doors: Vec<Door>,
    /// Furniture and columns.
    pub things: Vec<Thing>,
    /// Partitions lower than the ceiling.
    pub low_walls: Vec<LowWall>,
    /// Floor to ceiling.
    pub height: f64,
    /// The scanner's rate.
    pub points_per_second: u32,
    /// The space the walk starts and ends in.
    pub start: usize,
}

impl Plan {
    /// Index of a new space.
    pub fn add_space(&mut self, id: String, kind: Kind, rects: Vec<Rect>) -> usize {
        self.spaces.push(Space { id, kind, rects });
        self.spaces.len() - 1
    }
}
