//! Parameters of the stair and slope ends ([`crate::graph::stair_ends()`]), read
//! from `[walkable.stair_ends]` (the walk's stair and slope runs are found by
//! the walkable stage).

use serde::{Deserialize, Serialize};

/// Stair and slope ends ([`stair_ends()`](crate::graph::stair_ends()), `[walkable.stair_ends]`): where the navigation graph leaves a floor for a stair or slope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StairEndParams {
    /// Stair or slope ends of several passes closer than this are one end, m
    /// ([`stair_ends()`](crate::graph::stair_ends()); a flight is at least 0.9 m wide, passes up and down
    /// it end within a stride of each other).
    /// Default 1.0.
    pub merge: f64,
    /// How far beyond a stair or slope end, in m of horizontal walk, its
    /// approach point lies on the floor ([`stair_ends()`](crate::graph::stair_ends()); about one stride).
    /// Default 0.5.
    pub approach: f64,
    /// Floor height under a stair end with no floor voxel found, m below the
    /// scanner ([`stair_ends()`](crate::graph::stair_ends()); a hand-held scanner is carried 1.2–1.5 m up).
    /// Default 1.3.
    pub floor_fallback: f64,
}

impl Default for StairEndParams {
    fn default() -> Self {
        Self {
            merge: 1.0,
            approach: 0.5,
            floor_fallback: 1.3,
        }
    }
}
