//! Turning a [`SceneFile`] into triangles: walls with their openings, door
//! leaves, floor slabs and roofs (with both faces), stairs, ramps, platforms,
//! furniture and lamps; plus the moving people, which are intersected
//! analytically at the time of each ray.

use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use super::bvh::{Bvh, Tri};
use super::geom::{P2, V3, point_in_ring, v3};
use super::scene::{FurnitureShape, Hinge, LeafSpec, OpeningKind, PersonMode, SceneFile, Side, WallSpec};

/// What a point was reflected by; stored in each LAS point's `user_data`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Surface {
    /// Top of a floor slab or platform.
    Floor = 1,
    /// Underside of a slab or roof.
    Ceiling = 2,
    /// A wall face (including the jambs and the soffit of an opening).
    Wall = 3,
    /// A door leaf.
    DoorLeaf = 4,
    /// A stair (treads, risers, landings).
    Stair = 5,
    /// A ramp.
    Ramp = 6,
    /// Furniture.
    Furniture = 7,
    /// A hanging lamp or its cord.
    Lamp = 8,
    /// A moving person.
    Person = 9,
    /// Edges of slabs and platforms, the top of the roof.
    Other = 10,
}

/// A person box moving along a path.
#[derive(Debug, Clone)]
pub struct Mover {
    path: Vec<P2>,
    cum: Vec<f64>,
    speed: f64,
    start: f64,
    mode: PersonMode,
    /// Width across, depth along, height.
    pub size: [f64; 3],
    /// Floor z.
    pub z0: f64,
    /// Element index.
    pub elem: u32,
}

impl Mover {
    /// Centre of the footprint and heading (radians) at `t` seconds after the scan start.
    pub fn at(&self, t: f64) -> (P2, f64) {
        let total = *self.cum.last().unwrap();
        let mut s = ((t - self.start).max(0.0)) * self.speed;
        let mut forward = true;
        if total > 0.0 {
            match self.mode {
                PersonMode::Once => s = s.min(total),
                PersonMode::Loop => s %= total,
                PersonMode::Pingpong => {
                    let r = s % (2.0 * total);
                    if r > total {
                        forward = false;
                        s = 2.0 * total - r;
                    } else {
                        s = r;
                    }
                }
            }
        }
        let k = match self.cum.iter().position(|&c| c >= s) {
            Some(0) | None => 1,
            Some(k) => k,
        };
        let (a, b) = (self.path[k - 1], self.path[k]);
        let seg = self.cum[k] - self.cum[k - 1];
        let f = if seg > 0.0 { ((s - self.cum[k - 1]) / seg).clamp(0.0, 1.0) } else { 0.0 };
        let p = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
        let mut yaw = (b[1] - a[1]).atan2(b[0] - a[0]);
        if !forward {
            yaw += std::f64::consts::PI;
        }
        (p, yaw)
    }

    /// Ray parameter of the hit with the person box at time `t`.
    #[inline]
    pub fn intersect(&self, o: V3, d: V3, t: f64, tmax: f64) -> Option<f64> {
        let (c, yaw) = self.at(t);
        let (s, co) = yaw.sin_cos();
        // local frame: x along heading (depth), y across (width)
        let (ox, oy) = (o.x - c[0], o.y - c[1]);
        let lo = v3(ox * co + oy * s, -ox * s + oy * co, o.z - self.z0);
        let ld = v3(d.x * co + d.y * s, -d.x * s + d.y * co, d.z);
        let h = [self.size[1] / 2.0, self.size[0] / 2.0];
        let mut t0 = 1e-6f64;
        let mut t1 = tmax;
        for (axis, lo_b, hi_b) in [(0, -h[0], h[0]), (1, -h[1], h[1]), (2, 0.0, self.size[2])] {
            let (oa, da) = (lo.axis(axis), ld.axis(axis));
            if da.abs() < 1e-15 {
                if oa < lo_b || oa > hi_b {
                    return None;
                }
            } else {
                let (mut a, mut b) = ((lo_b - oa) / da, (hi_b - oa) / da);
                if a > b {
                    std::mem::swap(&mut a, &mut b);
                }
                t0 = t0.max(a);
                t1 = t1.min(b);
                if t0 > t1 {
                    return None;
                }
            }
        }
        Some(t0)
    }
}

