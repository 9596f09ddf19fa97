//! Step 4, refined: re-measure a door on the thinned points (thesis §5.2.3).
//! The voxel measure ([`super::measure()`]) quantises floor, lintel and jambs
//! to a voxel each; the points give them to the noise level.

use super::model::DoorFound;
use super::params::DoorParams;
use crate::geom::{PointIndex, median};

/// How far beyond each jamb, along the wall, points are gathered, m: the
/// reveal and the wall's face beside it.
const ALONG_MARGIN: f64 = 0.4;

/// How far from the wall's middle plane, across it, points are gathered,
/// m: half the thickest wall and the floor just in front and behind.
const ACROSS_REACH: f64 = 0.4;

/// Floor points are taken this far inside the jambs, m: clear of the
/// reveals' lowest points.
const FLOOR_JAMB_MARGIN: f64 = 0.1;

/// Floor points are taken within this of the wall's middle plane, m: the
/// floor through the opening and just in front and behind.
const FLOOR_ACROSS: f64 = 0.3;

/// Floor points are taken within this height of the voxel floor, m: under
/// two voxels of 7 cm, so a threshold or a step beside the door is not the
/// floor.
const FLOOR_DZ: f64 = 0.12;

/// Fewest floor points whose median replaces the voxel floor.
const MIN_FLOOR_POINTS: usize = 5;

/// Fewest points on one side of one height band for a jamb face.
const MIN_FACE_POINTS: usize = 3;

/// Depth of a jamb's face, m: the points within this of the nearest one
/// along the wall (a few times the points' noise).
const FACE_DEPTH: f64 = 0.05;

/// Jamb points lie within this of the wall's middle plane, m: the reveal;
/// an open leaf beside it starts farther out.
const REVEAL_ACROSS: f64 = 0.05;

/// Height of the bands the jambs are measured in, m: enough points in
/// each, seven bands over the default `measure.low..measure.high`.
const JAMB_BAND: f64 = 0.2;

/// Fewest height bands with both jambs for the points' width.
const MIN_JAMB_BANDS: usize = 3;

/// Largest change the points may make to the voxel width or height, m:
/// more is another object (a leaf, a lamp), not the same jamb or lintel
/// measured more finely.
const MAX_CHANGE: f64 = 0.25;

/// The lintel is sought within the opening's width divided by this of its
/// centre along the wall: its middle half, clear of the reveals.
const LINTEL_SPAN_DIVISOR: f64 = 4.0;

/// Lintel points lie within this of the wall's middle plane, m: the
/// soffit of a wall up to about a quarter metre thick.
const LINTEL_ACROSS: f64 = 0.12;

/// Lintel points lie over this height above the floor, m: over handles
/// and furniture in the opening, under any lintel.
const LINTEL_FROM: f64 = 1.5;

/// Fewest lintel points for the points' height.
const MIN_LINTEL_POINTS: usize = 5;

/// The lintel is the point at the count divided by this in height order
/// (the 10th percentile): the soffit's lowest points, over a few stray
/// points under it.
const LINTEL_PERCENTILE_DIVISOR: usize = 10;

