//! Glue of the `subspace` stage (§4.4): the doors and stair ends read back,
//! the navigation graph built by [`crate::subspace::graph::navigation_graph`]
//! (node and edge ids documented there), written as `graph = 'navigation'`
//! rows of `indoor.node` / `indoor.edge`
//! ([`crate::db::io::extraction::write_navigation`]).

use tokio_postgres::Transaction;

use super::{Counts, Ctx, ExtractError, Input, StageDef};
use crate::config::Config;
use crate::params::ParamError;
use crate::stage::Stage;
use crate::subspace::SubspaceParams;
use crate::db::{extraction, read};
use crate::model::SpaceOut;
use crate::subspace::graph::{AccessLimits, DoorFrame, navigation_graph};

/// The `subspace` stage.
pub struct SubspaceStage;

impl StageDef for SubspaceStage {
    const STAGE: Stage = Stage::Subspace;
    type Params = SubspaceParams;

    fn params(config: &Config) -> &SubspaceParams {
        &config.subspace
    }

    fn validate(config: &Config) -> Result<(), ParamError> {
        config.subspace.validate()
    }

    async fn run(ctx: &mut Ctx<'_, '_>) -> Result<Option<Counts>, ExtractError> {
        ctx.spaces().await?;
        let spaces = ctx.art.spaces.as_deref().expect("loaded");
        let (_, ne) = build_navigation(ctx.tx, ctx.input, ctx.config, spaces).await?;
        Ok(Some(Counts::new(spaces.len(), ne)))
    }
}

/// Build and write the navigation graph; returns (nodes, edges).
pub async fn build_navigation(tx: &Transaction<'_>, input: &Input, config: &Config, spaces: &[SpaceOut]) -> Result<(usize, usize), ExtractError> {
    let doors = read::doors(tx, input.id).await?;
    let ends = read::navigation_stair_ends(tx, input.id).await?;
    let limits = AccessLimits {
        min_width: config.access.min_door_width,
        min_height: config.access.min_door_height,
        max_gradient: config.access.max_ramp_gradient,
    };
    // The frames indoor.mark_door_voxels marked (the doors stage).
    let frame = DoorFrame { depth: config.doors.frame.depth, margin: config.doors.frame.margin };
    let g = navigation_graph(spaces, &doors, &ends, input.grid.origin, limits, frame, &config.subspace);
    extraction::write_navigation(tx, input, &g).await?;
    Ok((g.nodes.len(), g.edges.len()))
}
