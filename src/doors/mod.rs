//! Doorway detection from wall sheets and the trajectory (thesis §4.2.2,
//! §4.3.4, §5.2.3, §6.2).
//!
//! # Method
//! 1. Candidates (SQL, `indoor.door_candidates`): trajectory voxels under a
//!    wall-sheet voxel (*above*) or between wall-sheet voxels on opposite
//!    sides (*around*).
//! 2. [`crossings`]: candidate samples in trajectory order form runs, one per
//!    passage; an *around*-only run longer than `max_around_run` is a narrow
//!    corridor, not a door frame, and is dropped (§4.2.2).
//! 3. **Fallback** ([`fallback_crossings`], beyond the thesis): its scan lost
//!    7 of 23 doors where an open door leaf hid one face of the wall or a
//!    thin partition had no medial sheet (§6.1–6.2). Without any wall sheet,
//!    a doorway is also a short narrow passage of the walk: at 1 m above the
//!    floor the free width across the walk drops below `max_width` over at
//!    most `max_fallback_run` metres, with wider space before and after, and
//!    the opening has a top (a lintel or the ceiling) over it. Furniture and
//!    lamps are too low or too short to pass both tests.
//! 4. [`measure`]: the wall line through the passage (from wall-sheet voxels
//!    when there are, else across the walk), clear width between the jambs
//!    at 0.4–1.8 m above the floor, clear height to the lintel, floor level.
//! 5. [`merge`]: a door crossed several times is one door (§4.3.2).
//!
//! The door voxels for the region growing are then marked in SQL
//! (`indoor.mark_door_voxels`).

use std::collections::{HashMap, HashSet};

use serde::{Deserialize, Serialize};

use crate::params::{ParamError, check_range};
use crate::grid::{Grid, VoxelKey};
pub use crate::geom::PointIndex;
use crate::geom::{hdist, principal_axis};
use crate::model::Sample;
use crate::walkable::{Occupancy, top_in_column};

/// Parameters of door detection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DoorParams {
    /// Lowest a lintel may start above the scanner, m.
    /// Default 0.3 (§4.2.2's *above* test: a lintel is over the scanner's head, which is carried about 1.3–1.6 m up; a wall sheet nearer the scanner is a wall beside it).
    pub above_min: f64,
    /// Highest the lintel search goes above the scanner, m.
    /// Default 1.6 (the highest lintel of a 3 m storey over a scanner at 1.4 m).
    pub above_max: f64,
    /// Radius around the scanner searched for door jambs, m.
    /// Default 0.7 (§4.2.2's *around* test; half the widest single door plus the jamb).
    pub around_radius: f64,
    /// Azimuth sectors of the opposite-sides test.
    /// Default 16 (§4.2.2: opposite sectors half a turn apart).
    pub sectors: i32,
    /// Longest run of *around* candidates that is still a door frame, m of walk.
    /// Default 0.9 (§4.2.2: a longer run between sheets on both sides is a narrow corridor).
    pub max_around_run: f64,
    /// Longest run of any candidates, m of walk.
    /// Default 2.0 (a door frame is walked through in well under 2 m of walk).
    pub max_run: f64,
    /// Time gap that splits runs, s.
    /// Default 0.3 (a few trajectory samples missing inside one passage).
    pub run_gap: f64,
    /// Use the fallback test (no wall sheet needed; both sides must be walls up to 2.2 m).
    /// Default true (the thesis lost 7 of 23 doors without it, §6.1–6.2).
    pub fallback: bool,
    /// Widest opening called a door, m (a double door of two 0.9 m leaves is 1.8 m).
    /// Default 1.8.
    pub max_width: f64,
    /// Narrowest opening called a door, m.
    /// Default 0.5 (narrower is not walkable with a scanner).
    pub min_width: f64,
    /// Widest passage the fallback calls narrow, m: below `max_width`. A
    /// corridor narrower than this is a long narrow stretch; a door in it is
    /// told by being `fallback_lintel_widening` narrower than the corridor on both
    /// sides within 1 m of walk.
    /// Default 1.65 (set by hand, under `max_width`).
    pub fallback_max_width: f64,
    /// Longest narrow stretch the fallback accepts, m of walk.
    /// Default 0.9 (the deepest door frame and the walk's noise).
    pub max_fallback_run: f64,
    /// How much wider the passage must be before and after the fallback's
    /// narrow stretch, m, for a door open up to the ceiling.
    /// Default 0.5 (on simscan seed 2, 0.3 for every stretch made the corridor between two offset doors a door).
    pub fallback_widening: f64,
    /// The same for a door with a lintel, m. 0.3: a door in a partition
    /// across a corridor leaves jambs of at least 0.15 m each side in the
    /// narrowest corridors seen (free width ≥ door width + 0.3 m), which
    /// `fallback_widening` missed; open to the ceiling, such a stretch is as
    /// often the corridor between two openings in its side walls.
    /// Default 0.3 (simscan's corridors: see above).
    pub fallback_lintel_widening: f64,
    /// Largest turn of the walk through a fallback passage, degrees (between
    /// its direction over `fallback_turn_reach` before and after).
    /// Default 45 (set by hand: a turn into a side door is 90°).
    pub fallback_max_turn_deg: f64,
    /// Walk over which the turn is measured on each side, m.
    /// Default 0.4 (set by hand: a stride).
    pub fallback_turn_reach: f64,
    /// How much wider on each side of the walk at once the passage must be,
    /// before or after the fallback's narrow stretch, m.
    /// Default 0.15 (two voxels of 7 cm).
    pub fallback_side_widening: f64,
    /// Height above the floor where widths are measured, m (low: under door handles, over skirting).
    /// Default 0.4 (over skirting boards, under door handles at about 1 m).
    pub measure_low: f64,
    /// Upper end of the width measurement band, m.
    /// Default 1.8 (under a 2.0 m lintel).
    pub measure_high: f64,
    /// A fallback door's lintel must be at least this far below the ceiling
    /// beside the door, m: without a wall sheet, a narrow stretch of corridor
    /// (a leaf open into it, two doors facing each other) would otherwise
    /// pass, and it is open up to the ceiling (measured on simscan seeds:
    /// every false fallback door had the ceiling as its "lintel").
    /// Default 0.1 (over a voxel of 7 cm).
    pub fallback_lintel: f64,
    /// How far on either side of a fallback door the ceiling is probed, m.
    /// Default 0.8 (beyond the door frame, `frame_depth` + a voxel, on both sides).
    pub fallback_lintel_probe: f64,
    /// A fallback door open to the ceiling must lie in a wall: along the door
    /// line beyond each jamb, up to this far, the wall is seen, m.
    /// Default 0.8: at `fallback_wall_share` the wall must run on for about
    /// half a metre beyond the jamb, farther than a side wall is thick
    /// (interior walls 0.1–0.3 m). A stretch of corridor between a door and
    /// a glass pane facing it has, beyond its "jambs", only the ends of its
    /// side walls at the openings (measured on simscan R 1–40: such false
    /// doors filled 0.67 of a 0.5 m probe, every real door ≥ 0.83).
    pub fallback_wall_probe: f64,
    /// Share of the positions beyond each jamb where the wall is seen.
    /// Default 0.6 (set by hand).
    pub fallback_wall_share: f64,
    /// Half the thickest wall, m: the wall beyond a fallback door's jamb lies
    /// within this far of the door line, and the floor is free this far plus
    /// 0.2 m on at least one side of it (a wall *in* the door line, not a
    /// corridor's side wall running across it).
    /// Default 0.2 (half of a 40 cm wall).
    pub fallback_plane_band: f64,
    /// A fallback door open to the ceiling with found doors this close in
    /// front of it and behind it is dropped, m: it is the corridor between
    /// two facing doors, at most half the widest corridor (2.8 m) from each.
    /// Default 1.5 (see above).
    pub facing_reach: f64,
    /// Doors closer than this are one door crossed again, m.
    /// Default 0.6 (§4.3.2: one door crossed again; set by hand).
    pub merge_distance: f64,
    /// Half depth of the door frame marked as barrier, m (SQL `mark_door_voxels`).
    /// Default 0.25 (half the thickest wall plus a voxel).
    pub frame_depth: f64,
    /// Extra length at each end of the marked frame, m.
    /// Default 0.15 (two voxels).
    pub frame_margin: f64,
}

