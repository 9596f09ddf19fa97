//! Accessibility of the cells and Transitions (thesis §4.3.4): the slope
//! edges too steep for a wheelchair, and the gradient and wheelchair
//! attributes of spaces and doors.

use std::collections::{BTreeMap, BTreeSet, HashSet};

use crate::indoorgml::layers::edge_line;
use crate::model::{GraphKind, NavModel, Node, Space, SpaceKind};

/// Edges on a slope (an end node in a slope space) whose own rise over run
/// exceeds `limit`: closed to wheelchairs in the export.
pub(super) fn steep_ramp_edges(model: &NavModel, limit: f64) -> HashSet<(GraphKind, i64)> {
    let slopes: BTreeSet<i64> = model.spaces.iter().filter(|s| s.kind == SpaceKind::Slope).map(|s| s.id).collect();
    if slopes.is_empty() {
        return HashSet::new();
    }
    let nodes: BTreeMap<i64, &Node> = model.nodes.iter().map(|n| (n.id, n)).collect();
    let mut out = HashSet::new();
    for e in model.edges.iter().filter(|e| e.wheelchair) {
        let (Some(a), Some(b)) = (nodes.get(&e.source), nodes.get(&e.target)) else { continue };
        let on_slope = [a, b].iter().any(|n| n.door_id.is_none() && n.space_id.is_some_and(|s| slopes.contains(&s)));
        let line = edge_line(e, &model.nodes.iter().map(|n| (n.id, n.pos)).collect());
        let run: f64 = line.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum();
        let rise = (b.pos[2] - a.pos[2]).abs();
        if on_slope && run > 0.0 && rise / run > limit {
            out.insert((e.graph, e.id));
        }
    }
    out
}

/// The lowest and the highest node of a slope or stair in the connectivity
/// graph (its ends); `None` for other kinds or without two nodes.
pub(super) fn ends_span(model: &NavModel, s: &Space) -> Option<([f64; 3], [f64; 3])> {
    if !matches!(s.kind, SpaceKind::Slope | SpaceKind::Stair) {
        return None;
    }
    let nodes: Vec<&Node> = model
        .nodes
        .iter()
        .filter(|n| n.graph == GraphKind::Connectivity && n.space_id == Some(s.id) && n.door_id.is_none())
        .collect();
    let lo = nodes.iter().min_by(|a, b| a.pos[2].total_cmp(&b.pos[2]))?;
    let hi = nodes.iter().max_by(|a, b| a.pos[2].total_cmp(&b.pos[2]))?;
    (hi.id != lo.id).then_some((lo.pos, hi.pos))
}

/// Rise over run of a slope or stair between its ends ([`ends_span`]).
pub(super) fn gradient(model: &NavModel, s: &Space) -> Option<f64> {
    let (lo, hi) = ends_span(model, s)?;
    let run = (hi[0] - lo[0]).hypot(hi[1] - lo[1]);
    (run > 0.0).then(|| (hi[2] - lo[2]) / run)
}

/// Wheelchair flag of the connectivity edges of `pick` nodes: true when all
/// are accessible, `None` without edges.
fn edges_wheelchair(model: &NavModel, pick: impl Fn(&Node) -> bool) -> Option<bool> {
    let ids: BTreeSet<i64> = model.nodes.iter().filter(|n| n.graph == GraphKind::Connectivity && pick(n)).map(|n| n.id).collect();
    let flags: Vec<bool> = model
        .edges
        .iter()
        .filter(|e| e.graph == GraphKind::Connectivity && (ids.contains(&e.source) || ids.contains(&e.target)))
        .map(|e| e.wheelchair)
        .collect();
    (!flags.is_empty()).then(|| flags.iter().all(|f| *f))
}

pub(super) fn door_wheelchair(model: &NavModel, door: i64) -> Option<bool> {
    edges_wheelchair(model, |n| n.door_id == Some(door))
}

/// A space is accessible when an accessible edge reaches it; a stair or
/// slope when its own (in-space) edges are accessible.
pub(super) fn space_wheelchair(model: &NavModel, space: i64) -> Option<bool> {
    let ids: BTreeSet<i64> = model
        .nodes
        .iter()
        .filter(|n| n.graph == GraphKind::Connectivity && n.space_id == Some(space) && n.door_id.is_none())
        .map(|n| n.id)
        .collect();
    let inner: Vec<bool> = model
        .edges
        .iter()
        .filter(|e| e.graph == GraphKind::Connectivity && ids.contains(&e.source) && ids.contains(&e.target) && e.source != e.target)
        .map(|e| e.wheelchair)
        .collect();
    if !inner.is_empty() {
        return Some(inner.iter().all(|f| *f));
    }
    let touching: Vec<bool> = model
        .edges
        .iter()
        .filter(|e| e.graph == GraphKind::Connectivity && (ids.contains(&e.source) || ids.contains(&e.target)))
        .map(|e| e.wheelchair)
        .collect();
    (!touching.is_empty()).then(|| touching.iter().any(|f| *f))
}
