//! Glue of the `walkable` stage (§2.2.2, §5.2.1): what the walker stood on
//! along the trajectory, the voxels that held a moving object
//! ([`crate::walkable::dynamic_voxels`]), and the walkable floor grown from
//! the trajectory ([`crate::walkable::grow`]); stored as the walkable,
//! surface and dynamic columns of `indoor.voxel` and the surfaces of
//! `indoor.trajectory`.

use std::collections::HashMap;

use super::context::occupancy;
use super::{Counts, Ctx, ExtractError, StageDef};
use crate::config::Config;
use crate::params::ParamError;
use crate::stage::Stage;
use crate::walkable::{self, WalkableParams};

/// The `walkable` stage.
pub struct WalkableStage;

impl StageDef for WalkableStage {
    const STAGE: Stage = Stage::Walkable;
    type Params = WalkableParams;

    fn params(config: &Config) -> &WalkableParams {
        &config.walkable
    }

    fn validate(config: &Config) -> Result<(), ParamError> {
        config.walkable.validate()
    }

    async fn run(ctx: &mut Ctx<'_, '_>) -> Result<Option<Counts>, ExtractError> {
        let (input, config) = (ctx.input, ctx.config);
        let wp = &config.walkable;
        let grid = &input.grid;
        let dynamic = walkable::dynamic_voxels(grid, &input.voxels, &input.trajectory, wp);
        let occ = occupancy(input, &dynamic, config);
        let surfaces = walkable::classify_trajectory(&input.trajectory, wp);
        let seeds = walkable::seeds(grid, &occ, &input.trajectory, &surfaces, wp);
        let walk = walkable::grow(grid, &occ, &seeds, wp);
        if walk.is_empty() {
            return Err(ExtractError::Empty {
                stage: "walkable",
                message: format!(
                    "no floor found {:.1}–{:.1} m under the trajectory; is the trajectory in the cloud's coordinates?",
                    wp.seed.min, wp.seed.max
                ),
            });
        }
        // Stored for the later stages: the clusters come with the leaks stage.
        crate::db::extraction::write_walkable(ctx.tx, input.id, &walk, &HashMap::new(), &dynamic, &surfaces).await?;
        let counts = Counts::new(input.voxels.len(), walk.len());
        ctx.art.dynamic = Some(dynamic);
        ctx.art.occupancy = Some(occ);
        ctx.art.surfaces = Some(surfaces);
        ctx.art.walk = Some(walk);
        Ok(Some(counts))
    }
}