impl Default for DoorParams {
    fn default() -> Self {
        Self {
            above_min: 0.3,
            above_max: 1.6,
            around_radius: 0.7,
            sectors: 16,
            max_around_run: 0.9,
            max_run: 2.0,
            run_gap: 0.3,
            fallback: true,
            max_width: 1.8,
            min_width: 0.5,
            fallback_max_width: 1.65,
            max_fallback_run: 0.9,
            fallback_widening: 0.5,
            fallback_lintel_widening: 0.3,
            fallback_side_widening: 0.15,
            fallback_max_turn_deg: 45.0,
            fallback_turn_reach: 0.4,
            measure_low: 0.4,
            measure_high: 1.8,
            fallback_lintel: 0.1,
            fallback_lintel_probe: 0.8,
            fallback_wall_probe: 0.8,
            fallback_wall_share: 0.6,
            fallback_plane_band: 0.2,
            facing_reach: 1.5,
            merge_distance: 0.6,
            frame_depth: 0.25,
            frame_margin: 0.15,
        }
    }
}

impl DoorParams {
    /// Check ranges.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("doors.above_min", self.above_min, 0.0, 5.0)?;
        check_range("doors.above_max", self.above_max, self.above_min, 10.0)?;
        check_range("doors.around_radius", self.around_radius, 0.1, 3.0)?;
        if !(4..=64).contains(&self.sectors) || self.sectors % 2 != 0 {
            return Err(ParamError::new("doors.sectors", self.sectors, "must be an even number in 4..64"));
        }
        check_range("doors.max_around_run", self.max_around_run, 0.0, 10.0)?;
        check_range("doors.max_run", self.max_run, 0.0, 20.0)?;
        check_range("doors.run_gap", self.run_gap, 0.0, 60.0)?;
        check_range("doors.max_fallback_run", self.max_fallback_run, 0.0, 10.0)?;
        check_range("doors.fallback_widening", self.fallback_widening, 0.0, 5.0)?;
        check_range("doors.fallback_side_widening", self.fallback_side_widening, 0.0, 5.0)?;
        check_range("doors.measure_low", self.measure_low, 0.0, 5.0)?;
        check_range("doors.min_width", self.min_width, 0.1, 5.0)?;
        check_range("doors.max_width", self.max_width, self.min_width, 10.0)?;
        check_range("doors.fallback_lintel_widening", self.fallback_lintel_widening, 0.0, self.fallback_widening)?;
        check_range("doors.fallback_max_width", self.fallback_max_width, self.min_width, self.max_width)?;
        check_range("doors.measure_high", self.measure_high, self.measure_low, 5.0)?;
        check_range("doors.merge_distance", self.merge_distance, 0.0, 5.0)?;
        check_range("doors.facing_reach", self.facing_reach, 0.0, 10.0)?;
        check_range("doors.fallback_lintel", self.fallback_lintel, 0.0, 2.0)?;
        check_range("doors.fallback_lintel_probe", self.fallback_lintel_probe, 0.1, 5.0)?;
        check_range("doors.fallback_max_turn_deg", self.fallback_max_turn_deg, 0.0, 180.0)?;
        check_range("doors.fallback_turn_reach", self.fallback_turn_reach, 0.05, 5.0)?;
        check_range("doors.fallback_wall_probe", self.fallback_wall_probe, 0.15, 5.0)?;
        check_range("doors.fallback_wall_share", self.fallback_wall_share, 0.0, 1.0)?;
        check_range("doors.fallback_plane_band", self.fallback_plane_band, 0.0, 2.0)?;
        check_range("doors.frame_depth", self.frame_depth, 0.0, 2.0)?;
        check_range("doors.frame_margin", self.frame_margin, 0.0, 2.0)?;
        Ok(())
    }
}

/// How a door was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Under a wall sheet.
    Above,
    /// Between wall sheets.
    Around,
    /// Both.
    Both,
    /// Narrow passage without wall sheets.
    Fallback,
}

impl Method {
    /// The contract's name.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Above => "above",
            Method::Around => "around",
            Method::Both => "both",
            Method::Fallback => "fallback",
        }
    }

    /// From the SQL candidates' name.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "above" => Method::Above,
            "around" => Method::Around,
            "both" => Method::Both,
            "fallback" => Method::Fallback,
            _ => return None,
        })
    }

    fn join(self, o: Method) -> Method {
        use Method::*;
        match (self, o) {
            (a, b) if a == b => a,
            (Fallback, x) | (x, Fallback) => x,
            _ => Both,
        }
    }
}

/// One passage of the walk through a doorway.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// First and last sample index.
    pub seq: (usize, usize),
    /// Where the walk passed (world xy of the run's middle sample).
    pub at: [f64; 2],
    /// Scanner height there.
    pub scanner_z: f64,
    /// Unit walking direction.
    pub dir: [f64; 2],
    /// How it was found.
    pub method: Method,
    /// Fallback only: the narrow stretch stands out from the walk's passage
    /// only weakly (by less than `fallback_widening`, or inside a corridor
    /// narrower than `fallback_max_width` all along), so only a lintel makes
    /// it a door (a partition's door across a narrow corridor has one; the
    /// corridor between two openings in its side walls does not).
    pub needs_lintel: bool,
}

/// A measured doorway.
#[derive(Debug, Clone, PartialEq)]
pub struct DoorFound {
    /// Centre of the opening at floor level (world).
    pub center: [f64; 3],
    /// Unit normal of the wall (across the opening).
    pub normal: [f64; 2],
    /// Clear width, m.
    pub width: f64,
    /// Clear height, m.
    pub height: f64,
    /// How it was found.
    pub method: Method,
    /// Passages merged into it.
    pub crossings: usize,
    /// Found by the fallback and open up to the ceiling (no lintel), so
    /// nothing but the walk's narrowing says it is a door ([`merge`]).
    pub open_fallback: bool,
}

