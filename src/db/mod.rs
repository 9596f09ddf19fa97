//! PostGIS access: connection, migrations, binary COPY, EWKB, datasets.
//!
//! SQL here is only table plumbing; the method's set-based steps are the
//! functions in `sql/`. Tables come from frozen migrations (`migrations/`),
//! functions and views from [`install`], after the migrations, whenever their
//! text changed.

pub mod conninfo;
pub mod copy;
pub mod dataset;
pub mod ewkb;
pub mod extraction;
pub mod install;
pub mod layers;
mod le_bytes;
pub mod pcpatch;
pub mod points;
pub mod read;
pub mod storeys;

use tokio_postgres::{Client, Config};

pub use conninfo::{ConnInfo, SessionSettings};

/// The default database (contract: "Database").
pub const DEFAULT_URL: &str = "postgres://postgres@127.0.0.1:5432/indoorload";

/// A database problem, with the statement or step that failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DbError {
    /// Cannot reach or log into the server.
    #[error("cannot connect to the database at {target}: {message}. Is PostgreSQL running? Set --database, DATABASE_URL or the PG* variables (default {DEFAULT_URL})")]
    Connect {
        /// host:port/dbname.
        target: String,
        /// What the client said.
        message: String,
    },
    /// The URL or its TLS settings cannot be used (never shows the password).
    #[error(transparent)]
    Url(#[from] conninfo::ConnError),
    /// PostGIS is missing on the server.
    #[error("PostGIS is not installed on the server ({message}); install it (Debian: apt-get install postgresql-15-postgis-3) or use docker-compose.yml")]
    NoPostgis {
        /// What the server said.
        message: String,
    },
    /// pgpointcloud is missing on the server (the raw points are stored as its patches).
    #[error("the pointcloud extension (pgpointcloud) is not installed on the server ({message}); the points are stored as its patches: install it (Debian: apt-get install postgresql-15-pointcloud, or run scripts/setup-postgis.sh) or use docker-compose.yml, whose image has it")]
    NoPointcloud {
        /// What the server said.
        message: String,
    },
    /// A stored point patch cannot be read.
    #[error("dataset id {dataset}: a point patch cannot be read: {message}")]
    Patch {
        /// Dataset id.
        dataset: i32,
        /// What is wrong.
        message: String,
    },
    /// Migrations failed.
    #[error("migrating the schema failed: {message}")]
    Migrate {
        /// What refinery said.
        message: String,
    },
    /// A statement failed.
    #[error("{what}: {}", pg_message(.error))]
    Query {
        /// Which step.
        what: String,
        /// The server's error.
        error: tokio_postgres::Error,
    },
    /// A dataset name is not usable.
    #[error("dataset name {name:?} is not a plain identifier (letters, digits, underscore; starting with a letter or underscore; at most 63 characters)")]
    BadName {
        /// The name.
        name: String,
    },
    /// A name that differs only by case from an existing dataset's.
    #[error("dataset name {name:?} differs only by case from the existing dataset {existing:?}: names are unique regardless of case (both would be the QGIS schema ds_{lower}); use {existing:?} to replace that dataset, or another name")]
    NameCase {
        /// The name asked for.
        name: String,
        /// The dataset that has it in another case.
        existing: String,
        /// The lower-cased name.
        lower: String,
    },
    /// No such dataset.
    #[error("dataset {name:?} not found (see `indoorload datasets list`)")]
    NotFound {
        /// The name.
        name: String,
    },
    /// Interrupted while waiting for another command working on the dataset.
    #[error("dataset {name:?}: interrupted while waiting for another command working on it (process, drop or a replacing ingest)")]
    Busy {
        /// The name.
        name: String,
    },
    /// A CRS that cannot be used.
    #[error("SRID {srid}: {message}")]
    Crs {
        /// The SRID.
        srid: i32,
        /// Why.
        message: String,
    },
}

/// Tag a tokio-postgres error with the step it happened in.
pub trait QueryContext<T> {
    /// Name the step.
    fn what(self, what: &str) -> Result<T, DbError>;
}

impl<T> QueryContext<T> for Result<T, tokio_postgres::Error> {
    fn what(self, what: &str) -> Result<T, DbError> {
        self.map_err(|e| DbError::Query { what: what.to_string(), error: e })
    }
}

