//! Subspacing along the 2D medial axis and the navigation graph (thesis §4.4).
//!
//! Pure geometry: the glue ([`crate::pipeline::subspace`]) reads the spaces, doors and
//! stair ends, calls [`graph::navigation_graph`] (which calls
//! [`navigate_space`] per space), and writes its nodes and edges
//! (`graph = 'navigation'`, [`crate::db::io::extraction::write_navigation`]).
//!
//! | file | algorithm | thesis |
//! |---|---|---|
//! | [`medial`] | chordal medial axis from a constrained Delaunay triangulation (spade), pruned | §2.4.1, §4.4.1 |
//! | [`navigate`] | door projections, junctions, axis chains, node merging, door-to-door edges | §4.4.1 (Alg. 4.3-4.5), §6.3.4, §7.4 |
//! | [`graph`] | the dataset's navigation graph: every space's graph joined at doors and stair ends, flights bottom to top, node and edge ids | §4.4, §4.4.2 |
//!
//! # Example
//! ```
//! use indoorload::subspace::{navigate_space, SubNodeKind, SubspaceParams};
//! use geo::{polygon, MultiPolygon};
//! // a 10 m x 2 m corridor with doors in both long walls
//! let c = MultiPolygon(vec![polygon![(x: 0., y: 0.), (x: 10., y: 0.), (x: 10., y: 2.), (x: 0., y: 2.)]]);
//! let g = navigate_space(&c, &[(1, [2.0, 0.0]), (2, [8.0, 2.0])], &SubspaceParams::default());
//! assert_eq!(g.nodes.iter().filter(|n| matches!(n.kind, SubNodeKind::Door(_))).count(), 2);
//! assert!(!g.edges.is_empty());
//! ```

use serde::{Deserialize, Serialize};

use crate::params::{LegacyKeys, ParamError, check_count, check_nonneg, check_range};

pub mod graph;
pub mod medial;
pub mod navigate;
pub mod portal;
pub mod corners;
pub mod shortcuts;

pub use medial::{MedialAxis, medial_axis};
pub use navigate::{navigate_space, navigate_space_in};
pub use shortcuts::shortcuts;

/// Parameters of subspacing (thesis §4.4, §6.3.4, §7.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SubspaceParams {
    /// Largest boundary segment before triangulating, metres. The chordal axis
    /// is exact for parallel walls at any step; finer steps follow curved and
    /// oblique walls more closely. 0.1 m ≈ 1.5 voxels of 7 cm, below the
    /// 0.21 m Douglas-Peucker tolerance of the polygon, so no simplified
    /// corner is missed. Cost grows linearly with perimeter / step.
    pub densify_step: f64,
    /// Axis branches protruding less than this many metres beyond the
    /// `√2 · r` a right-angled corner produces are pruned as noise (§2.4.1;
    /// the thesis removed them with a coarser Douglas-Peucker tolerance, §5.2.6).
    /// 0.5 m: wall bumps and door recesses (wall thickness 0.1-0.3 m) go, a
    /// niche a person can stand in stays.
    pub prune_length: f64,
    /// Subspace (junction) nodes joined by an axis edge shorter than this many
    /// metres are merged (§6.3.4, Figure 6.16). 0.5 m: about one stride;
    /// doors opposite each other across a corridor share one axis node.
    pub merge_distance: f64,
    /// Add a straight edge between every two doors of a space that can see
    /// each other (Liu & Zlatanova 2011, thesis §6.3.4, §7.4).
    pub door_to_door: bool,
    /// Douglas-Peucker tolerance applied to axis edge lines, metres (only
    /// where the result stays inside); 0 keeps every axis vertex.
    pub line_simplify: f64,
    /// Straight shortcut edges across a space (`[subspace.shortcut]`).
    pub shortcut: ShortcutParams,
    /// Nodes at a space's inner corners, so routes cut them (`[subspace.corner]`).
    pub corner: corners::CornerParams,
    /// How far inside its space, along its normal, a door node's graph
    /// starts, m ([`portal::anchor`]; so a door-to-door edge along a wall
    /// does not run on the wall; about a wall's thickness).
    pub door_approach: f64,
}

impl Default for SubspaceParams {
    fn default() -> Self {
        Self {
            densify_step: 0.1,
            prune_length: 0.5,
            merge_distance: 0.5,
            door_to_door: true,
            line_simplify: 0.05,
            shortcut: ShortcutParams::default(),
            corner: corners::CornerParams::default(),
            door_approach: 0.3,
        }
    }
}

