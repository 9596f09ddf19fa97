//! The subcommands: flags resolved into requests, run, results printed.

use anyhow::{Context, Result};
use std::process::ExitCode;

use crate::cli::{DatasetsAction, ExportArgs, ExportFormat, IngestArgs, ProcessArgs, RouteArgs};
use crate::say;
use indoorload::pipeline::{self, Stage};
use indoorload::stage::RunStats;
use indoorload::config::Config;
use indoorload::db;
use indoorload::ingest::{self, IngestRequest};

/// Build the configuration: defaults ← `--config` file ← flags.
pub fn resolve_config(file: Option<&std::path::Path>, voxel_size: Option<f64>, min_points: Option<u32>) -> Result<Config> {
    let mut c = match file {
        Some(p) => Config::from_toml_file(p)?,
        None => Config::default(),
    };
    if let Some(v) = voxel_size {
        c.voxel.size = v;
    }
    if let Some(v) = min_points {
        c.voxel.min_points = v;
    }
    c.validate()?;
    Ok(c)
}

/// What an ingest did.
#[derive(Debug, Clone)]
pub struct IngestOutcome {
    /// Dataset name.
    pub name: String,
    /// Points loaded.
    pub points: u64,
    /// Extraction counts (none with `--load-only`).
    pub summary: Option<pipeline::Summary>,
}

/// `indoorload ingest`: load, then (unless `--load-only`) extract, and
/// publish in one brief transaction.
pub async fn ingest_cmd(url: &str, a: IngestArgs) -> Result<IngestOutcome> {
    let mut config = resolve_config(a.config.as_deref(), a.voxel_size, a.min_points_per_voxel)?;
    if a.tour {
        config.stations.tour = true;
    }
    let from_stations = indoorload::stations::StationSource::detect(&a.clouds, a.stations.as_deref());
    if from_stations.is_some() && a.trajectory.is_some() {
        anyhow::bail!("ingest: a scan made from stations takes no --trajectory: the loader plans the walk between the stations itself");
    }
    if from_stations.is_none() && a.clouds.len() > 1 {
        anyhow::bail!("ingest: {} clouds given; more than one cloud is a scan made from stations and needs --stations STATIONS.csv", a.clouds.len());
    }
    let stem = from_stations.as_ref().map_or_else(|| a.clouds[0].clone(), |s| s.stem());
    let name = match &a.dataset {
        Some(n) => {
            db::check_name(n)?;
            n.clone()
        }
        None => ingest::default_name(&stem),
    };
    // Station scans: plan the walk, write the points with times and the walk
    // as the ordinary ingest's inputs (removed when `prepared` is dropped).
    let prepared = match &from_stations {
        Some(src) => Some(prepare_stations(src, &config)?),
        None => None,
    };
    // Stations see each place from one position: no moving-object test
    // (walkable.dynamic.enabled).
    if prepared.is_some() {
        config.walkable.dynamic.enabled = false;
    }
    // The cloud is thinned once, while it streams in (the MAT does not thin it again).
    let thin_to = (!a.load_only).then(|| config.mat.thin_cell(config.voxel.size));
    let req = IngestRequest {
        cloud: prepared.as_ref().map_or_else(|| a.clouds[0].clone(), |p| p.cloud.clone()),
        trajectory: prepared.as_ref().map(|p| p.trajectory.clone()).or_else(|| a.trajectory.clone()),
        dataset: name.clone(),
        srid: a.srid,
        load_only: a.load_only,
        ignore_time: a.ignore_time,
        config: config.clone(),
        thin_to,
        transform: a.transform.as_deref().map(str::parse::<indoorload::ingest::georef::Georef>).transpose()?,
        max_memory: a.max_memory.as_deref().map(indoorload::ingest::memory::parse_size).transpose().map_err(|e| anyhow::anyhow!("--max-memory {e}"))?,
        sources: from_stations.as_ref().zip(prepared.as_ref()).map(|(s, p)| {
            (s.label(), format!("walk planned between {} stations (order {})", p.report.stations.len(), order_text(&p.report)))
        }),
    };
    // Check the files before touching the database.
    let inputs = ingest::read_inputs(&req).context("ingest")?;
    let (n, est) = (inputs.info.n_points, &inputs.estimate);
    let need = DiskNeed { bytes: indoorload::ingest::memory::disk_bytes(n, est), points: n, voxels: est.voxels };
    let mut client = db::open(url).await.context("database")?;
    let loaded = ingest::load_inputs(url, &mut client, &req, inputs).await.context("ingest").map_err(|e| need.explain(e))?;
    if req.load_only {
        if let Err(e) = ingest::publish_loaded(&mut client, &loaded).await {
            indoorload::db::dataset::abort(&mut client, loaded.id).await;
            indoorload::interrupt::set_loading(0);
            return Err(e).context("ingest");
        }
        say!(
            "dataset {name}: {} points, {} voxels, {} trajectory samples (SRID {}), loaded without extraction",
            loaded.n_points,
            loaded.voxels.len(),
            loaded.trajectory.len(),
            loaded.srid
        )?;
        return Ok(IngestOutcome { name, points: loaded.n_points, summary: None });
    }
    let (id, points, nvox) = (loaded.id, loaded.n_points, loaded.voxels.len());
    let mut stats = loaded.stats.clone();
    let input = pipeline::Input {
        id,
        srid: loaded.srid,
        grid: loaded.grid,
        voxels: loaded.voxels,
        trajectory: loaded.trajectory,
        thinned: loaded.thinned,
        thin_cell: thin_to.unwrap_or(0.0),
    };
    let r = publish_extracted(&mut client, url, &input, &name, &config, &mut stats).await;
    drop(input);
    match r {
        Ok(summary) => {
            indoorload::interrupt::set_loading(0);
            print_summary(&name, points, nvox, &summary, &stats)?;
            Ok(IngestOutcome { name, points, summary: Some(summary) })
        }
        Err(e) => {
            indoorload::db::dataset::abort(&mut client, id).await;
            indoorload::interrupt::set_loading(0);
            Err(need.explain(e))
        }
    }
}

