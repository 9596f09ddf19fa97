//! Subspacing along the 2D medial axis and the navigation graph (thesis §4.4).
//!
//! (Placeholder.)

use serde::{Deserialize, Serialize};

/// Parameters of subspacing.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SubspaceParams {}
