//! Cluster labels renumbered by size, after clusters were merged, split or dropped.

use std::collections::HashMap;

use crate::grid::VoxelKey;

/// Cluster labels renumbered 1.. by size (largest first, ties by old label).
pub(crate) fn renumber_by_size(labels: HashMap<VoxelKey, i32>) -> HashMap<VoxelKey, i32> {
    let mut size: HashMap<i32, usize> = HashMap::new();
    for &c in labels.values() {
        *size.entry(c).or_default() += 1;
    }
    let mut live: Vec<i32> = size.keys().copied().collect();
    live.sort_by_key(|&c| (std::cmp::Reverse(size[&c]), c));
    let renum: HashMap<i32, i32> = live.iter().enumerate().map(|(n, &c)| (c, n as i32 + 1)).collect();
    labels.into_iter().map(|(k, c)| (k, renum[&c])).collect()
}
