//! Glue of the `storeys` stage (§4.3.2, §5.2.8): the storeys derived from
//! the floor heights of the spaces ([`crate::storeys::derive`]) into
//! `indoor.storey`, and every space, door, node and edge given its storey
//! (`indoor.assign_storeys`).

use super::{Counts, Ctx, ExtractError, StageDef};
use crate::config::Config;
use crate::params::ParamError;
use crate::stage::Stage;
use crate::storeys::StoreyParams;

/// The `storeys` stage.
pub struct StoreysStage;

impl StageDef for StoreysStage {
    const STAGE: Stage = Stage::Storeys;
    type Params = StoreyParams;

    fn params(config: &Config) -> &StoreyParams {
        &config.storeys
    }

    fn validate(config: &Config) -> Result<(), ParamError> {
        config.storeys.validate()
    }

    async fn run(ctx: &mut Ctx<'_, '_>) -> Result<Option<Counts>, ExtractError> {
        crate::storeys::db::assign(ctx.tx, ctx.id(), &ctx.config.storeys).await?;
        Ok(None)
    }
}