fn norm2(v: [f64; 2]) -> [f64; 2] {
    let l = (v[0] * v[0] + v[1] * v[1]).sqrt();
    if l > 1e-12 { [v[0] / l, v[1] / l] } else { [1.0, 0.0] }
}

fn walk_dir(samples: &[Sample], i: usize, half: f64) -> [f64; 2] {
    let p = samples[i].p;
    let mut a = i;
    while a > 0 && hdist(samples[a].p, p) < half {
        a -= 1;
    }
    let mut b = i;
    while b + 1 < samples.len() && hdist(samples[b].p, p) < half {
        b += 1;
    }
    norm2([samples[b].p[0] - samples[a].p[0], samples[b].p[1] - samples[a].p[1]])
}

/// Angle between the walk's direction over the `reach` metres before
/// sample `i` and over the `reach` metres after it, radians.
fn turn_angle(samples: &[Sample], i: usize, reach: f64) -> f64 {
    let p = samples[i].p;
    let mut a = i;
    while a > 0 && hdist(samples[a].p, p) < reach {
        a -= 1;
    }
    let mut b = i;
    while b + 1 < samples.len() && hdist(samples[b].p, p) < reach {
        b += 1;
    }
    let d0 = norm2([p[0] - samples[a].p[0], p[1] - samples[a].p[1]]);
    let d1 = norm2([samples[b].p[0] - p[0], samples[b].p[1] - p[1]]);
    (d0[0] * d1[0] + d0[1] * d1[1]).clamp(-1.0, 1.0).acos()
}

fn path_len(samples: &[Sample], a: usize, b: usize) -> f64 {
    (a..b).map(|i| hdist(samples[i].p, samples[i + 1].p)).sum()
}

/// Runs of flagged samples: (first, last) index, split where the flag is off
/// for more than `gap` seconds.
fn runs(samples: &[Sample], flagged: &[bool], gap: f64) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut cur: Option<(usize, usize)> = None;
    for (i, &f) in flagged.iter().enumerate() {
        if !f {
            continue;
        }
        cur = match cur {
            Some((a, b)) if samples[i].t - samples[b].t <= gap => Some((a, i)),
            Some(r) => {
                out.push(r);
                Some((i, i))
            }
            None => Some((i, i)),
        };
    }
    out.extend(cur);
    out
}

/// Passages through the SQL candidates, in trajectory order (step 2).
pub fn crossings(grid: &Grid, samples: &[Sample], candidates: &HashMap<VoxelKey, Method>, p: &DoorParams) -> Vec<Crossing> {
    let methods: Vec<Option<Method>> = samples.iter().map(|s| candidates.get(&grid.key(s.p)).copied()).collect();
    let flagged: Vec<bool> = methods.iter().map(Option::is_some).collect();
    let mut out = Vec::new();
    for (a, b) in runs(samples, &flagged, p.run_gap) {
        let method = methods[a..=b].iter().flatten().fold(None, |m: Option<Method>, &x| Some(m.map_or(x, |m| m.join(x)))).unwrap();
        let len = path_len(samples, a, b);
        if len > p.max_run || (method == Method::Around && len > p.max_around_run) {
            continue;
        }
        let mid = (a + b) / 2;
        out.push(Crossing {
            seq: (a, b),
            at: [samples[mid].p[0], samples[mid].p[1]],
            scanner_z: samples[mid].p[2],
            dir: walk_dir(samples, mid, 0.5),
            method,
            needs_lintel: false,
        });
    }
    out
}

/// Distance from `o` along `d` (xy, at voxel height `k`) to the first occupied voxel, up to `max`.
fn free_run(grid: &Grid, occ: &Occupancy, o: [f64; 2], d: [f64; 2], k: i32, max: f64) -> f64 {
    let step = grid.size / 3.0;
    let mut s = 0.0;
    while s < max {
        let key = grid.key([o[0] + d[0] * s, o[1] + d[1] * s, grid.center((0, 0, k))[2]]);
        if occ.occupied((key.0, key.1, k)) {
            return s;
        }
        s += step;
    }
    max
}

/// The floor voxel height (k) under a world xy, searching `dk` voxels down from `k_from`.
fn floor_k(grid: &Grid, occ: &Occupancy, xy: [f64; 2], k_from: i32, dk: i32) -> Option<i32> {
    let c = grid.key([xy[0], xy[1], 0.0]);
    let mut best: Option<i32> = None;
    for di in -1..=1 {
        for dj in -1..=1 {
            if let Some((_, _, k)) = top_in_column(occ, c.0 + di, c.1 + dj, k_from, k_from - dk) {
                best = Some(best.map_or(k, |b: i32| b.max(k)));
            }
        }
    }
    best
}

/// Free width across the walk at height `k`: (left, right) distances.
fn across(grid: &Grid, occ: &Occupancy, at: [f64; 2], dir: [f64; 2], k: i32, max: f64) -> (f64, f64) {
    let left = [-dir[1], dir[0]];
    let right = [dir[1], -dir[0]];
    (free_run(grid, occ, at, left, k, max), free_run(grid, occ, at, right, k, max))
}

/// Are both sides of a passage walls at every height of `WALL_PROBES`?
/// The side distances at 1 m must hold (within 0.2 m) up to 2.2 m.
fn sides_are_walls(grid: &Grid, occ: &Occupancy, at: [f64; 2], dir: [f64; 2], fk: i32, max: f64) -> bool {
    const WALL_PROBES: [f64; 3] = [1.0, 1.6, 2.2];
    let (l0, r0) = across(grid, occ, at, dir, fk + grid.voxels(WALL_PROBES[0]), max);
    // Higher up, the nearest side over the wall's thickness: a thick wall's
    // (or lintel's) points lie on its faces, its inside is empty.
    const ALONG: [f64; 5] = [-0.2, -0.1, 0.0, 0.1, 0.2];
    WALL_PROBES[1..].iter().all(|h| {
        let (l, r) = ALONG
            .iter()
            .map(|o| across(grid, occ, [at[0] + dir[0] * o, at[1] + dir[1] * o], dir, fk + grid.voxels(*h), max))
            .fold((f64::INFINITY, f64::INFINITY), |(a, b), (l, r)| (a.min(l), b.min(r)));
        l <= l0 + 0.2 && r <= r0 + 0.2
    })
}

