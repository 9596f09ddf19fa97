//! Passages only where the walk went: cutting the leaks between spaces
//! (beyond the thesis; its §6.2 and §7.4 list rooms that merged).
//!
//! # Why
//! Region growing from the trajectory with the doors as barriers (§4.3.1)
//! joins two rooms whenever *any* gap connects their floors: a glass pane
//! that reaches the floor (no returns, the floor runs on under it), an open
//! doorway that was never walked, a gap behind a cabinet, or the part of a
//! walked opening that the door barrier did not cover (an opening up to the
//! ceiling, a leaf flat against the wall). The thesis's own premise says
//! what such a gap is: a door is an opening the trajectory passes through,
//! so a gap that no walk went through separates spaces.
//!
//! # Method
//! 1. [`walk_regions`]: the trajectory is cut into *runs* at every door it
//!    crosses (a sample standing on a door voxel); each run lies in one
//!    cluster. Runs of one cluster that come within `leak.join` metres of
//!    each other over that cluster's own floor (the straight line between
//!    the two samples never leaves it) are one *walked region*: the walker
//!    was in one room. A correct room or corridor has one walked region; a
//!    cluster with two is two rooms joined by a gap, or one room entered
//!    twice along different paths.
//! 2. [`cut_leaks`]: between two walked regions of one cluster, the
//!    narrowest unwalked cross-section (a minimum vertex cut on the
//!    cluster's floor voxels, by augmenting paths; voxels within
//!    `leak.walk_radius` of the walk cannot be cut) is the gap. If it is at
//!    most `leak.max_gap` metres wide, it is a wall gap: its voxels leave the
//!    cluster, which falls apart into the rooms. If it is wider, the two
//!    regions are one open space entered twice, and they are joined.
//!    Repeated until no cluster holds two walked regions.
//!
//!    Two regions that the walk goes between through a door (one run ends
//!    at a door and the next, on its other side, is in the same cluster:
//!    [`WalkRegions::door_steps`](regions::WalkRegions::door_steps)) are two spaces for certain, and the gap
//!    is cut whatever is over it: that is a glass pane beside a door, a leaf
//!    flat against the wall, the part of a full-height opening the door
//!    barrier did not cover. Between regions with no door step (one space
//!    entered twice, or two rooms each entered from elsewhere), a cut counts
//!    only where it lies in a wall line: most of its voxels have a wall sheet
//!    over them (`leak.min_wall_share`; the lintel over a glass pane or an
//!    unwalked doorway). A narrow stretch of open floor walked twice (a stair
//!    landing, a hall's waist) has none and stays whole.
//!
//! Before that, clusters of one main surface that the walk steps between
//! without crossing a door (over at most `leak.join` of unknown ground) are
//! joined: the walker went through no doorway.
//!
//! Parts of a cluster that no walked region reaches after the cuts (the
//! floor seen through a gap) leave the cluster too: a space is visited.

mod cut;
mod join;
pub mod lintels;
mod min_cut;

mod parts;
mod regions;
mod report;

#[cfg(test)]
mod fixtures;

/// Cutting the leaks between walked regions of a cluster.
pub use cut::cut_leaks;
/// A minimum vertex cut between two vertex sets of a graph.
pub use min_cut::min_vertex_cut;
/// The walked regions of each cluster.
pub use regions::{Region, WalkRegions, walk_regions};
/// What the leak cutting did.
pub use report::LeakReport;
/// Parameters of the leak cuts and lintels (`[walkable.leak]`, `[walkable.lintel]`).
pub use crate::walkable::{LeakParams, LintelParams};

