//! Checks of the model's values before anything is written: finite
//! coordinates, positive sizes, rings with enough distinct corners.

use crate::indoorgml::GmlError;
use crate::indoorgml::solid::normalise_polygon;
use crate::model::Polygon2;

/// `Err(NonFinite)` naming the first value of `vals` that is not finite.
pub(in crate::indoorgml) fn finite(what: &'static str, id: i64, field: &'static str, vals: &[f64]) -> Result<(), GmlError> {
    match vals.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(GmlError::NonFinite { what, id, field, value }),
        None => Ok(()),
    }
}

/// Space `space_id`'s polygon number `k`, checked (every coordinate finite)
/// and normalised ([`normalise_polygon`]); the GML and GeoJSON writers share it.
pub(in crate::indoorgml) fn checked_polygon(space_id: i64, k: usize, p: &Polygon2) -> Result<Polygon2, GmlError> {
    for ring in std::iter::once(&p.exterior).chain(&p.holes) {
        finite("space", space_id, "polygon", &ring.concat())?;
    }
    normalise_polygon(p).map_err(|e| GmlError::DegenerateRing { space_id, polygon: k, ring: e.ring, distinct: e.distinct })
}

/// `Err(NonPositive)` unless `value` is above zero.
pub(super) fn positive(what: &'static str, id: i64, field: &'static str, value: f64) -> Result<(), GmlError> {
    if value > 0.0 { Ok(()) } else { Err(GmlError::NonPositive { what, id, field, value }) }
}
