//! Command-line flags (clap derive): raw flags only; `commands` resolves them.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Hand-held indoor laser scan (LAS/LAZ + trajectory) to an IndoorGML navigation graph in PostGIS.
#[derive(Debug, Parser)]
#[command(name = "indoorload", version, about, long_about = None)]
pub struct Cli {
    /// PostgreSQL/PostGIS URL or libpq `key=value` words (sslmode, sslrootcert, …);
    /// what it leaves out comes from PGHOST, PGPORT, PGUSER, PGPASSWORD, PGDATABASE,
    /// PGSSLMODE, PGSSLROOTCERT…, then from postgres://postgres@127.0.0.1:5432/indoorload.
    #[arg(long, global = true, env = "DATABASE_URL", hide_env_values = true)]
    pub database: Option<String>,
    /// Session statement_timeout (PostgreSQL duration: 500ms, 30s, 5min, 1h; 0 = off).
    #[arg(long, global = true, default_value = "1h")]
    pub statement_timeout: String,
    /// Session lock_timeout: how long a step waits for another session's lock.
    #[arg(long, global = true, default_value = "1min")]
    pub lock_timeout: String,
    /// Session idle_in_transaction_session_timeout.
    #[arg(long, global = true, default_value = "30min")]
    pub idle_in_transaction_timeout: String,
    /// lock_timeout of each brief publishing step (attach, rename, drop the old), tried again when it expires.
    #[arg(long, global = true, default_value = "500ms")]
    pub publish_lock_timeout: String,
    /// How often a brief publishing step is tried before giving up.
    #[arg(long, global = true, default_value_t = 20)]
    pub publish_attempts: u32,
    /// Only warnings and errors.
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

impl Cli {
    /// The connection string as given (empty: all from the environment and the defaults).
    pub fn database_url(&self) -> String {
        self.database.clone().unwrap_or_default()
    }

    /// The per-session limits of the flags.
    pub fn session(&self) -> indoorload::db::SessionSettings {
        indoorload::db::SessionSettings {
            statement_timeout: self.statement_timeout.clone(),
            lock_timeout: self.lock_timeout.clone(),
            idle_in_transaction_timeout: self.idle_in_transaction_timeout.clone(),
            publish_lock_timeout: self.publish_lock_timeout.clone(),
            publish_attempts: self.publish_attempts,
        }
    }
}

/// The subcommands (contract: "Command line").
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Stream a LAS/LAZ cloud and its trajectory into PostGIS, voxelise, and run the extraction.
    Ingest(IngestArgs),
    /// Re-run the extraction on a loaded dataset (with new parameters).
    Process(ProcessArgs),
    /// Write the IndoorGML document or GeoJSON layers of a dataset.
    Export(ExportArgs),
    /// Simulate a hand-held scan of a described building (cloud, trajectory, truth.json).
    Simulate(SimulateArgs),
    /// Simulate a built-in building, ingest it, export IndoorGML, print a summary.
    Demo(DemoArgs),
    /// Shortest path on the navigation graph.
    Route(RouteArgs),
    /// Draw a floor plan of a dataset (walkable voxels by space, wall sheets, doors, graphs).
    Plot(PlotArgs),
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
    /// The point cloud (.las or .laz, LAS 1.0–1.4, any point format); or a
    /// scan made from stations: an .e57 file (one scan per station, with its
    /// pose), a folder of registered .pcd files with VIEWPOINT, or one LAS/LAZ
    /// file per station with --stations. From stations, the loader plans the
    /// walk itself (no --trajectory).
    #[arg(required = true, num_args = 1..)]
    pub clouds: Vec<PathBuf>,
    /// Stations CSV for LAS/LAZ station clouds: `station,x,y,z` (scanner
    /// origin in the cloud's frame) and `qw,qx,qy,qz` for clouds in the
    /// scanner's own frame.
    #[arg(long)]
    pub stations: Option<PathBuf>,
    /// Walk the stations as the shortest tour from the first one, not in their order.
    #[arg(long)]
    pub tour: bool,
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
    /// Georeference a scan made in a local frame: "tx,ty,tz,rotation_degrees"
    /// (about the vertical axis, then the translation) or the 16 numbers of a
    /// 4×4 matrix, applied to points and trajectory; give the target CRS with --srid.
    #[arg(long, allow_hyphen_values = true)]
    pub transform: Option<String>,
    /// Only load and voxelise; no extraction.
    #[arg(long)]
    pub load_only: bool,
    /// Load even when point and trajectory times do not overlap; the voxels
    /// then get no times, so the time filters (dynamic objects, seen from below) are off.
    #[arg(long)]
    pub ignore_time: bool,
    /// Refuse before loading when the estimated peak memory is above this
    /// (512MiB, 8GiB, 2G…; default: the available memory, MemAvailable).
    #[arg(long)]
    pub max_memory: Option<String>,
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

/// `indoorload process`.
#[derive(Debug, Args)]
pub struct ProcessArgs {
    /// Dataset name.
    #[arg(long)]
    pub dataset: String,
    /// First stage to run again (`indoorload::stage::Stage`): it and the
    /// later stages run; what the earlier ones made is read back from where
    /// they stored it (`mat`: everything runs; `storeys`: only the storeys
    /// are reassigned).
    #[arg(long, value_enum, default_value = "mat")]
    pub from: indoorload::stage::Stage,
    /// Parameters file (TOML; see README "Parameters").
    #[arg(long)]
    pub config: Option<PathBuf>,
}

/// Export formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// OGC IndoorGML 1.0 (validates against the OGC schemas).
    Indoorgml,
    /// GeoJSON FeatureCollection of spaces, doors, nodes and edges.
    Geojson,
    /// GeoPackage (through GDAL's ogr2ogr): the QGIS project's layers per storey, with their styles in `layer_styles`.
    Gpkg,
}

