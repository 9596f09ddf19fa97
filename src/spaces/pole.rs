//! Pole of inaccessibility: the point of a polygon farthest from its boundary
//! (thesis §4.3.2, Figure 4.13: the space node, never the centroid, which can
//! fall outside an L-shaped room or inside a column).
//!
//! # Algorithm
//! Quadtree branch and bound on the signed distance to the boundary (the idea
//! of Garcia-Castellanos & Lombardo 2007, as popularised by Mapbox's
//! *polylabel*; written here from the description):
//! 1. Cover the bounding box of every part with square cells of side
//!    `min(width, height)`; the cell's potential is `d(centre) + half·√2`,
//!    where `d` is the signed distance (positive inside, holes are boundary).
//! 2. Start from the best of the largest part's centroid and an interior point
//!    (geo's `InteriorPoint`, always inside).
//! 3. Pop the cell with the largest potential; if it cannot beat the best by
//!    more than `tolerance`, it is dropped; otherwise its centre may become the
//!    best and it is split into four.
//!
//! The result is within `tolerance` metres of the optimum and always lies in
//! the interior of the polygon (distance > 0), since only points with a
//! positive signed distance ever replace the interior starting point.
//!
//! # Examples
//! ```
//! use indoorload::spaces::pole::pole_of_inaccessibility;
//! use geo::{polygon, MultiPolygon};
//! // an L whose centroid lies near the reflex corner
//! let l = polygon![(x: 0., y: 0.), (x: 6., y: 0.), (x: 6., y: 2.), (x: 2., y: 2.), (x: 2., y: 6.), (x: 0., y: 6.)];
//! let p = pole_of_inaccessibility(&MultiPolygon(vec![l]), 0.01);
//! assert!(p[0] < 2.0 || p[1] < 2.0);
//! ```

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use geo::{Area, BoundingRect, Centroid, Contains, Coord, InteriorPoint, MultiPolygon, Point, Polygon};

/// The pole and its clearance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pole {
    /// The point, world coordinates.
    pub point: [f64; 2],
    /// Its distance to the nearest boundary (wall or hole), metres.
    pub distance: f64,
}

/// Pole of inaccessibility of `polygon` to within `tolerance` metres.
///
/// # Returns
/// `[x, y]` strictly inside the polygon; `[NaN, NaN]` for an empty polygon.
/// Use [`pole`] to get the clearance and an `Option` instead.
pub fn pole_of_inaccessibility(polygon: &MultiPolygon<f64>, tolerance: f64) -> [f64; 2] {
    pole(polygon, tolerance).map_or([f64::NAN, f64::NAN], |p| p.point)
}

/// Search precision used when the given one is not a positive number, m: a
/// millimetre, far below a voxel.
const FALLBACK_TOLERANCE: f64 = 1e-3;

/// Pole of inaccessibility with its clearance; `None` when the polygon has no area.
pub fn pole(polygon: &MultiPolygon<f64>, tolerance: f64) -> Option<Pole> {
    let parts: Vec<&Polygon<f64>> = polygon.0.iter().filter(|p| p.unsigned_area() > 0.0).collect();
    if parts.is_empty() {
        return None;
    }
    let tol = if tolerance.is_finite() && tolerance > 0.0 { tolerance } else { FALLBACK_TOLERANCE };
    let sd = |p: Coord<f64>| signed_distance(polygon, p);

    // starting point: an interior point of the largest part (always inside),
    // replaced by that part's centroid if the centroid is farther from the walls
    let largest = parts
        .iter()
        .max_by(|a, b| a.unsigned_area().partial_cmp(&b.unsigned_area()).unwrap_or(Ordering::Equal))
        .expect("non-empty");
    let start = largest.interior_point()?.0;
    let mut best = Cell::new(start, 0.0, sd(start));
    if let Some(c) = largest.centroid() {
        let cc = Cell::new(c.0, 0.0, sd(c.0));
        if cc.d > best.d {
            best = cc;
        }
    }

    let mut heap = BinaryHeap::new();
    for part in &parts {
        let Some(r) = part.bounding_rect() else { continue };
        let (w, h) = (r.width(), r.height());
        let size = w.min(h);
        if size <= 0.0 {
            continue;
        }
        let half = size / 2.0;
        let mut x = r.min().x;
        while x < r.max().x {
            let mut y = r.min().y;
            while y < r.max().y {
                let c = Coord { x: x + half, y: y + half };
                heap.push(Cell::new(c, half, sd(c)));
                y += size;
            }
            x += size;
        }
    }

    // hard cap on work: a pathological polygon cannot hang the pipeline
    let mut budget = 200_000usize;
    while let Some(cell) = heap.pop() {
        if cell.d > best.d {
            best = cell;
        }
        if cell.potential - best.d <= tol || budget == 0 {
            continue;
        }
        budget -= 1;
        let h = cell.half / 2.0;
        for (dx, dy) in [(-h, -h), (h, -h), (-h, h), (h, h)] {
            let c = Coord { x: cell.c.x + dx, y: cell.c.y + dy };
            heap.push(Cell::new(c, h, sd(c)));
        }
    }
    // `best.d > 0` unless the interior point itself sits on a boundary (a
    // degenerate sliver); it is still the interior point geo returned
    Some(Pole { point: [best.c.x, best.c.y], distance: best.d.max(0.0) })
}

