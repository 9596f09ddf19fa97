//! The clusters stage (thesis §4.3.1): the walkable floor ([`crate::walkable`])
//! split into connected parts at the door voxels ([`crate::doors`]), one
//! surface each, small parts merged into a neighbour. The parts are the
//! candidate spaces that the leak stage ([`crate::leaks`]) then cuts apart
//! where no walk went through.

mod components;
mod renumber;

/// The walkable components with door voxels as barriers.
pub use components::clusters;
/// Cluster labels renumbered 1.. by size.
pub(crate) use renumber::renumber_by_size;
