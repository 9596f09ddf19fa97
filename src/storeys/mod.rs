//! Storeys: the floor levels of a building, derived once per run from the
//! spaces' floor heights, and the one rule that says which storey a thing at
//! a given height belongs to (`indoor.storey`, issue 15).
//!
//! The thesis (§4.3.2, §5.2.8) groups spaces into storeys by floor height
//! without saying how; indoorload had three different rules (1.0 m in the
//! plot, 0.6 m in the space partition, 1.5 m in the SQL API). There is one now:
//!
//! # Algorithm
//! 1. **Levels.** The floor heights of rooms, corridors and halls (not
//!    stairs or slopes: they join levels) are sorted and chained: the next
//!    height starts a new level when it lies more than
//!    [`StoreyParams::gap`] (default 0.6 m) above the previous one
//!    ([`group_levels`]). A level's floor elevation is its lowest floor.
//! 2. **Storeys and half-levels.** A level whose floor lies less than
//!    [`StoreyParams::min_height`] (default 2.0 m, lower than anyone's
//!    headroom) above the last full storey is a *half-level* of that storey
//!    (a split-level floor, a raised platform), named `half-level +0.5 m`
//!    (its height above that storey, 2 decimals at most); the others are full
//!    storeys, numbered 0, 1, 2 … from the lowest and named `"0"`, `"1"` ….
//!    Storey ids count every level from 0 at the lowest (`plot --storey N`).
//! 3. **Bands.** Storey `s` owns the heights `[floor_s − gap/2, floor_{s+1} − gap/2)`
//!    (the lowest one from −∞, the highest one to +∞): a door, node, stair end
//!    or voxel at floor-level height `z` belongs to the storey whose band
//!    holds `z` ([`storey_at`]). Every floor of a level lies inside its band,
//!    so spaces are in the storey their level made. A stair or ramp (space or
//!    edge) references the storeys of its bottom and its top (`storey`,
//!    `storey_to`).
//!
//! The pure functions here take slices and return values; the glue
//! (`crate::pipeline::storeys`) and `crate::db::io::storeys` write
//! `indoor.storey` and the storey references (set-based SQL,
//! `migrations/V12__storeys.sql`, functions in `sql/34_storeys.sql`).
//!
//! # Examples
//! ```
//! use indoorload::storeys::{derive, storey_at, Floor, StoreyParams};
//! let floors = [
//!     Floor { z: 0.0, height: 2.6 },
//!     Floor { z: 0.05, height: 2.6 },
//!     Floor { z: 0.8, height: 2.2 },   // a split level, 0.8 m up
//!     Floor { z: 3.1, height: 2.6 },
//! ];
//! let s = derive(&floors, &StoreyParams::default());
//! let names: Vec<&str> = s.iter().map(|s| s.name.as_str()).collect();
//! assert_eq!(names, ["0", "half-level +0.8 m", "1"]);
//! assert_eq!(storey_at(&s, 3.05), 2);
//! assert_eq!(s[2].level, 1);
//! ```


use serde::{Deserialize, Serialize};

use crate::params::{ParamError, check_range};

/// How floors are grouped into storeys (config table `[storeys]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StoreyParams {
    /// Floors more than this many metres above the next lower floor start a
    /// new level (m). Default 0.6: more than the highest step the walk
    /// climbs without a stair (`walkable.max_step`, 0.22 m) plus the voxel
    /// quantisation of two floors (2 × 7 cm), less than a half-level.
    pub gap: f64,
    /// A level less than this many metres above the last full storey is a
    /// half-level of it (m). Default 2.0: no storey is lower than headroom.
    pub min_height: f64,
}

impl Default for StoreyParams {
    fn default() -> Self {
        Self { gap: 0.6, min_height: 2.0 }
    }
}

impl StoreyParams {
    /// Cross-field checks.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("storeys.gap", self.gap, 0.0, 10.0)?;
        check_range("storeys.min_height", self.min_height, 0.0, 20.0)?;
        if self.min_height < self.gap {
            return Err(ParamError::new("storeys.min_height", self.min_height, "must not be lower than storeys.gap"));
        }
        Ok(())
    }
}

/// One floor space as the storey rule sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Floor {
    /// Floor height (z of the walking surface, m).
    pub z: f64,
    /// Clear height to the ceiling (m); 0 or less when unknown.
    pub height: f64,
}

