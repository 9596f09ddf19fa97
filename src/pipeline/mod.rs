//! The extraction: from a loaded dataset (voxels, trajectory, thinned cloud)
//! to wall sheets, doors, walkable voxels, spaces and both graphs, all
//! written inside the caller's one transaction so that a failed run leaves
//! the earlier result untouched.
//!
//! The registry ([`run`]) drives the stages of [`Stage::ALL`] in order:
//! it checks every stage's parameters before any runs, stops when
//! interrupted, logs, times and records each stage, and names the stage an
//! error happened in. `process --from STAGE` starts at STAGE itself: a stage
//! reads what it needs from the [`Ctx`], which keeps what this run made and
//! reads the rest back from what the earlier stages stored
//! ([`context`], [`store`]).
//!
//! One file here per stage, named after it, is that stage's glue: what it
//! reads, which compute of its module it calls, what it stores. The glue sits
//! here and not in the stage's own module because it reads the whole
//! [`Config`] and the database, which themselves use the stage modules'
//! types: kept apart, the compute modules never touch the database and the
//! module graph has no cycle.
//!
//! | stage | compute | SQL |
//! |---|---|---|
//! | [`mat`] | [`crate::mat::run_thinned`] | COPY into `mat_point`, `mat_sheet`, `wall_voxel` |
//! | [`walkable`] | [`crate::walkable`]: trajectory surfaces, moving objects, growth | |
//! | [`doors`] | [`crate::doors`]: passages, fallback, measuring, merging | `indoor.door_candidates`, `indoor.mark_door_voxels` |
//! | [`clusters`] | [`crate::clusters`] | |
//! | [`leaks`] | [`crate::leaks`], [`crate::leaks::lintels`] | `indoor.merge_clusters` |
//! | [`spaces`] | [`crate::spaces`]: α-shapes, partition, interior points | `indoor.assign_door_spaces` |
//! | [`graph`] | [`crate::graph`]: stair ends | `indoor.build_connectivity`, `indoor.mark_transition_spaces` |
//! | [`subspace`] | [`crate::subspace`]: navigation graph | |
//! | [`storeys`] | [`crate::storeys`] | `indoor.assign_storeys` |

pub mod clusters;
pub mod context;
pub mod doors;
pub mod graph;
pub mod leaks;
pub mod mat;
pub mod spaces;
pub mod store;
pub mod storeys;
pub mod subspace;
pub mod walkable;

use std::time::Instant;

use tokio_postgres::Transaction;

use crate::config::Config;
use crate::db::QueryContext;
use crate::params::ParamError;

pub use crate::db::read::ExtractionInput as Input;
pub use crate::error::ExtractError;
pub use crate::model::SpaceOut;
pub use crate::stage::{RunStats, Stage, StageStat, peak_rss_bytes};
pub use context::{Ctx, Summary};
pub use store::clear_from;

/// Items in and out of a stage run, recorded under its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Counts {
    /// Items in (voxels, candidates, spaces…).
    pub input: u64,
    /// Items out.
    pub output: u64,
}

impl Counts {
    /// `input` in, `output` out.
    pub fn new(input: usize, output: usize) -> Self {
        Self { input: input as u64, output: output as u64 }
    }
}

/// One stage of the extraction, as the registry runs it.
#[allow(async_fn_in_trait)] // run statically by [`run`], never as a trait object or across threads
pub trait StageDef {
    /// Which stage: name, order, thesis section, stats keys.
    const STAGE: Stage;
    /// Its parameters.
    type Params: std::fmt::Debug;
    /// Its parameters in the run's configuration.
    fn params(config: &Config) -> &Self::Params;
    /// Check its parameters before any stage runs.
    fn validate(config: &Config) -> Result<(), ParamError>;
    /// Run it on `ctx`: read its inputs from there, store what later stages
    /// need, leave its artefacts there. Returns the counts to record under
    /// the stage's name, or `None` when it records its own stats keys.
    async fn run(ctx: &mut Ctx<'_, '_>) -> Result<Option<Counts>, ExtractError>;
}