impl SubspaceParams {
    /// Range checks.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("subspace.densify_step", self.densify_step, 0.0, 5.0)?;
        check_nonneg("subspace.prune_length", self.prune_length, 100.0)?;
        check_nonneg("subspace.merge_distance", self.merge_distance, 100.0)?;
        check_nonneg("subspace.line_simplify", self.line_simplify, 10.0)?;
        check_range("subspace.shortcut.gain", self.shortcut.gain, 0.0, 1.0)?;
        check_count("subspace.shortcut.max_nodes", self.shortcut.max_nodes, 0, 2000)?;
        check_range("subspace.corner.clearance", self.corner.clearance, 0.05, 2.0)?;
        check_range("subspace.corner.min_turn_deg", self.corner.min_turn_deg, 1.0, 179.0)?;
        check_nonneg("subspace.corner.min_edge", self.corner.min_edge, 10.0)?;
        check_nonneg("subspace.corner.simplify", self.corner.simplify, 2.0)?;
        check_count("subspace.corner.max_nodes", self.corner.max_nodes, 0, 1000)?;
        check_nonneg("subspace.door_approach", self.door_approach, 5.0)
    }
}

/// What a subspace node stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SubNodeKind {
    /// The door with this id (contract `node.kind = 'door'`).
    Door(i64),
    /// A node on the medial axis: a door's projection or a meeting of three
    /// or more branches (contract `node.kind = 'subspace'`).
    Junction,
    /// The single node of a space with at most one door, at its pole of
    /// inaccessibility (contract `node.kind = 'space'`).
    Space,
}

/// A node of a space's navigation graph.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SubNode {
    /// Position, world coordinates (a door node is the door's point, moved at
    /// most a centimetre inside when it lay on or outside the polygon).
    pub pos: [f64; 2],
    /// Door, junction or space.
    pub kind: SubNodeKind,
}

/// An edge of a space's navigation graph.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SubEdge {
    /// Index of one end in [`SubspaceGraph::nodes`].
    pub a: usize,
    /// Index of the other end.
    pub b: usize,
    /// The route from `a` to `b` (first point `nodes[a].pos`, last `nodes[b].pos`), inside the polygon.
    pub line: Vec<[f64; 2]>,
}

impl SubEdge {
    /// Length of the line in metres (the edge cost).
    pub fn length(&self) -> f64 {
        self.line.windows(2).map(|w| medial::dist(w[0], w[1])).sum()
    }
}

/// Navigation graph of one space.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SubspaceGraph {
    /// Nodes: the doors first, in input order, then junctions / the space node.
    pub nodes: Vec<SubNode>,
    /// Edges.
    pub edges: Vec<SubEdge>,
}

impl LegacyKeys for SubspaceParams {
    const MOVED: &'static [(&'static str, &'static str)] = &[
        ("shortcut_gain", "shortcut.gain"),
        ("shortcut_max_nodes", "shortcut.max_nodes"),
    ];
}

/// Straight shortcut edges across a space ([`shortcuts()`], `[subspace.shortcut]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShortcutParams {
    /// A straight segment between two nodes of a space's graph becomes a
    /// shortcut edge when it is shorter than this share of the way along the
    /// graph ([`shortcuts()`]; 0.9: at least 10 % shorter, so a walk across a
    /// room is not forced round the axis, while near-straight axis runs get none).
    pub gain: f64,
    /// Spaces whose graph has more nodes than this get no shortcuts
    /// ([`shortcuts()`]: the all-pairs search is cubic; 80 nodes take about a
    /// millisecond).
    pub max_nodes: usize,
}