/// The disk space a load needs on the database server, for the message of a full disk.
struct DiskNeed {
    /// Bytes ([`indoorload::ingest::memory::disk_bytes`]).
    bytes: u64,
    /// Points of the cloud.
    points: u64,
    /// Occupied voxels expected.
    voxels: u64,
}

impl DiskNeed {
    /// `e` as it is, or, when the server's disk filled up, led by what the dataset needs there.
    fn explain(&self, e: anyhow::Error) -> anyhow::Error {
        let full = e.chain().any(|c| {
            c.downcast_ref::<indoorload::error::Error>().is_some_and(|x| x.is_disk_full())
                || c.downcast_ref::<indoorload::ingest::IngestError>().is_some_and(|x| x.is_disk_full())
                || c.downcast_ref::<indoorload::db::DbError>().is_some_and(|x| x.is_disk_full())
        });
        if !full {
            return e;
        }
        use indoorload::ingest::memory::{DISK_BYTES_PER_POINT, DISK_BYTES_PER_VOXEL};
        e.context(format!(
            "the database server's disk is full: this dataset needs about {} MiB there ({} points at {DISK_BYTES_PER_POINT} B, {} voxels expected at {DISK_BYTES_PER_VOXEL} B); nothing of this load was kept and the other datasets are unchanged: free that much where the server keeps its data (or its tablespace) and run again",
            self.bytes.div_ceil(1 << 20),
            self.points,
            self.voxels
        ))
    }
}

