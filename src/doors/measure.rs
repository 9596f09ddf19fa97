//! Step 4: measure a passage into a door (thesis §4.3.4, §5.2.3). The wall
//! line through the passage ([`super::wall_line`], else across the walk),
//! the clear width between the jambs in the `measure.low..measure.high`
//! band, the clear height to the lintel, the floor level; then the tests
//! that tell a doorway from a stretch of corridor: a lintel below the
//! ceiling beside it, or a wall in the door line beyond both jambs and no
//! wall sheet along the walk.

use std::collections::HashSet;

use super::model::{Crossing, DoorFound, Method};
use super::params::DoorParams;
use super::probe::{TOP_FROM, ceiling_at, floor_under, free_run};
use super::wall_line::wall_direction;
use crate::geom::median;
use crate::grid::{Grid, VoxelKey};
use crate::walkable::{Occupancy, SeedParams};

/// Radius around the passage searched for its wall's sheet voxels, m: over
/// half a double door of 2.0 m, so the line reaches the wall beside both
/// jambs; wider, it takes in the walls beside a stair's vestibule and turns.
pub(super) const WALL_SHEET_RADIUS: f64 = 1.0;

/// Largest |cos| between the sheet's wall line and the walk for the line
/// to be used (about 45.6°, a little under the wall line's own 45° test);
/// a line more along the walk is a side wall, and the line across the
/// walk is used instead.
const WALL_ACROSS_COS: f64 = 0.7;

/// Farthest along the walk the passage's origin moves to where the walk
/// meets the wall line, m: a line fitted off the door frame (a thick
/// wall's far face, a reveal) cannot move the measure out of the doorway.
const WALL_MEET_MAX: f64 = 0.5;

/// Reach of the jamb search along the wall line from the origin, as a
/// factor of `max_width`: beyond the widest door, so an opening too wide
/// is measured as such (and rejected) instead of its layers being skipped.
const JAMB_REACH: f64 = 1.5;

/// Fewest voxel layers of the measurement band with both jambs found: a
/// median over fewer is not a width.
const MIN_WIDTH_LAYERS: usize = 3;

/// Voxels added to the median free width: the free runs stop on entering
/// a jamb's voxel, short of the jamb's face inside it, so they
/// under-measure the clear width (half a voxel in all, set by hand).
const WIDTH_VOXEL_CORRECTION: f64 = 0.5;

/// Positions along the opening where its clear height is probed, as
/// shares of its width from the centre: its middle half, clear of the
/// reveals and of a leaf's edge.
const HEIGHT_PROBES: [f64; 3] = [-0.25, 0.0, 0.25];


/// Highest an opening's top is sought above the floor, m: over a tall
/// storey's ceiling; a column open higher has no top.
const LINTEL_TO: f64 = 4.0;

/// Height band above the floor where wall sheet alongside the walk is
/// sought, m: over skirting and the floor's sheet noise, up to a door's
/// height.
const ALONGSIDE_LOW: f64 = 0.3;
/// Upper end of the alongside band, m (see [`ALONGSIDE_LOW`]).
const ALONGSIDE_HIGH: f64 = 2.0;

/// Positions along the walk, m from the door centre, where sheet alongside
/// the walk is sought: a corridor's side wall is at all of them, a wall's
/// end (a real jamb, a wall 0.1–0.3 m thick) only near the centre.
const ALONGSIDE_AT: [f64; 5] = [-0.6, -0.3, 0.0, 0.3, 0.6];

/// Fewest [`ALONGSIDE_AT`] positions with sheet for a wall along the walk:
/// one miss allowed (a gap in the sheet, an opening in the side wall).
const ALONGSIDE_MIN_HITS: usize = 4;

/// How far inside the jamb the alongside search starts, m: the jamb is a
/// voxel-quantised free run, and a side wall's sheet may lie at its face.
const ALONGSIDE_INSIDE: f64 = 0.15;

/// How far beyond the jamb the alongside search goes, m: a side wall's
/// sheet lies in its middle, up to half the thickest wall (0.2 m) and a
/// few voxels past its face.
const ALONGSIDE_BEYOND: f64 = 0.4;

/// Step of the alongside search across the walk, in voxels: half a voxel,
/// so no sheet voxel is stepped over.
const ALONGSIDE_STEP: f64 = 0.5;

