//! Doorway detection from wall sheets and the trajectory (thesis §4.2.2, §5.2.3, §6.2).
//!
//! (Placeholder.)

use serde::{Deserialize, Serialize};

/// Parameters of door detection.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DoorParams {}