/// Fallback passages (step 3): short narrow stretches of the walk with a top over them.
pub fn fallback_crossings(grid: &Grid, occ: &Occupancy, samples: &[Sample], p: &DoorParams, seed_max: f64) -> Vec<Crossing> {
    if samples.len() < 3 {
        return Vec::new();
    }
    let probe = p.max_width;
    // Width across the walk at ~1 m above the floor, every few centimetres of walk.
    let mut idx = vec![0usize];
    for i in 1..samples.len() {
        if hdist(samples[i].p, samples[*idx.last().unwrap()].p) >= grid.size / 2.0 {
            idx.push(i);
        }
    }
    let info: Vec<Option<(f64, i32, f64, f64)>> = idx
        .iter()
        .map(|&i| {
            let s = samples[i];
            let ks = grid.key(s.p).2;
            let fk = floor_k(grid, occ, [s.p[0], s.p[1]], ks - 1, grid.voxels(seed_max))?;
            let k = fk + grid.voxels(1.0);
            let dir = walk_dir(samples, i, 0.3);
            let (l, r) = across(grid, occ, [s.p[0], s.p[1]], dir, k, probe);
            Some((l + r, fk, l, r))
        })
        .collect();
    let sub: Vec<Sample> = idx.iter().map(|&i| samples[i]).collect();
    let widths: Vec<Option<f64>> = info.iter().map(|x| x.map(|x| x.0)).collect();
    // Narrow: under `fallback_max_width`, and narrower by `fallback_lintel_widening`
    // than somewhere within 1 m of walk before and after it, so that a
    // doorway in a corridor that is itself under `fallback_max_width` (a
    // partition's door) stands out from the corridor.
    // It must also be near the narrowest of its own stretch (within half
    // `fallback_lintel_widening` of the narrowest over `max_fallback_run`), or the
    // corridor next to a doorway would be part of the doorway's stretch.
    let max = |v: Vec<f64>| v.into_iter().fold(0.0, f64::max);
    let min = |v: Vec<f64>| v.into_iter().fold(f64::INFINITY, f64::min);
    let narrow: Vec<bool> = (0..sub.len())
        .map(|i| {
            widths[i].is_some_and(|w| {
                let half = p.max_fallback_run / 2.0;
                let narrowest = min(widths_within(&sub, &widths, i, -1, half)).min(min(widths_within(&sub, &widths, i, 1, half)));
                w < p.fallback_max_width
                    && w >= p.min_width * 0.8
                    && w <= narrowest + p.fallback_lintel_widening / 2.0
                    && max(widths_within(&sub, &widths, i, -1, 1.0)) > w + p.fallback_lintel_widening
                    && max(widths_within(&sub, &widths, i, 1, 1.0)) > w + p.fallback_lintel_widening
            })
        })
        .collect();
    let mut out = Vec::new();
    for (a, b) in runs(&sub, &narrow, 0.2) {
        let len = path_len(&sub, a, b);
        tracing::trace!("fallback run at {:?}: {len:.2} m", sub[(a + b) / 2].p);
        if len > p.max_fallback_run {
            continue;
        }
        let w_in = (a..=b).filter_map(|i| info[i].map(|x| x.0)).fold(f64::INFINITY, f64::min);
        let l_in = (a..=b).filter_map(|i| info[i].map(|x| x.2)).fold(f64::INFINITY, f64::min);
        let r_in = (a..=b).filter_map(|i| info[i].map(|x| x.3)).fold(f64::INFINITY, f64::min);
        // Wider before and after, within 1 m of walk: (in total, on both sides at once).
        let wider = |range: Box<dyn Iterator<Item = usize>>| {
            let mut d = 0.0;
            let mut prev: Option<usize> = None;
            let (mut widest, mut both) = (0.0f64, false);
            for i in range {
                if let Some(q) = prev {
                    d += hdist(sub[q].p, sub[i].p);
                }
                prev = Some(i);
                if d > 1.0 {
                    break;
                }
                if let Some((w, _, l, r)) = info[i] {
                    widest = widest.max(w - w_in);
                    both |= l > l_in + p.fallback_side_widening && r > r_in + p.fallback_side_widening;
                }
            }
            (widest, both)
        };
        let (before, after) = (wider(Box::new((0..a).rev())), wider(Box::new(b + 1..sub.len())));
        let widening = before.0.min(after.0);
        // A doorway opens out on both sides of the walk at least on one side
        // of the wall; a stretch of corridor between two openings in its side
        // walls widens on one side only, before and after.
        if !(widening > p.fallback_lintel_widening && (before.1 || after.1)) {
            tracing::trace!("fallback run at {:?}: not wider before and after", sub[(a + b) / 2].p);
            continue;
        }
        let mid = (a + b) / 2;
        let s = sub[mid];
        let Some((_, fk, ..)) = info[mid] else {
            continue;
        };
        // A doorway is walked straight through; where the walk turns (into
        // a door beside it, round a corner) the width across it shrinks and
        // grows with the turn, not with the walls.
        if turn_angle(samples, idx[mid], p.fallback_turn_reach) > p.fallback_max_turn_deg.to_radians() {
            tracing::trace!("fallback run at {:?}: the walk turns", s.p);
            continue;
        }
        // Both sides are walls, not furniture or a door leaf: still there at
        // 1.0, 1.6 and 2.2 m above the floor (a leaf ends near 2.05 m).
        let dir = walk_dir(samples, idx[mid], 0.3);
        if !sides_are_walls(grid, occ, [s.p[0], s.p[1]], dir, fk, p.max_width) {
            tracing::trace!("fallback run at {:?}: sides are not walls", s.p);
            continue;
        }
        out.push(Crossing {
            seq: (idx[a], idx[b]),
            at: [s.p[0], s.p[1]],
            scanner_z: s.p[2],
            dir: walk_dir(samples, idx[mid], 0.5),
            method: Method::Fallback,
            needs_lintel: widening < p.fallback_widening || in_narrow_corridor(&sub, &widths, a, b, p),
        });
    }
    out
}

/// Does the walk's passage stay under `fallback_max_width` over more than
/// `max_fallback_run` around samples `a..=b` (a narrow corridor)?
fn in_narrow_corridor(sub: &[Sample], widths: &[Option<f64>], a: usize, b: usize, p: &DoorParams) -> bool {
    let narrow = |i: usize| widths[i].is_some_and(|w| w < p.fallback_max_width);
    let (mut lo, mut hi) = (a, b);
    while lo > 0 && narrow(lo - 1) {
        lo -= 1;
    }
    while hi + 1 < sub.len() && narrow(hi + 1) {
        hi += 1;
    }
    path_len(sub, lo, hi) > p.max_fallback_run
}

