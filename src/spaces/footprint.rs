//! Footprints that reach the walls: the floor under furniture and along the
//! walls added to each space (beyond the thesis, whose α-shape covers only
//! where the floor was seen, §4.3.3, §7.4).
//!
//! # Method
//! A space's walkable voxels stop short of its walls: furniture hides the
//! floor under it, and the floor next to a wall is often not "free above"
//! (skirting, radiators, the wall's own noise). Its footprint is grown from
//! those voxels, all spaces of one floor level at once (breadth first, so
//! each cell goes to the nearest space), over columns that are *inside* (some
//! point was seen between just under the floor and `inside_high` above it: the
//! floor, a table, a cabinet, the ceiling) and not a *wall* (at least `wall_fill` of the
//! voxels from `wall_low` to `wall_high` above the floor occupied: a wall or a
//! full-height cabinet, which stop the growth), for at most `fill_distance`.
//! A *raised* column (its lowest point a top `raised_low`–`raised_high` above
//! the floor, no floor seen under it, two of its neighbours alike: a window
//! sill, a cabinet's top) is not
//! taken by the growth: whether it stands in the room or in a window bay
//! beyond the wall line, its column does not say.
//! Barrier columns (door frames, cut leaks), wall-sheet columns (a wall seen
//! too sparsely for the wall test: the sill under a glass pane) and other
//! spaces' columns are never taken, and stairs and ramps keep their own cells; the growth of a
//! level never enters the columns of a stair or ramp that reaches it, nor
//! those of one over or under it within `inside_high` (the floor under a
//! stair's upper flight and the void over its lower flight belong to the
//! stairwell: the void's columns see the roof, so they pass the inside test,
//! and a rail is too low for the wall test). Walls' interiors and the outside
//! have no points, so they stop the growth too.
//!
//! # Reaching the walls ([`snap_to_walls`])
//! Where the scan showed little floor (a sparse far side of a room, a row of
//! desks along a wall) the growth stops `fill_distance` short of the wall, and
//! raising that limit lets it run on through openings and into stairwells.
//! So each space is then pushed out to its walls along the level's wall
//! directions (the angle its footprints' minimum rotated rectangles agree on,
//! weighted by how rectangular they are: rooms' walls): a ray
//! from each footprint column outwards along ±u, ±v over free columns takes
//! them all when, within `snap_steps`, it ends on a *wall* column (or on the
//! space's own footprint again); it takes nothing when it meets anything else:
//! the outside or a wall's hollow (more than `snap_gap` columns in a row with
//! no points: a sparse scan leaves holes of a few), another space, a barrier
//! (a door, a cut leak) or a stair. A ray crosses raised columns (the floor
//! under a cabinet against a wall) but never starts from one (a ray along a
//! sill would take its bay to the bay's end walls). An *empty* column is
//! an unseen one where not even a moving object was seen: the empty columns right
//! before the wall a ray ends on are the wall's hollow (a reveal, a shaft's gap)
//! and not taken, and a ray that would take more than `snap_unseen_share` empty
//! columns takes nothing (it runs through a closed shaft or cupboard, of which a
//! few points of its top or walls were seen). A ray through an opening therefore takes
//! nothing unless a wall closes it within reach, and a space's outline is
//! filled out to the straight line of the wall it faces. Further passes cast
//! from the columns the last one added (`snap_passes`): a strip filled along
//! one wall reaches into the corners beside it.

use std::collections::{HashMap, HashSet, VecDeque};

use crate::grid::VoxelKey;

/// What one space brings to [`fill_footprints`].
#[derive(Debug, Clone)]
pub struct SpaceCells {
    /// Space id.
    pub id: i64,
    /// Its walkable voxels.
    pub cells: Vec<VoxelKey>,
    /// A stair or ramp: keeps its own cells, takes none.
    pub keep: bool,
}

/// Heights of the wall test, in voxels above the floor layer, and the limits of the growth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FillRule {
    /// Lowest layer of the wall test above the floor.
    pub wall_low: i32,
    /// Highest layer of the wall test (and of the inside test) above the floor.
    pub wall_high: i32,
    /// Share of the layers `wall_low..=wall_high` that makes a column a wall.
    pub wall_fill: f64,
    /// Highest layer above the floor of the inside test.
    pub inside_high: i32,
    /// Lowest layer above the floor of a raised column's lowest point (a sill's top).
    pub raised_low: i32,
    /// Highest layer above the floor of a raised column's lowest point.
    pub raised_high: i32,
    /// Farthest a cell may be from the space's own voxels, in steps (voxels).
    pub max_steps: u32,
    /// Floors within this many layers are one level and compete for cells.
    pub level_gap: i32,
    /// Longest ray of [`snap_to_walls`], in steps (voxels); 0 turns it off.
    pub snap_steps: u32,
    /// Most unseen columns in a row a ray of [`snap_to_walls`] crosses.
    pub snap_gap: u32,
    /// Largest share of empty columns among those a ray of [`snap_to_walls`] takes.
    pub snap_unseen_share: f64,
    /// Passes of [`snap_to_walls`] (each casts from what the last one added).
    pub snap_passes: u32,
}

impl FillRule {
    /// The layers of the inside test over a floor at layer `kf`: from just under the
    /// floor up to `inside_high`.
    fn inside_layers(&self, kf: i32) -> std::ops::RangeInclusive<i32> {
        kf - 2..=kf + self.inside_high
    }
}

