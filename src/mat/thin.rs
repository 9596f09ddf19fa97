//! Voxel-centroid thinning of a point cloud.
//!
//! # Algorithm
//! Every point falls in a cube of edge `cell` (cubes aligned with the local
//! origin); each occupied cube is replaced by the centroid of its points.
//! Cubes are visited in Morton (Z-order) order of their integer coordinates,
//! so the output is spatially coherent, which keeps later k-d tree queries
//! cache friendly. Runs in O(n log n) (a parallel sort of the Morton keys).
//!
//! Thinning makes the density even (a hand-held scanner samples near surfaces
//! far more densely than far ones) and bounds the work of the MAT; averaging
//! a few points per cube also halves the noise of dense parts. Measured on
//! σ = 1.5 cm hand-held noise (`/work/shared/FINDINGS.md`): 3 cm thinning did
//! not make wall sheets appear, 5 cm (with PCA-plane projection) did.
//!
//! # Examples
//! ```
//! use indoorload::mat::thin::voxel_centroids;
//! let pts = [[0.01, 0.01, 0.01], [0.03, 0.03, 0.03], [0.51, 0.0, 0.0]];
//! let t = voxel_centroids(&pts, 0.05);
//! assert_eq!(t.points.len(), 2);
//! assert_eq!(t.counts.iter().sum::<u32>(), 3);
//! ```

use rayon::prelude::*;

/// The result of [`voxel_centroids`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Thinned {
    /// One centroid per occupied cube, in Morton order.
    pub points: Vec<[f64; 3]>,
    /// How many input points each centroid averages.
    pub counts: Vec<u32>,
}

/// Largest cube index per axis that the 63-bit Morton key can hold.
const MAX_AXIS: i64 = (1 << 21) - 1;

/// Spread the low 21 bits of `v` to every third bit.
#[inline]
fn spread3(v: u64) -> u64 {
    let mut x = v & 0x1f_ffff;
    x = (x | x << 32) & 0x001f_0000_0000_ffff;
    x = (x | x << 16) & 0x001f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    x = (x | x << 2) & 0x1249_2492_4924_9249;
    x
}

/// Morton key of cube `(i, j, k)` (each `0..=MAX_AXIS`).
#[inline]
pub fn morton(i: u64, j: u64, k: u64) -> u64 {
    spread3(i) | spread3(j) << 1 | spread3(k) << 2
}

/// Replace the points of every occupied cube of edge `cell` by their centroid.
///
/// # Parameters
/// - `points`: local coordinates (metres), finite.
/// - `cell`: cube edge in metres; `cell <= 0` returns the points unchanged
///   (each with count 1), in Morton order of 1 cm cubes.
///
/// # Returns
/// The centroids and their point counts (see [`Thinned`]).
pub fn voxel_centroids(points: &[[f64; 3]], cell: f64) -> Thinned {
    if points.is_empty() {
        return Thinned::default();
    }
    let keep_all = cell <= 0.0;
    let (keyed, edge) = morton_keys(points, cell);
    if keep_all || edge != cell {
        // Either no thinning, or the cube grid had to be coarsened: fall back to
        // exact cubes of `cell` within each coarse key run (rare: > 100 km extent).
        return if keep_all {
            Thinned {
                points: keyed.iter().map(|&(_, i)| points[i as usize]).collect(),
                counts: vec![1; keyed.len()],
            }
        } else {
            exact_cubes(points, &keyed, cell)
        };
    }
    // Runs of equal keys are the cubes; split the runs into chunks for rayon.
    let starts: Vec<usize> =
        (0..keyed.len()).filter(|&i| i == 0 || keyed[i].0 != keyed[i - 1].0).collect();
    let (pts, counts): (Vec<[f64; 3]>, Vec<u32>) = starts
        .par_iter()
        .enumerate()
        .map(|(r, &s)| {
            let e = starts.get(r + 1).copied().unwrap_or(keyed.len());
            centroid(keyed[s..e].iter().map(|&(_, i)| points[i as usize]))
        })
        .unzip();
    Thinned { points: pts, counts }
}

/// Cube edge of the order key when every point is kept (`cell <= 0`), m: a
/// centimetre, finer than the points' noise, so the order follows the cloud.
const KEEP_ALL_ORDER_CELL: f64 = 0.01;

/// The points' Morton keys of cubes of `cell` (1 cm when `cell <= 0`, coarser
/// when the extent would overflow the key), with the points' indices, sorted;
/// and the cube edge used.
fn morton_keys(points: &[[f64; 3]], cell: f64) -> (Vec<(u64, u32)>, f64) {
    // Cubes of the order key: the thinning cube, or 1 cm when keeping all points.
    let mut edge = if cell <= 0.0 { KEEP_ALL_ORDER_CELL } else { cell };
    let (lo, hi) = bounds(points);
    // Coarsen the order key (not the thinning) if the extent would overflow it.
    let extent = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
    while extent / edge + 1.0 > MAX_AXIS as f64 {
        edge *= 2.0;
    }
    // Cubes are aligned with the local origin: cube index floor(p / edge),
    // offset by the index of the minimum corner so keys start at 0.
    let base = lo.map(|v| (v / edge).floor());
    let key_of = |p: &[f64; 3]| {
        let c = |a: usize| (((p[a] / edge).floor() - base[a]) as i64).clamp(0, MAX_AXIS) as u64;
        morton(c(0), c(1), c(2))
    };
    let mut keyed: Vec<(u64, u32)> = points.par_iter().enumerate().map(|(i, p)| (key_of(p), i as u32)).collect();
    keyed.par_sort_unstable();
    (keyed, edge)
}