/// Re-measure a door on the points (step 4, refined): the voxel grid
/// quantises floor, lintel and jambs to a voxel each; the (thinned) points
/// give them to the noise level. In the door's frame (along the wall `u`,
/// across `n`): the floor is the median height of floor points in the
/// opening, the lintel the 10th percentile of points over the opening's
/// middle above [`LINTEL_FROM`], each jamb the nearest point along the wall at
/// `measure.low..measure.high` (median over [`JAMB_BAND`] height bands). Falls back
/// to the voxel measure where points are missing.
pub fn refine(d: &DoorFound, pts: &PointIndex, p: &DoorParams) -> DoorFound {
    let (c, n) = ([d.center[0], d.center[1]], d.normal);
    let u = [n[1], -n[0]];
    let reach = d.width / 2.0 + ALONG_MARGIN;
    let local: Vec<(f64, f64, f64)> = pts
        .around(c, reach)
        .map(|q| {
            let (dx, dy) = (q[0] - c[0], q[1] - c[1]);
            (dx * u[0] + dy * u[1], dx * n[0] + dy * n[1], q[2])
        })
        .filter(|(a, x, _)| a.abs() <= reach && x.abs() <= ACROSS_REACH)
        .collect();
    let mut out = d.clone();
    // Floor in the opening.
    let mut fz: Vec<f64> =
        local.iter().filter(|(a, x, z)| a.abs() < d.width / 2.0 - FLOOR_JAMB_MARGIN && x.abs() < FLOOR_ACROSS && (z - d.center[2]).abs() < FLOOR_DZ).map(|t| t.2).collect();
    if fz.len() >= MIN_FLOOR_POINTS {
        out.center[2] = median(&mut fz).unwrap_or(f64::NAN);
    }
    let floor = out.center[2];
    // Jambs: per height band and side, the points along the wall nearest the
    // opening, within `REVEAL_ACROSS` of the wall's middle plane (the reveal; an open
    // leaf beside it starts further out); the face is the median of the
    // points within `FACE_DEPTH` of the nearest one (the nearest alone is biased
    // inwards by the noise).
    let face = |mut v: Vec<f64>| -> Option<f64> {
        if v.len() < MIN_FACE_POINTS {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let mut near: Vec<f64> = v.iter().copied().take_while(|a| *a <= v[0] + FACE_DEPTH).collect();
        Some(median(&mut near).unwrap_or(f64::NAN))
    };
    let mut lefts = Vec::new();
    let mut rights = Vec::new();
    let mut h = p.measure.low;
    while h < p.measure.high {
        let band: Vec<(f64, f64, f64)> =
            local.iter().copied().filter(|(_, x, z)| x.abs() < REVEAL_ACROSS && *z >= floor + h && *z < floor + h + JAMB_BAND).collect();
        let l = face(band.iter().filter(|t| t.0 > 0.0).map(|t| t.0).collect());
        let r = face(band.iter().filter(|t| t.0 < 0.0).map(|t| -t.0).collect());
        if let (Some(l), Some(r)) = (l, r) {
            lefts.push(l);
            rights.push(r);
        }
        h += JAMB_BAND;
    }
    if lefts.len() >= MIN_JAMB_BANDS {
        let (l, r) = (median(&mut lefts).unwrap_or(f64::NAN), median(&mut rights).unwrap_or(f64::NAN));
        let w = l + r;
        if (w - d.width).abs() < MAX_CHANGE {
            out.width = w;
            let shift = (l - r) / 2.0;
            out.center[0] += u[0] * shift;
            out.center[1] += u[1] * shift;
        }
    }
    // Lintel (or ceiling) over the middle of the opening.
    let half = out.width / LINTEL_SPAN_DIVISOR;
    let mut tops: Vec<f64> = local.iter().filter(|(a, x, z)| a.abs() < half && x.abs() < LINTEL_ACROSS && *z > floor + LINTEL_FROM).map(|t| t.2).collect();
    if tops.len() >= MIN_LINTEL_POINTS {
        tops.sort_by(f64::total_cmp);
        let top = tops[tops.len() / LINTEL_PERCENTILE_DIVISOR];
        if (top - floor - d.height).abs() < MAX_CHANGE {
            out.height = top - floor;
        }
    }
    out
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::doors::Method;

    #[test]
    fn refine_measures_the_opening_on_noisy_points() {
        // Points on the reveals of a 0.9 m opening (jambs at y = 2.5 and 3.4) in a 0.2 m wall at x 2.0..2.2,
        // its soffit at 2.05 m, and the floor at 0; ±1.5 cm of deterministic noise.
        let mut pts = Vec::new();
        let mut k = 0u32;
        let mut noise = || {
            k = k.wrapping_mul(1_103_515_245).wrapping_add(12_345);
            ((k >> 8) as f64 / (1u32 << 24) as f64 - 0.5) * 0.05
        };
        let mut x = 2.0;
        while x <= 2.2 {
            let mut z = 0.0;
            while z < 2.05 {
                pts.push([x + noise(), 2.5 + noise() * 0.6, z]);
                pts.push([x + noise(), 3.4 + noise() * 0.6, z]);
                z += 0.03;
            }
            let mut y = 2.5;
            while y < 3.4 {
                pts.push([x, y, 2.05 + noise() * 0.6]);
                pts.push([x + noise(), y, noise() * 0.6]);
                y += 0.03;
            }
            x += 0.03;
        }
        let index = PointIndex::new(&pts, 0.25);
        let rough = DoorFound { center: [2.1, 3.0, 0.035], normal: [1.0, 0.0], width: 0.83, height: 2.0, method: Method::Both, crossings: 1, open_fallback: false };
        let d = refine(&rough, &index, &DoorParams::default());
        assert!((d.width - 0.9).abs() < 0.02, "{d:?}");
        assert!((d.height - 2.05).abs() < 0.02, "{d:?}");
        assert!((d.center[1] - 2.95).abs() < 0.02 && d.center[2].abs() < 0.01, "{d:?}");
        // Without points the rough measure stays.
        assert_eq!(refine(&rough, &PointIndex::new(&[], 0.25), &DoorParams::default()), rough);
    }
}
