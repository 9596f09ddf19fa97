//! The subcommands: flags resolved into requests, run, results printed.

use anyhow::{Context, Result};
use std::process::ExitCode;

use crate::cli::{Cli, Command, DatasetsAction, IngestArgs};
use crate::config::Config;
use crate::db;
use crate::ingest::{self, IngestRequest};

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

/// Run one parsed command line.
pub async fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Ingest(a) => ingest_cmd(&cli.database, a).await,
        Command::Datasets { action } => datasets_cmd(&cli.database, action.unwrap_or(DatasetsAction::List)).await,
    }
}

async fn ingest_cmd(url: &str, a: IngestArgs) -> Result<ExitCode> {
    let config = resolve_config(a.config.as_deref(), a.voxel_size, a.min_points_per_voxel)?;
    let name = match &a.dataset {
        Some(n) => {
            db::check_name(n)?;
            n.clone()
        }
        None => ingest::default_name(&a.cloud),
    };
    let req = IngestRequest {
        cloud: a.cloud.clone(),
        trajectory: a.trajectory.clone(),
        dataset: name.clone(),
        srid: a.srid,
        load_only: a.load_only,
        ignore_time: a.ignore_time,
        config,
        thin_to: None,
    };
    // Check the files before touching the database.
    ingest::read_inputs(&req).context("ingest")?;
    let mut client = db::open(url).await.context("database")?;
    let loaded = ingest::load(url, &client, &req).await.context("ingest")?;
    if !req.load_only {
        tracing::warn!("extraction stages are not built yet; publishing the loaded data only");
    }
    if let Err(e) = ingest::publish_loaded(&mut client, &loaded).await {
        crate::db::dataset::abort(&client, loaded.id).await;
        return Err(e).context("ingest");
    }
    println!(
        "dataset {name}: {} points, {} voxels, {} trajectory samples (SRID {})",
        loaded.n_points,
        loaded.voxels.len(),
        loaded.trajectory.len(),
        loaded.srid
    );
    Ok(ExitCode::SUCCESS)
}

async fn datasets_cmd(url: &str, action: DatasetsAction) -> Result<ExitCode> {
    let mut client = db::open(url).await.context("database")?;
    match action {
        DatasetsAction::List => {
            let rows = db::dataset::list(&client).await?;
            println!("{:<24} {:>4} {:<8} {:>8} {:>12} {:>10}  created", "name", "id", "status", "srid", "points", "voxels");
            for r in rows {
                println!(
                    "{:<24} {:>4} {:<8} {:>8} {:>12} {:>10}  {}",
                    r.name,
                    r.id,
                    r.status,
                    r.srid,
                    r.n_points.unwrap_or(0),
                    r.n_voxels.unwrap_or(0),
                    r.created
                );
            }
        }
        DatasetsAction::Drop { name } => {
            db::dataset::drop(&mut client, &name).await?;
            println!("dropped dataset {name}");
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// After Ctrl-C: remove the load in progress (its connections are gone, so
/// its advisory lock frees up within moments).
pub async fn cleanup_after_interrupt(url: &str) {
    let Some(id) = crate::interrupt::loading() else { return };
    let Ok(client) = db::connect(url).await else { return };
    for _ in 0..50 {
        let free = client
            .query_one("SELECT pg_try_advisory_lock($1, $2)", &[&db::LOCK_NS, &id])
            .await
            .map(|r| r.get::<_, bool>(0))
            .unwrap_or(false);
        if free {
            db::dataset::abort(&client, id).await;
            return;
        }
        tokio::time::sleep(std::time::Duration::from_millis(100)).await;
    }
    tracing::warn!("the interrupted load {id} is still locked; the next command will remove it");
}
