//! The three IndoorGML space layers of a [`NavModel`], the cell ↔ State
//! dualities and the inter-layer connections.
//!
//! # Algorithm
//! * **connectivity**: the thick-wall connectivity NRG as stored
//!   (`graph = 'connectivity'`; Flikweert 2019, §4.3.2).
//! * **navigation**: the subspaced graph as stored (`graph = 'navigation'`, §4.4).
//! * **wheelchair**: the accessibility NRG (§4.3.4, §6.3.3): the navigation
//!   layer without the edges where `wheelchair == false`, and without the
//!   nodes that have no edge left.
//!
//! Nodes and edges are ordered by id, so the output does not depend on the
//! order the database returned them in.
//!
//! **Duality** (a cell has at most one dual State and vice versa): a door
//! cell is dual to the connectivity node of that door (kind `door` first,
//! then the lowest id); a space cell to the connectivity node of kind
//! `space` of that space, else to its lowest-id connectivity node (a stair
//! that has only top and bottom nodes is dual to the lower id).
//!
//! **Inter-layer connections**, written navigation → connectivity:
//! a navigation node of a door, a `space` node, or a `stair` node (nearest
//! connectivity stair node of the same space) `EQUALS` its connectivity
//! counterpart; any other navigation node of a space (a subspace node) lies
//! `WITHIN` the dual connectivity node of its space. Every wheelchair node
//! `EQUALS` its navigation node.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use super::GmlError;
use super::error::unique_ids;
use crate::model::{Edge, GraphKind, NavModel, Node, NodeKind};

/// One of the three space layers written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LayerKind {
    /// The thick-wall connectivity NRG.
    Connectivity,
    /// The subspaced navigation graph.
    Navigation,
    /// The navigation graph restricted to wheelchair-accessible edges.
    Wheelchair,
}

impl LayerKind {
    /// All layers, in document order.
    pub const ALL: [LayerKind; 3] = [LayerKind::Connectivity, LayerKind::Navigation, LayerKind::Wheelchair];

    /// Short tag used in gml:ids (`con`, `nav`, `wch`).
    pub fn tag(self) -> &'static str {
        match self {
            LayerKind::Connectivity => "con",
            LayerKind::Navigation => "nav",
            LayerKind::Wheelchair => "wch",
        }
    }

    /// `core:usage` of the SpaceLayer.
    pub fn usage(self) -> &'static str {
        match self {
            LayerKind::Connectivity => "connectivity",
            LayerKind::Navigation => "navigation",
            LayerKind::Wheelchair => "accessibility",
        }
    }

    /// `core:function` of the SpaceLayer.
    pub fn function(self) -> &'static str {
        match self {
            LayerKind::Connectivity => "thick-wall connectivity NRG",
            LayerKind::Navigation => "subspaced navigation graph",
            LayerKind::Wheelchair => "wheelchair",
        }
    }
}

/// The nodes and edges of one layer, ordered by id.
#[derive(Debug, Clone)]
pub struct Layer<'a> {
    /// Which layer.
    pub kind: LayerKind,
    /// States.
    pub nodes: Vec<&'a Node>,
    /// Transitions.
    pub edges: Vec<&'a Edge>,
    /// For each node id, the ids of its edges in this layer (ascending).
    pub incident: BTreeMap<i64, Vec<i64>>,
}

impl Layer<'_> {
    /// True when the layer has no State (it is then not written: a
    /// `core:nodes` needs at least one `core:stateMember`).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
}

/// A primal-space cell: a space or a door.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CellRef {
    /// `indoor.space.id`.
    Space(i64),
    /// `indoor.door.id`.
    Door(i64),
}

/// Topological relation of an inter-layer connection (first `relation` second).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Topo {
    /// Both States stand for the same space.
    Equals,
    /// The first State's space lies inside the second's.
    Within,
}

impl Topo {
    /// The `core:typeOfTopoExpression` code.
    pub fn code(self) -> &'static str {
        match self {
            Topo::Equals => "EQUALS",
            Topo::Within => "WITHIN",
        }
    }
}

/// An `InterLayerConnection` between node `from` of one layer and node `to` of another.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InterLink {
    /// Layer and node id of the first State.
    pub from: (LayerKind, i64),
    /// Layer and node id of the second State.
    pub to: (LayerKind, i64),
    /// How the two relate.
    pub topo: Topo,
}

