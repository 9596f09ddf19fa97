//! The plan families. Every length is drawn from a range a real building
//! of the kind has; the seed fixes every draw.
//!
//! * `corridors`: an L-, T- or U-shaped corridor (one space round its corners
//!   and junctions) with rooms on both sides of every leg; some rooms are
//!   store rooms under 2.2 m wide, some are suites (an inner room reached
//!   only through the outer one), some doors have a jamb 12 cm from the
//!   room's corner with the leaf along the side wall, a few are double doors.
//! * `halls`: a corridor with rooms on both sides ending in a hall (or an
//!   open-plan office) through a double door of 1.4–2.0 m, both leaves open,
//!   one open and one shut, or shut and not walked (the hall then reached
//!   through a room); the hall holds columns, low partitions and desks in
//!   rows, and may have a store room off it.

use super::layout::{Door, Kind, Leaves, LowWall, Place, Plan, Rect, Thing};
use crate::rng::Rng;

/// Normal rooms along a corridor, wide.
const ROOM_WIDTH: (f64, f64) = (2.4, 5.0);
/// Store rooms, wide.
const STORE_WIDTH: (f64, f64) = (1.5, 2.1);
/// Rooms, deep (perpendicular to their corridor).
const ROOM_DEPTH: (f64, f64) = (3.0, 5.5);
/// Corridor widths of the `corridors` family.
const CORRIDOR_WIDTH: (f64, f64) = (1.5, 2.4);
/// Single door widths.
const DOOR_WIDTH: (f64, f64) = (0.8, 1.0);
/// Double door widths.
const DOUBLE_WIDTH: (f64, f64) = (1.4, 2.0);
/// Door heights.
const DOOR_HEIGHT: (f64, f64) = (2.0, 2.2);
/// Floor to ceiling.
const STOREY_HEIGHT: (f64, f64) = (2.6, 3.2);
/// The scanner's rate, points per second.
const RATE: (f64, f64) = (12_000.0, 18_000.0);

/// A plan being drawn.
pub struct Gen {
    rng: Rng,
    pub plan: Plan,
    rooms: usize,
}

/// Which side of a strip of rooms its corridor lies on.
#[derive(Clone, Copy)]
struct Strip {
    /// The strip: its rooms stand side by side along x (or along y).
    rect: Rect,
    along_x: bool,
    /// The corridor is on the strip's high side (y1, or x1).
    corridor_high: bool,
    /// The stretch (along the strip) where it touches the corridor.
    touch: (f64, f64),
}

impl Gen {
    /// Draw number `attempt` of a plan with `seed`.
    pub fn new(name: String, seed: u64, attempt: u64) -> Gen {
        let mut rng = crate::rng::stream(seed, 0x504C_414E + attempt);
        let height = rng.range(STOREY_HEIGHT.0, STOREY_HEIGHT.1);
        let points_per_second = rng.range(RATE.0, RATE.1).round() as u32;
        let plan = Plan { name, spaces: vec![], doors: vec![], things: vec![], low_walls: vec![], height, points_per_second, start: 0 };
        Gen { rng, plan, rooms: 0 }
    }

    fn r(&mut self, (lo, hi): (f64, f64)) -> f64 {
        self.rng.range(lo, hi)
    }

    fn chance(&mut self, p: f64) -> bool {
        self.rng.uniform() < p
    }

    fn room(&mut self, r: Rect) -> usize {
        self.rooms += 1;
        self.furnish(&r);
        self.plan.add_space(format!("room{}", self.rooms), Kind::Room, vec![r])
    }

    fn door_height(&mut self) -> f64 {
        self.r(DOOR_HEIGHT).min(self.plan.height - 0.3)
    }

    /// A table in the middle of a room big enough to walk round it.
    fn furnish(&mut self, r: &Rect) {
        if r.w() >= 3.4 && r.h() >= 3.4 && self.chance(0.6) {
            let size = [(r.w() - 2.4).min(1.6), (r.h() - 2.4).min(0.9), 0.75];
            self.plan.things.push(Thing { centre: r.centre(), size, table: true });
        }
    }

