//! Scans made from stations (terrestrial scanners: Leica RTC360/BLK360, Faro
//! Focus, Trimble X7): registered static scans, each with its scanner's pose,
//! and no trajectory. The method needs a walk (doors are where the walk
//! passes under wall sheets, walkable space grows from it), so the loader
//! plans one, gives each station's points times inside its stand, and hands
//! the result to the ordinary ingest ([`crate::ingest`]); the method then runs
//! unchanged.
//!
//! # Steps
//! 1. **Read the stations** ([`sources`]): an E57 file (one scan per station,
//!    with its pose), a folder of registered PCD files with `VIEWPOINT`
//!    ([`pcd`]), or LAS/LAZ files with a stations CSV ([`csv`]); poses must
//!    be rigid ([`pose`]).
//! 2. **Check registration** ([`registration`]): stations share a frame only
//!    when their clouds overlap; two stations at one origin with different
//!    clouds are scans each in its own frame.
//! 3. **Seen floor and obstacles** ([`floor`]): each station's floor under it,
//!    and a plan grid of what was seen on the floor and what stands on it.
//! 4. **Walk** ([`walk`]): the cheapest path between consecutive stations (or a
//!    shortest tour): seen floor where it can, unseen floor at a cost, never
//!    through an obstacle.
//! 5. **Timeline** ([`timeline`]): stands and walks on one clock; the points
//!    of a station get times inside its stand, written with the walk as a
//!    temporary LAS file and trajectory ([`prepare`]).

pub mod csv;
pub mod e57;
pub mod floor;
pub mod lzf;
pub mod params;
pub mod pcd;
pub mod pose;
pub mod prepare;
pub mod registration;
pub mod sources;
pub mod timeline;
pub mod walk;

use std::path::PathBuf;

pub use params::StationParams;
pub use pose::Pose;
pub use prepare::{Prepared, prepare};
pub use sources::{Station, StationSource};

/// Station input that cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StationError {
    /// A PCD file.
    #[error("{path}: {what}")]
    Pcd {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        what: String,
    },
    /// The stations CSV.
    #[error("{path}:{line}: {what}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// 1-based line (0: the file as a whole).
        line: usize,
        /// What is wrong.
        what: String,
    },
    /// An E57 file.
    #[error("{path}: {what}")]
    E57 {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        what: String,
    },
    /// A LAS/LAZ station cloud.
    #[error(transparent)]
    Las(#[from] crate::ingest::las::LasError),
    /// The input names no station, or a folder holds no scan.
    #[error("{path}: {what}")]
    NoStations {
        /// The file or folder.
        path: PathBuf,
        /// What was looked for.
        what: String,
    },
    /// A pose is not a rigid transform.
    #[error("station {station}: {why}")]
    NotRigid {
        /// The station.
        station: String,
        /// Why.
        why: String,
    },
    /// The stations are not in one frame.
    #[error("stations {a} and {b} are not registered: {why}")]
    NotRegistered {
        /// One station.
        a: String,
        /// The other.
        b: String,
        /// What shows it.
        why: String,
    },
    /// A station's origin is not among its points.
    #[error("station {station}: its origin ({x:.3}, {y:.3}, {z:.3}) lies outside its own points' bounds {min:?}..{max:?}: is its cloud in the scanner's frame (then give qw,qx,qy,qz for it) or its origin in another frame?")]
    OriginOutside {
        /// The station.
        station: String,
        /// Origin x.
        x: f64,
        /// Origin y.
        y: f64,
        /// Origin z.
        z: f64,
        /// Its points' minimum.
        min: [f64; 3],
        /// Its points' maximum.
        max: [f64; 3],
    },
    /// A station has no points.
    #[error("station {station} has no points")]
    Empty {
        /// The station.
        station: String,
    },
    /// A station's cloud shares nothing with the others.
    #[error("station {station} does not overlap the other stations: only {shared:.1} % of the {cells} cells of {cell} m its points occupy are seen by another station (at least {min:.1} % needed); is it registered with them, or from another building?")]
    NoOverlap {
        /// The station.
        station: String,
        /// Share of its cells another station saw, %.
        shared: f64,
        /// Cells it occupies.
        cells: usize,
        /// Cell edge, m.
        cell: f64,
        /// Share needed, %.
        min: f64,
    },
    /// No floor under a station.
    #[error("station {station}: no floor found under its origin ({x:.3}, {y:.3}, {z:.3}): no level surface {min_drop:.1}–{max_drop:.1} m below it within {radius:.1} m")]
    NoFloor {
        /// The station.
        station: String,
        /// Origin x.
        x: f64,
        /// Origin y.
        y: f64,
        /// Origin z.
        z: f64,
        /// Least drop to the floor searched, m.
        min_drop: f64,
        /// Largest drop, m.
        max_drop: f64,
        /// Search radius, m.
        radius: f64,
    },
    /// No walk between two stations.
    #[error("no path from station {a} to station {b}: every way between them is blocked by what was seen standing on the floor (walls, furniture) or leaves the scanned area; is a door between them closed, or is one station outside?")]
    NoPath {
        /// From.
        a: String,
        /// To.
        b: String,
    },
    /// The temporary files.
    #[error("{path}: {what}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What failed.
        what: String,
    },
    /// The configuration.
    #[error(transparent)]
    Param(#[from] crate::params::ParamError),
    /// The run was interrupted.
    #[error("interrupted")]
    Interrupted,
}
