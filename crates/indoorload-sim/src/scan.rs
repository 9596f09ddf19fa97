//! The rotating-head line scanner (thesis §5.1.2: GeoSLAM ZEB-REVO).
//!
//! # Model
//! A 2D line scanner (Hokuyo-like: `line_rate` lines per second,
//! `points_per_second / line_rate` samples spread over a `fov` = 270° fan)
//! whose scan plane contains the body's forward axis and rotates about it at
//! `head_rate` Hz. In the body frame (x forward, y left, z up) sample angle α
//! (0 = forward) at head angle φ looks along `(cos α, sin α cos φ, sin α sin φ)`:
//! half a head turn covers the whole sphere except a cone of half-angle
//! `180° − fov/2` around the backward axis, where the operator is.
//!
//! Each ray is cast at its own time from the pose interpolated at that time,
//! against the static triangles and the people at their positions then; the
//! nearest hit within `range` (and beyond `min_range`) is a return. Returns
//! at grazing incidence (below ~5°) drop out, and towards the maximum range
//! fade out; the range gets Gaussian noise σ = `noise`; the whole scan gets a
//! slow drift (a sum of three slow sinusoids per axis, largest offset
//! `drift`) added to points and trajectory alike, as SLAM would. Every ray
//! draws from its own random stream seeded by `(seed, ray index)`, so the
//! cloud is the same on any number of threads.

use super::build::{Surface, World};
use super::geom::{V3, v3};
use super::rng::{mix, stream};
use super::scene::ScannerSpec;
use super::walk::Pose;

/// One simulated return (scene-local coordinates, drift included).
#[derive(Debug, Clone, Copy)]
pub struct Return {
    /// Position.
    pub pos: V3,
    /// Seconds after the scan start.
    pub t: f64,
    /// Intensity (0..65535).
    pub intensity: u16,
    /// What was hit.
    pub surface: Surface,
    /// Sample angle in the scan line, degrees (0 = forward).
    pub angle: f32,
}

/// Artefacts of real scans, each off unless named (`simulate --artefact NAME,…`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Artefacts {
    /// `sparse-floor`: the floor seen at grazing range thins out (static
    /// scans far from a station, a hand-held scanner's fan low over the
    /// floor): a floor return at an incidence below [`SPARSE_FLOOR_COS`] from
    /// the surface is kept with probability `(cos / SPARSE_FLOOR_COS)²`.
    pub sparse_floor: bool,
    /// `mixed-pixels`: the beam straddles a depth edge (a door frame and the
    /// room behind it): a second ray [`MIXED_OFFSET_DEG`] off; where its range
    /// differs by more than [`MIXED_EDGE`], half the returns lie anywhere
    /// between the two ranges, floating in free space.
    pub mixed_pixels: bool,
    /// `misregistration`: a loop closure that left the second half of the
    /// scan [`MISREGISTRATION`] off the first, horizontally (points and
    /// trajectory alike): two passes along one wall see it twice, a few cm apart.
    pub misregistration: bool,
    /// `ghosts`: glass panes (and mirrors) reflect [`GHOST_SHARE`] of the
    /// rays that meet them; the return lies behind the pane, as far beyond it
    /// as the reflected ray went (the mirror image of the room).
    pub ghosts: bool,
}

/// Incidence (cosine to the surface normal) below which `sparse-floor` thins the floor.
pub const SPARSE_FLOOR_COS: f64 = 0.5;
/// Angle of the second ray of `mixed-pixels`, degrees (a beam's footprint).
pub const MIXED_OFFSET_DEG: f64 = 0.25;
/// Range difference that makes a depth edge for `mixed-pixels`, m.
pub const MIXED_EDGE: f64 = 0.2;
/// Offset of the second half of the scan under `misregistration`, m (2–5 cm in real loop closures).
pub const MISREGISTRATION: f64 = 0.03;
/// Share of the rays meeting glass that `ghosts` reflects.
pub const GHOST_SHARE: f64 = 0.3;

