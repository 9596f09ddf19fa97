//! Dataset lifecycle: a load is invisible until it is complete, replaces an
//! earlier dataset of the same name in one transaction, and leaves nothing
//! behind when it fails.
//!
//! # How
//! 1. [`begin`] inserts the dataset row with `name = NULL`, `pending_name` set
//!    and `status = 'loading'`, and takes a session advisory lock on its id
//!    (the lock says "a live process owns this load").
//! 2. The big tables get standalone partition tables `indoor.<table>_p<id>`
//!    ([`create_partitions`]), filled by binary COPY (several connections may
//!    load in parallel) and indexed ([`index_partitions`]).
//! 3. [`publish`] runs inside the final transaction: it drops the partitions and
//!    rows of the older dataset with that name, attaches the new partitions and
//!    renames the row. Readers see the old dataset until the commit, the new one after.
//! 4. On failure [`abort`] drops what was made. A process killed midway leaves a
//!    `loading` row whose advisory lock is free: [`collect_orphans`] (run by every
//!    command at start) removes it.

use serde_json::Value;
use tokio_postgres::{Client, GenericClient};

use super::{DbError, LOCK_NS, QueryContext};
use crate::grid::Grid;

/// The LIST-partitioned tables, one partition per dataset.
pub const PARTITIONED: &[&str] = &["point_patch", "trajectory", "voxel", "trajectory_voxel", "mat_point", "wall_voxel"];
/// The tables loaded by ingest (the rest are derived by processing).
pub const RAW: &[&str] = &["point_patch", "trajectory", "voxel", "trajectory_voxel"];
/// Derived partitioned tables, rebuilt by processing.
pub const DERIVED_PARTITIONED: &[&str] = &["mat_point", "wall_voxel"];
/// Plain tables holding rows of many datasets.
pub const PLAIN: &[&str] = &["mat_sheet", "door", "space", "node", "edge", "stair_end", "storey"];

/// The partition of `table` for dataset `id` (trusted: built from constants).
pub fn partition(table: &str, id: i32) -> String {
    debug_assert!(PARTITIONED.contains(&table));
    format!("indoor.{table}_p{id}")
}

/// Index statements of one partition (they mirror the parents' indexes in
/// sql/01_schema.sql, so ATTACH reuses them).
fn index_sql(table: &str, id: i32) -> Vec<String> {
    let p = partition(table, id);
    let (key, geom_method) = match table {
        // pgpointcloud-PostGIS envelope index (migrations/V10__point_patches.sql).
        "point_patch" => ("dataset_id, id", "gist-envelope"),
        "trajectory" => ("dataset_id, seq", "gist"),
        "voxel" | "trajectory_voxel" | "wall_voxel" => ("dataset_id, i, j, k", "gist"),
        "mat_point" => ("dataset_id, id", "brin"),
        _ => unreachable!("{table} is not partitioned"),
    };
    vec![
        format!("ALTER TABLE {p} ADD PRIMARY KEY ({key})"),
        if geom_method == "gist-envelope" {
            format!("CREATE INDEX ON {p} USING gist (PC_EnvelopeGeometry(pa))")
        } else {
            format!("CREATE INDEX ON {p} USING {geom_method} (geom)")
        },
        format!("ALTER TABLE {p} ADD CONSTRAINT {table}_p{id}_ds CHECK (dataset_id = {id})"),
    ]
}

/// What a new dataset starts with.
#[derive(Debug, Clone)]
pub struct NewDataset {
    /// Its name (a checked identifier).
    pub name: String,
    /// CRS.
    pub srid: i32,
    /// Grid.
    pub grid: Grid,
    /// Every parameter.
    pub params: Value,
    /// Cloud file.
    pub source_cloud: Option<String>,
    /// Trajectory file.
    pub source_trajectory: Option<String>,
}

/// Insert the loading row and lock it; returns the new id.
pub async fn begin(client: &Client, d: &NewDataset) -> Result<i32, DbError> {
    super::check_name(&d.name)?;
    check_case(client, &d.name).await?;
    // The lock is taken in the INSERT's own statement: the row becomes visible
    // to other sessions (and to their orphan sweep) only when it commits, and
    // by then its lock is held — no gap in which a sweep could remove a live load.
    let row = client
        .query_one(
            "WITH ins AS (
               INSERT INTO indoor.dataset (pending_name, srid, voxel_size, origin_x, origin_y, origin_z, params, status, source_cloud, source_trajectory)
               VALUES ($1, $2, $3, $4, $5, $6, $7, 'loading', $8, $9) RETURNING id)
             SELECT ins.id FROM ins, LATERAL (SELECT pg_advisory_lock($10, ins.id)) l",
            &[&d.name, &d.srid, &d.grid.size, &d.grid.origin[0], &d.grid.origin[1], &d.grid.origin[2], &d.params, &d.source_cloud, &d.source_trajectory, &LOCK_NS],
        )
        .await
        .what("registering and locking the dataset")?;
    let id: i32 = row.get(0);
    Ok(id)
}

