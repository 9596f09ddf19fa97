//! The top-level error: which stage failed, and why.

/// A failed command: the stage it failed in and the cause chain.
#[derive(Debug, thiserror::Error)]
#[error("{stage}: {source:#}")]
pub struct Error {
    /// Pipeline stage or command step (`ingest`, `mat`, `doors`, ...).
    pub stage: String,
    /// The cause.
    #[source]
    pub source: anyhow::Error,
}

/// Result with the top-level [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Attach a stage name to any error.
pub trait StageContext<T> {
    /// Tag the error with `stage`.
    fn stage(self, stage: &str) -> Result<T>;
}

impl<T, E: Into<anyhow::Error>> StageContext<T> for std::result::Result<T, E> {
    fn stage(self, stage: &str) -> Result<T> {
        self.map_err(|e| Error { stage: stage.to_string(), source: e.into() })
    }
}
