//! The navigation graph of a whole dataset (§4.4, §4.4.2): every space's
//! subspace graph ([`navigate_space`] plus [`shortcuts()`]) joined at the
//! doors and stair ends, and every flight of a stair or slope as one edge
//! from its bottom to its top.
//!
//! # Ids
//! Node ids: doors [`DOOR_BASE`]` + door id`, stair ends
//! [`STAIR_BASE`]` + stair end id`, subspace and space nodes from
//! [`SUB_BASE`] on in the order they are made (spaces in input order, each
//! space's nodes in [`navigate_space`]'s order); edge ids from
//! [`EDGE_BASE`] in the order they are made. The connectivity graph's ids
//! stay below these.
//!
//! # Algorithm
//! 1. A node per door (shared by its two spaces) and per stair end. A door
//!    is a portal of each of its spaces, open to wheelchairs when its
//!    measured width and height (if measured) reach the access limits; a
//!    stair end is a portal of the floor space it leads to.
//! 2. A stair or slope space: an edge per flight ([`flight_pairs`]: each
//!    bottom end to the lowest top end above it, each top end to the highest
//!    bottom end below it), wheelchair for a slope no steeper than the
//!    gradient limit only; a door into it joins its nearest end.
//! 3. Any other space: its portals' anchors ([`anchor`]) start its
//!    subspace graph, computed relative to `origin` (so the triangulation
//!    stays precise), with every line of sight tested against the polygon
//!    plus the space's half of each door frame ([`DoorFrame`]: free floor
//!    kept out of the cells); its shortcuts are added; a door's or stair end's node
//!    is the portal's own node, the others are new. Each edge's line starts
//!    (ends) at the portal's own position where the graph starts at an
//!    anchor, at the height of its end nodes; an edge is open to wheelchairs
//!    when both its ends are.

use std::collections::HashMap;

use geo::BooleanOps;

use super::portal::{Portal, Toward, anchor, frame_half};
use super::{SubNodeKind, SubspaceParams, navigate_space_in, shortcuts};
use crate::geom::sq_dist3d;
use crate::model::{Door, NodeKind, SpaceKind};
use crate::model::SpaceOut;

/// First node id of the door nodes (`+ door id`).
pub const DOOR_BASE: i32 = 1_000_000;
/// First node id of the stair-end nodes (`+ stair end id`).
pub const STAIR_BASE: i32 = 1_200_000;
/// First id of the subspace and space nodes.
pub const SUB_BASE: i32 = 1_400_000;
/// First edge id.
pub const EDGE_BASE: i32 = 1_000_000;

/// The door frames the door-voxel marking keeps out of the cells
/// (`indoor.mark_door_voxels`): free floor `depth` metres on each side of
/// the door line, `margin` metres beyond each jamb (`doors.frame.depth`,
/// `doors.frame.margin`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoorFrame {
    /// m on each side of the door line.
    pub depth: f64,
    /// m beyond each end of the opening.
    pub margin: f64,
}

impl DoorFrame {
    /// Door `d`'s frame as [`Portal::frame`] holds it (none when its width
    /// was not measured).
    pub fn of(&self, d: &Door) -> Option<[f64; 2]> {
        d.width_m.map(|w| [w / 2.0 + self.margin, self.depth])
    }
}

/// An id of an `integer` column (`indoor.door.id`, `space_a`, `space_b`)
/// that a [`Door`] holds as an `i64`.
fn int_id(id: i64) -> i32 {
    i32::try_from(id).expect("ids of indoor.door are integers")
}

/// A stair end (`indoor.stair_end`).
#[derive(Debug, Clone)]
pub struct NavStairEnd {
    /// Stair end id.
    pub id: i32,
    /// Its position, world.
    pub at: [f64; 3],
    /// The stair or slope space it ends.
    pub stair_space: i32,
    /// The floor space it leads to, when found.
    pub floor_space: Option<i32>,
    /// Top (else bottom) of the flight.
    pub top: bool,
    /// Where the walk continues on the floor, when known.
    pub approach: Option<[f64; 3]>,
}

/// Wheelchair limits (`access.min_door_width`, `access.min_door_height`,
/// `access.max_ramp_gradient`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccessLimits {
    /// A door narrower than this is closed to wheelchairs, m.
    pub min_width: f64,
    /// A door lower than this is closed to wheelchairs, m.
    pub min_height: f64,
    /// A slope flight steeper than this (rise over run) is closed to wheelchairs.
    pub max_gradient: f64,
}

