//! The operator's walk: 100 Hz poses of the scanner along the waypoints.
//!
//! # Algorithm
//! The path is walked at constant speed after a standing pause (SLAM start-up)
//! and followed by another. At every pose the walking surface is found by
//! casting down from 0.6 m above the previous floor onto the walkable
//! triangles only (slab tops, treads, landings, ramps, platforms), so the
//! scanner follows stairs and ramps; the floor height is smoothed over 0.5 s
//! (a walker does not jump from tread to tread) and the scanner is carried
//! `scanner_height` above it with a little sway (lateral at half the step
//! frequency, vertical at the step frequency) and wobble in yaw, pitch, roll.
//! Between consecutive poses three short rays (0.35, 1.0, 1.6 m above the
//! floor) check that the walker goes through no wall, closed leaf or furniture.

use super::SimError;
use super::build::World;
use super::geom::{P2, V3, v3};
use super::scene::{SceneFile, invalid};

/// One trajectory sample (scene-local, no drift).
#[derive(Debug, Clone, Copy)]
pub struct Pose {
    /// Seconds after the scan start.
    pub t: f64,
    /// Scanner position.
    pub pos: V3,
    /// z of the walking surface under the operator (unsmoothed).
    pub floor: f64,
    /// Body frame columns: forward, left, up (world coordinates).
    pub rot: [V3; 3],
}

