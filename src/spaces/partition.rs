//! Adjacent spaces' floor polygons made non-overlapping and meeting at their
//! doors (thesis §4.3.3, §7.4).
//!
//! The α-shapes of neighbouring spaces are made independently. Two faults
//! follow: they overlap where floor voxels of one space leaked through a
//! doorway into the other (or the spaces' clusters interleave), and they do
//! not touch at a door, because the wall's thickness and the door voxels
//! removed around the opening leave a gap, so a navigation edge through the
//! door would leave both polygons.
//!
//! # Algorithm
//! 1. **Door direction.** For each door (centre `c`, width `w`, spaces `a`,
//!    `b`), find the walking direction `n` through it: among 72 directions, the
//!    one minimising `d_a + d_b`, where `d_a` is how far a ray from `c` along
//!    `−n` travels before entering `a`'s own part (`a` minus `b`) and `d_b`
//!    along `+n` into `b`'s. Across a wall of thickness `t` that is the
//!    normal (`t`; oblique rays travel `t / cos φ`).
//! 2. **Door bridge.** When both distances are at most
//!    [`DoorSpaceParams::max_gap`](super::DoorSpaceParams::max_gap), extend `a` by the rectangle of width `w`
//!    from `c` back to `c − (d_a + ε) n` and `b` by the one from `c` to
//!    `c + (d_b + ε) n`: the two polygons then share the door line, the
//!    segment of width `w` through `c` across `n`.
//! 3. **Contested area.** For every pair of spaces, every connected part `C`
//!    of their intersection is split: by the line of a door between the two
//!    spaces when one is within `w/2 + door.max_gap` of `C` (each side goes to
//!    the space on that side), otherwise `C` goes whole to the space whose own
//!    part borders more of `C`'s boundary (the space its voxels continue). Each
//!    space only loses area in this step, so resolving pairs one by one never
//!    creates a new overlap.
//!
//! # Examples
//! ```
//! use indoorload::spaces::partition;
//! use geo::{polygon, Area, BooleanOps, MultiPolygon};
//! // two rooms whose α-shapes overlap by 0.3 m, a door at x = 4
//! let a = MultiPolygon(vec![polygon![(x: 0., y: 0.), (x: 4.2, y: 0.), (x: 4.2, y: 3.), (x: 0., y: 3.)]]);
//! let b = MultiPolygon(vec![polygon![(x: 3.9, y: 0.), (x: 8., y: 0.), (x: 8., y: 3.), (x: 3.9, y: 3.)]]);
//! let out = partition(&[(1, a), (2, b)], &[([4.0, 1.5], 0.9, 1, 2)]);
//! assert!(out[0].1.intersection(&out[1].1).unsigned_area() < 1e-9);
//! ```

use geo::{
    Area, BooleanOps, BoundingRect, Contains, Coord, LineString, MultiPolygon, Orient, Point, Polygon, Rect,
    orient::Direction,
};

use super::SpaceParams;
use crate::model::DoorLine;
use super::pole::segment_dist2;

/// Ray-march step when measuring the gap between a door and a polygon, metres.
const RAY_STEP: f64 = 0.01;
/// Number of directions tried for a door's walking direction.
const DIRECTIONS: usize = 72;
/// How far a door bridge reaches into each polygon beyond the gap, metres.
const BRIDGE_OVERLAP: f64 = 0.05;
/// Parts smaller than this (m²) are dropped from the output (numerical slivers).
const SLIVER_AREA: f64 = 1e-6;
/// A sample of one polygon's boundary this close to another's lies on their
/// shared boundary, m: a millimetre, far below a voxel, above the rounding
/// of the polygon operations.
const SHARED_BOUNDARY_TOLERANCE: f64 = 1e-3;

/// [`partition_with`] using the default [`SpaceParams`] (door gap up to 0.6 m,
/// width 0.9 m where a door's width is not a positive number).
///
/// `doors`: `(centre, width, space a, space b)`.
pub fn partition(
    spaces: &[(i64, MultiPolygon<f64>)],
    doors: &[([f64; 2], f64, i64, i64)],
) -> Vec<(i64, MultiPolygon<f64>)> {
    partition_with(spaces, doors, &SpaceParams::default())
}

