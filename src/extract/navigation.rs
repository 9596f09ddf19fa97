//! Glue of the subspace stage (§4.4): the navigation graph from each space's
//! polygon and its portals (doors and stair ends), via
//! [`crate::subspace::navigate_space`]; stairs and slopes as one edge from
//! bottom to top along the flight. Written as `graph = 'navigation'` rows
//! of `indoor.node` / `indoor.edge`.
//!
//! Node ids: doors `1_000_000 + door id`, stair ends `1_200_000 + id`,
//! subspace and space nodes from `1_400_000`; edge ids from `1_000_000`
//! (connectivity ids stay below).

use std::collections::HashMap;

use tokio_postgres::Transaction;

use super::{ExtractError, Input, SpaceOut, what};
use crate::config::Config;
use crate::db::copy::CopyWriter;
use crate::model::SpaceKind;
use crate::geom::sq_dist3d;
use crate::subspace::portal::{Portal, Toward, anchor};
use crate::subspace::{self, SubNodeKind};

const DOOR_BASE: i32 = 1_000_000;
const STAIR_BASE: i32 = 1_200_000;
const SUB_BASE: i32 = 1_400_000;
const EDGE_BASE: i32 = 1_000_000;

#[derive(Debug, Clone)]
struct NavNode {
    id: i32,
    kind: &'static str,
    space: Option<i32>,
    door: Option<i32>,
    at: [f64; 3],
}

#[derive(Debug, Clone)]
struct NavEdge {
    source: i32,
    target: i32,
    wheelchair: bool,
    line: Vec<[f64; 3]>,
}

