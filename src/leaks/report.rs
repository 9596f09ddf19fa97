//! What the leak cutting did ([`super::cut_leaks`], [`super::lintels`]),
//! stored with the dataset's statistics.

/// What the leak cutting did, and what still looks like a leak afterwards:
/// written to `indoor.dataset.stats` as `leaks`.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LeakReport {
    /// Walked regions found over all clusters before cutting.
    pub regions: usize,
    /// Gaps cut (each a minimum cut of at most `leak.max_gap`).
    pub cuts: usize,
    /// Voxels removed from their cluster by the cuts.
    pub cut_voxels: usize,
    /// Voxels removed because no walked region reaches them any more.
    pub unvisited_voxels: usize,
    /// Pairs of regions found to be one open space (cut wider than `leak.max_gap`).
    pub joined: usize,
    /// Unwalked doorways cut under their lintels ([`super::lintels`]).
    #[serde(default)]
    pub lintel_cuts: usize,
    /// Voxels those cuts removed: the floor under the lintels and the unvisited floor beyond them.
    #[serde(default)]
    pub lintel_voxels: usize,
    /// Doors whose two sides ended in one space: the rooms leak around
    /// them (set after the spaces are built; a warning is logged).
    pub suspect_doors: usize,
    /// Their ids in `indoor.door`.
    pub suspect_door_ids: Vec<i32>,
}
