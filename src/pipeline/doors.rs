//! Glue of the `doors` stage (§4.2.2, §5.2.3): the candidates of
//! `indoor.door_candidates`, passages along the trajectory, the fallback,
//! measuring on the voxels and on the thinned points, merging
//! ([`crate::doors`]); written to `indoor.door`, and the door frames marked
//! on `indoor.voxel.in_door` by `indoor.mark_door_voxels`.

use super::{Counts, Ctx, ExtractError, StageDef, what};
use crate::config::Config;
use crate::doors::{self, DoorFound, DoorParams};
use crate::params::ParamError;
use crate::stage::Stage;
use crate::walkable::Surface;

/// Cell of the point index doors are measured on, m.
const REFINE_INDEX_CELL: f64 = 0.25;

/// The `doors` stage.
pub struct DoorsStage;

impl StageDef for DoorsStage {
    const STAGE: Stage = Stage::Doors;
    type Params = DoorParams;

    fn params(config: &Config) -> &DoorParams {
        &config.doors
    }

    fn validate(config: &Config) -> Result<(), ParamError> {
        config.doors.validate()
    }

    async fn run(ctx: &mut Ctx<'_, '_>) -> Result<Option<Counts>, ExtractError> {
        let (input, config) = (ctx.input, ctx.config);
        let (dp, wp) = (&config.doors, &config.walkable);
        let (grid, id) = (&input.grid, input.id);
        ctx.wall().await?;
        ctx.occupancy().await?;
        ctx.surfaces().await?;
        let (wall, occ, surfaces) =
            (ctx.art.wall.as_ref().expect("loaded"), ctx.art.occupancy.as_ref().expect("loaded"), ctx.art.surfaces.as_deref().expect("loaded"));
        let cand = crate::db::read::door_candidates(ctx.tx, id, dp).await?;
        let mut passages = doors::crossings(grid, &input.trajectory, &cand, dp);
        let mut steps = Vec::new();
        if dp.fallback.enabled {
            passages.extend(doors::fallback_crossings(grid, occ, &input.trajectory, dp, &wp.seed));
            steps = doors::step_crossings(grid, occ, &input.trajectory, dp, &wp.seed);
        }
        // Doorways are walked on a floor: a flight passing under the storey above is not one.
        let on_floor = |c: &doors::Crossing| surfaces[(c.seq.0 + c.seq.1) / 2] == Surface::Floor;
        passages.retain(on_floor);
        steps.retain(on_floor);
        let measured = |cs: &[doors::Crossing]| -> Vec<DoorFound> { cs.iter().filter_map(|c| doors::measure(grid, occ, wall, c, dp, &wp.seed)).collect() };
        let found = doors::with_step_doors(measured(&passages), measured(&steps), dp);
        // Measured again on the thinned points (world frame), finer than the voxels.
        let world: Vec<[f64; 3]> = input.thinned.iter().map(|q| grid.to_world(*q)).collect();
        let index = doors::PointIndex::new(&world, REFINE_INDEX_CELL);
        drop(world);
        let found: Vec<DoorFound> = if index.is_empty() { found } else { found.iter().map(|d| doors::refine(d, &index, dp)).collect() };
        let found = doors::merge(found, dp);
        crate::db::extraction::write_doors(ctx.tx, input, &found).await?;
        let marked: i32 = what(
            ctx.tx.query_one("SELECT indoor.mark_door_voxels($1, $2, $3)", &[&id, &dp.frame.depth, &dp.frame.margin]).await,
            "indoor.mark_door_voxels",
        )?
        .get(0);
        tracing::debug!("{marked} door voxels");
        ctx.summary.doors = found.len();
        ctx.art.door_lines = Some(found.iter().map(DoorFound::line).collect());
        Ok(Some(Counts::new(cand.len(), found.len())))
    }
}