impl Default for ShortcutParams {
    fn default() -> Self {
        Self {
            gain: 0.9,
            max_nodes: 80,
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use geo::{Contains, LineString, MultiPolygon, Polygon, polygon};

    fn all_inside(p: &MultiPolygon<f64>, g: &SubspaceGraph) {
        for e in &g.edges {
            let ls = LineString::from(e.line.iter().map(|q| (q[0], q[1])).collect::<Vec<_>>());
            assert!(p.contains(&ls), "edge {}-{} leaves the polygon: {:?}", e.a, e.b, e.line);
            assert_eq!(e.line[0], g.nodes[e.a].pos);
            assert_eq!(*e.line.last().unwrap(), g.nodes[e.b].pos);
        }
    }

    fn connected(g: &SubspaceGraph) -> bool {
        let n = g.nodes.len();
        let mut seen = vec![false; n];
        let mut stack = vec![0];
        while let Some(v) = stack.pop() {
            if std::mem::replace(&mut seen[v], true) {
                continue;
            }
            for e in &g.edges {
                if e.a == v {
                    stack.push(e.b);
                }
                if e.b == v {
                    stack.push(e.a);
                }
            }
        }
        seen.iter().all(|&s| s)
    }

    fn l_corridor() -> MultiPolygon<f64> {
        // legs 2 m wide: along x from 0 to 10, up along y from 0 to 10 at x 8..10
        MultiPolygon(vec![polygon![(x: 0., y: 0.), (x: 10., y: 0.), (x: 10., y: 10.), (x: 8., y: 10.), (x: 8., y: 2.), (x: 0., y: 2.)]])
    }

    #[test]
    fn l_corridor_with_three_doors_has_one_junction_and_edges_inside() {
        let p = l_corridor();
        // door at the west end, one at the north end, one in the south wall of the horizontal leg
        let doors = [(1, [0.0, 1.0]), (2, [9.0, 10.0]), (3, [4.0, 0.0])];
        let params = SubspaceParams { door_to_door: false, ..Default::default() };
        let g = navigate_space(&p, &doors, &params);
        all_inside(&p, &g);
        assert!(connected(&g), "{g:?}");
        let doors_n = g.nodes.iter().filter(|n| matches!(n.kind, SubNodeKind::Door(_))).count();
        assert_eq!(doors_n, 3);
        // the door-3 projection on the axis (x = 4, y = 1) is the only junction:
        // the turn of the L is a bend, not a junction
        let j: Vec<_> = g.nodes.iter().filter(|n| n.kind == SubNodeKind::Junction).collect();
        let three_way: Vec<_> = (0..g.nodes.len())
            .filter(|&v| g.nodes[v].kind == SubNodeKind::Junction)
            .filter(|&v| g.edges.iter().filter(|e| e.a == v || e.b == v).count() >= 3)
            .collect();
        assert_eq!(three_way.len(), 1, "junctions {j:?}\nedges {:?}", g.edges);
        let jp = g.nodes[three_way[0]].pos;
        assert!((jp[0] - 4.0).abs() < 0.15 && (jp[1] - 1.0).abs() < 0.15, "{jp:?}");
        // the route from door 1 to door 2 follows the axis: about 1 + 8 + 8 + 1... along the centre
        let len: f64 = g.edges.iter().map(|e| e.length()).sum();
        assert!(len > 17.0 && len < 21.0, "total {len}");
    }

    #[test]
    fn door_to_door_edge_in_a_wide_hall_is_straight() {
        let hall = MultiPolygon(vec![polygon![(x: 0., y: 0.), (x: 12., y: 0.), (x: 12., y: 8.), (x: 0., y: 8.)]]);
        let (d1, d2) = ([0.0, 1.0], [12.0, 7.0]);
        let g = navigate_space(&hall, &[(1, d1), (2, d2)], &SubspaceParams::default());
        all_inside(&hall, &g);
        let direct = g
            .edges
            .iter()
            .find(|e| (e.a == 0 && e.b == 1) || (e.a == 1 && e.b == 0))
            .expect("a door-to-door edge");
        let euclid = ((12.0f64).powi(2) + 6.0f64.powi(2)).sqrt();
        assert!((direct.length() - euclid).abs() < 0.01, "{} vs {euclid}", direct.length());
        assert_eq!(direct.line.len(), 2);
        // and there is also the route along the axis, longer
        assert!(g.edges.len() > 1);
    }

    #[test]
    fn no_door_to_door_edge_around_a_corner() {
        let p = l_corridor();
        let g = navigate_space(&p, &[(1, [0.0, 1.0]), (2, [9.0, 10.0])], &SubspaceParams::default());
        all_inside(&p, &g);
        assert!(connected(&g));
        assert!(!g.edges.iter().any(|e| e.line.len() == 2 && e.a < 2 && e.b < 2), "the doors cannot see each other");
    }

    #[test]
    fn one_door_room_gets_a_space_node_at_the_pole() {
        let room = MultiPolygon(vec![polygon![(x: 0., y: 0.), (x: 4., y: 0.), (x: 4., y: 3.), (x: 0., y: 3.)]]);
        let g = navigate_space(&room, &[(7, [4.0, 1.5])], &SubspaceParams::default());
        all_inside(&room, &g);
        assert_eq!(g.nodes.len(), 2);
        assert_eq!(g.nodes[0].kind, SubNodeKind::Door(7));
        assert_eq!(g.nodes[1].kind, SubNodeKind::Space);
        assert!((g.nodes[1].pos[1] - 1.5).abs() < 0.02);
        assert_eq!(g.edges.len(), 1);
        assert_eq!(g.edges[0].line.len(), 2);
    }

    #[test]
    fn one_door_room_around_a_column_goes_along_the_axis() {
        // 8 x 6 room, a long cabinet between the door (north wall) and the
        // pole (in the wider southern band): the route must go round it
        let ext = LineString::from(vec![(0., 0.), (8., 0.), (8., 6.), (0., 6.), (0., 0.)]);
        let hole = LineString::from(vec![(1., 3.5), (1., 4.5), (7., 4.5), (7., 3.5), (1., 3.5)]);
        let room = MultiPolygon(vec![Polygon::new(ext, vec![hole])]);
        let g = navigate_space(&room, &[(1, [4.0, 6.0])], &SubspaceParams::default());
        all_inside(&room, &g);
        assert_eq!(g.nodes[1].kind, SubNodeKind::Space);
        assert!(g.nodes[1].pos[1] < 3.5, "pole {:?} should be in the southern band", g.nodes[1].pos);
        assert_eq!(g.edges.len(), 1, "{g:?}");
        let straight = ((g.nodes[1].pos[0] - 4.0).powi(2) + (g.nodes[1].pos[1] - 6.0).powi(2)).sqrt();
        assert!(g.edges[0].line.len() > 2 && g.edges[0].length() > straight + 2.0, "{:?}", g.edges[0]);
    }

    #[test]
    fn far_door_outside_the_polygon_is_snapped_inside() {
        let room = MultiPolygon(vec![polygon![(x: 0., y: 0.), (x: 10., y: 0.), (x: 10., y: 2.), (x: 0., y: 2.)]]);
        let g = navigate_space(&room, &[(1, [3.0, -0.1]), (2, [7.0, 2.1])], &SubspaceParams::default());
        all_inside(&room, &g);
        assert!(connected(&g));
        assert!(g.nodes[0].pos[1] > 0.0 && g.nodes[0].pos[1] < 0.02, "{:?}", g.nodes[0]);
    }

    #[test]
    fn projections_closer_than_merge_distance_become_one_node() {
        // doors almost opposite each other across a 2 m corridor: projections 0.3 m apart
        let c = MultiPolygon(vec![polygon![(x: 0., y: 0.), (x: 10., y: 0.), (x: 10., y: 2.), (x: 0., y: 2.)]]);
        let doors = [(1, [0.0, 1.0]), (2, [5.0, 0.0]), (3, [5.3, 2.0]), (4, [10.0, 1.0])];
        let junctions = |p: &SubspaceParams| {
            let g = navigate_space(&c, &doors, p);
            all_inside(&c, &g);
            assert!(connected(&g));
            g.nodes.iter().filter(|n| n.kind == SubNodeKind::Junction).count()
        };
        let no_d2d = SubspaceParams { door_to_door: false, ..Default::default() };
        let unmerged = junctions(&SubspaceParams { merge_distance: 0.0, ..no_d2d.clone() });
        let merged = junctions(&no_d2d);
        assert_eq!(unmerged, merged + 1, "unmerged {unmerged}, merged {merged}");
    }

    #[test]
    fn params_defaults_validate_and_toml_rejects_unknown() {
        SubspaceParams::default().validate().unwrap();
        let p: SubspaceParams = toml::from_str("merge_distance = 1.0\ndoor_to_door = false\n").unwrap();
        assert_eq!(p.merge_distance, 1.0);
        assert!(!p.door_to_door);
        assert!(toml::from_str::<SubspaceParams>("merge = 1.0\n").is_err());
        let bad = SubspaceParams { densify_step: 0.0, ..Default::default() };
        assert_eq!(bad.validate().unwrap_err().param, "subspace.densify_step");
    }
}