/// The scene as geometry.
#[derive(Debug, Clone)]
pub struct World {
    /// Everything static the laser can hit (glass is not in it).
    pub bvh: Bvh,
    /// Glass panes, in their walls' middle planes: what the `ghosts`
    /// artefact reflects off ([`World::cast_glass`]); the laser passes them otherwise.
    pub glass: Bvh,
    /// Walkable surfaces only (slab tops, treads, landings, ramps, platforms).
    pub walk: Bvh,
    /// Element labels, indexed by [`Tri::elem`].
    pub labels: Vec<String>,
    /// Moving people.
    pub people: Vec<Mover>,
}

/// A laser return before noise.
#[derive(Debug, Clone, Copy)]
pub struct WorldHit {
    /// Distance.
    pub t: f64,
    /// Surface kind.
    pub surface: Surface,
    /// Unit normal of the surface (orientation arbitrary).
    pub normal: V3,
    /// Element index.
    pub elem: u32,
}

fn surface_of(code: u8) -> Surface {
    match code {
        1 => Surface::Floor,
        2 => Surface::Ceiling,
        3 => Surface::Wall,
        4 => Surface::DoorLeaf,
        5 => Surface::Stair,
        6 => Surface::Ramp,
        7 => Surface::Furniture,
        8 => Surface::Lamp,
        9 => Surface::Person,
        _ => Surface::Other,
    }
}

impl World {
    /// Nearest hit of the unit ray `o + t d` (`t < tmax`) at scan time `time` (s after start).
    #[inline]
    pub fn cast(&self, o: V3, d: V3, time: f64, tmax: f64) -> Option<WorldHit> {
        let mut best = self.bvh.intersect(o, d, 1e-6, tmax).map(|h| {
            let tri = &self.bvh.tris[h.tri as usize];
            WorldHit { t: h.t, surface: surface_of(tri.surface), normal: tri.normal(), elem: tri.elem }
        });
        for p in &self.people {
            let lim = best.map_or(tmax, |b| b.t);
            if let Some(t) = p.intersect(o, d, time, lim) {
                let (_, yaw) = p.at(time);
                // normal of the face hit: approximate by the box face nearest to the hit point
                let hp = o + d * t;
                let (c, _) = p.at(time);
                let (s, co) = yaw.sin_cos();
                let (dx, dy) = (hp.x - c[0], hp.y - c[1]);
                let (lx, ly) = (dx * co + dy * s, -dx * s + dy * co);
                let n = if (hp.z - p.z0 - p.size[2]).abs() < 1e-6 {
                    v3(0.0, 0.0, 1.0)
                } else if lx.abs() / (p.size[1] / 2.0) > ly.abs() / (p.size[0] / 2.0) {
                    v3(co, s, 0.0)
                } else {
                    v3(-s, co, 0.0)
                };
                best = Some(WorldHit { t, surface: Surface::Person, normal: n, elem: p.elem });
            }
        }
        best
    }

    /// Nearest glass pane on the unit ray `o + t d` before `tmax`: its
    /// distance and unit normal.
    pub fn cast_glass(&self, o: V3, d: V3, tmax: f64) -> Option<(f64, V3)> {
        self.glass.intersect(o, d, 1e-6, tmax).map(|h| (h.t, self.glass.tris[h.tri as usize].normal()))
    }

    /// z of the highest walkable surface below `(x, y, z_from)`, at most `depth` below.
    pub fn floor_below(&self, x: f64, y: f64, z_from: f64, depth: f64) -> Option<f64> {
        self.walk.intersect(v3(x, y, z_from), v3(0.0, 0.0, -1.0), 0.0, depth).map(|h| z_from - h.t)
    }

    /// Bounds of the static geometry.
    pub fn bounds(&self) -> (V3, V3) {
        self.bvh.bounds().unwrap_or((V3::default(), V3::default()))
    }
}

/// Accumulates triangles.
#[derive(Default)]
struct Builder {
    tris: Vec<Tri>,
    walk: Vec<Tri>,
    glass: Vec<Tri>,
    labels: Vec<String>,
}

