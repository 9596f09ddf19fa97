//! Step 4, the wall line: the direction of the wall through a passage from
//! the wall-sheet voxels near it (thesis §4.3.4), robust to an open door
//! leaf, a partition or a reveal beside the door.

use std::collections::HashSet;

use crate::geom::{hdist, principal_axis};
use crate::grid::{Grid, VoxelKey};

/// Voxel layers below the scanner's layer where a column's wall sheet is
/// counted: the wall beside the opening just under the scanner's height
/// (the layers over it hold the lintel and the wall above the door).
const SHEET_BELOW: i32 = 5;

/// Height above the scanner up to which wall sheet is counted, m: over the
/// highest lintel of a storey (cf. `above.max`), under most ceilings.
const SHEET_ABOVE: f64 = 2.0;

/// Half the width of a sheet line's strip, in voxels: the strip is one
/// voxel wide, the width of a medial sheet.
const LINE_BAND: f64 = 0.5;

/// Rounding margin of the strip comparisons, m: columns exactly a strip
/// apart on the grid stay inside it.
const EPS: f64 = 1e-9;

/// Largest |cos| between a line and the walk for the line to run across
/// the walk: 45°, half way between along and across.
const ACROSS_COS: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// Distance from the first line, in strip half-widths (`LINE_BAND` voxels),
/// beyond which a column is off it: outside a strip two voxels wide, so a
/// sheet two voxels thick stays on its line.
const SHEET_THICKNESS: f64 = 2.0;

/// Directions tried by [`best_sheet_line`]: every whole degree of half a
/// turn (a line and its reverse are one).
const LINE_DIRECTIONS: i32 = 180;

/// Shortest span of a line's columns along it, in strip widths (two
/// voxels): a line, not a blob.
const MIN_LINE_SPAN: f64 = 2.0;

/// Fewest sheet voxels a line holds: fewer are a scrap of sheet (a frame's
/// edge, noise), not a wall.
const MIN_LINE_VOXELS: f64 = 6.0;

/// Wall direction (unit, along the wall) through `at` from the wall-sheet
/// voxels within `r` (xy), and a point on it, for a wall across the walk
/// `dir`. An open door leaf, a partition meeting the wall or a reveal also
/// has sheet voxels near a door: a principal axis of them all turned a
/// door's normal by 6–13° beside a leaf open at 45° (`two_storey`'s g2). So
/// the wall is the line best supported by the sheet ([`best_sheet_line`]);
/// when that line runs along the walk (a leaf swung open, a wall meeting
/// this one, or a corridor's side wall), the best line of the sheet voxels
/// off it, if that one is across the walk (a corridor's other side wall is
/// not, so a corridor still has no wall across it). The line is refitted
/// as the principal axis of its own voxels.
pub(super) fn wall_direction(grid: &Grid, wall: &HashSet<VoxelKey>, at: [f64; 2], z: f64, r: f64, dir: [f64; 2]) -> Option<([f64; 2], [f64; 2])> {
    let c = grid.key([at[0], at[1], z]);
    let n = grid.voxels(r);
    // Sheet columns within r: xy centre and how many sheet voxels they hold.
    let mut cols: Vec<([f64; 2], f64)> = Vec::new();
    for di in -n..=n {
        for dj in -n..=n {
            let count = (-SHEET_BELOW..=grid.voxels(SHEET_ABOVE)).filter(|dk| wall.contains(&(c.0 + di, c.1 + dj, c.2 + dk))).count();
            let w = grid.center((c.0 + di, c.1 + dj, c.2));
            if count > 0 && hdist(w, [at[0], at[1], 0.0]) <= r {
                cols.push(([w[0], w[1]], count as f64));
            }
        }
    }
    let band = grid.size * LINE_BAND + EPS;
    let is_across = |u: [f64; 2]| (u[0] * dir[0] + u[1] * dir[1]).abs() < ACROSS_COS;
    let first = best_sheet_line(&cols, at, band)?;
    let line = if is_across(first.0) {
        first
    } else {
        // Off the first line: outside a strip two voxels wide (a sheet two voxels thick).
        let rest: Vec<([f64; 2], f64)> = cols.iter().copied().filter(|q| (offset(first.0, at, q.0) - first.1).abs() > SHEET_THICKNESS * band).collect();
        best_sheet_line(&rest, at, band).filter(|l| is_across(l.0)).unwrap_or(first)
    };
    let inliers: Vec<([f64; 2], f64)> = cols.iter().copied().filter(|q| (offset(line.0, at, q.0) - line.1).abs() <= band).collect();
    Some(principal_axis(&inliers))
}

/// The line (unit direction, a point on it) best supported by the columns
/// `cols` (xy, voxel count) near `at`: [`best_sheet_line`], refitted as the
/// principal axis of its own columns. For voxels that are not a medial
/// sheet but one face seen from one side (a ceiling step's face).
pub(super) fn line_of_columns(cols: &[([f64; 2], f64)], at: [f64; 2], band_voxels: f64, size: f64) -> Option<([f64; 2], [f64; 2])> {
    let band = size * band_voxels + EPS;
    let line = best_sheet_line(cols, at, band)?;
    let inliers: Vec<([f64; 2], f64)> = cols.iter().copied().filter(|q| (offset(line.0, at, q.0) - line.1).abs() <= band).collect();
    Some(principal_axis(&inliers))
}