impl AccessLimits {
    /// A door is open to wheelchairs unless a measured width or height is below the limit.
    pub fn accessible(&self, d: &Door) -> bool {
        d.width_m.is_none_or(|w| w >= self.min_width) && d.height_m.is_none_or(|h| h >= self.min_height)
    }

    /// A slope flight from `a` to `b` is open to wheelchairs unless it rises
    /// more than `max_gradient` over its horizontal run (a flight with no
    /// run cannot be checked and stays open).
    pub fn ramp_accessible(&self, a: [f64; 3], b: [f64; 3]) -> bool {
        let run = (b[0] - a[0]).hypot(b[1] - a[1]);
        run <= 0.0 || (b[2] - a[2]).abs() / run <= self.max_gradient
    }
}

/// A navigation node (`indoor.node`, `graph = 'navigation'`).
#[derive(Debug, Clone, PartialEq)]
pub struct NavNode {
    /// Node id (see the module docs).
    pub id: i32,
    /// Door, stair, subspace or space.
    pub kind: NodeKind,
    /// The space it lies in (doors: none).
    pub space: Option<i32>,
    /// The door of a door node.
    pub door: Option<i32>,
    /// Position, world.
    pub at: [f64; 3],
}

/// A navigation edge (`indoor.edge`, `graph = 'navigation'`).
#[derive(Debug, Clone, PartialEq)]
pub struct NavEdge {
    /// Edge id (see the module docs).
    pub id: i32,
    /// Source node id.
    pub source: i32,
    /// Target node id.
    pub target: i32,
    /// Open to wheelchairs.
    pub wheelchair: bool,
    /// The route, source first, world.
    pub line: Vec<[f64; 3]>,
}

/// The navigation graph of a dataset.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NavGraph {
    /// Door nodes, stair-end nodes, then each space's own nodes.
    pub nodes: Vec<NavNode>,
    /// Edges, ids in order.
    pub edges: Vec<NavEdge>,
}