/// Plan the walk of a scan made from stations and say how it goes.
fn prepare_stations(src: &indoorload::stations::StationSource, config: &Config) -> Result<indoorload::stations::Prepared> {
    let p = indoorload::stations::prepare(src, &config.stations, &std::env::temp_dir()).context("ingest")?;
    let r = &p.report;
    let points: u64 = r.stations.iter().map(|s| s.n_points).sum();
    say!("stations: {} scans, {points} points, walked in the order {}", r.stations.len(), order_text(r))?;
    for s in &r.stations {
        say!(
            "  station {}: origin ({:.2}, {:.2}, {:.2}), floor {:.2} m below, {} points, {:.0} % of its cells seen by another station",
            s.name, s.origin[0], s.origin[1], s.origin[2], s.origin[2] - s.floor_z, s.n_points, 100.0 * s.overlap
        )?;
    }
    let total: f64 = r.legs.iter().map(|l| l.length_m).sum();
    let unseen: f64 = r.legs.iter().map(|l| l.unseen_m).sum();
    // (+ 0.0: an empty sum is -0.0)
    say!("  walk: {:.1} m on a {:.2} m grid, {:.1} m of it over floor no station saw", total + 0.0, r.cell, unseen + 0.0)?;
    Ok(p)
}

fn order_text(r: &indoorload::stations::prepare::WalkReport) -> String {
    r.order.iter().map(|&i| r.stations[i].name.as_str()).collect::<Vec<_>>().join(" → ")
}

/// The extraction of the new (nameless, attached) dataset in its own
/// transaction, which locks nothing readers of other datasets wait for; then
/// the brief publishing transaction ([`indoorload::db::lifecycle::dataset::publish`]):
/// replace the old dataset of that name, write the QGIS layers and project
/// (connecting as `url` does), mark it ready.
async fn publish_extracted(client: &mut tokio_postgres::Client, url: &str, input: &pipeline::Input, name: &str, config: &Config, stats: &mut RunStats) -> Result<pipeline::Summary> {
    use indoorload::db::QueryContext;
    let tx = client.transaction().await.what("begin").context("ingest")?;
    let summary = pipeline::run(&tx, input, config, Stage::Mat, stats).await.context("extraction")?;
    db::dataset::record_stats(&tx, input.id, &stats.to_json()).await.context("extraction")?;
    tx.commit().await.what("commit").context("extraction")?;
    let extra = LayersAndProject { id: input.id, connection: indoorload::project::Connection::from_url(url)? };
    indoorload::db::dataset::publish(client, input.id, name, "ready", &extra).await.context("publishing")?;
    Ok(summary)
}

/// A dataset's QGIS layers, styles and stored project, written when it is published.
struct LayersAndProject {
    id: i32,
    connection: indoorload::project::Connection,
}

impl indoorload::db::dataset::PublishExtra for LayersAndProject {
    fn write<'t>(&'t self, tx: &'t tokio_postgres::Transaction<'t>) -> futures_util::future::BoxFuture<'t, Result<(), db::DbError>> {
        Box::pin(async move {
            indoorload::db::layers::publish_layers(tx, self.id).await?;
            indoorload::project::db::store(tx, self.id, &self.connection).await?;
            Ok(())
        })
    }
}

/// Print what a run produced.
pub fn print_summary(name: &str, points: u64, voxels: usize, s: &pipeline::Summary, stats: &RunStats) -> std::io::Result<()> {
    say!(
        "dataset {name}: {points} points, {voxels} voxels, {} wall-sheet voxels, {} doors, {} spaces, {} nodes, {} edges",
        s.wall_voxels, s.doors, s.spaces, s.nodes, s.edges
    )?;
    let stages: Vec<String> = stats.stages.iter().map(|(k, v)| format!("{k} {:.1}s", v.seconds)).collect();
    say!("  stages: {}", stages.join(", "))?;
    say!("  peak memory: {:.0} MiB", stats.peak_rss_bytes as f64 / (1 << 20) as f64)?;
    Ok(())
}