/// The widths over the walk up to `reach` metres from sample `i`,
/// backwards (`step` −1) or forwards (+1), nearest first.
fn widths_within(sub: &[Sample], widths: &[Option<f64>], i: usize, step: isize, reach: f64) -> Vec<f64> {
    let (mut out, mut d, mut at) = (Vec::new(), 0.0, i);
    loop {
        let next = at as isize + step;
        if next < 0 || next as usize >= sub.len() {
            return out;
        }
        d += hdist(sub[at].p, sub[next as usize].p);
        at = next as usize;
        if d > reach {
            return out;
        }
        out.extend(widths[at]);
    }
}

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
fn wall_direction(grid: &Grid, wall: &HashSet<VoxelKey>, at: [f64; 2], z: f64, r: f64, dir: [f64; 2]) -> Option<([f64; 2], [f64; 2])> {
    let c = grid.key([at[0], at[1], z]);
    let n = grid.voxels(r);
    // Sheet columns within r: xy centre and how many sheet voxels they hold.
    let mut cols: Vec<([f64; 2], f64)> = Vec::new();
    for di in -n..=n {
        for dj in -n..=n {
            let count = (-5..=grid.voxels(2.0)).filter(|dk| wall.contains(&(c.0 + di, c.1 + dj, c.2 + dk))).count();
            let w = grid.center((c.0 + di, c.1 + dj, c.2));
            if count > 0 && hdist(w, [at[0], at[1], 0.0]) <= r {
                cols.push(([w[0], w[1]], count as f64));
            }
        }
    }
    let band = grid.size / 2.0 + 1e-9;
    let is_across = |u: [f64; 2]| (u[0] * dir[0] + u[1] * dir[1]).abs() < std::f64::consts::FRAC_1_SQRT_2;
    let first = best_sheet_line(&cols, at, band)?;
    let line = if is_across(first.0) {
        first
    } else {
        // Off the first line: outside a strip two voxels wide (a sheet two voxels thick).
        let rest: Vec<([f64; 2], f64)> = cols.iter().copied().filter(|q| (offset(first.0, at, q.0) - first.1).abs() > 2.0 * band).collect();
        best_sheet_line(&rest, at, band).filter(|l| is_across(l.0)).unwrap_or(first)
    };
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
/// from `at` ([`offset`]); `None` below 6 voxels.
fn best_sheet_line(cols: &[([f64; 2], f64)], at: [f64; 2], band: f64) -> Option<([f64; 2], f64)> {
    let mut best: Option<(f64, [f64; 2], f64)> = None;
    for deg in 0..180 {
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
                if span >= 2.0 * band * 2.0 - 1e-9 {
                    best = Some((sum, u, (off[lo].0 + off[hi].0) / 2.0));
                }
            }
        }
    }
    best.filter(|b| b.0 >= 6.0).map(|b| (b.1, b.2))
}

/// Measure a passage (step 4). `None` when the opening is not door-sized.
pub fn measure(grid: &Grid, occ: &Occupancy, wall: &HashSet<VoxelKey>, c: &Crossing, p: &DoorParams, seed_max: f64) -> Option<DoorFound> {
    let ks = grid.key([c.at[0], c.at[1], c.scanner_z]).2;
    let fk = floor_k(grid, occ, c.at, ks - 1, grid.voxels(seed_max))?;
    let floor_z = grid.center((0, 0, fk))[2];
    // The wall line: from the wall sheet when it is there and crosses the walk, else across the walk.
    let across_walk = [-c.dir[1], c.dir[0]];
    let (u, origin) = match wall_direction(grid, wall, c.at, c.scanner_z, 1.0, c.dir) {
        Some((u, m)) if (u[0] * c.dir[0] + u[1] * c.dir[1]).abs() < 0.7 => {
            // Where the walk meets that line.
            let n = [-u[1], u[0]];
            let t = ((m[0] - c.at[0]) * n[0] + (m[1] - c.at[1]) * n[1]) / (c.dir[0] * n[0] + c.dir[1] * n[1]);
            let t = t.clamp(-0.5, 0.5);
            (u, [c.at[0] + c.dir[0] * t, c.at[1] + c.dir[1] * t])
        }
        _ => (across_walk, c.at),
    };
    let normal = [-u[1], u[0]];
    // Clear width: median over the band of the jamb-to-jamb distance, along u.
    let (klo, khi) = (fk + grid.voxels(p.measure_low), fk + grid.voxels(p.measure_high));
    let reach = p.max_width * 1.5;
    let mut widths = Vec::new();
    let mut mids = Vec::new();
    for k in klo..=khi {
        let l = free_run(grid, occ, origin, u, k, reach);
        let r = free_run(grid, occ, origin, [-u[0], -u[1]], k, reach);
        if l < reach && r < reach {
            widths.push(l + r);
            mids.push((l - r) / 2.0);
        }
    }
    if widths.len() < 3 {
        return None;
    }
    let width = median(&mut widths) + grid.size * 0.5;
    let shift = median(&mut mids);
    if width < p.min_width || width > p.max_width {
        return None;
    }
    let centre = [origin[0] + u[0] * shift, origin[1] + u[1] * shift];
    // Clear height: lowest occupied voxel over the middle of the opening, from 1.2 m up.
    let mut heights = Vec::new();
    for f in [-0.25, 0.0, 0.25] {
        let q = [centre[0] + u[0] * f * width, centre[1] + u[1] * f * width];
        let key = grid.key([q[0], q[1], 0.0]);
        if let Some(k) = (fk + grid.voxels(1.2)..=fk + grid.voxels(4.0)).find(|&k| occ.occupied((key.0, key.1, k))) {
            heights.push(grid.z_bottom(k) - floor_z);
        }
    }
    if heights.is_empty() {
        return None;
    }
    let height = median(&mut heights);
    // A fallback door has a lintel or lies in a wall: a narrow stretch of
    // corridor between two openings in its side walls (a pier between a door
    // and a glass pane) is open up to the ceiling and has no wall beyond its
    // "jambs" along the door line.
    // An *around* door whose "jambs" are wall sheets running along the walk
    // on both sides is a stretch of corridor between openings in both its
    // side walls (two doors or a door and a glass pane facing each other),
    // and an *above* door with no lintel over the measured opening found a
    // sheet beside it (a glass pane's head): they must pass the same test.
    let alongside = |sign: f64| wall_alongside(grid, wall, centre, c.dir, [-c.dir[1] * sign, c.dir[0] * sign], width / 2.0, fk);
    let checked = match c.method {
        Method::Fallback | Method::Above | Method::Both => true,
        Method::Around => alongside(1.0) && alongside(-1.0),
    };
    // Found by the fallback and open to the ceiling (set below: the fallback is always checked).
    let mut open_fallback = false;
    if checked {
        // The opening's top is a lintel when it is at least `fallback_lintel`
        // below the ceiling beside it (or no ceiling is seen there).
        let ceiling = ceiling_beside(grid, occ, centre, normal, fk, p.fallback_lintel_probe);
        if ceiling.is_none() && c.method == Method::Fallback {
            return None;
        }
        let lintel = ceiling.is_none_or(|ceiling| height <= ceiling - p.fallback_lintel);
        let beyond = [1.0, -1.0].map(|sign| wall_beyond(grid, occ, centre, [u[0] * sign, u[1] * sign], width / 2.0, fk, p));
        let in_wall = beyond.iter().all(|&share| share >= p.fallback_wall_share);
        let any_alongside = alongside(1.0) || alongside(-1.0);
        tracing::debug!(
            "{} door at {centre:?}: width {width:.2}, lintel {lintel}, in wall {in_wall} ({:.2}, {:.2}), sheet alongside {any_alongside}",
            c.method.as_str(),
            beyond[0],
            beyond[1]
        );
        if !lintel && (!in_wall || (c.method == Method::Fallback && any_alongside)) {
            return None;
        }
        // A stretch that stands out only weakly from the walk's passage needs its lintel.
        if !lintel && c.needs_lintel {
            return None;
        }
        open_fallback = c.method == Method::Fallback && !lintel;
    }
    Some(DoorFound { center: [centre[0], centre[1], floor_z], normal, width, height, method: c.method, crossings: 1, open_fallback })
}

