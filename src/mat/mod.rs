//! 3D medial axis transform and wall sheets (thesis §2.4.2, §4.1, §5.2.2, §6.1).
//!
//! Medial balls inside a wall that was scanned from both sides touch the
//! wall's two faces: they have a small, steady radius (half the wall's
//! thickness), a separation angle θ near π and horizontal normals, and they
//! grow into large medial sheets. Those **wall sheets** are what door
//! detection looks for (§4.2.2: a doorway is where the trajectory passes
//! under, or between, wall-sheet voxels).
//!
//! # Method
//! | step | module | what |
//! |---|---|---|
//! | 1 | [`thin`] | voxel-centroid thinning to `thin_to` ([`run`]; the pipeline thins while streaming and calls [`run_thinned`]) |
//! | 2 | [`normals`] | k-NN PCA normals, robust refit, projection onto the local plane |
//! | 3 | [`shrink`] | shrinking balls (Ma et al. 2012) along +n and −n, with a noise-band guard |
//! | 4 | [`sheets`] | region growing into medial sheets (Peters 2018, adapted for θ ≈ π) |
//! | 5 | [`filter`] | Table 5.2 on each sheet's wall part (per-point n_z, §6.1), area instead of a point count |
//! | 6 | [`wall_voxels`] | retained ball centres on the dataset's voxel grid |
//!
//! Steps 2–4 are what made wall sheets appear on σ = 1.5 cm hand-held noise
//! (the plain method gives ≈ 0.2 % wall balls, `/work/shared/FINDINGS.md`).
//!
//! # Measured (σ = 1.5 cm, defaults; `tests/offline/mat.rs`, `examples/mat_bench.rs`)
//! - `indoorload_sim::testscene::test_building` at 1500 pts/m² (346 k points): coverage
//!   0.79 of the both-sides wall cells, precision 0.999; median wall-sheet
//!   radius 0.0413 / 0.0516 / 0.1016 / 0.1513 m in the 0.08 / 0.10 / 0.20 /
//!   0.30 m walls (≤ 3.3 % from half the thickness); no wall ball in the
//!   slab between the storeys nor in the wall scanned from one side.
//! - `indoorload_sim::testscene::office` (two storeys, 1.6 M raw points → 714 k thinned →
//!   1.34 M balls): coverage 0.83, precision 1.000, 20.3 CPU seconds in all
//!   (≈ 10 s wall on two free cores); the shrinking balls are 65 % of it.
//!
//! # Output for the contract tables
//! `mat_point` ← [`MatOutput::balls`]: `centre`, `radius`, `theta`,
//! [`MedialBall::nz`], `sheet`, `is_wall`. `mat_sheet` ← [`MatOutput::sheets`]:
//! `id`, `stats.{n_points, median_radius, std_radius, median_theta,
//! median_nz, area_m2}`, `is_wall`. `dataset.stats.stages` ←
//! [`MatTimings::stages`].
//!
//! # Parameters
//! [`MatParams`]: `thin_to` plus one struct per step ([`NormalParams`],
//! [`ShrinkParams`], [`SheetParams`], [`FilterParams`]), each documenting
//! its defaults. In a `params.toml`:
//! ```toml
//! [mat]
//! thin_to = 0.05
//! [mat.filter]
//! min_area = 0.25
//! ```
//!
//! # Examples
//! ```
//! use indoorload::grid::Grid;
//! use indoorload::mat::{run, wall_voxels, MatParams};
//! use indoorload_sim::testscene::{test_building, ScanParams};
//! let (scene, _) = test_building();
//! let scan = scene.scan(&ScanParams { density: 600.0, ..ScanParams::default() });
//! let out = run(&scan.points, &MatParams::default()).unwrap();
//! let vox = wall_voxels(&out, &Grid::new([0.0; 3], 0.07));
//! let m = scene.wall_metrics(&scan, &vox, &Grid::new([0.0; 3], 0.07));
//! assert!(m.precision() > 0.9);
//! ```

pub mod filter;
pub mod normals;
pub mod sheets;
pub mod shrink;
pub mod thin;

pub use filter::FilterParams;
pub use normals::NormalParams;
pub use sheets::{Sheet, SheetParams, SheetStats};
pub use shrink::{MedialBall, ShrinkParams};

use crate::params::ParamError;
use crate::grid::{Grid, VoxelKey};
use crate::stage::{Stage, StageStat};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// The k-d tree used by every step (u32 items: at most 4 294 967 295 points).
pub(crate) type KdTree3 = kiddo::ImmutableKdTree<f64, 3>;

