//! A true cellular partition of the primal space and the boundaries between
//! its cells.
//!
//! # Algorithm
//! IndoorGML's primal space is a partition: two cells share at most
//! boundary surfaces, never volume (OGC 14-005r5, §7.1; the thick-wall model
//! of Flikweert 2019, §2.1, Figure 2.2, where a door is a cell of its own
//! bounded by the faces it shares with the rooms). The α-shapes of the
//! spaces and the door boxes of [`super::door_cell`] are measured
//! independently, so they overlap: a door box reaches into both rooms it
//! joins, and neighbouring α-shapes may reach into each other.
//!
//! 1. **Cut.** Spaces are taken in a fixed priority order: stairs and
//!    slopes first (vertical cells that span storeys), then the others,
//!    each by id; doors come last (see [`partition`]). Every space is cut
//!    back by the footprint of every earlier space whose height range
//!    overlaps its own, when the two
//!    footprints overlap by more than [`PartitionParams::min_overlap_m2`]
//!    (polygon difference, `geo`'s `BooleanOps`). The cut pieces are
//!    snapped inward with [`super::solid::simplify_polygon_inward`] (convex
//!    corners only, so a piece never grows back into the cell that cut it)
//!    so no corner is closer than the vertex tolerance. Prisms of cells whose height ranges overlap
//!    then have disjoint interiors; cells on different storeys never touch.
//!    A hole a cut leaves pinched against another ring of its polygon (closer
//!    than the tolerance: the cut by a cell that touches the cell's outline
//!    at a corner leaves a hole touching the exterior there) is repaired:
//!    over a pinch the solid's walls would meet along one vertical edge,
//!    which is no 2-manifold shell (ISO 19107; SFCGAL refuses it as
//!    self-intersecting). A hole no other cell of overlapping heights
//!    covers is filled; one that another cell stands in is opened to the
//!    outside through a mouth twice the tolerance wide at the pinch, so the
//!    cell only shrinks (by at most a few square millimetres).
//! 2. **Boundaries.** Where two cells of overlapping height ranges share a
//!    stretch of footprint boundary (edges parallel within
//!    [`PartitionParams::max_angle_rad`], at most the vertex tolerance apart,
//!    overlapping for at least the tolerance), the shared stretches are
//!    chained into polylines along the first cell's ring. Each chain is one
//!    boundary: a vertical surface from the higher of the two floors to the
//!    lower of the two tops.
//!
//! Which boundary class a chain is (ConnectionBoundary, TransferBoundary or
//! a plain CellSpaceBoundary) is decided by the writer from the cells and
//! the graph.

use geo::{BooleanOps, Area};

use super::layers::CellRef;
use super::door_cell::point_segment_distance;
use crate::geom::{dist2d, nearest_on_segment};
use super::solid::simplify_polygon_inward;
use crate::model::Polygon2;

/// Parameters of [`partition`] and [`shared_boundaries`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartitionParams {
    /// Corners closer than this are one corner; boundaries shorter than this
    /// are not written (m). See [`super::GmlOptions::min_vertex_distance_m`].
    pub tol: f64,
    /// Two footprints overlapping by more than this are cut apart (m²).
    /// See [`super::GmlOptions::min_overlap_m2`].
    pub min_overlap_m2: f64,
    /// Two edges at most this angle apart count as parallel (rad).
    pub max_angle_rad: f64,
}

/// A cell's footprint and height range.
#[derive(Debug, Clone, PartialEq)]
pub struct Footprint {
    /// Which cell.
    pub cell: CellRef,
    /// Normalised polygons (exterior counter-clockwise, holes clockwise).
    pub parts: Vec<Polygon2>,
    /// Bottom of the prism.
    pub z0: f64,
    /// Top of the prism.
    pub z1: f64,
    /// Doors: the box a door keeps when the rooms meet at it (see
    /// [`partition`]); empty for spaces.
    pub nominal: Vec<Polygon2>,
    /// Doors: the least footprint area (m²) an opening cut out of the wall
    /// gap may have before the door falls back to `nominal`.
    pub min_area: f64,
    /// Spaces: cut order before the id; 0 for vertical cells (stairs,
    /// slopes: they span storeys, so the floors they pass through are cut
    /// back, not they), 1 for the others.
    pub rank: u8,
}