    /// A door of `width` between `a` and `b` (`into` is the side its leaf
    /// opens to), of a random kind: bare, one leaf at some angle, or a leaf
    /// hung at the corner and lying along the side wall.
    fn single_door(&mut self, a: usize, b: usize, shared: f64) {
        let width = self.r(DOOR_WIDTH).min(shared - 0.7);
        let height = self.door_height();
        let corner = self.chance(0.3) && shared >= width + 0.6;
        let at_start = self.chance(0.5);
        let (place, leaves) = if corner {
            (Place::Corner { at_start, gap: 0.12 }, Leaves::One { angle: 90.0, into: b, hinge_start: at_start })
        } else {
            let f = self.rng.uniform();
            let leaves = if self.chance(0.15) {
                Leaves::None
            } else {
                // into the room at any angle; into the corridor only flat against its wall
                let into_room = self.chance(0.8);
                let angle = if into_room { [90.0, 90.0, 75.0, 110.0, 170.0][(self.rng.uniform() * 5.0) as usize % 5] } else { 170.0 };
                let into = if into_room { b } else { a };
                Leaves::One { angle, into, hinge_start: self.chance(0.5) }
            };
            (Place::Along(f), leaves)
        };
        self.plan.doors.push(Door { a, b, width, height, place, leaves });
    }

    /// A double door between `a` and `b`, its leaves opening into `b`.
    fn double_door(&mut self, a: usize, b: usize, shared: f64, leaves: Leaves) {
        let width = self.r(DOUBLE_WIDTH).min(shared - 0.55);
        let height = self.door_height();
        let place = Place::Along(self.r((0.3, 0.7)));
        let leaves = match leaves {
            Leaves::Double { angle, other, .. } => Leaves::Double { angle, other, into: b },
            l => l,
        };
        self.plan.doors.push(Door { a, b, width, height, place, leaves });
    }

    /// Cut `[lo, hi]` into room widths (store rooms among them).
    fn widths(&mut self, lo: f64, hi: f64) -> Vec<f64> {
        let mut out = Vec::new();
        let mut rest = hi - lo;
        while rest > ROOM_WIDTH.1 {
            let range = if self.chance(0.18) { STORE_WIDTH } else { ROOM_WIDTH };
            let w = self.r(range).min(rest - ROOM_WIDTH.0);
            out.push(w);
            rest -= w;
        }
        out.push(rest);
        out
    }

    /// Fill a strip with rooms, each with a door onto `corridor`; deep
    /// rooms are sometimes suites.
    fn strip(&mut self, corridor: usize, s: Strip) {
        let (s0, s1) = if s.along_x { (s.rect.x0, s.rect.x1) } else { (s.rect.y0, s.rect.y1) };
        let (d0, d1) = if s.along_x { (s.rect.y0, s.rect.y1) } else { (s.rect.x0, s.rect.x1) };
        let widths = self.widths(s.touch.0, s.touch.1);
        let mut cut = s.touch.0;
        for (i, w) in widths.iter().enumerate() {
            let a = if i == 0 { s0 } else { cut };
            cut += w;
            let b = if i + 1 == widths.len() { s1 } else { cut };
            let shared = (b.min(s.touch.1) - a.max(s.touch.0)).max(0.0);
            let depth = d1 - d0;
            let rect = |p: f64, q: f64| if s.along_x { Rect::new(a, p, b, q) } else { Rect::new(p, a, q, b) };
            if depth >= 4.6 && *w >= 2.6 && self.chance(0.3) {
                // a suite: the outer room on the corridor, the inner one behind it
                let f = self.r((0.45, 0.6)) * depth;
                let (outer, inner) = if s.corridor_high { (rect(d1 - f, d1), rect(d0, d1 - f)) } else { (rect(d0, d0 + f), rect(d0 + f, d1)) };
                let o = self.room(outer);
                let n = self.room(inner);
                self.single_door(corridor, o, shared);
                self.single_door(o, n, b - a);
            } else {
                let r = self.room(rect(d0, d1));
                if shared >= 2.4 && self.chance(0.1) {
                    let other = if self.chance(0.5) { 90.0 } else { 0.0 };
                    self.double_door(corridor, r, shared, Leaves::Double { angle: 90.0, other, into: r });
                } else {
                    self.single_door(corridor, r, shared);
                }
            }
        }
    }
}

