//! Glue of the `leaks` stage (beyond §4.3.1): gaps in a wall that no walk
//! went through are cut ([`crate::leaks::cut_leaks`]), and so are
//! unwalked doorways under a lintel ([`crate::leaks::lintels`]); the
//! clusters are written to `indoor.voxel.cluster_id`, the cut voxels to
//! `indoor.stage_voxel` (kind `leak_cut`), and `indoor.merge_clusters`
//! merges clusters that touch (Algorithm 4.2).

use std::collections::HashSet;
use std::time::Instant;

use super::{Counts, Ctx, ExtractError, StageDef, store, what};
use crate::config::Config;
use crate::params::ParamError;
use crate::stage::Stage;
use crate::walkable::{self, WalkableParams};

/// The `leaks` stage.
pub struct LeaksStage;

impl StageDef for LeaksStage {
    const STAGE: Stage = Stage::Leaks;
    type Params = WalkableParams;

    fn params(config: &Config) -> &WalkableParams {
        &config.walkable
    }

    fn validate(config: &Config) -> Result<(), ParamError> {
        config.walkable.validate()
    }

    async fn run(ctx: &mut Ctx<'_, '_>) -> Result<Option<Counts>, ExtractError> {
        let t = Instant::now();
        let (input, config) = (ctx.input, ctx.config);
        let wp = &config.walkable;
        let grid = &input.grid;
        ctx.walk().await?;
        ctx.components().await?;
        ctx.door_voxels().await?;
        ctx.door_lines().await?;
        ctx.wall().await?;
        ctx.occupancy().await?;
        let a = &ctx.art;
        let (walk, components, door_vox, door_lines, wall, occ, dynamic) = (
            a.walk.as_ref().expect("loaded"),
            a.components.as_ref().expect("loaded"),
            a.door_voxels.as_ref().expect("loaded"),
            a.door_lines.as_deref().expect("loaded"),
            a.wall.as_ref().expect("loaded"),
            a.occupancy.as_ref().expect("loaded"),
            a.dynamic.as_ref().expect("loaded with the occupancy"),
        );
        let (mut clusters, mut cut_voxels, mut leaks) =
            crate::leaks::cut_leaks(grid, walk, components, door_vox, door_lines, wall, &input.trajectory, wp);
        let graph = walkable::FloorGraph::new(grid, walk, wp);
        let (lintel_barrier, lintel) =
            crate::leaks::lintels::cut_unwalked_doorways(grid, &graph, &|v| occ.occupied(v) || dynamic.contains(&v), &mut clusters, &input.trajectory, wp);
        (leaks.lintel_cuts, leaks.lintel_voxels) = (lintel.doorways, lintel.voxels);
        cut_voxels.extend(lintel_barrier);
        tracing::debug!("leaks: {leaks:?}");
        let [leaks_key, merge_key] = Stage::Leaks.stats_keys() else { unreachable!() };
        ctx.stats.record(leaks_key, t.elapsed().as_secs_f64(), leaks.regions as u64, leaks.cuts as u64);
        let t = Instant::now();
        store::write_clusters(ctx.tx, input.id, &clusters).await?;
        store::write_stage_voxels(ctx.tx, input.id, store::LEAK_CUT, store::plain(&cut_voxels)).await?;
        let rounds: i32 = what(ctx.tx.query_one("SELECT indoor.merge_clusters($1)", &[&input.id]).await, "indoor.merge_clusters")?.get(0);
        tracing::debug!("clusters merged in {rounds} rounds");
        let n_clusters = clusters.values().collect::<HashSet<_>>().len();
        ctx.stats.record(merge_key, t.elapsed().as_secs_f64(), walk.len() as u64, n_clusters as u64);
        ctx.art.cuts = Some(cut_voxels);
        ctx.art.leaks = Some(leaks);
        Ok(None)
    }
}