/// Does a wall sheet run along the walk beside the opening (on side
/// `side`, from 0.15 m inside to 0.4 m beyond the jamb at `half` metres,
/// at 4 of 5 positions from 0.6 m before to 0.6 m after the centre)? Then the
/// "jamb" is a corridor wall seen along its length, not a wall's end.
fn wall_alongside(grid: &Grid, wall: &HashSet<VoxelKey>, centre: [f64; 2], dir: [f64; 2], side: [f64; 2], half: f64, fk: i32) -> bool {
    let (klo, khi) = (fk + grid.voxels(0.3), fk + grid.voxels(2.0));
    let hits = [-0.6, -0.3, 0.0, 0.3, 0.6]
        .iter()
        .filter(|&&t| {
            let mut s = half - 0.15;
            while s <= half + 0.4 {
                let q = [centre[0] + dir[0] * t + side[0] * s, centre[1] + dir[1] * t + side[1] * s];
                let key = grid.key([q[0], q[1], 0.0]);
                if (klo..=khi).any(|k| wall.contains(&(key.0, key.1, k))) {
                    return true;
                }
                s += grid.size / 2.0;
            }
            false
        })
        .count();
    hits >= 4
}

/// Share of the positions from 0.1 m to `fallback_wall_probe` beyond a jamb
/// (at `half` metres from the door centre along `dir`) where a wall lies in
/// the door line: something stands 1.0–1.8 m above the floor within
/// `fallback_plane_band` of the line, and on at least one side, 0.2 m beyond
/// that band, nothing does. A wall continuing beyond the jamb shows its faces
/// there; a corridor's side wall, which a false door across the corridor
/// ends on, runs across the door line and fills both sides; a corridor wall
/// seen end-on has a room or the outside behind it.
fn wall_beyond(grid: &Grid, occ: &Occupancy, centre: [f64; 2], dir: [f64; 2], half: f64, fk: i32, p: &DoorParams) -> f64 {
    let n = [-dir[1], dir[0]];
    let (klo, khi) = (fk + grid.voxels(1.0), fk + grid.voxels(1.8));
    let steps = ((p.fallback_wall_probe - 0.1) / grid.size).ceil().max(1.0) as usize;
    let band = (p.fallback_plane_band / grid.size).ceil() as i32;
    let occupied_at = |s: f64, o: f64| {
        let key = grid.key([centre[0] + dir[0] * s + n[0] * o, centre[1] + dir[1] * s + n[1] * o, 0.0]);
        (klo..=khi).any(|k| occ.occupied((key.0, key.1, k)))
    };
    let free_side = p.fallback_plane_band + 0.2;
    let hit = (0..steps)
        .filter(|&st| {
            let s = half + 0.1 + st as f64 * grid.size;
            let in_line = (-band..=band).any(|o| occupied_at(s, o as f64 * grid.size));
            in_line && (!occupied_at(s, free_side) || !occupied_at(s, -free_side))
        })
        .count();
    hit as f64 / steps as f64
}

