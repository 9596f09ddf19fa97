//! One typed configuration for the whole pipeline: defaults from the thesis,
//! overridden by a `params.toml` (`--config`), overridden by command-line flags.
//!
//! Each stage owns its parameter struct (in its own module); this file only
//! gathers them. A `params.toml` names stages as tables:
//!
//! ```toml
//! [voxel]
//! size = 0.07
//!
//! [mat]
//! thin_to = 0.05   # m; 0 = a quarter of voxel.size (crate::mat::MatParams::thin_to)
//! ```
//!
//! Unknown keys are rejected, so a typo does not silently run with defaults.

use serde::{Deserialize, Serialize};
use std::path::Path;

pub use crate::params::{ParamError, check_range};
use crate::params::{check_count, read_section};

use crate::doors::DoorParams;
use crate::mat::MatParams;
use crate::spaces::SpaceParams;
use crate::storeys::StoreyParams;
use crate::subspace::SubspaceParams;
use crate::walkable::WalkableParams;

/// Voxelisation (thesis §2.2.1, §5.2.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VoxelParams {
    /// Voxel edge in metres. Thesis §5.2.1 (after Staats 2017): 7 cm, small
    /// enough to resolve stair steps.
    pub size: f64,
    /// Noise filter: a voxel with fewer points is not kept (§2.2.1). The thesis
    /// gives no value; 2 drops isolated range outliers while keeping far, sparse
    /// walls (a wall 10 m away at 43 k pts/s still puts > 5 points in a 7 cm voxel).
    pub min_points: u32,
}

impl Default for VoxelParams {
    fn default() -> Self {
        Self { size: 0.07, min_points: 2 }
    }
}

impl VoxelParams {
    /// Cross-field checks.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("voxel.size", self.size, 0.005, 1.0)?;
        check_count("voxel.min_points", self.min_points as usize, 1, 1_000_000)
    }
}

/// Accessibility limits (thesis §4.3.4, §5.2.7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AccessParams {
    /// A door narrower than this is closed to wheelchairs (m). 0.80 m is the
    /// usual clear-width minimum in building codes.
    pub min_door_width: f64,
    /// A door lower than this is closed to wheelchairs (m).
    pub min_door_height: f64,
    /// A slope steeper than this (rise over run between its lowest and
    /// highest end) is closed to wheelchairs. 1:12 is the usual ramp limit
    /// (ISO 21542:2021 §9.4, ADA Standards §405.2).
    pub max_ramp_gradient: f64,
}

impl Default for AccessParams {
    fn default() -> Self {
        Self { min_door_width: 0.80, min_door_height: 1.90, max_ramp_gradient: 1.0 / 12.0 }
    }
}

impl AccessParams {
    /// Cross-field checks.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("access.min_door_width", self.min_door_width, 0.0, 5.0)?;
        check_range("access.min_door_height", self.min_door_height, 0.0, 10.0)?;
        check_range("access.max_ramp_gradient", self.max_ramp_gradient, 0.0, 10.0)
    }
}

/// Which points share a patch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PatchLayout {
    /// The points of one cube of `block` metres (up to `max_points` a patch).
    Block,
    /// `max_points` consecutive points of the file.
    Time,
}

/// How the raw cloud is stored (`[points]` in params.toml).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PointParams {
    /// Patch layout: `block` (default) or `time`.
    pub layout: PatchLayout,
    /// Edge of a block, metres (layout `block`). 1 m: a patch is a piece of
    /// one or two surfaces, ~10 bits per coordinate at 1 mm.
    pub block: f64,
    /// Points per patch (at most; the last patch of a block or the file has
    /// fewer). pgpointcloud suggests a few hundred to a few thousand.
    pub max_points: u32,
}

impl Default for PointParams {
    fn default() -> Self {
        Self { layout: PatchLayout::Block, block: 1.0, max_points: 2000 }
    }
}

impl PointParams {
    /// Cross-field checks.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("points.block", self.block, 0.05, 100.0)?;
        if !(16..=65_535).contains(&self.max_points) {
            return Err(ParamError::new("points.max_points", self.max_points, "must be in [16, 65535]"));
        }
        Ok(())
    }
}