/// Height band above the floor where the wall beyond a jamb is sought, m:
/// over desks and low cabinets beside a door, under its lintel (a door is
/// 2.0 m high or more); the wall beside a door fills it.
const BEYOND_LOW: f64 = 1.0;
/// Upper end of the beyond band, m (see [`BEYOND_LOW`]).
const BEYOND_HIGH: f64 = 1.8;

/// Where beyond the jamb the wall probe starts, m: past the jamb's own
/// reveal and the door frame's casing.
const BEYOND_FROM: f64 = 0.1;

/// How far beyond `fallback.plane_band` the free side of the door line is
/// probed, m: past the wall's own faces and their noise (about three
/// voxels of 7 cm).
const FREE_SIDE_MARGIN: f64 = 0.2;

/// Where beside a jamb its wall's end is probed, m beyond the jamb along
/// the door line: past a leaf standing at the jamb (4 cm and a voxel), inside
/// the end of any wall 0.1 m thick or more.
const JAMB_END_AT: [f64; 2] = [0.1, 0.2];

/// How far in front of and behind the door line the space beside a wall's
/// end is probed, m: past half the thickest wall (0.3 m) and a voxel, and
/// past half a door frame as deep as a short passage (the real apartment's
/// room 10: 0.75 m from the corridor to the room, which 0.4 m left inside).
const JAMB_FREE_AT: f64 = 0.5;

/// Is the jamb at `half` metres from `centre` along `dir` the end of a wall
/// in the door line? Then just beyond it, in front of and behind the line
/// (`JAMB_FREE_AT` along `normal`), the floor is free 1.0–1.8 m up, as
/// the walk's space on one side and the room's on the other are. A
/// "jamb" that is a corridor's side wall running along the walk (a false
/// door across a corridor, ending on its walls) has that wall on at least
/// one side.
fn jamb_is_wall_end(grid: &Grid, occ: &Occupancy, centre: [f64; 2], dir: [f64; 2], normal: [f64; 2], half: f64, fk: i32) -> bool {
    let (klo, khi) = (fk + grid.voxels(BEYOND_LOW), fk + grid.voxels(BEYOND_HIGH));
    let free = |q: [f64; 2]| {
        let key = grid.key([q[0], q[1], 0.0]);
        !(klo..=khi).any(|k| occ.occupied((key.0, key.1, k)))
    };
    JAMB_END_AT.iter().any(|&s| {
        let j = [centre[0] + dir[0] * (half + s), centre[1] + dir[1] * (half + s)];
        [1.0, -1.0].iter().all(|&side| free([j[0] + normal[0] * side * JAMB_FREE_AT, j[1] + normal[1] * side * JAMB_FREE_AT]))
    })
}