/// Parameters of the MAT stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MatParams {
    /// Cube edge of the voxel-centroid thinning of the cloud the MAT runs
    /// on, m ([`thin`]); 0 means a quarter of the dataset's voxel edge
    /// (`voxel.size / 4`, 0.0175 m at the default 7 cm voxels; see
    /// [`MatParams::thin_cell`]); negative values and values over 1 m are
    /// rejected. The pipeline thins once, while the points stream in
    /// ([`crate::voxel::CentroidAccumulator`], at ingest and when `process`
    /// reads the points back), so the raw cloud is never held in memory, and
    /// runs [`run_thinned`] on the result; [`run`] thins a cloud in memory.
    /// Default 0.05 m, measured with `examples/mat_bench.rs` on the
    /// synthetic two-storey office (1.6 M raw points, σ = 1.5 cm):
    ///
    /// | thin_to | points kept | coverage | precision | CPU s (whole run) |
    /// |---|---|---|---|---|
    /// | 0.04 | 897 k | 0.73 | 1.000 | 30.6 |
    /// | **0.05** | 714 k | **0.80** | 1.000 | 21.4 |
    /// | 0.06 | 477 k | 0.78 | 1.000 | 12.2 |
    /// | 0.07 | 348 k | 0.61 | 1.000 | 7.9 |
    ///
    /// (with `normals.k = 16`; at the default k = 12 and 5 cm: coverage 0.83,
    /// 20.3 CPU s). Finer cubes keep more noise (and cost more), coarser ones
    /// leave too few points across 8–10 cm walls; `/work/shared/FINDINGS.md`
    /// found no wall sheets at 3 cm.
    pub thin_to: f64,
    /// Normals and smoothing.
    pub normals: NormalParams,
    /// Shrinking balls.
    pub shrink: ShrinkParams,
    /// Sheet growing.
    pub sheets: SheetParams,
    /// Wall-sheet filter.
    pub filter: FilterParams,
}

impl Default for MatParams {
    fn default() -> Self {
        Self {
            thin_to: 0.05,
            normals: NormalParams::default(),
            shrink: ShrinkParams::default(),
            sheets: SheetParams::default(),
            filter: FilterParams::default(),
        }
    }
}

impl MatParams {
    /// The thinning cube edge on a grid of `voxel_size` metres: `thin_to`,
    /// or a quarter voxel when `thin_to` is 0.
    ///
    /// ```
    /// use indoorload::mat::MatParams;
    /// assert_eq!(MatParams::default().thin_cell(0.07), 0.05);
    /// assert_eq!(MatParams { thin_to: 0.0, ..MatParams::default() }.thin_cell(0.08), 0.02);
    /// ```
    pub fn thin_cell(&self, voxel_size: f64) -> f64 {
        if self.thin_to > 0.0 { self.thin_to } else { voxel_size / 4.0 }
    }

    /// Check every value.
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(self.thin_to.is_finite() && (0.0..=1.0).contains(&self.thin_to)) {
            return Err(ParamError::new("mat.thin_to", self.thin_to, "must be in [0, 1] m (0 = a quarter of voxel.size)"));
        }
        self.normals.validate()?;
        self.shrink.validate()?;
        self.sheets.validate()?;
        self.filter.validate()
    }
}

/// Seconds per step and sizes, for `indoor.dataset.stats`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MatTimings {
    /// Thinning (s).
    pub thin: f64,
    /// Normals and projection (s).
    pub normals: f64,
    /// Shrinking balls (s).
    pub shrink: f64,
    /// Sheet growing (s).
    pub sheets: f64,
    /// Sheet statistics and filter (s).
    pub filter: f64,
    /// Input points.
    pub input_points: usize,
    /// Points after thinning.
    pub thinned_points: usize,
    /// Medial balls.
    pub balls: usize,
    /// Sheets.
    pub sheets_n: usize,
    /// Wall sheets.
    pub wall_sheets: usize,
    /// Balls retained as wall points.
    pub wall_balls: usize,
}

impl MatTimings {
    /// Total seconds.
    pub fn total(&self) -> f64 {
        self.thin + self.normals + self.shrink + self.sheets + self.filter
    }