/// A stretch of boundary shared by two cells.
#[derive(Debug, Clone, PartialEq)]
pub struct SharedBoundary {
    /// The first cell (a door when one of the two is a door).
    pub a: CellRef,
    /// The second cell.
    pub b: CellRef,
    /// The shared polyline at floor level, along `a`'s ring (≥ 2 points).
    pub line: Vec<[f64; 2]>,
    /// Bottom of the shared surface.
    pub z0: f64,
    /// Top of the shared surface.
    pub z1: f64,
}

fn to_geo(p: &Polygon2) -> geo::Polygon<f64> {
    let ring = |r: &[[f64; 2]]| geo::LineString::from(r.iter().map(|q| (q[0], q[1])).collect::<Vec<_>>());
    geo::Polygon::new(ring(&p.exterior), p.holes.iter().map(|h| ring(h)).collect())
}

fn from_geo(p: &geo::Polygon<f64>) -> Polygon2 {
    let ring = |r: &geo::LineString<f64>| {
        let mut v: Vec<[f64; 2]> = r.coords().map(|c| [c.x, c.y]).collect();
        if v.len() > 1 && v.first() == v.last() {
            v.pop();
        }
        v
    };
    let mut out = Polygon2 { exterior: ring(p.exterior()), holes: p.interiors().iter().map(ring).collect() };
    // geo may return either orientation: make it the model's
    if super::solid::signed_area2(&out.exterior) < 0.0 {
        out.exterior.reverse();
    }
    for h in &mut out.holes {
        if super::solid::signed_area2(h) > 0.0 {
            h.reverse();
        }
    }
    out
}

fn multi(parts: &[Polygon2]) -> geo::MultiPolygon<f64> {
    geo::MultiPolygon(parts.iter().map(to_geo).collect())
}

/// Do the half-open height ranges of two cells overlap (by more than `tol`)?
pub fn heights_overlap(a: &Footprint, b: &Footprint, tol: f64) -> bool {
    a.z0 < b.z1 - tol && b.z0 < a.z1 - tol
}

/// Priority of a cell in the cut: doors first, then spaces by rank, each by id.
fn priority(f: &Footprint) -> (u8, u8, i64) {
    match f.cell {
        CellRef::Door(id) => (0, 0, id),
        CellRef::Space(id) => (1, f.rank, id),
    }
}

/// Area of the overlap of two footprints (m²).
pub fn overlap_area(a: &[Polygon2], b: &[Polygon2]) -> f64 {
    if a.is_empty() || b.is_empty() {
        return 0.0;
    }
    multi(a).intersection(&multi(b)).unsigned_area()
}

/// Cut `cells` into a partition (step 1 of the module doc), in place.
///
/// # Algorithm
/// 1. Each space is cut back by the spaces of lower id whose height range
///    overlaps its own.
/// 2. Each door (by id): its reach box (`parts`, across the whole wall
///    gap) minus every overlapping space and earlier door is the opening
///    between the rooms. When less than `min_area` of it is left (the rooms
///    touch or overlap at the door), the door keeps its `nominal` box
///    instead and the spaces are cut back by that.
///
/// # Returns
/// Every cut `(cell cut, cut by, overlap area m²)`, in the order made.
pub fn partition(cells: &mut [Footprint], params: &PartitionParams) -> Vec<(CellRef, CellRef, f64)> {
    let mut order: Vec<usize> = (0..cells.len()).collect();
    order.sort_by_key(|&i| priority(&cells[i]));
    let (doors, spaces): (Vec<usize>, Vec<usize>) = order.iter().partition(|&&i| matches!(cells[i].cell, CellRef::Door(_)));
    let mut cuts = Vec::new();
    for (k, &i) in spaces.iter().enumerate() {
        for &j in &spaces[..k] {
            cut(cells, i, j, params, &mut cuts);
        }
    }
    for (k, &d) in doors.iter().enumerate() {
        let before = cuts.len();
        for &j in spaces.iter().chain(&doors[..k]) {
            cut(cells, d, j, params, &mut cuts);
        }
        let left: f64 = cells[d].parts.iter().map(|p| to_geo(p).unsigned_area()).sum();
        if left >= cells[d].min_area || cells[d].nominal.is_empty() {
            continue;
        }
        // the rooms meet at the door: the nominal box cuts them instead
        cuts.truncate(before);
        cells[d].parts = cells[d].nominal.clone();
        for &j in &doors[..k] {
            cut(cells, d, j, params, &mut cuts);
        }
        for &s in &spaces {
            cut(cells, s, d, params, &mut cuts);
        }
    }
    for (cell, area) in fill_pinched_holes(cells, params) {
        tracing::debug!("filled a pinched hole of {area:.6} m² in {cell:?}");
    }
    cuts
}