/// Everything the writer needs about the dual space, computed up front.
#[derive(Debug, Clone)]
pub struct DualSpace<'a> {
    /// Connectivity, navigation, wheelchair, in that order.
    pub layers: [Layer<'a>; 3],
    /// Cell → its dual connectivity node id.
    pub cell_state: BTreeMap<CellRef, i64>,
    /// Connectivity node id → its dual cell.
    pub state_cell: BTreeMap<i64, CellRef>,
    /// Inter-layer connections, navigation→connectivity then wheelchair.
    pub links: Vec<InterLink>,
    /// Node id → position, for every node of the model.
    pub node_pos: HashMap<i64, [f64; 3]>,
}

impl<'a> DualSpace<'a> {
    /// Build the layers, dualities and links of `model`.
    ///
    /// # Errors
    /// [`GmlError::DuplicateId`] when two nodes or two edges share an id,
    /// [`GmlError::DanglingEdge`] when an edge names a node that is not in
    /// its own graph.
    pub fn new(model: &'a NavModel) -> Result<Self, GmlError> {
        unique_ids("node", model.nodes.iter().map(|n| n.id))?;
        unique_ids("edge", model.edges.iter().map(|e| e.id))?;
        let by_id: HashMap<i64, &Node> = model.nodes.iter().map(|n| (n.id, n)).collect();
        for e in &model.edges {
            for end in [e.source, e.target] {
                if by_id.get(&end).is_none_or(|n| n.graph != e.graph) {
                    return Err(GmlError::DanglingEdge { graph: e.graph.as_str(), edge_id: e.id, node_id: end });
                }
            }
        }
        let con = graph_layer(model, LayerKind::Connectivity, GraphKind::Connectivity, |_| true);
        let nav = graph_layer(model, LayerKind::Navigation, GraphKind::Navigation, |_| true);
        let wch = graph_layer(model, LayerKind::Wheelchair, GraphKind::Navigation, |e| e.wheelchair);
        let (cell_state, state_cell) = dualities(model, &con);
        let mut links = navigation_links(&nav, &con, &cell_state);
        links.extend(wch.nodes.iter().map(|n| InterLink {
            from: (LayerKind::Navigation, n.id),
            to: (LayerKind::Wheelchair, n.id),
            topo: Topo::Equals,
        }));
        let node_pos = by_id.into_iter().map(|(id, n)| (id, n.pos)).collect();
        Ok(Self { layers: [con, nav, wch], cell_state, state_cell, links, node_pos })
    }

    /// The layer of `kind`.
    pub fn layer(&self, kind: LayerKind) -> &Layer<'a> {
        &self.layers[LayerKind::ALL.iter().position(|k| *k == kind).expect("listed")]
    }
}

/// Edges of `graph` that pass `keep`, and their nodes. Every node of the
/// graph is kept for the stored graphs; for a filtered layer (`keep` not
/// always true) only nodes with an edge left are kept.
fn graph_layer<'a>(
    model: &'a NavModel,
    kind: LayerKind,
    graph: GraphKind,
    keep: impl Fn(&Edge) -> bool,
) -> Layer<'a> {
    let mut edges: Vec<&Edge> = model.edges.iter().filter(|e| e.graph == graph && keep(e)).collect();
    edges.sort_by_key(|e| e.id);
    let mut incident: BTreeMap<i64, Vec<i64>> = BTreeMap::new();
    for e in &edges {
        incident.entry(e.source).or_default().push(e.id);
        if e.target != e.source {
            incident.entry(e.target).or_default().push(e.id);
        }
    }
    let filtered = kind == LayerKind::Wheelchair;
    let mut nodes: Vec<&Node> = model
        .nodes
        .iter()
        .filter(|n| n.graph == graph && (!filtered || incident.contains_key(&n.id)))
        .collect();
    nodes.sort_by_key(|n| n.id);
    Layer { kind, nodes, edges, incident }
}

