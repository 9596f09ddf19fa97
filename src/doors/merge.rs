//! Step 5: merge doors crossed several times (thesis §4.3.2), and drop a
//! fallback door open to the ceiling between two facing doors.

use super::model::{DoorFound, Method};
use super::params::DoorParams;
use crate::geom::hdist;

/// Doors whose floors differ by less than this are on one level, m: well
/// under a storey, over a threshold's or a ramp's rise within
/// `merge_distance`.
const SAME_LEVEL_DZ: f64 = 0.5;

/// A facing door lies at least this share of `merge_distance` in front of
/// or behind the door along its normal: a door beside it in the same wall
/// is not facing it.
const FACING_MIN_SHARE: f64 = 0.5;

/// Merge doors crossed several times (step 5): doors within `merge_distance`
/// and at one height are one; the merged door keeps the mean centre and
/// width, the largest height and the strongest method. Then a fallback door
/// open to the ceiling with found doors within `facing_reach` in front of it
/// and behind it (beyond [`FACING_MIN_SHARE`] × `merge_distance` along its
/// normal) is dropped.
pub fn merge(doors: Vec<DoorFound>, p: &DoorParams) -> Vec<DoorFound> {
    let mut groups: Vec<Vec<DoorFound>> = Vec::new();
    for d in doors {
        let g = groups.iter_mut().find(|g| {
            let c = g[0].center;
            hdist(c, d.center) < p.merge_distance && (c[2] - d.center[2]).abs() < SAME_LEVEL_DZ
        });
        match g {
            Some(g) => g.push(d),
            None => groups.push(vec![d]),
        }
    }
    let merged: Vec<DoorFound> = groups
        .into_iter()
        .map(|g| {
            let n = g.len() as f64;
            let mut c = [0.0; 3];
            let mut w = 0.0;
            for d in &g {
                for a in 0..3 {
                    c[a] += d.center[a] / n;
                }
                w += d.width / n;
            }
            let h = g.iter().map(|d| d.height).fold(0.0, f64::max);
            let method = g.iter().map(|d| d.method).reduce(Method::join).unwrap();
            // The normal of the first, oriented consistently.
            let n0 = g[0].normal;
            let open_fallback = g.iter().all(|d| d.open_fallback);
            DoorFound { center: c, normal: n0, width: w, height: h, method, crossings: g.len(), open_fallback }
        })
        .collect();
    // A fallback door open to the ceiling with a found door close in front of
    // it and another close behind it is the corridor between two facing doors
    // (the walk goes straight from one into the other).
    let facing = |d: &DoorFound| {
        let side = |sign: f64| {
            merged.iter().any(|o| {
                let (dx, dy) = (o.center[0] - d.center[0], o.center[1] - d.center[1]);
                let t = dx * d.normal[0] + dy * d.normal[1];
                o != d && (o.center[2] - d.center[2]).abs() < SAME_LEVEL_DZ && dx.hypot(dy) <= p.facing_reach && t * sign >= p.merge_distance * FACING_MIN_SHARE
            })
        };
        side(1.0) && side(-1.0)
    };
    let keep: Vec<bool> = merged.iter().map(|d| !(d.open_fallback && facing(d))).collect();
    merged.into_iter().zip(keep).filter(|(_, k)| *k).map(|(d, _)| d).collect()
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn repeated_crossings_merge() {
        let p = DoorParams::default();
        let d = |x: f64, m| DoorFound { center: [x, 0.0, 0.0], normal: [1.0, 0.0], width: 0.9, height: 2.0, method: m, crossings: 1, open_fallback: false };
        let m = merge(vec![d(0.0, Method::Above), d(0.2, Method::Around), d(3.0, Method::Fallback)], &p);
        assert_eq!(m.len(), 2);
        assert_eq!(m[0].crossings, 2);
        assert_eq!(m[0].method, Method::Both);
        assert_eq!(m[1].method, Method::Fallback);
    }

    #[test]
    fn an_open_fallback_door_between_two_facing_doors_is_dropped() {
        // Doors at y = 0 and y = 1.8 across a corridor (normal along y), and a
        // fallback "door" open to the ceiling half way between them.
        let p = DoorParams::default();
        let d = |y: f64, open| DoorFound {
            center: [0.0, y, 0.0],
            normal: [0.0, 1.0],
            width: 0.9,
            height: 2.0,
            method: if open { Method::Fallback } else { Method::Both },
            crossings: 1,
            open_fallback: open,
        };
        assert_eq!(merge(vec![d(0.0, false), d(0.9, true), d(1.8, false)], &p).len(), 2);
        // With a lintel it stays; with a door on one side only, too.
        assert_eq!(merge(vec![d(0.0, false), d(0.9, false), d(1.8, false)], &p).len(), 3);
        assert_eq!(merge(vec![d(0.0, false), d(0.9, true)], &p).len(), 2);
        // Doors farther than facing_reach do not count.
        assert_eq!(merge(vec![d(-1.0, false), d(0.9, true), d(2.8, false)], &p).len(), 3);
    }
}
