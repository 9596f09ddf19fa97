//! Voxelisation of the cloud and the trajectory while streaming (thesis §2.2.1).
//!
//! # Algorithm
//! A fixed grid ([`Grid`]) from the dataset's origin; every point adds one to
//! its voxel's count and widens the voxel's first/last GPS time (kept for the
//! dynamic-object filter of §5.2.1). After the stream, voxels with fewer than
//! `voxel.min_points` points are dropped as noise (§2.2.1, Nourian et al. 2016).
//! The trajectory is voxelised along its segments (densified to half a voxel)
//! so that a sparse trajectory still gives a connected voxel path.
//!
//! Memory: one hash entry per occupied voxel (key 12 B + stats 20 B, about
//! 40 B with the table's overhead), independent of the number of points.

use std::collections::HashMap;

use crate::keyhash::KeyMap;

use crate::grid::{Grid, VoxelKey};
use crate::model::Sample;

/// Per-voxel statistics of the cloud.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VoxelStat {
    /// Points in the voxel.
    pub n_points: u32,
    /// Earliest GPS time (NaN when the cloud has none).
    pub t_first: f64,
    /// Latest GPS time (NaN when the cloud has none).
    pub t_last: f64,
}

/// Accumulates point counts and time ranges per voxel.
#[derive(Debug, Clone)]
pub struct VoxelAccumulator {
    grid: Grid,
    map: KeyMap<VoxelKey, VoxelStat>,
}

impl VoxelAccumulator {
    /// An empty accumulator on `grid`.
    pub fn new(grid: Grid) -> Self {
        Self { grid, map: KeyMap::default() }
    }

    /// Add one point (world coordinates) with its GPS time (NaN if none).
    #[inline]
    pub fn add(&mut self, p: [f64; 3], t: f64) {
        let k = self.grid.key(p);
        let e = self.map.entry(k).or_insert(VoxelStat { n_points: 0, t_first: t, t_last: t });
        e.n_points += 1;
        if t < e.t_first {
            e.t_first = t;
        }
        if t > e.t_last {
            e.t_last = t;
        }
    }

    /// Occupied voxels so far (before the noise filter).
    pub fn len(&self) -> usize {
        self.map.len()
    }

    /// No voxels.
    pub fn is_empty(&self) -> bool {
        self.map.is_empty()
    }

    /// Apply the noise filter and return the voxels sorted by key.
    pub fn finish(self, min_points: u32) -> Vec<(VoxelKey, VoxelStat)> {
        let mut v: Vec<_> = self.map.into_iter().filter(|(_, s)| s.n_points >= min_points).collect();
        v.sort_unstable_by_key(|(k, _)| *k);
        v
    }
}

/// Voxel-centroid thinning while streaming: one point per occupied voxel of
/// a (finer) grid, at the mean of its points. Keeps a cloud for the MAT whose
/// size depends on the scanned surface area, not on the number of points.
#[derive(Debug, Clone)]
pub struct CentroidAccumulator {
    grid: Grid,
    map: KeyMap<VoxelKey, ([f64; 3], u32)>,
}

impl CentroidAccumulator {
    /// An empty accumulator on `grid`.
    pub fn new(grid: Grid) -> Self {
        Self { grid, map: KeyMap::default() }
    }

    /// Add a world point.
    #[inline]
    pub fn add(&mut self, p: [f64; 3]) {
        let l = self.grid.to_local(p);
        let e = self.map.entry(self.grid.key_local(l)).or_insert(([0.0; 3], 0));
        e.0[0] += l[0];
        e.0[1] += l[1];
        e.0[2] += l[2];
        e.1 += 1;
    }

    /// The centroids in local coordinates (relative to the grid origin), sorted by voxel.
    pub fn finish_local(self) -> Vec<[f64; 3]> {
        let mut v: Vec<_> = self.map.into_iter().collect();
        v.sort_unstable_by_key(|(k, _)| *k);
        v.into_iter().map(|(_, (s, n))| s.map(|c| c / n as f64)).collect()
    }
}

