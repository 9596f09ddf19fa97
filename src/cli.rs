//! Command-line flags (clap derive): raw flags only; [`crate::commands`] resolves them.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Hand-held indoor laser scan (LAS/LAZ + trajectory) to an IndoorGML navigation graph in PostGIS.
#[derive(Debug, Parser)]
#[command(name = "indoorload", version, about, long_about = None)]
pub struct Cli {
    /// PostgreSQL/PostGIS URL.
    #[arg(long, global = true, env = "DATABASE_URL", default_value = crate::db::DEFAULT_URL, hide_env_values = true)]
    pub database: String,
    /// Only warnings and errors.
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands (contract: "Command line").
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Stream a LAS/LAZ cloud and its trajectory into PostGIS, voxelise, and run the extraction.
    Ingest(IngestArgs),
    /// What is loaded: `datasets list`, `datasets drop NAME`.
    Datasets {
        /// list (default) or drop.
        #[command(subcommand)]
        action: Option<DatasetsAction>,
    },
}

/// `indoorload ingest`.
#[derive(Debug, Args)]
pub struct IngestArgs {
    /// The point cloud (.las or .laz, LAS 1.0–1.4, any point format).
    pub cloud: PathBuf,
    /// The scanner trajectory (text: GeoSLAM, TUM, NavVis, CSV; see README).
    #[arg(long)]
    pub trajectory: Option<PathBuf>,
    /// Dataset name (a plain identifier); default: the cloud's file stem.
    #[arg(long)]
    pub dataset: Option<String>,
    /// CRS of the coordinates; default: from the file, else a local engineering CRS.
    #[arg(long)]
    pub srid: Option<i32>,
    /// Parameters file (TOML; see README "Parameters").
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Voxel size in metres (overrides the config; thesis: 0.07).
    #[arg(long)]
    pub voxel_size: Option<f64>,
    /// Noise filter: minimum points per voxel (overrides the config).
    #[arg(long)]
    pub min_points_per_voxel: Option<u32>,
    /// Only load and voxelise; no extraction.
    #[arg(long)]
    pub load_only: bool,
    /// Load even when point and trajectory times do not overlap.
    #[arg(long)]
    pub ignore_time: bool,
}

/// `indoorload datasets …`.
#[derive(Debug, Subcommand)]
pub enum DatasetsAction {
    /// List loaded datasets.
    List,
    /// Drop a dataset and everything derived from it.
    Drop {
        /// Dataset name.
        name: String,
    },
}