/// Every parameter of a run. Stored verbatim in `indoor.dataset.params`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// Voxel grid.
    pub voxel: VoxelParams,
    /// Normals, shrinking balls, medial sheets, wall-sheet filter.
    pub mat: MatParams,
    /// Walkable space and dynamic objects.
    #[serde(deserialize_with = "read_section")]
    pub walkable: WalkableParams,
    /// Doorway detection.
    #[serde(deserialize_with = "read_section")]
    pub doors: DoorParams,
    /// Space polygons.
    #[serde(deserialize_with = "read_section")]
    pub spaces: SpaceParams,
    /// Subspacing and navigation graph.
    #[serde(deserialize_with = "read_section")]
    pub subspace: SubspaceParams,
    /// Storeys from floor heights (one rule for the whole tool).
    pub storeys: StoreyParams,
    /// Accessibility.
    pub access: AccessParams,
    /// How the raw points are stored (pgpointcloud patches).
    pub points: PointParams,
    /// Scans made from stations: registration check and the planned walk.
    pub stations: crate::stations::StationParams,
}

/// One SQL function parameter whose `DEFAULT` (`sql/12_doors.sql`, `sql/15_spaces.sql`,
/// `sql/16_graph.sql`) must be
/// the pipeline's value of a Rust parameter, so an analyst's by-hand call
/// (`SELECT * FROM indoor.door_candidates(1)`) finds what `ingest` finds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SqlDefault {
    /// Function, e.g. `indoor.door_candidates`.
    pub function: &'static str,
    /// Its parameter.
    pub parameter: &'static str,
    /// The value the pipeline passes by default (from [`Config::default`]).
    pub value: f64,
    /// The Rust parameter it comes from.
    pub from: &'static str,
}

impl Config {
    /// Every SQL function default that mirrors a parameter of this
    /// configuration, with the value the pipeline passes (the one source:
    /// `tests/e2e/sql_defaults.rs` checks the SQL `DEFAULT` clauses against it).
    pub fn sql_defaults(&self) -> Vec<SqlDefault> {
        let d = &self.doors;
        let a = &self.access;
        let f = |function, parameter, value, from| SqlDefault { function, parameter, value, from };
        vec![
            f("indoor.door_candidates", "above_min", d.above.min, "doors.above.min"),
            f("indoor.door_candidates", "above_max", d.above.max, "doors.above.max"),
            f("indoor.door_candidates", "radius", d.around_radius, "doors.around_radius"),
            f("indoor.door_candidates", "sectors", f64::from(d.sectors), "doors.sectors"),
            f("indoor.mark_door_voxels", "depth", d.frame.depth, "doors.frame.depth"),
            f("indoor.mark_door_voxels", "margin", d.frame.margin, "doors.frame.margin"),
            // The pipeline reaches past the marked frame (crate::spaces::DOOR_SPACE_REACH_PAST_FRAME).
            f("indoor.assign_door_spaces", "reach", d.frame.depth + crate::spaces::DOOR_SPACE_REACH_PAST_FRAME, "doors.frame.depth + 0.4"),
            f("indoor.assign_door_spaces", "far_reach", d.frame.depth + crate::spaces::DOOR_SPACE_FAR_REACH_PAST_FRAME, "doors.frame.depth + 1.2"),
            f("indoor.build_connectivity", "min_width", a.min_door_width, "access.min_door_width"),
            f("indoor.build_connectivity", "min_height", a.min_door_height, "access.min_door_height"),
            f("indoor.build_connectivity", "max_gradient", a.max_ramp_gradient, "access.max_ramp_gradient"),
            f("indoor.mark_transition_spaces", "vestibule_max_area", self.spaces.vestibule_max_area, "spaces.vestibule_max_area"),
        ]
    }