/// An L-, T- or U-shaped corridor with rooms along every leg.
pub fn corridors(g: &mut Gen) {
    let cw = g.r(CORRIDOR_WIDTH);
    let (ds, dn, de, dw) = (g.r(ROOM_DEPTH), g.r(ROOM_DEPTH), g.r(ROOM_DEPTH), g.r(ROOM_DEPTH));
    let shape = (g.rng.uniform() * 3.0) as u32;
    let strip = |rect: Rect, along_x: bool, corridor_high: bool, touch: (f64, f64)| Strip { rect, along_x, corridor_high, touch };
    match shape {
        0 => {
            // L: leg A along x, the corner, leg B up along y at its east end
            let la = g.r((dw + 3.0, 14.0));
            let lb = g.r((dn + 3.0, dn + 9.0));
            let c = g.plan.add_space("corridor".into(), Kind::Corridor, vec![Rect::new(0.0, 0.0, la, cw), Rect::new(la, 0.0, la + cw, cw), Rect::new(la, cw, la + cw, cw + lb)]);
            g.strip(c, strip(Rect::new(0.0, -ds, la + cw + de, 0.0), true, true, (0.0, la + cw)));
            g.strip(c, strip(Rect::new(la + cw, 0.0, la + cw + de, cw + lb), false, false, (0.0, cw + lb)));
            g.strip(c, strip(Rect::new(0.0, cw, la, cw + dn), true, false, (0.0, la)));
            g.strip(c, strip(Rect::new(la - dw, cw + dn, la, cw + lb), false, true, (cw + dn, cw + lb)));
        }
        1 => {
            // T: a main corridor along x, a branch up along y from its middle
            let la = g.r((dw + de + 6.0, 20.0));
            let xb = g.r((dw + 1.5, la - cw - de - 1.5));
            let lb = g.r((dn + 3.0, dn + 8.0));
            let c = g.plan.add_space("corridor".into(), Kind::Corridor, vec![Rect::new(0.0, 0.0, xb, cw), Rect::new(xb, 0.0, xb + cw, cw), Rect::new(xb + cw, 0.0, la, cw), Rect::new(xb, cw, xb + cw, cw + lb)]);
            g.strip(c, strip(Rect::new(0.0, -ds, la, 0.0), true, true, (0.0, la)));
            g.strip(c, strip(Rect::new(0.0, cw, xb, cw + dn), true, false, (0.0, xb)));
            g.strip(c, strip(Rect::new(xb + cw, cw, la, cw + dn), true, false, (xb + cw, la)));
            g.strip(c, strip(Rect::new(xb - dw, cw + dn, xb, cw + lb), false, true, (cw + dn, cw + lb)));
            g.strip(c, strip(Rect::new(xb + cw, cw + dn, xb + cw + de, cw + lb), false, false, (cw + dn, cw + lb)));
        }
        _ => {
            // U: a main corridor along x with a leg up along y at each end
            let (dl, dr) = (g.r((3.0, 4.5)), g.r((3.0, 4.5)));
            let la = g.r((dl + dr + 2.5, 16.0));
            let (lb, lc) = (g.r((dn + 3.0, dn + 7.0)), g.r((dn + 3.0, dn + 7.0)));
            let x2 = cw + la;
            let c = g.plan.add_space(
                "corridor".into(),
                Kind::Corridor,
                vec![Rect::new(0.0, 0.0, cw, cw), Rect::new(cw, 0.0, x2, cw), Rect::new(x2, 0.0, x2 + cw, cw), Rect::new(0.0, cw, cw, cw + lb), Rect::new(x2, cw, x2 + cw, cw + lc)],
            );
            g.strip(c, strip(Rect::new(-dw, -ds, x2 + cw + de, 0.0), true, true, (0.0, x2 + cw)));
            g.strip(c, strip(Rect::new(-dw, 0.0, 0.0, cw + lb), false, true, (0.0, cw + lb)));
            g.strip(c, strip(Rect::new(x2 + cw, 0.0, x2 + cw + de, cw + lc), false, false, (0.0, cw + lc)));
            g.strip(c, strip(Rect::new(cw, cw, x2, cw + dn), true, false, (cw, x2)));
            g.strip(c, strip(Rect::new(cw, cw + dn, cw + dl, cw + lb), false, false, (cw + dn, cw + lb)));
            g.strip(c, strip(Rect::new(x2 - dr, cw + dn, x2, cw + lc), false, true, (cw + dn, cw + lc)));
        }
    }
}