/// The lower of the two ceiling heights (above floor layer `fk`) at
/// `probe` metres on either side of a door centre along its normal: the
/// lowest occupied voxel from 1.2 m up, the median of the columns within a
/// voxel of each probe point.
fn ceiling_beside(grid: &Grid, occ: &Occupancy, centre: [f64; 2], normal: [f64; 2], fk: i32, probe: f64) -> Option<f64> {
    let floor_z = grid.center((0, 0, fk))[2];
    let side = |sign: f64| -> Option<f64> {
        let q = [centre[0] + normal[0] * sign * probe, centre[1] + normal[1] * sign * probe];
        let key = grid.key([q[0], q[1], 0.0]);
        let mut hs: Vec<f64> = (-1..=1)
            .flat_map(|di| (-1..=1).map(move |dj| (key.0 + di, key.1 + dj)))
            .filter_map(|(i, j)| (fk + grid.voxels(1.2)..=fk + grid.voxels(6.0)).find(|&k| occ.occupied((i, j, k))))
            .map(|k| grid.z_bottom(k) - floor_z)
            .collect();
        if hs.is_empty() { None } else { Some(median(&mut hs)) }
    };
    match (side(1.0), side(-1.0)) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

/// Re-measure a door on the points (step 4, refined): the voxel grid
/// quantises floor, lintel and jambs to a voxel each; the (thinned) points
/// give them to the noise level. In the door's frame (along the wall `u`,
/// across `n`): the floor is the median height of floor points in the
/// opening, the lintel the 10th percentile of points over the opening's
/// middle above 1.5 m, each jamb the nearest point along the wall at
/// `measure_low..measure_high` (median over 0.2 m height bands). Falls back
/// to the voxel measure where points are missing.
pub fn refine(d: &DoorFound, pts: &PointIndex, p: &DoorParams) -> DoorFound {
    let (c, n) = ([d.center[0], d.center[1]], d.normal);
    let u = [n[1], -n[0]];
    let reach = d.width / 2.0 + 0.4;
    let local: Vec<(f64, f64, f64)> = pts
        .around(c, reach)
        .map(|q| {
            let (dx, dy) = (q[0] - c[0], q[1] - c[1]);
            (dx * u[0] + dy * u[1], dx * n[0] + dy * n[1], q[2])
        })
        .filter(|(a, x, _)| a.abs() <= reach && x.abs() <= 0.4)
        .collect();
    let mut out = d.clone();
    // Floor in the opening.
    let mut fz: Vec<f64> =
        local.iter().filter(|(a, x, z)| a.abs() < d.width / 2.0 - 0.1 && x.abs() < 0.3 && (z - d.center[2]).abs() < 0.12).map(|t| t.2).collect();
    if fz.len() >= 5 {
        out.center[2] = median(&mut fz);
    }
    let floor = out.center[2];
    // Jambs: per height band and side, the points along the wall nearest the
    // opening, within 5 cm of the wall's middle plane (the reveal; an open
    // leaf beside it starts further out); the face is the median of the
    // points within 5 cm of the nearest one (the nearest alone is biased
    // inwards by the noise).
    let face = |mut v: Vec<f64>| -> Option<f64> {
        if v.len() < 3 {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let mut near: Vec<f64> = v.iter().copied().take_while(|a| *a <= v[0] + 0.05).collect();
        Some(median(&mut near))
    };
    let mut lefts = Vec::new();
    let mut rights = Vec::new();
    let mut h = p.measure_low;
    while h < p.measure_high {
        let band: Vec<(f64, f64, f64)> =
            local.iter().copied().filter(|(_, x, z)| x.abs() < 0.05 && *z >= floor + h && *z < floor + h + 0.2).collect();
        let l = face(band.iter().filter(|t| t.0 > 0.0).map(|t| t.0).collect());
        let r = face(band.iter().filter(|t| t.0 < 0.0).map(|t| -t.0).collect());
        if let (Some(l), Some(r)) = (l, r) {
            lefts.push(l);
            rights.push(r);
        }
        h += 0.2;
    }
    if lefts.len() >= 3 {
        let (l, r) = (median(&mut lefts), median(&mut rights));
        let w = l + r;
        if (w - d.width).abs() < 0.25 {
            out.width = w;
            let shift = (l - r) / 2.0;
            out.center[0] += u[0] * shift;
            out.center[1] += u[1] * shift;
        }
    }
    // Lintel (or ceiling) over the middle of the opening.
    let half = out.width / 4.0;
    let mut tops: Vec<f64> = local.iter().filter(|(a, x, z)| a.abs() < half && x.abs() < 0.12 && *z > floor + 1.5).map(|t| t.2).collect();
    if tops.len() >= 5 {
        tops.sort_by(f64::total_cmp);
        let top = tops[tops.len() / 10];
        if (top - floor - d.height).abs() < 0.25 {
            out.height = top - floor;
        }
    }
    out
}

/// [`crate::geom::median`]; NaN for an empty slice (the callers pass none).
fn median(v: &mut [f64]) -> f64 {
    crate::geom::median(v).unwrap_or(f64::NAN)
}

/// Merge doors crossed several times (step 5): doors within `merge_distance`
/// and at one height are one; the merged door keeps the mean centre and
/// width, the largest height and the strongest method. Then a fallback door
/// open to the ceiling with found doors within `facing_reach` in front of it
/// and behind it (beyond half `merge_distance` along its normal) is dropped.
pub fn merge(doors: Vec<DoorFound>, p: &DoorParams) -> Vec<DoorFound> {
    let mut groups: Vec<Vec<DoorFound>> = Vec::new();
    for d in doors {
        let g = groups.iter_mut().find(|g| {
            let c = g[0].center;
            hdist(c, d.center) < p.merge_distance && (c[2] - d.center[2]).abs() < 0.5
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
                o != d && (o.center[2] - d.center[2]).abs() < 0.5 && dx.hypot(dy) <= p.facing_reach && t * sign >= p.merge_distance / 2.0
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
    use crate::walkable::WalkableParams;

    /// A wall at x ∈ [2.0, 2.2) from y = 0 to 6 (floor to 2.6 m) with a 0.9 m door at y ∈ [2.5, 3.4) up to 2.1 m; floor at z = 0.
    fn scene(g: &Grid, with_lintel: bool) -> HashSet<VoxelKey> {
        let mut s = HashSet::new();
        let n = |m: f64| (m / g.size).floor() as i32;
        for i in 0..n(4.0) {
            for j in 0..n(6.0) {
                s.insert((i, j, 0));
                s.insert((i, j, n(2.6)));
            }
        }
        for j in 0..n(6.0) {
            let y = (j as f64 + 0.5) * g.size;
            let in_door = (2.5..3.4).contains(&y);
            for k in 1..n(2.6) {
                let z = (k as f64 + 0.5) * g.size;
                if in_door && (z < 2.1 || !with_lintel) {
                    continue;
                }
                // Only the faces of the wall are scanned; the reveals of the opening too.
                for i in [n(2.0), n(2.2) - 1] {
                    s.insert((i, j, k));
                }
                let soffit = in_door && z >= 2.1 && z < 2.1 + g.size;
                if soffit || y < 2.5 + g.size || (y > 3.4 - g.size && y < 3.4 + g.size) {
                    for i in n(2.0)..n(2.2) {
                        s.insert((i, j, k));
                    }
                }
            }
        }
        s
    }

    fn walk() -> Vec<Sample> {
        (0..400).map(|i| Sample { t: i as f64 * 0.01, p: [0.2 + i as f64 * 0.009, 2.95, 1.35] }).collect()
    }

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

    #[test]
    fn a_walked_door_is_found_by_the_fallback_and_measured() {
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        let occ = Occupancy::new(scene(&g, true), &g, &wp);
        let p = DoorParams::default();
        let cs = fallback_crossings(&g, &occ, &walk(), &p, wp.seed_max);
        assert_eq!(cs.len(), 1, "{cs:?}");
        let d = measure(&g, &occ, &HashSet::new(), &cs[0], &p, wp.seed_max).unwrap();
        assert!((d.center[0] - 2.1).abs() < 0.2, "{d:?}");
        assert!((d.center[1] - 2.95).abs() < 0.08, "{d:?}");
        assert!((d.width - 0.9).abs() < 0.08, "{d:?}");
        assert!((d.height - 2.1).abs() < 0.1, "{d:?}");
        assert!(d.center[2].abs() < 0.05);
    }

    #[test]
    fn the_wall_beyond_a_fallback_jamb_must_lie_in_the_door_line() {
        // A door line along y = 0 (normal +x), opening x-half 0.5 m around x = 0
        // is along y here: centre (0, 0), jamb direction +y, half width 0.5.
        let g = Grid::new([-5.0, -5.0, 0.0], 0.05);
        let wp = WalkableParams::default();
        let p = DoorParams::default();
        let column = |s: &mut HashSet<VoxelKey>, x: f64, y: f64| {
            let k = g.key([x, y, 0.0]);
            for kk in 1..40 {
                s.insert((k.0, k.1, kk));
            }
        };
        // (a) A 10 cm wall in the door line beyond the jamb (x in -0.05..0.05, y from 0.5 on).
        let mut in_line = HashSet::new();
        let mut y = 0.5;
        while y < 1.5 {
            column(&mut in_line, -0.025, y);
            column(&mut in_line, 0.025, y);
            y += 0.05;
        }
        let occ = Occupancy::new(in_line, &g, &wp);
        let share = wall_beyond(&g, &occ, [0.0, 0.0], [0.0, 1.0], 0.5, 0, &p);
        assert!(share >= p.fallback_wall_share, "a wall in the line: {share}");
        // (b) A corridor's side wall beyond the "jamb", running across the
        // line (x -1..1), as thick as the probe is long (y 0.55..1.0): it fills
        // the line beyond the jamb, but both sides of it too.
        let mut across = HashSet::new();
        let mut x = -1.0;
        while x < 1.0 {
            let mut y = 0.575;
            while y < 1.0 {
                column(&mut across, x, y);
                y += 0.05;
            }
            x += 0.05;
        }
        let occ = Occupancy::new(across, &g, &wp);
        let share = wall_beyond(&g, &occ, [0.0, 0.0], [0.0, 1.0], 0.5, 0, &p);
        assert!(share < p.fallback_wall_share, "a side wall across the line: {share}");
        // (c) A corridor's side wall that ends at an opening beside the "door" (a door or a
        // glass pane facing another across the corridor): beyond the jamb only its end,
        // 0.3 m of wall and 0.1 m of frame (y 0.5..0.9), with the opening on one side
        // (x > 0) and the room behind it. Not a wall in the door line.
        let mut end = HashSet::new();
        let mut x = -1.0;
        while x < 0.0 {
            let mut y = 0.525;
            while y < 0.9 {
                column(&mut end, x + 0.025, y);
                y += 0.05;
            }
            x += 0.05;
        }
        let occ = Occupancy::new(end, &g, &wp);
        let share = wall_beyond(&g, &occ, [0.0, 0.0], [0.0, 1.0], 0.5, 0, &p);
        assert!(share < p.fallback_wall_share, "a side wall's end at an opening: {share}");
    }

    #[test]
    fn a_corridor_is_not_a_door() {
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        // A 1.2 m corridor 6 m long with a ceiling.
        let mut s = HashSet::new();
        for i in 0..120 {
            for j in 0..40 {
                s.insert((i, j, 0));
                s.insert((i, j, 52));
                if j < 4 || j >= 28 {
                    for k in 1..52 {
                        s.insert((i, j, k));
                    }
                }
            }
        }
        let occ = Occupancy::new(s, &g, &wp);
        let w: Vec<Sample> = (0..500).map(|i| Sample { t: i as f64 * 0.01, p: [0.5 + i as f64 * 0.01, 0.8, 1.35] }).collect();
        assert!(fallback_crossings(&g, &occ, &w, &DoorParams::default(), wp.seed_max).is_empty());
    }

    /// A corridor 8 m long with 1.25 m of free width (y 0.1..1.35) under a
    /// 2.6 m ceiling, crossed at x = 4.0 by a 5 cm partition with a 0.85 m
    /// door (y 0.3..1.15), up to 2.05 m or (no lintel) to the ceiling.
    fn partition_in_narrow_corridor(with_lintel: bool) -> HashSet<VoxelKey> {
        let mut s = HashSet::new();
        for i in 0..160 {
            for j in 0..30 {
                s.insert((i, j, 0));
                s.insert((i, j, 52));
                let y = (j as f64 + 0.5) * 0.05;
                let side_wall = !(0.1..1.35).contains(&y);
                let partition = i == 80 && !((0.3..1.15).contains(&y));
                for k in 1..52 {
                    let z = (k as f64 + 0.5) * 0.05;
                    let lintel = with_lintel && i == 80 && z >= 2.05;
                    if side_wall || partition || lintel {
                        s.insert((i, j, k));
                    }
                }
            }
        }
        s
    }

    #[test]
    fn a_partition_door_in_a_corridor_narrower_than_the_fallback_width_is_found_and_needs_its_lintel() {
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        let p = DoorParams::default();
        assert!(1.25 < p.fallback_max_width && 1.25 - 0.85 < p.fallback_widening, "the case this test is about");
        let w: Vec<Sample> = (0..700).map(|i| Sample { t: i as f64 * 0.01, p: [0.5 + i as f64 * 0.01, 0.72, 1.35] }).collect();
        let occ = Occupancy::new(partition_in_narrow_corridor(true), &g, &wp);
        let cs = fallback_crossings(&g, &occ, &w, &p, wp.seed_max);
        assert_eq!(cs.len(), 1, "{cs:?}");
        assert!((cs[0].at[0] - 4.0).abs() < 0.3 && cs[0].needs_lintel, "{cs:?}");
        let d = measure(&g, &occ, &HashSet::new(), &cs[0], &p, wp.seed_max).expect("a door with a lintel");
        assert!((d.width - 0.85).abs() < 0.08 && (d.height - 2.05).abs() < 0.1, "{d:?}");
        // Open up to the ceiling, the same stretch is the corridor between two openings as often: no door.
        let occ = Occupancy::new(partition_in_narrow_corridor(false), &g, &wp);
        let cs = fallback_crossings(&g, &occ, &w, &p, wp.seed_max);
        assert!(cs.iter().all(|c| measure(&g, &occ, &HashSet::new(), c, &p, wp.seed_max).is_none()), "{cs:?}");
    }

    #[test]
    fn an_around_crossing_between_side_walls_needs_a_lintel_or_a_wall_in_its_line() {
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        let p = DoorParams::default();
        let around = |at: [f64; 2]| Crossing { seq: (0, 1), at, scanner_z: 1.35, dir: [1.0, 0.0], method: Method::Around, needs_lintel: false };
        // A 1.25 m corridor open to its 2.6 m ceiling, wall sheets in both side walls.
        let corridor = partition_in_narrow_corridor(false).into_iter().filter(|k| k.0 != 80).collect::<HashSet<_>>();
        let sheets: HashSet<VoxelKey> = (0..160).flat_map(|i| (6..40).flat_map(move |k| [(i, 1, k), (i, 27, k)])).collect();
        let occ = Occupancy::new(corridor, &g, &wp);
        assert!(measure(&g, &occ, &sheets, &around([4.0, 0.72]), &p, wp.seed_max).is_none(), "a stretch of corridor");
        // A full-height opening in a wall across the walk: the wall lies in its line.
        let occ = Occupancy::new(scene(&g, false), &g, &wp);
        let n = |m: f64| (m / g.size).floor() as i32;
        let wall: HashSet<VoxelKey> =
            (0..n(6.0)).filter(|&j| !(2.5..3.4).contains(&((j as f64 + 0.5) * g.size))).flat_map(|j| (6..40).map(move |k| (n(2.1), j, k))).collect();
        let d = measure(&g, &occ, &wall, &around([2.1, 2.95]), &p, wp.seed_max).expect("a door open to the ceiling");
        assert!((d.width - 0.9).abs() < 0.08, "{d:?}");
    }

    #[test]
    fn a_gap_between_two_cabinets_is_not_a_door() {
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        // A room 4 × 6 m, ceiling 2.6 m; two 1.8 m high cabinets 0.3 m deep leave a 0.9 m gap at y 2.5..3.4.
        let mut s = HashSet::new();
        for i in 0..80 {
            for j in 0..120 {
                s.insert((i, j, 0));
                s.insert((i, j, 52));
                let y = (j as f64 + 0.5) * 0.05;
                if (40..46).contains(&i) && !(2.5..3.4).contains(&y) && (1.0..5.0).contains(&y) {
                    for k in 1..36 {
                        s.insert((i, j, k));
                    }
                }
            }
        }
        let occ = Occupancy::new(s, &g, &wp);
        assert!(fallback_crossings(&g, &occ, &walk(), &DoorParams::default(), wp.seed_max).is_empty());
    }

    #[test]
    fn candidate_runs_become_crossings_and_long_around_runs_are_dropped() {
        let g = Grid::new([0.0; 3], 0.05);
        let w = walk();
        let p = DoorParams::default();
        let mut cand = HashMap::new();
        for s in &w[190..215] {
            cand.insert(g.key(s.p), Method::Above);
        }
        let cs = crossings(&g, &w, &cand, &p);
        assert_eq!(cs.len(), 1);
        assert!((cs[0].dir[0] - 1.0).abs() < 1e-6);
        // 2.7 m of 'around' is a corridor.
        let long: HashMap<_, _> = w[50..350].iter().map(|s| (g.key(s.p), Method::Around)).collect();
        assert!(crossings(&g, &w, &long, &p).is_empty());
    }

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
