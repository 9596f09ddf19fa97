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
    let ab = [b[0] - a[0], b[1] - a[1]];
    let ap = [p[0] - a[0], p[1] - a[1]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if len2 > 0.0 { ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (ap[0] - t * ab[0]).hypot(ap[1] - t * ab[1])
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
    fn point_segment_distance_clamps_to_the_ends() {
        assert_eq!(point_segment_distance([0.0, 1.0], [0.0, 0.0], [2.0, 0.0]), 1.0);
        assert_eq!(point_segment_distance([3.0, 0.0], [0.0, 0.0], [2.0, 0.0]), 1.0);
    }
}