/// Columns, low partitions and desks in rows on a grid of slots inside the hall.
fn fill_hall(g: &mut Gen, hall: &Rect) {
    const SLOT: f64 = 2.6;
    const CLEAR: f64 = 1.7;
    let (nx, ny) = (((hall.w() - 2.0 * CLEAR) / SLOT).floor() as i32, ((hall.h() - 2.0 * CLEAR) / SLOT).floor() as i32);
    let (ox, oy) = (hall.x0 + (hall.w() - nx as f64 * SLOT) / 2.0, hall.y0 + (hall.h() - ny as f64 * SLOT) / 2.0);
    let h = g.plan.height;
    for i in 0..nx.max(0) {
        for j in 0..ny.max(0) {
            let c = [ox + (i as f64 + 0.5) * SLOT, oy + (j as f64 + 0.5) * SLOT];
            let what = g.rng.uniform();
            if what < 0.4 {
                let s = g.r((0.3, 0.5));
                g.plan.things.push(Thing { centre: c, size: [s, s, h], table: false });
            } else if what < 0.7 {
                for k in [-0.36, 0.36] {
                    g.plan.things.push(Thing { centre: [c[0], c[1] + k], size: [1.4, 0.7, 0.75], table: true });
                }
            } else if what < 0.85 {
                let (len, height) = (g.r((1.4, 1.8)), g.r((1.1, 1.4)));
                let (from, to) = if g.chance(0.5) { ([c[0] - len / 2.0, c[1]], [c[0] + len / 2.0, c[1]]) } else { ([c[0], c[1] - len / 2.0], [c[0], c[1] + len / 2.0]) };
                g.plan.low_walls.push(LowWall { from, to, thickness: 0.1, height });
            }
        }
    }
}

/// A corridor with rooms on both sides ending in a hall through a double door.
pub fn halls(g: &mut Gen) {
    let cw = g.r((2.2, 2.8));
    let lc = g.r((7.0, 14.0));
    let (ds, dn) = (g.r(ROOM_DEPTH), g.r(ROOM_DEPTH));
    let c = g.plan.add_space("corridor".into(), Kind::Corridor, vec![Rect::new(0.0, 0.0, lc, cw)]);
    let strip = |rect: Rect, corridor_high: bool| Strip { rect, along_x: true, corridor_high, touch: (rect.x0, rect.x1) };
    let first_south = g.plan.spaces.len();
    g.strip(c, strip(Rect::new(0.0, -ds, lc, 0.0), true));
    let first_north = g.plan.spaces.len();
    g.strip(c, strip(Rect::new(0.0, cw, lc, cw + dn), false));
    // the rooms at the corridor's end, beside the hall
    let touching = |g: &Gen, from: usize, to: usize| (from..to).filter(|&s| g.plan.spaces[s].rects.iter().any(|r| (r.x1 - lc).abs() < 1e-9)).last();
    let south_end = touching(g, first_south, first_north);
    let north_end = touching(g, first_north, g.plan.spaces.len());
    let hw = g.r((7.0, 12.0));
    let (e1, e2) = (g.r((0.0, 2.0)), g.r((0.0, 2.0)));
    let hall_rect = Rect::new(lc, -ds - e1, lc + hw, cw + dn + e2);
    let hall = g.plan.add_space("hall".into(), Kind::Hall, vec![hall_rect]);
    fill_hall(g, &hall_rect);
    let state = g.rng.uniform();
    let leaves = if state < 0.45 {
        Leaves::Double { angle: 90.0, other: 90.0, into: hall }
    } else if state < 0.75 {
        Leaves::Double { angle: 90.0, other: 0.0, into: hall }
    } else {
        Leaves::Shut
    };
    g.double_door(c, hall, cw, leaves);
    if leaves == Leaves::Shut {
        // the hall is then reached through the room at the corridor's north end
        let room = north_end.or(south_end).expect("a room beside the hall");
        let depth = g.plan.spaces[room].rects[0].h();
        g.single_door(room, hall, depth);
    }
    if g.chance(0.5) {
        let (d, w) = (g.r(STORE_WIDTH), g.r((2.0, 3.0)));
        let y = g.r((hall_rect.y0 + 0.5, hall_rect.y1 - w - 0.5));
        let store = g.room(Rect::new(lc + hw, y, lc + hw + d, y + w));
        g.single_door(hall, store, w);
    }
}
