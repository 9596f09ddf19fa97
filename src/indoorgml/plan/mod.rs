//! The plan of an IndoorGML document: every cell, boundary, State,
//! Transition and layer to write, with its ids, names, codes and
//! attributes, checked before the first byte is written. Pure data, no XML:
//! the writer serialises it.
//!
//! * `cells`: one cell per space and per door (the thick-wall model, thesis
//!   §2.1 Figure 2.2; floor polygons for extrusion, §4.3.3), cut into a
//!   partition;
//! * `boundaries`: the boundaries between the partitioned cells, classified,
//!   with their dual connectivity Transitions;
//! * `access`: the accessibility attributes and the ramps too steep for a
//!   wheelchair (§4.3.4);
//! * `check`: the finite / positive / ring checks, shared with the GeoJSON
//!   writer.
//!
//! The States, Transitions and layers are those of [`DualSpace`] (§4.3.2,
//! §4.4).

mod access;
mod boundaries;
mod cells;
mod check;

use std::collections::{BTreeMap, HashSet};

use super::GmlError;
use super::layers::{CellRef, DualSpace};
use super::options::{CellGeometry, GmlOptions};
use super::transition_lines::{CellExtent, LineParams, LineReport, check_transitions};
use crate::model::{GraphKind, NavModel};

use access::steep_ramp_edges;
use boundaries::plan_boundaries;
use cells::{partition_cells, plan_cells};

pub(in crate::indoorgml) use boundaries::{BoundaryKind, BoundaryPlan};
pub(in crate::indoorgml) use cells::{CellPlan, opt_id};
pub(in crate::indoorgml) use check::{checked_polygon, finite};

/// Number of coordinates of a point: x, y and z.
const AXES: usize = 3;

/// The model checked and repaired for the export, with its cells cut into
/// a partition: everything [`Plan::new`] needs.
pub(in crate::indoorgml) struct Prepared {
    /// The model with the edges of over-steep ramps closed to wheelchairs
    /// and the Transition lines checked ([`check_transitions`]).
    pub(in crate::indoorgml) model: NavModel,
    /// The cells, partitioned.
    pub(in crate::indoorgml) cells: Vec<CellPlan>,
    /// Cells cut back for the partition: `(cell, cut by, overlap m²)`.
    pub(in crate::indoorgml) cuts: Vec<(CellRef, CellRef, f64)>,
    /// Edges to write without geometry (their line leaves their cells).
    pub(in crate::indoorgml) no_geometry: HashSet<(GraphKind, i64)>,
    /// Refused, rerouted and geometry-less Transitions.
    pub(in crate::indoorgml) lines: LineReport,
}

/// Check the options and the model, close over-steep ramps to wheelchairs,
/// prepare and partition the cells and check the Transition lines against
/// them.
pub(in crate::indoorgml) fn prepare(model: &NavModel, opts: &GmlOptions) -> Result<Prepared, GmlError> {
    opts.validate()?;
    let steep = steep_ramp_edges(model, opts.max_ramp_gradient);
    let limited;
    let model = if steep.is_empty() {
        model
    } else {
        let mut m = model.clone();
        for e in &mut m.edges {
            if steep.contains(&(e.graph, e.id)) {
                e.wheelchair = false;
            }
        }
        limited = m;
        &limited
    };
    let mut cells = plan_cells(model, opts)?;
    let cuts = partition_cells(&mut cells, opts);
    let footprints: BTreeMap<CellRef, CellExtent> =
        cells.iter().map(|c| (c.cell, CellExtent { parts: c.parts.clone(), z0: c.z0, z1: c.z1 })).collect();
    let checked = check_transitions(
        model,
        &footprints,
        &LineParams { tol: opts.min_vertex_distance_m, max_outside: opts.max_outside_m },
    );
    let no_geometry: HashSet<(GraphKind, i64)> =
        checked.report.unrepaired.iter().map(|(g, id, _)| (*g, *id)).collect();
    let clean = NavModel { edges: checked.edges, ..model.clone() };
    Ok(Prepared { model: clean, cells, cuts, no_geometry, lines: checked.report })
}

/// What [`crate::indoorgml::write_indoorgml`] repaired or left out, for the export's log.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GmlReport {
    /// Cells cut back so the cells form a partition: `(cell, cut by, overlap m²)`.
    pub cuts: Vec<(CellRef, CellRef, f64)>,
    /// `navi:ConnectionBoundary` surfaces written (a door meets a space).
    pub connection_boundaries: usize,
    /// `navi:TransferBoundary` surfaces written (two spaces joined by a
    /// connectivity edge meet without a door).
    pub transfer_boundaries: usize,
    /// Plain `core:CellSpaceBoundary` surfaces (cells that touch but are not
    /// joined in the graph).
    pub other_boundaries: usize,
    /// Refused, rerouted and geometry-less Transitions.
    pub lines: LineReport,
}

