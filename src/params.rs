//! Validation helpers every stage's parameter struct uses: a leaf module
//! (it imports nothing of the crate), so the stages need not import
//! [`crate::config`], which gathers their parameter structs.

/// A parameter value that cannot be used, with the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("parameter `{param}` = {value}: {reason}")]
pub struct ParamError {
    /// Dotted name, e.g. `voxel.size`.
    pub param: String,
    /// The offending value as written.
    pub value: String,
    /// Why it is rejected and what would be accepted.
    pub reason: String,
}

impl ParamError {
    /// Build a parameter error.
    pub fn new(param: &str, value: impl std::fmt::Display, reason: &str) -> Self {
        Self { param: param.to_string(), value: value.to_string(), reason: reason.to_string() }
    }
}

/// Reject `v` unless `lo < v <= hi` (and finite).
///
/// # Examples
/// ```
/// use indoorload::params::check_range;
/// assert!(check_range("voxel.size", 0.07, 0.0, 1.0).is_ok());
/// assert_eq!(check_range("voxel.size", 0.0, 0.0, 1.0).unwrap_err().param, "voxel.size");
/// ```
pub fn check_range(param: &str, v: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if v.is_finite() && v > lo && v <= hi {
        Ok(())
    } else {
        Err(ParamError::new(param, v, &format!("must be in ({lo}, {hi}]")))
    }
}

/// Reject `v` unless `0 <= v <= hi` (and finite).
pub fn check_nonneg(param: &str, v: f64, hi: f64) -> Result<(), ParamError> {
    if v.is_finite() && (0.0..=hi).contains(&v) {
        Ok(())
    } else {
        Err(ParamError::new(param, v, &format!("must be in [0, {hi}]")))
    }
}

/// Reject a count `v` unless `lo <= v <= hi`.
pub fn check_count(param: &str, v: usize, lo: usize, hi: usize) -> Result<(), ParamError> {
    if (lo..=hi).contains(&v) { Ok(()) } else { Err(ParamError::new(param, v, &format!("must be in [{lo}, {hi}]"))) }
}
