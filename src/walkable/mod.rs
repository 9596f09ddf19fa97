//! Walkable voxels grown from the trajectory (thesis §2.2.2, Staats 2017; §5.2.1).
//!
//! (Placeholder.)

use serde::{Deserialize, Serialize};

/// Parameters of the walkable-space stage.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WalkableParams {}
