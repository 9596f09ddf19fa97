//! Parameters of the leak cuts and lintels ([`crate::leaks`]), read from
//! `[walkable.leak]` and `[walkable.lintel]` (the walkable stage's section,
//! where they have always been; defined here so that the walkable
//! parameters need no later stage's module).

use serde::{Deserialize, Serialize};

/// Leak cuts ([`leaks`](crate::leaks), `[walkable.leak]`): where a cluster's floor runs on through a wall gap between two walked regions, the gap is cut.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LeakParams {
    /// Half-width of the walked band that a leak cut may not cross, m (the
    /// walker's path; [`leaks`](crate::leaks)).
    /// Default 0.2 (a walker's half width).
    pub walk_radius: f64,
    /// Runs of the walk in one cluster closer than this over its floor are
    /// one walked region, m ([`leaks`](crate::leaks)).
    /// Default 0.6 (a stride).
    pub join: f64,
    /// Widest unwalked gap between two walked regions that is cut as a wall
    /// gap, m: the widest glass pane or unwalked doorway (doors here are
    /// 0.8–1.6 m, [`crate::doors::DoorParams::max_width`]); a wider cross-section is one open
    /// space entered twice ([`leaks`](crate::leaks)).
    /// Default 1.8 (`doors.max_width`).
    pub max_gap: f64,
    /// Share of a leak cut's voxels that must lie under a wall sheet (a
    /// lintel or head over the gap) for the cut to be made ([`leaks`](crate::leaks)).
    /// Default 0.5 (set by hand).
    pub min_wall_share: f64,
    /// How far in xy from a cut voxel that wall sheet may be, m (half the
    /// thickest wall: the sheet is the wall's middle, the cut may run along a face).
    /// Default 0.25 (half a 50 cm wall).
    pub wall_reach: f64,
}

impl Default for LeakParams {
    fn default() -> Self {
        Self {
            walk_radius: 0.2,
            join: 0.6,
            max_gap: 1.8,
            min_wall_share: 0.5,
            wall_reach: 0.25,
        }
    }
}

/// Lintels over unwalked doorways ([`lintels`](crate::leaks::lintels), `[walkable.lintel]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LintelParams {
    /// Highest a ceiling or lintel is looked for above a floor, m
    /// ([`lintels`](crate::leaks::lintels); above it a column has no ceiling).
    /// Default 4.0 (a storey of the scenes and of office buildings is 2.6–3.6 m).
    pub reach: f64,
    /// How far at least a lintel's underside lies below its space's ceiling,
    /// m ([`lintels`](crate::leaks::lintels)). Default 0.3 (doors here are 2.0–2.2 m high under
    /// ceilings of 2.6 m and more; a ceiling's own noise is one or two voxels).
    pub drop: f64,
    /// Shortest head over an unwalked doorway, m ([`lintels`](crate::leaks::lintels); a lamp or a
    /// sprinkler is shorter). Default 0.5 (the narrowest door, `doors.min_width`).
    pub min_span: f64,
    /// Deepest head over an unwalked doorway across the opening, m
    /// ([`lintels`](crate::leaks::lintels); a lowered ceiling is deeper). Default 0.6 (a thick wall with its frames).
    pub max_depth: f64,
}

impl Default for LintelParams {
    fn default() -> Self {
        Self {
            reach: 4.0,
            drop: 0.3,
            min_span: 0.5,
            max_depth: 0.6,
        }
    }
}
