//! 3D medial axis transform and wall sheets (thesis §2.4.2, §4.1, §5.2.2, §6.1).
//!
//! (Placeholder: the stage is being written; see issue "3D medial axis transform and wall sheets".)

use serde::{Deserialize, Serialize};

/// Parameters of the MAT stage.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MatParams {}
