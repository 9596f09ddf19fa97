//! A hand-built storey for examples, docs and tests: two rooms and a
//! corridor joined by three doors (0.9 m, 0.7 m, unmeasured), a stair at the
//! corridor's end, both graphs, walkable voxels filling the spaces and wall
//! voxels between them. Coordinates are offset to RD New-like values
//! (x ≈ 85 000, y ≈ 446 000) so that large projected coordinates are exercised.

use super::PlotScene;
use crate::model::{Door, Edge, GraphKind, Node, NodeKind, Polygon2, Space, SpaceKind, polyline_length};

/// World x of the local origin.
pub const X0: f64 = 85_000.0;
/// World y of the local origin.
pub const Y0: f64 = 446_000.0;

/// Local rectangles of the spaces: id, kind, x0, y0, x1, y1.
const SPACES: [(i64, SpaceKind, f64, f64, f64, f64); 4] = [
    (1, SpaceKind::Room, 0.0, 0.0, 4.0, 4.0),
    (2, SpaceKind::Room, 4.3, 0.0, 10.0, 4.0),
    (3, SpaceKind::Corridor, 0.0, 4.3, 10.0, 6.3),
    (4, SpaceKind::Stair, 10.3, 4.3, 13.0, 6.3),
];

/// Door centres (local), width, normal.
/// id, centre, width, normal, space a, space b.
type DoorRow = (i64, [f64; 2], Option<f64>, Option<[f64; 2]>, i64, i64);

const DOORS: [DoorRow; 4] = [
    (1, [2.0, 4.15], Some(0.9), Some([0.0, 1.0]), 1, 3),
    (2, [7.5, 4.15], Some(0.7), Some([0.0, -1.0]), 2, 3),
    (3, [4.15, 2.0], None, None, 1, 2),
    (4, [10.15, 5.3], Some(1.2), Some([1.0, 0.0]), 3, 4),
];

fn w(p: [f64; 2]) -> [f64; 2] {
    [X0 + p[0], Y0 + p[1]]
}

/// The sample storey with voxels of `voxel_size` metres (0.04 gives about
/// 58 000 voxels, 0.1 about 9 400).
pub fn sample_scene(voxel_size: f64) -> PlotScene {
    let vs = voxel_size;
    let spaces: Vec<Space> = SPACES
        .iter()
        .map(|&(id, kind, x0, y0, x1, y1)| Space {
            id,
            kind,
            floor_z: 0.0,
            height_m: 3.0,
            area_m2: (x1 - x0) * (y1 - y0),
            polygons: vec![Polygon2 { exterior: vec![w([x0, y0]), w([x1, y0]), w([x1, y1]), w([x0, y1])], holes: vec![] }],
            transit: false,
        })
        .collect();
    let doors: Vec<Door> = DOORS
        .iter()
        .map(|&(id, c, width, normal, a, b)| Door {
            id,
            center: [X0 + c[0], Y0 + c[1], 0.0],
            width_m: width,
            height_m: Some(2.0),
            method: "above".into(),
            space_a: Some(a),
            space_b: Some(b),
            normal,
        })
        .collect();

    // voxels on a grid of pitch vs over the building's bounding box [-0.3, 13.3] x [-0.3, 6.6]
    let (nx, ny) = ((13.6 / vs).ceil() as i64, (6.9 / vs).ceil() as i64);
    let mut walkable = Vec::new();
    let mut walls = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let p = [-0.3 + (i as f64 + 0.5) * vs, -0.3 + (j as f64 + 0.5) * vs];
            let inside = SPACES.iter().find(|s| p[0] >= s.2 && p[0] < s.4 && p[1] >= s.3 && p[1] < s.5);
            let in_door = DOORS.iter().any(|d| {
                let half = d.2.unwrap_or(0.9) / 2.0;
                match d.3 {
                    Some([nx, _]) if nx != 0.0 => (p[0] - d.1[0]).abs() <= 0.16 && (p[1] - d.1[1]).abs() <= half,
                    Some(_) => (p[0] - d.1[0]).abs() <= half && (p[1] - d.1[1]).abs() <= 0.16,
                    None => (p[0] - d.1[0]).abs() <= 0.16 && (p[1] - d.1[1]).abs() <= half,
                }
            });
            match inside {
                Some(s) => walkable.push((w(p), Some(s.0))),
                None if in_door => walkable.push((w(p), None)),
                None => walls.push(w(p)),
            }
        }
    }

    use GraphKind::{Connectivity as C, Navigation as N};
    use NodeKind as K;
    let node = |id, graph, kind, space_id, door_id, p: [f64; 2]| Node { id, graph, kind, space_id, door_id, pos: [X0 + p[0], Y0 + p[1], 0.0] };
    let nodes = vec![
        node(1, C, K::Space, Some(1), None, [2.0, 2.0]),
        node(2, C, K::Space, Some(2), None, [6.0, 1.0]),
        node(3, C, K::Space, Some(3), None, [5.0, 5.3]),
        node(4, C, K::Door, None, Some(1), [2.0, 4.15]),
        node(5, C, K::Door, None, Some(2), [7.5, 4.15]),
        node(6, C, K::Door, None, Some(3), [4.15, 2.0]),
        node(7, C, K::Door, None, Some(4), [10.15, 5.3]),
        node(8, C, K::Stair, Some(4), None, [10.6, 5.3]),
        node(21, N, K::Space, Some(1), None, [2.0, 2.0]),
        node(22, N, K::Space, Some(2), None, [6.0, 1.0]),
        node(23, N, K::Door, None, Some(1), [2.0, 4.15]),
        node(24, N, K::Door, None, Some(2), [7.5, 4.15]),
        node(25, N, K::Door, None, Some(3), [4.15, 2.0]),
        node(26, N, K::Subspace, Some(3), None, [2.0, 5.3]),
        node(27, N, K::Subspace, Some(3), None, [7.5, 5.3]),
        node(28, N, K::Subspace, Some(3), None, [9.7, 5.3]),
        node(29, N, K::Door, None, Some(4), [10.15, 5.3]),
        node(30, N, K::Stair, Some(4), None, [10.6, 5.3]),
        node(31, N, K::Stair, Some(4), None, [12.8, 5.3]),
    ];
    let edge = |id, s: i64, t: i64, wheelchair| {
        let pos = |i: i64| nodes.iter().find(|n| n.id == i).expect("sample node").pos;
        let line = vec![pos(s), pos(t)];
        let cost = polyline_length(&line);
        let graph = nodes.iter().find(|n| n.id == s).expect("sample node").graph;
        Edge { id, graph, source: s, target: t, cost, reverse_cost: cost, wheelchair, line }
    };
    let edges = vec![
        edge(1, 1, 4, true),
        edge(2, 4, 3, true),
        edge(3, 2, 5, false),
        edge(4, 5, 3, false),
        edge(5, 1, 6, true),
        edge(6, 6, 2, true),
        edge(7, 3, 7, true),
        edge(8, 7, 8, false),
        edge(21, 21, 23, true),
        edge(22, 23, 26, true),
        edge(23, 26, 27, true),
        edge(24, 27, 24, false),
        edge(25, 24, 22, false),
        edge(26, 21, 25, true),
        edge(27, 25, 22, true),
        edge(28, 27, 28, true),
        edge(29, 28, 29, true),
        edge(30, 29, 30, true),
        edge(31, 30, 31, false),
    ];
    PlotScene {
        title: "sample storey 0 (two rooms, corridor, stair)".into(),
        voxel_size: vs,
        walkable,
        wall_voxels: walls,
        spaces,
        doors,
        nodes,
        edges,
    }
}