/// Least distance between two closed rings (0 where they touch or cross).
fn ring_distance(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let to = |p: [f64; 2], r: &[[f64; 2]]| {
        (0..r.len()).map(|k| point_segment_distance(p, r[k], r[(k + 1) % r.len()])).fold(f64::INFINITY, f64::min)
    };
    let ab = a.iter().map(|p| to(*p, b)).fold(f64::INFINITY, f64::min);
    b.iter().map(|p| to(*p, a)).fold(ab, f64::min)
}

/// Is hole `h` of `p` closer than `tol` to the exterior or another hole?
fn pinched(p: &Polygon2, h: usize, tol: f64) -> bool {
    let others = std::iter::once(&p.exterior).chain(p.holes.iter().enumerate().filter(|(k, _)| *k != h).map(|(_, r)| r));
    others.into_iter().any(|r| ring_distance(&p.holes[h], r) < tol)
}

/// `ring` with the point on it nearest `p` as a corner (an existing corner
/// within `tol`, else one inserted into its edge); the corner's index.
fn with_corner_near(ring: &[[f64; 2]], p: [f64; 2], tol: f64) -> (Vec<[f64; 2]>, usize) {
    let n = ring.len();
    let (k, q) = (0..n)
        .map(|k| (k, nearest_on_segment(p, ring[k], ring[(k + 1) % n])))
        .min_by(|a, b| dist2d(a.1, p).total_cmp(&dist2d(b.1, p)))
        .expect("a ring has corners");
    for i in [k, (k + 1) % n] {
        if dist2d(ring[i], q) < tol {
            return (ring.to_vec(), i);
        }
    }
    let mut out = ring.to_vec();
    out.insert(k + 1, q);
    (out, k + 1)
}

/// The point `eps` from `a` towards `b`.
fn toward(a: [f64; 2], b: [f64; 2], eps: f64) -> [f64; 2] {
    let l = dist2d(a, b);
    [a[0] + eps * (b[0] - a[0]) / l, a[1] + eps * (b[1] - a[1]) / l]
}

