//! The walls of a plan with their openings: one wall per tiling piece, its
//! thickness from what it separates, each door on the longest piece between
//! its two spaces.

use super::layout::{Door, Kind, Leaves, Place, Plan};
use super::tiling::{self, Piece};

/// Exterior wall thickness.
pub const EXTERIOR: f64 = 0.3;
/// A wall along a corridor or a hall.
pub const CORRIDOR: f64 = 0.15;
/// A partition between two rooms.
pub const PARTITION: f64 = 0.12;
/// A door's jamb stays this far from the end of its wall (beyond the side
/// wall's half thickness).
const END_MARGIN: f64 = 0.25;

/// One leaf: hinge end, side, opening angle, over `span` along the wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leaf {
    pub hinge_start: bool,
    pub left: bool,
    pub angle: f64,
    /// A double door's second leaf angle.
    pub pair: Option<f64>,
}

/// A door in a wall: centre `at` along it from `from`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Opening {
    pub door: usize,
    pub at: f64,
    pub width: f64,
    pub height: f64,
    pub closed: bool,
    pub leaf: Option<Leaf>,
}

/// A wall on a tiling piece.
#[derive(Debug, Clone)]
pub struct Wall {
    pub piece: Piece,
    pub thickness: f64,
    pub openings: Vec<Opening>,
}

impl Wall {
    pub fn unit(&self) -> [f64; 2] {
        let l = self.piece.length();
        [(self.piece.to[0] - self.piece.from[0]) / l, (self.piece.to[1] - self.piece.from[1]) / l]
    }
    /// The point `s` along the centre line.
    pub fn point(&self, s: f64) -> [f64; 2] {
        let u = self.unit();
        [self.piece.from[0] + s * u[0], self.piece.from[1] + s * u[1]]
    }
}

fn thickness(plan: &Plan, p: &Piece) -> f64 {
    let open = |s: usize| plan.spaces[s].kind != Kind::Room;
    match p.outside {
        None => EXTERIOR,
        Some(o) if open(o) || open(p.inside) => CORRIDOR,
        Some(_) => PARTITION,
    }
}

/// The centre of door `d` along a wall of length `len`.
fn door_at(d: &Door, len: f64) -> f64 {
    let lo = CORRIDOR / 2.0 + END_MARGIN + d.width / 2.0;
    match d.place {
        Place::Along(f) if len > 2.0 * lo => lo + f.clamp(0.0, 1.0) * (len - 2.0 * lo),
        Place::Along(_) => len / 2.0,
        Place::Corner { at_start, gap } => {
            let s = PARTITION / 2.0 + gap + d.width / 2.0;
            if at_start { s } else { len - s }
        }
    }
}

fn leaf(d: &Door, p: &Piece) -> Option<Leaf> {
    match d.leaves {
        Leaves::None | Leaves::Shut => None,
        Leaves::One { angle, into, hinge_start } => Some(Leaf { hinge_start, left: into == p.inside, angle, pair: None }),
        Leaves::Double { angle, other, into } => Some(Leaf { hinge_start: true, left: into == p.inside, angle, pair: Some(other) }),
    }
}

/// Every wall of the plan with its doors. A door whose two spaces share no
/// wall is an error in the family that made it.
pub fn walls(plan: &Plan) -> Result<Vec<Wall>, String> {
    let mut walls: Vec<Wall> = tiling::pieces(plan).into_iter().map(|p| Wall { thickness: thickness(plan, &p), piece: p, openings: vec![] }).collect();
    for (i, d) in plan.doors.iter().enumerate() {
        let best = (0..walls.len())
            .filter(|&w| walls[w].piece.between(d.a, d.b))
            .max_by(|&a, &b| walls[a].piece.length().total_cmp(&walls[b].piece.length()))
            .ok_or_else(|| format!("{}: door {} joins {} and {}, which share no wall", plan.name, i + 1, plan.spaces[d.a].id, plan.spaces[d.b].id))?;
        let w = &mut walls[best];
        let len = w.piece.length();
        if len < d.width + 2.0 * PARTITION {
            return Err(format!("{}: door {} ({:.2} m) does not fit its {len:.2} m wall", plan.name, i + 1, d.width));
        }
        let at = door_at(d, len);
        w.openings.push(Opening { door: i, at, width: d.width, height: d.height, closed: d.leaves == Leaves::Shut, leaf: leaf(d, &w.piece) });
    }
    Ok(walls)
}

/// The footprint: the outer faces of the exterior walls.
pub fn footprint(plan: &Plan) -> Vec<[f64; 2]> {
    tiling::grow(&tiling::building_outline(plan), EXTERIOR / 2.0)
}

/// Space `s` on the inside faces of its walls (each wall's own thickness).
pub fn inside_polygon(plan: &Plan, s: usize) -> Vec<[f64; 2]> {
    tiling::inset(&tiling::boundary(plan, s), |p| thickness(plan, p) / 2.0)
}
