//! The extraction pipeline: from a loaded dataset (voxels, trajectory,
//! thinned cloud) to wall sheets, doors, walkable voxels, spaces and both
//! graphs, all written inside the caller's one transaction so that a failed
//! run leaves the earlier result untouched.
//!
//! | stage | compute | SQL |
//! |---|---|---|
//! | `mat` | [`crate::mat::run_thinned`] | COPY into `mat_point`, `mat_sheet`, `wall_voxel` |
//! | `walkable` | [`crate::walkable`]: trajectory surfaces, dynamic voxels, growth | |
//! | `doors` | [`crate::doors`]: passages, fallback, measuring, merging | `indoor.door_candidates`, `indoor.mark_door_voxels` |
//! | `clusters` | [`crate::walkable::clusters`] | `indoor.merge_clusters` |
//! | `spaces` | [`crate::spaces`]: α-shapes, partition, interior points | `indoor.assign_door_spaces` |
//! | `graph` | stair ends | `indoor.build_connectivity`, `indoor.mark_transition_spaces` |
//! | `subspace` | [`crate::subspace`]: navigation graph | |

pub mod navigation;
pub mod spaces;

use std::collections::HashSet;
use std::time::Instant;

use tokio_postgres::Transaction;

use crate::config::Config;
use crate::db::QueryContext;
use crate::doors::{self, DoorFound};
use crate::grid::{Grid, VoxelKey};
use crate::mat;
use crate::pipeline::RunStats;
use crate::walkable::{self, Occupancy, Surface};

pub use crate::pipeline::Stage;
pub use crate::db::read::ExtractionInput as Input;

pub use crate::error::ExtractError;
pub use crate::model::SpaceOut;

/// Counts of the result, for the summary.
#[derive(Debug, Clone, Default)]
pub struct Summary {
    /// Wall-sheet voxels.
    pub wall_voxels: usize,
    /// Doors.
    pub doors: usize,
    /// Spaces.
    pub spaces: usize,
    /// Nodes (both graphs).
    pub nodes: usize,
    /// Edges (both graphs).
    pub edges: usize,
}

/// Stop before `stage` when interrupted.
fn check_interrupt(stage: &'static str) -> Result<(), ExtractError> {
    crate::interrupt::check().map_err(|_| ExtractError::Interrupted { stage })
}

fn what<T>(r: Result<T, tokio_postgres::Error>, w: &str) -> Result<T, ExtractError> {
    r.what(w).map_err(ExtractError::from)
}

/// Run the extraction from `from` on (from its [`Stage::resume_point`]:
/// what earlier stages stored is read back), writing into `tx`; the stages
/// run in [`Stage::ALL`] order. An error names the stage it happened in.
pub async fn run(tx: &Transaction<'_>, input: &Input, config: &Config, from: Stage, stats: &mut RunStats) -> crate::error::Result<Summary> {
    let mut at = Stage::Mat;
    run_stages(tx, input, config, from.resume_point(), stats, &mut at)
        .await
        .map_err(|source| crate::error::Error::Stage { stage: at, source })
}

/// Start stage `s`: note it for errors, stop when interrupted, log it.
fn enter(at: &mut Stage, s: Stage) -> Result<(), ExtractError> {
    *at = s;
    check_interrupt(s.name())?;
    tracing::debug!("stage {} ({})", s.name(), s.thesis());
    Ok(())
}