/// One storey (a row of `indoor.storey`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Storey {
    /// 0, 1, 2 … from the lowest level (half-levels included).
    pub id: i32,
    /// Floor number: full storeys 0, 1, 2 … from the lowest; a half-level
    /// carries the number of the full storey below it.
    pub level: i32,
    /// True for a half-level.
    pub half_level: bool,
    /// `"0"`, `"1"`, … or `"half-level +0.5 m"`.
    pub name: String,
    /// Floor elevation: the lowest floor of the level (m).
    pub floor_z: f64,
    /// Ceiling elevation: the median of floor + clear height over its
    /// spaces, when known (m).
    pub ceiling_z: Option<f64>,
    /// Lower end of the storey's height band (−∞ for the lowest).
    pub z_min: f64,
    /// Upper end of the band, exclusive (+∞ for the highest).
    pub z_max: f64,
    /// Floor spaces in the level.
    pub n_spaces: usize,
}

/// Level of each floor height: heights sorted and chained, a new level
/// where the next lies more than `gap` above the previous (step 1 of the
/// module's rule). Returns one level index per input, 0 for the lowest;
/// NaN heights go to level 0.
///
/// This is the rule `spaces::partition_by_level` should group by.
///
/// # Examples
/// ```
/// assert_eq!(indoorload::storeys::group_levels(&[3.0, 0.1, 0.0, 3.4, 6.0], 0.6), vec![1, 0, 0, 1, 2]);
/// ```
pub fn group_levels(z: &[f64], gap: f64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..z.len()).collect();
    order.sort_by(|&a, &b| z[a].total_cmp(&z[b]));
    let mut out = vec![0; z.len()];
    let mut level = 0;
    let mut prev: Option<f64> = None;
    for &i in &order {
        if !z[i].is_finite() {
            continue;
        }
        if let Some(p) = prev
            && z[i] - p > gap
        {
            level += 1;
        }
        prev = Some(z[i]);
        out[i] = level;
    }
    out
}

/// The floors of a model's spaces: rooms, corridors and halls (stairs and
/// slopes join storeys, they have none of their own).
pub fn floors_of(spaces: &[crate::model::Space]) -> Vec<Floor> {
    use crate::model::SpaceKind;
    spaces
        .iter()
        .filter(|s| !matches!(s.kind, SpaceKind::Stair | SpaceKind::Slope))
        .map(|s| Floor { z: s.floor_z, height: s.height_m })
        .collect()
}

/// Storeys of a building from its floor spaces (the module's rule, steps 1
/// and 2, with the bands of step 3). No floors: one storey `"0"` at 0 m
/// owning every height, so every feature still has a storey.
pub fn derive(floors: &[Floor], params: &StoreyParams) -> Vec<Storey> {
    let floors: Vec<Floor> = floors.iter().copied().filter(|f| f.z.is_finite()).collect();
    let z: Vec<f64> = floors.iter().map(|f| f.z).collect();
    let level_of = group_levels(&z, params.gap);
    let n_levels = level_of.iter().max().map_or(0, |m| m + 1);
    if n_levels == 0 {
        return vec![Storey {
            id: 0,
            level: 0,
            half_level: false,
            name: "0".into(),
            floor_z: 0.0,
            ceiling_z: None,
            z_min: f64::NEG_INFINITY,
            z_max: f64::INFINITY,
            n_spaces: 0,
        }];
    }
    let mut out: Vec<Storey> = Vec::with_capacity(n_levels);
    let mut last_full: Option<(i32, f64)> = None;
    for l in 0..n_levels {
        let members: Vec<&Floor> = floors.iter().zip(&level_of).filter(|(_, lv)| **lv == l).map(|(f, _)| f).collect();
        let floor_z = members.iter().map(|f| f.z).fold(f64::INFINITY, f64::min);
        let mut ceil: Vec<f64> = members.iter().filter(|f| f.height > 0.0).map(|f| f.z + f.height).collect();
        let ceiling_z = crate::geom::median(&mut ceil);
        let (level, half_level, name) = match last_full {
            Some((n, base)) if floor_z - base < params.min_height => (n, true, format!("half-level {} m", signed_metres(floor_z - base))),
            Some((n, _)) => (n + 1, false, (n + 1).to_string()),
            None => (0, false, "0".to_string()),
        };
        if !half_level {
            last_full = Some((level, floor_z));
        }
        out.push(Storey {
            id: l as i32,
            level,
            half_level,
            name,
            floor_z,
            ceiling_z,
            z_min: f64::NEG_INFINITY,
            z_max: f64::INFINITY,
            n_spaces: members.len(),
        });
    }
    for s in 1..out.len() {
        let b = out[s].floor_z - params.gap / 2.0;
        out[s - 1].z_max = b;
        out[s].z_min = b;
    }
    out
}

/// The storey (index into `storeys`, which is its id) whose band holds
/// height `z` (step 3 of the module's rule). `storeys` as [`derive()`] made
/// them (sorted, bands contiguous); NaN goes to storey 0.
pub fn storey_at(storeys: &[Storey], z: f64) -> usize {
    storeys.iter().rposition(|s| z >= s.z_min).unwrap_or(0)
}