    /// Read a `params.toml`; missing keys keep their defaults.
    pub fn from_toml_file(path: &Path) -> Result<Self, ConfigFileError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ConfigFileError::Read { path: path.display().to_string(), source: e })?;
        Self::from_toml_str(&text)
            .map_err(|e| ConfigFileError::Parse { path: path.display().to_string(), message: e })
    }

    /// Parse TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self, String> {
        toml::from_str(text).map_err(|e| e.to_string())
    }

    /// All cross-field checks of all stages.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.voxel.validate()?;
        self.mat.validate()?;
        self.walkable.validate()?;
        self.doors.validate()?;
        self.spaces.validate()?;
        self.subspace.validate()?;
        self.points.validate()?;
        self.storeys.validate()?;
        self.stations.validate()?;
        self.access.validate()
    }

    /// The configuration as JSON, for `indoor.dataset.params`.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("config serialises")
    }
}

/// A `params.toml` that cannot be read or parsed.
#[derive(Debug, thiserror::Error)]
pub enum ConfigFileError {
    /// The file cannot be read.
    #[error("cannot read config file {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not valid TOML for [`Config`].
    #[error("config file {path}: {message}")]
    Parse {
        /// The file.
        path: String,
        /// What the TOML parser said (line, column, key).
        message: String,
    },
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn the_readme_parameter_example_parses_and_validates() {
        // The `params.toml` a newcomer copies from README.md, section "Parameters".
        let readme = include_str!("../README.md");
        let section = &readme[readme.find("## Parameters").expect("README section Parameters")..];
        let start = section.find("```toml\n").expect("a toml block") + "```toml\n".len();
        let block = &section[start..start + section[start..].find("```").expect("the block's end")];
        let c = Config::from_toml_str(block).unwrap_or_else(|e| panic!("README example: {e}"));
        c.validate().unwrap_or_else(|e| panic!("README example: {e}"));
        assert_eq!(c.spaces.face.reach, 0.1);
    }

    #[test]
    fn defaults_are_the_thesis_values_and_valid() {
        let c = Config::default();
        assert_eq!(c.voxel.size, 0.07);
        c.validate().unwrap();
    }

    #[test]
    fn toml_overrides_and_rejects_unknown_keys() {
        let c = Config::from_toml_str("[voxel]\nsize = 0.05\n").unwrap();
        assert_eq!(c.voxel.size, 0.05);
        assert_eq!(c.voxel.min_points, VoxelParams::default().min_points);
        let e = Config::from_toml_str("[voxel]\nsise = 0.05\n").unwrap_err();
        assert!(e.contains("sise"), "{e}");
    }

    #[test]
    fn bad_voxel_size_is_named() {
        let mut c = Config::default();
        c.voxel.size = -1.0;
        let e = c.validate().unwrap_err();
        assert_eq!(e.param, "voxel.size");
    }

    /// The sections whose groups were nested, read from the nested and the old flat form.
    const NESTED_TOML: &str = "[doors]\nmax_width = 1.7\n[doors.fallback]\nenabled = false\nmax_width = 1.5\nmax_run = 0.8\n[doors.frame]\ndepth = 0.3\n\
        [walkable]\nheadroom = 1.9\n[walkable.seed]\nmax = 2.2\n[walkable.dynamic]\nspan = 2.0\n[walkable.leak]\nmax_gap = 1.6\n[walkable.lintel]\ndrop = 0.25\n\
        [walkable.stair_ends]\nmerge = 0.9\n[spaces]\nmin_hole_area = 0.2\n[spaces.alpha]\nfixed = 0.3\nstep = 1.5\n\
        [spaces.face]\nreach = 0.08\n[spaces.snap]\npasses = 2\n[spaces.ceiling]\nsample_every = 5\n[spaces.wall]\nfill = 0.6\n\
        [subspace]\nprune_length = 0.4\n[subspace.shortcut]\ngain = 0.8\n";
    const FLAT_TOML: &str = "[doors]\nmax_width = 1.7\nfallback = false\nfallback_max_width = 1.5\nmax_fallback_run = 0.8\nframe_depth = 0.3\n\
        [walkable]\nheadroom = 1.9\nseed_max = 2.2\ndynamic_span = 2.0\nleak_max_gap = 1.6\nlintel_drop = 0.25\nstair_end_merge = 0.9\n\
        [spaces]\nmin_hole_area = 0.2\nalpha = 0.3\nalpha_step = 1.5\nface_reach = 0.08\nsnap_passes = 2\nceiling_sample_every = 5\npole_precision = 0.02\nwall_fill = 0.6\n\
        [subspace]\nprune_length = 0.4\nshortcut_gain = 0.8\n";

