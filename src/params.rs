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

/// The old flat names of a parameter section's grouped keys, so params
/// written before the groups were nested (`indoor.dataset.params`, users'
/// `params.toml`) still read, to the same values.
///
/// A section with groups reads through [`read_section`]: its table is
/// rewritten by [`nest_legacy`] and then deserialised as usual, so unknown
/// keys, old or new style, are still rejected by name.
pub trait LegacyKeys {
    /// `(old_key, "group.key")`: where each old flat key now lives.
    const MOVED: &'static [(&'static str, &'static str)];
    /// Old keys no longer used: read and dropped.
    const IGNORED: &'static [&'static str] = &[];
}

/// Rewrite one section's table from old flat keys to the nested form:
/// each key of `moved` present in `section` goes into its group's table
/// (made when absent); each key of `ignored` is dropped. A group whose
/// name was an old key of its own (`doors.fallback`, once a switch, now
/// the table holding it as `enabled`) is only moved when it is not a table
/// yet. A value given under its old and its new name is an error.
///
/// # Examples
/// ```
/// use indoorload::params::nest_legacy;
/// let mut v = serde_json::json!({ "fallback": false, "fallback_max_width": 1.5, "pole_precision": 0.01 });
/// let moved = [("fallback", "fallback.enabled"), ("fallback_max_width", "fallback.max_width")];
/// nest_legacy(v.as_object_mut().unwrap(), &moved, &["pole_precision"]).unwrap();
/// assert_eq!(v, serde_json::json!({ "fallback": { "enabled": false, "max_width": 1.5 } }));
/// ```
pub fn nest_legacy(
    section: &mut serde_json::Map<String, serde_json::Value>,
    moved: &[(&str, &str)],
    ignored: &[&str],
) -> Result<(), String> {
    for old in ignored {
        section.remove(*old);
    }
    // Take every old value out first: a group may carry an old key's name.
    let mut taken = Vec::new();
    for &(old, new) in moved {
        let (group, _) = new.split_once('.').expect("a move names group.key");
        let new_style = old == group && section.get(old).is_some_and(serde_json::Value::is_object);
        if !new_style && let Some(v) = section.remove(old) {
            taken.push((old, new, v));
        }
    }
    for (old, new, v) in taken {
        let (group, key) = new.split_once('.').expect("a move names group.key");
        let table = section.entry(group).or_insert_with(|| serde_json::Value::Object(Default::default()));
        let Some(table) = table.as_object_mut() else {
            return Err(format!("`{group}` must be a table (it holds `{new}`, formerly `{old}`)"));
        };
        if table.contains_key(key) {
            return Err(format!("`{old}` is the old name of `{new}`: give only one of them"));
        }
        table.insert(key.to_string(), v);
    }
    Ok(())
}

/// Read a parameter section that has old flat names ([`LegacyKeys`]): the
/// `deserialize_with` of [`crate::config::Config`]'s grouped sections.
pub fn read_section<'de, D, T>(d: D) -> Result<T, D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::de::DeserializeOwned + LegacyKeys,
{
    use serde::Deserialize;
    use serde::de::Error;
    let mut v = serde_json::Value::deserialize(d)?;
    if let Some(section) = v.as_object_mut() {
        nest_legacy(section, T::MOVED, T::IGNORED).map_err(D::Error::custom)?;
    }
    // The key inside the section that is wrong: serde_json's own error does not say.
    serde_path_to_error::deserialize(v).map_err(|e| D::Error::custom(format!("{}: {}", e.path(), e.inner())))
}
