//! Known-answer tests of the 2D geometry stages: α-shape → partition → pole →
//! subspaced navigation graph, on synthetic voxel grids (thesis §4.3.3, §4.4).

use geo::{Area, BooleanOps, Contains, LineString, MultiPolygon, Point};
use indoorload::spaces::{SpaceParams, floor_polygon, partition, pole_of_inaccessibility};
use indoorload::subspace::{SubNodeKind, SubspaceParams, navigate_space};

const H: f64 = 0.07;
/// A large projected offset (EPSG:28992-like), to catch precision loss.
const X0: f64 = 85_000.0;
const Y0: f64 = 446_000.0;

/// Centres of the 7 cm voxels whose centre lies in the region `keep` (metres, local).
fn voxels(w: f64, h: f64, keep: impl Fn(f64, f64) -> bool) -> Vec<[f64; 2]> {
    let (ni, nj) = ((w / H).ceil() as i32, (h / H).ceil() as i32);
    let mut v = Vec::new();
    for i in 0..ni {
        for j in 0..nj {
            let (x, y) = ((i as f64 + 0.5) * H, (j as f64 + 0.5) * H);
            if x < w && y < h && keep(x, y) {
                v.push([X0 + x, Y0 + y]);
            }
        }
    }
    v
}

fn pt(x: f64, y: f64) -> Point<f64> {
    Point::new(X0 + x, Y0 + y)
}

#[test]
fn room_5_by_4_of_7cm_voxels_is_20_m2_with_at_most_8_vertices() {
    let cells = voxels(5.0, 4.0, |_, _| true);
    let p = floor_polygon(&cells, H, &SpaceParams::default()).unwrap();
    assert_eq!(p.0.len(), 1);
    let a = p.unsigned_area();
    assert!((a - 20.0).abs() / 20.0 < 0.03, "area {a}");
    let n = p.0[0].exterior().0.len() - 1;
    assert!(n <= 8, "{n} vertices after Douglas-Peucker");
    assert!(p.0[0].interiors().is_empty());
}

#[test]
fn rectangle_with_square_hole_keeps_it_and_the_pole_is_outside_the_hole() {
    // 6 m x 4 m room, a 1.4 m x 1.4 m column in the middle (centroid inside it)
    let col = |x: f64, y: f64| (2.3..3.7).contains(&x) && (1.3..2.7).contains(&y);
    let cells = voxels(6.0, 4.0, |x, y| !col(x, y));
    let p = floor_polygon(&cells, H, &SpaceParams::default()).unwrap();
    assert_eq!(p.0.len(), 1);
    assert_eq!(p.0[0].interiors().len(), 1, "the column is a hole");
    let hole_area = geo::Polygon::new(p.0[0].interiors()[0].clone(), vec![]).unsigned_area();
    assert!((hole_area - 1.96).abs() / 1.96 < 0.1, "hole {hole_area}");
    assert!(!p.contains(&pt(3.0, 2.0)), "the column's centre is not floor");
    let pole = pole_of_inaccessibility(&p, 0.01);
    let pp = Point::new(pole[0], pole[1]);
    assert!(p.contains(&pp), "pole {pole:?} inside the floor, outside the column");
    let (lx, ly) = (pole[0] - X0, pole[1] - Y0);
    assert!(!(2.3..3.7).contains(&lx) || !(1.3..2.7).contains(&ly), "pole in the column: {lx}, {ly}");
}

#[test]
fn partition_of_two_overlapping_rooms_leaves_no_overlap_and_meets_at_the_door() {
    // room 1: x in [0, 4.2) (its voxels leak 0.2 m through the door), room 2: [4.0, 8)
    let a = floor_polygon(&voxels(4.2, 3.0, |_, _| true), H, &SpaceParams::default()).unwrap();
    let b_cells: Vec<[f64; 2]> = voxels(8.0, 3.0, |x, _| x >= 3.92);
    let b = floor_polygon(&b_cells, H, &SpaceParams::default()).unwrap();
    let before = a.intersection(&b).unsigned_area();
    assert!(before > 0.3, "the test needs an overlap, got {before}");
    let door = ([X0 + 4.06, Y0 + 1.5], 0.9, 1, 2);
    let out = partition(&[(1, a.clone()), (2, b.clone())], &[door]);
    let after = out[0].1.intersection(&out[1].1).unsigned_area();
    assert!(after < 1e-6, "overlap left {after}");
    let union_before = a.union(&b).unsigned_area();
    let union_after = out[0].1.union(&out[1].1).unsigned_area();
    assert!((union_before - union_after).abs() < 1e-3, "{union_before} vs {union_after}");
    // both still reach the door line
    assert!(out[0].1.contains(&pt(4.0, 1.5)) && out[1].1.contains(&pt(4.12, 1.5)));
}

#[test]
fn l_corridor_from_voxels_with_three_doors_has_one_junction_and_edges_inside() {
    // 1.8 m wide L: along x (0..10, y 0..1.8) and up (x 8.2..10, y 0..10)
    let cells = voxels(10.0, 10.0, |x, y| y < 1.8 || x >= 8.2);
    let p = floor_polygon(&cells, H, &SpaceParams::default()).unwrap();
    assert_eq!(p.0.len(), 1);
    let doors = [(1, [X0, Y0 + 0.9]), (2, [X0 + 9.1, Y0 + 10.0]), (3, [X0 + 4.0, Y0])];
    let g = navigate_space(&p, &doors, &SubspaceParams::default());
    for e in &g.edges {
        let ls = LineString::from(e.line.iter().map(|q| (q[0], q[1])).collect::<Vec<_>>());
        assert!(p.contains(&ls), "edge leaves the polygon: {:?}", e.line);
    }
    let three_way: Vec<usize> = (0..g.nodes.len())
        .filter(|&v| g.nodes[v].kind == SubNodeKind::Junction)
        .filter(|&v| g.edges.iter().filter(|e| e.a == v || e.b == v).count() >= 3)
        .collect();
    assert_eq!(three_way.len(), 1, "{g:#?}");
    let j = g.nodes[three_way[0]].pos;
    assert!((j[0] - X0 - 4.0).abs() < 0.2 && (j[1] - Y0 - 0.9).abs() < 0.2, "junction at {:?}", [j[0] - X0, j[1] - Y0]);
    assert_eq!(g.nodes.iter().filter(|n| matches!(n.kind, SubNodeKind::Door(_))).count(), 3);
}

#[test]
fn door_to_door_edge_in_a_wide_hall_from_voxels_is_straight() {
    let cells = voxels(12.0, 8.0, |_, _| true);
    let p: MultiPolygon<f64> = floor_polygon(&cells, H, &SpaceParams::default()).unwrap();
    let (d1, d2) = ([X0, Y0 + 1.0], [X0 + 11.98, Y0 + 7.0]);
    let g = navigate_space(&p, &[(1, d1), (2, d2)], &SubspaceParams::default());
    let e = g.edges.iter().find(|e| e.a.max(e.b) == 1 && e.a.min(e.b) == 0).expect("door-to-door edge");
    let euclid = ((d2[0] - d1[0]).powi(2) + (d2[1] - d1[1]).powi(2)).sqrt();
    assert!((e.length() - euclid).abs() < 0.02, "{} vs {euclid}", e.length());
    let off = SubspaceParams { door_to_door: false, ..Default::default() };
    let g2 = navigate_space(&p, &[(1, d1), (2, d2)], &off);
    let shortest: f64 = g2.edges.iter().map(|e| e.length()).sum();
    assert!(shortest > euclid + 0.5, "without door-to-door the route follows the centre line ({shortest})");
}
