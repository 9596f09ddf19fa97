//! Portals: where a walk enters or leaves a space (a door, or a stair end
//! on the floor space it leads to), and the point inside the space where
//! the space's graph starts from it ([`anchor`]).

use geo::{Contains, MultiPolygon};

/// A place where a walk enters or leaves a space.
#[derive(Debug, Clone)]
pub struct Portal {
    /// Its navigation node id.
    pub node: i32,
    /// Its position (world).
    pub at: [f64; 3],
    /// Which way it leads into the space.
    pub toward: Toward,
    /// Open to wheelchairs.
    pub accessible: bool,
    /// A door's frame, `[half length along the wall, depth on each side]`,
    /// m: the floor there is free but kept out of the cells
    /// (`indoor.mark_door_voxels`); none for a stair end or an unmeasured door.
    pub frame: Option<[f64; 2]>,
}

/// Which way a portal leads into a space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Toward {
    /// A door's normal (either sign).
    Normal([f64; 2]),
    /// The point where the walk continues (a stair end's approach).
    Point([f64; 3]),
    /// Not known.
    Unknown,
}

/// The point inside `poly` where a portal's graph starts: a door's point
/// moved `door_approach` metres along its normal (the side inside `poly`,
/// so a door-to-door edge along a wall does not run on the wall), a stair
/// end's approach point when inside; else the portal itself.
///
/// # Examples
/// ```
/// use geo::{MultiPolygon, polygon};
/// use indoorload::subspace::portal::{Portal, Toward, anchor};
/// let room = MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: 4.0, y: 0.0), (x: 4.0, y: 3.0), (x: 0.0, y: 3.0)]]);
/// let door = Portal { node: 1, at: [4.0, 1.5, 0.0], toward: Toward::Normal([1.0, 0.0]), accessible: true, frame: None };
/// assert_eq!(anchor(&door, &room, 0.3), [3.7, 1.5, 0.0]);
/// ```
pub fn anchor(p: &Portal, poly: &MultiPolygon<f64>, door_approach: f64) -> [f64; 3] {
    let inside = |q: [f64; 3]| poly.contains(&geo::Point::new(q[0], q[1]));
    match p.toward {
        Toward::Normal(n) => [1.0, -1.0]
            .iter()
            .map(|s| [p.at[0] + s * door_approach * n[0], p.at[1] + s * door_approach * n[1], p.at[2]])
            .find(|q| inside(*q))
            .unwrap_or(p.at),
        Toward::Point(q) if inside(q) => q,
        _ => p.at,
    }
}

/// The half of a door's frame on the side of `anchor` (where its graph in
/// this space starts): the rectangle from the door line `depth` metres
/// towards the anchor, `half length` either way along the wall. None for a
/// portal without frame or normal, or an anchor on the door line.
///
/// # Examples
/// ```
/// use indoorload::subspace::portal::{Portal, Toward, frame_half};
/// let door = Portal { node: 1, at: [4.0, 1.5, 0.0], toward: Toward::Normal([1.0, 0.0]), accessible: true, frame: Some([0.6, 0.25]) };
/// let f = frame_half(&door, [3.7, 1.5, 0.0]).unwrap();
/// assert!((geo::Area::unsigned_area(&f) - 1.2 * 0.25).abs() < 1e-12);
/// assert!(geo::Contains::contains(&f, &geo::Point::new(3.9, 2.0)));
/// ```
pub fn frame_half(p: &Portal, anchor: [f64; 3]) -> Option<geo::Polygon<f64>> {
    let (Toward::Normal(n), Some([half, depth])) = (p.toward, p.frame) else { return None };
    let side = (anchor[0] - p.at[0]) * n[0] + (anchor[1] - p.at[1]) * n[1];
    if side.abs() < 1e-9 {
        return None;
    }
    let (nx, ny) = (side.signum() * n[0] * depth, side.signum() * n[1] * depth);
    let (tx, ty) = (-n[1] * half, n[0] * half);
    let [x, y] = [p.at[0], p.at[1]];
    let ring = vec![(x - tx, y - ty), (x + tx, y + ty), (x + tx + nx, y + ty + ny), (x - tx + nx, y - ty + ny), (x - tx, y - ty)];
    Some(geo::Polygon::new(geo::LineString::from(ring), vec![]))
}

#[cfg(test)]
mod test {
    use super::*;
    use geo::polygon;

    fn room() -> MultiPolygon<f64> {
        MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: 4.0, y: 0.0), (x: 4.0, y: 3.0), (x: 0.0, y: 3.0)]])
    }

    fn portal(at: [f64; 3], toward: Toward) -> Portal {
        Portal { node: 7, at, toward, accessible: true, frame: None }
    }

    #[test]
    fn door_moves_inside_along_either_sign_of_its_normal() {
        let r = room();
        assert_eq!(anchor(&portal([0.0, 1.0, 0.0], Toward::Normal([1.0, 0.0])), &r, 0.3), [0.3, 1.0, 0.0]);
        assert_eq!(anchor(&portal([4.0, 1.0, 0.0], Toward::Normal([1.0, 0.0])), &r, 0.3), [3.7, 1.0, 0.0]);
        // Both sides outside (a door far away): the door itself.
        assert_eq!(anchor(&portal([9.0, 1.0, 0.0], Toward::Normal([1.0, 0.0])), &r, 0.3), [9.0, 1.0, 0.0]);
    }

    #[test]
    fn stair_end_starts_at_its_approach_when_inside() {
        let r = room();
        assert_eq!(anchor(&portal([5.0, 1.0, 0.0], Toward::Point([3.5, 1.0, 0.0])), &r, 0.3), [3.5, 1.0, 0.0]);
        assert_eq!(anchor(&portal([5.0, 1.0, 0.0], Toward::Point([6.0, 1.0, 0.0])), &r, 0.3), [5.0, 1.0, 0.0]);
        assert_eq!(anchor(&portal([2.0, 1.0, 0.0], Toward::Unknown), &r, 0.3), [2.0, 1.0, 0.0]);
    }
}
