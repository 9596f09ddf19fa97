//! What the stages of one run share: the loaded dataset, the parameters,
//! the transaction, the stats, and the typed artefacts one stage hands to
//! the next.
//!
//! Each artefact is kept in memory when the stage that makes it ran in this
//! run, and read back from what that stage stored otherwise, so that
//! `process --from STAGE` starts at STAGE itself ([`crate::pipeline::run`]):
//!
//! | artefact | made by | stored in |
//! |---|---|---|
//! | wall-sheet voxels | `mat` | `indoor.wall_voxel` |
//! | moving-object voxels | `walkable` | `indoor.voxel.dynamic` |
//! | trajectory surfaces | `walkable` | `indoor.trajectory.surface` |
//! | walkable floor | `walkable` | `indoor.voxel.walkable`, `.surface` |
//! | occupancy | rebuilt from the voxels without the moving-object ones | |
//! | door lines | `doors` | `indoor.door` |
//! | door voxels | `doors` (SQL) | `indoor.voxel.in_door` |
//! | walkable components | `clusters` | `indoor.stage_voxel` kind `component` |
//! | cut voxels | `leaks` | `indoor.stage_voxel` kind `leak_cut` |
//! | leak report | `leaks` | `indoor.dataset.stats -> 'leaks'` |
//! | spaces | `spaces` | `indoor.space` |

use std::collections::{HashMap, HashSet};

use tokio_postgres::Transaction;

use crate::config::Config;
use crate::db::read::ExtractionInput;
use crate::error::ExtractError;
use crate::grid::VoxelKey;
use crate::model::SpaceOut;
use crate::stage::RunStats;
use crate::leaks::LeakReport;
use crate::model::DoorLine;
use crate::walkable::{self, Occupancy, Surface, Walkable};

use super::store;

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

/// One run's shared state ([`crate::pipeline::StageDef::run`] gets it).
pub struct Ctx<'a, 't> {
    /// The transaction every stage writes in (a failed run leaves the earlier result).
    pub tx: &'a Transaction<'t>,
    /// The loaded dataset.
    pub input: &'a ExtractionInput,
    /// Every parameter of the run.
    pub config: &'a Config,
    /// Stage timings and sizes.
    pub stats: &'a mut RunStats,
    /// Counts for the summary.
    pub summary: Summary,
    pub(super) art: Artefacts,
}

/// The artefacts of this run so far (`None`: not made or read yet).
#[derive(Default)]
pub(super) struct Artefacts {
    pub wall: Option<HashSet<VoxelKey>>,
    pub dynamic: Option<HashSet<VoxelKey>>,
    pub surfaces: Option<Vec<Surface>>,
    pub occupancy: Option<Occupancy>,
    pub walk: Option<Walkable>,
    pub door_lines: Option<Vec<DoorLine>>,
    pub door_voxels: Option<HashSet<VoxelKey>>,
    pub components: Option<HashMap<VoxelKey, i32>>,
    pub cuts: Option<HashSet<VoxelKey>>,
    pub leaks: Option<LeakReport>,
    pub spaces: Option<Vec<SpaceOut>>,
}

impl<'a, 't> Ctx<'a, 't> {
    /// A run on `input` with nothing made yet.
    pub fn new(tx: &'a Transaction<'t>, input: &'a ExtractionInput, config: &'a Config, stats: &'a mut RunStats) -> Self {
        Self { tx, input, config, stats, summary: Summary::default(), art: Artefacts::default() }
    }

    /// The dataset id.
    pub fn id(&self) -> i32 {
        self.input.id
    }

    /// The wall-sheet voxels (stage `mat`).
    pub async fn wall(&mut self) -> Result<&HashSet<VoxelKey>, ExtractError> {
        if self.art.wall.is_none() {
            let keys = crate::db::read::wall_voxel_keys(self.tx, self.id()).await?;
            self.art.wall = Some(keys.into_iter().collect());
        }
        Ok(self.art.wall.as_ref().expect("loaded"))
    }

    /// The voxels that held a moving object (stage `walkable`).
    pub async fn dynamic(&mut self) -> Result<&HashSet<VoxelKey>, ExtractError> {
        if self.art.dynamic.is_none() {
            self.art.dynamic = Some(crate::db::read::flagged_voxel_keys(self.tx, self.id(), "dynamic").await?.into_iter().collect());
        }
        Ok(self.art.dynamic.as_ref().expect("loaded"))
    }