/// `p` with hole `h`, pinched against the exterior, joined to the outside
/// through a mouth `2 tol` wide at the pinch (step 1 of the module doc):
/// the exterior runs up to `2 tol` before the pinch, round the hole, and on
/// from `2 tol` after it. `None` when the pinch's edges are too short for
/// the mouth or the result would not lie inside `p`.
fn open_pinched_hole(p: &Polygon2, h: usize, tol: f64) -> Option<Polygon2> {
    let eps = 2.0 * tol;
    let hole = &p.holes[h];
    // the closest pair of points, one a corner of the hole or of the exterior
    let gap = |a: [f64; 2], r: &[[f64; 2]]| {
        (0..r.len()).map(|k| nearest_on_segment(a, r[k], r[(k + 1) % r.len()])).map(|q| (dist2d(q, a), q)).min_by(|x, y| x.0.total_cmp(&y.0))
    };
    let from_hole = hole.iter().filter_map(|c| gap(*c, &p.exterior).map(|(d, q)| (d, *c, q)));
    let from_ext = p.exterior.iter().filter_map(|c| gap(*c, hole).map(|(d, q)| (d, q, *c)));
    let (_, on_hole, on_ext) = from_hole.chain(from_ext).min_by(|x, y| x.0.total_cmp(&y.0))?;
    let (ext, m) = with_corner_near(&p.exterior, on_ext, tol);
    let (hol, k) = with_corner_near(hole, on_hole, tol);
    let (ne, nh) = (ext.len(), hol.len());
    let (q, c) = (ext[m], hol[k]);
    let near = [ext[(m + ne - 1) % ne], ext[(m + 1) % ne], hol[(k + 1) % nh], hol[(k + nh - 1) % nh]];
    if near.iter().zip([q, q, c, c]).any(|(a, b)| dist2d(*a, b) < 2.0 * eps) {
        return None;
    }
    let mut ring: Vec<[f64; 2]> = (1..ne).map(|i| ext[(m + i) % ne]).collect();
    // ring now runs from the corner after the pinch to the one before it
    ring.insert(0, toward(q, near[1], eps));
    ring.push(toward(q, near[0], eps));
    ring.push(toward(c, near[2], eps));
    ring.extend((1..nh).map(|i| hol[(k + i) % nh]));
    ring.push(toward(c, near[3], eps));
    let holes = p.holes.iter().enumerate().filter(|(i, _)| *i != h).map(|(_, r)| r.clone()).collect();
    // the mouth's corners may sit within the tolerance of a line (a sliver
    // of a hole along the wall): snapped inward like every cut piece
    let out = simplify_polygon_inward(&Polygon2 { exterior: ring, holes }, tol)?;
    let (a, b) = (to_geo(&out), to_geo(p));
    (a.difference(&b).unsigned_area() < tol * tol * 1e-3 && a.unsigned_area() > 0.0).then_some(out)
}

/// Repair every pinched hole (step 1 of the module doc): filled when no
/// other cell of overlapping heights covers it by more than
/// `min_overlap_m2`, else opened to the outside ([`open_pinched_hole`]);
/// returns the holes filled, `(cell, hole area m²)`.
fn fill_pinched_holes(cells: &mut [Footprint], params: &PartitionParams) -> Vec<(CellRef, f64)> {
    let mut filled = Vec::new();
    for i in 0..cells.len() {
        for k in 0..cells[i].parts.len() {
            let mut h = 0;
            while h < cells[i].parts[k].holes.len() {
                let part = &cells[i].parts[k];
                if !pinched(part, h, params.tol) {
                    h += 1;
                    continue;
                }
                let hole = [Polygon2 { exterior: part.holes[h].iter().rev().copied().collect(), holes: vec![] }];
                let covered = (0..cells.len()).any(|j| {
                    j != i && heights_overlap(&cells[i], &cells[j], params.tol) && overlap_area(&hole, &cells[j].parts) > params.min_overlap_m2
                });
                if covered {
                    match open_pinched_hole(part, h, params.tol) {
                        Some(p) => cells[i].parts[k] = p,
                        None => h += 1,
                    }
                    continue;
                }
                filled.push((cells[i].cell, to_geo(&hole[0]).unsigned_area()));
                cells[i].parts[k].holes.remove(h);
            }
        }
    }
    filled
}