/// Check the parameters of every stage from `from` on.
pub fn validate(config: &Config, from: Stage) -> Result<(), ParamError> {
    for s in Stage::ALL.into_iter().filter(|s| *s >= from) {
        match s {
            Stage::Mat => mat::MatStage::validate(config),
            Stage::Walkable => walkable::WalkableStage::validate(config),
            Stage::Doors => doors::DoorsStage::validate(config),
            Stage::Clusters => clusters::ClustersStage::validate(config),
            Stage::Leaks => leaks::LeaksStage::validate(config),
            Stage::Spaces => spaces::SpacesStage::validate(config),
            Stage::Graph => graph::GraphStage::validate(config),
            Stage::Subspace => subspace::SubspaceStage::validate(config),
            Stage::Storeys => storeys::StoreysStage::validate(config),
        }?;
    }
    Ok(())
}

/// Run one stage on `ctx`.
async fn dispatch(s: Stage, ctx: &mut Ctx<'_, '_>) -> Result<Option<Counts>, ExtractError> {
    match s {
        Stage::Mat => mat::MatStage::run(ctx).await,
        Stage::Walkable => walkable::WalkableStage::run(ctx).await,
        Stage::Doors => doors::DoorsStage::run(ctx).await,
        Stage::Clusters => clusters::ClustersStage::run(ctx).await,
        Stage::Leaks => leaks::LeaksStage::run(ctx).await,
        Stage::Spaces => spaces::SpacesStage::run(ctx).await,
        Stage::Graph => graph::GraphStage::run(ctx).await,
        Stage::Subspace => subspace::SubspaceStage::run(ctx).await,
        Stage::Storeys => storeys::StoreysStage::run(ctx).await,
    }
}

/// Stop before `stage` when interrupted.
fn check_interrupt(stage: &'static str) -> Result<(), ExtractError> {
    crate::interrupt::check().map_err(|_| ExtractError::Interrupted { stage })
}

/// Run the extraction's stages from `from` on, in [`Stage::ALL`] order,
/// writing into `tx` (what the stages before `from` stored is read back).
/// An error names the stage it happened in.
pub async fn run(tx: &Transaction<'_>, input: &Input, config: &Config, from: Stage, stats: &mut RunStats) -> crate::error::Result<Summary> {
    validate(config, from)?;
    let mut ctx = Ctx::new(tx, input, config, stats);
    for s in Stage::ALL.into_iter().filter(|s| *s >= from) {
        let stage_error = |source| crate::error::Error::Stage { stage: s, source };
        check_interrupt(s.name()).map_err(stage_error)?;
        tracing::debug!("stage {} ({})", s.name(), s.thesis());
        let t = Instant::now();
        if let Some(c) = dispatch(s, &mut ctx).await.map_err(stage_error)? {
            ctx.stats.record(s.name(), t.elapsed().as_secs_f64(), c.input, c.output);
        }
    }
    let last = *Stage::ALL.last().expect("stages");
    summarise(&mut ctx, from).await.map_err(|source| crate::error::Error::Stage { stage: last, source })?;
    Ok(ctx.summary)
}

/// The summary's counts of what the stages before `from` stored, and of both graphs.
async fn summarise(ctx: &mut Ctx<'_, '_>, from: Stage) -> Result<(), ExtractError> {
    let (tx, id) = (ctx.tx, ctx.id());
    if from > Stage::Mat {
        ctx.summary.wall_voxels = crate::db::read::count_rows(tx, "wall_voxel", id).await?;
    }
    if from > Stage::Doors {
        ctx.summary.doors = crate::db::read::count_rows(tx, "door", id).await?;
    }
    if from > Stage::Spaces {
        ctx.summary.spaces = crate::db::read::count_rows(tx, "space", id).await?;
    }
    let counts = tx
        .query_one(
            "SELECT (SELECT count(*) FROM indoor.node WHERE dataset_id = $1), (SELECT count(*) FROM indoor.edge WHERE dataset_id = $1)",
            &[&id],
        )
        .await
        .what("counting")?;
    ctx.summary.nodes = counts.get::<_, i64>(0) as usize;
    ctx.summary.edges = counts.get::<_, i64>(1) as usize;
    Ok(())
}

/// A query's error, named.
pub(crate) fn what<T>(r: Result<T, tokio_postgres::Error>, w: &str) -> Result<T, ExtractError> {
    r.what(w).map_err(ExtractError::from)
}
