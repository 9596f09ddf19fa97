//! The schema: refinery's frozen migrations (`migrations/`), then this
//! build's functions and views ([`super::install`]), under one advisory lock;
//! [`open`] also collects what interrupted loads left.

use tokio_postgres::{Client, GenericClient};

use crate::db::{DbError, QueryContext};

mod embedded {
    refinery::embed_migrations!("migrations");
}

/// Advisory-lock namespace of indoorload (first key of two-key locks).
pub const LOCK_NS: i32 = 0x1d00;
const LOCK_MIGRATE: i32 = 0;

/// Bring the schema up to date (a no-op when it is): the migrations, then this
/// build's functions and views ([`super::install::install`]). Serialised across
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
    check_extension(client).await?;
    client.execute("SELECT pg_advisory_lock($1, $2)", &[&LOCK_NS, &LOCK_MIGRATE]).await.what("locking for migration")?;
    let r = match embedded::migrations::runner().set_abort_divergent(true).run_async(client).await {
        Ok(_) => super::install::install(client).await.map(|_| ()),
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
    let mut c = crate::db::connect(url).await?;
    migrate(&mut c).await?;
    super::dataset::collect_orphans(&mut c).await?;
    Ok(c)
}

#[cfg(test)]
mod test {
    #[test]
    fn a_divergent_migration_says_what_to_do() {
        let m = super::migrate_advice("applied migration V2__x is different than filesystem one V2__x");
        assert!(m.contains("use a new database"), "{m}");
        assert_eq!(super::migrate_advice("other"), "other");
    }
}

/// Fail with [`DbError::NoPointcloud`] unless the server offers pgpointcloud
/// (and its PostGIS bridge, which the envelope index needs).
pub async fn check_extension<C: GenericClient>(client: &C) -> Result<(), DbError> {
    let missing: Vec<String> = client
        .query(
            "SELECT e FROM unnest(ARRAY['pointcloud', 'pointcloud_postgis']) e
             WHERE NOT EXISTS (SELECT 1 FROM pg_available_extensions a WHERE a.name = e)",
            &[],
        )
        .await
        .what("checking for pgpointcloud")?
        .iter()
        .map(|r| r.get(0))
        .collect();
    if missing.is_empty() {
        Ok(())
    } else {
        Err(DbError::NoPointcloud { message: format!("extension {} is not available", missing.join(" and ")) })
    }
}
