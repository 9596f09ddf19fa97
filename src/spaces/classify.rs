//! What a space is (§4.3.3, §5.2.6): its kind from its surface, shape and
//! doors, and its clear height from the voxels above its floor.
//!
//! # Algorithm
//! - [`surface_kind`]: a cluster most of whose voxels are stair (slope)
//!   voxels is a stair (slope).
//! - [`kind_of`]: a floor space at least
//!   [`CorridorParams::min_elongation`](super::CorridorParams::min_elongation) times as long as wide (its
//!   minimum rotated rectangle) with at least
//!   [`CorridorParams::min_doors`](super::CorridorParams::min_doors) doors is a corridor; one larger than
//!   [`SpaceParams::hall_min_area`] a hall; any other a room.
//! - [`doors_of`]: the doors a space's kind counts are those within
//!   [`DoorSpaceParams::reach`](super::DoorSpaceParams::reach) of its polygon and
//!   [`DoorSpaceParams::height_tolerance`](super::DoorSpaceParams::height_tolerance) of its floor.
//! - [`clear_height`]: the median over a sample of the floor's columns
//!   (every [`CeilingParams::sample_every`](super::CeilingParams::sample_every)-th floor voxel in `(i, j, k)`
//!   order) of the first occupied voxel between [`CeilingParams::min`](super::CeilingParams::min) and
//!   [`CeilingParams::max`](super::CeilingParams::max) above the floor (the ceiling, unless a
//!   lamp or a shelf is in the way, which the median ignores).

use std::collections::HashSet;

use geo::{Area, MinimumRotatedRect, MultiPolygon};

use super::SpaceParams;
use crate::geom::{dist2d, median};
use crate::grid::VoxelKey;
use crate::model::SpaceKind;

/// Stair or slope when more than half of a cluster's `n` voxels are stair
/// (`stair`) or slope (`slope`) voxels; `None` for a floor space.
pub fn surface_kind(stair: usize, slope: usize, n: usize) -> Option<SpaceKind> {
    if stair * 2 > n {
        Some(SpaceKind::Stair)
    } else if slope * 2 > n {
        Some(SpaceKind::Slope)
    } else {
        None
    }
}

/// Kind of a floor space from its shape and its number of doors (see the module docs).
///
/// # Examples
/// ```
/// use geo::{MultiPolygon, polygon};
/// use indoorload::model::SpaceKind;
/// use indoorload::spaces::{SpaceParams, classify::kind_of};
/// let corridor = MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: 10.0, y: 0.0), (x: 10.0, y: 2.0), (x: 0.0, y: 2.0)]]);
/// assert_eq!(kind_of(&corridor, 3, &SpaceParams::default()), SpaceKind::Corridor);
/// assert_eq!(kind_of(&corridor, 1, &SpaceParams::default()), SpaceKind::Room);
/// ```
pub fn kind_of(polygon: &MultiPolygon<f64>, n_doors: usize, p: &SpaceParams) -> SpaceKind {
    let area = polygon.unsigned_area();
    let elong = polygon
        .minimum_rotated_rect()
        .map(|r| {
            let c: Vec<_> = r.exterior().0.clone();
            let a = dist2d([c[1].x, c[1].y], [c[0].x, c[0].y]);
            let b = dist2d([c[2].x, c[2].y], [c[1].x, c[1].y]);
            a.max(b) / a.min(b).max(1e-9)
        })
        .unwrap_or(1.0);
    if elong >= p.corridor.min_elongation && n_doors >= p.corridor.min_doors {
        SpaceKind::Corridor
    } else if area > p.hall_min_area {
        SpaceKind::Hall
    } else {
        SpaceKind::Room
    }
}

/// How many of `doors` (xy and height in the polygon's frame) belong to the
/// space with floor polygon `polygon` at floor height `floor_z`.
pub fn doors_of(polygon: &MultiPolygon<f64>, floor_z: f64, doors: &[[f64; 3]], p: &SpaceParams) -> usize {
    doors
        .iter()
        .filter(|d| {
            (d[2] - floor_z).abs() < p.door.height_tolerance
                && geo::Distance::distance(&geo::Euclidean, &geo::Point::new(d[0], d[1]), polygon) < p.door.reach
        })
        .count()
}

/// Median free height over a space's floor voxels `cells`, in metres; 0
/// when no sampled column has a ceiling in range.
///
/// # Parameters
/// - `occ`: the occupied voxels.
/// - `cells`: the space's floor voxels, in any order: the sample is every
///   [`CeilingParams::sample_every`](super::CeilingParams::sample_every)-th of them in `(i, j, k)` order
///   (the first, then every n-th), so the result does not depend on the
///   order they were read in.
/// - `size`: the voxel edge, m.
/// - `p`: [`CeilingParams::min`](super::CeilingParams::min), [`CeilingParams::max`](super::CeilingParams::max),
///   [`CeilingParams::sample_every`](super::CeilingParams::sample_every).
pub fn clear_height(occ: &HashSet<VoxelKey>, cells: &[VoxelKey], size: f64, p: &SpaceParams) -> f64 {
    let start = (p.ceiling.min / size).ceil() as i32;
    let stop = (p.ceiling.max / size).ceil() as i32;
    let mut sorted: Vec<&VoxelKey> = cells.iter().collect();
    sorted.sort_unstable();
    let mut h: Vec<f64> = sorted
        .into_iter()
        .step_by(p.ceiling.sample_every)
        .filter_map(|c| (start..stop).find(|d| occ.contains(&(c.0, c.1, c.2 + d))).map(|d| d as f64 * size))
        .collect();
    median(&mut h).unwrap_or(0.0)
}