/// `indoorload export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// Dataset name.
    #[arg(long)]
    pub dataset: String,
    /// Output format.
    #[arg(long, value_enum, default_value = "indoorgml")]
    pub format: ExportFormat,
    /// Output file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// IndoorGML writer options: a TOML file of `GmlOptions` keys, each
    /// optional (e.g. `coordinates = "pos"` for one gml:pos per vertex,
    /// `vertical_srid = 5709` for a compound 3D srsName; see
    /// docs/indoorgml.md).
    #[arg(long, value_name = "FILE")]
    pub gml_options: Option<PathBuf>,
}

/// Cloud formats of `simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SimCloudFormat {
    /// LAZ (LAS 1.4, compressed).
    Laz,
    /// LAS 1.2.
    Las,
}

/// Trajectory formats of `simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SimTrajectoryFormat {
    /// GeoSLAM-style text with a `%time x y z q0 q1 q2 q3` header.
    Geoslam,
    /// CSV with a header.
    Csv,
}

/// `indoorload simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Scene description (TOML; see docs/scenes.md), the name of a built-in scene (tiny, office, two_storey),
    /// or a generated plan `plan:<family>:<seed>` (families: corridors, halls; its scene.toml is written to the output).
    pub scene: String,
    /// Output directory.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Cloud format.
    #[arg(long, value_enum, default_value = "laz")]
    pub format: SimCloudFormat,
    /// Trajectory format.
    #[arg(long, value_enum, default_value = "geoslam")]
    pub trajectory_format: SimTrajectoryFormat,
    /// Points per second of the simulated scanner (ZEB-REVO: 43200).
    #[arg(long)]
    pub points_per_second: Option<f64>,
    /// Random seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Artefacts of real scans to add, comma-separated: sparse-floor, mixed-pixels, misregistration,
    /// ghosts, or all (docs/scenes.md, "Artefacts").
    #[arg(long, value_delimiter = ',', value_name = "NAME")]
    pub artefact: Vec<String>,
    /// Scan from stations instead of walking: a terrestrial scanner on a tripod at every waypoint of the
    /// walk writes `scan.e57` (one scan per station, in its own frame, with its pose) beside `truth.json`.
    #[arg(long)]
    pub stations: bool,
    /// Degrees between neighbouring rays of a station scan, across and up (with --stations).
    #[arg(long, default_value_t = 0.5, requires = "stations")]
    pub station_step: f64,
}

/// `indoorload demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Built-in scene to simulate.
    #[arg(long, default_value = "two_storey")]
    pub scene: String,
    /// Directory for the simulated scan and the exports.
    #[arg(short, long, default_value = "out/demo")]
    pub output: PathBuf,
    /// Dataset name.
    #[arg(long, default_value = "demo")]
    pub dataset: String,
}

/// `indoorload route`.
#[derive(Debug, Args)]
pub struct RouteArgs {
    /// Dataset name.
    #[arg(long)]
    pub dataset: String,
    /// Start node id (navigation graph; `door:N` for the node of door N).
    #[arg(long)]
    pub from: String,
    /// End node id (navigation graph; `door:N` for the node of door N).
    #[arg(long)]
    pub to: String,
    /// Avoid stairs and doors narrower or lower than the configured minimum.
    #[arg(long)]
    pub wheelchair: bool,
    /// Print the route as a GeoJSON LineString feature.
    #[arg(long)]
    pub geojson: bool,
}

/// `indoorload plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Dataset name.
    #[arg(long)]
    pub dataset: String,
    /// Storey (0 = lowest floor level); default: all.
    #[arg(long)]
    pub storey: Option<usize>,
    /// Output file: .png or .svg.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Picture width in pixels.
    #[arg(long, default_value_t = 1600)]
    pub width: u32,
    /// Picture height in pixels.
    #[arg(long, default_value_t = 1000)]
    pub height: u32,
}

#[cfg(test)]
mod test {
    use clap::Parser;

    #[test]
    fn session_flag_defaults_are_the_documented_defaults() {
        let cli = super::Cli::try_parse_from(["indoorload", "datasets", "list"]).unwrap();
        assert_eq!(cli.session(), indoorload::db::SessionSettings::default());
        let cli = super::Cli::try_parse_from(["indoorload", "--publish-lock-timeout", "2s", "--publish-attempts", "3", "datasets"]).unwrap();
        assert_eq!((cli.session().publish_lock_timeout.as_str(), cli.session().publish_attempts), ("2s", 3));
    }
}
