//! Export options of the IndoorGML writer, with their defaults.

use serde::{Deserialize, Serialize};

use crate::params::{ParamError, check_range};

/// Which geometry each cell (`core:CellSpace`) carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CellGeometry {
    /// `core:Geometry3D` / `gml:Solid`: the floor polygon extruded by the
    /// space height (thesis §4.3.3: "the 2D model can be extruded to a 3D model").
    Solid,
    /// `core:Geometry2D` / `gml:Polygon`: the floor polygon at floor level.
    Surface,
    /// No cell geometry: a logical NRG with located States (thesis §2.1:
    /// geometry is not compulsory in IndoorGML).
    None,
}

/// Options of [`crate::indoorgml::write_indoorgml`].
///
/// In a `params.toml`-style file every key is optional; unknown keys are
/// rejected.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GmlOptions {
    /// Cell geometry: solids (default), floor surfaces, or none.
    pub cell_geometry: CellGeometry,
    /// `srsName` written on every geometry. `None` derives it from the
    /// model's SRID: `EPSG:N` for an EPSG code, else
    /// `local_srs_prefix` followed by the SRID.
    pub srs_name: Option<String>,
    /// Largest SRID read as an EPSG code. 32767: the EPSG dataset reserves
    /// codes 1–32767 for its own definitions; PostGIS users register custom
    /// (e.g. `LOCAL_CS`) systems above that, and SRID 0 is "unknown".
    pub max_epsg_srid: i32,
    /// Prefix of the `srsName` of a local engineering CRS (SRID 0 or above
    /// `max_epsg_srid`); the SRID is appended. The CRS it names is the
    /// scanner's: right-handed Cartesian, metres, z up (docs/indoorgml.md, "CRS").
    pub local_srs_prefix: String,
    /// Depth (across the wall) of a door's ConnectionSpace box, in metres:
    /// the model does not store wall thickness. 0.3 m: the thesis's example
    /// wall thickness (§4.1, "the thickness of a wall is around 0.3 m").
    pub door_depth_m: f64,
    /// Width of a door cell whose width was not measured (m). 0.9 m: the
    /// smallest measured door width in the thesis test data (§6.3.3, widths
    /// "between 0.9 and 1.2 m").
    pub door_width_m: f64,
    /// Height of a door cell whose height was not measured (m). 2.0 m: the
    /// height measured for 13 of 16 doors in the thesis test data (§6.3.3).
    pub door_height_m: f64,
    /// Round written coordinates to this many decimals; `None` writes the
    /// shortest text that reads back as the exact same `f64`.
    pub coord_decimals: Option<u32>,
    /// Corners of a ring closer than this are merged, and corners within it
    /// of the line through their neighbours dropped (m); boundaries and
    /// Transitions shorter than this are degenerate. 0.001 m: the snapping
    /// tolerance validators of GML solids apply (val3dity's default
    /// `snap_tol`), below which an edge is a repeated point.
    pub min_vertex_distance_m: f64,
    /// Two cell footprints overlapping by more than this are cut apart (m²):
    /// the overlap the partition check of issue 14 tolerates (1e-6 m², a
    /// 1 mm × 1 mm square).
    pub min_overlap_m2: f64,
    /// Two footprint edges at most this angle apart can share a boundary
    /// (rad). 0.01 rad: 1 mm (the vertex tolerance) of drift over a 10 cm
    /// edge.
    pub boundary_max_angle_rad: f64,
    /// Thickest wall a door cell spans (m): the door's reach box reaches at
    /// most this far from its centre to the rooms. 0.8 m: wall sheets have a
    /// median medial radius below 0.4 m (thesis §5.1, Figure 5.5), i.e.
    /// walls up to 0.8 m thick.
    pub door_max_wall_m: f64,
    /// Thinnest opening kept as a door cell cut out of the wall gap (m);
    /// below it (the rooms touch at the door) the door keeps its nominal
    /// `door_depth_m` box and the rooms are cut back instead. 0.05 m: the
    /// thinnest common partition wall (a 50 mm stud or glass partition).
    pub min_door_depth_m: f64,
    /// A Transition line may run outside the cells it joins for at most
    /// this length (m) before the exporter reroutes it (see
    /// [`crate::indoorgml::transition_lines`]). 0.07 m: one voxel (thesis
    /// §5.2.1), the resolution the walkable space is known at.
    pub max_outside_m: f64,
    /// Steepest ramp a wheelchair may use (rise over run): an edge on a
    /// slope whose own gradient exceeds it is closed to wheelchairs in the
    /// export (its `wheelchair` flag and the wheelchair layer). 1/12
    /// (8.33 %): the maximum running slope of a ramp in ISO 21542:2021
    /// §9.4 and the 2010 ADA Standards §405.2.
    pub max_ramp_gradient: f64,
    /// EPSG code of the vertical CRS of the heights when the horizontal CRS
    /// is 2D (e.g. 5709, NAP height, with 28992 RD New). With it, srsName is
    /// the OGC compound URN `urn:ogc:def:crs,crs:EPSG::H,crs:EPSG::V`
    /// (OGC 07-092r3 §7.5.4); without it the horizontal CRS alone is named.
    pub vertical_srid: Option<i32>,
    /// How coordinates are written: `poslist` (one `gml:posList` per ring or
    /// line, default) or `pos` (one `gml:pos` per vertex, for viewers that
    /// read only `gml:pos`).
    pub coordinates: CoordEncoding,
}

