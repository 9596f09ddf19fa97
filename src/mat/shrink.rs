//! Shrinking-ball medial axis transform of an oriented point cloud.
//!
//! # Algorithm
//! Ma, Bae, Choi & Ahn (2012), *3D medial axis point approximation using
//! nearest neighbors and the normal field*, as used by Peters (2018) and the
//! thesis (§2.4.2). For a surface point p with unit normal n and a side
//! s ∈ {+1, −1} (indoor walls are seen from both sides, so both are computed):
//!
//! 1. start with the ball of radius r = `initial_radius` tangent at p, centre
//!    c = p + s·r·n;
//! 2. find the nearest point q of c (other than p). If |c − q| ≥ r the ball is
//!    empty: stop. Otherwise shrink to the ball tangent at p through q:
//!    r = |p − q|² / (2 s n·(q − p)), c = p + s·r·n, and repeat (at most
//!    `max_iterations` times). The radius decreases strictly, and the final
//!    ball is the largest empty ball tangent at p (capped at `initial_radius`);
//! 3. the medial ball is (c, r) with touching points p and q; its separation
//!    angle θ is the angle between c→p and c→q (π for a ball squeezed between
//!    two parallel faces).
//!
//! A ball that never touches a second point (nothing within `initial_radius`)
//! is no medial ball and is not returned.
//!
//! # Denoising guard
//! Candidates q with s n·(q − p) < `noise_band` are ignored: they lie within
//! the noise band of p's own tangent plane, so they are p's own surface, not
//! the opposite one. With σ-noise a neighbour at lateral distance d and
//! height h above the tangent plane caps the radius at (d² + h²) / 2h — a few
//! centimetres for unsmoothed hand-held data (`/work/shared/FINDINGS.md`). The
//! band must stay below the thinnest wall to be found (a 7 cm partition).
//! Ignoring points is a deviation from Ma et al.; masbcpp's planar and
//! preserve guards instead stop the shrinking when θ gets small.
//!
//! # Examples
//! ```
//! use indoorload::mat::shrink::{shrink_all, ShrinkParams};
//! // Two parallel 1 m x 1 m faces 0.2 m apart (a wall seen from both sides).
//! let mut pts = Vec::new();
//! let mut nrm = Vec::new();
//! for i in 0..21 {
//!     for j in 0..21 {
//!         for x in [0.0, 0.2] {
//!             pts.push([x, i as f64 * 0.05, j as f64 * 0.05]);
//!             nrm.push([1.0, 0.0, 0.0]);
//!         }
//!     }
//! }
//! let balls = shrink_all(&pts, &nrm, &ShrinkParams::default());
//! // The ball of the face point (0, 0.5, 0.5) into the wall.
//! let b = balls.iter().find(|b| pts[b.point as usize] == [0.0, 0.5, 0.5] && b.normal[0] > 0.0).unwrap();
//! assert!((b.radius - 0.1).abs() < 1e-9);
//! assert!((b.theta - std::f64::consts::PI).abs() < 1e-6);
//! ```

use super::KdTree3;
use crate::params::{ParamError, check_range};
use kiddo::SquaredEuclidean;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::num::NonZeroUsize;

/// Parameters of the shrinking-ball step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShrinkParams {
    /// Initial (and largest) ball radius (m). Room scale: 1.5 m
    /// (`/work/shared/FINDINGS.md`; masbcpp's default of 200 m is meant for
    /// landscapes). Wall balls are < 0.4 m (Table 5.2), so this only caps the
    /// balls in rooms.
    pub initial_radius: f64,
    /// Maximum shrinking iterations per ball. Ma et al. converge in < 10 on
    /// typical inputs; the cap only guards degenerate cases.
    pub max_iterations: usize,
    /// Denoising guard: ignore touching candidates less than this far above
    /// p's tangent plane (m). 1 cm ≈ 3× the residual noise after 5 cm thinning
    /// and two PCA projections, and below the half-thickness of a 7 cm wall.
    pub noise_band: f64,
    /// Candidates examined per nearest-neighbour query when the nearest point
    /// is ignored by the guard, before falling back to a radius search.
    pub probe: usize,
}

impl Default for ShrinkParams {
    fn default() -> Self {
        Self { initial_radius: 1.5, max_iterations: 30, noise_band: 0.01, probe: 8 }
    }
}

impl ShrinkParams {
    /// Check the values.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("mat.shrink.initial_radius", self.initial_radius, 0.0, 1000.0)?;
        if !(1..=1000).contains(&self.max_iterations) {
            return Err(ParamError::new("mat.shrink.max_iterations", self.max_iterations, "must be in 1..=1000"));
        }
        if !(self.noise_band.is_finite() && self.noise_band >= 0.0 && self.noise_band < self.initial_radius) {
            return Err(ParamError::new(
                "mat.shrink.noise_band",
                self.noise_band,
                "must be >= 0 and smaller than mat.shrink.initial_radius",
            ));
        }
        if !(1..=256).contains(&self.probe) {
            return Err(ParamError::new("mat.shrink.probe", self.probe, "must be in 1..=256"));
        }
        Ok(())
    }
}

