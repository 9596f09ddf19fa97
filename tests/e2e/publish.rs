//! Publishing in a short transaction (issue 11): a replacing ingest computes
//! into new partitions and switches names in one brief transaction, so readers
//! of other datasets never wait for its extraction; `process` and `datasets
//! drop` of the same or another dataset, run at the same time, never deadlock.

use crate::common;
use common::*;

use std::process::{Child, Output};
use std::time::{Duration, Instant};

/// The built-in `tiny` scene, simulated once per run: (cloud, trajectory).
fn tiny() -> (String, String) {
    let d = simulated_once("tiny", &[]).display().to_string();
    (format!("{d}/cloud.laz"), format!("{d}/trajectory.txt"))
}

fn ingest(db: &ScratchDb, scan: &(String, String), name: &str) {
    let out = run(&db.url, &["ingest", &scan.0, "--trajectory", &scan.1, "--dataset", name]);
    assert!(out.status.success(), "ingest {name}: {}", String::from_utf8_lossy(&out.stderr));
}

/// Wait for `child` at most `limit`; a child still running then is killed and the test fails.
fn finish(child: Child, limit: Duration, what: &str) -> Output {
    wait_within(child, limit, &format!("{what} (a deadlock?)")).0
}

fn id_of(db: &ScratchDb, name: &str) -> i32 {
    db.scalar(&format!("SELECT id FROM indoor.dataset WHERE name = '{name}'")).parse().unwrap()
}

/// Nothing of a dataset id left: no row, no partition.
fn gone(db: &ScratchDb, id: i32) -> bool {
    db.scalar(&format!(
        "SELECT (SELECT count(*) FROM indoor.dataset WHERE id = {id}) + (SELECT count(*) FROM pg_class WHERE relname ~ '_p{id}$' AND relnamespace = 'indoor'::regnamespace)"
    )) == "0"
}

#[test]
fn readers_of_another_dataset_never_wait_for_a_replacing_ingest() {
    let db = ScratchDb::new("pubread");
    let scan = tiny();
    ingest(&db, &scan, "b");
    ingest(&db, &scan, "a");
    let (b, old_a) = (id_of(&db, "b"), id_of(&db, "a"));
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
    let reader = rt.block_on(indoorload::db::connect(&db.url)).unwrap();
    // What QGIS, `plot` or an analyst read of dataset b: points, voxels, wall voxels, its layers.
    let reads = [
        "SELECT count(*) FROM indoor.point WHERE dataset_id = $1",
        "SELECT count(*) FROM indoor.voxel WHERE dataset_id = $1 AND walkable",
        "SELECT count(*) FROM indoor.wall_voxel WHERE dataset_id = $1",
        "SELECT count(*) FROM indoor.trajectory WHERE dataset_id = $1",
        "SELECT count(*) + 0 * $1 FROM ds_b.spaces",
        "SELECT count(*) + 0 * $1 FROM ds_b.walkable_voxels",
        "SELECT count(*) + 0 * $1 FROM ds_b.navigation_edges",
    ];
    let read_all = || -> (Vec<i64>, Duration) {
        rt.block_on(async {
            let mut worst = Duration::ZERO;
            let mut v = Vec::new();
            for q in reads {
                let t = Instant::now();
                v.push(reader.query_one(q, &[&b]).await.unwrap_or_else(|e| panic!("{q}: {e}")).get::<_, i64>(0));
                worst = worst.max(t.elapsed());
            }
            (v, worst)
        })
    };
    let (expected, _) = read_all();
    assert!(expected.iter().all(|&n| n > 0), "dataset b has all of it: {expected:?}");

    let child = spawn(&db.url, &["ingest", &scan.0, "--trajectory", &scan.1, "--dataset", "a"]);
    // The new load's extraction runs once its partitions are attached while its row is still nameless.
    let extracting = "SELECT count(*) FROM indoor.dataset d JOIN pg_class c ON c.relname = 'voxel_p' || d.id
                      JOIN pg_inherits i ON i.inhrelid = c.oid WHERE d.pending_name = 'a' AND d.status = 'loading' AND d.name IS NULL";
    let mut child = Some(child);
    let (mut rounds, mut during, mut worst) = (0, 0, Duration::ZERO);
    let t0 = Instant::now();
    while child.as_mut().unwrap().try_wait().unwrap().is_none() {
        assert!(t0.elapsed() < Duration::from_secs(300), "the replacing ingest takes too long");
        let now_extracting = db.scalar(extracting) == "1";
        let (v, w) = read_all();
        assert_eq!(v, expected, "dataset b reads the same throughout");
        assert!(w < Duration::from_secs(1), "a read of dataset b took {w:?} during the replacing ingest (round {rounds})");
        worst = worst.max(w);
        rounds += 1;
        during += now_extracting as usize;
    }
    let out = child.take().unwrap().wait_with_output().unwrap();
    assert!(out.status.success(), "replacing ingest: {}", String::from_utf8_lossy(&out.stderr));
    eprintln!("{rounds} read rounds ({during} during the extraction), slowest read {worst:?}");
    assert!(during >= 2, "reads ran while the extraction did ({during} of {rounds} rounds)");
    assert_eq!(read_all().0, expected);
    // The replacement is complete: a new id under the name, the old one removed, nothing loading.
    let new_a = id_of(&db, "a");
    assert_ne!(new_a, old_a);
    assert!(gone(&db, old_a), "the replaced dataset's rows and partitions are removed");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.dataset WHERE status = 'loading' OR name IS NULL"), "0");
    assert!(db.scalar("SELECT count(*) FROM ds_a.spaces").parse::<i64>().unwrap() > 0, "the new layers are published");
    assert_eq!(
        db.scalar(&format!("SELECT count(*) FROM pg_inherits i JOIN pg_class c ON c.oid = i.inhrelid WHERE c.relname ~ '_p{new_a}$'")),
        "6",
        "every partition of the new dataset attached"
    );
}

