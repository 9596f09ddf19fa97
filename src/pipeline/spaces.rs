//! Glue of the `spaces` stage (§4.3.3): each door's two spaces
//! (`indoor.assign_door_spaces`), then the merged clusters read back from
//! `indoor.voxel`, one α-shape floor polygon per cluster
//! ([`crate::spaces::alpha`]) with its edges on the walls' faces
//! ([`crate::spaces::faces`]), overlaps removed ([`crate::spaces::partition`](mod@crate::spaces::partition)),
//! kind, floor height, clear height and interior point; written to
//! `indoor.space` and `voxel.space_id` ([`crate::db::io::extraction::write_spaces`]).

use std::collections::{HashMap, HashSet};

use geo::{Area, MultiPolygon};
use tokio_postgres::Transaction;

use super::{Counts, Ctx, ExtractError, Input, SpaceOut, StageDef, what};
use crate::config::Config;
use crate::params::ParamError;
use crate::spaces::{DOOR_SPACE_FAR_REACH_PAST_FRAME, DOOR_SPACE_REACH_PAST_FRAME, SpaceParams};
use crate::stage::Stage;
use crate::db::extraction::{self, SpaceRow};
use crate::db::read;
use crate::grid::VoxelKey;
use crate::model::SpaceKind;
use crate::geom::median;
use crate::geom::PointIndex;
use crate::spaces::{alpha, classify, faces, footprint, partition, pole};

/// Cell of the point index the wall faces are measured on, m (a few
/// thinned points a cell: an edge's box query touches few empty cells).
const FACE_INDEX_CELL: f64 = 0.25;

/// Width taken for a door whose width was not measured, m (a common single door).
const UNMEASURED_DOOR_WIDTH: f64 = 0.9;

/// The `spaces` stage.
pub struct SpacesStage;

impl StageDef for SpacesStage {
    const STAGE: Stage = Stage::Spaces;
    type Params = SpaceParams;

    fn params(config: &Config) -> &SpaceParams {
        &config.spaces
    }

    fn validate(config: &Config) -> Result<(), ParamError> {
        config.spaces.validate()
    }

    async fn run(ctx: &mut Ctx<'_, '_>) -> Result<Option<Counts>, ExtractError> {
        let (tx, id, config) = (ctx.tx, ctx.id(), ctx.config);
        let dp = &config.doors;
        let (reach, far_reach) = (dp.frame.depth + DOOR_SPACE_REACH_PAST_FRAME, dp.frame.depth + DOOR_SPACE_FAR_REACH_PAST_FRAME);
        what(tx.query_one("SELECT indoor.assign_door_spaces($1, $2, $3)", &[&id, &reach, &far_reach]).await, "indoor.assign_door_spaces")?;
        ctx.door_voxels().await?;
        ctx.cuts().await?;
        ctx.occupancy().await?;
        ctx.wall().await?;
        ctx.walk().await?;
        ctx.dynamic().await?;
        let a = &ctx.art;
        let (door_vox, cuts, occ, wall) =
            (a.door_voxels.as_ref().expect("loaded"), a.cuts.as_ref().expect("loaded"), a.occupancy.as_ref().expect("loaded"), a.wall.as_ref().expect("loaded"));
        let n_walk = a.walk.as_ref().expect("loaded").len();
        let barriers: HashSet<VoxelKey> = door_vox.union(cuts).copied().collect();
        let spaces = build_spaces(tx, ctx.input, config, occ.set(), a.dynamic.as_ref().expect("loaded"), &barriers, wall).await?;
        // A leak that is left: a walked door whose two sides are one space.
        let suspects = read::self_joining_doors(tx, id).await?;
        if !suspects.is_empty() {
            tracing::warn!(
                "{} door(s) join a space to itself (ids {:?}): the rooms on their two sides leak into each other elsewhere",
                suspects.len(),
                suspects
            );
        }
        let leaks = ctx.leaks().await?;
        leaks.suspect_doors = suspects.len();
        leaks.suspect_door_ids = suspects;
        ctx.stats.leaks = ctx.art.leaks.clone();
        ctx.summary.spaces = spaces.len();
        let counts = Counts::new(n_walk, spaces.len());
        ctx.art.spaces = Some(spaces);
        Ok(Some(counts))
    }
}

/// One merged cluster's voxels.
#[derive(Debug, Default, Clone)]
struct Cluster {
    cells: Vec<VoxelKey>,
    stair: usize,
    slope: usize,
}