/// How vertex coordinates are written in rings and lines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CoordEncoding {
    /// One `gml:posList` per ring or line.
    Poslist,
    /// One `gml:pos` per vertex.
    Pos,
}

impl Default for GmlOptions {
    fn default() -> Self {
        Self {
            cell_geometry: CellGeometry::Solid,
            srs_name: None,
            max_epsg_srid: 32767,
            local_srs_prefix: "urn:x-indoorload:crs:engineering:local:".to_string(),
            door_depth_m: 0.3,
            door_width_m: 0.9,
            door_height_m: 2.0,
            coord_decimals: None,
            min_vertex_distance_m: 0.001,
            min_overlap_m2: 1e-6,
            boundary_max_angle_rad: 0.01,
            door_max_wall_m: 0.8,
            min_door_depth_m: 0.05,
            max_outside_m: 0.07,
            max_ramp_gradient: 1.0 / 12.0,
            vertical_srid: None,
            coordinates: CoordEncoding::Poslist,
        }
    }
}

/// Most decimals [`GmlOptions::coord_decimals`] accepts (beyond 15 an `f64`
/// carries no more information).
pub const MAX_COORD_DECIMALS: u32 = 15;

impl GmlOptions {
    /// Reject sizes that cannot make a cell and names that cannot be a URI.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("indoorgml.door_depth_m", self.door_depth_m, 0.0, 10.0)?;
        check_range("indoorgml.door_width_m", self.door_width_m, 0.0, 50.0)?;
        check_range("indoorgml.door_height_m", self.door_height_m, 0.0, 50.0)?;
        check_range("indoorgml.min_vertex_distance_m", self.min_vertex_distance_m, 0.0, 0.1)?;
        check_range("indoorgml.min_overlap_m2", self.min_overlap_m2, 0.0, 1.0)?;
        check_range("indoorgml.boundary_max_angle_rad", self.boundary_max_angle_rad, 0.0, 0.5)?;
        check_range("indoorgml.door_max_wall_m", self.door_max_wall_m, 0.0, 5.0)?;
        check_range("indoorgml.min_door_depth_m", self.min_door_depth_m, 0.0, 1.0)?;
        check_range("indoorgml.max_outside_m", self.max_outside_m, 0.0, 10.0)?;
        check_range("indoorgml.max_ramp_gradient", self.max_ramp_gradient, 0.0, 10.0)?;
        if let Some(v) = self.vertical_srid
            && !(1..=self.max_epsg_srid.max(1)).contains(&v)
        {
            return Err(ParamError::new("indoorgml.vertical_srid", v, "must be an EPSG code of a vertical CRS (e.g. 5709)"));
        }
        if self.max_epsg_srid < 0 {
            return Err(ParamError::new(
                "indoorgml.max_epsg_srid",
                self.max_epsg_srid,
                "must be >= 0 (0 treats every SRID as local)",
            ));
        }
        if let Some(d) = self.coord_decimals
            && d > MAX_COORD_DECIMALS
        {
            return Err(ParamError::new(
                "indoorgml.coord_decimals",
                d,
                &format!("must be at most {MAX_COORD_DECIMALS}"),
            ));
        }
        if let Some(name) = &self.srs_name
            && (name.is_empty() || name.chars().any(char::is_whitespace))
        {
            return Err(ParamError::new(
                "indoorgml.srs_name",
                name,
                "must be a non-empty URI without spaces, e.g. EPSG:28992",
            ));
        }
        if self.local_srs_prefix.chars().any(char::is_whitespace) {
            return Err(ParamError::new(
                "indoorgml.local_srs_prefix",
                &self.local_srs_prefix,
                "must not contain spaces (it starts a URI)",
            ));
        }
        Ok(())
    }

    /// The `srsName` for a model with this SRID: the given `srs_name`; for
    /// an EPSG code the OGC URN `urn:ogc:def:crs:EPSG::N` (OGC 07-092r3,
    /// what GDAL and QGIS resolve), or the compound
    /// `urn:ogc:def:crs,crs:EPSG::N,crs:EPSG::V` with a `vertical_srid`;
    /// else the local engineering CRS `local_srs_prefix` + SRID (see
    /// docs/indoorgml.md: a right-handed Cartesian CRS in metres, z up, origin the
    /// scan's).
    pub fn srs_name_for(&self, srid: i32) -> String {
        match (&self.srs_name, self.vertical_srid) {
            (Some(name), _) => name.clone(),
            (None, Some(v)) if srid > 0 && srid <= self.max_epsg_srid => {
                format!("urn:ogc:def:crs,crs:EPSG::{srid},crs:EPSG::{v}")
            }
            (None, None) if srid > 0 && srid <= self.max_epsg_srid => format!("urn:ogc:def:crs:EPSG::{srid}"),
            _ => format!("{}{srid}", self.local_srs_prefix),
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn defaults_validate_and_name_epsg_and_local_crs() {
        let o = GmlOptions::default();
        o.validate().unwrap();
        assert_eq!(o.srs_name_for(28992), "urn:ogc:def:crs:EPSG::28992");
        assert_eq!(o.srs_name_for(0), "urn:x-indoorload:crs:engineering:local:0");
        assert_eq!(o.srs_name_for(910001), "urn:x-indoorload:crs:engineering:local:910001");
        let v = GmlOptions { vertical_srid: Some(5709), ..o.clone() };
        v.validate().unwrap();
        assert_eq!(v.srs_name_for(28992), "urn:ogc:def:crs,crs:EPSG::28992,crs:EPSG::5709");
        assert_eq!(v.srs_name_for(0), "urn:x-indoorload:crs:engineering:local:0", "no compound for a local CRS");
        let o = GmlOptions { srs_name: Some("urn:ogc:def:crs:EPSG::25832".into()), ..o };
        assert_eq!(o.srs_name_for(0), "urn:ogc:def:crs:EPSG::25832");
    }

    #[test]
    fn bad_values_are_named() {
        let o = GmlOptions { door_depth_m: 0.0, ..Default::default() };
        assert_eq!(o.validate().unwrap_err().param, "indoorgml.door_depth_m");
        let o = GmlOptions { srs_name: Some("EPSG 28992".into()), ..Default::default() };
        assert_eq!(o.validate().unwrap_err().param, "indoorgml.srs_name");
        let o = GmlOptions { coord_decimals: Some(40), ..Default::default() };
        assert_eq!(o.validate().unwrap_err().param, "indoorgml.coord_decimals");
        let o = GmlOptions { vertical_srid: Some(0), ..Default::default() };
        assert_eq!(o.validate().unwrap_err().param, "indoorgml.vertical_srid");
        let o = GmlOptions { min_vertex_distance_m: -1.0, ..Default::default() };
        assert_eq!(o.validate().unwrap_err().param, "indoorgml.min_vertex_distance_m");
    }

    #[test]
    fn toml_keys_are_checked() {
        let o: GmlOptions = toml::from_str("cell_geometry = \"surface\"\ndoor_depth_m = 0.2").unwrap();
        assert_eq!(o.cell_geometry, CellGeometry::Surface);
        assert_eq!(o.door_depth_m, 0.2);
        assert_eq!(o.door_width_m, GmlOptions::default().door_width_m);
        assert!(toml::from_str::<GmlOptions>("door_dept_m = 0.2").is_err());
    }
}
