//! `indoorload simulate` and `indoorload demo`: the simulator behind the
//! command line, and the README's first command (simulate a built-in
//! building, ingest it with the full extraction, export IndoorGML and
//! GeoJSON next to it, print a summary).

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};

use crate::say;

use crate::cli::{DemoArgs, ExportFormat, IngestArgs, SimCloudFormat, SimTrajectoryFormat, SimulateArgs};
use indoorload_sim::{self as simulate, CloudFormat, SimOptions, SimReport, TrajectoryFormat};

/// Run the simulator on a scene file or a built-in scene name.
pub fn simulate_to(scene: &str, out: &Path, opts: &SimOptions) -> Result<SimReport> {
    simulate::simulate_named(scene, out, opts).with_context(|| format!("simulate {scene}"))
}

/// `indoorload simulate`.
pub fn simulate_cmd(a: SimulateArgs) -> Result<ExitCode> {
    let opts = SimOptions {
        seed: a.seed.unwrap_or(1),
        points_per_second: a.points_per_second.map(|p| p.round() as u32),
        format: match a.format {
            SimCloudFormat::Laz => CloudFormat::Laz,
            SimCloudFormat::Las => CloudFormat::Las,
        },
        trajectory_format: match a.trajectory_format {
            SimTrajectoryFormat::Geoslam => TrajectoryFormat::Geoslam,
            SimTrajectoryFormat::Csv => TrajectoryFormat::Csv,
        },
        artefacts: simulate::Artefacts::parse(&a.artefact).map_err(|e| anyhow::anyhow!("--artefact: {e}"))?,
        ..SimOptions::default()
    };
    if a.stations {
        return simulate_stations_cmd(&a, &opts);
    }
    let r = simulate_to(&a.scene, &a.output, &opts)?;
    say!(
        "{}: {} points, {} poses ({:.0} s of walk), doors walked: {}; {:.1} s ({:.2} M rays/s)",
        a.output.display(),
        r.points,
        r.poses,
        r.seconds,
        r.walked_doors.join(" "),
        r.elapsed,
        r.rays_per_second / 1e6
    )?;
    Ok(ExitCode::SUCCESS)
}

/// `indoorload simulate --stations`: station scans written as one E57 file.
fn simulate_stations_cmd(a: &SimulateArgs, opts: &SimOptions) -> Result<ExitCode> {
    anyhow::ensure!(a.station_step > 0.0 && a.station_step <= 10.0, "--station-step {} is outside (0, 10] degrees", a.station_step);
    let grid = simulate::stations::StationGrid { az_step: a.station_step, el_step: a.station_step, ..Default::default() };
    let r = simulate::simulate_stations(&a.scene, &a.output, opts, &grid).with_context(|| format!("simulate {} --stations", a.scene))?;
    let path = a.output.join("scan.e57");
    let (stations, points): (usize, usize) = (r.scans.len(), r.scans.iter().map(|s| s.points.len()).sum());
    // The points move into the scans to write (a station scan holds millions).
    let scans: Vec<indoorload::stations::e57::ScanToWrite> = r
        .scans
        .into_iter()
        .map(|s| {
            let (sy, cy) = s.yaw.sin_cos();
            indoorload::stations::e57::ScanToWrite {
                name: s.name,
                pose: indoorload::stations::Pose { rotation: [[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]], translation: s.origin },
                points: s.points,
            }
        })
        .collect();
    indoorload::stations::e57::write(&path, &scans)?;
    say!(
        "{}: {stations} stations, {points} points ({} rays), doors walked between them: {}; {:.1} s",
        path.display(),
        r.rays,
        r.walked_doors.join(" "),
        r.elapsed
    )?;
    Ok(ExitCode::SUCCESS)
}

/// `indoorload demo`.
pub async fn demo_cmd(url: &str, a: DemoArgs) -> Result<ExitCode> {
    let t0 = Instant::now();
    say!("demo: simulating the built-in scene {:?} into {}", a.scene, a.output.display())?;
    let sim = simulate_to(&a.scene, &a.output, &SimOptions::default())?;
    let sim_s = t0.elapsed().as_secs_f64();
    say!("  simulated {} points along {} poses in {sim_s:.1} s", sim.points, sim.poses)?;
    // The scene's CRS (truth.json "srid"; the simulated LAZ carries no CRS record).
    let srid = std::fs::read_to_string(&sim.truth)
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| v["srid"].as_i64())
        .filter(|s| *s > 0)
        .map(|s| s as i32);
    let outcome = crate::commands::ingest_cmd(
        url,
        IngestArgs {
            clouds: vec![sim.cloud.clone()],
            stations: None,
            tour: false,
            trajectory: Some(sim.trajectory.clone()),
            dataset: Some(a.dataset.clone()),
            srid,
            config: None,
            voxel_size: None,
            min_points_per_voxel: None,
            transform: None,
            load_only: false,
            ignore_time: false,
            max_memory: None,
        },
    )
    .await?;
    let client = indoorload::db::open(url).await.context("database")?;
    let gml = a.output.join(format!("{}.gml", a.dataset));
    let geojson = a.output.join(format!("{}.geojson", a.dataset));
    let opts = indoorload::indoorgml::GmlOptions::default();
    crate::commands::export_to(&client, &a.dataset, ExportFormat::Indoorgml, &gml, &opts).await.context("export")?;
    crate::commands::export_to(&client, &a.dataset, ExportFormat::Geojson, &geojson, &opts).await.context("export")?;
    say!("  IndoorGML: {}", gml.display())?;
    say!("  GeoJSON:   {}", geojson.display())?;
    say!("  ground truth: {}", sim.truth.display())?;
    say!(
        "demo: done in {:.1} s (dataset {:?}: {} points, {} doors)",
        t0.elapsed().as_secs_f64(),
        outcome.name,
        outcome.points,
        outcome.summary.as_ref().map_or(0, |s| s.doors)
    )?;
    Ok(ExitCode::SUCCESS)
}