/// [`partition_with`] within each floor level: spaces whose floors lie
/// within [`SpaceParams::level_gap`] of each other, chained
/// ([`crate::storeys::group_levels`], the storeys' rule), are made
/// non-overlapping together; storeys overlap in xy by nature, and stairs and
/// slopes span levels, so they keep their own polygons.
///
/// # Parameters
/// - `spaces`: `(space id, polygon, floor height)`, the height `None` for a
///   stair or slope.
/// - `doors`: as for [`partition_with`]; only doors both of whose spaces are
///   in one level are used.
///
/// # Returns
/// The same ids in the same order with their new polygons.
pub fn partition_by_level(
    spaces: &[(i64, MultiPolygon<f64>, Option<f64>)],
    doors: &[([f64; 2], f64, i64, i64)],
    params: &SpaceParams,
) -> Vec<(i64, MultiPolygon<f64>)> {
    let floors: Vec<(i64, f64)> = spaces.iter().filter_map(|(id, _, z)| z.map(|z| (*id, z))).collect();
    let z: Vec<f64> = floors.iter().map(|f| f.1).collect();
    let level: std::collections::HashMap<i64, usize> =
        floors.iter().map(|f| f.0).zip(crate::storeys::group_levels(&z, params.level_gap)).collect();
    let n_levels = level.values().max().map_or(0, |m| m + 1);
    let mut out: std::collections::HashMap<i64, MultiPolygon<f64>> = spaces.iter().map(|(id, p, _)| (*id, p.clone())).collect();
    for l in 0..n_levels {
        let group: Vec<(i64, MultiPolygon<f64>)> =
            spaces.iter().filter(|(id, _, _)| level.get(id) == Some(&l)).map(|(id, p, _)| (*id, p.clone())).collect();
        let ds: Vec<_> = doors.iter().filter(|d| level.get(&d.2) == Some(&l) && level.get(&d.3) == Some(&l)).copied().collect();
        for (id, p) in partition_with(&group, &ds, params) {
            out.insert(id, p);
        }
    }
    spaces.iter().map(|(id, _, _)| (*id, out.remove(id).expect("every id is in out"))).collect()
}

/// Make the spaces' polygons non-overlapping and meeting at the doors; see the
/// [module docs](self).
///
/// # Parameters
/// - `spaces`: `(space id, polygon)`; order is kept in the output.
/// - `doors`: `(centre [x, y], clear width m, space a, space b)`; doors naming
///   a space not in `spaces` are ignored.
/// - `params`: `door.max_gap`, `door.width` (used when a width is not positive).
///
/// # Returns
/// The same ids, in the same order, with their new polygons (exteriors
/// counter-clockwise). Pairwise intersections have zero area up to rounding.
pub fn partition_with(
    spaces: &[(i64, MultiPolygon<f64>)],
    doors: &[([f64; 2], f64, i64, i64)],
    params: &SpaceParams,
) -> Vec<(i64, MultiPolygon<f64>)> {
    let mut polys: Vec<MultiPolygon<f64>> = spaces.iter().map(|(_, p)| p.clone()).collect();
    let index = |id: i64| spaces.iter().position(|(s, _)| *s == id);

    // 1 + 2: door directions and bridges (directions measured on the input)
    let mut lines: Vec<SidedLine> = Vec::new();
    for &(c, w, a, b) in doors {
        let (Some(ia), Some(ib)) = (index(a), index(b)) else { continue };
        if ia == ib || !(c[0].is_finite() && c[1].is_finite()) {
            continue;
        }
        let width = if w.is_finite() && w > 0.0 { w } else { params.door.width };
        let own_a = spaces[ia].1.difference(&spaces[ib].1);
        let own_b = spaces[ib].1.difference(&spaces[ia].1);
        let Some((n, da, db)) = door_direction(c, &own_a, &own_b, params.door.max_gap) else { continue };
        let line = SidedLine { line: DoorLine::across(c, n, width), a: ia, b: ib };
        if da > 0.0 {
            polys[ia] = polys[ia].union(&rect(&line.line, -(da + BRIDGE_OVERLAP), 0.0));
        }
        if db > 0.0 {
            polys[ib] = polys[ib].union(&rect(&line.line, 0.0, db + BRIDGE_OVERLAP));
        }
        lines.push(line);
    }

    // 3: contested area
    for i in 0..polys.len() {
        for j in i + 1..polys.len() {
            if !bbox_overlap(&polys[i], &polys[j]) {
                continue;
            }
            let inter = polys[i].intersection(&polys[j]);
            for comp in inter.0.iter().filter(|c| c.unsigned_area() > SLIVER_AREA) {
                let cm = MultiPolygon(vec![comp.clone()]);
                let door = lines.iter().find(|l| {
                    ((l.a == i && l.b == j) || (l.a == j && l.b == i))
                        && boundary_distance(&cm, l.line.center) <= l.line.half_width + params.door.max_gap
                });
                if let Some(l) = door {
                    // the half plane on the door's `a` side, clipped to the component's box
                    let side_a = cm.intersection(&half_plane(&l.line, comp));
                    let side_b = cm.difference(&side_a);
                    let (to_i, to_j) = if l.a == i { (side_a, side_b) } else { (side_b, side_a) };
                    polys[i] = polys[i].difference(&to_j);
                    polys[j] = polys[j].difference(&to_i);
                } else {
                    let own_i = polys[i].difference(&polys[j]);
                    let own_j = polys[j].difference(&polys[i]);
                    if shared_boundary(comp, &own_i) >= shared_boundary(comp, &own_j) {
                        polys[j] = polys[j].difference(&cm);
                    } else {
                        polys[i] = polys[i].difference(&cm);
                    }
                }
            }
        }
    }

    spaces
        .iter()
        .zip(polys)
        .map(|((id, _), p)| {
            let kept = MultiPolygon(p.0.into_iter().filter(|q| q.unsigned_area() > SLIVER_AREA).collect());
            (*id, kept.orient(Direction::Default))
        })
        .collect()
}

