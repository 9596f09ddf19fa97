//! Trajectory helpers shared by the passage steps ([`super::crossings()`],
//! [`super::fallback_crossings`]): the walking direction at a sample and the
//! length of walk between two samples.

use crate::geom::hdist;
use crate::grid::Grid;
use crate::model::Sample;

/// Spacing of the walk's subsample the fallback's probes are taken on, in
/// voxels (every few centimetres of walk): half a voxel, so no voxel of the
/// walk is skipped, while a scanner standing still adds no samples.
const SUBSAMPLE_STEP: f64 = 0.5;

/// Shortest vector [`norm2`] normalises; a shorter one (the walk standing
/// still) is given the direction +x instead of dividing by nearly zero.
const MIN_LENGTH: f64 = 1e-12;

/// Half the walk, m, over which a passage's walking direction is taken
/// (before and after its middle sample): a stride or so, long enough to
/// smooth the scanner's sway, short enough for a turn just past a door.
pub(super) const CROSSING_DIR_REACH: f64 = 0.5;

/// `v` scaled to unit length; +x when it has none.
pub(super) fn norm2(v: [f64; 2]) -> [f64; 2] {
    let l = (v[0] * v[0] + v[1] * v[1]).sqrt();
    if l > MIN_LENGTH { [v[0] / l, v[1] / l] } else { [1.0, 0.0] }
}

/// Unit walking direction at sample `i`: from the first sample `half`
/// metres (xy) before it to the first sample `half` metres after it.
pub(super) fn walk_dir(samples: &[Sample], i: usize, half: f64) -> [f64; 2] {
    let p = samples[i].p;
    let mut a = i;
    while a > 0 && hdist(samples[a].p, p) < half {
        a -= 1;
    }
    let mut b = i;
    while b + 1 < samples.len() && hdist(samples[b].p, p) < half {
        b += 1;
    }
    norm2([samples[b].p[0] - samples[a].p[0], samples[b].p[1] - samples[a].p[1]])
}

/// Length of walk (xy) from sample `a` to sample `b`, m.
pub(super) fn path_len(samples: &[Sample], a: usize, b: usize) -> f64 {
    (a..b).map(|i| hdist(samples[i].p, samples[i + 1].p)).sum()
}

/// Indices of the samples at least [`SUBSAMPLE_STEP`] voxels (xy) from the
/// previous one kept, the first sample first.
pub(super) fn subsample(grid: &Grid, samples: &[Sample]) -> Vec<usize> {
    let mut idx: Vec<usize> = Vec::new();
    for i in 0..samples.len() {
        if idx.last().is_none_or(|&j| hdist(samples[i].p, samples[j].p) >= grid.size * SUBSAMPLE_STEP) {
            idx.push(i);
        }
    }
    idx
}
