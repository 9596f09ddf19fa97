//! Ground truth (`truth.json`, format in CONTRACT.md): doors, spaces and
//! stairs, with `walked` and `visited` taken from the trajectory as written.
//!
//! * A space's `polygon` is the walkable floor outline on the inside faces of
//!   the walls: given directly (`polygon`) or derived from an `outline` on
//!   wall centre lines, each edge that lies on a wall's centre line being
//!   moved inwards by half that wall's thickness (open edges stay put).
//! * A door's `center` is the middle of the opening on the wall's centre line
//!   at the level of its threshold (for glass: of the floor); its `spaces`
//!   are the spaces 0.15 m beyond either face of the wall (unless given).
//!   It is `walked` when a segment between consecutive trajectory samples
//!   crosses the opening's centre-line segment at that level.
//! * A stair's `bottom` is the foot of its first riser on the lower floor and
//!   `top` the head of its last tread on the upper floor; ramps are listed too
//!   (bottom and top edge centres). Their `spaces` are the spaces 0.4 m beyond.
//! * A space is `visited` when a trajectory sample lies inside its polygon at
//!   its level (for stairs and slopes: anywhere between its bottom and top).

use serde::Serialize;

use super::SimError;
use super::build::{opening_top, wall_frame};
use super::geom::{P2, ccw, point_in_ring, ring_is_simple, segments_intersect, signed_area2};
use super::scene::{OpeningKind, SceneFile, SpaceKindSpec, invalid};

/// A resolved space (scene-local).
#[derive(Debug, Clone)]
pub struct RSpace {
    /// Id.
    pub id: String,
    /// Kind.
    pub kind: SpaceKindSpec,
    /// Floor level (bottom for stairs and slopes).
    pub floor_z: f64,
    /// Top level (= floor_z for flat spaces; top of the stair or ramp it holds otherwise).
    pub top_z: f64,
    /// Inside-face polygon, counter-clockwise.
    pub polygon: Vec<P2>,
}

/// A resolved opening (scene-local).
#[derive(Debug, Clone)]
pub struct RDoor {
    /// Id.
    pub id: String,
    /// Kind.
    pub kind: OpeningKind,
    /// Opening ends on the wall centre line.
    pub seg: (P2, P2),
    /// Centre on the centre line.
    pub center: P2,
    /// Floor level of the opening.
    pub z: f64,
    /// Clear width.
    pub width: f64,
    /// Clear height.
    pub height: f64,
    /// The wall's label.
    pub wall: String,
    /// The spaces it joins.
    pub spaces: Vec<String>,
}

/// A resolved stair or ramp (scene-local).
#[derive(Debug, Clone)]
pub struct RStair {
    /// Id.
    pub id: String,
    /// Foot of the first riser, on the lower floor.
    pub bottom: [f64; 3],
    /// Head of the last tread, on the upper floor.
    pub top: [f64; 3],
    /// The spaces it joins.
    pub spaces: Vec<String>,
}

