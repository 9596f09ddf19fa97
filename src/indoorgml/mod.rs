//! IndoorGML 1.0 and GeoJSON export of a [`crate::model::NavModel`].
//!
//! (Placeholder.)