async fn run_stages(tx: &Transaction<'_>, input: &Input, config: &Config, from: Stage, stats: &mut RunStats, at: &mut Stage) -> Result<Summary, ExtractError> {
    let id = input.id;
    let grid = &input.grid;
    let mut summary = Summary::default();

    enter(at, Stage::Mat)?;
    // --- mat: normals, shrinking balls, sheets, wall sheets (§2.4.2, §4.1).
    let wall: HashSet<VoxelKey> = if from <= Stage::Mat {
        let t = Instant::now();
        if input.thinned.len() < 100 {
            return Err(ExtractError::Empty { stage: "mat", message: format!("{} points in the thinned cloud; a scan needs thousands", input.thinned.len()) });
        }
        // Thinned while streaming (ingest, db::read::extraction_input): not thinned again.
        let out = mat::run_thinned(&input.thinned, input.thin_cell, &config.mat)?;
        let local = Grid::new([0.0; 3], grid.size);
        let wv = mat::wall_voxels(&out, &local);
        crate::db::extraction::write_mat(tx, input, &out, &wv, || check_interrupt("mat")).await?;
        let tm = &out.timings;
        let [normals, mat_key, sheets, wall_key] = Stage::Mat.stats_keys() else { unreachable!() };
        stats.record(normals, tm.thin + tm.normals, tm.input_points as u64, tm.thinned_points as u64);
        stats.record(mat_key, tm.shrink, tm.thinned_points as u64, tm.balls as u64);
        stats.record(sheets, tm.sheets + tm.filter, tm.balls as u64, tm.wall_sheets as u64);
        stats.record(wall_key, t.elapsed().as_secs_f64() - tm.total(), tm.wall_balls as u64, wv.len() as u64);
        wv.into_iter().collect()
    } else {
        crate::db::read::wall_voxel_keys(tx, id).await?.into_iter().collect()
    };
    summary.wall_voxels = wall.len();

    enter(at, Stage::Walkable)?;
    // --- walkable: trajectory surfaces, dynamic objects, growth (§2.2.2, §5.2.1).
    // The occupancy and the surfaces are also what the stair ends (graph) need.
    let t = Instant::now();
    let wp = &config.walkable;
    let needs_occupancy = from <= Stage::Graph;
    let dynamic = if needs_occupancy { walkable::dynamic_voxels(grid, &input.voxels, &input.trajectory, wp) } else { HashSet::new() };
    let occ = Occupancy::new(input.voxels.iter().map(|(k, _)| *k).filter(|k| needs_occupancy && !dynamic.contains(k)).collect(), grid, wp)
        .with_not_floor(if needs_occupancy { walkable::seen_from_below(grid, &input.voxels, &input.trajectory) } else { HashSet::new() });
    let surfaces = if needs_occupancy { walkable::classify_trajectory(&input.trajectory, wp) } else { Vec::new() };

    let spaces: Vec<SpaceOut> = if from <= Stage::Walkable {
        let seeds = walkable::seeds(grid, &occ, &input.trajectory, &surfaces, wp);
        let walk = walkable::grow(grid, &occ, &seeds, wp);
        if walk.is_empty() {
            return Err(ExtractError::Empty {
                stage: "walkable",
                message: format!(
                    "no floor found {:.1}–{:.1} m under the trajectory; is the trajectory in the cloud's coordinates?",
                    wp.seed_min, wp.seed_max
                ),
            });
        }
        stats.record(Stage::Walkable.name(), t.elapsed().as_secs_f64(), input.voxels.len() as u64, walk.len() as u64);
        let found = doors_to_spaces(tx, input, config, &wall, &occ, &walk, &dynamic, &surfaces, stats, at).await?;
        summary.doors = found.0;
        found.1
    } else {
        summary.doors = crate::db::read::count_rows(tx, "door", id).await?;
        if from <= Stage::Subspace { crate::db::read::extraction_spaces(tx, id).await? } else { Vec::new() }
    };
    summary.spaces = if from <= Stage::Walkable { spaces.len() } else { crate::db::read::count_rows(tx, "space", id).await? };

    enter(at, Stage::Graph)?;
    // --- graph (§4.3.2, §4.4.2): stair ends, connectivity graph.
    if from <= Stage::Graph {
        let t = Instant::now();
        let ends = walkable::stair_ends(grid, &occ, &input.trajectory, &surfaces, wp);
        crate::db::extraction::write_stair_ends(tx, input, &ends).await?;
        let n: i32 = what(
            tx.query_one(
                "SELECT indoor.build_connectivity($1, $2, $3, $4)",
                &[&id, &config.access.min_door_width, &config.access.min_door_height, &config.access.max_ramp_gradient],
            )
            .await,
            "indoor.build_connectivity",
        )?
        .get(0);
        // Landings and vestibules become TransitionSpaces (they need the stair ends and doors).
        what(
            tx.query_one("SELECT indoor.mark_transition_spaces($1, $2)", &[&id, &config.spaces.vestibule_max_area]).await,
            "indoor.mark_transition_spaces",
        )?;
        stats.record(Stage::Graph.name(), t.elapsed().as_secs_f64(), (summary.spaces + summary.doors) as u64, n as u64);
    }

    enter(at, Stage::Subspace)?;
    // --- subspace (§4.4): the navigation graph.
    if from <= Stage::Subspace {
        let t = Instant::now();
        let (_, ne) = navigation::build_navigation(tx, input, config, &spaces).await?;
        stats.record(Stage::Subspace.name(), t.elapsed().as_secs_f64(), spaces.len() as u64, ne as u64);
    }

    enter(at, Stage::Storeys)?;
    // --- storeys (issue 15): indoor.storey and every row's storey.
    crate::storeys::db::assign(tx, id, &config.storeys).await?;

    let counts = what(
        tx.query_one(
            "SELECT (SELECT count(*) FROM indoor.node WHERE dataset_id = $1), (SELECT count(*) FROM indoor.edge WHERE dataset_id = $1)",
            &[&id],
        )
        .await,
        "counting",
    )?;
    summary.nodes = counts.get::<_, i64>(0) as usize;
    summary.edges = counts.get::<_, i64>(1) as usize;
    Ok(summary)
}

