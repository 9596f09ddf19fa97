//! The database layer's error: what failed, with the statement or step.

use super::DEFAULT_URL;
use super::conninfo;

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

impl DbError {
    /// The server ran out of disk space (SQLSTATE 53100, `disk_full`: a table
    /// or its WAL could not grow).
    pub fn is_disk_full(&self) -> bool {
        matches!(self, DbError::Query { error, .. } if error.code() == Some(&tokio_postgres::error::SqlState::DISK_FULL))
    }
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