/// Refuse `name` when a dataset's name differs from it only by case (the same
/// rule as the unique index `indoor.dataset_name_ci`, said before any work).
pub async fn check_case<C: GenericClient>(client: &C, name: &str) -> Result<(), DbError> {
    let other = client
        .query_opt(
            "SELECT coalesce(name, pending_name) FROM indoor.dataset
             WHERE lower(coalesce(name, pending_name)) = lower($1) AND coalesce(name, pending_name) <> $1 AND name IS NOT NULL LIMIT 1",
            &[&name],
        )
        .await
        .what("checking the dataset name")?;
    match other {
        Some(r) => Err(DbError::NameCase { name: name.into(), existing: r.get(0), lower: name.to_lowercase() }),
        None => Ok(()),
    }
}

/// Create standalone partition tables for `tables` of dataset `id`.
pub async fn create_partitions<C: GenericClient>(client: &C, id: i32, tables: &[&str]) -> Result<(), DbError> {
    for t in tables {
        let sql = format!(
            "DROP TABLE IF EXISTS {p}; CREATE TABLE {p} (LIKE indoor.{t} INCLUDING DEFAULTS INCLUDING CONSTRAINTS)",
            p = partition(t, id)
        );
        client.batch_execute(&sql).await.what(&format!("creating partition {}", partition(t, id)))?;
    }
    Ok(())
}

/// Keys, geometry indexes and the partition CHECK for `tables` of dataset `id`.
pub async fn index_partitions<C: GenericClient>(client: &C, id: i32, tables: &[&str]) -> Result<(), DbError> {
    for t in tables {
        for s in index_sql(t, id) {
            client.batch_execute(&s).await.what(&format!("indexing {}", partition(t, id)))?;
        }
    }
    Ok(())
}

/// Attach standalone partitions of `id`.
pub async fn attach_partitions<C: GenericClient>(client: &C, id: i32, tables: &[&str]) -> Result<(), DbError> {
    for t in tables {
        let sql = format!("ALTER TABLE indoor.{t} ATTACH PARTITION {} FOR VALUES IN ({id})", partition(t, id));
        client.batch_execute(&sql).await.what(&format!("attaching {}", partition(t, id)))?;
    }
    Ok(())
}

/// Remove every row and partition of dataset `id` (inside the caller's transaction).
pub async fn remove<C: GenericClient>(client: &C, id: i32) -> Result<(), DbError> {
    for t in PARTITIONED {
        client.batch_execute(&format!("DROP TABLE IF EXISTS {}", partition(t, id))).await.what("dropping a partition")?;
    }
    for t in PLAIN {
        client.execute(&format!("DELETE FROM indoor.{t} WHERE dataset_id = $1"), &[&id]).await.what("deleting rows")?;
    }
    client.execute("DELETE FROM indoor.dataset WHERE id = $1", &[&id]).await.what("deleting the dataset row")?;
    Ok(())
}

/// Inside the final transaction: replace any dataset called `name` by the
/// loading dataset `id`, attach its raw partitions and mark it `status`.
pub async fn publish<C: GenericClient>(tx: &C, id: i32, name: &str, status: &str, attach: &[&str]) -> Result<(), DbError> {
    // Serialise publishers of the same name in any case (names are unique regardless of case).
    tx.execute("SELECT pg_advisory_xact_lock($1, hashtext(lower($2)))", &[&LOCK_NS, &name]).await.what("locking the name")?;
    check_case(tx, name).await?;
    if let Some(old) = tx.query_opt("SELECT id FROM indoor.dataset WHERE name = $1", &[&name]).await.what("finding the old dataset")? {
        let old: i32 = old.get(0);
        remove(tx, old).await?;
        tracing::info!("replaced the earlier dataset {name} (id {old})");
    }
    attach_partitions(tx, id, attach).await?;
    tx.execute(
        "UPDATE indoor.dataset SET name = pending_name, pending_name = NULL, status = $2, updated_at = now() WHERE id = $1",
        &[&id, &status],
    )
    .await
    .what("publishing the dataset")?;
    Ok(())
}

/// Best-effort removal of a failed load.
pub async fn abort(client: &Client, id: i32) {
    let r: Result<(), DbError> = async {
        client.batch_execute("BEGIN").await.what("begin")?;
        remove(client, id).await?;
        client.batch_execute("COMMIT").await.what("commit")?;
        Ok(())
    }
    .await;
    if let Err(e) = r {
        let _ = client.batch_execute("ROLLBACK").await;
        tracing::warn!("could not remove the failed load {id}: {e}; it will be removed by the next command");
    }
    let _ = client.execute("SELECT pg_advisory_unlock($1, $2)", &[&LOCK_NS, &id]).await;
}