/// `+0.5`, `+0.75`, `-1.2`: metres with at most 2 decimals and a sign.
fn signed_metres(v: f64) -> String {
    let s = format!("{:+.2}", v);
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod test {
    use super::*;

    fn f(z: f64) -> Floor {
        Floor { z, height: 2.5 }
    }

    #[test]
    fn two_storeys_of_the_demo_building() {
        // Rooms at the ground floor within a few cm, the upper floor 3 m higher.
        let s = derive(&[f(-0.03), f(0.0), f(0.04), f(3.0), f(3.02)], &StoreyParams::default());
        assert_eq!(s.len(), 2);
        assert_eq!((s[0].name.as_str(), s[1].name.as_str()), ("0", "1"));
        assert_eq!((s[0].level, s[1].level), (0, 1));
        assert_eq!((s[0].n_spaces, s[1].n_spaces), (3, 2));
        assert_eq!(s[0].floor_z, -0.03);
        assert_eq!(s[0].ceiling_z, Some(2.5));
        // The band boundary lies gap/2 under the upper floor.
        assert!((s[0].z_max - 2.7).abs() < 1e-12 && s[1].z_min == s[0].z_max);
        assert_eq!(s[0].z_min, f64::NEG_INFINITY);
        assert_eq!(s[1].z_max, f64::INFINITY);
        // A stair node on the top step belongs upstairs, one halfway up downstairs.
        assert_eq!(storey_at(&s, 2.99), 1);
        assert_eq!(storey_at(&s, 1.5), 0);
        assert_eq!(storey_at(&s, -5.0), 0);
        assert_eq!(storey_at(&s, 40.0), 1);
    }

    #[test]
    fn half_levels_are_named_by_their_height_above_the_storey() {
        let s = derive(&[f(0.0), f(0.75), f(1.5), f(3.2)], &StoreyParams::default());
        let names: Vec<&str> = s.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, ["0", "half-level +0.75 m", "half-level +1.5 m", "1"]);
        assert_eq!(s.iter().map(|s| s.level).collect::<Vec<_>>(), [0, 0, 0, 1]);
        assert!(s[1].half_level && !s[3].half_level);
        // The second half-level is measured from the full storey, not from the first half-level.
        let s = derive(&[f(0.0), f(0.8), f(1.6), f(2.4)], &StoreyParams::default());
        assert_eq!(s[3].name, "1", "2.4 m above the ground floor is a storey");
    }

    #[test]
    fn chained_floors_form_one_level() {
        // Steps of 0.5 m chain (each within the 0.6 m gap) even though 0.0 and 1.0 are 1 m apart.
        assert_eq!(group_levels(&[0.0, 0.5, 1.0], 0.6), vec![0, 0, 0]);
        assert_eq!(group_levels(&[0.0, 0.5, 1.0], 0.4), vec![0, 1, 2]);
        assert_eq!(group_levels(&[], 0.6), Vec::<usize>::new());
        assert_eq!(group_levels(&[f64::NAN, 1.0], 0.6), vec![0, 0]);
    }

    #[test]
    fn floor_bands_hold_every_floor_of_their_level() {
        let floors: Vec<Floor> = [0.0, 0.1, 0.55, 0.7, 3.0, 3.3, 6.1].iter().map(|&z| f(z)).collect();
        let p = StoreyParams::default();
        let s = derive(&floors, &p);
        let lv = group_levels(&floors.iter().map(|f| f.z).collect::<Vec<_>>(), p.gap);
        for (fl, l) in floors.iter().zip(lv) {
            assert_eq!(storey_at(&s, fl.z), l, "floor at {}", fl.z);
        }
    }

    #[test]
    fn no_floors_is_one_storey_for_everything() {
        let s = derive(&[], &StoreyParams::default());
        assert_eq!(s.len(), 1);
        assert_eq!(storey_at(&s, 12.0), 0);
        assert_eq!(s[0].name, "0");
    }

    #[test]
    fn parameters_are_checked() {
        StoreyParams::default().validate().unwrap();
        let e = StoreyParams { gap: 0.0, ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.param, "storeys.gap");
        let e = StoreyParams { gap: 1.0, min_height: 0.5 }.validate().unwrap_err();
        assert_eq!(e.param, "storeys.min_height");
    }

    #[test]
    fn signed_heights_have_at_most_two_decimals() {
        assert_eq!(signed_metres(0.5), "+0.5");
        assert_eq!(signed_metres(0.754), "+0.75");
        assert_eq!(signed_metres(1.0), "+1");
    }
}
