//! Doorway detection from wall sheets and the trajectory (thesis §4.2.2,
//! §4.3.4, §5.2.3, §6.2).
//!
//! # Method
//! 1. Candidates (SQL, `indoor.door_candidates`): trajectory voxels under a
//!    wall-sheet voxel (*above*) or between wall-sheet voxels on opposite
//!    sides (*around*).
//! 2. [`crossings()`]: candidate samples in trajectory order form runs, one per
//!    passage; an *around*-only run longer than `max_around_run` is a narrow
//!    corridor, not a door frame, and is dropped (§4.2.2).
//! 3. **Fallback** ([`fallback_crossings`], beyond the thesis): its scan lost
//!    7 of 23 doors where an open door leaf hid one face of the wall or a
//!    thin partition had no medial sheet (§6.1–6.2). Without any wall sheet,
//!    a doorway is also a short narrow passage of the walk: at 1 m above the
//!    floor the free width across the walk drops below `max_width` over at
//!    most `fallback.max_run` metres, with wider space before and after, and
//!    the opening has a top (a lintel or the ceiling) over it. Furniture and
//!    lamps are too low or too short to pass both tests. A doorway whose
//!    head is the edge of a lower ceiling ([`step_crossings`]) is where the
//!    ceiling over the walk rises by `fallback.step_rise` and stays risen.
//! 4. [`measure()`]: the wall line through the passage (from wall-sheet voxels
//!    when there are, else across the walk), clear width between the jambs
//!    at 0.4–1.8 m above the floor, clear height to the lintel, floor level;
//!    [`refine()`] then re-measures it on the thinned points.
//! 5. [`merge()`]: a door crossed several times is one door (§4.3.2).
//!
//! The door voxels for the region growing are then marked in SQL
//! (`indoor.mark_door_voxels`).
//!
//! # Files
//! One file per step: `params.rs` ([`DoorParams`]), `model.rs` (the types
//! passed between the steps), `crossings.rs` (step 2), `fallback.rs`
//! and `step.rs` (step 3), `wall_line.rs` and `measure.rs` (step 4), `refine.rs`
//! (step 4, on points), `merge.rs` (step 5); `walk.rs` and `probe.rs` hold
//! the trajectory and voxel helpers the steps share.

mod crossings;
mod fallback;
#[cfg(test)]
mod fixtures;
mod measure;
mod merge;
mod model;
mod params;
mod probe;
mod refine;
mod step;
mod walk;
mod wall_line;

/// Passages through the SQL candidates, in trajectory order (step 2).
pub use crossings::crossings;
/// Fallback passages without wall sheets (step 3).
pub use fallback::fallback_crossings;
/// Passages under a ceiling step, the fallback's second part (step 3).
pub use step::{step_crossings, with_step_doors};
/// Measure a passage into a door (step 4).
pub use measure::measure;
/// Merge doors crossed several times (step 5).
pub use merge::merge;
/// The types passed between the steps.
pub use model::{Crossing, DoorFound, Method, StepFace};
/// Parameters of door detection.
pub use params::{AboveParams, DoorParams, FallbackParams, FrameParams, MeasureParams};
/// Re-measure a door on the thinned points (step 4, refined).
pub use refine::refine;
/// The point index [`refine()`] takes (from [`crate::geom`]).
pub use crate::geom::PointIndex;
