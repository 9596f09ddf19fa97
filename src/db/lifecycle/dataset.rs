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
//!    [`attach_new`] then attaches them, with empty derived partitions, in one
//!    brief transaction: `ATTACH PARTITION` takes only SHARE UPDATE EXCLUSIVE on
//!    the parent, which readers and writers of other datasets do not wait for,
//!    and the rows stay invisible (the dataset has no name yet). The extraction
//!    then writes into them in its own transaction (its SQL functions read
//!    through the parents), taking only row-level and ROW EXCLUSIVE locks.
//! 3. [`publish`] is one brief transaction ([`brief`]: `lock_timeout =
//!    --publish-lock-timeout`, tried again up to `--publish-attempts` times):
//!    the older dataset of that name loses its name (a nameless `loading` row,
//!    locked by this process), the new row takes the name, its QGIS layers and
//!    project are written. Readers see the old dataset until the commit, the
//!    new one after; nothing in it locks a parent table.
//! 4. [`remove`] then drops the older dataset's partitions, one brief
//!    transaction each (`DROP TABLE` of a partition takes ACCESS EXCLUSIVE on
//!    its parent, so readers of every dataset queue behind it while it waits:
//!    at most `--publish-lock-timeout` a try), then its rows.
//! 5. On failure [`abort`] removes what was made the same way. A process killed
//!    midway leaves a `loading` row whose advisory lock is free:
//!    [`collect_orphans`] (run by every command at start) removes it — a
//!    replaced dataset that step 4 did not finish included.
//!
//! Commands working on one existing dataset (`process`, `datasets drop`, the
//! replacement in [`publish`]) first take its session advisory lock
//! ([`lock_dataset`]), waiting outside any transaction: they run one after the
//! other and never deadlock on each other's table or row locks.

use serde_json::Value;
use tokio_postgres::{Client, GenericClient};

use crate::db::{DbError, LOCK_NS, QueryContext};
use crate::grid::Grid;

pub use crate::db::io::tables::{DERIVED_PARTITIONED, PARTITIONED, PLAIN, RAW, partition};