    /// The first three entries the `mat` stage records in
    /// `indoor.dataset.stats -> 'stages'` ([`Stage::stats_keys`]), by key:
    /// `normals` (thinning + normals: input points → surface points), `mat`
    /// (shrinking: surface points → balls), `sheets` (growing + filter: balls
    /// → wall sheets). The fourth, `wall_voxels`, the stage's glue times.
    pub fn stages(&self) -> [(&'static str, StageStat); 3] {
        let [normals, mat, sheets, ..] = Stage::Mat.stats_keys() else { unreachable!("the mat stage records four entries") };
        let stat = |seconds: f64, input: usize, output: usize| StageStat { seconds, input: input as u64, output: output as u64 };
        [
            (normals, stat(self.thin + self.normals, self.input_points, self.thinned_points)),
            (mat, stat(self.shrink, self.thinned_points, self.balls)),
            (sheets, stat(self.sheets + self.filter, self.balls, self.wall_sheets)),
        ]
    }
}

/// Result of [`run`].
#[derive(Debug, Clone, Default)]
pub struct MatOutput {
    /// Surface points after thinning and projection, local metres; the
    /// `point`/`touching` indices of the balls refer to these.
    pub points: Vec<[f64; 3]>,
    /// Medial balls, each with its sheet id and wall flag.
    pub balls: Vec<MedialBall>,
    /// Medial sheets; `sheets[i].id == i`. For `mat_sheet` write
    /// [`Sheet::stats`] (the whole sheet) and [`Sheet::is_wall`];
    /// [`Sheet::wall_part`] holds the statistics the wall decision was made on
    /// (the balls passing the per-point n_z test), worth extra columns.
    pub sheets: Vec<Sheet>,
    /// Timings and sizes.
    pub timings: MatTimings,
}

/// Why the MAT cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MatError {
    /// A parameter is out of range.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// An input coordinate is NaN or infinite.
    #[error("point {index} has a non-finite coordinate {point:?}")]
    NonFinite {
        /// Index of the point in the input slice.
        index: usize,
        /// Its coordinates.
        point: [f64; 3],
    },
    /// Too few points (after thinning) to fit planes.
    #[error("{got} points after thinning to {thin_to} m; the normals need at least {need} (mat.normals.k)")]
    TooFewPoints {
        /// Points after thinning.
        got: usize,
        /// Required.
        need: usize,
        /// The thinning used.
        thin_to: f64,
    },
    /// Ctrl-C or SIGTERM (crate::interrupt) stopped the stage.
    #[error("interrupted")]
    Interrupted,
    /// More points than the k-d tree indices can address.
    #[error("{got} points after thinning; at most {max} are supported (thin more: mat.thin_to)")]
    TooManyPoints {
        /// Points after thinning.
        got: usize,
        /// The limit.
        max: usize,
    },
}

/// Run the whole MAT stage on the raw cloud `points` (local metres,
/// relative to the dataset's grid origin), thinned here to cubes of
/// `params.thin_to` ([`thin::voxel_centroids`]). Without a voxel grid here,
/// a `thin_to` of 0 keeps every point (the pipeline resolves 0 to a quarter
/// voxel, [`MatParams::thin_cell`], and calls [`run_thinned`]).
///
/// # Errors
/// [`MatError`] for invalid parameters, non-finite coordinates, or a cloud
/// too small or too large.
pub fn run(points: &[[f64; 3]], params: &MatParams) -> Result<MatOutput, MatError> {
    run_on(points, params.thin_to, false, params)
}

/// Run the whole MAT stage on `points` already thinned to cubes of `cell`
/// (at most one point a cube: the pipeline's streaming thinning,
/// [`crate::voxel::CentroidAccumulator`]): they are not thinned again (it
/// would merge nothing), only put in the Morton order of their cubes
/// ([`thin::morton_order`]) that [`run`]'s thinning gives, which the ball
/// ids and the sheet growing follow.
///
/// # Errors
/// As [`run`].
pub fn run_thinned(points: &[[f64; 3]], cell: f64, params: &MatParams) -> Result<MatOutput, MatError> {
    run_on(points, cell, true, params)
}