impl Builder {
    fn elem(&mut self, label: String) -> u32 {
        self.labels.push(label);
        (self.labels.len() - 1) as u32
    }
    fn tri(&mut self, a: V3, b: V3, c: V3, s: Surface, e: u32, walkable: bool) {
        if (b - a).cross(c - a).norm() < 1e-12 {
            return;
        }
        let t = Tri::new(a, b, c, s as u8, e);
        self.tris.push(t);
        if walkable {
            self.walk.push(t);
        }
    }
    fn quad(&mut self, a: V3, b: V3, c: V3, d: V3, s: Surface, e: u32, walkable: bool) {
        self.tri(a, b, c, s, e, walkable);
        self.tri(a, c, d, s, e, walkable);
    }
    /// A parallelepiped `p + [0,1]A + [0,1]B + [0,1]C` (C vertical); top walkable if asked.
    fn boxy(&mut self, p: V3, a: V3, b: V3, c: V3, side: Surface, top: Surface, bottom: Surface, e: u32, walk_top: bool) {
        let q = [p, p + a, p + a + b, p + b];
        let r = [q[0] + c, q[1] + c, q[2] + c, q[3] + c];
        self.quad(q[0], q[1], q[2], q[3], bottom, e, false);
        self.quad(r[0], r[1], r[2], r[3], top, e, walk_top);
        for i in 0..4 {
            let j = (i + 1) % 4;
            self.quad(q[i], q[j], r[j], r[i], side, e, false);
        }
    }
    /// A vertical prism over a polygon with holes.
    fn prism(&mut self, outer: &[P2], holes: &[Vec<P2>], z0: f64, z1: f64, top: Surface, bottom: Surface, side: Surface, e: u32, walk_top: bool) {
        for t in triangulate(outer, holes) {
            let [a, b, c] = t;
            self.tri(v3(a[0], a[1], z1), v3(b[0], b[1], z1), v3(c[0], c[1], z1), top, e, walk_top);
            self.tri(v3(a[0], a[1], z0), v3(b[0], b[1], z0), v3(c[0], c[1], z0), bottom, e, false);
        }
        for ring in std::iter::once(outer).chain(holes.iter().map(|h| h.as_slice())) {
            for i in 0..ring.len() {
                let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                self.quad(v3(a[0], a[1], z0), v3(b[0], b[1], z0), v3(b[0], b[1], z1), v3(a[0], a[1], z1), side, e, false);
            }
        }
    }
}

/// Triangles covering `outer` minus `holes` (constrained Delaunay, spade).
pub fn triangulate(outer: &[P2], holes: &[Vec<P2>]) -> Vec<[P2; 3]> {
    let mut cdt: ConstrainedDelaunayTriangulation<Point2<f64>> = ConstrainedDelaunayTriangulation::new();
    for ring in std::iter::once(outer).chain(holes.iter().map(|h| h.as_slice())) {
        let hs: Vec<_> = ring.iter().map(|p| cdt.insert(Point2::new(p[0], p[1])).expect("finite vertex")).collect();
        for i in 0..hs.len() {
            let (a, b) = (hs[i], hs[(i + 1) % hs.len()]);
            if a != b && cdt.can_add_constraint(a, b) {
                cdt.add_constraint(a, b);
            }
        }
    }
    let mut out = Vec::new();
    for f in cdt.inner_faces() {
        let v = f.vertices().map(|v| {
            let p = v.position();
            [p.x, p.y]
        });
        let c = [(v[0][0] + v[1][0] + v[2][0]) / 3.0, (v[0][1] + v[1][1] + v[2][1]) / 3.0];
        if point_in_ring(c, outer) && !holes.iter().any(|h| point_in_ring(c, h)) {
            out.push(v);
        }
    }
    out
}

/// A wall's frame: unit direction `u`, left normal `v`.
pub fn wall_frame(w: &WallSpec) -> (P2, P2) {
    let l = w.length();
    let u = [(w.to[0] - w.from[0]) / l, (w.to[1] - w.from[1]) / l];
    (u, [-u[1], u[0]])
}

/// Top of an opening above the wall base.
pub fn opening_top(scene: &SceneFile, w: &WallSpec, o: &super::scene::OpeningSpec) -> f64 {
    match o.kind {
        OpeningKind::Full => scene.wall_height(w),
        _ => o.sill + o.height.unwrap_or(0.0),
    }
}

