//! The library's top error: which step failed, and why (the typed cause
//! chain; the binary prints it once with `{:#}`).

use crate::stage::Stage;

/// A failed load or extraction.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An extraction stage failed ([`crate::pipeline::run`]).
    #[error("stage {stage}: {source}")]
    Stage {
        /// The stage it failed in.
        stage: Stage,
        /// The cause.
        #[source]
        source: ExtractError,
    },
    /// Reading, checking or loading the input files ([`crate::ingest`]).
    #[error("ingest: {0}")]
    Ingest(#[from] crate::ingest::IngestError),
    /// The database, outside a stage.
    #[error(transparent)]
    Db(#[from] crate::db::DbError),
    /// A parameter that cannot be used.
    #[error(transparent)]
    Param(#[from] crate::params::ParamError),
    /// A `params.toml` that cannot be read or parsed.
    #[error(transparent)]
    ConfigFile(#[from] crate::config::ConfigFileError),
}

impl Error {
    /// The extraction stage it failed in, if any.
    pub fn stage(&self) -> Option<Stage> {
        match self {
            Error::Stage { stage, .. } => Some(*stage),
            _ => None,
        }
    }
}

/// An extraction that failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExtractError {
    /// The database.
    #[error(transparent)]
    Db(#[from] crate::db::DbError),
    /// The medial axis stage.
    #[error(transparent)]
    Mat(#[from] crate::mat::MatError),
    /// Ctrl-C or SIGTERM (crate::interrupt) stopped the extraction before stage `stage`.
    #[error("interrupted before the stage ran")]
    Interrupted {
        /// The stage that did not run.
        stage: &'static str,
    },
    /// A stage found nothing to work with.
    #[error("{message}")]
    Empty {
        /// The stage.
        stage: &'static str,
        /// What was missing.
        message: String,
    },
}

impl Error {
    /// The database server ran out of disk space ([`crate::db::DbError::is_disk_full`]).
    pub fn is_disk_full(&self) -> bool {
        match self {
            Error::Stage { source, .. } => source.is_disk_full(),
            Error::Ingest(e) => e.is_disk_full(),
            Error::Db(e) => e.is_disk_full(),
            _ => false,
        }
    }
}

impl ExtractError {
    /// The database server ran out of disk space.
    pub fn is_disk_full(&self) -> bool {
        matches!(self, ExtractError::Db(e) if e.is_disk_full())
    }
}

/// Result with the top-level [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn the_stage_leads_the_message() {
        let e = Error::Stage {
            stage: Stage::Walkable,
            source: ExtractError::Empty { stage: "walkable", message: "no floor found".into() },
        };
        assert_eq!(e.to_string(), "stage walkable: no floor found");
        assert_eq!(e.stage(), Some(Stage::Walkable));
        assert!(std::error::Error::source(&e).is_some());
    }
}