/// Offset an outline on wall centre lines to the inside faces.
pub fn inset_outline(scene: &SceneFile, storey: &str, outline: &[P2], file: &str, el: &str) -> Result<Vec<P2>, SimError> {
    let ring = ccw(outline);
    let n = ring.len();
    let mut lines = Vec::with_capacity(n); // (point, dir)
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let d = [(b[0] - a[0]) / l, (b[1] - a[1]) / l];
        let inward = [-d[1], d[0]];
        let mut off: Option<f64> = None;
        for w in scene.walls.iter().filter(|w| w.storey == storey) {
            let (u, v) = wall_frame(w);
            let dist = |p: P2| ((p[0] - w.from[0]) * v[0] + (p[1] - w.from[1]) * v[1]).abs();
            if dist(a) > 1e-3 || dist(b) > 1e-3 {
                continue;
            }
            let proj = |p: P2| (p[0] - w.from[0]) * u[0] + (p[1] - w.from[1]) * u[1];
            let (pa, pb) = (proj(a).min(proj(b)), proj(a).max(proj(b)));
            let ext = if w.caps { w.thickness / 2.0 } else { 0.0 };
            if pb <= -ext + 1e-6 || pa >= w.length() + ext - 1e-6 {
                continue;
            }
            match off {
                Some(o) if (o - w.thickness / 2.0).abs() > 1e-6 => {
                    return Err(invalid(file, el, format!("outline edge {} lies on walls of different thickness", i + 1)));
                }
                _ => off = Some(w.thickness / 2.0),
            }
        }
        let o = off.unwrap_or(0.0);
        lines.push(([a[0] + inward[0] * o, a[1] + inward[1] * o], d));
    }
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let (p1, d1) = lines[(i + n - 1) % n];
        let (p2, d2) = lines[i];
        let cr = d1[0] * d2[1] - d1[1] * d2[0];
        if cr.abs() < 1e-9 {
            out.push(p2);
        } else {
            let t = ((p2[0] - p1[0]) * d2[1] - (p2[1] - p1[1]) * d2[0]) / cr;
            out.push([p1[0] + t * d1[0], p1[1] + t * d1[1]]);
        }
    }
    if !ring_is_simple(&out) || signed_area2(&out) <= 0.0 {
        return Err(invalid(file, el, "the outline moved to the inside wall faces is no longer a simple polygon (walls too thick for it?)"));
    }
    Ok(out)
}