/// Render a tokio-postgres error with the server's message, detail and hint.
pub fn pg_message(e: &tokio_postgres::Error) -> String {
    match e.as_db_error() {
        Some(d) => {
            let mut s = d.message().to_string();
            if let Some(x) = d.detail() {
                s += &format!(" ({x})");
            }
            s
        }
        None => {
            let mut s = e.to_string();
            let mut src = std::error::Error::source(e);
            while let Some(c) = src {
                s += &format!(": {c}");
                src = c.source();
            }
            s
        }
    }
}

static SESSION: std::sync::OnceLock<SessionSettings> = std::sync::OnceLock::new();

/// Set the per-session limits of every later connection (once, from the
/// command line; later calls are ignored). Unset: [`SessionSettings::default`].
pub fn set_session(settings: SessionSettings) {
    let _ = SESSION.set(settings);
}

/// The per-session limits in force ([`set_session`], else the defaults).
pub fn session() -> SessionSettings {
    SESSION.get().cloned().unwrap_or_default()
}

/// The connection parameters of `url` completed from the `PG*` environment.
pub fn conninfo(url: &str) -> Result<ConnInfo, DbError> {
    Ok(ConnInfo::parse(url)?.with_env(|k| std::env::var(k).ok())?)
}

async fn connect_cfg(cfg: &Config, tls: &postgres_native_tls::MakeTlsConnector) -> Result<Client, tokio_postgres::Error> {
    let (client, conn) = cfg.connect(tls.clone()).await?;
    tokio::spawn(async move {
        if let Err(e) = conn.await {
            tracing::debug!("database connection closed: {e}");
        }
    });
    Ok(client)
}

/// Connect to `url` (a libpq URL or `key=value` words, completed from the
/// `PG*` environment; TLS per `sslmode`, see [`conninfo`](mod@conninfo)); when the database
/// does not exist yet, create it (so any command works against a fresh server).
pub async fn connect(url: &str) -> Result<Client, DbError> {
    let info = conninfo(url)?;
    let tls = info.tls()?;
    let cfg = info.to_config(&session());
    let target = info.redacted();
    let client = connect_any(&cfg, &tls, target).await?;
    // So that an interrupted command can cancel a statement still running (crate::interrupt).
    if let Ok(r) = client.query_one("SELECT pg_backend_pid()", &[]).await {
        crate::interrupt::register_backend(r.get(0));
    }
    Ok(client)
}

async fn connect_any(cfg: &Config, tls: &postgres_native_tls::MakeTlsConnector, target: String) -> Result<Client, DbError> {
    match connect_cfg(cfg, tls).await {
        Ok(c) => Ok(c),
        Err(e) if e.code() == Some(&tokio_postgres::error::SqlState::INVALID_CATALOG_NAME) => {
            let name = cfg.get_dbname().unwrap_or("indoorload").to_string();
            let mut admin = cfg.clone();
            admin.dbname("postgres");
            let a = connect_cfg(&admin, tls).await.map_err(|e| DbError::Connect { target: target.clone(), message: pg_message(&e) })?;
            let q = format!("CREATE DATABASE \"{}\"", name.replace('"', "\"\""));
            if let Err(e) = a.batch_execute(&q).await
                && e.code() != Some(&tokio_postgres::error::SqlState::DUPLICATE_DATABASE)
            {
                return Err(DbError::Connect { target, message: format!("database does not exist and cannot be created: {}", pg_message(&e)) });
            }
            tracing::info!("created database {name}");
            connect_cfg(cfg, tls).await.map_err(|e| DbError::Connect { target, message: pg_message(&e) })
        }
        Err(e) => Err(DbError::Connect { target, message: pg_message(&e) }),
    }
}

mod embedded {
    refinery::embed_migrations!("migrations");
}

/// Advisory-lock namespace of indoorload (first key of two-key locks).
pub const LOCK_NS: i32 = 0x1d00;
const LOCK_MIGRATE: i32 = 0;

