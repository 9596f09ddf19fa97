//! PostGIS access, in four parts:
//!
//! - [`connection`]: connection parameters, TLS, session limits, connecting;
//! - [`codec`]: bytes ↔ values (EWKB geometries, pgpointcloud patches);
//! - [`io`]: per-table readers and writers (binary COPY, the extraction's
//!   tables, the points, the QGIS layers);
//! - [`lifecycle`]: datasets created, replaced and dropped, migrations and the
//!   installation of `sql/`.
//!
//! SQL here is only table plumbing; the method's set-based steps are the
//! functions in `sql/`. Tables come from frozen migrations (`migrations/`),
//! functions and views from [`install`], after the migrations, whenever their
//! text changed. The flat paths (`db::read`, `db::dataset`, `db::connect`, …)
//! are re-exports of the parts' items.

pub mod codec;
pub mod connection;
mod error;
pub mod io;
pub mod lifecycle;

/// EWKB geometries ([`codec::ewkb`]).
pub use codec::ewkb;
/// pgpointcloud patches ([`codec::pcpatch`]).
pub use codec::pcpatch;
/// Connection parameters ([`connection::conninfo`]) and [`conninfo()`] of a URL.
pub use connection::conninfo;
/// Connecting and the session limits ([`connection`]).
pub use connection::{ConnInfo, DEFAULT_URL, SessionSettings, backend_pid, cancel_running, connect, session, set_session};
/// The database layer's error and how statements are named in it.
pub use error::{DbError, QueryContext, pg_message};
/// Per-table readers and writers ([`io`]).
pub use io::{copy, extraction, layers, points, read};
/// Datasets, migrations and the SQL installation ([`lifecycle`]).
pub use lifecycle::{LOCK_NS, check_name, dataset, install, migrate, migrate_until, name_from_stem, open};