/// Signed distance from `p` to the boundary of `mp`: positive inside.
pub(crate) fn signed_distance(mp: &MultiPolygon<f64>, p: Coord<f64>) -> f64 {
    let mut d2 = f64::INFINITY;
    for poly in &mp.0 {
        for ring in std::iter::once(poly.exterior()).chain(poly.interiors()) {
            for seg in ring.lines() {
                d2 = d2.min(segment_dist2(p, seg.start, seg.end));
            }
        }
    }
    let d = d2.sqrt();
    if mp.contains(&Point(p)) { d } else { -d }
}

/// Squared distance from `p` to segment `ab`.
pub(crate) fn segment_dist2(p: Coord<f64>, a: Coord<f64>, b: Coord<f64>) -> f64 {
    crate::geom::sq_dist_point_segment([p.x, p.y], [a.x, a.y], [b.x, b.y])
}

/// A square search cell.
#[derive(Debug, Clone, Copy)]
struct Cell {
    c: Coord<f64>,
    half: f64,
    d: f64,
    potential: f64,
}

impl Cell {
    fn new(c: Coord<f64>, half: f64, d: f64) -> Self {
        Self { c, half, d, potential: d + half * std::f64::consts::SQRT_2 }
    }
}

impl PartialEq for Cell {
    fn eq(&self, o: &Self) -> bool {
        self.potential == o.potential
    }
}
impl Eq for Cell {}
impl PartialOrd for Cell {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cell {
    fn cmp(&self, o: &Self) -> Ordering {
        self.potential.partial_cmp(&o.potential).unwrap_or(Ordering::Equal)
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use geo::{LineString, polygon};

    #[test]
    fn rectangle_pole_is_its_centre() {
        let r = polygon![(x: 0., y: 0.), (x: 4., y: 0.), (x: 4., y: 2.), (x: 0., y: 2.)];
        let p = pole(&MultiPolygon(vec![r]), 0.001).unwrap();
        assert!((p.point[1] - 1.0).abs() < 0.01, "{p:?}");
        assert!((p.distance - 1.0).abs() < 0.002, "{p:?}");
        assert!((1.0..=3.0).contains(&p.point[0]), "{p:?}");
    }

    #[test]
    fn rectangle_with_square_hole_pole_is_outside_the_hole() {
        // 6 x 4 room with a 2 x 2 column in the middle: the centroid is in the column
        let ext = LineString::from(vec![(0., 0.), (6., 0.), (6., 4.), (0., 4.), (0., 0.)]);
        let hole = LineString::from(vec![(2., 1.), (2., 3.), (4., 3.), (4., 1.), (2., 1.)]);
        let mp = MultiPolygon(vec![Polygon::new(ext, vec![hole])]);
        let p = pole(&mp, 0.001).unwrap();
        let pt = Point::new(p.point[0], p.point[1]);
        assert!(mp.contains(&pt), "{p:?} must be inside the room and outside the column");
        assert!(!(2.0..=4.0).contains(&p.point[0]) || !(1.0..=3.0).contains(&p.point[1]), "{p:?}");
        // the best clearance is 1 m (the 2 m wide bands left and right of the column)
        assert!((p.distance - 1.0).abs() < 0.01, "{p:?}");
    }

    #[test]
    fn l_shape_pole_is_inside_and_not_the_centroid() {
        let l = polygon![(x: 0., y: 0.), (x: 6., y: 0.), (x: 6., y: 2.), (x: 2., y: 2.), (x: 2., y: 6.), (x: 0., y: 6.)];
        let mp = MultiPolygon(vec![l]);
        let p = pole(&mp, 0.001).unwrap();
        assert!(mp.contains(&Point::new(p.point[0], p.point[1])));
        // the largest inscribed circle sits in the corner square, pushed towards
        // the reflex corner: c = sqrt(2)(2 - c), c = 1.1716
        let c = 2.0 * 2f64.sqrt() / (1.0 + 2f64.sqrt());
        assert!((p.distance - c).abs() < 0.01 && (p.point[0] - c).abs() < 0.05, "{p:?}");
    }

    #[test]
    fn empty_polygon_gives_none() {
        assert!(pole(&MultiPolygon::<f64>(vec![]), 0.01).is_none());
        assert!(pole_of_inaccessibility(&MultiPolygon::<f64>(vec![]), 0.01)[0].is_nan());
    }
}
