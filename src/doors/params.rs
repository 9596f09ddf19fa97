//! Parameters of door detection: one field per threshold of the method's
//! steps (thesis §4.2.2, §4.3.2, Table 5.2), with the default and its reason.

use serde::{Deserialize, Serialize};

use crate::params::{LegacyKeys, ParamError, check_range};

/// Parameters of door detection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DoorParams {
    /// The *above* test's height band over the scanner (`[doors.above]`).
    pub above: AboveParams,
    /// Radius around the scanner searched for door jambs, m.
    /// Default 0.7 (§4.2.2's *around* test; half the widest single door plus the jamb).
    pub around_radius: f64,
    /// Azimuth sectors of the opposite-sides test.
    /// Default 16 (§4.2.2: opposite sectors half a turn apart).
    pub sectors: i32,
    /// Longest run of *around* candidates that is still a door frame, m of walk.
    /// Default 0.9 (§4.2.2: a longer run between sheets on both sides is a narrow corridor).
    pub max_around_run: f64,
    /// Longest run of any candidates, m of walk.
    /// Default 2.0 (a door frame is walked through in well under 2 m of walk).
    pub max_run: f64,
    /// Time gap that splits runs, s.
    /// Default 0.3 (a few trajectory samples missing inside one passage).
    pub run_gap: f64,
    /// The fallback test (no wall sheet needed), `[doors.fallback]`.
    pub fallback: FallbackParams,
    /// Widest opening called a door, m: a double door of two 1.0 m leaves
    /// (2.0 m clear) and the measuring's few centimetres. Default 2.1.
    pub max_width: f64,
    /// Narrowest opening called a door, m.
    /// Default 0.5 (narrower is not walkable with a scanner).
    pub min_width: f64,
    /// The height band the widths are measured in (`[doors.measure]`).
    pub measure: MeasureParams,
    /// A fallback door open to the ceiling with found doors this close in
    /// front of it and behind it is dropped, m: it is the corridor between
    /// two facing doors, at most half the widest corridor (2.8 m) from each.
    /// Default 1.5 (see above).
    pub facing_reach: f64,
    /// Doors closer than this are one door crossed again, m.
    /// Default 0.6 (§4.3.2: one door crossed again; set by hand).
    pub merge_distance: f64,
    /// The door frame marked as barrier (`[doors.frame]`).
    pub frame: FrameParams,
}

impl Default for DoorParams {
    fn default() -> Self {
        Self {
            above: AboveParams::default(),
            around_radius: 0.7,
            sectors: 16,
            max_around_run: 0.9,
            max_run: 2.0,
            run_gap: 0.3,
            fallback: FallbackParams::default(),
            max_width: 2.1,
            min_width: 0.5,
            measure: MeasureParams::default(),
            facing_reach: 1.5,
            merge_distance: 0.6,
            frame: FrameParams::default(),
        }
    }
}

impl DoorParams {
    /// Check ranges.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("doors.above.min", self.above.min, 0.0, 5.0)?;
        check_range("doors.above.max", self.above.max, self.above.min, 10.0)?;
        check_range("doors.around_radius", self.around_radius, 0.1, 3.0)?;
        if !(4..=64).contains(&self.sectors) || self.sectors % 2 != 0 {
            return Err(ParamError::new("doors.sectors", self.sectors, "must be an even number in 4..64"));
        }
        check_range("doors.max_around_run", self.max_around_run, 0.0, 10.0)?;
        check_range("doors.max_run", self.max_run, 0.0, 20.0)?;
        check_range("doors.run_gap", self.run_gap, 0.0, 60.0)?;
        check_range("doors.fallback.max_run", self.fallback.max_run, 0.0, 10.0)?;
        check_range("doors.fallback.widening", self.fallback.widening, 0.0, 5.0)?;
        check_range("doors.fallback.side_widening", self.fallback.side_widening, 0.0, 5.0)?;
        check_range("doors.measure.low", self.measure.low, 0.0, 5.0)?;
        check_range("doors.min_width", self.min_width, 0.1, 5.0)?;
        check_range("doors.max_width", self.max_width, self.min_width, 10.0)?;
        check_range("doors.fallback.lintel_widening", self.fallback.lintel_widening, 0.0, self.fallback.widening)?;
        check_range("doors.fallback.max_width", self.fallback.max_width, self.min_width, self.max_width)?;
        check_range("doors.measure.high", self.measure.high, self.measure.low, 5.0)?;
        check_range("doors.merge_distance", self.merge_distance, 0.0, 5.0)?;
        check_range("doors.facing_reach", self.facing_reach, 0.0, 10.0)?;
        check_range("doors.fallback.lintel", self.fallback.lintel, 0.0, 2.0)?;
        check_range("doors.fallback.lintel_probe", self.fallback.lintel_probe, 0.1, 5.0)?;
        check_range("doors.fallback.max_turn_deg", self.fallback.max_turn_deg, 0.0, 180.0)?;
        check_range("doors.fallback.turn_reach", self.fallback.turn_reach, 0.05, 5.0)?;
        check_range("doors.fallback.wall_probe", self.fallback.wall_probe, 0.15, 5.0)?;
        check_range("doors.fallback.wall_share", self.fallback.wall_share, 0.0, 1.0)?;
        check_range("doors.fallback.plane_band", self.fallback.plane_band, 0.0, 2.0)?;
        check_range("doors.fallback.step_rise", self.fallback.step_rise, 0.05, 3.0)?;
        check_range("doors.frame.depth", self.frame.depth, 0.0, 2.0)?;
        check_range("doors.frame.margin", self.frame.margin, 0.0, 2.0)?;
        Ok(())
    }
}