/// A door's line (its normal the walking direction from space `a` to `b`)
/// with the indices of those spaces.
#[derive(Debug, Clone, Copy)]
struct SidedLine {
    line: DoorLine,
    a: usize,
    b: usize,
}

/// Rectangle of door line `l`'s width between offsets `s0 < s1` along its normal.
fn rect(l: &DoorLine, s0: f64, s1: f64) -> Polygon<f64> {
    let [nx, ny] = l.normal;
    let (ux, uy) = (-ny * l.half_width, nx * l.half_width);
    let p = |s: f64, sign: f64| (l.center[0] + s * nx + sign * ux, l.center[1] + s * ny + sign * uy);
    let ring = vec![p(s0, -1.0), p(s1, -1.0), p(s1, 1.0), p(s0, 1.0), p(s0, -1.0)];
    Polygon::new(LineString::from(ring), vec![]).orient(Direction::Default)
}

/// The half plane `n · (x − c) ≤ 0` of door line `l` (the `a` side), as a
/// polygon large enough to cover `around`.
fn half_plane(l: &DoorLine, around: &Polygon<f64>) -> Polygon<f64> {
    let r = around.bounding_rect().unwrap_or(Rect::new((0.0, 0.0), (0.0, 0.0)));
    let reach = {
        let dx = (r.min().x - l.center[0]).abs().max((r.max().x - l.center[0]).abs());
        let dy = (r.min().y - l.center[1]).abs().max((r.max().y - l.center[1]).abs());
        2.0 * (dx * dx + dy * dy).sqrt() + 1.0
    };
    let big = DoorLine { half_width: reach, ..*l };
    rect(&big, -reach, 0.0)
}

/// The walking direction through a door and the gaps on both sides:
/// `(n, d_a, d_b)` minimising `d_a + d_b`, or `None` if a side is farther than `max_gap`.
fn door_direction(
    c: [f64; 2],
    own_a: &MultiPolygon<f64>,
    own_b: &MultiPolygon<f64>,
    max_gap: f64,
) -> Option<([f64; 2], f64, f64)> {
    let mut best: Option<([f64; 2], f64, f64)> = None;
    for k in 0..DIRECTIONS {
        let t = k as f64 * std::f64::consts::TAU / DIRECTIONS as f64;
        let n = [t.cos(), t.sin()];
        let Some(da) = ray_gap(c, [-n[0], -n[1]], own_a, max_gap) else { continue };
        let Some(db) = ray_gap(c, n, own_b, max_gap) else { continue };
        if best.is_none_or(|(_, a, b)| da + db < a + b - 1e-12) {
            best = Some((n, da, db));
        }
    }
    best
}

