//! Room outlines on the wall faces (beyond the thesis, whose polygons follow
//! the voxels: §4.3.3, §7.4).
//!
//! # Why
//! A footprint ([`super::footprint`]) stops at the column that holds a wall's
//! face. The face lies anywhere in that column, so the voxel outline runs on
//! average half a voxel inside the room, and more where the wall's noise
//! reaches the column before it. A denser scan puts more noise points there,
//! so without this step the outline shrinks as the point density grows.
//!
//! # Method
//! For each edge of a space's outline at least `min_length` long:
//! 1. The wall points of the edge are the thinned points from `low` to
//!    `high` above the space's floor that lie from `inside` inside the edge
//!    to `reach` outside it, and whose foot on the edge is at least `reach`
//!    from either end (near the ends are the walls across the corners).
//! 2. When those points cover at least `min_cover` of the edge's length
//!    (in bins of `bin` along it), the edge runs along a wall: it moves to
//!    their median offset. An opening, a glass pane or an unseen wall has
//!    no points there and keeps its edge.
//! 3. Each vertex goes to where the lines of its two moved edges meet, or,
//!    where the edges are near parallel, moves by the mean of both shifts.
//!
//! A ring that crosses itself or turns inside out after the move keeps its
//! old outline, and so
//! does a polygon whose moved rings cross each other.
//!
//! # Example
//! ```
//! use geo::{polygon, Area, MultiPolygon};
//! use indoorload::geom::PointIndex;
//! use indoorload::spaces::faces::{to_faces, FaceRule};
//! // a 4 m x 3 m outline whose walls are seen 4 cm beyond it
//! let outline = MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: 4.0, y: 0.0), (x: 4.0, y: 3.0), (x: 0.0, y: 3.0)]]);
//! let mut wall = Vec::new();
//! for i in 0..=84 {
//!     let s = -0.04 + i as f64 * 0.05;
//!     for z in [0.6, 1.0, 1.4] {
//!         wall.extend([[s, -0.04, z], [s, 3.04, z], [-0.04, s.min(3.04), z], [4.04, s.min(3.04), z]]);
//!     }
//! }
//! let rule = FaceRule { reach: 0.1, inside: 0.05, min_length: 0.3, min_cover: 0.5, low: 0.5, high: 1.8, bin: 0.05 };
//! let moved = to_faces(&outline, &PointIndex::new(&wall, 0.25), 0.0, &rule);
//! assert!((moved.unsigned_area() - 4.08 * 3.08).abs() < 1e-6);
//! ```

use geo::{Coord, LineString, MultiPolygon, Polygon, Validation};

use crate::geom::{PointIndex, median, signed_area2};

/// Sine of the angle under which two edges count as near parallel in step
/// 3 (about 15°): their lines meet far away or nowhere.
const NEAR_PARALLEL_SIN: f64 = 0.25;

/// What [`to_faces`] needs (from [`super::SpaceParams::face_rule`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceRule {
    /// Farthest outside an edge its wall's points are looked for, m; also
    /// how far from an edge's ends they are not.
    pub reach: f64,
    /// Farthest inside an edge they are looked for, m.
    pub inside: f64,
    /// Shortest edge moved, m.
    pub min_length: f64,
    /// Share of an edge's length its wall's points must cover.
    pub min_cover: f64,
    /// Lowest wall point above the floor, m.
    pub low: f64,
    /// Highest wall point above the floor, m.
    pub high: f64,
    /// Bin along an edge for the cover, m (the thinned cloud's cell).
    pub bin: f64,
}

/// `poly` (exteriors counter-clockwise, holes clockwise, in the frame of
/// `pts`) with each edge that runs along a wall seen in `pts` moved onto the
/// wall's face; `floor_z` is the space's floor height in that frame. A
/// `reach` of 0 or no points leave it as it is.
pub fn to_faces(poly: &MultiPolygon<f64>, pts: &PointIndex, floor_z: f64, rule: &FaceRule) -> MultiPolygon<f64> {
    if rule.reach <= 0.0 || pts.is_empty() {
        return poly.clone();
    }
    MultiPolygon(poly.0.iter().map(|p| polygon_to_faces(p, pts, floor_z, rule)).collect())
}