/// The fallback test of door detection (`[doors.fallback]`): a door
/// found from the walls on both sides of the walk, with no wall sheet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FallbackParams {
    /// Use the fallback test (no wall sheet needed; both sides must be walls up to 2.2 m).
    /// Default true (the thesis lost 7 of 23 doors without it, §6.1–6.2).
    pub enabled: bool,
    /// Widest passage the fallback calls narrow, m: below `doors.max_width`. A
    /// corridor narrower than this is a long narrow stretch; a door in it is
    /// told by being `lintel_widening` narrower than the corridor on both
    /// sides within 1 m of walk.
    /// Default 1.65 (set by hand, under `doors.max_width`).
    pub max_width: f64,
    /// Longest narrow stretch the fallback accepts, m of walk.
    /// Default 0.9 (the deepest door frame and the walk's noise).
    pub max_run: f64,
    /// How much wider the passage must be before and after the fallback's
    /// narrow stretch, m, for a door open up to the ceiling.
    /// Default 0.5 (on simscan seed 2, 0.3 for every stretch made the corridor between two offset doors a door).
    pub widening: f64,
    /// The same for a door with a lintel, m. 0.3: a door in a partition
    /// across a corridor leaves jambs of at least 0.15 m each side in the
    /// narrowest corridors seen (free width ≥ door width + 0.3 m), which
    /// `widening` missed; open to the ceiling, such a stretch is as
    /// often the corridor between two openings in its side walls.
    /// Default 0.3 (simscan's corridors: see above).
    pub lintel_widening: f64,
    /// Largest turn of the walk through a fallback passage, degrees (between
    /// its direction over `turn_reach` before and after).
    /// Default 45 (set by hand: a turn into a side door is 90°).
    pub max_turn_deg: f64,
    /// Walk over which the turn is measured on each side, m.
    /// Default 0.4 (set by hand: a stride).
    pub turn_reach: f64,
    /// How much wider on each side of the walk at once the passage must be,
    /// before or after the fallback's narrow stretch, m.
    /// Default 0.15 (two voxels of 7 cm).
    pub side_widening: f64,
    /// A fallback door's lintel must be at least this far below the ceiling
    /// beside the door, m: without a wall sheet, a narrow stretch of corridor
    /// (a leaf open into it, two doors facing each other) would otherwise
    /// pass, and it is open up to the ceiling (measured on simscan seeds:
    /// every false fallback door had the ceiling as its "lintel").
    /// Default 0.1 (over a voxel of 7 cm).
    pub lintel: f64,
    /// How far on either side of a fallback door the ceiling is probed, m.
    /// Default 0.8 (beyond the door frame, `doors.frame.depth` + a voxel, on both sides).
    pub lintel_probe: f64,
    /// A fallback door open to the ceiling must lie in a wall: along the door
    /// line beyond each jamb, up to this far, the wall is seen, m.
    /// Default 0.8: at `wall_share` the wall must run on for about
    /// half a metre beyond the jamb, farther than a side wall is thick
    /// (interior walls 0.1–0.3 m). A stretch of corridor between a door and
    /// a glass pane facing it has, beyond its "jambs", only the ends of its
    /// side walls at the openings (measured on simscan R 1–40: such false
    /// doors filled 0.67 of a 0.5 m probe, every real door ≥ 0.83).
    pub wall_probe: f64,
    /// Share of the positions beyond each jamb where the wall is seen.
    /// Default 0.6 (set by hand).
    pub wall_share: f64,
    /// Half the thickest wall, m: the wall beyond a fallback door's jamb lies
    /// within this far of the door line, and the floor is free this far plus
    /// 0.2 m on at least one side of it (a wall *in* the door line, not a
    /// corridor's side wall running across it).
    /// Default 0.2 (half of a 40 cm wall).
    pub plane_band: f64,
    /// Least rise of the ceiling over the walk at a doorway whose head is
    /// the edge of a lower ceiling, m: much more than a lintel's
    /// `lintel` below the ceiling, so a ceiling's unevenness, a lamp or a
    /// sparse patch of it are not steps.
    /// Default 0.3 (set by hand: over four voxels of 7 cm).
    pub step_rise: f64,
}

