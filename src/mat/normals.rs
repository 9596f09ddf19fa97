//! k-nearest-neighbour PCA normals, with projection onto the local plane.
//!
//! # Algorithm
//! For every point p (Peters 2018, §3.2; Hoppe et al. 1992):
//! 1. take its `k` nearest neighbours (p included) from a k-d tree;
//! 2. fit a plane by principal component analysis: the normal is the
//!    eigenvector of the neighbourhood covariance with the smallest
//!    eigenvalue λ₀, the plane passes through the centroid;
//! 3. *robust refit*: drop neighbours farther than `inlier_band` from that
//!    plane and fit again. Near a thin wall the k-neighbourhood of a point
//!    can reach the wall's other face (10 cm away when the neighbourhood
//!    radius is ≈ 10 cm); those points would tilt and shift the plane;
//! 4. *projection*: move p onto the fitted plane. The shrinking ball of
//!    radius R tangent at p contains noisy neighbours up to a lateral distance
//!    of about √(2Rσ) (`/work/shared/FINDINGS.md`), so without smoothing the
//!    balls stop at centimetres. Projecting every point onto its local plane
//!    reduces the normal noise from σ to about σ/√k.
//!
//! Steps 1–4 are repeated `iterations` times on the projected points.
//! Also returned is the surface variation λ₀ / (λ₀ + λ₁ + λ₂) (Pauly et al.
//! 2002) of the final inlier fit: 0 on a plane, 1/3 for an isotropic blob.
//!
//! Normals are not oriented: the MAT shoots a ball along both +n and −n.
//!
//! # Examples
//! ```
//! use indoorload::mat::normals::{estimate, NormalParams};
//! // A 1 m x 1 m patch of the plane z = 2 with a little ripple.
//! let pts: Vec<[f64; 3]> = (0..400)
//!     .map(|i| [(i % 20) as f64 * 0.05, (i / 20) as f64 * 0.05, 2.0 + 0.004 * ((i * 7 % 5) as f64 - 2.0)])
//!     .collect();
//! let s = estimate(&pts, &NormalParams::default());
//! assert!(s.normals[210][2].abs() > 0.99);
//! assert!((s.points[210][2] - 2.0).abs() < 0.003);
//! ```

use super::KdTree3;
use crate::params::{ParamError, check_range};
use kiddo::SquaredEuclidean;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::num::NonZeroUsize;

/// Parameters of normal estimation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NormalParams {
    /// Neighbours per plane fit, the point itself included. Peters (2018) and
    /// masbcpp use 10; `/work/shared/FINDINGS.md` used 20 with a plain fit.
    /// With the seeded robust fit below, measured on `testscene::test_building`
    /// (σ = 1.5 cm, 1500 pts/m², 5 cm thinning) the wall-sheet coverage was
    /// k = 8: 0.71, 10: 0.77, **12: 0.79**, 16: 0.70, 20: 0.64 (precision
    /// ≥ 0.998 throughout): larger neighbourhoods reach the far face of
    /// 8–10 cm walls, smaller ones smooth too little.
    pub k: usize,
    /// Neighbours farther than this from the first plane are dropped before
    /// the refit (m). 3 cm = 2σ of the scanner noise: keeps the own face's
    /// points, drops the far face of a wall ≥ 7 cm thick.
    pub inlier_band: f64,
    /// Move every point onto its fitted plane (see the module docs).
    pub project: bool,
    /// Fit-and-project passes; a second pass removes most of the residual
    /// noise that one pass leaves at 5 cm thinning.
    pub iterations: usize,
}

impl Default for NormalParams {
    fn default() -> Self {
        Self { k: 12, inlier_band: 0.03, project: true, iterations: 2 }
    }
}

impl NormalParams {
    /// Check the values.
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(4..=256).contains(&self.k) {
            return Err(ParamError::new("mat.normals.k", self.k, "must be in 4..=256"));
        }
        check_range("mat.normals.inlier_band", self.inlier_band, 0.0, 1.0)?;
        if !(1..=10).contains(&self.iterations) {
            return Err(ParamError::new("mat.normals.iterations", self.iterations, "must be in 1..=10"));
        }
        Ok(())
    }
}

/// Per-point result of [`estimate`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SurfacePoints {
    /// The points after projection (the input points when `project` is off).
    pub points: Vec<[f64; 3]>,
    /// Unit normals (unoriented).
    pub normals: Vec<[f64; 3]>,
    /// Surface variation λ₀ / (λ₀ + λ₁ + λ₂) of the last (inlier) fit.
    pub variation: Vec<f32>,
}

/// A fitted plane: centroid, unit normal, surface variation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneFit {
    /// Centroid of the fitted points.
    pub centroid: [f64; 3],
    /// Unit normal (smallest principal axis).
    pub normal: [f64; 3],
    /// λ₀ / (λ₀ + λ₁ + λ₂).
    pub variation: f64,
}