impl Artefacts {
    /// The names `simulate --artefact` takes.
    pub const NAMES: [&'static str; 4] = ["sparse-floor", "mixed-pixels", "misregistration", "ghosts"];

    /// Parse a list of names (`sparse-floor,ghosts`); `all` turns on every one.
    pub fn parse(list: &[String]) -> Result<Self, String> {
        let mut a = Artefacts::default();
        for n in list.iter().flat_map(|s| s.split(',')).map(str::trim).filter(|s| !s.is_empty()) {
            match n {
                "sparse-floor" => a.sparse_floor = true,
                "mixed-pixels" => a.mixed_pixels = true,
                "misregistration" => a.misregistration = true,
                "ghosts" => a.ghosts = true,
                "all" => a = Artefacts { sparse_floor: true, mixed_pixels: true, misregistration: true, ghosts: true },
                other => return Err(format!("unknown artefact {other:?}; known: {}, all", Self::NAMES.join(", "))),
            }
        }
        Ok(a)
    }
}

/// The resolved scanner.
#[derive(Debug, Clone)]
pub struct Scanner {
    /// Parameters.
    pub spec: ScannerSpec,
    /// Samples per scan line.
    pub per_line: usize,
    /// Random seed.
    pub seed: u64,
    /// Artefacts of real scans switched on.
    pub artefacts: Artefacts,
    /// Scan duration, s (the misregistration's step lies at half of it).
    duration: f64,
    drift: [[(f64, f64, f64); 3]; 3],
}

fn reflectance(s: Surface) -> f64 {
    match s {
        Surface::Floor => 0.45,
        Surface::Ceiling => 0.7,
        Surface::Wall => 0.75,
        Surface::DoorLeaf => 0.5,
        Surface::Stair => 0.4,
        Surface::Ramp => 0.45,
        Surface::Furniture => 0.55,
        Surface::Lamp => 0.9,
        Surface::Person => 0.3,
        Surface::Other => 0.5,
    }
}

impl Scanner {
    /// A scanner for a scan of `duration` seconds.
    pub fn new(spec: &ScannerSpec, seed: u64, duration: f64) -> Self {
        let per_line = ((spec.points_per_second as f64 / spec.line_rate).round() as usize).max(1);
        let mut r = stream(seed, u64::MAX);
        let mut drift = [[(0.0, 0.0, 0.0); 3]; 3];
        let periods = [97.0, 173.0, 311.0];
        for ax in drift.iter_mut() {
            for (k, c) in ax.iter_mut().enumerate() {
                *c = (r.normal(), std::f64::consts::TAU / periods[k], r.uniform() * std::f64::consts::TAU);
            }
        }
        let mut s = Scanner { spec: spec.clone(), per_line, seed, artefacts: Artefacts::default(), duration, drift };
        // scale so that the largest horizontal offset over the scan is `drift`, vertical a third of it
        let mut mx = [0.0f64; 3];
        let steps = (duration.max(1.0)).ceil() as usize;
        for i in 0..=steps {
            let d = s.raw_drift(i as f64);
            for a in 0..3 {
                mx[a] = mx[a].max(d.axis(a).abs());
            }
        }
        let target = [spec.drift, spec.drift, spec.drift / 3.0];
        for a in 0..3 {
            let f = if mx[a] > 0.0 { target[a] / mx[a] } else { 0.0 };
            for c in s.drift[a].iter_mut() {
                c.0 *= f;
            }
        }
        s
    }

    fn raw_drift(&self, t: f64) -> V3 {
        let f = |ax: &[(f64, f64, f64); 3]| ax.iter().map(|(a, w, p)| a * ((w * t + p).sin() - p.sin())).sum::<f64>();
        v3(f(&self.drift[0]), f(&self.drift[1]), f(&self.drift[2]))
    }

    /// The drift offset at `t` seconds (zero at the start), with the
    /// misregistration's step when that artefact is on.
    pub fn drift(&self, t: f64) -> V3 {
        let d = self.raw_drift(t);
        if self.artefacts.misregistration && t >= self.duration / 2.0 {
            let h = MISREGISTRATION / std::f64::consts::SQRT_2;
            d + v3(h, h, 0.0)
        } else {
            d
        }
    }

    /// Rays per second.
    pub fn rays_per_second(&self) -> f64 {
        self.per_line as f64 * self.spec.line_rate
    }

    /// Time and body-frame direction of ray `i`.
    #[inline]
    pub fn ray(&self, i: u64) -> (f64, V3, f32) {
        let line = i / self.per_line as u64;
        let j = (i % self.per_line as u64) as f64;
        let lt = 1.0 / self.spec.line_rate;
        let t = line as f64 * lt + j / self.per_line as f64 * lt;
        let fov = self.spec.fov.to_radians();
        let a = -fov / 2.0 + fov * (j + 0.5) / self.per_line as f64;
        let phi = std::f64::consts::TAU * self.spec.head_rate * t;
        let (sa, ca) = a.sin_cos();
        let (sp, cp) = phi.sin_cos();
        (t, v3(ca, sa * cp, sa * sp), a.to_degrees() as f32)
    }

