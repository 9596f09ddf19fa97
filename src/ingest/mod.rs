//! Streaming ingest: LAS/LAZ points and the trajectory into PostGIS, voxelised
//! on the way (thesis §2.2.1), invisible until complete (see [`crate::db::lifecycle::dataset`]).
//!
//! # Data flow
//! A blocking worker thread reads the cloud in batches and groups the points
//! into pgpointcloud patches ([`patches`]: one 1 m cube, up to 2000 points,
//! each patch's WKB written by [`crate::db::codec::pcpatch`]); a second thread gets
//! every batch too and voxelises it (the voxel map's random access was most
//! of one core). The encoded COPY chunks (whole rows of `indoor.point_patch`)
//! go to two database connections in turn. After the last point the voxels
//! go in two halves over those two connections, the trajectory over a third,
//! and the index builds are shared out over all three. Memory: up to three
//! batch buffers, the open patches, a few 1 MiB chunks in flight, and the
//! voxel map (independent of the number of points).

pub mod georef;
pub mod las;
pub mod memory;
pub mod patches;
pub mod trajectory;

use bytes::Bytes;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;
use tokio::sync::mpsc;
use tokio_postgres::Client;

use crate::config::Config;
use crate::db::copy::{CopyWriter, copy_chunks};
use crate::db::pcpatch::PatchFormat;
use crate::db::points;
use crate::db::dataset::{self, NewDataset, RAW};
use crate::db::{self, DbError, QueryContext};
use crate::grid::{Grid, VoxelKey};
use crate::stage::RunStats;
use crate::progress::Progress;
use crate::voxel::{CentroidAccumulator, TrajectoryVoxel, VoxelAccumulator, VoxelStat, voxelise_trajectory};
use las::{Batch, CloudInfo, CloudReader, LasError};
use patches::PatchWriter;
use trajectory::{Sample, TrajectoryError};

/// Session setting for the index builds after a load (sorting 20 M keys in
/// 64 MB, the default, spills to disk).
const INDEX_SESSION: &str = "SET maintenance_work_mem = '256MB'";

/// Points per batch read from the file.
const BATCH_POINTS: u64 = 1 << 18;
/// Batches read ahead of the voxel thread.
const BATCHES_QUEUED: usize = 1;
/// Encoded COPY chunks that may wait per connection.
const CHUNKS_IN_FLIGHT: usize = 4;

/// What to load.
#[derive(Debug, Clone)]
pub struct IngestRequest {
    /// LAS/LAZ file.
    pub cloud: PathBuf,
    /// Trajectory file (optional with `load_only`).
    pub trajectory: Option<PathBuf>,
    /// Dataset name.
    pub dataset: String,
    /// CRS; default: from the file's CRS VLRs, else a local engineering CRS.
    pub srid: Option<i32>,
    /// Load and voxelise only; no extraction.
    pub load_only: bool,
    /// Do not require point and trajectory times to overlap.
    pub ignore_time: bool,
    /// Every parameter.
    pub config: Config,
    /// Cube edge of the thinned copy of the cloud kept in memory for the MAT
    /// ([`crate::mat::MatParams::thin_cell`]; `None`: keep none).
    pub thin_to: Option<f64>,
    /// Georeferencing applied to points and trajectory as they are read.
    pub transform: Option<georef::Georef>,
    /// Refuse before loading when the peak memory estimate ([`memory`]) is
    /// above this many bytes (None: the machine's available memory, when known).
    pub max_memory: Option<u64>,
    /// What the dataset records as its sources, when `cloud` and
    /// `trajectory` were made from them (a scan made from stations): cloud, trajectory.
    pub sources: Option<(String, String)>,
}