/// Signed distance of `p` from the line through `at` along `u` (unit).
fn offset(u: [f64; 2], at: [f64; 2], p: [f64; 2]) -> f64 {
    (p[0] - at[0]) * u[1] - (p[1] - at[1]) * u[0]
}

/// The line through the sheet columns `cols` (xy, voxel count) holding the
/// most sheet voxels within `band` of it: over directions `u` at every whole
/// degree, the strip `2 band` wide with the most voxels whose columns span
/// at least `4 band` (two voxels) along it. Its direction and its offset
/// from `at` ([`offset`]); `None` below [`MIN_LINE_VOXELS`].
fn best_sheet_line(cols: &[([f64; 2], f64)], at: [f64; 2], band: f64) -> Option<([f64; 2], f64)> {
    let mut best: Option<(f64, [f64; 2], f64)> = None;
    for deg in 0..LINE_DIRECTIONS {
        let t = (deg as f64).to_radians();
        let u = [t.cos(), t.sin()];
        // (offset across, position along, voxels) of each column, by offset.
        let mut off: Vec<(f64, f64, f64)> =
            cols.iter().map(|q| (offset(u, at, q.0), (q.0[0] - at[0]) * u[0] + (q.0[1] - at[1]) * u[1], q.1)).collect();
        off.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Sliding window of width 2·band over the sorted offsets; a line, not
        // a blob: its columns span at least two voxels along it.
        let (mut lo, mut sum) = (0, 0.0);
        for hi in 0..off.len() {
            sum += off[hi].2;
            while off[hi].0 - off[lo].0 > 2.0 * band {
                sum -= off[lo].2;
                lo += 1;
            }
            if best.is_none_or(|b| sum > b.0) {
                let along = off[lo..=hi].iter().map(|o| o.1);
                let span = along.clone().fold(f64::NEG_INFINITY, f64::max) - along.fold(f64::INFINITY, f64::min);
                if span >= 2.0 * band * MIN_LINE_SPAN - EPS {
                    best = Some((sum, u, (off[lo].0 + off[hi].0) / 2.0));
                }
            }
        }
    }
    best.filter(|b| b.0 >= MIN_LINE_VOXELS).map(|b| (b.1, b.2))
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn the_wall_line_beside_an_open_leaf_is_the_wall_not_their_mean() {
        // A wall sheet along y = 0 with a 0.9 m opening at x = 0, and the door
        // leaf's sheet: 0.9 m from the hinge at x = 0.45, open at 70° into
        // y > 0 (as two_storey's g2 seen from both sides). Walk along +y.
        let g = Grid::new([-5.0, -5.0, 0.0], 0.07);
        let mut wall = HashSet::new();
        let z0 = 1.3;
        let mut sheet = |x: f64, y: f64| {
            let k = g.key([x, y, z0]);
            for dk in -5..=20 {
                wall.insert((k.0, k.1, k.2 + dk));
            }
        };
        let mut x: f64 = -1.0;
        while x <= 1.0 {
            if x.abs() > 0.45 {
                sheet(x, 0.0);
            }
            x += 0.035;
        }
        let (c, sn) = (70f64.to_radians().cos(), 70f64.to_radians().sin());
        let mut t: f64 = 0.0;
        while t <= 0.9 {
            sheet(0.45 - t * c, t * sn);
            t += 0.035;
        }
        let (u, m) = wall_direction(&g, &wall, [0.0, 0.05], z0, 1.0, [0.0, 1.0]).unwrap();
        let turn = u[1].atan2(u[0]).to_degrees().rem_euclid(180.0);
        let turn = turn.min(180.0 - turn);
        assert!(turn < 1.0, "wall direction turned {turn:.1}° ({u:?})");
        assert!((m[1] - g.center(g.key([0.0, 0.0, z0]))[1]).abs() < 0.04, "{m:?}");
        // All the sheet voxels' principal axis (the method before) is turned by the leaf.
        let all: Vec<([f64; 2], f64)> = wall.iter().filter(|k| k.2 == g.key([0.0, 0.0, z0]).2).map(|k| {
            let w = g.center(*k);
            ([w[0], w[1]], 1.0)
        }).collect();
        let (v, _) = principal_axis(&all);
        let old = v[1].atan2(v[0]).to_degrees().rem_euclid(180.0);
        assert!(old.min(180.0 - old) > 3.0, "the leaf should turn the mean axis: {old:.1}°");

        // The wall's sheet on one side only and thin, the leaf's stronger: the
        // leaf (along the walk) is passed over for the wall across it.
        let mut wall = HashSet::new();
        let mut put = |x: f64, y: f64, dks: std::ops::RangeInclusive<i32>| {
            let k = g.key([x, y, z0]);
            for dk in dks {
                wall.insert((k.0, k.1, k.2 + dk));
            }
        };
        let mut x: f64 = 0.5;
        while x <= 1.0 {
            put(x, 0.0, 0..=3);
            x += 0.035;
        }
        let mut t: f64 = 0.0;
        while t <= 0.9 {
            put(0.45 - t * c, t * sn, -5..=20);
            t += 0.035;
        }
        let (u, _) = wall_direction(&g, &wall, [0.0, 0.05], z0, 1.0, [0.0, 1.0]).unwrap();
        assert!(u[0].abs() > 0.999, "the wall, not the leaf: {u:?}");
    }
}