/// The points of a cloud already thinned to cubes of `cell` (at most one
/// point a cube, e.g. by [`crate::voxel::CentroidAccumulator`] while
/// streaming), in the order [`voxel_centroids`] would give them: Morton
/// order of their cubes. Thinning such a cloud again would merge nothing;
/// only its order matters (the MAT numbers its balls and grows its sheets in
/// point order).
///
/// # Examples
/// ```
/// use indoorload::mat::thin::{morton_order, voxel_centroids};
/// let pts = [[0.51, 0.0, 0.0], [0.01, 0.01, 0.01], [0.0, 0.3, 0.0]];
/// assert_eq!(morton_order(&pts, 0.05), voxel_centroids(&pts, 0.05).points);
/// ```
pub fn morton_order(points: &[[f64; 3]], cell: f64) -> Vec<[f64; 3]> {
    if points.is_empty() {
        return Vec::new();
    }
    morton_keys(points, cell).0.iter().map(|&(_, i)| points[i as usize]).collect()
}

/// Min and max corner of `points`.
fn bounds(points: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    points.iter().fold(([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]), |(mut lo, mut hi), p| {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
        (lo, hi)
    })
}

/// Centroid and count of a run of points.
fn centroid(it: impl Iterator<Item = [f64; 3]>) -> ([f64; 3], u32) {
    let mut s = [0.0; 3];
    let mut n = 0u32;
    for p in it {
        for a in 0..3 {
            s[a] += p[a];
        }
        n += 1;
    }
    let f = 1.0 / n as f64;
    ([s[0] * f, s[1] * f, s[2] * f], n)
}

/// Thinning with a hash map of exact cubes, used when the Morton grid is coarser
/// than `cell`; keeps the coarse Morton order of first appearance.
fn exact_cubes(points: &[[f64; 3]], keyed: &[(u64, u32)], cell: f64) -> Thinned {
    let mut slot: std::collections::HashMap<[i64; 3], usize> = std::collections::HashMap::new();
    let mut sums: Vec<([f64; 3], u32)> = Vec::new();
    for &(_, i) in keyed {
        let p = points[i as usize];
        let c = [0, 1, 2].map(|a| (p[a] / cell).floor() as i64);
        let s = *slot.entry(c).or_insert_with(|| {
            sums.push(([0.0; 3], 0));
            sums.len() - 1
        });
        for a in 0..3 {
            sums[s].0[a] += p[a];
        }
        sums[s].1 += 1;
    }
    let (pts, counts) = sums.into_iter().map(|(s, n)| (s.map(|v| v / n as f64), n)).unzip();
    Thinned { points: pts, counts }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn morton_interleaves_bits() {
        assert_eq!(morton(1, 0, 0), 1);
        assert_eq!(morton(0, 1, 0), 2);
        assert_eq!(morton(0, 0, 1), 4);
        assert_eq!(morton(3, 0, 0), 0b1001);
        assert_eq!(morton(MAX_AXIS as u64, MAX_AXIS as u64, MAX_AXIS as u64), (1u64 << 63) - 1);
    }

    #[test]
    fn centroids_of_a_grid_of_clusters() {
        // 4 x 3 x 2 cubes of 10 cm, each holding 5 points around its centre.
        let mut pts = Vec::new();
        for i in 0..4 {
            for j in 0..3 {
                for k in 0..2 {
                    let c = [0.05 + 0.1 * i as f64, 0.05 + 0.1 * j as f64, 0.05 + 0.1 * k as f64];
                    for d in [-0.02, -0.01, 0.0, 0.01, 0.02] {
                        pts.push([c[0] + d, c[1] - d, c[2] + d / 2.0]);
                    }
                }
            }
        }
        let t = voxel_centroids(&pts, 0.1);
        assert_eq!(t.points.len(), 24);
        assert!(t.counts.iter().all(|&n| n == 5));
        for p in &t.points {
            for v in p {
                let r = (v - 0.05) / 0.1;
                assert!((r - r.round()).abs() < 1e-9, "{p:?}");
            }
        }
    }

    #[test]
    fn morton_order_of_a_thinned_cloud_is_its_second_thinning() {
        let mut pts = Vec::new();
        for i in 0..7 {
            for j in 0..5 {
                for k in 0..3 {
                    pts.push([0.1 * i as f64 + 0.013 * j as f64, 0.1 * j as f64 + 0.02, 0.1 * k as f64 + 0.007 * i as f64]);
                }
            }
        }
        let once = voxel_centroids(&pts, 0.05).points;
        // In a scrambled order, as a streaming accumulator sorted by voxel key would give them.
        let mut scrambled = once.clone();
        scrambled.reverse();
        scrambled.rotate_left(11);
        let twice = voxel_centroids(&scrambled, 0.05);
        assert!(twice.counts.iter().all(|&n| n == 1), "a second thinning merges nothing");
        assert_eq!(morton_order(&scrambled, 0.05), twice.points);
        assert_eq!(morton_order(&scrambled, 0.05), once);
        assert!(morton_order(&[], 0.05).is_empty());
    }

    #[test]
    fn zero_cell_keeps_every_point() {
        let pts = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [5.0, 1.0, 2.0]];
        let t = voxel_centroids(&pts, 0.0);
        assert_eq!(t.points.len(), 3);
        assert!(t.points.contains(&[5.0, 1.0, 2.0]));
    }
}