/// Bring the schema up to date (a no-op when it is): the migrations, then this
/// build's functions and views ([`install::install`]). Serialised across
/// processes with an advisory lock.
pub async fn migrate(client: &mut Client) -> Result<(), DbError> {
    let has_postgis = client
        .query_one("SELECT count(*) FROM pg_available_extensions WHERE name = 'postgis'", &[])
        .await
        .what("checking for PostGIS")?
        .get::<_, i64>(0);
    if has_postgis == 0 {
        return Err(DbError::NoPostgis { message: "extension postgis is not available".into() });
    }
    points::check_extension(client).await?;
    client.execute("SELECT pg_advisory_lock($1, $2)", &[&LOCK_NS, &LOCK_MIGRATE]).await.what("locking for migration")?;
    let r = match embedded::migrations::runner().set_abort_divergent(true).run_async(client).await {
        Ok(_) => install::install(client).await.map(|_| ()),
        Err(e) => Err(DbError::Migrate { message: migrate_advice(&e.to_string()) }),
    };
    client.execute("SELECT pg_advisory_unlock($1, $2)", &[&LOCK_NS, &LOCK_MIGRATE]).await.what("unlocking after migration")?;
    r
}

/// Apply the migrations up to and including version `last` only (tests of a
/// migration start from the schema before it).
pub async fn migrate_until(client: &mut Client, last: i32) -> Result<(), DbError> {
    embedded::migrations::runner()
        .set_target(refinery::Target::Version(last))
        .run_async(client)
        .await
        .map(|_| ())
        .map_err(|e| DbError::Migrate { message: e.to_string() })
}

/// refinery's message, with what to do when the database was migrated by a
/// development build whose migration text differs from this one's.
fn migrate_advice(message: &str) -> String {
    if message.contains("different than filesystem") {
        format!(
            "{message}: this database was set up by a development build of indoorload whose \
             migrations differ from this build's (released migrations are frozen, see migrations/README.md); \
             use a new database (--database) or drop this one and load the scans again"
        )
    } else {
        message.to_string()
    }
}

/// Connect, migrate and clean up loads that died midway.
pub async fn open(url: &str) -> Result<Client, DbError> {
    let mut c = connect(url).await?;
    migrate(&mut c).await?;
    dataset::collect_orphans(&mut c).await?;
    Ok(c)
}

/// A dataset name must be a plain identifier (it names a QGIS schema later and
/// is never interpolated into SQL): an ASCII letter or `_`, then letters,
/// digits or `_`, at most 63 characters. The same rule is the CHECK
/// `dataset_name_rule` of migration V7, and names are unique regardless of
/// case (index `dataset_name_ci`; [`dataset::begin`] says so before a load).
pub fn check_name(name: &str) -> Result<(), DbError> {
    let mut ch = name.chars();
    let ok = match ch.next() {
        Some(c) if c.is_ascii_alphabetic() || c == '_' => {
            name.len() <= 63 && ch.all(|c| c.is_ascii_alphanumeric() || c == '_')
        }
        _ => false,
    };
    if ok { Ok(()) } else { Err(DbError::BadName { name: name.into() }) }
}

/// Make a usable default dataset name from a file stem.
pub fn name_from_stem(stem: &str) -> String {
    let mut s: String = stem.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if !s.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        s.insert(0, '_');
    }
    s.truncate(63);
    s
}

#[cfg(test)]
mod test {
    #[test]
    fn a_divergent_migration_says_what_to_do() {
        let m = super::migrate_advice("applied migration V2__x is different than filesystem one V2__x");
        assert!(m.contains("use a new database"), "{m}");
        assert_eq!(super::migrate_advice("other"), "other");
    }

    use super::*;

    #[test]
    fn names_are_plain_identifiers() {
        for ok in ["demo", "scan_2019", "_x", "A1"] {
            check_name(ok).unwrap();
        }
        for bad in ["", "1scan", "a b", "x;drop table", "a-b", &"x".repeat(64), "é"] {
            assert!(check_name(bad).is_err(), "{bad}");
        }
        assert_eq!(name_from_stem("my scan-1"), "my_scan_1");
        assert_eq!(name_from_stem("2019"), "_2019");
        check_name(&name_from_stem("2019 ü")).unwrap();
    }
}

/// This session's server process id.
pub async fn backend_pid(c: &Client) -> Result<i32, DbError> {
    Ok(c.query_one("SELECT pg_backend_pid()", &[]).await.what("backend pid")?.get(0))
}

/// Cancel the running statements of the server processes `pids` (those still active); returns how many.
pub async fn cancel_running(c: &Client, pids: &[i32]) -> Result<i64, DbError> {
    Ok(c
        .query_one(
            "SELECT count(*) FILTER (WHERE pg_cancel_backend(p)) FROM unnest($1::int4[]) p WHERE p IN (SELECT pid FROM pg_stat_activity WHERE state = 'active')",
            &[&pids],
        )
        .await
        .what("cancelling running statements")?
        .get(0))
}
