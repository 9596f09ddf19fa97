//! Reaching the server: connection parameters ([`conninfo`]), TLS
//! ([`tls`]), per-session limits, connecting (creating the database when it
//! does not exist yet) and the server processes of this command.

pub mod conninfo;
pub mod tls;

use tokio_postgres::{Client, Config};

use super::{DbError, QueryContext, pg_message};
pub use conninfo::{ConnInfo, SessionSettings};

/// The default database (contract: "Database").
pub const DEFAULT_URL: &str = "postgres://postgres@127.0.0.1:5432/indoorload";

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
