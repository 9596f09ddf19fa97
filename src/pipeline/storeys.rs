//! Glue of the `storeys` stage (§4.3.2, §5.2.8): the storeys derived from
//! the floor heights of the spaces ([`crate::storeys::derive`]) into
//! `indoor.storey`, and every space, door, node and edge given its storey
//! (`indoor.assign_storeys`).

use tokio_postgres::GenericClient;

use super::{Counts, Ctx, ExtractError, StageDef};
use crate::config::Config;
use crate::db::io::storeys::{read, write};
use crate::db::{DbError, QueryContext};
use crate::params::ParamError;
use crate::stage::Stage;
use crate::storeys::{Floor, Storey, StoreyParams, derive};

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
        assign(ctx.tx, ctx.id(), &ctx.config.storeys).await?;
        Ok(None)
    }
}

/// Derive and write the storeys of dataset `dataset_id` (replacing earlier
/// ones) and set the storey references of its rows. Runs after the spaces and
/// both graphs exist, inside the caller's transaction.
///
/// # Returns
/// The storeys, lowest first.
pub async fn assign<C: GenericClient>(client: &C, dataset_id: i32, params: &StoreyParams) -> Result<Vec<Storey>, DbError> {
    // The floor spaces: rooms, corridors and halls (stairs and ramps join storeys).
    let rows = client
        .query(
            "SELECT floor_z, coalesce(height_m, 0) FROM indoor.space WHERE dataset_id = $1 AND kind NOT IN ('stair', 'slope') ORDER BY id",
            &[&dataset_id],
        )
        .await
        .what("reading the floor heights of the spaces")?;
    let floors: Vec<Floor> = rows.iter().map(|r| Floor { z: r.get(0), height: r.get(1) }).collect();
    let storeys = derive(&floors, params);
    write(client, dataset_id, &storeys).await?;
    Ok(storeys)
}

/// The storeys of dataset `dataset_id` from `indoor.storey`; for a dataset
/// processed before storeys existed, derived from its `spaces` by the same
/// rule ([`derive()`], default parameters).
pub async fn read_or_derive<C: GenericClient>(client: &C, dataset_id: i32, spaces: &[crate::model::Space]) -> Result<Vec<Storey>, DbError> {
    let s = read(client, dataset_id).await?;
    if !s.is_empty() {
        return Ok(s);
    }
    Ok(derive(&crate::storeys::floors_of(spaces), &StoreyParams::default()))
}