    /// What the walker stood on at each trajectory sample (stage `walkable`).
    pub async fn surfaces(&mut self) -> Result<&[Surface], ExtractError> {
        if self.art.surfaces.is_none() {
            let Some(s) = store::read_trajectory_surfaces(self.tx, self.id()).await? else {
                return Err(ExtractError::Empty { stage: "walkable", message: "the trajectory has no surfaces stored; run `process --from walkable`".into() });
            };
            self.art.surfaces = Some(s);
        }
        Ok(self.art.surfaces.as_deref().expect("loaded"))
    }

    /// The occupied voxels without the moving-object ones, with the voxels
    /// seen from below marked as no floor ([`occupancy`]).
    pub async fn occupancy(&mut self) -> Result<&Occupancy, ExtractError> {
        if self.art.occupancy.is_none() {
            self.dynamic().await?;
            let occ = occupancy(self.input, self.art.dynamic.as_ref().expect("loaded"), self.config);
            self.art.occupancy = Some(occ);
        }
        Ok(self.art.occupancy.as_ref().expect("built"))
    }

    /// The walkable floor and its surfaces (stage `walkable`).
    pub async fn walk(&mut self) -> Result<&Walkable, ExtractError> {
        if self.art.walk.is_none() {
            self.art.walk = Some(store::read_walkable(self.tx, self.id()).await?);
        }
        Ok(self.art.walk.as_ref().expect("loaded"))
    }

    /// The doors found, as lines on the plan (stage `doors`).
    pub async fn door_lines(&mut self) -> Result<&[DoorLine], ExtractError> {
        if self.art.door_lines.is_none() {
            self.art.door_lines = Some(store::read_door_lines(self.tx, self.id()).await?);
        }
        Ok(self.art.door_lines.as_deref().expect("loaded"))
    }

    /// The voxels in door frames (stage `doors`, `indoor.mark_door_voxels`).
    pub async fn door_voxels(&mut self) -> Result<&HashSet<VoxelKey>, ExtractError> {
        if self.art.door_voxels.is_none() {
            let keys = crate::db::read::flagged_voxel_keys(self.tx, self.id(), "in_door").await?;
            self.art.door_voxels = Some(keys.into_iter().collect());
        }
        Ok(self.art.door_voxels.as_ref().expect("loaded"))
    }

    /// The walkable components with door voxels as barriers (stage `clusters`).
    pub async fn components(&mut self) -> Result<&HashMap<VoxelKey, i32>, ExtractError> {
        if self.art.components.is_none() {
            self.art.components = Some(store::read_stage_voxels(self.tx, self.id(), store::COMPONENT).await?);
        }
        Ok(self.art.components.as_ref().expect("loaded"))
    }

    /// The walkable voxels the leak cutting took out of every space (stage `leaks`).
    pub async fn cuts(&mut self) -> Result<&HashSet<VoxelKey>, ExtractError> {
        if self.art.cuts.is_none() {
            let cut = store::read_stage_voxels(self.tx, self.id(), store::LEAK_CUT).await?;
            self.art.cuts = Some(cut.into_keys().collect());
        }
        Ok(self.art.cuts.as_ref().expect("loaded"))
    }

    /// What the leak cutting did (stage `leaks`; the report a stored run recorded).
    pub async fn leaks(&mut self) -> Result<&mut LeakReport, ExtractError> {
        if self.art.leaks.is_none() {
            self.art.leaks = Some(store::read_leak_report(self.tx, self.id()).await?);
        }
        Ok(self.art.leaks.as_mut().expect("loaded"))
    }

    /// The spaces (stage `spaces`).
    pub async fn spaces(&mut self) -> Result<&[SpaceOut], ExtractError> {
        if self.art.spaces.is_none() {
            self.art.spaces = Some(crate::db::read::extraction_spaces(self.tx, self.id()).await?);
        }
        Ok(self.art.spaces.as_deref().expect("loaded"))
    }
}

/// The occupancy the walkable floor grows in: the occupied voxels of
/// `input` without the moving-object voxels `dynamic` (§5.2.1), with the
/// voxels seen from below marked as no floor. A pure function of what the
/// load and the walkable stage stored, so a later stage rebuilds it.
pub fn occupancy(input: &ExtractionInput, dynamic: &HashSet<VoxelKey>, config: &Config) -> Occupancy {
    let grid = &input.grid;
    Occupancy::new(input.voxels.iter().map(|(k, _)| *k).filter(|k| !dynamic.contains(k)).collect(), grid, &config.walkable)
        .with_not_floor(walkable::seen_from_below(grid, &input.voxels, &input.trajectory))
}
