//! Dataset names: the rule every name follows, and a usable default.

use crate::db::DbError;

/// A dataset name must be a plain identifier (it names a QGIS schema later and
/// is never interpolated into SQL): an ASCII letter or `_`, then letters,
/// digits or `_`, at most 63 characters. The same rule is the CHECK
/// `dataset_name_rule` of migration V7, and names are unique regardless of
/// case (index `dataset_name_ci`; [`super::dataset::begin`] says so before a load).
pub fn check_name(name: &str) -> Result<(), DbError> {
    let mut ch = name.chars();
    let ok = match ch.next() {
        Some(c) if c.is_ascii_alphabetic() || c == '_' => {
            name.len() <= 63 && ch.all(|c| c.is_ascii_alphanumeric() || c == '_')
        }
        _ => false,
    };
    if ok { Ok(()) } else { Err(DbError::BadName { name: name.into() }) }
}

/// Make a usable default dataset name from a file stem.
pub fn name_from_stem(stem: &str) -> String {
    let mut s: String = stem.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if !s.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        s.insert(0, '_');
    }
    s.truncate(63);
    s
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn names_are_plain_identifiers() {
        for ok in ["demo", "scan_2019", "_x", "A1"] {
            check_name(ok).unwrap();
        }
        for bad in ["", "1scan", "a b", "x;drop table", "a-b", &"x".repeat(64), "é"] {
            assert!(check_name(bad).is_err(), "{bad}");
        }
        assert_eq!(name_from_stem("my scan-1"), "my_scan_1");
        assert_eq!(name_from_stem("2019"), "_2019");
        check_name(&name_from_stem("2019 ü")).unwrap();
    }
}
