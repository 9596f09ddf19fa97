//! The cells of the primal space: one per space (`navi:GeneralSpace` or
//! `navi:TransitionSpace`) and one per door (`navi:ConnectionSpace`, or
//! `navi:AnchorSpace` for an exterior door), the thick-wall model of thesis
//! §2.1 (Figure 2.2). Each gets its element, name, description, navi codes,
//! floor polygons (extruded by the height, §4.3.3) and accessibility
//! attributes; the cells are then cut into a partition
//! ([`crate::indoorgml::partition`]).

use crate::indoorgml::GmlError;
use crate::indoorgml::door_cell::{door_footprint, door_normal, door_reach_footprint};
use crate::indoorgml::error::unique_ids;
use crate::indoorgml::layers::CellRef;
use crate::indoorgml::options::{CellGeometry, GmlOptions};
use crate::indoorgml::partition::{Footprint, PartitionParams, partition};
use crate::indoorgml::solid::{Floor, simplify_polygon};
use crate::model::{Door, NavModel, Polygon2, Space, SpaceKind};

use super::access::{door_wheelchair, ends_span, gradient, space_wheelchair};
use super::check::{checked_polygon, finite, positive};

/// Cut order of a stair or slope cell: first among the spaces, since they
/// span storeys and the floors they pass through are cut back, not they
/// (see [`Footprint::rank`]).
const VERTICAL_RANK: u8 = 0;

/// Cut order of every other space cell: after the stairs and slopes.
const LEVEL_RANK: u8 = 1;

/// Rank of a door cell: doors are cut before every space whatever their
/// rank ([`partition`] orders them first), so it only fills the field.
const DOOR_RANK: u8 = 0;

/// Least opening area of a footprint that never falls back to a nominal
/// box: a space's (only door cells have one), and every footprint the
/// boundaries are traced on (no cut is made there).
pub(super) const NO_MIN_AREA: f64 = 0.0;

/// A cell ready to write.
pub(in crate::indoorgml) struct CellPlan {
    /// Which cell.
    pub(in crate::indoorgml) cell: CellRef,
    /// The navi element: `navi:GeneralSpace`, `navi:TransitionSpace`,
    /// `navi:ConnectionSpace` or `navi:AnchorSpace`.
    pub(in crate::indoorgml) element: &'static str,
    /// `gml:name`.
    pub(in crate::indoorgml) name: String,
    /// `gml:description`: the model's own fields.
    pub(in crate::indoorgml) description: String,
    /// navi class, function and usage codes.
    pub(in crate::indoorgml) codes: [&'static str; 3],
    /// Normalised floor polygons (empty: no geometry); after
    /// [`partition_cells`], the cell's share of the partition.
    pub(in crate::indoorgml) parts: Vec<Polygon2>,
    /// Doors: the nominal box (see [`crate::indoorgml::door_cell`]).
    nominal: Vec<Polygon2>,
    /// Doors: the least opening area kept.
    min_area: f64,
    /// Cut order of spaces ([`VERTICAL_RANK`]: stairs and slopes, see
    /// [`crate::indoorgml::partition`]).
    pub(super) rank: u8,
    /// The floor: level, or a ramp's slope.
    pub(in crate::indoorgml) floor: Floor,
    /// Lowest point of the floor (the partition compares z ranges).
    pub(in crate::indoorgml) z0: f64,
    /// The level ceiling.
    pub(in crate::indoorgml) z1: f64,
    /// `core:externalReference` attributes (name URI, value), see
    /// [`crate::indoorgml::ACCESS_SCHEME`].
    pub(in crate::indoorgml) attributes: Vec<(String, String)>,
}

/// navi element and class / function / usage codes of a space: by its kind,
/// and for a landing or vestibule (a room or hall of class
/// TransitionSpace) `landing` when no door leads to it, else `vestibule`.
fn space_codes(s: &Space, doors: &[Door]) -> (&'static str, [&'static str; 3]) {
    let element = match s.class() {
        "TransitionSpace" => "navi:TransitionSpace",
        _ => "navi:GeneralSpace",
    };
    let codes = match s.kind {
        _ if s.transit => {
            let has_door = doors.iter().any(|d| d.space_a == Some(s.id) || d.space_b == Some(s.id));
            [if has_door { "vestibule" } else { "landing" }, "vertical transition", "passage"]
        }
        SpaceKind::Room => ["room", "general", "unknown"],
        SpaceKind::Hall => ["hall", "general", "unknown"],
        SpaceKind::Corridor => ["corridor", "horizontal transition", "passage"],
        SpaceKind::Stair => ["stair", "vertical transition", "passage"],
        SpaceKind::Slope => ["slope", "vertical transition", "passage"],
    };
    (element, codes)
}

