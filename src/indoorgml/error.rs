//! Errors of the IndoorGML and GeoJSON exporters.

use crate::params::ParamError;

/// Why an export could not be written. Every variant names the model row
/// (space, door, node or edge id) that was wrong.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GmlError {
    /// The output could not be written.
    #[error("writing the export failed: {0}")]
    Io(#[from] std::io::Error),
    /// A [`crate::indoorgml::GmlOptions`] value is out of range.
    #[error("invalid export option: {0}")]
    Param(#[from] ParamError),
    /// A coordinate or size is NaN or infinite.
    #[error("{what} {id}: {field} = {value} is not finite")]
    NonFinite {
        /// `space`, `door`, `node` or `edge`.
        what: &'static str,
        /// The row id.
        id: i64,
        /// Which value (`polygon`, `center`, `pos`, `line`, `floor_z`, ...).
        field: &'static str,
        /// The value found.
        value: f64,
    },
    /// A polygon ring has fewer than 3 distinct corners once repeated
    /// consecutive points are dropped.
    #[error(
        "space {space_id}, polygon {polygon}, {}: only {distinct} distinct points; a ring needs at least 3",
        if *ring == 0 { "exterior ring".to_string() } else { format!("hole {ring}") }
    )]
    DegenerateRing {
        /// The space.
        space_id: i64,
        /// Index into `Space::polygons`.
        polygon: usize,
        /// 0 = exterior, k = the k-th hole (1-based).
        ring: usize,
        /// Distinct consecutive points left.
        distinct: usize,
    },
    /// A size that must be positive is not (space height, door width/height).
    #[error("{what} {id}: {field} = {value} must be positive (or export without 3D cells)")]
    NonPositive {
        /// `space` or `door`.
        what: &'static str,
        /// The row id.
        id: i64,
        /// `height_m` or `width_m`.
        field: &'static str,
        /// The value found.
        value: f64,
    },
    /// An edge names a node that is not in the model's nodes of the same graph.
    #[error("{graph} edge {edge_id}: node {node_id} is not a {graph} node of the model")]
    DanglingEdge {
        /// `connectivity` or `navigation`.
        graph: &'static str,
        /// The edge.
        edge_id: i64,
        /// The missing endpoint.
        node_id: i64,
    },
    /// Two rows of one table share an id, so their gml:ids would collide.
    #[error("duplicate {what} id {id}: gml:ids must be unique")]
    DuplicateId {
        /// `space`, `door`, `node` or `edge`.
        what: &'static str,
        /// The repeated id.
        id: i64,
    },
    /// JSON encoding failed (GeoJSON writer).
    #[error("GeoJSON encoding failed: {0}")]
    Json(#[from] serde_json::Error),
}

/// `Err(DuplicateId)` naming the smallest of `ids` that occurs more than
/// once (`what`: `space`, `door`, `node` or `edge`); the GML and GeoJSON
/// writers and [`DualSpace::new`](super::layers::DualSpace::new) share it.
pub(super) fn unique_ids(what: &'static str, ids: impl IntoIterator<Item = i64>) -> Result<(), GmlError> {
    let mut v: Vec<i64> = ids.into_iter().collect();
    v.sort_unstable();
    match v.windows(2).find(|w| w[0] == w[1]) {
        Some(w) => Err(GmlError::DuplicateId { what, id: w[0] }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod test {
    use super::*;

    fn dup(r: Result<(), GmlError>) -> Option<(&'static str, i64)> {
        match r {
            Err(GmlError::DuplicateId { what, id }) => Some((what, id)),
            Ok(()) => None,
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn unique_ids_names_the_smallest_repeated_id() {
        assert_eq!(dup(unique_ids("space", [3, 1, 2])), None);
        assert_eq!(dup(unique_ids("door", [])), None);
        // 9 repeats first in input order, 4 is the smallest repeated: the answer does not depend on the order.
        assert_eq!(dup(unique_ids("node", [9, 5, 9, 4, 7, 4])), Some(("node", 4)));
        assert_eq!(dup(unique_ids("node", [4, 7, 4, 9, 5, 9])), Some(("node", 4)));
        assert_eq!(dup(unique_ids("edge", [-1, -1])), Some(("edge", -1)));
        let e = unique_ids("space", [2, 2]).unwrap_err();
        assert_eq!(e.to_string(), "duplicate space id 2: gml:ids must be unique");
    }
}