    #[test]
    fn old_flat_names_read_as_the_nested_ones() {
        let nested = Config::from_toml_str(NESTED_TOML).unwrap();
        assert_eq!(nested.doors.fallback.max_width, 1.5);
        assert!(!nested.doors.fallback.enabled);
        assert_eq!(nested.spaces.alpha.fixed, Some(0.3));
        assert_ne!(nested, Config::default());
        let flat = Config::from_toml_str(FLAT_TOML).unwrap();
        assert_eq!(flat, nested);
        // The same in JSON, as `indoor.dataset.params` stored it.
        let flat_json: serde_json::Value = serde_json::from_str(
            r#"{"doors": {"max_width": 1.7, "fallback": false, "fallback_max_width": 1.5, "max_fallback_run": 0.8, "frame_depth": 0.3},
                "walkable": {"headroom": 1.9, "seed_max": 2.2, "dynamic_span": 2.0, "leak_max_gap": 1.6, "lintel_drop": 0.25, "stair_end_merge": 0.9},
                "spaces": {"min_hole_area": 0.2, "alpha": 0.3, "alpha_step": 1.5, "face_reach": 0.08, "snap_passes": 2,
                           "ceiling_sample_every": 5, "pole_precision": 0.02, "wall_fill": 0.6},
                "subspace": {"prune_length": 0.4, "shortcut_gain": 0.8}}"#,
        )
        .unwrap();
        assert_eq!(serde_json::from_value::<Config>(flat_json).unwrap(), nested);
        assert_eq!(serde_json::from_value::<Config>(nested.to_json()).unwrap(), nested);
        // A stored `"alpha": null` (automatic α) is `alpha.fixed` unset.
        let auto: Config = serde_json::from_str(r#"{"spaces": {"alpha": null, "alpha_min_voxels": 0.8}}"#).unwrap();
        assert_eq!(auto.spaces.alpha.fixed, None);
        assert_eq!(auto.spaces.alpha.min_voxels, 0.8);
    }

    #[test]
    fn every_default_round_trips_through_json_nested() {
        let d = Config::default();
        let json = d.to_json();
        assert!(json["doors"]["fallback"]["max_width"].is_number(), "{json}");
        assert!(json["doors"].get("fallback_max_width").is_none());
        assert!(json["spaces"].get("pole_precision").is_none());
        for section in ["walkable", "doors", "spaces", "subspace"] {
            assert!(json[section].as_object().unwrap().values().any(|v| v.is_object()), "{section} has groups");
        }
        assert_eq!(serde_json::from_value::<Config>(json.clone()).unwrap(), d);
        // And through its text, as the database hands it back.
        assert_eq!(serde_json::from_str::<Config>(&json.to_string()).unwrap(), d);
    }