/// Measure a passage (step 4). `None` when the opening is not door-sized.
pub fn measure(grid: &Grid, occ: &Occupancy, wall: &HashSet<VoxelKey>, c: &Crossing, p: &DoorParams, seed: &SeedParams) -> Option<DoorFound> {
    let fk = floor_under(grid, occ, c.at, c.scanner_z, seed).or(c.floor_k)?;
    let floor_z = grid.center((0, 0, fk))[2];
    // The wall line: from the wall sheet when it is there and crosses the walk, else across the walk.
    let across_walk = [-c.dir[1], c.dir[0]];
    let line = c.face.map(|f| (f.dir, f.point)).or_else(|| wall_direction(grid, wall, c.at, c.scanner_z, WALL_SHEET_RADIUS, c.dir));
    let (u, origin) = match line {
        Some((u, m)) if (u[0] * c.dir[0] + u[1] * c.dir[1]).abs() < WALL_ACROSS_COS => {
            // Where the walk meets that line.
            let n = [-u[1], u[0]];
            let t = ((m[0] - c.at[0]) * n[0] + (m[1] - c.at[1]) * n[1]) / (c.dir[0] * n[0] + c.dir[1] * n[1]);
            let t = t.clamp(-WALL_MEET_MAX, WALL_MEET_MAX);
            (u, [c.at[0] + c.dir[0] * t, c.at[1] + c.dir[1] * t])
        }
        _ => (across_walk, c.at),
    };
    let normal = [-u[1], u[0]];
    // Clear width: median over the band of the jamb-to-jamb distance, along u.
    let (klo, khi) = (fk + grid.voxels(p.measure.low), fk + grid.voxels(p.measure.high));
    let reach = p.max_width * JAMB_REACH;
    let mut widths = Vec::new();
    let mut mids = Vec::new();
    // Under a ceiling step the door line is the head's face, and the jambs
    // are the sides of the passage under the lower ceiling behind it: the
    // runs are taken up to `fallback.lintel_probe` behind the face too (where
    // the lower ceiling is probed), the nearest jamb counting.
    let behind: Vec<[f64; 2]> = match c.face {
        Some(f) => (0..=grid.voxels(p.fallback.lintel_probe))
            .map(|i| [origin[0] + f.low_side[0] * i as f64 * grid.size, origin[1] + f.low_side[1] * i as f64 * grid.size])
            .collect(),
        None => vec![origin],
    };
    let run = |d: [f64; 2], k: i32| behind.iter().map(|&o| free_run(grid, occ, o, d, k, reach)).fold(f64::INFINITY, f64::min);
    for k in klo..=khi {
        let l = run(u, k);
        let r = run([-u[0], -u[1]], k);
        if l < reach && r < reach {
            widths.push(l + r);
            mids.push((l - r) / 2.0);
        }
    }
    if widths.len() < MIN_WIDTH_LAYERS {
        return None;
    }
    let width = median(&mut widths).unwrap_or(f64::NAN) + grid.size * WIDTH_VOXEL_CORRECTION;
    let shift = median(&mut mids).unwrap_or(f64::NAN);
    if width < p.min_width || width > p.max_width {
        return None;
    }
    let centre = [origin[0] + u[0] * shift, origin[1] + u[1] * shift];
    // Clear height: lowest occupied voxel over the middle of the opening, from `TOP_FROM` up.
    // Under a ceiling step, a voxel behind the face: the head's underside.
    let under = c.face.map_or([0.0; 2], |f| [f.low_side[0] * grid.size, f.low_side[1] * grid.size]);
    let mut heights = Vec::new();
    for f in HEIGHT_PROBES {
        let q = [centre[0] + u[0] * f * width + under[0], centre[1] + u[1] * f * width + under[1]];
        let key = grid.key([q[0], q[1], 0.0]);
        if let Some(k) = (fk + grid.voxels(TOP_FROM)..=fk + grid.voxels(LINTEL_TO)).find(|&k| occ.occupied((key.0, key.1, k))) {
            heights.push(grid.z_bottom(k) - floor_z);
        }
    }
    if heights.is_empty() {
        return None;
    }
    let height = median(&mut heights).unwrap_or(f64::NAN);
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
        // The opening's top is a lintel when it is at least `fallback.lintel`
        // below the ceiling beside it (or no ceiling is seen there).
        let (ceiling, higher) = ceiling_beside(grid, occ, centre, normal, fk, p.fallback.lintel_probe);
        if ceiling.is_none() && c.method == Method::Fallback {
            return None;
        }
        let beyond = [1.0, -1.0].map(|sign| wall_beyond(grid, occ, centre, [u[0] * sign, u[1] * sign], width / 2.0, fk, p));
        let in_wall = beyond.iter().all(|&share| share >= p.fallback.wall_share);
        // Under a ceiling step, the head is the lower ceiling's edge,
        // `fallback.step_rise` below the higher ceiling: a lintel on one side,
        // over a passage no wider than the fallback's narrow one.
        let step_head = c.face.is_some() && width <= p.fallback.max_width && higher.is_some_and(|h| height <= h - p.fallback.step_rise);
        let lintel = step_head || ceiling.is_none_or(|ceiling| height <= ceiling - p.fallback.lintel);
        let any_alongside = alongside(1.0) || alongside(-1.0);
        tracing::debug!(
            "{} door at {centre:?}: width {width:.2}, height {height:.2} (ceiling beside {:?}), lintel {lintel}, in wall {in_wall} ({:.2}, {:.2}), sheet alongside {any_alongside}",
            c.method.as_str(),
            ceiling,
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
        // Open to the ceiling: both jambs must be ends of a wall (no false
        // door across a corridor, ending on its side walls).
        if !lintel && ![1.0, -1.0].iter().all(|&sign| jamb_is_wall_end(grid, occ, centre, [u[0] * sign, u[1] * sign], normal, width / 2.0, fk)) {
            tracing::debug!("{} door at {centre:?}: a jamb is no wall's end", c.method.as_str());
            return None;
        }
        open_fallback = c.method == Method::Fallback && !lintel;
        // Found by the fallback as a narrow stretch of the walk, open to the
        // ceiling, it is no wider than the fallback's narrow: a wider opening
        // measured there is a room the walk crossed, not a doorway.
        if open_fallback && width > p.fallback.max_width {
            return None;
        }
    }
    Some(DoorFound { center: [centre[0], centre[1], floor_z], normal, width, height, method: c.method, crossings: 1, open_fallback })
}