    /// Measure along the world ray `o + t d` (unit `d`) at scan time `time`:
    /// nearest hit, dropout, noise, intensity. `stream` picks the random stream.
    #[inline]
    pub fn measure(&self, world: &World, o: V3, d: V3, time: f64, stream: u64) -> Option<(V3, Surface, u16)> {
        let mut hit = world.cast(o, d, time, self.spec.range)?;
        if hit.t < self.spec.min_range {
            return None;
        }
        let mut r = super::rng::stream(self.seed, stream);
        if self.artefacts.ghosts {
            if let Some(g) = self.ghost(world, o, d, time, hit.t, &mut r) {
                hit = g;
            }
        }
        let cosi = d.dot(hit.normal).abs();
        let mut keep = (cosi / 0.087).min(1.0);
        if self.artefacts.sparse_floor && hit.surface == Surface::Floor && cosi < SPARSE_FLOOR_COS {
            keep *= (cosi / SPARSE_FLOOR_COS).powi(2);
        }
        let far = 0.8 * self.spec.range;
        if hit.t > far {
            keep *= 1.0 - 0.5 * (hit.t - far) / (self.spec.range - far);
        }
        if keep < 1.0 && r.uniform() > keep {
            return None;
        }
        let mut range = hit.t + self.spec.noise * r.normal();
        if self.artefacts.mixed_pixels {
            if let Some(t2) = self.neighbour_range(world, o, d, time, &mut r) {
                if (t2 - hit.t).abs() > MIXED_EDGE && r.uniform() < 0.5 {
                    range = hit.t + (t2 - hit.t) * r.uniform();
                }
            }
        }
        let refl = reflectance(hit.surface);
        let i = refl * (0.25 + 0.75 * cosi) / (1.0 + (hit.t / 12.0).powi(2)) * 60000.0 * (1.0 + 0.05 * r.normal());
        Some((o + d * range, hit.surface, i.clamp(0.0, 65535.0) as u16))
    }

    /// `ghosts`: the ray meets a glass pane before `t_hit` and is reflected
    /// there ([`GHOST_SHARE`] of the time): the hit of the reflected ray, put
    /// on the incoming ray at the whole path's length (behind the pane).
    fn ghost(&self, world: &World, o: V3, d: V3, time: f64, t_hit: f64, r: &mut super::rng::Rng) -> Option<super::build::WorldHit> {
        let (tg, n) = world.cast_glass(o, d, t_hit)?;
        if r.uniform() >= GHOST_SHARE {
            return None;
        }
        let dr = d - n * (2.0 * d.dot(n));
        let at = o + d * tg;
        let back = world.cast(at + dr * 1e-4, dr, time, self.spec.range - tg)?;
        Some(super::build::WorldHit { t: tg + back.t, ..back })
    }

    /// `mixed-pixels`: the range of a ray [`MIXED_OFFSET_DEG`] off `d`, in a
    /// random direction across it.
    fn neighbour_range(&self, world: &World, o: V3, d: V3, time: f64, r: &mut super::rng::Rng) -> Option<f64> {
        let a = if d.z.abs() < 0.9 { v3(0.0, 0.0, 1.0) } else { v3(1.0, 0.0, 0.0) };
        let e1 = d.cross(a).unit();
        let e2 = d.cross(e1);
        let phi = std::f64::consts::TAU * r.uniform();
        let off = MIXED_OFFSET_DEG.to_radians();
        let d2 = (d + (e1 * phi.cos() + e2 * phi.sin()) * off).unit();
        world.cast(o, d2, time, self.spec.range).map(|h| h.t)
    }

    /// The pose samples around `t` and how far between them (linear).
    #[inline]
    fn between(&self, poses: &[Pose], t: f64) -> (usize, f64) {
        let rate = self.spec.pose_rate;
        let k = ((t * rate) as usize).min(poses.len() - 2);
        (k, (t * rate - k as f64).clamp(0.0, 1.0))
    }

    /// Scanner position at `t` from the poses (linear between samples).
    pub fn origin_at(&self, poses: &[Pose], t: f64) -> V3 {
        let (k, f) = self.between(poses, t);
        poses[k].pos + (poses[k + 1].pos - poses[k].pos) * f
    }

    /// Simulate ray `i` from the poses (100 Hz, scene-local).
    #[inline]
    pub fn shoot(&self, world: &World, poses: &[Pose], i: u64) -> Option<Return> {
        let (t, dir, angle) = self.ray(i);
        let (k, f) = self.between(poses, t);
        let (a, b) = (&poses[k], &poses[k + 1]);
        let o = a.pos + (b.pos - a.pos) * f;
        let r = |c: usize| a.rot[c] + (b.rot[c] - a.rot[c]) * f;
        let d = (r(0) * dir.x + r(1) * dir.y + r(2) * dir.z).unit();
        let (p, surface, intensity) = self.measure(world, o, d, t, mix(i))?;
        Some(Return { pos: p + self.drift(t), t, intensity, surface, angle })
    }
}