/// The grown footprint of every space that is not `keep`: space id → its
/// columns (its own and the added ones), each once.
///
/// `moving` are the moving-object voxels left out of `occupied`: a column that
/// holds one was seen, though not as standing there, so it is no hollow
/// ([`snap_to_walls`]).
///
/// `walls` are the wall-sheet voxels: neither the growth nor [`snap_to_walls`]
/// crosses them (a wall seen too sparsely to pass the wall test, such as the
/// sill under a glass pane, is still a wall).
pub fn fill_footprints(
    occupied: &HashSet<VoxelKey>,
    moving: &HashSet<VoxelKey>,
    spaces: &[SpaceCells],
    barriers: &HashSet<VoxelKey>,
    walls: &HashSet<VoxelKey>,
    rule: &FillRule,
) -> HashMap<i64, Vec<(i32, i32)>> {
    // Floor layer of each space: the median height of its voxels.
    let floor_k: HashMap<i64, i32> = spaces
        .iter()
        .filter(|s| !s.cells.is_empty())
        .map(|s| {
            let mut ks: Vec<i32> = s.cells.iter().map(|c| c.2).collect();
            ks.sort_unstable();
            (s.id, ks[ks.len() / 2])
        })
        .collect();
    // Levels: floors chained within level_gap layers.
    let mut by_k: Vec<(i32, i64)> = spaces.iter().filter(|s| !s.keep).filter_map(|s| floor_k.get(&s.id).map(|&k| (k, s.id))).collect();
    by_k.sort_unstable();
    let mut level: HashMap<i64, usize> = HashMap::new();
    let mut n = 0;
    for (w, &(k, id)) in by_k.iter().enumerate() {
        if w > 0 && k - by_k[w - 1].0 > rule.level_gap {
            n += 1;
        }
        level.insert(id, n);
    }
    let mut out: HashMap<i64, Vec<(i32, i32)>> = HashMap::new();
    for l in 0..=n {
        let members: Vec<&SpaceCells> = spaces.iter().filter(|s| level.get(&s.id) == Some(&l)).collect();
        let Some(&(klo, khi)) = members
            .iter()
            .map(|s| floor_k[&s.id])
            .fold(None, |acc: Option<(i32, i32)>, k| Some(acc.map_or((k, k), |(a, b)| (a.min(k), b.max(k)))))
            .as_ref()
        else {
            continue;
        };
        // Columns nobody of this level may take: stairs and ramps within the storey, barriers at this level.
        let band = (klo - rule.level_gap, khi + rule.wall_high);
        let mut taken: HashMap<(i32, i32), i64> = HashMap::new();
        for s in spaces.iter().filter(|s| s.keep) {
            for c in s.cells.iter().filter(|c| c.2 >= band.0 && c.2 <= band.1) {
                taken.insert((c.0, c.1), s.id);
            }
        }
        for b in barriers.iter().filter(|b| b.2 >= klo - rule.level_gap && b.2 <= khi + rule.level_gap) {
            taken.insert((b.0, b.1), -1);
        }
        // A stair or ramp that reaches this level blocks the growth under all of it: the floor
        // under its upper flight is the stairwell's, not the landing's (its own voxels there lie
        // above the band). A space's own walkable voxels there stay its own.
        let blocked: HashSet<(i32, i32)> = spaces
            .iter()
            .filter(|s| s.keep && reaches_level(s, klo - rule.level_gap, khi + rule.level_gap))
            .flat_map(|s| s.cells.iter().map(|c| (c.0, c.1)))
            .collect();
        // A stair or ramp over this level or under it, within a storey's height (the upper flight
        // of a stair that starts at its landing; the lower flight seen through the stairwell's
        // void): the floor under it and the void over it are the stairwell's too.
        let overhead: HashSet<(i32, i32)> = spaces
            .iter()
            .filter(|s| s.keep)
            .flat_map(|s| {
                s.cells
                    .iter()
                    .filter(|c| {
                        (c.2 > khi + rule.level_gap && c.2 <= khi + rule.inside_high) || (c.2 < klo - rule.level_gap && c.2 >= klo - rule.inside_high)
                    })
                    .map(|c| (c.0, c.1))
            })
            .collect();
        let blocked: HashSet<(i32, i32)> = blocked.union(&overhead).copied().collect();
        // The level's wall sheets as columns: a wall seen too sparsely to pass the wall
        // test (a sill under a glass pane, a far wall) still stops the growth and the rays.
        let sheets: HashSet<(i32, i32)> =
            walls.iter().filter(|w| w.2 >= klo + rule.wall_low && w.2 <= khi + rule.wall_high).map(|w| (w.0, w.1)).collect();
        // Breadth first from every space of the level at once.
        let mut queue: VecDeque<((i32, i32), i64, i32, u32)> = VecDeque::new();
        for s in &members {
            let kf = floor_k[&s.id];
            for c in &s.cells {
                if let std::collections::hash_map::Entry::Vacant(e) = taken.entry((c.0, c.1)) {
                    e.insert(s.id);
                    queue.push_back(((c.0, c.1), s.id, kf, 0));
                }
            }
        }
        while let Some(((i, j), id, kf, d)) = queue.pop_front() {
            if d >= rule.max_steps {
                continue;
            }
            for (di, dj) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let c = (i + di, j + dj);
                if taken.contains_key(&c) || blocked.contains(&c) || sheets.contains(&c) || !fillable(occupied, c, kf, rule) {
                    continue;
                }
                taken.insert(c, id);
                queue.push_back((c, id, kf, d + 1));
            }
        }
        // Each space's grown columns and the level's wall directions.
        if rule.snap_steps > 0 {
            let mut grown: HashMap<i64, Vec<(i32, i32)>> = HashMap::new();
            for (&c, &id) in &taken {
                grown.entry(id).or_default().push(c);
            }
            let footprints: Vec<Vec<(i32, i32)>> = members.iter().map(|s| grown.remove(&s.id).unwrap_or_default()).collect();
            if let Some(axes) = level_axes(&footprints) {
                let scene = Obstacles { occupied, moving, blocked: &blocked, sheets: &sheets };
                for (s, own) in members.iter().zip(footprints) {
                    snap_to_walls(&scene, &mut taken, s.id, floor_k[&s.id], own, axes, rule);
                }
            }
        }
        for s in &members {
            out.insert(s.id, Vec::new());
        }
        let mut cells: Vec<((i32, i32), i64)> = taken.into_iter().filter(|(_, id)| level.get(id) == Some(&l)).collect();
        cells.sort_unstable();
        for (c, id) in cells {
            out.get_mut(&id).expect("member").push(c);
        }
    }
    out
}

/// What a ray of [`snap_to_walls`] finds in a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Column {
    /// The space's own footprint.
    Own,
    /// Inside and not a wall, nobody's yet: the ray goes on.
    Free,
    /// A wall (or full-height furniture): the ray ends and takes what it crossed.
    Wall,
    /// Nothing seen: a hole in a sparse scan (the ray goes on over up to `snap_gap`
    /// of them in a row), a wall's hollow or the outside (more). `empty` when not even
    /// a moving object was seen there (what the hollow and share rules count).
    Unseen { empty: bool },
    /// Another space, a barrier or a stair: the ray takes nothing.
    Stop,
}