impl GmlReport {
    /// One line for the export's log.
    pub fn summary(&self) -> String {
        format!(
            "{} cell cut(s) for a partition; {} ConnectionBoundary, {} TransferBoundary, {} other boundaries; {}",
            self.cuts.len(),
            self.connection_boundaries,
            self.transfer_boundaries,
            self.other_boundaries,
            self.lines.summary()
        )
    }
}

/// Everything to write, checked.
pub(in crate::indoorgml) struct Plan<'a> {
    /// The prepared model ([`Prepared::model`]).
    pub(in crate::indoorgml) model: &'a NavModel,
    /// The export options.
    pub(in crate::indoorgml) opts: &'a GmlOptions,
    /// `srsName` of every outermost geometry.
    pub(in crate::indoorgml) srs: String,
    /// The cells, spaces by id then doors by id.
    pub(in crate::indoorgml) cells: Vec<CellPlan>,
    /// The boundaries between the cells.
    pub(in crate::indoorgml) boundaries: Vec<BoundaryPlan>,
    /// Cell → ids of the boundaries that bound it.
    pub(in crate::indoorgml) cell_boundaries: BTreeMap<CellRef, Vec<String>>,
    /// Connectivity edge id → its dual boundary's id.
    pub(in crate::indoorgml) transition_boundary: BTreeMap<i64, String>,
    /// Edges written without geometry (their line leaves their cells).
    pub(in crate::indoorgml) no_geometry: HashSet<(GraphKind, i64)>,
    /// The States, Transitions and layers of the dual space.
    pub(in crate::indoorgml) dual: DualSpace<'a>,
    /// The bounds of everything written (`gml:boundedBy`).
    pub(in crate::indoorgml) bounds: Bounds,
}

/// Axis-aligned 3D bounds of everything written.
#[derive(Default)]
pub(in crate::indoorgml) struct Bounds(pub(in crate::indoorgml) Option<([f64; 3], [f64; 3])>);

impl Bounds {
    fn add(&mut self, p: [f64; 3]) {
        let (lo, hi) = self.0.get_or_insert((p, p));
        for i in 0..AXES {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
}

impl<'a> Plan<'a> {
    pub(in crate::indoorgml) fn new(
        model: &'a NavModel,
        opts: &'a GmlOptions,
        cells: Vec<CellPlan>,
        no_geometry: HashSet<(GraphKind, i64)>,
    ) -> Result<Self, GmlError> {
        let solid = opts.cell_geometry == CellGeometry::Solid;
        let mut bounds = Bounds::default();
        for c in &cells {
            for p in &c.parts {
                for q in &p.exterior {
                    bounds.add([q[0], q[1], c.floor.z_at(*q)]);
                    if solid {
                        bounds.add([q[0], q[1], c.z1]);
                    }
                }
            }
        }
        for n in &model.nodes {
            finite("node", n.id, "pos", &n.pos)?;
            bounds.add(n.pos);
        }
        for e in &model.edges {
            finite("edge", e.id, "line", &e.line.concat())?;
            e.line.iter().for_each(|p| bounds.add(*p));
        }
        let dual = DualSpace::new(model)?;
        let boundaries = plan_boundaries(model, &cells, opts);
        let mut cell_boundaries: BTreeMap<CellRef, Vec<String>> = BTreeMap::new();
        let mut transition_boundary = BTreeMap::new();
        for b in &boundaries {
            cell_boundaries.entry(b.a).or_default().push(b.id.clone());
            cell_boundaries.entry(b.b).or_default().push(b.id.clone());
            if let Some(e) = b.dual {
                transition_boundary.insert(e, b.id.clone());
            }
        }
        Ok(Self {
            model,
            opts,
            srs: opts.srs_name_for(model.srid),
            cells,
            boundaries,
            cell_boundaries,
            transition_boundary,
            no_geometry,
            dual,
            bounds,
        })
    }

    /// What was repaired or left out: the partition's `cuts`, the boundary
    /// counts of this plan and the Transition check's `lines`.
    pub(in crate::indoorgml) fn report(&self, cuts: Vec<(CellRef, CellRef, f64)>, lines: LineReport) -> GmlReport {
        let count = |k: BoundaryKind| self.boundaries.iter().filter(|b| b.kind == k).count();
        GmlReport {
            cuts,
            connection_boundaries: count(BoundaryKind::Connection),
            transfer_boundaries: count(BoundaryKind::Transfer),
            other_boundaries: count(BoundaryKind::Plain),
            lines,
        }
    }
}
