//! Export options of the IndoorGML writer, with their defaults.

use serde::{Deserialize, Serialize};

use crate::config::{ParamError, check_range};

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
    /// `max_epsg_srid`); the SRID is appended.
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
}

impl Default for GmlOptions {
    fn default() -> Self {
        Self {
            cell_geometry: CellGeometry::Solid,
            srs_name: None,
            max_epsg_srid: 32767,
            local_srs_prefix: "urn:x-indoorload:crs:local:".to_string(),
            door_depth_m: 0.3,
            door_width_m: 0.9,
            door_height_m: 2.0,
            coord_decimals: None,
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

    /// The `srsName` for a model with this SRID.
    pub fn srs_name_for(&self, srid: i32) -> String {
        match &self.srs_name {
            Some(name) => name.clone(),
            None if srid > 0 && srid <= self.max_epsg_srid => format!("EPSG:{srid}"),
            None => format!("{}{srid}", self.local_srs_prefix),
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
        assert_eq!(o.srs_name_for(28992), "EPSG:28992");
        assert_eq!(o.srs_name_for(0), "urn:x-indoorload:crs:local:0");
        assert_eq!(o.srs_name_for(910001), "urn:x-indoorload:crs:local:910001");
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