/// Cut cell `i` back by cell `j` when their prisms overlap.
fn cut(cells: &mut [Footprint], i: usize, j: usize, params: &PartitionParams, cuts: &mut Vec<(CellRef, CellRef, f64)>) {
    if cells[i].parts.is_empty() || cells[j].parts.is_empty() || !heights_overlap(&cells[i], &cells[j], params.tol) {
        return;
    }
    let area = overlap_area(&cells[i].parts, &cells[j].parts);
    if area <= params.min_overlap_m2 {
        return;
    }
    let rest = multi(&cells[i].parts).difference(&multi(&cells[j].parts));
    // snapped inward only: the piece must not reach back into `j` (or into a cell that cut it before)
    cells[i].parts = rest.0.iter().filter_map(|p| simplify_polygon_inward(&from_geo(p), params.tol)).collect();
    cuts.push((cells[i].cell, cells[j].cell, area));
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn bbox(parts: &[Polygon2]) -> Option<([f64; 2], [f64; 2])> {
    let mut it = parts.iter().flat_map(|p| p.exterior.iter());
    let first = *it.next()?;
    Some(it.fold((first, first), |(lo, hi), q| ([lo[0].min(q[0]), lo[1].min(q[1])], [hi[0].max(q[0]), hi[1].max(q[1])])))
}

/// The parameter intervals `[t0, t1]` (metres from `a`) of segment `a b`
/// that lie on some edge of `rings` (parallel, within `tol`), merged.
fn shared_intervals(a: [f64; 2], b: [f64; 2], rings: &[&Vec<[f64; 2]>], p: &PartitionParams) -> Vec<(f64, f64)> {
    let d = sub(b, a);
    let len = d[0].hypot(d[1]);
    if len < p.tol {
        return Vec::new();
    }
    let u = [d[0] / len, d[1] / len];
    let mut iv: Vec<(f64, f64)> = Vec::new();
    for ring in rings {
        let n = ring.len();
        for k in 0..n {
            let (c, e) = (ring[k], ring[(k + 1) % n]);
            let de = sub(e, c);
            let le = de[0].hypot(de[1]);
            if le < p.tol {
                continue;
            }
            // parallel (either direction)
            let sin = (u[0] * de[1] - u[1] * de[0]) / le;
            if sin.abs() > p.max_angle_rad.sin() {
                continue;
            }
            // both ends of c e near the line of a b
            let off = |q: [f64; 2]| {
                let aq = sub(q, a);
                (u[0] * aq[1] - u[1] * aq[0]).abs()
            };
            if off(c) > p.tol || off(e) > p.tol {
                continue;
            }
            let t = |q: [f64; 2]| {
                let aq = sub(q, a);
                u[0] * aq[0] + u[1] * aq[1]
            };
            let (t0, t1) = (t(c).min(t(e)).max(0.0), t(c).max(t(e)).min(len));
            if t1 - t0 >= p.tol {
                iv.push((t0, t1));
            }
        }
    }
    iv.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut merged: Vec<(f64, f64)> = Vec::new();
    for (t0, t1) in iv {
        match merged.last_mut() {
            Some(last) if t0 <= last.1 + p.tol => last.1 = last.1.max(t1),
            _ => merged.push((t0, t1)),
        }
    }
    merged
}

/// The stretches of boundary `a` and `b` share (step 2 of the module doc),
/// as polylines along `a`'s rings.
pub fn shared_lines(a: &[Polygon2], b: &[Polygon2], p: &PartitionParams) -> Vec<Vec<[f64; 2]>> {
    let b_rings: Vec<&Vec<[f64; 2]>> = b.iter().flat_map(|q| std::iter::once(&q.exterior).chain(&q.holes)).collect();
    let mut lines = Vec::new();
    for ring in a.iter().flat_map(|q| std::iter::once(&q.exterior).chain(&q.holes)) {
        let n = ring.len();
        // pieces in ring order: (from, to, starts at the edge's first corner, ends at its last)
        let mut pieces: Vec<([f64; 2], [f64; 2], bool, bool)> = Vec::new();
        for k in 0..n {
            let (s, e) = (ring[k], ring[(k + 1) % n]);
            let d = sub(e, s);
            let len = d[0].hypot(d[1]);
            for (t0, t1) in shared_intervals(s, e, &b_rings, p) {
                let at = |t: f64| if t >= len - p.tol { e } else if t <= p.tol { s } else { [s[0] + d[0] * t / len, s[1] + d[1] * t / len] };
                pieces.push((at(t0), at(t1), t0 <= p.tol, t1 >= len - p.tol));
            }
        }
        let mut chains: Vec<Vec<[f64; 2]>> = Vec::new();
        let mut open_end = false;
        for (from, to, at_start, at_end) in &pieces {
            match chains.last_mut() {
                Some(c) if open_end && *at_start && c.last() == Some(from) => c.push(*to),
                _ => chains.push(vec![*from, *to]),
            }
            open_end = *at_end;
        }
        // a chain that runs through the ring's first corner
        if chains.len() > 1
            && open_end
            && pieces.first().is_some_and(|f| f.2)
            && chains.last().and_then(|c| c.last()) == chains.first().and_then(|c| c.first())
        {
            let first = chains.remove(0);
            chains.last_mut().expect("two or more").extend_from_slice(&first[1..]);
        }
        lines.extend(chains);
    }
    lines
}

/// Every boundary shared by two cells of `cells` whose height ranges
/// overlap, ordered by cell pair then along the ring. The first cell of a
/// pair is the door when one is a door, else the lower [`CellRef`].
pub fn shared_boundaries(cells: &[Footprint], p: &PartitionParams) -> Vec<SharedBoundary> {
    let boxes: Vec<Option<([f64; 2], [f64; 2])>> = cells.iter().map(|c| bbox(&c.parts)).collect();
    let mut out = Vec::new();
    let mut idx: Vec<usize> = (0..cells.len()).collect();
    idx.sort_by_key(|&i| priority(&cells[i]));
    for (x, &i) in idx.iter().enumerate() {
        for &j in &idx[x + 1..] {
            let (Some(bi), Some(bj)) = (boxes[i], boxes[j]) else { continue };
            let apart = (0..2).any(|k| bi.0[k] > bj.1[k] + p.tol || bj.0[k] > bi.1[k] + p.tol);
            if apart || !heights_overlap(&cells[i], &cells[j], p.tol) {
                continue;
            }
            let (z0, z1) = (cells[i].z0.max(cells[j].z0), cells[i].z1.min(cells[j].z1));
            for line in shared_lines(&cells[i].parts, &cells[j].parts, p) {
                out.push(SharedBoundary { a: cells[i].cell, b: cells[j].cell, line, z0, z1 });
            }
        }
    }
    out
}

#[cfg(test)]
mod test {
    use super::*;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon2 {
        Polygon2 { exterior: vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]], holes: vec![] }
    }

    fn params() -> PartitionParams {
        PartitionParams { tol: 0.001, min_overlap_m2: 1e-6, max_angle_rad: 0.01 }
    }

    fn cell(c: CellRef, p: Polygon2, z1: f64) -> Footprint {
        Footprint { cell: c, parts: vec![p], z0: 0.0, z1, nominal: vec![], min_area: 0.0, rank: 1 }
    }

    /// `parts` is the one rectangle `r` (any start corner, corners snapped).
    fn same_rect(parts: &[Polygon2], r: [f64; 4]) {
        assert_eq!(parts.len(), 1, "{parts:?}");
        let (lo, hi) = bbox(parts).unwrap();
        for (got, want) in [lo[0], lo[1], hi[0], hi[1]].iter().zip(r) {
            // geo's boolean operations work on a fixed-point grid (nm here)
            assert!((got - want).abs() < 1e-6, "{parts:?} is not {r:?}");
        }
        assert_eq!(parts[0].exterior.len(), 4, "{parts:?}");
        assert!(super::super::solid::signed_area2(&parts[0].exterior) > 0.0);
    }

    fn no_overlap(cells: &[Footprint]) {
        for i in 0..cells.len() {
            for j in i + 1..cells.len() {
                let a = overlap_area(&cells[i].parts, &cells[j].parts);
                assert!(a <= 1e-6, "{:?} {:?} overlap {a}", cells[i].cell, cells[j].cell);
            }
        }
    }

    /// Two rooms 0.2 m apart (a wall), a 0.9 m door whose reach box
    /// (0.4 m) reaches 0.1 m into each.
    fn rooms_and_door() -> Vec<Footprint> {
        let mut door = cell(CellRef::Door(7), rect(3.9, 1.55, 4.3, 2.45), 2.0);
        door.nominal = vec![rect(3.95, 1.55, 4.25, 2.45)];
        door.min_area = 0.9 * 0.05;
        vec![cell(CellRef::Space(1), rect(0.0, 0.0, 4.0, 4.0), 3.0), cell(CellRef::Space(2), rect(4.2, 0.0, 8.0, 4.0), 3.0), door]
    }

    #[test]
    fn a_door_is_clipped_to_the_wall_gap_between_its_rooms() {
        let mut cells = rooms_and_door();
        let cuts = partition(&mut cells, &params());
        assert_eq!(cuts.len(), 2, "{cuts:?}");
        for (c, _, area) in &cuts {
            assert_eq!(*c, CellRef::Door(7));
            assert!((area - 0.09).abs() < 1e-6, "0.1 × 0.9 m, got {area}");
        }
        no_overlap(&cells);
        same_rect(&cells[2].parts, [4.0, 1.55, 4.2, 2.45]);
        assert_eq!(cells[0].parts, vec![rect(0.0, 0.0, 4.0, 4.0)], "the rooms are whole");
    }

    #[test]
    fn rooms_that_meet_at_a_door_are_cut_back_by_its_nominal_box() {
        let mut cells = rooms_and_door();
        // room 2 reaches to x = 4.0: no wall gap is left at the door
        cells[1].parts = vec![rect(4.0, 0.0, 8.0, 4.0)];
        let cuts = partition(&mut cells, &params());
        let pairs: Vec<(CellRef, CellRef)> = cuts.iter().map(|c| (c.0, c.1)).collect();
        assert_eq!(pairs, vec![(CellRef::Space(1), CellRef::Door(7)), (CellRef::Space(2), CellRef::Door(7))], "{cuts:?}");
        no_overlap(&cells);
        assert_eq!(cells[2].parts, vec![rect(3.95, 1.55, 4.25, 2.45)]);
        let room2: f64 = cells[1].parts.iter().map(|p| super::super::solid::signed_area2(&p.exterior) / 2.0).sum();
        assert!((room2 - (16.0 - 0.9 * 0.25)).abs() < 1e-6, "{room2}");
        // room 1 (x ≤ 4) overlaps the nominal box 3.95..4.0 by 0.045 m²: cut too
        let room1: f64 = cells[0].parts.iter().map(|p| super::super::solid::signed_area2(&p.exterior) / 2.0).sum();
        assert!((room1 - (16.0 - 0.9 * 0.05)).abs() < 1e-6, "{room1}");
    }

    #[test]
    fn overlapping_rooms_are_cut_by_the_lower_id() {
        let mut cells = vec![cell(CellRef::Space(2), rect(3.0, 0.0, 6.0, 4.0), 3.0), cell(CellRef::Space(1), rect(0.0, 0.0, 4.0, 4.0), 3.0)];
        let cuts = partition(&mut cells, &params());
        assert_eq!(cuts.len(), 1);
        assert_eq!((cuts[0].0, cuts[0].1), (CellRef::Space(2), CellRef::Space(1)));
        assert!((cuts[0].2 - 4.0).abs() < 1e-6);
        no_overlap(&cells);
        same_rect(&cells[0].parts, [4.0, 0.0, 6.0, 4.0]);
        assert_eq!(shared_boundaries(&cells, &params()).len(), 1);
    }

    #[test]
    fn door_meets_each_room_on_one_face_of_its_width() {
        let mut cells = rooms_and_door();
        partition(&mut cells, &params());
        let b = shared_boundaries(&cells, &params());
        assert_eq!(b.len(), 2, "{b:#?}");
        for s in &b {
            assert_eq!(s.a, CellRef::Door(7));
            let len: f64 = s.line.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum();
            // the door's face on the room's wall
            assert!((len - 0.9).abs() < 1e-6, "{:?}: {len}", s.b);
            assert_eq!((s.z0, s.z1), (0.0, 2.0));
        }
        assert_eq!(b.iter().map(|s| s.b).collect::<Vec<_>>(), vec![CellRef::Space(1), CellRef::Space(2)]);
    }

    #[test]
    fn a_stair_cuts_the_floors_it_passes_through() {
        let mut stair = cell(CellRef::Space(9), rect(2.0, 0.0, 3.0, 4.0), 6.0);
        stair.rank = 0;
        let mut cells = vec![cell(CellRef::Space(1), rect(0.0, 0.0, 4.0, 4.0), 3.0), stair];
        cells[0].z0 = 0.0;
        let cuts = partition(&mut cells, &params());
        assert_eq!((cuts[0].0, cuts[0].1), (CellRef::Space(1), CellRef::Space(9)));
        same_rect(&cells[1].parts, [2.0, 0.0, 3.0, 4.0]);
        no_overlap(&cells);
    }

    #[test]
    fn cells_on_other_storeys_are_neither_cut_nor_bounded() {
        let mut cells = rooms_and_door();
        cells[2].z0 = 3.0;
        cells[2].z1 = 5.0;
        assert!(partition(&mut cells, &params()).is_empty());
        assert!(shared_boundaries(&cells, &params()).is_empty());
    }

    #[test]
    fn touching_cells_share_a_boundary_without_a_cut() {
        let cells = vec![
            cell(CellRef::Space(1), rect(0.0, 0.0, 4.0, 2.0), 3.0),
            cell(CellRef::Space(2), rect(4.0, 0.5, 6.0, 1.5), 3.0),
        ];
        let mut c2 = cells.clone();
        assert!(partition(&mut c2, &params()).is_empty());
        let b = shared_boundaries(&cells, &params());
        assert_eq!(b.len(), 1);
        assert_eq!(b[0].line, vec![[4.0, 0.5], [4.0, 1.5]]);
    }

    #[test]
    fn a_hole_pinched_against_the_exterior_is_filled_unless_a_cell_is_in_it() {
        // a 4 m room with a crumb of a hole touching its south wall at (2, 0) (clockwise), and a
        // column well inside
        let crumb = vec![[2.0, 0.0], [1.98, 0.03], [2.03, 0.02]];
        let column = vec![[1.0, 1.0], [1.0, 1.3], [1.3, 1.3], [1.3, 1.0]];
        let room = Polygon2 { exterior: rect(0.0, 0.0, 4.0, 4.0).exterior, holes: vec![crumb.clone(), column.clone()] };
        let mut cells = vec![cell(CellRef::Space(1), room.clone(), 3.0)];
        let filled = fill_pinched_holes(&mut cells, &params());
        assert_eq!(cells[0].parts[0].holes, vec![column.clone()], "the crumb is filled, the column kept");
        assert_eq!(filled.len(), 1, "{filled:?}");
        assert_eq!(filled[0].0, CellRef::Space(1));
        let crumb_area = to_geo(&Polygon2 { exterior: crumb.clone(), holes: vec![] }).unsigned_area();
        assert!((filled[0].1 - crumb_area).abs() < 1e-12, "{filled:?} vs {crumb_area}");
        // a hole 0.5 mm from the wall is pinched too
        let near: Vec<[f64; 2]> = crumb.iter().map(|p| [p[0], p[1] + 0.0005]).collect();
        let mut cells = vec![cell(CellRef::Space(1), Polygon2 { holes: vec![near], ..room.clone() }, 3.0)];
        fill_pinched_holes(&mut cells, &params());
        assert_eq!(cells[0].parts[0].holes.len(), 0);
        // a cell standing in the hole keeps it open; one on another storey does not
        let inside = Polygon2 { exterior: vec![[2.0, 0.0], [2.03, 0.02], [1.98, 0.03]], holes: vec![] };
        let mut cells = vec![cell(CellRef::Space(1), room.clone(), 3.0), cell(CellRef::Space(2), inside.clone(), 3.0)];
        assert!(fill_pinched_holes(&mut cells, &params()).is_empty(), "opened, not filled");
        // ... it is opened to the outside through a 2 mm mouth at the pinch: the room only shrinks
        let p = &cells[0].parts[0];
        assert_eq!(p.holes, vec![column.clone()]);
        let (a, b) = (to_geo(p), to_geo(&room));
        assert!(a.difference(&b).unsigned_area() < 1e-12);
        let lost = b.unsigned_area() - a.unsigned_area();
        assert!(lost > 0.0 && lost < 1e-5, "the mouth costs {lost} m²");
        no_overlap(&cells);
        let (r, n) = (&p.exterior, p.exterior.len());
        let short = (0..n).map(|i| (r[i][0] - r[(i + 1) % n][0]).hypot(r[i][1] - r[(i + 1) % n][1])).fold(f64::INFINITY, f64::min);
        assert!(short >= 0.001, "an edge of {short} m");
        let mut upper = cell(CellRef::Space(2), inside, 6.0);
        upper.z0 = 3.0;
        let mut cells = vec![cell(CellRef::Space(1), room, 3.0), upper];
        fill_pinched_holes(&mut cells, &params());
        assert_eq!(cells[0].parts[0].holes, vec![column]);
    }
}