/// What [`snap_to_walls`] casts its rays against, besides the footprints.
#[derive(Debug, Clone, Copy)]
pub struct Obstacles<'a> {
    /// Occupied voxels (the wall and inside tests).
    pub occupied: &'a HashSet<VoxelKey>,
    /// Moving-object voxels: a column that holds one is unseen but not empty.
    pub moving: &'a HashSet<VoxelKey>,
    /// Columns no ray crosses and no ray ends on: stairs and ramps of the level.
    pub blocked: &'a HashSet<(i32, i32)>,
    /// Wall-sheet columns of the level: a wall, however sparsely it was seen.
    pub sheets: &'a HashSet<(i32, i32)>,
}

/// Pushes space `id`'s footprint `own` (its columns in `taken`) out to its walls
/// along the level's wall directions `(u, v)` (module docs, *Reaching the
/// walls*): the columns a ray crosses are `id`'s when the ray ends on a wall (a
/// wall column or a wall sheet) or on `id`'s footprint within `rule.snap_steps`.
pub fn snap_to_walls(
    scene: &Obstacles,
    taken: &mut HashMap<(i32, i32), i64>,
    id: i64,
    kf: i32,
    own: Vec<(i32, i32)>,
    (u, v): ([f64; 2], [f64; 2]),
    rule: &FillRule,
) {
    // Each pass casts from the columns the last one added: rays along a wall from a
    // filled strip close the corners that the first rays could not see across.
    // The first pass casts from the whole footprint: its raised columns are the space's
    // own walkable voxels (a bed, a table the walk's floor reached), since the growth
    // takes none; later passes never cast from a raised column a ray took.
    let mut from = own;
    for _ in 0..rule.snap_passes {
        from = snap_pass(scene, taken, id, kf, rule, &from, (u, v));
        from.retain(|&c| casts(scene.occupied, c, kf, rule));
        if from.is_empty() {
            break;
        }
    }
}

/// One pass of [`snap_to_walls`]: rays from `from` along `axes`; returns the columns added.
fn snap_pass(
    scene: &Obstacles,
    taken: &mut HashMap<(i32, i32), i64>,
    id: i64,
    kf: i32,
    rule: &FillRule,
    from: &[(i32, i32)],
    (u, v): ([f64; 2], [f64; 2]),
) -> Vec<(i32, i32)> {
    let column = |taken: &HashMap<(i32, i32), i64>, c: (i32, i32)| match taken.get(&c) {
        Some(&s) if s == id => Column::Own,
        Some(_) => Column::Stop,
        None if scene.blocked.contains(&c) => Column::Stop,
        None if scene.sheets.contains(&c) => Column::Wall,
        None => match column_kind(scene.occupied, c, kf, rule) {
            Kind::Free | Kind::Raised => Column::Free,
            Kind::Wall => Column::Wall,
            Kind::Outside => Column::Unseen { empty: !rule.inside_layers(kf).any(|k| scene.moving.contains(&(c.0, c.1, k))) },
        },
    };
    let mut add: Vec<(i32, i32)> = Vec::new();
    for &c in from {
        for d in [u, [-u[0], -u[1]], v, [-v[0], -v[1]]] {
            add.extend(cast(c, d, rule, |q| column(taken, q)));
        }
    }
    add.sort_unstable();
    add.dedup();
    add.retain(|c| !taken.contains_key(c));
    for &c in &add {
        taken.insert(c, id);
    }
    add
}

/// The columns a ray from `start` along unit vector `d` crosses before it ends on a
/// [`Column::Wall`] or [`Column::Own`] column within `rule.snap_steps` columns, less
/// the empty ones right before a wall; nothing when it starts inside the footprint,
/// meets a [`Column::Stop`], more than `rule.snap_gap` [`Column::Unseen`] ones in a
/// row, or runs out of reach, or when more than `rule.snap_unseen_share` of what it
/// would take is empty (a run through a closed shaft or cupboard, whose inside shows
/// a few points of its top, not over a sparsely seen floor, where moving objects
/// were seen).
fn cast(
    start: (i32, i32),
    d: [f64; 2],
    rule: &FillRule,
    column: impl Fn((i32, i32)) -> Column,
) -> Vec<(i32, i32)> {
    let (steps, gap) = (rule.snap_steps, rule.snap_gap);
    let mostly_seen = |crossed: Vec<(i32, i32)>, empty: usize| {
        if (empty as f64) > rule.snap_unseen_share * crossed.len() as f64 { Vec::new() } else { crossed }
    };
    let mut crossed: Vec<(i32, i32)> = Vec::new();
    // Unseen columns in a row; empty ones in a row and in all.
    let (mut unseen, mut empty_run, mut empty_total) = (0, 0, 0);
    let mut last = start;
    // Half-column steps, and a diagonal step taken as two 4-connected ones, so that a ray
    // never slips between the columns of a wall one voxel thick.
    for t in 1..=(2 * steps) {
        let f = t as f64 / 2.0;
        let c = ((start.0 as f64 + f * d[0]).round() as i32, (start.1 as f64 + f * d[1]).round() as i32);
        if c == last {
            continue;
        }
        let diagonal = [(c.0, last.1), c];
        let path: &[(i32, i32)] = if c.0 != last.0 && c.1 != last.1 { &diagonal } else { &diagonal[1..] };
        last = c;
        for &q in path {
            match column(q) {
                Column::Free => {
                    (unseen, empty_run) = (0, 0);
                    crossed.push(q);
                }
                Column::Unseen { empty } if unseen < gap => {
                    unseen += 1;
                    if empty {
                        empty_run += 1;
                        empty_total += 1;
                    } else {
                        empty_run = 0;
                    }
                    crossed.push(q);
                }
                Column::Own => return mostly_seen(crossed, empty_total),
                Column::Wall => {
                    // The empty columns right before the wall are its hollow (a reveal, a
                    // shaft's gap), not the room's.
                    crossed.truncate(crossed.len() - empty_run);
                    return mostly_seen(crossed, empty_total - empty_run);
                }
                Column::Unseen { .. } | Column::Stop => return Vec::new(),
            }
        }
        if crossed.len() as u32 >= steps {
            break;
        }
    }
    Vec::new()
}