/// Cell ↔ connectivity State pairs (see the module doc).
fn dualities(model: &NavModel, con: &Layer) -> (BTreeMap<CellRef, i64>, BTreeMap<i64, CellRef>) {
    let mut cell_state = BTreeMap::new();
    let mut state_cell = BTreeMap::new();
    let doors: BTreeSet<i64> = model.doors.iter().map(|d| d.id).collect();
    let spaces: BTreeSet<i64> = model.spaces.iter().map(|s| s.id).collect();
    // nodes are sorted by id, so the first of a preference class is the lowest id
    let pick = |nodes: &mut dyn Iterator<Item = &&Node>, preferred: NodeKind| {
        let all: Vec<&Node> = nodes.copied().collect();
        all.iter().find(|n| n.kind == preferred).or(all.first()).map(|n| n.id)
    };
    for &d in &doors {
        if let Some(id) = pick(&mut con.nodes.iter().filter(|n| n.door_id == Some(d)), NodeKind::Door) {
            cell_state.insert(CellRef::Door(d), id);
            state_cell.insert(id, CellRef::Door(d));
        }
    }
    for &s in &spaces {
        let free = |n: &&&Node| n.space_id == Some(s) && !state_cell.contains_key(&n.id);
        if let Some(id) = pick(&mut con.nodes.iter().filter(free), NodeKind::Space) {
            cell_state.insert(CellRef::Space(s), id);
            state_cell.insert(id, CellRef::Space(s));
        }
    }
    (cell_state, state_cell)
}

use crate::geom::sq_dist3d as dist2;

/// Navigation → connectivity links (see the module doc).
fn navigation_links(nav: &Layer, con: &Layer, cell_state: &BTreeMap<CellRef, i64>) -> Vec<InterLink> {
    let link = |n: &Node, c: i64, topo| InterLink {
        from: (LayerKind::Navigation, n.id),
        to: (LayerKind::Connectivity, c),
        topo,
    };
    let mut links = Vec::new();
    for n in &nav.nodes {
        let equal: Option<i64> = if let Some(d) = n.door_id {
            con.nodes.iter().find(|c| c.door_id == Some(d)).map(|c| c.id)
        } else {
            match (n.kind, n.space_id) {
                (NodeKind::Space, Some(s)) => {
                    con.nodes.iter().find(|c| c.kind == NodeKind::Space && c.space_id == Some(s)).map(|c| c.id)
                }
                (NodeKind::Stair, Some(s)) => con
                    .nodes
                    .iter()
                    .filter(|c| c.kind == NodeKind::Stair && c.space_id == Some(s))
                    .min_by(|a, b| dist2(a.pos, n.pos).total_cmp(&dist2(b.pos, n.pos)))
                    .map(|c| c.id),
                _ => None,
            }
        };
        if let Some(c) = equal {
            links.push(link(n, c, Topo::Equals));
        } else if let Some(c) = n.space_id.and_then(|s| cell_state.get(&CellRef::Space(s))) {
            links.push(link(n, *c, Topo::Within));
        }
    }
    links
}

/// The walking line of an edge; an edge stored without one (fewer than two
/// points) gets the straight segment between its nodes (`pos`: node id →
/// position).
pub fn edge_line(edge: &Edge, pos: &HashMap<i64, [f64; 3]>) -> Vec<[f64; 3]> {
    if edge.line.len() >= 2 {
        return edge.line.clone();
    }
    match (pos.get(&edge.source).copied(), pos.get(&edge.target).copied()) {
        (Some(a), Some(b)) => vec![a, b],
        _ => edge.line.clone(),
    }
}

/// `core:weight` of a Transition: the cost, or the reverse cost when only
/// that direction is open (pgRouting: negative = closed); none when closed
/// both ways.
pub fn transition_weight(edge: &Edge) -> Option<f64> {
    [edge.cost, edge.reverse_cost].into_iter().find(|c| c.is_finite() && *c >= 0.0)
}

#[cfg(test)]
mod test {
    use super::*;

    fn node(id: i64, graph: GraphKind, kind: NodeKind, space: Option<i64>, door: Option<i64>) -> Node {
        Node { id, graph, kind, space_id: space, door_id: door, pos: [id as f64, 0.0, 0.0] }
    }

    fn edge(id: i64, graph: GraphKind, s: i64, t: i64, wheelchair: bool) -> Edge {
        Edge { id, graph, source: s, target: t, cost: 1.0, reverse_cost: 1.0, wheelchair, line: vec![] }
    }