fn leaf_box(b: &mut Builder, w: &WallSpec, z_base: f64, span: (f64, f64), bottom: f64, top: f64, leaf: &LeafSpec, e: u32) {
    let (u, v) = wall_frame(w);
    let t = w.thickness;
    let du = if leaf.hinge == Hinge::Start { 1.0 } else { -1.0 };
    let sgn = if leaf.side == Side::Left { 1.0 } else { -1.0 };
    let th = leaf.angle.to_radians();
    let hu = if leaf.hinge == Hinge::Start { span.0 + 0.005 } else { span.1 - 0.005 };
    let hv = if leaf.angle == 0.0 { sgn * t / 2.0 } else { sgn * (t / 2.0 + 0.005) };
    let len = span.1 - span.0 - 0.01;
    // leaf direction and thickness direction in (u, v) wall coordinates
    let d = [du * th.cos(), sgn * th.sin()];
    let a = -90f64.to_radians() * du * sgn;
    let m = [d[0] * a.cos() - d[1] * a.sin(), d[0] * a.sin() + d[1] * a.cos()];
    let world = |c: [f64; 2]| [c[0] * u[0] + c[1] * v[0], c[0] * u[1] + c[1] * v[1]];
    let hp = [w.from[0] + hu * u[0] + hv * v[0], w.from[1] + hu * u[1] + hv * v[1]];
    let dw = world(d);
    let mw = world(m);
    b.boxy(
        v3(hp[0], hp[1], z_base + bottom + 0.005),
        v3(dw[0] * len, dw[1] * len, 0.0),
        v3(mw[0] * leaf.thickness, mw[1] * leaf.thickness, 0.0),
        v3(0.0, 0.0, top - bottom - 0.015),
        Surface::DoorLeaf,
        Surface::DoorLeaf,
        Surface::DoorLeaf,
        e,
        false,
    );
}

/// The leaves of an opening over `span` along its wall: the one leaf, or a
/// double door's two leaves on the two halves, the second hung on the other
/// end and swinging to the same side by `pair` degrees.
fn leaves(leaf: &LeafSpec, span: (f64, f64)) -> Vec<(LeafSpec, (f64, f64))> {
    let Some(second) = leaf.pair else {
        return vec![(leaf.clone(), span)];
    };
    let mid = (span.0 + span.1) / 2.0;
    let (own, other) = match leaf.hinge {
        Hinge::Start => ((span.0, mid), (mid, span.1)),
        Hinge::End => ((mid, span.1), (span.0, mid)),
    };
    let other_hinge = if leaf.hinge == Hinge::Start { Hinge::End } else { Hinge::Start };
    let single = LeafSpec { pair: None, ..leaf.clone() };
    vec![(single.clone(), own), (LeafSpec { angle: second, hinge: other_hinge, ..single }, other)]
}