/// A footprint's direction and how rectangular it is: the angle (radians, modulo
/// a right angle) of the sides of the minimum rotated rectangle of its columns,
/// and the share of that rectangle the columns fill. `None` for fewer than three columns.
fn rect_angle(cols: &[(i32, i32)]) -> Option<(f64, f64)> {
    use geo::{Area, MinimumRotatedRect};
    if cols.len() < 3 {
        return None;
    }
    let pts: geo::MultiPoint<f64> = cols.iter().map(|&(i, j)| geo::Point::new(i as f64, j as f64)).collect();
    let rect = pts.minimum_rotated_rect()?;
    let ring = &rect.exterior().0;
    let (a, b) = (ring.first()?, ring.get(1)?);
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    if dx.hypot(dy) < 1e-9 {
        return None;
    }
    // Columns are unit squares around their centres: the rectangle is half a column larger each side.
    let r = rect.unsigned_area() + ring.windows(2).map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y)).sum::<f64>() / 2.0 + 1.0;
    Some((dy.atan2(dx).rem_euclid(std::f64::consts::FRAC_PI_2), (cols.len() as f64 / r).min(1.0)))
}

/// The wall directions of one level, unit vectors in grid units: the direction
/// (modulo a right angle) that most of the level's floor agrees with, each
/// footprint voting with its columns times the square of how rectangular it
/// is (rooms are rectangles; an L-shaped corridor or a room cut by a ramp
/// votes little). `None` when no footprint has three columns.
fn level_axes(footprints: &[Vec<(i32, i32)>]) -> Option<([f64; 2], [f64; 2])> {
    let votes: Vec<(f64, f64)> = footprints.iter().filter_map(|f| rect_angle(f).map(|(a, r)| (a, f.len() as f64 * r * r))).collect();
    let right = std::f64::consts::FRAC_PI_2;
    let near = |a: f64, b: f64| {
        let d = (a - b).rem_euclid(right);
        d.min(right - d) < AXIS_TOLERANCE
    };
    let (best, _) = votes
        .iter()
        .map(|&(a, _)| (a, votes.iter().filter(|(b, _)| near(a, *b)).map(|(_, w)| w).sum::<f64>()))
        .max_by(|x, y| x.1.total_cmp(&y.1).then(y.0.total_cmp(&x.0)))?;
    let u = [best.cos(), best.sin()];
    Some((u, [-u[1], u[0]]))
}

/// Footprint directions closer than this (radians, 3°) vote together in [`level_axes`].
const AXIS_TOLERANCE: f64 = 0.052;

/// Whether some voxel of `s` lies between layers `lo` and `hi`.
fn reaches_level(s: &SpaceCells, lo: i32, hi: i32) -> bool {
    s.cells.iter().any(|c| c.2 >= lo && c.2 <= hi)
}

/// A column as the footprint sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// Inside and not a wall: the footprint may take it.
    Free,
    /// Inside, and at least `wall_fill` of `wall_low..=wall_high` occupied.
    Wall,
    /// Inside and not a wall, its lowest point a top `raised_low..=raised_high`
    /// above the floor with nothing seen under it, and part of a surface of such
    /// columns ([`column_kind`]): a sill or a cabinet's top.
    Raised,
    /// Nothing seen from just under the floor up to `inside_high`.
    Outside,
}

/// Inside (something seen from just under the floor up to `inside_high`) and
/// not a wall (less than `wall_fill` of `wall_low..=wall_high` occupied).
fn fillable(occupied: &HashSet<VoxelKey>, c: (i32, i32), kf: i32, rule: &FillRule) -> bool {
    column_kind(occupied, c, kf, rule) == Kind::Free
}

/// Whether a ray of [`snap_to_walls`] may start from column `c` that a ray took:
/// any but a raised one (a ray along a sill would take its bay).
fn casts(occupied: &HashSet<VoxelKey>, c: (i32, i32), kf: i32, rule: &FillRule) -> bool {
    column_kind(occupied, c, kf, rule) != Kind::Raised
}