/// Index statements of one partition (they mirror the parents' indexes in
/// sql/01_schema.sql, so ATTACH reuses them), in two steps: the builds
/// (`CREATE INDEX` takes SHARE, so two builds on one table may run at once
/// on two connections), then the constraints over them (brief: the key
/// takes its index, the CHECK is one scan).
fn index_sql(table: &str, id: i32) -> (Vec<String>, Vec<String>) {
    let p = partition(table, id);
    let (key, geom_method) = match table {
        // pgpointcloud-PostGIS envelope index (migrations/V10__point_patches.sql).
        "point_patch" => ("dataset_id, id", "gist-envelope"),
        "trajectory" => ("dataset_id, seq", "gist"),
        "voxel" | "trajectory_voxel" | "wall_voxel" => ("dataset_id, i, j, k", "gist"),
        "mat_point" => ("dataset_id, id", "brin"),
        _ => unreachable!("{table} is not partitioned"),
    };
    let pkey = format!("{table}_p{id}_pkey");
    let builds = vec![
        format!("CREATE UNIQUE INDEX {pkey} ON {p} ({key})"),
        if geom_method == "gist-envelope" {
            format!("CREATE INDEX ON {p} USING gist (PC_EnvelopeGeometry(pa))")
        } else if table == "voxel" {
            // Walkable voxels only (migrations/V14__voxel_walkable_index.sql).
            format!("CREATE INDEX ON {p} USING gist (geom) WHERE walkable")
        } else {
            format!("CREATE INDEX ON {p} USING {geom_method} (geom)")
        },
    ];
    let constraints = vec![
        format!("ALTER TABLE {p} ADD CONSTRAINT {pkey} PRIMARY KEY USING INDEX {pkey}"),
        format!("ALTER TABLE {p} ADD CONSTRAINT {table}_p{id}_ds CHECK (dataset_id = {id})"),
    ];
    (builds, constraints)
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

/// Keys, geometry indexes and the partition CHECK for `tables` of dataset
/// `id`: the index builds shared out over `clients` (each takes the next
/// statement, in the order of `tables`: list the biggest table first), then
/// each table's constraints on the first. When a build fails, the others stop
/// after their current statement and the first error is returned once every
/// connection is idle (so an abort's `DROP TABLE` does not wait on a build).
pub async fn index_partitions(clients: &[&Client], id: i32, tables: &[&str]) -> Result<(), DbError> {
    let mut builds = std::collections::VecDeque::new();
    let mut constraints = Vec::new();
    for t in tables {
        let (b, c) = index_sql(t, id);
        builds.extend(b.into_iter().map(|s| (s, *t)));
        constraints.extend(c.into_iter().map(|s| (s, *t)));
    }
    let queue = std::sync::Mutex::new(builds);
    let done = futures_util::future::join_all(clients.iter().map(|c| run_queue(c, id, &queue))).await;
    done.into_iter().collect::<Result<Vec<()>, _>>()?;
    for (sql, t) in constraints {
        clients[0].batch_execute(&sql).await.what(&format!("indexing {}", partition(t, id)))?;
    }
    Ok(())
}

/// Run statements from `queue` on `client` until it is empty; on an error,
/// empty it so that the other connections stop too.
async fn run_queue(client: &Client, id: i32, queue: &std::sync::Mutex<std::collections::VecDeque<(String, &str)>>) -> Result<(), DbError> {
    loop {
        let Some((sql, t)) = queue.lock().expect("index queue").pop_front() else {
            return Ok(());
        };
        if let Err(e) = client.batch_execute(&sql).await {
            queue.lock().expect("index queue").clear();
            return Err(e).what(&format!("indexing {}", partition(t, id)));
        }
    }
}

/// Attach standalone partitions of `id`.
pub async fn attach_partitions<C: GenericClient>(client: &C, id: i32, tables: &[&str]) -> Result<(), DbError> {
    for t in tables {
        let sql = format!("ALTER TABLE indoor.{t} ATTACH PARTITION {} FOR VALUES IN ({id})", partition(t, id));
        client.batch_execute(&sql).await.what(&format!("attaching {}", partition(t, id)))?;
    }
    Ok(())
}

/// Is `e` a lock wait that gave up (`lock_timeout`) or a deadlock the server broke?
pub fn is_lock_conflict(e: &DbError) -> bool {
    use tokio_postgres::error::SqlState;
    match e {
        DbError::Query { error, .. } => {
            matches!(error.code(), Some(c) if *c == SqlState::LOCK_NOT_AVAILABLE || *c == SqlState::T_R_DEADLOCK_DETECTED)
        }
        _ => false,
    }
}

/// The pause after try `attempt` (1-based) of a brief step: 100 ms, 200 ms, 400 ms … at most 2 s.
pub fn backoff(attempt: u32) -> std::time::Duration {
    std::time::Duration::from_millis((100u64 << attempt.clamp(1, 6).saturating_sub(1)).min(2000))
}

/// Run `$body` (an expression that may use `?` on [`DbError`] results and
/// names the transaction `$tx`) in a brief transaction on `$client` (a
/// `&mut Client`) with `lock_timeout = --publish-lock-timeout`; when a lock
/// wait expires or the server breaks a deadlock, roll back, pause
/// ([`backoff`]) and try again, at most `$attempts` times (default
/// `--publish-attempts`). Evaluates to `Result<T, DbError>`.
#[macro_export]
#[doc(hidden)]
macro_rules! brief {
    ($client:expr, $what:expr, |$tx:ident| $body:expr) => {
        $crate::brief!($client, $what, $crate::db::session().publish_attempts, |$tx| $body)
    };
    ($client:expr, $what:expr, $attempts:expr, |$tx:ident| $body:expr) => {{
        #[allow(unused_imports)]
        use $crate::db::QueryContext as _;
        let timeout = $crate::db::session().publish_lock_timeout;
        let attempts: u32 = $attempts;
        let mut attempt = 1u32;
        loop {
            let r: Result<_, $crate::db::DbError> = async {
                let $tx = $client.transaction().await.what("begin")?;
                $tx.batch_execute(&format!("SET LOCAL lock_timeout = '{timeout}'")).await.what("setting lock_timeout")?;
                let v = $body;
                $tx.commit().await.what("commit")?;
                Ok(v)
            }
            .await;
            match r {
                Err(e) if $crate::db::dataset::is_lock_conflict(&e) && attempt < attempts => {
                    tracing::info!("{}: another session holds a lock ({e}); trying again ({attempt}/{attempts})", $what);
                    tokio::time::sleep($crate::db::dataset::backoff(attempt)).await;
                    attempt += 1;
                }
                r => break r,
            }
        }
    }};
}
pub use brief;

/// Remove every row and partition of dataset `id`, whose row has no name (a
/// load, or a dataset already unpublished by [`publish`] or [`drop`]) and
/// whose advisory lock this session holds: each partition dropped in its own
/// brief transaction ([`brief`], `attempts` tries), then the rows. When a step
/// keeps meeting locks the error is returned and the rest is left to the next
/// command's [`collect_orphans`] (a `loading` row without a live owner then).
pub async fn remove(client: &mut Client, id: i32, attempts: u32) -> Result<(), DbError> {
    for t in PARTITIONED {
        let sql = format!("DROP TABLE IF EXISTS {}", partition(t, id));
        brief!(client, &format!("dropping {}", partition(t, id)), attempts, |tx| tx.batch_execute(&sql).await.what("dropping a partition")?)?;
    }
    brief!(client, "deleting a dataset's rows", attempts, |tx| {
        for t in PLAIN {
            tx.execute(&format!("DELETE FROM indoor.{t} WHERE dataset_id = $1"), &[&id]).await.what("deleting rows")?;
        }
        tx.execute("DELETE FROM indoor.dataset WHERE id = $1 AND name IS NULL", &[&id]).await.what("deleting the dataset row")?
    })?;
    Ok(())
}

/// Take the session advisory lock of dataset `id` (the one a load holds on
/// its own row), waiting outside any transaction for the command that holds
/// it (a `process`, `datasets drop` or replacing ingest of the same dataset)
/// and saying so every 10 s; gives up when the command is interrupted.
pub async fn lock_dataset(client: &Client, id: i32, name: &str) -> Result<(), DbError> {
    let mut said: Option<std::time::Instant> = None;
    loop {
        let got: bool = client.query_one("SELECT pg_try_advisory_lock($1, $2)", &[&LOCK_NS, &id]).await.what("locking the dataset")?.get(0);
        if got {
            return Ok(());
        }
        if crate::interrupt::cancelled() {
            return Err(DbError::Busy { name: name.into() });
        }
        if said.is_none_or(|t| t.elapsed().as_secs() >= 10) {
            tracing::info!("waiting for another command working on dataset {name} (id {id}) to finish");
            said = Some(std::time::Instant::now());
        }
        tokio::time::sleep(std::time::Duration::from_millis(100)).await;
    }
}

/// Give back the lock of [`lock_dataset`].
pub async fn unlock_dataset(client: &Client, id: i32) {
    let _ = client.execute("SELECT pg_advisory_unlock($1, $2)", &[&LOCK_NS, &id]).await;
}

/// Attach the new standalone partitions `raw` of load `id` and make its
/// derived partitions (empty, indexed, attached), in one brief transaction.
pub async fn attach_new(client: &mut Client, id: i32, raw: &[&str]) -> Result<(), DbError> {
    create_partitions(&*client, id, DERIVED_PARTITIONED).await?;
    index_partitions(&[&*client], id, DERIVED_PARTITIONED).await?;
    let tables: Vec<&str> = raw.iter().chain(DERIVED_PARTITIONED).copied().collect();
    brief!(client, "attaching the new partitions", |tx| attach_partitions(&tx, id, &tables).await?)
}

/// Make sure the derived partitions of dataset `id` exist and are attached
/// (a dataset loaded without extraction by an earlier build has none), in a
/// brief transaction, before a long extraction writes into them.
pub async fn ensure_derived(client: &mut Client, id: i32) -> Result<(), DbError> {
    let mut missing: Vec<&str> = Vec::new();
    for t in DERIVED_PARTITIONED {
        let attached: bool = client
            .query_one(
                "SELECT EXISTS (SELECT 1 FROM pg_inherits i WHERE i.inhrelid = to_regclass($1) AND i.inhparent = to_regclass($2))",
                &[&partition(t, id), &format!("indoor.{t}")],
            )
            .await
            .what("checking the derived partitions")?
            .get(0);
        if !attached {
            missing.push(t);
        }
    }
    if missing.is_empty() {
        return Ok(());
    }
    create_partitions(&*client, id, &missing).await?;
    index_partitions(&[&*client], id, &missing).await?;
    brief!(client, "attaching derived partitions", |tx| attach_partitions(&tx, id, &missing).await?)
}

/// What [`publish`] writes besides the switch of names, inside its brief
/// transaction (the QGIS layers and project): it may run more than once when
/// the transaction is tried again.
pub trait PublishExtra: Sync {
    /// Write it in `tx`.
    fn write<'t>(&'t self, tx: &'t tokio_postgres::Transaction<'t>) -> futures_util::future::BoxFuture<'t, Result<(), DbError>>;
}