/// Fit a plane to `pts` by PCA. `None` for fewer than 3 points.
pub fn fit_plane(pts: &[[f64; 3]]) -> Option<PlaneFit> {
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let mut c = [0.0; 3];
    for p in pts {
        for a in 0..3 {
            c[a] += p[a];
        }
    }
    c = c.map(|v| v / n);
    let mut m = Matrix3::<f64>::zeros();
    for p in pts {
        let d = Vector3::new(p[0] - c[0], p[1] - c[1], p[2] - c[2]);
        m += d * d.transpose();
    }
    let e = SymmetricEigen::new(m);
    let (mut i0, mut sum) = (0, 0.0);
    for i in 0..3 {
        sum += e.eigenvalues[i].max(0.0);
        if e.eigenvalues[i] < e.eigenvalues[i0] {
            i0 = i;
        }
    }
    let v = e.eigenvectors.column(i0);
    let norm = v.norm();
    if norm.is_nan() || norm <= 0.0 {
        return None;
    }
    let variation = if sum > 0.0 { e.eigenvalues[i0].max(0.0) / sum } else { 0.0 };
    Some(PlaneFit { centroid: c, normal: [v[0] / norm, v[1] / norm, v[2] / norm], variation })
}

/// Signed distance of `p` from the plane through `c` with unit normal `n`.
#[inline]
fn plane_distance(p: &[f64; 3], c: &[f64; 3], n: &[f64; 3]) -> f64 {
    (p[0] - c[0]) * n[0] + (p[1] - c[1]) * n[1] + (p[2] - c[2]) * n[2]
}

/// Fewest points of the seed plane of [`robust_fit`] (the nearest half of
/// the neighbourhood, but not fewer): enough for a plane through noise.
const MIN_SEED_POINTS: usize = 5;

/// Robust plane fit of a neighbourhood sorted by distance from its point.
///
/// The seed plane is fitted to the nearest half of `nb` (at least 5 points):
/// that half lies within ≈ 0.7 × the neighbourhood radius, so it rarely
/// reaches the far face of a thin wall, whereas a fit to all of `nb` is
/// tilted by it. All of `nb` within `band` of the seed plane are then
/// refitted, twice (the second pass recovers own-face points the seed's
/// small tilt dropped).
pub fn robust_fit(nb: &[[f64; 3]], band: f64) -> Option<PlaneFit> {
    let seed_n = (nb.len() / 2).max(MIN_SEED_POINTS).min(nb.len());
    let mut plane = fit_plane(&nb[..seed_n]).or_else(|| fit_plane(nb))?;
    let mut inliers: Vec<[f64; 3]> = Vec::with_capacity(nb.len());
    for _ in 0..2 {
        inliers.clear();
        inliers.extend(nb.iter().copied().filter(|p| plane_distance(p, &plane.centroid, &plane.normal).abs() <= band));
        if inliers.len() < 3 {
            break;
        }
        match fit_plane(&inliers) {
            Some(f) => plane = f,
            None => break,
        }
    }
    Some(plane)
}

/// Normals (and projected points) for every point; see the module docs.
///
/// # Parameters
/// - `points`: local metres, finite, at most `u32::MAX` points.
/// - `params`: validated [`NormalParams`].
///
/// # Returns
/// One entry per input point, same order. A point whose neighbourhood is
/// degenerate (all neighbours coincide) gets normal (0, 0, 1) and variation 1/3.
pub fn estimate(points: &[[f64; 3]], params: &NormalParams) -> SurfacePoints {
    let mut cur = points.to_vec();
    let mut out = SurfacePoints::default();
    for _ in 0..params.iterations {
        let tree = KdTree3::new_from_slice(&cur).expect("k-d tree construction");
        let k = NonZeroUsize::new(params.k.min(cur.len()).max(1)).expect("k >= 1");
        let fits: Vec<(Option<PlaneFit>, [f64; 3])> = cur
            .par_iter()
            .map_init(
                || Vec::with_capacity(params.k),
                |nb, p| {
                    // Interrupted: the rest costs nothing (mat::run reports it).
                    if crate::interrupt::cancelled() {
                        return (None, *p);
                    }
                    nb.clear();
                    for r in tree.query(p).nearest_n::<SquaredEuclidean<f64>>(k).execute() {
                        nb.push(cur[r.item as usize]);
                    }
                    let fit = robust_fit(nb, params.inlier_band);
                    let q = match (&fit, params.project) {
                        (Some(f), true) => {
                            let d = plane_distance(p, &f.centroid, &f.normal);
                            [p[0] - d * f.normal[0], p[1] - d * f.normal[1], p[2] - d * f.normal[2]]
                        }
                        _ => *p,
                    };
                    (fit, q)
                },
            )
            .collect();
        out.normals = fits.iter().map(|(f, _)| f.map_or([0.0, 0.0, 1.0], |f| f.normal)).collect();
        out.variation = fits.iter().map(|(f, _)| f.map_or(1.0 / 3.0, |f| f.variation) as f32).collect();
        cur = fits.into_iter().map(|(_, q)| q).collect();
    }
    out.points = cur;
    out
}