fn run_on(points: &[[f64; 3]], cell: f64, thinned: bool, params: &MatParams) -> Result<MatOutput, MatError> {
    params.validate()?;
    if let Some(index) = points.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
        return Err(MatError::NonFinite { index, point: points[index] });
    }
    let mut t = MatTimings { input_points: points.len(), ..MatTimings::default() };

    let clock = Instant::now();
    let thinned = if thinned { thin::morton_order(points, cell) } else { thin::voxel_centroids(points, cell).points };
    t.thin = clock.elapsed().as_secs_f64();
    t.thinned_points = thinned.len();
    if thinned.len() < params.normals.k {
        return Err(MatError::TooFewPoints { got: thinned.len(), need: params.normals.k, thin_to: cell });
    }
    if thinned.len() > u32::MAX as usize {
        return Err(MatError::TooManyPoints { got: thinned.len(), max: u32::MAX as usize });
    }

    // Each step returns early once interrupted (crate::interrupt); say so here.
    let stop = || crate::interrupt::check().map_err(|_| MatError::Interrupted);
    stop()?;
    let clock = Instant::now();
    let surface = normals::estimate(&thinned, &params.normals);
    drop(thinned);
    stop()?;
    t.normals = clock.elapsed().as_secs_f64();

    let clock = Instant::now();
    let mut balls = shrink::shrink_all(&surface.points, &surface.normals, &params.shrink);
    t.shrink = clock.elapsed().as_secs_f64();
    t.balls = balls.len();
    stop()?;

    let clock = Instant::now();
    let n_sheets = sheets::grow(&mut balls, &surface.points, &params.sheets);
    t.sheets = clock.elapsed().as_secs_f64();
    t.sheets_n = n_sheets;
    stop()?;

    let clock = Instant::now();
    let sheets = filter::classify(&mut balls, n_sheets, params.sheets.area_cell, &params.filter);
    t.filter = clock.elapsed().as_secs_f64();
    t.wall_sheets = sheets.iter().filter(|s| s.is_wall).count();
    t.wall_balls = balls.iter().filter(|b| b.is_wall).count();

    Ok(MatOutput { points: surface.points, balls, sheets, timings: t })
}

/// The voxels (on `grid`) holding the centre of a retained wall-sheet ball,
/// sorted and without duplicates. Ball centres are local coordinates, hence
/// [`Grid::key_local`].
pub fn wall_voxels(out: &MatOutput, grid: &Grid) -> Vec<VoxelKey> {
    let mut v: Vec<VoxelKey> = out.balls.iter().filter(|b| b.is_wall).map(|b| grid.key_local(b.centre)).collect();
    v.sort_unstable();
    v.dedup();
    v
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn defaults_validate_and_round_trip_through_toml() {
        let p = MatParams::default();
        p.validate().unwrap();
        let text = toml::to_string(&p).unwrap();
        let back: MatParams = toml::from_str(&text).unwrap();
        assert_eq!(back, p);
        let e = toml::from_str::<MatParams>("[filter]\nmin_aera = 1.0\n").unwrap_err();
        assert!(e.to_string().contains("min_aera"), "{e}");
    }

    #[test]
    fn bad_input_is_named() {
        let e = run(&[[0.0, f64::NAN, 0.0]], &MatParams::default()).unwrap_err();
        assert!(matches!(e, MatError::NonFinite { index: 0, .. }), "{e}");
        let e = run(&[[0.0; 3]; 5], &MatParams::default()).unwrap_err();
        assert!(matches!(e, MatError::TooFewPoints { got: 1, .. }), "{e}");
        let e = run(&[[0.0; 3]; 5], &MatParams { thin_to: -1.0, ..MatParams::default() }).unwrap_err();
        assert!(matches!(e, MatError::Params(ParamError { ref param, .. }) if param == "mat.thin_to"), "{e}");
        assert!(e.to_string().contains("0 = a quarter of voxel.size"), "{e}");
    }

    #[test]
    fn thin_to_zero_is_a_quarter_voxel() {
        let zero = MatParams { thin_to: 0.0, ..MatParams::default() };
        zero.validate().unwrap();
        assert_eq!(zero.thin_cell(0.07), 0.07 / 4.0);
        assert_eq!(MatParams::default().thin_cell(0.07), 0.05);
        assert!(MatParams { thin_to: 1.5, ..MatParams::default() }.validate().is_err());
        assert!(MatParams { thin_to: f64::NAN, ..MatParams::default() }.validate().is_err());
    }

    #[test]
    fn run_thinned_is_run_on_a_cloud_thinned_before() {
        // Two walls' faces 0.2 m apart, 3 m x 2.5 m, points every 2 cm with a little jitter.
        let mut rng = crate::geom::SplitMix64::from_state(5);
        let mut raw = Vec::new();
        for x in 0..150 {
            for z in 0..125 {
                for y in [0.0, 0.2] {
                    raw.push([x as f64 * 0.02 + 0.004 * rng.uniform(), y + 0.002 * rng.uniform(), z as f64 * 0.02 + 0.004 * rng.uniform()]);
                }
            }
        }
        let p = MatParams::default();
        let direct = run(&raw, &p).unwrap();
        // Thinned first in another order (as the streaming accumulator's voxel-key order).
        let mut pre = thin::voxel_centroids(&raw, p.thin_to).points;
        pre.reverse();
        let after = run_thinned(&pre, p.thin_to, &p).unwrap();
        assert_eq!(after.points, direct.points);
        assert_eq!(after.balls, direct.balls);
        assert_eq!(after.timings.thinned_points, after.timings.input_points);
    }
}