/// Does a wall sheet run along the walk beside the opening (on side
/// `side`, from 0.15 m inside to 0.4 m beyond the jamb at `half` metres,
/// at 4 of 5 positions from 0.6 m before to 0.6 m after the centre)? Then the
/// "jamb" is a corridor wall seen along its length, not a wall's end.
fn wall_alongside(grid: &Grid, wall: &HashSet<VoxelKey>, centre: [f64; 2], dir: [f64; 2], side: [f64; 2], half: f64, fk: i32) -> bool {
    let (klo, khi) = (fk + grid.voxels(ALONGSIDE_LOW), fk + grid.voxels(ALONGSIDE_HIGH));
    let hits = ALONGSIDE_AT
        .iter()
        .filter(|&&t| {
            let mut s = half - ALONGSIDE_INSIDE;
            while s <= half + ALONGSIDE_BEYOND {
                let q = [centre[0] + dir[0] * t + side[0] * s, centre[1] + dir[1] * t + side[1] * s];
                let key = grid.key([q[0], q[1], 0.0]);
                if (klo..=khi).any(|k| wall.contains(&(key.0, key.1, k))) {
                    return true;
                }
                s += grid.size * ALONGSIDE_STEP;
            }
            false
        })
        .count();
    hits >= ALONGSIDE_MIN_HITS
}

/// Share of the positions from 0.1 m to `fallback.wall_probe` beyond a jamb
/// (at `half` metres from the door centre along `dir`) where a wall lies in
/// the door line: something stands 1.0–1.8 m above the floor within
/// `fallback.plane_band` of the line, and on at least one side, 0.2 m beyond
/// that band, nothing does. A wall continuing beyond the jamb shows its faces
/// there; a corridor's side wall, which a false door across the corridor
/// ends on, runs across the door line and fills both sides; a corridor wall
/// seen end-on has a room or the outside behind it.
fn wall_beyond(grid: &Grid, occ: &Occupancy, centre: [f64; 2], dir: [f64; 2], half: f64, fk: i32, p: &DoorParams) -> f64 {
    let n = [-dir[1], dir[0]];
    let (klo, khi) = (fk + grid.voxels(BEYOND_LOW), fk + grid.voxels(BEYOND_HIGH));
    let steps = ((p.fallback.wall_probe - BEYOND_FROM) / grid.size).ceil().max(1.0) as usize;
    let band = (p.fallback.plane_band / grid.size).ceil() as i32;
    let occupied_at = |s: f64, o: f64| {
        let key = grid.key([centre[0] + dir[0] * s + n[0] * o, centre[1] + dir[1] * s + n[1] * o, 0.0]);
        (klo..=khi).any(|k| occ.occupied((key.0, key.1, k)))
    };
    let free_side = p.fallback.plane_band + FREE_SIDE_MARGIN;
    let hit = (0..steps)
        .filter(|&st| {
            let s = half + BEYOND_FROM + st as f64 * grid.size;
            let in_line = (-band..=band).any(|o| occupied_at(s, o as f64 * grid.size));
            in_line && (!occupied_at(s, free_side) || !occupied_at(s, -free_side))
        })
        .count();
    hit as f64 / steps as f64
}

