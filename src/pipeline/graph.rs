//! Glue of the `graph` stage (§4.3.2, §4.4.2): the stair ends along the
//! trajectory ([`crate::graph::stair_ends`]) into `indoor.stair_end`, the
//! connectivity graph (`indoor.build_connectivity`), and the landings and
//! vestibules marked as transition spaces (`indoor.mark_transition_spaces`).

use super::{Counts, Ctx, ExtractError, StageDef, what};
use crate::config::{AccessParams, Config};
use crate::params::ParamError;
use crate::stage::Stage;

/// The `graph` stage.
pub struct GraphStage;

impl StageDef for GraphStage {
    const STAGE: Stage = Stage::Graph;
    type Params = AccessParams;

    fn params(config: &Config) -> &AccessParams {
        &config.access
    }

    fn validate(config: &Config) -> Result<(), ParamError> {
        config.access.validate()
    }

    async fn run(ctx: &mut Ctx<'_, '_>) -> Result<Option<Counts>, ExtractError> {
        let (input, config, id) = (ctx.input, ctx.config, ctx.id());
        ctx.occupancy().await?;
        ctx.surfaces().await?;
        let (occ, surfaces) = (ctx.art.occupancy.as_ref().expect("loaded"), ctx.art.surfaces.as_deref().expect("loaded"));
        let ends = crate::graph::stair_ends(&input.grid, occ, &input.trajectory, surfaces, &config.walkable);
        crate::db::extraction::write_stair_ends(ctx.tx, input, &ends).await?;
        let a = &config.access;
        let n: i32 = what(
            ctx.tx
                .query_one("SELECT indoor.build_connectivity($1, $2, $3, $4)", &[&id, &a.min_door_width, &a.min_door_height, &a.max_ramp_gradient])
                .await,
            "indoor.build_connectivity",
        )?
        .get(0);
        // Landings and vestibules become TransitionSpaces (they need the stair ends and doors).
        what(
            ctx.tx.query_one("SELECT indoor.mark_transition_spaces($1, $2)", &[&id, &config.spaces.vestibule_max_area]).await,
            "indoor.mark_transition_spaces",
        )?;
        let n_in = crate::db::read::count_rows(ctx.tx, "space", id).await? + crate::db::read::count_rows(ctx.tx, "door", id).await?;
        Ok(Some(Counts::new(n_in, n as usize)))
    }
}
