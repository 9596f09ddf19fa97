//! Glue of the `clusters` stage (§4.3.1): the walkable floor split into
//! components with the door voxels as barriers
//! ([`crate::clusters::clusters`]); stored as `indoor.stage_voxel` rows of
//! kind `component` for the leaks stage.

use std::collections::HashSet;

use super::{Counts, Ctx, ExtractError, StageDef, store};
use crate::config::Config;
use crate::params::ParamError;
use crate::stage::Stage;
use crate::walkable::WalkableParams;

/// The `clusters` stage.
pub struct ClustersStage;

impl StageDef for ClustersStage {
    const STAGE: Stage = Stage::Clusters;
    type Params = WalkableParams;

    fn params(config: &Config) -> &WalkableParams {
        &config.walkable
    }

    fn validate(config: &Config) -> Result<(), ParamError> {
        config.walkable.validate()
    }

    async fn run(ctx: &mut Ctx<'_, '_>) -> Result<Option<Counts>, ExtractError> {
        ctx.walk().await?;
        ctx.door_voxels().await?;
        let (walk, door_vox) = (ctx.art.walk.as_ref().expect("loaded"), ctx.art.door_voxels.as_ref().expect("loaded"));
        let components = crate::clusters::clusters(&ctx.input.grid, walk, door_vox, &ctx.config.walkable);
        store::write_stage_voxels(ctx.tx, ctx.id(), store::COMPONENT, store::valued(&components)).await?;
        let counts = Counts::new(walk.len(), components.values().collect::<HashSet<_>>().len());
        ctx.art.components = Some(components);
        Ok(Some(counts))
    }
}