/// The flights of one stair or slope space: which bottom end is joined to
/// which top end (indices into `ends`, each `(position, top)`).
///
/// A stair is walked flight by flight: each bottom end is joined to the
/// lowest top end above it and each top end to the highest bottom end below
/// it (ties: the nearer in 3D). A dog-leg stair whose two flights end on a
/// landing of the same space is then two edges, up to the landing and on
/// from it, never one from the first step to the last. An end with no end
/// of the other role above (below) it is joined to the nearest one. Pairs
/// come in the order of their bottom end, then of their top end, once each.
pub fn flight_pairs(ends: &[([f64; 3], bool)]) -> Vec<(usize, usize)> {
    let role = |top: bool| (0..ends.len()).filter(move |&i| ends[i].1 == top);
    // The best end of the other role for end `i`: above (below) it if any, the lowest (highest), then the nearest.
    let best = |i: usize| -> Option<usize> {
        let (p, top) = ends[i];
        let dist = |j: usize| sq_dist3d(ends[j].0, p);
        let beyond: Vec<usize> = role(!top).filter(|&j| if top { ends[j].0[2] < p[2] } else { ends[j].0[2] > p[2] }).collect();
        if beyond.is_empty() {
            return role(!top).min_by(|&a, &b| dist(a).total_cmp(&dist(b)));
        }
        // Bottoms: the lowest top above; tops: the highest bottom below (sign flips the height order).
        let sign = if top { -1.0 } else { 1.0 };
        beyond.into_iter().min_by(|&a, &b| (sign * ends[a].0[2]).total_cmp(&(sign * ends[b].0[2])).then(dist(a).total_cmp(&dist(b))))
    };
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    for (i, &(_, top)) in ends.iter().enumerate() {
        if let Some(j) = best(i) {
            let pair = if top { (j, i) } else { (i, j) };
            if !pairs.contains(&pair) {
                pairs.push(pair);
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

/// Build the navigation graph of `spaces` joined at `doors` and `ends` (see the module docs).
///
/// # Parameters
/// - `spaces`, `doors`, `ends`: the dataset's spaces, doors and stair ends, world coordinates.
/// - `origin`: the dataset's grid origin; each space is triangulated relative to it.
/// - `limits`: the doors' wheelchair limits.
/// - `p`: subspacing parameters.
///
/// # Returns
/// The nodes and edges with their ids.
///
/// # Examples
/// ```
/// use geo::{MultiPolygon, polygon};
/// use indoorload::model::SpaceKind;
/// use indoorload::subspace::SubspaceParams;
/// use indoorload::model::SpaceOut;
/// use indoorload::model::Door;
/// use indoorload::subspace::graph::{AccessLimits, DoorFrame, navigation_graph};
/// // two 4 m x 3 m rooms side by side, one door in the wall between them
/// let room = |x0: f64| MultiPolygon(vec![polygon![(x: x0, y: 0.0), (x: x0 + 4.0, y: 0.0), (x: x0 + 4.0, y: 3.0), (x: x0, y: 3.0)]]);
/// let spaces = [1, 2].map(|id| SpaceOut { id, kind: SpaceKind::Room, floor_z: 0.0, polygon: room(4.0 * (id - 1) as f64), node: [0.0; 2] });
/// let door = Door {
///     id: 1,
///     center: [4.0, 1.5, 0.0],
///     width_m: Some(0.9),
///     height_m: Some(2.0),
///     method: "above".into(),
///     space_a: Some(1),
///     space_b: Some(2),
///     normal: Some([1.0, 0.0]),
/// };
/// let limits = AccessLimits { min_width: 0.8, min_height: 1.9, max_gradient: 1.0 / 12.0 };
/// let frame = DoorFrame { depth: 0.25, margin: 0.15 };
/// let g = navigation_graph(&spaces, &[door], &[], [0.0; 3], limits, frame, &SubspaceParams::default());
/// // the door node and each room's space node, joined by one edge per room
/// assert_eq!(g.nodes.len(), 3);
/// assert_eq!(g.edges.len(), 2);
/// ```
pub fn navigation_graph(
    spaces: &[SpaceOut],
    doors: &[Door],
    ends: &[NavStairEnd],
    origin: [f64; 3],
    limits: AccessLimits,
    frame: DoorFrame,
    p: &SubspaceParams,
) -> NavGraph {
    let mut nodes: Vec<NavNode> = Vec::new();
    let mut edges: Vec<NavEdge> = Vec::new();
    let mut portals: HashMap<i32, Vec<Portal>> = HashMap::new();
    // Edge ids in the order the edges are made.
    fn edge(edges: &mut Vec<NavEdge>, source: i32, target: i32, wheelchair: bool, line: Vec<[f64; 3]>) {
        let id = EDGE_BASE + edges.len() as i32;
        edges.push(NavEdge { id, source, target, wheelchair, line });
    }

    // Door nodes, shared by the door's two spaces.
    for d in doors {
        let node = DOOR_BASE + int_id(d.id);
        nodes.push(NavNode { id: node, kind: NodeKind::Door, space: None, door: Some(int_id(d.id)), at: d.center });
        let toward = d.normal.map_or(Toward::Unknown, Toward::Normal);
        let accessible = limits.accessible(d);
        for s in [d.space_a, d.space_b].into_iter().flatten().map(int_id) {
            portals.entry(s).or_default().push(Portal { node, at: d.center, toward, accessible, frame: frame.of(d) });
        }
    }
    // Stair ends: a portal of the floor space they lead to, and an end of their flight.
    let mut flights: HashMap<i32, Vec<(i32, [f64; 3], bool)>> = HashMap::new();
    for e in ends {
        let node = STAIR_BASE + e.id;
        nodes.push(NavNode { id: node, kind: NodeKind::Stair, space: Some(e.stair_space), door: None, at: e.at });
        let toward = e.approach.map_or(Toward::Unknown, Toward::Point);
        if let Some(f) = e.floor_space {
            portals.entry(f).or_default().push(Portal { node, at: e.at, toward, accessible: true, frame: None });
        }
        flights.entry(e.stair_space).or_default().push((node, e.at, e.top));
    }

    // The stairs' and ramps' footprints: no corner node of a floor space stands in one.
    let flight_footprints = geo::MultiPolygon(
        spaces.iter().filter(|s| matches!(s.kind, SpaceKind::Stair | SpaceKind::Slope)).flat_map(|s| s.polygon.0.iter().cloned()).collect(),
    );
    let mut next = SUB_BASE;
    for s in spaces {
        let ps = portals.get(&s.id).cloned().unwrap_or_default();
        if matches!(s.kind, SpaceKind::Stair | SpaceKind::Slope) {
            // Bottom to top along the flight (§4.4.2).
            let f = flights.get(&s.id).cloned().unwrap_or_default();
            let slope = s.kind == SpaceKind::Slope;
            let at: Vec<([f64; 3], bool)> = f.iter().map(|x| (x.1, x.2)).collect();
            for (b, t) in flight_pairs(&at) {
                let ((bn, bat, _), (tn, tat, _)) = (f[b], f[t]);
                edge(&mut edges, bn, tn, slope && limits.ramp_accessible(bat, tat), vec![bat, tat]);
            }
            // Doors into a stair space join its nearest end (an end is no portal to itself).
            for q in ps.iter().filter(|q| !f.iter().any(|x| x.0 == q.node)) {
                if let Some((n, at, _)) = f.iter().min_by(|a, b| sq_dist3d(a.1, q.at).total_cmp(&sq_dist3d(b.1, q.at))) {
                    edge(&mut edges, q.node, *n, false, vec![q.at, *at]);
                }
            }
            continue;
        }
        // In local coordinates (relative to the grid origin), so the triangulation stays precise.
        let o = origin;
        let anchors: Vec<[f64; 3]> = ps.iter().map(|q| anchor(q, &s.polygon, p.door_approach)).collect();
        let local: Vec<(i64, [f64; 2])> = anchors.iter().enumerate().map(|(n, a)| (n as i64, [a[0] - o[0], a[1] - o[1]])).collect();
        let sight = sight_area(&s.polygon, &ps, &anchors);
        let (poly, sight_local) = {
            use geo::MapCoords;
            let local = |m: &geo::MultiPolygon<f64>| m.map_coords(|c| geo::Coord { x: c.x - o[0], y: c.y - o[1] });
            (local(&s.polygon), local(&sight))
        };
        let mut g = navigate_space_in(&poly, &sight_local, &local, p);
        for n in &mut g.nodes {
            n.pos = [n.pos[0] + o[0], n.pos[1] + o[1]];
        }
        for e in &mut g.edges {
            for q in &mut e.line {
                *q = [q[0] + o[0], q[1] + o[1]];
            }
        }
        let extra = shortcuts(&g, &sight, p);
        g.edges.extend(extra);
        super::corners::add_corner_nodes(&mut g, &s.polygon, &sight, &flight_footprints, &p.corner);
        let mut ids = Vec::with_capacity(g.nodes.len());
        // The portal's own position where its graph starts at an approach point.
        let mut lead: HashMap<i32, [f64; 3]> = HashMap::new();
        for n in &g.nodes {
            match n.kind {
                SubNodeKind::Door(k) => {
                    let q = &ps[k as usize];
                    ids.push(q.node);
                    lead.insert(q.node, q.at);
                }
                other => {
                    let kind = if matches!(other, SubNodeKind::Space) { NodeKind::Space } else { NodeKind::Subspace };
                    nodes.push(NavNode { id: next, kind, space: Some(s.id), door: None, at: [n.pos[0], n.pos[1], s.floor_z] });
                    ids.push(next);
                    next += 1;
                }
            }
        }
        let z_of = |nid: i32| nodes.iter().find(|n| n.id == nid).map(|n| n.at[2]).unwrap_or(s.floor_z);
        for e in &g.edges {
            let (a, b) = (ids[e.a], ids[e.b]);
            if a == b {
                continue;
            }
            let mut line: Vec<[f64; 3]> = e.line.iter().map(|q| [q[0], q[1], s.floor_z]).collect();
            if let Some(at) = lead.get(&a) {
                line.insert(0, *at);
            }
            if let Some(at) = lead.get(&b) {
                line.push(*at);
            }
            line.dedup_by(|x, y| (x[0] - y[0]).abs() < 1e-9 && (x[1] - y[1]).abs() < 1e-9);
            if let Some(f) = line.first_mut() {
                f[2] = z_of(a);
            }
            if let Some(l) = line.last_mut() {
                l[2] = z_of(b);
            }
            let wheel = [a, b].iter().all(|n| ps.iter().find(|q| q.node == *n).is_none_or(|q| q.accessible));
            edge(&mut edges, a, b, wheel, line);
        }
    }
    NavGraph { nodes, edges }
}

/// Where a straight walk inside a space may go: its polygon plus, for each
/// door, the half of the door's frame on the space's side (free floor that
/// the door-voxel marking keeps out of both cells, leaving a bay in the
/// polygon at every door: without it a line of sight from a door, or along a
/// wall past one, is cut by the bay's corner wherever the frame is a little
/// rotated or deeper than the door's anchor). The frames are clipped to the
/// polygon's convex hull: the bay lies inside it, the wall beside the
/// opening (which the frame's margin reaches into, and a perpendicular wall
/// next to a door in a corner) outside.
fn sight_area(polygon: &geo::MultiPolygon<f64>, portals: &[Portal], anchors: &[[f64; 3]]) -> geo::MultiPolygon<f64> {
    use geo::ConvexHull;
    let frames: Vec<geo::Polygon<f64>> = portals.iter().zip(anchors).filter_map(|(q, a)| frame_half(q, *a)).collect();
    if frames.is_empty() {
        return polygon.clone();
    }
    let hull = geo::MultiPolygon(vec![polygon.convex_hull()]);
    polygon.union(&geo::MultiPolygon(frames).intersection(&hull))
}

#[cfg(test)]
mod test {
    use super::*;
    use geo::{MultiPolygon, polygon};

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> MultiPolygon<f64> {
        MultiPolygon(vec![polygon![(x: x0, y: y0), (x: x1, y: y0), (x: x1, y: y1), (x: x0, y: y1)]])
    }

    fn space(id: i32, kind: SpaceKind, floor_z: f64, polygon: MultiPolygon<f64>) -> SpaceOut {
        SpaceOut { id, kind, floor_z, polygon, node: [0.0; 2] }
    }

    fn door(id: i64, center: [f64; 3], width: f64, [space_a, space_b]: [Option<i64>; 2], normal: [f64; 2]) -> Door {
        Door { id, center, width_m: Some(width), height_m: Some(2.0), method: "above".into(), space_a, space_b, normal: Some(normal) }
    }

    const LIMITS: AccessLimits = AccessLimits { min_width: 0.8, min_height: 1.9, max_gradient: 1.0 / 12.0 };
    /// The frames of crate::doors::DoorParams::default().
    const FRAME: DoorFrame = DoorFrame { depth: 0.25, margin: 0.15 };

    #[test]
    fn the_test_frames_are_the_door_stage_defaults() {
        let d = crate::doors::DoorParams::default();
        assert_eq!(FRAME, DoorFrame { depth: d.frame.depth, margin: d.frame.margin });
    }

    /// A 10 m × 4 m hall with two doors in its lower wall (y = 0): door 1 at
    /// x = 2 with its normal turned 9° (as a leaf open at an angle turns it),
    /// door 2 at x = 7. The hall's polygon has a bay where each frame was
    /// kept out of it.
    fn hall_with_door_bays() -> (Vec<SpaceOut>, Vec<Door>) {
        let t = 9f64.to_radians();
        let doors = vec![
            door(1, [2.0, -0.05, 0.0], 0.9, [Some(1), None], [-t.sin(), t.cos()]),
            door(2, [7.0, -0.05, 0.0], 0.9, [Some(1), None], [0.0, 1.0]),
        ];
        let mut hall = rect(0.0, 0.0, 10.0, 4.0);
        for d in &doors {
            let p = Portal { node: 0, at: d.center, toward: Toward::Normal(d.normal.unwrap()), accessible: true, frame: FRAME.of(d) };
            let into = [d.center[0] + d.normal.unwrap()[0], d.center[1] + d.normal.unwrap()[1], 0.0];
            hall = hall.difference(&MultiPolygon(vec![frame_half(&p, into).unwrap()]));
        }
        (vec![space(1, SpaceKind::Corridor, 0.0, hall)], doors)
    }

    #[test]
    fn the_sight_area_fills_the_bays_but_stays_inside_the_rooms_hull() {
        use geo::{Area, BooleanOps, Contains, ConvexHull};
        let (spaces, doors) = hall_with_door_bays();
        // A third door 0.5 m from the hall's left wall: its frame's margin reaches 0.1 m past it.
        let corner = door(3, [0.5, -0.05, 0.0], 0.9, [Some(1), None], [0.0, 1.0]);
        let portals: Vec<Portal> = doors.iter().chain([&corner]).map(|d| Portal {
            node: 0,
            at: d.center,
            toward: Toward::Normal(d.normal.unwrap()),
            accessible: true,
            frame: FRAME.of(d),
        }).collect();
        let hall = &spaces[0].polygon;
        let anchors: Vec<[f64; 3]> = portals.iter().map(|q| anchor(q, hall, 0.3)).collect();
        let sight = sight_area(hall, &portals, &anchors);
        let hull = geo::MultiPolygon(vec![hall.convex_hull()]);
        assert!(sight.difference(&hull).unsigned_area() < 1e-9, "nothing outside the hall's hull");
        assert!(sight.unsigned_area() > hall.unsigned_area() + 0.2, "the bays are filled");
        for d in &doors {
            let n = d.normal.unwrap();
            let in_bay = geo::Point::new(d.center[0] + 0.15 * n[0], d.center[1] + 0.15 * n[1]);
            assert!(!hall.contains(&in_bay) && sight.contains(&in_bay), "{:?}", d.center);
        }
    }

    fn door_to_door(g: &NavGraph) -> Vec<&NavEdge> {
        g.edges.iter().filter(|e| [e.source, e.target] == [DOOR_BASE + 1, DOOR_BASE + 2] || [e.source, e.target] == [DOOR_BASE + 2, DOOR_BASE + 1]).collect()
    }

    #[test]
    fn doors_see_each_other_across_their_own_frames() {
        let (spaces, doors) = hall_with_door_bays();
        let g = navigation_graph(&spaces, &doors, &[], [0.0; 3], LIMITS, FRAME, &SubspaceParams::default());
        let d2d = door_to_door(&g);
        assert_eq!(d2d.len(), 1, "{:?}", g.edges);
        // Door, its anchor 0.3 m in, straight to the other anchor, the other door.
        let len: f64 = d2d[0].line.windows(2).map(|w| crate::geom::dist2d([w[0][0], w[0][1]], [w[1][0], w[1][1]])).sum();
        assert!((len - (0.3 + 5.05 + 0.3)).abs() < 0.05, "{len} {:?}", d2d[0].line);
        // Without the frames the turned door's bay cuts that line of sight.
        let no_frames = DoorFrame { depth: 0.0, margin: 0.0 };
        let unmeasured: Vec<Door> = doors.iter().map(|d| Door { width_m: None, ..d.clone() }).collect();
        for (ds, f) in [(&doors, no_frames), (&unmeasured, FRAME)] {
            let g = navigation_graph(&spaces, ds, &[], [0.0; 3], LIMITS, f, &SubspaceParams::default());
            assert!(door_to_door(&g).is_empty(), "{:?}", g.edges);
        }
    }

    fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
        (0..3).all(|i| (a[i] - b[i]).abs() <= tol)
    }

    /// Two 4 m x 3 m rooms side by side (x 0–4 and 4–8), one door in the wall between them.
    fn two_rooms(width: f64) -> (Vec<SpaceOut>, Vec<Door>) {
        let spaces = vec![space(1, SpaceKind::Room, 0.0, rect(0.0, 0.0, 4.0, 3.0)), space(2, SpaceKind::Room, 0.0, rect(4.0, 0.0, 8.0, 3.0))];
        (spaces, vec![door(7, [4.0, 1.5, 0.0], width, [Some(1), Some(2)], [1.0, 0.0])])
    }

    #[test]
    fn two_rooms_joined_by_a_door() {
        let (spaces, doors) = two_rooms(0.9);
        // Far from the origin, as a projected CRS would be: the graph is built relative to it.
        let o = [500_000.0, 6_000_000.0, 0.0];
        let shift = |s: &SpaceOut| {
            use geo::MapCoords;
            SpaceOut { polygon: s.polygon.map_coords(|c| geo::Coord { x: c.x + o[0], y: c.y + o[1] }), ..s.clone() }
        };
        let spaces: Vec<SpaceOut> = spaces.iter().map(shift).collect();
        let doors: Vec<Door> = doors.into_iter().map(|d| Door { center: [d.center[0] + o[0], d.center[1] + o[1], 0.0], ..d }).collect();
        let g = navigation_graph(&spaces, &doors, &[], o, LIMITS, FRAME, &SubspaceParams::default());
        // The door node (its id after the door's), then one space node per room (one door each).
        let ids: Vec<(i32, NodeKind, Option<i32>, Option<i32>)> = g.nodes.iter().map(|n| (n.id, n.kind, n.space, n.door)).collect();
        assert_eq!(
            ids,
            [(1_000_007, NodeKind::Door, None, Some(7)), (1_400_000, NodeKind::Space, Some(1), None), (1_400_001, NodeKind::Space, Some(2), None)]
        );
        // Each room's space node lies near its pole, the room's centre.
        for (n, cx) in g.nodes[1..].iter().zip([2.0, 6.0]) {
            assert!(close(n.at, [cx + o[0], 1.5 + o[1], 0.0], 0.05), "{n:?}");
        }
        // One edge per room from the door to its space node, the line from the door itself.
        let ends: Vec<(i32, i32, i32, bool)> = g.edges.iter().map(|e| (e.id, e.source, e.target, e.wheelchair)).collect();
        assert_eq!(ends, [(1_000_000, 1_000_007, 1_400_000, true), (1_000_001, 1_000_007, 1_400_001, true)]);
        for (e, n) in g.edges.iter().zip(&g.nodes[1..]) {
            assert_eq!(e.line[0], doors[0].center);
            assert!(close(*e.line.last().unwrap(), n.at, 1e-9), "{:?} ends at {:?}", e.line, n.at);
        }
        // The line enters the room door_approach (0.3 m) along the door's normal.
        assert!(close(g.edges[0].line[1], [3.7 + o[0], 1.5 + o[1], 0.0], 0.011), "{:?}", g.edges[0].line);
        assert!(close(g.edges[1].line[1], [4.3 + o[0], 1.5 + o[1], 0.0], 0.011), "{:?}", g.edges[1].line);
    }

    #[test]
    fn a_narrow_door_closes_its_edges_to_wheelchairs() {
        let (spaces, doors) = two_rooms(0.7);
        let g = navigation_graph(&spaces, &doors, &[], [0.0; 3], LIMITS, FRAME, &SubspaceParams::default());
        assert_eq!(g.edges.len(), 2);
        assert!(g.edges.iter().all(|e| !e.wheelchair));
        // Unmeasured width and height: open.
        let doors = vec![Door { width_m: None, height_m: None, ..doors[0].clone() }];
        let g = navigation_graph(&spaces, &doors, &[], [0.0; 3], LIMITS, FRAME, &SubspaceParams::default());
        assert!(g.edges.iter().all(|e| e.wheelchair));
    }

    #[test]
    fn a_door_without_spaces_is_a_lone_node() {
        let (spaces, _) = two_rooms(0.9);
        let doors = [door(3, [20.0, 0.0, 0.0], 0.9, [None, None], [1.0, 0.0])];
        let g = navigation_graph(&spaces, &doors, &[], [0.0; 3], LIMITS, FRAME, &SubspaceParams::default());
        assert_eq!(g.nodes[0].id, 1_000_003);
        // The rooms have no portal: each is one space node, no edge.
        assert_eq!(g.nodes.len(), 3);
        assert!(g.edges.is_empty());
    }

    /// A room at floor 0 (x 0–4), a flight (x 4–8) from z 0 up to z 3, a room at floor 3 (x 8–12).
    fn two_storeys(kind: SpaceKind) -> (Vec<SpaceOut>, Vec<NavStairEnd>) {
        let spaces = vec![
            space(10, SpaceKind::Room, 0.0, rect(0.0, 0.0, 4.0, 3.0)),
            space(11, kind, 0.0, rect(4.0, 0.0, 8.0, 3.0)),
            space(12, SpaceKind::Room, 3.0, rect(8.0, 0.0, 12.0, 3.0)),
        ];
        let ends = vec![
            NavStairEnd { id: 1, at: [4.2, 1.5, 0.0], stair_space: 11, floor_space: Some(10), top: false, approach: Some([3.5, 1.5, 0.0]) },
            NavStairEnd { id: 2, at: [7.8, 1.5, 3.0], stair_space: 11, floor_space: Some(12), top: true, approach: Some([8.5, 1.5, 3.0]) },
        ];
        (spaces, ends)
    }

    #[test]
    fn a_flight_is_one_edge_from_bottom_to_top() {
        let (spaces, ends) = two_storeys(SpaceKind::Stair);
        let g = navigation_graph(&spaces, &[], &ends, [0.0; 3], LIMITS, FRAME, &SubspaceParams::default());
        let ids: Vec<(i32, NodeKind, Option<i32>)> = g.nodes.iter().map(|n| (n.id, n.kind, n.space)).collect();
        assert_eq!(
            ids,
            [
                (1_200_001, NodeKind::Stair, Some(11)),
                (1_200_002, NodeKind::Stair, Some(11)),
                (1_400_000, NodeKind::Space, Some(10)),
                (1_400_001, NodeKind::Space, Some(12)),
            ]
        );
        // Spaces in order: the lower room's edge, the flight, the upper room's edge.
        let ends_of: Vec<(i32, i32, i32, bool)> = g.edges.iter().map(|e| (e.id, e.source, e.target, e.wheelchair)).collect();
        assert_eq!(
            ends_of,
            [(1_000_000, 1_200_001, 1_400_000, true), (1_000_001, 1_200_001, 1_200_002, false), (1_000_002, 1_200_002, 1_400_001, true)]
        );
        assert_eq!(g.edges[1].line, vec![ends[0].at, ends[1].at]);
        // A room's edge starts at the stair end (its height), then its approach point, at the room's floor.
        let up = &g.edges[2];
        assert_eq!(up.line[0], ends[1].at);
        assert!(close(up.line[1], [8.5, 1.5, 3.0], 0.011), "{:?}", up.line);
        assert!(up.line[1..].iter().all(|p| p[2] == 3.0));
        // A ramp that rises 3 m over its 3.6 m run is too steep for a wheelchair (limit 1:12) ...
        let (spaces, mut ends) = two_storeys(SpaceKind::Slope);
        let g = navigation_graph(&spaces, &[], &ends, [0.0; 3], LIMITS, FRAME, &SubspaceParams::default());
        assert!(!g.edges[1].wheelchair);
        // ... one that rises 0.25 m over it (1:14.4) is open, and one of 0.31 m (1:11.6) is not.
        for (rise, open) in [(0.25, true), (0.31, false)] {
            ends[1].at[2] = rise;
            let g = navigation_graph(&spaces, &[], &ends, [0.0; 3], LIMITS, FRAME, &SubspaceParams::default());
            assert_eq!(g.edges[1].wheelchair, open, "rise {rise}");
        }
    }

    #[test]
    fn a_dog_leg_stair_is_walked_flight_by_flight() {
        // One stair space, two flights with a landing (z 1.5) between them: bottom A and top B of the first,
        // bottom C and top D of the second; D stands over A's side, 3.1 m above it.
        let ends = [([0.0, 0.0, 0.0], false), ([1.0, 2.0, 1.5], true), ([-1.0, 1.6, 1.6], false), ([0.0, 0.5, 3.1], true)];
        assert_eq!(flight_pairs(&ends), [(0, 1), (2, 3)], "no edge from the first step to the last (A to D), none down (C to B)");
        // A plain flight, and two passes whose ends did not merge: each bottom reaches its nearest lowest top.
        assert_eq!(flight_pairs(&[([0.0; 3], false), ([3.0, 0.0, 2.0], true)]), [(0, 1)]);
        let twice = [([0.0; 3], false), ([0.3, 0.0, 0.0], false), ([3.0, 0.0, 2.0], true)];
        assert_eq!(flight_pairs(&twice), [(0, 2), (1, 2)]);
        // A top with no bottom below it still joins the nearest bottom.
        assert_eq!(flight_pairs(&[([0.0, 0.0, 1.0], false), ([3.0, 0.0, 0.5], true)]), [(0, 1)]);
        // In the graph: the stair's edges are the two flights, ending on the landing's side, and no other.
        let spaces = vec![space(11, SpaceKind::Stair, 0.0, rect(-2.0, -1.0, 2.0, 3.0))];
        let nav_ends: Vec<NavStairEnd> = ends
            .iter()
            .enumerate()
            .map(|(i, &(at, top))| NavStairEnd { id: i as i32 + 1, at, stair_space: 11, floor_space: None, top, approach: None })
            .collect();
        // An end whose floor space was taken for its own stair is no portal of the stair: no self-loop.
        let mut nav_ends = nav_ends;
        nav_ends[0].floor_space = Some(11);
        let g = navigation_graph(&spaces, &[], &nav_ends, [0.0; 3], LIMITS, FRAME, &SubspaceParams::default());
        let pairs: Vec<(i32, i32)> = g.edges.iter().map(|e| (e.source - STAIR_BASE, e.target - STAIR_BASE)).collect();
        assert_eq!(pairs, [(1, 2), (3, 4)]);
    }

    #[test]
    fn a_door_into_a_flight_joins_its_nearest_end() {
        let (spaces, ends) = two_storeys(SpaceKind::Stair);
        // A door from the upper room straight into the flight, near its top.
        let doors = [door(4, [8.0, 2.5, 3.0], 0.9, [Some(11), Some(12)], [1.0, 0.0])];
        let g = navigation_graph(&spaces, &doors, &ends, [0.0; 3], LIMITS, FRAME, &SubspaceParams::default());
        // The flight (second space) makes its bottom-to-top edge, then the door's straight join to the top end,
        // closed to wheelchairs (a stair); the upper room's graph joins the door and the top end again, through the room.
        let join = NavEdge { id: 1_000_002, source: 1_000_004, target: 1_200_002, wheelchair: false, line: vec![doors[0].center, ends[1].at] };
        assert_eq!(g.edges[2], join, "{:?}", g.edges);
        assert!(!g.edges.iter().any(|e| e.source == 1_000_004 && e.target == 1_200_001), "{:?}", g.edges);
        assert!(g.edges[3..].iter().all(|e| e.line.len() > 2 && e.wheelchair), "{:?}", g.edges);
    }
}
