//! Spaces: clusters, α-shape floor polygons, space nodes and the connectivity graph (thesis §4.3).
//!
//! (Placeholder.)

use serde::{Deserialize, Serialize};

/// Parameters of the space geometry stage.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpaceParams {}