    /// Stair space 4 with bottom/top nodes only; a door 1 between space 3 and 4.
    fn model() -> NavModel {
        use GraphKind::*;
        use NodeKind as K;
        NavModel {
            nodes: vec![
                node(12, Connectivity, K::Stair, Some(4), None),
                node(11, Connectivity, K::Stair, Some(4), None),
                node(10, Connectivity, K::Space, Some(3), None),
                node(13, Connectivity, K::Door, None, Some(1)),
                node(21, Navigation, K::Subspace, Some(3), None),
                node(22, Navigation, K::Door, None, Some(1)),
                node(23, Navigation, K::Stair, Some(4), None),
                node(24, Navigation, K::Stair, Some(4), None),
            ],
            edges: vec![
                edge(1, Connectivity, 10, 13, true),
                edge(2, Connectivity, 13, 11, true),
                edge(3, Connectivity, 11, 12, false),
                edge(5, Navigation, 21, 22, true),
                edge(6, Navigation, 22, 23, true),
                edge(7, Navigation, 23, 24, false),
            ],
            ..Default::default()
        }
    }

    #[test]
    fn wheelchair_layer_drops_closed_edges_and_isolated_nodes() {
        let m = model();
        let d = DualSpace::new(&m).unwrap();
        let w = d.layer(LayerKind::Wheelchair);
        assert_eq!(w.edges.iter().map(|e| e.id).collect::<Vec<_>>(), vec![5, 6]);
        assert_eq!(w.nodes.iter().map(|n| n.id).collect::<Vec<_>>(), vec![21, 22, 23]);
        assert_eq!(d.layer(LayerKind::Navigation).nodes.len(), 4);
        assert_eq!(d.layer(LayerKind::Connectivity).nodes[0].id, 10, "sorted by id");
    }

    #[test]
    fn dualities_prefer_kind_then_lowest_id() {
        let mut m = model();
        m.spaces = vec![
            crate::model::Space { id: 3, kind: crate::model::SpaceKind::Corridor, floor_z: 0.0, height_m: 3.0, area_m2: 1.0, polygons: vec![], transit: false },
            crate::model::Space { id: 4, kind: crate::model::SpaceKind::Stair, floor_z: 0.0, height_m: 3.0, area_m2: 1.0, polygons: vec![], transit: false },
        ];
        m.doors = vec![crate::model::Door {
            id: 1, center: [0.0; 3], width_m: None, height_m: None, method: "above".into(),
            space_a: Some(3), space_b: Some(4), normal: None,
        }];
        let d = DualSpace::new(&m).unwrap();
        assert_eq!(d.cell_state[&CellRef::Space(3)], 10);
        assert_eq!(d.cell_state[&CellRef::Space(4)], 11);
        assert_eq!(d.cell_state[&CellRef::Door(1)], 13);
        for (c, s) in &d.cell_state {
            assert_eq!(d.state_cell[s], *c, "mutual");
        }
    }

    #[test]
    fn navigation_links_match_doors_stairs_and_subspaces() {
        let mut m = model();
        m.spaces = vec![crate::model::Space { id: 3, kind: crate::model::SpaceKind::Corridor, floor_z: 0.0, height_m: 3.0, area_m2: 1.0, polygons: vec![], transit: false }];
        let d = DualSpace::new(&m).unwrap();
        let to = |n: i64| d.links.iter().find(|l| l.from == (LayerKind::Navigation, n) && l.to.0 == LayerKind::Connectivity).map(|l| (l.to.1, l.topo));
        assert_eq!(to(21), Some((10, Topo::Within)));
        assert_eq!(to(22), Some((13, Topo::Equals)));
        // node 23 at x=23 and 24 at x=24: both nearest to stair node 12 (x=12)
        assert_eq!(to(23), Some((12, Topo::Equals)));
        assert_eq!(d.links.iter().filter(|l| l.to.0 == LayerKind::Wheelchair).count(), 3);
    }

    #[test]
    fn dangling_and_duplicate_ids_are_reported() {
        let mut m = model();
        m.edges.push(edge(9, GraphKind::Navigation, 21, 10, true));
        assert!(matches!(DualSpace::new(&m), Err(GmlError::DanglingEdge { edge_id: 9, node_id: 10, .. })));
        let mut m = model();
        m.nodes.push(node(10, GraphKind::Navigation, NodeKind::Space, Some(3), None));
        assert!(matches!(DualSpace::new(&m), Err(GmlError::DuplicateId { what: "node", id: 10 })));
    }

    #[test]
    fn weight_uses_the_open_direction() {
        let mut e = edge(1, GraphKind::Navigation, 1, 2, true);
        e.cost = -1.0;
        e.reverse_cost = 2.5;
        assert_eq!(transition_weight(&e), Some(2.5));
        e.reverse_cost = -1.0;
        assert_eq!(transition_weight(&e), None);
    }
}