/// A medial ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MedialBall {
    /// Centre, local metres.
    pub centre: [f64; 3],
    /// Radius (m).
    pub radius: f64,
    /// Index of the generating surface point p.
    pub point: u32,
    /// Index of the second touching point q.
    pub touching: u32,
    /// Separation angle ∠(c→p, c→q) in radians, in [0, π].
    pub theta: f64,
    /// Unit normal of p oriented towards the centre (its z is `nz`).
    pub normal: [f32; 3],
    /// Medial sheet, once grown (see [`super::sheets`]).
    pub sheet: Option<u32>,
    /// Retained as a wall point (see [`super::filter`]).
    pub is_wall: bool,
}

impl MedialBall {
    /// z component of the generating point's normal (the `nz` of `mat_point`).
    pub fn nz(&self) -> f64 {
        self.normal[2] as f64
    }
}

#[inline]
fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Angle between two vectors (radians); 0 if either is zero.
#[inline]
pub fn angle(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    let d = (dot(a, a) * dot(b, b)).sqrt();
    if d > 0.0 { (dot(a, b) / d).clamp(-1.0, 1.0).acos() } else { 0.0 }
}

/// The nearest point to `c` that the guard accepts as a touching candidate for
/// the ball tangent at `points[i]` along `dir`, searched within distance `r`.
/// Returns its index and squared distance, or `None` if no candidate is
/// closer than `r` (the ball is empty).
fn nearest_candidate(
    tree: &KdTree3,
    points: &[[f64; 3]],
    i: usize,
    dir: &[f64; 3],
    c: &[f64; 3],
    r: f64,
    params: &ShrinkParams,
) -> Option<(usize, f64)> {
    let p = &points[i];
    let ok = |j: usize| j != i && dot(dir, &sub(&points[j], p)) >= params.noise_band;
    let r2 = r * r;
    let first = tree.query(c).nearest_one::<SquaredEuclidean<f64>>().execute();
    if first.distance >= r2 {
        return None;
    }
    if ok(first.item as usize) {
        return Some((first.item as usize, first.distance));
    }
    let probe = NonZeroUsize::new(params.probe).expect("probe >= 1");
    let near = tree.query(c).nearest_n::<SquaredEuclidean<f64>>(probe).execute();
    for n in &near {
        if n.distance >= r2 {
            return None;
        }
        if ok(n.item as usize) {
            return Some((n.item as usize, n.distance));
        }
    }
    if near.len() < params.probe {
        return None;
    }
    // Every probed neighbour was ignored: scan the whole ball.
    tree.query(c)
        .within::<SquaredEuclidean<f64>>(r2)
        .unsorted()
        .execute()
        .into_iter()
        .filter(|n| n.distance < r2 && ok(n.item as usize))
        .map(|n| (n.item as usize, n.distance))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// Shrink the ball of point `i` along `dir` (unit, = s·n). See the module docs.
pub fn shrink_one(
    tree: &KdTree3,
    points: &[[f64; 3]],
    i: usize,
    dir: [f64; 3],
    params: &ShrinkParams,
) -> Option<MedialBall> {
    let p = points[i];
    let at = |r: f64| [p[0] + dir[0] * r, p[1] + dir[1] * r, p[2] + dir[2] * r];
    let mut r = params.initial_radius;
    let mut c = at(r);
    let mut q: Option<usize> = None;
    for _ in 0..params.max_iterations {
        let Some((j, d2)) = nearest_candidate(tree, points, i, &dir, &c, r, params) else { break };
        if Some(j) == q || d2 >= r * r {
            break;
        }
        let d = sub(&points[j], &p);
        let h = dot(&dir, &d);
        let r_new = dot(&d, &d) / (2.0 * h);
        if r_new.is_nan() || r_new >= r {
            break;
        }
        r = r_new;
        c = at(r);
        q = Some(j);
    }
    let j = q?;
    let theta = angle(&sub(&p, &c), &sub(&points[j], &c));
    Some(MedialBall {
        centre: c,
        radius: r,
        point: i as u32,
        touching: j as u32,
        theta,
        normal: [dir[0] as f32, dir[1] as f32, dir[2] as f32],
        sheet: None,
        is_wall: false,
    })
}

/// Both balls (along +n and −n) of every point, in point order, skipping
/// balls that touch no second point.
///
/// # Parameters
/// - `points`: surface points (local metres), at most `u32::MAX`.
/// - `normals`: one unit normal per point (orientation irrelevant).
/// - `params`: validated [`ShrinkParams`].
pub fn shrink_all(points: &[[f64; 3]], normals: &[[f64; 3]], params: &ShrinkParams) -> Vec<MedialBall> {
    assert_eq!(points.len(), normals.len(), "one normal per point");
    if points.is_empty() {
        return Vec::new();
    }
    let tree = KdTree3::new_from_slice(points).expect("k-d tree construction");
    points
        .par_iter()
        .enumerate()
        .with_min_len(256)
        .flat_map_iter(|(i, _)| {
            let n = normals[i];
            // Interrupted: the rest costs nothing (mat::run reports it).
            if crate::interrupt::cancelled() {
                return None.into_iter().chain(None);
            }
            let a = shrink_one(&tree, points, i, n, params);
            let b = shrink_one(&tree, points, i, [-n[0], -n[1], -n[2]], params);
            a.into_iter().chain(b)
        })
        .collect()
}

#[cfg(test)]
mod test {
    use super::*;
    use indoorload_sim::testscene::{Rng, seeded};
    use std::f64::consts::PI;

    /// Two parallel faces x = 0 and x = t, 1 m x 1 m, spacing `s`, σ noise along x.
    fn wall(t: f64, s: f64, sigma: f64, rng: &mut Rng) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
        let mut pts = Vec::new();
        let m = (1.0 / s) as i32;
        for i in 0..=m {
            for j in 0..=m {
                for x in [0.0, t] {
                    pts.push([x + sigma * rng.normal(), i as f64 * s, j as f64 * s]);
                }
            }
        }
        let n = vec![[1.0, 0.0, 0.0]; pts.len()];
        (pts, n)
    }

    fn inner_balls<'a>(pts: &'a [[f64; 3]], balls: &'a [MedialBall]) -> impl Iterator<Item = &'a MedialBall> {
        balls.iter().filter(move |b| {
            let p = pts[b.point as usize];
            (0.2..0.8).contains(&p[1]) && (0.2..0.8).contains(&p[2])
        })
    }

    #[test]
    fn balls_between_two_faces_have_half_the_gap_as_radius() {
        let mut rng = seeded(3);
        for t in [0.07, 0.1, 0.3] {
            let (pts, n) = wall(t, 0.04, 0.0, &mut rng);
            let balls = shrink_all(&pts, &n, &ShrinkParams::default());
            let inside: Vec<_> = inner_balls(&pts, &balls).filter(|b| b.centre[0] > 0.0 && b.centre[0] < t).collect();
            // One ball into the wall per face point; the outward balls touch nothing.
            assert_eq!(inside.len(), inner_balls(&pts, &balls).count());
            assert!(inside.len() > 400, "{}", inside.len());
            for b in inside {
                assert!((b.radius - t / 2.0).abs() < 1e-9, "t = {t}: r = {}", b.radius);
                assert!((b.theta - PI).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn noise_band_lets_balls_pass_noise_on_their_own_face() {
        // σ = 3 mm (the residual after smoothing): without the guard the balls
        // stop at the bumps of their own face.
        let mut rng = seeded(5);
        let (pts, n) = wall(0.1, 0.01, 0.003, &mut rng);
        let median = |params: &ShrinkParams| {
            let balls = shrink_all(&pts, &n, params);
            let mut r: Vec<f64> = inner_balls(&pts, &balls).map(|b| b.radius).collect();
            r.sort_by(f64::total_cmp);
            r[r.len() / 2]
        };
        let guarded = median(&ShrinkParams::default());
        let naive = median(&ShrinkParams { noise_band: 0.0, ..ShrinkParams::default() });
        assert!((guarded - 0.05).abs() < 0.005, "guarded median {guarded}");
        assert!(naive < 0.04, "unguarded median {naive}");
    }

    #[test]
    fn concave_corner_ball_touches_both_faces() {
        // Floor z = 0 and wall x = 0; the ball of the wall point at height 0.3
        // shot into the room is tangent to the floor: r = 0.3, θ = π/2.
        let mut pts = Vec::new();
        for i in 0..60 {
            for j in 0..40 {
                pts.push([0.0, j as f64 * 0.025, i as f64 * 0.025]);
                pts.push([0.0125 + i as f64 * 0.025, j as f64 * 0.025, 0.0]);
            }
        }
        let tree = KdTree3::new_from_slice(&pts).unwrap();
        let i = pts.iter().position(|p| p[0] == 0.0 && p[1] == 0.5 && (p[2] - 0.3).abs() < 1e-9).unwrap();
        let b = shrink_one(&tree, &pts, i, [1.0, 0.0, 0.0], &ShrinkParams::default()).unwrap();
        assert!((b.radius - 0.3).abs() < 0.003, "{b:?}");
        assert!((b.theta - PI / 2.0).abs() < 0.05, "{b:?}");
        // Shot away from the room there is nothing: no ball.
        assert!(shrink_one(&tree, &pts, i, [-1.0, 0.0, 0.0], &ShrinkParams::default()).is_none());
    }

    #[test]
    fn bad_noise_band_is_named() {
        let e = ShrinkParams { noise_band: 2.0, ..ShrinkParams::default() }.validate().unwrap_err();
        assert_eq!(e.param, "mat.shrink.noise_band");
    }
}