/// Nothing besides the switch (`--load-only`).
impl PublishExtra for () {
    fn write<'t>(&'t self, _: &'t tokio_postgres::Transaction<'t>) -> futures_util::future::BoxFuture<'t, Result<(), DbError>> {
        Box::pin(async { Ok(()) })
    }
}

/// Publish load `id` under `name` with `status` in one brief transaction
/// ([`brief`]), then remove the dataset it replaces ([`remove`]). Before the
/// transaction the older dataset's advisory lock is taken ([`lock_dataset`]:
/// a `process` of it finishes first). `extra` runs inside the transaction
/// after the switch.
pub async fn publish(client: &mut Client, id: i32, name: &str, status: &str, extra: &dyn PublishExtra) -> Result<(), DbError> {
    loop {
        let old: Option<i32> =
            client.query_opt("SELECT id FROM indoor.dataset WHERE name = $1", &[&name]).await.what("finding the old dataset")?.map(|r| r.get(0));
        if let Some(o) = old {
            lock_dataset(client, o, name).await?;
        }
        let switched = brief!(client, "publishing the dataset", |tx| {
            // Serialise publishers of the same name in any case (names are unique regardless of case).
            tx.execute("SELECT pg_advisory_xact_lock($1, hashtext(lower($2)))", &[&LOCK_NS, &name]).await.what("locking the name")?;
            check_case(&tx, name).await?;
            let now: Option<i32> =
                tx.query_opt("SELECT id FROM indoor.dataset WHERE name = $1", &[&name]).await.what("finding the old dataset")?.map(|r| r.get(0));
            if now != old {
                false
            } else {
                if let Some(o) = old {
                    // Unpublished: a nameless row this process owns until it is removed.
                    tx.execute(
                        "UPDATE indoor.dataset SET name = NULL, pending_name = name, status = 'loading', updated_at = now() WHERE id = $1",
                        &[&o],
                    )
                    .await
                    .what("unpublishing the old dataset")?;
                }
                tx.execute(
                    "UPDATE indoor.dataset SET name = pending_name, pending_name = NULL, status = $2, updated_at = now() WHERE id = $1",
                    &[&id, &status],
                )
                .await
                .what("publishing the dataset")?;
                extra.write(&tx).await?;
                true
            }
        });
        match switched {
            Ok(true) => {}
            // Another command replaced or dropped it meanwhile: look again.
            Ok(false) | Err(_) => {
                if let Some(o) = old {
                    unlock_dataset(client, o).await;
                }
                switched?;
                continue;
            }
        }
        if let Some(o) = old {
            match remove(client, o, crate::db::session().publish_attempts).await {
                Ok(()) => tracing::info!("replaced the earlier dataset {name} (id {o})"),
                Err(e) => tracing::warn!("the replaced dataset {name} (id {o}) is unpublished but not yet removed ({e}); the next command removes it"),
            }
            unlock_dataset(client, o).await;
        }
        return Ok(());
    }
}

