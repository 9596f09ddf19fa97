//! The checks of [`SceneFile::validate`]: every element of a scene, the
//! first problem named with its element (`wall[3]: thickness must be > 0`).

use std::collections::HashSet;

use super::{OpeningKind, SceneFile};
use crate::SimError;
use crate::geom::{P2, area, point_in_ring, ring_is_simple};

/// Which element an error is about and why.
pub(crate) fn invalid(file: &str, element: impl Into<String>, message: impl Into<String>) -> SimError {
    SimError::Invalid { file: file.to_string(), element: element.into(), message: message.into() }
}

fn finite2(p: P2) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

fn check_ring(file: &str, el: &str, what: &str, ring: &[P2]) -> Result<(), SimError> {
    if ring.len() < 3 {
        return Err(invalid(file, el, format!("{what} needs at least 3 points, has {}", ring.len())));
    }
    if !ring.iter().all(|p| finite2(*p)) {
        return Err(invalid(file, el, format!("{what} has a non-finite coordinate")));
    }
    if !ring_is_simple(ring) {
        return Err(invalid(file, el, format!("{what} intersects itself (or repeats a point)")));
    }
    if area(ring) < 1e-6 {
        return Err(invalid(file, el, format!("{what} has no area")));
    }
    Ok(())
}

impl SceneFile {
    /// Check every element; the first problem found is returned.
    pub fn validate(&self, file: &str) -> Result<(), SimError> {
        let sc = &self.scanner;
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !self.origin.iter().all(|v| v.is_finite()) {
            return Err(invalid(file, "origin", "must be finite"));
        }
        if sc.points_per_second == 0 || sc.points_per_second > 2_000_000 {
            return Err(invalid(file, "scanner", "points_per_second must be in 1..=2000000"));
        }
        if !pos(sc.min_range) || !(sc.range > sc.min_range) || !sc.range.is_finite() {
            return Err(invalid(file, "scanner", "need 0 < min_range < range"));
        }
        if !(sc.noise >= 0.0 && sc.noise < 1.0) || !(sc.drift >= 0.0 && sc.drift < 10.0) || !(sc.sway >= 0.0 && sc.sway < 0.5) {
            return Err(invalid(file, "scanner", "noise, drift and sway must be >= 0 (and small)"));
        }
        if !pos(sc.head_rate) || !pos(sc.line_rate) || !pos(sc.pose_rate) || !(sc.fov > 0.0 && sc.fov <= 360.0) || !sc.start_time.is_finite() {
            return Err(invalid(file, "scanner", "head_rate, line_rate, pose_rate must be > 0; fov in (0, 360]"));
        }
        if (sc.points_per_second as f64 / sc.line_rate) < 1.0 {
            return Err(invalid(file, "scanner", "points_per_second must be at least line_rate"));
        }
        if self.storeys.is_empty() {
            return Err(invalid(file, "storey", "at least one [[storey]] is required"));
        }
        let mut ids = HashSet::new();
        for (i, s) in self.storeys.iter().enumerate() {
            let el = format!("storey[{}] ({:?})", i, s.id);
            if !ids.insert(s.id.as_str()) {
                return Err(invalid(file, el, "duplicate storey id"));
            }
            if !pos(s.height) || !pos(s.slab) || !pos(s.roof) || !s.floor_z.is_finite() {
                return Err(invalid(file, el, "height, slab and roof must be > 0"));
            }
            check_ring(file, &el, "footprint", &s.footprint)?;
            for (h, hole) in s.holes.iter().enumerate() {
                check_ring(file, &el, &format!("holes[{h}]"), hole)?;
                if !hole.iter().all(|p| point_in_ring(*p, &s.footprint)) {
                    return Err(invalid(file, el, format!("holes[{h}] is not inside the footprint")));
                }
            }
            if i > 0 {
                let below = &self.storeys[i - 1];
                let ceiling = below.floor_z + below.height;
                if (s.floor_z - s.slab - ceiling).abs() > 1e-3 {
                    return Err(invalid(
                        file,
                        el,
                        format!(
                            "floor_z - slab = {:.3} must equal the ceiling of storey {:?} (floor_z + height = {:.3})",
                            s.floor_z - s.slab,
                            below.id,
                            ceiling
                        ),
                    ));
                }
            }
        }
        let storey = |el: &str, id: &str| -> Result<usize, SimError> {
            self.storey_index(id).ok_or_else(|| invalid(file, el, format!("unknown storey {id:?}")))
        };
        let mut door_ids = HashSet::new();
        for (i, w) in self.walls.iter().enumerate() {
            let el = w.label(i);
            let si = storey(&el, &w.storey)?;
            if !finite2(w.from) || !finite2(w.to) {
                return Err(invalid(file, el, "from/to must be finite"));
            }
            if !pos(w.thickness) {
                return Err(invalid(file, el, "thickness must be > 0"));
            }
            let len = w.length();
            if len < 1e-3 {
                return Err(invalid(file, el, "from and to are the same point"));
            }
            if !(w.base >= 0.0) {
                return Err(invalid(file, el, "base must be >= 0"));
            }
            let h = self.wall_height(w);
            if !pos(h) || w.base + h > self.storeys[si].height + 1e-6 {
                return Err(invalid(file, el, format!("height must be > 0 and base + height <= storey height {}", self.storeys[si].height)));
            }
            let mut spans: Vec<(f64, f64, usize)> = Vec::new();
            for (j, o) in w.openings.iter().enumerate() {
                let oel = format!("{el}.opening[{j}]");
                if !pos(o.width) {
                    return Err(invalid(file, oel, "width must be > 0"));
                }
                let (a, b) = (o.at - o.width / 2.0, o.at + o.width / 2.0);
                if a < 0.0 - 1e-9 || b > len + 1e-9 {
                    return Err(invalid(file, oel, format!("spans {a:.3}..{b:.3} along the wall, outside 0..{len:.3}")));
                }
                if !(o.sill >= 0.0) {
                    return Err(invalid(file, oel, "sill must be >= 0"));
                }
                let top = match (o.kind, o.height) {
                    (OpeningKind::Full, None) => h,
                    (OpeningKind::Full, Some(oh)) => {
                        if (o.sill + oh - h).abs() > 1e-3 {
                            return Err(invalid(file, oel, "a full opening runs to the top of the wall: leave out height"));
                        }
                        h
                    }
                    (_, None) => return Err(invalid(file, oel, "height is required")),
                    (_, Some(oh)) => {
                        if !pos(oh) {
                            return Err(invalid(file, oel, "height must be > 0"));
                        }
                        o.sill + oh
                    }
                };
                if top > h + 1e-6 {
                    return Err(invalid(file, oel, format!("sill + height = {top:.3} is above the wall ({h:.3})")));
                }
                if o.kind == OpeningKind::Lintel && top > h - 0.01 {
                    return Err(invalid(file, oel, "a lintel door needs wall above it: use kind = \"full\""));
                }
                if let Some(l) = &o.leaf {
                    if o.kind == OpeningKind::Glass {
                        return Err(invalid(file, oel, "a glass pane has no leaf"));
                    }
                    if l.pair.is_some_and(|a| !(0.0..=180.0).contains(&a)) {
                        return Err(invalid(file, oel, "the second leaf's angle (pair) must be in 0..=180"));
                    }
                    if !(0.0..=180.0).contains(&l.angle) || !pos(l.thickness) {
                        return Err(invalid(file, oel, "leaf angle must be in 0..=180 and thickness > 0"));
                    }
                    if o.kind == OpeningKind::Closed && l.angle != 0.0 {
                        return Err(invalid(file, oel, "a closed door's leaf has angle 0"));
                    }
                }
                if let Some(id) = &o.id {
                    if !door_ids.insert(id.clone()) {
                        return Err(invalid(file, oel, format!("duplicate door id {id:?}")));
                    }
                }
                if let Some(sp) = &o.spaces {
                    if sp.is_empty() || sp.len() > 2 {
                        return Err(invalid(file, oel, "spaces lists one or two space ids"));
                    }
                }
                spans.push((a, b, j));
            }
            spans.sort_by(|x, y| x.0.total_cmp(&y.0));
            for p in spans.windows(2) {
                if p[1].0 < p[0].1 + 0.02 {
                    return Err(invalid(file, format!("{el}.opening[{}]", p[1].2), format!("overlaps opening[{}] (keep 2 cm between)", p[0].2)));
                }
            }
        }
        let mut space_ids = HashSet::new();
        for (i, s) in self.spaces.iter().enumerate() {
            let el = format!("space[{}] ({:?})", i, s.id);
            storey(&el, &s.storey)?;
            if !space_ids.insert(s.id.as_str()) {
                return Err(invalid(file, el, "duplicate space id"));
            }
            match (&s.outline, &s.polygon) {
                (Some(r), None) => check_ring(file, &el, "outline", r)?,
                (None, Some(r)) => check_ring(file, &el, "polygon", r)?,
                _ => return Err(invalid(file, el, "give exactly one of outline (wall centre lines) or polygon (inside faces)")),
            }
            if !s.floor.is_finite() {
                return Err(invalid(file, el, "floor must be finite"));
            }
        }
        let known_space = |el: &str, list: &Option<Vec<String>>| -> Result<(), SimError> {
            for id in list.iter().flatten() {
                if !space_ids.contains(id.as_str()) {
                    return Err(invalid(file, el, format!("unknown space {id:?}")));
                }
            }
            Ok(())
        };
        for (i, w) in self.walls.iter().enumerate() {
            for (j, o) in w.openings.iter().enumerate() {
                known_space(&format!("{}.opening[{}]", w.label(i), j), &o.spaces)?;
            }
        }
        let mut stair_ids = HashSet::new();
        for (i, s) in self.stairs.iter().enumerate() {
            let el = format!("stair[{}] ({:?})", i, s.id);
            let a = storey(&el, &s.storey)?;
            let b = storey(&el, &s.to_storey)?;
            if self.storeys[b].floor_z <= self.storeys[a].floor_z {
                return Err(invalid(file, el, "to_storey must be above storey"));
            }
            if !stair_ids.insert(s.id.as_str()) {
                return Err(invalid(file, el, "duplicate stair id"));
            }
            if !pos(s.width) || !pos(s.run) {
                return Err(invalid(file, el, "width and run must be > 0"));
            }
            if s.flights.is_empty() || s.flights.iter().any(|f| f.steps == 0 || !finite2(f.start) || !f.heading.is_finite()) {
                return Err(invalid(file, el, "needs at least one flight, each with steps > 0"));
            }
            if s.landings.len() + 1 != s.flights.len() && !s.landings.is_empty() {
                return Err(invalid(file, el, format!("{} flights need {} landings (or none)", s.flights.len(), s.flights.len() - 1)));
            }
            for (k, l) in s.landings.iter().enumerate() {
                check_ring(file, &el, &format!("landings[{k}]"), l)?;
            }
            let n: u32 = s.flights.iter().map(|f| f.steps).sum();
            let rise = (self.storeys[b].floor_z - self.storeys[a].floor_z) / n as f64;
            if !(0.05..=0.25).contains(&rise) {
                return Err(invalid(file, el, format!("rise per step {rise:.3} m (storey height / {n} steps) must be within 0.05..0.25")));
            }
            known_space(&el, &s.spaces)?;
        }
        for (i, r) in self.ramps.iter().enumerate() {
            let el = format!("ramp[{}] ({:?})", i, r.id);
            storey(&el, &r.storey)?;
            if !stair_ids.insert(r.id.as_str()) {
                return Err(invalid(file, el, "duplicate stair/ramp id"));
            }
            let len = ((r.to[0] - r.from[0]).powi(2) + (r.to[1] - r.from[1]).powi(2)).sqrt();
            if !pos(r.width) || !pos(r.rise) || len < 0.1 || !(r.base >= 0.0) {
                return Err(invalid(file, el, "width and rise must be > 0, base >= 0, from and to apart"));
            }
            if r.rise / len > 0.25 {
                return Err(invalid(file, el, "steeper than 1:4 (use a stair)"));
            }
            known_space(&el, &r.spaces)?;
        }
        for (i, p) in self.platforms.iter().enumerate() {
            let el = format!("platform[{}]", i);
            storey(&el, &p.storey)?;
            check_ring(file, &el, "polygon", &p.polygon)?;
            if !pos(p.height) {
                return Err(invalid(file, el, "height must be > 0"));
            }
        }
        for (i, f) in self.furniture.iter().enumerate() {
            let el = format!("furniture[{}]", i);
            storey(&el, &f.storey)?;
            if !f.size.iter().all(|v| pos(*v)) || !finite2(f.center) || !(f.base >= 0.0) {
                return Err(invalid(file, el, "size must be > 0 and base >= 0"));
            }
        }
        for (i, l) in self.lamps.iter().enumerate() {
            let el = format!("lamp[{}]", i);
            let si = storey(&el, &l.storey)?;
            if !pos(l.bottom) || !pos(l.thickness) || !l.size.iter().all(|v| pos(*v)) {
                return Err(invalid(file, el, "bottom, thickness and size must be > 0"));
            }
            if l.bottom + l.thickness > self.storeys[si].height - 0.02 {
                return Err(invalid(file, el, "the lamp reaches the ceiling"));
            }
        }
        for (i, p) in self.people.iter().enumerate() {
            let el = format!("person[{}]", i);
            storey(&el, &p.storey)?;
            if p.path.len() < 2 || !pos(p.speed) || !p.size.iter().all(|v| pos(*v)) || !(p.start >= 0.0) {
                return Err(invalid(file, el, "needs a path of 2+ points, speed > 0, size > 0, start >= 0"));
            }
        }
        let w = &self.walk;
        storey("walk", &w.storey)?;
        if w.waypoints.len() < 2 {
            return Err(invalid(file, "walk", "needs at least 2 waypoints"));
        }
        if !pos(w.speed) || w.speed > 3.0 || !(0.5..=2.0).contains(&w.scanner_height) || !(w.pause >= 0.0) {
            return Err(invalid(file, "walk", "speed in (0, 3] m/s, scanner_height in 0.5..2.0, pause >= 0"));
        }
        Ok(())
    }
}