/// Build and write the navigation graph; returns (nodes, edges).
pub async fn build_navigation(tx: &Transaction<'_>, input: &Input, config: &Config, spaces: &[SpaceOut]) -> Result<(usize, usize), ExtractError> {
    let id = input.id;
    let acc = &config.access;
    let mut nodes: Vec<NavNode> = Vec::new();
    let mut edges: Vec<NavEdge> = Vec::new();
    let mut portals: HashMap<i32, Vec<Portal>> = HashMap::new();

    // Door nodes, shared by the door's two spaces.
    let rows = what(
        tx.query(
            "SELECT id, ST_X(geom), ST_Y(geom), ST_Z(geom), width_m, height_m, space_a, space_b, normal_x, normal_y FROM indoor.door WHERE dataset_id = $1 ORDER BY id",
            &[&id],
        )
        .await,
        "reading doors",
    )?;
    for r in &rows {
        let did: i32 = r.get(0);
        let at = [r.get(1), r.get(2), r.get(3)];
        let w: Option<f64> = r.get(4);
        let h: Option<f64> = r.get(5);
        let accessible = w.is_none_or(|w| w >= acc.min_door_width) && h.is_none_or(|h| h >= acc.min_door_height);
        let node = DOOR_BASE + did;
        nodes.push(NavNode { id: node, kind: "door", space: None, door: Some(did), at });
        let toward = match (r.get::<_, Option<f64>>(8), r.get::<_, Option<f64>>(9)) {
            (Some(x), Some(y)) => Toward::Normal([x, y]),
            _ => Toward::Unknown,
        };
        for s in [r.get::<_, Option<i32>>(6), r.get::<_, Option<i32>>(7)].into_iter().flatten() {
            portals.entry(s).or_default().push(Portal { node, at, toward, accessible });
        }
    }
    // Stair ends: a portal of the floor space they lead to and of their stair space.
    let rows = what(
        tx.query(
            "SELECT id, ST_X(geom), ST_Y(geom), ST_Z(geom), stair_space, floor_space, \"end\",
                    ST_X(approach), ST_Y(approach), ST_Z(approach) FROM indoor.stair_end WHERE dataset_id = $1 ORDER BY id",
            &[&id],
        )
        .await,
        "reading stair ends",
    )?;
    let mut flights: HashMap<i32, Vec<(i32, [f64; 3], bool)>> = HashMap::new();
    for r in &rows {
        let eid: i32 = r.get(0);
        let at = [r.get(1), r.get(2), r.get(3)];
        let stair: i32 = r.get(4);
        let node = STAIR_BASE + eid;
        nodes.push(NavNode { id: node, kind: "stair", space: Some(stair), door: None, at });
        let toward = match (r.get::<_, Option<f64>>(7), r.get::<_, Option<f64>>(8), r.get::<_, Option<f64>>(9)) {
            (Some(x), Some(y), Some(z)) => Toward::Point([x, y, z]),
            _ => Toward::Unknown,
        };
        if let Some(f) = r.get::<_, Option<i32>>(5) {
            portals.entry(f).or_default().push(Portal { node, at, toward, accessible: true });
        }
        flights.entry(stair).or_default().push((node, at, r.get::<_, &str>(6) == "top"));
    }

    let mut next = SUB_BASE;
    for s in spaces {
        let ps = portals.get(&s.id).cloned().unwrap_or_default();
        if matches!(s.kind, SpaceKind::Stair | SpaceKind::Slope) {
            // Bottom to top along the flight (§4.4.2).
            let f = flights.get(&s.id).cloned().unwrap_or_default();
            let wheel = s.kind == SpaceKind::Slope;
            for (b, bat, _) in f.iter().filter(|x| !x.2) {
                for (t, tat, _) in f.iter().filter(|x| x.2) {
                    edges.push(NavEdge { source: *b, target: *t, wheelchair: wheel, line: vec![*bat, *tat] });
                }
            }
            // Doors into a stair space join its nearest end.
            for p in &ps {
                if let Some((n, at, _)) = f.iter().min_by(|a, b| sq_dist3d(a.1, p.at).total_cmp(&sq_dist3d(b.1, p.at))) {
                    edges.push(NavEdge { source: p.node, target: *n, wheelchair: false, line: vec![p.at, *at] });
                }
            }
            continue;
        }
        // In local coordinates (relative to the grid origin), so the triangulation stays precise.
        let o = input.grid.origin;
        let anchors: Vec<[f64; 3]> = ps.iter().map(|p| anchor(p, &s.polygon, config.subspace.door_approach)).collect();
        let local: Vec<(i64, [f64; 2])> = anchors.iter().enumerate().map(|(n, a)| (n as i64, [a[0] - o[0], a[1] - o[1]])).collect();
        let poly = {
            use geo::MapCoords;
            s.polygon.map_coords(|c| geo::Coord { x: c.x - o[0], y: c.y - o[1] })
        };
        let mut g = subspace::navigate_space(&poly, &local, &config.subspace);
        for n in &mut g.nodes {
            n.pos = [n.pos[0] + o[0], n.pos[1] + o[1]];
        }
        for e in &mut g.edges {
            for p in &mut e.line {
                *p = [p[0] + o[0], p[1] + o[1]];
            }
        }
        let extra = subspace::shortcuts(&g, &s.polygon, &config.subspace);
        g.edges.extend(extra);
        let mut ids = Vec::with_capacity(g.nodes.len());
        // The portal's own position where its graph starts at an approach point.
        let mut lead: HashMap<i32, [f64; 3]> = HashMap::new();
        for n in &g.nodes {
            match n.kind {
                SubNodeKind::Door(k) => {
                    let p = &ps[k as usize];
                    ids.push(p.node);
                    lead.insert(p.node, p.at);
                }
                other => {
                    let kind = if matches!(other, SubNodeKind::Space) { "space" } else { "subspace" };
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
            let mut line: Vec<[f64; 3]> = e.line.iter().map(|p| [p[0], p[1], s.floor_z]).collect();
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
            let wheel = [a, b].iter().all(|n| ps.iter().find(|p| p.node == *n).is_none_or(|p| p.accessible));
            edges.push(NavEdge { source: a, target: b, wheelchair: wheel, line });
        }
    }

    // Write.
    let cols = ["dataset_id", "id", "graph", "kind", "space_id", "door_id", "geom"];
    let mut w = what(CopyWriter::start(tx, "indoor.node", &cols).await, "COPY navigation nodes")?;
    for n in &nodes {
        w.row(7);
        w.i32(id);
        w.i32(n.id);
        w.text("navigation");
        w.text(n.kind);
        w.opt_i32(n.space);
        w.opt_i32(n.door);
        w.point_z(input.srid, n.at);
    }
    what(w.finish().await, "COPY navigation nodes")?;
    let cols = ["dataset_id", "id", "graph", "source", "target", "cost", "reverse_cost", "wheelchair", "geom"];
    let mut w = what(CopyWriter::start(tx, "indoor.edge", &cols).await, "COPY navigation edges")?;
    for (n, e) in edges.iter().enumerate() {
        let len = crate::model::polyline_length(&e.line);
        w.row(9);
        w.i32(id);
        w.i32(EDGE_BASE + n as i32);
        w.text("navigation");
        w.i32(e.source);
        w.i32(e.target);
        w.f64(len);
        w.f64(len);
        w.bool(e.wheelchair);
        let mut g = Vec::new();
        crate::db::ewkb::linestring_z(&mut g, input.srid, &e.line);
        w.geom(&g);
    }
    what(w.finish().await, "COPY navigation edges")?;
    Ok((nodes.len(), edges.len()))
}