/// The stages doors … spaces on the walkable floor `walk`: returns the number of doors and the spaces.
#[allow(clippy::too_many_arguments)]
async fn doors_to_spaces(
    tx: &Transaction<'_>,
    input: &Input,
    config: &Config,
    wall: &HashSet<VoxelKey>,
    occ: &Occupancy,
    walk: &walkable::Walkable,
    dynamic: &HashSet<VoxelKey>,
    surfaces: &[Surface],
    stats: &mut RunStats,
    at: &mut Stage,
) -> Result<(usize, Vec<SpaceOut>), ExtractError> {
    let id = input.id;
    let grid = &input.grid;
    let wp = &config.walkable;
    enter(at, Stage::Doors)?;
    // --- doors (§4.2.2): SQL candidates, passages, fallback, measure, merge.
    let t = Instant::now();
    let dp = &config.doors;
    let cand = crate::db::read::door_candidates(tx, id, dp).await?;
    let mut passages = doors::crossings(grid, &input.trajectory, &cand, dp);
    if dp.fallback {
        passages.extend(doors::fallback_crossings(grid, occ, &input.trajectory, dp, wp.seed_max));
    }
    // Doorways are walked on a floor: a flight passing under the storey above is not one.
    passages.retain(|c| surfaces[(c.seq.0 + c.seq.1) / 2] == Surface::Floor);
    let found: Vec<DoorFound> =
        passages.iter().filter_map(|c| doors::measure(grid, occ, wall, c, dp, wp.seed_max)).collect();
    // Measured again on the thinned points (world frame), finer than the voxels.
    let world: Vec<[f64; 3]> = input.thinned.iter().map(|q| grid.to_world(*q)).collect();
    let index = doors::PointIndex::new(&world, 0.25);
    drop(world);
    let found: Vec<DoorFound> = if index.is_empty() { found } else { found.iter().map(|d| doors::refine(d, &index, dp)).collect() };
    let found = doors::merge(found, dp);
    crate::db::extraction::write_doors(tx, input, &found).await?;
    let marked: i32 = what(
        tx.query_one("SELECT indoor.mark_door_voxels($1, $2, $3)", &[&id, &dp.frame_depth, &dp.frame_margin]).await,
        "indoor.mark_door_voxels",
    )?
    .get(0);
    stats.record(Stage::Doors.name(), t.elapsed().as_secs_f64(), cand.len() as u64, found.len() as u64);

    enter(at, Stage::Clusters)?;
    // --- clusters (§4.3.1): components with door voxels as barriers, merged in SQL.
    let t = Instant::now();
    let door_vox: HashSet<VoxelKey> = crate::db::read::door_voxel_keys(tx, id).await?.into_iter().collect();
    let clusters = walkable::clusters(grid, walk, &door_vox, wp);
    stats.record(Stage::Clusters.name(), t.elapsed().as_secs_f64(), walk.len() as u64, clusters.values().collect::<HashSet<_>>().len() as u64);

    enter(at, Stage::Leaks)?;
    // --- leaks: gaps no walk went through separate spaces (beyond §4.3.1, see walkable::leaks).
    let t = Instant::now();
    let door_lines: Vec<walkable::leaks::DoorLine> = found
        .iter()
        .map(|d| walkable::leaks::DoorLine { center: [d.center[0], d.center[1]], normal: d.normal, half_width: d.width / 2.0 })
        .collect();
    let (mut clusters, mut cut_voxels, mut leaks) =
        walkable::leaks::cut_leaks(grid, walk, &clusters, &door_vox, &door_lines, wall, &input.trajectory, wp);
    let graph = walkable::FloorGraph::new(grid, walk, wp);
    let (lintel_barrier, lintel) =
        walkable::lintels::cut_unwalked_doorways(grid, &graph, &|v| occ.occupied(v) || dynamic.contains(&v), &mut clusters, &input.trajectory, wp);
    (leaks.lintel_cuts, leaks.lintel_voxels) = (lintel.doorways, lintel.voxels);
    cut_voxels.extend(lintel_barrier);
    tracing::debug!("leaks: {leaks:?}");
    let [leaks_key, merge_key] = Stage::Leaks.stats_keys() else { unreachable!() };
    stats.record(leaks_key, t.elapsed().as_secs_f64(), leaks.regions as u64, leaks.cuts as u64);
    let t = Instant::now();
    crate::db::extraction::write_walkable(tx, id, walk, &clusters, dynamic, surfaces).await?;
    let rounds: i32 = what(tx.query_one("SELECT indoor.merge_clusters($1)", &[&id]).await, "indoor.merge_clusters")?.get(0);
    tracing::debug!("{marked} door voxels; clusters merged in {rounds} rounds");
    stats.record(merge_key, t.elapsed().as_secs_f64(), walk.len() as u64, clusters.values().collect::<HashSet<_>>().len() as u64);

    enter(at, Stage::Spaces)?;
    // --- spaces (§4.3.3): polygons, kinds, interior points; the doors' spaces.
    let t = Instant::now();
    what(tx.query_one("SELECT indoor.assign_door_spaces($1, $2)", &[&id, &(dp.frame_depth + 0.4)]).await, "indoor.assign_door_spaces")?;
    let barriers: HashSet<VoxelKey> = door_vox.union(&cut_voxels).copied().collect();
    let spaces = spaces::build_spaces(tx, input, config, occ.set(), &barriers, wall).await?;
    // A leak that is left: a walked door whose two sides are one space.
    leaks.suspect_door_ids = crate::db::read::self_joining_doors(tx, id).await?;
    leaks.suspect_doors = leaks.suspect_door_ids.len();
    if leaks.suspect_doors > 0 {
        tracing::warn!(
            "{} door(s) join a space to itself (ids {:?}): the rooms on their two sides leak into each other elsewhere",
            leaks.suspect_doors,
            leaks.suspect_door_ids
        );
    }
    stats.leaks = Some(leaks);
    stats.record(Stage::Spaces.name(), t.elapsed().as_secs_f64(), walk.len() as u64, spaces.len() as u64);
    Ok((found.len(), spaces))
}