impl Pose {
    /// Rotation as a unit quaternion `(w, x, y, z)`.
    pub fn quaternion(&self) -> [f64; 4] {
        let [c0, c1, c2] = self.rot;
        // matrix m[row][col] with columns c0, c1, c2
        let m = [[c0.x, c1.x, c2.x], [c0.y, c1.y, c2.y], [c0.z, c1.z, c2.z]];
        let tr = m[0][0] + m[1][1] + m[2][2];
        let q = if tr > 0.0 {
            let s = (tr + 1.0).sqrt() * 2.0;
            [0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s]
        } else if m[0][0] > m[1][1] && m[0][0] > m[2][2] {
            let s = (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt() * 2.0;
            [(m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s]
        } else if m[1][1] > m[2][2] {
            let s = (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt() * 2.0;
            [(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s]
        } else {
            let s = (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt() * 2.0;
            [(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s]
        };
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        let s = if q[0] < 0.0 { -1.0 / n } else { 1.0 / n };
        [q[0] * s, q[1] * s, q[2] * s, q[3] * s]
    }
}

fn rot(yaw: f64, pitch: f64, roll: f64) -> [V3; 3] {
    let (sy, cy) = yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sr, cr) = roll.sin_cos();
    // R = Rz(yaw) Ry(pitch) Rx(roll); columns
    let c0 = v3(cy * cp, sy * cp, -sp);
    let c1 = v3(cy * sp * sr - sy * cr, sy * sp * sr + cy * cr, cp * sr);
    let c2 = v3(cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr);
    [c0, c1, c2]
}

fn moving_average(v: &[f64], half: usize) -> Vec<f64> {
    let n = v.len();
    let mut pre = vec![0.0; n + 1];
    for i in 0..n {
        pre[i + 1] = pre[i] + v[i];
    }
    (0..n)
        .map(|i| {
            let a = i.saturating_sub(half);
            let b = (i + half + 1).min(n);
            (pre[b] - pre[a]) / (b - a) as f64
        })
        .collect()
}

/// Position along the waypoint polyline at arc length `s`, with the segment index and heading.
fn along(w: &[P2], cum: &[f64], s: f64) -> (P2, usize, f64) {
    let k = cum.iter().position(|&c| c >= s).unwrap_or(cum.len() - 1).max(1);
    let (a, b) = (w[k - 1], w[k]);
    let seg = cum[k] - cum[k - 1];
    let f = if seg > 0.0 { ((s - cum[k - 1]) / seg).clamp(0.0, 1.0) } else { 0.0 };
    ([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])], k - 1, (b[1] - a[1]).atan2(b[0] - a[0]))
}

/// Generate the poses of the walk.
pub fn walk(scene: &SceneFile, world: &World, file: &str) -> Result<Vec<Pose>, SimError> {
    let w = &scene.walk;
    let sc = &scene.scanner;
    let st = &scene.storeys[scene.storey_index(&w.storey).unwrap()];
    let wp = &w.waypoints;
    let mut cum = vec![0.0];
    for k in 1..wp.len() {
        cum.push(cum[k - 1] + ((wp[k][0] - wp[k - 1][0]).powi(2) + (wp[k][1] - wp[k - 1][1]).powi(2)).sqrt());
    }
    let len = *cum.last().unwrap();
    let walking = len / w.speed;
    let duration = 2.0 * w.pause + walking;
    let n = (duration * sc.pose_rate).ceil() as usize + 1;
    let dt = 1.0 / sc.pose_rate;
    // xy, heading, segment, floor
    let mut xy = Vec::with_capacity(n);
    let mut head = Vec::with_capacity(n);
    let mut seg = Vec::with_capacity(n);
    let mut floor = Vec::with_capacity(n);
    let mut zf = st.floor_z;
    let mut prev_h: Option<f64> = None;
    for i in 0..n {
        let t = i as f64 * dt;
        let s = ((t - w.pause) * w.speed).clamp(0.0, len);
        let (p, k, mut h) = along(wp, &cum, s);
        if let Some(ph) = prev_h {
            // unwrap
            while h - ph > std::f64::consts::PI {
                h -= std::f64::consts::TAU;
            }
            while h - ph < -std::f64::consts::PI {
                h += std::f64::consts::TAU;
            }
        }
        prev_h = Some(h);
        match world.floor_below(p[0], p[1], zf + 0.6, 1.5) {
            Some(z) => zf = z,
            None => {
                return Err(invalid(
                    file,
                    "walk",
                    format!("no floor under ({:.2}, {:.2}) between waypoints {} and {} (left the building, or a step over 0.6 m?)", p[0], p[1], k + 1, k + 2),
                ));
            }
        }
        xy.push(p);
        head.push(h);
        seg.push(k);
        floor.push(zf);
    }
    let half = (0.25 * sc.pose_rate) as usize;
    let floor_s = moving_average(&floor, half);
    let head_s = moving_average(&head, (0.4 * sc.pose_rate) as usize);
    let step_f = 1.8;
    let mut poses = Vec::with_capacity(n);
    for i in 0..n {
        let t = i as f64 * dt;
        // sway fades in and out over 0.5 s at the ends of the walk
        let g = (((t - w.pause) / 0.5).min((w.pause + walking - t) / 0.5)).clamp(0.0, 1.0);
        let tau = std::f64::consts::TAU;
        let lat = sc.sway * g * (tau * step_f / 2.0 * t).sin();
        let bob = 0.5 * sc.sway * g * (tau * step_f * t).sin();
        let h = head_s[i];
        let yaw = h + 0.035 * g * (tau * step_f / 2.0 * t + 0.3).sin() + 0.01 * (tau * 0.13 * t).sin();
        let pitch = 0.02 * (tau * 0.21 * t).sin() + 0.02 * g * (tau * step_f * t + 1.0).sin();
        let roll = 0.03 * g * (tau * step_f / 2.0 * t + 0.7).sin() + 0.01 * (tau * 0.17 * t).sin();
        let left = v3(-h.sin(), h.cos(), 0.0);
        let pos = v3(xy[i][0], xy[i][1], floor_s[i] + w.scanner_height + bob) + left * lat;
        poses.push(Pose { t, pos, floor: floor[i], rot: rot(yaw, pitch, roll) });
    }
    // obstacle check between consecutive poses
    for i in 1..n {
        let (a, b) = (xy[i - 1], xy[i]);
        let d = v3(b[0] - a[0], b[1] - a[1], 0.0);
        let l = d.norm();
        if l < 1e-9 {
            continue;
        }
        let du = d * (1.0 / l);
        for hgt in [0.35, 1.0, 1.6] {
            let o = v3(a[0], a[1], floor[i - 1] + hgt);
            if let Some(hit) = world.bvh.intersect(o, du, 0.0, l) {
                let label = &world.labels[world.bvh.tris[hit.tri as usize].elem as usize];
                return Err(invalid(
                    file,
                    "walk",
                    format!(
                        "walks into {label} at ({:.2}, {:.2}), {hgt} m above the floor, between waypoints {} and {}",
                        a[0] + du.x * hit.t,
                        a[1] + du.y * hit.t,
                        seg[i] + 1,
                        seg[i] + 2
                    ),
                ));
            }
        }
    }
    Ok(poses)
}