/// Is a session holding the advisory lock of dataset `id` (a command working on it)?
fn locked(db: &ScratchDb, id: i32) -> bool {
    db.scalar(&format!("SELECT count(*) FROM pg_locks WHERE locktype = 'advisory' AND database = (SELECT oid FROM pg_database WHERE datname = current_database()) AND classid = {} AND objid = {id} AND objsubid = 2 AND granted", indoorload::db::LOCK_NS)) == "1"
}

fn no_deadlock(out: &Output, what: &str) {
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!e.contains("deadlock"), "{what}: {e}");
}

#[test]
fn process_and_drop_at_the_same_time_never_deadlock() {
    let db = ScratchDb::new("pubdrop");
    let scan = tiny();
    for n in ["a", "b", "c"] {
        ingest(&db, &scan, n);
    }
    let limit = Duration::from_secs(180);

    // The same dataset: the drop waits for the process (or the process finds it gone), both end.
    let a = id_of(&db, "a");
    let p = spawn(&db.url, &["process", "--dataset", "a"]);
    let t = Instant::now();
    while !locked(&db, a) {
        assert!(t.elapsed() < Duration::from_secs(60), "process never started");
        std::thread::sleep(Duration::from_millis(20));
    }
    let d = spawn(&db.url, &["datasets", "drop", "a"]);
    let (pd, dd) = (finish(p, limit, "process a"), finish(d, limit, "datasets drop a"));
    no_deadlock(&pd, "process a");
    no_deadlock(&dd, "drop a");
    assert!(dd.status.success(), "drop a: {}", String::from_utf8_lossy(&dd.stderr));
    assert!(pd.status.success(), "process a ran first and ended: {}", String::from_utf8_lossy(&pd.stderr));
    assert!(gone(&db, a), "a is dropped completely");
    assert_eq!(db.scalar("SELECT count(*) FROM pg_namespace WHERE nspname = 'ds_a'"), "0");

    // The drop first: a process started just after it finds nothing or waits, never half a dataset.
    let c = id_of(&db, "c");
    let before_b = db.scalar(&format!("SELECT count(*) FROM indoor.door WHERE dataset_id = {}", id_of(&db, "b")));
    let d = spawn(&db.url, &["datasets", "drop", "c"]);
    let p = spawn(&db.url, &["process", "--dataset", "c"]);
    // Another dataset processed while c goes: its long transaction and c's brief drops meet on the parents.
    let pb = spawn(&db.url, &["process", "--dataset", "b"]);
    let (dd, pd, pbd) = (finish(d, limit, "drop c"), finish(p, limit, "process c"), finish(pb, limit, "process b"));
    for (o, w) in [(&dd, "drop c"), (&pd, "process c"), (&pbd, "process b")] {
        no_deadlock(o, w);
    }
    assert!(dd.status.success(), "drop c: {}", String::from_utf8_lossy(&dd.stderr));
    assert!(pbd.status.success(), "process b: {}", String::from_utf8_lossy(&pbd.stderr));
    if !pd.status.success() {
        let e = String::from_utf8_lossy(&pd.stderr);
        assert!(e.contains("not found") || e.contains("was replaced"), "process c failed only because c was dropped: {e}");
    }
    assert!(gone(&db, c), "c is dropped completely");
    assert_eq!(db.scalar(&format!("SELECT count(*) FROM indoor.door WHERE dataset_id = {}", id_of(&db, "b"))), before_b, "b processed again, whole");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.dataset WHERE status = 'loading' OR name IS NULL"), "0");
    assert_eq!(db.scalar("SELECT string_agg(name, ',') FROM indoor.dataset"), "b");
}