/// Codes of a door cell.
const DOOR_CODES: [&str; 3] = ["door", "connection", "passage"];

/// Codes of an exterior door's cell (an AnchorSpace: where the building is
/// entered).
const ANCHOR_CODES: [&str; 3] = ["entrance", "anchor", "passage"];

fn opt_num(v: Option<f64>) -> String {
    v.map_or_else(|| "unknown".to_string(), |v| v.to_string())
}

pub(in crate::indoorgml) fn opt_id(v: Option<i64>) -> String {
    v.map_or_else(|| "none".to_string(), |v| v.to_string())
}

fn num_text(v: f64) -> String {
    v.to_string()
}

/// Check every space and door and prepare its cell (before the partition).
pub(super) fn plan_cells(model: &NavModel, opts: &GmlOptions) -> Result<Vec<CellPlan>, GmlError> {
    let geometry = opts.cell_geometry != CellGeometry::None;
    let solid = opts.cell_geometry == CellGeometry::Solid;
    let tol = opts.min_vertex_distance_m;
    let mut cells = Vec::with_capacity(model.spaces.len() + model.doors.len());

    unique_ids("space", model.spaces.iter().map(|s| s.id))?;
    let mut spaces: Vec<&Space> = model.spaces.iter().collect();
    spaces.sort_by_key(|s| s.id);
    for s in spaces {
        finite("space", s.id, "floor_z", &[s.floor_z])?;
        finite("space", s.id, "height_m", &[s.height_m])?;
        let mut parts = Vec::new();
        if geometry {
            if solid && !s.polygons.is_empty() {
                positive("space", s.id, "height_m", s.height_m)?;
            }
            for (k, p) in s.polygons.iter().enumerate() {
                parts.extend(simplify_polygon(&checked_polygon(s.id, k, p)?, tol));
            }
        }
        let (element, codes) = space_codes(s, &model.doors);
        // a stair or slope cell reaches down to its lowest end node (its
        // floor_z is that of the walkable voxels it was grown from, which may
        // miss the lower flight)
        let vertical = matches!(s.kind, SpaceKind::Stair | SpaceKind::Slope);
        let z0 = if vertical {
            model
                .nodes
                .iter()
                .filter(|n| n.space_id == Some(s.id) && n.door_id.is_none() && n.pos[2].is_finite())
                .map(|n| n.pos[2])
                .fold(s.floor_z, f64::min)
        } else {
            s.floor_z
        };
        // a ramp's cell follows its slope: its floor is the plane through its
        // lowest and highest end, level across (if the ceiling clears it)
        let z1 = s.floor_z + s.height_m;
        let floor = match (s.kind, ends_span(model, s)) {
            (SpaceKind::Slope, Some((lo, hi))) => Some(Floor::ramp(lo, hi, tol))
                .filter(|f| f.highest(&parts).is_some_and(|h| h < z1 - tol))
                .unwrap_or(Floor::Level(z0)),
            _ => Floor::Level(z0),
        };
        let z0 = floor.lowest(&parts).unwrap_or(z0);
        let mut attributes = Vec::new();
        if let Some(g) = gradient(model, s) {
            attributes.push(("gradient".to_string(), num_text(g)));
        }
        if matches!(s.kind, SpaceKind::Stair) {
            attributes.push(("steps".to_string(), "true".to_string()));
        }
        if let Some(w) = space_wheelchair(model, s.id) {
            attributes.push(("wheelchair".to_string(), w.to_string()));
        }
        cells.push(CellPlan {
            cell: CellRef::Space(s.id),
            element,
            name: format!("{} {}", s.kind.as_str(), s.id),
            description: format!(
                "kind={} class={} floor_z={} height_m={} area_m2={}",
                s.kind.as_str(),
                s.class(),
                s.floor_z,
                s.height_m,
                s.area_m2
            ),
            codes,
            parts,
            nominal: Vec::new(),
            min_area: NO_MIN_AREA,
            rank: if vertical { VERTICAL_RANK } else { LEVEL_RANK },
            floor,
            z0,
            z1,
            attributes,
        });
    }

    unique_ids("door", model.doors.iter().map(|d| d.id))?;
    let mut doors: Vec<&Door> = model.doors.iter().collect();
    doors.sort_by_key(|d| d.id);
    for d in doors {
        finite("door", d.id, "center", &d.center)?;
        let width = d.width_m.unwrap_or(opts.door_width_m);
        let height = d.height_m.unwrap_or(opts.door_height_m);
        finite("door", d.id, "width_m", &[width])?;
        finite("door", d.id, "height_m", &[height])?;
        let (mut parts, mut nominal) = (Vec::new(), Vec::new());
        if geometry {
            positive("door", d.id, "width_m", width)?;
            if solid {
                positive("door", d.id, "height_m", height)?;
            }
            let n = door_normal(d, &model.spaces);
            nominal.push(door_footprint([d.center[0], d.center[1]], n, width, opts.door_depth_m));
            parts.push(door_reach_footprint(d, n, width, opts.door_depth_m, &model.spaces, opts.door_max_wall_m));
        }
        // an exterior door (one space) is where the building is entered
        let exterior = d.space_a.is_some() != d.space_b.is_some();
        let mut attributes = Vec::new();
        if let Some(w) = d.width_m {
            attributes.push(("clear_width_m".to_string(), num_text(w)));
        }
        if let Some(h) = d.height_m {
            attributes.push(("clear_height_m".to_string(), num_text(h)));
        }
        if let Some(w) = door_wheelchair(model, d.id) {
            attributes.push(("wheelchair".to_string(), w.to_string()));
        }
        cells.push(CellPlan {
            cell: CellRef::Door(d.id),
            element: if exterior { "navi:AnchorSpace" } else { "navi:ConnectionSpace" },
            name: format!("{} {}", if exterior { "entrance" } else { "door" }, d.id),
            description: format!(
                "kind=door width_m={} height_m={} method={} space_a={} space_b={}",
                opt_num(d.width_m),
                opt_num(d.height_m),
                d.method,
                opt_id(d.space_a),
                opt_id(d.space_b)
            ),
            codes: if exterior { ANCHOR_CODES } else { DOOR_CODES },
            parts,
            nominal,
            min_area: width * opts.min_door_depth_m,
            rank: DOOR_RANK,
            floor: Floor::Level(d.center[2]),
            z0: d.center[2],
            z1: d.center[2] + height,
            attributes,
        });
    }
    Ok(cells)
}