fn polygon_to_faces(p: &Polygon<f64>, pts: &PointIndex, floor_z: f64, rule: &FaceRule) -> Polygon<f64> {
    // Each ring on its own: one that crosses itself or turns inside out
    // after the move (the two faces of a thin obstacle, a jog shorter than
    // the shifts) keeps its old outline.
    let ring = |r: &LineString<f64>| {
        let v = vertices(r);
        let offsets: Vec<f64> = (0..v.len()).map(|i| edge_offset(v[i], v[(i + 1) % v.len()], pts, floor_z, rule).unwrap_or(0.0)).collect();
        let m = move_ring(&v, &offsets);
        let kept = signed_area2(&m) * signed_area2(&v) > 0.0;
        let moved = close(m);
        if kept && Polygon::new(moved.clone(), vec![]).is_valid() { moved } else { r.clone() }
    };
    let moved = Polygon::new(ring(p.exterior()), p.interiors().iter().map(ring).collect());
    if moved.is_valid() {
        moved
    } else {
        tracing::debug!("an outline moved onto its walls' faces is not valid ({:?}); it keeps its voxel outline", moved.check_validation().err());
        p.clone()
    }
}

/// A ring's vertices without the closing repeat.
fn vertices(r: &LineString<f64>) -> Vec<[f64; 2]> {
    let mut v: Vec<[f64; 2]> = r.0.iter().map(|c| [c.x, c.y]).collect();
    if v.len() > 1 && v.first() == v.last() {
        v.pop();
    }
    v
}


fn close(v: Vec<[f64; 2]>) -> LineString<f64> {
    let mut c: Vec<Coord<f64>> = v.iter().map(|p| Coord { x: p[0], y: p[1] }).collect();
    if let Some(&f) = c.first() {
        c.push(f);
    }
    LineString(c)
}

/// Unit direction of `a → b` and its right-hand normal (outward from the
/// room for a counter-clockwise exterior and a clockwise hole alike).
fn frame(a: [f64; 2], b: [f64; 2]) -> Option<([f64; 2], [f64; 2], f64)> {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = dx.hypot(dy);
    (len > 0.0).then(|| ([dx / len, dy / len], [dy / len, -dx / len], len))
}

/// Step 1–2: how far edge `a → b` moves outwards onto its wall's face
/// (negative: inwards), or `None` when no wall runs along it.
fn edge_offset(a: [f64; 2], b: [f64; 2], pts: &PointIndex, floor_z: f64, rule: &FaceRule) -> Option<f64> {
    let (t, n, len) = frame(a, b)?;
    let span = len - 2.0 * rule.reach;
    if len < rule.min_length || span <= 0.0 || rule.bin <= 0.0 {
        return None;
    }
    let pad = rule.reach.max(rule.inside);
    let lo = [a[0].min(b[0]) - pad, a[1].min(b[1]) - pad];
    let hi = [a[0].max(b[0]) + pad, a[1].max(b[1]) + pad];
    let bins = (span / rule.bin).ceil().max(1.0) as usize;
    let mut hit = vec![false; bins];
    let mut offsets = Vec::new();
    for p in pts.in_box(lo, hi) {
        let h = p[2] - floor_z;
        if h < rule.low || h > rule.high {
            continue;
        }
        let (rx, ry) = (p[0] - a[0], p[1] - a[1]);
        let (along, off) = (rx * t[0] + ry * t[1], rx * n[0] + ry * n[1]);
        if along < rule.reach || along > len - rule.reach || off < -rule.inside || off > rule.reach {
            continue;
        }
        hit[(((along - rule.reach) / rule.bin) as usize).min(bins - 1)] = true;
        offsets.push(off);
    }
    let cover = hit.iter().filter(|&&h| h).count() as f64 / bins as f64;
    if cover < rule.min_cover {
        return None;
    }
    median(&mut offsets)
}