#[cfg(test)]
mod test {
    use super::*;
    use geo::polygon;

    fn rect(w: f64, h: f64) -> MultiPolygon<f64> {
        MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: w, y: 0.0), (x: w, y: h), (x: 0.0, y: h)]])
    }

    #[test]
    fn kinds_by_shape_and_doors() {
        let p = SpaceParams::default();
        assert_eq!(kind_of(&rect(12.0, 2.0), 2, &p), SpaceKind::Corridor);
        assert_eq!(kind_of(&rect(12.0, 2.0), 1, &p), SpaceKind::Room);
        assert_eq!(kind_of(&rect(5.0, 2.0), 4, &p), SpaceKind::Room);
        assert_eq!(kind_of(&rect(10.0, 9.0), 4, &p), SpaceKind::Hall);
        assert_eq!(kind_of(&rect(8.0, 10.0), 1, &p), SpaceKind::Room, "80 m² is not more than hall_min_area");
        assert_eq!(kind_of(&rect(10.0, 9.0), 4, &SpaceParams { hall_min_area: 100.0, ..p.clone() }), SpaceKind::Room);
        assert_eq!(kind_of(&MultiPolygon(vec![]), 0, &p), SpaceKind::Room);
    }

    #[test]
    fn surface_majority() {
        assert_eq!(surface_kind(6, 0, 10), Some(SpaceKind::Stair));
        assert_eq!(surface_kind(5, 0, 10), None);
        assert_eq!(surface_kind(0, 7, 10), Some(SpaceKind::Slope));
        assert_eq!(surface_kind(0, 0, 0), None);
    }

    #[test]
    fn doors_near_the_polygon_and_the_floor() {
        let p = SpaceParams::default();
        let poly = rect(4.0, 3.0);
        let doors = [[4.3, 1.0, 0.1], [4.7, 1.0, 0.0], [2.0, 3.2, 2.9], [2.0, 1.0, -0.5]];
        // The first is 0.3 m out, the second 0.7 m, the third a storey up, the fourth inside.
        assert_eq!(doors_of(&poly, 0.0, &doors, &p), 2);
    }

    #[test]
    fn clear_height_is_the_median_ceiling() {
        let size = 0.1;
        let p = SpaceParams { ceiling: crate::spaces::CeilingParams { sample_every: 1, ..Default::default() }, ..SpaceParams::default() };
        let cells: Vec<VoxelKey> = (0..5).map(|i| (i, 0, 0)).collect();
        let mut occ: HashSet<VoxelKey> = cells.iter().copied().collect();
        // Ceiling 26 voxels up everywhere; a lamp 16 up over one column, a shelf 5 up (below ceiling.min) over another.
        for i in 0..5 {
            occ.insert((i, 0, 26));
        }
        occ.insert((1, 0, 16));
        occ.insert((2, 0, 5));
        assert!((clear_height(&occ, &cells, size, &p) - 2.6).abs() < 1e-9);
        // Nothing above: 0.
        assert_eq!(clear_height(&cells.iter().copied().collect(), &cells, size, &p), 0.0);
        // A ceiling above ceiling.max is not found.
        let high: HashSet<VoxelKey> = cells.iter().map(|c| (c.0, 0, 90)).collect();
        assert_eq!(clear_height(&high, &cells, size, &p), 0.0);
    }

    #[test]
    fn clear_height_samples_in_voxel_order_whatever_the_input_order() {
        // 21 floor voxels in a row: the ceiling is 2.0 m up over i < 10, 3.0 m over i >= 10.
        let size = 0.1;
        let p = SpaceParams::default();
        assert_eq!(p.ceiling.sample_every, 7);
        let cells: Vec<VoxelKey> = (0..21).map(|i| (i, 0, 0)).collect();
        let occ: HashSet<VoxelKey> = cells.iter().map(|c| (c.0, 0, if c.0 < 10 { 20 } else { 30 })).collect();
        // The sample is i = 0, 7, 14: heights 2.0, 2.0, 3.0, median 2.0.
        assert!((clear_height(&occ, &cells, size, &p) - 2.0).abs() < 1e-9);
        // Read in another order (reversed, it would sample i = 20, 13, 6 and give 3.0): the same.
        let mut shuffled = cells.clone();
        shuffled.reverse();
        assert!((clear_height(&occ, &shuffled, size, &p) - 2.0).abs() < 1e-9);
        shuffled.swap(3, 17);
        shuffled.rotate_left(5);
        assert!((clear_height(&occ, &shuffled, size, &p) - 2.0).abs() < 1e-9);
    }
}