pub async fn process_cmd(url: &str, a: ProcessArgs) -> Result<ExitCode> {
    let config = resolve_config(a.config.as_deref(), None, None)?;
    let mut client = db::open(url).await.context("database")?;
    let d = indoorload::db::read::grid(&client, &a.dataset).await?;
    // One command at a time on a dataset (a drop or a replacing ingest waits, or this does).
    db::dataset::lock_dataset(&client, d.id, &a.dataset).await?;
    let r = process_locked(&mut client, url, &a, d.id, &config).await;
    db::dataset::unlock_dataset(&client, d.id).await;
    r
}

/// `process` holding the dataset's lock: derived rows rewritten in one
/// transaction (row-level locks: readers see the earlier result until it commits).
async fn process_locked(client: &mut tokio_postgres::Client, url: &str, a: &ProcessArgs, id: i32, config: &Config) -> Result<ExitCode> {
    use indoorload::db::QueryContext;
    // Still the dataset of that name (not replaced or dropped while this command waited)?
    let d = indoorload::db::read::grid(&*client, &a.dataset).await?;
    if d.id != id {
        anyhow::bail!("dataset {} was replaced while this command waited for it; run it again", a.dataset);
    }
    let (status, has_traj, _) = db::dataset::status_and_sizes(&*client, d.id).await?;
    if has_traj == 0 {
        anyhow::bail!("dataset {} (status {status}) has no trajectory; load it again with --trajectory to extract", a.dataset);
    }
    db::dataset::ensure_derived(client, d.id).await.context("process")?;
    // A scan made from stations keeps its moving-object test off (set at its load).
    let mut config = config.clone();
    let row = client
        .query_one("SELECT coalesce((params #>> '{walkable,dynamic,enabled}')::boolean, true) FROM indoor.dataset WHERE id = $1", &[&d.id])
        .await
        .what("reading the dataset's parameters")?;
    config.walkable.dynamic.enabled &= row.get::<_, bool>(0);
    let config = &config;
    // The thinned cloud: for the MAT, and for measuring doors on the points.
    let thin = Some(config.mat.thin_cell(config.voxel.size));
    let input = indoorload::db::read::extraction_input(&*client, d, thin).await.context("reading the dataset")?;
    let mut stats = RunStats::default();
    let tx = client.transaction().await.what("begin")?;
    pipeline::clear_from(&tx, d.id, a.from).await.context("process")?;
    let summary = pipeline::run(&tx, &input, config, a.from, &mut stats).await.context("process")?;
    indoorload::db::layers::publish_layers(&tx, d.id).await.context("QGIS layers")?;
    indoorload::project::db::store(&tx, d.id, &indoorload::project::Connection::from_url(url)?).await.context("QGIS project")?;
    db::dataset::mark_processed(&tx, d.id, &config.to_json(), &stats.to_json()).await?;
    tx.commit().await.what("commit")?;
    let (_, _, n) = db::dataset::status_and_sizes(&*client, d.id).await?;
    print_summary(&a.dataset, n as u64, input.voxels.len(), &summary, &stats)?;
    Ok(ExitCode::SUCCESS)
}