/// Build and write the spaces of dataset `input.id`.
///
/// `occupied` are the occupied voxels without moving objects, `moving` those; `barriers` the
/// walkable voxels in no space (door frames, cut leaks), which no footprint
/// takes; `walls` the wall-sheet voxels, which no footprint is pushed across.
pub async fn build_spaces(
    tx: &Transaction<'_>,
    input: &Input,
    config: &Config,
    occupied: &HashSet<VoxelKey>,
    moving: &HashSet<VoxelKey>,
    barriers: &HashSet<VoxelKey>,
    walls: &HashSet<VoxelKey>,
) -> Result<Vec<SpaceOut>, ExtractError> {
    let id = input.id;
    let grid = &input.grid;
    let mut clusters: HashMap<i32, Cluster> = HashMap::new();
    for v in read::cluster_voxels(tx, id).await? {
        let c = clusters.entry(v.cluster).or_default();
        c.cells.push(v.key);
        match v.surface.as_deref() {
            Some("stair") => c.stair += 1,
            Some("slope") => c.slope += 1,
            _ => {}
        }
    }
    let all_voxels: HashSet<VoxelKey> = input.voxels.iter().map(|(k, _)| *k).collect();
    let doors = read::doors_in_table_order(tx, id).await?;
    let door_pts: Vec<([f64; 3], f64)> = doors.iter().map(|d| (d.center, d.width_m.unwrap_or(UNMEASURED_DOOR_WIDTH))).collect();
    let doors_local: Vec<[f64; 3]> = door_pts.iter().map(|(p, _)| grid.to_local(*p)).collect();
    let door_sides: Vec<(i64, i64)> = doors.iter().map(|d| (d.space_a.unwrap_or(-1), d.space_b.unwrap_or(-1))).collect();

    // Polygons per cluster in local coordinates (relative to the grid origin: spade and geo stay precise).
    let mut polys: Vec<(i64, MultiPolygon<f64>)> = Vec::new();
    let mut meta: HashMap<i64, (SpaceKind, f64, f64, usize)> = HashMap::new();
    let mut ids: Vec<i32> = clusters.keys().copied().collect();
    ids.sort_unstable();
    // Footprints grown to the walls (under furniture, along the walls); stairs and ramps keep their voxels.
    let is_vertical = |c: &Cluster| c.stair * 2 > c.cells.len() || c.slope * 2 > c.cells.len();
    let cells: Vec<footprint::SpaceCells> = ids
        .iter()
        .map(|&cid| footprint::SpaceCells { id: cid as i64, cells: clusters[&cid].cells.clone(), keep: is_vertical(&clusters[&cid]) })
        .collect();
    let filled = footprint::fill_footprints(occupied, moving, &cells, barriers, walls, &config.spaces.fill_rule(grid.size));
    // The thinned points (local frame), on whose wall faces the outlines end.
    let points = PointIndex::new(&input.thinned, FACE_INDEX_CELL);
    let face_rule = config.spaces.face_rule(input.thin_cell);
    for cid in ids {
        let c = &clusters[&cid];
        let centre = |i: i32, j: i32, k: i32| {
            let l = grid.to_local(grid.center((i, j, k)));
            [l[0], l[1]]
        };
        let pts: Vec<[f64; 2]> = match filled.get(&(cid as i64)) {
            Some(cols) if !cols.is_empty() => cols.iter().map(|&(i, j)| centre(i, j, 0)).collect(),
            _ => c.cells.iter().map(|k| centre(k.0, k.1, k.2)).collect(),
        };
        let shape = match alpha::alpha_shape(&pts, grid.size, &config.spaces) {
            Ok(s) => s,
            Err(e) => {
                tracing::debug!("cluster {cid}: no floor polygon ({e})");
                continue;
            }
        };
        let mut zs: Vec<f64> = c.cells.iter().map(|k| grid.center(*k)[2]).collect();
        let Some(floor_z) = median(&mut zs) else { continue };
        let floor_local = floor_z - grid.origin[2];
        // Floors and rooms end on their walls' faces; stairs and ramps keep their voxels.
        let shape = if is_vertical(c) {
            shape
        } else {
            alpha::AlphaShape { polygon: faces::to_faces(&shape.polygon, &points, floor_local, &face_rule), ..shape }
        };
        let height = classify::clear_height(&all_voxels, &c.cells, grid.size, &config.spaces);
        let kind = classify::surface_kind(c.stair, c.slope, c.cells.len()).unwrap_or_else(|| {
            let n_doors = classify::doors_of(&shape.polygon, floor_local, &doors_local, &config.spaces);
            classify::kind_of(&shape.polygon, n_doors, &config.spaces)
        });
        meta.insert(cid as i64, (kind, floor_z, height, c.cells.len()));
        polys.push((cid as i64, shape.polygon));
    }
    // Neighbouring spaces do not overlap and meet at their doors.
    let door_list: Vec<([f64; 2], f64, i64, i64)> = door_pts
        .iter()
        .zip(&door_sides)
        .map(|((p, w), (a, b))| {
            let l = grid.to_local(*p);
            ([l[0], l[1]], *w, *a, *b)
        })
        .collect();
    let levels: Vec<(i64, MultiPolygon<f64>, Option<f64>)> = polys
        .into_iter()
        .map(|(id, p)| {
            let (kind, floor_z, _, _) = meta[&id];
            (id, p, (!matches!(kind, SpaceKind::Stair | SpaceKind::Slope)).then_some(floor_z))
        })
        .collect();
    let polys = partition::partition_by_level(&levels, &door_list, &config.spaces);

    let mut rows = Vec::new();
    for (sid, poly) in polys {
        let Some(&(kind, floor_z, height, n_vox)) = meta.get(&sid) else { continue };
        if poly.0.is_empty() {
            continue;
        }
        let node_local = pole::pole_of_inaccessibility(&poly, grid.size / 2.0);
        let world_poly = to_world(&poly, grid.origin);
        let node = [node_local[0] + grid.origin[0], node_local[1] + grid.origin[1]];
        let area_m2 = world_poly.unsigned_area();
        rows.push(SpaceRow { space: SpaceOut { id: sid as i32, kind, floor_z, polygon: world_poly, node }, height_m: height, area_m2, n_voxels: n_vox });
    }
    extraction::write_spaces(tx, input, &rows).await?;
    Ok(rows.into_iter().map(|r| r.space).collect())
}

fn to_world(p: &MultiPolygon<f64>, o: [f64; 3]) -> MultiPolygon<f64> {
    use geo::MapCoords;
    p.map_coords(|c| geo::Coord { x: c.x + o[0], y: c.y + o[1] })
}
