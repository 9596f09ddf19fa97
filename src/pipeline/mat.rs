//! Glue of the `mat` stage (§2.4.2, §4.1, §5.2.2): normals, shrinking balls,
//! medial sheets and wall sheets of the thinned cloud
//! ([`crate::mat::run_thinned`]), their voxels ([`crate::mat::wall_voxels`]),
//! written to `mat_point`, `mat_sheet` and `wall_voxel`.

use std::collections::HashSet;
use std::time::Instant;

use super::{Counts, Ctx, ExtractError, StageDef, check_interrupt};
use crate::config::Config;
use crate::grid::Grid;
use crate::mat::{self, MatParams};
use crate::params::ParamError;
use crate::stage::Stage;

/// Fewer thinned points than this is no scan of a building (thousands are).
const MIN_THINNED_POINTS: usize = 100;

/// The `mat` stage.
pub struct MatStage;

impl StageDef for MatStage {
    const STAGE: Stage = Stage::Mat;
    type Params = MatParams;

    fn params(config: &Config) -> &MatParams {
        &config.mat
    }

    fn validate(config: &Config) -> Result<(), ParamError> {
        config.mat.validate()
    }

    async fn run(ctx: &mut Ctx<'_, '_>) -> Result<Option<Counts>, ExtractError> {
        let t = Instant::now();
        let input = ctx.input;
        if input.thinned.len() < MIN_THINNED_POINTS {
            return Err(ExtractError::Empty { stage: "mat", message: format!("{} points in the thinned cloud; a scan needs thousands", input.thinned.len()) });
        }
        // Thinned while streaming (ingest, db::io::read::extraction_input): not thinned again.
        let out = mat::run_thinned(&input.thinned, input.thin_cell, &ctx.config.mat)?;
        let local = Grid::new([0.0; 3], input.grid.size);
        let wv = mat::wall_voxels(&out, &local);
        crate::db::extraction::write_mat(ctx.tx, input, &out, &wv, || check_interrupt("mat")).await?;
        let tm = &out.timings;
        for (key, s) in tm.stages() {
            ctx.stats.record(key, s.seconds, s.input, s.output);
        }
        let [.., wall_key] = Stage::Mat.stats_keys() else { unreachable!("the mat stage records four entries") };
        ctx.stats.record(wall_key, t.elapsed().as_secs_f64() - tm.total(), tm.wall_balls as u64, wv.len() as u64);
        let wall: HashSet<_> = wv.into_iter().collect();
        ctx.summary.wall_voxels = wall.len();
        ctx.art.wall = Some(wall);
        Ok(None)
    }
}