/// Write `bytes` to `path` through a temporary file, so a failed export never leaves half a file.
/// A path that exists and is not a regular file (`/dev/null`, `/dev/stdout`, a FIFO) is written
/// in place: renaming a file over it would replace the device with a plain file.
pub fn write_atomic(path: &std::path::Path, bytes: &[u8]) -> Result<()> {
    if is_special_file(path) {
        return std::fs::write(path, bytes).with_context(|| format!("writing {}", path.display()));
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let tmp = path.with_extension("partial");
    std::fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(())
}

/// True when `path` exists and is not a regular file or directory (a device, FIFO or socket).
fn is_special_file(path: &std::path::Path) -> bool {
    std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Export a dataset's model to `path`.
pub async fn export_to(
    client: &tokio_postgres::Client,
    dataset: &str,
    format: ExportFormat,
    path: &std::path::Path,
    gml: &indoorload::indoorgml::GmlOptions,
) -> Result<indoorload::model::NavModel> {
    let model = indoorload::db::read::model(client, dataset).await?;
    let mut buf = Vec::new();
    match format {
        ExportFormat::Indoorgml => {
            let report = indoorload::indoorgml::write_indoorgml(&model, gml, &mut buf)?;
            eprintln!("indoorgml: {}", report.summary());
            for (graph, id, why) in &report.lines.refused {
                tracing::info!("indoorgml: {} edge {id} left out ({why:?})", graph.as_str());
            }
            for (graph, id, outside) in &report.lines.unrepaired {
                tracing::warn!("indoorgml: {} edge {id} written without geometry: its line runs {outside:.2} m outside its cells", graph.as_str());
            }
        }
        ExportFormat::Geojson => indoorload::indoorgml::write_geojson(&model, &mut buf)?,
        ExportFormat::Gpkg => anyhow::bail!("--format gpkg is written by `indoorload export` through ogr2ogr, not to a buffer"),
    }
    write_atomic(path, &buf)?;
    Ok(model)
}

pub async fn export_cmd(url: &str, a: ExportArgs) -> Result<ExitCode> {
    let client = db::open(url).await.context("database")?;
    if a.format == ExportFormat::Gpkg {
        let d = indoorload::db::read::grid(&client, &a.dataset).await?;
        let schema = db::dataset::layer_schema(&client, &a.dataset).await?;
        let storeys = indoorload::db::io::storeys::read(&client, d.id).await?;
        if is_special_file(&a.output) {
            anyhow::bail!("{}: --format gpkg needs a regular file (a GeoPackage is a database, not a stream)", a.output.display());
        }
        let tmp = a.output.with_extension("partial.gpkg");
        let names = indoorload::project::gpkg::export(url, &schema, &a.dataset, &storeys, &tmp).context("export")?;
        std::fs::rename(&tmp, &a.output).with_context(|| format!("renaming to {}", a.output.display()))?;
        say!("{}: {} layers ({} storeys) with their styles", a.output.display(), names.len(), storeys.len())?;
        return Ok(ExitCode::SUCCESS);
    }
    let gml = match &a.gml_options {
        Some(f) => {
            let text = std::fs::read_to_string(f).with_context(|| format!("reading {}", f.display()))?;
            let o: indoorload::indoorgml::GmlOptions = toml::from_str(&text).with_context(|| format!("{}: IndoorGML options", f.display()))?;
            o.validate().with_context(|| format!("{}", f.display()))?;
            o
        }
        None => indoorload::indoorgml::GmlOptions::default(),
    };
    let m = export_to(&client, &a.dataset, a.format, &a.output, &gml).await.context("export")?;
    say!("{}: {} spaces, {} doors, {} nodes, {} edges", a.output.display(), m.spaces.len(), m.doors.len(), m.nodes.len(), m.edges.len())?;
    Ok(ExitCode::SUCCESS)
}

/// Plot title: `demo, storey 1 (floor 3.00 m)`, `demo, half-level +0.5 m (floor 0.50 m)`, `demo, all storeys`.
pub fn plot_title(dataset: &str, storey: Option<&indoorload::storeys::Storey>) -> String {
    match storey {
        Some(s) if s.half_level => format!("{dataset}, {} (floor {:.2} m)", s.name, s.floor_z),
        Some(s) => format!("{dataset}, storey {} (floor {:.2} m)", s.name, s.floor_z),
        None => format!("{dataset}, all storeys"),
    }
}

/// Render dataset `dataset` (one storey of `indoor.storey`, or all) to `path` (.png/.svg).
pub async fn plot_to(client: &tokio_postgres::Client, dataset: &str, storey: Option<usize>, path: &std::path::Path, size: (u32, u32)) -> Result<()> {
    let format = indoorload::plot::PlotFormat::from_path(path).with_context(|| format!("{}: the picture must be .png or .svg", path.display()))?;
    let model = indoorload::db::read::model(client, dataset).await?;
    let d = indoorload::db::read::grid(client, dataset).await?;
    let storeys = indoorload::pipeline::storeys::read_or_derive(client, d.id, &model.spaces).await?;
    let chosen = match storey {
        None => None,
        Some(n) => Some(storeys.get(n).with_context(|| format!("--storey {n}: dataset {dataset} has {} storeys (0..{})", storeys.len(), storeys.len().saturating_sub(1)))?),
    };
    // The storey's band of floor-level heights (indoor.storey z_min..z_max).
    let range = chosen.map(|s| s.z_min..s.z_max);
    let mut scene = indoorload::plot::PlotScene::from_model(&model, range.clone(), d.grid.size);
    scene.title = plot_title(dataset, chosen);
    let inside = |z: f64| range.as_ref().is_none_or(|r| r.contains(&z));
    for (p, space) in db::read::walkable_voxels(client, d.id).await? {
        if inside(p[2]) {
            scene.walkable.push(([p[0], p[1]], space.map(i64::from)));
        }
    }
    for p in db::read::wall_voxel_centres(client, d.id).await? {
        // Wall sheets of this storey: from 0.3 to 2.2 m above its floor, inside its band (not the storey below's).
        let z = p[2];
        if chosen.is_none_or(|s| z >= s.floor_z + 0.3 && z < (s.floor_z + 2.2).min(s.z_max)) {
            scene.wall_voxels.push([p[0], p[1]]);
        }
    }
    let opts = indoorload::plot::PlotOptions { width: size.0, height: size.1, ..Default::default() };
    let bytes = indoorload::plot::render(&scene, &opts, format)?;
    write_atomic(path, &bytes)
}

pub async fn plot_cmd(url: &str, a: crate::cli::PlotArgs) -> Result<ExitCode> {
    let client = db::open(url).await.context("database")?;
    plot_to(&client, &a.dataset, a.storey, &a.output, (a.width, a.height)).await.context("plot")?;
    say!("{}", a.output.display())?;
    Ok(ExitCode::SUCCESS)
}

pub async fn route_cmd(url: &str, a: RouteArgs) -> Result<ExitCode> {
    let client = db::open(url).await.context("database")?;
    let model = indoorload::db::read::model(&client, &a.dataset).await?;
    let from = indoorload::route::resolve(&model, &a.from).with_context(|| format!("--from {}: no such navigation node in dataset {}", a.from, a.dataset))?;
    let to = indoorload::route::resolve(&model, &a.to).with_context(|| format!("--to {}: no such navigation node in dataset {}", a.to, a.dataset))?;
    let Some(r) = indoorload::route::shortest(&model, from, to, a.wheelchair) else {
        anyhow::bail!("no {}route from {} to {} in dataset {}", if a.wheelchair { "wheelchair-accessible " } else { "" }, a.from, a.to, a.dataset);
    };
    if a.geojson {
        let f = serde_json::json!({
            "type": "Feature",
            "properties": {"dataset": a.dataset, "from": from, "to": to, "length_m": r.length, "wheelchair": a.wheelchair, "nodes": r.nodes},
            "geometry": {"type": "LineString", "coordinates": r.line},
        });
        say!("{f}")?;
    } else {
        say!("route {from} -> {to}: {:.2} m over {} edges", r.length, r.edges.len())?;
        say!("nodes: {}", r.nodes.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(" "))?;
    }
    Ok(ExitCode::SUCCESS)
}

pub async fn datasets_cmd(url: &str, action: DatasetsAction) -> Result<ExitCode> {
    let mut client = db::open(url).await.context("database")?;
    match action {
        DatasetsAction::List => {
            let rows = db::dataset::list(&client).await?;
            say!("{:<24} {:>4} {:<8} {:>8} {:>12} {:>10}  created", "name", "id", "status", "srid", "points", "voxels")?;
            for r in rows {
                say!(
                    "{:<24} {:>4} {:<8} {:>8} {:>12} {:>10}  {}",
                    r.name,
                    r.id,
                    r.status,
                    r.srid,
                    r.n_points.unwrap_or(0),
                    r.n_voxels.unwrap_or(0),
                    r.created
                )?;
            }
        }
        DatasetsAction::Drop { name } => {
            db::dataset::drop(&mut client, &name).await?;
            say!("dropped dataset {name}")?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Wait for Ctrl-C or SIGTERM, then stop the command: set the flag the
/// stages check ([`indoorload::interrupt`]), after
/// [`indoorload::interrupt::CANCEL_RUNNING_AFTER`] cancel a SQL statement still
/// running on this process's connections (unless the cleanup has begun); a
/// second signal quits at once (the next command removes what is left).
pub async fn watch_signals(url: String) {
    use tokio::signal::unix::{SignalKind, signal};
    let (Ok(mut int), Ok(mut term)) = (signal(SignalKind::interrupt()), signal(SignalKind::terminate())) else {
        tracing::warn!("cannot watch for Ctrl-C and SIGTERM");
        return;
    };
    let signo = tokio::select! {
        _ = int.recv() => 2,
        _ = term.recv() => 15,
    };
    indoorload::interrupt::cancel_by(signo);
    eprintln!("interrupted: stopping and removing the partial work (again to quit at once)");
    let cancel_running = async {
        tokio::time::sleep(indoorload::interrupt::CANCEL_RUNNING_AFTER).await;
        if !indoorload::interrupt::cleaning() {
            cancel_backends(&url).await;
        }
        std::future::pending::<()>().await
    };
    tokio::select! {
        _ = int.recv() => {}
        _ = term.recv() => {}
        _ = cancel_running => {}
    }
    eprintln!("interrupted again: quitting now; the next command removes what is left");
    std::process::exit(i32::from(indoorload::interrupt::exit_code()));
}

/// Cancel the statements running on this process's server sessions.
async fn cancel_backends(url: &str) {
    let pids = indoorload::interrupt::backends();
    if pids.is_empty() {
        return;
    }
    if let Ok(c) = db::connect(url).await {
        // Not the connection just made (its pid was registered last).
        let mine = db::backend_pid(&c).await.unwrap_or(0);
        let pids: Vec<i32> = pids.into_iter().filter(|p| *p != mine).collect();
        match db::cancel_running(&c, &pids).await {
            Ok(n) => tracing::debug!("cancelled {n} running statement(s)"),
            Err(e) => tracing::debug!("{e}"),
        }
    }
}

/// After Ctrl-C: remove the load in progress (its connections are gone, so
/// its advisory lock frees up within moments).
pub async fn cleanup_after_interrupt(url: &str) {
    let Some(id) = indoorload::interrupt::loading() else { return };
    let Ok(mut client) = db::connect(url).await else { return };
    for _ in 0..50 {
        if db::dataset::try_lock(&client, id).await {
            db::dataset::abort(&mut client, id).await;
            return;
        }
        tokio::time::sleep(std::time::Duration::from_millis(100)).await;
    }
    tracing::warn!("the interrupted load {id} is still locked; the next command will remove it");
}

#[cfg(test)]
mod tests {
    use super::write_atomic;

    #[test]
    fn write_atomic_replaces_a_regular_file_and_writes_into_a_fifo_in_place() {
        let dir = std::env::temp_dir().join(format!("indoorload-write-atomic-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("plan.png");
        std::fs::write(&file, b"old").unwrap();
        write_atomic(&file, b"new").unwrap();
        assert_eq!(std::fs::read(&file).unwrap(), b"new");
        assert!(!dir.join("plan.partial").exists(), "the temporary file is renamed away");
        // A FIFO stands in for /dev/null or /dev/stdout: it must still be a FIFO afterwards.
        let fifo = dir.join("out.fifo");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs");
        assert!(made.success());
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(fifo).unwrap())
        };
        write_atomic(&fifo, b"through the pipe").unwrap();
        assert_eq!(reader.join().unwrap(), b"through the pipe");
        use std::os::unix::fs::FileTypeExt;
        assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo(), "a rename would have replaced the FIFO by a file");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
