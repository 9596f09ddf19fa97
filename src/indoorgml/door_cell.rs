//! The footprint of a door's ConnectionSpace cell: a thin box across the wall.
//!
//! # Algorithm
//! In the thick-wall model a door is a cell of its own between the two
//! spaces it joins (Flikweert 2019, §2.1, Figure 2.2; §4.3.2). The model
//! gives the centre of the opening at floor level, its clear width and
//! height, and the walking direction `n` through it. The cell is the
//! rectangle of `width` along the wall (`t = n` turned 90°) by `depth`
//! across it (along `n`), centred on the door, extruded from the floor by
//! the door height. When `n` is unknown the wall direction is taken from
//! the boundary segment of the door's spaces nearest to the centre (the
//! door sits in that wall), and failing that the x axis.
//!
//! The box of `depth` is the door's *nominal* cell. The wall a door sits in
//! may be thicker or thinner than `depth`, so the exporter also builds a
//! *reach* box ([`door_reach_footprint`]): on each side the box reaches from
//! the centre to where a ray along `±n` enters one of the door's spaces
//! (within the thickest wall), plus `depth / 2` into it. The partition
//! ([`super::partition`]) cuts the rooms out of the reach box, which leaves
//! exactly the opening between them.

use crate::model::{Door, Polygon2, Space};

/// Unit horizontal vector through the door (see the module doc).
pub fn door_normal(door: &Door, spaces: &[Space]) -> [f64; 2] {
    if let Some(n) = door.normal.and_then(unit) {
        return n;
    }
    let c = [door.center[0], door.center[1]];
    let mut best: Option<(f64, [f64; 2])> = None;
    let joined = |s: &&Space| Some(s.id) == door.space_a || Some(s.id) == door.space_b;
    for space in spaces.iter().filter(joined) {
        for p in &space.polygons {
            for ring in std::iter::once(&p.exterior).chain(&p.holes) {
                for i in 0..ring.len() {
                    let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                    let d = point_segment_distance(c, a, b);
                    if best.is_none_or(|(bd, _)| d < bd)
                        && let Some(t) = unit([b[0] - a[0], b[1] - a[1]])
                    {
                        best = Some((d, [t[1], -t[0]]));
                    }
                }
            }
        }
    }
    best.map(|(_, n)| n).unwrap_or([1.0, 0.0])
}

/// `v / |v|`, or `None` for a zero or non-finite vector.
fn unit(v: [f64; 2]) -> Option<[f64; 2]> {
    let len = v[0].hypot(v[1]);
    (len.is_finite() && len > 0.0).then(|| [v[0] / len, v[1] / len])
}

/// Euclidean distance from `p` to the segment `a b`.
pub fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    crate::geom::sq_dist_point_segment(p, a, b).sqrt()
}

/// Distance along the unit vector `dir` from `c` to where the ray first
/// crosses a ring of `spaces`, if that crossing enters a polygon (the ray
/// goes from outside to inside) and lies within `max`.
pub fn ray_entry(c: [f64; 2], dir: [f64; 2], spaces: &[&Space], max: f64) -> Option<f64> {
    let mut best: Option<f64> = None;
    for p in spaces.iter().flat_map(|s| &s.polygons) {
        for ring in std::iter::once(&p.exterior).chain(&p.holes) {
            for i in 0..ring.len() {
                let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                let e = [b[0] - a[0], b[1] - a[1]];
                let den = dir[0] * e[1] - dir[1] * e[0];
                if den.abs() < f64::EPSILON {
                    continue;
                }
                let ac = [a[0] - c[0], a[1] - c[1]];
                let t = (ac[0] * e[1] - ac[1] * e[0]) / den;
                let u = (ac[0] * dir[1] - ac[1] * dir[0]) / den;
                if t > 0.0 && t <= max && (0.0..=1.0).contains(&u) && best.is_none_or(|b| t < b) {
                    best = Some(t);
                }
            }
        }
    }
    let t = best?;
    // entering: the ray is inside a polygon just past the crossing
    let probe = t + 1e-6_f64.max(t * 1e-9);
    let q = [c[0] + probe * dir[0], c[1] + probe * dir[1]];
    spaces.iter().flat_map(|s| &s.polygons).any(|p| contains(p, q)).then_some(t)
}

/// Even-odd point in polygon (holes included).
fn contains(p: &Polygon2, q: [f64; 2]) -> bool {
    crate::geom::point_in_rings(q, std::iter::once(&p.exterior).chain(&p.holes).map(Vec::as_slice))
}

/// The reach box of a door (see the module doc): `width` along the wall;
/// across it, on each side, to where the ray along `±n` from the centre
/// enters one of the door's spaces (at most `max_wall` away) plus
/// `depth / 2`, or `depth / 2` when no space is entered.
pub fn door_reach_footprint(door: &Door, n: [f64; 2], width: f64, depth: f64, spaces: &[Space], max_wall: f64) -> Polygon2 {
    let c = [door.center[0], door.center[1]];
    let joined: Vec<&Space> = spaces.iter().filter(|s| Some(s.id) == door.space_a || Some(s.id) == door.space_b).collect();
    let side = |dir: [f64; 2]| match ray_entry(c, dir, &joined, max_wall) {
        Some(t) => t.max(depth / 2.0) + depth / 2.0,
        None => depth / 2.0,
    };
    let (fwd, back) = (side(n), side([-n[0], -n[1]]));
    let t = [-n[1], n[0]];
    let hw = width / 2.0;
    let corner = |sn: f64, st: f64| [c[0] + sn * n[0] + st * hw * t[0], c[1] + sn * n[1] + st * hw * t[1]];
    Polygon2 {
        exterior: vec![corner(-back, -1.0), corner(fwd, -1.0), corner(fwd, 1.0), corner(-back, 1.0)],
        holes: Vec::new(),
    }
}