fn round4(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

/// Resolve spaces, doors and stairs of a validated scene.
pub fn resolve(scene: &SceneFile, file: &str) -> Result<(Vec<RSpace>, Vec<RDoor>, Vec<RStair>), SimError> {
    let mut spaces = Vec::new();
    for (i, s) in scene.spaces.iter().enumerate() {
        let el = format!("space[{}] ({:?})", i, s.id);
        let st = &scene.storeys[scene.storey_index(&s.storey).unwrap()];
        let polygon = match (&s.outline, &s.polygon) {
            (Some(o), _) => inset_outline(scene, &s.storey, o, file, &el)?,
            (_, Some(p)) => ccw(p),
            _ => unreachable!("validated"),
        };
        let z = st.floor_z + s.floor;
        spaces.push(RSpace { id: s.id.clone(), kind: s.kind, floor_z: z, top_z: z, polygon });
    }
    // stairs and ramps
    let mut stairs = Vec::new();
    for s in &scene.stairs {
        let lo = &scene.storeys[scene.storey_index(&s.storey).unwrap()];
        let hi = &scene.storeys[scene.storey_index(&s.to_storey).unwrap()];
        let f0 = &s.flights[0];
        let fl = s.flights.last().unwrap();
        let h = fl.heading.to_radians();
        let end = [fl.start[0] + h.cos() * s.run * fl.steps as f64, fl.start[1] + h.sin() * s.run * fl.steps as f64];
        let h0 = f0.heading.to_radians();
        let probe_lo = [f0.start[0] - h0.cos() * 0.4, f0.start[1] - h0.sin() * 0.4];
        let probe_hi = [end[0] + h.cos() * 0.4, end[1] + h.sin() * 0.4];
        stairs.push((s.id.clone(), [f0.start[0], f0.start[1], lo.floor_z], [end[0], end[1], hi.floor_z], probe_lo, probe_hi, s.spaces.clone(), format!("stair {:?}", s.id)));
    }
    for r in &scene.ramps {
        let st = &scene.storeys[scene.storey_index(&r.storey).unwrap()];
        let len = ((r.to[0] - r.from[0]).powi(2) + (r.to[1] - r.from[1]).powi(2)).sqrt();
        let d = [(r.to[0] - r.from[0]) / len, (r.to[1] - r.from[1]) / len];
        let z0 = st.floor_z + r.base;
        stairs.push((
            r.id.clone(),
            [r.from[0], r.from[1], z0],
            [r.to[0], r.to[1], z0 + r.rise],
            [r.from[0] - d[0] * 0.4, r.from[1] - d[1] * 0.4],
            [r.to[0] + d[0] * 0.4, r.to[1] + d[1] * 0.4],
            r.spaces.clone(),
            format!("ramp {:?}", r.id),
        ));
    }
    // top of stair/slope spaces: the highest stair end inside or within 1 m
    for s in spaces.iter_mut().filter(|s| s.kind.is_stairy()) {
        for st in &stairs {
            for end in [st.1, st.2] {
                let near = point_in_ring([end[0], end[1]], &s.polygon) || super::geom::dist_point_ring([end[0], end[1]], &s.polygon) < 1.0;
                if near && end[2] >= s.floor_z - 0.05 {
                    s.top_z = s.top_z.max(end[2]);
                }
            }
        }
    }
    let find_flat = |p: P2, z: f64| -> Option<String> {
        spaces.iter().find(|s| !s.kind.is_stairy() && (s.floor_z - z).abs() < 0.35 && point_in_ring(p, &s.polygon)).map(|s| s.id.clone())
    };
    let find_any = |p: P2, z: f64| -> Option<String> {
        find_flat(p, z).or_else(|| {
            spaces.iter().find(|s| s.kind.is_stairy() && z > s.floor_z - 0.35 && z < s.top_z + 0.35 && point_in_ring(p, &s.polygon)).map(|s| s.id.clone())
        })
    };
    let mut rstairs = Vec::new();
    for (id, bottom, top, plo, phi, given, el) in stairs {
        let sp = match given {
            Some(g) => g,
            None => {
                let a = find_flat(plo, bottom[2]).ok_or_else(|| invalid(file, &el, format!("no space found 0.4 m before the bottom ({:.2}, {:.2}); give spaces = [..]", plo[0], plo[1])))?;
                let b = find_flat(phi, top[2]).ok_or_else(|| invalid(file, &el, format!("no space found 0.4 m beyond the top ({:.2}, {:.2}); give spaces = [..]", phi[0], phi[1])))?;
                vec![a, b]
            }
        };
        rstairs.push(RStair { id, bottom, top, spaces: sp });
    }
    // doors
    let mut doors = Vec::new();
    let mut n = 0;
    for (i, w) in scene.walls.iter().enumerate() {
        let st = &scene.storeys[scene.storey_index(&w.storey).unwrap()];
        let (u, v) = wall_frame(w);
        for (j, o) in w.openings.iter().enumerate() {
            n += 1;
            let el = format!("{}.opening[{}]", w.label(i), j);
            let id = o.id.clone().unwrap_or_else(|| format!("d{n}"));
            let at = |s: f64| [w.from[0] + s * u[0], w.from[1] + s * u[1]];
            let c = at(o.at);
            let base = st.floor_z + w.base;
            let z = if o.kind == OpeningKind::Glass { st.floor_z } else { base + o.sill };
            let height = opening_top(scene, w, o) - o.sill;
            let sp = match &o.spaces {
                Some(g) => g.clone(),
                None => {
                    let off = w.thickness / 2.0 + 0.15;
                    let mut v2 = Vec::new();
                    for sgn in [1.0, -1.0] {
                        if let Some(s) = find_any([c[0] + sgn * v[0] * off, c[1] + sgn * v[1] * off], z) {
                            v2.push(s);
                        }
                    }
                    if v2.is_empty() {
                        return Err(invalid(file, el, "no space on either side of the opening; give spaces = [..]"));
                    }
                    v2
                }
            };
            doors.push(RDoor {
                id,
                kind: o.kind,
                seg: (at(o.at - o.width / 2.0), at(o.at + o.width / 2.0)),
                center: c,
                z,
                width: o.width,
                height,
                wall: el,
                spaces: sp,
            });
        }
    }
    let mut seen = std::collections::HashSet::new();
    for d in &doors {
        if !seen.insert(d.id.clone()) {
            return Err(invalid(file, &d.wall, format!("door id {:?} is used twice (automatic ids are d<n>)", d.id)));
        }
    }
    Ok((spaces, doors, rstairs))
}

/// Trajectory samples as `(x, y, floor z)` in scene-local coordinates (with drift in x, y).
pub type TrackSample = [f64; 3];

/// Whether the track crosses the door's opening.
pub fn door_walked(d: &RDoor, track: &[TrackSample]) -> Option<usize> {
    (1..track.len()).find(|&i| {
        let (a, b) = (track[i - 1], track[i]);
        (a[2] - d.z).abs() < 0.5 && segments_intersect([a[0], a[1]], [b[0], b[1]], d.seg.0, d.seg.1)
    })
}

/// Whether the track enters the space.
pub fn space_visited(s: &RSpace, track: &[TrackSample]) -> bool {
    track.iter().any(|p| {
        let zok = if s.kind.is_stairy() { p[2] > s.floor_z - 0.35 && p[2] < s.top_z + 0.35 } else { (p[2] - s.floor_z).abs() < 0.35 };
        zok && point_in_ring([p[0], p[1]], &s.polygon)
    })
}

#[derive(Serialize)]
struct JDoor {
    id: String,
    center: [f64; 3],
    width: f64,
    height: f64,
    walked: bool,
    kind: &'static str,
    spaces: Vec<String>,
}
#[derive(Serialize)]
struct JSpace {
    id: String,
    kind: &'static str,
    floor_z: f64,
    polygon: Vec<[f64; 2]>,
    visited: bool,
}
#[derive(Serialize)]
struct JStair {
    id: String,
    bottom: [f64; 3],
    top: [f64; 3],
    spaces: Vec<String>,
}
#[derive(Serialize)]
struct JTruth {
    units: &'static str,
    srid: i32,
    doors: Vec<JDoor>,
    spaces: Vec<JSpace>,
    stairs: Vec<JStair>,
}

/// The truth.json text (world coordinates: `origin` added) and the ids of walked doors.
pub fn truth_json(scene: &SceneFile, spaces: &[RSpace], doors: &[RDoor], stairs: &[RStair], track: &[TrackSample], file: &str) -> Result<(String, Vec<String>), SimError> {
    let o = scene.origin;
    let mut walked = Vec::new();
    let mut jd = Vec::new();
    for d in doors {
        let w = door_walked(d, track);
        if let Some(i) = w {
            if !d.kind.passable() {
                let p = track[i];
                return Err(invalid(file, "walk", format!("walks through the {} door {:?} ({}) near ({:.2}, {:.2})", d.kind.as_str(), d.id, d.wall, p[0], p[1])));
            }
            walked.push(d.id.clone());
        }
        jd.push(JDoor {
            id: d.id.clone(),
            center: [round4(d.center[0] + o[0]), round4(d.center[1] + o[1]), round4(d.z + o[2])],
            width: round4(d.width),
            height: round4(d.height),
            walked: w.is_some(),
            kind: d.kind.as_str(),
            spaces: d.spaces.clone(),
        });
    }
    let js = spaces
        .iter()
        .map(|s| JSpace {
            id: s.id.clone(),
            kind: s.kind.as_str(),
            floor_z: round4(s.floor_z + o[2]),
            polygon: s.polygon.iter().map(|p| [round4(p[0] + o[0]), round4(p[1] + o[1])]).collect(),
            visited: space_visited(s, track),
        })
        .collect();
    let jst = stairs
        .iter()
        .map(|s| JStair {
            id: s.id.clone(),
            bottom: [round4(s.bottom[0] + o[0]), round4(s.bottom[1] + o[1]), round4(s.bottom[2] + o[2])],
            top: [round4(s.top[0] + o[0]), round4(s.top[1] + o[1]), round4(s.top[2] + o[2])],
            spaces: s.spaces.clone(),
        })
        .collect();
    let t = JTruth { units: "m", srid: scene.srid, doors: jd, spaces: js, stairs: jst };
    let mut s = serde_json::to_string_pretty(&t).expect("serialisable");
    s.push('\n');
    Ok((s, walked))
}
