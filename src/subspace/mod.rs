//! Subspacing along the 2D medial axis and the navigation graph (thesis §4.4).
//!
//! (Interim: one node per space joined straight to its portals; the medial-axis version replaces it.)

use geo::MultiPolygon;
use serde::{Deserialize, Serialize};

/// Parameters of subspacing.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SubspaceParams {}

/// What a node of a space's graph is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SubNodeKind {
    /// The portal with this index.
    Door(i64),
    /// Where branches meet.
    Junction,
    /// The space's own node.
    Space,
}

/// A node.
#[derive(Debug, Clone, PartialEq)]
pub struct SubNode {
    /// Position.
    pub pos: [f64; 2],
    /// Kind.
    pub kind: SubNodeKind,
}

/// An edge.
#[derive(Debug, Clone, PartialEq)]
pub struct SubEdge {
    /// Node index.
    pub a: usize,
    /// Node index.
    pub b: usize,
    /// Geometry.
    pub line: Vec<[f64; 2]>,
}

/// A space's graph.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SubspaceGraph {
    /// Nodes.
    pub nodes: Vec<SubNode>,
    /// Edges.
    pub edges: Vec<SubEdge>,
}

/// Interim: the pole joined to every portal.
pub fn navigate_space(polygon: &MultiPolygon<f64>, doors: &[(i64, [f64; 2])], _p: &SubspaceParams) -> SubspaceGraph {
    let c = crate::spaces::pole_of_inaccessibility(polygon, 0.05);
    let mut g = SubspaceGraph { nodes: vec![SubNode { pos: c, kind: SubNodeKind::Space }], edges: vec![] };
    for (id, p) in doors {
        g.nodes.push(SubNode { pos: *p, kind: SubNodeKind::Door(*id) });
        g.edges.push(SubEdge { a: 0, b: g.nodes.len() - 1, line: vec![c, *p] });
    }
    g
}
