//! IndoorGML 1.0 and GeoJSON export of a [`crate::model::NavModel`].
//!
//! IndoorGML (OGC 14-005r5, schemas 1.0.3) is the target format of the
//! thesis (Flikweert 2019, §1.3, §2.1): primal space as cells, dual space as
//! Node-Relation Graphs of States and Transitions. The export writes
//!
//! * every space as a `navi:GeneralSpace` (room, hall) or
//!   `navi:TransitionSpace` (corridor, stair, slope) and every door as a
//!   `navi:ConnectionSpace` (the thick-wall model, §2.1 Figure 2.2), each
//!   with a solid (floor polygon extruded by the height, §4.3.3) or a floor
//!   surface, and a `core:duality` to its connectivity State;
//! * three SpaceLayers: the connectivity NRG (§4.3.2), the subspaced
//!   navigation graph (§4.4) and the wheelchair accessibility NRG (§4.3.4),
//!   joined by InterLayerConnections.
//!
//! The documents validate against the offline schemas in `shared/schemas`
//! (`indoorgmlnavi.xsd`), including the strict pre-2016 GML 3.2.1 rule that
//! every GML object carries a gml:id; ids are stable (see [`ids`]).
//!
//! The GeoJSON export ([`write_geojson`]) is one FeatureCollection of the four
//! contract tables for GIS tools.
//!
//! # Examples
//! ```
//! use indoorload::indoorgml::{write_geojson, write_indoorgml, GmlOptions};
//! let model = indoorload::model::NavModel::default();
//! let mut gml = Vec::new();
//! write_indoorgml(&model, &GmlOptions::default(), &mut gml).unwrap();
//! let mut json = Vec::new();
//! write_geojson(&model, &mut json).unwrap();
//! ```

pub mod door_cell;
mod error;
pub mod geojson;
pub mod ids;
pub mod layers;
mod options;
pub mod partition;
mod plan;
pub mod solid;
pub mod transition_lines;
mod writer;
mod xml;

pub use error::GmlError;
pub use geojson::write_geojson;
pub use options::{CellGeometry, CoordEncoding, GmlOptions, MAX_COORD_DECIMALS};
pub use plan::GmlReport;
pub use writer::{ACCESS_SCHEME, write_indoorgml};