/// An ingest that cannot proceed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IngestError {
    /// The cloud file.
    #[error(transparent)]
    Las(#[from] LasError),
    /// The trajectory file.
    #[error(transparent)]
    Trajectory(#[from] TrajectoryError),
    /// The database.
    #[error(transparent)]
    Db(#[from] DbError),
    /// A run with extraction needs a trajectory.
    #[error("--trajectory is required unless --load-only is given (doors and walkable space are found from the walk)")]
    NoTrajectory,
    /// The trajectory has no sample for longer than [`MAX_TRAJECTORY_GAP_S`] while the scanner recorded.
    #[error("trajectory {traj:?} has no sample from {from:.3} to {to:.3} s ({gap:.1} s, more than {max} s) inside the points' GPS times {cloud_min:.3}..{cloud_max:.3} s: the scanner's pose over that time is unknown; export the trajectory without the gap (or use --ignore-time to load anyway)")]
    TrajectoryGap {
        /// Trajectory file.
        traj: PathBuf,
        /// Time of the sample before the gap.
        from: f64,
        /// Time of the sample after it.
        to: f64,
        /// Its length, s.
        gap: f64,
        /// The longest gap allowed, s.
        max: f64,
        /// Earliest point time.
        cloud_min: f64,
        /// Latest point time.
        cloud_max: f64,
    },
    /// The trajectory begins well after the first point or ends well before the last one.
    #[error("trajectory {traj:?} spans {traj_min:.3}..{traj_max:.3} s but the points' GPS times span {cloud_min:.3}..{cloud_max:.3} s: {uncovered:.1} s ({share:.0} %) of the scan has no trajectory (more than {max} s at its start or end); give the whole trajectory (or use --ignore-time to load anyway)")]
    PartialCoverage {
        /// Trajectory file.
        traj: PathBuf,
        /// First trajectory time.
        traj_min: f64,
        /// Last trajectory time.
        traj_max: f64,
        /// Earliest point time.
        cloud_min: f64,
        /// Latest point time.
        cloud_max: f64,
        /// Seconds of the points' time span outside the trajectory's.
        uncovered: f64,
        /// The same as a percentage of the points' time span.
        share: f64,
        /// The most allowed at either end, s.
        max: f64,
    },
    /// Point and trajectory times do not overlap.
    #[error("no time overlap: the points' GPS times span {cloud_min:.3}..{cloud_max:.3} s but the trajectory {traj:?} spans {traj_min:.3}..{traj_max:.3} s; they must share one clock (use --ignore-time to load anyway)")]
    NoTimeOverlap {
        /// Earliest point time.
        cloud_min: f64,
        /// Latest point time.
        cloud_max: f64,
        /// Trajectory file.
        traj: PathBuf,
        /// First trajectory time.
        traj_min: f64,
        /// Last trajectory time.
        traj_max: f64,
    },
    /// The cloud has no points but extraction was asked for.
    #[error("{path}: the cloud has no points; nothing to extract (use --load-only to register it anyway)")]
    EmptyCloud {
        /// The file.
        path: PathBuf,
    },
    /// The file's CRS is of a kind that cannot be used as it is.
    #[error("{path}: the file's CRS is {why}; indoorload needs a projected CRS in metres: give --srid N (the EPSG code of the coordinates' projected CRS) or reproject the cloud (e.g. `pdal translate … --filters.reprojection.out_srs=EPSG:N`)")]
    UnusableCrs {
        /// The file.
        path: PathBuf,
        /// What kind of CRS it is.
        why: String,
    },
    /// The estimated peak memory is above the limit.
    #[error("{path}: the estimated peak memory is {estimate_mib} MiB ({voxels} voxels expected from the {area_m2:.0} m² × {storeys} storey(s) of the header bounds at {voxel_size} m, {n_points} points), above the limit of {limit_mib} MiB ({limit_from}); raise --max-memory, use a larger --voxel-size, or split the scan")]
    TooMuchMemory {
        /// The file.
        path: PathBuf,
        /// Estimate, MiB.
        estimate_mib: u64,
        /// The limit, MiB.
        limit_mib: u64,
        /// Where the limit comes from.
        limit_from: String,
        /// Voxels expected.
        voxels: u64,
        /// Footprint of the bounds.
        area_m2: f64,
        /// Storeys of the bounds.
        storeys: u64,
        /// Voxel size.
        voxel_size: f64,
        /// Points in the file.
        n_points: u64,
    },
    /// The CRS named in the file cannot be used.
    #[error("{path}: the file's CRS is EPSG:{srid}, which {message}; give --srid to override")]
    FileCrs {
        /// The file.
        path: PathBuf,
        /// The EPSG code found.
        srid: i32,
        /// Why it cannot be used.
        message: String,
    },
    /// The header's bounds are not finite numbers (a NaN minimum would put every point in one voxel).
    #[error("{path}: the header's bounds are not usable (min {min:?}, max {max:?}): every bound must be a finite number and min ≤ max; repair the header (e.g. `pdal translate` or `las2las -repair_bb`)")]
    BadBounds {
        /// The file.
        path: PathBuf,
        /// Header minimum.
        min: [f64; 3],
        /// Header maximum.
        max: [f64; 3],
    },
    /// A trajectory sample lies far outside the cloud (another frame or CRS, or a stray sample).
    #[error("{traj}: trajectory sample {seq} (t = {t:.3} s) at ({x:.3}, {y:.3}, {z:.3}) lies {distance:.1} m outside the cloud's bounds {min:?}..{max:?} (at most {margin} m allowed): {why}")]
    TrajectoryOutside {
        /// Trajectory file.
        traj: PathBuf,
        /// Sample index (0-based).
        seq: usize,
        /// Its time.
        t: f64,
        /// Its position.
        x: f64,
        /// y.
        y: f64,
        /// z.
        z: f64,
        /// How far outside, m.
        distance: f64,
        /// The cloud's minimum.
        min: [f64; 3],
        /// The cloud's maximum.
        max: [f64; 3],
        /// The allowed margin, m.
        margin: f64,
        /// What it looks like ([`outside_why`]).
        why: String,
    },
    /// The configuration is invalid.
    #[error(transparent)]
    Param(#[from] crate::params::ParamError),
    /// The run was interrupted.
    #[error("interrupted")]
    Interrupted,
}

impl From<tokio_postgres::Error> for IngestError {
    fn from(e: tokio_postgres::Error) -> Self {
        IngestError::Db(DbError::Query { what: "loading".into(), error: e })
    }
}

/// What a load leaves in memory for the processing stages.
#[derive(Debug)]
pub struct Loaded {
    /// Dataset id (still `loading` until published).
    pub id: i32,
    /// Its name.
    pub name: String,
    /// CRS.
    pub srid: i32,
    /// Grid.
    pub grid: Grid,
    /// Header facts.
    pub info: CloudInfo,
    /// Points loaded.
    pub n_points: u64,
    /// Voxels after the noise filter.
    pub voxels: Vec<(VoxelKey, VoxelStat)>,
    /// Trajectory.
    pub trajectory: Vec<Sample>,
    /// Trajectory voxels.
    pub trajectory_voxels: Vec<TrajectoryVoxel>,
    /// Thinned cloud (local coordinates) when asked for.
    pub thinned: Vec<[f64; 3]>,
    /// Point GPS time range, when the cloud has times.
    pub time_range: Option<(f64, f64)>,
    /// Stage stats so far.
    pub stats: RunStats,
}

struct StreamResult {
    voxels: VoxelAccumulator,
    thin: Option<CentroidAccumulator>,
    n_points: u64,
    n_patches: u64,
    patch_bytes: u64,
    time_range: Option<(f64, f64)>,
}

/// What the voxel thread of [`stream_points`] accumulates.
struct VoxelSide {
    voxels: VoxelAccumulator,
    thin: Option<CentroidAccumulator>,
    time_range: Option<(f64, f64)>,
}

/// Voxelise (and thin) the batches that arrive on `rx`, handing each back on
/// `back` for reuse; runs beside the patch encoding.
fn voxelise_batches(
    grid: Grid,
    thin_to: Option<f64>,
    ignore_time: bool,
    rx: std::sync::mpsc::Receiver<Arc<Batch>>,
    back: std::sync::mpsc::Sender<Arc<Batch>>,
) -> VoxelSide {
    let mut vox = VoxelAccumulator::new(grid);
    let mut thin = thin_to.map(|s| CentroidAccumulator::new(Grid::new(grid.origin, s)));
    let mut tmin = f64::INFINITY;
    let mut tmax = f64::NEG_INFINITY;
    for batch in rx {
        let times = batch.gps_time.as_deref();
        for i in 0..batch.len() {
            let p = [batch.x[i], batch.y[i], batch.z[i]];
            let t = times.map_or(f64::NAN, |t| t[i]);
            if t.is_finite() {
                tmin = tmin.min(t);
                tmax = tmax.max(t);
            }
            // --ignore-time: the voxels get no times, so no time filter (dynamic objects, seen from below) can use them.
            vox.add(p, if ignore_time { f64::NAN } else { t });
            if let Some(th) = thin.as_mut() {
                th.add(p);
            }
        }
        // The reader may be gone (an error): then the batch is just dropped.
        let _ = back.send(batch);
    }
    VoxelSide { voxels: vox, thin, time_range: (tmin <= tmax).then_some((tmin, tmax)) }
}

/// Read and group into patches on the calling (blocking) thread, voxelise on
/// a second thread ([`voxelise_batches`]) that gets every batch too; COPY
/// chunks (whole rows) go to `txs` in turn.
fn stream_points(
    path: PathBuf,
    grid: Grid,
    thin_to: Option<f64>,
    transform: Option<georef::Georef>,
    ignore_time: bool,
    mut patches: PatchWriter,
    txs: Vec<mpsc::Sender<Bytes>>,
) -> Result<StreamResult, IngestError> {
    let mut reader = CloudReader::open(&path)?;
    let n_total = reader.info().n_points;
    let mut progress = Progress::new("read", Some(n_total), "points");
    let (to_voxels, from_reader) = std::sync::mpsc::sync_channel::<Arc<Batch>>(BATCHES_QUEUED);
    let (give_back, returned) = std::sync::mpsc::channel::<Arc<Batch>>();
    std::thread::scope(|scope| {
        let side = scope.spawn(move || voxelise_batches(grid, thin_to, ignore_time, from_reader, give_back));
        let mut n = 0u64;
        // COPY chunks go to each connection in turn.
        let mut turn = 0usize;
        let mut send_next = |chunk: Bytes| {
            txs[turn].blocking_send(chunk).map_err(|_| IngestError::Interrupted)?;
            turn = (turn + 1) % txs.len();
            Ok::<(), IngestError>(())
        };
        let read = (|| {
            loop {
                if crate::interrupt::cancelled() {
                    return Err(IngestError::Interrupted);
                }
                // A batch the voxel thread is done with, else a new one.
                let mut batch = returned.try_iter().find_map(|b| Arc::try_unwrap(b).ok()).unwrap_or_default();
                if !reader.next_batch(BATCH_POINTS, &mut batch)? {
                    return Ok(());
                }
                if let Some(g) = transform.as_ref() {
                    for i in 0..batch.len() {
                        [batch.x[i], batch.y[i], batch.z[i]] = g.apply([batch.x[i], batch.y[i], batch.z[i]]);
                    }
                }
                let batch = Arc::new(batch);
                to_voxels.send(Arc::clone(&batch)).map_err(|_| IngestError::Interrupted)?;
                let times = batch.gps_time.as_deref();
                for i in 0..batch.len() {
                    let t = times.map_or(f64::NAN, |t| t[i]);
                    // Hand over ~1 MiB of whole rows at a time.
                    if let Some(chunk) = patches.add([batch.x[i], batch.y[i], batch.z[i]], t, batch.intensity[i], batch.classification[i]) {
                        send_next(chunk)?;
                    }
                }
                n += batch.len() as u64;
                progress.inc(batch.len() as u64);
            }
        })();
        drop(to_voxels);
        let side = side.join().map_err(|p| IngestError::Las(LasError::Decode {
            path: path.clone(),
            first: 0,
            last: 0,
            message: format!("voxel thread failed: {}", las::panic_message(p)),
        }))?;
        read?;
        patches.finish(&mut send_next)?;
        progress.finish();
        Ok(StreamResult {
            voxels: side.voxels,
            thin: side.thin,
            n_points: n,
            n_patches: patches.patches(),
            patch_bytes: patches.wkb_bytes(),
            time_range: side.time_range,
        })
    })
}

async fn copy_trajectory(c: &Client, id: i32, srid: i32, samples: &[Sample], tvox: &[TrajectoryVoxel], grid: &Grid) -> Result<(), tokio_postgres::Error> {
    let mut w = CopyWriter::start(c, &dataset::partition("trajectory", id), &["dataset_id", "seq", "t", "geom"]).await?;
    for (seq, s) in samples.iter().enumerate() {
        w.row(4);
        w.i32(id);
        w.i32(seq as i32);
        w.f64(s.t);
        w.point_z(srid, s.p);
        w.maybe_flush().await?;
    }
    w.finish().await?;
    let cols = ["dataset_id", "i", "j", "k", "t_min", "t_max", "seq_min", "seq_max", "n_samples", "geom"];
    let mut w = CopyWriter::start(c, &dataset::partition("trajectory_voxel", id), &cols).await?;
    for v in tvox {
        w.row(10);
        w.i32(id);
        w.i32(v.key.0);
        w.i32(v.key.1);
        w.i32(v.key.2);
        w.f64(v.t_min);
        w.f64(v.t_max);
        w.i32(v.seq_min as i32);
        w.i32(v.seq_max as i32);
        w.i32(v.n_samples as i32);
        w.point_z(srid, grid.center(v.key));
        w.maybe_flush().await?;
    }
    w.finish().await?;
    Ok(())
}

/// The occupied voxels: keys, counts and time range. Their centres follow
/// from the keys (`indoor.voxel_center`); the walkable stage stores them on
/// the walkable voxels (migration V15).
async fn copy_voxels(c: &Client, id: i32, voxels: &[(VoxelKey, VoxelStat)]) -> Result<(), tokio_postgres::Error> {
    let cols = ["dataset_id", "i", "j", "k", "n_points", "t_first", "t_last"];
    let mut w = CopyWriter::start(c, &dataset::partition("voxel", id), &cols).await?;
    for (k, s) in voxels {
        w.row(7);
        w.i32(id);
        w.i32(k.0);
        w.i32(k.1);
        w.i32(k.2);
        w.i32(s.n_points as i32);
        w.opt_f64(s.t_first.is_finite().then_some(s.t_first));
        w.opt_f64(s.t_last.is_finite().then_some(s.t_last));
        w.maybe_flush().await?;
    }
    w.finish().await?;
    Ok(())
}

/// The stored format of a cloud's points: the file's scale and offset, so the
/// file's integers are stored as they are; a cloud georeferenced on load keeps
/// the scale and is offset from its grid origin.
pub fn patch_format(info: &CloudInfo, transformed: bool, grid: Grid) -> PatchFormat {
    let scale = info.scale.map(|s| if s.is_finite() && s > 0.0 { s } else { 0.001 });
    PatchFormat { scale, offset: if transformed { grid.origin } else { info.offset } }
}

/// What [`read_inputs`] found in the files, checked.
#[derive(Debug, Clone)]
pub struct Inputs {
    /// The cloud's header (bounds after `--transform`).
    pub info: CloudInfo,
    /// The trajectory (after `--transform`; empty without one).
    pub trajectory: Vec<Sample>,
    /// The peak memory and voxels the load is expected to take ([`memory::estimate`]).
    pub estimate: memory::Estimate,
}

/// Check inputs that need no database, before anything is written.
pub fn read_inputs(req: &IngestRequest) -> Result<Inputs, IngestError> {
    req.config.validate()?;
    if req.trajectory.is_none() && !req.load_only {
        return Err(IngestError::NoTrajectory);
    }
    let mut reader = CloudReader::open(&req.cloud)?;
    for w in &reader.info().warnings {
        tracing::warn!("{}: {w}", req.cloud.display());
    }
    if reader.info().n_points == 0 && !req.load_only {
        return Err(IngestError::EmptyCloud { path: req.cloud.clone() });
    }
    let traj = match &req.trajectory {
        Some(p) => {
            let mut t = trajectory::read_path(p)?;
            if let Some(g) = &req.transform {
                for s in &mut t {
                    s.p = g.apply(s.p);
                }
            }
            t
        }
        None => Vec::new(),
    };
    let mut info = reader.info().clone();
    if info.n_points > 0 && !bounds_ok(info.min, info.max) {
        return Err(IngestError::BadBounds { path: req.cloud.clone(), min: info.min, max: info.max });
    }
    // Coordinates whose CRS says they are not metres on a plane (the user's --srid or --transform overrides).
    if let Some(why) = info.crs_refusal.clone().filter(|_| req.srid.is_none() && req.transform.is_none()) {
        return Err(IngestError::UnusableCrs { path: req.cloud.clone(), why });
    }
    if let Some(g) = &req.transform {
        (info.min, info.max) = g.bounds(info.min, info.max);
    }
    let estimate = memory::estimate(info.min, info.max, info.n_points, req.config.voxel.size);
    if info.n_points > 0 {
        check_trajectory_inside(req, &info, &traj)?;
        memory::check(req, &info, &estimate)?;
        // The points' clock against the trajectory's, on a sample (the whole range is checked again after the COPY).
        let sample = reader.sample_time_range(TIME_SAMPLE_RUNS, TIME_SAMPLE_RUN_POINTS)?;
        check_times(req, sample, &traj)?;
    }
    Ok(Inputs { info, trajectory: traj, estimate })
}

/// Runs of points read, spread over the file, for the early time-overlap check.
pub const TIME_SAMPLE_RUNS: u64 = 9;
/// Points in each run.
pub const TIME_SAMPLE_RUN_POINTS: u64 = 256;

/// Finite header bounds with min ≤ max on every axis.
fn bounds_ok(min: [f64; 3], max: [f64; 3]) -> bool {
    (0..3).all(|a| min[a].is_finite() && max[a].is_finite() && min[a] <= max[a])
}

/// How far a trajectory sample may lie outside the cloud's bounds, m: the
/// scanner sees what is around it, so its path stays within the cloud; this
/// leaves room for a walk started in a doorway or on a stair the scan clipped.
/// It also bounds the trajectory densification (no voxels far from the cloud).
pub const TRAJECTORY_MARGIN_M: f64 = 5.0;

/// Every trajectory sample within [`TRAJECTORY_MARGIN_M`] of the cloud's
/// header bounds (checked before anything is written).
fn check_trajectory_inside(req: &IngestRequest, info: &CloudInfo, traj: &[Sample]) -> Result<(), IngestError> {
    let outside = |p: [f64; 3]| -> f64 { (0..3).map(|a| (info.min[a] - p[a]).max(p[a] - info.max[a]).max(0.0)).map(|v| v * v).sum::<f64>().sqrt() };
    for (seq, s) in traj.iter().enumerate() {
        let d = outside(s.p);
        if !(d <= TRAJECTORY_MARGIN_M) {
            return Err(IngestError::TrajectoryOutside {
                traj: req.trajectory.clone().unwrap_or_default(),
                seq,
                t: s.t,
                x: s.p[0],
                y: s.p[1],
                z: s.p[2],
                distance: d,
                min: info.min,
                max: info.max,
                margin: TRAJECTORY_MARGIN_M,
                why: outside_why(traj, |p| outside(p) <= TRAJECTORY_MARGIN_M).to_string(),
            });
        }
    }
    Ok(())
}

/// Why a trajectory lies outside its cloud, as far as its samples tell:
/// `inside` says whether a position lies within the cloud's margin. All of
/// them fit when divided by 1000 (a trajectory in millimetres) or with x and
/// y swapped (columns in the order y, x), or else another frame or one
/// broken sample.
fn outside_why(traj: &[Sample], inside: impl Fn([f64; 3]) -> bool) -> &'static str {
    if traj.iter().all(|s| inside(s.p.map(|v| v / 1000.0))) {
        "the whole trajectory fits the cloud when divided by 1000: is it in millimetres? (convert it to metres)"
    } else if traj.iter().all(|s| inside([s.p[1], s.p[0], s.p[2]])) {
        "the whole trajectory fits the cloud with x and y swapped: are its columns in the order y, x? (name them in a header line: time x y z)"
    } else {
        "is the trajectory in another frame or CRS than the cloud (see --transform), or is that sample broken?"
    }
}

/// The points' times `range` against the trajectory's: they overlap
/// ([`check_time_overlap`]) and the trajectory covers them
/// ([`check_time_cover`]). Run on a sample before the stream and on the
/// whole range after it.
fn check_times(req: &IngestRequest, range: Option<(f64, f64)>, traj: &[Sample]) -> Result<(), IngestError> {
    check_time_overlap(req, range, traj)?;
    check_time_cover(req, range, traj)
}

fn check_time_overlap(req: &IngestRequest, range: Option<(f64, f64)>, traj: &[Sample]) -> Result<(), IngestError> {
    let (Some((a, b)), Some(first), Some(last)) = (range, traj.first(), traj.last()) else {
        if range.is_none() && !traj.is_empty() {
            tracing::warn!("{}: the points have no GPS time; the dynamic-object filter is off", req.cloud.display());
        }
        return Ok(());
    };
    if req.ignore_time || (a <= last.t && b >= first.t) {
        return Ok(());
    }
    Err(IngestError::NoTimeOverlap {
        cloud_min: a,
        cloud_max: b,
        traj: req.trajectory.clone().unwrap_or_default(),
        traj_min: first.t,
        traj_max: last.t,
    })
}

impl IngestError {
    /// The database server ran out of disk space while loading.
    pub fn is_disk_full(&self) -> bool {
        matches!(self, IngestError::Db(e) if e.is_disk_full())
    }
}

/// Longest time without a trajectory sample while the scanner recorded, s:
/// hand-held and trolley scanners log their pose at 10–2000 Hz, so a longer
/// gap is lost data (a dropped export chunk, a clipped file), and the pose of
/// every point in it would be a straight line guessed across the building.
/// At walking speed it is 5 m.
pub const MAX_TRAJECTORY_GAP_S: f64 = 5.0;

/// The trajectory covers the points' times `range`: it begins no more than
/// [`MAX_TRAJECTORY_GAP_S`] after the first point and ends no more than that
/// before the last, with no gap longer than that between samples inside
/// `range` (not checked with `--ignore-time`, or without point times).
fn check_time_cover(req: &IngestRequest, range: Option<(f64, f64)>, traj: &[Sample]) -> Result<(), IngestError> {
    let (Some((a, b)), Some(first), Some(last)) = (range, traj.first(), traj.last()) else {
        return Ok(());
    };
    if req.ignore_time {
        return Ok(());
    }
    let path = || req.trajectory.clone().unwrap_or_default();
    let max = MAX_TRAJECTORY_GAP_S;
    let (before, after) = ((first.t - a).max(0.0), (b - last.t).max(0.0));
    if before > max || after > max {
        let uncovered = before + after;
        return Err(IngestError::PartialCoverage {
            traj: path(),
            traj_min: first.t,
            traj_max: last.t,
            cloud_min: a,
            cloud_max: b,
            uncovered,
            share: 100.0 * uncovered / (b - a).max(f64::MIN_POSITIVE),
            max,
        });
    }
    match traj.windows(2).find(|w| w[1].t - w[0].t > max && w[1].t > a && w[0].t < b) {
        Some(w) => Err(IngestError::TrajectoryGap { traj: path(), from: w[0].t, to: w[1].t, gap: w[1].t - w[0].t, max, cloud_min: a, cloud_max: b }),
        None => Ok(()),
    }
}

/// Stream the cloud and trajectory into new partitions of a new dataset and
/// attach them ([`dataset::attach_new`]; unpublished: the row has no name
/// until [`dataset::publish`]). On error the partial load is removed before returning.
pub async fn load(url: &str, client: &mut Client, req: &IngestRequest) -> Result<Loaded, IngestError> {
    let inputs = read_inputs(req)?;
    load_inputs(url, client, req, inputs).await
}

/// [`load`] of inputs [`read_inputs`] has read and checked for `req`.
pub async fn load_inputs(url: &str, client: &mut Client, req: &IngestRequest, inputs: Inputs) -> Result<Loaded, IngestError> {
    db::check_name(&req.dataset)?;
    let Inputs { info, trajectory: traj, .. } = inputs;
    // A georeferenced scan is in the target CRS (--srid), no longer in the file's.
    let file_crs = if req.transform.is_some() { None } else { info.epsg };
    let srid = req.srid.or(file_crs).unwrap_or(dataset::LOCAL_SRID);
    if let Err(e) = dataset::ensure_srid(client, srid).await {
        return Err(match (e, req.srid) {
            (DbError::Crs { srid, message }, None) => IngestError::FileCrs { path: req.cloud.clone(), srid, message },
            (e, _) => e.into(),
        });
    }
    let min = if info.n_points == 0 { [0.0; 3] } else { info.min };
    let grid = Grid::snapped(min, req.config.voxel.size);
    let nd = NewDataset {
        name: req.dataset.clone(),
        srid,
        grid,
        params: req.config.to_json(),
        source_cloud: Some(req.sources.as_ref().map_or_else(|| req.cloud.display().to_string(), |s| s.0.clone())),
        source_trajectory: req.sources.as_ref().map(|s| s.1.clone()).or_else(|| req.trajectory.as_ref().map(|p| p.display().to_string())),
    };
    let id = dataset::begin(client, &nd).await?;
    crate::interrupt::set_loading(id);
    let loaded = match load_into(url, &*client, req, id, srid, grid, info, traj).await {
        // The new partitions join their parents (still invisible: the row has no name).
        Ok(l) => dataset::attach_new(client, id, RAW).await.map(|_| l).map_err(IngestError::from),
        Err(e) => Err(e),
    };
    match loaded {
        Ok(l) => Ok(l),
        Err(e) => {
            dataset::abort(client, id).await;
            crate::interrupt::set_loading(0);
            Err(e)
        }
    }
}

#[allow(clippy::too_many_arguments)]
async fn load_into(
    url: &str,
    client: &Client,
    req: &IngestRequest,
    id: i32,
    srid: i32,
    grid: Grid,
    info: CloudInfo,
    traj: Vec<Sample>,
) -> Result<Loaded, IngestError> {
    let mut stats = RunStats::default();
    dataset::create_partitions(client, id, RAW).await?;
    let t0 = Instant::now();
    let format = patch_format(&info, req.transform.is_some(), grid);
    let pcid = points::register_format(client, srid, &format).await?;
    let writer = PatchWriter::new(format, pcid, id, req.config.points.clone(), grid.origin);
    // Text COPY: pcpatch has no binary input (see `patches`).
    let sql = format!("COPY {} ({}) FROM STDIN", dataset::partition("point_patch", id), patches::COPY_COLUMNS.join(", "));
    let mut txs = Vec::new();
    let mut tasks = Vec::new();
    for _ in 0..2 {
        let c = db::connect(url).await?;
        let (tx, rx) = mpsc::channel::<Bytes>(CHUNKS_IN_FLIGHT);
        let sql = sql.clone();
        txs.push(tx);
        tasks.push(tokio::spawn(async move {
            let r = copy_chunks(&c, &sql, rx).await;
            (c, r)
        }));
    }
    let thin_to = req.thin_to;
    let transform = req.transform;
    let ignore_time = req.ignore_time;
    let path = req.cloud.clone();
    let worker = tokio::task::spawn_blocking(move || stream_points(path, grid, thin_to, transform, ignore_time, writer, txs));
    let streamed = worker.await.map_err(|e| IngestError::Las(LasError::Decode {
        path: req.cloud.clone(),
        first: 0,
        last: 0,
        message: format!("reader thread failed: {e}"),
    }));
    let mut conns = Vec::new();
    let mut copy_err = None;
    for t in tasks {
        let (c, r) = t.await.map_err(|_| IngestError::Interrupted)?;
        if let Err(e) = r {
            copy_err.get_or_insert(e);
        }
        conns.push(c);
    }
    // A worker that could not send was stopped by a failed COPY: report the COPY's error then.
    let streamed = match (streamed?, copy_err) {
        (Ok(r), None) => r,
        (Err(IngestError::Interrupted), Some(e)) | (Ok(_), Some(e)) => {
            return Err(DbError::Query { what: "COPY into indoor.point_patch".into(), error: e }.into());
        }
        (Err(e), _) => return Err(e),
    };
    check_times(req, streamed.time_range, &traj)?;
    let n_points = streamed.n_points;
    let read_s = t0.elapsed().as_secs_f64();
    stats.record("ingest", read_s, n_points, streamed.n_patches);
    tracing::info!(
        "{n_points} points in {} patches, {:.2} bytes a point as patch WKB",
        streamed.n_patches,
        streamed.patch_bytes as f64 / n_points.max(1) as f64
    );

    // Three connections at once: the voxels' COPY in two halves, the
    // trajectory's beside them; then every index build, shared out.
    let t1 = Instant::now();
    let voxels = streamed.voxels.finish(req.config.voxel.min_points);
    let tvox = voxelise_trajectory(&grid, &traj);
    let (a, b) = (&conns[0], &conns[1]);
    for c in [a, b, client] {
        c.batch_execute(INDEX_SESSION).await.what("index settings")?;
    }
    let (first, second) = voxels.split_at(voxels.len() / 2);
    let (r1, r2, r3) = tokio::join!(
        copy_voxels(a, id, first),
        copy_voxels(b, id, second),
        copy_trajectory(client, id, srid, &traj, &tvox, &grid)
    );
    r1.what("COPY into indoor.voxel")?;
    r2.what("COPY into indoor.voxel")?;
    r3.what("COPY into indoor.trajectory")?;
    let voxel_copy_s = t1.elapsed().as_secs_f64();
    dataset::index_partitions(&[a, b, client], id, &["voxel", "point_patch", "trajectory_voxel", "trajectory"]).await?;
    for c in [a, b, client] {
        c.batch_execute("RESET maintenance_work_mem").await.what("index settings")?;
    }
    stats.record("voxels", voxel_copy_s, n_points, voxels.len() as u64);
    stats.record("index", t1.elapsed().as_secs_f64() - voxel_copy_s, n_points + voxels.len() as u64, 0);
    client
        .execute(
            "UPDATE indoor.dataset SET n_points = $2, n_voxels = $3, n_trajectory = $4 WHERE id = $1",
            &[&id, &(n_points as i64), &(voxels.len() as i64), &(traj.len() as i64)],
        )
        .await
        .what("recording counts")?;
    let thinned = streamed.thin.map(|t| t.finish_local()).unwrap_or_default();
    Ok(Loaded {
        id,
        name: req.dataset.clone(),
        srid,
        grid,
        info,
        n_points,
        voxels,
        trajectory: traj,
        trajectory_voxels: tvox,
        thinned,
        time_range: streamed.time_range,
        stats,
    })
}

/// Publish a load as-is (`--load-only`, partitions attached by
/// [`dataset::attach_new`]): status `loaded`, in one brief transaction.
pub async fn publish_loaded(client: &mut Client, l: &Loaded) -> Result<(), IngestError> {
    client.execute("UPDATE indoor.dataset SET stats = $2 WHERE id = $1", &[&l.id, &l.stats.to_json()]).await.what("recording stats")?;
    dataset::publish(client, l.id, &l.name, "loaded", &()).await?;
    crate::interrupt::set_loading(0);
    Ok(())
}

/// The default dataset name of a cloud file: its stem, made an identifier.
pub fn default_name(cloud: &Path) -> String {
    db::name_from_stem(&cloud.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scan".into()))
}
