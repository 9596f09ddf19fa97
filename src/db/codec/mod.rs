//! Bytes ↔ values: the two binary formats the crate writes and reads itself.

/// Extended WKB geometries (PostGIS's binary geometry, as COPY sends it).
pub mod ewkb;
/// Little-endian primitives shared by both formats.
mod le_bytes;
/// pgpointcloud patches (the raw points' storage).
pub mod pcpatch;