/// Step 3: the ring `v` with edge `i` (from `v[i]` to `v[i + 1]`) moved by
/// `offsets[i]` along its outward normal.
fn move_ring(v: &[[f64; 2]], offsets: &[f64]) -> Vec<[f64; 2]> {
    let n = v.len();
    (0..n)
        .map(|i| {
            let prev = (i + n - 1) % n;
            let (o1, o2) = (offsets[prev], offsets[i]);
            if o1 == 0.0 && o2 == 0.0 {
                return v[i];
            }
            let (Some((t1, n1, _)), Some((t2, n2, _))) = (frame(v[prev], v[i]), frame(v[i], v[(i + 1) % n])) else {
                return v[i];
            };
            let mean = [v[i][0] + (o1 * n1[0] + o2 * n2[0]) / 2.0, v[i][1] + (o1 * n1[1] + o2 * n2[1]) / 2.0];
            let cross = t1[0] * t2[1] - t1[1] * t2[0];
            if cross.abs() < NEAR_PARALLEL_SIN {
                return mean;
            }
            // v + o1·n1 + s·t1 = v + o2·n2 + u·t2, solved for s.
            let d = [o2 * n2[0] - o1 * n1[0], o2 * n2[1] - o1 * n1[1]];
            let s = (d[0] * t2[1] - d[1] * t2[0]) / cross;
            [v[i][0] + o1 * n1[0] + s * t1[0], v[i][1] + o1 * n1[1] + s * t1[1]]
        })
        .collect()
}

#[cfg(test)]
mod test {
    use super::*;
    use geo::{Area, polygon};

    const RULE: FaceRule = FaceRule { reach: 0.1, inside: 0.05, min_length: 0.3, min_cover: 0.5, low: 0.5, high: 1.8, bin: 0.05 };

    /// Points on the vertical segment from `a` to `b` (xy), every 5 cm, at three heights, with `noise` across it.
    fn wall(a: [f64; 2], b: [f64; 2], z0: f64, noise: f64) -> Vec<[f64; 3]> {
        let (t, n, len) = frame(a, b).unwrap();
        let mut out = Vec::new();
        let mut rng = crate::geom::SplitMix64::from_state(7);
        for i in 0..=(len / 0.05) as usize {
            for z in [0.6, 1.0, 1.4] {
                let e = rng.range(-noise, noise);
                let s = i as f64 * 0.05;
                out.push([a[0] + s * t[0] + e * n[0], a[1] + s * t[1] + e * n[1], z0 + z]);
            }
        }
        out
    }

    fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> MultiPolygon<f64> {
        MultiPolygon(vec![polygon![(x: x0, y: y0), (x: x1, y: y0), (x: x1, y: y1), (x: x0, y: y1)]])
    }

    #[test]
    fn a_room_outline_inside_its_walls_moves_onto_the_faces() {
        // Walls' faces at x = -0.05, x = 5.03, y = -0.02, y = 4.06; the outline 2-6 cm inside them.
        let mut pts = wall([-0.05, -0.3], [-0.05, 4.3], 0.0, 0.01);
        pts.extend(wall([5.03, -0.3], [5.03, 4.3], 0.0, 0.01));
        pts.extend(wall([-0.3, -0.02], [5.3, -0.02], 0.0, 0.01));
        pts.extend(wall([-0.3, 4.06], [5.3, 4.06], 0.0, 0.01));
        let moved = to_faces(&square(0.0, 0.0, 5.0, 4.0), &PointIndex::new(&pts, 0.25), 0.0, &RULE);
        let want = 5.08 * 4.08;
        assert!((moved.unsigned_area() - want).abs() < 0.05, "{} against {want}", moved.unsigned_area());
        let ext = &moved.0[0].exterior().0;
        assert!(ext.iter().any(|c| (c.x + 0.05).abs() < 0.01 && (c.y + 0.02).abs() < 0.01), "{ext:?}");
    }

    #[test]
    fn an_opening_a_low_cabinet_and_another_storey_move_nothing() {
        // Only a door-sized stretch (1 m of a 4 m edge), a cabinet top below `low`, a wall of the storey above.
        let mut pts = wall([2.0, -0.04], [3.0, -0.04], 0.0, 0.0);
        pts.extend(wall([-0.04, 0.0], [-0.04, 4.0], -0.3, 0.0).into_iter().filter(|p| p[2] < 0.45));
        pts.extend(wall([5.04, 0.0], [5.04, 4.0], 3.0, 0.0));
        let outline = square(0.0, 0.0, 5.0, 4.0);
        assert_eq!(to_faces(&outline, &PointIndex::new(&pts, 0.25), 0.0, &RULE), outline);
        assert_eq!(to_faces(&outline, &PointIndex::new(&[], 0.25), 0.0, &RULE), outline);
    }