/// Best-effort removal of a failed load (whose lock this session holds).
pub async fn abort(client: &mut Client, id: i32) {
    if crate::interrupt::cancelled() {
        crate::interrupt::set_cleaning();
    }
    if let Err(e) = remove(client, id, crate::db::session().publish_attempts).await {
        tracing::warn!("could not remove the failed load {id}: {e}; it will be removed by the next command");
    }
    unlock_dataset(client, id).await;
}

/// Remove `loading` rows (and their partitions) whose loader is gone: one try
/// per step, so that a command never waits at its start behind a long
/// transaction of another; what stays is removed by a later command.
pub async fn collect_orphans(client: &mut Client) -> Result<(), DbError> {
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
            if let Err(e) = remove(client, id, 1).await {
                tracing::info!("the interrupted load {id} stays for a later command: {e}");
            }
            unlock_dataset(client, id).await;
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

/// Drop a dataset by name: after its advisory lock ([`lock_dataset`]: a
/// `process` of it finishes first), one brief transaction unpublishes it (no
/// name; its QGIS layers, styles and project go), then [`remove`] drops its
/// partitions and rows.
pub async fn drop(client: &mut Client, name: &str) -> Result<(), DbError> {
    let d = find(&*client, name).await?;
    lock_dataset(client, d.id, name).await?;
    let r = brief!(client, "unpublishing the dataset", |tx| {
        // Its QGIS layers and styles go with it (the schema ds_<name>).
        crate::db::io::layers::drop_layers(&tx, d.id).await?;
        tx.execute(
            "UPDATE indoor.dataset SET name = NULL, pending_name = name, status = 'loading', updated_at = now() WHERE id = $1 AND name = $2",
            &[&d.id, &name],
        )
        .await
        .what("unpublishing the dataset")?
    });
    let r = match r {
        // Replaced or dropped while this command waited for it.
        Ok(0) => Err(DbError::NotFound { name: name.into() }),
        Ok(_) => {
            if let Err(e) = remove(client, d.id, crate::db::session().publish_attempts).await {
                tracing::warn!("dataset {name} is dropped from view; its partitions stay until a later command removes them ({e})");
            }
            Ok(())
        }
        Err(e) => Err(e),
    };
    unlock_dataset(client, d.id).await;
    r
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

/// Set the run stats of dataset `id` (`indoor.dataset.stats`).
pub async fn record_stats<C: GenericClient>(c: &C, id: i32, stats: &Value) -> Result<(), DbError> {
    c.execute("UPDATE indoor.dataset SET stats = $2, updated_at = now() WHERE id = $1", &[&id, stats]).await.what("recording stats")?;
    Ok(())
}

/// After a rerun: dataset `id` is ready, with the parameters used and the
/// rerun's stats merged over the earlier ones (top-level keys).
pub async fn mark_processed<C: GenericClient>(c: &C, id: i32, params: &Value, stats: &Value) -> Result<(), DbError> {
    c.execute(
        "UPDATE indoor.dataset SET status = 'ready', params = $2, stats = stats || $3, updated_at = now() WHERE id = $1",
        &[&id, params, stats],
    )
    .await
    .what("recording stats")?;
    Ok(())
}

/// Status (`loading`, `ready`, …), trajectory samples and points of dataset `id`.
pub async fn status_and_sizes<C: GenericClient>(c: &C, id: i32) -> Result<(String, i64, i64), DbError> {
    let r = c
        .query_one(
            "SELECT status, (SELECT count(*) FROM indoor.trajectory WHERE dataset_id = $1), coalesce(n_points, 0) FROM indoor.dataset WHERE id = $1",
            &[&id],
        )
        .await
        .what("dataset status")?;
    Ok((r.get(0), r.get(1), r.get(2)))
}

/// The `ds_<name>` layer schema of dataset `name` (`indoor._il_layer_schema`).
pub async fn layer_schema<C: GenericClient>(c: &C, name: &str) -> Result<String, DbError> {
    Ok(c.query_one("SELECT indoor._il_layer_schema($1)", &[&name]).await.what("layer schema")?.get(0))
}

/// Try to take the advisory lock of dataset `id` (free once the session holding it is gone).
pub async fn try_lock(c: &Client, id: i32) -> bool {
    c.query_one("SELECT pg_try_advisory_lock($1, $2)", &[&LOCK_NS, &id]).await.map(|r| r.get::<_, bool>(0)).unwrap_or(false)
}