/// The lower and the higher of the two ceiling heights (above floor layer
/// `fk`) at `probe` metres on either side of a door centre along its normal
/// ([`ceiling_at`]); the one seen when only one is.
fn ceiling_beside(grid: &Grid, occ: &Occupancy, centre: [f64; 2], normal: [f64; 2], fk: i32, probe: f64) -> (Option<f64>, Option<f64>) {
    let side = |sign: f64| ceiling_at(grid, occ, [centre[0] + normal[0] * sign * probe, centre[1] + normal[1] * sign * probe], fk);
    match (side(1.0), side(-1.0)) {
        (Some(a), Some(b)) => (Some(a.min(b)), Some(a.max(b))),
        (a, b) => (a.or(b), a.or(b)),
    }
}

#[cfg(test)]
mod test {
    use super::*;

    use crate::doors::fixtures::{partition_in_narrow_corridor, scene, scene_with_door};
    use crate::walkable::WalkableParams;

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
        assert!(share >= p.fallback.wall_share, "a wall in the line: {share}");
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
        assert!(share < p.fallback.wall_share, "a side wall across the line: {share}");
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
        assert!(share < p.fallback.wall_share, "a side wall's end at an opening: {share}");
    }

    #[test]
    fn a_jamb_is_a_walls_end_not_a_corridor_wall_along_the_walk() {
        // The door line along y through (0, 0), the walk along x; jambs at y = ±0.8.
        let g = Grid::new([-5.0, -5.0, 0.0], 0.05);
        let wp = WalkableParams::default();
        let column = |s: &mut HashSet<VoxelKey>, x: f64, y: f64| {
            let k = g.key([x, y, 0.0]);
            for kk in 1..40 {
                s.insert((k.0, k.1, kk));
            }
        };
        let fill = |s: &mut HashSet<VoxelKey>, x: (f64, f64), y: (f64, f64)| {
            let mut a = x.0;
            while a < x.1 {
                let mut b = y.0;
                while b < y.1 {
                    column(s, a, b);
                    b += 0.05;
                }
                a += 0.05;
            }
        };
        // (a) a 15 cm wall in the door line from the jamb on: its end
        let mut end = HashSet::new();
        fill(&mut end, (-0.075, 0.075), (0.8, 2.0));
        let occ = Occupancy::new(end, &g, &wp);
        assert!(jamb_is_wall_end(&g, &occ, [0.0, 0.0], [0.0, 1.0], [1.0, 0.0], 0.8, 0));
        // (b) a corridor's side wall along the walk (x -1..1), with an opening
        // in it on one side of the line (x 0.05..1.0: a door across the corridor)
        let mut side = HashSet::new();
        fill(&mut side, (-1.0, 0.05), (-0.95, -0.8));
        let occ = Occupancy::new(side, &g, &wp);
        assert!(!jamb_is_wall_end(&g, &occ, [0.0, 0.0], [0.0, -1.0], [1.0, 0.0], 0.8, 0));
        // (c) only the space beside the jamb is tested (wall_beyond tests the wall): nothing there passes
        let occ = Occupancy::new(HashSet::new(), &g, &wp);
        assert!(jamb_is_wall_end(&g, &occ, [0.0, 0.0], [0.0, 1.0], [1.0, 0.0], 0.8, 0));
    }

    #[test]
    fn a_point_floating_in_a_doorway_is_not_its_floor() {
        // The door of `scene` with a mixed pixel (a return between the frame and
        // the room behind) floating 1.0 m up where the walk passes, 0.35 m under
        // the scanner: the floor is still the floor, 1.35 m under it.
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        let p = DoorParams::default();
        let mut voxels = scene(&g, true);
        let floater = g.key([2.1, 2.95, 1.0]);
        voxels.insert(floater);
        let occ = Occupancy::new(voxels, &g, &wp);
        assert!(occ.is_top(floater), "the floater is the top of its column below the scanner");
        let c = Crossing { seq: (0, 1), at: [2.1, 2.95], scanner_z: 1.35, dir: [1.0, 0.0], method: Method::Fallback, needs_lintel: false, floor_k: None, face: None };
        let d = measure(&g, &occ, &HashSet::new(), &c, &p, &wp.seed).expect("the door");
        assert!(d.center[2].abs() < 0.05, "on the floor, not on the floater: {d:?}");
        assert!((d.height - 2.1).abs() < 0.1, "{d:?}");
    }

    #[test]
    fn a_double_door_of_two_metres_is_a_door() {
        // The wall of `scene` with a 1.95 m opening (y 2.0..3.95) under a lintel, walked through at y = 2.95.
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        let p = DoorParams::default();
        let occ = Occupancy::new(scene_with_door(&g, true, (2.0, 3.95)), &g, &wp);
        let n = |m: f64| (m / g.size).floor() as i32;
        let wall: HashSet<VoxelKey> =
            (0..n(6.0)).filter(|&j| !(2.0..3.95).contains(&((j as f64 + 0.5) * g.size))).flat_map(|j| (6..50).map(move |k| (n(2.1), j, k))).collect();
        let c = Crossing { seq: (0, 1), at: [2.1, 2.95], scanner_z: 1.35, dir: [1.0, 0.0], method: Method::Both, needs_lintel: false, floor_k: None, face: None };
        let d = measure(&g, &occ, &wall, &c, &p, &wp.seed).expect("a double door");
        assert!((d.width - 1.95).abs() < 0.08, "{d:?}");
        assert!((d.height - 2.1).abs() < 0.08, "{d:?}");
    }

    #[test]
    fn a_fallback_opening_to_the_ceiling_wider_than_the_fallbacks_narrow_is_no_door() {
        // A 1.9 m opening (y 2.0..3.9) in the wall of `scene`, found by the fallback.
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        let p = DoorParams::default();
        let c = Crossing { seq: (0, 1), at: [2.1, 2.95], scanner_z: 1.35, dir: [1.0, 0.0], method: Method::Fallback, needs_lintel: false, floor_k: None, face: None };
        let open = Occupancy::new(scene_with_door(&g, false, (2.0, 3.9)), &g, &wp);
        assert!(measure(&g, &open, &HashSet::new(), &c, &p, &wp.seed).is_none(), "open to the ceiling, wider than fallback.max_width");
        // under a lintel it is a (double) door
        let lintel = Occupancy::new(scene_with_door(&g, true, (2.0, 3.9)), &g, &wp);
        let d = measure(&g, &lintel, &HashSet::new(), &c, &p, &wp.seed).expect("a door under a lintel");
        assert!((d.width - 1.9).abs() < 0.08, "{d:?}");
        // as wide as the fallback's narrow and open to the ceiling, it stays a door
        let narrow = Occupancy::new(scene_with_door(&g, false, (2.4, 3.5)), &g, &wp);
        assert!(measure(&g, &narrow, &HashSet::new(), &c, &p, &wp.seed).is_some_and(|d| d.open_fallback));
    }

    #[test]
    fn an_around_crossing_between_side_walls_needs_a_lintel_or_a_wall_in_its_line() {
        let g = Grid::new([0.0; 3], 0.05);
        let wp = WalkableParams::default();
        let p = DoorParams::default();
        let around = |at: [f64; 2]| Crossing { seq: (0, 1), at, scanner_z: 1.35, dir: [1.0, 0.0], method: Method::Around, needs_lintel: false, floor_k: None, face: None };
        // A 1.25 m corridor open to its 2.6 m ceiling, wall sheets in both side walls.
        let corridor = partition_in_narrow_corridor(false).into_iter().filter(|k| k.0 != 80).collect::<HashSet<_>>();
        let sheets: HashSet<VoxelKey> = (0..160).flat_map(|i| (6..40).flat_map(move |k| [(i, 1, k), (i, 27, k)])).collect();
        let occ = Occupancy::new(corridor, &g, &wp);
        assert!(measure(&g, &occ, &sheets, &around([4.0, 0.72]), &p, &wp.seed).is_none(), "a stretch of corridor");
        // A full-height opening in a wall across the walk: the wall lies in its line.
        let occ = Occupancy::new(scene(&g, false), &g, &wp);
        let n = |m: f64| (m / g.size).floor() as i32;
        let wall: HashSet<VoxelKey> =
            (0..n(6.0)).filter(|&j| !(2.5..3.4).contains(&((j as f64 + 0.5) * g.size))).flat_map(|j| (6..40).map(move |k| (n(2.1), j, k))).collect();
        let d = measure(&g, &occ, &wall, &around([2.1, 2.95]), &p, &wp.seed).expect("a door open to the ceiling");
        assert!((d.width - 0.9).abs() < 0.08, "{d:?}");
    }
}