/// The [`Kind`] of column `(i, j)` over a floor at layer `kf`. A column is
/// raised only as part of a raised surface: when at least two of its four
/// neighbours would be raised too (a sill or a cabinet's top is several
/// columns wide; a lone column whose lowest point is a wall's face seen from
/// some height up, along an oblique wall's staircase of columns, is not).
fn column_kind(occupied: &HashSet<VoxelKey>, (i, j): (i32, i32), kf: i32, rule: &FillRule) -> Kind {
    match lone_kind(occupied, (i, j), kf, rule) {
        Kind::Raised => {
            let around = [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().filter(|(di, dj)| lone_kind(occupied, (i + di, j + dj), kf, rule) == Kind::Raised).count();
            if around >= RAISED_SURFACE_NEIGHBOURS { Kind::Raised } else { Kind::Free }
        }
        other => other,
    }
}

/// Raised 4-neighbours that make a raised column part of a surface ([`column_kind`]):
/// two, so that a row of columns (a sill's edge, a cabinet's side) is a surface and
/// a lone column on a diagonal staircase of columns, whose raised neighbours touch
/// it at its corners only, is not.
const RAISED_SURFACE_NEIGHBOURS: usize = 2;

/// The [`Kind`] of column `(i, j)` by itself (its neighbours not looked at).
fn lone_kind(occupied: &HashSet<VoxelKey>, (i, j): (i32, i32), kf: i32, rule: &FillRule) -> Kind {
    let Some(lowest) = rule.inside_layers(kf).find(|&k| occupied.contains(&(i, j, k))) else {
        return Kind::Outside;
    };
    let layers = (rule.wall_high - rule.wall_low + 1).max(1);
    let filled = (kf + rule.wall_low..=kf + rule.wall_high).filter(|&k| occupied.contains(&(i, j, k))).count();
    if (filled as f64) >= rule.wall_fill * layers as f64 {
        Kind::Wall
    } else if (kf + rule.raised_low..=kf + rule.raised_high).contains(&lowest) {
        Kind::Raised
    } else {
        Kind::Free
    }
}

#[cfg(test)]
mod test {
    use super::*;

    fn rule() -> FillRule {
        FillRule {
            wall_low: 7,
            wall_high: 26,
            wall_fill: 0.5,
            inside_high: 50,
            raised_low: 4,
            raised_high: 17,
            max_steps: 14,
            level_gap: 10,
            snap_steps: 0,
            snap_gap: 0,
            snap_unseen_share: 1.0,
            snap_passes: 1,
        }
    }

    /// A 20 × 10 room (floor at k = 0, walls at i = -1, 20 and j = -1, 10 up to k = 40),
    /// a cabinet 0.8 high at i in 15..20, j in 0..3 (top at k = 11).
    fn room() -> HashSet<VoxelKey> {
        let mut s = HashSet::new();
        for i in -1..=20 {
            for j in -1..=10 {
                s.insert((i, j, 0));
                if i == -1 || i == 20 || j == -1 || j == 10 {
                    for k in 1..40 {
                        s.insert((i, j, k));
                    }
                }
                if (15..20).contains(&i) && (0..3).contains(&j) {
                    s.insert((i, j, 11));
                }
            }
        }
        s
    }

    #[test]
    fn the_floor_under_a_cabinet_and_along_the_walls_joins_the_room() {
        let occ = room();
        // Walkable: everything but the cabinet and a one-voxel band along the walls.
        let cells: Vec<VoxelKey> = (1..19).flat_map(|i| (1..9).map(move |j| (i, j, 0))).filter(|c| !((15..20).contains(&c.0) && c.1 < 3)).collect();
        let out = fill_footprints(&occ, &HashSet::new(), &[SpaceCells { id: 1, cells, keep: false }], &HashSet::new(), &HashSet::new(), &rule());
        let got: HashSet<(i32, i32)> = out[&1].iter().copied().collect();
        // The whole 20 × 10 interior, not the walls, not beyond them.
        assert_eq!(got.len(), 200);
        assert!(got.contains(&(17, 1)) && got.contains(&(0, 0)) && got.contains(&(19, 9)));
        assert!(!got.iter().any(|c| c.0 < 0 || c.0 > 19 || c.1 < 0 || c.1 > 9));
    }

    #[test]
    fn two_rooms_share_a_gap_and_barriers_and_stairs_are_not_taken() {
        // Two rooms i in 0..10 and 11..21, a wall at i = 10 with a floor-level gap at j in 4..6 (glass).
        let mut occ = HashSet::new();
        for i in 0..21 {
            for j in 0..10 {
                occ.insert((i, j, 0));
                if i == 10 && !(4..6).contains(&j) {
                    for k in 1..40 {
                        occ.insert((i, j, k));
                    }
                }
            }
        }
        let a: Vec<VoxelKey> = (0..8).flat_map(|i| (0..10).map(move |j| (i, j, 0))).collect();
        let b: Vec<VoxelKey> = (13..21).flat_map(|i| (0..10).map(move |j| (i, j, 0))).collect();
        // A barrier voxel in the gap, and a stair in the corner of room b.
        let barriers: HashSet<VoxelKey> = [(10, 4, 0)].into_iter().collect();
        let stair: Vec<VoxelKey> = vec![(12, 9, 3)];
        let out = fill_footprints(
            &occ,
            &HashSet::new(),
            &[
                SpaceCells { id: 1, cells: a, keep: false },
                SpaceCells { id: 2, cells: b, keep: false },
                SpaceCells { id: 3, cells: stair, keep: true },
            ],
            &barriers,
            &HashSet::new(),
            &rule(),
        );
        let (ga, gb): (HashSet<_>, HashSet<_>) = (out[&1].iter().copied().collect(), out[&2].iter().copied().collect());
        assert!(ga.is_disjoint(&gb));
        assert!(ga.contains(&(9, 0)) && gb.contains(&(11, 0)));
        assert!(!ga.contains(&(10, 4)) && !gb.contains(&(10, 4)), "the barrier stays free");
        assert!(!gb.contains(&(12, 9)), "the stair keeps its cell");
        assert!(!out.contains_key(&3));
        // The wall itself belongs to nobody.
        assert!(!ga.contains(&(10, 0)) && !gb.contains(&(10, 0)));
    }

    #[test]
    fn the_floor_under_a_stairs_upper_flight_stays_the_stairwells() {
        // A landing i in 0..10, j in 0..8 (floor k = 0) and a dog-leg stair beyond it: the first flight
        // (j in 0..4) climbs from k = 1 at i = 10 to k = 19 at i = 19, the second (j in 4..8) from k = 21
        // at i = 19 back to k = 39 at i = 10. The floor (k = 0) runs on under the whole stairwell.
        let mut occ = HashSet::new();
        for i in 0..20 {
            for j in 0..8 {
                occ.insert((i, j, 0));
            }
        }
        let mut stair = Vec::new();
        for i in 10..20 {
            for j in 0..4 {
                stair.push((i, j, 1 + 2 * (i - 10)));
            }
            for j in 4..8 {
                stair.push((i, j, 21 + 2 * (19 - i)));
            }
        }
        occ.extend(stair.iter().copied());
        // Another storey's stair, far above the landing's columns (k 100..120), blocks nothing here.
        let high: Vec<VoxelKey> = (0..4).map(|i| (i, 4, 100 + 5 * i)).collect();
        occ.extend(high.iter().copied());
        let landing: Vec<VoxelKey> = (0..8).flat_map(|i| (0..8).map(move |j| (i, j, 0))).collect();
        let out = fill_footprints(
            &occ,
            &HashSet::new(),
            &[
                SpaceCells { id: 1, cells: landing, keep: false },
                SpaceCells { id: 2, cells: stair, keep: true },
                SpaceCells { id: 3, cells: high, keep: true },
            ],
            &HashSet::new(),
            &HashSet::new(),
            &rule(),
        );
        let got: HashSet<(i32, i32)> = out[&1].iter().copied().collect();
        assert!(got.contains(&(9, 4)) && got.contains(&(0, 4)), "the landing's own floor, and up to the stair's foot");
        assert!(!got.iter().any(|c| c.0 >= 10), "not under either flight: {:?}", got.iter().filter(|c| c.0 >= 10).collect::<Vec<_>>());
    }

    #[test]
    fn the_floor_under_an_upper_flight_of_its_own_stays_the_stairwells() {
        // The second flight alone, a stair space that does not reach the landing's level (k 21..39 over
        // i in 10..20, j in 4..8), over a floor seen everywhere; the rays reach the far wall at i = 20.
        let mut occ = HashSet::new();
        for i in 0..=20 {
            for j in 0..8 {
                occ.insert((i, j, 0));
                if i == 20 {
                    occ.extend((1..40).map(|k| (i, j, k)));
                }
            }
        }
        let flight: Vec<VoxelKey> = (10..20).flat_map(|i| (4..8).map(move |j| (i, j, 21 + 2 * (19 - i)))).collect();
        occ.extend(flight.iter().copied());
        let landing: Vec<VoxelKey> = (0..8).flat_map(|i| (0..8).map(move |j| (i, j, 0))).collect();
        let spaces = [SpaceCells { id: 1, cells: landing, keep: false }, SpaceCells { id: 2, cells: flight, keep: true }];
        let out = fill_footprints(&occ, &HashSet::new(), &spaces, &HashSet::new(), &HashSet::new(), &FillRule { snap_steps: 20, snap_gap: 3, ..rule() });
        let got: HashSet<(i32, i32)> = out[&1].iter().copied().collect();
        assert!(got.contains(&(19, 0)), "beside the flight the floor is the landing's, up to the wall");
        assert!(!got.iter().any(|c| c.0 >= 10 && c.1 >= 4), "not under the flight");
    }

    #[test]
    fn the_void_over_a_lower_flight_stays_the_stairwells() {
        // An upper floor at k = 40 (i in 0..8) beside the stairwell's void over a flight that climbs
        // from k = 2 to k = 20 (i in 8..18); the void's columns are "inside" (the roof over them is
        // seen), and a rail (k 41..54, below the wall test's share) does not close it.
        let mut occ = HashSet::new();
        for i in 0..=18 {
            for j in 0..6 {
                occ.insert((i, j, 80));
                if i < 8 {
                    occ.insert((i, j, 40));
                }
                if i == 8 {
                    occ.extend((41..48).map(|k| (i, j, k)));
                }
                if i == 18 {
                    occ.extend((0..80).map(|k| (i, j, k)));
                }
            }
        }
        let flight: Vec<VoxelKey> = (8..18).flat_map(|i| (0..6).map(move |j| (i, j, 2 + 2 * (i - 8)))).collect();
        occ.extend(flight.iter().copied());
        let floor: Vec<VoxelKey> = (0..8).flat_map(|i| (0..6).map(move |j| (i, j, 40))).collect();
        let spaces = [SpaceCells { id: 1, cells: floor, keep: false }, SpaceCells { id: 2, cells: flight, keep: true }];
        let out = fill_footprints(&occ, &HashSet::new(), &spaces, &HashSet::new(), &HashSet::new(), &FillRule { snap_steps: 20, snap_gap: 3, ..rule() });
        assert!(out[&1].iter().all(|c| c.0 < 8), "not over the void: {:?}", out[&1].iter().filter(|c| c.0 >= 8).count());
    }

    /// A 40 × 10 room (walls at i = -1, 40 and j = -1, 10; floor at k = 0 and a
    /// ceiling at k = 40 over it all) whose walkable voxels cover only i < 10.
    fn long_room() -> (HashSet<VoxelKey>, Vec<VoxelKey>) {
        let mut s = HashSet::new();
        for i in -1..=40 {
            for j in -1..=10 {
                s.insert((i, j, 0));
                s.insert((i, j, 40));
                if i == -1 || i == 40 || j == -1 || j == 10 {
                    for k in 1..40 {
                        s.insert((i, j, k));
                    }
                }
            }
        }
        let cells = (0..10).flat_map(|i| (0..10).map(move |j| (i, j, 0))).collect();
        (s, cells)
    }

    #[test]
    fn a_footprint_short_of_its_far_wall_is_pushed_out_to_it() {
        let (mut occ, cells) = long_room();
        // Two columns across the room where the sparse scan saw nothing at all.
        occ.retain(|c| !(30..32).contains(&c.0) || c.1 < 0 || c.1 > 9);
        let space = [SpaceCells { id: 1, cells, keep: false }];
        // The growth alone stops 14 columns beyond the walkable voxels (i = 23).
        let grown = fill_footprints(&occ, &HashSet::new(), &space, &HashSet::new(), &HashSet::new(), &rule());
        assert_eq!(grown[&1].iter().map(|c| c.0).max(), Some(23));
        // A reach of 20 columns closes the 16 up to the wall; 10 do not reach it and take nothing.
        let snapped = fill_footprints(&occ, &HashSet::new(), &space, &HashSet::new(), &HashSet::new(), &FillRule { snap_steps: 20, snap_gap: 3, ..rule() });
        assert_eq!(snapped[&1].len(), 400, "the whole 40 × 10 interior, the unseen columns too");
        let no_gap = fill_footprints(&occ, &HashSet::new(), &space, &HashSet::new(), &HashSet::new(), &FillRule { snap_steps: 20, snap_gap: 1, ..rule() });
        assert_eq!(no_gap[&1].len(), grown[&1].len(), "two unseen columns in a row stop a ray that crosses one");
        let short = fill_footprints(&occ, &HashSet::new(), &space, &HashSet::new(), &HashSet::new(), &FillRule { snap_steps: 10, snap_gap: 3, ..rule() });
        assert_eq!(short[&1].len(), grown[&1].len());
    }

    #[test]
    fn a_ray_through_an_opening_to_the_outside_or_into_another_space_takes_nothing() {
        // The long room with an opening at i = 40, j in 4..6, to the outside (no points beyond).
        let (mut occ, cells) = long_room();
        for j in 4..6 {
            for k in 1..40 {
                occ.remove(&(40, j, k));
            }
        }
        // The floor is walkable up to i = 38: the rays across the opening's columns run outside.
        let cells: Vec<VoxelKey> = cells.iter().flat_map(|c| (0..4).map(move |n| (c.0 + 10 * n, c.1, 0))).filter(|c| c.0 < 39).collect();
        let out = fill_footprints(
            &occ,
            &HashSet::new(),
            &[SpaceCells { id: 1, cells: cells.clone(), keep: false }],
            &HashSet::new(),
            &HashSet::new(),
            &FillRule { max_steps: 0, snap_steps: 20, snap_gap: 3, ..rule() },
        );
        let got: HashSet<(i32, i32)> = out[&1].iter().copied().collect();
        assert!(got.contains(&(39, 0)) && got.contains(&(39, 9)), "closed by the wall at i = 40");
        assert!(!got.iter().any(|c| c.0 >= 40), "nothing in or beyond the opening");
        // Another space three free columns on: the ray that meets it takes nothing.
        let occ2 = long_room().0;
        let a: Vec<VoxelKey> = (0..18).flat_map(|i| (0..10).map(move |j| (i, j, 0))).collect();
        let b: Vec<VoxelKey> = (21..40).flat_map(|i| (0..10).map(move |j| (i, j, 0))).collect();
        let out = fill_footprints(
            &occ2,
            &HashSet::new(),
            &[SpaceCells { id: 1, cells: a, keep: false }, SpaceCells { id: 2, cells: b, keep: false }],
            &HashSet::new(),
            &HashSet::new(),
            &FillRule { max_steps: 0, snap_steps: 20, snap_gap: 3, ..rule() },
        );
        let ga: HashSet<(i32, i32)> = out[&1].iter().copied().collect();
        assert!(!ga.iter().any(|c| c.0 >= 18), "the columns toward space 2 stay free: {:?}", ga.iter().filter(|c| c.0 >= 18).count());
        assert!(out[&2].iter().all(|c| c.0 >= 21), "and space 2 does not take them either");
    }

    #[test]
    fn a_wall_sheet_stops_a_ray_where_the_wall_was_seen_too_sparsely() {
        // The long room of the first test, its far wall seen on one layer in three (below `wall_fill`),
        // but a wall sheet through it.
        let (mut occ, cells) = long_room();
        occ.retain(|c| c.0 != 40 || c.2 % 3 == 0 || c.1 < 0 || c.1 > 9);
        let beyond: Vec<VoxelKey> = (41..50).flat_map(|i| (0..10).flat_map(move |j| [(i, j, 0), (i, j, 40), (i, j, 30)])).collect();
        occ.extend(beyond);
        let space = [SpaceCells { id: 1, cells, keep: false }];
        let snap = FillRule { snap_steps: 30, snap_gap: 3, ..rule() };
        let sheet: HashSet<VoxelKey> = (0..10).flat_map(|j| (1..40).map(move |k| (40, j, k))).collect();
        let with = fill_footprints(&occ, &HashSet::new(), &space, &HashSet::new(), &sheet, &snap);
        assert_eq!(with[&1].len(), 400, "up to the sheet, the whole interior");
        // Without the sheet the rays run on through the sparse wall into the unseen outside, and take nothing.
        let without = fill_footprints(&occ, &HashSet::new(), &space, &HashSet::new(), &HashSet::new(), &snap);
        assert_eq!(without[&1].len(), fill_footprints(&occ, &HashSet::new(), &space, &HashSet::new(), &HashSet::new(), &rule())[&1].len());
    }

    #[test]
    fn the_growth_does_not_pass_under_a_glass_pane_on_its_sill() {
        // Two rooms of the first test's size side by side (i in 0..20 and 21..41), the wall
        // between them at i = 20 with a window at j in 3..7: a sill up to k = 12 (under half
        // of wall_low..wall_high, so the column passes the wall test) and unseen glass above.
        let mut occ = HashSet::new();
        for i in -1..=41 {
            for j in -1..=10 {
                occ.insert((i, j, 0));
                let window = i == 20 && (3..7).contains(&j);
                if i == -1 || i == 20 || i == 41 || j == -1 || j == 10 {
                    for k in 1..40 {
                        if !window || k <= 12 || k >= 30 {
                            occ.insert((i, j, k));
                        }
                    }
                }
            }
        }
        // Room 1 walked near the window, room 2 only at its far end.
        let a: Vec<VoxelKey> = (1..19).flat_map(|i| (1..9).map(move |j| (i, j, 0))).collect();
        let b: Vec<VoxelKey> = (30..40).flat_map(|i| (1..9).map(move |j| (i, j, 0))).collect();
        let spaces = [SpaceCells { id: 1, cells: a, keep: false }, SpaceCells { id: 2, cells: b, keep: false }];
        let sheet: HashSet<VoxelKey> = (-1..=10).flat_map(|j| (1..40).map(move |k| (20, j, k))).collect();
        let room_2 = |out: &HashMap<i64, Vec<(i32, i32)>>| out[&1].iter().filter(|c| c.0 > 20).count();
        // Without the sheet room 1 grows under the glass and on into room 2.
        assert!(room_2(&fill_footprints(&occ, &HashSet::new(), &spaces, &HashSet::new(), &HashSet::new(), &rule())) > 0);
        let with = fill_footprints(&occ, &HashSet::new(), &spaces, &HashSet::new(), &sheet, &rule());
        assert_eq!(room_2(&with), 0);
        assert!(!with[&1].iter().chain(&with[&2]).any(|c| c.0 == 20), "the window's columns are nobody's");
        assert_eq!(with[&1].len(), 200);
    }

    #[test]
    fn a_window_bays_sill_is_not_taken_and_a_cabinet_with_no_floor_seen_is_taken_by_a_ray() {
        // The first test's room; its wall j = 10 has a window bay at i in 5..10: the wall is
        // a sill up to k = 11 there, the sill's top (k = 11) runs 3 columns out (j = 11..13),
        // the bay's end walls stand at i = 4 and i = 10 and its glass (j = 14) was not seen.
        let mut occ = room();
        for i in 5..10 {
            for k in 12..40 {
                occ.remove(&(i, 10, k));
            }
            for j in 11..14 {
                occ.insert((i, j, 11));
            }
        }
        for i in [4, 10] {
            for j in 11..14 {
                occ.extend((0..40).map(|k| (i, j, k)));
            }
        }
        // The cabinet's floor was not seen (its top at k = 11 was).
        for i in 15..20 {
            for j in 0..3 {
                occ.remove(&(i, j, 0));
            }
        }
        let cells: Vec<VoxelKey> = (1..19).flat_map(|i| (1..9).map(move |j| (i, j, 0))).filter(|c| !((15..20).contains(&c.0) && c.1 < 3)).collect();
        let space = [SpaceCells { id: 1, cells, keep: false }];
        let cabinet = |out: &HashMap<i64, Vec<(i32, i32)>>| out[&1].iter().filter(|c| (15..20).contains(&c.0) && c.1 < 3).count();
        let bay = |out: &HashMap<i64, Vec<(i32, i32)>>| out[&1].iter().filter(|c| c.1 > 10).count();
        // The growth takes neither the sill's top nor the cabinet's.
        let grown = fill_footprints(&occ, &HashSet::new(), &space, &HashSet::new(), &HashSet::new(), &rule());
        assert_eq!((cabinet(&grown), bay(&grown)), (0, 0));
        // The rays take the cabinet (they end on the wall behind it) and not the bay (its glass is unseen).
        let snapped = fill_footprints(&occ, &HashSet::new(), &space, &HashSet::new(), &HashSet::new(), &FillRule { snap_steps: 20, snap_gap: 3, ..rule() });
        assert_eq!(cabinet(&snapped), 15);
        assert_eq!(bay(&snapped), 0);
        // Were the sill's top a floor column (as without the rule), the growth would take the bay.
        let flat = FillRule { raised_low: 30, raised_high: 30, ..rule() };
        assert_eq!(bay(&fill_footprints(&occ, &HashSet::new(), &space, &HashSet::new(), &HashSet::new(), &flat)), 15);
    }

    #[test]
    fn a_lone_raised_column_along_a_wall_is_taken_by_the_growth() {
        // The first test's room; the column (10, 9) by its wall j = 10 shows no floor and
        // the wall's face from k = 8 up (an oblique wall's column): alone, it is no sill.
        let mut occ = room();
        occ.remove(&(10, 9, 0));
        occ.insert((10, 9, 8));
        let cells: Vec<VoxelKey> = (1..19).flat_map(|i| (1..9).map(move |j| (i, j, 0))).collect();
        let out = fill_footprints(&occ, &HashSet::new(), &[SpaceCells { id: 1, cells, keep: false }], &HashSet::new(), &HashSet::new(), &rule());
        assert!(out[&1].contains(&(10, 9)));
        // Two columns beside it raised too: a surface, not taken.
        for i in [9, 11] {
            occ.remove(&(i, 9, 0));
            occ.insert((i, 9, 8));
        }
        let cells: Vec<VoxelKey> = (1..19).flat_map(|i| (1..9).map(move |j| (i, j, 0))).collect();
        let out = fill_footprints(&occ, &HashSet::new(), &[SpaceCells { id: 1, cells, keep: false }], &HashSet::new(), &HashSet::new(), &rule());
        assert!(!out[&1].contains(&(10, 9)));
    }

    #[test]
    fn the_unseen_columns_right_before_a_wall_are_its_hollow_and_not_taken() {
        // The long room, walked up to i < 10, with nothing seen at i = 38 and 39 (a reveal or a
        // shaft's gap before the far wall at i = 40).
        let (mut occ, cells) = long_room();
        occ.retain(|c| !(38..40).contains(&c.0) || c.1 < 0 || c.1 > 9);
        let space = [SpaceCells { id: 1, cells, keep: false }];
        let out = fill_footprints(&occ, &HashSet::new(), &space, &HashSet::new(), &HashSet::new(), &FillRule { snap_steps: 40, snap_gap: 3, ..rule() });
        let far = out[&1].iter().map(|c| c.0).max();
        assert_eq!(far, Some(37), "up to the hollow, not into it");
        assert_eq!(out[&1].len(), 380);
    }

    /// What [`cast`] takes along +i from (0, 0) over the columns `row` (column i = 1, 2, ...).
    fn cast_over(row: &[Column]) -> usize {
        let rule = FillRule { snap_steps: 20, snap_gap: 3, snap_unseen_share: 0.5, ..rule() };
        cast((0, 0), [1.0, 0.0], &rule, |q| row.get(q.0 as usize - 1).copied().unwrap_or(Column::Stop)).len()
    }

    #[test]
    fn a_ray_through_a_closed_shaft_takes_nothing_and_one_where_moving_objects_were_seen_takes_it_all() {
        let (f, e, m) = (Column::Free, Column::Unseen { empty: true }, Column::Unseen { empty: false });
        // A shaft: empty columns with two seen points of its top, then its far wall.
        assert_eq!(cast_over(&[e, f, e, e, f, e, Column::Wall]), 0);
        // The same run where moving objects were seen is a sparse floor: all six are taken.
        assert_eq!(cast_over(&[m, f, m, m, f, m, Column::Wall]), 6);
        // A floor mostly seen, with an empty column: taken, all but the empty one before the wall.
        assert_eq!(cast_over(&[f, e, f, f, e, Column::Wall]), 4);
        // Back to the footprint over one seen and one empty column: a hole, half empty, filled.
        assert_eq!(cast_over(&[f, e, Column::Own]), 2);
        assert_eq!(cast_over(&[e, e, Column::Own]), 0);
        // More than snap_gap unseen in a row: the outside.
        assert_eq!(cast_over(&[f, m, m, m, m, Column::Wall]), 0);
    }

    #[test]
    fn a_levels_axes_follow_its_rectangular_rooms() {
        // A 30 x 12 room turned by 30 degrees, and a smaller triangle (a room cut by a ramp) that votes less.
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let room: Vec<(i32, i32)> = (0..30)
            .flat_map(|a| (0..12).map(move |b| ((a as f64 * c - b as f64 * s).round() as i32, (a as f64 * s + b as f64 * c).round() as i32)))
            .collect();
        let tri: Vec<(i32, i32)> = (0..15).flat_map(|i| (0..=i).map(move |j| (i + 60, j))).collect();
        let (u, v) = level_axes(&[room, tri]).unwrap();
        let a = u[1].atan2(u[0]).rem_euclid(std::f64::consts::FRAC_PI_2).to_degrees();
        assert!((a - 30.0).abs() < 2.0, "{a}");
        assert!((u[0] * v[0] + u[1] * v[1]).abs() < 1e-12);
        assert!(level_axes(&[vec![(0, 0)]]).is_none());
    }

    #[test]
    fn a_room_turned_against_the_grid_is_filled_to_its_walls_and_no_further() {
        // A 30 x 12 room turned by 30 degrees: columns whose centres lie inside are floor under a
        // ceiling, those within 1.5 columns outside it are wall; walkable only its first third.
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let local = |i: i32, j: i32| (i as f64 * c + j as f64 * s, -(i as f64) * s + j as f64 * c);
        let inside = |(a, b): (f64, f64)| (0.0..30.0).contains(&a) && (0.0..12.0).contains(&b);
        let near = |(a, b): (f64, f64)| (-1.5..31.5).contains(&a) && (-1.5..13.5).contains(&b);
        let (mut occ, mut room, mut walked) = (HashSet::new(), HashSet::new(), Vec::new());
        for i in -20..40 {
            for j in -10..40 {
                let l = local(i, j);
                if inside(l) {
                    occ.extend([(i, j, 0), (i, j, 40)]);
                    room.insert((i, j));
                    if l.0 < 10.0 {
                        walked.push((i, j, 0));
                    }
                } else if near(l) {
                    occ.extend((0..41).map(|k| (i, j, k)));
                }
            }
        }
        let rule = FillRule { max_steps: 4, snap_steps: 30, snap_gap: 3, snap_passes: 3, ..rule() };
        let out = fill_footprints(&occ, &HashSet::new(), &[SpaceCells { id: 1, cells: walked.clone(), keep: false }], &HashSet::new(), &HashSet::new(), &rule);
        let got: HashSet<(i32, i32)> = out[&1].iter().copied().collect();
        assert!(got.is_subset(&room), "nothing beyond the walls: {:?}", got.difference(&room).count());
        assert!(got.len() * 100 >= room.len() * 97, "{} of {} columns (walked {})", got.len(), room.len(), walked.len());
    }
}