/// Distance along the ray `c + s·dir` (`s` in steps of [`RAY_STEP`]) to the
/// first point inside `mp`, or `None` if beyond `max_gap`.
fn ray_gap(c: [f64; 2], dir: [f64; 2], mp: &MultiPolygon<f64>, max_gap: f64) -> Option<f64> {
    let steps = (max_gap / RAY_STEP).ceil() as usize;
    (0..=steps)
        .map(|k| k as f64 * RAY_STEP)
        .find(|&s| mp.contains(&Point::new(c[0] + s * dir[0], c[1] + s * dir[1])))
}

/// Unsigned distance from `p` to `mp` (0 inside).
fn boundary_distance(mp: &MultiPolygon<f64>, p: [f64; 2]) -> f64 {
    let q = Coord { x: p[0], y: p[1] };
    if mp.contains(&Point(q)) {
        return 0.0;
    }
    mp.0.iter()
        .flat_map(|poly| std::iter::once(poly.exterior()).chain(poly.interiors()))
        .flat_map(|r| r.lines())
        .map(|s| segment_dist2(q, s.start, s.end))
        .fold(f64::INFINITY, f64::min)
        .sqrt()
}

/// Length of `comp`'s boundary lying within 1 mm of `other` (sampled every 2 cm).
fn shared_boundary(comp: &Polygon<f64>, other: &MultiPolygon<f64>) -> f64 {
    const STEP: f64 = 0.02;
    let mut len = 0.0;
    for ring in std::iter::once(comp.exterior()).chain(comp.interiors()) {
        for s in ring.lines() {
            let l = ((s.end.x - s.start.x).powi(2) + (s.end.y - s.start.y).powi(2)).sqrt();
            let k = (l / STEP).ceil().max(1.0) as usize;
            for i in 0..k {
                let t = (i as f64 + 0.5) / k as f64;
                let p = [s.start.x + t * (s.end.x - s.start.x), s.start.y + t * (s.end.y - s.start.y)];
                if boundary_distance(other, p) < SHARED_BOUNDARY_TOLERANCE {
                    len += l / k as f64;
                }
            }
        }
    }
    len
}