/// A failing index build (duplicate keys in a partition) stops the shared
/// index builds: the error names the partition, the statements still queued
/// are not run, and no build is still active on any connection when the
/// call returns (so the abort's `DROP TABLE` does not wait for one).
#[test]
fn a_failing_index_build_stops_the_others_before_the_error_returns() {
    let db = ScratchDb::new("idxfail");
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
    let id = 77;
    rt.block_on(async {
        let mut a = indoorload::db::connect(&db.url).await.unwrap();
        indoorload::db::migrate(&mut a).await.unwrap();
        let b = indoorload::db::connect(&db.url).await.unwrap();
        indoorload::db::dataset::create_partitions(&a, id, &["voxel", "trajectory"]).await.unwrap();
        // Every key twice: the unique build fails after its sort, while the
        // walkable GiST over the same rows (slower) is still building on `b`.
        a.batch_execute(&format!(
            "INSERT INTO indoor.voxel_p{id} (dataset_id, i, j, k, n_points, geom, walkable)
             SELECT {id}, g % 150000, g / 150000, 0, 1, ST_MakePoint(g % 150000, g / 150000, 0), true FROM generate_series(0, 299999) g;
             INSERT INTO indoor.voxel_p{id} SELECT * FROM indoor.voxel_p{id}"
        ))
        .await
        .unwrap();
        let e = indoorload::db::dataset::index_partitions(&[&a, &b], id, &["voxel", "trajectory"]).await.unwrap_err();
        assert!(e.to_string().contains(&format!("voxel_p{id}")), "the error names the partition: {e}");
        let active: i64 = a
            .query_one("SELECT count(*) FROM pg_stat_activity WHERE datname = current_database() AND state = 'active' AND query ILIKE 'CREATE%INDEX%'", &[])
            .await
            .unwrap()
            .get(0);
        assert_eq!(active, 0, "no index build is still running when the error returns");
        let traj: i64 = a
            .query_one(&format!("SELECT count(*) FROM pg_indexes WHERE schemaname = 'indoor' AND tablename = 'trajectory_p{id}'"), &[])
            .await
            .unwrap()
            .get(0);
        assert_eq!(traj, 0, "the builds queued after the failure did not run");
    });
}
