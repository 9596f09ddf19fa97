//! The graph stage's own computation (thesis §4.3.2, §4.4.2): the stair and
//! slope ends, where the navigation graph leaves a floor space for a stair
//! or slope space.


mod stair_ends;

/// Parameters of the stair and slope ends (`[walkable.stair_ends]`).
pub use crate::walkable::StairEndParams;
/// The ends of every stair or slope run of the walk.
pub use stair_ends::{StairEnd, stair_ends};