fn bbox_overlap(a: &MultiPolygon<f64>, b: &MultiPolygon<f64>) -> bool {
    match (a.bounding_rect(), b.bounding_rect()) {
        (Some(r), Some(s)) => {
            r.min().x <= s.max().x && s.min().x <= r.max().x && r.min().y <= s.max().y && s.min().y <= r.max().y
        }
        _ => false,
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use geo::polygon;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> MultiPolygon<f64> {
        MultiPolygon(vec![polygon![(x: x0, y: y0), (x: x1, y: y0), (x: x1, y: y1), (x: x0, y: y1)]])
    }

    #[test]
    fn overlapping_rooms_become_disjoint_and_split_at_the_door_line() {
        // room 1 leaks 0.3 m past the door line x = 4, room 2 leaks 0.1 m back
        let a = rect(0.0, 0.0, 4.3, 3.0);
        let b = rect(3.9, 0.0, 8.0, 3.0);
        let out = partition(&[(1, a.clone()), (2, b.clone())], &[([4.0, 1.5], 0.9, 1, 2)]);
        assert_eq!(out.iter().map(|(i, _)| *i).collect::<Vec<_>>(), vec![1, 2]);
        let inter = out[0].1.intersection(&out[1].1).unsigned_area();
        assert!(inter < 1e-9, "overlap {inter}");
        // nothing is lost: the union is unchanged
        let before = a.union(&b).unsigned_area();
        let after = out[0].1.union(&out[1].1).unsigned_area();
        assert!((before - after).abs() < 1e-6, "{before} vs {after}");
        // the split is the door line x = 4
        assert!((out[0].1.unsigned_area() - 12.0).abs() < 1e-6, "{}", out[0].1.unsigned_area());
        assert!((out[1].1.unsigned_area() - 12.0).abs() < 1e-6, "{}", out[1].1.unsigned_area());
    }

    #[test]
    fn overlap_without_a_door_goes_to_the_space_it_continues() {
        // a thin 0.1 m strip of room 2 inside room 1's 1 m tongue
        let a = rect(0.0, 0.0, 4.0, 3.0);
        let b = MultiPolygon(vec![polygon![(x: 3.9, y: 1.0), (x: 4.0, y: 1.0), (x: 4.0, y: 0.0), (x: 8.0, y: 0.0), (x: 8.0, y: 3.0), (x: 4.0, y: 3.0), (x: 4.0, y: 2.0), (x: 3.9, y: 2.0)]]);
        let out = partition(&[(1, a), (2, b)], &[]);
        let inter = out[0].1.intersection(&out[1].1).unsigned_area();
        assert!(inter < 1e-9, "overlap {inter}");
        assert!(out[0].1.unsigned_area() + out[1].1.unsigned_area() > 23.99);
    }

    #[test]
    fn a_gap_at_the_door_is_bridged_so_both_polygons_reach_the_door_line() {
        // a 0.2 m wall between x = 3.9 and 4.1, door centre at (4, 1.5)
        let a = rect(0.0, 0.0, 3.9, 3.0);
        let b = rect(4.1, 0.0, 8.0, 3.0);
        let out = partition(&[(1, a), (2, b)], &[([4.0, 1.5], 0.9, 1, 2)]);
        let inter = out[0].1.intersection(&out[1].1).unsigned_area();
        assert!(inter < 1e-9, "overlap {inter}");
        let door = Point::new(4.0, 1.5);
        for (id, p) in &out {
            assert!(boundary_distance(p, [4.0, 1.5]) < 1e-9, "space {id} does not reach the door");
            // just off the door on its own side is inside
            let probe = if *id == 1 { Point::new(3.95, 1.5) } else { Point::new(4.05, 1.5) };
            assert!(p.contains(&probe), "space {id}");
            assert!(!p.contains(&Point::new(4.0, 2.5)), "the wall beside the door stays outside {id}");
        }
        let _ = door;
        // each gained a 0.9 m x (0.1 + 0.05) m bridge, minus what lies inside already
        assert!((out[0].1.unsigned_area() - (11.7 + 0.9 * 0.1)).abs() < 0.02, "{}", out[0].1.unsigned_area());
    }

    #[test]
    fn doors_to_unknown_spaces_are_ignored() {
        let a = rect(0.0, 0.0, 1.0, 1.0);
        let out = partition(&[(1, a.clone())], &[([1.0, 0.5], 0.9, 1, 99)]);
        assert!((out[0].1.unsigned_area() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn levels_are_partitioned_apart_and_stairs_keep_their_polygons() {
        use geo::{Area, BooleanOps};
        let sq = |x0: f64, x1: f64| MultiPolygon(vec![geo::polygon![(x: x0, y: 0.0), (x: x1, y: 0.0), (x: x1, y: 3.0), (x: x0, y: 3.0)]]);
        // Two overlapping rooms on the ground floor, one room above them, a stair over all.
        let spaces = vec![
            (1, sq(0.0, 4.2), Some(0.0)),
            (2, sq(3.8, 8.0), Some(0.05)),
            (3, sq(0.0, 8.0), Some(3.0)),
            (4, sq(2.0, 6.0), None),
        ];
        let out = partition_by_level(&spaces, &[([4.0, 1.5], 0.9, 1, 2)], &SpaceParams::default());
        assert_eq!(out.iter().map(|o| o.0).collect::<Vec<_>>(), vec![1, 2, 3, 4]);
        assert!(out[0].1.intersection(&out[1].1).unsigned_area() < 1e-6, "the ground-floor rooms overlap");
        assert!((out[2].1.unsigned_area() - 24.0).abs() < 1e-9, "the upper room, a level up, is not cut");
        assert_eq!(out[3].1, spaces[3].1);
        // One level for all (a huge gap): the upper room is cut too.
        let one = partition_by_level(&spaces, &[], &SpaceParams { level_gap: 10.0, ..SpaceParams::default() });
        assert!(one[0].1.intersection(&one[2].1).unsigned_area() < 1e-6, "one level: no overlaps");
        assert!(out[0].1.intersection(&out[2].1).unsigned_area() > 1.0, "two levels overlap in xy");
    }

}
