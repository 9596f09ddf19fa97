//! The gml:id scheme. Every id is derived from the object's kind and its
//! database id only, so ids are stable across runs and exports, unique in a
//! document, and valid `xs:ID`s (they start with a letter).
//!
//! | object | gml:id |
//! |---|---|
//! | IndoorFeatures, PrimalSpaceFeatures, MultiLayeredGraph, spaceLayers, interEdges | `IF`, `PSF`, `MLG`, `SLS`, `IE` |
//! | cell of space 12 / door 3 | `CS_12` / `CD_3` |
//! | its geometry (Solid, Polygon, CompositeSolid, CompositeSurface) | `CS_12_G` |
//! | part *p* of a multi-polygon cell | `CS_12_G_P0`, … |
//! | shell, face *f*, ring *r* (0 = exterior) of a solid | `…_SH`, `…_F3`, `…_F3_R0` |
//! | ring *r* of a surface | `CS_12_G_R0` |
//! | SpaceLayer, its nodes, its edges (`con`, `nav`, `wch`) | `SL_nav`, `SL_nav_N`, `SL_nav_E` |
//! | State of node 40 in a layer, its Point | `ST_nav_40`, `ST_nav_40_G` |
//! | Transition of edge 7 in a layer, its LineString | `TR_wch_7`, `TR_wch_7_G` |
//! | InterLayerConnection from node 40 of `nav` to `con` | `IL_nav_40_con` |

use super::layers::{CellRef, LayerKind};

/// Id of a cell.
pub fn cell(c: CellRef) -> String {
    match c {
        CellRef::Space(id) => format!("CS_{id}"),
        CellRef::Door(id) => format!("CD_{id}"),
    }
}

/// Id of a cell's geometry.
pub fn cell_geometry(c: CellRef) -> String {
    format!("{}_G", cell(c))
}

/// Id of a SpaceLayer.
pub fn layer(l: LayerKind) -> String {
    format!("SL_{}", l.tag())
}

/// Id of a State.
pub fn state(l: LayerKind, node_id: i64) -> String {
    format!("ST_{}_{node_id}", l.tag())
}

/// Id of a Transition.
pub fn transition(l: LayerKind, edge_id: i64) -> String {
    format!("TR_{}_{edge_id}", l.tag())
}

/// Id of an InterLayerConnection.
pub fn inter_link(from: LayerKind, node_id: i64, to: LayerKind) -> String {
    format!("IL_{}_{node_id}_{}", from.tag(), to.tag())
}

/// `#id`, an xlink:href to `id`.
pub fn href(id: &str) -> String {
    format!("#{id}")
}