/// A voxel the trajectory passes through.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryVoxel {
    /// The voxel.
    pub key: VoxelKey,
    /// Earliest time in it.
    pub t_min: f64,
    /// Latest time in it.
    pub t_max: f64,
    /// First sample index (of the segment start) in it.
    pub seq_min: u32,
    /// Last sample index in it.
    pub seq_max: u32,
    /// Number of (densified) positions in it.
    pub n_samples: u32,
}

/// Voxelise the trajectory along its segments, densified to half a voxel.
pub fn voxelise_trajectory(grid: &Grid, samples: &[Sample]) -> Vec<TrajectoryVoxel> {
    let mut map: HashMap<VoxelKey, TrajectoryVoxel> = HashMap::new();
    let mut put = |p: [f64; 3], t: f64, seq: u32| {
        let key = grid.key(p);
        let e = map.entry(key).or_insert(TrajectoryVoxel { key, t_min: t, t_max: t, seq_min: seq, seq_max: seq, n_samples: 0 });
        e.t_min = e.t_min.min(t);
        e.t_max = e.t_max.max(t);
        e.seq_min = e.seq_min.min(seq);
        e.seq_max = e.seq_max.max(seq);
        e.n_samples += 1;
    };
    for (i, w) in samples.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let d = ((b.p[0] - a.p[0]).powi(2) + (b.p[1] - a.p[1]).powi(2) + (b.p[2] - a.p[2]).powi(2)).sqrt();
        let steps = ((d / (grid.size * 0.5)).ceil() as usize).max(1);
        for s in 0..steps {
            let f = s as f64 / steps as f64;
            let p = [a.p[0] + f * (b.p[0] - a.p[0]), a.p[1] + f * (b.p[1] - a.p[1]), a.p[2] + f * (b.p[2] - a.p[2])];
            put(p, a.t + f * (b.t - a.t), i as u32);
        }
    }
    if let Some(last) = samples.last() {
        put(last.p, last.t, (samples.len() - 1) as u32);
    }
    let mut v: Vec<_> = map.into_values().collect();
    v.sort_unstable_by_key(|t| t.key);
    v
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn noise_filter_drops_sparse_voxels_and_keeps_time_range() {
        let g = Grid::new([0.0; 3], 0.1);
        let mut a = VoxelAccumulator::new(g);
        a.add([0.01, 0.01, 0.01], 5.0);
        a.add([0.02, 0.02, 0.02], 3.0);
        a.add([0.05, 0.05, 0.05], 9.0);
        a.add([1.05, 0.05, 0.05], 1.0);
        let v = a.finish(2);
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].0, (0, 0, 0));
        assert_eq!(v[0].1, VoxelStat { n_points: 3, t_first: 3.0, t_last: 9.0 });
    }

    #[test]
    fn centroids_are_means_in_local_coordinates() {
        let mut a = CentroidAccumulator::new(Grid::new([100.0, 200.0, 0.0], 0.05));
        a.add([100.01, 200.01, 0.01]);
        a.add([100.03, 200.03, 0.03]);
        a.add([100.26, 200.01, 0.01]);
        let v = a.finish_local();
        assert_eq!(v.len(), 2);
        assert!((v[0][0] - 0.02).abs() < 1e-9 && (v[0][2] - 0.02).abs() < 1e-9);
        assert!((v[1][0] - 0.26).abs() < 1e-9);
    }

    #[test]
    fn sparse_trajectory_gives_a_connected_voxel_path() {
        let g = Grid::new([0.0; 3], 0.07);
        let s = [Sample { t: 0.0, p: [0.0, 0.0, 1.3] }, Sample { t: 1.0, p: [1.42, 0.0, 1.3] }];
        let v = voxelise_trajectory(&g, &s);
        let mut is: Vec<i32> = v.iter().map(|t| t.key.0).collect();
        is.sort();
        assert_eq!(is, (0..=20).collect::<Vec<_>>());
        assert!(v.iter().all(|t| t.t_min <= t.t_max && t.t_max <= 1.0));
    }
}