    #[test]
    fn unknown_keys_old_or_new_style_are_named() {
        for (text, bad) in [
            ("[doors]\nfallback_max_widht = 1.5\n", "fallback_max_widht"),
            ("[doors.fallback]\nmax_widht = 1.5\n", "max_widht"),
            ("[walkable]\nleak_max_gapp = 1.5\n", "leak_max_gapp"),
            ("[walkable.leak]\nmax_gapp = 1.5\n", "max_gapp"),
            ("[spaces]\nalfa = 0.3\n", "alfa"),
            ("[subspace.shortcut]\ngian = 0.8\n", "gian"),
        ] {
            let e = Config::from_toml_str(text).unwrap_err();
            assert!(e.contains(bad), "{text}: {e}");
        }
        let e = serde_json::from_str::<Config>(r#"{"doors": {"fallback": {"enabeld": true}}}"#).unwrap_err().to_string();
        assert!(e.contains("enabeld"), "{e}");
        // One value under both names is refused, naming both.
        let e = Config::from_toml_str("[doors]\nfallback_lintel = 0.2\n[doors.fallback]\nlintel = 0.3\n").unwrap_err();
        assert!(e.contains("fallback_lintel") && e.contains("fallback.lintel"), "{e}");
    }

    #[test]
    fn validate_names_the_nested_key() {
        let mut c = Config::default();
        c.doors.fallback.max_width = 5.0;
        assert_eq!(c.validate().unwrap_err().param, "doors.fallback.max_width");
        let mut c = Config::default();
        c.walkable.lintel.min_span = 3.0;
        assert_eq!(c.validate().unwrap_err().param, "walkable.lintel.min_span");
    }

    /// Every leaf of the defaults' JSON: (dotted key, value).
    fn leaves(v: &serde_json::Value, at: &str, out: &mut Vec<(String, serde_json::Value)>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, v) in m {
                    leaves(v, &if at.is_empty() { k.clone() } else { format!("{at}.{k}") }, out);
                }
            }
            v => out.push((at.to_string(), v.clone())),
        }
    }

    /// `key = value` in the TOML table the dotted key names.
    fn toml_setting(key: &str, value: &str) -> String {
        let (table, name) = key.rsplit_once('.').expect("every key is in a table");
        format!("[{table}]\n{name} = {value}\n")
    }

    #[test]
    fn every_parameter_refuses_a_wrong_type_and_every_number_a_value_out_of_range_naming_its_key() {
        let mut all = Vec::new();
        leaves(&Config::default().to_json(), "", &mut all);
        assert!(all.len() > 100, "{} parameters", all.len());
        let mut unchecked = Vec::new();
        for (key, value) in &all {
            let name = key.rsplit('.').next().unwrap();
            // A wrong type: a string for a number or a flag, a number for a string.
            let wrong = if value.is_string() { "1.5" } else { "\"many\"" };
            if !value.is_null() {
                let e = Config::from_toml_str(&toml_setting(key, wrong)).unwrap_err();
                assert!(e.contains(name), "{key} = {wrong}: {e}");
            }
            // Out of range, below and above: refused by validate, naming the key.
            if value.is_number() {
                let refused = |v: f64| {
                    let text = if value.is_f64() { format!("{v:.1}") } else { format!("{}", v as i64) };
                    match Config::from_toml_str(&toml_setting(key, &text)) {
                        Err(e) => e.contains(name),
                        Ok(c) => c.validate().is_err_and(|e| e.param == *key),
                    }
                };
                if !(refused(-1.0e10) && refused(1.0e10)) {
                    unchecked.push(key.clone());
                }
            }
        }
        assert!(unchecked.is_empty(), "parameters with no range check: {unchecked:?}");
    }

    #[test]
    fn params_stored_before_the_groups_still_read() {
        // `Config::default().to_json()` of the flat layout (every key of the
        // old structs, `spaces.pole_precision` included): the values it
        // stored, the defaults of today for the keys it did not have.
        let old: Config = serde_json::from_str(include_str!("../tests/fixtures/params-c7a378c.json")).unwrap();
        let mut then = Config::default();
        then.doors.max_width = 1.8;
        assert_eq!(old, then);
        // Params a dataset of an older release stored (tests/fixtures/upgrade-3bfa16b).
        let text = include_str!("../tests/fixtures/params-3bfa16b.json");
        let stored: serde_json::Value = serde_json::from_str(text).unwrap();
        let c: Config = serde_json::from_str(text).unwrap();
        assert_eq!(c.doors.fallback.enabled, stored["doors"]["fallback"].as_bool().unwrap());
        assert_eq!(c.doors.fallback.widening, stored["doors"]["fallback_widening"].as_f64().unwrap());
        assert_eq!(c.doors.fallback.max_run, stored["doors"]["max_fallback_run"].as_f64().unwrap());
        assert_eq!(c.walkable.dynamic.span, stored["walkable"]["dynamic_span"].as_f64().unwrap());
        assert_eq!(c.spaces.alpha.min_voxels, stored["spaces"]["alpha_min_voxels"].as_f64().unwrap());
        assert_eq!(c.spaces.alpha.fixed, stored["spaces"]["alpha"].as_f64());
        assert_eq!(c.doors.max_width, stored["doors"]["max_width"].as_f64().unwrap());
    }
}