/// Remove `loading` rows (and their partitions) whose loader is gone.
pub async fn collect_orphans(client: &Client) -> Result<(), DbError> {
    let rows = client.query("SELECT id FROM indoor.dataset WHERE status = 'loading'", &[]).await.what("listing loads")?;
    for r in rows {
        let id: i32 = r.get(0);
        let free: bool = client
            .query_one("SELECT pg_try_advisory_lock($1, $2)", &[&LOCK_NS, &id])
            .await
            .what("probing a load")?
            .get(0);
        if free {
            tracing::info!("removing an interrupted load (dataset id {id})");
            abort(client, id).await;
        }
    }
    Ok(())
}

/// One row of `datasets list`.
#[derive(Debug, Clone)]
pub struct DatasetRow {
    /// Id.
    pub id: i32,
    /// Name.
    pub name: String,
    /// Status.
    pub status: String,
    /// SRID.
    pub srid: i32,
    /// Points.
    pub n_points: Option<i64>,
    /// Voxels.
    pub n_voxels: Option<i64>,
    /// Created.
    pub created: String,
}

/// All complete datasets.
pub async fn list(client: &Client) -> Result<Vec<DatasetRow>, DbError> {
    let rows = client
        .query(
            "SELECT id, name, status, srid, n_points, n_voxels, to_char(created_at, 'YYYY-MM-DD HH24:MI') FROM indoor.dataset WHERE name IS NOT NULL ORDER BY name",
            &[],
        )
        .await
        .what("listing datasets")?;
    Ok(rows
        .iter()
        .map(|r| DatasetRow { id: r.get(0), name: r.get(1), status: r.get(2), srid: r.get(3), n_points: r.get(4), n_voxels: r.get(5), created: r.get(6) })
        .collect())
}

/// A dataset's id, SRID and grid by name.
#[derive(Debug, Clone, Copy)]
pub struct DatasetRef {
    /// Id.
    pub id: i32,
    /// SRID.
    pub srid: i32,
    /// Grid.
    pub grid: Grid,
}

/// Look a dataset up by name.
pub async fn find<C: GenericClient>(client: &C, name: &str) -> Result<DatasetRef, DbError> {
    super::check_name(name)?;
    let r = client
        .query_opt("SELECT id, srid, voxel_size, origin_x, origin_y, origin_z FROM indoor.dataset WHERE name = $1", &[&name])
        .await
        .what("finding the dataset")?
        .ok_or_else(|| DbError::NotFound { name: name.into() })?;
    Ok(DatasetRef { id: r.get(0), srid: r.get(1), grid: Grid::new([r.get(3), r.get(4), r.get(5)], r.get(2)) })
}

/// Drop a dataset by name (one transaction).
pub async fn drop(client: &mut Client, name: &str) -> Result<(), DbError> {
    let d = find(&*client, name).await?;
    let tx = client.transaction().await.what("begin")?;
    // Its QGIS layers and styles go with it (the schema ds_<name>).
    super::layers::drop_layers(&tx, d.id).await?;
    remove(&tx, d.id).await?;
    tx.commit().await.what("commit")?;
    Ok(())
}

/// The local engineering CRS used for scans without one (FINDINGS: SRID 0
/// gives QGIS an invalid CRS; a LOCAL_CS row gives a valid, named one).
pub const LOCAL_SRID: i32 = 990001;

/// Make sure `srid` exists and is metric; register the local CRS on demand.
pub async fn ensure_srid<C: GenericClient>(client: &C, srid: i32) -> Result<(), DbError> {
    if srid == LOCAL_SRID {
        client
            .execute(
                "INSERT INTO spatial_ref_sys (srid, auth_name, auth_srid, srtext, proj4text)
                 VALUES ($1, 'indoorload', $1,
                   'LOCAL_CS[\"indoorload local metres\",LOCAL_DATUM[\"scanner frame\",0],UNIT[\"metre\",1,AUTHORITY[\"EPSG\",\"9001\"]],AXIS[\"X\",EAST],AXIS[\"Y\",NORTH]]',
                   '') ON CONFLICT (srid) DO NOTHING",
                &[&srid],
            )
            .await
            .what("registering the local CRS")?;
        return Ok(());
    }
    let row = client
        .query_opt("SELECT proj4text, srtext FROM spatial_ref_sys WHERE srid = $1", &[&srid])
        .await
        .what("checking the SRID")?
        .ok_or(DbError::Crs { srid, message: "is not in spatial_ref_sys".into() })?;
    let proj: String = row.get::<_, Option<String>>(0).unwrap_or_default();
    let wkt: String = row.get::<_, Option<String>>(1).unwrap_or_default();
    if proj.contains("+proj=longlat") || wkt.starts_with("GEOGCS") {
        return Err(DbError::Crs { srid, message: "is geographic (degrees); indoorload needs a projected CRS in metres: reproject the cloud or give --srid".into() });
    }
    Ok(())
}
