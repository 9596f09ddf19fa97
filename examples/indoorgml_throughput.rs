//! Throughput of the IndoorGML and GeoJSON writers on a synthetic model.
//!
//! `cargo run --release --example indoorgml_throughput [ROOMS]` builds a row
//! of ROOMS (default 20 000) 4 m × 4 m rooms, each with a door onto a shared
//! corridor strip, the connectivity graph (room – door – corridor) and a
//! navigation graph (room – door – corridor subspace node, subspace nodes
//! chained), writes both formats to a discarding sink and prints time, bytes
//! and objects per second.

use std::io::{self, Write};
use std::time::Instant;

use indoorload::indoorgml::{GmlOptions, write_geojson, write_indoorgml};
use indoorload::model::*;

/// Counts the bytes and the XML start tags written to it and drops them.
#[derive(Default)]
struct Count {
    bytes: u64,
    /// `<` not followed by `/`, `?` or `!`: element starts (XML only).
    elements: u64,
    /// Last byte was `<` (a tag may straddle two writes).
    open: bool,
}

impl Write for Count {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.bytes += buf.len() as u64;
        for &b in buf {
            if self.open && !matches!(b, b'/' | b'?' | b'!') {
                self.elements += 1;
            }
            self.open = b == b'<';
        }
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

const ROOM: f64 = 4.0;
const WALL: f64 = 0.2;
const PITCH: f64 = ROOM + WALL;

fn build(rooms: i64) -> NavModel {
    let (x0, y0) = (85_000.0, 446_000.0);
    let rect = |ax: f64, ay: f64, bx: f64, by: f64| Polygon2 {
        exterior: vec![[x0 + ax, y0 + ay], [x0 + bx, y0 + ay], [x0 + bx, y0 + by], [x0 + ax, y0 + by]],
        holes: vec![],
    };
    let corridor_id = rooms + 1;
    let len = rooms as f64 * PITCH;
    let mut m = NavModel { dataset: "throughput".into(), srid: 28992, ..Default::default() };
    m.spaces.push(Space {
        id: corridor_id,
        kind: SpaceKind::Corridor,
        floor_z: 0.0,
        height_m: 3.0,
        area_m2: len * 2.0,
        polygons: vec![rect(0.0, ROOM + WALL, len, ROOM + WALL + 2.0)],
        transit: false,
    });
    let mut next_node = 0;
    let mut next_edge = 0;
    let mut node = |m: &mut NavModel, graph, kind, space_id, door_id, pos: [f64; 3]| {
        next_node += 1;
        m.nodes.push(Node { id: next_node, graph, kind, space_id, door_id, pos });
        next_node
    };
    let mut edge = |m: &mut NavModel, graph, a: (i64, [f64; 3]), b: (i64, [f64; 3]), wheelchair| {
        next_edge += 1;
        let line = vec![a.1, b.1];
        let cost = polyline_length(&line);
        m.edges.push(Edge { id: next_edge, graph, source: a.0, target: b.0, cost, reverse_cost: cost, wheelchair, line });
    };
    let cpos = [x0 + len / 2.0, y0 + ROOM + WALL + 1.0, 0.0];
    let con_corridor = node(&mut m, GraphKind::Connectivity, NodeKind::Space, Some(corridor_id), None, cpos);
    let mut prev_sub: Option<(i64, [f64; 3])> = None;
    for i in 0..rooms {
        let (id, x) = (i + 1, i as f64 * PITCH);
        m.spaces.push(Space {
            id,
            kind: SpaceKind::Room,
            floor_z: 0.0,
            height_m: 3.0,
            area_m2: ROOM * ROOM,
            polygons: vec![rect(x, 0.0, x + ROOM, ROOM)],
            transit: false,
        });
        let dpos = [x0 + x + ROOM / 2.0, y0 + ROOM + WALL / 2.0, 0.0];
        m.doors.push(Door {
            id,
            center: dpos,
            width_m: Some(if i % 10 == 0 { 0.7 } else { 0.9 }),
            height_m: Some(2.0),
            method: "above".into(),
            space_a: Some(id),
            space_b: Some(corridor_id),
            normal: Some([0.0, 1.0]),
        });
        let rpos = [x0 + x + ROOM / 2.0, y0 + ROOM / 2.0, 0.0];
        let spos = [dpos[0], cpos[1], 0.0];
        let wide = i % 10 != 0;
        let r = node(&mut m, GraphKind::Connectivity, NodeKind::Space, Some(id), None, rpos);
        let d = node(&mut m, GraphKind::Connectivity, NodeKind::Door, None, Some(id), dpos);
        edge(&mut m, GraphKind::Connectivity, (r, rpos), (d, dpos), wide);
        edge(&mut m, GraphKind::Connectivity, (d, dpos), (con_corridor, cpos), wide);
        let r = node(&mut m, GraphKind::Navigation, NodeKind::Space, Some(id), None, rpos);
        let d = node(&mut m, GraphKind::Navigation, NodeKind::Door, None, Some(id), dpos);
        let s = node(&mut m, GraphKind::Navigation, NodeKind::Subspace, Some(corridor_id), None, spos);
        edge(&mut m, GraphKind::Navigation, (r, rpos), (d, dpos), wide);
        edge(&mut m, GraphKind::Navigation, (d, dpos), (s, spos), wide);
        if let Some(p) = prev_sub {
            edge(&mut m, GraphKind::Navigation, p, (s, spos), true);
        }
        prev_sub = Some((s, spos));
    }
    m
}

fn main() {
    let rooms: i64 = std::env::args().nth(1).map_or(20_000, |a| a.parse().expect("ROOMS is a number"));
    let m = build(rooms);
    let objects = m.spaces.len() + m.doors.len() + m.nodes.len() + m.edges.len();
    println!(
        "model: {} spaces, {} doors, {} nodes, {} edges",
        m.spaces.len(),
        m.doors.len(),
        m.nodes.len(),
        m.edges.len()
    );
    let t = Instant::now();
    let mut sink = Count::default();
    write_indoorgml(&m, &GmlOptions::default(), &mut sink).unwrap();
    let s = t.elapsed().as_secs_f64();
    println!(
        "indoorgml: {:.2} s, {:.1} MB ({:.0} MB/s), {} XML elements ({:.0} elements/s), {:.0} model rows/s",
        s,
        sink.bytes as f64 / 1e6,
        sink.bytes as f64 / 1e6 / s,
        sink.elements,
        sink.elements as f64 / s,
        objects as f64 / s
    );
    let t = Instant::now();
    let mut sink = Count::default();
    write_geojson(&m, &mut sink).unwrap();
    let s = t.elapsed().as_secs_f64();
    println!(
        "geojson:   {:.2} s, {:.1} MB ({:.0} MB/s), {} features ({:.0} features/s)",
        s,
        sink.bytes as f64 / 1e6,
        sink.bytes as f64 / 1e6 / s,
        objects,
        objects as f64 / s
    );
}