impl Default for FallbackParams {
    fn default() -> Self {
        Self {
            enabled: true,
            max_width: 1.65,
            max_run: 0.9,
            widening: 0.5,
            lintel_widening: 0.3,
            side_widening: 0.15,
            max_turn_deg: 45.0,
            turn_reach: 0.4,
            lintel: 0.1,
            lintel_probe: 0.8,
            wall_probe: 0.8,
            wall_share: 0.6,
            plane_band: 0.2,
            step_rise: 0.3,
        }
    }
}

impl LegacyKeys for DoorParams {
    const MOVED: &'static [(&'static str, &'static str)] = &[
        ("above_min", "above.min"),
        ("above_max", "above.max"),
        ("measure_low", "measure.low"),
        ("measure_high", "measure.high"),
        ("frame_depth", "frame.depth"),
        ("frame_margin", "frame.margin"),
        ("fallback", "fallback.enabled"),
        ("fallback_max_width", "fallback.max_width"),
        ("max_fallback_run", "fallback.max_run"),
        ("fallback_widening", "fallback.widening"),
        ("fallback_lintel_widening", "fallback.lintel_widening"),
        ("fallback_max_turn_deg", "fallback.max_turn_deg"),
        ("fallback_turn_reach", "fallback.turn_reach"),
        ("fallback_side_widening", "fallback.side_widening"),
        ("fallback_lintel", "fallback.lintel"),
        ("fallback_lintel_probe", "fallback.lintel_probe"),
        ("fallback_wall_probe", "fallback.wall_probe"),
        ("fallback_wall_share", "fallback.wall_share"),
        ("fallback_plane_band", "fallback.plane_band"),
    ];
}

/// The *above* test's height band over the scanner (`[doors.above]`, thesis §4.2.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AboveParams {
    /// Lowest a lintel may start above the scanner, m.
    /// Default 0.3 (§4.2.2's *above* test: a lintel is over the scanner's head, which is carried about 1.3–1.6 m up; a wall sheet nearer the scanner is a wall beside it).
    pub min: f64,
    /// Highest the lintel search goes above the scanner, m.
    /// Default 1.6 (the highest lintel of a 3 m storey over a scanner at 1.4 m).
    pub max: f64,
}

impl Default for AboveParams {
    fn default() -> Self {
        Self {
            min: 0.3,
            max: 1.6,
        }
    }
}

/// The height band above the floor where a doorway's widths are measured (`[doors.measure]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MeasureParams {
    /// Height above the floor where widths are measured, m (low: under door handles, over skirting).
    /// Default 0.4 (over skirting boards, under door handles at about 1 m).
    pub low: f64,
    /// Upper end of the width measurement band, m.
    /// Default 1.8 (under a 2.0 m lintel).
    pub high: f64,
}

impl Default for MeasureParams {
    fn default() -> Self {
        Self {
            low: 0.4,
            high: 1.8,
        }
    }
}

/// The door frame marked as barrier (`[doors.frame]`, SQL `indoor.mark_door_voxels`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FrameParams {
    /// Half depth of the door frame marked as barrier, m (SQL `mark_door_voxels`).
    /// Default 0.25 (half the thickest wall plus a voxel).
    pub depth: f64,
    /// Extra length at each end of the marked frame, m.
    /// Default 0.15 (two voxels).
    pub margin: f64,
}

impl Default for FrameParams {
    fn default() -> Self {
        Self {
            depth: 0.25,
            margin: 0.15,
        }
    }
}
