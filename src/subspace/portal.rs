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
/// let door = Portal { node: 1, at: [4.0, 1.5, 0.0], toward: Toward::Normal([1.0, 0.0]), accessible: true };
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

#[cfg(test)]
mod test {
    use super::*;
    use geo::polygon;

    fn room() -> MultiPolygon<f64> {
        MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: 4.0, y: 0.0), (x: 4.0, y: 3.0), (x: 0.0, y: 3.0)]])
    }

    fn portal(at: [f64; 3], toward: Toward) -> Portal {
        Portal { node: 7, at, toward, accessible: true }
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