#[cfg(test)]
mod test {
    use super::*;
    use indoorload_sim::testscene::{Rng, seeded};

    /// Points on the plane through the origin with unit normal `n`, σ noise along `n`.
    fn noisy_plane(n: [f64; 3], sigma: f64, spacing: f64, half: f64, rng: &mut Rng) -> Vec<[f64; 3]> {
        let n = Vector3::from(n).normalize();
        let u = n.cross(&if n.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() }).normalize();
        let v = n.cross(&u);
        let mut pts = Vec::new();
        let m = (half / spacing) as i32;
        for i in -m..=m {
            for j in -m..=m {
                let p = u * (i as f64 * spacing + rng.range(-0.3, 0.3) * spacing)
                    + v * (j as f64 * spacing + rng.range(-0.3, 0.3) * spacing)
                    + n * (sigma * rng.normal());
                pts.push([p.x, p.y, p.z]);
            }
        }
        pts
    }

    #[test]
    fn tilted_plane_normal_and_projection() {
        let mut rng = seeded(7);
        let n = [0.3, -0.5, 0.81];
        let pts = noisy_plane(n, 0.01, 0.05, 1.0, &mut rng);
        let s = estimate(&pts, &NormalParams::default());
        let nn = Vector3::from(n).normalize();
        let (mut worst_angle, mut rms_before, mut rms_after) = (0.0f64, 0.0, 0.0);
        for (i, p) in pts.iter().enumerate() {
            // Interior points only: the patch border has one-sided neighbourhoods.
            if Vector3::from(*p).norm() > 0.8 {
                continue;
            }
            let dot = Vector3::from(s.normals[i]).dot(&nn).abs().min(1.0);
            worst_angle = worst_angle.max(dot.acos().to_degrees());
            rms_before += Vector3::from(*p).dot(&nn).powi(2);
            rms_after += Vector3::from(s.points[i]).dot(&nn).powi(2);
        }
        assert!(worst_angle < 8.0, "worst normal error {worst_angle}°");
        assert!(rms_after < rms_before / 9.0, "projection must cut noise by 3x: {rms_before} -> {rms_after}");
        assert!(s.variation.iter().all(|&v| v < 0.05));
    }

    #[test]
    fn robust_refit_ignores_the_far_face_of_a_thin_wall() {
        // Face x = 0 sampled at 5 cm, the wall's other face at x = 0.08.
        let mut nb: Vec<[f64; 3]> = Vec::new();
        for i in -2..=2 {
            for j in -2..=2 {
                nb.push([0.0, i as f64 * 0.05, j as f64 * 0.05]);
            }
        }
        nb.truncate(14);
        nb.push([0.08, 0.0, 0.0]);
        nb.push([0.08, 0.05, 0.0]);
        let plain = fit_plane(&nb).unwrap();
        let robust = robust_fit(&nb, 0.03).unwrap();
        assert!(plain.centroid[0] > 0.005, "the far face biases a plain fit");
        assert!(robust.centroid[0].abs() < 1e-12, "{robust:?}");
        assert!(robust.normal[0].abs() > 0.999999);
    }

    #[test]
    fn corner_normals_follow_one_face_not_the_blend() {
        // Two perpendicular faces meeting along the z axis.
        let mut pts = Vec::new();
        for i in 0..20 {
            for j in 0..20 {
                pts.push([i as f64 * 0.05, 0.0, j as f64 * 0.05]);
                pts.push([0.0, 0.025 + i as f64 * 0.05, j as f64 * 0.05]);
            }
        }
        let s = estimate(&pts, &NormalParams { project: false, iterations: 1, ..NormalParams::default() });
        let corner = pts.iter().position(|p| p[0] == 0.0 && p[1] == 0.0 && p[2] == 0.5).unwrap();
        let flat = pts.iter().position(|p| p[0] == 0.5 && p[1] == 0.0 && p[2] == 0.5).unwrap();
        // A plain PCA fit at the corner blends the faces (normal ≈ 45°); the
        // robust fit keeps one face.
        let plain = fit_plane(&pts.iter().copied().filter(|p| p[0].hypot(p[1]) < 0.11 && (p[2] - 0.5).abs() < 0.11).collect::<Vec<_>>()).unwrap();
        assert!(plain.normal[0].abs().max(plain.normal[1].abs()) < 0.9, "{plain:?}");
        let n = s.normals[corner];
        assert!(n[0].abs().max(n[1].abs()) > 0.95, "{n:?}");
        assert!(s.variation[flat] < 1e-6);
        assert!(s.normals[flat][1].abs() > 0.999999);
    }

    #[test]
    fn bad_k_is_named() {
        let e = NormalParams { k: 2, ..NormalParams::default() }.validate().unwrap_err();
        assert_eq!(e.param, "mat.normals.k");
    }
}
