//! Seeds of the walkable floor (thesis §2.2.2): the top voxel under each
//! trajectory sample, `seed.min`..`seed.max` below the scanner.

use super::{Occupancy, Surface, WalkableParams, top_in_column};
use crate::grid::{Grid, VoxelKey};
use crate::model::Sample;

/// Seeds: the floor under each trajectory sample, with the sample's surface.
pub fn seeds(grid: &Grid, occ: &Occupancy, samples: &[Sample], surfaces: &[Surface], p: &WalkableParams) -> Vec<(VoxelKey, Surface)> {
    let (dmin, dmax) = (grid.voxels(p.seed.min), grid.voxels(p.seed.max));
    let mut out = Vec::new();
    let mut last: Option<VoxelKey> = None;
    for (s, &surf) in samples.iter().zip(surfaces) {
        let k = grid.key(s.p);
        if last == Some(k) {
            continue;
        }
        last = Some(k);
        if let Some(v) = top_in_column(occ, k.0, k.1, k.2 - dmin, k.2 - dmax) {
            out.push((v, surf));
        }
    }
    out
}