/// Build the geometry of a validated scene.
pub fn build_world(scene: &SceneFile) -> World {
    let mut b = Builder::default();
    let ns = scene.storeys.len();
    for (i, s) in scene.storeys.iter().enumerate() {
        let e = b.elem(format!("storey[{}] ({:?}) floor slab", i, s.id));
        b.prism(&s.footprint, &s.holes, s.floor_z - s.slab, s.floor_z, Surface::Floor, Surface::Ceiling, Surface::Other, e, true);
        if i + 1 == ns {
            let e = b.elem(format!("storey[{}] ({:?}) roof", i, s.id));
            let z = s.floor_z + s.height;
            b.prism(&s.footprint, &[], z, z + s.roof, Surface::Other, Surface::Ceiling, Surface::Other, e, false);
        }
    }
    for (i, w) in scene.walls.iter().enumerate() {
        let st = &scene.storeys[scene.storey_index(&w.storey).unwrap()];
        let e = b.elem(w.label(i));
        let (u, v) = wall_frame(w);
        let len = w.length();
        let h = scene.wall_height(w);
        let z0 = st.floor_z + w.base;
        let ext = if w.caps { w.thickness / 2.0 } else { 0.0 };
        let t = w.thickness;
        let piece = |b: &mut Builder, s0: f64, s1: f64, w0: f64, w1: f64| {
            if s1 - s0 < 1e-6 || w1 - w0 < 1e-6 {
                return;
            }
            let p = [w.from[0] + s0 * u[0] - t / 2.0 * v[0], w.from[1] + s0 * u[1] - t / 2.0 * v[1]];
            b.boxy(
                v3(p[0], p[1], z0 + w0),
                v3(u[0] * (s1 - s0), u[1] * (s1 - s0), 0.0),
                v3(v[0] * t, v[1] * t, 0.0),
                v3(0.0, 0.0, w1 - w0),
                Surface::Wall,
                Surface::Wall,
                Surface::Wall,
                e,
                false,
            );
        };
        let mut ops: Vec<_> = w.openings.iter().collect();
        ops.sort_by(|a, c| a.at.total_cmp(&c.at));
        let mut cur = -ext;
        for o in &ops {
            let (a, c) = (o.at - o.width / 2.0, o.at + o.width / 2.0);
            let top = opening_top(scene, w, o);
            piece(&mut b, cur, a, 0.0, h);
            piece(&mut b, a, c, 0.0, o.sill);
            piece(&mut b, a, c, top, h);
            cur = c;
        }
        piece(&mut b, cur, len + ext, 0.0, h);
        for o in w.openings.iter().filter(|o| o.kind == OpeningKind::Glass) {
            let top = opening_top(scene, w, o);
            let at = |s0: f64, zz: f64| v3(w.from[0] + s0 * u[0], w.from[1] + s0 * u[1], z0 + zz);
            let (a, c) = (o.at - o.width / 2.0, o.at + o.width / 2.0);
            let q = [at(a, o.sill), at(c, o.sill), at(c, top), at(a, top)];
            b.glass.push(Tri::new(q[0], q[1], q[2], Surface::Other as u8, e));
            b.glass.push(Tri::new(q[0], q[2], q[3], Surface::Other as u8, e));
        }
        for (j, o) in w.openings.iter().enumerate() {
            let leaf = match (&o.leaf, o.kind) {
                (Some(l), _) => Some(l.clone()),
                (None, OpeningKind::Closed) => Some(LeafSpec { angle: 0.0, hinge: Hinge::Start, side: Side::Left, thickness: 0.04, pair: None }),
                _ => None,
            };
            if let Some(l) = leaf {
                let le = b.elem(format!("{}.opening[{}] leaf", w.label(i), j));
                let top = opening_top(scene, w, o);
                let span = (o.at - o.width / 2.0, o.at + o.width / 2.0);
                for (leaf, span) in leaves(&l, span) {
                    leaf_box(&mut b, w, z0, span, o.sill, top, &leaf, le);
                }
            }
        }
    }
    for (i, s) in scene.stairs.iter().enumerate() {
        let e = b.elem(format!("stair[{}] ({:?})", i, s.id));
        let lo = &scene.storeys[scene.storey_index(&s.storey).unwrap()];
        let hi = &scene.storeys[scene.storey_index(&s.to_storey).unwrap()];
        let n: u32 = s.flights.iter().map(|f| f.steps).sum();
        let rise = (hi.floor_z - lo.floor_z) / n as f64;
        let mut k0 = 0u32;
        for (fi, f) in s.flights.iter().enumerate() {
            let h = f.heading.to_radians();
            let d = [h.cos(), h.sin()];
            let nn = [-d[1], d[0]];
            for k in 0..f.steps {
                let ztop = lo.floor_z + (k0 + k + 1) as f64 * rise;
                let s0 = k as f64 * s.run;
                let p = [f.start[0] + s0 * d[0] - s.width / 2.0 * nn[0], f.start[1] + s0 * d[1] - s.width / 2.0 * nn[1]];
                b.boxy(
                    v3(p[0], p[1], lo.floor_z),
                    v3(d[0] * s.run, d[1] * s.run, 0.0),
                    v3(nn[0] * s.width, nn[1] * s.width, 0.0),
                    v3(0.0, 0.0, ztop - lo.floor_z),
                    Surface::Stair,
                    Surface::Stair,
                    Surface::Stair,
                    e,
                    true,
                );
            }
            k0 += f.steps;
            if let Some(l) = s.landings.get(fi) {
                let z = lo.floor_z + k0 as f64 * rise;
                b.prism(l, &[], lo.floor_z, z, Surface::Stair, Surface::Stair, Surface::Stair, e, true);
            }
        }
    }
    for (i, r) in scene.ramps.iter().enumerate() {
        let e = b.elem(format!("ramp[{}] ({:?})", i, r.id));
        let st = &scene.storeys[scene.storey_index(&r.storey).unwrap()];
        let (zf, za, zb) = (st.floor_z, st.floor_z + r.base, st.floor_z + r.base + r.rise);
        let len = ((r.to[0] - r.from[0]).powi(2) + (r.to[1] - r.from[1]).powi(2)).sqrt();
        let d = [(r.to[0] - r.from[0]) / len, (r.to[1] - r.from[1]) / len];
        let nn = [-d[1] * r.width / 2.0, d[0] * r.width / 2.0];
        let a1 = [r.from[0] - nn[0], r.from[1] - nn[1]];
        let a2 = [r.from[0] + nn[0], r.from[1] + nn[1]];
        let b1 = [r.to[0] - nn[0], r.to[1] - nn[1]];
        let b2 = [r.to[0] + nn[0], r.to[1] + nn[1]];
        let p = |q: P2, z: f64| v3(q[0], q[1], z);
        b.quad(p(a1, za), p(b1, zb), p(b2, zb), p(a2, za), Surface::Ramp, e, true);
        b.quad(p(a1, zf), p(b1, zf), p(b1, zb), p(a1, za), Surface::Ramp, e, false);
        b.quad(p(a2, zf), p(b2, zf), p(b2, zb), p(a2, za), Surface::Ramp, e, false);
        b.quad(p(b1, zf), p(b2, zf), p(b2, zb), p(b1, zb), Surface::Ramp, e, false);
        if za > zf + 1e-6 {
            b.quad(p(a1, zf), p(a2, zf), p(a2, za), p(a1, za), Surface::Ramp, e, false);
        }
    }
    for (i, pl) in scene.platforms.iter().enumerate() {
        let e = b.elem(format!("platform[{}]", i));
        let st = &scene.storeys[scene.storey_index(&pl.storey).unwrap()];
        b.prism(&pl.polygon, &[], st.floor_z, st.floor_z + pl.height, Surface::Floor, Surface::Other, Surface::Other, e, true);
    }
    for (i, f) in scene.furniture.iter().enumerate() {
        let e = b.elem(format!("furniture[{}]", i));
        let st = &scene.storeys[scene.storey_index(&f.storey).unwrap()];
        let r = f.rotation.to_radians();
        let (ax, ay) = ([r.cos(), r.sin()], [-r.sin(), r.cos()]);
        let z0 = st.floor_z + f.base;
        let corner = |sx: f64, sy: f64| [f.center[0] + sx * ax[0] + sy * ay[0], f.center[1] + sx * ax[1] + sy * ay[1]];
        let add = |b: &mut Builder, cx: f64, cy: f64, lx: f64, ly: f64, zz0: f64, hh: f64| {
            let p = corner(cx - lx / 2.0, cy - ly / 2.0);
            b.boxy(
                v3(p[0], p[1], zz0),
                v3(ax[0] * lx, ax[1] * lx, 0.0),
                v3(ay[0] * ly, ay[1] * ly, 0.0),
                v3(0.0, 0.0, hh),
                Surface::Furniture,
                Surface::Furniture,
                Surface::Furniture,
                e,
                false,
            );
        };
        let [sx, sy, sz] = f.size;
        match f.shape {
            FurnitureShape::Box => add(&mut b, 0.0, 0.0, sx, sy, z0, sz),
            FurnitureShape::Table => {
                let top = 0.04f64.min(sz / 2.0);
                add(&mut b, 0.0, 0.0, sx, sy, z0 + sz - top, top);
                let (lx, ly) = (sx / 2.0 - 0.075, sy / 2.0 - 0.075);
                for (cx, cy) in [(-lx, -ly), (lx, -ly), (lx, ly), (-lx, ly)] {
                    add(&mut b, cx, cy, 0.05, 0.05, z0, sz - top);
                }
            }
        }
    }
    for (i, l) in scene.lamps.iter().enumerate() {
        let e = b.elem(format!("lamp[{}]", i));
        let st = &scene.storeys[scene.storey_index(&l.storey).unwrap()];
        let z0 = st.floor_z + l.bottom;
        let p = v3(l.center[0] - l.size[0] / 2.0, l.center[1] - l.size[1] / 2.0, z0);
        b.boxy(p, v3(l.size[0], 0.0, 0.0), v3(0.0, l.size[1], 0.0), v3(0.0, 0.0, l.thickness), Surface::Lamp, Surface::Lamp, Surface::Lamp, e, false);
        let zc = st.floor_z + st.height;
        let c = v3(l.center[0] - 0.005, l.center[1] - 0.005, z0 + l.thickness);
        b.boxy(c, v3(0.01, 0.0, 0.0), v3(0.0, 0.01, 0.0), v3(0.0, 0.0, zc - z0 - l.thickness), Surface::Lamp, Surface::Lamp, Surface::Lamp, e, false);
    }
    let mut people = Vec::new();
    for (i, p) in scene.people.iter().enumerate() {
        let e = b.elem(format!("person[{}]", i));
        let st = &scene.storeys[scene.storey_index(&p.storey).unwrap()];
        let mut cum = vec![0.0];
        for k in 1..p.path.len() {
            let (a, c) = (p.path[k - 1], p.path[k]);
            cum.push(cum[k - 1] + ((c[0] - a[0]).powi(2) + (c[1] - a[1]).powi(2)).sqrt());
        }
        people.push(Mover { path: p.path.clone(), cum, speed: p.speed, start: p.start, mode: p.mode, size: p.size, z0: st.floor_z, elem: e });
    }
    World { bvh: Bvh::build(b.tris), walk: Bvh::build(b.walk), glass: Bvh::build(b.glass), labels: b.labels, people }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn triangulation_covers_polygon_minus_hole() {
        let outer = vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]];
        let hole = vec![[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]];
        let tris = triangulate(&outer, std::slice::from_ref(&hole));
        let a: f64 = tris.iter().map(|t| super::super::geom::area(&t[..])).sum();
        assert!((a - 11.0).abs() < 1e-9, "{a}");
    }

    #[test]
    fn pingpong_person_comes_back() {
        let m = Mover { path: vec![[0.0, 0.0], [10.0, 0.0]], cum: vec![0.0, 10.0], speed: 1.0, start: 2.0, mode: PersonMode::Pingpong, size: [0.5, 0.3, 1.8], z0: 0.0, elem: 0 };
        assert!((m.at(0.0).0[0]).abs() < 1e-12);
        assert!((m.at(7.0).0[0] - 5.0).abs() < 1e-12);
        assert!((m.at(17.0).0[0] - 5.0).abs() < 1e-12);
        assert!((m.at(17.0).1 - std::f64::consts::PI).abs() < 1e-12);
        // a ray along -y at x = 5 hits the person at t = 7 s, not at t = 0 s
        let o = v3(5.0, 3.0, 1.0);
        let d = v3(0.0, -1.0, 0.0);
        assert!((m.intersect(o, d, 7.0, 30.0).unwrap() - 2.75).abs() < 1e-9);
        assert!(m.intersect(o, d, 0.0, 30.0).is_none());
    }

    #[test]
    fn a_double_door_hangs_two_half_leaves_on_opposite_ends() {
        let one = LeafSpec { angle: 90.0, hinge: Hinge::End, side: Side::Right, thickness: 0.04, pair: None };
        assert_eq!(leaves(&one, (1.0, 2.0)).len(), 1);
        let two = LeafSpec { pair: Some(0.0), ..one };
        let l = leaves(&two, (1.0, 2.8));
        assert_eq!(l.len(), 2);
        assert_eq!((l[0].0.hinge, l[0].1, l[0].0.angle), (Hinge::End, (1.9, 2.8), 90.0));
        assert_eq!((l[1].0.hinge, l[1].1, l[1].0.angle), (Hinge::Start, (1.0, 1.9), 0.0));
        assert!(l.iter().all(|(x, _)| x.side == Side::Right && x.pair.is_none()));
    }
}