    #[test]
    fn a_diagonal_wall_moves_its_edge_along_its_own_normal() {
        // A right triangle whose hypotenuse (x + y = 4) has its wall 3 cm out.
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let tri = MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: 4.0, y: 0.0), (x: 0.0, y: 4.0)]]);
        let pts = wall([4.0 + 0.03 * s, 0.03 * s], [0.03 * s, 4.0 + 0.03 * s], 0.0, 0.005);
        let moved = to_faces(&tri, &PointIndex::new(&pts, 0.25), 0.0, &RULE);
        // The hypotenuse moved 3 cm: the legs grew by 3·√2 cm each.
        let leg = 4.0 + 0.03 * std::f64::consts::SQRT_2;
        assert!((moved.unsigned_area() - leg * leg / 2.0).abs() < 0.01, "{}", moved.unsigned_area());
    }

    #[test]
    fn a_hole_shrinks_onto_its_columns_faces() {
        let hole = LineString::from(vec![(2.0, 2.0), (2.0, 3.0), (3.0, 3.0), (3.0, 2.0), (2.0, 2.0)]);
        let room = polygon![(x: 0.0, y: 0.0), (x: 6.0, y: 0.0), (x: 6.0, y: 6.0), (x: 0.0, y: 6.0)];
        let poly = MultiPolygon(vec![Polygon::new(room.exterior().clone(), vec![hole])]);
        // A column of 0.9 m x 0.9 m inside the 1 m hole.
        let mut pts = wall([2.05, 1.9], [2.05, 3.1], 0.0, 0.0);
        pts.extend(wall([2.95, 1.9], [2.95, 3.1], 0.0, 0.0));
        pts.extend(wall([1.9, 2.05], [3.1, 2.05], 0.0, 0.0));
        pts.extend(wall([1.9, 2.95], [3.1, 2.95], 0.0, 0.0));
        let moved = to_faces(&poly, &PointIndex::new(&pts, 0.25), 0.0, &RULE);
        assert!((moved.unsigned_area() - (36.0 - 0.81)).abs() < 1e-6, "{}", moved.unsigned_area());
    }

    #[test]
    fn a_thin_obstacle_whose_hole_would_collapse_keeps_it() {
        // A 5 cm x 1 m hole whose long sides both see the faces at x = 1.97
        // and x = 2.08 (a thin obstacle's faces within reach of both): each
        // side moves to their median, the same line, and the hole would
        // collapse. The room's own walls, 4 cm out, still move.
        let hole = LineString::from(vec![(2.0, 2.0), (2.0, 3.0), (2.05, 3.0), (2.05, 2.0), (2.0, 2.0)]);
        let room = polygon![(x: 0.0, y: 0.0), (x: 6.0, y: 0.0), (x: 6.0, y: 6.0), (x: 0.0, y: 6.0)];
        let poly = MultiPolygon(vec![Polygon::new(room.exterior().clone(), vec![hole.clone()])]);
        let mut pts = wall([2.08, 1.8], [2.08, 3.2], 0.0, 0.0);
        pts.extend(wall([1.97, 1.8], [1.97, 3.2], 0.0, 0.0));
        for (a, b) in [([-0.04, -0.3], [-0.04, 6.3]), ([6.04, -0.3], [6.04, 6.3]), ([-0.3, -0.04], [6.3, -0.04]), ([-0.3, 6.04], [6.3, 6.04])] {
            pts.extend(wall(a, b, 0.0, 0.0));
        }
        let moved = to_faces(&poly, &PointIndex::new(&pts, 0.25), 0.0, &RULE);
        assert_eq!(moved.0[0].interiors(), &[hole][..]);
        assert!((moved.unsigned_area() - (6.08 * 6.08 - 0.05)).abs() < 1e-6, "{}", moved.unsigned_area());
    }
}
