//! The boundaries between the partitioned cells
//! ([`crate::indoorgml::partition::shared_boundaries`]): each classified as a
//! `navi:ConnectionBoundary` (door | space), `navi:TransferBoundary` (two
//! spaces joined without a door) or plain `core:CellSpaceBoundary`, with a
//! stable id and its dual connectivity Transition.

use std::collections::BTreeMap;

use crate::indoorgml::layers::CellRef;
use crate::indoorgml::options::{CellGeometry, GmlOptions};
use crate::indoorgml::partition::{Footprint, shared_boundaries};
use crate::indoorgml::solid::Floor;
use crate::model::{Edge, GraphKind, NavModel, Node};

use super::cells::{CellPlan, NO_MIN_AREA, partition_params};

/// Class of a cell boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(in crate::indoorgml) enum BoundaryKind {
    /// A door cell meets a space.
    Connection,
    /// Two spaces joined by a connectivity edge meet without a door.
    Transfer,
    /// Two cells touch but are not joined in the graph.
    Plain,
}

/// A boundary ready to write.
pub(in crate::indoorgml) struct BoundaryPlan {
    /// `gml:id`: `CB_{a}_{b}_{n}`, the n-th boundary of the pair.
    pub(in crate::indoorgml) id: String,
    /// Which boundary element.
    pub(in crate::indoorgml) kind: BoundaryKind,
    /// One cell it bounds.
    pub(in crate::indoorgml) a: CellRef,
    /// The other cell.
    pub(in crate::indoorgml) b: CellRef,
    /// The shared polyline at floor level (≥ 2 points).
    pub(in crate::indoorgml) line: Vec<[f64; 2]>,
    /// Bottom of the surface at each vertex of `line`: the higher of the
    /// two cells' floors there.
    pub(in crate::indoorgml) bottom: Vec<f64>,
    /// Bottom of the shared surface.
    pub(in crate::indoorgml) z0: f64,
    /// Top of the shared surface.
    pub(in crate::indoorgml) z1: f64,
    /// The dual connectivity Transition (edge id).
    pub(in crate::indoorgml) dual: Option<i64>,
}

/// The cell of a node for boundary duality: its door's, else its space's.
fn node_cell(n: &Node) -> Option<CellRef> {
    n.door_id.map(CellRef::Door).or(n.space_id.map(CellRef::Space))
}

fn boundary_tag(c: CellRef) -> String {
    match c {
        CellRef::Space(id) => format!("S{id}"),
        CellRef::Door(id) => format!("D{id}"),
    }
}

/// Boundaries between the partitioned cells, classified, with their dual
/// connectivity Transitions (the longest boundary of a cell pair is dual to
/// the lowest-id connectivity edge joining the pair).
pub(super) fn plan_boundaries(model: &NavModel, cells: &[CellPlan], opts: &GmlOptions) -> Vec<BoundaryPlan> {
    if opts.cell_geometry == CellGeometry::None {
        return Vec::new();
    }
    let fps: Vec<Footprint> = cells
        .iter()
        .map(|c| Footprint { cell: c.cell, parts: c.parts.clone(), z0: c.z0, z1: c.z1, nominal: vec![], min_area: NO_MIN_AREA, rank: c.rank })
        .collect();
    let solid = opts.cell_geometry == CellGeometry::Solid;
    let tol = opts.min_vertex_distance_m;
    let by_id: BTreeMap<i64, &Node> = model.nodes.iter().map(|n| (n.id, n)).collect();
    // cell pair → connectivity edges joining it, by id
    let mut joined: BTreeMap<(CellRef, CellRef), Vec<i64>> = BTreeMap::new();
    let mut con: Vec<&Edge> = model.edges.iter().filter(|e| e.graph == GraphKind::Connectivity).collect();
    con.sort_by_key(|e| e.id);
    for e in con {
        let (Some(a), Some(b)) = (by_id.get(&e.source).and_then(|n| node_cell(n)), by_id.get(&e.target).and_then(|n| node_cell(n))) else {
            continue;
        };
        if a != b {
            joined.entry((a.min(b), a.max(b))).or_default().push(e.id);
        }
    }
    let floors: BTreeMap<CellRef, Floor> = cells.iter().map(|c| (c.cell, c.floor)).collect();
    let mut out: Vec<BoundaryPlan> = Vec::new();
    let mut k: BTreeMap<(CellRef, CellRef), usize> = BTreeMap::new();
    for sb in shared_boundaries(&fps, &partition_params(opts)) {
        // the surface stands on the higher of the two floors at each vertex
        let bottom: Vec<f64> =
            sb.line.iter().map(|q| floors[&sb.a].z_at(*q).max(floors[&sb.b].z_at(*q))).collect();
        if solid && sb.z1 - bottom.iter().cloned().fold(sb.z0, f64::max) < tol {
            continue;
        }
        let pair = (sb.a.min(sb.b), sb.a.max(sb.b));
        let door = matches!(sb.a, CellRef::Door(_)) || matches!(sb.b, CellRef::Door(_));
        let kind = if door {
            BoundaryKind::Connection
        } else if joined.contains_key(&pair) {
            BoundaryKind::Transfer
        } else {
            BoundaryKind::Plain
        };
        let n = k.entry(pair).or_default();
        let id = format!("CB_{}_{}_{}", boundary_tag(sb.a), boundary_tag(sb.b), n);
        *n += 1;
        out.push(BoundaryPlan { id, kind, a: sb.a, b: sb.b, line: sb.line, bottom, z0: sb.z0, z1: sb.z1, dual: None });
    }
    // duality: the longest boundary of each joined pair ↔ its first edge
    let length = |l: &[[f64; 2]]| l.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum::<f64>();
    for (pair, edges) in &joined {
        let best = out
            .iter_mut()
            .filter(|b| (b.a.min(b.b), b.a.max(b.b)) == *pair && b.kind != BoundaryKind::Plain)
            .max_by(|x, y| length(&x.line).total_cmp(&length(&y.line)));
        if let Some(b) = best {
            b.dual = edges.first().copied();
        }
    }
    out
}