/// The counter-clockwise rectangle `width` (along the wall) × `depth`
/// (along the unit normal `n`) centred on `c`.
pub fn door_footprint(c: [f64; 2], n: [f64; 2], width: f64, depth: f64) -> Polygon2 {
    let t = [-n[1], n[0]];
    let (hw, hd) = (width / 2.0, depth / 2.0);
    let corner = |sn: f64, st: f64| [c[0] + sn * hd * n[0] + st * hw * t[0], c[1] + sn * hd * n[1] + st * hw * t[1]];
    Polygon2 {
        exterior: vec![corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)],
        holes: Vec::new(),
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::indoorgml::solid::signed_area2;
    use crate::model::SpaceKind;

    fn door(normal: Option<[f64; 2]>) -> Door {
        Door {
            id: 1,
            center: [2.0, 4.15, 0.0],
            width_m: Some(0.9),
            height_m: Some(2.0),
            method: "above".into(),
            space_a: Some(7),
            space_b: None,
            normal,
        }
    }

    fn room() -> Space {
        Space {
            id: 7,
            kind: SpaceKind::Room,
            floor_z: 0.0,
            height_m: 3.0,
            area_m2: 16.0,
            polygons: vec![Polygon2 {
                exterior: vec![[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]],
                holes: vec![],
            }],
            transit: false,
        }
    }

    #[test]
    fn given_normal_is_normalised() {
        assert_eq!(door_normal(&door(Some([0.0, 2.0])), &[]), [0.0, 1.0]);
    }

    #[test]
    fn missing_normal_is_perpendicular_to_the_nearest_wall() {
        // nearest boundary of room 7 is its top edge y = 4 (0.15 m away)
        let n = door_normal(&door(None), &[room()]);
        assert!(n[0].abs() < 1e-12 && (n[1].abs() - 1.0).abs() < 1e-12, "{n:?}");
        // no spaces known: x axis
        assert_eq!(door_normal(&door(Some([0.0, 0.0])), &[]), [1.0, 0.0]);
    }

    #[test]
    fn footprint_is_width_by_depth_and_ccw() {
        let f = door_footprint([2.0, 4.15], [0.0, 1.0], 0.9, 0.3);
        assert!((signed_area2(&f.exterior) / 2.0 - 0.27).abs() < 1e-12);
        let xs: Vec<f64> = f.exterior.iter().map(|p| p[0]).collect();
        let ys: Vec<f64> = f.exterior.iter().map(|p| p[1]).collect();
        let span = |v: &[f64]| v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min);
        assert!((span(&xs) - 0.9).abs() < 1e-12, "width along the wall");
        assert!((span(&ys) - 0.3).abs() < 1e-12, "depth across the wall");
    }

    #[test]
    fn reach_box_spans_the_wall_gap_and_half_a_depth_into_each_room() {
        // room 7 (y ≤ 4) and room 8 (y ≥ 4.5): a 0.5 m wall; door at y = 4.2
        let mut d = door(Some([0.0, 1.0]));
        d.center = [2.0, 4.2, 0.0];
        d.space_b = Some(8);
        let mut other = room();
        other.id = 8;
        other.polygons[0].exterior = vec![[0.0, 4.5], [4.0, 4.5], [4.0, 8.0], [0.0, 8.0]];
        let f = door_reach_footprint(&d, [0.0, 1.0], 0.9, 0.3, &[room(), other.clone()], 0.8);
        let ys: Vec<f64> = f.exterior.iter().map(|p| p[1]).collect();
        let lo = ys.iter().cloned().fold(f64::MAX, f64::min);
        let hi = ys.iter().cloned().fold(f64::MIN, f64::max);
        assert!((lo - (4.0 - 0.15)).abs() < 1e-9 && (hi - (4.5 + 0.15)).abs() < 1e-9, "{lo} {hi}");
        assert!(signed_area2(&f.exterior) > 0.0);
        // a wall thicker than max_wall: the nominal half depth on that side
        other.polygons[0].exterior = vec![[0.0, 5.5], [4.0, 5.5], [4.0, 8.0], [0.0, 8.0]];
        let f = door_reach_footprint(&d, [0.0, 1.0], 0.9, 0.3, &[room(), other], 0.8);
        let hi = f.exterior.iter().map(|p| p[1]).fold(f64::MIN, f64::max);
        assert!((hi - 4.35).abs() < 1e-9, "{hi}");
    }

    #[test]
    fn a_ray_leaving_a_room_is_no_entry() {
        let r = room();
        // from inside room 7 towards its top wall: the crossing exits the room
        assert_eq!(ray_entry([2.0, 3.0], [0.0, 1.0], &[&r], 5.0), None);
        assert_eq!(ray_entry([2.0, 5.0], [0.0, -1.0], &[&r], 5.0), Some(1.0));
        assert_eq!(ray_entry([2.0, 5.0], [0.0, -1.0], &[&r], 0.5), None, "beyond max");
    }

    #[test]
    fn point_segment_distance_clamps_to_the_ends() {
        assert_eq!(point_segment_distance([0.0, 1.0], [0.0, 0.0], [2.0, 0.0]), 1.0);
        assert_eq!(point_segment_distance([3.0, 0.0], [0.0, 0.0], [2.0, 0.0]), 1.0);
    }
}