/// Cut the cells into a partition ([`crate::indoorgml::partition`]); no-op without
/// geometry.
pub(super) fn partition_cells(cells: &mut [CellPlan], opts: &GmlOptions) -> Vec<(CellRef, CellRef, f64)> {
    if opts.cell_geometry == CellGeometry::None {
        return Vec::new();
    }
    let mut fps: Vec<Footprint> = cells
        .iter()
        .map(|c| Footprint {
            cell: c.cell,
            parts: c.parts.clone(),
            z0: c.z0,
            z1: c.z1,
            nominal: c.nominal.clone(),
            min_area: c.min_area,
            rank: c.rank,
        })
        .collect();
    let cuts = partition(&mut fps, &partition_params(opts));
    for (c, f) in cells.iter_mut().zip(fps) {
        c.parts = f.parts;
    }
    cuts
}

pub(super) fn partition_params(opts: &GmlOptions) -> PartitionParams {
    PartitionParams {
        tol: opts.min_vertex_distance_m,
        min_overlap_m2: opts.min_overlap_m2,
        max_angle_rad: opts.boundary_max_angle_rad,
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::indoorgml::writer::{CODESPACE_CLASS, CODESPACE_FUNCTION, CODESPACE_USAGE};

    /// Every navi class / function / usage code the writer uses is defined in
    /// its published code list (`docs/codelists/*.xml`, GML dictionaries).
    #[test]
    fn every_code_is_in_the_published_code_lists() {
        let lists = [
            (CODESPACE_CLASS, include_str!("../../../docs/codelists/class.xml")),
            (CODESPACE_FUNCTION, include_str!("../../../docs/codelists/function.xml")),
            (CODESPACE_USAGE, include_str!("../../../docs/codelists/usage.xml")),
        ];
        let space = |kind, transit| Space { id: 1, kind, floor_z: 0.0, height_m: 3.0, area_m2: 4.0, polygons: vec![], transit };
        let door = Door {
            id: 1,
            center: [0.0; 3],
            width_m: None,
            height_m: None,
            method: "above".into(),
            space_a: Some(1),
            space_b: None,
            normal: None,
        };
        let kinds = [SpaceKind::Room, SpaceKind::Hall, SpaceKind::Corridor, SpaceKind::Stair, SpaceKind::Slope];
        let mut used: Vec<[&str; 3]> = kinds.iter().map(|&k| space_codes(&space(k, false), &[]).1).collect();
        used.push(space_codes(&space(SpaceKind::Room, true), &[]).1);
        used.push(space_codes(&space(SpaceKind::Room, true), std::slice::from_ref(&door)).1);
        used.extend([DOOR_CODES, ANCHOR_CODES]);
        assert!(used.iter().any(|c| c[0] == "landing") && used.iter().any(|c| c[0] == "vestibule"));
        for codes in &used {
            for (k, (space, list)) in lists.iter().enumerate() {
                let entry = format!("<gml:identifier codeSpace=\"{space}\">{}</gml:identifier>", codes[k]);
                assert!(list.contains(&entry), "{} is not in docs/codelists ({space})", codes[k]);
            }
        }
    }
}
